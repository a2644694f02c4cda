#include "util/output_dir.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <vector>

#include "util/error.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

// A hidden sibling of p: "dir/.name<tag>-<pid>".
fs::path hidden_sibling(const fs::path& p, const char* tag) {
  std::string name = ".";
  name += p.filename().string();
  name += tag;
  name += std::to_string(getpid());
  return p.parent_path() / name;
}

// --- SIGINT/SIGTERM: remove the temporary directories of the OutputDirs alive ---
// The handler may interrupt any code (malloc included) and run while another thread writes into
// the directory, so it reads a fixed table and uses only async-signal-safe calls.

constexpr int kSlots = 16;          // OutputDirs alive at once (threads of the tests); more: no cleanup
constexpr std::size_t kPath = 4096;  // PATH_MAX; a longer path is not registered

enum SlotState : int { kFree, kClaimed, kWriting, kCommitting, kCommitted };

struct Slot {
  std::atomic<int> state{kFree};
  char tmp[kPath];   // the temporary directory (while kWriting)
  char old[kPath];   // the old results set aside by commit ("" if none; while kCommitted)
  char dir[kPath];   // --out as given, for the message
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

std::mutex g_install_mutex;  // guards g_active and the saved actions (never taken by the handler)
int g_active = 0;
struct sigaction g_old_int {}, g_old_term {};
bool g_int_installed = false, g_term_installed = false;

void write_err(const char* s) {
  const std::size_t n = std::strlen(s);
  if (write(STDERR_FILENO, s, n) < 0) return;
}

// Removes `name` under the directory `at`: a file, or a directory with everything under it. Best
// effort, async-signal-safe (openat, getdents64, unlinkat); retried while a writer adds files.
void remove_tree_signal_safe(int at, const char* name, int depth) {
  if (unlinkat(at, name, 0) == 0 || errno == ENOENT || depth > 16) return;
  const int fd = openat(at, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  for (int pass = 0; pass < 100; ++pass) {
    alignas(8) char buf[2048];
    lseek(fd, 0, SEEK_SET);
    ssize_t n = 0;
    while ((n = getdents64(fd, buf, sizeof(buf))) > 0) {
      for (ssize_t off = 0; off < n;) {
        const auto* d = reinterpret_cast<const struct dirent64*>(buf + off);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
        off += d->d_reclen;
        if (std::strcmp(d->d_name, ".") != 0 && std::strcmp(d->d_name, "..") != 0) remove_tree_signal_safe(fd, d->d_name, depth + 1);
      }
    }
    if (unlinkat(at, name, AT_REMOVEDIR) == 0 || errno != ENOTEMPTY) break;
  }
  close(fd);
}

void on_signal(int sig) {
  const int saved_errno = errno;
  for (Slot& s : g_slots) {
    // commit() runs with the signals blocked in its thread: wait (another thread runs this) until
    // its renames are done, at most 10 s.
    for (int i = 0; i < 10000 && s.state.load() == kCommitting; ++i) {
      const timespec ms{0, 1000000};
      nanosleep(&ms, nullptr);
    }
    const int st = s.state.load();
    if (st == kWriting) {
      remove_tree_signal_safe(AT_FDCWD, s.tmp, 0);
      write_err("sabench: interrupted by ");
      write_err(sig == SIGINT ? "SIGINT" : "SIGTERM");
      write_err(": the partial results were removed, --out '");
      write_err(s.dir);
      write_err("' is as it was\n");
    } else if (st == kCommitted && s.old[0] != '\0') {
      remove_tree_signal_safe(AT_FDCWD, s.old, 0);
    }
  }
  // The previous action: by default the process ends by this signal (its parent sees that).
  sigaction(sig, sig == SIGINT ? &g_old_int : &g_old_term, nullptr);
  errno = saved_errno;
  raise(sig);  // pending until this handler returns
}

// Takes a slot for tmp (and the message's dir); installs the handler with the first. -1: none free.
int slot_claim(const std::string& tmp, const std::string& dir) {
  if (tmp.size() >= kPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kClaimed)) continue;
    Slot& s = g_slots[i];
    std::memcpy(s.tmp, tmp.c_str(), tmp.size() + 1);
    const std::size_t nd = std::min(dir.size(), kPath - 1);
    std::memcpy(s.dir, dir.c_str(), nd);
    s.dir[nd] = '\0';
    s.old[0] = '\0';
    const std::lock_guard<std::mutex> lock(g_install_mutex);
    if (g_active++ == 0) {
      struct sigaction sa {};
      sa.sa_handler = on_signal;
      sigemptyset(&sa.sa_mask);
      sigaddset(&sa.sa_mask, SIGINT);
      sigaddset(&sa.sa_mask, SIGTERM);
      // An ignored signal stays ignored (e.g. SIGINT of a background job in a script).
      sigaction(SIGINT, nullptr, &g_old_int);
      sigaction(SIGTERM, nullptr, &g_old_term);
      g_int_installed = g_old_int.sa_handler != SIG_IGN;
      g_term_installed = g_old_term.sa_handler != SIG_IGN;
      if (g_int_installed) sigaction(SIGINT, &sa, nullptr);
      if (g_term_installed) sigaction(SIGTERM, &sa, nullptr);
    }
    s.state.store(kWriting);
    return i;
  }
  return -1;
}

void slot_release(int i) {
  if (i < 0) return;
  g_slots[i].state.store(kFree);
  const std::lock_guard<std::mutex> lock(g_install_mutex);
  if (--g_active == 0) {
    if (g_int_installed) sigaction(SIGINT, &g_old_int, nullptr);
    if (g_term_installed) sigaction(SIGTERM, &g_old_term, nullptr);
    g_int_installed = g_term_installed = false;
  }
}

// Blocks SIGINT and SIGTERM in this thread for its lifetime (a pending one comes after).
struct SignalsBlocked {
  sigset_t old{};
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, &old);
  }
  ~SignalsBlocked() { pthread_sigmask(SIG_SETMASK, &old, nullptr); }
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;
};

// Whether pid is a live process. A zombie is not: a child of a killed sweep is reparented, and in
// a container nobody may ever reap it.
bool process_running(int pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto paren = line.rfind(')');  // "pid (comm) S ...": comm may hold spaces
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z';
}

}  // namespace

void output_dir_remove_stale(const std::string& parent, const std::string& name) {
  std::error_code ec;
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(parent, ec)) found.push_back(e.path());
  for (const fs::path& p : found) {
    const std::string f = p.filename().string();  // ".NAME.partial-PID" or ".NAME.old-PID"
    const auto dash = f.rfind('-');
    if (f.size() < 2 || f.front() != '.' || dash == std::string::npos || dash + 1 == f.size()) continue;
    if (f.find_first_not_of("0123456789", dash + 1) != std::string::npos) continue;
    const std::string head = f.substr(0, dash);
    const bool partial = head.size() > 9 && head.compare(head.size() - 8, 8, ".partial") == 0;
    const bool old = head.size() > 5 && head.compare(head.size() - 4, 4, ".old") == 0;
    if (!partial && !old) continue;
    const std::string stem = head.substr(1, head.size() - 1 - (partial ? 8 : 4));
    if (!name.empty() && stem != name) continue;
    const int pid = std::atoi(f.c_str() + dash + 1);
    if (pid <= 0 || pid == getpid() || process_running(pid)) continue;
    if (old && !fs::exists(p.parent_path() / stem, ec)) {
      fs::rename(p, p.parent_path() / stem, ec);  // the old results, as they were
      if (!ec) continue;
    }
    fs::remove_all(p, ec);
  }
}

OutputDir::OutputDir(std::string dir) : dir_(std::move(dir)) {
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  const fs::path p = fs::absolute(dir_);
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw RuntimeError("--out '" + dir_ + "': cannot create directory: " + ec.message());
  if (fs::exists(p) && !fs::is_directory(p))
    throw RuntimeError("--out '" + dir_ + "': exists and is not a directory");
  output_dir_remove_stale(p.parent_path().string(), p.filename().string());
  tmp_ = hidden_sibling(p, ".partial-").string();
  fs::remove_all(tmp_, ec);
  slot_ = slot_claim(tmp_, dir_);  // before the directory exists: a signal then finds nothing to remove
  if (!fs::create_directory(tmp_, ec) || ec) {
    slot_release(slot_);
    throw RuntimeError("--out '" + dir_ + "': cannot create directory: " + (ec ? ec.message() : "unknown error"));
  }
}

OutputDir::~OutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
  slot_release(slot_);
}

std::string OutputDir::file(const std::string& name) const { return (fs::path(tmp_) / name).string(); }

void OutputDir::commit() {
  const fs::path p = fs::absolute(dir_);
  std::error_code ec;
  fs::path old;
  {
    // The two renames are not interrupted by SIGINT/SIGTERM in this thread; a handler running in
    // another thread waits for them (kCommitting).
    const SignalsBlocked blocked;
    Slot* s = slot_ >= 0 ? &g_slots[slot_] : nullptr;
    if (fs::exists(p)) old = hidden_sibling(p, ".old-");
    if (s && old.string().size() < kPath) std::memcpy(s->old, old.c_str(), old.string().size() + 1);
    if (s) s->state.store(kCommitting);
    if (!old.empty()) fs::rename(p, old, ec);
    if (ec) {
      if (s) s->state.store(kWriting);
      throw RuntimeError("--out '" + dir_ + "': cannot replace the old results: " + ec.message());
    }
    fs::rename(tmp_, p, ec);
    if (ec) {
      if (!old.empty()) fs::rename(old, p);  // put the old results back
      if (s) s->state.store(kWriting);
      throw RuntimeError("--out '" + dir_ + "': cannot move the results into place: " + ec.message());
    }
    committed_ = true;
    if (s) s->state.store(kCommitted);
  }
  if (!old.empty()) fs::remove_all(old, ec);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw RuntimeError("cannot write '" + path + "'");
}

}  // namespace sa

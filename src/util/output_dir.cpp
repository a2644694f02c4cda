#include "util/output_dir.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>  // renameat2
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "util/config.hpp"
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

// --- SIGINT/SIGTERM/SIGHUP: remove the temporary directories of the OutputDirs alive ---
// The handler may interrupt any code (malloc included) and run while another thread writes into
// the directory, so it reads a fixed table and uses only async-signal-safe calls.

constexpr int kSlots = 16;           // OutputDirs alive at once (threads of the tests); more: no cleanup
constexpr std::size_t kPath = 4096;  // PATH_MAX; a longer path is not registered

enum SlotState : int { kFree, kClaimed, kWriting, kCommitting, kCommitted };

struct Slot {
  std::atomic<int> state{kFree};
  char tmp[kPath];    // the temporary directory (while kWriting)
  char old[kPath];    // the old results set aside by commit ("" if none; while kCommitted)
  char shown[kPath];  // "--out 'DIR'" as given, for the message
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

// The handler takes kStopSignals: SIGINT, SIGTERM, SIGHUP, and the others whose default action ends
// the process (SIGQUIT, SIGUSR1 ...: they left the partial directory, without a word); each only
// while it has that default. An ignored signal stays ignored (SIGINT of a background job in a
// script, SIGHUP under nohup), and a program's own handler stays its own: Python's SIGINT raises
// KeyboardInterrupt and the run goes on, so removing its directory under it made the run fail writing.

std::mutex g_install_mutex;  // guards g_active and the saved actions (never taken by the handler)
int g_active = 0;
struct sigaction g_old[kNumStopSignals] {};
bool g_installed[kNumStopSignals] = {};

int signal_slot(int sig) {
  for (int k = 0; k < kNumStopSignals; ++k)
    if (kStopSignals[k] == sig) return k;
  return 0;
}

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
        const auto* d =
            reinterpret_cast<const struct dirent64*>(buf + off);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
        off += d->d_reclen;
        if (std::strcmp(d->d_name, ".") != 0 && std::strcmp(d->d_name, "..") != 0)
          remove_tree_signal_safe(fd, d->d_name, depth + 1);
      }
    }
    if (unlinkat(at, name, AT_REMOVEDIR) == 0 || errno != ENOTEMPTY) break;
  }
  close(fd);
}

void on_signal(int sig) {
  const int saved_errno = errno;
  // One line for every output alive: "sabench: interrupted by SIG: CLAUSE; CLAUSE".
  bool said = false;
  const auto clause = [&](const char* a, const char* b, const char* c) {
    if (said) {
      write_err("; ");
    } else {
      write_err("sabench: interrupted by ");
      write_err(signal_name(sig));
      write_err(": ");
    }
    said = true;
    write_err(a);
    write_err(b);
    write_err(c);
  };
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
      clause("the partial results were removed, ", s.shown, " is as it was");
    } else if (st == kCommitted) {
      // Complete and in place: said, so that nobody is left with new results and no word of them.
      // What is left beside it goes: the old results, an OutputFile's emptied hidden directory.
      if (s.old[0] != '\0') remove_tree_signal_safe(AT_FDCWD, s.old, 0);
      remove_tree_signal_safe(AT_FDCWD, s.tmp, 0);
      clause("", s.shown, " was complete and is in place");
    }
  }
  if (said) write_err("\n");
  // The previous action: by default the process ends by this signal (its parent sees that).
  sigaction(sig, &g_old[signal_slot(sig)], nullptr);
  errno = saved_errno;
  raise(sig);  // pending until this handler returns
}

// Takes a slot for tmp (and the message's option and path); installs the handler with the first.
// -1: none free.
int slot_claim(const std::string& tmp, const std::string& shown) {
  if (tmp.size() >= kPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kClaimed)) continue;
    Slot& s = g_slots[i];
    std::memcpy(s.tmp, tmp.c_str(), tmp.size() + 1);
    const std::size_t nd = std::min(shown.size(), kPath - 1);
    std::memcpy(s.shown, shown.c_str(), nd);
    s.shown[nd] = '\0';
    s.old[0] = '\0';
    const std::lock_guard<std::mutex> lock(g_install_mutex);
    if (g_active++ == 0) {
      struct sigaction sa {};
      sa.sa_handler = on_signal;
      sigemptyset(&sa.sa_mask);
      for (int sig : kStopSignals) sigaddset(&sa.sa_mask, sig);
      // Only at the default action (above, kStopSignals).
      for (int k = 0; k < kNumStopSignals; ++k) {
        sigaction(kStopSignals[k], nullptr, &g_old[k]);
        g_installed[k] = (g_old[k].sa_flags & SA_SIGINFO) == 0 && g_old[k].sa_handler == SIG_DFL;
        if (g_installed[k]) sigaction(kStopSignals[k], &sa, nullptr);
      }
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
    for (int k = 0; k < kNumStopSignals; ++k) {
      if (g_installed[k]) sigaction(kStopSignals[k], &g_old[k], nullptr);
      g_installed[k] = false;
    }
  }
}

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

SignalsBlocked::SignalsBlocked() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : kStopSignals) sigaddset(&set, sig);
  pthread_sigmask(SIG_BLOCK, &set, &old_);
}

SignalsBlocked::~SignalsBlocked() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGALRM: return "SIGALRM";
    case SIGXCPU: return "SIGXCPU";
    default: return "a signal";
  }
}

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
    const auto ends = [&](const char* tag, std::size_t n) {
      return head.size() > n + 1 && head.compare(head.size() - n, n, tag) == 0;
    };
    const bool partial = ends(".partial", 8), old = ends(".old", 4), tmp = ends(".tmp", 4);  // tmp: write_text_atomic's
    if (!partial && !old && !tmp) continue;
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

namespace {

std::string kind_of(const fs::file_status& st) {
  switch (st.type()) {
    case fs::file_type::not_found: return "nothing";
    case fs::file_type::regular: return "a regular file";
    case fs::file_type::directory: return "a directory";
    case fs::file_type::symlink: return "a symbolic link";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    default: return "a file of unknown type";
  }
}

// The path made absolute, without trailing "/" and "/." ("d/" and "d/." are "d"). Not normalised
// otherwise: "x/.." means what the kernel makes of it (x must exist; a link's parent is not x's).
// A last component ".." is refused: it names a directory by another one inside it.
fs::path normal_path(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) output_path_check(path, "'" + path + "'");  // the working directory is gone: says so
  while (p != p.root_path() && (p.filename().empty() || p.filename() == ".")) p = p.parent_path();
  if (p.filename() == "..") throw InputError("--out '" + path + "': give the directory by its name, not by '..'");
  return p;
}

// The status of p (of the link itself unless follow); RuntimeError naming `what` when it cannot be
// read for another reason than p missing.
fs::file_status status_of(const fs::path& p, bool follow, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = follow ? fs::status(p, ec) : fs::symlink_status(p, ec);
  if (ec == std::errc::too_many_symbolic_link_levels)  // the path given, not the system, is at fault
    throw InputError(what + ": '" + p.string() + "' is a loop of symbolic links (" + ec.message() + ")");
  if (ec && st.type() != fs::file_type::not_found)
    throw RuntimeError(what + ": cannot read '" + p.string() + "': " + ec.message());
  return st;
}

// Throws InputError if an existing ancestor of p is not a directory (e.g. --out FILE/sub).
void check_ancestors(const fs::path& p, const std::string& what) {
  for (fs::path a = p.parent_path(); !a.empty(); a = a.parent_path()) {
    const fs::file_status st = status_of(a, true, what);
    if (st.type() == fs::file_type::not_found) {
      if (a == a.root_path()) break;
      continue;
    }
    if (st.type() != fs::file_type::directory)
      throw InputError(what + ": '" + a.string() + "' is " + kind_of(st) + ", not a directory");
    break;
  }
}

// The paths listed in dir's manifest (relative, directories ending in "/"), or false if it has
// none with the right header.
constexpr const char* kManifestHeader =
    "# sabench result directory: the names below are what sabench wrote here; the next run into this "
    "directory replaces it as a whole";

// Only a regular file is opened: a FIFO in its place would block the check forever.
bool regular_file(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() == fs::file_type::regular;
}

bool manifest_names(const fs::path& dir, std::vector<std::string>& names) {
  if (!regular_file(dir / kOutputManifest)) return false;
  std::ifstream in(dir / kOutputManifest);
  std::string line;
  if (!in || !std::getline(in, line) || line != kManifestHeader) return false;
  while (std::getline(in, line))
    if (!line.empty()) names.push_back(line);
  return true;
}

// Before the manifest: a single run's result as sabench wrote them (its metrics.json names the
// experiment).
bool legacy_result(const fs::path& dir) {
  if (!regular_file(dir / "metrics.json")) return false;
  std::ifstream in(dir / "metrics.json");
  if (!in) return false;
  const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("experiment") || !j["experiment"].is_string()) return false;
  return !j["experiment"].get<std::string>().empty();
}

// The first entry of dir (a path relative to it) that shows it is not a sabench result; empty if
// it is one, or empty.
std::string foreign_entry(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::string> listed;
  if (manifest_names(dir, listed)) {
    // Every file and directory, at any depth, must be one sabench listed (directories with "/").
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      const fs::file_type t = it->symlink_status(ec).type();
      std::string rel = it->path().lexically_relative(dir).string();
      if (rel == kOutputManifest) continue;
      if (t == fs::file_type::directory) rel += "/";
      const bool ours = (t == fs::file_type::regular || t == fs::file_type::directory) &&
                        std::find(listed.begin(), listed.end(), rel) != listed.end();
      if (!ours) return rel;
    }
  } else {
    const bool legacy = legacy_result(dir);
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string ext = e.path().extension().string();
      const bool regular = e.symlink_status(ec).type() == fs::file_type::regular;
      if (!(legacy && regular && (ext == ".csv" || ext == ".json" || ext == ".png")))
        return e.path().filename().string();
    }
  }
  if (ec) return "(unreadable: " + ec.message() + ")";
  return "";
}

}  // namespace

std::string path_kind(const std::string& path, bool follow) {
  std::error_code ec;
  return kind_of(follow ? fs::status(path, ec) : fs::symlink_status(path, ec));
}

bool path_names_descriptor(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  for (int hop = 0; hop < 40 && !ec; ++hop) {  // 40: the system's own limit of links followed
    const std::string s = p.lexically_normal().string();
    if (s.rfind("/proc/", 0) == 0 || s.rfind("/dev/fd/", 0) == 0) return true;
    if (!fs::is_symlink(p, ec)) return false;
    const fs::path to = fs::read_symlink(p, ec);
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  return false;
}

void output_path_check(const std::string& path, const std::string& what, bool sibling) {
  if (path.find_first_not_of(" \t") == std::string::npos)
    throw InputError(what + ": the path is only blanks: expected a path (a name of spaces is easily mistaken)");
  for (const char c : path)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw InputError(what + ": the path holds the control character " + text_cut(std::string(1, c)) +
                       ": expected a path without one");
  if (!valid_utf8(path))
    throw InputError(what + ": the path is not valid UTF-8: expected a UTF-8 path (sabench records it in JSON)");
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  if (ec)  // getcwd fails: the working directory was deleted (a relative path would name nothing)
    throw InputError(what + ": a relative path, and the working directory cannot be found (" + ec.message() +
                     "; was it deleted?): give an absolute path, or change to a directory that exists");
  const std::string too_long = what + ": the path is too long: ";
  if (p.string().size() > kPathMax)
    throw InputError(too_long + std::to_string(p.string().size()) + " characters as an absolute path" +
                     (fs::path(path).is_relative() ? " (with the working directory)" : "") + ": expected at most " +
                     std::to_string(kPathMax) + " (PATH_MAX 4096 less room for the files sabench writes inside)");
  std::string last;
  for (const auto& part : p) {
    last = part.string();
    if (last.size() > kNameMax)
      throw InputError(too_long + "it has a name of " + std::to_string(last.size()) + " characters ('" +
                       last.substr(0, 40) + "...'): a file name has at most " + std::to_string(kNameMax) +
                       " (NAME_MAX)");
  }
  if (sibling && last.size() > kOutputNameMax)
    throw InputError(too_long + "it ends in a name of " + std::to_string(last.size()) +
                     " characters: expected at most " + std::to_string(kOutputNameMax) +
                     " (sabench adds up to 17 for the hidden sibling it writes first)");
}

std::string path_real(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path, ec).lexically_normal();
  while (p != p.root_path() && (p.filename().empty() || p.filename() == ".")) p = p.parent_path();
  return p.string();
}

std::string reference_holding(const std::string& path) {
  std::error_code ec;
  for (fs::path a = path_real(path);; a = a.parent_path()) {
    const fs::path marker = a / kReferenceMarker;
    if (fs::is_regular_file(marker, ec)) {
      std::ifstream in(marker, std::ios::binary);
      std::string head(kReferenceMarkerText.size(), '\0');
      in.read(head.data(), static_cast<std::streamsize>(head.size()));
      if (in && head == kReferenceMarkerText) return a.string();
    }
    if (a == a.root_path() || a.empty()) return "";
  }
}

void output_refuse_reference(const std::string& path, const std::string& what) {
  const std::string ref = reference_holding(path);
  if (!ref.empty())
    throw InputError(what + " is inside the committed reference '" + ref + "' (it holds " + kReferenceMarker +
                     "): nothing is written into it but by sabench compare --update; give another path");
}

namespace {

// The nearest folder above path (its real path) that is(folder) says holds it, or "".
template <class Is>
std::string ancestor_holding(const std::string& path, Is is) {
  for (fs::path a = fs::path(path_real(path)).parent_path(); !a.empty(); a = a.parent_path()) {
    if (is(a)) return a.string();
    if (a == a.root_path()) return "";
  }
  return "";
}

}  // namespace

std::string result_holding(const std::string& path) {
  std::vector<std::string> names;
  return ancestor_holding(path, [&](const fs::path& a) { return manifest_names(a, names) || legacy_result(a); });
}

void output_refuse_result(const std::string& path, const std::string& what) {
  const std::string res = result_holding(path);
  if (!res.empty())
    throw InputError(what + " is inside '" + res +
                     "', an earlier sabench result: another run's results are never changed (the next run into '" +
                     res + "' would refuse what was added); give a path outside it, or inside this run's --out");
}

std::string path_inside(const std::string& dir, const std::string& path) {
  const fs::path d = path_real(dir), p = path_real(path);
  const fs::path rel = p.lexically_relative(d);
  if (rel.empty() || rel == "." || *rel.begin() == "..") return "";
  return rel.string();
}

std::string sweep_holding(const std::string& path) {
  return ancestor_holding(path, [](const fs::path& a) { return regular_file(a / "sweep.json"); });
}

namespace {

// Whether a sweep (or merge) holds the lock of directory dir (harness/sweep_dir.cpp lock_dir).
bool sweep_locked(const std::string& dir) {
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool locked = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  close(fd);
  return locked;
}

}  // namespace

void output_refuse_sweep(const std::string& path, const std::string& what) {
  const std::string sweep = sweep_holding(path);
  if (sweep.empty()) return;
  const char* run = std::getenv(kSweepRunEnv);
  // The run the sweep started into this directory, and what it writes inside its own --out: only a
  // run of this sweep's runs/ while the sweep runs (it holds the directory's lock), so the variable
  // set by hand (or to "/") opens nothing.
  if (run && *run && (path_real(path) == run || !path_inside(run, path).empty()) &&
      fs::path(run).parent_path() == fs::path(sweep) / "runs" && sweep_locked(sweep))
    return;
  throw InputError(what + " is inside the sweep '" + sweep +
                   "': its runs are written by sabench sweep alone (rerun or resume the sweep with its --out '" +
                   sweep + "'); give a path outside it");
}

namespace {

// output_dir_exists without the reference rule (compare --update replaces a reference); `what`
// names the path as the user gave it ("--out 'DIR'", "compare --update: the reference 'DIR'").
bool dir_first_checks(const std::string& dir, bool follow_link, const std::string& what) {
  if (dir.empty()) throw InputError(what + ": expected a directory path");
  output_path_check(dir, what);
  const fs::path p = normal_path(dir);
  if (p == p.root_path()) throw InputError(what + ": the root directory cannot be an output directory");
  check_ancestors(p, what);
  const fs::file_status st = status_of(p, follow_link, what);
  if (st.type() == fs::file_type::not_found) return false;
  if (st.type() != fs::file_type::directory)
    throw InputError(what + " exists and is " + kind_of(st) +
                     ": expected a directory (new, empty, or an earlier sabench result)");
  return true;
}

// A finished result is renamed into place over the old one, which a mount point refuses (EBUSY,
// EXDEV): a run into a tmpfs or bind mount's root ran the whole job and then lost it, exit 1.
void refuse_mount_point(const fs::path& p, const std::string& what) {
  struct statx sx {};
  if (statx(AT_FDCWD, p.c_str(), AT_SYMLINK_NOFOLLOW, 0, &sx) != 0) return;
  bool root = false;
  if (sx.stx_attributes_mask & STATX_ATTR_MOUNT_ROOT) {
    root = (sx.stx_attributes & STATX_ATTR_MOUNT_ROOT) != 0;
  } else {  // an older kernel: another device than the parent's (a bind mount is not seen)
    struct stat self {};
    struct stat parent {};
    root = stat(p.c_str(), &self) == 0 && stat(p.parent_path().c_str(), &parent) == 0 && self.st_dev != parent.st_dev;
  }
  if (root)
    throw InputError(what + " is a mount point: sabench puts a finished result in place by renaming it over the " +
                     "old one, which a mount point refuses; give a path inside it");
}

// Whether this process may remove or rename another user's entry in a sticky directory (CAP_FOWNER).
bool may_override_sticky() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("CapEff:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> 3) & 1;  // CAP_FOWNER = 3
  return geteuid() == 0;
}

// In a directory with the sticky bit (/tmp) only the owner of an entry or of the directory may
// rename it: another user's result was run into and then "cannot replace the old results:
// Operation not permitted", the work lost.
void refuse_sticky_other(const fs::path& p, const std::string& what) {
  struct stat self {};
  struct stat parent {};
  if (lstat(p.c_str(), &self) != 0 || stat(p.parent_path().c_str(), &parent) != 0) return;
  if (!(parent.st_mode & S_ISVTX) || self.st_uid == geteuid() || parent.st_uid == geteuid() || may_override_sticky())
    return;
  throw InputError(what + " belongs to another user (uid " + std::to_string(self.st_uid) + ") in '" +
                   p.parent_path().string() +
                   "', a directory with the sticky bit: only its owner may replace it; give another path");
}

// An existing output sabench could not put its finished result over: refused before the run.
void refuse_unreplaceable(const fs::path& p, const std::string& what) {
  refuse_mount_point(p, what);
  refuse_sticky_other(p, what);
}

}  // namespace

bool output_dir_exists(const std::string& dir, bool follow_link) {
  const std::string what = "--out '" + dir + "'";
  if (!dir.empty()) {
    output_path_check(dir, what);
    output_refuse_reference(dir, what);
    output_refuse_result(dir, what);
    output_refuse_sweep(dir, what);
  }
  return dir_first_checks(dir, follow_link, what);
}

void output_dir_check(const std::string& dir, OutputKind kind) {
  if (kind == OutputKind::Reference) {
    // The reference itself, never a directory inside another one or a directory of the user's.
    const std::string what = "compare --update: the reference '" + dir + "'";
    if (!dir_first_checks(dir, /*follow_link=*/false, what)) {
      output_refuse_reference(dir, what);
      return;
    }
    refuse_unreplaceable(normal_path(dir), what);
    const std::string ref = reference_holding(dir);
    std::error_code ec;
    if (ref.empty() && fs::is_empty(normal_path(dir), ec)) return;
    if (ref != path_real(dir))
      throw InputError(what +
                       (ref.empty() ? std::string(" is not empty and is not a reference written by sabench (no ") +
                                          kReferenceMarker + " file)"
                                    : " is inside the committed reference '" + ref + "'") +
                       ": nothing was changed");
    return;
  }
  const std::string what = "--out '" + dir + "'";
  if (!output_dir_exists(dir, /*follow_link=*/false)) return;
  const fs::path p = normal_path(dir);
  refuse_unreplaceable(p, what);
  const std::string f = foreign_entry(p);
  if (!f.empty())
    throw InputError(what + " is not empty and is not a sabench result (it holds '" + f +
                     "'): sabench replaces only a directory it wrote; give a new or empty directory");
}

bool file_has_format(const std::string& path, const FileFormat& f) {
  std::ifstream in(path, std::ios::binary);
  std::string head(f.offset + f.magic.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in && head.compare(f.offset, f.magic.size(), f.magic) == 0;
}

void output_file_check(const std::string& path, const FileFormat& f, const std::string& option) {
  const std::string what = option + " '" + path + "'";
  if (path.empty()) throw InputError(option + " '': expected a file path");
  if (path.back() == '/') throw InputError(what + ": ends in '/', which names a directory: expected a file path");
  output_path_check(path, what);
  const fs::path p = normal_path(path);
  output_refuse_reference(path, what);
  output_refuse_result(path, what);
  output_refuse_sweep(path, what);
  check_ancestors(p, what);
  const fs::file_status st = status_of(p, false, what);
  if (st.type() != fs::file_type::not_found && st.type() != fs::file_type::regular)
    throw InputError(what + " exists and is " + kind_of(st) + ": sabench replaces only a regular file it wrote");
  if (p.extension() != f.ext)
    throw InputError(what + ": expected a file name ending in " + std::string(f.ext) +
                     (p.filename() == f.ext ? " after a name (alone it is a hidden file's whole name)" : "") +
                     " (sabench writes " + f.name + " there)");
  if (st.type() == fs::file_type::not_found) return;
  refuse_unreplaceable(p, what);
  if (!file_has_format(p.string(), f))
    throw InputError(what + " exists and is not a file sabench wrote (not " + f.name + "): give another path");
}

std::vector<std::string> output_parents_make(const std::string& path, const std::string& option) {
  const std::string what = option + " '" + path + "'";
  const fs::path parent = normal_path(path).parent_path();
  std::vector<std::string> made;
  for (fs::path a = parent; status_of(a, true, what).type() == fs::file_type::not_found; a = a.parent_path())
    made.push_back(a.string());
  // One at a time, shallowest first: libstdc++'s create_directories gives up ("File name too long")
  // past 1000 missing levels, which the system takes.
  std::error_code ec;
  for (auto d = made.rbegin(); d != made.rend() && !ec; ++d) fs::create_directory(*d, ec);
  if (ec) {
    output_parents_remove(made);
    throw RuntimeError(what + ": cannot create directory: " + ec.message());
  }
  return made;
}

void output_parents_remove(const std::vector<std::string>& made) {
  std::error_code ec;
  for (const auto& d : made) fs::remove(d, ec);  // deepest first; only while empty
}

namespace {

// The partial directories this process writes: two writers of one path in one process (two threads'
// sabench.run with one out) had one .NAME.partial-PID, the second removing the first's in use.
std::mutex g_partials_mutex;
std::set<std::string> g_partials;

// The hidden .NAME.partial-PID sibling of path that an OutputDir or OutputFile writes into: the
// missing parents made (into made), stale partials of earlier runs removed, the signal handler's
// slot claimed before the directory exists (a signal then finds nothing to remove). Throws
// RuntimeError "OPTION 'PATH': FAILED: ..." with everything undone.
std::string partial_make(const std::string& path, const std::string& option, const std::string& failed,
                         std::vector<std::string>& made, int& slot) {
  const std::string what = option + " '" + path + "'";
  made = output_parents_make(path, option);
  // In the parent's real directory, where the commit renames it too: a symbolic link in the path
  // changed while the run went on sent its later writes elsewhere (exit 1, the partial left behind).
  std::error_code real_ec;
  const fs::path given = normal_path(path), real = fs::canonical(given.parent_path(), real_ec);
  const fs::path p = real_ec ? given : real / given.filename();
  output_dir_remove_stale(p.parent_path().string(), p.filename().string());
  std::string dir = hidden_sibling(p, ".partial-").string();
  if (const std::lock_guard<std::mutex> lock(g_partials_mutex); !g_partials.insert(dir).second) {
    output_parents_remove(made);
    throw InputError(what +
                     " is being written by another run of this process (another thread): give each run its "
                     "own path");
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  slot = slot_claim(dir, what);
  if (!fs::create_directory(dir, ec) || ec) {
    slot_release(slot);
    {
      const std::lock_guard<std::mutex> lock(g_partials_mutex);
      g_partials.erase(dir);
    }
    output_parents_remove(made);
    throw RuntimeError(what + ": " + failed + ": " + (ec ? ec.message() : "unknown error"));
  }
  return dir;
}

// The end of a partial_make directory: removed with the parents it made unless committed.
void partial_drop(const std::string& dir, const std::vector<std::string>& made, bool committed, int slot) {
  if (!committed) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    output_parents_remove(made);
  }
  slot_release(slot);
  const std::lock_guard<std::mutex> lock(g_partials_mutex);
  g_partials.erase(dir);
}

}  // namespace

namespace {

// What partial_make failed to make for a directory output: an existing one is replaced by a hidden
// sibling, so its parent must be writable (said "cannot create directory" of a directory that exists).
std::string dir_failed(const std::string& dir) {
  std::error_code ec;
  return fs::symlink_status(normal_path(dir), ec).type() == fs::file_type::not_found
             ? "cannot create directory"
             : "cannot create the hidden directory beside it that replaces it when complete";
}

}  // namespace

void output_writable_check(const std::string& path, const std::string& option, bool file) {
  std::vector<std::string> made;
  int slot = -1;
  const std::string dir =
      partial_make(path, option, file ? "cannot create a file beside it" : dir_failed(path), made, slot);
  partial_drop(dir, made, /*committed=*/false, slot);
}

namespace {

// rename(from, to) where `to` was not there: EEXIST if one was made since the caller looked (two
// sabench writing one new path), else 0 or the errno. A file system without RENAME_NOREPLACE
// (EINVAL) takes a plain rename.
int rename_new(const fs::path& from, const fs::path& to) {
  if (renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return 0;
  if (errno != EINVAL) return errno == ENOTEMPTY ? EEXIST : errno;
  return std::rename(from.c_str(), to.c_str()) == 0 ? 0 : errno;
}

}  // namespace

OutputDir::OutputDir(std::string dir, OutputKind kind) : dir_(std::move(dir)), kind_(kind) {
  output_dir_check(dir_, kind_);
  std::error_code ec;
  existed_ = fs::symlink_status(normal_path(dir_), ec).type() != fs::file_type::not_found;
  tmp_ = partial_make(dir_, kind_ == OutputKind::Reference ? "the reference" : "--out", dir_failed(dir_), made_, slot_);
}

OutputDir::~OutputDir() { partial_drop(tmp_, made_, committed_, slot_); }

std::string OutputDir::file(const std::string& name) const { return (fs::path(tmp_) / name).string(); }

void OutputDir::commit() {
  const fs::path p = fs::path(tmp_).parent_path() / normal_path(dir_).filename();  // beside tmp_ (partial_make)
  std::error_code ec;
  if (kind_ == OutputKind::Run) {
    std::string manifest = std::string(kManifestHeader) + "\n";
    std::vector<std::string> names;
    for (auto it = fs::recursive_directory_iterator(tmp_, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      names.push_back(it->path().lexically_relative(tmp_).string() + (it->is_directory(ec) ? "/" : ""));
    std::sort(names.begin(), names.end());
    for (const auto& n : names) manifest += n + "\n";
    write_text(file(kOutputManifest), manifest);
  }
  // Checked again: something may have appeared in dir while the run went on.
  try {
    output_dir_check(p.string(), kind_);
  } catch (const InputError& e) {
    throw RuntimeError(std::string(e.what()) + " (it changed while the run went on; nothing was replaced)");
  }
  // Named as the user gave it (compare has no --out: its reference is "the reference").
  const std::string what = (kind_ == OutputKind::Reference ? "the reference '" : "--out '") + dir_ + "'";
  const std::string appeared =
      what +
      " appeared while this ran (another sabench made it meanwhile?): it was not replaced; this output is dropped";
  fs::path old;
  {
    // The two renames are not interrupted by SIGINT/SIGTERM/SIGHUP in this thread; a handler
    // running in another thread waits for them (kCommitting).
    const SignalsBlocked blocked;
    Slot* s = slot_ >= 0 ? &g_slots[slot_] : nullptr;
    // Where dir was not there at the start, one made meanwhile by another sabench (two first
    // compare --update, two runs into one new --out) is the other's: rename_new refuses it below.
    if (existed_ && status_of(p, false, what).type() != fs::file_type::not_found) old = hidden_sibling(p, ".old-");
    if (s && old.string().size() < kPath) std::memcpy(s->old, old.c_str(), old.string().size() + 1);
    if (s) s->state.store(kCommitting);
    ec.clear();
    if (!old.empty()) fs::rename(p, old, ec);
    if (ec) {
      if (s) s->state.store(kWriting);
      throw RuntimeError(what + ": cannot replace the old results: " + ec.message() + "; it is as it was");
    }
    if (old.empty()) {
      if (const int err = rename_new(tmp_, p); err == EEXIST) {
        if (s) s->state.store(kWriting);
        throw RuntimeError(appeared);
      } else if (err) {
        ec = std::error_code(err, std::generic_category());
      }
    } else {
      fs::rename(tmp_, p, ec);
    }
    if (ec) {
      if (!old.empty()) fs::rename(old, p);  // put the old results back
      if (s) s->state.store(kWriting);
      throw RuntimeError(what + ": cannot move the results into place: " + ec.message() + "; it is as it was");
    }
    committed_ = true;
    if (s) s->state.store(kCommitted);
  }
  if (!old.empty()) fs::remove_all(old, ec);
}

OutputFile::OutputFile(std::string path, const FileFormat& f, std::string option)
    : path_(std::move(path)), option_(std::move(option)), format_(f) {
  output_file_check(path_, format_, option_);
  std::error_code ec;
  existed_ = fs::symlink_status(normal_path(path_), ec).type() != fs::file_type::not_found;
  dir_ = partial_make(path_, option_, "cannot create a file beside it", made_, slot_);
  tmp_ = (fs::path(dir_) / normal_path(path_).filename()).string();
}

OutputFile::~OutputFile() { partial_drop(dir_, made_, committed_, slot_); }

void OutputFile::commit() {
  const fs::path p = fs::path(dir_).parent_path() / normal_path(path_).filename();  // beside dir_ (partial_make)
  try {
    output_file_check(p.string(), format_, option_);
  } catch (const InputError& e) {
    throw RuntimeError(std::string(e.what()) + " (it changed while the run went on; nothing was replaced)");
  }
  std::error_code ec;
  {
    const SignalsBlocked blocked;  // the rename and the state change are not interrupted
    if (existed_) fs::rename(tmp_, p, ec);
    else ec = std::error_code(rename_new(tmp_, p), std::generic_category());
    if (ec == std::errc::file_exists)
      throw RuntimeError(option_ + " '" + path_ + "' appeared while this ran (another sabench made it meanwhile?): " +
                         "it was not replaced; this file is dropped");
    if (ec) throw RuntimeError(option_ + " '" + path_ + "': cannot move the file into place: " + ec.message());
    committed_ = true;
    if (slot_ >= 0) g_slots[slot_].state.store(kCommitted);  // nothing left to remove
  }
  fs::remove_all(dir_, ec);
}

std::string output_paths_shown(const std::string& text) {
  static constexpr std::string_view kTag = ".partial-";
  std::string shown;
  std::size_t i = 0;
  for (std::size_t p = text.find(kTag); p != std::string::npos; p = text.find(kTag, p + kTag.size())) {
    const std::size_t slash = text.rfind('/', p), digits = p + kTag.size();
    std::size_t end = digits;
    while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
    if (slash == std::string::npos || slash < i || slash + 2 > p || text[slash + 1] != '.' || end == digits) continue;
    const std::string name = text.substr(slash + 2, p - slash - 2);  // .NAME.partial-PID
    shown.append(text, i, slash + 1 - i).append(name);
    i = end;
    if (text.compare(i, name.size() + 1, "/" + name) == 0) i += name.size() + 1;  // OutputFile's NAME inside
  }
  return shown.append(text, i);
}

void write_text(const std::string& path, const std::string& text) {
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    // errno says why where the system set it (ENOSPC, EFBIG, EISDIR...); else no reason is made up.
    const int err = errno;
    throw RuntimeError("cannot write '" + path + "'" + (err ? std::string(": ") + std::strerror(err) : std::string()));
  }
}

namespace {

// One regular file's bytes, by read and write: errno is the system's reason at each step.
void file_copy(const std::string& from, const std::string& to) {
  const auto fail = [&](int err) {
    throw RuntimeError("cannot copy '" + from + "' to '" + to + "': " + std::strerror(err));
  };
  const int in = ::open(from.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);  // never blocks on a FIFO put there since
  if (in < 0) fail(errno);
  const int out = ::open(to.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (out < 0) {
    const int err = errno;
    ::close(in);
    fail(err);
  }
  char buf[1 << 16];
  int err = 0;
  for (;;) {
    const ssize_t n = ::read(in, buf, sizeof(buf));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : 0;
      break;
    }
    for (ssize_t done = 0; done < n && !err;) {
      const ssize_t w = ::write(out, buf + done, static_cast<std::size_t>(n - done));
      if (w >= 0) done += w;
      else if (errno != EINTR) err = errno;
    }
    if (err) break;
  }
  ::close(in);
  if (::close(out) != 0 && !err) err = errno;  // a network file system reports a full disk here
  if (err) fail(err);
}

}  // namespace

void tree_copy(const std::string& from, const std::string& to) {
  const auto fail = [&](const std::string& why) {
    throw RuntimeError("cannot copy '" + from + "' to '" + to + "': " + why);
  };
  const auto copy_one = [&](const fs::path& src, const fs::path& dst, fs::file_type type) {
    std::error_code ec;
    if (type == fs::file_type::directory) fs::create_directory(dst, ec);
    else if (type == fs::file_type::regular) file_copy(src.string(), dst.string());
    else if (type == fs::file_type::symlink) fs::copy_symlink(src, dst, ec);
    else
      fail("'" + src.string() + "' is " + path_kind(src.string()) + ": expected files, directories and symbolic links");
    if (ec) fail(ec.message());
  };
  std::error_code ec;
  const fs::file_type top = fs::status(from, ec).type();  // from itself as what it names
  copy_one(from, to, top);
  if (top != fs::file_type::directory) return;
  for (auto it = fs::recursive_directory_iterator(from, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    copy_one(it->path(), fs::path(to) / it->path().lexically_relative(from), it->symlink_status(ec).type());
  if (ec) fail(ec.message());
}

}  // namespace sa

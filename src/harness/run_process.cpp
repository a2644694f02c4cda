#include "harness/run_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::string self_exe() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeError("cannot find the sabench executable (/proc/self/exe): " + ec.message());
  std::string path = p.string();
  const std::string deleted = " (deleted)";  // rebuilt while running: the new file has the same name
  if (path.size() > deleted.size() && path.compare(path.size() - deleted.size(), deleted.size(), deleted) == 0)
    path.resize(path.size() - deleted.size());
  return path;
}

namespace {

// Forks this executable with argv, stdout and stderr into out_fd, in its own process group (so a
// terminal's Ctrl-C reaches only the sweep, which then stops its children), dying with the parent.
pid_t spawn(const std::vector<std::string>& argv, int out_fd, const std::string& sweep_run = "") {
  // Everything the child needs is prepared before fork: after it, in a threaded parent, only
  // async-signal-safe calls are allowed until exec.
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The parent's environment, its kSweepRunEnv replaced by this child's run directory (or none).
  const std::string key = std::string(kSweepRunEnv) + "=";
  std::vector<std::string> env_text;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, key.c_str(), key.size()) != 0) env_text.emplace_back(*e);
  if (!sweep_run.empty()) env_text.push_back(key + path_real(sweep_run));
  std::vector<char*> env;
  env.reserve(env_text.size() + 1);
  for (auto& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw RuntimeError(std::string("cannot start a run (fork): ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    dup2(out_fd, 1);
    dup2(out_fd, 2);
    // The parent's own image, even if the file was rebuilt (replaced) while the sweep ran.
    execve("/proc/self/exe", args.data(), env.data());
    static const char msg[] = "sabench: error: cannot start the run: exec /proc/self/exe failed\n";
    if (write(2, msg, sizeof(msg) - 1) < 0) _exit(127);
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent, so child_stop works even before the child ran
  return pid;
}

}  // namespace

pid_t child_start(const std::vector<std::string>& argv, const std::string& log_path, const std::string& sweep_run) {
  // A new file, never the old one truncated: a log there may be a hard link of a user's copy
  // (cp -al, rsync --link-dest), which a resume wrote through.
  if (unlink(log_path.c_str()) != 0 && errno != ENOENT)
    throw RuntimeError("cannot write '" + log_path + "': " + std::strerror(errno));
  const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (log < 0) throw RuntimeError("cannot write '" + log_path + "': " + std::strerror(errno));
  try {
    const pid_t pid = spawn(argv, log, sweep_run);
    close(log);
    return pid;
  } catch (...) {
    close(log);
    throw;
  }
}

ChildOutput child_run(const std::vector<std::string>& argv) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw RuntimeError(std::string("cannot start a run (pipe): ") + std::strerror(errno));
  const double started = now_s();
  pid_t pid = -1;
  try {
    pid = spawn(argv, fds[1]);
  } catch (...) {
    close(fds[0]);
    close(fds[1]);
    throw;
  }
  close(fds[1]);
  ChildOutput out;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof(buf));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    if (out.output.size() < (1u << 20)) out.output.append(buf, static_cast<std::size_t>(n));  // keep 1 MiB
  }
  close(fds[0]);
  out.exit = child_wait(pid, started);
  return out;
}

ChildExit child_wait(pid_t pid, double started_s) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) break;
  }
  ChildExit e;
  e.wall_s = now_s() - started_s;
  if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  return e;
}

void child_stop(pid_t pid) {
  if (pid > 0) kill(-pid, SIGTERM);
}

}  // namespace sa

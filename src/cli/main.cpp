// sabench: headless benchmark harness for shared autonomy. One subcommand per job; the exit codes
// are those of util/error.hpp (0 ok, 1 runtime failure, 2 bad usage or input).
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <streambuf>

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <mujoco/mujoco.h>

#include "cli/common.hpp"
#include "util/build_info.hpp"
#include "util/error.hpp"
#include "util/keys.hpp"
#include "util/output_dir.hpp"

namespace {

// MuJoCo reports errors through a callback that exits by default; turn them into exceptions so
// the caller can name the input that caused them.
void mujoco_error(const char* msg) { throw sa::RuntimeError(std::string("MuJoCo: ") + msg); }
// The longest error line printed: every message names its key or file within it; this only keeps a
// message that echoes a huge input readable.
constexpr std::size_t kErrorMax = 2000;
// An error's text as printed: hidden partial paths as the user's (util/output_dir.hpp), then cut in
// the middle: the end says what went wrong (after a long path, "cannot create directory: ...").
std::string shown(const char* what) {
  const std::string s = sa::output_paths_shown(what);
  if (s.size() <= kErrorMax) return sa::text_cut(s, kErrorMax);
  constexpr std::size_t kTail = 300;
  return sa::text_cut(s.substr(0, kErrorMax - kTail), kErrorMax) + " ... (" + std::to_string(s.size()) +
         " characters in all) ... " + sa::text_cut(s.substr(s.size() - kTail), kTail);
}

void mujoco_warning(const char* msg) { std::fprintf(stderr, "sabench: MuJoCo warning: %s\n", msg); }

// std::cout's buffer: fd 1 in blocks (lines on a terminal), keeping the reason (errno) of the first
// write that failed. std::cout keeps only that one failed: a trial line flushed mid-run under
// `>&-` or `> /dev/full` lost its "Bad file descriptor" by the time main said so.
class StdoutBuf final : public std::streambuf {
 public:
  StdoutBuf() : old_(std::cout.rdbuf(this)), lines_(isatty(STDOUT_FILENO) == 1) { setp(buf_, buf_ + sizeof(buf_)); }
  ~StdoutBuf() override {
    drain();
    std::cout.rdbuf(old_);  // exit's flush of std::cout comes after this object
  }
  StdoutBuf(const StdoutBuf&) = delete;
  StdoutBuf& operator=(const StdoutBuf&) = delete;
  bool failed() const { return failed_; }
  int error() const { return error_; }  // 0: no reason given (a write of 0 bytes)

 protected:
  int_type overflow(int_type c) override {
    if (sync() != 0) return traits_type::eof();
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
    return lines_ && c == '\n' ? (sync() == 0 ? c : traits_type::eof()) : c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const std::streamsize put = std::streambuf::xsputn(s, n);
    if (lines_ && std::memchr(s, '\n', static_cast<std::size_t>(put)) && sync() != 0) return 0;
    return put;
  }
  int sync() override { return drain(); }

 private:
  // Writes what the buffer holds (not virtual: the destructor calls it).
  int drain() {
    const char* p = pbase();
    auto n = static_cast<std::size_t>(pptr() - pbase());
    setp(buf_, buf_ + sizeof(buf_));
    while (n > 0 && !failed_) {
      const ssize_t w = write(STDOUT_FILENO, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        failed_ = true;
        error_ = w < 0 ? errno : 0;
        break;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return failed_ ? -1 : 0;
  }

  char buf_[4096];
  std::streambuf* old_;
  bool lines_, failed_ = false;
  int error_ = 0;
};

}  // namespace

// A function try block: nothing escapes main (an exception there would end in std::terminate).
int main(int argc, char** argv) try {
  // A standard stream closed by the caller (`>&-`) keeps its number, open for reading only (a write
  // to it fails, EBADF, as it would closed): else the first file sabench opens would get it, and
  // what it prints would go into the results.
  for (int fd = STDIN_FILENO; fd <= STDERR_FILENO; ++fd) {
    if (fcntl(fd, F_GETFD) >= 0 || errno != EBADF) continue;
    const int got = open("/dev/null", O_RDONLY);  // the lowest free number: fd, kept open for good
    if (got != fd) {
      if (got >= 0) close(got);
      break;
    }
  }
  static StdoutBuf out;
  // A reader that went away (`sabench grasp ... | head -1`) is a failed write to stdout, as a
  // closed or full one: exit 1 with the reason, the results kept. SIGPIPE killed the run mid-way
  // and left its hidden partial directory.
  std::signal(SIGPIPE, SIG_IGN);
  // Likewise a file past ulimit -f: the write fails (EFBIG, "File too large"); SIGXFSZ killed the
  // run, its partial directory left.
  std::signal(SIGXFSZ, SIG_IGN);
  // A stack limit too small for sabench's deepest calls (about 96 KiB: rendering) ended in SIGSEGV,
  // its partial output left behind: the soft limit is raised to the floor where the hard one allows.
  constexpr rlim_t kStackMin = 256 * 1024;
  if (rlimit st{}; getrlimit(RLIMIT_STACK, &st) == 0 && st.rlim_cur < kStackMin) {
    const rlim_t cur = st.rlim_cur;
    st.rlim_cur = kStackMin;
    if (st.rlim_max < kStackMin || setrlimit(RLIMIT_STACK, &st) != 0) {
      std::fprintf(stderr,
                   "sabench: error: the stack limit is %llu KiB (ulimit -s): expected at least %llu KiB (rendering "
                   "needs about 100); raise it, e.g. ulimit -s 8192\n",
                   static_cast<unsigned long long>(cur / 1024), static_cast<unsigned long long>(kStackMin / 1024));
      return sa::kExitRuntime;
    }
  }
  mju_user_error = mujoco_error;
  mju_user_warning = mujoco_warning;

  CLI::App app{"sabench: benchmark harness for shared autonomy (Mower et al., RO-MAN 2019)"};
  app.require_subcommand(1);
  app.formatter(sa::help_formatter());
  app.set_version_flag(
      "--version", [] { return sa::version_text(); },
      "Print the version, git revision and library versions, then exit");
  for (const sa::SubcommandDef& d : sa::Registry<sa::SubcommandDef>::all()) d.add(app);

  int code = sa::kExitOk;
  try {
    // `sabench help [SUBCOMMAND]` is `sabench [SUBCOMMAND] --help`, as git and others take it.
    std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] == "help") {
      args.erase(args.begin());
      if (args.size() > 1) throw sa::InputError("help: expected at most one subcommand, got " + sa::join(args, " "));
      args.emplace_back("--help");
    }
    // A mistyped subcommand: named, with the nearest ones (CLI11 would say only that one is required).
    std::vector<std::string> names;
    for (const CLI::App* c : app.get_subcommands({})) names.push_back(c->get_name());
    const std::string first = args.empty() ? "" : args[0];
    if (!first.empty() && first[0] != '-' && std::find(names.begin(), names.end(), first) == names.end())
      throw sa::InputError("'" + first + "' is not a subcommand" + sa::did_you_mean(first, names) +
                           ": expected one of " + sa::join(names));
    // An option before any subcommand: sabench itself has only --help and --version.
    if (!first.empty() && first[0] == '-' && first != "-h" && first != "--help" && first != "--version")
      throw sa::InputError("'" + first + "' is not an option of sabench itself (only --help and --version): " +
                           "expected a subcommand first, one of " + sa::join(names));
    if (args.empty())
      throw sa::InputError("expected a subcommand, one of " + sa::join(names) +
                           " (sabench SUBCOMMAND --help lists its options)");
    app.name(argv[0]);                       // as parse(argc, argv) names it in the usage line
    std::reverse(args.begin(), args.end());  // CLI11 takes them last first
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    // --help and --version print as CLI11 does; a usage error is one line like every other error.
    if (e.get_exit_code() == 0) {
      code = app.exit(e);
    } else if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
      // CLI11 lists the arguments in reverse and an empty one as nothing: in order, each quoted, an
      // unknown option with the nearest ones. After "--" they are sabench's own (recurse).
      const CLI::App* at = &app;
      for (const CLI::App* s : app.get_subcommands()) at = s;
      std::vector<std::string> options;
      for (const CLI::Option* o : at->get_options())
        for (const std::string& l : o->get_lnames()) options.push_back("--" + l);
      std::string args;
      for (const std::string& s : app.remaining(/*recurse=*/true)) {
        args += (args.empty() ? "'" : " '") + s + "'";
        if (s.rfind("--", 0) == 0 && s.size() > 2) args += sa::did_you_mean(s.substr(0, s.find('=')), options);
      }
      std::fprintf(stderr, "sabench: error: %s: not expected: %s (see --help)\n",
                   at == &app ? "sabench" : at->get_name().c_str(), shown(args.c_str()).c_str());
      code = sa::kExitUsage;
    } else if (const auto* m = dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
      // CLI11's "--out: At Most 1 required but received 2", "--config: 1 required TEXT:FILE missing".
      const std::string what = m->what(), name = what.substr(0, what.find(':'));
      const CLI::App* at = &app;
      for (const CLI::App* s : app.get_subcommands()) at = s;
      const CLI::Option* o = at->get_option_no_throw(name);
      std::string msg = what;
      if (o && o->count() > 1) {
        std::string given;
        for (const std::string& r : o->results()) given += (given.empty() ? "'" : ", '") + r + "'";
        msg = name + " is given " + std::to_string(o->count()) + " times (" + given + "): give it once";
      } else if (o) {
        msg = name + ": the value is missing: give one after it";
      }
      std::fprintf(stderr, "sabench: error: %s (see --help)\n", shown(msg.c_str()).c_str());
      code = sa::kExitUsage;
    } else {
      std::fprintf(stderr, "sabench: error: %s (see --help)\n", shown(e.what()).c_str());
      code = sa::kExitUsage;
    }
  } catch (const sa::InputError& e) {
    std::fprintf(stderr, "sabench: error: %s\n", shown(e.what()).c_str());
    code = sa::kExitUsage;
  } catch (const std::bad_alloc&) {  // its what() is "std::bad_alloc"
    std::fprintf(stderr,
                 "sabench: error: out of memory: an allocation failed (std::bad_alloc): the job needs more "
                 "memory than this process may use (the machine's, or a limit such as ulimit -v)\n");
    code = sa::kExitRuntime;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sabench: error: %s\n", shown(e.what()).c_str());
    code = sa::kExitRuntime;
  }
  // What the user asked to see did not arrive (e.g. > /dev/full): a failure, not a success. The
  // reason is the first failed write's (std::cout's), else C stdio's.
  errno = 0;
  std::cout.flush();
  const int err = out.failed() ? out.error() : std::fflush(stdout) != 0 ? errno : 0;
  if (out.failed() || !std::cout || std::ferror(stdout)) {
    std::fprintf(stderr, "sabench: error: cannot write to standard output%s%s\n", err ? ": " : "",
                 err ? std::strerror(err) : "");
    if (code == sa::kExitOk) code = sa::kExitRuntime;
  }
  return code;
} catch (const std::exception& e) {
  std::fprintf(stderr, "sabench: error: %s\n", e.what());
  return sa::kExitRuntime;
} catch (...) {
  std::fprintf(stderr, "sabench: error: an unknown exception\n");
  return sa::kExitRuntime;
}

#pragma once
// Error kinds and the process exit codes they map to (docs/reliability.md "Exit codes and error messages").
#include <stdexcept>
#include <cstddef>
#include <string>

namespace sa {

// Exit codes of sabench.
enum ExitCode : int {
  kExitOk = 0,
  kExitRuntime = 1,  // the run itself failed (solver/simulation fault that stops a run, I/O)
  kExitUsage = 2,    // bad command line, config, scene or input file: nothing was run
};

// Bad user input: a config key, a scene file, an operator log. The message names the file
// (and line or key), the bad value and what was expected.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A failure while running (e.g. an output file cannot be written).
struct RuntimeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A user's text as an error message shows it: at most n characters, a longer one as its start and
// its length ("aaaa... (100000 characters)"), so that one bad value never makes a 200 kB line; a
// control character as \xNN (a NUL would end the message, a newline split its one line).
inline std::string text_cut(const std::string& s, std::size_t n = 80) {
  std::string out;
  for (const char c : s.substr(0, n)) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
      continue;
    }
    const char* hex = "0123456789abcdef";
    out += std::string("\\x") + hex[u >> 4] + hex[u & 15];
  }
  if (s.size() <= n) return out;
  return out + "... (" + std::to_string(s.size()) + " characters)";
}

}  // namespace sa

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

// The length of the well-formed UTF-8 sequence at s[i] (1-4 bytes: no overlongs, surrogates or
// code points past U+10FFFF, as JSON needs), 0 if there is none.
inline std::size_t utf8_sequence(const std::string& s, std::size_t i) {
  static const unsigned min_cp[] = {0, 0x80, 0x800, 0x10000};
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t n;
  unsigned cp;
  if (c < 0x80) return 1;
  if ((c & 0xE0) == 0xC0) n = 1, cp = c & 0x1Fu;
  else if ((c & 0xF0) == 0xE0) n = 2, cp = c & 0x0Fu;
  else if ((c & 0xF8) == 0xF0) n = 3, cp = c & 0x07u;
  else return 0;
  if (s.size() - i <= n) return 0;
  for (std::size_t k = 1; k <= n; ++k) {
    const auto cc = static_cast<unsigned char>(s[i + k]);
    if ((cc & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (cc & 0x3Fu);
  }
  if (cp < min_cp[n] || (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF) return 0;
  return n + 1;
}

// A user's text as an error message shows it: at most n characters, a longer one as its start and
// its length ("aaaa... (100000 characters)"), so that one bad value never makes a 200 kB line; a
// control character or a byte that is no UTF-8 as \xNN (a NUL would end the message, a newline
// split its one line, a stray byte garble the terminal).
inline std::string text_cut(const std::string& s, std::size_t n = 80) {
  std::string out;
  const std::string head = s.substr(0, n);
  for (std::size_t i = 0; i < head.size();) {
    const auto u = static_cast<unsigned char>(head[i]);
    const std::size_t len = utf8_sequence(head, i);
    if (len > 1 || (len == 1 && u >= 0x20 && u != 0x7f)) {
      out.append(head, i, len);
      i += len;
      continue;
    }
    const char* hex = "0123456789abcdef";
    out += std::string("\\x") + hex[u >> 4] + hex[u & 15];
    ++i;
  }
  if (s.size() <= n) return out;
  return out + "... (" + std::to_string(s.size()) + " characters)";
}

}  // namespace sa

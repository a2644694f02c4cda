#pragma once
// Experiment configuration: a TOML file plus `--set key=value` overrides, read through typed getters
// that carry the defaults. Every key a run reads is recorded, so that
//  - a key that was given but never read is reported as unknown (config_finish), and
//  - the effective configuration, defaults included, can be written next to the results.
// Errors name the file and line (or the --set string), the key, the bad value and what was expected.
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace sa {

// Allowed interval of a number; every number must also be finite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  std::string describe() const;
};
inline const Range kAnyNumber{};
inline const Range kPositive{0.0, std::numeric_limits<double>::infinity(), true};
inline const Range kNonNegative{0.0};

class Config {
 public:
  Config() = default;
  // Parses a TOML file. Throws InputError with file:line on a syntax error.
  static Config load(const std::string& path);

  // Applies "dotted.key=value". The value is parsed as a TOML value (1.5, true, "x", [1, 2]);
  // anything that is not one is taken as a bare string. Throws InputError on a malformed string.
  void set(const std::string& assignment);

  double get(const std::string& key, double fallback, const Range& range = kAnyNumber);
  int get(const std::string& key, int fallback, const Range& range = kAnyNumber);
  bool get(const std::string& key, bool fallback);
  std::string get(const std::string& key, const char* fallback);
  std::string get(const std::string& key, const std::string& fallback,
                  const std::vector<std::string>& choices);
  // size > 0: the array must have exactly that many numbers.
  std::vector<double> get(const std::string& key, const std::vector<double>& fallback,
                          const Range& range = kAnyNumber, size_t size = 0);

  // All keys under `prefix.` (e.g. the free-form "ipopt" options), marked as read. Values are
  // returned as their TOML text; the caller interprets them.
  std::map<std::string, toml::node_view<const toml::node>> section(const std::string& prefix);

  // True if the key was given (in the file or by --set).
  bool has(const std::string& key) const;

  // Throws InputError naming every given key that no getter read: a typo must not pass silently.
  void finish() const;

  // The effective configuration: every key read, with the value used.
  const nlohmann::json& used() const { return used_; }

  // Where a key came from, e.g. "spray.toml:12" or "--set spray.psi=0.3".
  std::string origin(const std::string& key) const;

 private:
  const toml::node* find(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  double number(const std::string& key, const toml::node& n, const Range& range) const;
  void record(const std::string& key, nlohmann::json value);

  toml::table root_;
  std::string file_;                              // "" when no file was loaded
  std::map<std::string, std::string> set_origin_; // keys given by --set
  std::map<std::string, bool> read_;
  nlohmann::json used_ = nlohmann::json::object();
};

// toml++ 3.3.0 (Debian bookworm) reaches undefined behaviour (__builtin_unreachable) on some
// invalid documents (non-ASCII text where TOML has none). toml_unsafe_line: 0 if text is safe to
// parse, else the line of the first byte that would reach it. toml_refuse_unsafe: throws InputError
// "PATH:LINE: TOML syntax error: ..." for such a text. Every TOML reader (Config::load, --set, sweep
// files) checks before parsing.
int toml_unsafe_line(const std::string& s);
void toml_refuse_unsafe(const std::string& text, const std::string& path);

}  // namespace sa

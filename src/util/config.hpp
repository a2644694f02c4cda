#pragma once
// Experiment configuration in two steps:
//   Config    what the user gave: a TOML file and `--set key=value` overrides, flattened to dotted
//             keys ([task] psi = 0.3, task.psi = 0.3 and "task.psi" = 0.3 are one key), each with
//             where it came from ("run.toml:12", "--set task.psi=0.3");
//   Settings  a Config checked against an experiment's schema (util/keys.hpp) before anything is
//             built: every given key exists (else did-you-mean, or the new name of a renamed key),
//             has the right type and is in range; every key of the schema has a value (given or
//             default). Params structs are filled from it; the effective configuration, defaults
//             included, is written next to the results.
// Errors name the file and line (or the --set string), the key, the bad value and what was expected.
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "util/keys.hpp"

namespace sa {

class Config {
 public:
  struct Entry {
    Value value;
    std::string origin;  // "FILE:LINE" or "--set ASSIGNMENT"
  };

  Config() = default;
  // Parses a TOML file (a UTF-8 byte-order mark is skipped). InputError with file:line on a syntax
  // error, on a value of a type configs do not use (dates, tables in arrays, mixed arrays), and on
  // a key given twice (e.g. "task.psi" and [task] psi).
  static Config load(const std::string& path);

  // Applies "dotted.key=value". The value is parsed as a TOML value (1.5, true, "x", [1, 2], an
  // inline table); anything that is not one is taken as a bare string. It replaces the key and
  // everything under it. InputError on a malformed assignment.
  void set(const std::string& assignment);

  // One key's value from elsewhere (a command log's recorded config), with its origin; validated
  // by Settings like any other.
  void put(const std::string& key, Value v, const std::string& origin) { entries_[key] = {std::move(v), origin}; }

  bool has(const std::string& key) const { return entries_.count(key) > 0; }
  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::map<std::string, Entry> entries_;
};

class Settings final : public KeySource {
 public:
  // Checks `given` against `schema`; `what` names the experiment in messages ("spray"). Throws
  // InputError listing every problem, one per "; "-separated part.
  Settings(const Schema& schema, const Config& given, const std::string& what);

  // Fills a params struct: calls visit with a visitor that sets each declared field from these
  // settings (fields whose key has no value, optional ones, are left as they are).
  void read(const std::function<void(KeyVisitor&)>& visit) const override;

  // A value from elsewhere (the scene, a rule) for a key without one: validated like a given
  // value, then recorded with that origin. InputError "ORIGIN: key 'K': ..." if it is not valid
  // and `used` (the run reads it); a value the run does not use is recorded unchecked.
  void resolve(const std::string& key, const Value& v, const std::string& origin, bool used = true);

  // msg ("key 'K': ...") with the origins of the given keys it names ("--set K=V: key 'K': ..."):
  // the checks across keys (in the factories) know the keys, these settings where each came from.
  std::string blame(const std::string& msg) const;

  const Value* get(const std::string& key) const;    // null for a key without a value
  std::string origin(const std::string& key) const;  // "FILE:LINE", "--set ...", "default", the resolve origin
  // The entries of an option section (ipopt.<name> = value), by name.
  std::map<std::string, Value> options(const std::string& prefix) const;

  // The effective configuration: every key with a value, nested by its dots.
  nlohmann::json effective() const;
  // The keys the Config gave (not defaults, not resolved), flat: {"task.objects": 1, ...}.
  nlohmann::json given() const;
  const Schema& schema() const { return schema_; }

 private:
  const Schema& schema_;
  std::map<std::string, Config::Entry> values_;
  std::vector<std::string> given_;  // the keys of values_ the Config gave
};

// The schema as a config file a user can start from (every key, its default or where its value
// comes from, range, unit and meaning), or as JSON.
std::string schema_toml(const Schema& s, const std::string& title);
nlohmann::json schema_json(const Schema& s);

// A value as JSON (numbers, strings, arrays), and back (InputError naming `what` for JSON that is
// no config value: null, an object, a mixed array).
nlohmann::json value_json(const Value& v);
Value value_from_json(const nlohmann::json& j, const std::string& what);

// Well-formed UTF-8 (no overlongs, surrogates or code points past U+10FFFF), as JSON needs: a
// --set value and a path sabench records (in a run record, sweep.json) must be.
bool valid_utf8(const std::string& s);

// toml++ 3.3.0 (Debian bookworm) reaches undefined behaviour (__builtin_unreachable) on some
// invalid documents (non-ASCII text where TOML has none). toml_unsafe_line: 0 if text is safe to
// parse, else the line of the first byte that would reach it. toml_refuse_unsafe: throws InputError
// "PATH:LINE: TOML syntax error: ..." for such a text. Every TOML reader (Config::load, --set, sweep
// files) checks before parsing.
// Also unsafe: nesting deeper than kTomlMaxDepth (the parser and the tree walk recurse once a
// level: a header 20,000 levels deep would overflow the stack); `why` then says so.
inline constexpr int kTomlMaxDepth = 32;
int toml_unsafe_line(const std::string& s, std::string* why = nullptr);
void toml_refuse_unsafe(const std::string& text, const std::string& path);

// What a TOML parse error at line:column of text (toml++'s position and description) says, after
// "PATH:LINE: ": a number no double or 64-bit integer holds as written (sign and underscores,
// which toml++ drops) with its key ("key 'task.psi': the number -1e999 is out of range ..."), else
// "TOML syntax error: DESCRIPTION". Every TOML file reader (Config::load, sweep files) uses it.
std::string toml_error_what(const std::string& text, std::uint32_t line, std::uint32_t column,
                            const std::string& description);

}  // namespace sa

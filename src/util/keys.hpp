#pragma once
// The config schema. Every key a run reads is declared once, next to the plain struct it fills, by
// a function that visits the struct's fields:
//
//   void modulation_keys(KeyVisitor& v, Modulation& m) {
//     v.number(m.alpha_H, {"modulation.alpha_H", "1", "strength of the operator's part g_H (eq. 4)"}, kPositive);
//   }
//
// One visitor collects the schema from a default-constructed struct (name, type, default, range,
// unit, meaning: `sabench config`, checking a config, did-you-mean); another fills the struct from a
// checked config (util/config.hpp). Nothing here knows TOML or JSON, so the method's headers can
// declare their keys without the config system.
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace sa {

// A config value: TOML's scalars and arrays of numbers or strings.
using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>, std::vector<std::string>>;

// Allowed interval of a number; every number must also be finite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  const char* why = nullptr;  // what the bounds protect, appended to the description
  bool contains(double v) const;
  std::string describe() const;  // "a number > 0 and <= 1.5"
};
inline const Range kAnyNumber{};
inline const Range kPositive{0.0, std::numeric_limits<double>::infinity(), true};
inline const Range kNonNegative{0.0};
inline const Range kFraction{0.0, 1.0};

// What a key is, for the schema listing and error messages.
struct Key {
  const char* name;     // dotted, e.g. "task.psi"
  const char* unit;     // "m", "rad", "s", "1" (dimensionless), "" (not a quantity)
  const char* meaning;  // one line
};

// Checks one entry of an option section (e.g. ipopt.<name>): "" if fine, else what is wrong.
using OptionCheck = std::function<std::string(const std::string& name, const Value& v)>;

class KeyVisitor {
 public:
  virtual ~KeyVisitor() = default;
  virtual void number(double& f, const Key& k, const Range& r) = 0;
  virtual void integer(int& f, const Key& k, const Range& r) = 0;
  virtual void flag(bool& f, const Key& k) = 0;
  virtual void text(std::string& f, const Key& k) = 0;
  virtual void choice(std::string& f, const Key& k, const std::vector<std::string>& choices) = 0;
  // size > 0: exactly that many numbers.
  virtual void numbers(std::vector<double>& f, const Key& k, const Range& r, std::size_t size) = 0;
  virtual void texts(std::vector<std::string>& f, const Key& k) = 0;
  // A key whose default comes from elsewhere (the scene), described by `from`; unset stays nullopt.
  virtual void number(std::optional<double>& f, const Key& k, const Range& r, const char* from) = 0;
  virtual void numbers(std::optional<std::vector<double>>& f, const Key& k, const Range& r, std::size_t size,
                       const char* from) = 0;
  // Free-form options under a prefix (k.name, e.g. "ipopt"), each checked by `check`.
  virtual void options(std::map<std::string, Value>& f, const Key& k, OptionCheck check) = 0;

  // An enum read as one of its names.
  template <class E>
  void choice(E& f, const Key& k, std::initializer_list<std::pair<const char*, E>> names) {
    std::string s;
    std::vector<std::string> all;
    for (const auto& [n, e] : names) {
      all.emplace_back(n);
      if (e == f) s = n;
    }
    choice(s, k, all);
    for (const auto& [n, e] : names)
      if (s == n) f = e;
  }
};

// Checked values that fill params structs (util/config.hpp's Settings): read(visit) calls visit
// with a visitor that sets each declared field.
class KeySource {
 public:
  virtual ~KeySource() = default;
  virtual void read(const std::function<void(KeyVisitor&)>& visit) const = 0;
};

// One key of the schema.
struct KeySpec {
  enum class Type { Number, Integer, Bool, String, Choice, Numbers, Strings, Options };
  std::string name, unit, meaning;
  Type type = Type::Number;
  std::optional<Value> fallback;  // the default; none: it comes from `from`
  std::string from;               // where an unset key's value comes from, e.g. "the scene's spray_standoff"
  Range range;
  std::vector<std::string> choices;
  std::size_t size = 0;
  OptionCheck check;

  std::string expected() const;  // what a value must be, in words
  // "" if v is a valid value for this key (after integer-to-number widening), else why not.
  std::string validate(const Value& v) const;
};

class Schema {
 public:
  // Collects the keys `visit` declares, with the defaults the visited struct holds.
  void add(const std::function<void(KeyVisitor&)>& visit);
  // Changes a key's default (an experiment's own defaults for shared keys, e.g. modulation.beta_0).
  void set_default(const std::string& key, Value v);
  // Makes a key's default come from elsewhere (a value the experiment derives at run time and
  // enters with Settings::resolve), described by `from`: it then has no fixed default.
  void set_derived(const std::string& key, const std::string& from);
  // A key that no longer exists: naming it is an error that names the new one.
  void rename(const std::string& old_name, const std::string& new_name);

  const KeySpec* find(const std::string& name) const;
  // The option section a key falls into (ipopt.print_level -> the "ipopt" spec), or null.
  const KeySpec* section_of(const std::string& name) const;
  const std::vector<KeySpec>& keys() const { return keys_; }
  const std::map<std::string, std::string>& renames() const { return renames_; }
  // The closest keys to a name that is not in the schema ("" if none is close).
  std::string suggest(const std::string& name) const;
  // Keys of another experiment's schema, so that a key given to the wrong one is named as such.
  void add_foreign(const Schema& other, const std::string& owner);
  std::string foreign_owner(const std::string& name) const;  // "" if none

 private:
  std::vector<KeySpec> keys_;
  std::map<std::string, std::string> renames_, foreign_;
};

// Text of a value as TOML writes it (strings quoted), for listings and messages.
std::string value_text(const Value& v);
// The names of `choices` nearest to `name` by edit distance (at most 3, "" if none is close), and
// the same as " (did you mean X?)" for a message, "" if none: for modes, subcommands, cameras.
std::string nearest_names(const std::string& name, const std::vector<std::string>& choices);
std::string did_you_mean(const std::string& name, const std::vector<std::string>& choices);
// s with ASCII letters in lower case: names compared case aside.
std::string ascii_lower(std::string s);
// "a, b, c" with sep ", ": for the lists in messages.
std::string join(const std::vector<std::string>& v, const char* sep = ", ");

}  // namespace sa

#include "util/config.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include <toml++/toml.h>

#include "util/error.hpp"

namespace sa {

namespace {

bool valid_key(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos) return false;
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

// A number TOML's syntax would take but that no double or 64-bit integer holds (1e999, 2^64): what
// it is, or "" (the parser calls it a bad value, and a --set bare word became a string).
std::string number_out_of_range(const std::string& t) {
  if (t.empty() || t.find_first_not_of("+-0123456789_.eE") != std::string::npos) return "";
  std::string digits = t;
  digits.erase(std::remove(digits.begin(), digits.end(), '_'), digits.end());
  if (digits.find_first_of(".eE") == std::string::npos) {
    std::int64_t i = 0;
    const char* b = digits.c_str() + (digits[0] == '+');
    const auto [end, err] = std::from_chars(b, digits.c_str() + digits.size(), i);
    return err == std::errc::result_out_of_range && end == digits.c_str() + digits.size()
               ? "the integer " + text_cut(t) + " is out of range: expected at most 2^63 - 1 in magnitude"
               : "";
  }
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(digits.c_str(), &end);
  if (end != digits.c_str() + digits.size() || errno != ERANGE) return "";
  if (std::isinf(d)) return "the number " + text_cut(t) + " is out of range for a double (at most about 1.8e308)";
  return "";  // an underflow is read as 0 or a subnormal, as TOML reads it
}

// The dotted key whose value (or an element of it) begins at line:column in n, or "".
std::string key_at(const toml::node& n, const std::string& key, std::uint32_t line, std::uint32_t column) {
  if (n.source().begin.line == line && n.source().begin.column == column) return key;
  const auto in = [&](const auto& child, const std::string& k) { return key_at(child, k, line, column); };
  if (const toml::table* t = n.as_table())
    for (const auto& [k, v] : *t)
      if (std::string found = in(v, key.empty() ? std::string(k.str()) : key + "." + std::string(k.str()));
          !found.empty())
        return found;
  if (const toml::array* a = n.as_array())
    for (const auto& e : *a)
      if (!in(e, key).empty()) return key;
  return "";
}

}  // namespace

std::string toml_error_what(const std::string& text, std::uint32_t line, std::uint32_t column,
                            const std::string& description) {
  std::string syntax = "TOML syntax error: " + description;
  // toml++ quotes a number out of range without its sign and underscores, and stops after it
  // (column is one past it): the number as written is read back from the text.
  std::size_t b = 0;
  for (std::uint32_t l = 1; l < line && b != std::string::npos; ++l) b = text.find('\n', b) + 1;
  if (b == 0 && line > 1) return syntax;
  const std::size_t end = b + (column > 1 ? column - 1 : 0);
  if (end > text.size()) return syntax;
  std::size_t start = end;
  while (start > b && std::strchr("+-0123456789_.eE", text[start - 1]) && text[start - 1] != '\0') --start;
  const std::string written = text.substr(start, end - start);
  const std::string range = number_out_of_range(written);
  if (range.empty()) return syntax;
  // Its key: the document parsed again with the number as 0 (same columns), the node found there.
  std::string zeroed = text;
  zeroed.replace(start, written.size(), "0" + std::string(written.size() - 1, ' '));
  std::string key;
  try {
    const toml::table t = toml::parse(zeroed);
    key = key_at(t, "", line, static_cast<std::uint32_t>(start - b + 1));
  } catch (const toml::parse_error&) {  // another error further on: the number alone is named
  }
  return (key.empty() ? "" : "key '" + key + "': ") + range;
}

// Well-formed UTF-8 (no overlongs, surrogates or code points past U+10FFFF), as JSON needs: the
// TOML parser checks its own input, but a bare --set word is not parsed, and one invalid byte in
// it made the effective config, and so metrics.json, unwritable at the end of a run (found by
// fuzzing).
bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0, n; i < s.size(); i += n)
    if ((n = utf8_sequence(s, i)) == 0) return false;
  return true;
}

// toml++ 3.3.0 (Debian bookworm) runs into __builtin_unreachable, undefined behaviour, when its
// whitespace test meets most non-ASCII characters: anywhere outside a string or comment, after a
// line-ending backslash in a """ string (upstream marzer/tomlplusplus#190 and #295; found here by
// fuzzing, e.g. "psi = 0.25 °"), and inside a quote the parser does not read as a string because
// it follows another token (a = 1."°", a = 0x'°', a = 1at{b."§"}: the parser reads on past the bad
// token). Non-ASCII text is valid TOML only inside strings and comments, and a string starts a key
// part (after a line start, . [ { ,) or a value (after = [ ,), so such a document is an error
// anyway: this finds the first byte that would reach the bug, and the caller reports it instead of
// parsing. Returns 0 when the text is safe, else that byte's line.
int toml_unsafe_line(const std::string& s, std::string* why) {
  enum { kNormal, kComment, kBasic, kLiteral, kMlBasic, kMlLiteral } st = kNormal;
  int line = 1;
  int key_depth = 0;  // the dots of this line's key or table header: tables nested by a key
  const auto too_deep = [&](std::size_t depth) {
    if (depth <= static_cast<std::size_t>(kTomlMaxDepth)) return false;
    if (why)
      *why = "nested more than " + std::to_string(kTomlMaxDepth) + " levels deep (tables, arrays or dotted keys)";
    return true;
  };
  bool trimming = false;  // after a line-ending backslash in """: the parser skips whitespace
  bool value = false;     // in a value (after '='), not in a key or table header
  std::string nest;       // the '[' and '{' open in the value
  char prev = '\n';       // the last character outside strings, comments and whitespace
  bool glued = false;     // this quote follows another token: the parser reads it as part of it
  // Where a token may start: a quote, '[' or '{' anywhere else is part of the token before it.
  const auto starts = [&] { return std::string_view(value ? "=[," : "\n.[{,").find(prev) != std::string_view::npos; };
  // TOML's escapes: \b \t \n \f \r \" \\ \uXXXX \UXXXXXXXX (and \e, TOML 1.1).
  const auto valid_escape = [&](std::size_t i) {
    return i < s.size() && std::string_view("btnfr\"\\uUe").find(s[i]) != std::string_view::npos;
  };
  const auto quotes = [&](std::size_t i, char q) {
    std::size_t n = 0;
    while (i + n < s.size() && s[i + n] == q) ++n;
    return n;
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool ascii = static_cast<unsigned char>(c) < 0x80;
    if (c == '\n') ++line;
    switch (st) {
      case kNormal: {
        if (!ascii) return line;
        const bool in_value = value;
        bool opened = false;  // c opened an array or inline table
        if (c == '.' && !value && too_deep(static_cast<std::size_t>(++key_depth))) return line;
        if (c == '#') {
          st = kComment;
        } else if (c == '"' || c == '\'') {
          glued = !starts();
          const bool multi = quotes(i, c) >= 3;
          st = c == '"' ? (multi ? kMlBasic : kBasic) : (multi ? kMlLiteral : kLiteral);
          if (multi) i += 2;
        } else if (c == '=') {
          value = true;
        } else if (value && (c == '[' || c == '{') && starts()) {
          nest.push_back(c);
          if (too_deep(nest.size())) return line;
          value = c == '[';  // an inline table starts with a key
          opened = true;
        } else if (c == ',' && !nest.empty()) {
          value = nest.back() == '[';
        } else if ((c == ']' || c == '}') && !nest.empty()) {
          nest.pop_back();
          value = true;
        } else if (c == '\n' && nest.empty()) {
          value = false;
        }
        if (c == '\n' || c == '=' || c == ',' || c == '{') key_depth = 0;
        if (c == '\n' ? nest.empty() : (c != ' ' && c != '\t' && c != '\r' && c != '#')) prev = c;
        // A bracket or brace in a value that opened nothing is part of the token before it, and
        // so is what follows it (a = 1at{uesk.[["§"]]: the second '[' is no array either; found by
        // fuzzing).
        if (in_value && (c == '[' || c == '{') && !opened) prev = 'a';
        break;
      }
      case kComment:
        if (c == '\n') {
          st = kNormal;
          if (nest.empty()) {
            value = false;
            prev = '\n';
          }
          key_depth = 0;
        }
        break;
      case kBasic:
        if (glued && !ascii) return line;
        // An invalid escape also reaches the bug (in the error path), and is an error anyway.
        if (c == '\\' && !valid_escape(i + 1)) return line;
        if (c == '\\' && i + 1 < s.size() && s[i + 1] != '\n') ++i;  // an escaped character
        else if (c == '"' || c == '\n') st = kNormal;
        break;
      case kLiteral:
        if (glued && !ascii) return line;
        if (c == '\'' || c == '\n') st = kNormal;
        break;
      case kMlBasic:
      case kMlLiteral: {
        if (glued && !ascii) return line;
        if (trimming) {
          if (c == ' ' || c == '\t' || c == '\r' || c == '\n') break;
          if (!ascii) return line;
          trimming = false;
        }
        const char q = st == kMlBasic ? '"' : '\'';
        if (st == kMlBasic && c == '\\') {
          std::size_t j = i + 1;
          while (j < s.size() && (s[j] == ' ' || s[j] == '\t' || s[j] == '\r')) ++j;
          if (j < s.size() && s[j] == '\n') trimming = true;
          else if (!valid_escape(i + 1)) return line;
          else ++i;  // an escaped character
        } else if (c == q && quotes(i, q) >= 3) {
          i += std::min<std::size_t>(quotes(i, q), 5) - 1;  // up to two quotes end the content
          st = kNormal;
        }
        break;
      }
    }
  }
  return 0;
}

void toml_refuse_unsafe(const std::string& text, const std::string& path) {
  // UTF-16 (a Windows editor's "Unicode"): its byte-order mark, or a NUL byte in the first line's ASCII.
  if (text.rfind("\xFF\xFE", 0) == 0 || text.rfind("\xFE\xFF", 0) == 0 || text.find('\0') < text.find('\n'))
    throw InputError(path +
                     ":1: the file is UTF-16 or binary (a byte-order mark FF FE or FE FF, or a NUL byte): "
                     "expected a TOML file in UTF-8");
  std::string why;  // set through the pointer when the document is too deep (cppcheck does not follow it)
  const int line = toml_unsafe_line(text, &why);
  if (line == 0) return;
  // cppcheck-suppress knownConditionTrueFalse
  const std::string what = why.empty() ? "TOML syntax error: a non-ASCII character outside a string or comment (or in "
                                         "a string right after another token), or an invalid escape"
                                       : "the TOML document is " + why + ": a sabench config has a few";
  throw InputError(path + ":" + std::to_string(line) + ": " + what);
}

namespace {

std::string node_line(const toml::node& n, const std::string& path) {
  return path + ":" + std::to_string(n.source().begin.line);
}

// A TOML value as a config Value: scalars, arrays of numbers, arrays of strings.
Value to_value(const toml::node& n, const std::string& where, const std::string& key) {
  if (auto b = n.value_exact<bool>()) return *b;
  if (auto i = n.value_exact<std::int64_t>()) return *i;
  if (auto d = n.value_exact<double>()) return *d;
  if (auto s = n.value_exact<std::string>()) return *s;
  if (const toml::array* a = n.as_array()) {
    std::vector<double> nums;
    std::vector<std::string> strs;
    for (const auto& e : *a) {
      if (auto i = e.value_exact<std::int64_t>()) nums.push_back(static_cast<double>(*i));
      else if (auto d = e.value_exact<double>()) nums.push_back(*d);
      else if (auto s = e.value_exact<std::string>()) strs.push_back(*s);
      else
        throw InputError(where + ": key '" + key + "': an array of numbers or of strings is expected, not of " +
                         std::string(toml::impl::node_type_friendly_names[static_cast<int>(e.type())]) + "s");
    }
    if (!nums.empty() && !strs.empty())
      throw InputError(where + ": key '" + key + "': an array mixes numbers and strings");
    if (!strs.empty()) return strs;
    return nums;
  }
  throw InputError(where + ": key '" + key + "': a " +
                   std::string(toml::impl::node_type_friendly_names[static_cast<int>(n.type())]) +
                   " is not a config value (expected a number, string, boolean or array)");
}

// Flattens a table to dotted keys; quoted keys with dots ("task.psi" = 0) join the same namespace.
void flatten(const toml::table& t, const std::string& prefix, const std::string& path,
             const std::function<std::string(const toml::node&)>& origin, std::map<std::string, Config::Entry>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      flatten(*sub, key, path, origin, out);
      continue;
    }
    const std::string where = origin(v);
    Config::Entry e{to_value(v, where, key), where};
    if (const auto it = out.find(key); it != out.end())
      throw InputError(where + ": key '" + key + "' is given twice (also at " + it->second.origin + ")");
    out.emplace(key, std::move(e));
  }
}

}  // namespace

Config Config::load(const std::string& path) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  // The system's reason where it gave one (no such file, no permission).
  const auto why = [] { return errno ? std::string(": ") + std::strerror(errno) : std::string(); };
  if (!in) throw InputError("config '" + path + "': cannot open file" + why());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError("config '" + path + "': cannot read file" + why());
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a UTF-8 byte-order mark (editors on Windows)
  toml_refuse_unsafe(text, path);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(
        path + ":" + std::to_string(e.source().begin.line) + ": " +
        toml_error_what(text, e.source().begin.line, e.source().begin.column, std::string(e.description())));
  }
  Config c;
  flatten(
      root, "", path, [&](const toml::node& n) { return node_line(n, path); }, c.entries_);
  return c;
}

void Config::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = eq == std::string::npos ? "" : assignment.substr(0, eq);
  if (eq == std::string::npos || !valid_key(key))
    throw InputError("--set '" + text_cut(assignment) +
                     "': expected key=value with a dotted key, e.g. --set task.psi=0.3");
  const std::string text = assignment.substr(eq + 1);
  if (text.empty())
    throw InputError("--set '" + text_cut(assignment) + "': the value is empty: expected a value (an empty string is " +
                     "written --set '" + text_cut(key) + "=\"\"')");
  const std::string origin = "--set " + text_cut(assignment);

  toml::table parsed;
  bool is_toml = toml_unsafe_line("v = " + text) == 0;
  if (is_toml) {
    try {
      parsed = toml::parse("v = " + text);
    } catch (const toml::parse_error&) {
      is_toml = false;
    }
  }
  if (!is_toml) {  // a bare word: take it as a string
    if (const std::string range = number_out_of_range(text); !range.empty())
      throw InputError("--set " + text_cut(assignment) + ": key '" + key + "': " + range);
    if (!valid_utf8(text)) throw InputError("--set '" + text_cut(assignment) + "': the value is not valid UTF-8");
    parsed.insert_or_assign("v", text);
  }
  if (parsed.size() != 1)  // "1\nw = 2" parses as two keys: one value was asked for
    throw InputError("--set '" + text_cut(assignment) + "': expected a single value");

  std::map<std::string, Entry> flat;
  toml::table wrapped;
  wrapped.insert_or_assign(key, *parsed.get("v"));
  // An inline table (--set 'task={psi=0}') flattens under the key; every part names this --set.
  flatten(
      wrapped, "", "", [&](const toml::node&) -> std::string { return std::string(origin); }, flat);
  // The key and everything under it are replaced: a config file's value, never another --set's
  // (two --set of one key with two values are one too many; the last used to win in silence).
  for (auto it = entries_.lower_bound(key); it != entries_.end() && it->first.rfind(key, 0) == 0;) {
    if (it->first.size() != key.size() && it->first[key.size()] != '.') {
      ++it;
      continue;
    }
    if (it->second.origin.rfind("--set ", 0) == 0) {
      const auto again = flat.find(it->first);
      if (again == flat.end())
        throw InputError(origin + " replaces the key '" + it->first + "' that " + it->second.origin +
                         " gives: give each key once");
      if (!(again->second.value == it->second.value))
        throw InputError(origin + " and " + it->second.origin + " give the key '" + it->first +
                         "' two values: give it once");
    }
    it = entries_.erase(it);
  }
  for (auto& [k, e] : flat) entries_[k] = std::move(e);
}

Settings::Settings(const Schema& schema, const Config& given, const std::string& what) : schema_(schema) {
  // Every problem, up to kShown of them (10^5 unknown keys make one readable line, not 3.6 MB).
  constexpr int kShown = 10;
  std::string problems;
  int count = 0;
  const auto problem = [&](const std::string& p) {
    if (count++ < kShown) problems += (problems.empty() ? "" : "; ") + p;
  };
  for (const auto& [key, e] : given.entries()) {
    if (const auto r = schema.renames().find(key); r != schema.renames().end()) {
      problem(e.origin + ": key '" + key + "' was renamed to '" + r->second + "'");
      continue;
    }
    Value v = e.value;
    if (const KeySpec* s = schema.find(key)) {
      if (const std::string why = s->validate(v); !why.empty()) {  // on the value as given: messages show it
        problem(e.origin + ": key '" + key + "': " + why);
        continue;
      }
      if (std::holds_alternative<std::int64_t>(v) && s->type == KeySpec::Type::Number)
        v = static_cast<double>(std::get<std::int64_t>(v));
    } else if (const KeySpec* sec = schema.section_of(key)) {
      if (const std::string why = sec->check ? sec->check(key.substr(sec->name.size() + 1), v) : ""; !why.empty()) {
        problem(e.origin + ": key '" + key + "': " + why);
        continue;
      }
    } else {
      std::string msg = e.origin + ": unknown key '" + text_cut(key) + "'";
      if (const std::string owner = schema.foreign_owner(key); !owner.empty())
        msg += " (a key of " + owner + ", not of " + what + ")";
      else if (const std::string near = schema.suggest(key); !near.empty()) msg += " (did you mean " + near + "?)";
      problem(msg);
      continue;
    }
    values_[key] = {std::move(v), e.origin};
    given_.push_back(key);
  }
  if (count > kShown) problems += "; and " + std::to_string(count - kShown) + " more problems";
  if (!problems.empty()) throw InputError(problems);
  for (const KeySpec& s : schema.keys())
    if (s.fallback && !values_.count(s.name)) values_[s.name] = {*s.fallback, "default"};
}

const Value* Settings::get(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second.value;
}

std::string Settings::origin(const std::string& key) const {
  const auto it = values_.find(key);
  if (it != values_.end()) return it->second.origin;
  const KeySpec* s = schema_.find(key);
  return s && !s->from.empty() ? s->from : "default";
}

void Settings::resolve(const std::string& key, const Value& v, const std::string& origin, bool used) {
  const KeySpec* s = schema_.find(key);
  if (!s) throw std::logic_error("resolve: no key " + key);
  if (values_.count(key)) return;  // given: it wins
  if (const std::string why = s->validate(v); !why.empty() && used)
    throw InputError(origin + ": key '" + key + "': " + why);
  values_[key] = {v, origin};
}

std::string Settings::blame(const std::string& msg) const {
  if (msg.rfind("key '", 0) != 0) return msg;  // messages that name a key start so; others have their origin
  const auto boundary = [&](std::size_t i) {
    return i >= msg.size() || !(std::isalnum(static_cast<unsigned char>(msg[i])) || msg[i] == '_' || msg[i] == '.');
  };
  std::string origins;
  for (const auto& [key, e] : values_) {
    if (e.origin == "default") continue;
    for (std::size_t at = msg.find(key); at != std::string::npos; at = msg.find(key, at + 1))
      if ((at == 0 || boundary(at - 1)) && boundary(at + key.size())) {
        origins += (origins.empty() ? "" : ", ") + e.origin;
        break;
      }
  }
  return origins.empty() ? msg : origins + ": " + msg;
}

std::map<std::string, Value> Settings::options(const std::string& prefix) const {
  std::map<std::string, Value> out;
  for (auto it = values_.lower_bound(prefix + "."); it != values_.end() && it->first.rfind(prefix + ".", 0) == 0; ++it)
    out.emplace(it->first.substr(prefix.size() + 1), it->second.value);
  return out;
}

namespace {

double as_number(const Value& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

class Reader final : public KeyVisitor {
 public:
  explicit Reader(const Settings& s) : s_(s) {}
  void number(double& f, const Key& k, const Range&) override {
    if (const Value* v = s_.get(k.name)) f = as_number(*v);
  }
  void integer(int& f, const Key& k, const Range&) override {
    if (const Value* v = s_.get(k.name)) f = static_cast<int>(std::get<std::int64_t>(*v));
  }
  void flag(bool& f, const Key& k) override {
    if (const Value* v = s_.get(k.name)) f = std::get<bool>(*v);
  }
  void text(std::string& f, const Key& k) override {
    if (const Value* v = s_.get(k.name)) f = std::get<std::string>(*v);
  }
  void choice(std::string& f, const Key& k, const std::vector<std::string>&) override { text(f, k); }
  void numbers(std::vector<double>& f, const Key& k, const Range&, std::size_t) override {
    if (const Value* v = s_.get(k.name)) f = std::get<std::vector<double>>(*v);
  }
  void texts(std::vector<std::string>& f, const Key& k) override {
    if (const Value* v = s_.get(k.name))
      f = std::holds_alternative<std::vector<std::string>>(*v) ? std::get<std::vector<std::string>>(*v)
                                                               : std::vector<std::string>{};
  }
  void number(std::optional<double>& f, const Key& k, const Range&, const char*) override {
    if (const Value* v = s_.get(k.name)) f = as_number(*v);
  }
  void numbers(std::optional<std::vector<double>>& f, const Key& k, const Range&, std::size_t, const char*) override {
    if (const Value* v = s_.get(k.name)) f = std::get<std::vector<double>>(*v);
  }
  void options(std::map<std::string, Value>& f, const Key& k, OptionCheck) override { f = s_.options(k.name); }

 private:
  const Settings& s_;
};

}  // namespace

void Settings::read(const std::function<void(KeyVisitor&)>& visit) const {
  Reader r(*this);
  visit(r);
}

nlohmann::json value_json(const Value& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

Value value_from_json(const nlohmann::json& j, const std::string& what) {
  if (j.is_boolean()) return j.get<bool>();
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) return j.get<std::string>();
  if (j.is_array()) {
    const bool numbers = std::all_of(j.begin(), j.end(), [](const nlohmann::json& e) { return e.is_number(); });
    const bool texts = std::all_of(j.begin(), j.end(), [](const nlohmann::json& e) { return e.is_string(); });
    if (numbers) return j.get<std::vector<double>>();
    if (texts) return j.get<std::vector<std::string>>();
  }
  throw InputError(what +
                   ": expected a config value (a boolean, number, string, or an array of numbers or of strings), got " +
                   text_cut(j.dump()));
}

namespace {

void put(nlohmann::json& root, const std::string& key, nlohmann::json v) {
  nlohmann::json* j = &root;
  std::stringstream ss(key);
  std::vector<std::string> parts;
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!(*j)[parts[i]].is_object()) (*j)[parts[i]] = nlohmann::json::object();
    j = &(*j)[parts[i]];
  }
  (*j)[parts.back()] = std::move(v);
}

const char* type_name(KeySpec::Type t) {
  switch (t) {
    case KeySpec::Type::Number: return "number";
    case KeySpec::Type::Integer: return "integer";
    case KeySpec::Type::Bool: return "boolean";
    case KeySpec::Type::String: return "string";
    case KeySpec::Type::Choice: return "choice";
    case KeySpec::Type::Numbers: return "numbers";
    case KeySpec::Type::Strings: return "strings";
    case KeySpec::Type::Options: return "options";
  }
  return "?";
}

}  // namespace

nlohmann::json Settings::given() const {
  nlohmann::json j = nlohmann::json::object();
  for (const std::string& key : given_) j[key] = value_json(values_.at(key).value);
  return j;
}

nlohmann::json Settings::effective() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, e] : values_) put(j, key, value_json(e.value));
  return j;
}

std::string schema_toml(const Schema& s, const std::string& title) {
  std::ostringstream os;
  os << "# " << title << "\n"
     << "# Every key with its default; a commented-out key takes its value from where its comment says.\n"
     << "# After each key: unit (1 = dimensionless), what a value must be, and its meaning.\n";
  std::string section;
  for (const KeySpec& k : s.keys()) {
    const std::string top = k.name.substr(0, k.name.find('.'));
    if (top != section) {
      os << "\n";
      section = top;
    }
    std::string line;
    if (k.type == KeySpec::Type::Options) line = "# " + k.name + ".<option> = ...";
    else if (k.fallback) line = k.name + " = " + value_text(*k.fallback);
    else line = "# " + k.name + " = ...";
    std::string note = k.unit.empty() ? "" : "[" + k.unit + "] ";
    note += k.expected() + ". " + k.meaning;
    if (!k.from.empty()) note += " (default: " + k.from + ")";
    os << line << std::string(line.size() < 34 ? 34 - line.size() : 1, ' ') << "# " << note << "\n";
  }
  return os.str();
}

nlohmann::json schema_json(const Schema& s) {
  nlohmann::json keys = nlohmann::json::array();
  for (const KeySpec& k : s.keys()) {
    nlohmann::json j = {{"key", k.name},
                        {"type", type_name(k.type)},
                        {"unit", k.unit},
                        {"expected", k.expected()},
                        {"meaning", k.meaning}};
    if (k.fallback) j["default"] = value_json(*k.fallback);
    if (!k.from.empty()) j["default_from"] = k.from;
    if (!k.choices.empty()) j["choices"] = k.choices;
    if (k.type == KeySpec::Type::Number || k.type == KeySpec::Type::Integer || k.type == KeySpec::Type::Numbers) {
      j["min"] = std::isinf(k.range.lo) ? nlohmann::json(nullptr) : nlohmann::json(k.range.lo);
      j["max"] = std::isinf(k.range.hi) ? nlohmann::json(nullptr) : nlohmann::json(k.range.hi);
    }
    keys.push_back(std::move(j));
  }
  nlohmann::json renamed = nlohmann::json::object();
  for (const auto& [o, n] : s.renames()) renamed[o] = n;
  return {{"keys", keys}, {"renamed", renamed}};
}

}  // namespace sa

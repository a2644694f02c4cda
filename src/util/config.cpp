#include "util/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string_view>

#include "util/error.hpp"

namespace sa {

namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  return parts;
}

bool valid_key(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
    return false;
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

// Well-formed UTF-8 (no overlongs, surrogates or code points past U+10FFFF), as JSON needs: the
// TOML parser checks its own input, but a bare --set word is not parsed, and one invalid byte in
// it made the effective config, and so metrics.json, unwritable at the end of a run (found by
// fuzzing).
bool valid_utf8(const std::string& s) {
  static const std::uint32_t min_cp[] = {0, 0x80, 0x800, 0x10000};
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n;
    std::uint32_t cp;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1, cp = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2, cp = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3, cp = c & 0x07u;
    } else {
      return false;
    }
    if (s.size() - i <= n) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3Fu);
    }
    if (cp < min_cp[n] || (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF) return false;
    i += n + 1;
  }
  return true;
}

}  // namespace

// toml++ 3.3.0 (Debian bookworm) runs into __builtin_unreachable, undefined behaviour, when its
// whitespace test meets most non-ASCII characters: anywhere outside a string or comment, and after
// a line-ending backslash in a """ string (upstream marzer/tomlplusplus#190 and #295; found here by
// fuzzing, e.g. "psi = 0.25 °"), and inside a string glued to the token before it in a value
// (a = 1."°", a = 0x'°': the parser reads on past the bad number). Non-ASCII text is valid TOML
// only inside strings and comments, and a string in a value comes after whitespace or = [ , {, so
// such a document is an error anyway: this finds the first byte that would reach the bug, and the
// caller reports it instead of parsing. Returns 0 when the text is safe, else that byte's line.
int toml_unsafe_line(const std::string& s) {
  enum { kNormal, kComment, kBasic, kLiteral, kMlBasic, kMlLiteral } st = kNormal;
  int line = 1;
  bool trimming = false;  // after a line-ending backslash in """: the parser skips whitespace
  bool value = false;     // in a value (after '='), not in a key or table header
  std::string nest;       // the '[' and '{' open in the value
  bool glued = false;     // this string follows a token in a value: no non-ASCII in it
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
      case kNormal:
        if (!ascii) return line;
        if (c == '#') {
          st = kComment;
        } else if (c == '"' || c == '\'') {
          glued = value && i > 0 && std::string_view(" \t\r\n=[,{").find(s[i - 1]) == std::string_view::npos;
          const bool multi = quotes(i, c) >= 3;
          st = c == '"' ? (multi ? kMlBasic : kBasic) : (multi ? kMlLiteral : kLiteral);
          if (multi) i += 2;
        } else if (c == '=') {
          value = true;
        } else if (value && (c == '[' || c == '{')) {
          nest.push_back(c);
          value = c == '[';  // an inline table starts with a key
        } else if (c == ',' && !nest.empty()) {
          value = nest.back() == '[';
        } else if ((c == ']' || c == '}') && !nest.empty()) {
          nest.pop_back();
          value = true;
        } else if (c == '\n' && nest.empty()) {
          value = false;
        }
        break;
      case kComment:
        if (c == '\n') {
          st = kNormal;
          if (nest.empty()) value = false;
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
          if (j < s.size() && s[j] == '\n')
            trimming = true;
          else if (!valid_escape(i + 1))
            return line;
          else
            ++i;  // an escaped character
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
  if (const int line = toml_unsafe_line(text))
    throw InputError(path + ":" + std::to_string(line) +
                     ": TOML syntax error: a non-ASCII character outside a string or comment (or in a string "
                     "right after another token), or an invalid escape");
}

namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// Leaf keys (tables are descended into; arrays are leaves), dotted.
void leaf_keys(const toml::table& t, const std::string& prefix,
               const std::function<void(const std::string&)>& f) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table())
      leaf_keys(*sub, key, f);
    else
      f(key);
  }
}

}  // namespace

std::string Range::describe() const {
  std::string s = "a finite number";
  if (lo == 0 && lo_open && std::isinf(hi)) return "a positive number";
  if (lo == 0 && !lo_open && std::isinf(hi)) return "a non-negative number";
  if (!std::isinf(lo)) s += (lo_open ? " > " : " >= ") + format_number(lo);
  if (!std::isinf(hi)) s += (std::isinf(lo) ? " <= " : " and <= ") + format_number(hi);
  return s;
}

Config Config::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("config '" + path + "': cannot open file");
  Config c;
  c.file_ = path;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  toml_refuse_unsafe(text, path);
  try {
    c.root_ = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " +
                     std::string(e.description()));
  }
  return c;
}

void Config::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = eq == std::string::npos ? "" : assignment.substr(0, eq);
  if (eq == std::string::npos || !valid_key(key))
    throw InputError("--set '" + assignment +
                     "': expected key=value with a dotted key, e.g. --set spray.psi=0.3");
  const std::string text = assignment.substr(eq + 1);
  if (text.empty()) throw InputError("--set '" + assignment + "': the value is empty");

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
    if (!valid_utf8(text)) throw InputError("--set '" + assignment + "': the value is not valid UTF-8");
    parsed.insert_or_assign("v", text);
  }
  if (parsed.size() != 1)  // "1\nw = 2" parses as two keys: one value was asked for
    throw InputError("--set '" + assignment + "': expected a single value");

  // Walk/create the tables along the dotted key, then assign the leaf.
  const auto parts = split_key(key);
  toml::table* t = &root_;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    auto* node = t->get(parts[i]);
    if (!node) node = t->insert(parts[i], toml::table{}).first->second.as_table();
    if (!node->is_table())
      throw InputError("--set '" + assignment + "': '" + parts[i] + "' is a value, not a table");
    t = node->as_table();
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
  set_origin_[key] = "--set " + assignment;
}

const toml::node* Config::find(const std::string& key) const {
  return root_.at_path(key).node();
}

bool Config::has(const std::string& key) const { return find(key) != nullptr; }

std::string Config::origin(const std::string& key) const {
  if (auto it = set_origin_.find(key); it != set_origin_.end()) return it->second;
  // --set a.b.c=1 turns a.b into a table: a getter of a.b must still name that --set string.
  if (auto it = set_origin_.lower_bound(key + "."); it != set_origin_.end() && it->first.rfind(key + ".", 0) == 0)
    return it->second;
  if (const auto* n = find(key); n && !file_.empty())
    return file_ + ":" + std::to_string(n->source().begin.line);
  return "default";
}

namespace {

// What a node holds, for "expected X, got Y" messages: its type and, for a single value, the value.
std::string got(const toml::node& n) {
  std::string s(toml::impl::node_type_friendly_names[static_cast<int>(n.type())]);
  if (n.is_table() || n.is_array()) return s;
  std::ostringstream os;
  if (auto str = n.value_exact<std::string>())
    os << toml::value<std::string>(*str);  // quoted and escaped, as TOML writes it
  else
    n.visit([&](const auto& v) { os << v; });
  std::string text = os.str();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return s + " " + text;
}

}  // namespace

void Config::fail(const std::string& key, const std::string& what) const {
  throw InputError(origin(key) + ": key '" + key + "': " + what);
}

void Config::record(const std::string& key, nlohmann::json value) {
  read_[key] = true;
  nlohmann::json* j = &used_;
  for (const auto& p : split_key(key)) {
    // Getters of both "a" and "a.b" (a value and a table): the record keeps the latest read.
    // Indexing a non-object would throw nlohmann's type_error out of a getter (found by fuzzing).
    if (!j->is_object()) *j = nlohmann::json::object();
    j = &(*j)[p];
  }
  *j = std::move(value);
}

double Config::number(const std::string& key, const toml::node& n, const Range& r) const {
  double v;
  if (auto i = n.value_exact<int64_t>())
    v = static_cast<double>(*i);
  else if (auto d = n.value_exact<double>())
    v = *d;
  else
    fail(key, "expected " + r.describe() + ", got " + got(n));
  const bool ok = std::isfinite(v) && (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
  if (!ok) fail(key, "value " + format_number(v) + " is out of range: expected " + r.describe());
  return v;
}

double Config::get(const std::string& key, double fallback, const Range& range) {
  const toml::node* n = find(key);
  const double v = n ? number(key, *n, range) : fallback;
  record(key, v);
  return v;
}

int Config::get(const std::string& key, int fallback, const Range& range) {
  const toml::node* n = find(key);
  int v = fallback;
  if (n) {
    if (!n->is_integer()) fail(key, "expected an integer, got " + got(*n));
    const double d = number(key, *n, range);
    if (std::abs(d) > 2e9) fail(key, "value " + format_number(d) + " is too large");
    v = static_cast<int>(d);
  }
  record(key, v);
  return v;
}

bool Config::get(const std::string& key, bool fallback) {
  const toml::node* n = find(key);
  bool v = fallback;
  if (n) {
    if (!n->is_boolean()) fail(key, "expected true or false, got " + got(*n));
    v = **n->as_boolean();
  }
  record(key, v);
  return v;
}

std::string Config::get(const std::string& key, const char* fallback) {
  const toml::node* n = find(key);
  std::string v = fallback;
  if (n) {
    if (!n->is_string()) fail(key, "expected a string, got " + got(*n));
    v = **n->as_string();
  }
  record(key, v);
  return v;
}

std::string Config::get(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) {
  std::string v = get(key, fallback.c_str());
  for (const auto& c : choices)
    if (v == c) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "value '" + v + "' is not one of: " + list);
}

std::vector<double> Config::get(const std::string& key, const std::vector<double>& fallback,
                                const Range& range, size_t size) {
  const toml::node* n = find(key);
  std::vector<double> v = fallback;
  if (n) {
    const toml::array* a = n->as_array();
    if (!a) fail(key, "expected an array of numbers, got " + got(*n));
    v.clear();
    for (const auto& e : *a) v.push_back(number(key, e, range));
    if (size > 0 && v.size() != size)
      fail(key, "expected an array of " + std::to_string(size) + " numbers, got " + std::to_string(v.size()));
  }
  record(key, v);
  return v;
}

std::map<std::string, toml::node_view<const toml::node>> Config::section(const std::string& prefix) {
  std::map<std::string, toml::node_view<const toml::node>> out;
  const toml::node* n = find(prefix);
  if (!n) return out;
  if (!n->is_table()) fail(prefix, "expected a table of options");
  for (const auto& [k, v] : *n->as_table()) {
    const std::string key = prefix + "." + std::string(k.str());
    if (v.is_table() || v.is_array()) fail(key, "expected a single value");
    out.emplace(std::string(k.str()), toml::node_view<const toml::node>(&v));
    // Through record(), so that a dotted prefix nests like every other key.
    nlohmann::json j;
    if (auto s = v.value_exact<std::string>()) j = *s;
    else if (auto i = v.value_exact<int64_t>()) j = *i;
    else if (auto d = v.value_exact<double>()) j = *d;
    else if (auto b = v.value_exact<bool>()) j = *b;
    record(key, std::move(j));
  }
  return out;
}

void Config::finish() const {
  std::string unknown;
  leaf_keys(root_, "", [&](const std::string& key) {
    if (!read_.count(key)) unknown += (unknown.empty() ? "" : "; ") + origin(key) + ": unknown key '" + key + "'";
  });
  if (!unknown.empty()) throw InputError(unknown);
}

}  // namespace sa

#include "util/keys.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "util/error.hpp"

namespace sa {

namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  return os.str();
}

// Fills a schema from the defaults of the visited struct.
class Collector final : public KeyVisitor {
 public:
  explicit Collector(std::vector<KeySpec>& out) : out_(out) {}
  void number(double& f, const Key& k, const Range& r) override { add(k, KeySpec::Type::Number, f, r); }
  void integer(int& f, const Key& k, const Range& r) override {
    add(k, KeySpec::Type::Integer, static_cast<std::int64_t>(f), r);
  }
  void flag(bool& f, const Key& k) override { add(k, KeySpec::Type::Bool, f); }
  void text(std::string& f, const Key& k) override { add(k, KeySpec::Type::String, f); }
  void choice(std::string& f, const Key& k, const std::vector<std::string>& choices) override {
    add(k, KeySpec::Type::Choice, f).choices = choices;
  }
  void numbers(std::vector<double>& f, const Key& k, const Range& r, std::size_t size) override {
    add(k, KeySpec::Type::Numbers, f, r).size = size;
  }
  void texts(std::vector<std::string>& f, const Key& k) override { add(k, KeySpec::Type::Strings, f); }
  void number(std::optional<double>& f, const Key& k, const Range& r, const char* from) override {
    KeySpec& s = add(k, KeySpec::Type::Number, 0.0, r);
    if (f) s.fallback = *f;
    else s.fallback.reset();
    s.from = from;
  }
  void numbers(std::optional<std::vector<double>>& f, const Key& k, const Range& r, std::size_t size,
               const char* from) override {
    KeySpec& s = add(k, KeySpec::Type::Numbers, std::vector<double>{}, r);
    if (f) s.fallback = *f;
    else s.fallback.reset();
    s.size = size;
    s.from = from;
  }
  void options(std::map<std::string, Value>&, const Key& k, OptionCheck check) override {
    KeySpec& s = add(k, KeySpec::Type::Options, std::string());
    s.fallback.reset();
    s.check = std::move(check);
  }

 private:
  KeySpec& add(const Key& k, KeySpec::Type t, Value def, const Range& r = kAnyNumber) {
    for (KeySpec& s : out_)  // declared twice (two plug-ins sharing a struct): the first declaration stands
      if (s.name == k.name) return scratch_ = s;
    KeySpec s;
    s.name = k.name;
    s.unit = k.unit;
    s.meaning = k.meaning;
    s.type = t;
    s.fallback = std::move(def);
    s.range = r;
    out_.push_back(std::move(s));
    return out_.back();
  }
  std::vector<KeySpec>& out_;
  KeySpec scratch_;
};

// Levenshtein distance, for did-you-mean.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string last_part(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

}  // namespace

bool Range::contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string Range::describe() const {
  const bool has_lo = !std::isinf(lo), has_hi = !std::isinf(hi);
  if (lo == 0 && lo_open && !has_hi) return "a positive number";
  if (lo == 0 && !lo_open && !has_hi) return "a non-negative number";
  std::string s = "a finite number";
  if (has_lo) s += (lo_open ? " > " : " >= ") + format_number(lo);
  if (has_hi) s += std::string(has_lo ? " and" : "") + (hi_open ? " < " : " <= ") + format_number(hi);
  if (why) s += std::string(" (") + why + ")";
  return s;
}

std::string value_text(const Value& v) {
  struct {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const {
      std::string s = format_number(d);
      if (std::isfinite(d) && s.find_first_of(".eE") == std::string::npos) s += ".0";  // TOML: a float
      return s;
    }
    std::string operator()(const std::string& s) const {
      std::string q = "\"";
      for (char c : s) {
        if (c == '"' || c == '\\') q += '\\';
        if (c == '\n') {
          q += "\\n";
          continue;
        }
        q += c;
      }
      return q + "\"";
    }
    std::string operator()(const std::vector<double>& a) const {
      std::vector<std::string> parts;
      parts.reserve(a.size());
      for (double d : a) parts.push_back((*this)(d));
      return "[" + join(parts, ", ") + "]";
    }
    std::string operator()(const std::vector<std::string>& a) const {
      std::vector<std::string> parts;
      parts.reserve(a.size());
      for (const auto& s : a) parts.push_back((*this)(s));
      return "[" + join(parts, ", ") + "]";
    }
  } visit;
  return std::visit(visit, v);
}

std::string KeySpec::expected() const {
  switch (type) {
    case Type::Number: return range.describe();
    case Type::Integer: {
      std::string r = range.describe();
      return "an integer" + (r.rfind("a finite number", 0) == 0 ? r.substr(15) : " (" + r + ")");
    }
    case Type::Bool: return "true or false";
    case Type::String: return "a string";
    case Type::Choice: return "one of " + join(choices, ", ");
    case Type::Numbers:
      return (size ? "an array of " + std::to_string(size) + " numbers" : std::string("an array of numbers")) +
             (range.describe() == "a finite number" ? "" : ", each " + range.describe());
    case Type::Strings: return "an array of strings";
    case Type::Options: return "options " + name + ".<name> = value";
  }
  return "?";
}

std::string KeySpec::validate(const Value& v) const {
  const std::string e = expected();
  const auto got = [&] {
    static const char* const kinds[] = {"boolean", "integer", "floating-point", "string", "array", "array"};
    return "expected " + e + ", got " + kinds[v.index()] + " " + text_cut(value_text(v));
  };
  const auto range_bad = [&](const std::string& what) { return what + " is out of range: expected " + e; };
  switch (type) {
    case Type::Number: {
      double d;
      if (const auto* i = std::get_if<std::int64_t>(&v)) d = static_cast<double>(*i);
      else if (const auto* x = std::get_if<double>(&v)) d = *x;
      else return got();
      return range.contains(d) ? "" : range_bad("value " + text_cut(value_text(v)));
    }
    case Type::Integer: {
      const auto* i = std::get_if<std::int64_t>(&v);
      if (!i) return got();
      const bool fits = *i <= std::numeric_limits<int>::max() && *i >= std::numeric_limits<int>::min();
      return fits && range.contains(static_cast<double>(*i)) ? "" : range_bad("value " + text_cut(value_text(v)));
    }
    case Type::Bool: return std::holds_alternative<bool>(v) ? "" : got();
    case Type::String: return std::holds_alternative<std::string>(v) ? "" : got();
    case Type::Choice: {
      const auto* s = std::get_if<std::string>(&v);
      if (!s) return got();
      return std::find(choices.begin(), choices.end(), *s) == choices.end() ? got() + did_you_mean(*s, choices) : "";
    }
    case Type::Numbers: {
      const auto* a = std::get_if<std::vector<double>>(&v);
      if (!a || (size && a->size() != size)) return got();
      for (double d : *a)
        if (!range.contains(d)) return range_bad("element " + value_text(d));
      return "";
    }
    case Type::Strings: {
      // An empty TOML array has no element type: it reads as numbers.
      if (const auto* a = std::get_if<std::vector<double>>(&v); a && a->empty()) return "";
      return std::holds_alternative<std::vector<std::string>>(v) ? "" : got();
    }
    case Type::Options: return "";
  }
  return "";
}

void Schema::add(const std::function<void(KeyVisitor&)>& visit) {
  Collector c(keys_);
  visit(c);
}

void Schema::set_default(const std::string& key, Value v) {
  for (KeySpec& s : keys_)
    if (s.name == key) {
      if (std::holds_alternative<std::int64_t>(v) && s.type == KeySpec::Type::Number)
        v = static_cast<double>(std::get<std::int64_t>(v));
      if (const std::string why = s.validate(v); !why.empty()) throw std::logic_error("default of " + key + ": " + why);
      s.fallback = std::move(v);
      return;
    }
  throw std::logic_error("set_default: no key " + key);
}

void Schema::set_derived(const std::string& key, const std::string& from) {
  for (KeySpec& s : keys_)
    if (s.name == key) {
      s.fallback.reset();
      s.from = from;
      return;
    }
  throw std::logic_error("set_derived: no key " + key);
}

void Schema::rename(const std::string& old_name, const std::string& new_name) { renames_[old_name] = new_name; }

const KeySpec* Schema::find(const std::string& name) const {
  for (const KeySpec& s : keys_)
    if (s.name == name && s.type != KeySpec::Type::Options) return &s;
  return nullptr;
}

const KeySpec* Schema::section_of(const std::string& name) const {
  for (const KeySpec& s : keys_)
    if (s.type == KeySpec::Type::Options && name.size() > s.name.size() + 1 &&
        name.compare(0, s.name.size(), s.name) == 0 && name[s.name.size()] == '.')
      return &s;
  return nullptr;
}

std::string Schema::suggest(const std::string& name) const {
  // Same last component first (spray.psi -> task.psi), then the nearest names by edit distance.
  std::vector<std::string> same, names;
  for (const KeySpec& s : keys_) {
    if (s.type == KeySpec::Type::Options) continue;
    if (last_part(s.name) == last_part(name)) same.push_back(s.name);
    names.push_back(s.name);
  }
  if (!same.empty() && same.size() <= 3) return join(same, ", ");
  return nearest_names(name, names);
}

std::string nearest_names(const std::string& name, const std::vector<std::string>& choices) {
  // At most 2 edits, or a quarter of the name: "--check" is not near "--help" (3 edits).
  // Case aside: task.PSI is task.psi, MODULATION is modulation (3 and 10 edits).
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 4);
  std::size_t best = limit + 1;
  std::vector<std::string> near;
  for (const std::string& c : choices) {
    const std::size_t d = edit_distance(ascii_lower(name), ascii_lower(c));
    if (d > limit) continue;
    if (d < best) {
      best = d;
      near = {c};
    } else if (d == best) {
      near.push_back(c);
    }
  }
  if (near.size() > 3) near.resize(3);
  return join(near, ", ");
}

std::string ascii_lower(std::string s) {
  for (char& ch : s)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  return s;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : sep) + e;
  return s;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& choices) {
  const std::string near = nearest_names(name, choices);
  return near.empty() ? "" : " (did you mean " + near + "?)";
}

void Schema::add_foreign(const Schema& other, const std::string& owner) {
  for (const KeySpec& s : other.keys_)
    if (!find(s.name) && s.type != KeySpec::Type::Options) foreign_.emplace(s.name, owner);
}

std::string Schema::foreign_owner(const std::string& name) const {
  const auto it = foreign_.find(name);
  return it == foreign_.end() ? "" : it->second;
}

}  // namespace sa

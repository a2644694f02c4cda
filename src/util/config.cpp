#include "util/config.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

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
  try {
    c.root_ = toml::parse(in, path);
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
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", text);  // a bare word: take it as a string
  }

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
  if (const auto* n = find(key); n && !file_.empty())
    return file_ + ":" + std::to_string(n->source().begin.line);
  return "default";
}

void Config::fail(const std::string& key, const std::string& what) const {
  throw InputError(origin(key) + ": key '" + key + "': " + what);
}

void Config::record(const std::string& key, nlohmann::json value) {
  read_[key] = true;
  nlohmann::json* j = &used_;
  for (const auto& p : split_key(key)) j = &(*j)[p];
  *j = std::move(value);
}

double Config::number(const std::string& key, const toml::node& n, const Range& r) const {
  double v;
  if (auto i = n.value_exact<int64_t>())
    v = static_cast<double>(*i);
  else if (auto d = n.value_exact<double>())
    v = *d;
  else
    fail(key, "expected " + r.describe() + ", got " + std::string(toml::impl::node_type_friendly_names[static_cast<int>(n.type())]));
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
    if (!n->is_integer()) fail(key, "expected an integer");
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
    if (!n->is_boolean()) fail(key, "expected true or false");
    v = **n->as_boolean();
  }
  record(key, v);
  return v;
}

std::string Config::get(const std::string& key, const char* fallback) {
  const toml::node* n = find(key);
  std::string v = fallback;
  if (n) {
    if (!n->is_string()) fail(key, "expected a string");
    v = **n->as_string();
  }
  record(key, v);
  return v;
}

std::string Config::get(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) {
  const std::string v = get(key, fallback.c_str());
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
    if (!a) fail(key, "expected an array of numbers");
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
    read_[key] = true;
    nlohmann::json* j = &used_[prefix][std::string(k.str())];
    if (auto s = v.value_exact<std::string>()) *j = *s;
    else if (auto i = v.value_exact<int64_t>()) *j = *i;
    else if (auto d = v.value_exact<double>()) *j = *d;
    else if (auto b = v.value_exact<bool>()) *j = *b;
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

#include "harness/sweep_file.hpp"

#include "harness/experiments.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <filesystem>
#include <functional>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "harness/atomic_file.hpp"
#include "util/hash.hpp"
#include "util/config.hpp"
#include "util/error.hpp"
#include "util/keys.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kTopKeys{"experiment", "description", "config", "seed", "repetitions", "seeds",
                                        "jobs",       "max_runs",    "base",   "grid", "cases",       "quick"};

class Parser {
 public:
  explicit Parser(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    std::string where = path_;
    if (n && n->source().begin.line > 0) where += ":" + std::to_string(n->source().begin.line);
    throw InputError(where + ": " + (key.empty() ? "" : "key '" + key + "': ") + what);
  }

  // The value as TOML text, e.g. "direct" -> "\"direct\"".
  static std::string text(const toml::node& n) {
    toml::table t;
    t.insert("v", n);
    std::ostringstream os;
    os << toml::toml_formatter(t, toml::format_flags::none);
    std::string s = os.str();
    s = s.substr(s.find('=') + 1);
    while (!s.empty() && (s.front() == ' ')) s.erase(s.begin());
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }

  void check_key(const toml::node& n, const std::string& key) const {
    bool ok = !key.empty() && key.front() != '.' && key.back() != '.' && key.find("..") == std::string::npos;
    for (char c : key) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
    if (!ok) fail(&n, key, "not a config key: expected letters, digits, '_', '-' and dots, e.g. modulation.eval");
  }

  // Leaves of a table as dotted keys (tables are descended into, arrays are values). One key in
  // two spellings ("task.psi" = ... beside [grid.task] psi = ...) is refused, as a config file
  // refuses it: otherwise the last would silently win.
  void leaves(const toml::table& t, const std::string& prefix,
              const std::function<void(const std::string&, const toml::node&)>& f) const {
    std::set<std::string> seen;
    leaves_into(t, prefix, f, seen);
  }
  void leaves_into(const toml::table& t, const std::string& prefix,
                   const std::function<void(const std::string&, const toml::node&)>& f,
                   std::set<std::string>& seen) const {
    for (const auto& [k, v] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const auto* sub = v.as_table()) {
        if (sub->empty()) fail(&v, key, "an empty table: expected config keys in it");
        leaves_into(*sub, key, f, seen);
      } else {
        check_key(v, key);
        if (!seen.insert(key).second)
          fail(&v, key, "given twice (as a dotted key and inside a table, e.g. \"task.psi\" and [grid.task] psi)");
        f(key, v);
      }
    }
  }

  std::vector<Assignment> assignments(const toml::node& n, const std::string& where) const {
    const toml::table* t = n.as_table();
    if (!t) fail(&n, where, "expected a table of config keys, e.g. [" + where + "] followed by key = value lines");
    std::vector<Assignment> out;
    leaves(*t, "", [&](const std::string& key, const toml::node& v) {
      config_key_check(v, where, key);
      out.push_back({key, text(v)});
    });
    return out;
  }

  // A sweep file's own key below a table header is in that table (TOML): `repetitions = 3` after
  // [base] was refused by the run as "unknown key 'repetitions'".
  void config_key_check(const toml::node& v, const std::string& where, const std::string& key) const {
    if (std::find(kTopKeys.begin(), kTopKeys.end(), key) != kTopKeys.end())
      fail(&v, where + "." + key,
           "a key of the sweep file itself, not a config key: put it above the first table header (in TOML "
           "every key after [" +
               where + "] belongs to it)");
  }

  std::int64_t integer(const toml::table& root, const std::string& key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi) const {
    const toml::node* n = root.get(key);
    if (!n) return fallback;
    if (!n->is_integer()) fail(n, key, "expected an integer >= " + std::to_string(lo));
    const std::int64_t v = **n->as_integer();
    if (v < lo || v > hi)
      fail(n, key,
           "value " + std::to_string(v) + " is out of range: expected an integer from " + std::to_string(lo) + " to " +
               std::to_string(hi));
    return v;
  }

  std::string string(const toml::table& root, const std::string& key) const {
    const toml::node* n = root.get(key);
    if (!n) return {};
    if (!n->is_string()) fail(n, key, "expected a string");
    return **n->as_string();
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Applies the [quick] table onto the top level: tables merge key by key, anything else replaces.
void merge_into(toml::table& dst, const toml::table& src) {
  for (const auto& [k, v] : src) {
    toml::node* d = dst.get(k.str());
    if (d && d->is_table() && v.is_table()) merge_into(*d->as_table(), *v.as_table());
    else dst.insert_or_assign(k, v);
  }
}

void check_top_keys(const Parser& p, const toml::table& t, const std::string& prefix, bool in_quick) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (key == "trials")  // before run.trials, grasping's trials were a sweep key
      p.fail(&v, prefix + key,
             "renamed: the trials of a run are the config key run.trials, one key for every experiment: "
             "put \"run.trials\" = N into [base] (or [grid], [[cases]])");
    // --quick makes the same sweep smaller: it cannot name another experiment.
    const auto not_in_quick = [](const std::string& s) {
      return s == "quick" || s == "description" || s == "experiment";
    };
    const bool known = std::find(kTopKeys.begin(), kTopKeys.end(), key) != kTopKeys.end();
    if (!known || (in_quick && not_in_quick(key))) {
      std::string list;
      for (const auto& s : kTopKeys)
        if (!in_quick || !not_in_quick(s)) list += (list.empty() ? "" : ", ") + s;
      p.fail(&v, prefix + key,
             (known ? "not allowed in [quick] (--quick makes the same sweep smaller); [quick] may hold: "
                    : "unknown key; a sweep file has: ") +
                 list + " (config keys of the experiment go into [base], [grid] or [[cases]])");
    }
  }
}

}  // namespace

std::string value_shortest(const std::string& t) {
  // toml++ writes a float with 17 digits, 0.3 as 0.29999999999999999: the shortest text reads back the same.
  if (t.find_first_of(".eE") == std::string::npos || t.find_first_of("\"'[") != std::string::npos) return t;
  try {
    if (const auto v = toml::parse("v = " + t)["v"].value_exact<double>()) {
      std::array<char, 32> buf{};
      const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), *v);
      std::string s(buf.data(), r.ptr);
      if (std::isfinite(*v) && s.find_first_of(".e") == std::string::npos) s += ".0";  // still a float
      return s;
    }
  } catch (const toml::parse_error&) {
  }
  return t;
}

std::string value_display(const std::string& t) {
  if (std::string s = value_shortest(t); s != t) return s;
  if (t.size() < 2 || (t.front() != '"' && t.front() != '\'') || t.back() != t.front()) return t;
  // A string as its value, its escapes read: runs.csv showed the scene a,b"c as a,b\"c.
  try {
    if (const auto v = toml::parse("v = " + t)["v"].value<std::string>()) return *v;
  } catch (const toml::parse_error&) {
  }
  return t.substr(1, t.size() - 2);
}

namespace {

toml::table sweep_toml(const std::string& path) {
  if (const std::string kind = path_kind(path, /*follow=*/true); kind != "a regular file")
    throw InputError("sweep file '" + path +
                     "': " + (kind == "nothing" ? "no such file" : "is " + kind + ", not a file") +
                     ": expected a sweep file (TOML), e.g. bench/fig6.toml");
  if (path_names_descriptor(path))
    throw InputError("sweep file '" + path +
                     "' names a file descriptor, not a file: a sweep is named after its file and a resume reads it "
                     "again by that name; give the file's own path");
  const std::string text = read_text(path);
  toml_refuse_unsafe(text, path);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(
        path + ":" + std::to_string(e.source().begin.line) + ": " +
        toml_error_what(text, e.source().begin.line, e.source().begin.column, std::string(e.description())));
  }
}

// Seeds: an explicit list, or `repetitions` consecutive seeds from `seed`.
std::vector<std::uint64_t> sweep_seeds(const Parser& p, const toml::table& root) {
  std::vector<std::uint64_t> seeds;
  if (const toml::node* n = root.get("seeds")) {
    if (root.get("seed") || root.get("repetitions"))
      p.fail(n, "seeds", "give either seeds = [...] or seed/repetitions, not both");
    const toml::array* a = n->as_array();
    if (!a || a->empty())
      p.fail(n, "seeds", "expected a non-empty list of non-negative integers, e.g. seeds = [1, 2, 3]");
    std::set<std::uint64_t> seen;
    for (const auto& e : *a) {
      // The bound of `seed` (2^53: a seed read back as a double, by JSON or pandas, stays itself).
      if (!e.is_integer() || **e.as_integer() < 0 || **e.as_integer() > (std::int64_t(1) << 53))
        p.fail(n, "seeds", "expected integers from 0 to 9007199254740992 (2^53, as seed), got " + Parser::text(e));
      const auto v = static_cast<std::uint64_t>(**e.as_integer());
      if (!seen.insert(v).second) p.fail(n, "seeds", "seed " + std::to_string(v) + " is listed twice");
      seeds.push_back(v);
    }
  } else {
    const std::int64_t seed = p.integer(root, "seed", 1, 0, std::int64_t(1) << 53);
    const std::int64_t reps = p.integer(root, "repetitions", 1, 1, 100000);
    for (std::int64_t i = 0; i < reps; ++i) seeds.push_back(static_cast<std::uint64_t>(seed + i));
  }
  return seeds;
}

std::vector<GridAxis> sweep_grid(const Parser& p, const toml::table& root) {
  std::vector<GridAxis> grid;
  const toml::node* n = root.get("grid");
  if (!n) return grid;
  const toml::table* t = n->as_table();
  if (!t) p.fail(n, "grid", "expected a table of lists, e.g. [grid] followed by mode = [\"direct\", \"modulation\"]");
  if (t->empty())
    p.fail(n, "grid", "the grid is empty: give at least one key with a list of values, or leave [grid] out");
  p.leaves(*t, "", [&](const std::string& key, const toml::node& v) {
    p.config_key_check(v, "grid", key);
    const toml::array* a = v.as_array();
    if (!a) p.fail(&v, "grid." + key, "expected a list of values, e.g. [" + Parser::text(v) + "]");
    if (a->empty()) p.fail(&v, "grid." + key, "the list is empty: expected at least one value");
    GridAxis axis{key, {}};
    std::set<std::string> seen;
    for (const auto& e : *a) {
      if (e.is_table()) p.fail(&v, "grid." + key, "expected values, got a table");
      const std::string t_e = Parser::text(e);
      // A number by its value: 1 and 1.0, 0.0 and -0.0 are one run's value (a config key takes both).
      std::string same = t_e;
      if (const auto* f = e.as_floating_point(); f && std::abs(**f) < 9007199254740992.0 && std::trunc(**f) == **f)
        same = std::to_string(static_cast<std::int64_t>(**f));
      if (!seen.insert(same).second) p.fail(&v, "grid." + key, "value " + t_e + " is listed twice");
      axis.values.push_back(t_e);
    }
    grid.push_back(std::move(axis));
  });
  return grid;
}

std::vector<std::vector<Assignment>> sweep_cases(const Parser& p, const toml::table& root,
                                                 const std::vector<GridAxis>& grid) {
  std::vector<std::vector<Assignment>> cases;
  std::map<std::string, std::size_t> seen;  // a case's sorted assignments -> its number (from 1)
  if (const toml::node* n = root.get("cases")) {
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables() || a->empty())
      p.fail(n, "cases", "expected one or more [[cases]] tables of config keys");
    for (const auto& e : *a) {
      auto c = p.assignments(e, "cases");
      if (c.empty()) p.fail(&e, "cases", "an empty case: give at least one config key");
      for (const auto& as : c)
        if (std::any_of(grid.begin(), grid.end(), [&](const GridAxis& g) { return g.key == as.key; }))
          p.fail(&e, "cases", "key '" + as.key + "' is in both [grid] and [[cases]]");
      // Two cases of the same keys and values are one run twice (as a grid value listed twice).
      std::vector<std::string> sets;
      sets.reserve(c.size());
      for (const auto& as : c) sets.push_back(as.set());
      std::sort(sets.begin(), sets.end());
      const std::string same = join(sets, ", ");
      if (const auto [it, added] = seen.emplace(same, cases.size() + 1); !added)
        p.fail(&e, "cases",
               "case " + std::to_string(cases.size() + 1) + " is case " + std::to_string(it->second) + " again (" +
                   text_cut(same) + ")");
      cases.push_back(std::move(c));
    }
  }
  if (cases.empty()) cases.emplace_back();
  return cases;
}

// The number of runs, from the sizes alone (before any run is built): a grid of 3 keys x 1000
// values is refused here, not after allocating 10^9 runs.
void sweep_size_check(const Parser& p, const toml::table& root, const SweepFile& s) {
  const std::int64_t max_runs = p.integer(root, "max_runs", kDefaultMaxRuns, 1, kMaxMaxRuns);
  std::int64_t n = static_cast<std::int64_t>(s.cases.size()) * static_cast<std::int64_t>(s.seeds.size());
  std::string sizes = std::to_string(s.cases.size()) + " case(s)";
  for (const auto& g : s.grid) {
    sizes += " x " + std::to_string(g.values.size()) + " (" + g.key + ")";
    n = n > max_runs ? n : n * static_cast<std::int64_t>(g.values.size());  // stops growing past the cap
  }
  sizes += " x " + std::to_string(s.seeds.size()) + " seed(s)";
  if (n > max_runs)
    throw InputError(s.path + ": the sweep has more than max_runs = " + std::to_string(max_runs) + " runs" +
                     (root.get("max_runs") ? "" : " (the default)") + ": " + sizes +
                     "; shrink the grid, or set max_runs = N at the top of the sweep file if that many are meant");
}

// The hash covers what defines the runs, including the config file's keys and values (not its
// comments or layout: a comment added there is the same sweep).
std::string sweep_hash(const SweepFile& s) {
  std::string canon = "experiment=" + s.experiment + "\n";
  if (!s.config.empty()) canon += "config=" + s.config_digest + "\n";
  for (const auto& a : s.base) canon += "base:" + a.set() + "\n";
  for (const auto& g : s.grid) {
    canon += "grid:" + g.key + "=";
    for (const auto& v : g.values) canon += v + "|";
    canon += "\n";
  }
  for (const auto& c : s.cases) {
    canon += "case:";
    for (const auto& a : c) canon += a.set() + ";";
    canon += "\n";
  }
  canon += "seeds:";
  for (auto v : s.seeds) canon += std::to_string(v) + ",";
  return hash_hex(canon);
}

}  // namespace

SweepFile sweep_file_load(const std::string& path, bool quick) {
  const Parser p(path);
  toml::table root = sweep_toml(path);
  check_top_keys(p, root, "", false);
  SweepFile s;
  s.path = path;
  s.name = fs::path(path).stem().string();
  s.quick = quick;
  if (const toml::node* q = root.get("quick")) {
    if (!q->is_table()) p.fail(q, "quick", "expected a table of overrides, e.g. [quick] followed by repetitions = 1");
    check_top_keys(p, *q->as_table(), "quick.", true);
    if (quick) merge_into(root, toml::table(*q->as_table()));
  }
  const toml::node* exp = root.get("experiment");
  std::string names;
  for (const auto& e : experiment_names()) names += (names.empty() ? "" : ", ") + e;
  if (!exp) throw InputError(path + ": missing required key 'experiment': expected one of " + names);
  s.experiment = p.string(root, "experiment");
  const auto& known = experiment_names();
  if (std::find(known.begin(), known.end(), s.experiment) == known.end())
    p.fail(exp, "experiment", "value '" + s.experiment + "' is not one of: " + names);
  s.description = p.string(root, "description");

  if (root.get("config")) {
    const std::string c = p.string(root, "config");
    const fs::path resolved = fs::path(c).is_absolute() ? fs::path(c) : fs::path(path).parent_path() / c;
    if (const std::string kind = path_kind(resolved.string(), /*follow=*/true); kind != "a regular file")
      p.fail(root.get("config"), "config",
             (kind == "nothing" ? "no such file '" + resolved.string() + "'"
                                : "'" + resolved.string() + "' is " + kind + ": expected a regular file") +
                 " (relative paths are taken from the sweep file's directory)");
    if (path_names_descriptor(resolved.string()))
      p.fail(root.get("config"), "config",
             "'" + resolved.string() + "' names a file descriptor, not a file: each run reads the config again by " +
                 "that name; give the file's own path");
    s.config = resolved.string();
  }

  s.seeds = sweep_seeds(p, root);
  s.jobs = static_cast<int>(p.integer(root, "jobs", 0, 1, 4096));

  if (const toml::node* n = root.get("base")) s.base = p.assignments(*n, "base");
  s.grid = sweep_grid(p, root);
  s.cases = sweep_cases(p, root, s.grid);
  sweep_size_check(p, root, s);
  if (!s.config.empty()) s.config_digest = sweep_config_digest(s.config);
  s.hash = sweep_hash(s);
  return s;
}

std::string sweep_config_digest(const std::string& config) {
  const Config c = Config::load(config);  // named: a range-for over a temporary's entries() dangles
  std::string values;
  for (const auto& [key, e] : c.entries()) values += key + "=" + value_text(e.value) + "\n";
  return hash_hex(values);
}

}  // namespace sa

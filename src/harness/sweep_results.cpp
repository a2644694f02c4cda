#include "harness/sweep_results.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "harness/atomic_file.hpp"
#include "harness/csv_table.hpp"
#include "util/clock.hpp"
#include "harness/sweep_dir.hpp"
#include "util/error.hpp"
#include "util/stats.hpp"

namespace sa {

namespace {

// The run's identity (episode/experiment.hpp record_identity) is no metric: runs.csv stays the same
// from one revision to the next (the machine context has the revision).
bool skipped_metric(const std::string& key) {
  return key == "config" || key == "seed" || key == "sabench" || key == "inputs" || key == "schema_version" ||
         key.rfind("paper_", 0) == 0;
}

// Scalar leaves of metrics.json with dotted names; arrays (per-trial lists) are left out.
void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::json>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (prefix.empty() && skipped_metric(it.key())) continue;
    if (it->is_object()) flatten(*it, key, out);
    else if (!it->is_array()) out.emplace_back(key, *it);
  }
}

std::string cell(const nlohmann::json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.is_null() ? "" : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";  // one line a row: a line break is a space
  for (char c : s) q += c == '"' ? std::string("\"\"") : c == '\n' || c == '\r' ? std::string(" ") : std::string(1, c);
  return q + "\"";
}

// Appends keys not seen yet, keeping first-appearance order.
void add_columns(std::vector<std::string>& cols, const std::vector<std::string>& keys) {
  for (const auto& k : keys)
    if (std::find(cols.begin(), cols.end(), k) == cols.end()) cols.push_back(k);
}

// The runs' table: one row per record with its flattened metrics, and the columns in order of
// first appearance, split into what the runs computed and what the clocks measured.
struct Row {
  const nlohmann::json* rec;
  std::map<std::string, nlohmann::json> metrics;
};
struct RunsTable {
  std::vector<Row> rows;
  std::vector<std::string> param_cols, value_cols, timing_cols;
};

RunsTable runs_table(const std::string& dir, const std::vector<nlohmann::json>& records) {
  RunsTable t;
  std::vector<std::string> metric_cols;
  for (const auto& rec : records) {
    Row row{&rec, {}};
    std::vector<std::string> keys;
    for (const auto& p : rec["params"]) keys.push_back(p[0].get<std::string>());
    add_columns(t.param_cols, keys);
    keys.clear();
    if (rec.value("status", "") != "failed") {
      const std::string text = read_text(dir + "/runs/" + rec["id"].get<std::string>() + "/metrics.json");
      const auto m = nlohmann::json::parse(text, nullptr, false);
      if (m.is_object()) {
        std::vector<std::pair<std::string, nlohmann::json>> flat;
        flatten(m, "", flat);
        for (auto& [k, v] : flat) {
          keys.push_back(k);
          row.metrics[k] = v;
        }
      }
    }
    // A metric that repeats a varied parameter (e.g. spray's "mode") would be a second column of
    // the same name.
    keys.erase(std::remove_if(keys.begin(), keys.end(),
                              [&](const std::string& k) {
                                return std::find(t.param_cols.begin(), t.param_cols.end(), k) != t.param_cols.end();
                              }),
               keys.end());
    add_columns(metric_cols, keys);
    t.rows.push_back(std::move(row));
  }
  // What the runs computed, and what the clocks measured (util/clock.hpp is_timing_name), so a
  // rerun leaves runs.csv byte-identical on any machine.
  for (const auto& c : metric_cols) (is_timing_name(c) ? t.timing_cols : t.value_cols).push_back(c);
  return t;
}

std::string runs_csv(const RunsTable& t) {
  std::string csv = "run,status";
  for (const auto& c : t.param_cols) (csv += ",") += cell(c);
  csv += ",seed";
  for (const auto& c : t.value_cols) (csv += ",") += cell(c);
  csv += ",error\n";
  for (const auto& row : t.rows) {
    const auto& rec = *row.rec;
    std::map<std::string, std::string> params;
    for (const auto& p : rec["params"]) params[p[0].get<std::string>()] = p[2].get<std::string>();
    csv += rec["id"].get<std::string>() + "," + rec.value("status", "");
    for (const auto& c : t.param_cols) (csv += ",") += params.count(c) ? cell(params[c]) : "";
    (csv += ",") += rec["seed"].dump();
    for (const auto& c : t.value_cols) (csv += ",") += row.metrics.count(c) ? cell(row.metrics.at(c)) : "";
    ((csv += ",") += cell(rec.value("error", ""))) += "\n";
  }
  return csv;
}

std::string runs_timing_csv(const RunsTable& t) {
  std::string tcsv = "run";
  for (const auto& c : t.timing_cols) (tcsv += ",") += cell(c);
  tcsv += ",wall_s,host,date,load_avg_1min\n";
  for (const auto& row : t.rows) {
    const auto& rec = *row.rec;
    tcsv += rec["id"].get<std::string>();
    for (const auto& c : t.timing_cols) (tcsv += ",") += row.metrics.count(c) ? cell(row.metrics.at(c)) : "";
    const nlohmann::json ctx = rec.value("context", nlohmann::json::object());
    const nlohmann::json load = ctx.value("load_avg", nlohmann::json::array());
    ((tcsv += ",") += cell(rec.value("wall_s", nlohmann::json()))) += ",";
    (tcsv += cell(rec.value("host", ""))) += ",";
    (tcsv += cell(ctx.value("date", ""))) += ",";
    (tcsv += load.empty() ? "" : cell(load[0])) += "\n";
  }
  return tcsv;
}

// Groups of runs with equal parameters, in order of first appearance.
using Groups = std::vector<std::pair<std::string, std::vector<const Row*>>>;
Groups run_groups(const RunsTable& t) {
  Groups groups;
  for (const auto& row : t.rows) {
    const std::string g = row.rec->at("params").dump();
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& e) { return e.first == g; });
    if (it == groups.end()) groups.push_back({g, {&row}});
    else it->second.push_back(&row);
  }
  return groups;
}

// Per group, the statistics of every numeric metric in cols over its finished runs.
nlohmann::json group_stats(const Groups& groups, const std::vector<std::string>& cols) {
  nlohmann::json jg = nlohmann::json::array();
  for (const auto& [key, members] : groups) {
    nlohmann::json params = nlohmann::json::object();
    for (const auto& p : members.front()->rec->at("params")) params[p[0].get<std::string>()] = p[2];
    nlohmann::json seeds = nlohmann::json::array(), stats = nlohmann::json::object();
    int n_ok = 0;
    for (const Row* r : members) {
      seeds.push_back(r->rec->at("seed"));
      n_ok += r->rec->value("status", "") != "failed";
    }
    for (const auto& c : cols) {
      std::vector<double> v;
      for (const Row* r : members) {
        auto it = r->metrics.find(c);
        if (it == r->metrics.end()) continue;
        if (it->second.is_number() || it->second.is_boolean()) {
          const double x = it->second.is_boolean() ? (it->second.get<bool>() ? 1.0 : 0.0) : it->second.get<double>();
          if (std::isfinite(x)) v.push_back(x);
        }
      }
      if (v.empty()) continue;
      if (v.size() == 1) {  // one run: its value; a spread of one value says nothing
        stats[c] = {{"mean", v[0]}, {"n", 1}};
        continue;
      }
      stats[c] = {{"mean", stats_mean(v)}, {"median", stats_median(v)},
                  {"std", stats_std(v)},   {"min", *std::min_element(v.begin(), v.end())},
                  {"max", stats_max(v)},   {"n", v.size()}};
    }
    nlohmann::json g = {{"params", params}, {"runs", members.size()}, {"finished", n_ok}, {"seeds", seeds}};
    // The group's method (metrics.json "method": its mode and variant), for the tables' labels.
    if (const auto it = members.front()->metrics.find("method"); it != members.front()->metrics.end())
      g["method"] = it->second;
    g["metrics"] = stats;
    jg.push_back(std::move(g));
  }
  return jg;
}

// Where the timings were measured: each distinct machine (and build) with the runs it ran.
nlohmann::json machine_contexts(const RunsTable& t) {
  nlohmann::json contexts = nlohmann::json::array();
  for (const auto& row : t.rows) {
    nlohmann::json c = row.rec->value("context", nlohmann::json::object());
    for (const char* k : {"date", "load_avg"}) c.erase(k);  // per run, in runs_timing.csv
    auto it =
        std::find_if(contexts.begin(), contexts.end(), [&](const nlohmann::json& e) { return e["machine"] == c; });
    if (it == contexts.end()) contexts.push_back({{"machine", c}, {"runs", nlohmann::json::array()}});
    it = std::find_if(contexts.begin(), contexts.end(), [&](const nlohmann::json& e) { return e["machine"] == c; });
    (*it)["runs"].push_back(row.rec->at("id"));
  }
  return contexts;
}

// Indented JSON with every leaf (an object or array of scalars only, e.g. one metric's
// {"mean", "n", ...}) on one line: summaries are the bulk of a reference, and one line a metric
// keeps them small and their diffs readable.
void json_dump_lines(const nlohmann::json& j, int depth, std::string& out) {
  const bool leaf =
      j.is_primitive() || std::none_of(j.begin(), j.end(), [](const nlohmann::json& v) { return v.is_structured(); });
  if (leaf || j.empty()) {
    out += j.dump();
    return;
  }
  const std::string pad(depth + 1, ' ');
  const bool object = j.is_object();
  out += object ? "{\n" : "[\n";
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it != j.begin()) out += ",\n";
    out += pad;
    if (object) out += nlohmann::json(it.key()).dump() + ": ";
    json_dump_lines(*it, depth + 1, out);
  }
  out += '\n';
  out.append(depth, ' ');
  out += object ? '}' : ']';
}

std::string json_dump_lines(const nlohmann::json& j) {
  std::string out;
  json_dump_lines(j, 0, out);
  return out;
}
}  // namespace

namespace {

// The sweep's identity and run counts, shared by summary.json and summary_timing.json.
nlohmann::json summary_identity(const std::optional<nlohmann::json>& info, const RunsTable& t) {
  int finished = 0, failed = 0, stopped = 0;
  for (const auto& row : t.rows) {
    const std::string st = row.rec->value("status", "");
    finished += st != "failed";
    failed += st == "failed";
    stopped += st == "stopped";
  }
  return {{"sweep", info ? info->value("sweep", "") : ""},
          {"quick", info ? info->value("quick", false) : false},
          {"hash", info ? info->value("hash", "") : ""},
          {"experiment", info ? info->value("experiment", "") : ""},
          {"runs",
           {{"total", info ? info->value("runs", 0) : 0},
            {"finished", finished},
            {"stopped", stopped},
            {"failed", failed}}}};
}

nlohmann::json summary_make(const std::optional<nlohmann::json>& info, const RunsTable& t) {
  nlohmann::json summary = summary_identity(info, t);
  summary["groups"] = group_stats(run_groups(t), t.value_cols);
  return summary;
}

// A runs.csv cell as metrics.json had it: a number or boolean as JSON reads it, else the text.
nlohmann::json csv_value(const std::string& s) {
  auto v = nlohmann::json::parse(s, nullptr, false);
  return v.is_number() || v.is_boolean() ? v : nlohmann::json(s);
}

}  // namespace

void sweep_results_write(const std::string& dir) {
  const auto info = sweep_dir_info(dir);
  const std::vector<nlohmann::json> records = run_records(dir);
  const RunsTable t = runs_table(dir, records);
  write_text_atomic(dir + "/runs.csv", runs_csv(t));
  write_text_atomic(dir + "/runs_timing.csv", runs_timing_csv(t));
  write_text_atomic(dir + "/summary.json", json_dump_lines(summary_make(info, t)) + "\n");
  nlohmann::json timing = summary_identity(info, t);
  timing["contexts"] = machine_contexts(t);
  timing["groups"] = group_stats(run_groups(t), t.timing_cols);
  write_text_atomic(dir + "/summary_timing.json", json_dump_lines(timing) + "\n");
}

nlohmann::json sweep_summary(const std::string& dir) {
  const std::string path = dir + "/runs.csv";
  const CsvTable csv = csv_table_read(path);
  // run, status, the varied parameters, seed, the metrics, error (runs_csv).
  const auto& h = csv.header;
  const auto seed = std::find(h.begin(), h.end(), "seed");
  if (h.size() < 4 || h[0] != "run" || h[1] != "status" || seed == h.end() || h.back() != "error" || csv.open_quote)
    throw InputError("'" + path + "' is not what a sweep writes (run,status,...,seed,...,error rows)");
  const auto i_seed = static_cast<std::size_t>(seed - h.begin());
  std::vector<nlohmann::json> records;
  records.reserve(csv.rows.size());  // Row keeps a pointer to its record
  RunsTable t;
  t.param_cols.assign(h.begin() + 2, seed);
  t.value_cols.assign(seed + 1, h.end() - 1);
  for (const auto& cells : csv.rows) {
    if (cells.size() != h.size())
      throw InputError("'" + path + "' row " + cells[0] + " has " + std::to_string(cells.size()) + " of " +
                       std::to_string(h.size()) + " cells");
    nlohmann::json params = nlohmann::json::array();
    for (std::size_t i = 2; i < i_seed; ++i)  // a run's own parameters: the cells it gives
      if (!cells[i].empty()) params.push_back({h[i], nullptr, cells[i]});
    records.push_back({{"id", cells[0]}, {"status", cells[1]}, {"params", params}, {"seed", csv_value(cells[i_seed])}});
    Row row{&records.back(), {}};
    for (std::size_t i = i_seed + 1; i + 1 < h.size(); ++i)
      if (!cells[i].empty()) row.metrics[h[i]] = csv_value(cells[i]);
    t.rows.push_back(std::move(row));
  }
  return summary_make(sweep_dir_info(dir), t);
}

}  // namespace sa

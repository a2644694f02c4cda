#include "harness/compare.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "harness/atomic_file.hpp"
#include "harness/csv_table.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

// What compare reads of a sweep, and a reference keeps. summary.json is left out: it is derived
// from runs.csv (sweep_summary rebuilds it there: sabench.load), and was half the reference.
constexpr const char* kSweepFiles[] = {"sweep.json", "runs.csv", "runs_timing.csv", "summary_timing.json"};

// A CSV table keyed by its first column (the run id).
struct Table {
  std::vector<std::string> header;
  std::map<std::string, std::vector<std::string>> rows;
  int lines = 0;            // data rows read (a repeated run id counts twice)
  bool open_quote = false;  // the text ends inside a quoted cell: cut off
};

Table table_load(const std::string& path) {
  CsvTable c = csv_table_read(path);
  Table t;
  t.header = std::move(c.header);
  t.lines = static_cast<int>(c.rows.size());
  t.open_quote = c.open_quote;
  for (auto& row : c.rows) t.rows[row[0]] = std::move(row);
  return t;
}

// What makes the sweep directory dir (of `who`: "the reference", "the run") less than a complete
// sweep result: one line each, none when complete. A compare that skipped what is missing would
// call a cut-off reference a match.
std::vector<std::string> sweep_incomplete(const std::string& dir, const std::string& who) {
  std::vector<std::string> out;
  const auto j = nlohmann::json::parse(read_text(dir + "/sweep.json"), nullptr, false);
  if (!j.is_object() || !j.contains("hash") || !j["hash"].is_string() || !j.contains("runs") ||
      !j["runs"].is_number_unsigned()) {
    out.push_back(who + "'s sweep.json is not what a sweep writes (a JSON object with hash and runs)");
    return out;
  }
  const auto runs = j["runs"].get<std::size_t>();
  for (const char* f : kSweepFiles)
    if (!fs::is_regular_file(dir + "/" + f)) out.push_back(who + " lacks " + f);
  if (const std::string f = dir + "/summary_timing.json";
      fs::is_regular_file(f) && !nlohmann::json::parse(read_text(f), nullptr, false).is_object())
    out.push_back(who + "'s summary_timing.json is not what a sweep writes (a JSON object)");
  for (const char* f : {"runs.csv", "runs_timing.csv"}) {
    const std::string path = dir + "/" + f;
    if (!fs::is_regular_file(path)) continue;
    const Table t = table_load(path);
    const std::string name = who + "'s " + f;
    if (t.header.empty() || t.header[0] != "run") {
      out.push_back(name + " has no header row");
      continue;
    }
    if (t.open_quote) out.push_back(name + " is cut off inside a quoted cell");
    if (t.rows.size() != runs || static_cast<std::size_t>(t.lines) != runs)
      out.push_back(name + " has " + std::to_string(t.lines) + " rows (" + std::to_string(t.rows.size()) +
                    " runs) of the sweep's " + std::to_string(runs));
    for (const auto& [run, row] : t.rows)
      if (row.size() != t.header.size()) {
        out.push_back(name + " row " + run + " has " + std::to_string(row.size()) + " of " +
                      std::to_string(t.header.size()) + " cells (cut off)");
        break;
      }
  }
  return out;
}

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

nlohmann::json sweep_info(const std::string& dir) {
  auto j = nlohmann::json::parse(read_text(dir + "/sweep.json"), nullptr, false);
  return j.is_object() ? j : nlohmann::json::object();
}

// What differs between two sweep.json of one name (their hashes differ): the --quick form, the
// first line of the sweep file that differs, or else a file it names (config = ...).
std::string sweep_change(const nlohmann::json& run, const nlohmann::json& ref) {
  const auto text = [](const nlohmann::json& j, const char* k) {
    return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : std::string();
  };
  std::string why = "the sweep's hash is " + text(run, "hash") + " in the run, " + text(ref, "hash") +
                    " in the reference (the runs it defines differ): ";
  const bool qa = run.value("quick", false), qb = ref.value("quick", false);
  if (qa != qb) return why + "the " + (qa ? "run" : "reference") + " is the sweep's --quick form";
  std::istringstream a(text(run, "text")), b(text(ref, "text"));
  std::string la, lb;
  for (int n = 1;; ++n) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) break;
    if (!ga) la = "(end of file)";
    if (!gb) lb = "(end of file)";
    if (la != lb)
      return why + "line " + std::to_string(n) + " of the sweep file is '" + text_cut(la, 80) + "' in the run, '" +
             text_cut(lb, 80) + "' in the reference";
  }
  return why + "the sweep file's text is the same: a file it names (config = ...) changed";
}

// The sweep directories of a reproduce root: those with a sweep.json.
std::vector<std::string> sweeps_of(const std::string& root) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec))
    if (e.is_directory() && fs::exists(e.path() / "sweep.json")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

SweepComparison compare_sweep(const std::string& name, const std::string& fresh, const std::string& ref,
                              const CompareOptions& o) {
  SweepComparison c;
  c.sweep = name;
  const std::string a = fresh + "/" + name, b = ref + "/" + name;
  const bool in_new = fs::exists(a + "/sweep.json"), in_ref = fs::exists(b + "/sweep.json");
  // The side there is shows its runs (the table said 0 / 0 for a new sweep of 2 runs).
  const auto rows = [](const std::string& dir) {
    const std::string f = dir + "/runs.csv";
    return fs::is_regular_file(f) ? static_cast<int>(table_load(f).rows.size()) : 0;
  };
  if (!in_ref) {
    c.status = "new (no reference)";
    c.missing.push_back("the reference has no sweep " + name);
    if (in_new) c.runs_new = rows(a);
    return c;
  }
  if (!in_new) {
    c.runs_ref = rows(b);
    c.status = "not run";
    c.missing.push_back("the run has no sweep " + name);
    return c;
  }
  if (const auto ia = sweep_info(a), ib = sweep_info(b); ia.value("hash", "") != ib.value("hash", "")) {
    c.status = "sweep changed";  // another sweep file (or its --quick form): nothing to compare
    // A sweep.json without its hash is no other sweep: it is not what a sweep writes.
    for (const auto& [j, dir, who] : {std::tuple(ia, a, "the run"), std::tuple(ib, b, "the reference")})
      if (!j.contains("hash") || !j["hash"].is_string())
        for (auto& m : sweep_incomplete(dir, who)) c.missing.push_back(std::move(m));
    if (c.missing.empty()) c.differences.push_back(sweep_change(ia, ib));
    return c;
  }
  c.status = "compared";
  for (auto& m : sweep_incomplete(b, "the reference")) c.missing.push_back(std::move(m));
  for (auto& m : sweep_incomplete(a, "the run")) c.missing.push_back(std::move(m));
  const Table tn = table_load(a + "/runs.csv"), tr = table_load(b + "/runs.csv");
  c.runs_new = static_cast<int>(tn.rows.size());
  c.runs_ref = static_cast<int>(tr.rows.size());
  std::map<std::string, std::size_t> col_new;
  for (std::size_t i = 0; i < tn.header.size(); ++i) col_new[tn.header[i]] = i;
  // A column either side lacks is a value not compared: named once, not per run.
  const std::set<std::string> cols_ref(tr.header.begin(), tr.header.end());
  for (const auto& col : tr.header)
    if (!col_new.count(col))
      c.missing.push_back("column '" + col + "' is in the reference's runs.csv, not in the run's");
  for (const auto& col : tn.header)
    if (!cols_ref.count(col))
      c.missing.push_back("column '" + col + "' is in the run's runs.csv, not in the reference's");
  for (const auto& [run, nrow] : tn.rows)
    if (!tr.rows.count(run)) c.missing.push_back("run " + run + " is in the run, not in the reference");
  for (const auto& [run, rrow] : tr.rows) {
    const auto it = tn.rows.find(run);
    if (it == tn.rows.end()) {
      ++c.runs_missing;
      c.missing.push_back("run " + run + " is in the reference, not in the run");
      continue;
    }
    for (std::size_t i = 1; i < tr.header.size() && i < rrow.size(); ++i) {
      const std::string& col = tr.header[i];
      const auto ci = col_new.find(col);
      if (col == "error" || ci == col_new.end()) continue;
      const std::string nv = ci->second < it->second.size() ? it->second[ci->second] : "(none)";
      const std::string& rv = rrow[i];
      const bool digest = col.size() >= 6 && col.compare(col.size() - 6, 6, "digest") == 0;
      if (digest) {
        (nv == rv ? c.digests_equal : c.digests_differ)++;
        continue;
      }
      double x = 0, y = 0;
      const bool numbers = number(nv, x) && number(rv, y);
      // One number in two spellings is equal: 0.005 and 0.0050000000000000001 (a parameter's cell
      // before sabench wrote the shortest text) are one double.
      if (nv == rv || (numbers && x == y)) {
        ++c.values_equal;
      } else if (numbers && std::abs(x - y) <= o.abs_tol + o.rel_tol * std::max(std::abs(x), std::abs(y))) {
        ++c.values_within;
      } else {
        ++c.values_differ;
        if (c.differences.size() < 10)
          c.differences.push_back("run " + run + " " + col + ": " + (rv.empty() ? "''" : rv) + " (reference) vs " +
                                  (nv.empty() ? "''" : nv));
      }
    }
  }
  // Timings: the medians, as ratios.
  const Table un = table_load(a + "/runs_timing.csv"), ur = table_load(b + "/runs_timing.csv");
  std::map<std::string, std::size_t> ucol;
  for (std::size_t i = 0; i < un.header.size(); ++i) ucol[un.header[i]] = i;
  for (const auto& [run, rrow] : ur.rows) {
    const auto it = un.rows.find(run);
    if (it == un.rows.end()) continue;
    for (std::size_t i = 1; i < ur.header.size() && i < rrow.size(); ++i) {
      const std::string& col = ur.header[i];
      if (col.find("median") == std::string::npos) continue;
      const auto ci = ucol.find(col);
      double x = 0, y = 0;
      if (ci == ucol.end() || ci->second >= it->second.size() || !number(it->second[ci->second], x) ||
          !number(rrow[i], y) || !(x > 0) || !(y > 0)) {
        ++c.timings_skipped;  // said in a line, not left out of the count in silence
        continue;
      }
      (x / y <= o.timing_band && y / x <= o.timing_band ? c.timings_in_band : c.timings_out)++;
    }
  }
  return c;
}

}  // namespace

bool Comparison::matches() const {
  for (const auto& s : sweeps)
    if (s.status != "compared" || s.values_differ || s.runs_missing || !s.missing.empty()) return false;
  return !sweeps.empty();
}

std::string Comparison::markdown() const {
  std::string out =
      "| sweep | status | runs (new / reference) | values equal | within tolerance | differ | trajectories identical | "
      "timings within the band |\n|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const auto& s : sweeps) {
    // The sweep's folder name as a cell: a '|' in it split the row, a control character shown escaped.
    std::string name;
    for (const char ch : text_cut(s.sweep, 255)) name += ch == '|' ? std::string("\\|") : std::string(1, ch);
    std::snprintf(line, sizeof(line), " | %s | %d / %d%s | %d | %d | %d | %d of %d | %d of %d |\n", s.status.c_str(),
                  s.runs_new, s.runs_ref, s.runs_missing ? " (missing some)" : "", s.values_equal, s.values_within,
                  s.values_differ, s.digests_equal, s.digests_equal + s.digests_differ, s.timings_in_band,
                  s.timings_in_band + s.timings_out);
    out += "| " + name + line;
  }
  for (const auto& s : sweeps) {
    if (s.timings_skipped)
      out += "- " + text_cut(s.sweep, 255) + ": " + std::to_string(s.timings_skipped) +
             " timing medians not compared (no positive number on one side: NaN, empty or 0)\n";
    for (std::size_t i = 0; i < s.missing.size() && i < 10; ++i)
      out += "- " + text_cut(s.sweep, 255) + ": missing: " + s.missing[i] + "\n";
    if (s.missing.size() > 10)
      out += "- " + text_cut(s.sweep, 255) + ": missing: " + std::to_string(s.missing.size() - 10) + " more\n";
    for (const auto& d : s.differences) out += "- " + text_cut(s.sweep, 255) + ": " + d + "\n";
  }
  out += matches()
             ? "\n**Verdict: the results match the reference** (values equal or within tolerance, nothing missing).\n"
             : "\n**Verdict: the results DIFFER from the reference** (see the table and the lines above).\n";
  return out;
}

std::vector<DirLock> compare_lock(const std::string& root) {
  std::vector<DirLock> locks;
  for (const auto& n : sweeps_of(root)) locks.push_back(sweep_dir_lock_input(root + "/" + n, "compare"));
  return locks;
}

DirLock reference_lock(const std::string& ref, bool update) {
  const int fd = open(ref.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return {};  // a first reference (or no directory: refused by the checks)
  if (flock(fd, (update ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
    const int err = errno;
    close(fd);
    if (err == EWOULDBLOCK)
      throw InputError("compare: the reference '" + ref +
                       "' is in use: another sabench compare --update is replacing it" +
                       (update ? std::string(", or a compare reading it") : std::string()) + "; wait for it to end");
    throw RuntimeError("compare: the reference '" + ref + "': cannot lock: " + std::strerror(err));
  }
  return DirLock(fd);
}

void compare_root_check(const std::string& root) {
  if (fs::exists(root + "/sweep.json"))
    throw InputError("compare: '" + root +
                     "' is a sweep directory, not a root of sweep directories: compare takes roots that hold "
                     "sweeps by name (ROOT/NAME/sweep.json, as reproduce --out writes), one for the run and one "
                     "for the reference");
}

Comparison reference_compare(const std::string& fresh, const std::string& ref, const CompareOptions& o) {
  if (!fs::is_directory(fresh)) throw InputError("compare: '" + fresh + "' is not a directory");
  if (!fs::is_directory(ref)) throw InputError("compare: the reference '" + ref + "' is not a directory");
  std::vector<std::string> names = sweeps_of(fresh);
  for (const auto& n : sweeps_of(ref))
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  if (names.empty()) throw InputError("compare: neither '" + fresh + "' nor '" + ref + "' holds sweep results");
  Comparison c;
  for (const auto& n : names) c.sweeps.push_back(compare_sweep(n, fresh, ref, o));
  return c;
}

bool is_reference(const std::string& dir) {
  const std::string ref = reference_holding(dir);
  return !ref.empty() && ref == path_real(dir);
}

namespace {

// Names in a reference root that a fresh run provides (the rest, e.g. microbench/ and baseline/,
// is carried over from the old reference).
bool from_run(const std::string& name) {
  return name == "REPORT.md" || name == "reproduce.json" || name == "figures" || name == "scenes" ||
         name == kReferenceMarker;
}

}  // namespace

void reference_write(const std::string& fresh, const std::string& ref, const std::function<void()>& committed) {
  // Everything is checked before anything is written: the run complete, the two apart, ref a
  // reference (or new), so that a bad update leaves the reference exactly as it was.
  if (!fs::is_directory(fresh)) throw InputError("compare --update: '" + fresh + "' is not a directory");
  const std::vector<std::string> names = sweeps_of(fresh);
  if (names.empty()) throw InputError("compare --update: '" + fresh + "' holds no sweep results");
  if (!path_inside(fresh, ref).empty() || !path_inside(ref, fresh).empty() || path_real(fresh) == path_real(ref))
    throw InputError("compare --update: the run '" + fresh + "' and the reference '" + ref +
                     "' are the same directory or one is inside the other: a reference is made from another run; "
                     "nothing was changed");
  for (const auto& n : names)
    if (const auto miss = sweep_incomplete(fresh + "/" + n, "the run's sweep " + n); !miss.empty())
      throw InputError("compare --update: " + miss.front() + " ('" + fresh + "/" + n +
                       "'): a reference is made from complete sweeps only; nothing was changed");
  // figures/ and scenes/ are copied: only files and directories (a link may loop or name a device).
  for (const char* d : {"figures", "scenes"}) {
    const fs::path dir = fs::path(fresh) / d;
    std::error_code ec;
    const fs::file_type top = fs::symlink_status(dir, ec).type();
    if (top == fs::file_type::not_found) continue;
    if (top != fs::file_type::directory)
      throw InputError("compare --update: '" + dir.string() + "' is " + path_kind(dir.string()) +
                       ": expected a directory; nothing was changed");
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      const fs::file_type t = it->symlink_status(ec).type();
      if (t != fs::file_type::regular && t != fs::file_type::directory)
        throw InputError("compare --update: '" + it->path().string() + "' is " + path_kind(it->path().string()) +
                         ": a reference holds only files and directories; nothing was changed");
    }
    if (ec) throw InputError("compare --update: cannot read '" + dir.string() + "': " + ec.message());
  }
  // The new reference is built beside the old one and replaces it whole (OutputDir commit).
  const bool existed = fs::exists(ref);
  OutputDir out(ref, OutputKind::Reference);
  // A write that fails (a full disk) leaves the old reference as it was: the new one is only beside it.
  try {
    std::error_code ec;
    if (fs::is_directory(ref))
      for (const auto& e : fs::directory_iterator(ref, ec)) {
        const std::string name = e.path().filename().string();
        if (from_run(name) || fs::exists(e.path() / "sweep.json")) continue;  // a sweep the run replaces or drops
        tree_copy(e.path().string(), out.file(name));
      }
    for (const auto& n : names) {
      const fs::path to = out.file(n);
      fs::create_directories(to, ec);
      for (const char* f : kSweepFiles) {
        std::string text = read_text(fresh + "/" + n + "/" + f);
        if (std::string(f) == "sweep.json") {  // the sweep file as the checkout names it, not this machine's path
          auto j = nlohmann::json::parse(text);
          j["file"] = "bench/" + n + ".toml";
          text = j.dump(2) + "\n";
        }
        write_text((to / f).string(), text);
      }
      // What the figures need beyond the tables (scripts/make-figures writes it), so that the
      // reference rebuilds them: `scripts/make-figures results`.
      if (const std::string fd = fresh + "/" + n + "/figure_data.json"; fs::is_regular_file(fd))
        write_text((to / "figure_data.json").string(), read_text(fd));
    }
    for (const char* f : {"REPORT.md", "reproduce.json"})
      if (fs::exists(fresh + "/" + f)) write_text(out.file(f), read_text(fresh + "/" + f));
    for (const char* d : {"figures", "scenes"})
      if (fs::is_directory(fresh + "/" + d)) tree_copy(fresh + "/" + d, out.file(d));
    write_text(out.file(kReferenceMarker),
               std::string(kReferenceMarkerText) +
                   " (sabench compare --update): per sweep its runs.csv (what the runs computed), runs_timing.csv "
                   "and summary_timing.json (what the clocks measured), the figures and REPORT.md. A sweep's "
                   "summary.json is not kept: sabench.load rebuilds it from runs.csv. `scripts/run` compares a fresh "
                   "run with it; nothing runs into it.\n");
  } catch (const RuntimeError& e) {
    throw RuntimeError(std::string(e.what()) + "; the reference '" + ref +
                       (existed ? "' is as it was" : "' was not made"));
  }
  const SignalsBlocked held;  // a signal in the swap or after it acts once `committed` is done
  out.commit();
  if (committed) committed();
}

}  // namespace sa

#include "harness/sweep_dir.hpp"

#include <algorithm>
#include <filesystem>

#include "harness/atomic_file.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

std::optional<nlohmann::json> read_json(const std::string& path) {
  const std::string text = read_text(path);
  if (text.empty()) return std::nullopt;
  auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

}  // namespace

std::optional<nlohmann::json> sweep_dir_info(const std::string& dir) { return read_json(dir + "/sweep.json"); }

void sweep_dir_open(const std::string& dir, const SweepFile& s, int n_runs, bool fresh) {
  std::error_code ec;
  if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError("--out '" + dir + "': exists and is not a directory");
  if (fresh) {
    for (const char* f : {"sweep.json", "runs.csv", "summary.json"}) fs::remove(fs::path(dir) / f, ec);
    for (const char* d : {"runs", "logs"}) fs::remove_all(fs::path(dir) / d, ec);
  }
  if (auto info = sweep_dir_info(dir)) {
    if (info->value("hash", "") != s.hash)
      throw InputError("--out '" + dir + "' holds the results of a different sweep (" + info->value("sweep", "?") +
                       ", hash " + info->value("hash", "?") + "); " + s.path + (s.quick ? " --quick" : "") +
                       " now has hash " + s.hash +
                       ". Results of two sweep definitions are never mixed: pass another --out, or --fresh to "
                       "discard the old results");
    // A sweep killed with SIGKILL cannot discard its children's work: they die (PR_SET_PDEATHSIG)
    // leaving OutputDir's hidden ".ID.partial-PID" / ".ID.old-PID" siblings: removed so a rerun
    // starts clean.
    output_dir_remove_stale(dir + "/runs");
    return;
  }
  fs::create_directories(fs::path(dir) / "runs", ec);
  if (!ec) fs::create_directories(fs::path(dir) / "logs", ec);
  if (ec) throw RuntimeError("--out '" + dir + "': cannot create directory: " + ec.message());
  nlohmann::json j = {{"sweep", s.name},          {"file", s.path},   {"quick", s.quick},
                      {"experiment", s.experiment}, {"hash", s.hash},   {"runs", n_runs},
                      {"description", s.description}, {"text", read_text(s.path)}};
  write_text_atomic(dir + "/sweep.json", j.dump(2) + "\n");
}

std::string run_dir(const std::string& dir, const RunSpec& r) { return dir + "/runs/" + r.id; }
std::string run_log(const std::string& dir, const RunSpec& r) { return dir + "/logs/" + r.id + ".log"; }

std::optional<nlohmann::json> run_finished(const std::string& dir, const RunSpec& r) {
  auto rec = read_json(run_dir(dir, r) + ".json");
  if (!rec || rec->value("key", "") != r.key || rec->value("status", "") == "failed") return std::nullopt;
  if (!fs::is_regular_file(run_dir(dir, r) + "/metrics.json")) return std::nullopt;
  return rec;
}

void run_record_write(const std::string& dir, const RunSpec& r, const nlohmann::json& record) {
  write_text_atomic(run_dir(dir, r) + ".json", record.dump(2) + "\n");
}

void run_discard(const std::string& dir, const RunSpec& r, int child_pid) {
  std::error_code ec;
  const std::string pid = std::to_string(child_pid);
  fs::remove_all(dir + "/runs/." + r.id + ".partial-" + pid, ec);
  // Killed between OutputDir's two renames: the old directory sits aside; the run is redone anyway.
  fs::remove_all(dir + "/runs/." + r.id + ".old-" + pid, ec);
  fs::remove(run_dir(dir, r) + ".json", ec);
}

std::vector<nlohmann::json> run_records(const std::string& dir) {
  std::vector<nlohmann::json> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "runs", ec)) {
    const auto& p = e.path();
    if (p.extension() != ".json" || p.filename().string().front() == '.') continue;
    auto rec = read_json(p.string());
    if (!rec || !rec->contains("index") || !rec->contains("key")) continue;
    const fs::path rd = p.parent_path() / p.stem();
    if (rec->value("status", "") != "failed" && !fs::is_regular_file(rd / "metrics.json")) continue;
    out.push_back(std::move(*rec));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a["index"].template get<int>() < b["index"].template get<int>(); });
  return out;
}

}  // namespace sa

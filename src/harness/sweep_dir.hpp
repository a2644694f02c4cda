#pragma once
// The output directory of a sweep:
//   sweep.json       which sweep made it (name, hash, number of runs, the sweep file's text)
//   runs/ID/         each run's own directory, exactly as the experiment writes it
//   runs/ID.json     the sweep's record of the run (parameters, seed, command, exit, wall time),
//                    written atomically after the run's directory: a run counts as finished only
//                    when both exist and the record's key matches, so a run cut off at any point
//                    is simply run again
//   logs/ID.log      the run's stdout and stderr
//   runs.csv, summary.json   the table and the aggregates (harness/sweep_results.hpp)
// A directory made by a different sweep file (another hash) is refused, never mixed.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/sweep_file.hpp"
#include "harness/sweep_plan.hpp"

namespace sa {

// Creates dir (or checks it): writes sweep.json, or refuses with InputError if it holds another
// sweep's results. fresh: removes this layout's files first (and only those).
void sweep_dir_open(const std::string& dir, const SweepFile& s, int n_runs, bool fresh);

// sweep.json of dir, or nullopt if there is none.
std::optional<nlohmann::json> sweep_dir_info(const std::string& dir);

std::string run_dir(const std::string& dir, const RunSpec& r);
std::string run_log(const std::string& dir, const RunSpec& r);

// The record of the run if it finished in dir (status "ok" or "stopped", its metrics.json there).
std::optional<nlohmann::json> run_finished(const std::string& dir, const RunSpec& r);

// Writes runs/ID.json atomically.
void run_record_write(const std::string& dir, const RunSpec& r, const nlohmann::json& record);

// Removes what a child that was stopped may have left: its partial directory (OutputDir's hidden
// sibling named after the child's pid) and a stale record.
void run_discard(const std::string& dir, const RunSpec& r, int child_pid);

// Every record in dir, by index: the finished runs (whose directory has metrics.json) and the
// failed ones (status "failed": no usable result; they are run again by the next sweep).
std::vector<nlohmann::json> run_records(const std::string& dir);

}  // namespace sa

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
// A directory made by a different sweep file (another hash) is refused, never mixed; so is one
// whose run records carry keys that are not this sweep's runs (e.g. sweep.json was deleted), and
// any other non-empty directory. While a sweep or merge writes into it, it holds an exclusive
// flock on the directory: a second one into the same directory is refused at once.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/sweep_file.hpp"
#include "harness/sweep_plan.hpp"

namespace sa {

// The flock on a sweep directory, released when this goes.
class DirLock {
 public:
  DirLock() = default;
  explicit DirLock(int fd) : fd_(fd) {}
  DirLock(DirLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  DirLock& operator=(DirLock&& o) noexcept;
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  ~DirLock();
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// What dir holds, checked without side effects: InputError unless it is missing, empty, a
// directory of this sweep (sweep.json with this hash, or without sweep.json: nothing but the
// layout above and run records that are all this sweep's runs), or with fresh any sweep directory.
// Returns the scenes of the runs it keeps, each with the digest of the model they compiled to.
std::map<std::string, std::string> sweep_dir_check(const std::string& dir, const SweepFile& s,
                                                   const std::vector<RunSpec>& runs, bool fresh);

// Locks dir if it exists (else an empty lock): InputError if another sweep or merge holds it.
[[nodiscard]] DirLock sweep_dir_lock(const std::string& dir);
// A shared lock on a sweep directory that `reader` ("merge", "compare") reads, held while it is
// read: InputError if a sweep or merge is writing into it (the reader would take a sweep in
// progress for its result); a sweep into it meanwhile is refused.
[[nodiscard]] DirLock sweep_dir_lock_input(const std::string& dir, const std::string& reader = "merge");

// sweep_dir_check, then creates dir, locks it unless `lock` is held already (InputError if another
// sweep or merge holds it), checks again under the lock, with fresh removes this layout's files
// (and only those), makes runs/ and logs/, writes sweep.json. Returns sweep_dir_check's scenes.
std::map<std::string, std::string> sweep_dir_open(const std::string& dir, const SweepFile& s,
                                                  const std::vector<RunSpec>& runs, bool fresh, DirLock& lock);

// For merge: InputError unless dir is missing, empty or a sweep directory with info's hash;
// then created, locked, given runs/, logs/ and sweep.json (info).
[[nodiscard]] DirLock sweep_dir_open_merge(const std::string& dir, const nlohmann::json& info);

// sweep.json of dir, or nullopt if there is none. InputError naming the file and the field when
// it is not what a sweep writes (not JSON, a field missing or of the wrong type).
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

// The sabench that recorded a finished run (its record's context): "sabench VERSION at git revision
// REV". The runs of one sweep directory come from one sabench: a resumed sweep (sweep_dir_check)
// and a merge refuse records of another. Local changes (git_dirty) are not compared: a record
// cannot name them, and a rebuild of the same revision must not be blocked (docs/reliability.md).
std::string run_recorded_by(const nlohmann::json& record);
std::string sabench_identity();  // this binary, in the same words

// The scene a finished run in run_dir ran, from its metrics.json's "inputs": its name or path and
// the digest of the model it compiled to (robot/scene.hpp scene_digest); empty for a run that
// recorded none. A resumed sweep refuses runs whose scene compiles otherwise now; a merge, runs of
// one scene name with two digests (a scene file edited between them).
std::pair<std::string, std::string> run_scene(const std::string& run_dir);

// Every record in dir, by index: the finished runs (whose directory has metrics.json) and the
// failed ones (status "failed": no usable result; they are run again by the next sweep).
// InputError naming the file and field for a record that is not what a sweep writes.
std::vector<nlohmann::json> run_records(const std::string& dir);

}  // namespace sa

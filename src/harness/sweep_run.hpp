#pragma once
// Running a sweep: the runs of the shard that are not finished yet, --jobs at a time, each as a
// child process (harness/run_process.hpp) writing its own directory atomically; then runs.csv and
// summary.json. A stop signal (SIGINT, SIGTERM, SIGHUP, ...): the children are stopped, the runs in progress discarded
// (their partial directories removed), the finished ones kept, and the caller is told how to resume.
#include <csignal>
#include <string>

#include "harness/shard.hpp"
#include "harness/sweep_file.hpp"
#include "util/output_dir.hpp"

namespace sa {

struct SweepOptions {
  int jobs = 0;      // 0: the sweep file's jobs, else the number of cores
  int max_jobs = 0;  // > 0: at most this many, whatever the above says (a batch job's CPUs)
  Shard shard;
  std::string out;     // required
  bool fresh = false;  // discard earlier results in out first
  bool quiet = false;  // no progress on stderr
  bool video = false;  // the first seed's run of each setting records video.mp4 into its directory
  bool check = true;   // run sweep_check first (reproduce checks every sweep before the first runs)
};

struct SweepOutcome {
  int total = 0;            // runs in the sweep
  int in_shard = 0;         // runs of this shard
  int skipped = 0;          // already finished before this invocation
  int ran = 0;              // finished by this invocation
  int stopped = 0;          // of those, experiments that stopped early (e.g. simulation fault)
  int failed = 0;           // runs without a result (crash, exit status, runtime error)
  int discarded = 0;        // runs in progress when a signal came
  int signal = 0;           // SIGINT, SIGTERM or SIGHUP if interrupted
  std::string usage_error;  // a run rejected its configuration (exit 2): the sweep stopped
  double wall_s = 0;
};

// Runs the sweep. Throws InputError before anything is written if --out is not a directory this
// sweep may write (harness/sweep_dir.hpp) or a run's configuration is refused (sweep_check);
// RuntimeError if the sweep cannot go on (its directory, a log or a record cannot be written).
SweepOutcome sweep_run(const SweepFile& s, const SweepOptions& o);

// The configuration check of every distinct run of the shard (runs that differ only in seed are
// one): `sabench EXPERIMENT --check ...` as child processes, --jobs at a time. Nothing is written.
// InputError naming the first refused run (index, varied parameters, the child's error line);
// RuntimeError if a check failed otherwise.
void sweep_check(const SweepFile& s, const SweepOptions& o);

// The command that continues an interrupted sweep.
std::string sweep_resume_command(const SweepFile& s, const SweepOptions& o);

// The first stop signal (SIGINT, SIGTERM, SIGHUP, ...: util/output_dir.hpp kStopSignals) that
// arrived during a sweep or merge, 0 if none (the reproduce command stops then).
int sweep_signal_received();

// For its lifetime, the stop signals only set sweep_signal_received (cleared at the start) instead
// of ending the process: the sweep or merge stops where its directory is whole, and says how to go
// on. One that is ignored stays ignored (SIGHUP under nohup: the sweep goes on). The previous
// actions are restored after.
class SignalScope {
 public:
  SignalScope();
  ~SignalScope();
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct sigaction old_[kNumStopSignals] {};
  bool set_[kNumStopSignals]{};
};

}  // namespace sa

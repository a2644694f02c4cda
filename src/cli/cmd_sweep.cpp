// sabench sweep: run a sweep file (bench/NAME.toml) into DIR (default out/NAME), in parallel,
// resumable, optionally one shard of it. Exit status: 0 all runs finished, 1 some runs failed,
// 2 bad sweep file or command line (or a run rejected its configuration), 128+signal when
// interrupted by SIGINT/SIGTERM/SIGHUP (finished runs are kept; the same command resumes).
#include <cstdlib>
#include <iostream>

#include "cli/cmd_sweep.hpp"
#include "cli/common.hpp"
#include "util/progress.hpp"
#include "harness/shard.hpp"
#include "harness/sweep_file.hpp"
#include "harness/sweep_run.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace {

struct SweepArgs {
  std::string file, shard = "1/1", out;
  int jobs = 0, max_jobs = 0;
  bool quick = false, fresh = false, quiet = false, video = false;
};

}  // namespace

std::string sweep_default_out(const SweepFile& s, const Shard& shard) {
  // Never the committed reference (results/): out/ is the project's scratch space (.gitignore).
  std::string out = std::string(s.quick ? "out/quick/" : "out/") + s.name;
  if (!shard.all()) out += ".shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
  return out;
}

int sweep_report(const SweepFile& s, const SweepOptions& o, const SweepOutcome& r) {
  std::cout << "sweep " << s.name << (s.quick ? " (quick)" : "") << (o.shard.all() ? "" : " shard " + o.shard.str())
            << ": " << r.in_shard << " runs (" << r.skipped << " already finished, " << r.ran << " run"
            << (r.stopped ? ", " + std::to_string(r.stopped) + " stopped early" : "") << ", " << r.failed
            << " failed) in " << format_duration(r.wall_s) << " -> " << o.out << "\n";
  if (!r.usage_error.empty()) {
    std::cerr << "sabench: error: a run rejected its configuration, the sweep stopped: " << r.usage_error << "\n";
    return kExitUsage;
  }
  if (r.signal) {
    std::cerr << "sabench: interrupted by " << signal_name(r.signal) << ": " << r.skipped + r.ran + r.failed << " of "
              << r.in_shard << " runs are done and kept; " << r.discarded << " run" << (r.discarded == 1 ? "" : "s")
              << " in progress discarded. Resume with: " << sweep_resume_command(s, o) << "\n";
    return 128 + r.signal;
  }
  if (r.failed) {
    std::cerr << "sabench: " << r.failed << " run" << (r.failed == 1 ? "" : "s") << " failed (status in " << o.out
              << "/runs.csv, logs in " << o.out << "/logs/); rerunning the command retries them\n";
    return kExitRuntime;
  }
  return kExitOk;
}

namespace {

void run_sweep(const SweepArgs& a) {
  SweepOptions o;
  o.shard = shard_parse(a.shard);
  const SweepFile s = sweep_file_load(a.file, a.quick);
  o.jobs = a.jobs;
  o.max_jobs = a.max_jobs;
  o.fresh = a.fresh;
  o.quiet = a.quiet;
  o.video = a.video;
  o.out = a.out.empty() ? sweep_default_out(s, o.shard) : a.out;
  const SweepOutcome r = sweep_run(s, o);
  const int code = sweep_report(s, o, r);
  std::cout.flush();
  if (code != kExitOk) std::exit(code);
}

}  // namespace

namespace {

void add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd =
      app.add_subcommand("sweep", "Run a sweep file (bench/NAME.toml): parameters x seeds, in parallel, resumable");
  cmd->add_option("file", args->file, "Sweep file, e.g. bench/fig6.toml")->required()->check(path_arg(false));
  cmd->add_option("--jobs,-j", args->jobs,
                  "Runs at a time (default: the sweep file's jobs, else the CPUs it may use; at most 4 per CPU)")
      ->transform(int_arg(1, 4096));
  cmd->add_option("--max-jobs", args->max_jobs,
                  "At most this many runs at a time, whatever --jobs or the sweep file say (e.g. a batch job's CPUs)")
      ->transform(int_arg(1, 4096));
  cmd->add_option("--shard", args->shard,
                  "Run only slice I of N (I from 1), e.g. --shard 2/4; join with sabench merge (default 1/1: all)")
      ->type_name("I/N");
  cmd->add_option("--out", args->out, "Output directory (default out/NAME, out/quick/NAME with --quick)")
      ->check(path_arg(true));
  cmd->add_flag("--quick", args->quick, "Apply the sweep file's [quick] overrides (a small version of the sweep)");
  cmd->add_flag("--fresh", args->fresh, "Discard earlier results in the output directory first");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->add_flag("--video", args->video,
                "The first seed's run of each setting records video.mp4 into its run directory");
  cmd->footer(
      "Examples:\n  sabench sweep bench/fig6.toml --quick\n  sabench sweep bench/fig4.toml --shard 1/2 --out "
      "out/fig4-a\nWrites into --out: runs/ID/ (each run's own files), runs.csv and runs_timing.csv (one row a "
      "run), summary.json, summary_timing.json, figure_data.json and logs/ (every field: docs/fields.md). "
      "Rerun the same command to resume.\nExit 0: every run finished; 1: some runs failed (kept, rerun to retry).");
  cmd->callback([args] { run_sweep(*args); });
}

const bool registered = Registry<SubcommandDef>::add({"sweep", add_sweep_command});

}  // namespace

}  // namespace sa

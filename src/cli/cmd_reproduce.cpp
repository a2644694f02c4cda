// sabench reproduce: every sweep behind the paper's figures and the beyond-paper ones, then
// scripts/make-figures (figures and REPORT.md). Finished runs are kept, so an interrupted
// reproduce continues where it stopped. --quick: the sweep files' [quick] versions (about a
// minute). Never into the committed reference (results/, sabench compare --update writes that).
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/cmd_sweep.hpp"
#include "cli/common.hpp"
#include "harness/atomic_file.hpp"
#include "harness/machine_context.hpp"
#include "util/progress.hpp"
#include "harness/run_process.hpp"
#include "harness/sweep_dir.hpp"
#include "harness/sweep_plan.hpp"
#include "util/data_dir.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace {

// The sweeps, in bench/: the paper's figures first, then those that go beyond it.
const char* const kSweeps[] = {"fig6",    "fig7",           "fig4",           "walls",         "g_a_eval",
                               "history", "spray_tradeoff", "grasp_profiles", "grasp_rotated", "grasp_sensitivity"};

struct ReproduceArgs {
  bool quick = false, fresh = false, figures = true;
  int jobs = 0;
  std::string out;
};

void run_reproduce(const ReproduceArgs& a) {
  const std::string& src = data_dir();  // bench/ and scripts/, in a checkout or an installed copy
  const std::string root = a.out.empty() ? (a.quick ? "out/quick" : "out/reproduce") : a.out;
  // The root gets reproduce.json, figures/ and REPORT.md besides the sweeps: it must be new, empty
  // or an earlier reproduce's (one that holds its reproduce.json), never any other directory.
  std::error_code ec;
  if (output_dir_exists(root, /*follow_link=*/true) && !std::filesystem::is_empty(root, ec)) {
    const auto j = nlohmann::json::parse(read_text(root + "/reproduce.json"), nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("sweeps"))
      throw InputError("--out '" + root +
                       "' is not empty and holds no reproduce.json of an earlier sabench reproduce: " +
                       "give a new or empty directory");
  }
  // Load every sweep file first: a bad one is reported before anything runs.
  std::vector<SweepFile> sweeps;
  for (const char* name : kSweeps) sweeps.push_back(sweep_file_load(src + "/bench/" + name + ".toml", a.quick));

  const double t0 = now_s();
  const auto options = [&](const SweepFile& s) {
    SweepOptions o;
    o.jobs = a.jobs;
    o.fresh = a.fresh;
    o.out = root + "/" + s.name;
    o.check = false;  // done for every sweep below, before the first runs
    return o;
  };
  // Every sweep's directory and every run's configuration are checked before the first runs.
  for (const auto& s : sweeps) sweep_dir_check(options(s).out, s, sweep_runs(s), a.fresh);
  for (const auto& s : sweeps) sweep_check(s, options(s));
  nlohmann::json log = nlohmann::json::array();
  std::vector<std::string> cmd{"sabench", "reproduce"};
  if (a.quick) cmd.push_back("--quick");
  const auto record = [&](bool finished) {
    nlohmann::json info = {{"command", shell_line(cmd)}, {"quick", a.quick}, {"finished", finished}, {"sweeps", log}};
    if (finished) info["sweeps_wall_s"] = now_s() - t0;
    info["context"] = machine_context();
    write_text_atomic(root + "/reproduce.json", info.dump(2) + "\n");
  };
  // Written before the first run: a reproduce stopped by a signal, a kill or a reboot leaves the
  // root of an earlier reproduce, which the same command resumes (the hint below).
  output_parents_make(root + "/reproduce.json");
  record(false);
  int worst = kExitOk;
  for (const auto& s : sweeps) {
    const SweepOptions o = options(s);
    std::cout << "== " << s.name << ": " << s.description << "\n" << std::flush;
    const SweepOutcome r = sweep_run(s, o);
    const int code = sweep_report(s, o, r);
    log.push_back({{"sweep", s.name},
                   {"runs", r.in_shard},
                   {"skipped", r.skipped},
                   {"ran", r.ran},
                   {"failed", r.failed},
                   {"wall_s", r.wall_s}});
    if (r.signal) {
      std::vector<std::string> resume = cmd;
      if (!a.out.empty()) resume.insert(resume.end(), {"--out", a.out});
      std::cerr << "sabench: reproduce interrupted; resume with: " << shell_line(resume) << "\n";
      std::cout.flush();
      std::exit(code);
    }
    if (code == kExitUsage) std::exit(code);
    worst = std::max(worst, code);
  }
  record(true);
  if (a.figures) {
    const std::string py = "/usr/bin/python3 " + shell_line({src + "/scripts/make-figures"}) + " " + shell_line({root});
    std::cout << "== figures and report: " << py << "\n" << std::flush;
    const int rc = std::system(py.c_str());
    if (rc != 0) {
      std::cerr << "sabench: error: scripts/make-figures failed (status " << rc << ")\n";
      worst = std::max(worst, static_cast<int>(kExitRuntime));
    }
  }
  std::cout << "reproduce" << (a.quick ? " --quick" : "") << ": " << format_duration(now_s() - t0) << " -> " << root
            << "\n";
  std::cout.flush();
  if (worst != kExitOk) std::exit(worst);
}

}  // namespace

namespace {

void add_reproduce_command(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand("reproduce", "Run every sweep of bench/ and make the figures and REPORT.md");
  cmd->add_flag("--quick", args->quick,
                "Small versions of the sweeps (about 2 minutes on 2 cores); default --out out/quick");
  cmd->add_option("--jobs,-j", args->jobs,
                  "Runs at a time (default: each sweep file's jobs, else the CPUs it may use; at most 4 per CPU)")
      ->transform(int_arg(1, 4096));
  cmd->add_option("--out", args->out,
                  "Results root (default out/reproduce, out/quick with --quick); never the committed reference")
      ->check(path_arg(true));
  cmd->add_flag("--fresh", args->fresh, "Discard earlier results of the sweeps first");
  cmd->add_flag("!--no-figures", args->figures, "Skip scripts/make-figures");
  cmd->footer(
      "Examples:\n"
      "  sabench reproduce --quick     (about 2 minutes on 2 cores)\n"
      "  sabench reproduce             (the main job's sweeps, about 20 minutes on 2 cores)\n"
      "Writes into --out: one folder per sweep of bench/ (as sabench sweep), figures/ and REPORT.md (open it "
      "first); then: sabench compare OUT.");
  cmd->callback([args] { run_reproduce(*args); });
}

const bool registered = Registry<SubcommandDef>::add({"reproduce", add_reproduce_command});

}  // namespace

}  // namespace sa

// sabench grasp: the clearing task of paper Sec. V-A / VI-A, direct control against input
// modulation, with a simulated operator, a replayed command log or a joystick.
#include "cli/common.hpp"
#include "grasp/grasp_run.hpp"
#include "util/error.hpp"

namespace sa {

namespace {

struct GraspArgs {
  RunOptions run;
  std::string mode;
  int trials = 5;
  std::string log, joystick;
};

void run_grasp(const GraspArgs& a) {
  // The flags are shorthands for grasp.* keys; they win over the config file and --set.
  RunOptions o = a.run;
  if (!a.mode.empty()) o.sets.push_back("grasp.mode=\"" + a.mode + "\"");
  if (!a.log.empty()) {
    o.sets.push_back("grasp.source=\"replay\"");
    o.sets.push_back("grasp.log=\"" + a.log + "\"");
  }
  if (!a.joystick.empty()) {
    o.sets.push_back("grasp.source=\"joystick\"");
    o.sets.push_back("grasp.joystick.device=\"" + a.joystick + "\"");
  }
  Config c = load_config(o);
  const GraspOptions opts = grasp_options_from_config(c);
  grasp_experiment(opts, c, a.trials, o.seed, o.out);
}

}  // namespace

void add_grasp_command(CLI::App& app) {
  auto args = std::make_shared<GraspArgs>();
  CLI::App* cmd = app.add_subcommand("grasp", "Clearing task (paper Fig. 2, 4): direct control vs input modulation");
  cmd->add_option("--mode", args->mode, "direct | modulation")->check(CLI::IsMember({"direct", "modulation"}));
  cmd->add_option("--trials", args->trials, "Number of trials (default 5, the paper's protocol)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--log", args->log, "Replay a recorded 50 Hz command log (CSV t,vx,vy,vz,grip)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--joystick", args->joystick, "Drive with a Linux joystick device, e.g. /dev/input/js0");
  add_run_options(cmd, args->run, "Output directory", /*with_seed=*/true);
  cmd->callback([args] { run_grasp(*args); });
}

}  // namespace sa

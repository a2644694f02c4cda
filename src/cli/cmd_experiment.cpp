// sabench NAME for every registered experiment (episode/experiment.hpp): spray, grasp, ... One
// shape for all: --mode, --trials and the experiment's own shorthands for config keys, the run
// options, --video, --quiet and --check; the run itself is experiment_run's.
#include <algorithm>
#include <iostream>
#include <map>
#include <memory>

#include "arbiter/arbiter.hpp"
#include "cli/common.hpp"
#include "harness/experiments.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace {

struct ExperimentArgs {
  RunOptions run;
  std::string mode;
  int trials = 0;                            // 0: run.trials as the config has it
  std::map<std::string, std::string> flags;  // the experiment's shorthands, by flag
  bool check = false;
  RunView view{true, true, ""};
};

void run_experiment(const ExperimentDef& def, const ExperimentArgs& a) {
  // The flags are shorthands for config keys; they win over the config file (a --set of the same key
  // with another value is refused).
  RunOptions o = a.run;
  if (!a.check && o.out.empty()) throw CLI::RequiredError("--out");
  const std::size_t given = o.sets.size();
  if (!a.mode.empty()) shorthand_set(o, given, "--mode " + a.mode, "mode=" + value_text(a.mode));
  if (a.trials > 0)
    shorthand_set(o, given, "--trials " + std::to_string(a.trials), "run.trials=" + std::to_string(a.trials));
  for (const ExperimentFlag& f : def.flags) {
    const auto it = a.flags.find(f.flag);
    if (it == a.flags.end() || it->second.empty()) continue;
    const std::string flag = std::string(f.flag) + " " + it->second;
    for (const std::string& also : f.also) shorthand_set(o, given, flag, also);
    shorthand_set(o, given, flag, std::string(f.key) + "=" + value_text(it->second), /*path=*/true);
  }
  Settings s = experiment_settings(def.name, load_config(o));
  const ExperimentResult r = [&] {
    try {
      return experiment_run(def, s, o.seed, o.out, a.check, a.view);
    } catch (const InputError& e) {
      throw InputError(s.blame(e.what()));
    }
  }();
  if (a.check) {
    if (!o.out.empty()) {
      output_dir_check(o.out);
      output_writable_check(o.out, "--out", /*file=*/false);  // the file system takes it (not /proc, not read-only)
    }
    std::cout << def.name << " --check: the configuration is valid (" << std::get<std::string>(*s.get("mode")) << ")\n";
    return;
  }
  std::cout << def.summary(r.metrics, o.out) << "\n";
  if (!r.failure.empty()) throw RuntimeError(r.failure + " (results in " + o.out + ")");
}

void add_experiment_command(CLI::App& app, const ExperimentDef& def) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand(def.name, def.help);
  const Schema& schema = experiment_schema_of(def.name);
  const auto default_of = [&](const char* key) {
    const KeySpec* k = schema.find(key);
    return k && k->fallback ? value_text(*k->fallback) : std::string("none");
  };
  cmd->add_option("--mode", args->mode, "The arbiter (config key mode; default " + default_of("mode") + ")")
      ->check(choice_arg(arbiter_names(), "a mode"));
  cmd->add_option("--trials", args->trials,
                  "Trials in the run (config key run.trials; default " + default_of("run.trials") + ")")
      ->transform(int_arg(1, 100000));
  std::map<std::string, CLI::Option*> added;
  for (const ExperimentFlag& f : def.flags) {
    CLI::Option* opt = cmd->add_option(f.flag, args->flags[f.flag], std::string(f.help) + " (config key " + f.key + ")")
                           ->check(path_arg(false));
    if (f.existing_file) opt->check(regular_file_arg());
    // One command source: a log and a joystick at once is a usage error, not "the joystick wins".
    if (f.excludes && added.count(f.excludes)) opt->excludes(added.at(f.excludes));
    added[f.flag] = opt;
  }
  add_run_options(cmd, args->run, "Output directory (required unless --check)", /*with_seed=*/true,
                  /*out_optional=*/true);
  add_view_options(cmd, args->view);
  cmd->add_flag("--check", args->check,
                "Check the configuration, the scene and everything a run needs; run and write nothing (exit 0 or 2)");
  const std::string n = def.name;
  std::string mode = default_of("mode");
  mode.erase(std::remove(mode.begin(), mode.end(), '"'), mode.end());
  cmd->footer("Examples:\n  sabench " + n + " --mode " + mode + " --out out/" + n + "-1\n  sabench " + n +
              " --config my.toml --set run.trials=3 --check\n  sabench config " + n +
              "    (every key with its default)\nWrites into --out: " + def.writes +
              " (every field and column: docs/fields.md)");
  cmd->callback([args, &def] { run_experiment(def, *args); });
}

void add_experiment_commands(CLI::App& app) {
  for (const ExperimentDef& def : experiment_defs()) add_experiment_command(app, def);
}

// One subcommand per registered experiment, added together.
const bool registered = Registry<SubcommandDef>::add({"experiment", add_experiment_commands});

}  // namespace

}  // namespace sa

// sabench config: every key of an experiment with its default, range, unit and meaning, as a
// TOML file to start a config from, or as JSON; --modes: the registered arbiters (the scripts take
// the modes from here, so a new arbiter appears in every figure and table).
#include <iostream>

#include "arbiter/arbiter.hpp"
#include "cli/common.hpp"
#include "harness/experiments.hpp"

namespace sa {

namespace {

struct ConfigArgs {
  std::string experiment, format = "toml";
  bool modes = false;
};

// " (variant: KEY, ...)", the keys whose values name the mode's variant in a run's method; "" if none.
std::string variant_text(const nlohmann::json& variant) {
  std::string keys;
  for (const auto& k : variant) keys += (keys.empty() ? "" : ", ") + k["key"].get<std::string>();
  return keys.empty() ? "" : " (variant: " + keys + ")";
}

// Each arbiter: its name, what it is, the activity signal of its own mechanism (metrics.json's
// activity.acted_cycles_fraction is that signal), the keys outside its own it reads and the keys naming its
// variant (a run's method, metrics.json "method") and its strength key (metrics.json "strength").
void print_modes(const std::string& format) {
  nlohmann::json j = nlohmann::json::array();
  for (const ArbiterDef& d : arbiter_defs()) {
    nlohmann::json variant = nlohmann::json::array();
    for (const ArbiterVariant& k : d.variant) variant.push_back({{"key", k.key}, {"word", k.word}});
    j.push_back({{"mode", d.name},
                 {"meaning", d.meaning},
                 {"acts", d.acts ? d.acts : ""},
                 {"uses", d.uses},
                 {"variant", variant},
                 {"strength", d.strength ? d.strength : ""}});
  }
  if (format == "json") {
    std::cout << j.dump(2) << "\n";
    return;
  }
  for (const auto& m : j)
    std::cout << m["mode"].get<std::string>() << ": " << m["meaning"].get<std::string>()
              << (m["acts"].get<std::string>().empty() ? "" : " (acts: activity." + m["acts"].get<std::string>() + ")")
              << variant_text(m["variant"])
              << (m["strength"].get<std::string>().empty() ? ""
                                                           : " (strength: " + m["strength"].get<std::string>() + ")")
              << "\n";
}

void run_config(const ConfigArgs& a) {
  if (a.modes) {
    print_modes(a.format);
    return;
  }
  std::vector<std::string> which = a.experiment.empty() ? experiment_names() : std::vector<std::string>{a.experiment};
  if (a.format == "json") {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& e : which) j[e] = schema_json(experiment_schema_of(e));
    std::cout << (a.experiment.empty() ? j : j[a.experiment]).dump(2) << "\n";
    return;
  }
  // Every experiment's listing in one text is for reading: each has the common keys (mode, scene, ...),
  // so it is no config file; the header says how to get one.
  if (which.size() > 1)
    std::cout << "# Every experiment's config keys, one listing each. This text is not a config file (each listing\n"
                 "# has mode, scene and the other common keys): for one, name the experiment,\n"
                 "# e.g. sabench config "
              << which[0] << " > " << which[0] << ".toml (experiments: " << join(which) << ")\n\n";
  for (std::size_t i = 0; i < which.size(); ++i)
    std::cout << (i ? "\n" : "")
              << schema_toml(experiment_schema_of(which[i]),
                             "sabench " + which[i] + ": every config key (sabench " + which[i] + " --config FILE)");
}

}  // namespace

namespace {

void add_config_command(CLI::App& app) {
  auto args = std::make_shared<ConfigArgs>();
  CLI::App* cmd = app.add_subcommand("config", "Print every config key with its default, range, unit and meaning");
  cmd->add_option("experiment", args->experiment,
                  "An experiment (default: every one, one listing each: for reading, not a config file)")
      ->check(CLI::IsMember(experiment_names()));
  cmd->add_flag("--modes", args->modes,
                "List the modes (registered arbiters) instead: name, meaning, activity signal, variant keys");
  cmd->add_option("--format", args->format, "toml (a config file to start from) or json")
      ->check(CLI::IsMember({"toml", "json"}))
      ->capture_default_str();
  cmd->footer(
      "Examples:\n  sabench config spray > my.toml     (a config to start from: every key, commented)\n"
      "  sabench config --modes --format json\nWrites nothing: prints to standard output.");
  cmd->callback([args] { run_config(*args); });
}

const bool registered = Registry<SubcommandDef>::add({"config", add_config_command});

}  // namespace

}  // namespace sa

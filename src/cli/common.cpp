#include "cli/common.hpp"

namespace sa {

void add_run_options(CLI::App* cmd, RunOptions& o, const std::string& out_help, bool with_seed) {
  cmd->add_option("--config", o.config, "TOML config file")->check(CLI::ExistingFile);
  cmd->add_option("--set", o.sets, "Override a config key: --set dotted.key=value (repeatable)");
  cmd->add_option("--out", o.out, out_help)->required();
  // The check: CLI11 reads "-1" into the unsigned seed as 2^64 - 1 without it.
  if (with_seed) cmd->add_option("--seed", o.seed, "Random seed")->check(CLI::NonNegativeNumber);
}

Config load_config(const RunOptions& o) {
  Config c = o.config.empty() ? Config() : Config::load(o.config);
  for (const auto& s : o.sets) c.set(s);
  return c;
}

}  // namespace sa

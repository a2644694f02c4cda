// sabench merge: join shard outputs of one sweep into one directory (runs, runs.csv, summary.json).
// Exit status 1 when runs are missing (the merged directory is still written and can be completed
// with `sabench sweep FILE --out OUT`), unless --allow-incomplete.
#include <cstdlib>
#include <iostream>

#include "cli/common.hpp"
#include "harness/merge.hpp"
#include "util/error.hpp"

namespace sa {

namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
  bool allow_incomplete = false;
};

void run_merge(const MergeArgs& a) {
  const MergeOutcome m = sweep_merge(a.inputs, a.out);
  std::cout << "merge: " << m.merged << " of " << m.total << " runs from " << a.inputs.size() << " director"
            << (a.inputs.size() == 1 ? "y" : "ies") << " -> " << a.out << "\n";
  if (m.missing.empty()) return;
  std::string ids;
  for (size_t i = 0; i < m.missing.size() && i < 8; ++i) ids += (i ? ", " : "") + m.missing[i];
  if (m.missing.size() > 8) ids += ", ...";
  std::cerr << "sabench: " << (a.allow_incomplete ? "warning" : "error") << ": " << m.missing.size()
            << " runs are finished in no input (" << ids << "); complete them with: sabench sweep " << m.sweep_file
            << " --out " << a.out << "\n";
  std::cout.flush();
  if (!a.allow_incomplete) std::exit(kExitRuntime);
}

}  // namespace

namespace {

void add_merge_command(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand("merge", "Join the output directories of a sweep's shards into one");
  cmd->add_option("dirs", args->inputs, "Shard output directories (sabench sweep --shard I/N --out DIR)")
      ->required()
      ->check(path_arg(false))
      ->type_name("DIR");
  cmd->add_option("--out", args->out, "Merged output directory")->required()->check(path_arg(true));
  cmd->add_flag("--allow-incomplete", args->allow_incomplete, "Exit 0 even if some runs are missing");
  cmd->footer(
      "Example:\n  sabench merge out/fig4-a out/fig4-b --out out/fig4\nWrites into --out: the runs of every "
      "shard and the sweep's tables and summaries, as one sabench sweep would.");
  cmd->callback([args] { run_merge(*args); });
}

const bool registered = Registry<SubcommandDef>::add({"merge", add_merge_command});

}  // namespace

}  // namespace sa

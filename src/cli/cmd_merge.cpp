// sabench merge: join shard outputs of one sweep into one directory (runs, runs.csv, summary.json).
// Exit status 1 when runs are missing (the merged directory is still written and can be completed
// with `sabench sweep FILE --out OUT`), unless --allow-incomplete.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/common.hpp"
#include "harness/merge.hpp"
#include "harness/sweep_plan.hpp"
#include "util/data_dir.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
  bool allow_incomplete = false, quiet = false;
};

void run_merge(const MergeArgs& a) {
  const MergeOutcome m = sweep_merge(a.inputs, a.out, a.quiet);
  if (m.signal) {
    std::cerr << "sabench: interrupted by " << signal_name(m.signal) << ": the merge stopped between two runs; --out '"
              << a.out << "' "
              << (std::filesystem::exists(a.out) ? "holds the runs merged so far (merge again to complete it)"
                                                 : "was new and is removed")
              << "\n";
    std::exit(128 + m.signal);
  }
  std::cout << "merge: " << m.merged << " of " << m.total << " runs from " << a.inputs.size() << " director"
            << (a.inputs.size() == 1 ? "y" : "ies") << " -> " << a.out << "\n";
  if (m.missing.empty()) return;
  std::string ids;
  for (size_t i = 0; i < m.missing.size() && i < 8; ++i) ids += (i ? ", " : "") + m.missing[i];
  if (m.missing.size() > 8) ids += ", ...";
  // The sweep file as sweep.json names it (a reference names its checkout's bench/NAME.toml): the
  // hint gives it only where it exists.
  std::string file = m.sweep_file;
  std::error_code ec;
  if (!file.empty() && !std::filesystem::is_regular_file(file, ec) && std::filesystem::path(file).is_relative()) {
    try {
      if (const auto d = std::filesystem::path(data_dir()) / file; std::filesystem::is_regular_file(d, ec))
        file = d.string();
    } catch (const InputError&) {  // no data directory: the hint says the file is not found
    }
  }
  std::vector<std::string> sweep{"sabench", "sweep", file, "--out", a.out};  // as the sweep was: its --quick form too
  if (m.quick) sweep.insert(sweep.begin() + 3, "--quick");
  const std::string how = std::filesystem::is_regular_file(file, ec)
                              ? "complete them with: " + shell_line(sweep)
                              : "complete them by running the sweep file they came from (sweep.json names '" +
                                    m.sweep_file + "', which is not found)" + (m.quick ? " with --quick" : "") +
                                    " with --out " + a.out;
  std::cerr << "sabench: " << (a.allow_incomplete ? "warning" : "error") << ": " << m.missing.size()
            << (m.missing.size() == 1 ? " run is" : " runs are") << " finished in no input (" << ids << "); " << how
            << "\n";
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
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->footer(
      "Example:\n  sabench merge out/fig4-a out/fig4-b --out out/fig4\nWrites into --out: the runs of every "
      "shard and the sweep's tables and summaries, as one sabench sweep would.");
  cmd->callback([args] { run_merge(*args); });
}

const bool registered = Registry<SubcommandDef>::add({"merge", add_merge_command});

}  // namespace

}  // namespace sa

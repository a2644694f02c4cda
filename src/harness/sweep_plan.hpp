#pragma once
// The runs of a sweep, in a fixed order that depends only on the sweep file: run k has the same
// parameters and seed on every machine, with any --jobs value, in any shard.
#include <cstdint>
#include <string>
#include <vector>

#include "harness/sweep_file.hpp"

namespace sa {

struct RunSpec {
  int index = 0;
  std::string id;                  // zero-padded index: the run's directory name under runs/
  std::vector<Assignment> params;  // what this run varies (its case, then its grid values)
  std::uint64_t seed = 1;
  std::string key;  // hash of everything that defines the run
};

std::vector<RunSpec> sweep_runs(const SweepFile& s);

// The command line of one run: the experiment's own subcommand (`sabench spray ...` or
// `sabench grasp ...`), so any run can be repeated by hand.
std::vector<std::string> run_command(const SweepFile& s, const RunSpec& r, const std::string& binary,
                                     const std::string& out_dir);

// The run's configuration check: `sabench spray --check ...` with the run's config and --set
// values, without --seed and --out (runs that differ only in seed have the same check).
std::vector<std::string> check_command(const SweepFile& s, const RunSpec& r, const std::string& binary);

// The command as one shell-quoted line, for logs and run records.
std::string shell_line(const std::vector<std::string>& argv);

}  // namespace sa

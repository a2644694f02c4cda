#pragma once
// A sweep file (bench/NAME.toml): which experiment, the base configuration, the parameters to vary,
// the seeds. Example:
//
//   experiment = "spray"                  # a registered experiment: grasp | spray
//   description = "Fig. 6: direct control against input modulation"
//   config = "base.toml"                  # optional config file, relative to the sweep file
//   repetitions = 3                       # seeds seed, seed+1, ... (default 1; or seeds = [1, 5, 9])
//   seed = 1
//   jobs = 1                              # optional default for --jobs (e.g. 1 for timing sweeps)
//   max_runs = 20000                      # optional cap on cases x grid x seeds (default 10000)
//   [base]                                # config keys of every run, as --set
//   "render.enabled" = false
//   "run.trials" = 5                      # trials per run (sabench NAME --trials)
//   [grid]                                # every combination of these lists
//   mode = ["direct", "modulation"]
//   scene = ["spray", "spray_curved"]
//   [[cases]]                             # a list of explicit settings, each crossed with the grid
//   "modulation.eval" = "direct"
//   [quick]                               # overrides for --quick (same keys as the top level)
//   base = { "operator.points" = 60 }
//
// Runs are cases x grid x seeds in that nesting order (grid keys in alphabetical order, as TOML
// tables keep them; the last varies fastest, then the seed); a run's configuration is the config file, then [base],
// then its case, then its grid values. Every error names the file, the line and the key.
//
// The number of runs (cases x the product of the grid's list sizes x seeds) is capped by max_runs
// (default kDefaultMaxRuns, at most kMaxMaxRuns): a larger sweep is refused when the file is
// loaded, counted from the sizes before any run is built.
#include <cstdint>
#include <string>
#include <vector>

namespace sa {

inline constexpr int kDefaultMaxRuns = 10000;
inline constexpr int kMaxMaxRuns = 10000000;

// A config key and its value as TOML text ("0.5", "\"direct\"", "[1, 2]"): passed on as --set.
struct Assignment {
  std::string key, value;
  std::string set() const { return key + "=" + value; }
};

struct GridAxis {
  std::string key;
  std::vector<std::string> values;  // TOML text, at least one
};

struct SweepFile {
  std::string path;  // as given
  std::string name;  // file stem: the default output is results/NAME
  std::string description;
  std::string experiment;     // a registered experiment (episode/experiment.hpp)
  std::string config;         // base config file (resolved path) or ""
  std::string config_digest;  // of its keys and values (sweep_config_digest), part of the hash
  std::vector<Assignment> base;
  std::vector<GridAxis> grid;
  std::vector<std::vector<Assignment>> cases;  // at least one (possibly empty) case
  std::vector<std::uint64_t> seeds;            // at least one
  int jobs = 0;                                // default worker count; 0 = the number of cores
  bool quick = false;                          // the [quick] overrides were applied
  std::string hash;                            // of everything that defines the runs (not description, jobs)
};

// Parses and checks the file; with quick, applies its [quick] table first. Throws InputError.
SweepFile sweep_file_load(const std::string& path, bool quick = false);

// The digest of a config file's keys and values (not its comments or layout). The runs read the
// file themselves, so sweep_run checks it again around every run. Throws InputError (Config::load).
std::string sweep_config_digest(const std::string& config);

// A TOML value as the text shown in tables: a string as its value (no quotes, escapes read), a
// float as value_shortest.
std::string value_display(const std::string& toml_text);
// TOML text with a float as the shortest text that reads back to it (0.3, not 0.29999999999999999),
// anything else as it is: for messages.
std::string value_shortest(const std::string& toml_text);

}  // namespace sa

#pragma once
// sabench merge: joins the output directories of shards (or of any partial runs of one sweep)
// into one. All inputs must come from the same sweep definition (equal hash). Each finished run is
// copied with its record and log (atomically: copy to a hidden sibling, then rename); a run
// present in several inputs must be the same run (equal key) and is taken once. runs.csv and
// summary.json are rebuilt from the result, so a merged directory equals an unsharded one.
#include <string>
#include <vector>

namespace sa {

struct MergeOutcome {
  int total = 0;                     // runs in the sweep
  int merged = 0;                    // finished runs in out
  std::vector<std::string> missing;  // ids of runs finished in no input
  std::string sweep_file;            // sweep.json's file
  bool quick = false;                // sweep.json's quick: the sweep's --quick form
  int signal = 0;                    // SIGINT, SIGTERM or SIGHUP stopped it between two runs (a new --out is removed)
};

// Throws InputError when an input is not a sweep directory or the inputs disagree. The runs copied
// are shown as progress on stderr (util/progress.hpp) unless quiet.
MergeOutcome sweep_merge(const std::vector<std::string>& inputs, const std::string& out, bool quiet = false);

}  // namespace sa

#pragma once
// What `sabench sweep` and `sabench reproduce` share: the default output directory and the
// closing report with its exit status.
#include <string>

#include "harness/shard.hpp"
#include "harness/sweep_file.hpp"
#include "harness/sweep_run.hpp"

namespace sa {

// results/NAME, results/quick/NAME with --quick; shards get results/NAME.shard-I-of-N.
std::string sweep_default_out(const SweepFile& s, const Shard& shard);

// Prints the outcome (stdout: one line; stderr: failures, interruption with the resume command)
// and returns the exit status.
int sweep_report(const SweepFile& s, const SweepOptions& o, const SweepOutcome& r);

}  // namespace sa

#pragma once
// runs.csv and summary.json of a sweep directory, rebuilt from its run records and the runs' own
// metrics.json (so a merged directory and a directory that grew over several interrupted
// sessions produce them the same way).
//
// runs.csv: one row per run, by index: run, status, the varied parameters, seed, then every
// scalar metric of metrics.json flattened with dotted names (not the effective config, the run's
// identity "sabench" and "schema_version", per-trial arrays or the paper's reference numbers),
// then wall_s and error.
// summary.json: for every parameter setting (the runs that differ only in seed) the mean,
// median, std, min and max of every numeric metric over its finished runs, plus the machine
// context (harness/machine_context.hpp) and the sweep's identity.
#include <string>

#include <nlohmann/json.hpp>

namespace sa {

void sweep_results_write(const std::string& dir);

// summary.json's content rebuilt from dir's sweep.json and runs.csv alone, for a reference that
// keeps no run records (results/): equal to what sweep_results_write wrote, because runs.csv holds
// every scalar metric as metrics.json has it (numbers in JSON's round-trip form). InputError naming
// the file when runs.csv is not what a sweep writes.
nlohmann::json sweep_summary(const std::string& dir);

}  // namespace sa

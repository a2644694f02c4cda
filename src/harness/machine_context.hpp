#pragma once
// Where and with what a sweep ran, like Google Benchmark's "context": CPU, cores, load, host and
// date, and what the binary is (util/build_info.hpp: version, compiler, build type, MuJoCo, Ipopt
// and NLopt versions, the git revision it was built from and whether the source tree had local
// changes then). Timing numbers mean little without it.
#include <nlohmann/json.hpp>

namespace sa {

nlohmann::json machine_context();
// The CPUs this process may run on (its affinity: taskset, a batch job's cpuset), at least 1.
int cpus_usable();

}  // namespace sa

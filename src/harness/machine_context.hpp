#pragma once
// Where and with what a sweep ran, like Google Benchmark's "context": CPU, cores, load, compiler,
// build type, MuJoCo and Ipopt versions, the git revision of the source (and whether the tree had
// local changes), host and date. Timing numbers mean little without it.
#include <nlohmann/json.hpp>

namespace sa {

nlohmann::json machine_context();

}  // namespace sa

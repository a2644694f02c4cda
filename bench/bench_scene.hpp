#pragma once
// What the benchmarks share: the spray scene at its home posture, the --set overrides given on the
// command line, and the cost of one kinematics + Jacobian evaluation (the unit every cycle time is
// expressed in, so ratios compare across machines and loads).
#include <string>
#include <vector>

#include "core/frame.hpp"
#include "util/config.hpp"

namespace sa {

struct BenchScene {
  ModelPtr m = scene_load("spray");
  Arm arm = arm_make(m.get());
  int nozzle = scene_id(m.get(), mjOBJ_SITE, "nozzle");
  Vec7 home;
  BenchScene();
};

BenchScene& bench_scene();

// The --set key=value arguments (applied to every config a benchmark builds); main() fills them.
std::vector<std::string>& bench_sets();
Config bench_config(const std::vector<std::string>& more = {});

// This thread's CPU time, s. Timings here use it: on the shared 2-core machine wall time also
// counts the time other jobs held the core.
double thread_cpu_s();

// Median thread-CPU seconds of one eff_frame_eval at the home posture, measured once per process.
double kinematics_jacobian_s();

}  // namespace sa

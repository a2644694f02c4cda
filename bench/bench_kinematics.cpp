// BM_KinematicsJacobian: one kinematics + site Jacobian evaluation (eff_frame_eval), the unit of
// cost that the cycle benchmarks' kin_evals counter divides by.
#include <benchmark/benchmark.h>

#include "bench_scene.hpp"

namespace sa {
namespace {

void BM_KinematicsJacobian(benchmark::State& state) {
  BenchScene& s = bench_scene();
  ArmKin k = arm_kin_make(s.arm);
  EffFrame f;
  Vec7 x = s.home;
  for (auto _ : state) {
    x[0] += 1e-9;  // a new state each time
    eff_frame_eval(s.arm, k, s.nozzle, x, f);
    benchmark::DoNotOptimize(f.J.data());
  }
}
BENCHMARK(BM_KinematicsJacobian);

}  // namespace
}  // namespace sa

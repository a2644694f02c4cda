// BM_gA/<eval>/<beta>/<points>: g_A alone, the paper's direct sum (eval 0) against the fast
// evaluation (eval 1: running sums for constant beta, the hash grid for the distance kernel), for
// constant beta (0) and the kernel (1), 10^3 .. 10^6 points spread over a 0.6 m square.
#include <benchmark/benchmark.h>

#include <random>

#include "core/modulation.hpp"

namespace sa {
namespace {

void BM_gA(benchmark::State& state) {
  Modulation mod;
  mod.eval = state.range(0) ? Modulation::Eval::Fast : Modulation::Eval::Direct;
  mod.beta = state.range(1) ? Modulation::Beta::Kernel : Modulation::Beta::Constant;
  mod.sigma = 0.01;
  mod.cutoff = 0.03;
  const int n = static_cast<int>(state.range(2));
  History e(0, mod.cutoff);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < n; ++i) e.add(Vec3(0.8, u(rng), 0.6 + u(rng)));
  Vec3 phi(0.8, 0.0, 0.6);
  for (auto _ : state) {
    phi.y() += 1e-7;
    benchmark::DoNotOptimize(g_A(mod, e, phi));
  }
  state.SetLabel(std::string(state.range(0) ? "fast" : "direct") + "/" + (state.range(1) ? "kernel" : "constant"));
}
BENCHMARK(BM_gA)->ArgsProduct({{0, 1}, {0, 1}, {1000, 10000, 100000, 1000000}});

}  // namespace
}  // namespace sa

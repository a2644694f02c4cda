// BM_gA/<eval>/<beta>/<points>/<layout>: g_A alone, the paper's direct sum (eval 0) against the
// fast evaluation (eval 1: running sums for constant beta, the hash grid for the distance kernel),
// for constant beta (0) and the kernel (1), 10^3 .. 10^6 points spread over a 0.6 m square
// (layout 0) or laid as a spraying job does (layout 1, the kernel only; bench_scene.hpp).
#include <benchmark/benchmark.h>

#include "bench_scene.hpp"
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
  const auto layout = state.range(3) ? GaLayout::Raster : GaLayout::Uniform;
  History e(0, mod.cutoff);
  Vec3 phi = ga_history(e, n, layout);
  for (auto _ : state) {
    phi.y() += 1e-7;
    benchmark::DoNotOptimize(g_A(mod, e, phi));
  }
  state.SetLabel(std::string(state.range(0) ? "fast" : "direct") + "/" + (state.range(1) ? "kernel" : "constant") +
                 (layout == GaLayout::Raster ? "/raster" : ""));
}
BENCHMARK(BM_gA)->ArgsProduct({{0, 1}, {0, 1}, {1000, 10000, 100000, 1000000}, {0}});
BENCHMARK(BM_gA)->ArgsProduct({{0, 1}, {1}, {1000, 10000, 100000, 1000000}, {1}});

}  // namespace
}  // namespace sa

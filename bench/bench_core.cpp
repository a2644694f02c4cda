// Microbenchmarks of the shared-autonomy core (Google Benchmark; --benchmark_out=F.json
// --benchmark_out_format=json for JSON):
//   BM_KinematicsJacobian            one kinematics + site Jacobian evaluation, the unit of cost
//   BM_Cycle/<mode>/<points>         one spraying control cycle, setup + solve, Ipopt
//   BM_gA/<eval>/<beta>/<points>     g_A alone, the paper's direct sum against the fast evaluation
#include <benchmark/benchmark.h>

#include <memory>
#include <random>

#include "core/cycle.hpp"
#include "core/mode.hpp"
#include "core/solver.hpp"
#include "spray/spray_task.hpp"

namespace sa {
namespace {

struct Scene {
  ModelPtr m = scene_load("spray");
  Arm arm = arm_make(m.get());
  int nozzle = scene_id(m.get(), mjOBJ_SITE, "nozzle");
  Vec7 home;
  Scene() {
    DataPtr d = data_make(m.get());
    scene_reset(m.get(), d.get(), "home");
    home = arm_q(arm, d.get());
  }
};

Scene& scene() {
  static Scene s;
  return s;
}

void BM_KinematicsJacobian(benchmark::State& state) {
  Scene& s = scene();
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

// A spraying cycle: the operator input h walks back and forth along a 0.2 m line on the wall at
// 0.2 m/s (g_H pulls the aim point to it, as in a job), the arm follows
// (x_t = previous command), `points` history points lie on the wall in a band below the path.
void BM_Cycle(benchmark::State& state) {
  const Mode mode = static_cast<Mode>(state.range(0));
  const int n_points = static_cast<int>(state.range(1));
  Scene& s = scene();
  Config c;
  SprayTask task(s.arm, s.nozzle, mode, s.home, spray_standoff(s.m.get()), c);
  auto solver = solver_make(c);
  // Constant beta as in the paper, its total strength |beta_0| n fixed at 0.05 so the target
  // stays within reach at every history size: this measures the cost of a cycle, not behaviour.
  Modulation mod;
  mod.beta_0 = -0.05 / std::max(n_points, 1);
  History history(0, mod.cutoff);

  ArmKin k = arm_kin_make(s.arm);
  EffFrame f;
  eff_frame_eval(s.arm, k, s.nozzle, s.home, f);
  const Vec3 center = f.o + task.standoff.delta * f.axis();
  const Vec3 side = f.R.col(0), up = f.R.col(1), d = f.axis();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n_points; ++i)
    history.add(center + (u(rng) - 0.5) * 0.4 * side - (0.06 + 0.1 * u(rng)) * up);
  task.avoid.points = history.points();

  Vec7 x_t = s.home;
  task.smooth.reset(x_t);
  double setup_s = 0, solve_s = 0, iterations = 0;
  int cycle = 0, failures = 0;
  CycleReport r;
  for (auto _ : state) {
    const int phase = cycle % 100;
    const double along = 0.004 * (phase < 50 ? phase : 100 - phase) - 0.1;  // triangle wave, m
    const Command cmd = cycle_run(task.problem, *solver, x_t, 0.02, [&] {
      eff_frame_eval(s.arm, k, s.nozzle, x_t, f);
      const Vec3 phi = f.o + task.standoff.delta * f.axis();  // planar stand-in for the ray hit
      const Vec3 h = center + along * side;
      task.set_goal(phi + control_input(mode, mod, history, h, phi), d);
      return true;
    }, r);
    task.smooth.push(cmd.x);
    x_t = cmd.x;
    setup_s += r.setup_s;
    solve_s += r.solve_s;
    iterations += r.solve.iterations;
    failures += !r.solve.ok;
    ++cycle;
  }
  state.counters["setup_us"] = 1e6 * setup_s / cycle;
  state.counters["solve_us"] = 1e6 * solve_s / cycle;
  state.counters["iterations"] = iterations / cycle;
  state.counters["failed"] = static_cast<double>(failures) / cycle;
  state.SetLabel(mode_name(mode));
}
BENCHMARK(BM_Cycle)
    ->ArgsProduct({{static_cast<int>(Mode::Direct), static_cast<int>(Mode::Modulation),
                    static_cast<int>(Mode::Constraint)},
                   {0, 100, 469, 1000, 10000}})
    ->Unit(benchmark::kMicrosecond);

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

BENCHMARK_MAIN();

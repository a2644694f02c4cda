#include "cycle_loop.hpp"

#include <random>

#include "bench_scene.hpp"

namespace sa {

CycleLoop::CycleLoop(const CycleLoopOptions& o)
    : o_(o),
      c_(bench_config({"solver.backend=\"" + o.backend + "\"",
                       "task.avoid_screening=\"" + o.screening + "\""})),
      history_(0, Modulation{}.cutoff),
      k_(arm_kin_make(bench_scene().arm)) {
  BenchScene& s = bench_scene();
  task_ = std::make_unique<SprayTask>(s.arm, s.nozzle, o.mode, s.home, spray_standoff(s.m.get()), c_);
  solver_ = task_->solver(solver_make(c_));
  // Constant beta as in the paper, its total strength |beta_0| n fixed at 0.05 so the target stays
  // within reach at every history size: this measures the cost of a cycle, not behaviour.
  mod_.beta_0 = -0.05 / std::max(o.points, 1);
  eff_frame_eval(s.arm, k_, s.nozzle, s.home, f_);
  center_ = f_.o + task_->standoff.delta * f_.axis();
  side_ = f_.R.col(0);
  up_ = f_.R.col(1);
  d_ = f_.axis();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < o.points; ++i) history_.add(center_ + (u(rng) - 0.5) * 0.4 * side_ - (0.06 + 0.1 * u(rng)) * up_);
  x_t_ = s.home;
  task_->smooth.reset(x_t_);
}

const CycleReport& CycleLoop::step() {
  BenchScene& s = bench_scene();
  const int phase = cycles % 100;
  const double along = 0.004 * (phase < 50 ? phase : 100 - phase) - 0.1;  // triangle wave, m
  const double cpu0 = thread_cpu_s();
  const Command cmd = cycle_run(task_->problem, *solver_, x_t_, 0.02, [&] {
    eff_frame_eval(s.arm, k_, s.nozzle, x_t_, f_);
    const Vec3 phi = f_.o + task_->standoff.delta * f_.axis();  // planar stand-in for the ray hit
    const Vec3 h = center_ + along * side_;
    task_->set_goal(phi + control_input(o_.mode, mod_, history_, h, phi), d_);
    task_->set_avoid_points(history_, x_t_);
    return true;
  }, r_);
  last_cpu_s = thread_cpu_s() - cpu0;
  cpu_s += last_cpu_s;
  task_->smooth.push(cmd.x);
  x_t_ = cmd.x;
  setup_s += r_.setup_s;
  solve_s += r_.solve_s;
  iterations += r_.solve.iterations;
  rows += task_->problem.n_constraints();
  failures += !r_.solve.ok;
  ++cycles;
  return r_;
}

}  // namespace sa

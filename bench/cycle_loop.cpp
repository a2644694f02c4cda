#include "cycle_loop.hpp"

#include <random>

#include "bench_scene.hpp"

namespace sa {

namespace {

// The default job's acting regime (its raster on the spray scene's target, the default delay).
ActingDefaults default_job() {
  Settings s = bench_settings();
  SprayParams p;
  s.read([&](KeyVisitor& v) { spray_keys(v, p); });
  return spray_acting_defaults(raster_geometry(wall_from_model(bench_scene().m.get()).target, p.op), p.task.delay);
}

std::vector<std::string> loop_sets(const CycleLoopOptions& o) {
  // Constant beta as in the paper, its total strength |beta_0| n fixed at 0.05 so the target stays
  // within reach at every history size: this measures the cost of a cycle, not behaviour.
  std::vector<std::string> sets;
  if (!o.hessian.empty()) sets.push_back("solver.hessian=\"" + o.hessian + "\"");
  for (std::string s : {"solver.backend=\"" + o.backend + "\"", "task.avoid_screening=\"" + o.screening + "\"",
                        "modulation.beta_0=" + std::to_string(-0.05 / std::max(o.points, 1)),
                        "task.avoid_radius=" + std::to_string(o.binding ? default_job().avoid_radius : 0.03)})
    sets.push_back(s);
  return sets;
}

}  // namespace

CycleLoop::CycleLoop(const CycleLoopOptions& o)
    : o_(o), s_(bench_settings(loop_sets(o))), history_(0, 0.06), k_(arm_kin_make(bench_scene().arm)) {
  BenchScene& s = bench_scene();
  spray_resolve(s_, s.m.get());
  s_.read([&](KeyVisitor& v) { spray_keys(v, p_); });
  env_ = std::make_unique<SprayEnv>(s.m.get(), s.arm, s.nozzle, wall_from_model(s.m.get()), p_.task.psi, p_.dep, 0.02);
  task_ = std::make_unique<SprayTask>(*env_, p_.task);
  arbiter_ = arbiter_make(o.mode, s_);
  solver_ = solver_make(p_.common.solver);
  arbiter_->attach(task_->problem(), task_->history_constraint());
  eff_frame_eval(s.arm, k_, s.nozzle, s.home, f_);
  center_ = f_.o + task_->standoff.delta * f_.axis();
  side_ = f_.R.col(0);
  up_ = f_.R.col(1);
  d_ = f_.axis();
  if (o.binding) {
    const ActingDefaults job = default_job();
    const int per_pass = static_cast<int>(0.6 / job.advance);  // 0.6 m passes about the path's middle
    for (int i = 0; i < o.points; ++i)
      history_.add(center_ + ((i % per_pass) * job.advance - 0.3) * side_ - (1 + i / per_pass) * job.row_spacing * up_);
  } else {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < o.points; ++i)
      history_.add(center_ + (u(rng) - 0.5) * 0.4 * side_ - (0.06 + 0.1 * u(rng)) * up_);
  }
  task_->history_constraint()->set_history(history_);
  x_t_ = s.home;
  task_->reset(x_t_);
}

const CycleReport& CycleLoop::step() {
  BenchScene& s = bench_scene();
  const int phase = cycles % 100;
  const double along = 0.004 * (phase < 50 ? phase : 100 - phase) - 0.1;  // triangle wave, m
  const double cpu0 = thread_cpu_s();
  const Command cmd = cycle_run(
      task_->problem(), x_t_, 0.02,
      [&] {
        eff_frame_eval(s.arm, k_, s.nozzle, x_t_, f_);
        ArbiterIn in;
        in.phi = f_.o + task_->standoff.delta * f_.axis();  // planar stand-in for the ray hit
        in.h = center_ + along * side_;
        in.e = &history_;
        ArbiterOut out;
        arbiter_->control(in, out);
        task_->set_target(in.phi + out.u, d_);
        task_->problem().prepare();
        return true;
      },
      [&](Problem& p, Vec7& x) { return arbiter_->solve(p, *solver_, x); }, r_);
  last_cpu_s = thread_cpu_s() - cpu0;
  cpu_s += last_cpu_s;
  task_->sent(cmd.x);
  x_t_ = cmd.x;
  setup_s += r_.setup_s;
  solve_s += r_.solve_s;
  iterations += r_.solve.iterations;
  rows += task_->problem().n_constraints();
  int avoid_rows = 0, avoid_active = 0;
  arbiter_->activity(task_->problem(), avoid_rows, avoid_active);
  active += avoid_active;
  failures += !r_.solve.ok;
  ++cycles;
  return r_;
}

}  // namespace sa

#include "spray/spray_task.hpp"

namespace sa {

double spray_standoff(const mjModel* m) {
  const int k = mj_name2id(m, mjOBJ_NUMERIC, "spray_standoff");
  return k >= 0 ? m->numeric_data[m->numeric_adr[k]] : 0.25;
}

SprayTask::SprayTask(const Arm& arm, int nozzle_site, Mode mode, const Vec7& x_home, double standoff_default,
                     Config& c)
    : problem(arm, nozzle_site) {
  standoff.delta = c.get("task.standoff", standoff_default, kPositive);
  // 0.25 rad (14 deg): a shotcrete-like cone, footprint radius 7 cm at the 0.28 m standoff.
  gaze_at.psi = c.get("task.psi", 0.25, Range{0, 1.5, true});
  avoid.r = c.get("task.avoid_radius", 0.03, kPositive);
  const auto x_n = c.get("task.nominal", std::vector<double>(x_home.begin(), x_home.end()), kAnyNumber, kArmDof);
  nominal.x_n = Eigen::Map<const Vec7>(x_n.data());
  const auto omega = c.get("task.omega", std::vector<double>{1e2, 1e1, 1.0}, kNonNegative, 3);
  smooth.omega = {omega[0], omega[1], omega[2]};

  problem.add_cost(look_at, c.get("task.rho.look_at", 1e4, kNonNegative));
  // cos(theta) - 1 is quadratic in theta, so its square is quartic: it needs a large weight to
  // hold the nozzle within a few degrees of the normal (measured: 1e2 gives 11 deg mean, 1e4 5 deg).
  problem.add_cost(axis_align, c.get("task.rho.axis_align", 1e4, kNonNegative));
  problem.add_cost(standoff, c.get("task.rho.standoff", 1e3, kNonNegative));
  problem.add_cost(nominal, c.get("task.rho.nominal", 1e-2, kNonNegative));
  problem.add_cost(smooth, c.get("task.rho.smooth", 1.0, kNonNegative));
  problem.add_constraint(gaze_at);
  // Screening gives the full set's solution at a cost that follows the points near the arm, not
  // the history (core/avoid_screen.hpp); "full" is the paper's form, for Fig. 7.
  // "working_set" solves with the screened points near the axis first (AvoidWorkingSet), the same
  // solution again with rows that stop growing with the history.
  const std::string screening =
      c.get("task.avoid_screening", std::string("working_set"), {"working_set", "reachable", "full"});
  if (mode == Mode::Constraint) problem.add_constraint(avoid);
  if (mode == Mode::Constraint && screening == "reachable") screen = std::make_unique<AvoidScreen>(arm, nozzle_site);
  working_set = mode == Mode::Constraint && screening == "working_set";
}

std::unique_ptr<Solver> SprayTask::solver(std::unique_ptr<Solver> backend) {
  if (!working_set) return backend;
  auto w = std::make_unique<AvoidWorkingSet>(std::move(backend), avoid);
  working_set_solver_ = w.get();
  return w;
}

void SprayTask::set_avoid_points(const History& e, const Vec7& x_t) {
  // The working set picks its rows in the solve; without its solver, all points (the same solution).
  if (working_set_solver_) working_set_solver_->set_history(e);
  avoid.points = screen ? screen->select(e, avoid.r, x_t, problem.lo(), problem.hi()) : e.points();
}

void SprayTask::set_goal(const Vec3& p_t, const Vec3& d) {
  look_at.p = p_t;
  standoff.p = p_t;
  gaze_at.p = p_t;
  axis_align.d = d;
}

}  // namespace sa

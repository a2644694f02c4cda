#include "spray/spray_task.hpp"

namespace sa {

void spray_task_keys(KeyVisitor& v, SprayTaskParams& p) {
  v.number(p.rho_look_at, {"task.rho.look_at", "1", "weight of LookAt (eq. 9), 0 = off"}, kNonNegative);
  // cos(theta) - 1 is quadratic in theta, so its square is quartic: it needs a large weight to
  // hold the nozzle within a few degrees of the normal (measured: 1e2 gives 11 deg mean, 1e4 5 deg).
  v.number(p.rho_axis_align, {"task.rho.axis_align", "1", "weight of EffAxisAlign (eq. 10), 0 = off"}, kNonNegative);
  v.number(p.rho_standoff, {"task.rho.standoff", "1", "weight of StandoffDist (eq. 11), 0 = off"}, kNonNegative);
  posture_keys(v, p.posture);
  v.number(p.standoff, {"task.standoff", "m", "standoff distance delta* of StandoffDist"}, Range{0.01, 5},
           "the scene's numeric spray_standoff");
  v.number(p.psi, {"task.psi", "rad", "half-angle psi of the spray cone (GazeAt, deposition)"}, Range{0, 1.5, true});
  v.number(p.avoid_radius, {"task.avoid_radius", "m", "radius r of AvoidLookAtSphere (eq. 14)"}, Range{0, 1, true},
           "the planned raster: s + min((L - s) / 4, margin / (rows - 1)), docs/spraying.md \"The acting regime\"");
  v.choice(p.screening,
           {"task.avoid_screening", "",
            "which AvoidLookAtSphere rows enter a solve (same solution): "
            "working set, reachable points, or every point (the paper's form)"},
           {{"working_set", AvoidConstraint::Screening::WorkingSet},
            {"reachable", AvoidConstraint::Screening::Reachable},
            {"full", AvoidConstraint::Screening::Full}});
  v.integer(p.delay, {"history.delay", "1", "cycles before a sprayed point enters e_{0:t}"}, Range{0, 1e6});
  v.number(p.grid_cell,
           {"history.grid_cell", "m", "hash-grid cell of e_{0:t}; a kernel query visits the cells within its cut-off"},
           Range{1e-3, 10});
}

double spray_standoff(const mjModel* m) {
  const int k = mj_name2id(m, mjOBJ_NUMERIC, "spray_standoff");
  return k >= 0 ? m->numeric_data[m->numeric_adr[k]] : 0.25;
}

SprayTask::SprayTask(const SprayEnv& env, const SprayTaskParams& p)
    : env_(env),
      problem_(env.arm(), env.nozzle()),
      history_(p.delay, p.grid_cell),
      avoid_(env.arm(), env.nozzle(), p.avoid_radius.value(), p.screening) {
  standoff.delta = p.standoff.value();
  gaze_at.psi = p.psi;
  problem_.add_cost(look_at, p.rho_look_at);
  problem_.add_cost(axis_align, p.rho_axis_align);
  problem_.add_cost(standoff, p.rho_standoff);
  posture.add_to(problem_, p.posture);
  problem_.add_constraint(gaze_at);
}

void SprayTask::reset(const Vec7& x) {
  posture.smooth.reset(x);
  history_.clear();
}

void SprayTask::observe(const Cycle& c) {
  if (c.in.tool) history_.log(c.phi);
  avoid_.set_history(history_);
}

void SprayTask::set_target(const Vec3& p_t, const Vec3& d) {
  look_at.p = p_t;
  standoff.p = p_t;
  gaze_at.p = p_t;
  axis_align.d = d;
}

void SprayTask::set_goal(Cycle& c) {
  // p_t = phi_t + u_t, put back onto the surface (a no-op on a plane).
  const Wall& w = env_.wall();
  p_uv_ = wall_chart(w, c.phi + c.out.u);
  set_target(wall_point(w, p_uv_.x(), p_uv_.y()), -wall_normal(w, p_uv_.x(), p_uv_.y()));
  problem_.prepare();
}

}  // namespace sa

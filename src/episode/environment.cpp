#include "episode/environment.hpp"

#include <cmath>
#include <cstdio>

#include "robot/actuation.hpp"
#include "util/error.hpp"

namespace sa {

Environment::Environment(const mjModel* m, const Arm& arm, double dt) : m_(m), arm_(arm), d_(data_make(m)), dt_(dt) {
  const double h = m->opt.timestep;
  const double n = std::round(dt / h);
  char what[256];
  if (!(h > 0) || !std::isfinite(h)) {
    std::snprintf(what, sizeof(what), ": timestep %g s: expected a positive number", h);
    throw InputError(scene_name(m) + what);
  }
  if (n < 1 || std::abs(n * h - dt) > 1e-9 * dt) {
    std::snprintf(what, sizeof(what), "key 'run.dt': %g s is not a whole multiple of the %g s timestep of ", dt, h);
    throw InputError(std::string(what) + scene_name(m) + " (physics would run another period than the cycle's)");
  }
  substeps_ = static_cast<int>(n);
}

void Environment::reset() {
  scene_reset(m_, d_.get(), "home");
  set_tool(false);
  unstable_.clear();
  tracking_error_ = 0;
}

const mjData* Environment::forward() {
  mj_forward(m_, d_.get());
  return d_.get();
}

void Environment::step(const Cycle& c) {
  set_tool(c.in.tool);
  const Vec7 qd = (c.cmd.x - c.x_t) / dt_;
  const double h = m_->opt.timestep;
  for (int i = 0; i < substeps_ && unstable_.empty(); ++i) {
    actuate_arm(arm_, d_.get(), c.x_t + qd * (i * h), qd);
    mj_step(m_, d_.get());
    after_substep();
    if (std::string bad = scene_nonfinite(m_, d_.get()); !bad.empty()) unstable_ = "simulation unstable: " + bad;
    else if (std::string w = scene_warning(d_.get()); !w.empty()) unstable_ = "simulation unstable: " + w;
  }
  if (!unstable_.empty()) {
    char at[96];
    std::snprintf(at, sizeof(at), " in cycle %d (t = %.2f s)", c.k, c.t);
    unstable_ += at;
  }
  // Poses of the new state for the next perception and the after-cycle hook: kinematics only, the
  // next mj_step recomputes the rest (a full mj_forward here was 8% of a spraying job).
  mj_kinematics(m_, d_.get());
  tracking_error_ = (arm_q(arm_, d_.get()) - c.cmd.x).cwiseAbs().maxCoeff();
  after_step(c);
}

}  // namespace sa

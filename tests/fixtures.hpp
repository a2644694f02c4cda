#pragma once
// Reference problems shared by the tests of the problem and of the solver backends.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/mode.hpp"
#include "grasp/grasp_task.hpp"
#include "spray/spray_task.hpp"

namespace sa {

// A spraying cycle at the home posture: the target p_t moved 4 cm sideways on the wall from where
// the nozzle looks, history points around p_t.
struct SprayFixture {
  ModelPtr m = scene_load("spray");
  Arm arm = arm_make(m.get());
  int nozzle = scene_id(m.get(), mjOBJ_SITE, "nozzle");
  Vec7 x_t = arm_home(m.get(), arm);
  std::vector<Vec3> points;
  Config cfg;
  std::unique_ptr<SprayTask> task;
  double x_t_cost = 0;

  explicit SprayFixture(Mode mode, const std::vector<std::string>& sets = {}) {
    for (const auto& s : sets) cfg.set(s);
    task = std::make_unique<SprayTask>(arm, nozzle, mode, x_t, spray_standoff(m.get()), cfg);
    ArmKin k = arm_kin_make(arm);
    EffFrame f;
    eff_frame_eval(arm, k, nozzle, x_t, f);
    const Vec3 p0 = f.o + task->standoff.delta * f.axis();
    const Vec3 p_t = p0 + 0.04 * f.R.col(0);
    task->set_goal(p_t, f.axis());
    for (int i = 0; i < 12; ++i) {
      const double a = 2 * M_PI * i / 12;
      points.push_back(p_t + 0.01 * (std::cos(a) * f.R.col(0) + std::sin(a) * f.R.col(1)));
    }
    task->avoid.points = points;
    task->smooth.reset(x_t);
    task->problem.set_bounds(x_t, 0.02);
    task->problem.prepare();
    task->problem.eval(x_t);
    x_t_cost = task->problem.cost();
  }
};

// A grasping cycle at the home posture: the position goal 7 cm away, the orientation goal turned
// 0.3 rad about z; no constraints beyond the bounds.
struct GraspFixture {
  ModelPtr m = scene_load("grasp");
  Arm arm = arm_make(m.get());
  int tcp = scene_id(m.get(), mjOBJ_SITE, "tcp");
  Vec7 x_t = arm_home(m.get(), arm);
  Config cfg;
  std::unique_ptr<GraspTask> task;

  GraspFixture() {
    task = std::make_unique<GraspTask>(arm, tcp, x_t, cfg);
    ArmKin k = arm_kin_make(arm);
    EffFrame f;
    eff_frame_eval(arm, k, tcp, x_t, f);
    task->set_goal(f.o + Vec3(0.05, -0.03, -0.04), Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix() * f.R);
    task->smooth.reset(x_t);
    task->problem.set_bounds(x_t, 0.02);
    task->problem.prepare();
  }
};

}  // namespace sa

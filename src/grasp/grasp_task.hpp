#pragma once
// The grasping objective of section V-A: EffPos to phi_pos(x_t) + u_t (eq. 7), EffOri to the grasp
// orientation g_t (eq. 8), Nominal and MotionSmooth; no constraints beyond the bounds.
// Config keys (optional): task.rho.eff_pos, .eff_ori, .nominal, .smooth; task.omega; task.nominal.
#include "core/problem.hpp"
#include "core/terms/eff_ori.hpp"
#include "core/terms/eff_pos.hpp"
#include "core/terms/motion_smooth.hpp"
#include "core/terms/nominal.hpp"
#include "util/config.hpp"

namespace sa {

struct GraspTask {
  EffPos eff_pos;
  EffOri eff_ori;
  Nominal nominal;
  MotionSmooth smooth;
  Problem problem;

  GraspTask(const Arm& arm, int tcp_site, const Vec7& x_home, Config& c);
  GraspTask(const GraspTask&) = delete;  // the problem points at the terms above
  GraspTask& operator=(const GraspTask&) = delete;

  // Setup phase: the position goal phi_pos(x_t) + u_t and the orientation goal g_t.
  void set_goal(const Vec3& y, const Mat3& g) {
    eff_pos.y = y;
    eff_ori.g = g;
  }
};

}  // namespace sa

#pragma once
// The one kinematics evaluation per iterate that every term reads (EXOTica's "scene update"):
// the effector site's pose and Jacobian at the joint state x, and the evaluation every other body
// point is read from.
#include <Eigen/Geometry>

#include "robot/arm.hpp"

namespace sa {

struct EffFrame {
  Vec7 x = Vec7::Zero();      // joint state this frame was evaluated at
  Vec3 o = Vec3::Zero();      // effector position (world)
  Mat3 R = Mat3::Identity();  // effector rotation; column 2 is the approach (spray) axis
  Jac6 J = Jac6::Zero();      // rows 0-2 d o / dx, rows 3-5 angular velocity / dx (world)
  // The evaluation itself, for terms that read other bodies than the effector (arm_body_pos,
  // arm_point_jacobian): null in a frame built by hand.
  const Arm* arm = nullptr;
  const ArmKin* kin = nullptr;

  Vec3 axis() const { return R.col(2); }
  auto Jp() const { return J.topRows<3>(); }
  auto Jw() const { return J.bottomRows<3>(); }
};

// Evaluates f at x: one arm_forward and one site Jacobian.
void eff_frame_eval(const Arm& arm, ArmKin& k, int site, const Vec7& x, EffFrame& f);

// A fixed world point w seen from the effector: pe = R^T (w - o), and d pe / dx (3x7).
// Shared by LookAt, GazeAt and AvoidLookAtSphere.
void point_in_eff(const EffFrame& f, const Vec3& w, Vec3& pe, Jac3& dpe);

// [v]x, the matrix of v x (.).
inline Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace sa

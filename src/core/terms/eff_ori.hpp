#pragma once
// EffOri, eq. (8): effector orientation to the goal g, the error taken on SO(3):
// phi = log(R g^T), the world-frame rotation vector from g to R (zero when aligned).
#include <Eigen/Geometry>

#include "core/term.hpp"

namespace sa {

// Inverse of the left Jacobian of SO(3) at rotation vector v: d log(exp(w) R_v) = Jl^-1(v) w.
inline Mat3 so3_left_jacobian_inv(const Vec3& v) {
  const double t = v.norm();
  const Mat3 S = skew(v);
  // Series below 1e-4 rad: the closed form loses digits to cancellation.
  const double c = t < 1e-4 ? 1.0 / 12.0 + t * t / 720.0
                            : 1.0 / (t * t) - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  return Mat3::Identity() - 0.5 * S + c * S * S;
}

inline Vec3 so3_log(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

struct EffOri final : Term {
  Mat3 g = Mat3::Identity();  // goal rotation g_t

  const char* name() const override { return "EffOri"; }
  int dim() const override { return 3; }
  void eval(const EffFrame& f, Eigen::Ref<VecX> phi, Eigen::Ref<TermJac> J) const override {
    const Vec3 v = so3_log(f.R * g.transpose());
    phi = v;
    J = so3_left_jacobian_inv(v) * f.Jw();
  }
};

}  // namespace sa

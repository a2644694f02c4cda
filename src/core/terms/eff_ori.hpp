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
  const double c =
      t < 1e-4 ? 1.0 / 12.0 + t * t / 720.0 : 1.0 / (t * t) - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  return Mat3::Identity() - 0.5 * S + c * S * S;
}

// c(t) / t with c' the derivative of the coefficient c above: the S^2 term's change along v.
inline double so3_left_jacobian_inv_dc(double t) {
  // Series below 0.1 rad (c = 1/12 + t^2/720 + t^4/30240): the closed form's terms are ~2/t^3.
  if (t < 0.1) return 1.0 / 360.0 + t * t / 7560.0;
  const double s = std::sin(0.5 * t), cot = std::cos(0.5 * t) / s;
  return (-2.0 / (t * t * t) + (t / (s * s) + 2.0 * cot) / (4.0 * t * t)) / t;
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
  // J_i = A(v) z_i with A = Jl^-1(v), dv/dq_j = J_j, and dz_i/dq_j = z_j x z_i for j < i (the
  // chain's axes), so w . d^2 phi / dq_i dq_j = w . dA[J_j] z_i + (A^T w) . (z_j x z_i), where
  // dA[d] = -S(d)/2 + c'(t) (v . d / t) S(v)^2 + c(t) (S(d) S(v) + S(v) S(d)).
  bool curvature(const EffFrame& f, Eigen::Ref<const VecX> w, Curvature& cv) const override {
    const Vec3 v = so3_log(f.R * g.transpose()), wv = w.head<3>();
    const double t = v.norm();
    const double c =
        t < 1e-4 ? 1.0 / 12.0 + t * t / 720.0 : 1.0 / (t * t) - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
    const double k = so3_left_jacobian_inv_dc(t);
    const Mat3 A = so3_left_jacobian_inv(v), S = skew(v), S2 = S * S;
    const Jac3 Z = f.Jw(), J = A * Z;
    const Vec3 u = A.transpose() * wv;
    Mat7 H;
    for (int j = 0; j < kArmDof; ++j) {
      const Vec3 d = J.col(j);
      const Mat3 Sd = skew(d);
      const Mat3 dA = -0.5 * Sd + (k * v.dot(d)) * S2 + c * (Sd * S + S * Sd);
      H.col(j) = Z.transpose() * (dA.transpose() * wv);
      for (int i = j + 1; i < kArmDof; ++i) H(i, j) += u.dot(Z.col(j).cross(Z.col(i)));
    }
    cv.kin += 0.5 * (H + H.transpose());
    return true;
  }
};

}  // namespace sa

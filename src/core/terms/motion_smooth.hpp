#pragma once
// MotionSmooth, eq. (13): joint velocity, acceleration and jerk of the new state x by backward
// differences over the previous three solutions x_t, x_{t-1}, x_{t-2}, weighted by omega_1..3:
//   v = x - x_t,  a = x - 2 x_t + x_{t-1},  j = x - 3 x_t + 3 x_{t-1} - x_{t-2}.
// No 1/dt scaling, as in EXOTica's JointSmoothingBackwardDifference which the paper used: the
// omegas are per-cycle weights (scaling by 1/dt^k would only rescale them by a fixed 50^k at
// 50 Hz, and makes the jerk weight 1e5 times the velocity weight for the same effect).
// phi stacks sqrt(omega_k) times each difference, so ||phi||^2 is eq. (13).
#include <array>
#include <cmath>

#include "core/term.hpp"

namespace sa {

struct MotionSmooth final : Term {
  std::array<Vec7, 3> prev{Vec7::Zero(), Vec7::Zero(), Vec7::Zero()};  // x_t, x_{t-1}, x_{t-2}
  std::array<double, 3> omega{1e2, 1e1, 1.0};                          // EXOTica's example

  // Shifts the window after a cycle whose command was x.
  void push(const Vec7& x) {
    prev[2] = prev[1];
    prev[1] = prev[0];
    prev[0] = x;
  }
  // Starts at rest at x.
  void reset(const Vec7& x) { prev = {x, x, x}; }

  const char* name() const override { return "MotionSmooth"; }
  int dim() const override { return 3 * kArmDof; }
  void eval(const EffFrame& f, Eigen::Ref<VecX> phi, Eigen::Ref<TermJac> J) const override {
    const Vec7& x = f.x;
    const double w1 = std::sqrt(omega[0]), w2 = std::sqrt(omega[1]), w3 = std::sqrt(omega[2]);
    phi.segment<kArmDof>(0) = w1 * (x - prev[0]);
    phi.segment<kArmDof>(kArmDof) = w2 * (x - 2 * prev[0] + prev[1]);
    phi.segment<kArmDof>(2 * kArmDof) = w3 * (x - 3 * prev[0] + 3 * prev[1] - prev[2]);
    J.setZero();
    for (int i = 0; i < kArmDof; ++i) {
      J(i, i) = w1;
      J(kArmDof + i, i) = w2;
      J(2 * kArmDof + i, i) = w3;
    }
  }
  // Linear in x: no curvature.
  bool curvature(const EffFrame&, Eigen::Ref<const VecX>, Curvature&) const override { return true; }
};

}  // namespace sa

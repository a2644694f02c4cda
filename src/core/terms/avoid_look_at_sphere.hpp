#pragma once
// AvoidLookAtSphere, eq. (14), a constraint per logged point e_tau: r^2 - d^2 <= 0, d the distance
// from e_tau to the approach axis (an infinite line, as in EXOTica), i.e. d^2 = p_x^2 + p_y^2 of
// e_tau in the effector frame.
#include <span>

#include "core/term.hpp"

namespace sa {

struct AvoidLookAtSphere final : Term {
  std::span<const Vec3> points;  // e_{0:t} (world), owned by the history
  double r = 0.03;               // avoidance radius, m

  const char* name() const override { return "AvoidLookAtSphere"; }
  int dim() const override { return static_cast<int>(points.size()); }
  void eval(const EffFrame& f, Eigen::Ref<VecX> phi, Eigen::Ref<TermJac> J) const override {
    Vec3 pe;
    Jac3 dpe;
    for (int i = 0; i < dim(); ++i) {
      point_in_eff(f, points[i], pe, dpe);
      phi[i] = r * r - pe.x() * pe.x() - pe.y() * pe.y();
      J.row(i) = -2 * pe.x() * dpe.row(0) - 2 * pe.y() * dpe.row(1);
    }
  }
};

}  // namespace sa

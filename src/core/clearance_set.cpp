#include "core/clearance_set.hpp"

namespace sa {

double pair_clearance(const EffFrame& f, const ClearanceSet& s, const ClearancePair& p, Vec3& c, Vec3& n) {
  const BodySphere& b = s.spheres[static_cast<std::size_t>(p.sphere)];
  c = sphere_centre(*f.kin, b);
  return shape_distance(s.shapes[static_cast<std::size_t>(p.shape)], c, n) - b.r;
}

void pair_jacobian(const EffFrame& f, const ClearanceSet& s, const ClearancePair& p, const Vec3& c, const Vec3& n,
                   Eigen::Ref<RowJac> J) {
  Jac3 Jc;
  sphere_jacobian(*f.arm, *f.kin, s.spheres[static_cast<std::size_t>(p.sphere)], c, Jc);
  J = n.transpose() * Jc;
}

void add_pair_curvature(const EffFrame& f, const ClearanceSet& s, const ClearancePair& p, const Vec3& c, const Vec3& n,
                        double w, Curvature& cv) {
  if (w == 0) return;
  Jac3 Jc;
  sphere_jacobian(*f.arm, *f.kin, s.spheres[static_cast<std::size_t>(p.sphere)], c, Jc);
  cv.outer.noalias() +=
      Jc.transpose() * (w * shape_distance_hessian(s.shapes[static_cast<std::size_t>(p.shape)], c)) * Jc;
  if (cv.second_order) add_chain_hessian(f.Jw(), w * n, Jc, cv.kin);
}

}  // namespace sa

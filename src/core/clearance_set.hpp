#pragma once
// What a cycle's whole-arm clearance rows are made of, set in the setup phase: the arm's spheres
// (core/sphere_model.hpp, each fixed to a body), the obstacle shapes placed in the world
// (core/shape.hpp), and the pairs of the two that can come near each other this cycle. The cost
// form (terms/arm_clearance.hpp) sums a pair into its row; the constraint form
// (terms/clearance_constraint.hpp) makes a row of each pair.
#include <span>
#include <vector>

#include "core/curvature.hpp"
#include "core/frame.hpp"
#include "core/shape.hpp"
#include "core/sphere_model.hpp"

namespace sa {

struct ClearancePair {
  int sphere = 0, shape = 0;
  int row = 0;      // the cost form's row it adds to
  double d_lo = 0;  // the constraint form's bound: d >= d_lo, m
};

struct ClearanceSet {
  std::span<const BodySphere> spheres;  // owned by whoever made the set (grasp/clearance_model.hpp)
  std::span<const Shape> shapes;
  std::vector<ClearancePair> pairs;
  int rows = 0;  // of the cost form
};

using RowJac = Eigen::Matrix<double, 1, kArmDof>;

// Clearance of a pair's sphere to its shape (the centre's distance less the radius), m, from the
// evaluation in f; c the sphere's centre and n the distance's gradient there, for pair_jacobian.
double pair_clearance(const EffFrame& f, const ClearanceSet& s, const ClearancePair& p, Vec3& c, Vec3& n);
// Its Jacobian (1x7): the shape is fixed, so d d = n . d c.
void pair_jacobian(const EffFrame& f, const ClearanceSet& s, const ClearancePair& p, const Vec3& c, const Vec3& n,
                   Eigen::Ref<RowJac> J);
// Adds w d^2 d to cv, d the pair's clearance: outer J_c^T (d^2 dist) J_c, second order n . d^2 c.
void add_pair_curvature(const EffFrame& f, const ClearanceSet& s, const ClearancePair& p, const Vec3& c, const Vec3& n,
                        double w, Curvature& cv);

}  // namespace sa

#pragma once
// Constraint screening for AvoidLookAtSphere, eq. (14): of the points e_{0:t}, only those that
// could violate r^2 - d^2 <= 0 somewhere in this cycle's box [lo, hi] (joint limits and
// |x - x_t| <= v_max dt) enter the problem. Every other point is satisfied at every x the solver
// may visit, so the feasible set, and with it the solution, is that of the full set. The paper's
// full form stays selectable (task.avoid_screening = "full") for Fig. 7.
//
// Why the bound holds. d(x) is the distance of e from the approach axis (the infinite line, as in
// the term). Go from x_t to any x of the box one joint at a time, joint 7 first. While joint k
// turns, joints 1..k-1 are still at x_t, so its axis is where it is at x_t; turning the distal
// chain by D about it moves e, as seen from the effector, along a circle about that axis, by at
// most rho_k(e) |D|, rho_k(e) the distance of e from the axis of joint k at x_t. d is 1-Lipschitz
// in the effector-frame point, so over the whole box
//   |d(x) - d(x_t)| <= M(e) = sum_k rho_k(e) delta_k,   delta_k = max(hi_k - x_t,k, x_t,k - lo_k),
// with rho_k(e) = |w_k x (e - o) + Jp_k| read off the effector Jacobian at x_t (w_k the joint
// axis, Jp_k = w_k x (o - anchor_k)). A point with d(x_t) - M(e) >= r cannot become active.
//
// The history's hash grid makes the pass cost the occupied cells, not the points: for e in a cell
// of centre c and half-diagonal h, d(e) >= d(c) - h and M(e) <= M(c) + h sum_k delta_k, so a cell
// is dropped whole when d(c) - h - M(c) - h sum_k delta_k >= r; the points of the other cells are
// tested one by one.
#include <span>
#include <vector>

#include "core/frame.hpp"
#include "core/history.hpp"

namespace sa {

class AvoidScreen {
 public:
  AvoidScreen(const Arm& arm, int site);

  // The points of e that may become active for radius r in the box [lo, hi] around x_t, in the
  // history's order (so the rows, and Ipopt's multiplier warm start, keep their order). The span
  // stays valid until the next call.
  std::span<const Vec3> select(const History& e, double r, const Vec7& x_t, const Vec7& lo, const Vec7& hi);

  // Of the last select(): cells whose points were tested one by one.
  int cells_tested() const { return cells_tested_; }

 private:
  double margin(const Vec3& e) const;  // M(e) at the frame of the last select()
  double axis_distance(const Vec3& e) const;

  const Arm& arm_;
  ArmKin kin_;
  int site_;
  EffFrame f_;
  Vec7 delta_ = Vec7::Zero();
  std::vector<int> index_;
  std::vector<Vec3> kept_;
  int cells_tested_ = 0;
};

}  // namespace sa

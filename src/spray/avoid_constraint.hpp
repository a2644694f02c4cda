#pragma once
// The spraying task's constraint form of e_{0:t} (eq. 14): one AvoidLookAtSphere row per logged
// point, r^2 - d^2 <= 0 with d the point's distance from the nozzle axis. Which rows enter a solve
// (task.avoid_screening) changes the cost, never the solution:
//   full:        every point, the paper's form (Fig. 7);
//   reachable:   only the points that can become active somewhere in the cycle's box
//                (spray/avoid_screen.hpp): the feasible set is the full set's;
//   working_set: the backend solves with the points within kNear = 1 cm of being active
//                (d < r + kNear) at the warm start; at its solution every other point is checked,
//                the violated ones (d < r, and those within kNear) join and it re-solves from
//                there, until none is violated. The solution then satisfies every point and the
//                left-out ones are inactive, so it is a KKT point of the full set too (zero
//                multipliers on them). A check visits only the hash-grid cells that can hold a
//                point within rho = r + kNear of the axis: the axis line clipped to the
//                history's bounding box grown by rho, and the cube of cells around that segment
//                grown by rho (for points on a wall seen along its normal the segment is as short
//                as the wall is thick, so the cube is a few cells wide whatever area the history
//                covers). Where that cube has more cells than the bounding box, it walks the
//                occupied cells instead, passing over a cell of centre c and half-diagonal h whole
//                when d(c) - h >= rho (d is 1-Lipschitz). Either way a check costs the cells near
//                the axis and the points in them, not the history's size.
// Both screenings run in the solve phase: they are ways of solving the full set.
#include <memory>
#include <vector>

#include "spray/avoid_screen.hpp"
#include "core/history_constraint.hpp"
#include "core/terms/avoid_look_at_sphere.hpp"

namespace sa {

class AvoidConstraint final : public HistoryConstraint {
 public:
  enum class Screening { WorkingSet, Reachable, Full };
  // A row counts as active within this distance of the sphere, m (an interior-point solution
  // keeps active rows a little inside the feasible set).
  static constexpr double kActiveTol = 1e-4;

  AvoidConstraint(const Arm& arm, int site, double r, Screening s);
  void attach(Problem& p) override { p.add_constraint(avoid_); }
  void set_history(const History& e) override;
  SolveStats solve(Problem& p, Solver& s, Vec7& x) override;
  void activity(const Problem& p, int& rows, int& active) const override;

  // Without a history (tests), the rows are avoid().points as set.
  AvoidLookAtSphere& avoid() { return avoid_; }
  int rounds() const { return rounds_; }  // solves in the last working-set solve

 private:
  // Adds the points not yet in the set with d(x) < r + kNear at the frame f; returns how many of
  // them are violated (d < r).
  int add_near(const EffFrame& f);
  // Calls f(index) for a superset of the history's points within rho of the axis at frame fr.
  template <class F>
  void for_each_near_axis(const EffFrame& fr, double rho, F&& f) const;

  AvoidLookAtSphere avoid_;
  Screening screening_;
  std::unique_ptr<AvoidScreen> screen_;  // reachable
  const History* e_ = nullptr;
  // The history's bounding box, grown as points are logged (boxed_ of them so far).
  Vec3 box_lo_ = Vec3::Zero(), box_hi_ = Vec3::Zero();
  int boxed_ = 0;
  std::vector<int> index_;  // the working set, history indices
  std::vector<Vec3> work_;  // its points, in history order
  int rounds_ = 0;
};

}  // namespace sa

#pragma once
// e_{0:t} as constraint rows of the problem, in the form a task gives them: each task's form lives
// in its folder (spray/avoid_constraint.hpp: one AvoidLookAtSphere row per point, eq. 14;
// grasp/clearance_rows.hpp: the arm's clearance to the collision map's solids). The constraint
// arbiter attaches it to the problem; the task points it at the cycle's history in the setup
// phase; its solve may screen the rows, which is a way of solving the full set and so counts as
// solve time.
#include <limits>

#include "core/history.hpp"
#include "core/solver.hpp"

namespace sa {

// The working-set solve both history constraints use: solve with the rows in the problem, let
// `grow(frame)` add the rows the solution violates (it returns how many), and solve again until
// none is added, a solve fails, or max_rounds solves were made. Returns the last round's outcome
// with every round's iterations; `rounds` the solves made; the problem is left evaluated at x.
template <class Grow>
SolveStats working_set_solve(Problem& p, Solver& s, Vec7& x, Grow&& grow, int& rounds,
                             int max_rounds = std::numeric_limits<int>::max()) {
  SolveStats total;
  for (rounds = 1;; ++rounds) {
    const int before = total.iterations;
    total = s.solve(p, x);
    total.iterations += before;
    if (!total.ok || rounds >= max_rounds || grow(p.frame()) == 0) break;
  }
  return total;
}

class HistoryConstraint {
 public:
  virtual ~HistoryConstraint() = default;
  virtual void attach(Problem& p) = 0;
  virtual void set_history(const History& e) = 0;
  // From the warm start x (the cycle's x_t, bounds set); x is overwritten with the result.
  virtual SolveStats solve(Problem& p, Solver& s, Vec7& x) = 0;
  // At the problem's last evaluation (the solution): the rows in the problem and those active.
  virtual void activity(const Problem& p, int& rows, int& active) const = 0;
};

}  // namespace sa

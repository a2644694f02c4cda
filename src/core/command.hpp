#pragma once
// What is actually sent to the arm: always inside the cycle's bounds (position limits and
// |x - x_t| <= v_max dt), whatever the solver returned.
//  - converged: the solution, clamped (rounding in a backend cannot push it out);
//  - not converged (iteration or time limit, infeasible task constraints) but finite: the
//    backend's last iterate clamped into the bounds. It is safe (the bounds are the joint and
//    velocity limits) and keeps the arm moving towards the task; holding instead would freeze the
//    arm where a task constraint such as GazeAt cannot be met within one cycle's motion;
//  - not finite: x_t is held.
// Both failures are flagged (SolveStats::ok false) and counted by the experiments.
#include "core/solver.hpp"

namespace sa {

struct Command {
  Vec7 x;
  bool clamped = false;  // not converged: the last iterate, clamped into the bounds
  bool held = false;     // no usable iterate: x_t is held
};

inline Command command_select(const Problem& p, const Vec7& x_t, const Vec7& x_solved, const SolveStats& s) {
  Command c;
  c.held = !x_solved.allFinite();
  c.clamped = !c.held && !s.ok;
  c.x = (c.held ? x_t : x_solved).cwiseMax(p.lo()).cwiseMin(p.hi());
  return c;
}

}  // namespace sa

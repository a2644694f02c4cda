#pragma once
// What is actually sent to the arm. A failed or non-converged solve, or a non-finite solution,
// never reaches the actuators: the command holds the previous one. Either way it is clamped into
// the cycle's bounds (position limits and |x - x_t| <= v_max dt), so rounding in a backend cannot
// push it outside them.
#include "core/solver.hpp"

namespace sa {

struct Command {
  Vec7 x;
  bool held = false;  // the solve was rejected and x_t is held
};

inline Command command_select(const Problem& p, const Vec7& x_t, const Vec7& x_solved, const SolveStats& s) {
  Command c;
  c.held = !s.ok || !x_solved.allFinite();
  c.x = (c.held ? x_t : x_solved).cwiseMax(p.lo()).cwiseMin(p.hi());
  return c;
}

}  // namespace sa

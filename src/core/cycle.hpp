#pragma once
// One control cycle, the same for every experiment and arbiter, in the paper's two timed phases:
//   setup: u_t from h_t and e_{0:t} (the arbiter), the goals and the problem's rows (the task);
//   solve: the backend solves the problem from x_t (with whatever screening of constraint rows
//          the arbiter does: it is a way of solving the full problem, so it is solve time); the
//          command is chosen by command_select, or x_t is held when the operator input was not
//          finite (nothing is solved then).
// Both phases are timed on the wall clock and on the thread's CPU clock.
#include "core/command.hpp"
#include "util/clock.hpp"

namespace sa {

struct CycleReport {
  double setup_s = 0, solve_s = 0;          // wall time of each phase
  double setup_cpu_s = 0, solve_cpu_s = 0;  // thread CPU time of each phase
  int n_points = 0;                         // points of e_{0:t} in the scene
  SolveStats solve;
  bool clamped = false;    // not converged: the last iterate clamped into the bounds was sent
  bool held = false;       // the command holds x_t
  bool bad_input = false;  // the operator input was rejected (NaN or infinite): not solved
};

// Sees every command cycle_run sends, with the x_t and dt it was bounded by: the safety property
// tests check real runs of every experiment through it. Per thread, so runs on other threads are
// unaffected; unset (the default) it costs one branch a cycle.
struct CommandObserver {
  virtual ~CommandObserver() = default;
  virtual void sent(const Vec7& x_t, double dt, const Command& cmd, const CycleReport& r) = 0;
};
inline thread_local CommandObserver* command_observer = nullptr;

// setup() runs the setup phase and returns false to reject the cycle's operator input;
// solve(Problem&, Vec7& x) solves from the warm start x.
template <class Setup, class Solve>
Command cycle_run(Problem& p, const Vec7& x_t, double dt, Setup&& setup, Solve&& solve, CycleReport& r) {
  const double w0 = wall_s(), c0 = thread_cpu_s();
  p.set_bounds(x_t, dt);  // first: the setup may read them
  const bool input_ok = setup();
  const double w1 = wall_s(), c1 = thread_cpu_s();
  r.setup_s = w1 - w0;
  r.setup_cpu_s = c1 - c0;
  r.bad_input = !input_ok;
  Command cmd;
  if (!input_ok) {
    r.solve = SolveStats{false, "bad_input", 0, 0, 0};
    cmd = Command{x_t.cwiseMax(p.lo()).cwiseMin(p.hi()), false, true};
  } else {
    Vec7 x = x_t;  // warm start: the previous cycle's solution
    r.solve = solve(p, x);
    cmd = command_select(p, x_t, x, r.solve);
  }
  r.solve_s = wall_s() - w1;
  r.solve_cpu_s = thread_cpu_s() - c1;
  r.held = cmd.held;
  r.clamped = cmd.clamped;
  if (command_observer) command_observer->sent(x_t, dt, cmd, r);
  return cmd;
}

}  // namespace sa

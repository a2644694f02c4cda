#pragma once
// One control cycle, the same for every experiment and mode, in the paper's two timed phases:
//   setup: the experiment computes phi_t, u_t and the goals (and the constraint points);
//   solve: the backend solves the problem from x_t; the command is chosen by command_select,
//          or x_t is held when the operator input was not finite (nothing is solved then).
#include <chrono>

#include "core/command.hpp"

namespace sa {

struct CycleReport {
  double setup_s = 0;  // setup phase, wall time
  double solve_s = 0;  // solve phase, wall time
  int n_points = 0;    // points of e_{0:t} in the scene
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

// setup() runs the setup phase and returns false to reject the cycle's operator input.
template <class Setup>
Command cycle_run(Problem& p, Solver& solver, const Vec7& x_t, double dt, Setup&& setup, CycleReport& r) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  p.set_bounds(x_t, dt);  // first: the setup may read them (constraint screening)
  const bool input_ok = setup();
  const auto t1 = Clock::now();
  r.setup_s = std::chrono::duration<double>(t1 - t0).count();
  r.bad_input = !input_ok;
  Command cmd;
  if (!input_ok) {
    r.solve = SolveStats{false, "bad_input", 0, 0, 0};
    cmd = Command{x_t.cwiseMax(p.lo()).cwiseMin(p.hi()), false, true};
  } else {
    Vec7 x = x_t;  // warm start: the previous cycle's solution
    r.solve = solver.solve(p, x);
    cmd = command_select(p, x_t, x, r.solve);
  }
  r.solve_s = std::chrono::duration<double>(Clock::now() - t1).count();
  r.held = cmd.held;
  r.clamped = cmd.clamped;
  if (command_observer) command_observer->sent(x_t, dt, cmd, r);
  return cmd;
}

}  // namespace sa

#pragma once
// One episode: the loop every experiment runs, composed of its plug points. Each cycle t:
//   environment  perceive: phi_t (and what the experiment perceives) from the simulated state
//   operator     next: h_t and the tool
//   setup phase  task.observe (e_{0:t}, the predicted goal); task.policy, as far as the arbiter
//                asks; arbiter.control (u_t, clipped to |u_t| <= u_max, and the orientation
//                goal); task.set_goal (the goals and the problem's rows)
//   solve phase  arbiter.solve: the backend on the task's problem with the arbiter's rows
//   environment  step: physics over the cycle, the arm tracking the command (environment.hpp)
//   recorder     one row
// Planning starts from the previous command x_t, not from the measured joints: the per-cycle
// velocity bounds x_t +- v_max dt then bound the commanded reference itself (what the servo gets
// as q_ref and qd_ref), MotionSmooth's backward differences are over that same command stream,
// and the stream never jumps by the tracking error. The goals are relative to phi_t, which is
// perceived from the simulated state, so a tracking error is corrected through them.
#include <functional>
#include <limits>
#include <string>

#include "episode/environment.hpp"
#include "episode/operator.hpp"
#include "episode/recorder.hpp"
#include "episode/task.hpp"

namespace sa {

struct EpisodeLimits {
  double time_limit = std::numeric_limits<double>::infinity();  // s of simulated time
  double u_max = std::numeric_limits<double>::infinity();       // m per cycle
  double grace =
      0;  // s the episode runs on, holding still with the tool as it was, after the operator had nothing more
};

struct EpisodeEnd {
  // "completed" (the task is done), "input_ended" (the operator had nothing more, and the grace
  // time passed), "time_limit", or the instability that stopped the physics.
  std::string reason;
  double t = 0;  // simulated time at the end, s
  int cycles = 0;
  bool unstable() const { return reason.rfind("simulation unstable", 0) == 0; }
};

class Episode {
 public:
  // Attaches the arbiter's constraint rows to the task's problem: one Episode per task and arbiter.
  Episode(Environment& env, Operator& op, Arbiter& arb, Task& task, Solver& solver, Recorder& rec);
  // From the home keyframe, with a fresh solver warm start, task and record. on_cycle, if given,
  // sees every cycle after its physics.
  EpisodeEnd run(const EpisodeLimits& lim, const std::function<void(const Cycle&)>& on_cycle = {});

 private:
  Environment& env_;
  Operator& op_;
  Arbiter& arb_;
  Task& task_;
  Solver& solver_;
  Recorder& rec_;
};

}  // namespace sa

#include "episode/episode.hpp"

#include <chrono>
#include <thread>

#include "util/clock.hpp"
#include "util/error.hpp"

namespace sa {

Episode::Episode(Environment& env, Operator& op, Arbiter& arb, Task& task, Solver& solver, Recorder& rec)
    : env_(env), op_(op), arb_(arb), task_(task), solver_(solver), rec_(rec) {
  // Hindsight optimisation assists towards each of a known set of discrete goals; a task without
  // them (spraying: its goal is the coverage of the whole wall) cannot give what it needs.
  if ((arb_.policy_need() & kPolicyGoals) && !(task_.policy_provides() & kPolicyGoals))
    throw InputError(
        std::string("mode '") + arb_.name() +
        "': this task has no discrete candidate goals (hindsight optimisation sums each goal's policy "
        "weighted by its probability; spraying's goal is the coverage of the whole wall, not one of a set)");
  arb_.attach(task_.problem(), task_.history_constraint());
}

EpisodeEnd Episode::run(const EpisodeLimits& lim, const std::function<void(const Cycle&)>& on_cycle) {
  env_.reset();
  solver_.reset();
  rec_.clear();
  Vec7 x_t = arm_q(env_.arm(), env_.data());
  task_.reset(x_t);
  const double wall0 = wall_s();
  double ended = -1;  // when the operator had nothing more
  OperatorInput last;
  EpisodeEnd end;
  for (int k = 0;; ++k) {
    Cycle c;
    c.k = k;
    c.t = env_.data()->time;
    c.x_t = x_t;
    env_.perceive(c);
    if (ended < 0 && !op_.next(c, c.in)) ended = c.t;
    if (ended >= 0) {
      if (c.t - ended >= lim.grace - 1e-9) {
        end.reason = "input_ended";
        break;
      }
      c.in = last;  // hold where the effector is, the tool as it was (an object stays in the gripper)
      c.in.h = c.phi;
    }
    last = c.in;

    c.cmd = cycle_run(
        task_.problem(), x_t, env_.dt(),
        [&] {
          task_.observe(c);
          if (!c.in.h.allFinite()) return false;
          if (const unsigned need = arb_.policy_need()) task_.policy(c, need, c.a);
          ArbiterIn in;
          in.phi = c.phi;
          in.h = c.in.h;
          in.R_h = c.in.R_h;
          in.R_phi = c.R_phi;
          in.e = &task_.history();
          in.a = c.a;
          in.dt = env_.dt();
          arb_.control(in, c.out);
          if (const double n = c.out.u.norm(); n > lim.u_max) {  // the command and its parts, scaled alike
            c.out.u *= lim.u_max / n;
            c.out.g_A *= lim.u_max / n;
          }
          task_.set_goal(c);
          return true;
        },
        [&](Problem& p, Vec7& x) { return arb_.solve(p, solver_, x); }, c.report);
    c.report.n_points = task_.history().size();
    arb_.activity(task_.problem(), c.rows, c.active);
    task_.sent(c.cmd.x);
    env_.step(c);
    x_t = c.cmd.x;
    rec_.add(c, env_.tracking_error());
    if (on_cycle) on_cycle(c);
    end.cycles = k + 1;

    if (!env_.unstable().empty()) {
      end.reason = env_.unstable();
      break;
    }
    if (task_.completed()) {
      end.reason = "completed";
      break;
    }
    if (env_.data()->time >= lim.time_limit - 1e-9) {
      end.reason = "time_limit";
      break;
    }
    if (op_.realtime())
      std::this_thread::sleep_until(std::chrono::steady_clock::now() +
                                    std::chrono::duration<double>(wall0 + env_.data()->time - wall_s()));
  }
  end.t = env_.data()->time;
  return end;
}

}  // namespace sa

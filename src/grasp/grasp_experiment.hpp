#pragma once
// The grasping experiment (paper Sec. V-A, VI-A): clear the table into the bin with real physics,
// composed of the episode's plug points: GraspEnv (physics, contacts, the tally), GraspOperator (a
// command source: the simulated operator, a log, a joystick), the arbiter of `mode`, GraspTask
// (the terms, e_{0:t} from the collision map, the goal prediction and policy) and GraspRecorder.
// Registered as experiment "grasp" (episode/experiment.hpp runs it). Its trials (run.trials,
// seeds seed, seed + 1, ...) are independent: each builds its plug points anew (trial n of a run
// is the same as its seed run alone). A trial whose simulation became unstable fails the run after
// its results are written.
//
// Writes into DIR (all or nothing): metrics.json (per-trial results, mean and std, the effective
// config), trial_<n>.csv (per cycle, see record.cycles), commands_<n>.csv (the commands,
// replayable), scene.png (start and end of trial 1, side by side).
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "episode/episode.hpp"
#include "episode/experiment.hpp"
#include "grasp/assistance_probe.hpp"
#include "grasp/grasp_operator.hpp"
#include "grasp/grasp_task.hpp"
#include "util/config.hpp"

namespace sa {

struct GraspParams {
  CommonParams common;             // mode, scene, run.dt, solver.*, render.*
  GraspEnvParams env;              // task.order, .objects, .v_rest, contacts.*, map.*
  GraspTaskParams task;            // task.rho.*, .omega, .nominal (posture), .u_max, .omega_max
  GraspSourceParams source;        // operator.source, .log, .gain, .joystick.*
  OperatorParams op;               // operator.*: the simulated operator
  double time_limit = 120;         // s of simulated time per trial
  std::string cycles_csv = "all";  // which trials write trial_<n>.csv: all, first or none (~14 kB/s of sim)
};
void grasp_keys(KeyVisitor& v, GraspParams& p);
// Every key of a grasping run, with this experiment's defaults and the renamed keys of earlier versions.
Schema grasp_schema();

// What the trials of a run share: the scene and the params, resolved from the settings (the
// operator's profile included), and, for the simulated operator, what the assistance of this
// run's mode does, probed from the robot (grasp/assistance_probe.hpp; not with probe = false,
// e.g. for --check).
struct GraspSetup {
  ModelPtr m;
  Arm arm;
  GraspScene scene;
  GraspParams p;
  std::vector<int> order;  // the objects to clear, in the operator's order
  OperatorSetting op;      // what the simulated operator is given besides its parameters
  AssistanceProbe probe;
  double cover_protrusion = 0;  // m, how far the arm's sphere cover reaches past its geoms at most
  std::vector<LogRow> log;      // a replay's rows (replay_rows): every trial replays these
};
std::unique_ptr<GraspSetup> grasp_setup(Settings& s, bool probe = true);

struct TrialResult {
  int trial = 0;
  std::uint64_t seed = 0;
  bool completed = false;      // every object of the order rests in the bin
  double completion_time = 0;  // s of simulated time (the time limit if not completed)
  double sim_time = 0;
  std::string stop_reason;  // "completed", "input_ended", "time_limit", or the instability
  GraspTally tally;
  double wall_s = 0, cpu_s = 0;     // the trial's run, wall clock and thread CPU
  double reliance = 0;              // the simulated operator's at the end
  int approaches = 0;               // its close approaches that ended clear
  nlohmann::json solver, activity;  // solver_summary, activity_summary
  nlohmann::json operation;  // operator_summary (grasp/grasp_operator.hpp): time per phase, margin kept, the floor
  nlohmann::json contacts;   // contact_summary: collision onsets per class by phase, goal and assistance
};

// The grasping columns besides the common ones.
class GraspRecorder final : public Recorder {
 public:
  GraspRecorder(const GraspEnv& env, const GraspOperator& op, const GraspTask& task)
      : env_(env), op_(op), task_(task) {}

 protected:
  std::vector<std::string> extra_columns() const override;
  void extra(const Cycle& c, std::vector<double>& v) const override;

 private:
  const GraspEnv& env_;
  const GraspOperator& op_;
  const GraspTask& task_;
};

// The prediction's quality over a trial's record, into out (activity): per rule (closest, maxent)
// the share of cycles, while the operator goes for an object with none held, whose top goal is its
// true target; the cycles after the operator turns to a new object until the prediction follows
// (mean over the turns followed) and the turns not followed; the MaxEnt distribution's entropy.
void prediction_summary(const Recorder& rec, nlohmann::json& out);
// Where a trial's collisions were, from its cycles (the contacts column's onsets, as GraspEnv
// counts them): per class, the onsets in each phase of the operator
// (collisions_<class>_<phase>), those while the operator went for an object the policies' top
// goal was not (collisions_<class>_goal_wrong), and those in a cycle whose position command the
// mode's assistance changed (g_A non-zero: collisions_<class>_assisted).
void contact_summary(const Recorder& rec, nlohmann::json& out);

// Whether the operator stalled in some trial (issue 21: no stall is at most 3): of each phase it
// moves or waits in (approach to release), the longest time a trial spent in it over the median
// over the trials (operator_summary's phase_time_*_s); {"ratio", "phase"} of the largest. A careful
// operator is slower in every trial alike; a stall is one trial's phase far beyond the others'.
nlohmann::json grasp_phase_stall(const std::vector<nlohmann::json>& trials);

// One trial's plug points, composed. Tests drive it; the grasp experiment runs one per trial.
struct GraspTrial {
  GraspEnv env;
  std::unique_ptr<CommandSource> source;
  GraspOperator op;
  GraspTask task;
  std::unique_ptr<Arbiter> arbiter;
  std::unique_ptr<Solver> solver;
  GraspRecorder rec;
  Episode episode;
  EpisodeLimits limits;      // run.time_limit, task.u_max, 2 s of grace (objects may still be falling)
  OperatorParams op_params;  // for the trial's floor (v_max, the waits)

  GraspTrial(const GraspSetup& g, const Settings& s, std::uint64_t seed);
  // With a command source of the caller's (a scripted one, in tests, a Python pilot), and an arbiter
  // of the caller's instead of the mode's (null: the mode's; the Python environment's arbiter seat).
  GraspTrial(const GraspSetup& g, const Settings& s, std::unique_ptr<CommandSource> src,
             std::unique_ptr<Arbiter> arb = nullptr);
  // on_cycle as Episode::run's.
  TrialResult run(int trial, std::uint64_t seed, const std::function<void(const Cycle&)>& on_cycle = {});
};

}  // namespace sa

#pragma once
// The grasping experiment (paper Sec. V-A, VI-A): clear the table into the bin with real physics.
// Each 50 Hz cycle: the command source gives the operator's velocity v and grip; h_t =
// phi_pos(x_t) + gain v dt; u_t = control_input(mode, ...) (modulation: the collision map as
// repellers in g_A, kernel beta); EffPos to phi_pos(x_t) + u_t; EffOri to a fixed gripper-down
// orientation (direct) or the grasp orientation of the object closest to the effector
// (modulation); cycle_run solves; the arm tracks the solution through its actuators with a
// first-order hold over the cycle's physics steps.
//
// Config keys (all optional): grasp.scene, .mode, .objects, .order, .time_limit, .dt, .gain,
// .u_max, .omega_max, .cycles_csv, .source ("simulated"|"replay"|"joystick"), .log, .joystick.*, .grasp_radius, .v_rest,
// .render, .render_width, .render_height, .camera, .probe_far; grasp.operator.* (operator_model.hpp);
// grasp.map.* (spacing, bin, patch_radius, moved); modulation.* (core/modulation.hpp); task.*
// (grasp_task.hpp); solver.*, ipopt.*.
#include <memory>
#include <string>
#include <vector>

#include "core/cycle.hpp"
#include "core/mode.hpp"
#include "grasp/collision_map.hpp"
#include "grasp/command_source.hpp"
#include "grasp/grasp_task.hpp"
#include "util/config.hpp"

namespace sa {

struct GraspOptions {
  std::string scene = "grasp";
  Mode mode = Mode::Direct;
  int n_objects = 6;
  std::vector<std::string> order{"red", "green", "blue"};
  double time_limit = 120;  // s of simulated time per trial
  double dt = 0.02;         // s, control cycle (50 Hz)
  double gain = 1.0;        // h_t = phi + gain v dt
  double u_max = 0.02;      // m per cycle: |u_t| is clipped to this
  double omega_max = 1.5;   // rad/s: the orientation goal moves at most this fast (joint 7: 3.2 rad/s)
  std::string source = "simulated";
  std::string log;          // command log for source = replay
  JoystickOptions joystick;
  double grasp_radius = 0.05;  // m: finger contacts with an object this close to the tcp are the grasp, not collisions
  double v_rest = 0.05;        // m/s: an object in the bin slower than this is placed
  double probe_far = 0.3;      // m: clearances beyond this are reported as this
  std::string cycles_csv = "all";  // which trials write trial_<n>.csv: "all", "first" or "none" (each is ~14 kB/s of sim)
  bool render = true;
  int render_width = 640, render_height = 480;
  std::string camera = "overview";
  OperatorParams op;
  CollisionMapOptions map;
  Modulation mod;
};

// Reads every grasp key above (and modulation.*). Mode may also come from the caller.
GraspOptions grasp_options_from_config(Config& c);

struct TrialResult {
  int trial = 0;
  std::uint64_t seed = 0;
  bool completed = false;        // every object of the order rests in the bin
  double completion_time = 0;    // s of simulated time (the time limit if not completed)
  double sim_time = 0;
  int objects_target = 0, objects_placed = 0;
  int collisions_objects = 0, collisions_table = 0, collisions_obstacles = 0;  // contact onsets
  int contact_cycles = 0;        // cycles with any counted contact
  int grasp_attempts = 0, grasp_failures = 0;
  int cycles = 0, held_cycles = 0, failed_solves = 0, bad_input_cycles = 0;
  double iterations_mean = 0;
  int iterations_max = 0;
  double setup_s_mean = 0, setup_s_max = 0, solve_s_mean = 0, solve_s_max = 0;
  std::string stop_reason;       // "completed", "time_limit", "source_ended", "operator_done", or the instability
  // Every hit counts: objects (not the one grasped), the table, and the obstacles, the bin and
  // other static geoms, which the paper's task ("without collisions") does not set apart.
  int collisions() const { return collisions_objects + collisions_table + collisions_obstacles; }
};

// One row of the per-cycle CSV.
struct CycleRow {
  double t = 0;
  Vec3 tcp, h, u, g_A, v;
  Vec3 target_pos = Vec3::Zero();  // centre of the operator's target object (0 when none)
  double target_speed = 0;         // its linear speed, m/s
  double yaw_goal = 0, clearance = 0;
  bool grip = false;
  int phase = -1, target = -1, predicted = -1, held_obj = -1, placed = 0, n_points = 0;
  unsigned contacts = 0;  // bit k: object k, bit 29 table, bit 30 obstacle/bin/world
  int iterations = 0;
  std::string status;
  bool held = false;
  double cost = 0, setup_s = 0, solve_s = 0;
};

std::string cycle_csv_header();
// Without the timing columns when timing = false (for determinism checks).
std::string cycle_csv(const std::vector<CycleRow>& rows, bool timing = true);

// The scene, arm, task and solver of a run, shared by its trials.
class GraspEnv {
 public:
  GraspEnv(const GraspOptions& o, Config& c);  // reads task.*, solver.*, ipopt.*
  const GraspOptions& options() const { return o_; }
  const mjModel* model() const { return m_.get(); }
  const GraspScene& scene() const { return scene_; }
  const Arm& arm() const { return arm_; }
  GraspTask& task() { return *task_; }
  Solver& solver() { return *solver_; }
  const Vec7& home() const { return home_; }
  const std::vector<int>& order() const { return order_; }  // the n_objects objects to clear

 private:
  GraspOptions o_;
  ModelPtr m_;
  GraspScene scene_;
  Arm arm_;
  Vec7 home_;
  std::unique_ptr<GraspTask> task_;
  std::unique_ptr<Solver> solver_;
  std::vector<int> order_;
};

// One trial, cycle by cycle (tests drive it with step(); run() loops until it ends).
class GraspTrial {
 public:
  GraspTrial(GraspEnv& env, CommandSource& src, int trial, std::uint64_t seed);
  bool step();  // one control cycle; false once the trial has ended
  void run() {
    while (step()) {
    }
  }
  const TrialResult& result() const { return r_; }
  const std::vector<CycleRow>& rows() const { return rows_; }
  const std::vector<LogRow>& commands() const { return commands_; }  // what the source gave
  const mjData* data() const { return d_.get(); }
  int held_object() const { return held_obj_; }
  const CollisionMap& map() const { return map_; }

 private:
  void finish(const std::string& reason);
  int predict() const;
  unsigned scan_contacts(int exempt, int& held);

  GraspEnv& env_;
  CommandSource& src_;
  const GraspScene& s_;
  DataPtr d_;
  ArmKin kin_;
  CollisionMap map_;
  History history_;
  OperatorView view_;
  std::vector<int> probe_geoms_;
  Mat3 R_home_;
  double yaw_ref_ = 0;
  int held_obj_ = -1;
  unsigned prev_contacts_ = 0;
  bool prev_grip_ = false, attempt_ok_ = false;
  double done_since_ = -1;
  bool ended_ = false;
  double iter_sum_ = 0, setup_sum_ = 0, solve_sum_ = 0;
  TrialResult r_;
  std::vector<CycleRow> rows_;
  std::vector<LogRow> commands_;
};

// Makes the trial's command source from the options (simulated operator seeded with `seed`).
std::unique_ptr<CommandSource> command_source_make(const GraspEnv& env, std::uint64_t seed);

// Runs `trials` trials and writes into dir: metrics.json (per-trial results, mean and std),
// trial_<n>.csv (per cycle, see grasp.cycles_csv), commands_<n>.csv (the commands, replayable), scene.png (start and
// end of trial 1, side by side), config.json (effective configuration).
void grasp_experiment(const GraspOptions& o, Config& c, int trials, std::uint64_t seed, const std::string& dir);

}  // namespace sa

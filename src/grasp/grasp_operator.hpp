#pragma once
// The grasping operator: a command source (the simulated person, a replayed command log or a
// joystick, grasp/command_source.hpp) gives a velocity v and the grip each cycle; h_t =
// phi_t + gain v dt, with the home orientation turned by the yaw the source commands (none from a
// translation-only gamepad, as in the paper) and the gripper closed while the grip is. Every command is kept, so a
// trial's log can be replayed.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "episode/operator.hpp"
#include "episode/recorder.hpp"
#include "grasp/command_source.hpp"
#include "grasp/grasp_env.hpp"
#include "util/config.hpp"

namespace sa {

struct GraspSourceParams {
  std::string source = "simulated";  // operator.source: "simulated" | "replay" | "joystick"
  std::string log;                   // operator.log: command log for replay
  double gain = 1.0;                 // operator.gain: h_t = phi_t + gain v dt
  JoystickOptions joystick;          // operator.joystick.*
  int joystick_yaw_axis = 3;         // operator.joystick.yaw_axis: joystick.yaw_axis where the operator controls yaw
};
void grasp_source_keys(KeyVisitor& v, GraspSourceParams& p);

// The source of p: the simulated operator of `order` seeded with `seed`, the replay of `log` (the
// rows command_log_read kept), or the joystick (InputError if it cannot be opened).
std::unique_ptr<CommandSource> command_source_make(const GraspSourceParams& p, const OperatorParams& op,
                                                   const GraspScene& scene, const std::vector<int>& order, double dt,
                                                   std::uint64_t seed, const OperatorSetting& setting,
                                                   const std::vector<LogRow>& log);
// The rows a replay of p's log applies in trials of time_limit s at cycle dt (command_log_read),
// with a warning on stderr for each way the run differs from the recording; none for a source
// other than "replay". InputError for operator.log given to another source, a replay without a
// log, or an unreadable log. Read once per setup: every trial replays the same rows.
std::vector<LogRow> replay_rows(const Settings& s, const GraspSourceParams& p, double dt, double time_limit,
                                const mjModel* scene);

// --- A replay and the config its log was recorded under (grasp/command_source.hpp) ---
// The config of a replay (operator.source = "replay", operator.log = FILE): the keys its log was
// given when recorded ("# sabench given:"), for those `given` lacks, each with the origin "command
// log FILE (recorded)"; `given` itself where it is no replay or its log records none. InputError
// for an unreadable log or a recorded value that is no config value.
Config replay_config(const Config& given);
// The log's header lines for trial `trial` of a run with settings s and seed `seed` in `scene`.
CommandLog command_log_header(const Settings& s, int trial, std::uint64_t seed, const mjModel* scene);
// The keys whose effective value in s differs from the log's recorded config ("# sabench
// config:"), one sentence each ("mode is "direct", the log was recorded under "modulation""),
// apart from those that change no replay (the command source itself, record.*, render.*); {"the
// log records no config ..."} for a log without one; and a sentence if `scene` compiles to another
// model than the one the log was recorded in (its scene_digest), or the log records no digest.
// Empty: the replay runs under the config and in the scene it was recorded with.
std::vector<std::string> replay_config_differences(const Settings& s, const CommandLog& log, const mjModel* scene);

// What a trial's cycles say of the operator, into out (flat keys):
//  - phase_time_<phase>_s: the time in each phase (approach, descend, close, lift, carry,
//    release, done) and in stops (stopped: the robot holding in a protective stop, or the
//    simulated operator stopped or backing away after one); from the columns phase and
//    protective_stop;
//  - margin_kept_m: the median of the whole arm's clearance (column clearance_m) over the
//    cycles of transport (approach, carry) moving faster than a tenth of v_max within kNear of a
//    solid: the margin actually kept, whatever the operator meant to keep;
//  - floor_time_s: the trial's own tcp path at v_max plus the fixed waits (close_time per grasp
//    attempt, open_time per object placed), and floor_speedup: time / floor_time_s, the most a
//    method that keeps v_max and the path could gain.
inline constexpr double kNear = 0.05;  // m: "near a solid" for margin_kept_m
void operator_summary(const Recorder& rec, double dt, double v_max, double waits, double time, nlohmann::json& out);

class GraspOperator final : public Operator {
 public:
  GraspOperator(const GraspEnv& env, CommandSource& src, double gain);
  bool next(const Cycle& c, OperatorInput& in) override;
  bool realtime() const override { return src_.realtime(); }

  const std::vector<LogRow>& commands() const { return commands_; }
  // Of the last cycle: the velocity given, the source's target and phase, and the whole arm's
  // clearance the operator saw (to everything but its target and its support).
  const Vec3& v() const { return v_; }
  int target() const { return target_; }
  int phase() const { return phase_; }
  double clearance() const { return clearance_; }
  // The simulated operator's model, or null for another source.
  const OperatorModel* model() const;

 private:
  const GraspEnv& env_;
  CommandSource& src_;
  double gain_;
  OperatorView view_;
  std::vector<LogRow> commands_;
  Vec3 v_ = Vec3::Zero();
  int target_ = -1, phase_ = -1;
  double clearance_ = 0;
  double yaw_h_ = 0;  // rad, the yaw the operator commands (home unless it turns the gripper)
};

}  // namespace sa

#pragma once
// Where the operator's 50 Hz commands come from: the simulated operator, a recorded command log,
// or a Linux joystick (a person with a gamepad). Each gives, per cycle, the commanded end-effector
// velocity (world frame, m/s) and the grip button.
//
// Command log (CSV, one row per 50 Hz sample):
//   t,vx,vy,vz,grip          header, required (or t,vx,vy,vz,grip,wz: with the yaw rate)
//   0.00,0.1,0,-0.05,0       t in s (non-decreasing), v in m/s, grip 0 (open) or 1 (closed)
// The sixth column wz (rad/s, the gripper's yaw rate about world z) is written when the operator
// turned the gripper (operator.controls = "translation_yaw"); a five-column log commands no yaw.
// Lines starting with '#' and blank lines are skipped, but for two that sabench writes above the
// header of the logs it records (commands_<n>.csv), each a JSON object on one line:
//   # sabench given: {"mode": "modulation", "task.objects": 1, ...}   the keys the run was given
//   # sabench config: {"mode": "modulation", "task": {...}, ...}     its effective config
//   # sabench scene digest: 0123456789abcdef                         its scene's (robot/scene.hpp)
// A replay takes the given keys for those it is not given itself, and warns naming every key whose
// effective value differs from the recording, and its scene if that compiles to another model
// (replay_config, replay_config_differences in grasp/grasp_operator.hpp). At cycle time t the last row with time <= t
// applies (sample and hold); before the first row nothing moves; the log ends one cycle after its last row.
#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grasp/operator_model.hpp"

namespace sa {

struct GripCommand {
  Vec3 v = Vec3::Zero();  // m/s, world frame
  double wz = 0;          // rad/s, the gripper's yaw rate about world z (operator.controls = "translation_yaw")
  bool grip = false;      // closed
};

// Gamepad stick to velocity: dead zone (rescaled so the output starts at 0), saturation at full
// deflection, v_max at full deflection.
struct Gamepad {
  double v_max = 0.25;
  double dead_zone = 0.1;
  double omega_max = 1.0;  // rad/s at full deflection of the yaw stick
  Vec3 velocity(const Vec3& stick) const;
  double yaw_rate(double twist) const;
};

class CommandSource {
 public:
  virtual ~CommandSource() = default;
  virtual const char* name() const = 0;
  // The command for the cycle starting at view.t. False when the source has nothing more.
  virtual bool next(const OperatorView& view, GripCommand& c) = 0;
  // Object the operator is after (only the simulated operator knows), else -1.
  virtual int target() const { return -1; }
  // Whether the run must keep pace with the wall clock (a person at the controls).
  virtual bool realtime() const { return false; }
  // The simulated operator has gone through its whole plan.
  virtual bool finished() const { return false; }
  // The simulated operator's phase (OperatorModel::Phase), else -1.
  virtual int phase() const { return -1; }
};

// What the simulated operator is given besides its parameters: what it learned of the
// assistance, the direction of its view (the camera it watches), how many static solids it sees.
struct OperatorSetting {
  AssistanceMeasure assist;
  Vec3 view_axis = Vec3(-1, 0, 0);
  int static_shapes = 0;
  OperatorRoute route;       // the solids it carries the tool over, its gripper's size
  bool told_assists = true;  // operator.told: what it is told of the robot
};

class SimulatedOperator final : public CommandSource {
 public:
  SimulatedOperator(const OperatorParams& p, const GraspScene& s, std::vector<int> order, double dt, std::uint64_t seed,
                    const OperatorSetting& setting);
  const char* name() const override { return "simulated"; }
  bool next(const OperatorView& view, GripCommand& c) override;
  int target() const override { return model_.target(); }
  bool finished() const override { return model_.done(); }
  int phase() const override { return static_cast<int>(model_.phase()); }
  const OperatorModel& model() const { return model_; }

 private:
  OperatorModel model_;
  Gamepad pad_;
};

struct LogRow {
  double t = 0;
  Vec3 v = Vec3::Zero();
  bool grip = false;
  double wz = 0;  // rad/s, yaw rate (the optional sixth column)
};

// A command log with what it was recorded under (null for a log without those lines: written by
// hand, or before sabench recorded them).
struct CommandLog {  // NOLINT(bugprone-exception-escape): its members' moves (json, string, vector) do not throw
  std::vector<LogRow> rows;
  nlohmann::json given, config;  // flat {key: value} / the effective config, nested by its dots
  std::string scene_digest;      // scene_digest of the scene it was recorded in ("" if it names none)
  std::string about;             // the first comment line ("sabench command log ...")
};

// Reads and validates a command log. InputError naming file:line and what was expected for an
// unreadable or empty file, a wrong header, a malformed row, a non-finite number, a grip other than
// 0/1, time going backwards, a "# sabench given:" / "# sabench config:" line that is no JSON object,
// or a "# sabench scene digest:" that is not 16 hex digits.
//
// For a replay with cycle dt (> 0) and a trial of time_limit s, only what a replay can apply is
// kept, so a log's length does not set the work: of rows that first apply at one cycle the last
// (the others are never applied), and reading stops after the first row past time_limit (it only
// says the log goes on; the episode ends at time_limit). A replay of what is kept is the replay of
// the whole file. time_limit = kLogHeaderOnly reads the lines above the first row and that row only.
inline constexpr double kLogHeaderOnly = -1;
CommandLog command_log_read(const std::string& path, double dt = 0,
                            double time_limit = std::numeric_limits<double>::infinity());
std::vector<LogRow> command_log_load(const std::string& path);  // the rows of command_log_read
// Writes rows in the same format (17 significant digits, so a replay is exact), with the lines of
// what it was recorded under where `log` has them (log.rows is not used).
std::string command_log_format(const std::vector<LogRow>& rows, const CommandLog& log = {});
inline constexpr const char* kLogGiven = "# sabench given: ";
inline constexpr const char* kLogConfig = "# sabench config: ";
inline constexpr const char* kLogScene = "# sabench scene digest: ";

// s: a row at time t applies at the cycles starting at or after t - kLogEps (rounding of t).
inline constexpr double kLogEps = 1e-9;

class LogReplay final : public CommandSource {
 public:
  LogReplay(std::vector<LogRow> rows, double dt);
  const char* name() const override { return "replay"; }
  bool next(const OperatorView& view, GripCommand& c) override;

 private:
  std::vector<LogRow> rows_;
  double dt_;
  std::size_t i_ = 0;
};

struct JoystickOptions {
  std::string device = "/dev/input/js0";
  std::array<int, 3> axes{1, 0, 4};         // joystick axis per world x, y, z (F710 XInput: left stick, right stick y)
  std::array<double, 3> signs{-1, -1, -1};  // stick up/left is negative on the kernel API
  int grip_button = 0;                      // toggles the grip (A)
  int end_button = 7;                       // ends the run (Start)
  // The yaw stick (operator.controls = "translation_yaw", the simulated operator's second stick):
  // its axis, -1 for none (translation only, the paper's), and its sign (stick left is negative
  // on the kernel API; left turns the gripper counter-clockwise, +wz).
  int yaw_axis = -1;
  double yaw_sign = -1;
  Gamepad pad;
};

// Linux joystick API (<linux/joystick.h>): js_event reads on a non-blocking descriptor, at most
// kMaxEvents a cycle (a device that never runs dry cannot hold up a control cycle; the rest waits
// for the next one). The device must answer the joystick API (JSIOCGVERSION, JSIOCGAXES,
// JSIOCGBUTTONS) and have the axes and buttons the options name; a FIFO is taken as a stream of
// js_event records (a recorded or relayed joystick, and the tests), with whatever axes and buttons
// a js_event can number. InputError naming the device otherwise (e.g. /dev/null, /dev/zero, a
// regular file), or when it cannot be opened.
class JoystickSource final : public CommandSource {
 public:
  explicit JoystickSource(const JoystickOptions& o);
  ~JoystickSource() override;
  JoystickSource(const JoystickSource&) = delete;
  JoystickSource& operator=(const JoystickSource&) = delete;
  const char* name() const override { return "joystick"; }
  bool next(const OperatorView& view, GripCommand& c) override;
  bool realtime() const override { return true; }

 private:
  static constexpr int kMaxEvents = 1024;
  JoystickOptions o_;
  int fd_ = -1;
  int n_axes_ = 0, n_buttons_ = 0;  // what the device reports
  std::array<double, 16> axis_{};
  bool grip_ = false, ended_ = false;
};

}  // namespace sa

#include "grasp/grasp_operator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "robot/scene.hpp"
#include "util/build_info.hpp"
#include "util/error.hpp"
#include "util/stats.hpp"

namespace sa {

void grasp_source_keys(KeyVisitor& v, GraspSourceParams& p) {
  v.choice(p.source,
           {"operator.source", "", "who gives the commands: the simulated operator, a command log, a joystick"},
           {"simulated", "replay", "joystick"});
  v.text(p.log, {"operator.log", "", "command log to replay (CSV t,vx,vy,vz,grip) for operator.source = replay"});
  v.number(p.gain, {"operator.gain", "1", "h_t = phi_t + gain v dt"}, kPositive);
  v.text(p.joystick.device, {"operator.joystick.device", "", "Linux joystick device"});
  std::vector<double> axes{p.joystick.axes.begin(), p.joystick.axes.end()};
  std::vector<double> signs{p.joystick.signs.begin(), p.joystick.signs.end()};
  v.numbers(axes, {"operator.joystick.axes", "1", "joystick axis per world x, y, z"}, Range{0, 15}, 3);
  v.numbers(signs, {"operator.joystick.signs", "1", "sign per world x, y, z (stick up/left is negative)"}, Range{-1, 1},
            3);
  for (int i = 0; i < 3; ++i) {
    p.joystick.axes[static_cast<std::size_t>(i)] = static_cast<int>(axes[static_cast<std::size_t>(i)]);
    p.joystick.signs[static_cast<std::size_t>(i)] = signs[static_cast<std::size_t>(i)];
  }
  v.integer(p.joystick_yaw_axis,
            {"operator.joystick.yaw_axis", "1",
             "joystick axis of the yaw stick, read with operator.controls = \"translation_yaw\" (3: an XInput "
             "gamepad's right stick x)"},
            Range{0, 15});
  v.number(p.joystick.yaw_sign, {"operator.joystick.yaw_sign", "1", "sign of the yaw stick (stick left is negative)"},
           Range{-1, 1});
  v.integer(p.joystick.grip_button, {"operator.joystick.grip_button", "1", "button that toggles the grip"},
            Range{0, 255});
  v.integer(p.joystick.end_button, {"operator.joystick.end_button", "1", "button that ends the run"}, Range{0, 255});
}

std::unique_ptr<CommandSource> command_source_make(const GraspSourceParams& p, const OperatorParams& op,
                                                   const GraspScene& scene, const std::vector<int>& order, double dt,
                                                   std::uint64_t seed, const OperatorSetting& setting,
                                                   const std::vector<LogRow>& log) {
  if (p.source == "replay") return std::make_unique<LogReplay>(log, dt);
  if (p.source == "joystick") {
    JoystickOptions j = p.joystick;
    j.pad.v_max = op.v_max;
    j.pad.dead_zone = op.dead_zone;
    j.pad.omega_max = op.omega_max;
    j.yaw_axis = op.controls == "translation_yaw" ? p.joystick_yaw_axis : -1;  // the person's second stick
    return std::make_unique<JoystickSource>(j);
  }
  return std::make_unique<SimulatedOperator>(op, scene, order, dt, seed, setting);
}

namespace {

// The text value of key (or its old name) in c, or "".
std::string given_text(const Config& c, const char* key, const char* old) {
  for (const char* k : {key, old}) {
    const auto it = c.entries().find(k);
    if (it != c.entries().end() && std::holds_alternative<std::string>(it->second.value))
      return std::get<std::string>(it->second.value);
  }
  return "";
}

bool replay_neutral(const std::string& key) {
  return key == "operator.source" || key == "operator.log" || key.rfind("record.", 0) == 0 ||
         key.rfind("render.", 0) == 0;
}

// The leaves of a nested config, by dotted name.
void flat(const nlohmann::json& j, const std::string& prefix, std::map<std::string, nlohmann::json>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string k = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) flat(*it, k, out);
    else out[k] = *it;
  }
}

}  // namespace

Config replay_config(const Config& given) {
  if (given_text(given, "operator.source", "grasp.source") != "replay") return given;
  const std::string path = given_text(given, "operator.log", "grasp.log");
  if (path.empty()) return given;                                    // replay_rows says what is missing
  const CommandLog log = command_log_read(path, 0, kLogHeaderOnly);  // what it was given
  if (!log.given.is_object()) return given;
  Config c = given;
  const std::string origin = "command log " + path + " (recorded)";
  for (auto it = log.given.begin(); it != log.given.end(); ++it)
    if (!replay_neutral(it.key()) && !c.has(it.key()))
      c.put(it.key(), value_from_json(*it, origin + ": key '" + it.key() + "'"), origin);
  return c;
}

CommandLog command_log_header(const Settings& s, int trial, std::uint64_t seed, const mjModel* scene) {
  const BuildInfo& b = build_info();
  CommandLog h;
  h.about = "sabench command log: trial " + std::to_string(trial) + " (seed " + std::to_string(seed) + "), sabench " +
            b.version + " at git revision " + b.git_revision + "; replay: sabench grasp --log FILE --out DIR";
  h.given = s.given();
  h.config = s.effective();
  h.scene_digest = scene_digest(scene);
  return h;
}

std::vector<LogRow> replay_rows(const Settings& s, const GraspSourceParams& p, double dt, double time_limit,
                                const mjModel* scene) {
  // A log given to another source was ignored in silence: the run was the simulated operator's.
  if (!p.log.empty() && p.source != "replay")
    throw InputError("key 'operator.log' = \"" + text_cut(p.log) + "\" is replayed only with operator.source = " +
                     "\"replay\", and operator.source is \"" + p.source + "\": set it (--log FILE sets both)");
  if (p.source != "replay") return {};
  if (p.log.empty())
    throw InputError("key 'operator.source' = \"replay\" needs operator.log = \"FILE.csv\" (a command log)");
  CommandLog log = command_log_read(p.log, dt, time_limit);
  for (const std::string& d : replay_config_differences(s, log, scene))
    std::fprintf(stderr, "sabench grasp: warning: replay of %s: %s\n", text_cut(p.log, 400).c_str(), d.c_str());
  return std::move(log.rows);
}

std::vector<std::string> replay_config_differences(const Settings& s, const CommandLog& log, const mjModel* scene) {
  if (!log.config.is_object())
    return {
        "the log records no config (written by hand or by an earlier sabench): it replays under this run's, "
        "which may not be the one it was recorded under"};
  // The scene's content, not its name: the same file edited since is another scene.
  std::vector<std::string> diff;
  if (const std::string now = scene_digest(scene); log.scene_digest.empty())
    diff.push_back("the log records no scene digest (recorded by an earlier sabench): " + scene_name(scene) +
                   " may not be the one it was recorded in");
  else if (now != log.scene_digest)
    diff.push_back(scene_name(scene) + " differs from the one the log was recorded in (scene digest " + now +
                   ", recorded " + log.scene_digest + "): the replay's results may differ from the recording's");
  std::map<std::string, nlohmann::json> was, now;
  flat(log.config, "", was);
  flat(s.effective(), "", now);
  for (const auto& [k, v] : now) {
    if (replay_neutral(k)) continue;
    const auto w = was.find(k);
    if (w == was.end()) diff.push_back(k + " is " + v.dump() + ", the log records no value");
    else if (w->second != v) diff.push_back(k + " is " + v.dump() + ", the log was recorded under " + w->second.dump());
  }
  for (const auto& [k, v] : was)
    if (!replay_neutral(k) && !now.count(k))
      diff.push_back(k + " has no value, the log was recorded under " + v.dump());
  return diff;
}

GraspOperator::GraspOperator(const GraspEnv& env, CommandSource& src, double gain)
    : env_(env), src_(src), gain_(gain), view_(env.view()), yaw_h_(env.yaw_home()) {}

bool GraspOperator::next(const Cycle& c, OperatorInput& in) {
  if (src_.finished()) return false;
  view_ = env_.view();  // same sizes every cycle: no allocation
  target_ = src_.target();
  const ClearanceReading r = env_.clearance(target_);
  clearance_ = r.nearest;
  view_.clearance = r.nearest;
  view_.clearance_n = r.n;
  view_.clearance_shape = r.shape;
  view_.clearance_object = r.shape >= 0 ? env_.clearance_model().shape_object(r.shape) : -1;
  view_.collision = env_.collision_onset();
  view_.stopped = env_.stopped();
  if (view_.collision) view_.contact_n = env_.contact_normal();
  GripCommand gc;
  if (!src_.next(view_, gc)) return false;
  commands_.push_back({c.t, gc.v, gc.grip, gc.wz});
  v_ = gc.v;
  phase_ = src_.phase();
  // A protective stop holds the command, whatever the source gave.
  in.h = view_.stopped ? c.phi : Vec3(c.phi + gain_ * env_.dt() * gc.v);
  // The yaw it commands (a second stick; none from a translation-only source): integrated from
  // home, kept within 3/4 pi of it as the grasp yaws are (joint 7 cannot wind up), held in a stop.
  if (!view_.stopped && gc.wz != 0)
    yaw_h_ =
        std::clamp(yaw_h_ + gain_ * env_.dt() * gc.wz, env_.yaw_home() - 0.75 * M_PI, env_.yaw_home() + 0.75 * M_PI);
  in.R_h = yaw_h_ == env_.yaw_home()
               ? env_.R_home()
               : Mat3(Eigen::AngleAxisd(yaw_h_ - env_.yaw_home(), Vec3::UnitZ()).toRotationMatrix() * env_.R_home());
  in.tool = gc.grip;
  return true;
}

void operator_summary(const Recorder& rec, double dt, double v_max, double waits, double time, nlohmann::json& out) {
  using Ph = OperatorModel::Phase;
  const std::vector<double> phase = rec.column("phase"), stop = rec.column("protective_stop"),
                            clear = rec.column("clearance_m"), vx = rec.column("v_x_mps"), vy = rec.column("v_y_mps"),
                            vz = rec.column("v_z_mps");
  const Ph phases[] = {Ph::Approach, Ph::Descend, Ph::Close, Ph::Lift, Ph::Carry, Ph::Release, Ph::Done, Ph::Stopped};
  std::array<double, 8> t{};
  std::vector<double> near;
  for (std::size_t i = 0; i < phase.size(); ++i) {
    const int ph = phase[i] < 0 ? static_cast<int>(Ph::Done) : static_cast<int>(phase[i]);
    const bool stopped = stop[i] > 0 || ph == static_cast<int>(Ph::Stopped);
    t[stopped ? 7 : static_cast<std::size_t>(std::clamp(ph, 0, 6))] += dt;
    const bool transport = !stopped && (ph == static_cast<int>(Ph::Approach) || ph == static_cast<int>(Ph::Carry));
    if (transport && clear[i] < kNear && Vec3(vx[i], vy[i], vz[i]).norm() > 0.1 * v_max) near.push_back(clear[i]);
  }
  for (std::size_t k = 0; k < 8; ++k)
    out[std::string("phase_time_") + OperatorModel::phase_name(phases[k]) + "_s"] = t[k];
  double path = 0;
  const std::vector<CycleRow>& rows = rec.rows();
  for (std::size_t i = 1; i < rows.size(); ++i) path += (rows[i].phi - rows[i - 1].phi).norm();
  // Where the assistance made the position step longer than the operator's own (|u_t| against
  // |u_t - g_A|): a method that adds its pull to the operator's full stick moves faster than the
  // operator commands, and a reaction-bounded operator is then late (docs/baselines.md).
  std::size_t moving = 0, lengthened = 0;
  for (const CycleRow& r : rows) {
    const double own = (r.u - r.g_A).norm();  // u and g_A are this cycle's displacements
    if (own < 0.1 * v_max * dt) continue;
    ++moving;
    lengthened += r.u.norm() > 1.1 * own;
  }
  out["step_lengthened_cycles_fraction"] = moving ? static_cast<double>(lengthened) / static_cast<double>(moving) : 0.0;
  const double floor = path / v_max + waits;
  out["floor_time_s"] = floor;
  out["floor_speedup"] = floor > 0 ? time / floor : 0.0;
  out["margin_kept_m"] = near.empty() ? NAN : stats_median(near);
  out["margin_kept_cycles"] = near.size();
}

const OperatorModel* GraspOperator::model() const {
  const auto* sim = dynamic_cast<const SimulatedOperator*>(&src_);
  return sim ? &sim->model() : nullptr;
}

}  // namespace sa

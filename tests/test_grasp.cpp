// The grasping experiment: physical pick-and-place in both modes, a held object at full speed,
// exact replay of a recorded command log, and the command log's input validation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <fcntl.h>
#include <linux/joystick.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "grasp/grasp_experiment.hpp"
#include "harness/experiments.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

const std::string kData = std::string(SABENCH_TEST_DATA_DIR);

std::string write_tmp(const std::string& name, const std::string& text) {
  std::string p = (std::filesystem::temp_directory_path() / ("sabench_grasp_" + name)).string();
  std::ofstream(p) << text;
  return p;
}

Settings short_settings(const std::string& mode, int objects, double time_limit,
                        const std::vector<std::string>& more = {}) {
  std::vector<std::string> sets = {"mode=\"" + mode + "\"", "task.objects=" + std::to_string(objects),
                                   "run.time_limit=" + std::to_string(time_limit), "render.enabled=false"};
  // A key of more replaces its default here: Config refuses one key set twice with two values.
  for (const auto& m : more) {
    const std::string key = m.substr(0, m.find('=') + 1);
    sets.erase(std::remove_if(sets.begin(), sets.end(), [&](const std::string& d) { return d.rfind(key, 0) == 0; }),
               sets.end());
    sets.push_back(m);
  }
  Config c;
  for (const auto& set : sets) c.set(set);
  return experiment_settings("grasp", c);
}

class GraspModes : public ::testing::TestWithParam<const char*> {};

// The simulated operator clears two objects into the bin with physics on (no assist).
TEST_P(GraspModes, ScriptedTrialPlacesTwoObjects) {
  Settings s = short_settings(GetParam(), 2, 40);
  const auto g = grasp_setup(s);
  GraspTrial trial(*g, s, 1);
  const TrialResult r = trial.run(1, 1);
  std::printf("[ %s ] %s: %d/%d placed in %.2f s, %d collisions, %d grasps (%d failed), %.1f iterations/solve\n",
              GetParam(), r.stop_reason.c_str(), r.tally.objects_placed, r.tally.objects_target, r.completion_time,
              r.tally.collisions(), r.tally.grasp_attempts, r.tally.grasp_failures,
              r.solver["iterations_mean"].get<double>());
  EXPECT_EQ(r.stop_reason, "completed");
  EXPECT_GE(r.tally.objects_placed, 2);
  EXPECT_EQ(r.solver["bad_input"].get<int>(), 0);
  EXPECT_LT(r.solver["held"].get<int>(), r.solver["cycles"].get<int>() / 20);
  // Placed means resting inside the bin.
  const GraspScene& sc = trial.env.scene();
  for (int k : trial.env.order()) {
    const Vec3 p = object_pos(sc, trial.env.data(), k);
    EXPECT_GT(p.z(), sc.bin_lo.z() - 0.01) << sc.objects[k].name;
    EXPECT_LT(p.z(), sc.bin_hi.z()) << sc.objects[k].name;
  }
}

// The whole experiment as the command line runs it: one trial of one object, its outputs and
// the metrics computed from it.
TEST_P(GraspModes, ExperimentWritesTrialOutputsAndMetrics) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / (std::string("sabench_grasp_exp_") + GetParam())).string();
  std::filesystem::remove_all(dir);
  Settings s = short_settings(GetParam(), 1, 20, {"run.trials=1"});
  experiment_run("grasp", s, 1, dir);
  std::ifstream in(dir + "/metrics.json");
  ASSERT_TRUE(in) << dir;
  const nlohmann::json m = nlohmann::json::parse(in);
  EXPECT_EQ(m["mode"], GetParam());
  EXPECT_EQ(m["trials"], 1);
  EXPECT_EQ(m["completed"], 1);
  EXPECT_EQ(m["objects_placed"]["mean"], 1.0);
  EXPECT_EQ(m["config"]["mode"], GetParam());
  const nlohmann::json& t = m["per_trial"][0];
  EXPECT_EQ(t["stop_reason"], "completed");
  EXPECT_GT(t["completion_time_s"].get<double>(), 2.0);
  EXPECT_LT(t["completion_time_s"].get<double>(), 20.0);
  EXPECT_EQ(m["completion_time_s"]["mean"], t["completion_time_s"]);
  EXPECT_EQ(m["completion_time_s"]["std"], 0.0);
  EXPECT_EQ(t["collisions"].get<int>(), t["collisions_objects"].get<int>() + t["collisions_table"].get<int>() +
                                            t["collisions_obstacles"].get<int>() + t["collisions_bin"].get<int>());
  EXPECT_GE(t["grasp_attempts"].get<int>(), 1);
  EXPECT_EQ(t["solver"]["bad_input"], 0);
  EXPECT_GT(t["solver"]["iterations_mean"].get<double>(), 0.0);
  // The per-cycle CSV has one row per cycle, the command log one row per cycle and replays.
  std::ifstream csv(dir + "/trial_1.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("k,t_s,tool,", 0), 0u) << header;
  int n = 0;
  while (std::getline(csv, line)) ++n;
  EXPECT_EQ(n, t["solver"]["cycles"].get<int>());
  EXPECT_EQ(static_cast<int>(command_log_load(dir + "/commands_1.csv").size()), n);
  std::filesystem::remove_all(dir);
}

// Same seed, same trial: the per-cycle CSV without its timing columns is identical.
TEST_P(GraspModes, SameSeedSameTrajectory) {
  std::string csv[2];
  for (std::string& out : csv) {
    Settings s = short_settings(GetParam(), 1, 6);
    const auto g = grasp_setup(s);
    GraspTrial trial(*g, s, 7);
    trial.run(1, 7);
    out = trial.rec.csv(false);
  }
  EXPECT_GT(std::count(csv[0].begin(), csv[0].end(), '\n'), 250);
  EXPECT_EQ(csv[0], csv[1]);
}

// Trial 2 of a two-trial run (seeds 1, 2) is the trial of seed 2 run alone: nothing of trial 1
// (scene, solver warm start, task, map, renderer) carries over.
TEST_P(GraspModes, SecondTrialOfARunEqualsItRunAlone) {
  const auto run = [&](int trials, int seed, const std::string& name) {
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("sabench_grasp_det_" + name + GetParam())).string();
    std::filesystem::remove_all(dir);
    // Trial 1 is rendered, trial 2 of the pair is not.
    Settings s = short_settings(
        GetParam(), 1, 12,
        {"render.enabled=true", "render.width=64", "render.height=48", "run.trials=" + std::to_string(trials)});
    experiment_run("grasp", s, static_cast<std::uint64_t>(seed), dir);
    std::ifstream in(dir + "/metrics.json");
    nlohmann::json t = nlohmann::json::parse(in)["per_trial"][trials - 1];
    t.erase("solver");  // timing
    t.erase("trial");
    for (const auto& key : {"trial_wall_s", "trial_cpu_s"}) {
      EXPECT_TRUE(is_timing_name(key)) << key;
      t.erase(key);
    }
    // The commands, without the log's header lines (its config: the runs' run.trials differ).
    std::ifstream log(dir + "/commands_" + std::to_string(trials) + ".csv");
    std::string commands, line;
    while (std::getline(log, line))
      if (line.rfind('#', 0) != 0) commands += line + "\n";
    std::filesystem::remove_all(dir);
    return std::make_pair(t, commands);
  };
  const auto pair = run(2, 1, "pair"), alone = run(1, 2, "alone");
  EXPECT_GT(std::count(alone.second.begin(), alone.second.end(), '\n'), 300);
  EXPECT_EQ(pair.first.dump(), alone.first.dump());
  EXPECT_TRUE(pair.second == alone.second) << "the command logs differ";
}

INSTANTIATE_TEST_SUITE_P(Grasp, GraspModes, ::testing::Values("direct", "modulation"));

// `sabench config grasp` prints every key with its default: as a config file it gives the default trial.
TEST(Grasp, ThePrintedDefaultsAreTheDefaults) {
  const std::string cfg = write_tmp("defaults.toml", schema_toml(experiment_schema_of("grasp"), "grasp"));
  std::string csv[2];
  for (int i = 0; i < 2; ++i) {
    Config c = i ? Config::load(cfg) : Config();
    for (const char* set : {"task.objects=1", "run.time_limit=4", "render.enabled=false"}) c.set(set);
    Settings s = experiment_settings("grasp", c);
    const auto g = grasp_setup(s);
    GraspTrial trial(*g, s, 3);
    trial.run(1, 3);
    csv[i] = trial.rec.csv(false);
  }
  EXPECT_GT(std::count(csv[0].begin(), csv[0].end(), '\n'), 150);
  EXPECT_EQ(csv[0], csv[1]);
}

// A scripted pick of object k with the tcp off its axis by `off` (what an operator's misjudgement
// does), then the fastest the controller allows (|u_t| = u_max per cycle, 1 m/s) up, along y and
// along x with the grip closed, then 1 s at rest.
class PickAndShake final : public CommandSource {
 public:
  PickAndShake(int k, const Vec3& off, double table_z) : k_(k), off_(off), table_z_(table_z) {}
  const char* name() const override { return "pick_and_shake"; }
  int target() const override { return phase_ < 3 ? k_ : -1; }
  bool next(const OperatorView& view, GripCommand& c) override {
    const Vec3 obj = view.objects[k_] + off_;
    const auto go = [&](const Vec3& goal) {
      Vec3 v = 3.0 * (goal - view.tcp);
      if (v.norm() > 0.25) v *= 0.25 / v.norm();
      return v;
    };
    const double s = view.t - t0_;
    c.grip = phase_ >= 2;
    switch (phase_) {
      case 0: {  // above the object, high enough to clear everything
        const Vec3 goal(obj.x(), obj.y(), table_z_ + 0.25);
        c.v = go(goal);
        if ((goal - view.tcp).norm() < 0.002) phase_ = 1;
        break;
      }
      case 1: {  // straight down to the operator's grasp height
        const Vec3 goal = obj + Vec3(0, 0, 0.006);
        c.v = go(goal);
        if ((goal - view.tcp).norm() < 0.002) phase_ = 2, t0_ = view.t;
        break;
      }
      case 2:  // close and wait
        c.v.setZero();
        if (s > 0.8) phase_ = 3, t0_ = view.t;
        break;
      default: {
        const double v = 1.0;
        c.v = s < 0.3   ? Vec3(0, 0, v)
              : s < 0.6 ? Vec3(0, v, 0)
              : s < 1.0 ? Vec3(0, -v, 0)
              : s < 1.3 ? Vec3(-v, 0, 0)
              : s < 1.6 ? Vec3(v, 0, 0)
                        : Vec3::Zero();
        shaking = s < 1.6;
        return s < 2.6;
      }
    }
    return view.t < 20;
  }
  bool shaking = false;

 private:
  int k_;
  Vec3 off_;
  double table_z_, t0_ = 0;
  int phase_ = 0;
};

struct HeldCase {
  const char* object;
  double dx, dy;  // m, tcp off the object's axis
};

class HeldAtFullSpeed : public ::testing::TestWithParam<HeldCase> {};

// Every object, the small cylinder included, grasped a few millimetres off its axis, stays in the
// gripper while the arm moves at full speed.
TEST_P(HeldAtFullSpeed, ObjectStaysInGripper) {
  const HeldCase hc = GetParam();
  Settings settings = short_settings("direct", 6, 30);
  const auto g = grasp_setup(settings);
  const GraspScene& s = g->scene;
  int k = -1;
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].name == hc.object) k = static_cast<int>(i);
  ASSERT_GE(k, 0);
  auto own = std::make_unique<PickAndShake>(k, Vec3(hc.dx, hc.dy, 0), s.table_z);
  PickAndShake& src = *own;
  GraspTrial trial(*g, settings, std::move(own));
  double peak = 0, worst_offset = 0;
  Vec3 prev = Vec3::Zero(), rel0 = Vec3::Zero();
  bool shook = false;
  const TrialResult r = trial.run(1, 1, [&](const Cycle&) {
    const mjData* d = trial.env.data();
    const Vec3 tcp = Eigen::Map<const Vec3>(d->site_xpos + 3 * s.tcp_site);  // after the cycle's physics
    const Vec3 rel = object_pos(s, d, k) - tcp;
    if (src.shaking) {
      if (!shook) rel0 = rel;
      shook = true;
      peak = std::max(peak, (tcp - prev).norm() / 0.02);
      worst_offset = std::max(worst_offset, (rel - rel0).norm());
    }
    prev = tcp;
  });
  ASSERT_TRUE(shook) << "never lifted: " << r.stop_reason;
  const Vec3 p = object_pos(s, trial.env.data(), k);
  std::printf("[ %s %+.3f %+.3f ] peak tcp speed %.2f m/s, object moved %.4f m in the gripper, held by %d, z %.3f\n",
              hc.object, hc.dx, hc.dy, peak, worst_offset, trial.env.held_object(), p.z() - s.table_z);
  EXPECT_EQ(r.stop_reason, "input_ended");
  EXPECT_GT(peak, 0.6);
  EXPECT_EQ(trial.env.held_object(), k);  // also after 2 s of holding still with the grip closed
  EXPECT_LT(worst_offset, 0.01);
  EXPECT_GT(p.z(), s.table_z + 0.15);
}

INSTANTIATE_TEST_SUITE_P(Grasp, HeldAtFullSpeed,
                         ::testing::Values(HeldCase{"obj_blue_2", 0, 0}, HeldCase{"obj_blue_2", 0.01, 0},
                                           HeldCase{"obj_blue_2", 0, 0.01}, HeldCase{"obj_blue_2", -0.008, -0.008},
                                           HeldCase{"obj_red_2", 0.006, -0.006}, HeldCase{"obj_green_2", -0.006, 0.006},
                                           HeldCase{"obj_red_1", -0.01, 0}, HeldCase{"obj_green_1", -0.006, -0.006},
                                           HeldCase{"obj_blue_1", 0.006, -0.006}),
                         [](const ::testing::TestParamInfo<HeldCase>& tp) {
                           return std::string(tp.param.object) + "_" + std::to_string(tp.index);
                         });

TEST(Grasp, ReplayingACommandLogTwiceIsIdentical) {
  std::string csv[2];
  for (std::string& out : csv) {
    Settings s = short_settings("modulation", 1, 30,
                                {"operator.source=\"replay\"", "operator.log=\"" + kData + "/grasp_log.csv\""});
    const auto g = grasp_setup(s);
    GraspTrial trial(*g, s, 1);
    const TrialResult r = trial.run(1, 1);
    EXPECT_EQ(r.stop_reason, "input_ended");
    EXPECT_GT(r.solver["cycles"].get<int>(), 300);
    out = trial.rec.csv(/*timing=*/false);
  }
  EXPECT_EQ(csv[0], csv[1]);
}

// A simulated trial's recorded commands, replayed, drive the arm along the same trajectory, and
// the replay hands the trial exactly the logged commands.
TEST(Grasp, ReplayOfARecordedTrialReproducesItsCommandsAndTrajectory) {
  Settings s = short_settings("modulation", 1, 5);
  const auto g = grasp_setup(s);
  GraspTrial sim(*g, s, 5);
  sim.run(1, 5);
  const std::vector<LogRow>& log = sim.op.commands();
  const std::string p = write_tmp("recorded.csv", command_log_format(log));
  GraspTrial rep(*g, s, std::make_unique<LogReplay>(command_log_load(p), 0.02));
  std::filesystem::remove(p);
  rep.run(1, 5);
  const std::vector<LogRow>& replayed = rep.op.commands();
  ASSERT_EQ(replayed.size(), log.size());
  for (std::size_t i = 0; i < log.size(); ++i) {
    ASSERT_EQ(replayed[i].v, log[i].v) << "cycle " << i;
    ASSERT_EQ(replayed[i].grip, log[i].grip) << "cycle " << i;
  }
  ASSERT_EQ(rep.rec.rows().size(), sim.rec.rows().size());
  for (std::size_t i = 0; i < sim.rec.rows().size(); ++i) {
    ASSERT_EQ(rep.rec.rows()[i].phi, sim.rec.rows()[i].phi) << "cycle " << i;
    ASSERT_EQ(rep.rec.rows()[i].u, sim.rec.rows()[i].u) << "cycle " << i;
  }
}

void expect_log_error(const std::string& name, const std::string& text, const std::string& what) {
  const std::string p = write_tmp(name, text);
  try {
    command_log_load(p);
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
  std::filesystem::remove(p);
}

TEST(CommandLog, RejectsBadInputNamingFileAndLine) {
  expect_log_error("empty.csv", "", "empty file");
  expect_log_error("header.csv", "time,x,y,z,g\n0,0,0,0,0\n", "expected 't,vx,vy,vz,grip'");
  expect_log_error("norows.csv", "t,vx,vy,vz,grip\n", "no rows");
  expect_log_error("short.csv", "t,vx,vy,vz,grip\n0,0,0,0\n", ":2: row '0,0,0,0': expected 5");
  expect_log_error("word.csv", "t,vx,vy,vz,grip\n0,0,0,0,0\n0.02,fast,0,0,0\n", ":3: vx 'fast': expected a number");
  expect_log_error("nan.csv", "t,vx,vy,vz,grip\n0,nan,0,0,0\n", ":2: vx 'nan': expected a finite number");
  expect_log_error("inf.csv", "t,vx,vy,vz,grip\n0,0,0,inf,0\n", "vz 'inf': expected a finite number");
  expect_log_error("grip.csv", "t,vx,vy,vz,grip\n0,0,0,0,2\n", "grip '2': expected 0 (open) or 1");
  expect_log_error("back.csv", "t,vx,vy,vz,grip\n0.04,0,0,0,0\n0.02,0,0,0,0\n",
                   ":3: t 0.02 goes backwards (previous row t 0.04)");
}

TEST(CommandLog, RoundTripsAndHoldsSamples) {
  std::vector<LogRow> rows{{0.0, Vec3(0.1, -0.2, 0.3), false}, {0.04, Vec3(1.0 / 3, 0, 0), true}};
  const std::string p = write_tmp("rt.csv", "# comment\n" + command_log_format(rows));
  const auto back = command_log_load(p);
  std::filesystem::remove(p);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].v.x(), 1.0 / 3);
  EXPECT_TRUE(back[1].grip);
  LogReplay replay(back, 0.02);
  OperatorView v;
  GripCommand c;
  for (double t : {0.0, 0.02}) {
    v.t = t;
    ASSERT_TRUE(replay.next(v, c));
    EXPECT_EQ(c.v.x(), 0.1);  // held until the next row
  }
  v.t = 0.04;
  ASSERT_TRUE(replay.next(v, c));
  EXPECT_TRUE(c.grip);
  v.t = 0.06;
  EXPECT_FALSE(replay.next(v, c));  // one cycle after the last row
}

// A log read for a replay keeps what the replay applies: rows at 3.7 samples a cycle, some on a
// cycle's start, give the commands of the whole file at every cycle, from at most one row a cycle,
// and reading stops after the first row past the time limit (the rows after it are not read:
// here they are no CSV).
TEST(CommandLog, ReadForAReplayKeepsWhatItApplies) {
  const double dt = 0.02;
  std::vector<LogRow> rows;
  rows.reserve(441);
  for (int i = 0; i < 400; ++i) rows.push_back({i * dt / 3.7, Vec3(i, -i, 0.5 * i), i % 7 < 3, 0.0});
  rows.push_back({rows.back().t, Vec3(1, 2, 3), true, 0.0});  // two rows at one time: the later one holds
  for (int k = 0; k < 40; ++k) rows.push_back({(120 + k) * dt, Vec3(k, 0, 0), false, 0.0});  // on cycle starts
  const std::string p = write_tmp("dense.csv", command_log_format(rows) + "not,a,row\n");
  for (const double limit : {1.0, 3.1}) {
    const CommandLog kept = command_log_read(p, dt, limit);
    EXPECT_LE(kept.rows.size(), static_cast<std::size_t>(limit / dt) + 2) << limit;
    ASSERT_FALSE(kept.rows.empty());
    EXPECT_GT(kept.rows.back().t, limit);
    EXPECT_LE(kept.rows.back().t, limit + dt + 1e-9);
    LogReplay whole(rows, dt), replay(kept.rows, dt);
    OperatorView v;
    GripCommand a, b;
    for (int k = 0; k * dt < limit + 1e-9; ++k) {
      v.t = k * dt;
      ASSERT_TRUE(whole.next(v, a));
      ASSERT_TRUE(replay.next(v, b)) << "cycle " << k;  // the log goes on past the limit
      EXPECT_EQ(b.v, a.v) << "cycle " << k;
      EXPECT_EQ(b.grip, a.grip) << "cycle " << k;
    }
  }
  std::filesystem::remove(p);
}

// A log that turned the gripper has the sixth column wz (rad/s), read back exactly; a row of the
// wrong width under either header names what was expected.
TEST(CommandLog, YawColumnRoundTrips) {
  std::vector<LogRow> rows{{0.0, Vec3(0.1, 0, 0), false, 0.0}, {0.02, Vec3(0, 0, 0), false, -2.0 / 3}};
  const std::string text = command_log_format(rows);
  EXPECT_NE(text.find("t,vx,vy,vz,grip,wz\n"), std::string::npos);
  const std::string p = write_tmp("yaw.csv", text);
  const auto back = command_log_load(p);
  std::filesystem::remove(p);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].wz, -2.0 / 3);
  LogReplay replay(back, 0.02);
  OperatorView v;
  GripCommand c;
  v.t = 0.02;
  ASSERT_TRUE(replay.next(v, c));
  EXPECT_EQ(c.wz, -2.0 / 3);
  // Without a yaw the log stays five columns wide.
  rows[1].wz = 0;
  EXPECT_NE(command_log_format(rows).find("t,vx,vy,vz,grip\n"), std::string::npos);
  expect_log_error("yaw_short.csv", "t,vx,vy,vz,grip,wz\n0,0,0,0,0\n", ":2: row '0,0,0,0,0': expected 6");
}

TEST(Gamepad, DeadZoneAndSaturation) {
  Gamepad pad{0.25, 0.1};
  EXPECT_EQ(pad.velocity(Vec3(0.05, -0.09, 0)).norm(), 0.0);
  EXPECT_NEAR(pad.velocity(Vec3(0.55, 0, 0)).x(), 0.125, 1e-12);
  EXPECT_NEAR(pad.velocity(Vec3(0, -3, 0)).y(), -0.25, 1e-12);
}

// The kernel's joystick API through a FIFO: js_event structs as a gamepad sends them, including
// the initial-state events the kernel sends on open.
TEST(Joystick, ReadsKernelEventsFromTheDevice) {
  const std::string path = (std::filesystem::temp_directory_path() / "sabench_grasp_js0").string();
  std::filesystem::remove(path);
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  JoystickOptions o;
  o.device = path;
  JoystickSource js(o);  // opens non-blocking, no writer yet
  const int w = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(w, 0);
  const auto send = [&](std::uint8_t type, std::uint8_t number, std::int16_t value) {
    js_event e{};
    e.time = 1000;
    e.type = type;
    e.number = number;
    e.value = value;
    ASSERT_EQ(::write(w, &e, sizeof e), static_cast<ssize_t>(sizeof e));
  };
  OperatorView view;
  GripCommand c;
  send(JS_EVENT_BUTTON | JS_EVENT_INIT, 0, 1);  // initial state: not a press
  send(JS_EVENT_AXIS | JS_EVENT_INIT, 1, 0);
  ASSERT_TRUE(js.next(view, c));
  EXPECT_EQ(c.v.norm(), 0.0);
  EXPECT_FALSE(c.grip);
  send(JS_EVENT_AXIS, 1, -32767);  // left stick fully up: +x (signs -1)
  send(JS_EVENT_AXIS, 0, 16384);   // half right: -y, past the dead zone
  send(JS_EVENT_AXIS, 4, 1000);    // inside the dead zone: nothing
  send(JS_EVENT_BUTTON, 0, 1);     // A pressed: grip toggles closed
  send(JS_EVENT_BUTTON, 0, 0);
  ASSERT_TRUE(js.next(view, c));
  EXPECT_NEAR(c.v.x(), o.pad.v_max, 1e-12);
  EXPECT_NEAR(c.v.y(), -o.pad.velocity(Vec3(16384 / 32767.0, 0, 0)).x(), 1e-12);
  EXPECT_LT(c.v.y(), 0.0);
  EXPECT_EQ(c.v.z(), 0.0);
  EXPECT_TRUE(c.grip);
  ASSERT_TRUE(js.next(view, c));  // no new events: the stick holds its position
  EXPECT_NEAR(c.v.x(), o.pad.v_max, 1e-12);
  send(JS_EVENT_BUTTON, 7, 1);  // Start ends the run
  EXPECT_FALSE(js.next(view, c));
  ::close(w);
  std::filesystem::remove(path);
  o.device = path + "_missing";
  EXPECT_THROW(JoystickSource{o}, InputError);  // cppcheck-suppress unusedScopedObject
}

// The second stick turns the gripper only where the operator controls yaw (operator.controls =
// "translation_yaw" sets yaw_axis); an axis the device lacks is refused by its key's name.
TEST(Joystick, ReadsTheYawStickWhenTheOperatorControlsYaw) {
  const std::string path = (std::filesystem::temp_directory_path() / "sabench_grasp_js_yaw").string();
  std::filesystem::remove(path);
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  JoystickOptions o;
  o.device = path;
  o.pad.omega_max = 0.8;
  OperatorView view;
  GripCommand c;
  for (const int yaw_axis : {-1, 3}) {
    o.yaw_axis = yaw_axis;
    JoystickSource js(o);
    const int w = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
    ASSERT_GE(w, 0);
    js_event e{};
    e.type = JS_EVENT_AXIS;
    e.number = 3;
    e.value = -32767;  // right stick fully left
    ASSERT_EQ(::write(w, &e, sizeof e), static_cast<ssize_t>(sizeof e));
    ASSERT_TRUE(js.next(view, c));
    EXPECT_EQ(c.v.norm(), 0.0);  // the yaw stick moves nothing else
    EXPECT_NEAR(c.wz, yaw_axis < 0 ? 0.0 : o.pad.omega_max, 1e-12) << "yaw_axis " << yaw_axis;  // left: +wz
    ::close(w);
  }
  std::filesystem::remove(path);
}

TEST(Joystick, AYawAxisTheSourceLacksIsRefusedByItsKey) {
  const std::string path = (std::filesystem::temp_directory_path() / "sabench_grasp_js_yaw_bad").string();
  std::filesystem::remove(path);
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  JoystickOptions o;
  o.device = path;
  o.yaw_axis = 300;  // beyond what a js_event can number
  std::string what;
  try {
    JoystickSource js(o);
  } catch (const InputError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("operator.joystick.yaw_axis names axis 300"), std::string::npos) << what;
  std::filesystem::remove(path);
}

// An object on top of a pile in the bin is placed while its lower part is inside the walls.
// Where the collisions were (contact_summary): each class's onsets (a bit set now, not the cycle
// before; two objects at once are two) by the operator's phase, those with the top predicted goal
// not the operator's target while it went for one, and those in a cycle the assistance changed.
class ContactRows final : public Recorder {
 public:
  struct Row {
    std::uint64_t contacts;
    int phase, target, predicted, held;
    double gA;
  };
  explicit ContactRows(const std::vector<Row>& rows) {
    for (const Row& r : rows) {
      row_ = r;
      Cycle c;
      c.out.g_A = Vec3(r.gA, 0, 0);
      add(c, 0);
    }
  }

 protected:
  std::vector<std::string> extra_columns() const override {
    return {"contacts", "phase", "target", "predicted", "held_obj"};
  }
  void extra(const Cycle&, std::vector<double>& v) const override {
    v = {static_cast<double>(row_.contacts), static_cast<double>(row_.phase), static_cast<double>(row_.target),
         static_cast<double>(row_.predicted), static_cast<double>(row_.held)};
  }

 private:
  Row row_{};
};

TEST(GraspMetrics, ContactsByPhaseGoalAndAssistance) {
  using E = GraspEnv;
  const ContactRows rec(
      {{0, 0, 1, 1, -1, 0},
       {E::kObstacleBit, 0, 1, 2, -1, 0},                    // approach, goal wrong
       {E::kObstacleBit | E::kTableBit, 2, 1, 1, -1, 1e-4},  // the same obstacle; table in close, assisted
       {E::kTargetTableBit, 2, 1, 1, -1, 0},                 // the grasp's own: not counted
       {0b101, 4, 1, 0, 1, 0},                               // two objects while carrying
       {E::kObstacleBit, -1, -1, -1, -1, 0}});               // done
  nlohmann::json j;
  contact_summary(rec, j);
  EXPECT_EQ(j["collisions_obstacles_approach"], 1);
  EXPECT_EQ(j["collisions_obstacles_close"], 0);
  EXPECT_EQ(j["collisions_obstacles_done"], 1);
  EXPECT_EQ(j["collisions_table_close"], 1);
  EXPECT_EQ(j["collisions_objects_carry"], 2);
  EXPECT_EQ(j["collisions_obstacles_goal_wrong"], 1);
  EXPECT_EQ(j["collisions_objects_goal_wrong"], 0);  // held: the prediction is not asked
  EXPECT_EQ(j["collisions_table_assisted"], 1);
  EXPECT_EQ(j["collisions_obstacles_assisted"], 0);
  int table = 0;
  for (const char* ph : {"approach", "descend", "close", "lift", "carry", "release", "done", "stopped"})
    table += j[std::string("collisions_table_") + ph].get<int>();
  EXPECT_EQ(table, 1);
}

// In a whole trial the phases add up to the tally's onsets of each class (the laggy pilot, seed 1,
// puts the fingers on the table at its first object).
TEST(GraspMetrics, ContactsByPhaseAddUpToTheTally) {
  Config c;
  for (const char* set : {"operator.profile=\"laggy\"", "task.objects=1", "render.enabled=false"}) c.set(set);
  Settings s = experiment_settings("grasp", c);
  const auto g = grasp_setup(s);
  GraspTrial t(*g, s, 1);
  const TrialResult r = t.run(1, 1);
  EXPECT_GT(r.tally.collisions(), 0);
  for (int k = 0; k < kClasses; ++k) {
    int sum = 0;
    for (const char* ph : {"approach", "descend", "close", "lift", "carry", "release", "done", "stopped"})
      sum += r.contacts[std::string("collisions_") + contact_class_name(k) + "_" + ph].get<int>();
    EXPECT_EQ(sum, r.tally.onsets[static_cast<std::size_t>(k)]) << contact_class_name(k);
  }
}

// step_lengthened_cycles_fraction: hindsight adds its pull to the operator's stick, so the robot
// moves faster than commanded in a share of the cycles; direct control never does.
TEST(GraspMetrics, StepLengthenedWhereTheAssistanceAddsToTheStick) {
  const auto lengthened = [](const char* mode) {
    Config c;
    for (const char* set : {"task.objects=1", "render.enabled=false"}) c.set(set);
    c.set(std::string("mode=\"") + mode + "\"");
    Settings s = experiment_settings("grasp", c);
    const auto g = grasp_setup(s);
    GraspTrial t(*g, s, 1);
    return t.run(1, 1).operation["step_lengthened_cycles_fraction"].get<double>();
  };
  EXPECT_EQ(lengthened("direct"), 0.0);
  EXPECT_GT(lengthened("hindsight"), 0.05);
}

TEST(GraspScene, AnObjectOnAPileInTheBinIsPlaced) {
  ModelPtr m = scene_load("grasp");
  const GraspScene s = grasp_scene_make(m.get());
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get());
  const int k = 0;  // a 5 cm cube
  const Vec3 c = 0.5 * (s.bin_lo + s.bin_hi);
  const auto at = [&](const Vec3& p) {
    for (int i = 0; i < 3; ++i) d->qpos[s.objects[k].qpos_adr + i] = p[i];
    mj_forward(m.get(), d.get());
    return object_in_bin(s, d.get(), k, 0.05);
  };
  EXPECT_TRUE(at(Vec3(c.x(), c.y(), s.bin_lo.z() + 0.025)));                 // on the floor
  EXPECT_TRUE(at(Vec3(c.x(), c.y(), s.bin_hi.z() + 0.01)));                  // on a pile, centre above the rim
  EXPECT_FALSE(at(Vec3(c.x(), c.y(), s.bin_hi.z() + 0.03)));                 // higher than on the rim
  EXPECT_FALSE(at(Vec3(s.bin_hi.x() + 0.02, c.y(), s.bin_lo.z() + 0.025)));  // outside the walls
}

// The grasp yaw is the least rotation from the gripper's yaw, within 3/4 pi of home.
TEST(GraspScene, GraspYawIsTheLeastRotationNearHome) {
  ModelPtr m = scene_load("grasp");
  const GraspScene s = grasp_scene_make(m.get());
  const auto wrap = [](double a) { return std::remainder(a, 2 * M_PI); };
  for (const GraspObject& o : s.objects) {
    if (o.cylinder) continue;
    const double period = std::abs(o.half.x() - o.half.y()) < 1e-6 ? M_PI / 2 : M_PI;
    for (double yaw_obj = -3; yaw_obj < 3; yaw_obj += 0.37)
      for (double now = -3.1; now < 3.1; now += 0.29) {
        const Mat3 Ro = Eigen::AngleAxisd(yaw_obj, Vec3::UnitZ()).toRotationMatrix();
        const double y = gripper_yaw(grasp_rotation(o, Ro, now, M_PI));
        EXPECT_LE(std::abs(wrap(y - M_PI)), 0.75 * M_PI + 1e-9) << o.name;
        // Never more than a period from where the gripper is, and half a period when the window allows.
        EXPECT_LE(std::abs(wrap(y - now)), period + 1e-9) << o.name;
        if (std::abs(wrap(now - M_PI)) < 0.75 * M_PI - period / 2) {
          EXPECT_LE(std::abs(wrap(y - now)), period / 2 + 1e-9);
        }
      }
  }
  const Mat3 R0 = gripper_down(0.2), R1 = gripper_down(1.4);
  EXPECT_NEAR(Eigen::AngleAxisd(rotation_step(R0, R1, 0.03) * R0.transpose()).angle(), 0.03, 1e-12);
  EXPECT_TRUE(rotation_step(R0, R1, 2.0).isApprox(R1));
}

// What the simulated operator's grasp tolerance rests on: how far the closing direction is
// turned from an object's narrow side, modulo its symmetry; a cylinder is never misaligned.
TEST(GraspScene, MisalignmentIsTheTurnFromTheNarrowSide) {
  ModelPtr m = scene_load("grasp");
  const GraspScene s = grasp_scene_make(m.get());
  for (const GraspObject& o : s.objects) {
    const Mat3 Ro = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix();
    const double aligned = gripper_yaw(grasp_rotation(o, Ro, 0.0, 0.0));
    EXPECT_NEAR(grasp_misalignment(o, Ro, aligned), 0.0, 1e-9) << o.name;
    const double turned = grasp_misalignment(o, Ro, aligned + 0.3);
    EXPECT_NEAR(turned, o.cylinder ? 0.0 : 0.3, 1e-9) << o.name;
    EXPECT_NEAR(grasp_misalignment(o, Ro, aligned + M_PI), 0.0, 1e-9) << o.name;  // the fingers swapped
  }
}

TEST(GraspScene, GraspOrientationPointsDownAcrossTheNarrowSide) {
  ModelPtr m = scene_load("grasp");
  const GraspScene s = grasp_scene_make(m.get());
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get());
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const GraspObject& o = s.objects[k];
    const Mat3 Ro = object_rot(s, d.get(), static_cast<int>(k));
    const Mat3 R = grasp_rotation(o, Ro, 0.3, 0.0);
    EXPECT_NEAR(R.col(2).z(), -1.0, 1e-12) << o.name;
    if (!o.cylinder) {
      const Vec3 narrow = Ro.col(o.half.y() < o.half.x() - 1e-6 ? 1 : 0);
      EXPECT_NEAR(std::abs(R.col(0).dot(narrow)), 1.0, 1e-9) << o.name;
    }
  }
  EXPECT_EQ(s.objects.size(), 6u);
  EXPECT_NEAR(s.table_z, 0.7, 1e-9);
  EXPECT_NEAR(s.bin_lo.z(), 0.6, 1e-9);
}

TEST(CollisionMap, LeavesOutTheExcludedObjectAndTheTableUnderIt) {
  ModelPtr m = scene_load("grasp");
  const GraspScene s = grasp_scene_make(m.get());
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get());
  CollisionMap map(s, CollisionMapOptions{});
  map.update(d.get());
  History all, some;
  EXPECT_TRUE(map.fill(all, -1));
  EXPECT_FALSE(map.fill(all, -1));  // nothing changed: not rebuilt
  EXPECT_EQ(all.size(), map.size());
  CollisionMap map2(s, CollisionMapOptions{});
  map2.update(d.get());
  map2.fill(some, 0);
  EXPECT_LT(some.size(), all.size());
  const Vec3 above = object_pos(s, d.get(), 0) + Vec3(0, 0, 0.04);
  EXPECT_LT(map.clearance(above, -1, 1.0), 0.03);  // the object itself is close
  EXPECT_GT(map.clearance(above, 0, 1.0), 0.06);   // without it and its table patch: far
}

}  // namespace
}  // namespace sa

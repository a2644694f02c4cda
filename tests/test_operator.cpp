// The simulated operator (grasp/operator_model.hpp): the trust update on a scripted sequence of
// outcomes, the perception's spread across and along the view, the pilots' probabilities from a
// long run, each profile's determinism, and m_A and R_c measured from the robot on a scene with
// one obstacle (grasp/assistance_probe.hpp).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "grasp/operator_profile.hpp"
#include "grasp/pilot.hpp"
#include "util/stats.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

struct ModelFixture {
  ModelPtr m = scene_load("grasp");
  GraspScene scene = grasp_scene_make(m.get());
  OperatorView view;

  ModelFixture() {
    DataPtr d = data_make(m.get());
    scene_reset(m.get(), d.get(), "home");
    view.objects.resize(scene.objects.size());
    view.object_rot.resize(scene.objects.size());
    view.placed.assign(scene.objects.size(), 0);
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
      view.objects[k] = object_pos(scene, d.get(), static_cast<int>(k));
      view.object_rot[k] = object_rot(scene, d.get(), static_cast<int>(k));
    }
    view.tcp = Eigen::Map<const Vec3>(d->site_xpos + 3 * scene.tcp_site);
  }
  // Every object but object 0 already in the bin: the operator's only target is 0.
  void target_only() {
    for (std::size_t k = 1; k < view.placed.size(); ++k) view.placed[k] = 1;
  }
};

// rho <- rho + eta (o - rho): o = 1 after an approach closer than k_margin sigma_perc that ends
// clear, o = 0 at a collision; noise-free perception, so the threshold is exact.
TEST(Operator, TrustFollowsTheOutcomesItSees) {
  ModelFixture f;
  OperatorParams p;
  p.rho_0 = 0.2;
  p.eta = 0.5;
  p.k_margin = 2.0;
  p.sigma_lateral = p.sigma_depth = 0.01;  // k sigma = 2 cm whatever the direction
  p.sigma_look = 0;
  p.eta_margin = 0;  // the margin's own learning apart (MarginRule below)
  OperatorModel m(p, f.scene, {0}, 0.02, 1, AssistanceMeasure{0.01, 0}, Vec3(-1, 0, 0), 0);
  const auto look = [&](double clearance, bool collision) {
    f.view.clearance = clearance;
    f.view.collision = collision;
    f.view.t += 0.02;
    m.step(f.view);
  };
  look(0.10, false);
  EXPECT_DOUBLE_EQ(m.reliance(), 0.2);
  look(0.015, false);  // closer than it would go alone
  EXPECT_DOUBLE_EQ(m.reliance(), 0.2);
  look(0.022, false);  // not yet clear of the edge (5 mm of hysteresis)
  EXPECT_DOUBLE_EQ(m.reliance(), 0.2);
  look(0.03, false);  // ended clear: o = 1
  EXPECT_DOUBLE_EQ(m.reliance(), 0.6);
  EXPECT_EQ(m.approaches(), 1);
  look(0.01, false);
  look(0.0, true);  // a collision: o = 0
  EXPECT_DOUBLE_EQ(m.reliance(), 0.3);
  look(0.05, false);  // the approach ended in the collision: no credit
  EXPECT_DOUBLE_EQ(m.reliance(), 0.3);
  EXPECT_EQ(m.approaches(), 1);
  // The margin it keeps: k sigma less the share it relies on the assistance for.
  EXPECT_NEAR(m.margin(), (1 - 0.3) * 2.0 * 0.01, 1e-12);
}

// The per-trial bias of what it sees: sigma_depth along the camera's view, sigma_lateral across.
TEST(Operator, PerceptionIsWorseInDepth) {
  ModelFixture f;
  OperatorParams p;
  p.sigma_lateral = 0.003;
  p.sigma_depth = 0.012;
  p.sigma_look = 0;
  const Vec3 w = camera_axis(f.m.get(), "overview");
  Vec3 u = w.cross(Vec3::UnitZ()).normalized();
  double sw = 0, su = 0;
  const int n = 3000;
  for (int seed = 0; seed < n; ++seed) {
    OperatorModel m(p, f.scene, {0}, 0.02, static_cast<std::uint64_t>(seed), AssistanceMeasure{}, w, 0);
    const Vec3& b = m.object_bias(0);
    sw += std::pow(b.dot(w), 2);
    su += std::pow(b.dot(u), 2);
  }
  EXPECT_NEAR(std::sqrt(sw / n), 0.012, 0.012 * 0.05);
  EXPECT_NEAR(std::sqrt(su / n), 0.003, 0.003 * 0.05);
}

// Reddy et al.'s pilots: from a long run the probabilities come back (within 4 standard errors).
TEST(Operator, PilotProbabilitiesRecoveredFromALongRun) {
  std::mt19937_64 rng(11);
  const int n = 200000;
  {
    Pilot noisy(0.15, 0);
    const PilotCommand fresh{Vec3(0.3, -0.2, 0.1), true};
    long changed = 0;
    for (int i = 0; i < n; ++i) {
      const PilotCommand out = noisy.apply(fresh, rng);
      for (int a = 0; a < 3; ++a) changed += out.stick[a] != fresh.stick[a];
    }
    const double p = static_cast<double>(changed) / (3.0 * n), se = std::sqrt(0.15 * 0.85 / (3.0 * n));
    EXPECT_NEAR(p, 0.15, 4 * se);
  }
  {
    Pilot laggy(0, 0.8);
    PilotCommand prev;
    long repeated = 0;
    for (int i = 0; i < n; ++i) {
      const PilotCommand fresh{Vec3(i, 0, 0), false};  // a new command every step
      const PilotCommand out = laggy.apply(fresh, rng);
      if (i > 0) repeated += out.stick == prev.stick;
      prev = out;
    }
    const double p = static_cast<double>(repeated) / (n - 1), se = std::sqrt(0.8 * 0.2 / n);
    EXPECT_NEAR(p, 0.8, 4 * se);
  }
}

Settings short_run(const std::vector<std::string>& more) {
  Config c;
  for (const char* s : {"task.objects=1", "run.time_limit=5", "render.enabled=false"}) c.set(s);
  for (const auto& s : more) c.set(s);
  return experiment_settings("grasp", c);
}

// Every profile: same seed, same trial; its keys take the profile's values unless given.
TEST(Operator, EveryProfileIsDeterministic) {
  for (const std::string& name : operator_profile_names()) {
    std::string csv[2];
    for (std::string& out : csv) {
      Settings s = short_run({"operator.profile=\"" + name + "\"", "mode=\"modulation\""});
      const auto g = grasp_setup(s, false);
      for (const auto& [key, value] : operator_profile(name)) {
        EXPECT_EQ(std::get<double>(*s.get(key)), value) << name << " " << key;
        EXPECT_NE(s.origin(key).find(name), std::string::npos) << s.origin(key);
      }
      GraspTrial t(*g, s, 4);
      t.run(1, 4);
      out = t.rec.csv(false);
    }
    EXPECT_GT(std::count(csv[0].begin(), csv[0].end(), '\n'), 200) << name;
    EXPECT_EQ(csv[0], csv[1]) << name;
  }
  Settings s = short_run({"operator.profile=\"novice\"", "operator.tau=0.5"});
  grasp_setup(s, false);
  EXPECT_EQ(std::get<double>(*s.get("operator.tau")), 0.5);  // given wins over the profile
  EXPECT_EQ(std::get<double>(*s.get("operator.rho_0")), 0.8);
}

// The grasp scene without obstacles 2 to 4, written next to a copy of the scene files.
std::string one_obstacle_scene() {
  const fs::path dir = fs::temp_directory_path() / "sabench_one_obstacle";
  fs::create_directories(dir);
  const fs::path src = fs::path(SABENCH_TEST_DATA_DIR) / ".." / ".." / "scenes";
  for (const auto& e : fs::directory_iterator(src))
    fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
  std::ifstream in(src / "grasp.xml");
  std::stringstream text;
  for (std::string line; std::getline(in, line);)
    if (!std::regex_search(line, std::regex("name=\"obstacle_[234]\""))) text << line << "\n";
  std::ofstream(dir / "one_obstacle.xml") << text.str();
  return (dir / "one_obstacle.xml").string();
}

// m_A: positive where the assistance keeps the tool off the obstacle (the cost form in input
// modulation, the rows in the constraint mode), 0 in direct control, measured the same way; the
// capture radius R_c is what blending and hindsight pull the tool towards the object, 0 in direct
// control, and they keep no margin (m_A = 0).
TEST(Operator, AssistanceMeasuredFromTheRobot) {
  const std::string scene = one_obstacle_scene();
  const auto probe = [&](const std::string& mode, const std::vector<std::string>& more) {
    std::vector<std::string> sets{"scene=\"" + scene + "\"", "mode=\"" + mode + "\"", "solver.backend=\"slsqp\""};
    sets.insert(sets.end(), more.begin(), more.end());
    Settings s = short_run(sets);
    const auto g = grasp_setup(s);
    std::printf("[ %-10s ] m_A %.1f mm, R_c %.1f mm\n", mode.c_str(), 1e3 * g->probe.measure.margin,
                1e3 * g->probe.measure.capture);
    return g->probe.measure;
  };
  const AssistanceMeasure direct = probe("direct", {});
  EXPECT_EQ(direct.margin, 0.0);
  EXPECT_LT(direct.capture, 0.002);
  const AssistanceMeasure mod = probe("modulation", {});
  EXPECT_GT(mod.margin, 0.005);
  const AssistanceMeasure con = probe("constraint", {});
  EXPECT_GT(con.margin, 0.008);  // d_safe 1 cm, kept as a constraint
  const AssistanceMeasure blend = probe("blending", {"blending.arbitration=\"aggressive\""});
  EXPECT_GT(blend.capture, 0.01);
  // The goal-directed methods pull towards the object and keep no margin: the operator keeps its own.
  EXPECT_EQ(blend.margin, 0.0);
  const AssistanceMeasure hind = probe("hindsight", {});
  EXPECT_EQ(hind.margin, 0.0);
  EXPECT_GT(hind.capture, 0.01);
}

// A quiet operator (no perception or motor noise, no dead zone) whose stick is its velocity / v_max.
OperatorParams quiet_params() {
  OperatorParams p;
  p.sigma_lateral = p.sigma_depth = 0.01;  // sigma_perc = 1 cm whatever the direction
  p.sigma_look = p.sigma_motor = p.sigma_tremor = p.dead_zone = 0;
  p.k_margin = 2.0;
  return p;
}

// Protective stop: on a collision the operator stops at once (what it had sent goes with the
// stop), stays still while the robot holds, then backs away along the contact's normal until it
// is outside its margin, and goes on with the phase it was in; the margin's gain rises.
TEST(Operator, ProtectiveStopHoldsThenBacksAwayAlongTheNormal) {
  ModelFixture f;
  OperatorParams p = quiet_params();
  p.eta_margin = 0.5;
  p.margin_gain_max = 2;
  OperatorModel m(p, f.scene, {0}, 0.02, 1, AssistanceMeasure{}, Vec3(-1, 0, 0), 0, {}, false);
  f.view.tcp = f.view.objects[0] + Vec3(0, -0.2, 0.2);
  f.view.clearance = 0.2;
  const auto look = [&](bool collision, bool stopped, double clearance) {
    f.view.t += 0.02;
    f.view.collision = collision;
    f.view.stopped = stopped;
    f.view.clearance = clearance;
    f.view.contact_n = Vec3(0, -1, 0);
    f.view.clearance_n = Vec3(0, -1, 0);
    return m.step(f.view);
  };
  for (int i = 0; i < 30; ++i) look(false, false, 0.2);
  EXPECT_EQ(m.phase(), OperatorModel::Phase::Approach);
  EXPECT_GT(look(false, false, 0.2).stick.norm(), 0.1);  // going over to the object
  OperatorCommand c = look(true, true, 0.0);
  EXPECT_EQ(m.phase(), OperatorModel::Phase::Stopped);
  EXPECT_EQ(m.stops(), 1);
  EXPECT_DOUBLE_EQ(m.margin_gain(), 1.5);
  EXPECT_DOUBLE_EQ(c.stick.norm(), 0.0);  // the delay line went with the stop
  for (int i = 0; i < 20; ++i) EXPECT_DOUBLE_EQ(look(false, true, 0.0).stick.norm(), 0.0);
  // The robot goes again: after its reaction the operator backs away along n, only along n.
  const int lag = static_cast<int>(std::lround(p.delay / 0.02));
  for (int i = 0; i < lag; ++i) EXPECT_DOUBLE_EQ(look(false, false, 0.0).stick.norm(), 0.0) << i;
  c = look(false, false, 0.0);
  EXPECT_LT(c.stick.y(), -0.05);
  EXPECT_NEAR(c.stick.x(), 0.0, 1e-12);
  EXPECT_NEAR(c.stick.z(), 0.0, 1e-12);
  EXPECT_EQ(m.phase(), OperatorModel::Phase::Stopped);
  // Outside its margin (1.5 x 2 x 1 cm), it goes on with the approach.
  look(false, false, 0.04);
  EXPECT_EQ(m.phase(), OperatorModel::Phase::Approach);
}

// The route: with a solid under the straight path taller than the tool, it climbs first (no
// lateral motion), then goes over; with nothing in the way it goes straight.
TEST(Operator, RouteClimbsOverTheTallestSolidUnderThePath) {
  ModelFixture f;
  OperatorParams p = quiet_params();
  p.delay = 0;  // the decision is the command
  const Vec3 obj = f.view.objects[0];
  const Vec3 start = obj + Vec3(0, -0.3, 0.10);
  OperatorRoute route;
  route.side = 0.08;
  route.depth = 0.03;
  route.solids.push_back({Eigen::Vector2d(obj.x(), obj.y() - 0.15), 0.02, obj.z() + 0.2});
  const auto first = [&](const OperatorRoute& r, const Vec3& tcp) {
    OperatorModel m(p, f.scene, {0}, 0.02, 1, AssistanceMeasure{}, Vec3(-1, 0, 0), 0, r, false);
    f.view.tcp = tcp;
    f.view.clearance = 1.0;
    return m.step(f.view);
  };
  // Objects are solids too: keep the others out of the way for this check.
  f.target_only();
  const OperatorCommand straight = first({}, start);
  EXPECT_GT(straight.stick.y(), 0.5);
  const OperatorCommand climb = first(route, start);
  EXPECT_NEAR(climb.stick.x(), 0.0, 1e-12);
  EXPECT_NEAR(climb.stick.y(), 0.0, 1e-12);
  EXPECT_GT(climb.stick.z(), 0.5);
  // Above the pass height (solid top + margin + the fingertips' depth, each perceived): over,
  // less steeply down than straight to the goal.
  const Vec3 high(start.x(), start.y(), obj.z() + 0.2 + 2 * 0.01 + 0.03 + 0.05);
  const OperatorCommand over = first(route, high), down = first({}, high);
  EXPECT_GT(over.stick.y(), 0.5);
  EXPECT_GT(over.stick.z(), down.stick.z() + 0.1);
}

// The margin rule: towards the nearest solid no faster than it can stop within c - m_req after
// its reaction (delay + latency + a cycle); inside its margin it backs away; m_req = (1 - rho)
// gamma k sigma: told that nothing assists, rho = 0 and it keeps all of k sigma; relying on an
// assistance that was seen to keep the tool clear (m_A > 0) it keeps less, on one that keeps none
// (m_A = 0: blending, hindsight) all of it, however much it relies on it.
TEST(Operator, MarginRuleBoundsTheSpeedTowardsASolid) {
  ModelFixture f;
  OperatorParams p = quiet_params();
  const double dt = 0.02, react = p.delay + p.latency + dt;
  const Vec3 obj = f.view.objects[0];
  f.target_only();
  f.view.tcp = obj + Vec3(0, -0.3, 0.14);  // level with the approach point, 30 cm away
  f.view.clearance_n = Vec3(0, -1, 0);     // a solid ahead, on the way
  const auto velocity = [&](double clearance, bool told, double rho_0, double m_A = 0.01) {
    OperatorParams q = p;
    q.rho_0 = rho_0;
    OperatorModel m(q, f.scene, {0}, dt, 1, AssistanceMeasure{m_A, 0}, Vec3(-1, 0, 0), 0, {}, told);
    f.view.clearance = clearance;
    OperatorCommand c;
    for (int i = 0; i < 40; ++i) c = m.step(f.view);  // past the delay line
    return std::pair{Vec3(c.stick * p.v_max), m.margin()};
  };
  const auto [v_free, m_free] = velocity(0.3, false, 0.5);
  EXPECT_DOUBLE_EQ(m_free, 2 * 0.01);         // told none: rho = 0, whatever rho_0 says
  EXPECT_NEAR(v_free.norm(), p.v_max, 1e-9);  // far from it: full speed
  for (double room : {0.002, 0.01, 0.03}) {
    const auto [v, m] = velocity(0.02 + room, false, 0.0);
    EXPECT_NEAR(v.y(), std::min(room / react, 2 * room / p.tau), 1e-9) << room;
  }
  const auto [v_in, m_in] = velocity(0.01, false, 0.0);  // inside its margin: away
  EXPECT_LT(v_in.y(), 0.0);
  const auto [v_rel, m_rel] = velocity(0.02, true, 0.5);  // relying half: half the margin
  EXPECT_DOUBLE_EQ(m_rel, 0.5 * 2 * 0.01);
  EXPECT_NEAR(v_rel.y(), 0.01 / react, 1e-9);
  const auto [v_goal, m_goal] = velocity(0.03, true, 0.5, 0.0);  // relying on one that keeps no margin
  EXPECT_DOUBLE_EQ(m_goal, 2 * 0.01);
  EXPECT_NEAR(v_goal.y(), 0.01 / react, 1e-9);
}

// Over the target (within the gripper's side reach of the point above it) the grasp brings the
// fingers near its neighbours, so inside its margin the operator does not back off; but it closes
// on a solid no faster than it could stop within the clearance it perceives (at most tol_grasp):
// on one it sees touching, not at all (issue 21: the noisy pilot's contacts beside obstacle_1
// came from closing at tol_grasp / reaction with zero perceived clearance). Held off from the
// point above the object for stall_time, it re-aims away from the solid, by tol_grasp.
// Held on the way up after putting an askew grasp down (blending's policy pulling the tool back to
// the grasp pose with alpha 0.5 against the operator's Fitts-slowed rise), the operator pushes the
// stick fully after stall_time. Without it the two cancel and the trial runs out its time (the
// expert, seed 9: 85 s at z 0.744 from t = 35 s).
TEST(Operator, HeldOnTheWayUpItPushesTheStick) {
  Config c;
  for (const char* set : {"mode=\"blending\"", "blending.arbitration=\"margin\"", "operator.profile=\"expert\"",
                          "task.objects=3", "render.enabled=false"})
    c.set(set);
  Settings s = experiment_settings("grasp", c);
  const auto g = grasp_setup(s);
  GraspTrial t(*g, s, 9);
  const TrialResult r = t.run(1, 9);
  EXPECT_TRUE(r.completed);
  EXPECT_LT(r.completion_time, 60.0);
}

TEST(Operator, OverTheTargetItNeverClosesOnASolidItSeesTouching) {
  ModelFixture f;
  OperatorParams p = quiet_params();  // margin 2 cm, perceived clearance exact
  const double dt = 0.02, react = p.delay + p.latency + dt;
  f.target_only();
  OperatorRoute route;
  route.side = 0.08;
  const Vec3 n = Vec3(0, 0.6, 0.8);  // a neighbour's top edge below and beside the open fingers
  const auto run = [&](double clearance, int cycles) {
    OperatorModel m(p, f.scene, {0}, dt, 1, AssistanceMeasure{}, Vec3(-1, 0, 0), 0, route, false);
    // 5 cm above the point above the object, so that it stays in the approach.
    f.view.tcp = f.view.objects[0] + m.object_bias(0) + Vec3(0, 0, p.approach_height + 0.05);
    f.view.clearance = clearance;
    f.view.clearance_n = n;
    f.view.t = 0;
    OperatorCommand c;
    for (int i = 0; i < cycles; ++i, f.view.t += dt) c = m.step(f.view);  // past the delay line
    EXPECT_EQ(m.phase(), OperatorModel::Phase::Approach);
    return std::pair{Vec3(c.stick * p.v_max), m.object_bias(0)};
  };
  for (double c : {0.0, 0.004, 0.03}) {  // touching, inside its margin, outside it
    const Vec3 v = run(c, 40).first;
    EXPECT_NEAR(v.dot(n), -std::min(c, p.tol_grasp) / react, 1e-9) << c;
  }
  // Seen touching and held off: after stall_time its aim moves away from the solid (n's
  // horizontal part), by tol_grasp.
  const Vec3 b0 = run(0.0, 10).second, b1 = run(0.0, static_cast<int>((p.stall_time + 0.5) / dt)).second;
  EXPECT_NEAR((b1 - b0).y(), p.tol_grasp, 1e-9);
  EXPECT_NEAR((b1 - b0).x(), 0.0, 1e-9);
}

// The first seed whose perception bias puts the operator's aim at object 0 more than `off` off its
// axis (horizontally), for p, dt and the view axis w.
std::uint64_t seed_aim_off(const ModelFixture& f, const OperatorParams& p, double dt, const Vec3& w, double off) {
  std::uint64_t seed = 1;
  while (
      OperatorModel(p, f.scene, {0}, dt, seed, AssistanceMeasure{}, w, 0, {}, false).object_bias(0).head<2>().norm() <
      off)
    ++seed;
  return seed;
}

// Down beside the object with the open fingers, the operator sees how it sits between them
// (judged against the fingers: no depth bias) and closes only within tol_askew of the gripper's
// axis: a depth bias that puts its aim beyond it is corrected by what it saw before it closes.
// Fails on a model that closes wherever its biased aim brought the fingers.
TEST(Operator, DownBesideTheObjectItClosesOnlyNearTheAxis) {
  ModelFixture f;
  OperatorParams p = quiet_params();
  p.delay = 0;
  p.sigma_lateral = 0;
  p.sigma_depth = 0.03;
  const double dt = 0.02;
  const Vec3 w(-1, 0, -1);
  f.target_only();
  const std::uint64_t seed = seed_aim_off(f, p, dt, w, 1.5 * p.tol_askew);
  OperatorModel m(p, f.scene, {0}, dt, seed, AssistanceMeasure{}, w, 0, {}, false);
  const Vec3 bias = m.object_bias(0);
  f.view.tcp = f.view.objects[0] + bias + Vec3(0, 0, p.approach_height);
  int n = 0;
  while (m.phase() != OperatorModel::Phase::Close && n++ < 3000) {
    f.view.t += dt;
    f.view.tcp += m.step(f.view).stick * p.v_max * dt;
  }
  ASSERT_EQ(m.phase(), OperatorModel::Phase::Close);
  EXPECT_LE((f.view.objects[0] - f.view.tcp).head<2>().norm(), p.tol_askew);
  // Its aim corrected by what it saw (no look noise here: exactly), the depth left as it was.
  EXPECT_LT(m.object_bias(0).head<2>().norm(), 1e-9);
  EXPECT_NEAR(m.object_bias(0).z(), bias.z(), 1e-12);
}

// Down at the grasp's height and held off the object's centre for stall_time (a solid it sees
// touching on the side of its goal), the operator closes where it is when it sees the object
// between the fingers within tol_askew, the offset it accepts of a held object; farther off it
// re-aims from above. Fails on a model that always re-aims (it fought its own centring for 80 s
// beside obstacle_1).
TEST(Operator, HeldOffBesideTheObjectItClosesWithinTheAskewTolerance) {
  ModelFixture f;
  OperatorParams p = quiet_params();
  p.delay = 0;
  p.sigma_lateral = p.sigma_depth = 0;
  const double dt = 0.02;
  f.target_only();
  const Vec3 obj = f.view.objects[0];
  OperatorRoute route;
  route.side = 0.08;
  using Ph = OperatorModel::Phase;
  const auto phase_after = [&](double offset) {
    OperatorModel m(p, f.scene, {0}, dt, 1, AssistanceMeasure{}, Vec3(-1, 0, 0), 0, route, false);
    f.view.tcp = obj + Vec3(0, 0, p.approach_height);
    f.view.clearance = 1.0;
    f.view.t = 0;
    for (int i = 0; i < 50 && m.phase() != Ph::Descend; ++i, f.view.t += dt) m.step(f.view);
    EXPECT_EQ(m.phase(), Ph::Descend);
    // Held (the robot does not move) at the grasp's height, offset in +x, a solid seen touching
    // on the -x side.
    f.view.tcp = obj + Vec3(offset, 0, p.grasp_offset);
    f.view.clearance = 0;
    f.view.clearance_n = Vec3::UnitX();
    for (int i = 0; i < static_cast<int>((p.stall_time + 0.5) / dt) && m.phase() == Ph::Descend; ++i, f.view.t += dt)
      m.step(f.view);
    return m.phase();
  };
  EXPECT_EQ(phase_after(0.75 * p.tol_askew), Ph::Close);
  EXPECT_EQ(phase_after(1.5 * p.tol_askew), Ph::Approach);
}

// A grasp seen askew after lifting (the held object's offset from the gripper's axis beyond
// tol_askew, judged against the fingers: no depth bias; here the closing fingers pushed it off the
// axis): the operator puts it down where it closed, still holding it, opens, rises straight up and
// grasps again, its aim corrected by the offset it saw, so that the second grasp is on the
// object's axis and carried. The robot follows the commands exactly here (no delay, no noise, no
// dead zone); the object is held rigidly.
TEST(Operator, AskewGraspIsPutDownAndGraspedAgainWithTheAimCorrected) {
  ModelFixture f;
  OperatorParams p = quiet_params();
  p.delay = 0;
  p.sigma_lateral = 0;
  p.sigma_depth = 0.03;  // a depth bias large enough to miss the axis by more than tol_grasp
  const double dt = 0.02;
  const Vec3 w(-1, 0, -1);
  f.target_only();
  const std::uint64_t seed = seed_aim_off(f, p, dt, w, 1.5 * p.tol_grasp);
  OperatorModel m(p, f.scene, {0}, dt, seed, AssistanceMeasure{}, w, 0, {}, false);
  const Vec3 bias = m.object_bias(0), obj0 = f.view.objects[0];
  f.view.tcp = obj0 + bias + Vec3(0, 0, p.approach_height);
  Vec3 hold = Vec3::Zero();  // the object's offset from the tcp while held
  bool held = false, pushed = false;
  using Ph = OperatorModel::Phase;
  const auto cycle = [&]() {
    f.view.t += dt;
    const Ph before = m.phase();
    OperatorCommand c = m.step(f.view);
    f.view.tcp += c.stick * p.v_max * dt;
    if (c.grip && !held && before == Ph::Close) {
      held = true;
      hold = f.view.objects[0] - f.view.tcp;
    }
    if (!c.grip) held = false;
    if (held) f.view.objects[0] = f.view.tcp + hold;
    if (m.phase() == Ph::Close && !pushed) {  // the first closing pushes the object sideways
      pushed = true;
      f.view.objects[0] += Vec3(0, 1.5 * p.tol_askew, 0);
    }
    return c;
  };
  int n = 0;
  // Cycles while the model is in phase ph (a lambda: cppcheck takes the loop after an ASSERT on
  // the same phase for one whose condition is always true).
  const auto run_while = [&](Ph ph, int limit) {
    while (m.phase() == ph && n++ < limit) cycle();
  };
  while (m.phase() != Ph::Lift && n++ < 1000) cycle();
  ASSERT_EQ(m.phase(), Ph::Lift);
  const double z_closed = f.view.tcp.z();
  run_while(Ph::Lift, 2000);
  // Seen askew: down again, still holding.
  ASSERT_EQ(m.phase(), Ph::Descend);
  EXPECT_EQ(m.askew(), 1);
  EXPECT_GT(hold.head<2>().norm(), p.tol_askew);
  EXPECT_TRUE(cycle().grip);
  run_while(Ph::Descend, 3000);
  ASSERT_EQ(m.phase(), Ph::Release);
  EXPECT_NEAR(f.view.tcp.z(), z_closed, p.tol_grasp);  // put down where it closed
  EXPECT_FALSE(cycle().grip);
  run_while(Ph::Release, 4000);
  ASSERT_EQ(m.phase(), Ph::Approach);
  // Its aim corrected by what it saw (no look noise here: exactly), and up first, straight.
  EXPECT_LT(m.object_bias(0).head<2>().norm(), 1e-9);
  EXPECT_NEAR(m.object_bias(0).z(), bias.z(), 1e-12);
  const OperatorCommand up = cycle();
  EXPECT_NEAR(up.stick.head<2>().norm(), 0.0, 1e-12);
  EXPECT_GT(up.stick.z(), 0.1);
  // The second grasp is on the axis and carried.
  while (m.phase() != Ph::Carry && n++ < 8000) cycle();
  ASSERT_EQ(m.phase(), Ph::Carry);
  EXPECT_EQ(m.askew(), 1);
  EXPECT_LT(hold.head<2>().norm(), p.tol_grasp);
}

// Held within tol_askew: no put-down, carried as it is.
TEST(Operator, GraspWithinTheAskewToleranceIsCarried) {
  ModelFixture f;
  OperatorParams p = quiet_params();
  p.delay = 0;
  p.sigma_lateral = p.sigma_depth = 0;
  const double dt = 0.02;
  f.target_only();
  OperatorModel m(p, f.scene, {0}, dt, 1, AssistanceMeasure{}, Vec3(-1, 0, 0), 0, {}, false);
  f.view.tcp = f.view.objects[0] + Vec3(0, 0, p.approach_height);
  const Vec3 hold(0, 0.8 * p.tol_askew, -p.grasp_offset);  // held this far off the axis
  using Ph = OperatorModel::Phase;
  const auto cycle = [&]() {
    f.view.t += dt;
    f.view.tcp += m.step(f.view).stick * p.v_max * dt;
    if (m.phase() == Ph::Lift) f.view.objects[0] = f.view.tcp + hold;  // held, off its axis
  };
  int n = 0;
  // Cycles while the model is in phase ph (a lambda: cppcheck takes the loop after an ASSERT on
  // the same phase for one whose condition is always true).
  const auto run_while = [&](Ph ph, int limit) {
    while (m.phase() == ph && n++ < limit) cycle();
  };
  while (m.phase() != Ph::Lift && n++ < 1000) cycle();
  ASSERT_EQ(m.phase(), Ph::Lift);
  run_while(Ph::Lift, 2000);
  EXPECT_EQ(m.phase(), Ph::Carry);
  EXPECT_EQ(m.askew(), 0);
}

// Direct control, every profile, a few short trials: all complete, the robot
// stops at a collision (a stop for every trial with collisions, never more stops than onsets), and
// no phase of a trial lasts more than 3 times its median over the trials (no stall). Issue 21 also
// asks for at most 0.5 obstacle contacts a trial: the noisy profile is above it (docs/grasping.md
// "The careful operator"), so the contacts are printed here, not asserted.
// Issue 21's properties of the operator on its own, over the benchmark's trials (10 of 3 objects,
// as bench/grasp_profiles.toml and REPORT's "The simulated operator on its own"). Fewer objects
// are not the same test: a phase's time is summed over a trial's objects, so one slow descent of
// two weighs more (the novice, seed 3: 3.39x with 2 objects, 2.67x with 3).
TEST(Operator, CompletesInDirectControlAndStopsAtCollisions) {
  const int trials = 10;
  for (const std::string& profile : operator_profile_names()) {
    Config c;
    for (const std::string& set :
         {std::string("mode=\"direct\""), std::string("task.objects=3"), std::string("run.time_limit=120"),
          std::string("render.enabled=false"), "operator.profile=\"" + profile + "\""})
      c.set(set);
    Settings s = experiment_settings("grasp", c);
    const auto g = grasp_setup(s);
    int completed = 0, obstacles = 0;
    std::vector<nlohmann::json> ops;
    for (int i = 0; i < trials; ++i) {
      const std::uint64_t seed = static_cast<std::uint64_t>(i) + 1;
      GraspTrial t(*g, s, seed);
      const TrialResult r = t.run(i + 1, seed);
      completed += r.completed;
      obstacles += r.tally.onsets[kObstacle];
      EXPECT_EQ(r.tally.stops <= r.tally.collisions(), true) << profile;
      EXPECT_EQ(r.tally.stops > 0, r.tally.collisions() > 0) << profile << " trial " << i + 1;
      ops.push_back(r.operation);
    }
    EXPECT_GE(completed, 9) << profile;  // at least 9 of 10
    EXPECT_LE(obstacles, 5) << profile;  // at most 0.5 obstacle contacts a trial
    // No stall (issue 21): no trial spends more than 3 times the trials' median in any phase.
    const nlohmann::json stall = grasp_phase_stall(ops);
    EXPECT_LE(stall["ratio"].get<double>(), 3.0) << profile << ": " << stall["phase"].get<std::string>();
    std::printf("%s: %d/%d completed, %.2f obstacle contacts a trial, longest phase %.2fx its median (%s)\n",
                profile.c_str(), completed, trials, static_cast<double>(obstacles) / trials,
                stall["ratio"].get<double>(), stall["phase"].get<std::string>().c_str());
  }
}

// Issue 21 item 4: the rotated scene's bars lie along the home yaw's closing direction, longer
// than the open fingers' gap. With the yaw stick (operator.controls = "translation_yaw") the
// operator in direct control turns the gripper to each bar's grasp yaw (a Fitts task within
// tol_yaw) and the grasp holds; with translation only, as in the paper, the fingers come down on
// the first bar and it never gets to close: the scene needs the yaw.
Settings rotated_settings(const std::string& controls, int objects, double time_limit) {
  Config c;
  for (const std::string& set :
       {std::string("mode=\"direct\""), std::string("scene=\"grasp_rotated\""),
        "task.objects=" + std::to_string(objects), "run.time_limit=" + std::to_string(time_limit),
        std::string("render.enabled=false"), "operator.controls=\"" + controls + "\""})
    c.set(set);
  return experiment_settings("grasp", c);
}

TEST(Operator, YawControlAlignsAndTheGraspHoldsOnTheRotatedScene) {
  Settings s = rotated_settings("translation_yaw", 3, 80);
  const auto g = grasp_setup(s);
  GraspTrial t(*g, s, 1);
  const TrialResult r = t.run(1, 1);
  EXPECT_TRUE(r.completed) << r.stop_reason;
  EXPECT_EQ(r.tally.objects_placed, 3);
  EXPECT_EQ(r.tally.grasp_failures, 0);
  // At every cycle it closes on a bar, the commanded yaw (direct control: the orientation goal is
  // the operator's) is within tol_yaw of the bar's grasp yaw, a quarter turn from home.
  ModelPtr m = scene_load("grasp_rotated");
  const GraspScene sc = grasp_scene_make(m.get());
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get(), "home");
  const std::vector<double> phase = t.rec.column("phase"), target = t.rec.column("target"),
                            yaw = t.rec.column("yaw_goal_rad");
  const double yaw_home = t.env.yaw_home();
  int bar_closes = 0;
  for (std::size_t i = 0; i < phase.size(); ++i) {
    if (phase[i] != static_cast<int>(OperatorModel::Phase::Close) || target[i] < 0) continue;
    const int k = static_cast<int>(target[i]);
    if (sc.objects[k].cylinder) continue;
    ++bar_closes;
    EXPECT_LT(grasp_misalignment(sc.objects[k], object_rot(sc, d.get(), k), yaw[i]), g->p.op.tol_yaw)
        << sc.objects[k].name << " at cycle " << i;
    EXPECT_GT(std::abs(std::remainder(yaw[i] - yaw_home, 2 * M_PI)), 1.2) << sc.objects[k].name;
  }
  EXPECT_GT(bar_closes, 0);
}

TEST(Operator, TheHomeYawGraspFailsOnTheRotatedScene) {
  Settings s = rotated_settings("translation", 1, 30);  // red_1, a bar
  const auto g = grasp_setup(s);
  GraspTrial t(*g, s, 1);
  const TrialResult r = t.run(1, 1);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.tally.objects_placed, 0);
  // It never turned the gripper: no yaw rate in any command it sent (the orientation goal is then
  // home, rate-limited from the wrist's pose, which the fingers pressing on the bar twist).
  for (const LogRow& c : t.op.commands()) ASSERT_EQ(c.wz, 0.0);
}

}  // namespace
}  // namespace sa

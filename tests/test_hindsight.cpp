// Hindsight optimisation (arbiter/hindsight.cpp), its cost-to-go (grasp/cost_to_go.hpp) and the
// MaxEnt goal predictor (grasp/goal_predictor.hpp): the policy against finite differences of the
// value, the predictor's update from the operator's motion (cap, margin, following a turn), the
// arbiter's sum, spraying refused, and a whole grasping trial.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "grasp/cost_to_go.hpp"
#include "grasp/goal_predictor.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

// The translation policy is minus the gradient of V at the state after the action over the robot's
// multiplier 40 (central differences), beyond 2 cm; within, scaled by d / 2 cm. V is C1 at the switch.
TEST(CostToGo, PolicyIsMinusTheGradientOfTheValue) {
  const CostToGoParams p;
  const Vec3 goal(0.5, 0.1, 0.8);
  for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(0.3, -0.4, 0.5).normalized()}) {
    for (double d : {0.01, 0.05, 0.0699, 0.0701, 0.2, 0.6}) {
      const Vec3 x = goal + d * dir;
      Vec3 fd;
      const double h = 1e-7;
      for (int i = 0; i < 3; ++i) {
        Vec3 e = Vec3::Zero();
        e[i] = h;
        fd[i] = (ctg_value_trans(p, (x + e - goal).norm()) - ctg_value_trans(p, (x - e - goal).norm())) / (2 * h);
      }
      const double scale = d < p.trans_near ? d / p.trans_near : 1.0;
      EXPECT_TRUE(ctg_policy_trans(p, x - goal).isApprox(-scale * fd / p.robot_trans, 1e-5)) << d;
    }
  }
  // C1 at the switch; far away its slope is w + c = 2.45, the policy 2.45 / 40 m/s.
  const double s = p.trans_switch;
  EXPECT_NEAR(ctg_value_trans(p, s - 1e-9), ctg_value_trans(p, s + 1e-9), 1e-8);
  EXPECT_NEAR(ctg_policy_trans(p, Vec3(1, 0, 0)).norm(), 2.45 / 40, 1e-12);
  // Moving towards a goal costs less than moving away: Q - V smaller.
  EXPECT_LT(ctg_advantage(p, 0.3, 0.29, 0, 0), ctg_advantage(p, 0.3, 0.31, 0, 0));
  // The rotation policy turns towards the goal orientation.
  const Mat3 R_goal = Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 w = ctg_policy_rot(p, Mat3::Identity(), R_goal);
  EXPECT_GT(w.z(), 0);
  EXPECT_NEAR(w.norm(), p.rot_multiplier * (p.rot_linear + p.rot_constant) / p.robot_rot, 1e-12);
}

// Three objects; the operator moves at 0.2 m/s towards A for 1 s, then turns to B. The
// distribution sums to 1, stays at or below the cap 0.99, A's margin exceeds 0.4 within 1 s, and
// after the turn B becomes the prediction within 1 s. The closest rule says what is nearest.
TEST(GoalPredictor, MaxEntFollowsTheOperatorsMotion) {
  OperatorView v;
  v.objects = {Vec3(0.6, 0.3, 0.72), Vec3(0.6, -0.3, 0.72), Vec3(0.3, 0.0, 0.72)};
  v.placed = {0, 0, 0};
  const CostToGoParams c;
  GoalPredictor pr("maxent", 0.99);
  const double dt = 0.02;
  Vec3 phi(0.45, 0, 1.0);
  const auto step = [&](int to) {
    const Vec3 vel = 0.2 * (v.objects[to] + Vec3(0, 0, 0.14) - phi).normalized();
    double adv[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3 t = v.objects[k] + Vec3(0, 0, 0.14);
      adv[k] = ctg_advantage(c, (phi - t).norm(), (phi + vel * c.apply_time - t).norm(), 0, 0);
    }
    const int top = pr.update(v, -1, phi, adv);
    phi += vel * dt;
    return top;
  };
  int first = -1;
  for (int i = 0; i < 50; ++i) {
    step(0);
    if (first < 0 && pr.predicted() == 0 && pr.confidence() > 0.4) first = i;
    double sum = 0;
    for (double q : pr.p()) {
      sum += q;
      EXPECT_LE(q, 0.99 + 1e-12);
    }
    EXPECT_NEAR(sum, 1.0, 1e-9);
  }
  EXPECT_GE(first, 0);
  EXPECT_EQ(pr.predicted(), 0);
  EXPECT_GT(pr.confidence(), 0.4);
  EXPECT_LT(pr.entropy(), std::log(3.0) - 0.3);
  int turned = -1;
  for (int i = 0; i < 50 && turned < 0; ++i)
    if (step(1) == 1) turned = i;
  EXPECT_GE(turned, 0);
  // Held: the held object, confidence 1; the closest rule: the nearest, margin 1 - d1/d2.
  EXPECT_EQ(pr.update(v, 2, phi, nullptr), 2);
  EXPECT_EQ(pr.confidence(), 1.0);
  GoalPredictor closest("closest", 0.99);
  const Vec3 at(0.35, 0, 0.8);
  EXPECT_EQ(closest.update(v, -1, at, nullptr), 2);
  EXPECT_NEAR(closest.confidence(), 1 - (v.objects[2] - at).norm() / (v.objects[0] - at).norm(), 1e-12);
}

// u_t = alpha_H (h_t - phi_t + sum_g p(g) step_g / sum_g p(g)); no goals: the operator's alone.
TEST(Hindsight, AddsTheProbabilityWeightedGoalPolicies) {
  auto arb = arbiter_make("hindsight", spray_settings({"modulation.alpha_H=0.9", "hindsight.orientation=\"policy\""}));
  ArbiterIn in;
  in.phi = Vec3(0.5, 0, 0.9);
  in.h = in.phi + Vec3(0.005, 0, 0);
  in.dt = 0.02;
  in.a.n_goals = 2;
  in.a.goals[0] = {Vec3(0, 0.001, 0), Vec3(0, 0, 0.2), 0.7};
  in.a.goals[1] = {Vec3(0, -0.001, -0.001), Vec3::Zero(), 0.3};
  ArbiterOut out;
  arb->control(in, out);
  const Vec3 assist = 0.7 * in.a.goals[0].step + 0.3 * in.a.goals[1].step;
  EXPECT_TRUE(out.u.isApprox(0.9 * (in.h - in.phi + assist)));
  EXPECT_TRUE(out.g_A.isApprox(0.9 * assist));
  EXPECT_NEAR(Eigen::AngleAxisd(out.R).angle(), 0.7 * 0.2 * 0.02, 1e-12);  // turned by sum p omega for dt
  // The default orientation: the predicted goal's (the task's policy rotation).
  in.a.has_rotation = true;
  in.a.R = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix();
  arbiter_make("hindsight", spray_settings({}))->control(in, out);
  EXPECT_TRUE(out.R.isApprox(in.a.R));
  in.a.n_goals = 0;
  arb->control(in, out);
  EXPECT_TRUE(out.u.isApprox(0.9 * (in.h - in.phi)));
  EXPECT_EQ(out.g_A.norm(), 0.0);
}

// Spraying has no discrete goals: the mode is refused before anything is written.
TEST(Hindsight, SprayingIsRefused) {
  const std::string out = (fs::temp_directory_path() / "sabench_hindsight_spray").string();
  fs::remove_all(out);
  Settings s = spray_settings({"mode=\"hindsight\"", "render.enabled=false"});
  try {
    experiment_run("spray", s, 1, out);
    ADD_FAILURE() << "spraying with hindsight ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no discrete candidate goals"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

// A whole grasping trial with hindsight optimisation: the object is placed, the assistance changes
// the command, no more obstacle and table contacts than direct control, and the prediction
// metrics are there.
TEST(Hindsight, GraspTrialCompletesAndAssists) {
  const TrialResult r[2] = {grasp_short_trial("direct"), grasp_short_trial("hindsight")};
  EXPECT_EQ(r[1].stop_reason, "completed");
  EXPECT_GT(r[1].activity["gA_nonzero_cycles_fraction"].get<double>(), 0.2);
  EXPECT_GT(r[1].activity["gA_norm_mean_when_nonzero_mm"].get<double>(), 0.1);
  EXPECT_GT(r[1].activity["prediction_maxent_entropy_mean_nats"].get<double>(), 0.0);
  EXPECT_GT(r[1].activity["prediction_maxent_correct_cycles_fraction"].get<double>(), 0.5);
  EXPECT_LE(r[1].tally.onsets[kTable] + r[1].tally.onsets[kObstacle],
            r[0].tally.onsets[kTable] + r[0].tally.onsets[kObstacle]);
}

// With an object held there is no goal, and the policy gives no orientation: the yaw goal is the
// operator's commanded one (R_h: a translation-only operator's is the home yaw the trial starts
// at), so every carry ends there, within the arm's tracking (the recorded goal is a rate-limited
// step from the effector's yaw). A goal of the current yaw each cycle held nothing: the yaw drifted with the
// arm (1.1 rad over a carry); one latched at the grasp fought a yaw stick.
TEST(Hindsight, WhileCarryingTheYawGoalIsTheOperatorsCommand) {
  std::string csv;
  const TrialResult r = grasp_short_trial("hindsight", &csv);
  ASSERT_EQ(r.stop_reason, "completed");
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::istringstream h(line); std::getline(h, cell, ',');) head.push_back(cell);
  const auto col = [&](const char* name) { return std::find(head.begin(), head.end(), name) - head.begin(); };
  const auto held_c = col("held_obj"), yaw_c = col("yaw_goal_rad");
  ASSERT_LT(yaw_c, static_cast<long>(head.size()));
  double prev_held = -1, prev_yaw = NAN, home = NAN;
  std::vector<double> ends;  // the goal at the end of each carry
  int carried = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> v;
    for (std::istringstream l(line); std::getline(l, cell, ',');) v.push_back(cell);
    const double held = std::stod(v.at(static_cast<std::size_t>(held_c)));
    const double yaw = std::stod(v.at(static_cast<std::size_t>(yaw_c)));
    if (std::isnan(home)) home = yaw;                      // the first cycle: one step from the home yaw
    const bool carrying = held >= 0 && prev_held == held;  // the cycle it took hold is the last with a goal
    if (carrying) {
      ++carried;
      prev_yaw = yaw;
    } else if (!std::isnan(prev_yaw)) {
      ends.push_back(prev_yaw);
      prev_yaw = NAN;
    }
    prev_held = held;
  }
  EXPECT_GT(carried, 50);
  ASSERT_FALSE(ends.empty());
  for (double e : ends) EXPECT_NEAR(std::remainder(e - home, 2 * M_PI), 0.0, 0.05) << "a carry's end";
}

}  // namespace
}  // namespace sa

// Policy blending (arbiter/blending.cpp) and the two policies it blends with: the arbitration
// function, the spraying policy on a laid spot, the grasping policy at home, and a whole job of
// each experiment that completes and differs from direct control.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "grasp/goal_predictor.hpp"
#include "grasp/grasp_policy.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

Settings spray_with(const std::vector<std::string>& sets) { return spray_settings(sets); }

// The arbitration functions: margin (alpha_max 0.5 above c0 0.4, Javdani et al.'s threshold on
// p1 - p2), and D&S's ramps alpha(c) = alpha_max clamp((c - c0) / (c1 - c0), 0, 1): timid
// (0.5, 1, 0.5), aggressive (0, 0.5, 1). The blend is of commands of one kind: the operator's
// displacement h_t - phi_t and the policy's step.
TEST(Blending, ArbitrationIsTheFunctionOfItsVariantAndBlendsSteps) {
  struct Variant {
    const char* name;
    double c0, c1, alpha_max;
  };
  for (const Variant v :
       {Variant{"margin", 0.4, -1, 0.5}, Variant{"timid", 0.5, 1.0, 0.5}, Variant{"aggressive", 0.0, 0.5, 1.0}}) {
    auto arb = arbiter_make(
        "blending", spray_with({std::string("blending.arbitration=\"") + v.name + "\"", "modulation.alpha_H=0.8"}));
    for (double c : {0.0, 0.2, 0.39, 0.41, 0.5, 0.7, 0.9, 1.0}) {
      ArbiterIn in;
      in.phi = Vec3(0.3, 0, 0);
      in.h = in.phi + Vec3(0.004, 0, 0);
      in.a.has_point = true;
      in.a.p = Vec3(0, 0.5, 0);  // far: not what is blended
      in.a.has_step = true;
      in.a.step = Vec3(0, 0.003, 0);
      in.a.confidence = c;
      ArbiterOut out;
      arb->control(in, out);
      const double alpha =
          v.c1 < 0 ? (c > v.c0 ? v.alpha_max : 0.0) : v.alpha_max * std::clamp((c - v.c0) / (v.c1 - v.c0), 0.0, 1.0);
      EXPECT_NEAR(out.alpha, alpha, 1e-12) << v.name << " c " << c;
      const Vec3 step = (1 - alpha) * (in.h - in.phi) + alpha * in.a.step;
      EXPECT_TRUE(out.u.isApprox(0.8 * step)) << v.name << " c " << c << ": " << out.u.transpose();
      EXPECT_TRUE((out.u - out.g_A).isApprox(0.8 * (in.h - in.phi)));  // the operator's part is g_H
      EXPECT_LE(out.u.norm(), 0.8 * 0.004 + 1e-12);                    // no longer than the longer of the two commands
    }
  }
  // No prediction: direct control.
  auto arb = arbiter_make("blending", spray_with({"blending.arbitration=\"aggressive\""}));
  ArbiterIn in;
  in.h = Vec3(0.01, 0.02, 0);
  in.a.confidence = 1;
  ArbiterOut out;
  arb->control(in, out);
  EXPECT_EQ(out.alpha, 0.0);
  EXPECT_TRUE(out.u.isApprox(in.h));
  // The orientation goal is slerped by alpha: halfway at alpha 0.5 (the margin's alpha_max).
  ArbiterIn r;
  r.a.has_rotation = true;
  r.a.R = Eigen::AngleAxisd(0.6, Vec3::UnitZ()).toRotationMatrix();
  r.a.confidence = 1;
  arbiter_make("blending", spray_with({}))->control(r, out);
  EXPECT_NEAR(Eigen::AngleAxisd(out.R).angle(), 0.3, 1e-9);
  // Its keys are checked like any other.
  EXPECT_THROW(spray_with({"blending.alpha_max=1.5"}), InputError);
  EXPECT_THROW(arbiter_make("blending", spray_with({"blending.arbitration=\"timid\"", "blending.confidence_low=0.8",
                                                    "blending.confidence_high=0.4"})),
               InputError);
}

// The spraying policy beside a sprayed spot: the centroid of the under-covered part of the
// footprint around h_t lies farther from the spot than h_t; far from any material, no point.
TEST(Blending, SprayPolicyPointsAwayFromWhatIsSprayed) {
  SprayFixture s("blending");
  Cycle c;
  s.env->reset();
  s.env->perceive(c);
  c.x_t = c.cmd.x = s.x_t;
  c.in.tool = true;
  for (int k = 0; k < 20; ++k) s.env->step(c);  // the nozzle at home: one spot of material
  s.env->perceive(c);
  const Vec3 spot = c.phi;
  const Wall& w = s.env->wall();
  const Vec2 uv = wall_chart(w, spot);
  c.in.h = wall_point(w, uv.x() + 0.05, uv.y());
  Autonomy a;
  s.task->policy(c, kPolicyPoint, a);
  ASSERT_TRUE(a.has_point);
  EXPECT_GT((a.p - spot).norm(), (c.in.h - spot).norm() + 0.005) << a.p.transpose();
  EXPECT_LT((a.p - c.in.h).norm(), s.task->standoff.delta * std::tan(s.task->gaze_at.psi));
  EXPECT_GT(a.confidence, 0.0);
  EXPECT_LT(a.confidence, 1.0);
  c.in.h = wall_point(w, uv.x() + 0.25, uv.y());  // nothing sprayed within reach
  s.task->policy(c, kPolicyPoint, a);
  EXPECT_FALSE(a.has_point);
  s.task->policy(c, kPolicyRotation, a);  // spraying has no orientation goal, and nothing is searched
  EXPECT_FALSE(a.has_point || a.has_rotation);
}

// The grasping policy: from home, for the closest object, a step no faster than the operator
// (v_max dt); over the object, down to the task's grasp pose (the operator's: grasp_offset above
// the centre), never with the fingertips below the table; low beside a tall obstacle with the
// object behind it, straight up first.
TEST(Blending, GraspPolicyIsBoundedGoesToTheGraspPoseAndOverTheSolids) {
  GraspFixture g;
  Cycle c;
  g.env->reset();
  g.env->perceive(c);
  c.in.h = c.phi;
  GraspPolicyParams pp;  // the defaults: the operator's v_max 0.25 m/s, grasp_offset 6 mm
  GraspPolicy policy(*g.env, pp);
  GoalPredictor closest("closest", 0.99);
  policy.evaluate(c, 0.02);
  const int goal = closest.update(g.env->view(), g.env->held_object(), c.phi, nullptr);
  ASSERT_GE(goal, 0);
  Autonomy a;
  policy.command(c, goal, closest.p(), kPolicyPoint | kPolicyRotation, a);
  ASSERT_TRUE(a.has_step && a.has_rotation);
  EXPECT_LE(a.step.norm(), pp.v_max * 0.02 + 1e-12);
  EXPECT_GT(a.step.norm(), 0.5 * pp.v_max * 0.02);  // far: near full speed
  EXPECT_NEAR(a.R.col(2).z(), -1.0, 1e-9);          // gripper down
  const OperatorView& v = g.env->view();
  const Vec3 obj = v.objects[static_cast<std::size_t>(goal)];
  // Over it: straight down to the grasp pose, or to the table's floor for the fingertips if higher.
  c.phi = obj + Vec3(0.001, 0, 0.1);
  policy.evaluate(c, 0.02);
  policy.command(c, goal, closest.p(), kPolicyPoint, a);
  const Vec3 G = obj + Vec3(0, 0, pp.grasp_offset);
  EXPECT_NEAR(a.p.x(), G.x(), 1e-12);
  EXPECT_NEAR(a.p.y(), G.y(), 1e-12);
  EXPECT_GE(a.p.z(), G.z() - 1e-12);
  EXPECT_LT(a.p.z(), G.z() + 0.02);
  EXPECT_GT(a.p.z(), g.scene.table_z + pp.table_clearance);  // the fingertips above the table
  EXPECT_LT(a.step.z(), 0);
  // Low in front of obstacle_1 (top at 0.88 m) with the object straight behind it: up first.
  const int ob = mj_name2id(g.m.get(), mjOBJ_GEOM, "obstacle_1");
  const Vec3 o1 = Eigen::Map<const Vec3>(g.env->data()->geom_xpos + 3 * ob);
  const Vec3 beyond = o1 + 2.0 * (o1 - obj).cwiseProduct(Vec3(1, 1, 0));
  c.phi = Vec3(beyond.x(), beyond.y(), 0.80);
  policy.evaluate(c, 0.02);
  policy.command(c, goal, closest.p(), kPolicyPoint, a);
  EXPECT_NEAR(a.p.x(), c.phi.x(), 1e-12);
  EXPECT_NEAR(a.p.y(), c.phi.y(), 1e-12);
  EXPECT_GT(a.p.z(), 0.88 + pp.clearance);
  EXPECT_GT(a.step.z(), 0);
}

// A whole spraying job with aggressive blending: it completes, its policy acts, and the job
// differs from direct control with less overlap.
TEST(Blending, SprayJobCompletesActsAndDiffersFromDirect) {
  nlohmann::json m[2];
  const char* modes[2] = {"direct", "blending"};
  for (int i = 0; i < 2; ++i) {
    const std::string out = (fs::temp_directory_path() / (std::string("sabench_blend_spray_") + modes[i])).string();
    fs::remove_all(out);
    Settings s = spray_with(
        {std::string("mode=\"") + modes[i] + "\"", "blending.arbitration=\"aggressive\"", "render.enabled=false"});
    m[i] = experiment_run("spray", s, 1, out).metrics;
    fs::remove_all(out);
  }
  EXPECT_TRUE(m[1]["completed"].get<bool>());
  EXPECT_EQ(m[1]["solver"]["failures"].get<int>(), 0);
  EXPECT_GT(m[1]["activity"]["alpha_nonzero_cycles_fraction"].get<double>(), 0.5);
  EXPECT_GT(m[1]["activity"]["gA_norm_mean_mm"].get<double>(), 1.0);
  EXPECT_LT(m[1]["coverage"]["overlap_thickness"].get<double>(), m[0]["coverage"]["overlap_thickness"].get<double>());
  std::printf("[ spray ] overlap direct %.3f, blending %.3f; alpha > 0 in %.0f%% of cycles\n",
              m[0]["coverage"]["overlap_thickness"].get<double>(), m[1]["coverage"]["overlap_thickness"].get<double>(),
              100 * m[1]["activity"]["alpha_nonzero_cycles_fraction"].get<double>());
}

// A whole grasping trial with blending at its defaults (the MaxEnt predictor, the margin
// arbitration): the object is placed, the policy changes the position command, and the
// trajectory differs from direct control's.
TEST(Blending, GraspTrialCompletesActsAndDiffersFromDirect) {
  std::string csv[2];
  const TrialResult r[2] = {grasp_short_trial("direct", &csv[0]), grasp_short_trial("blending", &csv[1])};
  EXPECT_EQ(r[1].stop_reason, "completed");
  EXPECT_GT(r[1].activity["alpha_nonzero_cycles_fraction"].get<double>(), 0.2);
  EXPECT_GT(r[1].activity["prediction_maxent_correct_cycles_fraction"].get<double>(), 0.5);
  EXPECT_LE(r[1].tally.onsets[kTable] + r[1].tally.onsets[kObstacle],
            r[0].tally.onsets[kTable] + r[0].tally.onsets[kObstacle]);
  EXPECT_NE(csv[0], csv[1]);
}

}  // namespace
}  // namespace sa

#pragma once
// Reference problems shared by the tests of the problem and of the solver backends.
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "arbiter/arbiter.hpp"
#include "core/clearance_set.hpp"
#include "core/shape.hpp"
#include "core/sphere_model.hpp"
#include "grasp/grasp_experiment.hpp"
#include "harness/experiments.hpp"
#include "spray/spray_experiment.hpp"

namespace sa {

// The spraying experiment's checked settings for these --set strings, the spray scene's values resolved.
inline Settings spray_settings(const std::vector<std::string>& sets = {}) {
  Config c;
  for (const auto& s : sets) c.set(s);
  return experiment_settings("spray", c);
}
inline SolverParams solver_params(const std::vector<std::string>& sets = {}) {
  SprayParams p;
  spray_settings(sets).read([&](KeyVisitor& v) { spray_keys(v, p); });
  return p.common.solver;
}

// A spraying cycle at the home posture: the target p_t moved 4 cm sideways on the wall from where
// the nozzle looks, 12 history points around p_t (the avoid rows of the constraint mode).
struct SprayFixture {
  ModelPtr m = scene_load("spray");
  Arm arm = arm_make(m.get());
  int nozzle = scene_id(m.get(), mjOBJ_SITE, "nozzle");
  Vec7 x_t = arm_home(m.get(), arm);
  std::vector<Vec3> points;
  Settings settings;
  SprayParams p;
  std::unique_ptr<SprayEnv> env;
  std::unique_ptr<SprayTask> task;
  std::unique_ptr<Arbiter> arbiter;
  AvoidConstraint* avoid = nullptr;  // the task's avoid rows
  double x_t_cost = 0;

  explicit SprayFixture(const std::string& mode, const std::vector<std::string>& sets = {})
      : settings(spray_settings(sets)) {
    // r = 3 cm around a ring of 1 cm about a target 4 cm away: the aim can get there in one cycle.
    settings.resolve("task.avoid_radius", 0.03, "the fixture");
    spray_resolve(settings, m.get());
    settings.read([&](KeyVisitor& v) { spray_keys(v, p); });
    env = std::make_unique<SprayEnv>(m.get(), arm, nozzle, wall_from_model(m.get()), p.task.psi, p.dep, 0.02);
    task = std::make_unique<SprayTask>(*env, p.task);
    arbiter = arbiter_make(mode, settings);
    arbiter->attach(task->problem(), task->history_constraint());
    avoid = dynamic_cast<AvoidConstraint*>(task->history_constraint());
    ArmKin k = arm_kin_make(arm);
    EffFrame f;
    eff_frame_eval(arm, k, nozzle, x_t, f);
    const Vec3 p0 = f.o + task->standoff.delta * f.axis();
    const Vec3 p_t = p0 + 0.04 * f.R.col(0);
    task->set_target(p_t, f.axis());
    for (int i = 0; i < 12; ++i) {
      const double a = 2 * M_PI * i / 12;
      points.push_back(p_t + 0.01 * (std::cos(a) * f.R.col(0) + std::sin(a) * f.R.col(1)));
    }
    avoid->avoid().points = points;
    task->reset(x_t);
    problem().set_bounds(x_t, 0.02);
    problem().prepare();
    problem().eval(x_t);
    x_t_cost = problem().cost();
  }
  Problem& problem() { return task->problem(); }
};

// A grasping cycle at the home posture: the position goal 7 cm away, the orientation goal turned
// 0.3 rad about z; no constraints beyond the bounds.
struct GraspFixture {
  ModelPtr m = scene_load("grasp");
  Arm arm = arm_make(m.get());
  GraspScene scene = grasp_scene_make(m.get());
  Vec7 x_t = arm_home(m.get(), arm);
  std::unique_ptr<GraspEnv> env;
  std::unique_ptr<GraspTask> task;

  GraspFixture() {
    env = std::make_unique<GraspEnv>(m.get(), arm, scene, grasp_order(scene, GraspEnvParams{}), GraspEnvParams{}, 0.02);
    GraspTaskParams tp;
    tp.posture.nominal = std::vector<double>(x_t.begin(), x_t.end());
    task = std::make_unique<GraspTask>(*env, tp);
    ArmKin k = arm_kin_make(arm);
    EffFrame f;
    eff_frame_eval(arm, k, scene.tcp_site, x_t, f);
    task->eff_pos.y = f.o + Vec3(0.05, -0.03, -0.04);
    task->eff_ori.g = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix() * f.R;
    task->reset(x_t);
    problem().set_bounds(x_t, 0.02);
    problem().prepare();
  }
  Problem& problem() { return task->problem(); }
};

// The arm of the spray scene for the terms' derivative tests: random postures within 90 % of the
// joint range and random points around the workspace (test_terms.cpp, test_curvature.cpp).
class ArmTermFixture : public ::testing::Test {
 protected:
  explicit ArmTermFixture(unsigned seed) : rng_(seed) {}
  void SetUp() override {
    m_ = scene_load("spray");
    arm_ = std::make_unique<Arm>(arm_make(m_.get()));
    kin_ = std::make_unique<ArmKin>(arm_kin_make(*arm_));
    site_ = scene_id(m_.get(), mjOBJ_SITE, "nozzle");
  }
  Vec7 random_q() {
    Vec7 q;
    for (int i = 0; i < kArmDof; ++i)
      q[i] = std::uniform_real_distribution<double>(0.9 * arm_->q_min[i], 0.9 * arm_->q_max[i])(rng_);
    return q;
  }
  Vec3 random_point(double scale = 1.0) {
    std::uniform_real_distribution<double> u(-scale, scale);
    return Vec3(u(rng_), u(rng_), u(rng_)) + Vec3(0.5, 0, 0.6);
  }

  // The whole arm's clearance, drawn anew: three spheres on each of the last four links, two boxes
  // and two cylinders near the arm, every sphere paired with every shape (one row per body), each
  // pair's activation distance up to d_act (test_terms.cpp, test_curvature.cpp).
  void randomise_clearance(double d_act) {
    spheres_.clear();
    shapes_.clear();
    set_.pairs.clear();
    const char* bodies[] = {"lwr_link4", "lwr_link5", "lwr_link6", "lwr_link7"};
    std::uniform_real_distribution<double> u(-0.08, 0.08);
    for (const char* body : bodies)
      for (int i = 0; i < 3; ++i)
        spheres_.push_back({scene_id(m_.get(), mjOBJ_BODY, body), Vec3(u(rng_), u(rng_), u(rng_)), 0.03, -1});
    for (int j = 0; j < 4; ++j) {
      Shape s;
      s.kind = j % 2 ? Shape::Kind::Cylinder : Shape::Kind::Box;
      s.c = random_point(0.5);
      s.R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
      s.half = j % 2 ? Vec3(0.05, 0.05, 0.1) : Vec3(0.04, 0.1, 0.06);
      shapes_.push_back(s);
    }
    set_.spheres = spheres_;
    set_.shapes = shapes_;
    for (int i = 0; i < static_cast<int>(spheres_.size()); ++i)
      for (int j = 0; j < 4; ++j)
        set_.pairs.push_back({i, j, i / 3, std::uniform_real_distribution<double>(0.0, d_act)(rng_)});
    set_.rows = 4;
  }

  ModelPtr m_;
  std::unique_ptr<Arm> arm_;
  std::unique_ptr<ArmKin> kin_;
  int site_ = -1;
  std::mt19937 rng_;
  std::vector<BodySphere> spheres_;
  std::vector<Shape> shapes_;
  ClearanceSet set_;
};

// One short grasping trial (1 object, 30 s, no render) in `mode`, seed 1; its record's CSV without
// the clocks in csv if given.
inline TrialResult grasp_short_trial(const std::string& mode, std::string* csv = nullptr) {
  Config c;
  for (const std::string& set : {"mode=\"" + mode + "\"", std::string("task.objects=1"),
                                 std::string("run.time_limit=30"), std::string("render.enabled=false")})
    c.set(set);
  Settings s = experiment_settings("grasp", c);
  const auto g = grasp_setup(s);
  GraspTrial t(*g, s, 1);
  TrialResult r = t.run(1, 1);
  if (csv) *csv = t.rec.csv(false);
  return r;
}

}  // namespace sa

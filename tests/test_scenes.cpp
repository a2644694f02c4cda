// The MJCF scenes: they load, the arm is the same everywhere, the arm holds and tracks under
// gravity with the controller of robot/actuation.hpp, objects rest still, and the gripper
// really picks objects up.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robot/actuation.hpp"
#include "robot/arm.hpp"
#include "robot/scene.hpp"

namespace sa {
namespace {

const char* const kScenes[] = {"grasp", "spray", "spray_curved"};

bool all_finite(const mjModel* m, const mjData* d) { return scene_nonfinite(m, d).empty(); }

class Scene : public ::testing::TestWithParam<const char*> {};

TEST_P(Scene, LoadsWithArmKeyframeCameraAndBuffer) {
  ModelPtr m = scene_load(GetParam());
  const Arm arm = arm_make(m.get());
  for (int i = 0; i < kArmDof; ++i) {
    EXPECT_GE(arm.act[i], 0);
    EXPECT_GE(mj_name2id(m.get(), mjOBJ_ACTUATOR, (arm_joint_name(i) + "_v").c_str()), 0);
  }
  scene_id(m.get(), mjOBJ_KEY, "home");
  scene_id(m.get(), mjOBJ_CAMERA, "overview");
  EXPECT_EQ(m->vis.global.offwidth, 1920);
  EXPECT_EQ(m->vis.global.offheight, 1080);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.002);
  if (std::string(GetParam()) == "grasp") {
    // Explicit Euler (scenes/grasp.xml says why): stable only while every arm joint's velocity
    // servo satisfies h kv / M_ii < 2 (M_ii the joint's inertia with armature, at home).
    EXPECT_EQ(m->opt.integrator, mjINT_EULER);
    DataPtr d = data_make(m.get());
    scene_reset(m.get(), d.get(), "home");
    mj_forward(m.get(), d.get());
    std::vector<mjtNum> M(static_cast<std::size_t>(m->nv) * m->nv);
    mj_fullM(m.get(), M.data(), d->qM);
    for (int i = 0; i < kArmDof; ++i) {
      const int a = arm.act_v[i], v = arm.dof_adr[i];
      const double kv = m->actuator_gainprm[a * mjNGAIN];
      EXPECT_LT(m->opt.timestep * kv / M[static_cast<std::size_t>(v) * m->nv + v], 2.0) << arm_joint_name(i);
    }
  } else {
    EXPECT_EQ(m->opt.integrator, mjINT_IMPLICIT);
  }
  // Home is inside the joint limits with some margin.
  const Vec7 q = arm_home(m.get(), arm);
  for (int i = 0; i < kArmDof; ++i) {
    EXPECT_GT(q[i], arm.q_min[i] + 0.2) << arm_joint_name(i);
    EXPECT_LT(q[i], arm.q_max[i] - 0.2) << arm_joint_name(i);
  }
}

// Holding the home posture for 2 s under gravity: no warnings, no drift.
TEST_P(Scene, HoldsHomePosture) {
  ModelPtr m = scene_load(GetParam());
  DataPtr d = data_make(m.get());
  const Arm arm = arm_make(m.get());
  scene_reset(m.get(), d.get());
  const Vec7 q_home = arm_home(m.get(), arm);
  double worst = 0;
  for (int step = 0; step < 1000; ++step) {
    actuate_arm(arm, d.get(), q_home, Vec7::Zero());
    mj_step(m.get(), d.get());
    ASSERT_TRUE(all_finite(m.get(), d.get())) << "step " << step;
    worst = std::max(worst, (arm_q(arm, d.get()) - q_home).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(scene_warning(d.get()), "");
  std::printf("[ %s ] hold: max |q - q_home| over 2 s = %.2e rad\n", GetParam(), worst);
  EXPECT_LT(worst, 1e-3);
}

// A smooth trajectory commanded at 50 Hz, as the experiments do:
// q_ref = q_home + a (1 - cos(w t)), starting at rest, peak speeds 0.5-0.94 rad/s.
// Between commands the controller is still called every step, with the command either held
// (zero-order hold) or extrapolated with its velocity, q + qd (t - t_k) (first-order hold).
// Error: max over all steps of |q(t) - q_ref(t)| against the continuous trajectory.
struct Tracking {
  double max_error = 0, mean_error = 0;
  std::string warning;
};

Tracking track(const char* scene, bool first_order_hold) {
  ModelPtr m = scene_load(scene);
  DataPtr d = data_make(m.get());
  const Arm arm = arm_make(m.get());
  scene_reset(m.get(), d.get());
  const Vec7 q_home = arm_home(m.get(), arm);
  Vec7 amp, w;
  amp << 0.3, 0.2, 0.3, -0.25, 0.3, 0.3, 0.3;
  w << 3.14, 2.5, 3.0, 2.8, 3.14, 2.9, 3.1;
  const auto ref = [&](double t, Vec7& q, Vec7& qd) {
    for (int i = 0; i < kArmDof; ++i) {
      q[i] = q_home[i] + amp[i] * (1 - std::cos(w[i] * t));
      qd[i] = amp[i] * w[i] * std::sin(w[i] * t);
    }
  };
  const int steps_per_command = 10;  // 0.02 s at dt = 0.002
  Vec7 q_cmd, qd_cmd, q_true, qd_true;
  double t_cmd = 0, sum = 0;
  Tracking r;
  const int steps = 2000;
  for (int step = 0; step < steps; ++step) {
    if (step % steps_per_command == 0) {
      t_cmd = d->time;
      ref(t_cmd, q_cmd, qd_cmd);
    }
    const Vec7 q_ref = first_order_hold ? Vec7(q_cmd + (d->time - t_cmd) * qd_cmd) : q_cmd;
    actuate_arm(arm, d.get(), q_ref, qd_cmd);
    mj_step(m.get(), d.get());
    if (!all_finite(m.get(), d.get())) {
      r.warning = "NaN at step " + std::to_string(step);
      return r;
    }
    ref(d->time, q_true, qd_true);
    const double e = (arm_q(arm, d.get()) - q_true).cwiseAbs().maxCoeff();
    r.max_error = std::max(r.max_error, e);
    sum += e;
  }
  r.mean_error = sum / steps;
  r.warning = scene_warning(d.get());
  return r;
}

TEST_P(Scene, TracksSmoothTrajectoryAt50Hz) {
  const Tracking foh = track(GetParam(), true), zoh = track(GetParam(), false);
  std::printf(
      "[ %s ] 50 Hz tracking, max/mean error: first-order hold %.2e/%.2e rad, "
      "held command %.2e/%.2e rad\n",
      GetParam(), foh.max_error, foh.mean_error, zoh.max_error, zoh.mean_error);
  EXPECT_EQ(foh.warning, "");
  EXPECT_EQ(zoh.warning, "");
  EXPECT_LT(foh.max_error, 3e-3);
  // A held command lags by up to one period: about v * 0.02 s at the peak speed.
  EXPECT_LT(zoh.max_error, 0.012);
}

INSTANTIATE_TEST_SUITE_P(AllScenes, Scene, ::testing::ValuesIn(kScenes));

// The arm body tree is written in two files (see scenes/lwr4.xml): the compiled arm must not
// differ between scenes.
TEST(Scenes, ArmIsIdenticalInEveryScene) {
  ModelPtr ref = scene_load("grasp");
  const char* const bodies[] = {"lwr_base",  "lwr_link1", "lwr_link2", "lwr_link3",
                                "lwr_link4", "lwr_link5", "lwr_link6", "lwr_link7"};
  for (const char* other : {"spray", "spray_curved"}) {
    ModelPtr m = scene_load(other);
    SCOPED_TRACE(other);
    const auto same = [](const mjtNum* a, const mjtNum* b, int n) {
      for (int i = 0; i < n; ++i)
        if (std::abs(a[i] - b[i]) > 1e-12) return false;
      return true;
    };
    for (const char* name : bodies) {
      const int a = scene_id(ref.get(), mjOBJ_BODY, name), b = scene_id(m.get(), mjOBJ_BODY, name);
      EXPECT_TRUE(same(ref->body_mass + a, m->body_mass + b, 1)) << name;
      EXPECT_TRUE(same(ref->body_inertia + 3 * a, m->body_inertia + 3 * b, 3)) << name;
      EXPECT_TRUE(same(ref->body_ipos + 3 * a, m->body_ipos + 3 * b, 3)) << name;
      if (std::string(name) != "lwr_base") {  // the base pose is the scene's choice
        EXPECT_TRUE(same(ref->body_pos + 3 * a, m->body_pos + 3 * b, 3)) << name;
        EXPECT_TRUE(same(ref->body_quat + 4 * a, m->body_quat + 4 * b, 4)) << name;
      }
      EXPECT_EQ(ref->body_geomnum[a], m->body_geomnum[b]) << name;
    }
    for (int i = 0; i < kArmDof; ++i) {
      const std::string j = arm_joint_name(i);
      const int a = scene_id(ref.get(), mjOBJ_JOINT, j), b = scene_id(m.get(), mjOBJ_JOINT, j);
      EXPECT_TRUE(same(ref->jnt_axis + 3 * a, m->jnt_axis + 3 * b, 3)) << j;
      EXPECT_TRUE(same(ref->jnt_pos + 3 * a, m->jnt_pos + 3 * b, 3)) << j;
      EXPECT_TRUE(same(ref->jnt_range + 2 * a, m->jnt_range + 2 * b, 2)) << j;
      const int da = ref->jnt_dofadr[a], db = m->jnt_dofadr[b];
      EXPECT_TRUE(same(ref->dof_damping + da, m->dof_damping + db, 1)) << j;
      EXPECT_TRUE(same(ref->dof_armature + da, m->dof_armature + db, 1)) << j;
      for (const std::string& act : {j, j + "_v"}) {
        const int ua = scene_id(ref.get(), mjOBJ_ACTUATOR, act), ub = scene_id(m.get(), mjOBJ_ACTUATOR, act);
        EXPECT_TRUE(same(ref->actuator_gainprm + mjNGAIN * ua, m->actuator_gainprm + mjNGAIN * ub, mjNGAIN)) << act;
        EXPECT_TRUE(same(ref->actuator_biasprm + mjNBIAS * ua, m->actuator_biasprm + mjNBIAS * ub, mjNBIAS)) << act;
        EXPECT_TRUE(same(ref->actuator_forcerange + 2 * ua, m->actuator_forcerange + 2 * ub, 2)) << act;
      }
    }
  }
}

// --- spray.xml, spray_curved.xml ----------------------------------------------------------

class SprayScene : public ::testing::TestWithParam<const char*> {};

// At home the nozzle axis meets the surface at the target centre, perpendicular, at the
// suggested standoff; a ray restricted to geom group 2 sees only the wall geoms.
TEST_P(SprayScene, HomeNozzleFacesTargetCentre) {
  ModelPtr m = scene_load(GetParam());
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get());
  const int nozzle = scene_id(m.get(), mjOBJ_SITE, "nozzle");
  const int target = scene_id(m.get(), mjOBJ_SITE, "spray_target");
  const int standoff = scene_id(m.get(), mjOBJ_NUMERIC, "spray_standoff");
  const Vec3 p = Eigen::Map<const Vec3>(d->site_xpos + 3 * nozzle);
  const Mat3 R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * nozzle);
  const Mat3 Rt = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * target);
  const mjtByte wall_group[mjNGROUP] = {0, 0, 1, 0, 0, 0};
  int geom = -1;
  const Vec3 dir = R.col(2);
  const double dist = mj_ray(m.get(), d.get(), p.data(), dir.data(), wall_group, 1, -1, &geom);
  ASSERT_GE(geom, 0);
  EXPECT_EQ(std::string(mj_id2name(m.get(), mjOBJ_GEOM, geom)).rfind("wall", 0), 0u);
  EXPECT_NEAR(dist, m->numeric_data[m->numeric_adr[standoff]], 2e-3);
  const Vec3 hit = p + dist * dir;
  EXPECT_LT((hit - Eigen::Map<const Vec3>(d->site_xpos + 3 * target)).norm(), 2e-3);
  EXPECT_GT(-dir.dot(Rt.col(2)), std::cos(0.01));  // nozzle against the surface normal
  // Only wall geoms are in group 2.
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_group[g] == 2) {
      EXPECT_EQ(std::string(mj_id2name(m.get(), mjOBJ_GEOM, g)).rfind("wall", 0), 0u);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Spray, SprayScene, ::testing::Values("spray", "spray_curved"));

// --- grasp.xml -------------------------------------------------------------------------------

std::vector<int> object_bodies(const mjModel* m) {
  std::vector<int> ids;
  for (int b = 0; b < m->nbody; ++b)
    if (std::string(mj_id2name(m, mjOBJ_BODY, b) ? mj_id2name(m, mjOBJ_BODY, b) : "").rfind("obj_", 0) == 0)
      ids.push_back(b);
  return ids;
}

TEST(GraspScene, HasObjectsObstaclesAndBin) {
  ModelPtr m = scene_load("grasp");
  const std::vector<int> objs = object_bodies(m.get());
  EXPECT_GE(objs.size(), 6u);
  for (int b : objs) {
    EXPECT_GE(m->body_mass[b], 0.05);
    EXPECT_LE(m->body_mass[b], 0.3);
    EXPECT_EQ(m->jnt_type[m->body_jntadr[b]], mjJNT_FREE);
  }
  scene_id(m.get(), mjOBJ_BODY, "bin");
  scene_id(m.get(), mjOBJ_GEOM, "table_top");
  scene_id(m.get(), mjOBJ_GEOM, "obstacle_1");
  scene_id(m.get(), mjOBJ_SITE, "tcp");
  scene_id(m.get(), mjOBJ_ACTUATOR, "gripper");
}

// At home the gripper points straight down, well above the clutter.
TEST(GraspScene, HomeGripperPointsDownAboveTable) {
  ModelPtr m = scene_load("grasp");
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get());
  const int tcp = scene_id(m.get(), mjOBJ_SITE, "tcp");
  const Mat3 R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * tcp);
  EXPECT_GT(-R(2, 2), std::cos(0.01));
  EXPECT_GT(d->site_xpos[3 * tcp + 2], 0.7 + 0.25);
}

// The home keyframe repeats the objects' poses; it must agree with the bodies.
TEST(GraspScene, HomeKeyframeKeepsObjectPoses) {
  ModelPtr m = scene_load("grasp");
  const int k = scene_id(m.get(), mjOBJ_KEY, "home");
  for (int b : object_bodies(m.get())) {
    const int adr = m->jnt_qposadr[m->body_jntadr[b]];
    for (int i = 0; i < 7; ++i)
      EXPECT_NEAR(m->key_qpos[k * m->nq + adr + i], m->qpos0[adr + i], 1e-5)
          << mj_id2name(m.get(), mjOBJ_BODY, b) << " coordinate " << i;
  }
}

TEST(GraspScene, ObjectsRestStillOnTheTable) {
  ModelPtr m = scene_load("grasp");
  DataPtr d = data_make(m.get());
  const Arm arm = arm_make(m.get());
  scene_reset(m.get(), d.get());
  const Vec7 q_home = arm_home(m.get(), arm);
  const std::vector<int> objs = object_bodies(m.get());
  std::vector<Vec3> start;
  start.reserve(objs.size());
  for (int b : objs) start.emplace_back(Eigen::Map<const Vec3>(d->xpos + 3 * b));
  for (int step = 0; step < 1000; ++step) {
    actuate_arm(arm, d.get(), q_home, Vec7::Zero());
    mj_step(m.get(), d.get());
  }
  EXPECT_EQ(scene_warning(d.get()), "");
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const int b = objs[i];
    const Vec3 p = Eigen::Map<const Vec3>(d->xpos + 3 * b);
    const double speed = Eigen::Map<const Vec3>(d->qvel + m->jnt_dofadr[m->body_jntadr[b]]).norm();
    SCOPED_TRACE(mj_id2name(m.get(), mjOBJ_BODY, b));
    EXPECT_LT((p - start[i]).norm(), 1e-3);  // settled within 1 mm of where it was put
    EXPECT_LT(speed, 1e-3);                  // and not jittering
  }
}

TEST(GraspScene, OneActuatorClosesAllFingers) {
  ModelPtr m = scene_load("grasp");
  DataPtr d = data_make(m.get());
  const Arm arm = arm_make(m.get());
  scene_reset(m.get(), d.get());
  const Vec7 q_home = arm_home(m.get(), arm);
  d->ctrl[scene_id(m.get(), mjOBJ_ACTUATOR, "gripper")] = 0.6;
  for (int step = 0; step < 500; ++step) {
    actuate_arm(arm, d.get(), q_home, Vec7::Zero());
    mj_step(m.get(), d.get());
  }
  const auto q = [&](const char* j) { return d->qpos[m->jnt_qposadr[scene_id(m.get(), mjOBJ_JOINT, j)]]; };
  EXPECT_NEAR(q("gripper_a_1"), 0.6, 0.02);
  for (const char* f : {"a", "b", "c"}) {
    const std::string s(f);
    EXPECT_NEAR(q(("gripper_" + s + "_1").c_str()), q("gripper_a_1"), 0.005) << f;
    EXPECT_NEAR(q(("gripper_" + s + "_2").c_str()), -0.5 * q("gripper_a_1"), 0.005) << f;
    EXPECT_NEAR(q(("gripper_" + s + "_3").c_str()), -0.5 * q("gripper_a_1"), 0.005) << f;
  }
}

// Damped Gauss-Newton on the tcp pose (position + full orientation), from q.
Vec7 solve_tcp(const Arm& arm, ArmKin& k, int tcp, const Vec3& p, const Mat3& R, Vec7 q) {
  Jac6 J;
  for (int it = 0; it < 100; ++it) {
    arm_forward(arm, k, q);
    const Mat3 Rc = arm_site_rot(k, tcp);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = p - arm_site_pos(k, tcp);
    e.tail<3>() = 0.5 * (Rc.col(0).cross(R.col(0)) + Rc.col(1).cross(R.col(1)) + Rc.col(2).cross(R.col(2)));
    if (e.norm() < 1e-9) break;
    arm_site_jacobian(arm, k, tcp, J);
    const Eigen::Matrix<double, 7, 7> H = J.transpose() * J + 1e-6 * Eigen::Matrix<double, 7, 7>::Identity();
    q += H.ldlt().solve(J.transpose() * e);
  }
  return q;
}

// Pick an object off the table with real contact physics: approach from above, close, lift
// 0.15 m, hold 2 s; the object must come along and not slip.
struct PickCase {
  const char* object;
  double yaw_offset;   // gripper x (finger A to B/C) relative to the object's x axis
  double grip_height;  // tcp height above the table
};

class GraspPick : public ::testing::TestWithParam<PickCase> {};

TEST_P(GraspPick, LiftsObject) {
  const PickCase c = GetParam();
  ModelPtr m = scene_load("grasp");
  DataPtr d = data_make(m.get());
  const Arm arm = arm_make(m.get());
  ArmKin k = arm_kin_make(arm);
  scene_reset(m.get(), d.get());
  const int tcp = scene_id(m.get(), mjOBJ_SITE, "tcp");
  const int obj = scene_id(m.get(), mjOBJ_BODY, c.object);
  const int grip = scene_id(m.get(), mjOBJ_ACTUATOR, "gripper");
  const Vec3 p_obj = Eigen::Map<const Vec3>(d->xpos + 3 * obj);
  const Mat3 R_obj = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * obj);
  const double yaw = std::atan2(R_obj(1, 0), R_obj(0, 0)) + c.yaw_offset;
  // Gripper pointing down (z = -world z), x along the chosen object axis.
  const Mat3 R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI, Vec3::UnitX())).toRotationMatrix();
  const Vec3 grasp_at(p_obj.x(), p_obj.y(), 0.7 + c.grip_height);
  const Vec7 q0 = arm_q(arm, d.get());
  const Vec7 q_above = solve_tcp(arm, k, tcp, grasp_at + Vec3(0, 0, 0.22), R, q0);
  const Vec7 q_grasp = solve_tcp(arm, k, tcp, grasp_at, R, q_above);
  const Vec7 q_lift = solve_tcp(arm, k, tcp, grasp_at + Vec3(0, 0, 0.15), R, q_grasp);

  // Phases: move above, descend, close, lift, hold. Smooth joint-space moves at 50 Hz.
  struct Phase {
    Vec7 from, to;
    double duration, gripper;
  };
  const Phase phases[] = {{q0, q_above, 1.5, -0.35},
                          {q_above, q_grasp, 1.5, -0.35},
                          {q_grasp, q_grasp, 0.8, 0.9},
                          {q_grasp, q_lift, 1.2, 0.9},
                          {q_lift, q_lift, 2.0, 0.9}};
  int phase_no = 0;
  double z_lifted = 0;
  for (const Phase& ph : phases) {
    ++phase_no;
    const int steps = static_cast<int>(std::lround(ph.duration / m->opt.timestep));
    d->ctrl[grip] = ph.gripper;
    Vec7 q_ref = ph.from, qd_ref = Vec7::Zero();
    for (int s = 0; s < steps; ++s) {
      if (s % 10 == 0) {  // 50 Hz
        const double u = static_cast<double>(s) / steps;
        const double blend = 0.5 - 0.5 * std::cos(M_PI * u);
        const double rate = 0.5 * M_PI * std::sin(M_PI * u) / ph.duration;
        q_ref = ph.from + blend * (ph.to - ph.from);
        qd_ref = rate * (ph.to - ph.from);
      }
      actuate_arm(arm, d.get(), q_ref, qd_ref);
      mj_step(m.get(), d.get());
      ASSERT_TRUE(all_finite(m.get(), d.get()));
    }
    if (phase_no == 4) z_lifted = d->xpos[3 * obj + 2];
  }
  EXPECT_EQ(scene_warning(d.get()), "");
  const Vec3 p_end = Eigen::Map<const Vec3>(d->xpos + 3 * obj);
  const Vec3 tcp_end = Eigen::Map<const Vec3>(d->site_xpos + 3 * tcp);
  const double q_fingers = d->qpos[m->jnt_qposadr[scene_id(m.get(), mjOBJ_JOINT, "gripper_a_1")]];
  std::printf("[ %s ] lifted %.3f m (tcp %.3f m), slipped %.1e m in a 2 s hold, finger angle %.3f rad\n", c.object,
              p_end.z() - p_obj.z(), tcp_end.z() - grasp_at.z(), z_lifted - p_end.z(), q_fingers);
  EXPECT_GT(p_end.z() - p_obj.z(), 0.13);               // came up with the gripper
  EXPECT_LT((p_end - tcp_end).head<2>().norm(), 0.02);  // still between the fingers
  EXPECT_LT(z_lifted - p_end.z(), 2e-3);                // no slip while held
  EXPECT_LT(q_fingers, 0.85);                           // stopped by the object, not closed
}

INSTANTIATE_TEST_SUITE_P(Objects, GraspPick,
                         ::testing::Values(PickCase{"obj_red_1", 0.0, 0.032}, PickCase{"obj_blue_1", M_PI / 2, 0.035},
                                           PickCase{"obj_green_2", 0.0, 0.035}, PickCase{"obj_red_2", 0.0, 0.04}),
                         [](const ::testing::TestParamInfo<PickCase>& tp) { return std::string(tp.param.object); });

}  // namespace
}  // namespace sa

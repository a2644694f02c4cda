// Kinematics of the LWR4+ scenes against the published DH table, and site Jacobians against
// central finite differences.
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robot/arm.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

// Standard DH of the LWR4+ (reference-facts.md): a = 0, theta offsets 0.
Eigen::Isometry3d dh_flange(const Vec7& q) {
  const double d[7] = {0.3105, 0, 0.4, 0, 0.39, 0, 0.078};
  const double alpha[7] = {M_PI / 2, -M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, 0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
    A.rotate(Eigen::AngleAxisd(q[i], Vec3::UnitZ()));
    A.translate(Vec3(0, 0, d[i]));
    A.rotate(Eigen::AngleAxisd(alpha[i], Vec3::UnitX()));
    T = T * A;
  }
  return T;
}

Vec7 random_q(const Arm& arm, std::mt19937& rng) {
  Vec7 q;
  for (int i = 0; i < kArmDof; ++i) q[i] = std::uniform_real_distribution<double>(arm.q_min[i], arm.q_max[i])(rng);
  return q;
}

class SceneKinematics : public ::testing::TestWithParam<const char*> {};

TEST_P(SceneKinematics, FlangeMatchesDhTable) {
  ModelPtr m = scene_load(GetParam());
  const Arm arm = arm_make(m.get());
  ArmKin k = arm_kin_make(arm);
  const int flange = scene_id(m.get(), mjOBJ_SITE, "flange");
  std::mt19937 rng(7);
  double worst_pos = 0, worst_rot = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec7 q = random_q(arm, rng);
    arm_forward(arm, k, q);
    const Vec3 p_base = Eigen::Map<const Vec3>(k.d->xpos + 3 * arm.base_body);
    const Mat3 R_base = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.d->xmat + 9 * arm.base_body);
    const Vec3 p = R_base.transpose() * (arm_site_pos(k, flange) - p_base);
    const Mat3 R = R_base.transpose() * arm_site_rot(k, flange);
    const Eigen::Isometry3d T = dh_flange(q);
    worst_pos = std::max(worst_pos, (p - T.translation()).norm());
    worst_rot = std::max(worst_rot, Eigen::AngleAxisd(R.transpose() * T.rotation()).angle());
  }
  EXPECT_LT(worst_pos, 1e-9);
  EXPECT_LT(worst_rot, 1e-9);
}

TEST_P(SceneKinematics, FlangeHeightAtZero) {
  ModelPtr m = scene_load(GetParam());
  const Arm arm = arm_make(m.get());
  ArmKin k = arm_kin_make(arm);
  arm_forward(arm, k, Vec7::Zero());
  const Vec3 p_base = Eigen::Map<const Vec3>(k.d->xpos + 3 * arm.base_body);
  const Vec3 p = arm_site_pos(k, scene_id(m.get(), mjOBJ_SITE, "flange"));
  EXPECT_NEAR((p - p_base).norm(), 1.1785, 1e-12);
}

// Rotation vector of R_a R_b^T: the world-frame rotation that takes b to a.
Vec3 rotation_vector(const Mat3& Ra, const Mat3& Rb) {
  const Eigen::AngleAxisd aa(Ra * Rb.transpose());
  return aa.angle() * aa.axis();
}

TEST_P(SceneKinematics, SiteJacobiansMatchFiniteDifferences) {
  ModelPtr m = scene_load(GetParam());
  const Arm arm = arm_make(m.get());
  ArmKin k = arm_kin_make(arm);
  std::mt19937 rng(11);
  const double h = 1e-6;
  for (const char* site : {"flange", "tcp", "nozzle"}) {
    const int s = mj_name2id(m.get(), mjOBJ_SITE, site);
    if (s < 0) continue;  // each scene has one tool
    for (int trial = 0; trial < 100; ++trial) {
      const Vec7 q = random_q(arm, rng);
      arm_forward(arm, k, q);
      Jac6 J;
      arm_site_jacobian(arm, k, s, J);
      Jac6 J_fd;
      for (int i = 0; i < kArmDof; ++i) {
        Vec7 qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        arm_forward(arm, k, qp);
        const Vec3 pp = arm_site_pos(k, s);
        const Mat3 Rp = arm_site_rot(k, s);
        arm_forward(arm, k, qm);
        J_fd.block<3, 1>(0, i) = (pp - arm_site_pos(k, s)) / (2 * h);
        J_fd.block<3, 1>(3, i) = rotation_vector(Rp, arm_site_rot(k, s)) / (2 * h);
      }
      ASSERT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-7) << site << " at trial " << trial;
    }
  }
}

TEST_P(SceneKinematics, LimitsAreThePublishedOnes) {
  ModelPtr m = scene_load(GetParam());
  const Arm arm = arm_make(m.get());
  const double limit_deg[7] = {170, 120, 170, 120, 170, 120, 170};
  const double vel_deg[7] = {110, 110, 128, 128, 204, 184, 184};
  for (int i = 0; i < kArmDof; ++i) {
    EXPECT_NEAR(arm.q_max[i], limit_deg[i] * M_PI / 180, 1e-9);
    EXPECT_NEAR(arm.q_min[i], -limit_deg[i] * M_PI / 180, 1e-9);
    EXPECT_NEAR(arm.v_max[i], vel_deg[i] * M_PI / 180, 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneKinematics, ::testing::Values("grasp", "spray", "spray_curved"));

TEST(Arm, MissingSceneAndJointAreInputErrors) {
  EXPECT_THROW(scene_load("no_such_scene"), InputError);
  ModelPtr m = scene_load("spray");
  EXPECT_THROW(scene_id(m.get(), mjOBJ_SITE, "no_such_site"), InputError);
}

}  // namespace
}  // namespace sa

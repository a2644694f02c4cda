// Every term's Jacobian against central differences at random states: EXOTica's standard,
// h = 1e-5, tolerance 1e-5, 100 states. Constraints included.
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "core/terms/arm_clearance.hpp"
#include "core/terms/avoid_look_at_sphere.hpp"
#include "core/terms/clearance_constraint.hpp"
#include "core/terms/eff_axis_align.hpp"
#include "core/terms/eff_ori.hpp"
#include "core/terms/eff_pos.hpp"
#include "core/terms/gaze_at.hpp"
#include "core/terms/look_at.hpp"
#include "core/terms/motion_smooth.hpp"
#include "core/terms/nominal.hpp"
#include "core/terms/standoff_dist.hpp"
#include "fixtures.hpp"

namespace sa {
namespace {

class TermJacobians : public ArmTermFixture {
 protected:
  TermJacobians() : ArmTermFixture(42) {}

  // Max |J - J_fd| of the term at 100 random states; `randomise` draws new goals per state.
  double worst_error(Term& t, const std::function<void()>& randomise) {
    double worst = 0;
    EffFrame f;
    for (int trial = 0; trial < 100; ++trial) {
      randomise();
      const Vec7 q = random_q();
      const int n = t.dim();
      VecX phi(n), phi_p(n), phi_m(n);
      TermJac J(n, kArmDof), scratch(n, kArmDof);
      eff_frame_eval(*arm_, *kin_, site_, q, f);
      t.eval(f, phi, J);
      const double h = 1e-5;
      for (int i = 0; i < kArmDof; ++i) {
        Vec7 qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        eff_frame_eval(*arm_, *kin_, site_, qp, f);
        t.eval(f, phi_p, scratch);
        eff_frame_eval(*arm_, *kin_, site_, qm, f);
        t.eval(f, phi_m, scratch);
        worst = std::max(worst, (J.col(i) - (phi_p - phi_m) / (2 * h)).cwiseAbs().maxCoeff());
      }
    }
    return worst;
  }
};

constexpr double kTol = 1e-5;

TEST_F(TermJacobians, EffPos) {
  EffPos t;
  EXPECT_LT(worst_error(t, [&] { t.y = random_point(); }), kTol);
}

TEST_F(TermJacobians, EffOri) {
  EffOri t;
  EXPECT_LT(worst_error(t, [&] { t.g = Eigen::Quaterniond::UnitRandom().toRotationMatrix(); }), kTol);
}

TEST_F(TermJacobians, LookAt) {
  LookAt t;
  EXPECT_LT(worst_error(t, [&] { t.p = random_point(); }), kTol);
}

TEST_F(TermJacobians, EffAxisAlign) {
  EffAxisAlign t;
  EXPECT_LT(worst_error(t, [&] { t.d = random_point().normalized(); }), kTol);
}

TEST_F(TermJacobians, StandoffDist) {
  StandoffDist t;
  EXPECT_LT(worst_error(t,
                        [&] {
                          t.p = random_point();
                          t.delta = 0.3;
                        }),
            kTol);
}

TEST_F(TermJacobians, Nominal) {
  Nominal t;
  EXPECT_LT(worst_error(t, [&] { t.x_n = random_q(); }), kTol);
}

TEST_F(TermJacobians, MotionSmooth) {
  MotionSmooth t;
  EXPECT_LT(worst_error(t, [&] { t.prev = {random_q(), random_q(), random_q()}; }), kTol);
}

TEST_F(TermJacobians, GazeAt) {
  GazeAt t;
  EXPECT_LT(worst_error(t,
                        [&] {
                          t.p = random_point();
                          t.psi = 0.4;
                        }),
            kTol);
}

TEST_F(TermJacobians, AvoidLookAtSphere) {
  std::vector<Vec3> pts(20);
  AvoidLookAtSphere t;
  EXPECT_LT(worst_error(t,
                        [&] {
                          for (auto& p : pts) p = random_point();
                          t.points = pts;
                        }),
            kTol);
}

// The whole arm's clearance: spheres on the last four links, random boxes and cylinders near
// the arm, every sphere paired with every shape (the cost's rows: one per body).
class ClearanceTerms : public TermJacobians {
 protected:
  void randomise(double d_act) { randomise_clearance(d_act); }
};

TEST_F(ClearanceTerms, ArmClearance) {
  ArmClearance t;
  t.set = &set_;
  t.scale = 0.05;
  EXPECT_LT(worst_error(t, [&] { randomise(1.0); }), kTol);  // bounds up to 1 m: most pairs act at random states
}

TEST_F(ClearanceTerms, ClearanceConstraint) {
  ClearanceConstraint t;
  t.set = &set_;
  EXPECT_LT(worst_error(t, [&] { randomise(0.05); }), kTol);
}

// The point Jacobian from the shared evaluation (joint axes) is MuJoCo's site Jacobian at the site.
TEST_F(TermJacobians, BodyPointJacobianIsTheSiteJacobian) {
  for (int trial = 0; trial < 20; ++trial) {
    EffFrame f;
    eff_frame_eval(*arm_, *kin_, site_, random_q(), f);
    Jac3 J;
    arm_point_jacobian(*arm_, *kin_, m_->site_bodyid[site_], f.o, J);
    EXPECT_LT((J - f.Jp()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// Values, not just derivatives: the paper's definitions at a hand-built frame.
TEST(TermValues, MatchThePaperAtAKnownFrame) {
  EffFrame f;  // effector at the origin, approach axis +z
  f.x.setZero();
  f.J.setZero();
  LookAt look;
  look.p = Vec3(0.03, -0.04, 0.5);
  VecX phi(3);
  TermJac J(3, kArmDof);
  look.eval(f, phi.head(2), J.topRows(2));
  EXPECT_NEAR(phi.head(2).squaredNorm(), 0.05 * 0.05, 1e-15);  // ||p - a||^2, a = (0, 0, 0.5)

  StandoffDist stand;
  stand.p = Vec3(0, 0, 0.5);
  stand.delta = 0.3;
  stand.eval(f, phi, J);
  EXPECT_NEAR(phi.norm(), 0.2, 1e-15);

  EffAxisAlign align;
  align.d = Vec3(0, std::sin(0.5), std::cos(0.5));
  align.eval(f, phi.head(1), J.topRows(1));
  EXPECT_NEAR(phi[0], std::cos(0.5) - 1, 1e-15);

  GazeAt gaze;
  gaze.psi = 0.3;
  gaze.p = Vec3(0.1, 0, 0.5);  // tan(atan(0.2)) = 0.2 < tan(0.3): inside the cone
  gaze.eval(f, phi.head(2), J.topRows(2));
  EXPECT_LT(phi[0], 0);
  EXPECT_LT(phi[1], 0);
  gaze.p = Vec3(0.2, 0, 0.5);  // 0.4 > tan(0.3): outside
  gaze.eval(f, phi.head(2), J.topRows(2));
  EXPECT_GT(phi[0], 0);
  gaze.p = Vec3(0, 0, -0.5);  // behind the nozzle
  gaze.eval(f, phi.head(2), J.topRows(2));
  EXPECT_GT(phi[1], 0);

  std::vector<Vec3> pts{Vec3(0.01, 0, 0.4), Vec3(0.05, 0, 0.4)};
  AvoidLookAtSphere avoid;
  avoid.points = pts;
  avoid.r = 0.03;
  avoid.eval(f, phi.head(2), J.topRows(2));
  EXPECT_NEAR(phi[0], 0.03 * 0.03 - 0.01 * 0.01, 1e-15);  // inside the radius: violated
  EXPECT_LT(phi[1], 0);                                   // outside: satisfied

  EffOri ori;
  ori.g = Eigen::AngleAxisd(0.2, Vec3::UnitX()).toRotationMatrix();
  ori.eval(f, phi, J);
  EXPECT_NEAR(phi.norm(), 0.2, 1e-12);  // geodesic angle, not an Euler difference
}

}  // namespace
}  // namespace sa

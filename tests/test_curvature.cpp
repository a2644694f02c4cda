// The terms' curvature (core/curvature.hpp) against central differences of their analytic
// Jacobians: sum_k w_k d^2 phi_k = d/dx (J^T w) at fixed w, at random states, goals and weights;
// the Gauss-Newton (outer) part against its definition; the problem's Lagrangian Hessian against
// differences of its gradient sigma grad f + J_g^T lambda.
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include <Eigen/Eigenvalues>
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

class TermCurvature : public ArmTermFixture {
 protected:
  TermCurvature() : ArmTermFixture(7) {}

  // Max over 50 random states of |H - H_fd| / max(1, |H_fd|) (max norms), H the term's
  // sum_k w_k d^2 phi_k with random weights w, H_fd the central differences of J^T w (h = 1e-5).
  // at_state (optional): sets a goal relative to the drawn state's frame.
  double worst_error(Term& t, const std::function<void()>& randomise,
                     const std::function<void(const EffFrame&)>& at_state = nullptr) {
    double worst = 0;
    EffFrame f;
    for (int trial = 0; trial < 50; ++trial) {
      randomise();
      const Vec7 q = random_q();
      const int n = t.dim();
      VecX w(n), phi(n);
      for (int k = 0; k < n; ++k) w[k] = std::uniform_real_distribution<double>(-1, 1)(rng_);
      TermJac J(n, kArmDof);
      eff_frame_eval(*arm_, *kin_, site_, q, f);
      if (at_state) at_state(f);
      Curvature c;
      EXPECT_TRUE(t.curvature(f, w, c)) << t.name();
      const Mat7 H = curvature_total(f, c);
      Mat7 H_fd;
      const double h = 1e-5;
      for (int i = 0; i < kArmDof; ++i) {
        Vec7 qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        eff_frame_eval(*arm_, *kin_, site_, qp, f);
        t.eval(f, phi, J);
        H_fd.col(i) = J.transpose() * w;
        eff_frame_eval(*arm_, *kin_, site_, qm, f);
        t.eval(f, phi, J);
        H_fd.col(i) -= J.transpose() * w;
      }
      H_fd /= 2 * h;
      worst = std::max(worst, (H - H_fd).cwiseAbs().maxCoeff() / std::max(1.0, H_fd.cwiseAbs().maxCoeff()));
      EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12) << t.name() << ": not symmetric";
    }
    return worst;
  }
};

constexpr double kTol = 1e-6;

TEST_F(TermCurvature, EffPos) {
  EffPos t;
  EXPECT_LT(worst_error(t, [&] { t.y = random_point(); }), kTol);
}
TEST_F(TermCurvature, EffOri) {
  EffOri t;
  EXPECT_LT(worst_error(t, [&] { t.g = Eigen::Quaterniond::UnitRandom().toRotationMatrix(); }), kTol);
}
// Near the goal: the series of c and c'/t (below 1e-4 and 0.1 rad), 1e-5 to 0.5 rad off it.
TEST_F(TermCurvature, EffOriNearItsGoal) {
  EffOri t;
  double angle = 0;
  EXPECT_LT(worst_error(
                t, [&] { angle = std::pow(10.0, std::uniform_real_distribution<double>(-5, -0.3)(rng_)); },
                [&](const EffFrame& f) {
                  t.g = Eigen::AngleAxisd(angle, random_point().normalized()).toRotationMatrix() * f.R;
                }),
            kTol);
}
TEST_F(TermCurvature, LookAt) {
  LookAt t;
  EXPECT_LT(worst_error(t, [&] { t.p = random_point(); }), kTol);
}
TEST_F(TermCurvature, EffAxisAlign) {
  EffAxisAlign t;
  EXPECT_LT(worst_error(t, [&] { t.d = random_point().normalized(); }), kTol);
}
TEST_F(TermCurvature, StandoffDist) {
  StandoffDist t;
  EXPECT_LT(worst_error(t,
                        [&] {
                          t.p = random_point();
                          t.delta = 0.3;
                        }),
            kTol);
}
TEST_F(TermCurvature, LinearTermsHaveNone) {
  Nominal a;
  MotionSmooth b;
  EXPECT_LT(worst_error(a, [&] { a.x_n = random_q(); }), kTol);
  EXPECT_LT(worst_error(b, [&] { b.prev = {random_q(), random_q(), random_q()}; }), kTol);
}
TEST_F(TermCurvature, GazeAt) {
  GazeAt t;
  EXPECT_LT(worst_error(t,
                        [&] {
                          t.p = random_point();
                          t.psi = 0.4;
                        }),
            kTol);
}
TEST_F(TermCurvature, AvoidLookAtSphere) {
  std::vector<Vec3> pts(30);
  AvoidLookAtSphere t;
  EXPECT_LT(worst_error(t,
                        [&] {
                          for (auto& p : pts) p = random_point();
                          t.points = pts;
                        }),
            kTol);
}

// The rows' Gauss-Newton part from the weights' moments is -2 sum_i w_i (J_x^T J_x + J_y^T J_y).
TEST_F(TermCurvature, AvoidOuterPartIsItsGaussNewtonPart) {
  std::vector<Vec3> pts(40);
  AvoidLookAtSphere t;
  for (int trial = 0; trial < 20; ++trial) {
    for (auto& p : pts) p = random_point(0.3);
    t.points = pts;
    EffFrame f;
    eff_frame_eval(*arm_, *kin_, site_, random_q(), f);
    VecX w(40);
    for (auto& x : w) x = std::uniform_real_distribution<double>(0, 2)(rng_);
    Curvature c;
    c.second_order = false;
    t.curvature(f, w, c);
    Mat7 gn = Mat7::Zero();
    for (int i = 0; i < 40; ++i) {
      Vec3 pe;
      Jac3 dpe;
      point_in_eff(f, pts[static_cast<size_t>(i)], pe, dpe);
      gn -= 2 * w[i] * (dpe.row(0).transpose() * dpe.row(0) + dpe.row(1).transpose() * dpe.row(1));
    }
    EXPECT_LT((curvature_total(f, c) - gn).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, gn.cwiseAbs().maxCoeff()));
    // Negative semidefinite for positive multipliers: the indefiniteness Ipopt's inertia correction meets.
    EXPECT_LT(Eigen::SelfAdjointEigenSolver<Mat7>(gn).eigenvalues().maxCoeff(), 1e-10);
  }
}

// Shapes: the distance's Hessian against differences of its gradient, at points around boxes and
// cylinders (faces, edges, corners, the cylinder's side and rim).
TEST_F(TermCurvature, ShapeDistanceHessian) {
  double worst = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Shape s;
    s.kind = trial % 2 ? Shape::Kind::Cylinder : Shape::Kind::Box;
    s.c = random_point(0.1);
    s.R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    s.half = trial % 2 ? Vec3(0.05, 0.05, 0.1) : Vec3(0.04, 0.1, 0.06);
    const Vec3 p = s.c + (random_point(0.2) - Vec3(0.5, 0, 0.6));
    const Mat3 H = shape_distance_hessian(s, p);
    Mat3 H_fd;
    const double h = 1e-7;
    Vec3 np, nm;
    for (int i = 0; i < 3; ++i) {
      shape_distance(s, p + h * Vec3::Unit(i), np);
      shape_distance(s, p - h * Vec3::Unit(i), nm);
      H_fd.col(i) = (np - nm) / (2 * h);
    }
    // Skip the rare point within h of a region boundary (the gradient jumps there).
    if ((H_fd - H_fd.transpose()).cwiseAbs().maxCoeff() > 1e-3) continue;
    worst = std::max(worst, (H - H_fd).cwiseAbs().maxCoeff() / std::max(1.0, H_fd.cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst, 1e-5);
}

// The whole arm's clearance: spheres on the last four links, random boxes and cylinders.
class ClearanceCurvature : public TermCurvature {
 protected:
  void randomise(double d_act) { randomise_clearance(d_act); }
};

TEST_F(ClearanceCurvature, ClearanceConstraint) {
  ClearanceConstraint t;
  t.set = &set_;
  EXPECT_LT(worst_error(t, [&] { randomise(0.05); }), 1e-5);
}
TEST_F(ClearanceCurvature, ArmClearance) {
  ArmClearance t;
  t.set = &set_;
  t.scale = 0.05;
  EXPECT_LT(worst_error(t, [&] { randomise(1.0); }), 1e-5);
}

// The problem's Lagrangian Hessian in the exact form against central differences of the
// Lagrangian's analytic gradient sigma grad f + J_g^T lambda; the other forms hold less.
double lagrangian_error(Problem& p, const Vec7& x, double sigma, const VecX& lambda) {
  p.eval(x);
  const Mat7 H = p.lagrangian_hessian(sigma, lambda, HessianForm::Exact);
  Mat7 H_fd;
  const double h = 1e-5;
  // J_g^T lambda, and nothing without constraints (an empty J_g has no storage: Eigen's product
  // would offset its null pointer, which UBSan rightly refuses).
  const auto grad_L = [&] {
    Vec7 g = sigma * p.gradient();
    if (p.n_constraints() > 0) g += p.g_jac().transpose() * lambda;
    return g;
  };
  for (int i = 0; i < kArmDof; ++i) {
    Vec7 xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    p.eval(xp);
    H_fd.col(i) = grad_L();
    p.eval(xm);
    H_fd.col(i) -= grad_L();
  }
  H_fd /= 2 * h;
  return (H - H_fd).cwiseAbs().maxCoeff() / std::max(1.0, H_fd.cwiseAbs().maxCoeff());
}

TEST(LagrangianHessian, SprayConstraintCycle) {
  SprayFixture s("constraint");
  Problem& p = s.problem();
  ASSERT_GT(p.n_constraints(), 10);
  std::mt19937 rng(3);
  VecX lambda(p.n_constraints());
  for (auto& l : lambda) l = std::uniform_real_distribution<double>(0, 5)(rng);
  EXPECT_LT(lagrangian_error(p, s.x_t, 0.7, lambda), 1e-6);
  // Gauss-Newton of the costs: sigma times the cost Hessian, whatever the multipliers.
  p.eval(s.x_t);
  const Mat7 gn = p.hessian();
  EXPECT_LT((p.lagrangian_hessian(0.7, lambda, HessianForm::CostsGaussNewton) - 0.7 * gn).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((p.lagrangian_hessian(0.7, lambda, HessianForm::LagrangianGaussNewton) - 0.7 * gn).cwiseAbs().maxCoeff(),
            1e-6);
}

TEST(LagrangianHessian, GraspProblem) {
  GraspFixture g;  // EffPos, EffOri, posture terms
  Problem& p = g.problem();
  EXPECT_LT(lagrangian_error(p, g.x_t, 1.3, VecX(p.n_constraints()).setZero()), 1e-6);
}

}  // namespace
}  // namespace sa

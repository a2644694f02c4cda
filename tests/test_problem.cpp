// The assembled per-cycle problem and the Ipopt backend: analytic gradient and Gauss-Newton
// Hessian, Ipopt's own derivative checker, one reference cycle per mode, and the safety of the
// command when a solve fails.
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "core/command.hpp"
#include "core/solver.hpp"
#include "fixtures.hpp"
#include "grasp/grasp_task.hpp"
#include "spray/spray_task.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

TEST(Problem, GradientMatchesFiniteDifferences) {
  SprayFixture s(Mode::Constraint);
  Problem& p = s.task->problem;
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 0.05);
  for (int trial = 0; trial < 20; ++trial) {
    Vec7 x = s.x_t;
    for (int i = 0; i < kArmDof; ++i) x[i] += n(rng);
    p.eval(x);
    const Vec7 g = p.gradient();
    const VecX c = p.g();
    const TermJac Jc = p.g_jac();
    const double h = 1e-6;
    for (int i = 0; i < kArmDof; ++i) {
      Vec7 xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      p.eval(xp);
      const double fp = p.cost();
      const VecX cp = p.g();
      p.eval(xm);
      EXPECT_NEAR(g[i], (fp - p.cost()) / (2 * h), 1e-4 * std::max(1.0, std::abs(g[i])));
      EXPECT_LT((Jc.col(i) - (cp - p.g()) / (2 * h)).cwiseAbs().maxCoeff(), 1e-5);
    }
  }
}

TEST(Problem, GaussNewtonHessianIsExactAtZeroResidual) {
  // Goals placed where the nozzle already is: every residual vanishes, so 2 J^T W J is the
  // exact Hessian and must match differences of the gradient.
  SprayFixture s(Mode::Direct, {"task.rho.nominal=0"});
  Problem& p = s.task->problem;
  ArmKin k = arm_kin_make(s.arm);
  EffFrame f;
  eff_frame_eval(s.arm, k, s.nozzle, s.x_t, f);
  s.task->set_goal(f.o + s.task->standoff.delta * f.axis(), f.axis());
  p.prepare();
  p.eval(s.x_t);
  ASSERT_LT(p.cost(), 1e-20);
  const Mat7 H = p.hessian();
  const double h = 1e-6;
  for (int i = 0; i < kArmDof; ++i) {
    Vec7 xp = s.x_t, xm = s.x_t;
    xp[i] += h;
    xm[i] -= h;
    p.eval(xp);
    const Vec7 gp = p.gradient();
    p.eval(xm);
    const Vec7 col = (gp - p.gradient()) / (2 * h);
    EXPECT_LT((H.col(i) - col).cwiseAbs().maxCoeff(), 1e-4 * std::max(1.0, H.col(i).cwiseAbs().maxCoeff()));
  }
}

// Runs Ipopt's derivative checker (first order: the Hessian is Gauss-Newton by design) and
// returns its report.
std::string ipopt_derivative_report(Problem& p, Vec7 x) {
  const auto file = std::filesystem::temp_directory_path() / "sabench_ipopt_derivative_test.txt";
  Config c;
  c.set("ipopt.derivative_test=first-order");
  c.set("ipopt.output_file=\"" + file.string() + "\"");
  c.set("ipopt.file_print_level=5");
  c.set("ipopt.max_iter=1");
  c.set("solver.time_limit=10");
  auto solver = solver_make(c);
  solver->solve(p, x);
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Problem, IpoptDerivativeCheckerOnSprayProblem) {
  SprayFixture s(Mode::Constraint);
  const std::string report = ipopt_derivative_report(s.task->problem, s.x_t);
  EXPECT_NE(report.find("No errors detected by derivative checker."), std::string::npos) << report;
}

TEST(Problem, IpoptDerivativeCheckerOnGraspProblem) {
  ModelPtr m = scene_load("grasp");
  const Arm arm = arm_make(m.get());
  const int tcp = scene_id(m.get(), mjOBJ_SITE, "tcp");
  const Vec7 x_t = arm_home(m.get(), arm);
  Config cfg;
  GraspTask task(arm, tcp, x_t, cfg);
  ArmKin k = arm_kin_make(arm);
  EffFrame f;
  eff_frame_eval(arm, k, tcp, x_t, f);
  task.set_goal(f.o + Vec3(0.05, -0.03, -0.04), Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix() * f.R);
  task.smooth.reset(x_t);
  task.problem.set_bounds(x_t, 0.02);
  const std::string report = ipopt_derivative_report(task.problem, x_t);
  EXPECT_NE(report.find("No errors detected by derivative checker."), std::string::npos) << report;
}

class ReferenceCycle : public ::testing::TestWithParam<Mode> {};

TEST_P(ReferenceCycle, SolvesWithinBoundsAndConstraintsAndReducesCost) {
  SprayFixture s(GetParam());
  Config c;
  auto solver = solver_make(c);
  Vec7 x = s.x_t;
  const SolveStats st = solver->solve(s.task->problem, x);
  ASSERT_TRUE(st.ok) << st.status;
  EXPECT_GT(st.iterations, 0);
  EXPECT_LT(st.cost, s.x_t_cost);
  EXPECT_LE(st.violation, 1e-6);
  const Problem& p = s.task->problem;
  EXPECT_TRUE((x.array() >= p.lo().array() - 1e-9).all());
  EXPECT_TRUE((x.array() <= p.hi().array() + 1e-9).all());
  EXPECT_TRUE((p.hi() - s.x_t).maxCoeff() <= s.arm.v_max.maxCoeff() * 0.02 + 1e-12);
  if (GetParam() == Mode::Constraint) {
    EXPECT_EQ(p.n_constraints(), 2 + 12);
    // The axis keeps r from every point.
    ArmKin k = arm_kin_make(s.arm);
    EffFrame f;
    eff_frame_eval(s.arm, k, s.nozzle, x, f);
    for (const Vec3& e : s.points) {
      const Vec3 pe = f.R.transpose() * (e - f.o);
      EXPECT_GE(pe.head<2>().norm(), s.task->avoid.r - 1e-6);
    }
  }
  // Warm start: solving the same problem again from its solution is not harder.
  Vec7 x2 = x;
  const SolveStats again = solver->solve(s.task->problem, x2);
  EXPECT_TRUE(again.ok);
  EXPECT_LE(again.iterations, st.iterations);
  EXPECT_LT((x2 - x).norm(), 1e-5);
}

std::string mode_test_name(const ::testing::TestParamInfo<Mode>& p) { return mode_name(p.param); }

INSTANTIATE_TEST_SUITE_P(Modes, ReferenceCycle,
                         ::testing::Values(Mode::Direct, Mode::Modulation, Mode::Constraint),
                         mode_test_name);

TEST(Safety, FailedSolveSendsTheClampedIterate) {
  SprayFixture s(Mode::Direct, {"solver.max_iter=1"});
  Config c;
  c.set("solver.max_iter=1");
  auto solver = solver_make(c);
  Vec7 x = s.x_t;
  const SolveStats st = solver->solve(s.task->problem, x);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.status, "max_iter");
  const Command cmd = command_select(s.task->problem, s.x_t, x, st);
  EXPECT_FALSE(cmd.held);
  EXPECT_TRUE(cmd.clamped);
  const Problem& p = s.task->problem;
  EXPECT_TRUE((cmd.x.array() >= p.lo().array()).all() && (cmd.x.array() <= p.hi().array()).all());
}

TEST(Safety, TimeLimitIsAFailure) {
  SprayFixture s(Mode::Constraint);
  Config c;
  c.set("solver.time_limit=1e-9");
  auto solver = solver_make(c);
  Vec7 x = s.x_t;
  const SolveStats st = solver->solve(s.task->problem, x);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.status, "time_limit");
}

TEST(Safety, NonFiniteSolutionIsNeverSent) {
  SprayFixture s(Mode::Direct);
  SolveStats ok;
  ok.ok = true;
  Vec7 bad = s.x_t;
  bad[3] = std::nan("");
  const Command cmd = command_select(s.task->problem, s.x_t, bad, ok);
  EXPECT_TRUE(cmd.held);
  EXPECT_EQ(cmd.x, s.x_t);
  // And a finite solution outside the cycle's bounds is clamped into them.
  Vec7 far = s.x_t + Vec7::Constant(1.0);
  const Command clamped = command_select(s.task->problem, s.x_t, far, ok);
  EXPECT_FALSE(clamped.held);
  EXPECT_TRUE((clamped.x - s.task->problem.hi()).cwiseAbs().maxCoeff() < 1e-15);
}

TEST(Safety, UnknownIpoptOptionIsAnInputError) {
  Config c;
  c.set("ipopt.no_such_option=1");
  EXPECT_THROW(solver_make(c), InputError);
  Config c2;
  c2.set("ipopt.max_iter=\"many\"");
  EXPECT_THROW(solver_make(c2), InputError);
}

}  // namespace
}  // namespace sa

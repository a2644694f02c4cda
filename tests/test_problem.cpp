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
  SprayFixture s("constraint");
  Problem& p = s.problem();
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
  SprayFixture s("direct", {"task.rho.nominal=0"});
  Problem& p = s.problem();
  ArmKin k = arm_kin_make(s.arm);
  EffFrame f;
  eff_frame_eval(s.arm, k, s.nozzle, s.x_t, f);
  s.task->set_target(f.o + s.task->standoff.delta * f.axis(), f.axis());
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
  auto solver =
      solver_make(solver_params({"ipopt.derivative_test=first-order", "ipopt.output_file=\"" + file.string() + "\"",
                                 "ipopt.file_print_level=5", "ipopt.max_iter=1"}));
  solver->solve(p, x);
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Problem, IpoptDerivativeCheckerOnSprayProblem) {
  SprayFixture s("constraint");
  const std::string report = ipopt_derivative_report(s.problem(), s.x_t);
  EXPECT_NE(report.find("No errors detected by derivative checker."), std::string::npos) << report;
}

TEST(Problem, IpoptDerivativeCheckerOnGraspProblem) {
  GraspFixture g;
  const std::string report = ipopt_derivative_report(g.problem(), g.x_t);
  EXPECT_NE(report.find("No errors detected by derivative checker."), std::string::npos) << report;
}

class ReferenceCycle : public ::testing::TestWithParam<const char*> {};

TEST_P(ReferenceCycle, SolvesWithinBoundsAndConstraintsAndReducesCost) {
  SprayFixture s(GetParam());
  auto solver = solver_make(solver_params());
  Vec7 x = s.x_t;
  const SolveStats st = solver->solve(s.problem(), x);
  ASSERT_TRUE(st.ok) << st.status;
  EXPECT_GT(st.iterations, 0);
  EXPECT_LT(st.cost, s.x_t_cost);
  EXPECT_LE(st.violation, 1e-6);
  const Problem& p = s.problem();
  EXPECT_TRUE((x.array() >= p.lo().array() - 1e-9).all());
  EXPECT_TRUE((x.array() <= p.hi().array() + 1e-9).all());
  EXPECT_TRUE((p.hi() - s.x_t).maxCoeff() <= s.arm.v_max.maxCoeff() * 0.02 + 1e-12);
  if (std::string(GetParam()) == "constraint") {
    EXPECT_EQ(p.n_constraints(), 2 + 12);
    // The axis keeps r from every point.
    ArmKin k = arm_kin_make(s.arm);
    EffFrame f;
    eff_frame_eval(s.arm, k, s.nozzle, x, f);
    for (const Vec3& e : s.points) {
      const Vec3 pe = f.R.transpose() * (e - f.o);
      EXPECT_GE(pe.head<2>().norm(), s.avoid->avoid().r - 1e-6);
    }
  }
  // Warm start: solving the same problem again from its solution is not harder.
  Vec7 x2 = x;
  const SolveStats again = solver->solve(s.problem(), x2);
  EXPECT_TRUE(again.ok);
  EXPECT_LE(again.iterations, st.iterations);
  EXPECT_LT((x2 - x).norm(), 1e-5);
}

std::string mode_test_name(const ::testing::TestParamInfo<const char*>& p) { return p.param; }

INSTANTIATE_TEST_SUITE_P(Modes, ReferenceCycle, ::testing::Values("direct", "modulation", "constraint"),
                         mode_test_name);

TEST(Safety, FailedSolveSendsTheClampedIterate) {
  SprayFixture s("direct", {"solver.max_iter=1"});
  auto solver = solver_make(solver_params({"solver.max_iter=1"}));
  Vec7 x = s.x_t;
  const SolveStats st = solver->solve(s.problem(), x);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.status, "max_iter");
  const Command cmd = command_select(s.problem(), s.x_t, x, st);
  EXPECT_FALSE(cmd.held);
  EXPECT_TRUE(cmd.clamped);
  const Problem& p = s.problem();
  EXPECT_TRUE((cmd.x.array() >= p.lo().array()).all() && (cmd.x.array() <= p.hi().array()).all());
}

TEST(Safety, TimeLimitIsAFailure) {
  SprayFixture s("constraint");
  auto solver = solver_make(solver_params({"solver.time_limit=1e-9"}));
  Vec7 x = s.x_t;
  const SolveStats st = solver->solve(s.problem(), x);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.status, "time_limit");
}

TEST(Safety, NonFiniteSolutionIsNeverSent) {
  SprayFixture s("direct");
  SolveStats ok;
  ok.ok = true;
  Vec7 bad = s.x_t;
  bad[3] = std::nan("");
  const Command cmd = command_select(s.problem(), s.x_t, bad, ok);
  EXPECT_TRUE(cmd.held);
  EXPECT_EQ(cmd.x, s.x_t);
  // And a finite solution outside the cycle's bounds is clamped into them.
  Vec7 far = s.x_t + Vec7::Constant(1.0);
  const Command clamped = command_select(s.problem(), s.x_t, far, ok);
  EXPECT_FALSE(clamped.held);
  EXPECT_TRUE((clamped.x - s.problem().hi()).cwiseAbs().maxCoeff() < 1e-15);
}

TEST(Safety, UnknownIpoptOptionIsAnInputError) {
  EXPECT_THROW(solver_params({"ipopt.no_such_option=1"}), InputError);
  EXPECT_THROW(solver_params({"ipopt.max_iter=\"many\""}), InputError);
}

// Issue 16: an option value Ipopt accepts but this build cannot honour fails before any run, and
// the probe solve that finds it writes no output file.
TEST(Safety, AnOptionTheBackendCannotHonourIsAnInputError) {
  const auto file = std::filesystem::temp_directory_path() / "sabench_ipopt_probe_output.txt";
  std::filesystem::remove(file);
  try {
    solver_make(solver_params({"ipopt.linear_solver=ma57", "ipopt.output_file=\"" + file.string() + "\""}));
    ADD_FAILURE() << "no error for linear_solver = ma57";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ipopt.linear_solver = \"ma57\""), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(file));
}

// Issue 12: Term::dim() may change between cycles, a cost's too; the problem resizes with it.
struct GrowingCost final : Term {
  int rows = 1;
  const char* name() const override { return "GrowingCost"; }
  int dim() const override { return rows; }
  void eval(const EffFrame& f, Eigen::Ref<VecX> phi, Eigen::Ref<TermJac> J) const override {
    for (int i = 0; i < rows; ++i) {
      phi[i] = f.x[i % kArmDof] - 0.1 * i;
      J.row(i).setZero();
      J(i, i % kArmDof) = 1;
    }
  }
};

TEST(Problem, ACostWhoseRowsGrowIsResizedAndRowsMayNotChangeWithinASolve) {
  SprayFixture s("direct");
  GrowingCost grow;
  Problem p(s.arm, s.nozzle);
  p.add_cost(grow, 1.0);
  p.set_bounds(s.x_t, 0.02);
  for (int rows : {1, 5, 40, 3, 200}) {
    grow.rows = rows;
    p.prepare();
    p.eval(s.x_t);
    double cost = 0;
    for (int i = 0; i < rows; ++i) cost += std::pow(s.x_t[i % kArmDof] - 0.1 * i, 2);
    EXPECT_NEAR(p.cost(), cost, 1e-9 * cost) << rows;
    Vec7 grad = Vec7::Zero();
    for (int i = 0; i < rows; ++i) grad[i % kArmDof] += 2 * (s.x_t[i % kArmDof] - 0.1 * i);
    EXPECT_LT((p.gradient() - grad).cwiseAbs().maxCoeff(), 1e-9) << rows;
  }
  // cppcheck-suppress redundantAssignment ; p reads it through its reference to grow
  grow.rows = 400;  // without prepare(): refused, never written past the buffers
  EXPECT_THROW(p.eval(s.x_t + Vec7::Constant(1e-3)), std::logic_error);
}

}  // namespace
}  // namespace sa

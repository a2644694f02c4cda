// Ipopt's Hessian variants (solver.hessian, docs/ipopt-hessian.md): the key's bad value, Ipopt's
// own second-order derivative checker clean on short runs of every mode of both experiments with
// the exact Lagrangian Hessian (and not clean without the rows' curvature: the check can fail),
// and the variants reaching the same optimum.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/solver.hpp"
#include "fixtures.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

TEST(SolverHessian, BadValueIsAnInputErrorNamingTheKey) {
  try {
    solver_params({"solver.hessian=\"newton\""});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.hessian"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exact"), std::string::npos) << e.what();
  }
}

struct Checked {
  int clean = 0, dirty = 0;
  std::string first_flagged;
};

// Counts Ipopt's derivative-checker verdicts in its output file (one per solve).
Checked read_checks(const std::string& file) {
  std::ifstream in(file);
  Checked c;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("No errors detected by derivative checker") != std::string::npos) ++c.clean;
    if (line.find("Derivative checker detected") != std::string::npos) ++c.dirty;
    if (c.first_flagged.empty() && line.rfind("*", 0) == 0) c.first_flagged = line;
  }
  return c;
}

std::vector<std::string> checker_sets(const std::string& hessian, const std::string& file) {
  // At the solve's own start point (no random perturbation), every solve of the run. Tolerance
  // 1e-3 instead of 1e-4: the cost Hessian's entries reach 1.7e4 (MotionSmooth), so the checker's
  // forward differences (step 1e-8) carry eps |grad f| / 1e-8 ~ 2e-4 of roundoff (measured: the
  // entries it flags at 1e-4 have that size whatever the variant); a missing curvature term is
  // off by O(1) relative (the costs' Gauss-Newton Hessian: 0.99).
  return {"solver.hessian=\"" + hessian + "\"",
          "ipopt.derivative_test=\"second-order\"",
          "ipopt.derivative_test_tol=1e-3",
          "ipopt.point_perturbation_radius=0",
          "ipopt.output_file=\"" + file + "\"",
          "ipopt.file_print_level=5",
          "solver.time_limit=0"};
}

Checked spray_checks(const std::string& mode, const std::string& hessian) {
  const std::string dir = (fs::temp_directory_path() / ("sabench_hess_spray_" + mode + "_" + hessian)).string();
  fs::remove_all(dir);
  const std::string file = dir + ".ipopt.txt";
  fs::remove(file);
  Config c;
  c.set("render.enabled=false");
  c.set("mode=\"" + mode + "\"");
  for (const auto& s : checker_sets(hessian, file)) c.set(s);
  // A short job in which the constraint binds: one row of 40 points, then the next row's start.
  for (const char* s : {"operator.points=40", "operator.rows=2", "run.approach_cycles=20"}) c.set(s);
  Settings s = experiment_settings("spray", c);
  experiment_run("spray", s, 1, dir);
  return read_checks(file);
}

class SprayChecker : public ::testing::TestWithParam<const char*> {};

TEST_P(SprayChecker, ExactHessianIsClean) {
  const Checked c = spray_checks(GetParam(), "exact");
  std::printf("[ %s ] derivative checker: %d clean, %d with errors %s\n", GetParam(), c.clean, c.dirty,
              c.first_flagged.c_str());
  EXPECT_GT(c.clean, 30);
  EXPECT_EQ(c.dirty, 0) << c.first_flagged;
}

INSTANTIATE_TEST_SUITE_P(Modes, SprayChecker, ::testing::Values("direct", "modulation", "constraint"),
                         [](const auto& p) { return std::string(p.param); });

// Without the rows' curvature the checker sees the difference (the check can fail).
TEST(SprayChecker, CostsGaussNewtonIsNotExact) {
  const Checked c = spray_checks("constraint", "gauss_newton_costs");
  EXPECT_GT(c.dirty, 0);
}

Checked grasp_checks(const std::string& mode, const std::string& hessian) {
  const std::string file =
      (fs::temp_directory_path() / ("sabench_hess_grasp_" + mode + "_" + hessian + ".txt")).string();
  fs::remove(file);
  Config c;
  c.set("mode=\"" + mode + "\"");
  c.set("solver.backend=\"ipopt\"");  // the grasping experiment's default is SLSQP
  c.set("task.objects=1");
  c.set("run.time_limit=3");
  c.set("render.enabled=false");
  for (const auto& s : checker_sets(hessian, file)) c.set(s);
  Settings s = experiment_settings("grasp", c);
  const auto g = grasp_setup(s);
  GraspTrial trial(*g, s, 1);
  trial.run(1, 1);
  return read_checks(file);
}

class GraspChecker : public ::testing::TestWithParam<const char*> {};

// Every solve clean, the grasping runs' costs included (EffOri's analytic curvature, ArmClearance
// in modulation, the clearance rows in constraint). Grasping's direct and modulation problems have
// no rows (m = 0): eval_h used to give the costs' Gauss-Newton Hessian there, which the checker
// flagged (obj_hess[0,0] 6471.9 against 6437.3).
TEST_P(GraspChecker, ExactHessianIsClean) {
  const Checked c = grasp_checks(GetParam(), "exact");
  std::printf("[ %s ] derivative checker: %d clean, %d with errors %s\n", GetParam(), c.clean, c.dirty,
              c.first_flagged.c_str());
  EXPECT_GT(c.clean, 50);
  EXPECT_EQ(c.dirty, 0) << c.first_flagged;
}

INSTANTIATE_TEST_SUITE_P(Modes, GraspChecker, ::testing::Values("direct", "modulation", "constraint"),
                         [](const auto& p) { return std::string(p.param); });

// Without the costs' second-order term (EffPos and EffOri keep a residual while the effector
// follows the command) the checker sees the difference in a problem without rows.
TEST(GraspChecker, CostsGaussNewtonIsNotExact) {
  const Checked c = grasp_checks("direct", "gauss_newton_costs");
  EXPECT_GT(c.dirty, 0);
}

// On the reference constraint cycle (a ring of avoid points about the target: a non-convex
// feasible set) the variants with the rows' curvature agree with each other and Ipopt's
// quasi-Newton; the costs' Gauss-Newton Hessian stops at another KKT point of higher cost (measured:
// 17.600 against 17.210), so it is only checked to be no better.
TEST(SolverHessian, VariantsReachTheSameOptimum) {
  SprayFixture s("constraint");
  Vec7 ref = s.x_t;
  double ref_cost = 0, gn_cost = 0;
  for (const char* h : {"exact", "lagrangian_gn", "limited_memory", "gauss_newton_costs"}) {
    auto solver = solver_make(solver_params({std::string("solver.hessian=\"") + h + "\"", "solver.time_limit=10"}));
    Vec7 x = s.x_t;
    const SolveStats st = solver->solve(s.problem(), x);
    ASSERT_TRUE(st.ok) << h << ": " << st.status;
    EXPECT_LE(st.violation, 1e-6) << h;
    std::printf("[ %s ] %d iterations, cost %.9e\n", h, st.iterations, st.cost);
    if (std::string(h) == "exact") ref = x, ref_cost = st.cost;
    else if (std::string(h) == "gauss_newton_costs") gn_cost = st.cost;
    else EXPECT_LT((x - ref).cwiseAbs().maxCoeff(), 2e-5) << h;
  }
  EXPECT_LE(ref_cost, gn_cost * (1 + 1e-9));
}

}  // namespace
}  // namespace sa

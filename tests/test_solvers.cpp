// The solver backends against each other: SLSQP (NLopt) and Ipopt reach the same optimum on the
// reference cycles of every mode and on a grasp problem, both within bounds and constraints; the
// SLSQP limits, status words and options.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "core/solver.hpp"
#include "fixtures.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

std::unique_ptr<Solver> make(const std::string& backend, std::vector<std::string> sets = {}) {
  sets.insert(sets.begin(), "solver.backend=\"" + backend + "\"");
  return solver_make(solver_params(sets));
}

bool within_bounds(const Problem& p, const Vec7& x) {
  return (x.array() >= p.lo().array()).all() && (x.array() <= p.hi().array()).all();
}

struct Solved {
  Vec7 x;
  SolveStats s;
};

Solved solve(Solver& solver, Problem& p, const Vec7& x0) {
  Solved r{x0, {}};
  r.s = solver.solve(p, r.x);
  return r;
}

// Both backends from the same warm start; checks feasibility of each and agreement of the two.
// Tolerances from measurements on these problems (printed below): |x_slsqp - x_ipopt| was at most
// 2e-6 rad with Ipopt's tol 1e-6 and SLSQP's ftol_rel 1e-10; the bound below leaves a factor of
// about 10 over that.
// The cost: where no constraint is active the cost is flat at the optimum and the two agreed to
// 2e-9 relative. Where one is active it is not: the cost changes at first order along the
// constraint normal, and the backends stop at slightly different distances from the constraint
// (Ipopt relaxes constraint bounds by its bound_relax_factor 1e-8 and returned a point 9.9e-9 m^2
// outside an avoid constraint; SLSQP's was exact). On the constraint reference cycle a
// tight-tolerance Ipopt (tol 1e-12, bound_relax_factor 0) lands within 1e-14 rad of SLSQP's point
// and 1e-7 rad from default Ipopt's, with a cost difference of 8e-6 relative: first order, the
// gradient times the distance. So the cost is checked against that first-order bound, twice the
// gradient's norm times |dx|, plus the flat part.
void expect_same_optimum(Problem& p, const Vec7& x0, const char* what) {
  // About the optimum, not the real-time budget: under the shared machine's load the grasp problem's
  // 16 Ipopt iterations from a cold start came close to the 20 ms of thread CPU.
  auto ipopt = make("ipopt", {"solver.time_limit=10"});
  auto slsqp = make("slsqp", {"solver.time_limit=10"});
  const Solved a = solve(*ipopt, p, x0);
  const Solved b = solve(*slsqp, p, x0);
  ASSERT_TRUE(a.s.ok) << a.s.status;
  ASSERT_TRUE(b.s.ok) << b.s.status;
  // SLSQP keeps its iterates inside the box; Ipopt's interior point may touch it to rounding.
  EXPECT_TRUE(within_bounds(p, b.x));
  EXPECT_LE(a.s.violation, 1e-6);
  EXPECT_LE(b.s.violation, 1e-8);
  if (a.s.cost < b.s.cost * (1 - 1e-3)) {
    // The constraint cycle's ring of avoid points makes the feasible set non-convex: with the exact
    // Lagrangian Hessian (solver.hessian, docs/ipopt-hessian.md) Ipopt stops at another KKT point,
    // of lower cost (measured 17.210 against SLSQP's 17.600). Then only "no worse" is checked.
    std::printf("[ %s ] ipopt reached a lower KKT point: cost %.6e against slsqp %.6e\n", what, a.s.cost, b.s.cost);
    return;
  }
  const double dx = (b.x - a.x).cwiseAbs().maxCoeff();
  const double dcost = std::abs(b.s.cost - a.s.cost) / std::max(std::abs(a.s.cost), 1e-12);
  std::printf(
      "[ %s ] ipopt %d iterations, slsqp %d evaluations; max|dx| %.2e rad, rel. cost diff %.2e, "
      "cost %.6e\n",
      what, a.s.iterations, b.s.iterations, dx, dcost, a.s.cost);
  ::testing::Test::RecordProperty("ipopt_iterations", a.s.iterations);
  ::testing::Test::RecordProperty("slsqp_evaluations", b.s.iterations);
  EXPECT_LT(dx, 2e-5);
  p.eval(b.x);
  const double first_order = 2 * p.gradient().norm() * (b.x - a.x).norm();
  EXPECT_LT(std::abs(b.s.cost - a.s.cost), first_order + 2e-8 * std::max(std::abs(a.s.cost), 1e-12))
      << "rel. " << dcost;
}

class SameOptimum : public ::testing::TestWithParam<const char*> {};

TEST_P(SameOptimum, OnTheSprayReferenceCycle) {
  SprayFixture s(GetParam());
  Problem& p = s.problem();
  expect_same_optimum(p, s.x_t, GetParam());
  if (std::string(GetParam()) == "constraint") {
    // The points sit where the axis wants to go: some avoid constraints must be active.
    auto slsqp = make("slsqp");
    const Solved b = solve(*slsqp, p, s.x_t);
    p.eval(b.x);
    int active = 0;
    for (Eigen::Index j = 2; j < p.g().size(); ++j) active += p.g()[j] > -1e-6;
    EXPECT_GT(active, 0);
  }
}

std::string mode_test_name(const ::testing::TestParamInfo<const char*>& p) { return p.param; }

INSTANTIATE_TEST_SUITE_P(Modes, SameOptimum, ::testing::Values("direct", "modulation", "constraint"), mode_test_name);

TEST(SameOptimum, OnAGraspProblem) {
  GraspFixture g;
  expect_same_optimum(g.problem(), g.x_t, "grasp");
}

TEST(Slsqp, WarmStartFromTheSolutionIsNotHarder) {
  SprayFixture s("constraint");
  auto solver = make("slsqp");
  const Solved first = solve(*solver, s.problem(), s.x_t);
  ASSERT_TRUE(first.s.ok) << first.s.status;
  const Solved again = solve(*solver, s.problem(), first.x);
  EXPECT_TRUE(again.s.ok) << again.s.status;
  EXPECT_LE(again.s.iterations, first.s.iterations);
  EXPECT_LT((again.x - first.x).norm(), 1e-5);
}

TEST(Slsqp, ConstraintCountChangesBetweenSolves) {
  // The nlopt_opt is reused while the number of rows stays and rebuilt when it changes: each
  // solve must match a fresh solver on the same problem.
  SprayFixture s("constraint");
  Problem& p = s.problem();
  auto reused = make("slsqp");
  for (int n : {12, 13, 13, 5, 0, 12}) {
    std::vector<Vec3> points(s.points.begin(), s.points.begin() + std::min(n, 12));
    if (n == 13) points.push_back(s.points[0] + Vec3(0, 0, 0.2));
    s.avoid->avoid().points = points;  // a view: points outlives the solves below
    const Solved a = solve(*reused, p, s.x_t);
    EXPECT_EQ(p.n_constraints(), 2 + n);
    const Solved b = solve(*make("slsqp"), p, s.x_t);
    EXPECT_TRUE(a.s.ok) << n << ": " << a.s.status;
    EXPECT_EQ(a.x, b.x) << n;
    EXPECT_EQ(a.s.iterations, b.s.iterations) << n;
  }
}

TEST(Slsqp, IterationLimitIsAFailure) {
  SprayFixture s("direct");
  auto solver = make("slsqp", {"solver.max_iter=2"});
  const Solved r = solve(*solver, s.problem(), s.x_t);
  EXPECT_FALSE(r.s.ok);
  EXPECT_EQ(r.s.status, "max_iter");
  EXPECT_EQ(r.s.iterations, 2);
  EXPECT_TRUE(within_bounds(s.problem(), r.x));
}

TEST(Slsqp, TimeLimitIsAFailure) {
  SprayFixture s("constraint");
  auto solver = make("slsqp", {"solver.time_limit=1e-9"});
  const Solved r = solve(*solver, s.problem(), s.x_t);
  EXPECT_FALSE(r.s.ok);
  EXPECT_EQ(r.s.status, "time_limit");
  EXPECT_EQ(r.s.iterations, 1);  // stopped in the first objective evaluation
  EXPECT_TRUE(r.x.allFinite());
}

TEST(Slsqp, WarmStartOutsideTheBoundsIsClamped) {
  SprayFixture s("direct");
  auto solver = make("slsqp");
  const Solved r = solve(*solver, s.problem(), s.x_t + Vec7::Constant(1.0));
  EXPECT_TRUE(r.s.ok) << r.s.status;
  EXPECT_TRUE(within_bounds(s.problem(), r.x));
}

TEST(Slsqp, SelectedByNameWithItsOptions) {
  EXPECT_STREQ(make("slsqp")->name(), "slsqp");
  EXPECT_STREQ(make("ipopt")->name(), "ipopt");
  EXPECT_STREQ(make("slsqp", {"slsqp.ftol_rel=1e-8", "slsqp.xtol_rel=0", "slsqp.ftol_abs=1e-12", "slsqp.xtol_abs=1e-9",
                              "slsqp.constraint_tol=1e-7"})
                   ->name(),
               "slsqp");
  EXPECT_THROW(make("snopt"), InputError);
}

TEST(Slsqp, UnknownOrBadOptionIsAnInputError) {
  EXPECT_THROW(make("slsqp", {"slsqp.no_such_option=1"}), InputError);
  EXPECT_THROW(make("slsqp", {"slsqp.ftol_rel=\"tight\""}), InputError);
  EXPECT_THROW(make("slsqp", {"slsqp.xtol_rel=-1"}), InputError);
}

}  // namespace
}  // namespace sa

// Constraint screening (spray/avoid_screen.hpp): a point left out is satisfied everywhere in the
// cycle's box (checked at random states and at the box corners), and the screened problem has the
// full problem's solution with either backend; so has the working set.
#include <random>

#include <gtest/gtest.h>

#include "spray/avoid_screen.hpp"
#include "core/solver.hpp"
#include "fixtures.hpp"

namespace sa {
namespace {

// Points on the wall plane through p_t (the fixture's ring, plus n spread over 0.6 x 0.5 m, none
// within `clear` of where the nozzle aims at x_t).
History history_around(const SprayFixture& s, int n, uint32_t seed, double clear = 0) {
  History h(0, 0.06);
  for (const Vec3& p : s.points) h.add(p);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  ArmKin k = arm_kin_make(s.arm);
  EffFrame f;
  eff_frame_eval(s.arm, k, s.nozzle, s.x_t, f);
  const Vec3 c = f.o + s.task->standoff.delta * f.axis();
  while (h.size() < static_cast<int>(s.points.size()) + n) {
    const Vec3 e = c + 0.6 * u(rng) * f.R.col(0) + 0.5 * u(rng) * f.R.col(1);
    if ((e - c).norm() >= clear) h.add(e);
  }
  return h;
}

double axis_distance(const EffFrame& f, const Vec3& e) {
  const Vec3 pe = f.R.transpose() * (e - f.o);
  return std::hypot(pe.x(), pe.y());
}

TEST(AvoidScreen, LeftOutPointsAreSatisfiedEverywhereInTheBox) {
  SprayFixture s("constraint");
  const History h = history_around(s, 2000, 3);
  const double r = s.avoid->avoid().r;
  AvoidScreen screen(s.arm, s.nozzle);
  ArmKin k = arm_kin_make(s.arm);
  EffFrame f;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  int left_out_total = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // A state near home, its cycle box as the problem builds it.
    Vec7 x_t = s.x_t;
    for (int i = 0; i < kArmDof; ++i) x_t[i] += 0.2 * (u(rng) - 0.5);
    Problem& p = s.problem();
    p.set_bounds(x_t, 0.02);
    const auto kept = screen.select(h, r, x_t, p.lo(), p.hi());
    std::vector<bool> is_kept(h.size(), false);
    for (const Vec3& e : kept)
      for (int i = 0; i < h.size(); ++i)
        if (h.points()[i] == e) is_kept[i] = true;
    int left_out = 0;
    for (int i = 0; i < h.size(); ++i) left_out += !is_kept[i];
    left_out_total += left_out;
    // Random states and the corners of the box: no left-out point within r of the axis.
    for (int sample = 0; sample < 300; ++sample) {
      Vec7 x;
      for (int i = 0; i < kArmDof; ++i)
        x[i] =
            sample < 128 ? ((sample >> i) & 1 ? p.hi()[i] : p.lo()[i]) : p.lo()[i] + u(rng) * (p.hi()[i] - p.lo()[i]);
      eff_frame_eval(s.arm, k, s.nozzle, x, f);
      for (int i = 0; i < h.size(); ++i)
        if (!is_kept[i]) {
          ASSERT_GE(axis_distance(f, h.points()[i]), r) << "trial " << trial << " point " << i;
        }
    }
  }
  // The test means something only if screening drops points.
  EXPECT_GT(left_out_total, 20 * 300);
}

TEST(AvoidScreen, GivesTheFullSetsSolution) {
  for (const char* backend : {"ipopt", "slsqp"}) {
    SprayFixture s("constraint");
    // Spread points cover the whole wall at 3 cm radius beyond a few hundred (no feasible aim point
    // is left): 300, none within 8 cm of the aim point, so the ring of the fixture stays the
    // active set.
    const History h = history_around(s, 300, 5, 0.08);
    Problem& p = s.problem();
    const SolverParams c = solver_params({std::string("solver.backend=\"") + backend + "\"", "solver.max_iter=1000"});
    auto full_solver = solver_make(c), screened_solver = solver_make(c);
    s.avoid->avoid().points = h.points();
    Vec7 x_full = s.x_t;
    const SolveStats full = full_solver->solve(p, x_full);
    AvoidScreen screen(s.arm, s.nozzle);
    p.set_bounds(s.x_t, 0.02);
    s.avoid->avoid().points = screen.select(h, s.avoid->avoid().r, s.x_t, p.lo(), p.hi());
    const int rows = static_cast<int>(s.avoid->avoid().points.size());
    Vec7 x_screened = s.x_t;
    const SolveStats screened = screened_solver->solve(p, x_screened);
    ASSERT_TRUE(full.ok) << backend << " " << full.status;
    ASSERT_TRUE(screened.ok) << backend << " " << screened.status;
    EXPECT_LT(rows, h.size()) << backend;  // measured: 210 of 312 (the box lets the axis sweep most of the wall)
    EXPECT_LT((x_full - x_screened).cwiseAbs().maxCoeff(), 1e-6) << backend;
    // Every point of the full set holds at the screened solution.
    s.avoid->avoid().points = h.points();
    p.prepare();
    p.eval(x_screened);
    EXPECT_LE(p.violation(), 1e-6) << backend;
    std::printf("[ %s ] %d of %d rows, iterations full %d screened %d, max|dx| %.2e\n", backend, rows, h.size(),
                full.iterations, screened.iterations, (x_full - x_screened).cwiseAbs().maxCoeff());
  }
}

// The working set (AvoidConstraint, task.avoid_screening = "working_set") against the full set. Its solution is
// feasible for every point and leaves out only inactive ones, so it is a KKT point of the full set. With SLSQP (an
// active-set QP, on which inactive rows have no effect) it is the full set's solution exactly. Ipopt's log barrier
// feels every row, inactive ones too, so its path depends on the rows: on the fixture (a ring of points around the
// goal, two local optima on the circle the aim must stay outside) the full set took 45 iterations into the other
// optimum (cost 17.21), the working set and SLSQP either way end at 17.60. So Ipopt's working-set solution is checked
// against SLSQP's full-set one. Histories: the fixture's ring plus spread points (the working set at the warm start is
// final), and one point beyond the near margin at the warm start that the aim runs into (a re-solve).
TEST(AvoidConstraint, TheWorkingSetGivesAKktPointOfTheFullSet) {
  struct Case {
    const char* what;
    int n;
    uint32_t seed;
    double clear;
  };
  for (const Case& k : {Case{"ring + 300", 300, 5, 0.08}, Case{"ring + 150", 150, 7, 0.045}, Case{"ahead", -1, 0, 0}}) {
    for (const char* backend : {"slsqp", "ipopt"}) {
      SprayFixture s("constraint");
      History h = k.n >= 0 ? history_around(s, k.n, k.seed, k.clear) : History(0, 0.06);
      if (k.n < 0) {
        // The aim runs from p0 towards p_t = p0 + 4 cm along R.col(0): a point 4.5 cm ahead is
        // beyond r + kNear = 4 cm at the warm start and within r of the aim once it moves.
        ArmKin kin = arm_kin_make(s.arm);
        EffFrame f;
        eff_frame_eval(s.arm, kin, s.nozzle, s.x_t, f);
        h.add(f.o + s.task->standoff.delta * f.axis() + 0.045 * f.R.col(0));
      }
      Problem& p = s.problem();
      const SolverParams c = solver_params({std::string("solver.backend=\"") + backend + "\"", "solver.max_iter=1000"});
      auto full_solver = solver_make(c), working_solver = solver_make(c);
      AvoidConstraint& working = *s.avoid;  // the task's rows: the working set by default
      s.avoid->avoid().points = h.points();
      Vec7 x_full = s.x_t;
      const SolveStats full = full_solver->solve(p, x_full);
      working.set_history(h);
      Vec7 x_work = s.x_t;
      const SolveStats work = working.solve(p, *working_solver, x_work);
      const int rows = static_cast<int>(s.avoid->avoid().points.size());
      ASSERT_TRUE(full.ok) << backend << " " << full.status;
      ASSERT_TRUE(work.ok) << backend << " " << work.status;
      if (k.n >= 0) {
        EXPECT_LT(rows, h.size()) << backend;
      } else {
        EXPECT_EQ(working.rounds(), 2) << backend;
      }
      if (std::string(backend) == "slsqp") {
        // One round: the same QPs as the full set's. A re-solve starts from the first solution, another
        // path to the optimum: SameOptimum's bound (measured 2.5e-8 rad).
        EXPECT_LT((x_full - x_work).cwiseAbs().maxCoeff(), working.rounds() == 1 ? 1e-12 : 2e-5) << k.what;
      }
      // Each backend's working set reaches its own full set's point. Not the other backend's: the
      // feasible set is not convex, and with the exact Lagrangian Hessian Ipopt stops at a point of
      // lower cost than SLSQP's on the ring cases (17.21 against 17.60, docs/ipopt-hessian.md).
      EXPECT_LT((x_full - x_work).cwiseAbs().maxCoeff(), 2e-5) << backend << " " << k.what;  // SameOptimum's bound
      s.avoid->avoid().points = h.points();
      p.prepare();
      p.eval(x_work);
      EXPECT_LE(p.violation(), 1e-6) << backend;
      std::printf(
          "[ %s, %s ] %d of %d rows, %d rounds, iterations full %d working set %d, cost %.9g vs %.9g, "
          "max|dx| %.2e\n",
          backend, k.what, rows, h.size(), working.rounds(), full.iterations, work.iterations, full.cost, work.cost,
          (x_full - x_work).cwiseAbs().maxCoeff());
    }
  }
}

}  // namespace
}  // namespace sa

namespace sa {
namespace {

// The working set's checks visit only the cells near the axis: the cube about the axis's part in
// the history's box when that is smaller than the box (points on a wall, however wide), every
// occupied cell otherwise (points filling a volume the axis runs through). Both give the full set's
// solution (SLSQP): a history spread over 4 x 4 m of the wall plane, and one filling a
// 0.6 x 0.5 x 0.6 m volume about the aim, with the fixture's ring in both and nothing within 8 cm of
// the axis at x_t.
TEST(AvoidConstraint, TheWorkingSetFindsItsPointsOnAWideWallAndInAVolume) {
  for (const bool volume : {false, true}) {
    SprayFixture s("constraint");
    ArmKin k = arm_kin_make(s.arm);
    EffFrame f;
    eff_frame_eval(s.arm, k, s.nozzle, s.x_t, f);
    const Vec3 c = f.o + s.task->standoff.delta * f.axis();
    History h(0, 0.06);
    for (const Vec3& p : s.points) h.add(p);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    while (h.size() < static_cast<int>(s.points.size()) + 3000) {
      const Vec3 e = volume ? Vec3(c + 0.6 * u(rng) * f.R.col(0) + 0.5 * u(rng) * f.R.col(1) + 0.6 * u(rng) * f.axis())
                            : Vec3(c + 4 * u(rng) * f.R.col(0) + 4 * u(rng) * f.R.col(1));
      if (axis_distance(f, e) >= 0.08) h.add(e);
    }
    const SolverParams sp = solver_params({"solver.backend=\"slsqp\"", "solver.max_iter=1000"});
    auto full_solver = solver_make(sp), working_solver = solver_make(sp);
    Problem& p = s.problem();
    s.avoid->avoid().points = h.points();
    Vec7 x_full = s.x_t;
    ASSERT_TRUE(full_solver->solve(p, x_full).ok);
    s.avoid->set_history(h);
    Vec7 x_work = s.x_t;
    ASSERT_TRUE(s.avoid->solve(p, *working_solver, x_work).ok);
    EXPECT_LT(static_cast<int>(s.avoid->avoid().points.size()), 100) << volume;
    EXPECT_LT((x_full - x_work).cwiseAbs().maxCoeff(), s.avoid->rounds() == 1 ? 1e-12 : 2e-5) << volume;
    s.avoid->avoid().points = h.points();
    p.prepare();
    p.eval(x_work);
    EXPECT_LE(p.violation(), 1e-6) << volume;
  }
}

}  // namespace
}  // namespace sa

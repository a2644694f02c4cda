// Input modulation, eq. (3)-(5): a hand-computed example, the logging delay, and the fast g_A
// against the paper's direct sum over a random history of 10^5 points.
#include <random>

#include <gtest/gtest.h>

#include "arbiter/arbiter.hpp"
#include "core/modulation.hpp"
#include "harness/experiments.hpp"

namespace sa {
namespace {

TEST(Modulation, HandComputedExample) {
  Modulation mod;
  mod.alpha_H = 0.5;
  mod.alpha_A = 2.0;
  mod.beta = Modulation::Beta::Constant;
  mod.beta_0 = -0.1;
  History e;
  e.add(Vec3(1, 0, 0));
  e.add(Vec3(0, 2, 0));
  const Vec3 phi(0, 0, 0), h(1, 1, 0);
  // g_H = 0.5 (1, 1, 0); g_A = 2 (-0.1) ((1, 0, 0) + (0, 2, 0)) = (-0.2, -0.4, 0).
  EXPECT_TRUE(g_H(mod, h, phi).isApprox(Vec3(0.5, 0.5, 0)));
  for (auto ev : {Modulation::Eval::Direct, Modulation::Eval::Fast}) {
    mod.eval = ev;
    EXPECT_TRUE(g_A(mod, e, phi).isApprox(Vec3(-0.2, -0.4, 0)));
  }
  // The arbiters: u_t = g_H + g_A in modulation, g_H in direct control and the constraint mode.
  Config c;
  for (const char* set :
       {"modulation.alpha_H=0.5", "modulation.alpha_A=2.0", "modulation.beta=\"constant\"", "modulation.beta_0=-0.1"})
    c.set(set);
  const Settings s = experiment_settings("spray", c);
  for (const auto& [name, u] : {std::pair{"modulation", Vec3(0.3, 0.1, 0)}, std::pair{"direct", Vec3(0.5, 0.5, 0)},
                                std::pair{"constraint", Vec3(0.5, 0.5, 0)}}) {
    ArbiterIn in;
    in.phi = phi;
    in.h = h;
    in.e = &e;
    ArbiterOut out;
    arbiter_make(name, s)->control(in, out);
    EXPECT_TRUE(out.u.isApprox(u)) << name << ": " << out.u.transpose();
    EXPECT_TRUE((out.u - out.g_A).isApprox(Vec3(0.5, 0.5, 0))) << name;  // the operator's part is g_H
  }
  // Kernel: one point at distance 0.02 = sigma contributes beta_0 exp(-1/2) (e - phi).
  mod.beta = Modulation::Beta::Kernel;
  mod.sigma = 0.02;
  mod.cutoff = 0.06;
  History near;
  near.add(Vec3(0.02, 0, 0));
  near.add(Vec3(0.5, 0, 0));  // beyond the cutoff: no effect
  for (auto ev : {Modulation::Eval::Direct, Modulation::Eval::Fast}) {
    mod.eval = ev;
    EXPECT_NEAR(g_A(mod, near, phi).x(), 2.0 * -0.1 * std::exp(-0.5) * 0.02, 1e-15);
  }
}

TEST(Modulation, LoggingDelay) {
  History e(3);
  for (int t = 0; t < 5; ++t) e.log(Vec3(t, 0, 0));
  ASSERT_EQ(e.size(), 2);  // e_0, e_1 visible; e_2..e_4 still pending
  EXPECT_EQ(e.points()[1].x(), 1.0);
  EXPECT_TRUE(e.sum().isApprox(Vec3(1, 0, 0)));
}

TEST(Modulation, FastEqualsDirectOnALargeHistory) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Modulation mod;
  mod.alpha_A = 0.7;
  mod.beta_0 = -1e-3;
  mod.sigma = 0.01;
  mod.cutoff = 0.03;
  History e(0, mod.cutoff);
  for (int i = 0; i < 100000; ++i) e.add(Vec3(u(rng), u(rng), 0.01 * u(rng)) + Vec3(0.8, 0, 0.6));
  for (auto beta : {Modulation::Beta::Constant, Modulation::Beta::Kernel}) {
    mod.beta = beta;
    for (int trial = 0; trial < 20; ++trial) {
      const Vec3 phi = Vec3(u(rng), u(rng), 0) + Vec3(0.8, 0, 0.6);
      mod.eval = Modulation::Eval::Direct;
      const Vec3 direct = g_A(mod, e, phi);
      mod.eval = Modulation::Eval::Fast;
      const Vec3 fast = g_A(mod, e, phi);
      ASSERT_GT(direct.norm(), 0);
      EXPECT_LT((fast - direct).norm(), 1e-9 * std::max(1.0, direct.norm()))
          << (beta == Modulation::Beta::Kernel ? "kernel" : "constant");
    }
  }
}

// Every accepted setting, not only the defaults: cut-offs from a cell to 1e300 m and widths from
// 1 mm to 1 km, beta_0 of either sign. The fast kernel sum visits the occupied cells once the
// cut-off's ball spans more cells than that (core/hash_grid.hpp): it must still equal the direct
// sum, and stay bounded work (a cut-off of 100 m once scanned 6.4e10 empty cells a cycle).
TEST(Modulation, FastEqualsDirectForEveryAcceptedSetting) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (const double cutoff : {0.02, 0.3, 100.0, 1e6, 1e300}) {
    for (const double sigma : {1e-3, 0.05, 1e3}) {
      for (const double beta_0 : {-0.5, 1e-3}) {
        Modulation mod;
        mod.beta = Modulation::Beta::Kernel;
        mod.beta_0 = beta_0;
        mod.sigma = sigma;
        mod.cutoff = cutoff;
        History e(0, 0.05);  // the spraying task's cell, whatever the cut-off
        for (int i = 0; i < 2000; ++i) e.add(Vec3(u(rng), u(rng), 0.01 * u(rng)) + Vec3(0.8, 0, 0.6));
        const Vec3 phi = Vec3(u(rng), u(rng), 0) + Vec3(0.8, 0, 0.6);
        mod.eval = Modulation::Eval::Direct;
        const Vec3 direct = g_A(mod, e, phi);
        mod.eval = Modulation::Eval::Fast;
        const Vec3 fast = g_A(mod, e, phi);
        EXPECT_LE((fast - direct).norm(), 1e-9 * std::max(1e-12, direct.norm()))
            << "cutoff " << cutoff << " sigma " << sigma << " beta_0 " << beta_0 << ": fast " << fast.transpose()
            << " direct " << direct.transpose();
      }
    }
  }
}

}  // namespace
}  // namespace sa

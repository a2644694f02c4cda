#include "core/modulation.hpp"

#include <cmath>

namespace sa {

namespace {

double kernel(const Modulation& mod, double d2) {
  return d2 < mod.cutoff * mod.cutoff ? std::exp(-d2 / (2 * mod.sigma * mod.sigma)) : 0.0;
}

}  // namespace

void modulation_keys(KeyVisitor& v, Modulation& m) {
  v.number(m.alpha_H,
           {"modulation.alpha_H", "1", "strength alpha_H of the operator's part, g_H = alpha_H (h_t - phi_t) (eq. 4)"},
           kPositive);
  v.number(m.alpha_A, {"modulation.alpha_A", "1", "strength alpha_A of the autonomous part g_A (eq. 5)"}, kPositive);
  v.choice(
      m.beta,
      {"modulation.beta", "", "beta_tau: the same for every point (the paper) or a Gaussian kernel of the distance"},
      {{"constant", Modulation::Beta::Constant}, {"kernel", Modulation::Beta::Kernel}});
  v.number(m.beta_0, {"modulation.beta_0", "1", "beta_0: > 0 attracts phi_t to e_tau, < 0 repels"}, kAnyNumber);
  v.number(m.sigma, {"modulation.sigma", "m", "kernel width sigma"}, kPositive);
  v.number(m.cutoff, {"modulation.cutoff", "m", "kernel support: points farther than this have beta_tau = 0"},
           kPositive);
  v.choice(
      m.eval,
      {"modulation.eval", "", "g_A by the paper's sum over every point, or running sums / hash grid (same result)"},
      {{"direct", Modulation::Eval::Direct}, {"fast", Modulation::Eval::Fast}});
}

Vec3 g_A(const Modulation& mod, const History& e, const Vec3& phi) {
  return mod.eval == Modulation::Eval::Direct ? g_A_direct(mod, e, phi) : g_A_fast(mod, e, phi);
}

Vec3 g_A_direct(const Modulation& mod, const History& e, const Vec3& phi) {
  Vec3 sum = Vec3::Zero();
  if (mod.beta == Modulation::Beta::Constant) {
    for (const Vec3& p : e.points()) sum += mod.beta_0 * (p - phi);
  } else {
    for (const Vec3& p : e.points()) sum += mod.beta_0 * kernel(mod, (p - phi).squaredNorm()) * (p - phi);
  }
  return mod.alpha_A * sum;
}

Vec3 g_A_fast(const Modulation& mod, const History& e, const Vec3& phi) {
  if (mod.beta == Modulation::Beta::Constant)
    return mod.alpha_A * mod.beta_0 * (e.sum() - static_cast<double>(e.size()) * phi);
  Vec3 sum = Vec3::Zero();
  const auto pts = e.points();
  e.grid().for_each_candidate(phi, mod.cutoff, [&](int i) {
    const Vec3 d = pts[i] - phi;
    sum += kernel(mod, d.squaredNorm()) * d;
  });
  return mod.alpha_A * mod.beta_0 * sum;
}

}  // namespace sa

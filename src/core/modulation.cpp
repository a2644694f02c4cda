#include "core/modulation.hpp"

#include <cmath>

namespace sa {

namespace {

double kernel(const Modulation& mod, double d2) {
  return d2 < mod.cutoff * mod.cutoff ? std::exp(-d2 / (2 * mod.sigma * mod.sigma)) : 0.0;
}

}  // namespace

Modulation modulation_from_config(Config& c, const std::string& prefix, const Modulation& defaults) {
  Modulation m = defaults;
  m.alpha_H = c.get(prefix + ".alpha_H", m.alpha_H, kPositive);
  m.alpha_A = c.get(prefix + ".alpha_A", m.alpha_A, kPositive);
  const std::string beta = c.get(prefix + ".beta", std::string(m.beta == Modulation::Beta::Kernel ? "kernel" : "constant"),
                                 {"constant", "kernel"});
  m.beta = beta == "kernel" ? Modulation::Beta::Kernel : Modulation::Beta::Constant;
  m.beta_0 = c.get(prefix + ".beta_0", m.beta_0);
  m.sigma = c.get(prefix + ".sigma", m.sigma, kPositive);
  m.cutoff = c.get(prefix + ".cutoff", m.cutoff, kPositive);
  const std::string eval = c.get(prefix + ".eval", std::string(m.eval == Modulation::Eval::Direct ? "direct" : "fast"),
                                 {"direct", "fast"});
  m.eval = eval == "direct" ? Modulation::Eval::Direct : Modulation::Eval::Fast;
  return m;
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

#include "spray/acting_regime.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/history.hpp"

namespace sa {

namespace {

// The former fixed defaults, for a job without a logging delay (nothing to derive from).
constexpr double kNoDelayRadius = 0.03, kNoDelayCutoff = 0.06;

// A length in cm, or in m when that would be over 10 km (1e308 m is no "inf cm").
std::string cm(double v) {
  char b[40];
  if (std::abs(v) < 1e4) std::snprintf(b, sizeof(b), "%.2f cm", 100 * v);
  else std::snprintf(b, sizeof(b), "%.3g m", v);
  return b;
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

ActingDefaults spray_acting_defaults(const RasterGeometry& g, int delay) {
  ActingDefaults d;
  d.row_spacing = g.row_spacing;
  d.advance = g.advance;
  d.lag = delay * g.advance;
  const double s = d.row_spacing, L = d.lag;
  d.window = std::isfinite(s) && s < L;
  if (d.window) {
    const double budget = g.rows > 1 ? g.margin / (g.rows - 1) : std::numeric_limits<double>::infinity();
    d.avoid_radius = s + std::min((L - s) / 4, budget);
    d.cutoff = std::min(L, 2 * s);
  } else if (L > 0) {
    d.avoid_radius = 0.75 * L;
    d.cutoff = L;
  } else {
    d.avoid_radius = kNoDelayRadius;
    d.cutoff = kNoDelayCutoff;
  }
  d.sigma = d.cutoff / 3;
  return d;
}

double kernel_pass_push(const Modulation& mod, double advance, double d) {
  if (!(advance > 0) || d >= mod.cutoff) return 0;
  // The pass's stretch within the cut-off; beyond 40 sigma every term underflows to exactly 0, so
  // that cap changes no sum; with a sigma of kilometres the pass is cut at 10^6 points each way
  // (a raster has hundreds): the loop is bounded for any cut-off and sigma.
  const double half = std::min({std::sqrt(mod.cutoff * mod.cutoff - d * d), 40 * mod.sigma, 1e6 * advance});
  double f = 0;
  for (int k = -static_cast<int>(half / advance); k * advance <= half; ++k) {
    const double rho2 = d * d + k * advance * k * advance;
    if (rho2 < mod.cutoff * mod.cutoff) f += std::exp(-rho2 / (2 * mod.sigma * mod.sigma)) * d;
  }
  return f;
}

double kernel_default_beta_0(const ActingDefaults& d, const Modulation& mod) {
  if (!d.window) return 0;
  const double f = kernel_pass_push(mod, d.advance, d.avoid_radius);
  return f > 0 ? -(mod.alpha_H / mod.alpha_A) * (d.avoid_radius - d.row_spacing) / f : 0.0;
}

ActingCheck spray_acting_check(const Wall& w, const std::vector<Vec2>& input, int delay, double r,
                               const Modulation& mod) {
  ActingCheck c;
  c.cycles = static_cast<int>(input.size());
  c.nearest_min = std::numeric_limits<double>::infinity();
  const double reach = std::max(r, mod.cutoff);
  History e(delay, std::max(reach, 0.01));
  int with_r = 0, own = 0, with_kernel = 0;
  for (const Vec2& uv : input) {
    const Vec3 h = wall_point(w, uv.x(), uv.y());
    e.log(h);  // as SprayTask::observe: logged this cycle, visible from D cycles on
    const auto pts = e.points();
    if (pts.empty()) continue;
    double nearest = std::numeric_limits<double>::infinity();
    bool kernel = false;
    e.grid().for_each_candidate(h, reach, [&](int i) {
      const double d2 = (pts[static_cast<size_t>(i)] - h).squaredNorm();
      nearest = std::min(nearest, d2);
      kernel = kernel || (d2 < mod.cutoff * mod.cutoff && std::exp(-d2 / (2 * mod.sigma * mod.sigma)) > 0);
    });
    nearest = std::sqrt(nearest);
    c.nearest_min = std::min(c.nearest_min, nearest);
    with_r += nearest < r;
    own += (pts.back() - h).norm() < r;
    with_kernel += kernel && mod.beta_0 != 0;
  }
  const double n = std::max(1, c.cycles);
  c.constraint_fraction = with_r / n;
  c.own_trail_fraction = own / n;
  c.kernel_fraction = with_kernel / n;
  return c;
}

nlohmann::json acting_json(const ActingDefaults& d, const ActingCheck& c, double r, const Modulation& mod) {
  return {{"row_spacing_m", finite_or_null(d.row_spacing)},
          {"advance_per_cycle_m", d.advance},
          {"lag_m", d.lag},
          {"window", d.window},
          {"avoid_radius_m", r},
          {"kernel_sigma_m", mod.sigma},
          {"kernel_cutoff_m", mod.cutoff},
          {"planned_cycles", c.cycles},
          {"planned_nearest_logged_min_m", finite_or_null(c.nearest_min)},
          {"constraint_can_act", c.constraint_fraction > 0},
          {"constraint_planned_cycles_fraction", c.constraint_fraction},
          {"constraint_own_trail_planned_cycles_fraction", c.own_trail_fraction},
          {"kernel_can_act", c.kernel_fraction > 0},
          {"kernel_planned_cycles_fraction", c.kernel_fraction},
          {"constant_beta_can_act", mod.beta_0 != 0}};
}

std::vector<std::string> acting_warnings(const std::function<bool(const std::string&)>& uses, const ActingDefaults& d,
                                         const ActingCheck& c, double r, const Modulation& mod) {
  std::vector<std::string> out;
  const std::string geometry =
      "row spacing s " + (std::isfinite(d.row_spacing) ? cm(d.row_spacing) : "none (one pass)") +
      ", newest logged point L = " + cm(d.lag) + " behind the aim; nearest logged point on the plan " +
      (std::isfinite(c.nearest_min) ? cm(c.nearest_min) : "none") + " (docs/spraying.md \"The acting regime\")";
  if (uses("task.avoid_radius")) {
    if (c.constraint_fraction == 0)
      out.push_back("AvoidLookAtSphere (r = " + cm(r) +
                    ") can never act on the planned raster: no logged point comes within r; " + geometry);
    else if (c.own_trail_fraction > 0.5)
      out.push_back("AvoidLookAtSphere (r = " + cm(r) +
                    ") binds on its own trail in most planned cycles (r above L): " + "expect infeasible solves; " +
                    geometry);
  }
  const bool g_A = uses("modulation.beta_0");
  // The kernel's support excludes its cut-off (modulation.cpp: d^2 < cutoff^2): a plan whose nearest
  // logged point lies on the cut-off (the one-pass default, cutoff = L) gets weight 0 there, but
  // the arm's path strays from the plan by millimetres, so the run may act: no "never".
  const bool at_cutoff = std::abs(c.nearest_min - mod.cutoff) <= 1e-9 * mod.cutoff;
  const std::string kernel = "the kernel (sigma " + cm(mod.sigma) + ", cut-off " + cm(mod.cutoff) + ", beta_0 " +
                             std::to_string(mod.beta_0) + ")";
  if (g_A && mod.beta == Modulation::Beta::Kernel && c.kernel_fraction == 0 && mod.beta_0 != 0 && at_cutoff)
    out.push_back(kernel +
                  ": the nearest logged point on the plan lies exactly on the cut-off, where the weight is 0: it "
                  "acts only in cycles where the arm's path comes nearer than the plan; " +
                  geometry);
  else if (g_A && mod.beta == Modulation::Beta::Kernel && c.kernel_fraction == 0)
    out.push_back(kernel + " can never act on the planned raster: every weight is 0; " + geometry);
  if (g_A && mod.beta == Modulation::Beta::Constant && mod.beta_0 == 0)
    out.push_back("constant beta with beta_0 = 0: g_A is 0 in every cycle");
  return out;
}

}  // namespace sa

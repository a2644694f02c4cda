#include "spray/coverage_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sa {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSprayedFraction = 1e-3;  // of h*: below this a cell counts as not sprayed

double share(int count, int of) { return of > 0 ? static_cast<double>(count) / of : kNaN; }

}  // namespace

void coverage_keys(KeyVisitor& v, CoverageParams& p) {
  v.number(p.threshold, {"coverage.threshold", "1", "share of h* a target cell needs to count as covered"},
           Range{0, 1, true});
  v.number(
      p.target_thickness,
      {"coverage.target_thickness", "m", "h*, 0 = what a perfectly uniform job would lay with the emitted material"},
      Range{0, 1});
}

CoverageMetrics coverage_metrics(const SprayGrid& g, const Rect& target, double emitted, const CoverageParams& p) {
  CoverageMetrics m;
  m.emitted = emitted;
  const double area = g.cell_area();

  // Pass 1: volumes and the target's mean, which h* and the CV need.
  double sum_target = 0;
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const double h = g.h[g.index(i, j)];
      m.on_grid += h * area;
      m.h_max = std::max(m.h_max, h);
      const Vec2 uv = g.centre(i, j);
      if (target.contains(uv.x(), uv.y())) {
        ++m.target_cells;
        sum_target += h;
      }
    }
  m.in_target = sum_target * area;
  m.lost = emitted - m.on_grid;
  m.h_mean_target = m.target_cells > 0 ? sum_target / m.target_cells : kNaN;
  m.h_star =
      p.target_thickness > 0 ? p.target_thickness : (m.target_cells > 0 ? emitted / (m.target_cells * area) : 0.0);

  // Pass 2: shares, and the variance about the mean (two passes: no cancellation).
  const double covered_h = p.threshold * m.h_star, sprayed_h = kSprayedFraction * m.h_star;
  int covered = 0, over_h = 0, over_passes = 0;
  double var = 0;
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const int k = g.index(i, j);
      const double h = g.h[k];
      const Vec2 uv = g.centre(i, j);
      if (target.contains(uv.x(), uv.y())) {
        if (h > 0 && h >= covered_h) ++covered;
        var += (h - m.h_mean_target) * (h - m.h_mean_target);
      }
      if (h > sprayed_h) {
        ++m.sprayed_cells;
        if (h > m.h_star) ++over_h;
        if (g.passes[k] >= 2) ++over_passes;
      }
    }
  m.coverage = share(covered, m.target_cells);
  m.overlap_thickness = share(over_h, m.sprayed_cells);
  m.overlap_passes = share(over_passes, m.sprayed_cells);
  m.cv = m.target_cells > 0 && m.h_mean_target > 0 ? std::sqrt(var / m.target_cells) / m.h_mean_target : kNaN;
  m.overspray = emitted > 0 ? 1 - m.in_target / emitted : kNaN;
  return m;
}

nlohmann::json to_json(const CoverageMetrics& m) {
  // JSON has no NaN: undefined values are null.
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {
      {"coverage", num(m.coverage)},
      {"overlap_thickness", num(m.overlap_thickness)},
      {"overlap_passes", num(m.overlap_passes)},
      {"thickness_cv", num(m.cv)},
      {"overspray", num(m.overspray)},
      {"target_thickness_m", num(m.h_star)},
      {"thickness_mean_target_m", num(m.h_mean_target)},
      {"thickness_max_m", num(m.h_max)},
      {"volume_emitted_m3", num(m.emitted)},
      {"volume_on_grid_m3", num(m.on_grid)},
      {"volume_in_target_m3", num(m.in_target)},
      {"volume_lost_m3", num(m.lost)},
      {"target_cells", m.target_cells},
      {"sprayed_cells", m.sprayed_cells},
  };
}

}  // namespace sa

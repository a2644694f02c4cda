#include "spray/raster_operator.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "util/error.hpp"

namespace sa {

void raster_keys(KeyVisitor& v, RasterParams& p) {
  v.integer(p.points, {"operator.points", "1", "input points of the raster = spraying cycles"}, Range{2, 1e7});
  v.integer(p.rows, {"operator.rows", "1", "horizontal passes of the raster, top to bottom"}, Range{1, 1000});
  v.number(p.margin, {"operator.margin", "m", "inset of the raster from the target's edges"}, kNonNegative);
  v.number(p.noise, {"operator.noise", "m", "standard deviation of the operator's per-point noise in u and v"},
           Range{0, 1});
  v.integer(p.approach_cycles,
            {"run.approach_cycles", "1", "cycles with the spray off bringing the aim point to the raster"},
            Range{0, 1e6});
}

namespace {

// Corners of the zig-zag: left to right on the top row, down, right to left, ...
std::vector<Vec2> raster_corners(const Rect& target, const RasterParams& p) {
  const double u0 = target.u_min + p.margin, u1 = target.u_max - p.margin;
  const double v_top = target.v_max - p.margin, v_bottom = target.v_min + p.margin;
  if (u1 <= u0 || v_top < v_bottom)
    throw InputError("key 'operator.margin': " + value_text(p.margin) +
                     " m leaves no raster: expected less than half the target's width and at most half its height (" +
                     value_text(target.u_max - target.u_min) + " m by " + value_text(target.v_max - target.v_min) +
                     " m)");
  std::vector<Vec2> corners;
  for (int r = 0; r < p.rows; ++r) {
    const double v = p.rows == 1 ? 0.5 * (v_top + v_bottom) : v_top - r * (v_top - v_bottom) / (p.rows - 1);
    const bool rightwards = r % 2 == 0;
    corners.emplace_back(rightwards ? u0 : u1, v);
    corners.emplace_back(rightwards ? u1 : u0, v);
  }
  return corners;
}

// Arc length at each corner.
std::vector<double> arc_lengths(const std::vector<Vec2>& corners) {
  std::vector<double> s(corners.size(), 0.0);
  for (size_t i = 1; i < corners.size(); ++i) s[i] = s[i - 1] + (corners[i] - corners[i - 1]).norm();
  return s;
}

}  // namespace

RasterGeometry raster_geometry(const Rect& target, const RasterParams& p) {
  const std::vector<Vec2> corners = raster_corners(target, p);
  RasterGeometry g;
  g.rows = p.rows;
  g.row_spacing = p.rows > 1 ? std::abs(corners[0].y() - corners[2].y()) : std::numeric_limits<double>::infinity();
  g.length = arc_lengths(corners).back();
  g.advance = g.length / (p.points - 1);
  g.margin = p.margin;
  return g;
}

std::vector<Vec2> operator_raster(const Rect& target, const RasterParams& p, std::uint64_t seed) {
  const std::vector<Vec2> corners = raster_corners(target, p);
  const std::vector<double> s = arc_lengths(corners);

  // Equal arc-length steps: the operator moves at constant speed.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Vec2> h;
  h.reserve(static_cast<size_t>(p.points));
  size_t seg = 1;
  for (int k = 0; k < p.points; ++k) {
    const double sk = s.back() * k / (p.points - 1);
    while (seg + 1 < s.size() && s[seg] < sk) ++seg;
    const double len = s[seg] - s[seg - 1];
    const double a = len > 0 ? (sk - s[seg - 1]) / len : 0.0;
    Vec2 pt = corners[seg - 1] + a * (corners[seg] - corners[seg - 1]);
    if (p.noise > 0) {
      // Named draws: a call's arguments are evaluated in an unspecified order (gcc's, v then u,
      // recorded the reference; clang's is u then v).
      const double dv = noise(rng), du = noise(rng);
      pt += p.noise * Vec2(du, dv);
    }
    h.push_back(pt);
  }
  return h;
}

RasterOperator::RasterOperator(const Wall& wall, std::vector<Vec2> input, int approach_cycles)
    : wall_(wall), input_(std::move(input)), approach_(approach_cycles) {}

bool RasterOperator::next(const Cycle& c, OperatorInput& in) {
  if (c.k == 0) start_uv_ = wall_chart(wall_, c.phi);
  if (c.k < approach_) {
    const double s = std::min(1.0, (c.k + 1.0) / (0.8 * approach_));  // arrive, then settle
    h_uv_ = start_uv_ + (3 * s * s - 2 * s * s * s) * (input_.front() - start_uv_);
    in.tool = false;
  } else if (c.k - approach_ < static_cast<int>(input_.size())) {
    h_uv_ = input_[static_cast<std::size_t>(c.k - approach_)];
    in.tool = true;
  } else {
    return false;
  }
  in.h = wall_point(wall_, h_uv_.x(), h_uv_.y());
  return true;
}

}  // namespace sa

#include "spray/operator_input.hpp"

#include <random>

#include "util/error.hpp"

namespace sa {

OperatorInputParams operator_input_params(Config& c) {
  OperatorInputParams p;
  p.points = c.get("operator.points", p.points, Range{2, 1e7});
  p.rows = c.get("operator.rows", p.rows, Range{1, 1000});
  p.margin = c.get("operator.margin", p.margin, kNonNegative);
  p.noise = c.get("operator.noise", p.noise, kNonNegative);
  return p;
}

std::vector<Vec2> operator_raster(const Rect& target, const OperatorInputParams& p, std::uint64_t seed) {
  const double u0 = target.u_min + p.margin, u1 = target.u_max - p.margin;
  const double v_top = target.v_max - p.margin, v_bottom = target.v_min + p.margin;
  if (u1 <= u0 || v_top < v_bottom)
    throw InputError("operator.margin = " + std::to_string(p.margin) + ": larger than half the target area");

  // Corners of the zig-zag: left to right on the top row, down, right to left, ...
  std::vector<Vec2> corners;
  for (int r = 0; r < p.rows; ++r) {
    const double v = p.rows == 1 ? 0.5 * (v_top + v_bottom) : v_top - r * (v_top - v_bottom) / (p.rows - 1);
    const bool rightwards = r % 2 == 0;
    corners.emplace_back(rightwards ? u0 : u1, v);
    corners.emplace_back(rightwards ? u1 : u0, v);
  }
  std::vector<double> s(corners.size(), 0.0);  // arc length at each corner
  for (size_t i = 1; i < corners.size(); ++i) s[i] = s[i - 1] + (corners[i] - corners[i - 1]).norm();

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
    if (p.noise > 0) pt += p.noise * Vec2(noise(rng), noise(rng));
    h.push_back(pt);
  }
  return h;
}

}  // namespace sa

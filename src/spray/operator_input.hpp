#pragma once
// Synthetic operator input for the spraying job (the white line of the paper's Fig. 5): a raster
// (zig-zag) over the target area in wall-chart coordinates, resampled to one point per control
// cycle, with optional Gaussian operator noise. Config keys (defaults reproduce the paper's 469):
//   operator.points  number of input points = spraying cycles (469)
//   operator.rows    horizontal passes, top to bottom (7)
//   operator.margin  inset of the raster from the target edges, m (0.035)
//   operator.noise   standard deviation of the per-point noise in u and v, m (0)
#include <cstdint>
#include <vector>

#include "spray/wall.hpp"
#include "util/config.hpp"

namespace sa {

struct OperatorInputParams {
  int points = 469;
  int rows = 7;
  double margin = 0.035;
  double noise = 0.0;
};
OperatorInputParams operator_input_params(Config& c);

// The input h_t as chart points (u, v), one per cycle. Noise drawn from `seed`.
std::vector<Vec2> operator_raster(const Rect& target, const OperatorInputParams& p, std::uint64_t seed);

}  // namespace sa

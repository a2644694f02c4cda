#pragma once
// The spraying operator: synthetic input (the white line of the paper's Fig. 5), a raster
// (zig-zag) over the target area in wall-chart coordinates, resampled to one point per control
// cycle, with optional Gaussian noise. Before it, with the spray off, the operator brings the aim
// point smoothly from where the nozzle points at home to the first raster point over
// run.approach_cycles cycles (a jump would ask for more than one cycle's motion).
#include <cstdint>
#include <vector>

#include "episode/operator.hpp"
#include "spray/wall.hpp"
#include "util/keys.hpp"

namespace sa {

struct RasterParams {
  int points = 469;       // input points = spraying cycles (the paper's 469)
  int rows = 7;           // horizontal passes, top to bottom
  double margin = 0.035;  // inset of the raster from the target's edges, m
  double noise = 0.0;     // standard deviation of the per-point noise in u and v, m
  int approach_cycles = 100;
};
void raster_keys(KeyVisitor& v, RasterParams& p);

// The input h_t as chart points (u, v), one per spraying cycle. Noise drawn from `seed`.
// InputError when the margin leaves no raster.
std::vector<Vec2> operator_raster(const Rect& target, const RasterParams& p, std::uint64_t seed);

// The planned raster's geometry (noise aside), in surface length (the chart is isometric).
struct RasterGeometry {
  int rows = 1;
  double row_spacing = 0;  // s, between neighbouring passes, m (infinite for one row)
  double length = 0;       // of the whole zig-zag, m
  double advance = 0;      // a = length / (points - 1): how far the input moves a cycle, m
  double margin = 0;       // the raster's inset from the target's edges, m
};
RasterGeometry raster_geometry(const Rect& target, const RasterParams& p);

class RasterOperator final : public Operator {
 public:
  RasterOperator(const Wall& wall, std::vector<Vec2> input, int approach_cycles);
  bool next(const Cycle& c, OperatorInput& in) override;
  const Vec2& h_uv() const { return h_uv_; }  // the last input, in chart coordinates

 private:
  const Wall& wall_;
  std::vector<Vec2> input_;
  int approach_;
  Vec2 start_uv_ = Vec2::Zero(), h_uv_ = Vec2::Zero();
};

}  // namespace sa

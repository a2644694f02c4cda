#pragma once
// The thickness map as a picture, after the paper's Fig. 6: inferno colours (black = no material,
// brighter = more), the target rectangle in bluish green, the operator input h_t as a band of black
// and white dashes and the sprayed points phi_t as a thinner sky-blue line on top of it (both as
// (u, v) polylines; cold colours inferno does not have, safe for colour-blind eyes), a colour bar
// in mm, a scale bar (1, 2 or 5 x 10^k m, at most a fifth of the map) and a legend. u runs right, v up.
#include <span>

#include <vector>

#include "render/offscreen.hpp"
#include "spray/deposition.hpp"
#include "util/png.hpp"

namespace sa {

struct CoverageImageOptions {
  int px_per_cell = 2;  // 1..16
  double h_max = 0;     // thickness at the top of the colour bar, m; 0 = the grid's maximum.
                        // Give the same value to images that are to be compared.
};

Image coverage_image(const SprayGrid& g, const Rect& target, std::span<const Vec2> input, std::span<const Vec2> sprayed,
                     const CoverageImageOptions& opt = {});

// The thickness on the wall as markers for a rendered frame (a video of spraying): flat boxes on
// the surface, 2 mm in front of it, over squares of about `cell` (the grid's cells averaged), in
// the map's colours (inferno, h_max at the top; 0: the grid's maximum); squares with less than 2 %
// of h_max are left out.
std::vector<Marker> coverage_markers(const SprayGrid& g, const Wall& w, double cell, double h_max = 0);

// Image coordinates (x right, y down, in pixels, continuous) of the chart point (u, v).
Vec2 coverage_pixel(const SprayGrid& g, const CoverageImageOptions& opt, double u, double v);

}  // namespace sa

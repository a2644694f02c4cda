#pragma once
// Off-screen rendering of a scene with OSMesa: no display, no GPU.
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "util/png.hpp"

namespace sa {

// Whether a width x height image from `camera` (empty: the free camera) can be rendered from m:
// InputError if the size exceeds the scene's <visual><global offwidth offheight> or the scene has
// no such camera. No OpenGL: a configuration check before anything runs.
void offscreen_check(const mjModel* m, int width, int height, const std::string& camera = "");

// A box drawn into a rendered scene, not part of the model: e.g. the material laid on a spray
// wall in a video (spray/coverage_image.hpp: coverage_markers).
struct Marker {
  double pos[3];
  double mat[9];   // orientation, row-major, world
  double size[3];  // half extents
  float rgba[4];
};

class OffscreenRenderer {
 public:
  // Creates the OSMesa context and MuJoCo render context for images of width x height.
  // Throws InputError if the size exceeds the scene's <visual><global offwidth offheight>,
  // RuntimeError if OSMesa, an OpenGL context that answers, or the offscreen buffer cannot be had
  // (e.g. a Mesa without a working software driver): never a crash.
  OffscreenRenderer(const mjModel* m, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders d from the named camera (empty: the free camera at the model's default view), with
  // the markers drawn into the scene (as many as it has room for; lit by their own colour, so the
  // colours read as given). shadows = false: no shadows or reflections, about twice as fast with
  // Mesa's software rasteriser (video frames). Throws InputError for an unknown camera name.
  Image render(const mjData* d, const std::string& camera = "", const std::vector<Marker>& markers = {},
               bool shadows = true);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sa

#pragma once
// Off-screen rendering of a scene with OSMesa: no display, no GPU.
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "util/png.hpp"

namespace sa {

class OffscreenRenderer {
 public:
  // Creates the OSMesa context and MuJoCo render context for images of width x height.
  // Throws InputError if the size exceeds the scene's <visual><global offwidth offheight>,
  // RuntimeError if OSMesa or the offscreen buffer cannot be had.
  OffscreenRenderer(const mjModel* m, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders d from the named camera (empty: the free camera at the model's default view).
  // Throws InputError for an unknown camera name.
  Image render(const mjData* d, const std::string& camera = "");

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sa

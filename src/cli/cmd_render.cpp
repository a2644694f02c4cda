// sabench render: one off-screen image of a scene at its home keyframe.
#include <filesystem>
#include <iostream>

#include "cli/common.hpp"
#include "render/offscreen.hpp"
#include "robot/arm.hpp"
#include "robot/scene.hpp"
#include "util/error.hpp"

namespace sa {

namespace {

struct RenderArgs {
  RunOptions run;
  std::string scene, camera;
  int width = 0, height = 0;
};

void run_render(const RenderArgs& a) {
  // The flags are shorthands for render.* keys; they win over the config file and --set.
  RunOptions o = a.run;
  if (!a.scene.empty()) o.sets.push_back("render.scene=\"" + a.scene + "\"");
  if (!a.camera.empty()) o.sets.push_back("render.camera=\"" + a.camera + "\"");
  if (a.width) o.sets.push_back("render.width=" + std::to_string(a.width));
  if (a.height) o.sets.push_back("render.height=" + std::to_string(a.height));
  Config c = load_config(o);
  const std::string scene = c.get("render.scene", "spray");
  const std::string camera = c.get("render.camera", "overview");
  const std::string key = c.get("render.keyframe", "home");
  const int width = c.get("render.width", 640, Range{1, 1920});
  const int height = c.get("render.height", 480, Range{1, 1080});
  c.finish();

  ModelPtr m = scene_load(scene);
  arm_make(m.get());  // only arm scenes: fail early on a scene without the LWR joints or flange
  if (!key.empty()) scene_id(m.get(), mjOBJ_KEY, key);
  if (!camera.empty()) scene_id(m.get(), mjOBJ_CAMERA, camera);
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get(), key);
  OffscreenRenderer renderer(m.get(), width, height);
  const Image img = renderer.render(d.get(), camera);

  const auto parent = std::filesystem::path(o.out).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) throw RuntimeError("--out '" + o.out + "': cannot create directory: " + ec.message());
  png_write(o.out, img);
  std::cout << "wrote " << o.out << " (" << width << "x" << height << ", " << scene << ", camera "
            << camera << ")\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene off-screen (OSMesa) to a PNG");
  cmd->add_option("--scene", args->scene, "Scene file or name (grasp, spray, spray_curved)");
  cmd->add_option("--camera", args->camera, "Named camera (default: overview)");
  cmd->add_option("--width", args->width, "Image width in pixels")->check(CLI::PositiveNumber);
  cmd->add_option("--height", args->height, "Image height in pixels")->check(CLI::PositiveNumber);
  add_run_options(cmd, args->run, "Output PNG file", /*with_seed=*/false);
  cmd->callback([args] { run_render(*args); });
}

}  // namespace sa

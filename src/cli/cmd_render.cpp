// sabench render: one off-screen image of a scene at its home keyframe.
#include <iostream>
#include <vector>

#include "cli/common.hpp"
#include "render/offscreen.hpp"
#include "robot/arm.hpp"
#include "robot/scene.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace {

struct RenderArgs {
  RunOptions run;
  std::string scene, camera;
  bool camera_given = false;  // --camera '' is given too: the free camera, as render.camera = ""
  int width = 0, height = 0;
};

struct RenderParams {
  std::string scene = "spray", camera = "overview", keyframe = "home";
  int width = 640, height = 480;
};

void render_keys(KeyVisitor& v, RenderParams& p) {
  v.text(p.scene, {"scene", "", "a scene name (scenes/NAME.xml) or the path of an MJCF file"});
  v.text(p.camera, {"render.camera", "", "the scene's camera to render from (empty: the free camera)"});
  v.text(p.keyframe, {"render.keyframe", "", "the keyframe to render the scene at (empty: qpos0)"});
  v.integer(p.width, {"render.width", "px", "image width"}, Range{1, 1920});
  v.integer(p.height, {"render.height", "px", "image height"}, Range{1, 1080});
}

void run_render(const RenderArgs& a) {
  // The flags are shorthands for the keys; they win over the config file (a --set of the same key
  // with another value is refused).
  RunOptions o = a.run;
  const std::size_t given = o.sets.size();
  if (!a.scene.empty()) shorthand_set(o, given, "--scene " + a.scene, "scene=" + value_text(a.scene));
  if (a.camera_given)
    shorthand_set(o, given, "--camera " + (a.camera.empty() ? "''" : a.camera),
                  "render.camera=" + value_text(a.camera));
  if (a.width) shorthand_set(o, given, "--width " + std::to_string(a.width), "render.width=" + std::to_string(a.width));
  if (a.height)
    shorthand_set(o, given, "--height " + std::to_string(a.height), "render.height=" + std::to_string(a.height));
  Schema schema;
  schema.add([](KeyVisitor& v) {
    RenderParams p;
    render_keys(v, p);
  });
  schema.rename("render.scene", "scene");
  const Settings settings(schema, load_config(o), "render");
  RenderParams p;
  settings.read([&](KeyVisitor& v) { render_keys(v, p); });
  const std::string &scene = p.scene, &camera = p.camera, &key = p.keyframe;
  const int width = p.width, height = p.height;

  // What is at --out is checked first: a device node, FIFO or another file is never replaced.
  output_file_check(o.out, kPngFormat);

  ModelPtr m = scene_load(scene);
  arm_make(m.get());  // only arm scenes: fail early on a scene without the LWR joints or flange
  if (!key.empty()) scene_id(m.get(), mjOBJ_KEY, key);
  if (!camera.empty()) scene_id(m.get(), mjOBJ_CAMERA, camera);
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get(), key);
  OffscreenRenderer renderer(m.get(), width, height);
  const Image img = renderer.render(d.get(), camera);

  // Written beside --out and moved into place whole: a failed render leaves nothing.
  OutputFile file(o.out, kPngFormat, "--out");
  png_write(file.tmp(), img);
  file.commit();
  std::cout << "wrote " << o.out << " (" << width << "x" << height << ", " << scene << ", "
            << (camera.empty() ? "the free camera" : "camera " + camera) << ")\n";
}

}  // namespace

namespace {

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene off-screen (OSMesa) to a PNG");
  cmd->add_option("--scene", args->scene, "Scene file or name (grasp, spray, spray_curved)")->check(path_arg(false));
  cmd->add_option_function<std::string>(
         "--camera",
         [args](const std::string& c) {
           args->camera = c;
           args->camera_given = true;
         },
         "Named camera (default: overview; '' the free camera)")
      ->type_name("NAME");
  // The ranges of render.width and render.height (the scene's off-screen buffer may allow less).
  cmd->add_option("--width", args->width, "Image width in pixels (1 to 1920)")->transform(int_arg(1, 1920));
  cmd->add_option("--height", args->height, "Image height in pixels (1 to 1080)")->transform(int_arg(1, 1080));
  add_run_options(cmd, args->run, "Output PNG file", /*with_seed=*/false);
  cmd->footer("Example:\n  sabench render --scene spray --camera overview --out spray.png\nWrites the PNG file --out.");
  cmd->callback([args] { run_render(*args); });
}

const bool registered = Registry<SubcommandDef>::add({"render", add_render_command});

}  // namespace

}  // namespace sa

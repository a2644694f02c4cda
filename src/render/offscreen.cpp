#include "render/offscreen.hpp"

#include <GL/osmesa.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

#include "robot/scene.hpp"
#include "util/error.hpp"
#include "util/keys.hpp"

namespace sa {

namespace {

// Mesa 22.3's OSMesa dereferences a null screen inside OSMesaCreateContextExt when no software
// driver can be loaded (e.g. GALLIUM_DRIVER=bogus): a crash no check after the call can catch. So
// the first renderer of a process tries it in a forked child (about 8 ms) and throws if that child
// does not come back with a context that answers.
void gl_probe() {
  // Once per process, before any context exists in it: no thread is inside Mesa when it forks.
  static std::mutex mu;
  static bool ok = false;
  const std::lock_guard<std::mutex> lock(mu);
  if (ok) return;
  const pid_t pid = fork();
  if (pid < 0) throw RuntimeError(std::string("cannot check the OpenGL context (fork): ") + std::strerror(errno));
  if (pid == 0) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGSEGV, SIGABRT}) signal(sig, SIG_DFL);
    unsigned char px[4];
    OSMesaContext gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
    _exit(gl && OSMesaMakeCurrent(gl, px, GL_UNSIGNED_BYTE, 1, 1) && glGetString(GL_VERSION) ? 0 : 1);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const char* driver = std::getenv("GALLIUM_DRIVER");
  const std::string env = driver ? " (GALLIUM_DRIVER='" + text_cut(driver) + "')" : "";
  if (WIFSIGNALED(status))
    throw RuntimeError("OSMesa cannot create an OpenGL context: it crashed (" +
                       std::string(strsignal(WTERMSIG(status))) + ") while trying" + env +
                       "; check Mesa's software drivers (libgl1-mesa-dri)");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw RuntimeError("OSMesa cannot create an OpenGL context" + env);
  ok = true;
}

}  // namespace

void offscreen_check(const mjModel* m, int width, int height, const std::string& camera) {
  const int max_w = m->vis.global.offwidth, max_h = m->vis.global.offheight;
  if (width <= 0 || height <= 0 || width > max_w || height > max_h)
    throw InputError("render size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is outside the scene's off-screen buffer 1.." + std::to_string(max_w) + " x 1.." +
                     std::to_string(max_h) + "; raise <visual><global offwidth offheight> in the scene file");
  if (!camera.empty() && mj_name2id(m, mjOBJ_CAMERA, camera.c_str()) < 0) {
    const std::vector<std::string> names = scene_cameras(m);
    throw InputError("scene has no camera named '" + camera + "'" + did_you_mean(camera, names) +
                     "; its cameras: " + (names.empty() ? std::string("none") : join(names)));
  }
}

namespace {

constexpr int kMarkers = 4000;  // room in the scene for markers beyond the model's geoms

}  // namespace

struct OffscreenRenderer::Impl {
  const mjModel* m = nullptr;
  int width = 0, height = 0;
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> window;  // OSMesa's own RGBA buffer; MuJoCo draws to its FBO
  mjvScene scn{};
  mjvOption opt{};
  mjrContext con{};
  bool scn_made = false, con_made = false;

  ~Impl() {
    if (gl) OSMesaMakeCurrent(gl, window.data(), GL_UNSIGNED_BYTE, width, height);
    if (con_made) mjr_freeContext(&con);
    if (scn_made) mjv_freeScene(&scn);
    if (gl) OSMesaDestroyContext(gl);
  }

  void make_current() {
    if (!OSMesaMakeCurrent(gl, window.data(), GL_UNSIGNED_BYTE, width, height))
      throw RuntimeError("OSMesaMakeCurrent failed");
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel* m, int width, int height) : impl_(std::make_unique<Impl>()) {
  offscreen_check(m, width, height);
  gl_probe();
  Impl& r = *impl_;
  r.m = m;
  r.width = width;
  r.height = height;
  r.window.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!r.gl) throw RuntimeError("OSMesaCreateContextExt failed: no software OpenGL context");
  r.make_current();
  if (!glGetString(GL_VERSION)) throw RuntimeError("OSMesa made a context that does not answer (no GL_VERSION)");

  mjv_defaultOption(&r.opt);
  mjv_defaultScene(&r.scn);
  mjv_makeScene(m, &r.scn, 2000 + kMarkers);
  r.scn_made = true;
  mjr_defaultContext(&r.con);
  mjr_makeContext(m, &r.con, mjFONTSCALE_150);
  r.con_made = true;
  // mjr_setBuffer falls back to the window buffer without a word if the FBO is missing.
  mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
  if (r.con.currentBuffer != mjFB_OFFSCREEN)
    throw RuntimeError("MuJoCo off-screen framebuffer is not available with this OpenGL");
}

OffscreenRenderer::~OffscreenRenderer() = default;

Image OffscreenRenderer::render(const mjData* d, const std::string& camera, const std::vector<Marker>& markers,
                                bool shadows) {
  Impl& r = *impl_;
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  if (camera.empty()) {
    mjv_defaultFreeCamera(r.m, &cam);
  } else {
    offscreen_check(r.m, r.width, r.height, camera);
    const int id = mj_name2id(r.m, mjOBJ_CAMERA, camera.c_str());
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = id;
  }

  r.make_current();  // another renderer may have taken the thread's context
  mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
  // mjv_updateScene only reads d; it takes a non-const pointer for the perturbation API.
  mjv_updateScene(r.m, const_cast<mjData*>(d), &r.opt, nullptr, &cam, mjCAT_ALL, &r.scn);
  for (const Marker& k : markers) {
    if (r.scn.ngeom >= r.scn.maxgeom) break;
    mjvGeom& g = r.scn.geoms[r.scn.ngeom++];
    mjv_initGeom(&g, mjGEOM_BOX, k.size, k.pos, k.mat, k.rgba);
    g.emission = 0.2f;
    g.specular = 0;
  }
  r.scn.flags[mjRND_SHADOW] = shadows;
  r.scn.flags[mjRND_REFLECTION] = shadows;
  const mjrRect viewport{0, 0, r.width, r.height};
  mjr_render(viewport, &r.scn, &r.con);

  Image img;
  img.width = r.width;
  img.height = r.height;
  img.rgb.resize(static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height) * 3);
  std::vector<unsigned char> bottom_up(img.rgb.size());
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &r.con);
  const std::size_t row = static_cast<std::size_t>(r.width) * 3;
  for (int y = 0; y < r.height; ++y)
    std::memcpy(img.rgb.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(r.height - 1 - y) * row, row);
  return img;
}

}  // namespace sa

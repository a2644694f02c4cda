// Off-screen rendering (OSMesa) of every scene and PNG output.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "render/offscreen.hpp"
#include "robot/scene.hpp"
#include "util/error.hpp"
#include "util/png.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

// A scene given as MJCF text, loaded from a temporary file, and its data after mj_forward.
struct XmlScene {
  ModelPtr m;
  DataPtr d;
  XmlScene(const std::string& name, const std::string& xml) {
    const fs::path file = fs::temp_directory_path() / ("sabench_" + name + "_" + std::to_string(::getpid()) + ".xml");
    std::ofstream(file) << xml;
    m = scene_load(file.string());
    fs::remove(file);
    d = data_make(m.get());
    mj_forward(m.get(), d.get());
  }
};

class RenderScene : public ::testing::TestWithParam<const char*> {};

TEST_P(RenderScene, OverviewIsAFullPicture) {
  ModelPtr m = scene_load(GetParam());
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get());
  OffscreenRenderer r(m.get(), 320, 240);
  const Image img = r.render(d.get(), "overview");
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);
  ASSERT_EQ(img.rgb.size(), 320u * 240u * 3u);
  std::set<unsigned> colours;
  for (std::size_t i = 0; i < img.rgb.size(); i += 3)
    colours.insert(unsigned(img.rgb[i]) << 16 | unsigned(img.rgb[i + 1]) << 8 | img.rgb[i + 2]);
  EXPECT_GT(colours.size(), 500u);  // shaded geometry, not a cleared buffer
}

INSTANTIATE_TEST_SUITE_P(AllScenes, RenderScene, ::testing::Values("grasp", "spray", "spray_curved"));

// Row 0 of the image is the top: a red box above the camera axis, a blue one below.
TEST(Render, RowZeroIsTheTop) {
  const XmlScene s("updown", R"(<mujoco>
  <visual><headlight ambient="1 1 1" diffuse="0 0 0" specular="0 0 0"/></visual>
  <worldbody>
    <camera name="front" pos="0 0 0" xyaxes="0 -1 0 0 0 1"/>
    <geom type="box" size="0.1 2 1" pos="3 0 1.05" rgba="1 0 0 1"/>
    <geom type="box" size="0.1 2 1" pos="3 0 -1.05" rgba="0 0 1 1"/>
  </worldbody>
</mujoco>)");
  const ModelPtr& m = s.m;
  const DataPtr& d = s.d;
  OffscreenRenderer r(m.get(), 40, 30);
  const Image img = r.render(d.get(), "front");
  const auto px = [&img](int x, int y, int c) {
    return img.rgb[(std::size_t(y) * 40 + std::size_t(x)) * 3 + std::size_t(c)];
  };
  EXPECT_GT(px(20, 2, 0), 200);  // top: red
  EXPECT_LT(px(20, 2, 2), 50);
  EXPECT_GT(px(20, 27, 2), 200);  // bottom: blue
  EXPECT_LT(px(20, 27, 0), 50);
}

TEST(Render, FreeCameraAndRepeatedFrames) {
  ModelPtr m = scene_load("spray");
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get());
  OffscreenRenderer r(m.get(), 64, 48);
  const Image a = r.render(d.get());
  const Image b = r.render(d.get());
  EXPECT_EQ(a.rgb, b.rgb);  // deterministic
  // Two renderers in one process keep their own contexts.
  OffscreenRenderer r2(m.get(), 32, 24);
  EXPECT_EQ(r2.render(d.get(), "overview").width, 32);
  EXPECT_EQ(r.render(d.get()).rgb, a.rgb);
}

TEST(Render, UnknownCameraNamesTheCameras) {
  ModelPtr m = scene_load("grasp");
  DataPtr d = data_make(m.get());
  OffscreenRenderer r(m.get(), 32, 24);
  try {
    r.render(d.get(), "no_such_camera");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no_such_camera"), std::string::npos) << msg;
    EXPECT_NE(msg.find("overview"), std::string::npos) << msg;
  }
}

TEST(Render, SizeAboveOffscreenBufferIsAnInputError) {
  ModelPtr m = scene_load("grasp");
  try {
    OffscreenRenderer r(m.get(), 1921, 100);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("1921x100"), std::string::npos) << msg;
    EXPECT_NE(msg.find("offwidth"), std::string::npos) << msg;
  }
}

// Markers are drawn into the frame: a red box in front of the camera fills the middle of the image.
TEST(Render, MarkersAreDrawn) {
  const XmlScene s("markers", R"(<mujoco>
  <visual><headlight ambient="1 1 1" diffuse="0 0 0" specular="0 0 0"/></visual>
  <worldbody>
    <camera name="front" pos="0 0 0" xyaxes="0 -1 0 0 0 1"/>
    <geom type="plane" size="2 2 0.1" pos="3 0 0" zaxis="-1 0 0" rgba="0 0 1 1"/>
  </worldbody>
</mujoco>)");
  const auto share = [](const Image& img, int r, int g, int b) {  // of pixels within 40 of (r, g, b)
    std::size_t n = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3)
      n += std::abs(img.rgb[i] - r) < 40 && std::abs(img.rgb[i + 1] - g) < 40 && std::abs(img.rgb[i + 2] - b) < 40;
    return 3.0 * static_cast<double>(n) / static_cast<double>(img.rgb.size());
  };
  OffscreenRenderer r(s.m.get(), 40, 30);
  EXPECT_GT(share(r.render(s.d.get(), "front"), 0, 0, 255), 0.95);
  const Marker red{{2.9, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.01, 0.6, 0.6}, {1, 0, 0, 1}};
  const Image with = r.render(s.d.get(), "front", {red});
  EXPECT_GT(share(with, 255, 0, 0), 0.1);
  EXPECT_LT(share(with, 0, 0, 255), 0.9);
  EXPECT_GT(share(r.render(s.d.get(), "front"), 0, 0, 255), 0.95);  // only in that frame
}

TEST(Png, WritesAFileAtomically) {
  const fs::path dir =
      fs::temp_directory_path() / ("sabench_png_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::create_directories(dir);
  const fs::path out = dir / "img.png";
  Image img;
  img.width = 3;
  img.height = 2;
  img.rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30, 40, 50, 60, 70, 80, 90};
  png_write(out.string(), img);
  std::ifstream f(out, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);  // no temp file left behind
  fs::remove_all(dir);
}

TEST(Png, FailureNamesThePath) {
  Image img;
  img.width = 1;
  img.height = 1;
  img.rgb = {1, 2, 3};
  const std::string bad = "/nonexistent_dir_for_sabench/x.png";
  try {
    png_write(bad, img);
    FAIL() << "expected RuntimeError";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  img.rgb.clear();  // wrong size
  EXPECT_THROW(png_write((fs::temp_directory_path() / "sabench_bad.png").string(), img), RuntimeError);
}

}  // namespace
}  // namespace sa

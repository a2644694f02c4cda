// Videos through ffmpeg (render/video.hpp): frame count and duration checked with ffprobe, the
// file only on success, clear errors when ffmpeg is missing or fails.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "render/offscreen.hpp"
#include "render/video.hpp"
#include "robot/scene.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("sabench_video_" + std::to_string(::getpid()) + "_" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  int entries() const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(path)) n += e.exists();
    return n;
  }
};

// key=value lines of ffprobe for the video stream (frames counted by decoding) and the container.
std::map<std::string, std::string> probe(const fs::path& file) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,nb_read_frames,avg_frame_rate:format=duration "
      "-of default=noprint_wrappers=1 '" +
      file.string() + "'";
  std::map<std::string, std::string> out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    if (const auto eq = s.find('='); eq != std::string::npos) out[s.substr(0, eq)] = s.substr(eq + 1);
  }
  pclose(p);
  return out;
}

// 50 frames at 25 fps of the spraying scene with the arm turning, as a run writes them: the
// frame times follow simulated time (50 Hz cycles, every 2nd one a frame).
TEST(Video, FramesAndDurationAsWritten) {
  TempDir dir;
  const fs::path file = dir.path / "run.mp4";
  ModelPtr m = scene_load("spray");
  DataPtr d = data_make(m.get());
  scene_reset(m.get(), d.get());
  OffscreenRenderer r(m.get(), 160, 120);
  VideoWriter video(file.string(), 160, 120, 25);
  int last = -1;
  for (int cycle = 0; video.frames() < 50; ++cycle) {
    if (!video.due(0.02 * cycle)) continue;
    EXPECT_EQ(cycle, 2 * video.frames());  // frame k at cycle 2k
    d->qpos[0] = 0.02 * cycle;
    mj_forward(m.get(), d.get());
    video.write(r.render(d.get(), "overview"));
    last = cycle;
  }
  EXPECT_EQ(last, 98);
  EXPECT_FALSE(fs::exists(file));  // not before close
  video.close();
  ASSERT_TRUE(fs::is_regular_file(file));
  EXPECT_EQ(dir.entries(), 1);  // no partial file left, no frames on disk
  const auto info = probe(file);
  EXPECT_EQ(info.at("codec_name"), "h264");
  EXPECT_EQ(info.at("width"), "160");
  EXPECT_EQ(info.at("height"), "120");
  EXPECT_EQ(info.at("avg_frame_rate"), "25/1");
  EXPECT_EQ(info.at("nb_read_frames"), "50");
  EXPECT_NEAR(std::stod(info.at("duration")), 2.0, 1e-6);
}

TEST(Video, NothingWrittenWithoutClose) {
  TempDir dir;
  {
    VideoWriter video((dir.path / "run.mp4").string(), 32, 24, 25);
    Image black{32, 24, std::vector<unsigned char>(32 * 24 * 3, 0)};
    video.write(black);
  }  // e.g. the run failed: the destructor stops ffmpeg
  EXPECT_EQ(dir.entries(), 0);
}

TEST(Video, BadInputIsNamed) {
  TempDir dir;
  const std::string file = (dir.path / "run.mp4").string();
  EXPECT_THROW(VideoWriter odd(file, 33, 24, 25), InputError);  // odd width
  EXPECT_THROW(VideoWriter still(file, 32, 24, 0), InputError);
  EXPECT_THROW(VideoWriter into_dir(dir.path.string(), 32, 24, 25), InputError);  // a directory
  VideoWriter video(file, 32, 24, 25);
  try {
    video.write(Image{16, 16, std::vector<unsigned char>(16 * 16 * 3, 0)});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("16x16"), std::string::npos) << e.what();
  }
}

// PATH is this process's: the tests below set it and put it back.
struct PathOverride {
  std::string old = std::getenv("PATH") ? std::getenv("PATH") : "";
  explicit PathOverride(const std::string& p) { setenv("PATH", p.c_str(), 1); }
  ~PathOverride() { setenv("PATH", old.c_str(), 1); }
};

// DIR/bin/ffmpeg, a shell script standing in for ffmpeg, and PATH = DIR/bin while it lives (the
// script names other programs by their full path).
struct FakeFfmpeg {
  PathOverride path;
  FakeFfmpeg(const TempDir& dir, const std::string& script) : path((dir.path / "bin").string()) {
    fs::create_directories(dir.path / "bin");
    std::ofstream(dir.path / "bin" / "ffmpeg") << "#!/bin/sh\n" << script;
    fs::permissions(dir.path / "bin" / "ffmpeg", fs::perms::owner_all);
  }
};

TEST(Video, MissingFfmpegIsARuntimeError) {
  TempDir dir;
  PathOverride path(dir.path.string());  // no ffmpeg there
  try {
    VideoWriter video((dir.path / "run.mp4").string(), 32, 24, 25);
    FAIL() << "expected RuntimeError";
  } catch (const RuntimeError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cannot start ffmpeg"), std::string::npos) << msg;
    EXPECT_NE(msg.find("install-deps"), std::string::npos) << msg;
  }
  EXPECT_EQ(dir.entries(), 0);
}

// The error of closing a one-frame video through a fake ffmpeg that reads everything and then
// runs `tail` (its message and exit): "" if close succeeds. No file may be left either way.
std::string close_error(const std::string& tail) {
  TempDir dir;
  FakeFfmpeg fake(dir, "/bin/cat >/dev/null\n" + tail);
  VideoWriter video((dir.path / "run.mp4").string(), 32, 24, 25);
  video.write(Image{32, 24, std::vector<unsigned char>(32 * 24 * 3, 0)});
  std::string msg;
  try {
    video.close();
  } catch (const RuntimeError& e) {
    msg = e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path / "run.mp4"));
  EXPECT_EQ(dir.entries(), 1);  // bin/ only
  return msg;
}

// An ffmpeg that fails: its exit status is checked at close, its message passed on.
TEST(Video, FailingFfmpegIsARuntimeErrorAtClose) {
  const std::string msg = close_error("echo 'fake encoder failure' >&2\nexit 3\n");
  EXPECT_NE(msg.find("exited with status 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fake encoder failure"), std::string::npos) << msg;
}

// ffmpeg 5.1 exits 0 after "Error writing trailer ...: No space left on device": what it says at
// -loglevel error fails the video.
TEST(Video, FfmpegThatReportsAnErrorAndExitsZeroIsARuntimeError) {
  const std::string msg = close_error("echo 'Error writing trailer: No space left on device' >&2\nexit 0\n");
  EXPECT_NE(msg.find("ffmpeg reported an error: Error writing trailer: No space left on device"), std::string::npos)
      << msg;
}

// An ffmpeg that exits at once: the next frame is a RuntimeError, not a SIGPIPE.
TEST(Video, FfmpegThatStopsReadingIsARuntimeError) {
  TempDir dir;
  FakeFfmpeg fake(dir, "echo 'gone' >&2\nexit 1\n");
  VideoWriter video((dir.path / "run.mp4").string(), 320, 240, 25);
  const Image frame{320, 240, std::vector<unsigned char>(320 * 240 * 3, 0)};
  try {
    for (int k = 0; k < 100; ++k) video.write(frame);  // 23 MB: more than any socket buffer
    FAIL() << "expected RuntimeError";
  } catch (const RuntimeError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("stopped reading frames"), std::string::npos) << msg;
    EXPECT_NE(msg.find("gone"), std::string::npos) << msg;
  }
  EXPECT_EQ(dir.entries(), 1);
}

}  // namespace
}  // namespace sa

#pragma once
// A video of a run: frames (e.g. OffscreenRenderer::render) piped as raw RGB to Debian's ffmpeg,
// which encodes them with libx264 (yuv420p, playable everywhere) into an .mp4. No frame touches the
// disk. The file appears only if ffmpeg succeeded: it is written to a hidden sibling
// (.NAME.partial-PID) and renamed into place by close(); anything else leaves no file behind.
//
// Video time is simulated time: call due(t) every control cycle with the simulated time and write
// a frame when it says so. At 25 fps and 50 Hz control that is every 2nd cycle:
//
//   VideoWriter video(path, 960, 720, 25);
//   for (each cycle, t = simulated time after it)
//     if (video.due(t)) video.write(renderer.render(d, "overview"));
//   video.close();
#include <string>
#include <sys/types.h>

#include "util/png.hpp"

namespace sa {

class VideoWriter {
 public:
  // How long ffmpeg may make no progress (no CPU time, its file not growing) while sabench waits
  // for it to take a frame or to finish: a fake or stuck ffmpeg on PATH hung the run for ever.
  static constexpr int kStallSeconds = 10;

  // Starts ffmpeg for frames of width x height (both even: 4:2:0 chroma needs it) at fps frames
  // per second. Throws InputError for a bad size or rate or a path that is an existing non-file,
  // RuntimeError if ffmpeg cannot be started (not installed: scripts/install-deps). Messages name
  // the file as `shown` (the user's path, when path is inside a run's temporary directory).
  VideoWriter(const std::string& path, int width, int height, int fps, const std::string& shown = "");
  // Without close() (e.g. the run failed): stops ffmpeg and removes the partial file.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // True when the next frame's time k / fps has been reached at simulated time t (s).
  bool due(double t) const;
  // Sends one frame. Throws InputError if its size is not the video's, RuntimeError if ffmpeg
  // stopped (with its message).
  void write(const Image& frame);
  // Ends the stream and waits for ffmpeg; throws RuntimeError (with ffmpeg's message) unless it
  // exited with status 0, else renames the file into place.
  void close();

  int frames() const { return frames_; }
  int fps() const { return fps_; }

 private:
  // Ends the stream and waits for ffmpeg: "" if it exited 0, else how it ended and its message.
  std::string finish();
  void discard();  // removes the partial file
  std::string ffmpeg_log() const;
  // ffmpeg's CPU time (clock ticks) plus the size of the file it writes: what changes while it
  // works. Unchanged for kStallSeconds while sabench waits on it, ffmpeg is stopped as hung.
  long long progress() const;
  std::string stall_check(long long& last, int& idle);

  std::string path_, name_, partial_;
  int width_ = 0, height_ = 0, fps_ = 0, frames_ = 0;
  int fd_ = -1;      // our end of the socket that is ffmpeg's stdin
  int log_fd_ = -1;  // ffmpeg's stderr: an unlinked temporary file
  pid_t pid_ = -1;
};

// RuntimeError naming `what` unless an executable ffmpeg is on PATH (what VideoWriter starts).
void ffmpeg_check(const std::string& what);

}  // namespace sa

#include "render/video.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace fs = std::filesystem;

VideoWriter::VideoWriter(const std::string& path, int width, int height, int fps, const std::string& shown)
    : path_(path), name_(shown.empty() ? path : shown), width_(width), height_(height), fps_(fps) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw InputError("video '" + name_ + "': size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": expected a positive, even width and height (H.264 with 4:2:0 chroma)");
  if (fps < 1 || fps > 240)
    throw InputError("video '" + name_ + "': " + std::to_string(fps) + " fps: expected 1..240 frames per second");
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
    throw InputError("video '" + name_ + "': exists and is not a regular file; give a file name such as run.mp4");
  const fs::path p(path);
  partial_ =
      (p.parent_path() / (std::string(".") + p.filename().string() + ".partial-" + std::to_string(getpid()))).string();

  // A socket, not a pipe, so that a write to an ffmpeg that died is EPIPE (MSG_NOSIGNAL), never a
  // SIGPIPE that would kill the run.
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw RuntimeError("video '" + name_ + "': socketpair: " + std::strerror(errno));
  FILE* log = std::tmpfile();  // unlinked: nothing is left on disk
  if (!log) {
    ::close(sv[0]);
    ::close(sv[1]);
    throw RuntimeError("video '" + name_ + "': cannot create a temporary file for ffmpeg's messages");
  }
  log_fd_ = fcntl(fileno(log), F_DUPFD_CLOEXEC, 3);
  std::fclose(log);
  fd_ = sv[0];

  const std::string size = std::to_string(width) + "x" + std::to_string(height), rate = std::to_string(fps);
  std::vector<std::string> args{
      "ffmpeg",   "-hide_banner", "-loglevel", "error",      "-y", "-f",  "rawvideo", "-pix_fmt", "rgb24",
      "-s",       size,           "-r",        rate,         "-i", "-",   "-an",      "-c:v",     "libx264",
      "-pix_fmt", "yuv420p",      "-movflags", "+faststart", "-f", "mp4", partial_};
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, sv[1], 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, log_fd_, 2);
  const int rc = posix_spawnp(&pid_, "ffmpeg", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(sv[1]);
  if (rc != 0) {
    pid_ = -1;
    finish();
    partial_.clear();
    throw RuntimeError("video '" + name_ + "': cannot start ffmpeg: " + std::strerror(rc) +
                       (rc == ENOENT ? " (not on PATH: install Debian's ffmpeg, scripts/install-deps)" : ""));
  }
}

VideoWriter::~VideoWriter() {
  if (pid_ > 0) kill(pid_, SIGKILL);
  finish();
  discard();
}

std::string VideoWriter::finish() {
  if (fd_ >= 0) ::close(fd_);  // end of stream: ffmpeg finishes the file
  fd_ = -1;
  std::string err;
  if (pid_ > 0) {
    int status = 0;
    long long last = progress();
    int idle = 0;
    std::string stalled;
    for (int ticks = 0;; ++ticks) {
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_ || (r < 0 && errno != EINTR)) break;
      if (ticks % 10 == 9 && stalled.empty() && !(stalled = stall_check(last, idle)).empty()) kill(pid_, SIGKILL);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    pid_ = -1;
    if (!stalled.empty()) {
      if (log_fd_ >= 0) ::close(log_fd_);
      log_fd_ = -1;
      return stalled + " after the last frame";
    }
    // At -loglevel error any message is an error: ffmpeg 5.1 exits 0 after "Error writing trailer
    // ...: No space left on device", leaving a cut-off MP4 that no player opens.
    const std::string log = ffmpeg_log();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      err = "ffmpeg " + (WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                           : "was killed by signal " + std::to_string(WTERMSIG(status)));
    else if (!log.empty()) err = "ffmpeg reported an error";
    if (!err.empty() && !log.empty()) err += ": " + log;
  }
  if (log_fd_ >= 0) ::close(log_fd_);
  log_fd_ = -1;
  return err;
}

void VideoWriter::discard() {
  std::error_code ec;
  if (!partial_.empty()) fs::remove(partial_, ec);
  partial_.clear();
}

bool VideoWriter::due(double t) const {
  // Frame k shows the first cycle at or after k / fps (a nanosecond's slack for rounding of t).
  return t + 1e-9 >= static_cast<double>(frames_) / fps_;
}

std::string VideoWriter::ffmpeg_log() const {
  std::string text;
  char buf[4096];
  for (off_t at = 0;;) {
    const ssize_t n = pread(log_fd_, buf, sizeof buf, at);
    if (n <= 0) break;
    text.append(buf, static_cast<size_t>(n));
    at += n;
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  // ffmpeg names the hidden file it writes: the message names the video as the user gave it.
  for (auto at = partial_.empty() ? std::string::npos : text.find(partial_); at != std::string::npos;
       at = text.find(partial_, at + name_.size()))
    text.replace(at, partial_.size(), name_);
  if (text.size() > 600) text = "..." + text.substr(text.size() - 600);
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}

void VideoWriter::write(const Image& frame) {
  if (pid_ <= 0) throw RuntimeError("video '" + name_ + "': write after close");
  if (frame.width != width_ || frame.height != height_ ||
      frame.rgb.size() != static_cast<size_t>(width_) * static_cast<size_t>(height_) * 3)
    throw InputError("video '" + name_ + "': frame of " + std::to_string(frame.width) + "x" +
                     std::to_string(frame.height) + " for a video of " + std::to_string(width_) + "x" +
                     std::to_string(height_));
  const unsigned char* p = frame.rgb.data();
  size_t left = frame.rgb.size();
  long long last = progress();
  int idle = 0;
  while (left > 0) {
    // Wait for room on the socket a second at a time, so that an ffmpeg that reads nothing and
    // works on nothing is found (it blocked send for ever).
    pollfd pfd{fd_, POLLOUT, 0};
    if (const int r = poll(&pfd, 1, 1000); r == 0) {
      if (const std::string stalled = stall_check(last, idle); !stalled.empty()) {
        kill(pid_, SIGKILL);
        finish();
        discard();
        throw RuntimeError("video '" + name_ + "': " + stalled + " (frame " + std::to_string(frames_ + 1) + ")");
      }
      continue;
    }
    const ssize_t n = send(fd_, p, left, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno), err = finish();
      discard();
      throw RuntimeError("video '" + name_ + "': ffmpeg stopped reading frames (" + why + ")" +
                         (err.empty() ? "" : ": " + err));
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  ++frames_;
}

void VideoWriter::close() {
  if (pid_ <= 0) throw RuntimeError("video '" + name_ + "': close() after close() or a failed write");
  if (const std::string err = finish(); !err.empty()) {
    discard();
    throw RuntimeError("video '" + name_ + "': " + err);
  }
  // ffmpeg (or whatever answers to the name on PATH) exited 0: what it wrote must be an MP4.
  if (!file_has_format(partial_, kMp4Format)) {
    std::error_code size_ec;
    const auto size = fs::file_size(partial_, size_ec);
    discard();
    throw RuntimeError("video '" + name_ + "': ffmpeg exited 0 but wrote " +
                       (size_ec ? std::string("no file") : "no MP4 video (" + std::to_string(size) + " bytes)") +
                       ": expected Debian's ffmpeg on PATH (scripts/install-deps)");
  }
  std::error_code ec;
  fs::rename(partial_, path_, ec);
  if (ec) {
    discard();
    throw RuntimeError("video '" + name_ + "': cannot move the finished video into place: " + ec.message());
  }
  partial_.clear();
}

long long VideoWriter::progress() const {
  long long ticks = 0;
  std::ifstream stat("/proc/" + std::to_string(pid_) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  // Fields 14 and 15 (utime, stime) follow the command name, which may hold blanks: after ')'.
  if (const auto at = text.rfind(')'); at != std::string::npos) {
    std::istringstream rest(text.substr(at + 1));
    std::string field;
    for (int i = 3; i <= 15 && rest >> field; ++i)
      if (i >= 14) ticks += std::atoll(field.c_str());
  }
  std::error_code ec;
  const auto size = fs::file_size(partial_, ec);
  return ticks + (ec ? 0 : static_cast<long long>(size));
}

std::string VideoWriter::stall_check(long long& last, int& idle) {
  const long long now = progress();
  idle = now == last ? idle + 1 : 0;
  last = now;
  if (idle < kStallSeconds) return {};
  return "ffmpeg made no progress for " + std::to_string(kStallSeconds) +
         " s (no CPU time used, its file did not grow) and was stopped";
}

void ffmpeg_check(const std::string& what) {
  // posix_spawnp's own search: the first executable "ffmpeg" in PATH.
  const char* env = std::getenv("PATH");
  std::string path = env ? env : "";
  for (std::size_t a = 0; a <= path.size();) {
    const std::size_t b = std::min(path.find(':', a), path.size());
    const std::string dir = b > a ? path.substr(a, b - a) : ".";
    if (access((dir + "/ffmpeg").c_str(), X_OK) == 0) return;
    a = b + 1;
  }
  throw RuntimeError(what + ": ffmpeg is not on PATH (install Debian's ffmpeg: scripts/install-deps)");
}

}  // namespace sa

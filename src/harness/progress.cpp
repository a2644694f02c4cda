#include "harness/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "harness/run_process.hpp"

namespace sa {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof(buf), "%lds", t);
  return buf;
}

Progress::Progress(int total, const std::string& label)
    : total_(total), label_(label), enabled_(isatty(STDERR_FILENO) != 0), start_(now_s()) {}

void Progress::update(int done, int failed, int running) {
  if (!enabled_ || total_ <= 0) return;
  const double elapsed = now_s() - start_;
  const double rate = elapsed > 0 ? done / elapsed : 0;  // runs per second this session
  const int width = 24;
  const int filled = done * width / total_;  // total_ > 0 here
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(width, '.');
  char buf[256];
  std::snprintf(buf, sizeof(buf), "\r%s [%s] %d/%d runs%s, %d running, %.2f runs/min, elapsed %s, left %s\033[K",
                label_.c_str(), bar.c_str(), done, total_,
                failed ? (", " + std::to_string(failed) + " failed").c_str() : "", running, rate * 60,
                format_duration(elapsed).c_str(), done ? format_duration((total_ - done) / rate).c_str() : "?");
  std::fputs(buf, stderr);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (drawn_) std::fputs("\n", stderr);
  drawn_ = false;
}

}  // namespace sa

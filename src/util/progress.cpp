#include "util/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "util/clock.hpp"

namespace sa {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60) std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof(buf), "%lds", t);
  return buf;
}

Progress::Progress(double total, std::string label, std::string unit, bool quiet)
    : total_(total),
      label_(std::move(label)),
      unit_(std::move(unit)),
      quiet_(quiet || total <= 0),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(wall_s()) {}

void Progress::update(double done, const std::string& detail) {
  done_ = done;
  detail_ = detail;
  if (quiet_) return;
  const double now = wall_s();
  if (now - last_draw_ < (tty_ ? 0.1 : 5.0) || (!tty_ && now - start_ < 5.0)) return;
  last_draw_ = now;
  draw(done, detail, false);
}

void Progress::draw(double done, const std::string& detail, bool last) {
  const double elapsed = wall_s() - start_;
  const double rate = elapsed > 0 ? done / elapsed : 0;
  const bool per_min = rate < 1;  // runs of a sweep: per minute reads better
  char count[160], timing[160];
  const std::string left = last ? "0s" : done > 0 ? format_duration((total_ - done) / rate) : "?";
  std::snprintf(count, sizeof(count), "%.0f/%.0f %s%s%s", done, total_, unit_.c_str(), detail.empty() ? "" : ", ",
                detail.c_str());
  std::snprintf(timing, sizeof(timing), "%.3g %s/%s, elapsed %s, left %s", per_min ? 60 * rate : rate, unit_.c_str(),
                per_min ? "min" : "s", format_duration(elapsed).c_str(), left.c_str());
  if (tty_) {
    const int width = 24;
    std::string bar(static_cast<std::size_t>(std::clamp(done / total_, 0.0, 1.0) * width), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %s, %s\033[K%s", label_.c_str(), bar.c_str(), count, timing, last ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %s, %s\n", label_.c_str(), count, timing);
  }
  std::fflush(stderr);
  drawn_ = true;
  drawn_done_ = done;
  drawn_detail_ = detail;
}

void Progress::finish() {
  if (quiet_) return;
  // A last line: on a terminal always (it ends the bar), in a log when lines were printed and the
  // last one said something else (a log of a check pass that ended at a line showed it twice).
  if (tty_ || (drawn_ && (done_ != drawn_done_ || detail_ != drawn_detail_))) draw(done_, detail_, true);
  drawn_ = false;
}

}  // namespace sa

#pragma once
// Progress of a long job on stderr: done of total (runs of a sweep, cycles of a run), the rate,
// elapsed and remaining time. On a terminal a bar redrawn in place (at most 10 times a second);
// otherwise (a log, a Slurm job) one line every 5 s and a last one at the end, so a log shows that
// the job is alive and how far it got. quiet: nothing.
#include <string>

namespace sa {

class Progress {
 public:
  // unit: what is counted, plural ("runs", "cycles").
  Progress(double total, std::string label, std::string unit, bool quiet = false);
  // detail: shown after the count, e.g. "1 failed, 2 running".
  void update(double done, const std::string& detail = "");
  void finish();  // the last line (ends the bar's line on a terminal)

 private:
  void draw(double done, const std::string& detail, bool last);

  double total_;
  std::string label_, unit_;
  bool quiet_, tty_;
  double start_, last_draw_ = -1e9;
  double done_ = 0;
  std::string detail_;
  bool drawn_ = false;
  double drawn_done_ = -1;    // the count of the last line drawn
  std::string drawn_detail_;  // and its detail
};

std::string format_duration(double seconds);

}  // namespace sa

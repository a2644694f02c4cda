#pragma once
// The sweep's progress bar on stderr: runs done of the total, failures, rate and time left,
// redrawn in place. Silent when stderr is not a terminal (logs and CI get only the final line).
#include <string>

namespace sa {

class Progress {
 public:
  // total: runs this invocation will run (finished ones are already skipped).
  Progress(int total, const std::string& label);
  void update(int done, int failed, int running);
  void finish();  // ends the bar's line
  bool enabled() const { return enabled_; }

 private:
  int total_;
  std::string label_;
  bool enabled_;
  double start_;
  bool drawn_ = false;
};

std::string format_duration(double seconds);

}  // namespace sa

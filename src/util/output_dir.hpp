#pragma once
// A run's output directory, written as a whole. Files go into a temporary sibling directory that
// replaces DIR only when the run completes (commit); a run that fails or is interrupted leaves DIR
// exactly as it was, so results that were complete stay intact.
//
// Interrupted: while an OutputDir exists, SIGINT and SIGTERM (unless ignored) remove its temporary
// directory ".DIR.partial-PID" (async-signal-safe calls only), print one line, and then take their
// previous action (by default the process ends by the signal: exit 130 / 143 in a shell). A signal
// during commit() waits for the renames to finish (the new results are then complete). Only
// SIGKILL can leave the hidden siblings behind; the next OutputDir of the same DIR removes them
// (output_dir_remove_stale).
#include <string>

namespace sa {

class OutputDir {
 public:
  // Creates the temporary directory next to dir. Throws RuntimeError naming dir if that fails.
  explicit OutputDir(std::string dir);
  ~OutputDir();  // removes the temporary directory unless committed
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Path of a file inside the (temporary) directory.
  std::string file(const std::string& name) const;
  // Replaces dir with the temporary directory (renames; the old dir is removed afterwards).
  void commit();
  const std::string& final_path() const { return dir_; }

 private:
  std::string dir_, tmp_;
  bool committed_ = false;
  int slot_ = -1;  // this directory's entry in the signal handler's table (-1: none)
};

// Cleans up after OutputDirs of processes that are gone (killed with SIGKILL) in directory
// `parent`: their hidden siblings ".NAME.partial-PID" are removed, ".NAME.old-PID" (killed between
// commit's two renames) is put back as NAME if NAME is missing, else removed. name empty: those of
// every NAME in parent (a sweep's runs/), else only NAME's. Live processes' siblings are kept.
void output_dir_remove_stale(const std::string& parent, const std::string& name = "");

// Writes text to path, throwing RuntimeError naming the path when it cannot be written.
void write_text(const std::string& path, const std::string& text);

}  // namespace sa

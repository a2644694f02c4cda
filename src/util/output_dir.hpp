#pragma once
// A run's output directory, written as a whole. Files go into a temporary sibling directory that
// replaces DIR only when the run completes (commit); a run that fails or is interrupted leaves DIR
// exactly as it was, so results that were complete stay intact.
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
};

// Writes text to path, throwing RuntimeError naming the path when it cannot be written.
void write_text(const std::string& path, const std::string& text);

}  // namespace sa

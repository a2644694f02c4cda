#pragma once
// One file replaced as a whole: written to a hidden temporary sibling, then renamed over the
// target, so a reader (or a rerun after SIGKILL) sees either the old file or the new one, never
// half of one. The run directories themselves go through util/output_dir.hpp.
#include <string>

namespace sa {

// Throws RuntimeError naming the path when it cannot be written.
void write_text_atomic(const std::string& path, const std::string& text);

// The whole file, or "" if it does not exist. InputError naming the path when it is something else
// than a regular file (a FIFO would block the read forever, a device never end) or cannot be read
// (with the system's reason, e.g. no permission).
std::string read_text(const std::string& path);

}  // namespace sa

#include "harness/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa {

namespace fs = std::filesystem;

void write_text_atomic(const std::string& path, const std::string& text) {
  const fs::path p(path);
  const fs::path tmp =
      p.parent_path() / (std::string(".") + p.filename().string() + ".tmp-" + std::to_string(getpid()));
  std::error_code ec;
  try {
    write_text(tmp.string(), text);
  } catch (const RuntimeError& e) {
    fs::remove(tmp, ec);         // a full disk or a file size limit leaves no hidden leftover
    std::string msg = e.what();  // named by the user's path, not the hidden temporary one
    if (const auto at = msg.find(tmp.string()); at != std::string::npos) msg.replace(at, tmp.string().size(), path);
    throw RuntimeError(msg);
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RuntimeError("cannot write '" + path + "': " + ec.message());
  }
}

std::string read_text(const std::string& path) {
  // What sabench reads back is a file it wrote: a FIFO or a device there would block the read
  // forever (or never end), so it is refused, named as what it is.
  if (const std::string kind = path_kind(path, /*follow=*/true); kind != "a regular file" && kind != "nothing")
    throw InputError("'" + path + "' is " + kind + ": expected a regular file as sabench writes it");
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace sa

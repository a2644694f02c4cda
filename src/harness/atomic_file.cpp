#include "harness/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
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
  const std::string kind = path_kind(path, /*follow=*/true);
  if (kind == "nothing") return {};
  if (kind != "a regular file")
    throw InputError("'" + path + "' is " + kind + ": expected a regular file as sabench writes it");
  // A file that is there but cannot be read (no permission) is no empty one: a sweep file so was
  // "missing required key 'experiment'".
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  if (in) ss << in.rdbuf();
  if (!in || in.bad()) {
    const int err = errno;
    const std::string what = "cannot read '" + path + "'" + (err ? std::string(": ") + std::strerror(err) : "");
    // The system's limits are no fault of the file (exit 1, not 2).
    if (err == EMFILE || err == ENFILE || err == ENOMEM || err == EIO) throw RuntimeError(what);
    throw InputError(what);
  }
  return ss.str();
}

}  // namespace sa

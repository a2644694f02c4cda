#include "util/output_dir.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "util/error.hpp"

namespace sa {

namespace fs = std::filesystem;

namespace {

// A hidden sibling of p: "dir/.name<tag>-<pid>".
fs::path hidden_sibling(const fs::path& p, const char* tag) {
  std::string name = ".";
  name += p.filename().string();
  name += tag;
  name += std::to_string(getpid());
  return p.parent_path() / name;
}

}  // namespace

OutputDir::OutputDir(std::string dir) : dir_(std::move(dir)) {
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  const fs::path p = fs::absolute(dir_);
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw RuntimeError("--out '" + dir_ + "': cannot create directory: " + ec.message());
  if (fs::exists(p) && !fs::is_directory(p))
    throw RuntimeError("--out '" + dir_ + "': exists and is not a directory");
  tmp_ = hidden_sibling(p, ".partial-").string();
  fs::remove_all(tmp_, ec);
  if (!fs::create_directory(tmp_, ec) || ec)
    throw RuntimeError("--out '" + dir_ + "': cannot create directory: " + (ec ? ec.message() : "unknown error"));
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

std::string OutputDir::file(const std::string& name) const { return (fs::path(tmp_) / name).string(); }

void OutputDir::commit() {
  const fs::path p = fs::absolute(dir_);
  std::error_code ec;
  fs::path old;
  if (fs::exists(p)) {
    old = hidden_sibling(p, ".old-");
    fs::rename(p, old, ec);
    if (ec) throw RuntimeError("--out '" + dir_ + "': cannot replace the old results: " + ec.message());
  }
  fs::rename(tmp_, p, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, p);  // put the old results back
    throw RuntimeError("--out '" + dir_ + "': cannot move the results into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw RuntimeError("cannot write '" + path + "'");
}

}  // namespace sa

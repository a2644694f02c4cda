// libFuzzer harness for the operator command-log parser (grasp/command_source.cpp). Whatever the
// bytes, command_log_load either throws InputError or returns rows that hold the documented
// contract (finite, t >= 0 and non-decreasing); those rows written with command_log_format read
// back identical (a replay is exact), and so do the recorded config lines ("# sabench given:",
// "# sabench config:": JSON objects); every recorded value either converts to a config value or is
// refused with InputError; and replaying the rows never reads out of bounds.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "grasp/command_source.hpp"
#include "util/config.hpp"
#include "util/error.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/sabench-fuzz-log-" + std::to_string(getpid()) + ".csv";
  static const std::string again = "/tmp/sabench-fuzz-log-" + std::to_string(getpid()) + "-again.csv";
  write(path, std::string(reinterpret_cast<const char*>(data), size));
  sa::CommandLog log;
  try {
    log = sa::command_log_read(path);
  } catch (const sa::InputError&) {
    return 0;
  }
  const std::vector<sa::LogRow>& rows = log.rows;
  check(log.given.is_null() || log.given.is_object());
  check(log.config.is_null() || log.config.is_object());
  if (log.given.is_object())
    for (const auto& v : log.given) try {
        (void)sa::value_from_json(v, "fuzz");
      } catch (const sa::InputError&) {
      }
  check(!rows.empty());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    check(std::isfinite(rows[i].t) && rows[i].t >= 0 && rows[i].v.allFinite());
    if (i > 0) check(rows[i].t >= rows[i - 1].t);
  }
  write(again, sa::command_log_format(rows, log));
  const sa::CommandLog back_log = sa::command_log_read(again);  // must not throw
  check(back_log.given == log.given && back_log.config == log.config && back_log.scene_digest == log.scene_digest);
  const std::vector<sa::LogRow>& back = back_log.rows;
  check(back.size() == rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    check(back[i].t == rows[i].t && back[i].v == rows[i].v && back[i].grip == rows[i].grip);

  sa::LogReplay replay(rows, 0.02);
  sa::OperatorView view;
  sa::GripCommand c;
  for (int k = 0; k < 200; ++k) {
    view.t = rows.front().t + 0.02 * (k - 2);
    if (!replay.next(view, c)) break;
    check(c.v.allFinite());
  }
  return 0;
}

#include "harness/machine_context.hpp"

#include <coin/IpoptConfig.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

#ifndef SABENCH_SOURCE_DIR
#define SABENCH_SOURCE_DIR "."
#endif
#ifndef SABENCH_BUILD_TYPE
#define SABENCH_BUILD_TYPE "unknown"
#endif

namespace sa {

namespace {

std::string first_line_of(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[256];
    if (std::fgets(buf, sizeof(buf), p)) out = buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

nlohmann::json machine_context() {
  nlohmann::json j;
  char host[256] = "";
  gethostname(host, sizeof(host) - 1);
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  j["date"] = date;
  j["host"] = host;
  j["cpu"] = cpu_model();
  j["cores"] = std::thread::hardware_concurrency();
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3) j["load_avg"] = {load[0], load[1], load[2]};
#if defined(__clang__)
  j["compiler"] = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  j["compiler"] = std::string("gcc ") + __VERSION__;
#endif
  j["build_type"] = SABENCH_BUILD_TYPE;
  const int v = mj_version();
  j["mujoco"] = std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
  j["ipopt"] = IPOPT_VERSION;
  // --no-optional-locks: reading the revision must not touch the repository's index.
  const std::string git = "git --no-optional-locks -C '" + std::string(SABENCH_SOURCE_DIR) + "' ";
  const std::string rev = first_line_of(git + "rev-parse HEAD 2>/dev/null");
  j["git_revision"] = rev.empty() ? "unknown" : rev;
  if (!rev.empty()) j["git_dirty"] = !first_line_of(git + "status --porcelain --untracked-files=no 2>/dev/null").empty();
  return j;
}

}  // namespace sa

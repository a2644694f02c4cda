#include "harness/machine_context.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

#include "util/build_info.hpp"

namespace sa {

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

int cpus_usable() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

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
  if (getloadavg(load, 3) == 3)  // as /proc/loadavg has them: two decimals
    j["load_avg"] = {std::round(load[0] * 100) / 100, std::round(load[1] * 100) / 100, std::round(load[2] * 100) / 100};
  // What the binary is, from one source (util/build_info.hpp): the revision it was built from.
  const BuildInfo& b = build_info();
  j["sabench"] = b.version;
  j["compiler"] = b.compiler;
  j["build_type"] = b.build_type;
  j["mujoco"] = b.mujoco;
  j["ipopt"] = b.ipopt;
  j["nlopt"] = b.nlopt;
  j["git_revision"] = b.git_revision;
  if (b.git_dirty) j["git_dirty"] = *b.git_dirty;
  return j;
}

}  // namespace sa

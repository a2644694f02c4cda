#include "bench_scene.hpp"

#include <algorithm>
#include <time.h>

namespace sa {

BenchScene::BenchScene() : home(arm_home(m.get(), arm)) {}

BenchScene& bench_scene() {
  static BenchScene s;
  return s;
}

std::vector<std::string>& bench_sets() {
  static std::vector<std::string> sets;
  return sets;
}

Config bench_config(const std::vector<std::string>& more) {
  Config c;
  for (const auto& s : bench_sets()) c.set(s);
  for (const auto& s : more) c.set(s);
  return c;
}

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double kinematics_jacobian_s() {
  static const double t = [] {
    BenchScene& s = bench_scene();
    ArmKin k = arm_kin_make(s.arm);
    EffFrame f;
    Vec7 x = s.home;
    std::vector<double> batches;
    for (int b = 0; b < 7; ++b) {
      const double t0 = thread_cpu_s();
      for (int i = 0; i < 10000; ++i) {
        x[0] += 1e-9;  // a new state each time
        eff_frame_eval(s.arm, k, s.nozzle, x, f);
      }
      batches.push_back((thread_cpu_s() - t0) / 10000);
    }
    std::nth_element(batches.begin(), batches.begin() + 3, batches.end());
    return batches[3];
  }();
  return t;
}

}  // namespace sa

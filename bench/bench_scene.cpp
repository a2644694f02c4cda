#include "bench_scene.hpp"

#include <algorithm>
#include <random>

#include "harness/experiments.hpp"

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

Settings bench_settings(const std::vector<std::string>& more) {
  Config c;
  for (const auto& s : bench_sets()) c.set(s);
  for (const auto& s : more) c.set(s);
  return experiment_settings("spray", c);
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

namespace {

constexpr int kPerRow = 250;  // 1 m / 4 mm

Vec3 raster_point(int i) {
  const int row = i / kPerRow, k = i % kPerRow;
  const double along = 0.004 * (row % 2 ? kPerRow - 1 - k : k);  // back and forth
  return Vec3(0.8, along - 0.5, 0.6 - 0.07 * row);
}

}  // namespace

Vec3 ga_history(History& e, int n, GaLayout layout) {
  if (layout == GaLayout::Raster) {
    for (int i = 0; i < n; ++i) e.add(raster_point(i));
    // 1 cm beside the middle of the last complete row, where the kernel sees its points.
    const int row = std::max(n / kPerRow - 1, 0);
    return raster_point(row * kPerRow + kPerRow / 2) - Vec3(0, 0, 0.01);
  }
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < n; ++i) {
    const double z = u(rng), y = u(rng);  // named draws, in gcc's order (tests/test_draw_order.sh)
    e.add(Vec3(0.8, y, 0.6 + z));
  }
  return Vec3(0.8, 0.0, 0.6);
}

}  // namespace sa

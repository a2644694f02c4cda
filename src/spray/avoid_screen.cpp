#include "spray/avoid_screen.hpp"

#include <algorithm>
#include <cmath>

namespace sa {

namespace {

// Slack on the keep test, in m: the bound is exact, the arithmetic is not; keeping a point too
// many only costs a row.
constexpr double kRoundoff = 1e-9;

}  // namespace

AvoidScreen::AvoidScreen(const Arm& arm, int site) : arm_(arm), kin_(arm_kin_make(arm)), site_(site) {}

double AvoidScreen::axis_distance(const Vec3& e) const {
  const Vec3 pe = f_.R.transpose() * (e - f_.o);
  return std::hypot(pe.x(), pe.y());
}

double AvoidScreen::margin(const Vec3& e) const {
  const Vec3 v = e - f_.o;
  double m = 0;
  for (int k = 0; k < kArmDof; ++k) m += (f_.Jw().col(k).cross(v) + f_.Jp().col(k)).norm() * delta_[k];
  return m;
}

std::span<const Vec3> AvoidScreen::select(const History& e, double r, const Vec7& x_t, const Vec7& lo, const Vec7& hi) {
  eff_frame_eval(arm_, kin_, site_, x_t, f_);
  delta_ = (hi - x_t).cwiseMax(x_t - lo).cwiseMax(0.0);
  const double turn = delta_.sum();  // bound on how far the axis direction can turn
  const auto points = e.points();
  index_.clear();
  cells_tested_ = 0;
  e.grid().for_each_cell([&](const Vec3& c, double h, std::span<const int> cell) {
    if (axis_distance(c) - h - margin(c) - h * turn >= r + kRoundoff) return;
    ++cells_tested_;
    for (int i : cell)
      if (axis_distance(points[i]) - margin(points[i]) < r + kRoundoff) index_.push_back(i);
  });
  std::sort(index_.begin(), index_.end());
  kept_.clear();
  for (int i : index_) kept_.push_back(points[i]);
  return kept_;
}

}  // namespace sa

#include "core/avoid_screen.hpp"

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

std::span<const Vec3> AvoidScreen::select(const History& e, double r, const Vec7& x_t, const Vec7& lo,
                                          const Vec7& hi) {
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

namespace {

// Distance from being active, m, within which a point joins the working set: a third of the
// default radius and more than the aim point moves in a cycle (4 mm at 0.2 m/s), so a re-solve is
// rare. A failed solve ends the rounds (the cycle then sends the clamped iterate, as always).
constexpr double kNear = 0.01;

}  // namespace

int AvoidWorkingSet::add_near(const EffFrame& f) {
  const double near = avoid_.r + kNear;
  const auto points = history_->points();
  const auto d = [&](const Vec3& e) {
    const Vec3 pe = f.R.transpose() * (e - f.o);
    return std::hypot(pe.x(), pe.y());
  };
  const size_t before = index_.size();
  int violated = 0;
  history_->grid().for_each_cell([&](const Vec3& c, double h, std::span<const int> cell) {
    if (d(c) - h >= near + kRoundoff) return;
    for (int i : cell) {
      const double di = d(points[i]);
      if (di >= near || std::binary_search(index_.begin(), index_.begin() + static_cast<long>(before), i)) continue;
      index_.push_back(i);
      violated += di < avoid_.r;
    }
  });
  std::sort(index_.begin(), index_.end());  // history order, as the full set's rows
  return violated;
}

SolveStats AvoidWorkingSet::solve(Problem& p, Vec7& x) {
  if (!history_) return backend_->solve(p, x);  // no history given: avoid.points as they are
  index_.clear();
  // The frame at the warm start, without avoid rows.
  avoid_.points = {};
  p.prepare();
  p.eval(x.cwiseMax(p.lo()).cwiseMin(p.hi()));
  add_near(p.frame());
  SolveStats total;
  for (rounds_ = 1;; ++rounds_) {
    work_.clear();
    for (int i : index_) work_.push_back(history_->points()[static_cast<size_t>(i)]);
    avoid_.points = work_;
    const int before = total.iterations;
    total = backend_->solve(p, x);  // the last round's outcome, leaves p evaluated at x
    total.iterations += before;     // and every round's iterations
    if (!total.ok || add_near(p.frame()) == 0) break;
  }
  return total;
}

}  // namespace sa

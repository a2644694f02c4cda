#include "spray/avoid_constraint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sa {

namespace {

// Distance from being active, m, within which a point joins the working set: more than the aim
// point moves in a cycle (8.8 mm in the default job), so a re-solve is rare (none in the default
// job; 3 mm and 2 cm gave the same iterations there). A failed solve ends the rounds (the cycle then sends the clamped
// iterate, as always).
constexpr double kNear = 0.01;
// Slack on the cell test, m: the bound is exact, the arithmetic is not.
constexpr double kRoundoff = 1e-9;

double axis_distance(const EffFrame& f, const Vec3& e) {
  const Vec3 pe = f.R.transpose() * (e - f.o);
  return std::hypot(pe.x(), pe.y());
}

}  // namespace

AvoidConstraint::AvoidConstraint(const Arm& arm, int site, double r, Screening s) : screening_(s) {
  avoid_.r = r;
  if (s == Screening::Reachable) screen_ = std::make_unique<AvoidScreen>(arm, site);
}

void AvoidConstraint::set_history(const History& e) {
  e_ = &e;
  avoid_.points = screening_ == Screening::Full ? e.points() : std::span<const Vec3>{};
  const auto points = e.points();
  if (static_cast<int>(points.size()) < boxed_) boxed_ = 0;  // a new episode
  for (; boxed_ < static_cast<int>(points.size()); ++boxed_) {
    const Vec3& p = points[static_cast<size_t>(boxed_)];
    box_lo_ = boxed_ ? box_lo_.cwiseMin(p) : p;
    box_hi_ = boxed_ ? box_hi_.cwiseMax(p) : p;
  }
}

template <class F>
void AvoidConstraint::for_each_near_axis(const EffFrame& fr, double rho, F&& f) const {
  const HashGrid& g = e_->grid();
  if (boxed_ == 0) return;
  // Every point lies in the box, so one within rho of the axis o + l a is within rho of the axis's
  // part inside the box grown by rho: the segment [l0, l1] (slabs), and in the cube about it.
  const Vec3 lo = box_lo_.array() - rho, hi = box_hi_.array() + rho, o = fr.o, a = fr.axis();
  double l0 = -std::numeric_limits<double>::infinity(), l1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(a[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return;
      continue;
    }
    double t0 = (lo[k] - o[k]) / a[k], t1 = (hi[k] - o[k]) / a[k];
    if (t0 > t1) std::swap(t0, t1);
    l0 = std::max(l0, t0);
    l1 = std::min(l1, t1);
  }
  if (l0 > l1) return;
  const Vec3 p0 = o + l0 * a, p1 = o + l1 * a;
  const double half = 0.5 * (p1 - p0).cwiseAbs().maxCoeff() + rho;
  const auto cells = [&](const Vec3& ext) {
    double n = 1;
    for (int k = 0; k < 3; ++k) n *= std::floor(ext[k] / g.cell()) + 2;  // cells a box of that extent can touch
    return n;
  };
  if (cells(Vec3::Constant(2 * half)) <= cells(box_hi_ - box_lo_)) {
    g.for_each_candidate(0.5 * (p0 + p1), half, f);
    return;
  }
  g.for_each_cell([&](const Vec3& c, double h, std::span<const int> cell) {
    if (axis_distance(fr, c) - h >= rho + kRoundoff) return;
    for (int i : cell) f(i);
  });
}

int AvoidConstraint::add_near(const EffFrame& f) {
  const double near = avoid_.r + kNear;
  const auto points = e_->points();
  const size_t before = index_.size();
  int violated = 0;
  for_each_near_axis(f, near, [&](int i) {
    const double di = axis_distance(f, points[static_cast<size_t>(i)]);
    if (di >= near || std::binary_search(index_.begin(), index_.begin() + static_cast<long>(before), i)) return;
    index_.push_back(i);
    violated += di < avoid_.r;
  });
  std::sort(index_.begin(), index_.end());  // history order, as the full set's rows
  return violated;
}

SolveStats AvoidConstraint::solve(Problem& p, Solver& s, Vec7& x) {
  rounds_ = 1;
  if (!e_ || screening_ == Screening::Full) return s.solve(p, x);
  if (screening_ == Screening::Reachable) {
    avoid_.points = screen_->select(*e_, avoid_.r, x, p.lo(), p.hi());
    return s.solve(p, x);
  }
  index_.clear();
  // The frame at the warm start, without avoid rows.
  avoid_.points = {};
  p.prepare();
  p.eval(x.cwiseMax(p.lo()).cwiseMin(p.hi()));
  // The rows: the points of index_, in history order.
  const auto set_rows = [&] {
    work_.clear();
    for (int i : index_) work_.push_back(e_->points()[static_cast<size_t>(i)]);
    avoid_.points = work_;
  };
  add_near(p.frame());
  set_rows();
  return working_set_solve(
      p, s, x,
      [&](const EffFrame& f) {  // another round only for points the solution violates
        const int violated = add_near(f);
        if (violated) set_rows();
        return violated;
      },
      rounds_);
}

void AvoidConstraint::activity(const Problem& p, int& rows, int& active) const {
  rows = avoid_.dim();
  active = 0;
  for (const Vec3& e : avoid_.points) active += axis_distance(p.frame(), e) < avoid_.r + kActiveTol;
}

}  // namespace sa

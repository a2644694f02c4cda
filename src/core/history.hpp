#pragma once
// The environment history e_{0:t}: one point per cycle (the sprayed point phi_t), entering the
// model only after a logging delay of some cycles, as in the paper, so the point just sprayed does
// not repel the nozzle from where it is. Keeps what the fast g_A needs: a running sum of the
// points (for per-point constant beta) and a hash grid (for the distance kernel).
#include <deque>
#include <span>
#include <vector>

#include "core/hash_grid.hpp"

namespace sa {

class History {
 public:
  explicit History(int delay_cycles = 0, double grid_cell = 0.05);

  // Logs e_t; it becomes visible delay_cycles calls later.
  void log(const Vec3& e);
  void clear();

  std::span<const Vec3> points() const { return points_; }  // the visible e_0 ... e_{t-delay}
  int size() const { return static_cast<int>(points_.size()); }
  const Vec3& sum() const { return sum_; }  // sum of the visible points
  const HashGrid& grid() const { return grid_; }
  int delay() const { return delay_; }

  // Makes a point visible at once (a static environment, tests, benchmarks).
  void add(const Vec3& e);

 private:
  int delay_;
  std::deque<Vec3> pending_;
  std::vector<Vec3> points_;
  Vec3 sum_ = Vec3::Zero();
  HashGrid grid_;
};

}  // namespace sa

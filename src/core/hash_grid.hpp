#pragma once
// A uniform hash grid over 3-D points for radius queries, with O(1) insertion: the history grows by
// one point a cycle, which a static kd-tree would have to rebuild for.
#include <cmath>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "robot/arm.hpp"

namespace sa {

class HashGrid {
 public:
  explicit HashGrid(double cell = 0.05) : cell_(cell) {}

  double cell() const { return cell_; }
  void clear() { cells_.clear(); }
  void insert(const Vec3& p, int index) { cells_[key(coord(p.x()), coord(p.y()), coord(p.z()))].push_back(index); }

  // Calls f(index) for every point index in the cells overlapping the ball (c, radius): a superset
  // of the points within radius; the caller tests the distance. A ball that spans more cells than
  // are occupied (a kernel cut-off of metres over 5 cm cells) visits the occupied cells instead:
  // the work is bounded by the points, and a huge radius never overflows the cell coordinates.
  template <class F>
  void for_each_candidate(const Vec3& c, double radius, F&& f) const {
    const double side = 2 * radius / cell_ + 2;  // cells along one axis, at most
    const double box = side * side * side;
    if (!(box <= kBoxScan || box <= static_cast<double>(cells_.size()))) {
      for (const auto& [k, indices] : cells_)
        for (int i : indices) f(i);
      return;
    }
    const int64_t x0 = coord(c.x() - radius), x1 = coord(c.x() + radius);
    const int64_t y0 = coord(c.y() - radius), y1 = coord(c.y() + radius);
    const int64_t z0 = coord(c.z() - radius), z1 = coord(c.z() + radius);
    for (int64_t x = x0; x <= x1; ++x)
      for (int64_t y = y0; y <= y1; ++y)
        for (int64_t z = z0; z <= z1; ++z)
          if (auto it = cells_.find(key(x, y, z)); it != cells_.end())
            for (int i : it->second) f(i);
  }

  // Calls f(centre, half_diagonal, indices) once per occupied cell: the number of calls depends on
  // the space the points cover, not on how many there are (screening walks the cells, not points).
  template <class F>
  void for_each_cell(F&& f) const {
    const double half_diagonal = 0.5 * std::sqrt(3.0) * cell_;
    for (const auto& [k, indices] : cells_) {
      const Vec3 centre(cell_ * (static_cast<double>(decode(k)) + 0.5),
                        cell_ * (static_cast<double>(decode(k >> 21)) + 0.5),
                        cell_ * (static_cast<double>(decode(k >> 42)) + 0.5));
      f(centre, half_diagonal, std::span<const int>(indices));
    }
  }

 private:
  int64_t coord(double v) const { return static_cast<int64_t>(std::floor(v / cell_)); }
  static uint64_t key(int64_t x, int64_t y, int64_t z) {
    // 21 bits per axis: +-1e6 cells, i.e. +-50 km at 5 cm cells.
    const auto u = [](int64_t v) { return static_cast<uint64_t>(v) & 0x1FFFFF; };
    return u(x) | (u(y) << 21) | (u(z) << 42);
  }
  // The signed cell coordinate in the low 21 bits of k (the inverse of key's packing).
  static int64_t decode(uint64_t k) {
    const auto v = static_cast<int64_t>(k & 0x1FFFFF);
    return v >= (int64_t{1} << 20) ? v - (int64_t{1} << 21) : v;
  }

  // Up to this many cells a ball is scanned cell by cell (the order every result so far was summed
  // in); beyond it, and beyond the occupied cells, the occupied cells are visited.
  static constexpr double kBoxScan = 4096;

  double cell_;
  std::unordered_map<uint64_t, std::vector<int>> cells_;
};

}  // namespace sa

#include "core/history.hpp"

namespace sa {

History::History(int delay_cycles, double grid_cell) : delay_(delay_cycles), grid_(grid_cell) {}

void History::log(const Vec3& e) {
  pending_.push_back(e);
  while (static_cast<int>(pending_.size()) > delay_) {
    add(pending_.front());
    pending_.pop_front();
  }
}

void History::add(const Vec3& e) {
  grid_.insert(e, static_cast<int>(points_.size()));
  points_.push_back(e);
  sum_ += e;
}

void History::clear() {
  pending_.clear();
  points_.clear();
  sum_.setZero();
  grid_.clear();
}

}  // namespace sa

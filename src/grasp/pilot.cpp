#include "grasp/pilot.hpp"

namespace sa {

PilotCommand Pilot::apply(const PilotCommand& fresh, std::mt19937_64& rng) {
  ++steps_;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // Laggy: the previous command again (Reddy et al. repeat their last fresh action).
  if (p_lag_ > 0 && has_last_ && u01(rng) < p_lag_) {
    ++lagged_;
    return last_;
  }
  PilotCommand out = fresh;
  if (p_noise_ > 0)
    for (int i = 0; i < axes_; ++i)
      if (u01(rng) < p_noise_) {
        (i < 3 ? out.stick[i] : out.twist) = 2 * u01(rng) - 1;
        ++noisy_;
      }
  last_ = out;
  has_last_ = true;
  return out;
}

}  // namespace sa

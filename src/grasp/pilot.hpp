#pragma once
// The simulated pilots of Reddy, Dragan & Levine ("Shared Autonomy via Deep Reinforcement
// Learning", RSS 2018; their code, rddy/deepassist, 1.0-lunarlander-sim.ipynb): a capable pilot's
// commands degraded before they reach the robot.
//   noisy: each action component is replaced by another with probability 0.15 (noise_prob, per
//          component); here per stick axis: a deflection drawn uniformly from [-1, 1];
//   laggy: with probability 0.8 (lag_prob) per step the previous command is repeated, else a
//          fresh one is taken (and is repeated next).
// Their Lunar Lander steps at 50 Hz, the rate of our cycle. Counts are kept, so that a long run
// recovers the probabilities (tests).
#include <random>

#include "robot/arm.hpp"

namespace sa {

struct PilotCommand {
  Vec3 stick = Vec3::Zero();
  double twist = 0;  // the yaw stick (operator.controls = "translation_yaw"), else 0
  bool grip = false;
};

class Pilot {
 public:
  // axes: the stick axes it degrades, 3 (translation) or 4 (and the yaw stick, twist).
  Pilot(double p_noise, double p_lag, int axes = 3) : p_noise_(p_noise), p_lag_(p_lag), axes_(axes) {}
  // The command that goes out for the fresh one; draws from rng only for a probability > 0.
  PilotCommand apply(const PilotCommand& fresh, std::mt19937_64& rng);

  long steps() const { return steps_; }
  long noisy_axes() const { return noisy_; }  // axes replaced
  long lagged() const { return lagged_; }     // steps repeated

 private:
  double p_noise_, p_lag_;
  int axes_;
  PilotCommand last_;
  bool has_last_ = false;
  long steps_ = 0, noisy_ = 0, lagged_ = 0;
};

}  // namespace sa

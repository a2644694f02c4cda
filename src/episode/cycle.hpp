#pragma once
// What one control cycle of an episode perceives, decides and sends: filled in turn by the
// environment (phi_t), the operator (h_t), the task's policy, the arbiter (u_t), the solve and
// the physics, and read by the recorder.
#include "arbiter/arbiter.hpp"
#include "core/cycle.hpp"

namespace sa {

// What the operator gives each cycle, in the task space.
struct OperatorInput {
  Vec3 h = Vec3::Zero();        // h_t
  Mat3 R_h = Mat3::Identity();  // the orientation it commands (tasks with one; a gamepad gives none: fixed)
  bool tool = false;            // the tool on: spray valve open, gripper closed
};

struct Cycle {
  int k = 0;                      // index from the start of the episode
  double t = 0;                   // simulated time at its start, s
  Vec7 x_t = Vec7::Zero();        // the previous command: where the plan starts
  Vec3 phi = Vec3::Zero();        // phi_t, perceived from the simulated state
  Mat3 R_phi = Mat3::Identity();  // the effector's orientation, perceived
  OperatorInput in;
  Autonomy a;                // the task's policy, as far as the arbiter asked for it
  ArbiterOut out;            // u_t (clipped to the episode's u_max), the assistance, the orientation goal
  CycleReport report;        // the two phases' times and the solve
  Command cmd;               // what was sent
  int rows = 0, active = 0;  // the arbiter's constraint rows, and those active at the solution
};

}  // namespace sa

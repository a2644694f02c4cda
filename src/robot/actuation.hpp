#pragma once
// Driving the LWR4+ actuators of scenes/lwr4.xml in simulation.
#include <mujoco/mujoco.h>

#include "robot/arm.hpp"

namespace sa {

// Commands the arm to joint positions q_ref (rad) and velocities qd_ref (rad/s): the position
// actuators lwr_aN get q_ref, the velocity actuators lwr_aN_v (if the scene has them) qd_ref, and
// qfrc_applied of the arm dofs gets gravity and Coriolis compensation from d->qfrc_bias.
// Call it before every mj_step, also while a 50 Hz command is held, so the compensation follows
// the state; qfrc_bias must be current (after mj_forward or mj_step, as scene_reset leaves it).
// Throws InputError if the scene has no position actuator for a joint.
void actuate_arm(const Arm& arm, mjData* d, const Vec7& q_ref, const Vec7& qd_ref);

}  // namespace sa

#include "robot/actuation.hpp"

#include "util/error.hpp"

namespace sa {

void actuate_arm(const Arm& arm, mjData* d, const Vec7& q_ref, const Vec7& qd_ref) {
  for (int i = 0; i < kArmDof; ++i) {
    if (arm.act[i] < 0)
      throw InputError(scene_name(arm.m) + " has no position actuator '" + arm_joint_name(i) +
                       "' (see scenes/lwr4.xml)");
    d->ctrl[arm.act[i]] = q_ref[i];
    if (arm.act_v[i] >= 0) d->ctrl[arm.act_v[i]] = qd_ref[i];
    // The actuators are pure PD: without this joint 2 would sag about 0.01 rad.
    d->qfrc_applied[arm.dof_adr[i]] = d->qfrc_bias[arm.dof_adr[i]];
  }
}

}  // namespace sa

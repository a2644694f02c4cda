#pragma once
// The grasping task's autonomous policy (the goal prediction: grasp/goal_predictor.hpp). Per
// candidate object k, each cycle:
//   - its target, where the cost-to-go V_k is measured from (grasp/cost_to_go.hpp): the pre-grasp
//     pose over it (the tcp operator.approach_height above its centre) until the tcp is over it
//     (within half its narrow side), then the task's grasp pose, the one the operator closes at
//     (operator.grasp_offset above the centre);
//   - its waypoint, the next point of a path clear of the solids: from far (more than
//     task.policy.near to the side) up to a pass height first, where the fingertips clear every
//     obstacle and bin wall near the straight line over to the object by task.policy.clearance
//     (and at least the pre-grasp height), then across; near, sideways at the current height onto
//     its axis; over it, down to the grasp pose. The fingertips never below the table top plus
//     task.policy.table_clearance;
//   - its orientation goal g_t (eq. 8, grasp_scene.hpp: grasp_rotation);
//   - Q_k(x, u_H) - V_k(x) of the operator's action this cycle (the predictor's evidence).
// Blending's command (Autonomy::step) for the predicted object: a velocity towards its waypoint,
// task.policy.gain (w - phi_t), no faster than the operator (operator.v_max), times dt.
// Hindsight's (Autonomy::goals): per object minus the gradient of its Q at the state after the
// operator's action towards its waypoint, and the turn towards its g_t. Every policy velocity is
// damped towards the nearest solid by the task's velocity damper (the clearance model's whole-arm
// clearance, task.clearance.d_safe, .d_influence, .xi). While an object is held:
// no step, no orientation (the operator's commanded one holds), no candidate goals.
#include <vector>

#include "arbiter/arbiter.hpp"
#include "episode/cycle.hpp"
#include "core/velocity_damper.hpp"
#include "grasp/cost_to_go.hpp"
#include "grasp/grasp_env.hpp"

namespace sa {

struct GraspPolicyParams {
  double gain = 5;                 // 1/s
  double clearance = 0.03;         // m, fingertips over the solids on the way
  double table_clearance = 0.003;  // m, fingertips over the table
  double near = 0.03;              // m
  // The operator's (resolved by grasp_setup from operator.*): one grasp pose, one speed limit.
  double v_max = 0.25, grasp_offset = 0.006, approach_height = 0.14;
  CostToGoParams ctg;
  DamperParams damper;  // the task's (task.clearance.*), set by GraspTask
};
void grasp_policy_keys(KeyVisitor& v, GraspPolicyParams& p);

class GraspPolicy {
 public:
  GraspPolicy(const GraspEnv& env, const GraspPolicyParams& p);
  // Every object's target, waypoint, orientation goal and Q - V of the operator's action at this
  // cycle (c.phi, c.R_phi, c.in.h).
  void evaluate(const Cycle& c, double dt);
  const double* advantage() const { return adv_.data(); }
  const Vec3& waypoint(int k) const { return w_[static_cast<std::size_t>(k)]; }
  // The command for the predicted goal (-1: none) with the distribution p (per object), as far as
  // need asks. confidence is the caller's.
  void command(const Cycle& c, int goal, const std::vector<double>& p, unsigned need, Autonomy& a) const;

 private:
  double top_along(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  const GraspEnv& env_;
  GraspPolicyParams p_;
  std::vector<RouteSolid> solids_;
  std::vector<int> tips_;
  double lateral_ = 0;  // the gripper's reach to the side of the tcp, m
  double dt_ = 0.02;
  std::vector<Vec3> w_, target_;
  std::vector<Mat3> R_;
  std::vector<double> adv_;
};

}  // namespace sa

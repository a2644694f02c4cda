#pragma once
// The cost-to-go of a goal as Javdani, Srinivasa & Bagnell define it ("Shared autonomy via
// hindsight optimization", RSS 2015; Javdani et al., IJRR 37(7), 2018; their public
// implementation personalrobotics/ada_assistance_policy, HuberAssistancePolicy): per goal a Huber
// function of the distance d to it, quadratic within the switch distance delta and linear beyond,
//   V(d) = (w / 2 delta) d^2 + c d            (d <= delta)
//   V(d) = (w + c) d - w delta / 2            (d >  delta),
// for the translation (w 2.25, delta 0.07 m, c 0.2) and the rotation (w 0.20, delta pi/32, c 0.01,
// the whole times 0.07); the cost of one action applied for T = 0.1 s is T times the slope at the
// current distance. Q(x, u) = cost(x) + V(x after u). The goal's policy is minus the gradient of Q
// at the state after the user's action, divided by the robot's cost multipliers (40 translation,
// 0.05 rotation), scaled down within 2 cm (translation) and pi/12 (rotation) of the goal. The same
// function gives the goal predictor's evidence (grasp/goal_predictor.hpp) and hindsight
// optimisation's policies (grasp/grasp_policy.hpp, arbiter/hindsight.cpp). Every constant is a key
// (task.cost_to_go.*), default the public implementation's.
#include "core/frame.hpp"
#include "util/keys.hpp"

namespace sa {

struct CostToGoParams {
  double trans_linear = 2.25, trans_switch = 0.07, trans_constant = 0.2;  // translation, m
  double rot_linear = 0.20, rot_switch = 0.098174770424681, rot_constant = 0.01, rot_multiplier = 0.07;  // pi/32 rad
  double robot_trans = 40, robot_rot = 0.05;               // the robot's cost multipliers
  double apply_time = 0.1;                                 // s, T: how long an action is applied
  double trans_near = 0.02, rot_near = 0.261799387799490;  // m, pi/12 rad: the policy scaled down within
};
void cost_to_go_keys(KeyVisitor& v, CostToGoParams& p);

// Translation and rotation parts: distance d (m, rad) to the goal.
double ctg_value_trans(const CostToGoParams& p, double d);
double ctg_value_rot(const CostToGoParams& p, double d);
double ctg_cost_trans(const CostToGoParams& p, double d);  // of one action of T, at distance d
double ctg_cost_rot(const CostToGoParams& p, double d);
// Q(x, u) - V(x) for a goal at translation distance d now, d_after after the user's action, and
// rotation distance r now and r_after.
double ctg_advantage(const CostToGoParams& p, double d, double d_after, double r, double r_after);
// The goal's policy at the state after the user's action: the translation velocity (m/s) from
// diff = x_after - goal, and the angular velocity (rad/s, world) turning R_after towards R_goal.
Vec3 ctg_policy_trans(const CostToGoParams& p, const Vec3& diff);
Vec3 ctg_policy_rot(const CostToGoParams& p, const Mat3& R_after, const Mat3& R_goal);
// The rotation angle between two orientations, rad.
double rotation_distance(const Mat3& A, const Mat3& B);

}  // namespace sa

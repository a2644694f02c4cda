#include "grasp/cost_to_go.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace sa {

namespace {

// Every key's source, appended to its meaning (string literals: the schema keeps the pointers).
#define SA_CTG_SOURCE \
  " (Javdani et al., RSS 2015 / IJRR 2018, personalrobotics/ada_assistance_policy HuberAssistancePolicy)"

// Huber: quadratic within delta, linear beyond, C1 at delta.
double huber(double d, double w, double delta, double c) {
  return d <= delta ? 0.5 * (w / delta) * d * d + c * d : (w + c) * d - 0.5 * w * delta;
}
double huber_slope(double d, double w, double delta, double c) { return d <= delta ? (w / delta) * d + c : w + c; }

}  // namespace

void cost_to_go_keys(KeyVisitor& v, CostToGoParams& p) {
  v.number(p.trans_linear,
           {"task.cost_to_go.trans_linear", "1", "translation Huber cost: linear weight w, default 2.25" SA_CTG_SOURCE},
           kPositive);
  v.number(p.trans_switch,
           {"task.cost_to_go.trans_switch", "m",
            "translation Huber cost: quadratic within this distance, default 0.07" SA_CTG_SOURCE},
           kPositive);
  v.number(p.trans_constant,
           {"task.cost_to_go.trans_constant", "1/m",
            "translation Huber cost: constant slope added c, default 0.2" SA_CTG_SOURCE},
           kPositive);
  v.number(p.rot_linear,
           {"task.cost_to_go.rot_linear", "1", "rotation Huber cost: linear weight, default 0.20" SA_CTG_SOURCE},
           kPositive);
  v.number(p.rot_switch,
           {"task.cost_to_go.rot_switch", "rad",
            "rotation Huber cost: quadratic within this angle, default pi/32" SA_CTG_SOURCE},
           kPositive);
  v.number(p.rot_constant,
           {"task.cost_to_go.rot_constant", "1/rad",
            "rotation Huber cost: constant slope added, default 0.01" SA_CTG_SOURCE},
           kPositive);
  v.number(p.rot_multiplier,
           {"task.cost_to_go.rot_multiplier", "1",
            "rotation Huber cost: multiplier of the whole, default 0.07" SA_CTG_SOURCE},
           kPositive);
  v.number(p.robot_trans,
           {"task.cost_to_go.robot_trans", "1",
            "the robot's translation cost multiplier: the policy is the gradient over it, default 40" SA_CTG_SOURCE},
           kPositive);
  v.number(p.robot_rot,
           {"task.cost_to_go.robot_rot", "1", "the robot's rotation cost multiplier, default 0.05" SA_CTG_SOURCE},
           kPositive);
  v.number(p.apply_time,
           {"task.cost_to_go.apply_time", "s",
            "how long the user's action is applied for the state after it, default 0.1" SA_CTG_SOURCE},
           kPositive);
  v.number(p.trans_near,
           {"task.cost_to_go.trans_near", "m",
            "the translation policy is scaled down linearly within this distance, default 0.02" SA_CTG_SOURCE},
           kPositive);
  v.number(p.rot_near,
           {"task.cost_to_go.rot_near", "rad",
            "the rotation policy is scaled down linearly within this angle, default pi/12" SA_CTG_SOURCE},
           kPositive);
}

double ctg_value_trans(const CostToGoParams& p, double d) {
  return huber(d, p.trans_linear, p.trans_switch, p.trans_constant);
}
double ctg_value_rot(const CostToGoParams& p, double d) {
  return p.rot_multiplier * huber(d, p.rot_linear, p.rot_switch, p.rot_constant);
}
double ctg_cost_trans(const CostToGoParams& p, double d) {
  return p.apply_time * huber_slope(d, p.trans_linear, p.trans_switch, p.trans_constant);
}
double ctg_cost_rot(const CostToGoParams& p, double d) {
  return p.apply_time * p.rot_multiplier * huber_slope(d, p.rot_linear, p.rot_switch, p.rot_constant);
}

double ctg_advantage(const CostToGoParams& p, double d, double d_after, double r, double r_after) {
  const double q = ctg_cost_trans(p, d) + ctg_value_trans(p, d_after) + ctg_cost_rot(p, r) + ctg_value_rot(p, r_after);
  return q - ctg_value_trans(p, d) - ctg_value_rot(p, r);
}

Vec3 ctg_policy_trans(const CostToGoParams& p, const Vec3& diff) {
  const double d = diff.norm();
  if (!(d > 0)) return Vec3::Zero();
  Vec3 grad = huber_slope(d, p.trans_linear, p.trans_switch, p.trans_constant) * diff / d;
  if (d < p.trans_near) grad *= d / p.trans_near;  // "not jumpy" near the goal
  return -grad / p.robot_trans;
}

double rotation_distance(const Mat3& A, const Mat3& B) { return Eigen::AngleAxisd(B * A.transpose()).angle(); }

Vec3 ctg_policy_rot(const CostToGoParams& p, const Mat3& R_after, const Mat3& R_goal) {
  const Eigen::AngleAxisd aa(R_goal * R_after.transpose());  // world-frame turn to the goal, angle in [0, pi]
  const double r = aa.angle();
  if (!(r > 0)) return Vec3::Zero();
  Vec3 w = p.rot_multiplier * huber_slope(r, p.rot_linear, p.rot_switch, p.rot_constant) / p.robot_rot * aa.axis();
  if (r < p.rot_near) w *= r / p.rot_near;
  return w;
}

}  // namespace sa

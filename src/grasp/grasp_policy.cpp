#include "grasp/grasp_policy.hpp"

#include <algorithm>
#include <cmath>

namespace sa {

using V2 = Eigen::Vector2d;

void grasp_policy_keys(KeyVisitor& v, GraspPolicyParams& p) {
  v.number(p.gain,
           {"task.policy.gain", "1/s",
            "blending's policy: velocity gain towards the waypoint (5: Javdani et al.'s target policy, "
            "ada_assistance_policy AssistancePolicyOneTarget), capped at operator.v_max"},
           kPositive);
  v.number(p.clearance,
           {"task.policy.clearance", "m",
            "the policy's path: fingertips this far above every solid near the way over (assumed, 3 cm)"},
           kNonNegative);
  v.number(
      p.table_clearance,
      {"task.policy.table_clearance", "m",
       "the policy's fingertips never lower than this above the table top (assumed: the operator model's tol_fine)"},
      kNonNegative);
  v.number(p.near,
           {"task.policy.near", "m",
            "within this distance to the side of an object the policy aligns at the current height, beyond it goes "
            "over the solids (assumed: the operator model's tol_coarse)"},
           kPositive);
  cost_to_go_keys(v, p.ctg);
}

GraspPolicy::GraspPolicy(const GraspEnv& env, const GraspPolicyParams& p) : env_(env), p_(p) {
  for (const char* tip : {"gripper_a_tip", "gripper_b_tip", "gripper_c_tip"}) {
    const int g = mj_name2id(env.model(), mjOBJ_GEOM, tip);
    if (g >= 0) tips_.push_back(g);
  }
}

double GraspPolicy::top_along(const V2& a, const V2& b) const {
  return route_top(solids_, a, b, lateral_ + p_.clearance);
}

void GraspPolicy::evaluate(const Cycle& c, double dt) {
  const mjModel* m = env_.model();
  const mjData* d = env_.data();
  const GraspScene& s = env_.scene();
  const OperatorView& v = env_.view();
  dt_ = dt;
  if (solids_.empty()) {  // the static solids, once (the bin's body is placed after the first forward)
    solids_ = route_solids(s, d);
    lateral_ = gripper_side_reach(s, d);
  }
  // How far the fingertips reach below the tcp now (the fingers' pose changes it).
  const double tcp_z = d->site_xpos[3 * s.tcp_site + 2];
  double low = tcp_z;
  for (int g : tips_) low = std::min(low, d->geom_xpos[3 * g + 2] - m->geom_size[3 * g]);
  const double reach = tcp_z - low;
  const std::size_t n = v.objects.size();
  if (w_.size() != n) w_.resize(n), target_.resize(n), R_.resize(n), adv_.resize(n);
  const Vec3 x_after = c.phi + (c.in.h - c.phi) / dt * p_.ctg.apply_time;  // the operator's action applied for T
  const double yaw_now = gripper_yaw(c.R_phi);
  const double floor = s.table_z + reach + p_.table_clearance;
  for (std::size_t k = 0; k < n; ++k) {
    if (v.placed[k]) continue;
    const GraspObject& o = s.objects[k];
    const Vec3& obj = v.objects[k];
    const Vec3 G = obj + Vec3(0, 0, p_.grasp_offset), P = obj + Vec3(0, 0, p_.approach_height);
    const double lat = (c.phi - obj).head<2>().norm();
    const bool over = lat < 0.5 * std::min(o.half.x(), o.half.y());
    target_[k] = over ? G : P;
    Vec3 w;
    if (over) {
      w = G;
    } else if (lat < p_.near) {
      w = Vec3(obj.x(), obj.y(), c.phi.z());
    } else {
      const double pass = std::max(P.z(), top_along(c.phi.head<2>(), obj.head<2>()) + reach + p_.clearance);
      w = c.phi.z() < pass - p_.near ? Vec3(c.phi.x(), c.phi.y(), pass) : Vec3(obj.x(), obj.y(), pass);
    }
    w.z() = std::max(w.z(), floor);
    w_[k] = w;
    R_[k] = grasp_rotation(o, v.object_rot[k], yaw_now, env_.yaw_home());
    const double r = rotation_distance(c.R_phi, R_[k]);
    adv_[k] = ctg_advantage(p_.ctg, (c.phi - target_[k]).norm(), (x_after - target_[k]).norm(), r, r);
  }
}

void GraspPolicy::command(const Cycle& c, int goal, const std::vector<double>& p, unsigned need, Autonomy& a) const {
  a = Autonomy{};
  a.goal = goal;
  if (goal < 0) return;
  const std::size_t g = static_cast<std::size_t>(goal);
  const bool held = env_.held_object() >= 0;
  // With an object held there is no goal to assist towards: no orientation either, so every
  // arbiter keeps the operator's commanded one (R_h), as the assisted command is the user's own
  // without goals (Javdani et al.). A goal of the current yaw held nothing and the yaw drifted
  // while carrying (hindsight, expert, seed 4: 0.7 rad in 3 s); one latched at the grasp fought a
  // yaw stick and left the next object a longer turn (rotated scene: descent 4.1 -> 6.1 s).
  if ((need & kPolicyRotation) && !held) {
    a.has_rotation = true;
    a.R = R_[g];
  }
  if (held || !(need & (kPolicyPoint | kPolicyGoals))) return;
  // The whole arm's clearance to the nearest solid but this goal and its support (the clearance
  // model's, exact: the robot knows where it is): no policy velocity approaches it faster than
  // the task's velocity damper allows (Kanehiro et al., RSS 2008: -d' <= xi (d - d_s) / (d_i - d_s)
  // within d_i; task.clearance.*), along the gradient n at the arm's nearest point.
  const ClearanceReading cr = env_.clearance(goal);
  const auto damp = [&](Vec3& vel) {
    if (cr.nearest >= p_.damper.d_i) return;
    const double allowed = p_.damper.xi * (cr.nearest - p_.damper.d_s) / std::max(p_.damper.d_i - p_.damper.d_s, 1e-9);
    const double approach = -vel.dot(cr.n);
    if (approach > allowed) vel += (approach - allowed) * cr.n;
  };
  if (need & kPolicyPoint) {
    a.has_point = true;
    a.p = w_[g];
    Vec3 vel = p_.gain * (w_[g] - c.phi);
    if (vel.norm() > p_.v_max) vel *= p_.v_max / vel.norm();
    damp(vel);
    a.has_step = true;
    a.step = vel * dt_;
  }
  if (need & kPolicyGoals) {
    const Vec3 x_after = c.phi + (c.in.h - c.phi) / dt_ * p_.ctg.apply_time;
    const OperatorView& v = env_.view();
    for (std::size_t k = 0; k < p.size() && a.n_goals < kMaxGoals; ++k) {
      if (v.placed[k] || !(p[k] > 0)) continue;
      GoalAssist& ga = a.goals[static_cast<std::size_t>(a.n_goals++)];
      ga.p = p[k];
      Vec3 vel = ctg_policy_trans(p_.ctg, x_after - w_[k]);
      damp(vel);
      ga.step = vel * dt_;
      ga.omega = ctg_policy_rot(p_.ctg, c.R_phi, R_[k]);
    }
  }
}

}  // namespace sa

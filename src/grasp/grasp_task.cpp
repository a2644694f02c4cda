#include "grasp/grasp_task.hpp"

#include <cmath>
#include <optional>

#include "grasp/grasp_policy.hpp"
#include "util/error.hpp"

namespace sa {

void grasp_task_keys(KeyVisitor& v, GraspTaskParams& p) {
  v.number(p.rho_eff_pos, {"task.rho.eff_pos", "1", "weight of EffPos (eq. 7), 0 = off"}, kNonNegative);
  v.number(p.rho_eff_ori, {"task.rho.eff_ori", "1", "weight of EffOri (eq. 8), 0 = off"}, kNonNegative);
  posture_keys(v, p.posture);
  std::optional<double> rho_clearance;
  v.number(
      rho_clearance,
      {"task.rho.clearance", "1", "weight of ArmClearance, the whole arm's clearance as a cost (any arbiter), 0 = off"},
      kNonNegative,
      "mode: the arbiter's default (on in modulation: the paper's collision-free null-space term), else off");
  if (rho_clearance) p.rho_clearance = *rho_clearance;
  v.number(
      p.move,
      {"task.clearance.move", "m",
       "ArmClearance's pairs: those within d_influence plus this much motion at x_t (a cycle's at the task's speeds)"},
      Range{0.0, 0.5});
  damper_keys(v, p.damper);
  v.number(p.u_max, {"task.u_max", "m", "|u_t| is clipped to this, per cycle"}, kPositive);
  v.number(p.omega_max, {"task.omega_max", "rad/s", "the orientation goal turns at most this fast"}, kPositive);
  v.number(p.grid_cell,
           {"history.grid_cell", "m", "hash-grid cell of e_{0:t}; a kernel query visits the cells within its cut-off"},
           Range{1e-3, 10});
  predictor_keys(v, p.predictor);
  grasp_policy_keys(v, p.policy);
}

namespace {
GraspPolicyParams with_damper(GraspPolicyParams p, const DamperParams& d) {
  p.damper = d;
  return p;
}
}  // namespace

GraspTask::GraspTask(GraspEnv& env, const GraspTaskParams& p)
    : env_(env),
      p_(p),
      problem_(env.arm(), env.scene().tcp_site),
      kin_t_(arm_kin_make(env.arm())),
      history_(0, p.grid_cell),
      closest_("closest", p.predictor.cap),
      maxent_("maxent", p.predictor.cap),
      uses_maxent_(p.predictor.rule == "maxent"),
      policy_(env, with_damper(p.policy, p.damper)),
      rows_(p.damper, env.dt()) {
  clearance.set = &cost_set_;
  clearance.scale = p.damper.d_i - p.damper.d_s;
  problem_.add_cost(eff_pos, p.rho_eff_pos);
  problem_.add_cost(eff_ori, p.rho_eff_ori);
  posture.add_to(problem_, p.posture);
  problem_.add_cost(clearance, p.rho_clearance);
  if (env.scene().objects.size() > static_cast<std::size_t>(kMaxGoals))
    throw InputError("scene: " + std::to_string(env.scene().objects.size()) + " objects, expected at most " +
                     std::to_string(kMaxGoals) + " (the policies' candidate goals)");
}

int GraspTask::clearance_acting() const {
  if (!problem_.frame().kin) return 0;
  int n = 0;
  Vec3 c, nn;
  for (const ClearancePair& k : cost_set_.pairs)
    n += pair_clearance(problem_.frame(), cost_set_, k, c, nn) < k.d_lo + ClearanceRows::kActiveTol;
  return n;
}

void GraspTask::reset(const Vec7& x) {
  posture.smooth.reset(x);
  history_.clear();
  env_.map().invalidate();
  closest_.reset();
  maxent_.reset();
  cost_set_.pairs.clear();
  rows_.candidates().pairs.clear();
}

void GraspTask::observe(const Cycle& c) {
  if (c.in.h.allFinite()) policy_.evaluate(c, env_.dt());
  const int goal = closest_.update(env_.view(), env_.held_object(), c.phi, nullptr);
  maxent_.update(env_.view(), env_.held_object(), c.phi, c.in.h.allFinite() ? policy_.advantage() : nullptr);
  env_.map().fill(history_, goal);
}

void GraspTask::policy(const Cycle& c, unsigned need, Autonomy& a) {
  const GoalPredictor& pr = (need & kPolicyClosest) || !uses_maxent_ ? closest_ : maxent_;
  policy_.command(c, pr.predicted(), pr.p(), need, a);
  a.confidence = pr.confidence();
}

void GraspTask::set_goal(Cycle& c) {
  // Rate-limited: the position goal is relative to where the effector is (phi_t + u_t), so a
  // position error the solver accepts to meet a large orientation error is never corrected; a
  // goal omega_max dt away is met by the wrist alone.
  const Mat3 R_goal = rotation_step(c.R_phi, c.out.R, p_.omega_max * env_.dt());
  eff_pos.y = c.phi + c.out.u;
  eff_ori.g = R_goal;
  yaw_goal_ = gripper_yaw(R_goal);
  // The clearance pairs that can act within the cycle's box x_t +- dq (bounds already set), at
  // x_t: one evaluation of the poses, no Jacobian.
  if (p_.rho_clearance > 0 || rows_.attached()) {
    arm_poses(env_.arm(), kin_t_, c.x_t);
    const Vec7 dq = (problem_.hi() - c.x_t).cwiseMax(c.x_t - problem_.lo());
    const int target = closest_.predicted();
    const Vec3 tp = target >= 0 ? env_.view().objects[static_cast<std::size_t>(target)] : Vec3::Zero();
    const ClearanceModel& m = env_.clearance_model();
    if (p_.rho_clearance > 0) {
      m.select(kin_t_, dq, p_.move, target, tp, p_.damper.d_i, cost_set_);
      for (ClearancePair& k : cost_set_.pairs) k.d_lo = damper_bound(k.d_lo, p_.damper, env_.dt());
    }
    if (rows_.attached()) {  // every pair that can come within d_i: the rows' check is exact
      m.select(kin_t_, dq, INFINITY, target, tp, p_.damper.d_i, rows_.candidates());
      rows_.bounds();
    }
  }
  problem_.prepare();
}

}  // namespace sa

#pragma once
// The grasping task of section V-A: EffPos to phi_pos(x_t) + u_t (eq. 7), EffOri to the
// orientation goal (eq. 8), Nominal and MotionSmooth, and the whole arm's clearance to the
// collision map's solids (grasp/clearance_model.hpp): as a cost, ArmClearance (the paper's
// "collision-free null-space motion", task.rho.clearance, for every arbiter alike), and as
// constraint rows, ClearanceRows (the task's constraint form, which the constraint arbiter
// attaches). e_{0:t} is the collision map's points without what the operator is going for: the
// predicted object and its support column (grasp/collision_map.hpp), rebuilt when something moved.
// The prediction: grasp/goal_predictor.hpp (both rules every cycle; task.predictor says which the
// policies use); the paper's closest rule always says what e_{0:t} and the clearance pairs leave
// out. The policy: grasp/grasp_policy.hpp.
//
// task.rho.clearance: by default on in input modulation, whose cost the paper gives a
// "collision-free null-space motion ... by an additional cost term" (the arbiter's default,
// arbiter/modulation.cpp), and off in the other modes, so that direct control stays the operator
// alone and the constraint mode its rows; any mode takes it when the key is given.
#include <optional>
#include <vector>

#include "core/terms/arm_clearance.hpp"
#include "core/terms/eff_ori.hpp"
#include "core/terms/eff_pos.hpp"
#include "episode/posture.hpp"
#include "episode/task.hpp"
#include "grasp/clearance_rows.hpp"
#include "grasp/goal_predictor.hpp"
#include "grasp/grasp_policy.hpp"
#include "grasp/grasp_env.hpp"

namespace sa {

struct GraspTaskParams {
  double rho_eff_pos = 1e4, rho_eff_ori = 1e2;
  PostureParams posture;     // Nominal and MotionSmooth
  double rho_clearance = 0;  // ArmClearance, 0 = off (see above)
  double move = 0.03;        // m: the cost's pairs: those that can come within d_influence after this much motion
  DamperParams damper;       // both forms'
  double u_max = 0.02;       // m per cycle: |u_t| is clipped to this
  double omega_max = 1.5;    // rad/s: the orientation goal moves at most this fast (joint 7: 3.2 rad/s)
  double grid_cell = 0.06;   // hash-grid cell of e_{0:t}, m
  PredictorParams predictor;
  GraspPolicyParams policy;  // task.policy.*, task.cost_to_go.*; the operator's grasp pose and v_max set by grasp_setup
};
void grasp_task_keys(KeyVisitor& v, GraspTaskParams& p);

class GraspTask final : public Task {
 public:
  // p.posture.nominal must be set (resolved from the scene by the caller).
  GraspTask(GraspEnv& env, const GraspTaskParams& p);
  GraspTask(const GraspTask&) = delete;  // the problem points at the terms below
  GraspTask& operator=(const GraspTask&) = delete;

  Problem& problem() override { return problem_; }
  void reset(const Vec7& x) override;
  void observe(const Cycle& c) override;
  const History& history() const override { return history_; }
  HistoryConstraint* history_constraint() override { return &rows_; }
  void policy(const Cycle& c, unsigned need, Autonomy& a) override;
  unsigned policy_provides() const override { return kPolicyRotation | kPolicyPoint | kPolicyGoals | kPolicyClosest; }
  void set_goal(Cycle& c) override;
  void sent(const Vec7& x) override { posture.smooth.push(x); }
  bool completed() const override { return env_.all_placed(); }

  // The prediction the policies use (task.predictor), and both rules' (for the record).
  int predicted() const { return uses_maxent_ ? maxent_.predicted() : closest_.predicted(); }
  double confidence() const { return uses_maxent_ ? maxent_.confidence() : closest_.confidence(); }
  const GoalPredictor& closest() const { return closest_; }
  const GoalPredictor& maxent() const { return maxent_; }
  double yaw_goal() const { return yaw_goal_; }  // of the last orientation goal, rad
  // Of the last cycle: the clearance pairs in the cost term and those it acted on (at or past their bound).
  int clearance_pairs() const { return static_cast<int>(cost_set_.pairs.size()); }
  int clearance_acting() const;  // at the problem's last evaluation (the solution)
  const ClearanceSet& cost_set() const { return cost_set_; }
  const ClearanceRows& rows() const { return rows_; }

  EffPos eff_pos;
  EffOri eff_ori;
  Posture posture;
  ArmClearance clearance;

 private:
  GraspEnv& env_;
  GraspTaskParams p_;
  Problem problem_;
  ArmKin kin_t_;  // the arm at x_t, where the cycle's clearance pairs are chosen
  History history_;
  GoalPredictor closest_, maxent_;
  bool uses_maxent_;
  GraspPolicy policy_;
  ClearanceSet cost_set_;
  ClearanceRows rows_;
  double yaw_goal_ = 0;
};

}  // namespace sa

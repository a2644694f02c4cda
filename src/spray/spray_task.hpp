#pragma once
// The spraying task of section V-B: LookAt, EffAxisAlign, StandoffDist, Nominal and MotionSmooth
// as costs, GazeAt as a constraint (eq. 9-13, 15), all towards the target p_t = phi_t + u_t put
// back onto the wall. e_{0:t} is the sprayed points phi_t, logged with the paper's delay while the
// spray is on; its constraint form is one AvoidLookAtSphere row per point (eq. 14,
// spray/avoid_constraint.hpp).
#include <optional>
#include <vector>

#include "spray/avoid_constraint.hpp"
#include "core/terms/eff_axis_align.hpp"
#include "core/terms/gaze_at.hpp"
#include "core/terms/look_at.hpp"
#include "core/terms/standoff_dist.hpp"
#include "episode/posture.hpp"
#include "episode/task.hpp"
#include "spray/spray_env.hpp"

namespace sa {

struct SprayTaskParams {
  double rho_look_at = 1e4, rho_axis_align = 1e4, rho_standoff = 1e3;
  PostureParams posture;           // Nominal and MotionSmooth
  std::optional<double> standoff;  // delta*, m; default: the scene's spray_standoff
  // 0.25 rad (14 deg): a shotcrete-like cone, footprint radius 7 cm at the 0.28 m standoff.
  double psi = 0.25;
  std::optional<double>
      avoid_radius;  // r of AvoidLookAtSphere, m; default: the acting regime (spray/acting_regime.hpp)
  AvoidConstraint::Screening screening = AvoidConstraint::Screening::WorkingSet;
  int delay = 10;           // logging delay of e_t, cycles
  double grid_cell = 0.06;  // hash-grid cell of e_{0:t}, m
};
void spray_task_keys(KeyVisitor& v, SprayTaskParams& p);

// The scene's suggested standoff (custom numeric spray_standoff), or 0.25 m if it has none.
double spray_standoff(const mjModel* m);

class SprayTask final : public Task {
 public:
  // p.standoff, p.posture.nominal and p.avoid_radius must be set (resolved by the caller: spray_resolve).
  SprayTask(const SprayEnv& env, const SprayTaskParams& p);
  SprayTask(const SprayTask&) = delete;  // the problem points at the terms below
  SprayTask& operator=(const SprayTask&) = delete;

  Problem& problem() override { return problem_; }
  void reset(const Vec7& x) override;
  void observe(const Cycle& c) override;
  const History& history() const override { return history_; }
  HistoryConstraint* history_constraint() override { return &avoid_; }
  void policy(const Cycle& c, unsigned need, Autonomy& a) override;  // spray_policy.cpp
  unsigned policy_provides() const override { return kPolicyPoint; }
  void set_goal(Cycle& c) override;
  void sent(const Vec7& x) override { posture.smooth.push(x); }

  // The goal of the last set_goal: p_t in chart coordinates.
  const Vec2& p_uv() const { return p_uv_; }
  // Sets the goals towards p_t (world, on the wall) with the nozzle pointing along d.
  void set_target(const Vec3& p_t, const Vec3& d);

  LookAt look_at;
  EffAxisAlign axis_align;
  StandoffDist standoff;
  Posture posture;
  GazeAt gaze_at;

 private:
  const SprayEnv& env_;
  Problem problem_;
  History history_;
  AvoidConstraint avoid_;
  Vec2 p_uv_ = Vec2::Zero();
};

}  // namespace sa

#pragma once
// The spraying objective of section V-B: LookAt, EffAxisAlign, StandoffDist, Nominal and
// MotionSmooth as costs; GazeAt (and, in the constraint mode, one AvoidLookAtSphere per point of
// e_{0:t}) as constraints. Config keys (all optional, defaults below):
//   task.rho.look_at, .axis_align, .standoff, .nominal, .smooth   the weights rho_i (0 = off)
//   task.omega = [w1, w2, w3]       MotionSmooth weights
//   task.standoff                   delta*, m (default: the scene's spray_standoff)
//   task.psi                        spray cone half-angle, rad (GazeAt)
//   task.avoid_radius               r of AvoidLookAtSphere, m
//   task.avoid_screening            "working_set" (default: the points near the axis, re-solving
//                                   if another is violated), "reachable" (only points that can
//                                   become active this cycle; both core/avoid_screen.hpp) or
//                                   "full" (every point, the paper's form)
//   task.nominal = [7 angles]       x_n, rad (default: the scene's home posture)
#include <memory>

#include "core/avoid_screen.hpp"
#include "core/mode.hpp"
#include "core/problem.hpp"
#include "core/terms/avoid_look_at_sphere.hpp"
#include "core/terms/eff_axis_align.hpp"
#include "core/terms/gaze_at.hpp"
#include "core/terms/look_at.hpp"
#include "core/terms/motion_smooth.hpp"
#include "core/terms/nominal.hpp"
#include "util/config.hpp"
#include "core/terms/standoff_dist.hpp"

namespace sa {

// The scene's suggested standoff (custom numeric spray_standoff), or 0.25 m if it has none.
double spray_standoff(const mjModel* m);

struct SprayTask {
  LookAt look_at;
  EffAxisAlign axis_align;
  StandoffDist standoff;
  Nominal nominal;
  MotionSmooth smooth;
  GazeAt gaze_at;
  AvoidLookAtSphere avoid;
  Problem problem;
  std::unique_ptr<AvoidScreen> screen;  // constraint mode with screening on, else null
  bool working_set = false;             // constraint mode, task.avoid_screening = "working_set"
  AvoidWorkingSet* working_set_solver_ = nullptr;  // made by solver(), owned by its caller

  // standoff and x_home are the defaults of task.standoff and task.nominal (from the scene).
  SprayTask(const Arm& arm, int nozzle_site, Mode mode, const Vec7& x_home, double standoff, Config& c);
  SprayTask(const SprayTask&) = delete;  // the problem points at the terms above
  SprayTask& operator=(const SprayTask&) = delete;

  // Setup phase: the target p_t on the surface and the direction d the nozzle should point along
  // (into the surface, minus its normal) for every term that uses them.
  void set_goal(const Vec3& p_t, const Vec3& d);
  // Setup phase, after the cycle's bounds are set: the points of e that enter as AvoidLookAtSphere
  // rows, from x_t (all of them without screening).
  void set_avoid_points(const History& e, const Vec7& x_t);
  // The backend to solve this task with: wrapped in an AvoidWorkingSet if working_set.
  std::unique_ptr<Solver> solver(std::unique_ptr<Solver> backend);
};

}  // namespace sa

#pragma once
// The spraying environment: the arm with the nozzle facing the wall, stepped with physics. It
// perceives phi_t, where the nozzle axis meets the wall (mj_ray against the wall geoms, from the
// simulated nozzle pose), and deposits material on the wall chart after every cycle with the spray
// on, from the nozzle pose the physics reached (spray/deposition.hpp).
#include "episode/environment.hpp"
#include "spray/deposition.hpp"

namespace sa {

// The wall geoms (geom group 2) must be where the scene's wall chart is: phi_t is found on the
// geoms, the material laid on the chart. A scene whose wall geom is missing or elsewhere sprayed
// the chart with every cycle counted "off the wall". InputError naming the scene otherwise.
void wall_geom_check(const mjModel* m, const Wall& w);

class SprayEnv final : public Environment {
 public:
  SprayEnv(const mjModel* m, const Arm& arm, int nozzle_site, const Wall& wall, double psi, const DepositionParams& dep,
           double dt);

  void reset() override;
  void perceive(Cycle& c) override;

  const Wall& wall() const { return wall_; }
  const Deposition& deposition() const { return deposition_; }
  int nozzle() const { return nozzle_; }
  // Of the last perceive(): the nozzle pose, the standoff |phi_t - o| (m), the angle between the
  // nozzle axis and minus the wall normal at phi_t (rad), whether the axis missed the wall.
  const Vec3& nozzle_pos() const { return o_; }
  const Vec3& nozzle_axis() const { return a_; }
  double standoff() const { return standoff_; }
  double angle() const { return angle_; }
  bool off_wall() const { return off_wall_; }

 private:
  void after_step(const Cycle& c) override;
  // Where the axis from o along a meets the wall geoms; the unbounded surface as a fallback when
  // the axis misses the physical wall (returns false then).
  bool sprayed_point(const Vec3& o, const Vec3& a, Vec3& phi) const;
  void nozzle_pose(Vec3& o, Vec3& a) const;

  int nozzle_;
  Wall wall_;
  DepositionParams dep_params_;
  double psi_;
  Deposition deposition_;
  Vec3 o_ = Vec3::Zero(), a_ = Vec3::UnitZ();
  double standoff_ = 0, angle_ = 0;
  bool off_wall_ = false;
};

}  // namespace sa

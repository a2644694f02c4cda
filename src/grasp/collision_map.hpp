#pragma once
// The collision map of the grasping scene: points sampled on the surfaces the robot must not hit
// (the table top, the objects, the obstacles and the bin), kept in each geom's own frame and
// placed in the world from the current geom poses, so objects that move carry their points along.
//
// Two uses:
//   - e_{0:t} of eq. (5) in modulation mode: every point is a repeller (beta < 0), except what the
//     operator is going for: the held or predicted object, and, while it rests low, its support
//     column (every point below its centre within patch_radius in x-y: the table top, the bin
//     floor, the objects it is piled on), which the fingers must come down to.
//   - the simulated operator's view of how close the gripper is to something (clearance).
// The History is rebuilt only when the excluded object changes or a mapped object moved, so a
// static scene costs nothing per cycle.
#include <span>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/history.hpp"
#include "grasp/grasp_scene.hpp"

namespace sa {

struct CollisionMapOptions {
  double spacing = 0.015;      // m between samples on a face
  bool bin = true;             // map the bin's walls and floor too
  double patch_radius = 0.07;  // m: points below the excluded object this close to it in x-y are left out
  double moved = 0.002;        // m an object must move before the map is rebuilt
};

class CollisionMap {
 public:
  CollisionMap(const GraspScene& s, const CollisionMapOptions& o);

  // Places every point in the world from d's geom poses. Call once per cycle.
  void update(const mjData* d);

  // Makes h hold every point except those of object `excluded` (-1: none) and of its support
  // column. Rebuilds h only when something changed; returns true when it did.
  bool fill(History& h, int excluded);

  // Makes the next fill() rebuild (a new history).
  void invalidate() { built_excluded_ = -2; }

  // Smallest distance from p to a point that is not excluded (as in fill), or `far` if none is
  // closer than that.
  double clearance(const Vec3& p, int excluded, double far) const;

  int size() const { return static_cast<int>(world_.size()); }
  std::span<const Vec3> points() const { return world_; }
  std::span<const int> owners() const { return owner_; }  // object index per point, -1 static

 private:
  bool is_excluded(int i, int excluded, const Vec3& patch) const;
  Vec3 patch_centre(int excluded) const;

  const GraspScene& s_;
  CollisionMapOptions o_;
  std::vector<Vec3> local_;          // in the geom frame
  std::vector<int> geom_;            // geom per point
  std::vector<int> owner_;           // object index or -1
  std::vector<Vec3> world_;          // placed by update()
  std::vector<Vec3> obj_pos_;        // current object positions
  std::vector<Vec3> built_obj_pos_;  // object positions when h was last filled
  int built_excluded_ = -2;
  Vec3 built_patch_ = Vec3::Zero();
};

}  // namespace sa

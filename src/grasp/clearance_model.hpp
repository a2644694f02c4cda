#pragma once
// The whole arm's clearance in the grasping scene, one geometry for the problem's terms, the
// trial's accounting and what the operator sees:
//   - the robot: every arm-link and gripper geom covered by spheres (core/sphere_model.hpp; a geom
//     held within another of its body up to `contained` is left to that one's cover; the base
//     and the first link, which only turn about the vertical on the pedestal, are left out).
//     Finger spheres are re-expressed on the gripper base from the simulated finger state each
//     cycle: the fingers are not the problem's variables, and so every sphere hangs from a body
//     the arm joints move.
//   - the solids: the table top, the obstacles (and the other static geoms: table legs, the bin's
//     stand, the pedestal), the bin's walls and floor, and the objects, as shapes (core/shape.hpp)
//     with a class, placed from the simulated state each cycle.
//   - what is left out, as in the collision map: the target object, and for the gripper's spheres
//     the target's support (the table and whatever lies under it, while the target rests low)
//     while the tcp is within patch_radius of the target in x-y: the open fingers reach 8 cm from
//     the tcp and must come down around it.
#include <array>
#include <vector>

#include "core/clearance_set.hpp"
#include "grasp/grasp_scene.hpp"

namespace sa {

// Classes of what the arm can hit (contacts and clearances alike).
enum ContactClass { kObstacle = 0, kBin, kObject, kTable, kClasses };
const char* contact_class_name(int c);  // "obstacles", "bin", "objects", "table"

struct ClearanceOptions {
  double cover = 0.012;  // clearance.cover, m: the gripper's sphere cover reaches at most about this past a geom (the
                         // arm links': twice)
  double contained = 0.01;     // m: a geom within another of its body up to this is left to that one
  double patch_radius = 0.07;  // the map's: the target's support is left out for the gripper this close to it
};

// Per class: the smallest clearance and the shape it is to.
struct ClearanceReading {
  std::array<double, kClasses> min{};  // m, capped at `far`
  double nearest = 0;                  // over the classes, m
  Vec3 n = Vec3::UnitZ();              // gradient of the nearest clearance at the robot (from the solid to the robot)
  int shape = -1;                      // the nearest shape
};

class ClearanceModel {
 public:
  ClearanceModel(const GraspScene& s, const Arm& arm, const ClearanceOptions& o);

  // Places the shapes and re-expresses the finger spheres from the simulated state d (after its
  // kinematics). Call once per cycle.
  void update(const mjData* d);

  // The whole robot's clearance per class at the simulated state, leaving out object `target`
  // (-1: none) and its support as above.
  void read(const mjData* d, int target, double far, ClearanceReading& out) const;

  // The pairs whose clearance at x_t (the evaluation k) is less than reach + move, move the most
  // a sphere can move in the cycle: its bound sphere_reach over the cycle's box x_t +- dq, capped
  // at move_cap (the cap, when given, trades that bound's rigour for fewer pairs). Rows of the
  // cost form: one per body; d_lo: the clearance at x_t (the constraint form's bounds are the
  // caller's). target_pos: where the target object is (simulated), for its support.
  void select(const ArmKin& k, const Vec7& dq, double move_cap, int target, const Vec3& target_pos, double reach,
              ClearanceSet& out) const;

  const std::vector<BodySphere>& spheres() const { return spheres_; }
  const std::vector<Shape>& shapes() const { return shapes_; }
  int shape_class(int i) const { return class_[static_cast<std::size_t>(i)]; }
  int shape_object(int i) const { return object_[static_cast<std::size_t>(i)]; }  // -1 static
  double protrusion() const { return protrusion_; }                               // the cover's largest, m
  int static_shapes() const;                                                      // shapes that are not objects

 private:
  // Whether the pair is left out; over: the tcp is over the target (its support is left out).
  bool left_out(int sphere, int shape, int target, bool over, const Vec3& target_pos) const;
  bool over_target(int target, const Vec3& target_pos, const Vec3& tcp) const;

  const GraspScene& s_;
  const Arm& arm_;
  ClearanceOptions o_;
  std::vector<BodySphere> cover_;    // on their own bodies
  std::vector<BodySphere> spheres_;  // finger spheres on the gripper base
  std::vector<char> gripper_;        // per sphere: part of the gripper
  std::vector<int> row_;             // per sphere: its body's row
  int rows_ = 0;
  std::vector<int> geom_;  // per shape: the geom
  std::vector<Shape> shapes_;
  std::vector<int> class_, object_;
  double protrusion_ = 0;
  // Broad phase: per row (body), its spheres and a ball around them in the body frame.
  struct Group {
    int body;
    std::vector<int> spheres;
    Vec3 centre;
    double radius;
  };
  std::vector<Group> groups_;
};

}  // namespace sa

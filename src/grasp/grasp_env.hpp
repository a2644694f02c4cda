#pragma once
// The grasping environment: the arm with the 3-finger gripper over the table, the objects, the
// obstacles and the bin, stepped with physics. It perceives phi_t (the tool centre point), the
// objects, the collision map and the whole arm's clearance (grasp/clearance_model.hpp); its tool
// is the gripper; at every physics step it classifies the contacts of the arm and gripper, and
// after every cycle it keeps the trial's tally: which object is held, grasp attempts and
// failures, per class contact onsets, contact cycles and the smallest clearance, objects placed.
//
// Contact classes: the arm or gripper against an obstacle (or another static geom: table legs,
// the bin's stand, the pedestal), the bin, an object other than the one being grasped (the held
// one, or the one under the tcp), the table. Fingers on the table within patch_radius of the
// object being grasped while the gripper is closed are the grasp's own contact (the fingertips
// close down to the table), counted apart and not as collisions.
//
// Protective stop (ISO 10218-1's, as industrial and collaborative arms stop on contact): a
// collision's onset, of any class above, holds the operator's command for
// task.protective_stop.duration (GraspOperator), in every mode alike.
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "episode/environment.hpp"
#include "grasp/clearance_model.hpp"
#include "grasp/collision_map.hpp"
#include "grasp/operator_model.hpp"

namespace sa {

struct GraspEnvParams {
  std::vector<std::string> order{"red", "green", "blue"};  // task.order: the colours to clear, in order
  int objects = 6;                                         // task.objects: how many objects of that order to clear
  double v_rest = 0.05;  // task.v_rest, m/s: an object in the bin slower than this is placed
  double grasp_radius =
      0.05;  // contacts.grasp_radius, m: gripper contacts with an object this close to the tcp are the grasp
  double clearance_far = 0.3;  // contacts.clearance_far, m: clearances beyond this are reported as this
  CollisionMapOptions map;     // map.*
  ClearanceOptions clearance;  // clearance.cover (patch_radius is the map's)
  double stop_duration = 0.5;  // task.protective_stop.duration, s: the robot holds the command after a collision
};
void grasp_env_keys(KeyVisitor& v, GraspEnvParams& p);
// The objects to clear: the first p.objects of the order. InputError when the order names an unknown
// colour or fewer objects.
std::vector<int> grasp_order(const GraspScene& s, const GraspEnvParams& p);

// What a trial counts.
struct GraspTally {
  int objects_target = 0, objects_placed = 0;
  std::array<int, kClasses> onsets{};          // contact onsets per class (ContactClass)
  std::array<int, kClasses> cycles{};          // cycles with a contact of the class
  std::array<double, kClasses> min_clearance;  // m, the whole robot's smallest, capped at contacts.clearance_far
  int contact_cycles = 0;                      // cycles with any counted contact
  int target_table_onsets = 0, target_table_cycles = 0;  // fingers on the table at the target, closed: not counted
  int grasp_attempts = 0, grasp_failures = 0;
  int stops = 0, stop_cycles = 0;  // protective stops, and the cycles the robot held in them
  GraspTally() { min_clearance.fill(1e9); }
  // Every hit counts, whatever it was (the paper's task: "without collisions").
  int collisions() const { return onsets[kObstacle] + onsets[kBin] + onsets[kObject] + onsets[kTable]; }
  double min_clearance_all() const { return *std::min_element(min_clearance.begin(), min_clearance.end()); }
};

class GraspEnv final : public Environment {
 public:
  // Bits of contacts(): bit k object k, then the table, the table at the target while closed,
  // the obstacles (and other static geoms), the bin.
  static constexpr std::uint64_t kObjectBits = (std::uint64_t{1} << 32) - 1;
  static constexpr std::uint64_t kTableBit = std::uint64_t{1} << 32;
  static constexpr std::uint64_t kTargetTableBit = std::uint64_t{1} << 33;
  static constexpr std::uint64_t kObstacleBit = std::uint64_t{1} << 34;
  static constexpr std::uint64_t kBinBit = std::uint64_t{1} << 35;
  // The bits of each counted class, in ContactClass order.
  static constexpr std::uint64_t kClassBits[kClasses] = {kObstacleBit, kBinBit, kObjectBits, kTableBit};

  // order: the objects to clear (grasp_order). InputError when the scene lacks what the task needs.
  GraspEnv(const mjModel* m, const Arm& arm, const GraspScene& s, std::vector<int> order, const GraspEnvParams& p,
           double dt);

  void reset() override;
  void perceive(Cycle& c) override;
  // The grasp is over: an attempt still closed that never lifted its object failed.
  void finish();

  const GraspScene& scene() const { return s_; }
  const std::vector<int>& order() const { return order_; }
  CollisionMap& map() { return map_; }
  const CollisionMap& map() const { return map_; }
  // What the operator can see (ground truth; the operator model adds its own noise).
  const OperatorView& view() const { return view_; }
  // The whole robot's clearance per class now, leaving out object `target` and its support.
  ClearanceReading clearance(int target) const;
  const ClearanceModel& clearance_model() const { return clear_; }
  // The object being grasped: the held one, or the one under the tcp (-1 none).
  int grasped_object() const { return exempt_; }
  // A counted collision began in the last cycle (what the operator sees).
  bool collision_onset() const { return onset_; }
  // The robot holds the command in a protective stop (task.protective_stop.duration after a
  // collision's onset; a collision while it holds does not extend it).
  bool stopped() const { return data()->time < stop_end_ - 1e-9; }
  // The normal of the last cycle's deepest counted contact, from the solid to the robot.
  const Vec3& contact_normal() const { return contact_n_; }
  const Mat3& R_home() const { return R_home_; }  // the tcp orientation at home: gripper down, home yaw
  double yaw_home() const { return yaw_home_; }
  int held_object() const { return held_; }
  std::uint64_t contacts() const { return mask_; }  // of the last cycle
  const GraspTally& tally() const { return tally_; }
  bool all_placed() const { return tally_.objects_placed == tally_.objects_target; }

 private:
  void set_tool(bool closed) override;
  void after_substep() override;
  void after_step(const Cycle& c) override;
  // deepest: the counted contact's penetration so far this cycle (updated with its normal, n).
  std::uint64_t scan_contacts(int exempt, int& held, double& deepest, Vec3& n) const;

  const GraspScene& s_;
  GraspEnvParams p_;
  std::vector<int> order_;
  CollisionMap map_;
  ClearanceModel clear_;
  OperatorView view_;
  Mat3 R_home_ = Mat3::Identity();
  double yaw_home_ = 0;
  // Trial state.
  int held_ = -1, exempt_ = -1, held_step_ = -1;
  std::uint64_t mask_ = 0, prev_mask_ = 0;
  bool prev_grip_ = false, attempt_ok_ = false, closed_ = false, onset_ = false;
  double stop_end_ = -1, deepest_ = 0;
  Vec3 contact_n_ = Vec3::UnitZ();
  GraspTally tally_;
};

}  // namespace sa

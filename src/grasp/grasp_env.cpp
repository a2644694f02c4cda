#include "grasp/grasp_env.hpp"

#include <bit>

#include "util/error.hpp"

namespace sa {

void grasp_env_keys(KeyVisitor& v, GraspEnvParams& p) {
  v.texts(p.order, {"task.order", "", "the colours to clear, in order (known to the operator only)"});
  v.integer(p.objects, {"task.objects", "1", "how many objects of that order to clear"}, Range{1, 29});
  v.number(p.v_rest, {"task.v_rest", "m/s", "an object inside the bin slower than this is placed"}, kPositive);
  v.number(p.grasp_radius,
           {"contacts.grasp_radius", "m",
            "gripper contacts with an object this close to the tcp are the grasp, not collisions"},
           kPositive);
  v.number(p.clearance_far, {"contacts.clearance_far", "m", "clearances beyond this are reported as this"}, kPositive);
  v.number(p.map.spacing, {"map.spacing", "m", "spacing of the collision map's surface samples"}, Range{0.003, 0.2});
  v.flag(p.map.bin, {"map.bin", "", "map the bin's walls and floor too"});
  v.number(p.map.patch_radius,
           {"map.patch_radius", "m", "the support column left out under the predicted object has this radius"},
           kNonNegative);
  v.number(p.map.moved, {"map.moved", "m", "an object must move this far before e_{0:t} is rebuilt"}, kPositive);
  v.number(p.stop_duration,
           {"task.protective_stop.duration", "s",
            "after a collision the robot holds the operator's command this long (a protective stop; assumed, swept), 0 "
            "= no stop"},
           Range{0, 10});
  v.number(p.clearance.cover,
           {"clearance.cover", "m", "the arm's sphere cover reaches at most about this past each geom"},
           Range{0.002, 0.05});
}

std::vector<int> grasp_order(const GraspScene& s, const GraspEnvParams& p) {
  std::vector<int> all = object_order(s, p.order);
  if (p.objects > static_cast<int>(all.size()))
    throw InputError("key 'task.objects': " + std::to_string(p.objects) + " objects, but the order names only " +
                     std::to_string(all.size()) + " objects of " + scene_name(s.m));
  all.resize(static_cast<std::size_t>(p.objects));
  return all;
}

GraspEnv::GraspEnv(const mjModel* m, const Arm& arm, const GraspScene& s, std::vector<int> order,
                   const GraspEnvParams& p, double dt)
    : Environment(m, arm, dt), s_(s), p_(p), order_(std::move(order)), map_(s, p.map), clear_(s, arm, [&] {
        ClearanceOptions o = p.clearance;
        o.patch_radius = p.map.patch_radius;
        return o;
      }()) {
  view_.objects.resize(s_.objects.size());
  view_.object_rot.resize(s_.objects.size());
  view_.placed.assign(s_.objects.size(), 0);
  reset();
  R_home_ = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data()->site_xmat + 9 * s_.tcp_site);
  yaw_home_ = gripper_yaw(R_home_);
}

void GraspEnv::reset() {
  Environment::reset();
  held_ = exempt_ = held_step_ = -1;
  mask_ = prev_mask_ = 0;
  prev_grip_ = attempt_ok_ = closed_ = onset_ = false;
  stop_end_ = -1;
  tally_ = GraspTally{};
  clear_.update(data());
  tally_.objects_target = static_cast<int>(order_.size());
  view_.placed.assign(s_.objects.size(), 0);
}

void GraspEnv::set_tool(bool closed) {
  closed_ = closed;
  mutable_data()->ctrl[s_.gripper_act] = closed ? s_.grip_closed : s_.grip_open;
}

void GraspEnv::perceive(Cycle& c) {
  const mjData* d = data();
  c.phi = Eigen::Map<const Vec3>(d->site_xpos + 3 * s_.tcp_site);
  c.R_phi = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * s_.tcp_site);
  map_.update(d);
  view_.t = c.t;
  view_.tcp = c.phi;
  view_.tcp_yaw = gripper_yaw(c.R_phi);
  for (std::size_t k = 0; k < s_.objects.size(); ++k) {
    view_.objects[k] = object_pos(s_, d, static_cast<int>(k));
    view_.object_rot[k] = object_rot(s_, d, static_cast<int>(k));
  }
  // The object the fingers may touch this cycle without it being a collision: the held one, or
  // the one right under the tcp.
  exempt_ = held_;
  if (exempt_ < 0) {
    double best = p_.grasp_radius;
    for (std::size_t k = 0; k < s_.objects.size(); ++k) {
      const double dist = (view_.objects[k] - c.phi).head<2>().norm();
      if (dist < best) {
        best = dist;
        exempt_ = static_cast<int>(k);
      }
    }
  }
  mask_ = 0;
  held_step_ = -1;
  deepest_ = 0;
}

ClearanceReading GraspEnv::clearance(int target) const {
  ClearanceReading r;
  clear_.read(data(), target, p_.clearance_far, r);
  return r;
}

std::uint64_t GraspEnv::scan_contacts(int exempt, int& held, double& deepest, Vec3& n) const {
  const mjData* d = data();
  std::uint64_t mask = 0;
  const Vec3 target = exempt >= 0 ? object_pos(s_, d, exempt) : Vec3::Constant(1e9);
  // Finger A on one side and B or C on the other, per object.
  unsigned side_a = 0, side_bc = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    if (con.dist > 0) continue;  // within margin, not touching
    int rg = con.geom1, og = con.geom2;
    if (!s_.robot_geom[rg]) std::swap(rg, og);
    if (!s_.robot_geom[rg] || s_.robot_geom[og]) continue;  // no robot geom, or robot with itself
    const int k = object_of_geom(s_, og);
    bool counted = true;
    if (k >= 0) {
      if (s_.pad_geom[rg] == 1) side_a |= 1u << k;
      if (s_.pad_geom[rg] == 2) side_bc |= 1u << k;
      counted = !(k == exempt && s_.robot_geom[rg] == 2);  // not the grasping fingers
      if (counted) mask |= std::uint64_t{1} << k;
    } else if (og == s_.table_geom) {
      const bool at_target = closed_ && s_.pad_geom[rg] &&
                             (Eigen::Map<const Vec3>(con.pos) - target).head<2>().norm() < p_.map.patch_radius;
      counted = !at_target;
      mask |= at_target ? kTargetTableBit : kTableBit;
    } else if (std::find(s_.bin_geoms.begin(), s_.bin_geoms.end(), og) != s_.bin_geoms.end()) {
      mask |= kBinBit;
    } else {
      mask |= kObstacleBit;
    }
    // The deepest counted contact's normal: where to back away from.
    if (counted && con.dist <= deepest) {
      deepest = con.dist;
      // MuJoCo's frame[0..2] points from geom1 to geom2: towards the robot when it is geom2.
      const Vec3 f = Eigen::Map<const Vec3>(con.frame);
      n = con.geom2 == rg ? f : Vec3(-f);
    }
  }
  const unsigned both = side_a & side_bc;
  if (both) held = std::countr_zero(both);
  return mask;
}

void GraspEnv::after_substep() { mask_ |= scan_contacts(exempt_, held_step_, deepest_, contact_n_); }

void GraspEnv::after_step(const Cycle& c) {
  const mjData* d = data();
  const bool grip = c.in.tool;
  held_ = grip ? held_step_ : -1;

  // Grasp attempts, counted whatever the source: a close of the gripper; it failed unless an
  // object was held and lifted 3 cm off the table before the gripper opened.
  if (grip && !prev_grip_) {
    ++tally_.grasp_attempts;
    attempt_ok_ = false;
  }
  if (grip && held_ >= 0 && object_pos(s_, d, held_).z() > s_.table_z + s_.objects[held_].half.z() + 0.03)
    attempt_ok_ = true;
  if (!grip && prev_grip_ && !attempt_ok_) ++tally_.grasp_failures;
  prev_grip_ = grip;

  // Collisions: contact onsets of arm or gripper with anything but the object being grasped,
  // per class; the fingers on the table at the target while closed apart.
  const std::uint64_t onsets = mask_ & ~prev_mask_;
  prev_mask_ = mask_;
  onset_ = false;
  for (int k = 0; k < kClasses; ++k) {
    const int n = std::popcount(onsets & kClassBits[k]);  // objects: one per object
    tally_.onsets[static_cast<std::size_t>(k)] += n;
    tally_.cycles[static_cast<std::size_t>(k)] += (mask_ & kClassBits[k]) ? 1 : 0;
    onset_ = onset_ || n > 0;
  }
  if (stopped()) ++tally_.stop_cycles;
  if (onset_ && !stopped() && p_.stop_duration > 0) {
    stop_end_ = d->time + p_.stop_duration;
    ++tally_.stops;
  }
  tally_.target_table_onsets += (onsets & kTargetTableBit) ? 1 : 0;
  tally_.target_table_cycles += (mask_ & kTargetTableBit) ? 1 : 0;
  if (mask_ & ~kTargetTableBit) ++tally_.contact_cycles;

  // The whole robot's clearance per class at the cycle's end, the object being grasped left out.
  clear_.update(d);
  ClearanceReading cr;
  clear_.read(d, exempt_, p_.clearance_far, cr);
  for (int k = 0; k < kClasses; ++k)
    tally_.min_clearance[static_cast<std::size_t>(k)] =
        std::min(tally_.min_clearance[static_cast<std::size_t>(k)], cr.min[static_cast<std::size_t>(k)]);

  // Placed once it came to rest inside the bin; it stays placed while it is inside (objects on top
  // of each other jiggle above v_rest now and then).
  for (std::size_t k = 0; k < s_.objects.size(); ++k) {
    const int kk = static_cast<int>(k);
    const bool inside = object_in_bin(s_, d, kk, 1e9);
    view_.placed[k] = kk != held_ && (view_.placed[k] ? inside : object_in_bin(s_, d, kk, p_.v_rest));
  }
  tally_.objects_placed = 0;
  for (int k : order_) tally_.objects_placed += view_.placed[k];
}

void GraspEnv::finish() {
  if (prev_grip_ && !attempt_ok_) ++tally_.grasp_failures;
  prev_grip_ = false;
}

}  // namespace sa

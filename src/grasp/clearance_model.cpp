#include "grasp/clearance_model.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace sa {

const char* contact_class_name(int c) {
  static const char* const names[kClasses] = {"obstacles", "bin", "objects", "table"};
  return c >= 0 && c < kClasses ? names[c] : "?";
}

namespace {

// The geom's axis-aligned box in its body's frame, as (lo, hi).
std::pair<Vec3, Vec3> body_aabb(const mjModel* m, int g) {
  const Vec3 pos = Eigen::Map<const Vec3>(m->geom_pos + 3 * g);
  const Eigen::Quaterniond q(m->geom_quat[4 * g], m->geom_quat[4 * g + 1], m->geom_quat[4 * g + 2],
                             m->geom_quat[4 * g + 3]);
  const Mat3 R = q.normalized().toRotationMatrix();
  const double* sz = m->geom_size + 3 * g;
  Vec3 h;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE: h = Vec3::Constant(sz[0]); break;
    case mjGEOM_CAPSULE: h = Vec3(sz[0], sz[0], sz[1] + sz[0]); break;
    case mjGEOM_CYLINDER: h = Vec3(sz[0], sz[0], sz[1]); break;
    default: h = Vec3(sz[0], sz[1], sz[2]);
  }
  const Vec3 e = R.cwiseAbs() * h;
  return {pos - e, pos + e};
}

Shape shape_of(const mjModel* m, const mjData* d, int g) {
  Shape s;
  s.kind = m->geom_type[g] == mjGEOM_CYLINDER ? Shape::Kind::Cylinder : Shape::Kind::Box;
  const double* sz = m->geom_size + 3 * g;
  s.half = s.kind == Shape::Kind::Cylinder ? Vec3(sz[0], sz[0], sz[1]) : Vec3(sz[0], sz[1], sz[2]);
  s.c = Eigen::Map<const Vec3>(d->geom_xpos + 3 * g);
  s.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
  return s;
}

}  // namespace

ClearanceModel::ClearanceModel(const GraspScene& s, const Arm& arm, const ClearanceOptions& o)
    : s_(s), arm_(arm), o_(o) {
  const mjModel* m = s.m;
  // The robot's geoms, without those another geom of the same body holds (up to o.contained).
  std::vector<int> robot;
  for (int g = 0; g < m->ngeom; ++g)
    if (s.robot_geom[g] && (arm.body_joints[static_cast<std::size_t>(m->geom_bodyid[g])] & ~1u)) robot.push_back(g);
  for (int g : robot) {
    const auto [lo, hi] = body_aabb(m, g);
    bool held = false;
    for (int h : robot) {
      if (h == g || m->geom_bodyid[h] != m->geom_bodyid[g]) continue;
      const auto [lo2, hi2] = body_aabb(m, h);
      // Held by h, and not the other way round (two equal boxes: keep the first).
      const bool in =
          ((lo2.array() - o.contained) <= lo.array()).all() && (hi.array() <= (hi2.array() + o.contained)).all();
      const bool back =
          ((lo.array() - o.contained) <= lo2.array()).all() && (hi2.array() <= (hi.array() + o.contained)).all();
      if (in && (!back || h < g)) held = true;
    }
    // The arm links are farther from everything than the gripper: a coarser cover.
    if (!held)
      protrusion_ = std::max(protrusion_, sphere_cover(m, g, s.robot_geom[g] == 2 ? o.cover : 2 * o.cover, cover_));
  }
  spheres_ = cover_;
  // One row, and one broad-phase group, per body the spheres hang from (the gripper base for the fingers).
  std::vector<int> row_of_body(static_cast<std::size_t>(m->nbody), -1);
  for (std::size_t i = 0; i < cover_.size(); ++i) {
    const int b = m->geom_bodyid[cover_[i].geom];
    const bool gripper = s.robot_geom[cover_[i].geom] == 2;
    gripper_.push_back(gripper);
    const int body = gripper ? s.gripper_base : b;
    spheres_[i].body = body;
    if (row_of_body[body] < 0) {
      row_of_body[body] = rows_++;
      groups_.push_back({body, {}, Vec3::Zero(), 0});
    }
    row_.push_back(row_of_body[body]);
    groups_[static_cast<std::size_t>(row_of_body[body])].spheres.push_back(static_cast<int>(i));
  }
  // The solids.
  const auto add = [&](int g, int cls, int object) {
    geom_.push_back(g);
    class_.push_back(cls);
    object_.push_back(object);
  };
  add(s.table_geom, kTable, -1);
  for (int g : s.obstacle_geoms) add(g, kObstacle, -1);
  for (int g : s.world_geoms) add(g, kObstacle, -1);
  for (int g : s.bin_geoms) add(g, kBin, -1);
  for (std::size_t k = 0; k < s.objects.size(); ++k) add(s.objects[k].main_geom, kObject, static_cast<int>(k));
  shapes_.resize(geom_.size());
}

int ClearanceModel::static_shapes() const { return static_cast<int>(std::count(object_.begin(), object_.end(), -1)); }

void ClearanceModel::update(const mjData* d) {
  const mjModel* m = s_.m;
  for (std::size_t i = 0; i < geom_.size(); ++i) shapes_[i] = shape_of(m, d, geom_[i]);
  // Finger spheres onto the gripper base, from the fingers' simulated pose.
  const Vec3 pb = Eigen::Map<const Vec3>(d->xpos + 3 * s_.gripper_base);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rb(d->xmat + 9 * s_.gripper_base);
  for (std::size_t i = 0; i < cover_.size(); ++i) {
    if (!gripper_[i]) continue;
    const int b = cover_[i].body;
    const Vec3 w = Eigen::Map<const Vec3>(d->xpos + 3 * b) +
                   Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b) * cover_[i].local;
    spheres_[i].local = Rb.transpose() * (w - pb);
  }
  for (Group& g : groups_) {
    Vec3 c = Vec3::Zero();
    for (int i : g.spheres) c += spheres_[static_cast<std::size_t>(i)].local;
    c /= static_cast<double>(g.spheres.size());
    double r = 0;
    for (int i : g.spheres) {
      const BodySphere& b = spheres_[static_cast<std::size_t>(i)];
      r = std::max(r, (b.local - c).norm() + b.r);
    }
    g.centre = c;
    g.radius = r;
  }
}

bool ClearanceModel::over_target(int target, const Vec3& target_pos, const Vec3& tcp) const {
  // Only while the target rests low (on the table, in the bin or on a pile), as the map's.
  return target >= 0 && target_pos.z() < s_.table_z + 0.1 && (tcp - target_pos).head<2>().norm() < o_.patch_radius;
}

bool ClearanceModel::left_out(int sphere, int shape, int target, bool over, const Vec3& target_pos) const {
  if (target < 0) return false;
  if (object_[static_cast<std::size_t>(shape)] == target) return true;
  if (!over || !gripper_[static_cast<std::size_t>(sphere)]) return false;
  // The support: a solid whose top is below the target's centre.
  const Shape& sh = shapes_[static_cast<std::size_t>(shape)];
  return sh.c.z() + (sh.R.cwiseAbs() * sh.half).z() < target_pos.z();
}

void ClearanceModel::read(const mjData* d, int target, double far, ClearanceReading& out) const {
  out.min.fill(far);
  out.nearest = far;
  out.shape = -1;
  const Vec3 tp = target >= 0 ? object_pos(s_, d, target) : Vec3::Zero();
  const bool over = over_target(target, tp, Eigen::Map<const Vec3>(d->site_xpos + 3 * s_.tcp_site));
  for (const Group& g : groups_) {
    const Vec3 pb = Eigen::Map<const Vec3>(d->xpos + 3 * g.body);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rb(d->xmat + 9 * g.body);
    const Vec3 gc = pb + Rb * g.centre;
    for (std::size_t j = 0; j < shapes_.size(); ++j) {
      const Shape& sh = shapes_[j];
      if ((gc - sh.c).norm() - g.radius - sh.bound() > out.min[static_cast<std::size_t>(class_[j])]) continue;
      for (int i : g.spheres) {
        const BodySphere& b = spheres_[static_cast<std::size_t>(i)];
        const Vec3 c = pb + Rb * b.local;
        if (left_out(i, static_cast<int>(j), target, over, tp)) continue;
        Vec3 n;
        const double dist = shape_distance(sh, c, n) - b.r;
        double& cls = out.min[static_cast<std::size_t>(class_[j])];
        cls = std::min(cls, dist);
        if (dist < out.nearest) {
          out.nearest = dist;
          out.n = n;
          out.shape = static_cast<int>(j);
        }
      }
    }
  }
}

void ClearanceModel::select(const ArmKin& k, const Vec7& dq, double move_cap, int target, const Vec3& target_pos,
                            double reach, ClearanceSet& out) const {
  out.spheres = spheres_;
  out.shapes = shapes_;
  out.pairs.clear();
  out.rows = rows_;
  const bool over = over_target(target, target_pos, arm_site_pos(k, s_.tcp_site));
  for (const Group& g : groups_) {
    const Vec3 pb = arm_body_pos(k, g.body);
    const Mat3 Rb = arm_body_rot(k, g.body);
    const Vec3 gc = pb + Rb * g.centre;
    // How far any sphere of the group can move (the group's ball), capped: then every sphere's.
    const double g_reach = std::min(move_cap, sphere_reach(arm_, k, g.body, gc, dq, g.radius));
    const bool capped = g_reach >= move_cap;
    for (std::size_t j = 0; j < shapes_.size(); ++j) {
      const Shape& sh = shapes_[j];
      if ((gc - sh.c).norm() - g.radius - sh.bound() - g_reach >= reach) continue;
      for (int i : g.spheres) {
        const BodySphere& b = spheres_[static_cast<std::size_t>(i)];
        const Vec3 c = pb + Rb * b.local;
        if (left_out(i, static_cast<int>(j), target, over, target_pos)) continue;
        Vec3 n;
        const double dist = shape_distance(sh, c, n) - b.r;
        if (dist >= reach + g_reach || (!capped && dist - sphere_reach(arm_, k, g.body, c, dq) >= reach)) continue;
        out.pairs.push_back({i, static_cast<int>(j), row_[static_cast<std::size_t>(i)], dist});
      }
    }
  }
}

}  // namespace sa

#include "grasp/grasp_scene.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "util/error.hpp"
#include "util/keys.hpp"

namespace sa {

namespace {

std::string name_of(const mjModel* m, mjtObj type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n ? n : "";
}

bool in_subtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == root) return true;
  return root == 0;
}

}  // namespace

GraspScene grasp_scene_make(const mjModel* m) {
  GraspScene s;
  s.m = m;
  for (int b = 0; b < m->nbody; ++b) {
    const std::string name = name_of(m, mjOBJ_BODY, b);
    if (name.rfind("obj_", 0) != 0) continue;
    GraspObject o;
    o.name = name;
    const auto us = name.find('_', 4);
    if (us == std::string::npos) throw InputError("scene body '" + name + "': expected obj_<colour>_<n>");
    o.colour = name.substr(4, us - 4);
    o.body = b;
    const int j = m->body_jntadr[b];
    if (j < 0 || m->jnt_type[j] != mjJNT_FREE) throw InputError("scene body '" + name + "': expected a free joint");
    o.qpos_adr = m->jnt_qposadr[j];
    o.dof_adr = m->jnt_dofadr[j];
    o.main_geom = scene_id(m, mjOBJ_GEOM, name);
    const double* sz = m->geom_size + 3 * o.main_geom;
    if (m->geom_type[o.main_geom] == mjGEOM_BOX) {
      o.half = Vec3(sz[0], sz[1], sz[2]);
    } else if (m->geom_type[o.main_geom] == mjGEOM_CYLINDER) {
      o.cylinder = true;
      o.half = Vec3(sz[0], sz[0], sz[1]);
    } else {
      throw InputError("scene geom '" + name + "': expected a box or a cylinder");
    }
    s.objects.push_back(o);
  }
  if (s.objects.empty()) throw InputError(scene_name(m) + " has no objects obj_<colour>_<n>");

  s.table_geom = scene_id(m, mjOBJ_GEOM, "table_top");
  s.bin_body = scene_id(m, mjOBJ_BODY, "bin");
  s.tcp_site = scene_id(m, mjOBJ_SITE, "tcp");
  s.gripper_act = scene_id(m, mjOBJ_ACTUATOR, "gripper");
  s.grip_open = m->actuator_ctrlrange[2 * s.gripper_act];
  s.grip_closed = m->actuator_ctrlrange[2 * s.gripper_act + 1];
  s.gripper_base = scene_id(m, mjOBJ_BODY, "gripper_base");
  const int lwr_base = scene_id(m, mjOBJ_BODY, "lwr_base");

  s.robot_geom.assign(m->ngeom, 0);
  s.pad_geom.assign(m->ngeom, 0);
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    const std::string name = name_of(m, mjOBJ_GEOM, g);
    if (in_subtree(m, b, s.gripper_base)) {
      s.robot_geom[g] = 2;
      const bool finger = name.find("_dist") != std::string::npos || name.find("_med") != std::string::npos ||
                          name.find("_tip") != std::string::npos;
      if (finger) s.pad_geom[g] = name.rfind("gripper_a_", 0) == 0 ? 1 : 2;
    } else if (in_subtree(m, b, lwr_base)) {
      s.robot_geom[g] = 1;
    } else if (name.rfind("obstacle_", 0) == 0) {
      s.obstacle_geoms.push_back(g);
    } else if (b == s.bin_body) {
      s.bin_geoms.push_back(g);
    } else if (b == 0 && g != s.table_geom && m->geom_type[g] != mjGEOM_PLANE) {
      s.world_geoms.push_back(g);
    }
  }
  if (s.bin_geoms.empty()) throw InputError("scene body 'bin' has no geoms");

  // The bin's inside: the AABB of its geoms shrunk by the wall thickness, above the floor.
  DataPtr d = data_make(m);
  mj_forward(m, d.get());
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  double wall = 1e9;
  for (int g : s.bin_geoms) {
    const Vec3 p = Eigen::Map<const Vec3>(d->geom_xpos + 3 * g);
    const Vec3 h = Eigen::Map<const Vec3>(m->geom_size + 3 * g);
    lo = lo.cwiseMin(p - h);
    hi = hi.cwiseMax(p + h);
    wall = std::min(wall, std::min(h.x(), h.y()));
  }
  s.bin_lo = Vec3(lo.x() + 2 * wall, lo.y() + 2 * wall, lo.z() + 2 * wall);
  s.bin_hi = Vec3(hi.x() - 2 * wall, hi.y() - 2 * wall, hi.z());
  s.table_z = d->geom_xpos[3 * s.table_geom + 2] + m->geom_size[3 * s.table_geom + 2];
  return s;
}

std::vector<RouteSolid> route_solids(const GraspScene& s, const mjData* d) {
  const mjModel* m = s.m;
  std::vector<int> geoms = s.obstacle_geoms;
  geoms.insert(geoms.end(), s.bin_geoms.begin(), s.bin_geoms.end());
  std::vector<RouteSolid> out;
  for (int g : geoms) {
    const double* sz = m->geom_size + 3 * g;
    const double* x = d->geom_xpos + 3 * g;
    RouteSolid so{Eigen::Vector2d(x[0], x[1]), m->geom_rbound[g], x[2] + m->geom_rbound[g]};
    if (m->geom_type[g] == mjGEOM_BOX) so.r = std::hypot(sz[0], sz[1]), so.top = x[2] + sz[2];
    else if (m->geom_type[g] == mjGEOM_CYLINDER) so.r = sz[0], so.top = x[2] + sz[1];
    out.push_back(so);
  }
  return out;
}

double gripper_side_reach(const GraspScene& s, const mjData* d) {
  const mjModel* m = s.m;
  const Vec3 tcp = Eigen::Map<const Vec3>(d->site_xpos + 3 * s.tcp_site);
  double r = 0;
  for (int g = 0; g < m->ngeom; ++g)
    if (s.robot_geom[static_cast<std::size_t>(g)] == 2)
      r = std::max(r, (Eigen::Map<const Vec3>(d->geom_xpos + 3 * g) - tcp).head<2>().norm() + m->geom_rbound[g]);
  return r;
}

double fingertip_depth(const GraspScene& s, const mjData* d) {
  const mjModel* m = s.m;
  const double tcp_z = d->site_xpos[3 * s.tcp_site + 2];
  double low = tcp_z;
  for (const char* tip : {"gripper_a_tip", "gripper_b_tip", "gripper_c_tip"}) {
    const int g = mj_name2id(m, mjOBJ_GEOM, tip);
    if (g >= 0) low = std::min(low, d->geom_xpos[3 * g + 2] - m->geom_size[3 * g]);
  }
  return tcp_z - low;
}

double route_top(const std::vector<RouteSolid>& solids, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 double widen) {
  double top = -INFINITY;
  const Eigen::Vector2d ab = b - a;
  const double L2 = ab.squaredNorm();
  for (const RouteSolid& s : solids) {
    const double t = L2 > 0 ? std::clamp((s.c - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
    if ((a + t * ab - s.c).norm() < s.r + widen) top = std::max(top, s.top);
  }
  return top;
}

Vec3 camera_axis(const mjModel* m, const std::string& name) {
  const int c = mj_name2id(m, mjOBJ_CAMERA, name.c_str());
  if (c < 0) {
    const std::vector<std::string> names = scene_cameras(m);
    throw InputError(scene_name(m) + " has no camera '" + name + "'" + did_you_mean(name, names) +
                     " (key 'render.camera'; its cameras: " + (names.empty() ? std::string("none") : join(names)) +
                     "): the simulated operator watches it");
  }
  DataPtr d = data_make(m);
  mj_forward(m, d.get());
  // A camera looks along its frame's -z.
  return -Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->cam_xmat + 9 * c).col(2);
}

Vec3 object_pos(const GraspScene& s, const mjData* d, int k) {
  return Eigen::Map<const Vec3>(d->xpos + 3 * s.objects[k].body);
}

Mat3 object_rot(const GraspScene& s, const mjData* d, int k) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * s.objects[k].body);
}

double object_speed(const GraspScene& s, const mjData* d, int k) {
  return Eigen::Map<const Vec3>(d->qvel + s.objects[k].dof_adr).norm();
}

int object_of_geom(const GraspScene& s, int g) {
  const int b = s.m->geom_bodyid[g];
  for (std::size_t k = 0; k < s.objects.size(); ++k)
    if (s.objects[k].body == b) return static_cast<int>(k);
  return -1;
}

Mat3 gripper_down(double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI, Vec3::UnitX())).toRotationMatrix();
}

double gripper_yaw(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

namespace {

// The yaw of a box's closing direction and its symmetry period: the closing direction runs across
// the narrower side, along the object axis with the smaller half extent; a square box is
// symmetric under quarter turns, a rectangle under half turns.
struct GraspYaw {
  double yaw0, period;
};

GraspYaw grasp_yaw(const GraspObject& o, const Mat3& R_obj) {
  const bool across_y = o.half.y() < o.half.x() - 1e-6;
  const Vec3 axis = R_obj.col(across_y ? 1 : 0);
  return {std::atan2(axis.y(), axis.x()), std::abs(o.half.x() - o.half.y()) < 1e-6 ? M_PI / 2 : M_PI};
}

}  // namespace

double grasp_misalignment(const GraspObject& o, const Mat3& R_obj, double yaw_gripper) {
  if (o.cylinder) return 0;
  const GraspYaw g = grasp_yaw(o, R_obj);
  return std::abs(std::remainder(yaw_gripper - g.yaw0, g.period));
}

Mat3 grasp_rotation(const GraspObject& o, const Mat3& R_obj, double yaw_now, double yaw_home) {
  if (o.cylinder) return gripper_down(yaw_now);
  const auto [yaw0, period] = grasp_yaw(o, R_obj);
  // The least rotation from where the gripper is now: measuring from a fixed reference instead
  // can ask for a half turn when two symmetric grasps are equally far from it, and a half turn
  // of the goal makes the solver swing the whole arm. Only yaws within 3/4 pi of home are
  // candidates (a window wider than any period, so never empty), so that joint 7 cannot wind
  // up towards its limit over a run.
  const auto wrap = [](double a) { return std::remainder(a, 2 * M_PI); };
  double best = yaw0, best_d = 1e9;
  for (int n = -4; n <= 4; ++n) {
    const double y = yaw0 + n * period;
    if (std::abs(wrap(y - yaw_home)) > 0.75 * M_PI) continue;
    const double dist = std::abs(wrap(y - yaw_now));
    if (dist < best_d) {
      best_d = dist;
      best = y;
    }
  }
  return gripper_down(best);
}

Mat3 rotation_step(const Mat3& R_now, const Mat3& R_goal, double max_angle) {
  const Eigen::AngleAxisd aa(R_goal * R_now.transpose());
  if (aa.angle() <= max_angle) return R_goal;
  return Eigen::AngleAxisd(max_angle, aa.axis()).toRotationMatrix() * R_now;
}

bool object_in_bin(const GraspScene& s, const mjData* d, int k, double v_rest) {
  const Vec3 p = object_pos(s, d, k);
  // Objects pile up in the bin: one resting on others may have its centre above the rim and
  // still be held by the bin. Up to its smallest half extent above the rim its lower part is
  // inside the walls; higher than that it could only be standing on the rim itself.
  const double top = s.bin_hi.z() + s.objects[k].half.minCoeff();
  return (p.head<2>().array() > s.bin_lo.head<2>().array()).all() &&
         (p.head<2>().array() < s.bin_hi.head<2>().array()).all() && p.z() > s.bin_lo.z() && p.z() < top &&
         object_speed(s, d, k) < v_rest;
}

std::vector<int> object_order(const GraspScene& s, const std::vector<std::string>& order) {
  std::vector<int> out;
  for (const std::string& colour : order) {
    std::vector<int> same;
    for (std::size_t k = 0; k < s.objects.size(); ++k)
      if (s.objects[k].colour == colour) same.push_back(static_cast<int>(k));
    if (same.empty()) throw InputError("grasp.order: no object has colour '" + colour + "'");
    std::sort(same.begin(), same.end(), [&](int a, int b) { return s.objects[a].name < s.objects[b].name; });
    out.insert(out.end(), same.begin(), same.end());
  }
  return out;
}

}  // namespace sa

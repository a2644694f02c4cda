#include "spray/spray_env.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "robot/scene.hpp"
#include "util/error.hpp"

namespace sa {

namespace {

constexpr int kWallGroup = 2;  // the wall geoms' group in the spray scenes

}  // namespace

void wall_geom_check(const mjModel* m, const Wall& w) {
  const DataPtr d = data_make(m);
  scene_reset(m, d.get(), "home");
  // A ray onto the chart's centre from 0.1 m in front of it must meet a wall geom there (1 mm).
  constexpr double kAhead = 0.1, kTol = 1e-3;
  const Vec3 p = wall_point(w, 0, 0), n = wall_normal(w, 0, 0);
  const Vec3 o = p + kAhead * n, dir = -n;
  mjtByte groups[mjNGROUP] = {0};
  groups[kWallGroup] = 1;
  int geom = -1;
  const double dist = mj_ray(m, d.get(), o.data(), dir.data(), groups, 1, -1, &geom);
  if (dist >= 0 && std::abs(dist - kAhead) <= kTol) return;
  std::ostringstream what;
  what << scene_name(m) << ": the wall chart's centre (" << p.x() << " " << p.y() << " " << p.z() << ") is ";
  if (dist < 0) what << "on no geom of group " << kWallGroup;
  else what << std::abs(dist - kAhead) << " m from the nearest geom of group " << kWallGroup;
  what << ": expected the spray surface's geoms (group " << kWallGroup
       << ") where its numeric 'wall_plane' or 'wall_cylinder' puts it";
  throw InputError(what.str());
}

SprayEnv::SprayEnv(const mjModel* m, const Arm& arm, int nozzle_site, const Wall& wall, double psi,
                   const DepositionParams& dep, double dt)
    : Environment(m, arm, dt),
      nozzle_(nozzle_site),
      wall_(wall),
      dep_params_(dep),
      psi_(psi),
      deposition_(wall_, psi, dep) {}

void SprayEnv::reset() {
  Environment::reset();
  deposition_ = Deposition(wall_, psi_, dep_params_);
}

void SprayEnv::nozzle_pose(Vec3& o, Vec3& a) const {
  const mjData* d = data();
  o = Eigen::Map<const Vec3>(d->site_xpos + 3 * nozzle_);
  a = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * nozzle_).col(2);
}

bool SprayEnv::sprayed_point(const Vec3& o, const Vec3& a, Vec3& phi) const {
  mjtByte groups[mjNGROUP] = {0};
  groups[kWallGroup] = 1;
  int geom = -1;
  const double dist = mj_ray(model(), data(), o.data(), a.data(), groups, 1, -1, &geom);
  if (dist >= 0) {
    phi = o + dist * a;
    return true;
  }
  if (auto hit = wall_ray(wall_, o, a, /*within_extent=*/false)) phi = wall_point(wall_, hit->uv.x(), hit->uv.y());
  return false;
}

void SprayEnv::perceive(Cycle& c) {
  nozzle_pose(o_, a_);
  Vec3 phi = o_;
  off_wall_ = !sprayed_point(o_, a_, phi);
  c.phi = phi;
  c.R_phi = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data()->site_xmat + 9 * nozzle_);
  standoff_ = (phi - o_).norm();
  const Vec2 uv = wall_chart(wall_, phi);
  angle_ = std::acos(std::clamp(-a_.dot(wall_normal(wall_, uv.x(), uv.y())), -1.0, 1.0));
}

void SprayEnv::after_step(const Cycle& c) {
  if (!c.in.tool) return;
  Vec3 o, a;
  nozzle_pose(o, a);
  deposition_.deposit(o, a, dt());
}

}  // namespace sa

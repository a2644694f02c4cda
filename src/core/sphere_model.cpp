#include "core/sphere_model.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/shape.hpp"
#include "util/error.hpp"

namespace sa {

namespace {

// The largest half side of a cube whose circumscribed sphere reaches `p` past its faces.
double cell_half(double protrusion) { return protrusion / (std::sqrt(3.0) - 1.0); }

int cells(double half, double e) { return std::max(1, static_cast<int>(std::ceil(half / e - 1e-9))); }

// Cells of the box of half extents h (cell half sides e = h / n), those on the surface, and for a
// cylinder (radius h.x, axis z) those that hold part of its surface.
void cover_cells(const Vec3& h, double protrusion, bool cylinder, std::vector<Vec3>& centres, double& r) {
  // The thinnest axis in cells of at most the cube's half side; the others as wide as keeps the
  // cell's sphere within `protrusion` of the thinnest face: |e| - e_min <= protrusion.
  int thin = 0;
  h.minCoeff(&thin);
  const double e_min = h[thin] / cells(h[thin], cell_half(protrusion));
  const double e_side = std::sqrt((std::pow(e_min + protrusion, 2) - e_min * e_min) / 2);
  int n[3];
  for (int i = 0; i < 3; ++i) n[i] = i == thin ? cells(h[i], cell_half(protrusion)) : cells(h[i], e_side);
  const Vec3 e(h.x() / n[0], h.y() / n[1], h.z() / n[2]);
  r = e.norm();
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const bool surface = i == 0 || j == 0 || k == 0 || i == n[0] - 1 || j == n[1] - 1 || k == n[2] - 1;
        const Vec3 c(-h.x() + (2 * i + 1) * e.x(), -h.y() + (2 * j + 1) * e.y(), -h.z() + (2 * k + 1) * e.z());
        if (cylinder) {
          // Nearest point of the cell's x-y rectangle to the axis, and whether a cell inside the
          // cylinder touches its curved side or its ends.
          const double nx = std::max(0.0, std::abs(c.x()) - e.x()), ny = std::max(0.0, std::abs(c.y()) - e.y());
          if (std::hypot(nx, ny) >= h.x()) continue;
          const double fx = std::abs(c.x()) + e.x(), fy = std::abs(c.y()) + e.y();
          if (!(std::hypot(fx, fy) > h.x() - 1e-12 || k == 0 || k == n[2] - 1)) continue;
        } else if (!surface) {
          continue;
        }
        centres.push_back(c);
      }
}

}  // namespace

double sphere_cover(const mjModel* m, int g, double protrusion, std::vector<BodySphere>& out) {
  const double* sz = m->geom_size + 3 * g;
  const Vec3 pos = Eigen::Map<const Vec3>(m->geom_pos + 3 * g);
  const Eigen::Quaterniond q(m->geom_quat[4 * g], m->geom_quat[4 * g + 1], m->geom_quat[4 * g + 2],
                             m->geom_quat[4 * g + 3]);
  const Mat3 R = q.normalized().toRotationMatrix();
  const int body = m->geom_bodyid[g];
  std::vector<Vec3> centres;
  double r = 0;
  Shape solid;  // the geom in its own frame, for how far the cover reaches past it
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      centres.emplace_back(0, 0, 0);
      r = sz[0];
      solid.half = Vec3::Constant(r);  // no protrusion: checked below as a box would overstate it
      break;
    case mjGEOM_CAPSULE: {
      // Spacing s: the sphere of radius sqrt(rc^2 + (s/2)^2) holds the capsule between centres and
      // reaches protrusion past it.
      const double rc = sz[0], half = sz[1];
      const double s = 2 * std::sqrt(std::pow(rc + protrusion, 2) - rc * rc);
      const int n = std::max(1, static_cast<int>(std::ceil(2 * half / s - 1e-9)));
      for (int i = 0; i <= n; ++i) centres.emplace_back(0, 0, -half + 2 * half * i / n);
      r = std::sqrt(rc * rc + std::pow(half / n, 2));
      break;
    }
    case mjGEOM_BOX:
      cover_cells(Vec3(sz[0], sz[1], sz[2]), protrusion, false, centres, r);
      solid.half = Vec3(sz[0], sz[1], sz[2]);
      break;
    case mjGEOM_CYLINDER:
      cover_cells(Vec3(sz[0], sz[0], sz[1]), protrusion, true, centres, r);
      solid.kind = Shape::Kind::Cylinder;
      solid.half = Vec3(sz[0], sz[0], sz[1]);
      break;
    default: {
      const char* name = mj_id2name(m, mjOBJ_GEOM, g);
      throw InputError(std::string("sphere model: geom '") + (name ? name : "?") +
                       "': expected a sphere, capsule, box or cylinder");
    }
  }
  // A ball of radius r about c reaches max(0, r + signed distance of c) past a convex solid.
  double past = 0;
  for (const Vec3& c : centres) {
    out.push_back({body, pos + R * c, r, g});
    Vec3 n;
    if (m->geom_type[g] == mjGEOM_CAPSULE) past = std::max(past, r - sz[0]);  // every centre is on the axis
    else if (m->geom_type[g] != mjGEOM_SPHERE) past = std::max(past, r + shape_distance(solid, c, n));
  }
  return past;
}

Vec3 sphere_centre(const ArmKin& k, const BodySphere& s) {
  return arm_body_pos(k, s.body) + arm_body_rot(k, s.body) * s.local;
}

void sphere_jacobian(const Arm& arm, const ArmKin& k, const BodySphere& s, const Vec3& centre, Jac3& J) {
  arm_point_jacobian(arm, k, s.body, centre, J);
}

double sphere_reach(const Arm& arm, const ArmKin& k, int body, const Vec3& centre, const Vec7& dq, double spread) {
  const unsigned mask = arm.body_joints[static_cast<std::size_t>(body)];
  double b = 0;
  for (int i = kArmDof - 1; i >= 0; --i) {
    if (!(mask & (1u << i))) continue;
    const Eigen::Map<const Vec3> o(k.d->xanchor + 3 * arm.jnt[i]);
    b += dq[i] * ((centre - o).norm() + spread + b);
  }
  return b;
}

}  // namespace sa

#include "spray/wall.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "util/error.hpp"

namespace sa {

namespace {

constexpr double kFrameTol = 1e-6;

void set_frame(Wall& w, const Vec3& c, const Vec3& e_u, const Vec3& e_v) {
  if (!c.allFinite() || !e_u.allFinite() || !e_v.allFinite()) throw InputError("wall: non-finite centre or axes");
  if (std::abs(e_u.norm() - 1) > kFrameTol || std::abs(e_v.norm() - 1) > kFrameTol ||
      std::abs(e_u.dot(e_v)) > kFrameTol)
    throw InputError("wall: the chart axes e_u, e_v must be orthogonal unit vectors");
  w.c = c;
  w.e_u = e_u.normalized();
  w.e_v = (e_v - w.e_u.dot(e_v) * w.e_u).normalized();
  w.n = w.e_u.cross(w.e_v);
}

void set_rects(Wall& w, const Rect& extent, const Rect& target) {
  const auto ok = [](const Rect& r) {
    return std::isfinite(r.u_min) && std::isfinite(r.u_max) && std::isfinite(r.v_min) && std::isfinite(r.v_max) &&
           r.u_min < r.u_max && r.v_min < r.v_max;
  };
  if (!ok(extent) || !ok(target)) throw InputError("wall: the extent and target rectangles must be non-empty");
  if (!extent.contains(target.u_min, target.v_min) || !extent.contains(target.u_max, target.v_max))
    throw InputError("wall: the target rectangle must lie inside the wall's extent");
  w.extent = extent;
  w.target = target;
}

// Cylinder in its own terms: s along the arc, t along the axis, b the arc tangent at c.
struct Cyl {
  double s, t;
  Vec3 b, a;
};
Cyl cyl(const Wall& w, double u, double v) {
  return w.arc == Wall::Arc::U ? Cyl{u, v, w.e_u, w.e_v} : Cyl{v, u, w.e_v, w.e_u};
}
Vec2 cyl_uv(const Wall& w, double s, double t) { return w.arc == Wall::Arc::U ? Vec2(s, t) : Vec2(t, s); }

}  // namespace

Wall wall_plane(const Vec3& c, const Vec3& e_u, const Vec3& e_v, const Rect& extent, const Rect& target) {
  Wall w;
  w.kind = Wall::Kind::Plane;
  set_frame(w, c, e_u, e_v);
  set_rects(w, extent, target);
  return w;
}

Wall wall_cylinder(const Vec3& c, const Vec3& e_u, const Vec3& e_v, double R, Wall::Arc arc, const Rect& extent,
                   const Rect& target) {
  Wall w;
  w.kind = Wall::Kind::Cylinder;
  if (!(R > 0) || !std::isfinite(R)) throw InputError("wall: the cylinder radius must be positive");
  w.R = R;
  w.arc = arc;
  set_frame(w, c, e_u, e_v);
  set_rects(w, extent, target);
  // The arc coordinate comes from atan2, single-valued only within half a turn of c.
  const double s_max =
      arc == Wall::Arc::U ? std::max(-extent.u_min, extent.u_max) : std::max(-extent.v_min, extent.v_max);
  if (s_max >= std::numbers::pi * R) throw InputError("wall: the cylinder section must span less than a full turn");
  return w;
}

Vec3 wall_point(const Wall& w, double u, double v) {
  if (w.kind == Wall::Kind::Plane) return w.c + u * w.e_u + v * w.e_v;
  const Cyl k = cyl(w, u, v);
  const double th = k.s / w.R;
  return w.axis_point() + w.R * (std::sin(th) * k.b - std::cos(th) * w.n) + k.t * k.a;
}

Vec2 wall_chart(const Wall& w, const Vec3& p) {
  const Vec3 q = p - (w.kind == Wall::Kind::Plane ? w.c : w.axis_point());
  if (w.kind == Wall::Kind::Plane) return {q.dot(w.e_u), q.dot(w.e_v)};
  const Cyl k = cyl(w, 0, 0);
  return cyl_uv(w, w.R * std::atan2(q.dot(k.b), -q.dot(w.n)), q.dot(k.a));
}

Vec3 wall_normal(const Wall& w, double u, double v) {
  if (w.kind == Wall::Kind::Plane) return w.n;
  const Cyl k = cyl(w, u, v);
  const double th = k.s / w.R;
  return std::cos(th) * w.n - std::sin(th) * k.b;
}

std::optional<WallHit> wall_ray(const Wall& w, const Vec3& o, const Vec3& d, bool within_extent) {
  const double len = d.norm();
  if (!(len > 0)) return std::nullopt;
  const Vec3 dir = d / len;
  double lambda = 0;
  if (w.kind == Wall::Kind::Plane) {
    const double dn = dir.dot(w.n);
    if (dn >= 0) return std::nullopt;  // parallel, or reaching the back
    lambda = w.n.dot(w.c - o) / dn;
  } else {
    // |q + lambda d| = R across the axis. The sprayed (concave) side is met where the ray leaves
    // the cylinder: the larger root.
    const Vec3 a = w.axis_dir();
    const Vec3 q0 = o - w.axis_point();
    const Vec3 q = q0 - q0.dot(a) * a;
    const Vec3 dp = dir - dir.dot(a) * a;
    const double A = dp.squaredNorm(), B = q.dot(dp), C = q.squaredNorm() - w.R * w.R;
    const double disc = B * B - A * C;
    if (A < 1e-12 || disc < 0) return std::nullopt;  // along the axis, or passing outside
    const double sq = std::sqrt(disc);
    lambda = B <= 0 ? (-B + sq) / A : C / (-B - sq);  // no cancellation either way
  }
  if (!(lambda > 0)) return std::nullopt;
  const Vec2 uv = wall_chart(w, o + lambda * dir);
  if (within_extent && !w.extent.contains(uv.x(), uv.y())) return std::nullopt;
  return WallHit{uv, lambda};
}

Wall wall_from_model(const mjModel* m) {
  static const char* kPlane = "cx cy cz  ux uy uz  vx vy vz  half_u half_v  target_half_u target_half_v";
  static const char* kCyl =
      "cx cy cz  ux uy uz  vx vy vz  R arc  half_u half_v  target_half_u target_half_v (arc 0: u "
      "runs along the circumference, 1: v does)";
  const int ip = mj_name2id(m, mjOBJ_NUMERIC, "wall_plane");
  const int ic = mj_name2id(m, mjOBJ_NUMERIC, "wall_cylinder");
  if (ip < 0 && ic < 0)
    throw InputError(std::string("scene needs the spray surface as <custom><numeric name=\"wall_plane\" data=\"") +
                     kPlane + "\"/> or name=\"wall_cylinder\" data=\"" + kCyl + "\"");
  if (ip >= 0 && ic >= 0) throw InputError("scene has both numerics 'wall_plane' and 'wall_cylinder': expected one");
  const bool plane = ip >= 0;
  const int id = plane ? ip : ic;
  const std::string name = plane ? "wall_plane" : "wall_cylinder";
  const int size = m->numeric_size[id];
  const mjtNum* x = m->numeric_data + m->numeric_adr[id];
  const auto fail = [&](const std::string& why) -> Wall {
    std::ostringstream data;
    for (int i = 0; i < size; ++i) data << (i ? " " : "") << x[i];
    throw InputError("scene numeric '" + name + "' (data=\"" + data.str() + "\"): " + why + "; expected data=\"" +
                     (plane ? kPlane : kCyl) + "\"");
  };
  const int expected = plane ? 13 : 15;
  if (size != expected) return fail(std::to_string(size) + " values, expected " + std::to_string(expected));
  const Vec3 c(x[0], x[1], x[2]), e_u(x[3], x[4], x[5]), e_v(x[6], x[7], x[8]);
  const mjtNum* half = x + (plane ? 9 : 11);
  for (int i = 0; i < 4; ++i)
    if (!(half[i] > 0)) return fail("half extents must be positive");
  const Rect extent = centred_rect(half[0], half[1]), target = centred_rect(half[2], half[3]);
  if (!plane && x[10] != 0 && x[10] != 1) return fail("arc must be 0 or 1");
  try {
    if (plane) return wall_plane(c, e_u, e_v, extent, target);
    return wall_cylinder(c, e_u, e_v, x[9], x[10] == 0 ? Wall::Arc::U : Wall::Arc::V, extent, target);
  } catch (const InputError& e) {
    return fail(e.what());
  }
}

}  // namespace sa

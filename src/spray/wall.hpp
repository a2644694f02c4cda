#pragma once
// The spray surface as a 2-D chart (u, v), so one thickness grid serves any wall shape. Both shapes
// are developable and both charts are isometric (u and v are lengths on the surface), so a chart
// cell of du x dv is a surface patch of that area.
//   Plane:    p(u, v) = c + u e_u + v e_v; normal n = e_u x e_v, towards the robot.
//   Cylinder: concave, seen from inside (a tunnel lining). The axis passes through c + R n,
//             parallel to e_v (arc along u) or to e_u (arc along v). The arc coordinate is arc
//             length from c, the other one the distance along the axis; the normal points at the
//             axis. Which chart coordinate runs along the arc is a choice so that u can be
//             "to the right" and v "up" for a vertical silo and a horizontal tunnel alike.
// (e_u, e_v, n) is right-handed at c: seen from the robot (against n), u runs right and v up.
#include <optional>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "robot/arm.hpp"

namespace sa {

using Vec2 = Eigen::Vector2d;

// An axis-aligned rectangle in the chart.
struct Rect {
  double u_min = 0, u_max = 0, v_min = 0, v_max = 0;
  bool contains(double u, double v) const { return u >= u_min && u <= u_max && v >= v_min && v <= v_max; }
  double area() const { return (u_max - u_min) * (v_max - v_min); }
};
inline Rect centred_rect(double half_u, double half_v) { return {-half_u, half_u, -half_v, half_v}; }

struct Wall {
  enum class Kind { Plane, Cylinder };
  enum class Arc { U, V };  // cylinder: the chart coordinate that runs along the circumference
  Kind kind = Kind::Plane;
  Vec3 c = Vec3::Zero();                                             // chart origin (u, v) = (0, 0), on the surface
  Vec3 e_u = Vec3::UnitX(), e_v = Vec3::UnitY(), n = Vec3::UnitZ();  // orthonormal frame at c
  double R = 0;                                                      // cylinder radius
  Arc arc = Arc::U;
  Rect extent;  // the physical wall; the thickness grid covers exactly this
  Rect target;  // the area to be sprayed, inside extent

  Vec3 axis_point() const { return c + R * n; }                // cylinder
  Vec3 axis_dir() const { return arc == Arc::U ? e_v : e_u; }  // cylinder
};

// Build and validate (InputError on a bad frame or rectangle). e_u and e_v must be orthonormal to
// 1e-6; they are then made exactly so, so that chart round trips hold to rounding.
Wall wall_plane(const Vec3& c, const Vec3& e_u, const Vec3& e_v, const Rect& extent, const Rect& target);
Wall wall_cylinder(const Vec3& c, const Vec3& e_u, const Vec3& e_v, double R, Wall::Arc arc, const Rect& extent,
                   const Rect& target);

// World point of a chart point.
Vec3 wall_point(const Wall& w, double u, double v);
// Chart point of the surface point nearest to p (plane: orthogonal projection; cylinder: radial).
Vec2 wall_chart(const Wall& w, const Vec3& p);
// Unit normal at a chart point, on the sprayed side (towards the robot / the axis).
Vec3 wall_normal(const Wall& w, double u, double v);

struct WallHit {
  Vec2 uv;
  double dist = 0;  // from the ray origin, m
};
// Where the ray o + lambda d (lambda > 0, d any length) meets the sprayed side of the surface,
// i.e. travelling against the normal; material cannot reach that side from behind. With
// within_extent, only hits on the physical wall count; without, the surface is unbounded.
std::optional<WallHit> wall_ray(const Wall& w, const Vec3& o, const Vec3& d, bool within_extent = true);

// Reads the wall from the scene's custom numeric, one of
//   wall_plane    = "cx cy cz  ux uy uz  vx vy vz  half_u half_v  target_half_u target_half_v"
//   wall_cylinder = "cx cy cz  ux uy uz  vx vy vz  R arc  half_u half_v  target_half_u target_half_v"
// c the wall centre on the surface, (u.., v..) the unit chart axes e_u, e_v at c, half_* the wall's
// and the target's half extents around c (m of surface length), arc 0 (u along the circumference)
// or 1 (v along it). Throws InputError naming the numeric and the expected format.
Wall wall_from_model(const mjModel* m);

}  // namespace sa

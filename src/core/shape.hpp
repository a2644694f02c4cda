#pragma once
// A convex solid the arm must keep clear of (an obstacle, a bin wall, an object, the table top):
// a box or an upright-in-its-frame cylinder, placed in the world. shape_distance is the exact
// signed distance from a point to its surface and the gradient of that distance, which the
// clearance terms turn into Jacobians through the point's own (core/sphere_model.hpp).
#include "robot/arm.hpp"

namespace sa {

struct Shape {
  enum class Kind { Box, Cylinder };
  Kind kind = Kind::Box;
  Vec3 c = Vec3::Zero();                        // centre (world)
  Mat3 R = Mat3::Identity();                    // orientation (world); a cylinder's axis is its local z
  Vec3 half = Vec3::Zero();                     // box: half extents; cylinder: (radius, radius, half height)
  double bound() const { return half.norm(); }  // radius of a sphere around it, m
};

// Signed distance from p to the surface of s (negative inside), m, and its gradient n (a unit
// vector, world): the direction from the nearest surface point to p. Exact for both kinds; where
// the nearest point is not unique (inside, on a medial plane) n is one of the one-sided gradients.
double shape_distance(const Shape& s, const Vec3& p, Vec3& n);
// The Hessian of that distance at p (world, 3x3): zero where the nearest feature is a face, the
// curvature of the distance to an edge, a corner or the cylinder's side elsewhere. One-sided where
// the gradient is.
Mat3 shape_distance_hessian(const Shape& s, const Vec3& p);

}  // namespace sa

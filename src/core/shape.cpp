#include "core/shape.hpp"

#include <cmath>

namespace sa {

namespace {

// Box in its own frame: the excess over each half extent; outside, the distance is the norm of
// the positive excesses; inside, the largest (least negative) one, through that face.
double box_local(const Vec3& q, const Vec3& h, Vec3& g) {
  const Vec3 e = q.cwiseAbs() - h;
  if ((e.array() > 0).any()) {
    const Vec3 out = e.cwiseMax(0.0);
    const double d = out.norm();
    for (int i = 0; i < 3; ++i) g[i] = std::copysign(out[i], q[i]) / d;
    return d;
  }
  int k = 0;
  e.maxCoeff(&k);
  g.setZero();
  g[k] = q[k] < 0 ? -1.0 : 1.0;
  return e[k];
}

// Cylinder about the local z axis: the radial and axial excesses play the box's part.
double cylinder_local(const Vec3& q, double radius, double half_h, Vec3& g) {
  const double rho = std::hypot(q.x(), q.y());
  // On the axis any radial direction is as near: take local x.
  const double ux = rho > 0 ? q.x() / rho : 1.0, uy = rho > 0 ? q.y() / rho : 0.0;
  const double sz = q.z() < 0 ? -1.0 : 1.0;
  const double er = rho - radius, ez = std::abs(q.z()) - half_h;
  if (er > 0 && ez > 0) {
    const double d = std::hypot(er, ez);
    g = Vec3(er * ux / d, er * uy / d, ez * sz / d);
    return d;
  }
  if (er > ez) {
    g = Vec3(ux, uy, 0);
    return er;
  }
  g = Vec3(0, 0, sz);
  return ez;
}

// d = |out|: over the clamped coordinates C, (I - g g^T) / d; a face (one in C) gives zero.
Mat3 box_local_hessian(const Vec3& q, const Vec3& h) {
  const Vec3 e = q.cwiseAbs() - h;
  Mat3 H = Mat3::Zero();
  if (!(e.array() > 0).any()) return H;  // inside: the distance through one face, linear
  const Vec3 out = e.cwiseMax(0.0);
  const double d = out.norm();
  Vec3 g;
  for (int i = 0; i < 3; ++i) g[i] = std::copysign(out[i], q[i]) / d;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (e[i] > 0 && e[j] > 0) H(i, j) = ((i == j) - g[i] * g[j]) / d;
  return H;
}

// rho = |q_xy|: d^2 rho = (P_xy - u u^T) / rho; corner ring d = hypot(er, ez) adds the ring's curvature.
Mat3 cylinder_local_hessian(const Vec3& q, double radius, double half_h) {
  const double rho = std::hypot(q.x(), q.y());
  const double er = rho - radius, ez = std::abs(q.z()) - half_h;
  Mat3 H = Mat3::Zero();
  if (rho <= 0 || (er <= ez && !(er > 0 && ez > 0))) return H;  // the axial face (or on the axis)
  const Vec3 u(q.x() / rho, q.y() / rho, 0);
  Mat3 rr = Mat3::Zero();  // d^2 rho
  rr.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() - u.head<2>() * u.head<2>().transpose();
  rr /= rho;
  if (er > 0 && ez > 0) {
    const double d = std::hypot(er, ez);
    const Vec3 ez_dir(0, 0, q.z() < 0 ? -1.0 : 1.0);
    const Vec3 g = (er * u + ez * ez_dir) / d;
    H = (u * u.transpose() + ez_dir * ez_dir.transpose() - g * g.transpose()) / d + (er / d) * rr;
  } else {
    H = rr;
  }
  return H;
}

}  // namespace

Mat3 shape_distance_hessian(const Shape& s, const Vec3& p) {
  const Vec3 q = s.R.transpose() * (p - s.c);
  const Mat3 H =
      s.kind == Shape::Kind::Box ? box_local_hessian(q, s.half) : cylinder_local_hessian(q, s.half.x(), s.half.z());
  return s.R * H * s.R.transpose();
}

double shape_distance(const Shape& s, const Vec3& p, Vec3& n) {
  const Vec3 q = s.R.transpose() * (p - s.c);
  Vec3 g;
  const double d = s.kind == Shape::Kind::Box ? box_local(q, s.half, g) : cylinder_local(q, s.half.x(), s.half.z(), g);
  n = s.R * g;
  return d;
}

}  // namespace sa

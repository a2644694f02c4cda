// Spray deposition and coverage: the wall charts, the cone model against its analytic footprint,
// mass conservation on the plane and the tunnel lining, the metrics on hand-built grids, and the
// coverage image.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "harness/experiments.hpp"

#include "robot/scene.hpp"
#include "spray/coverage_image.hpp"
#include "spray/coverage_metrics.hpp"
#include "spray/deposition.hpp"
#include "spray/wall.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

constexpr double kPsi = 0.35;  // task.psi default
const Vec3 kC(1.1, 0, 0.81), kEu(0, -1, 0), kEv(0, 0, 1);

// The planar wall of scenes/spray.xml and the tunnel lining of scenes/spray_curved.xml.
Wall plane_wall() { return wall_plane(kC, kEu, kEv, centred_rect(0.6, 0.5), centred_rect(0.3, 0.25)); }
Wall tunnel_wall(Wall::Arc arc = Wall::Arc::V) {
  return arc == Wall::Arc::V ? wall_cylinder(kC, kEu, kEv, 1.2, arc, centred_rect(0.6, 0.72), centred_rect(0.3, 0.24))
                             : wall_cylinder(kC, kEu, kEv, 1.2, arc, centred_rect(0.72, 0.6), centred_rect(0.24, 0.3));
}

// Nozzle at distance d from the surface point (u, v) along the normal, pointing at it.
struct Nozzle {
  Vec3 o, a;
};
Nozzle facing(const Wall& w, double u, double v, double d) {
  const Vec3 n = wall_normal(w, u, v);
  return {wall_point(w, u, v) + d * n, -n};
}
// The same aim point, the axis tilted by angle about the surface direction t.
Nozzle tilted(const Wall& w, double u, double v, double d, const Vec3& t, double angle) {
  const Vec3 a = Eigen::AngleAxisd(angle, t) * -wall_normal(w, u, v);
  return {wall_point(w, u, v) - d * a, a};
}

double grid_total(const SprayGrid& g) {
  double s = 0;
  for (double h : g.h) s += h * g.cell_area();
  return s;
}

// Bounding box (in cells) of the cells with material.
struct CellBox {
  int i0 = 1 << 30, i1 = -1, j0 = 1 << 30, j1 = -1;
};
CellBox sprayed_box(const SprayGrid& g) {
  CellBox b;
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i)
      if (g.h[g.index(i, j)] > 0) {
        b.i0 = std::min(b.i0, i), b.i1 = std::max(b.i1, i);
        b.j0 = std::min(b.j0, j), b.j1 = std::max(b.j1, j);
      }
  return b;
}

TEST(Deposition, RhoIsNormalisedOverTheCone) {
  const Deposition dep(plane_wall(), kPsi);
  // Independent of the constructor's Simpson rule: a fine midpoint rule.
  constexpr int kN = 100000;
  double sum = 0;
  for (int k = 0; k < kN; ++k) {
    const double g = (k + 0.5) * kPsi / kN;
    sum += dep.rho(g) * 2 * std::numbers::pi * std::sin(g) * kPsi / kN;
  }
  EXPECT_NEAR(sum, 1.0, 1e-8);
  EXPECT_EQ(dep.rho(kPsi * 1.0001), 0.0);
  EXPECT_NEAR(dep.rho(dep.sigma()) / dep.rho(0), std::exp(-0.5), 1e-12);
}

TEST(Deposition, MassIsConservedOnThePlane) {
  const Wall w = plane_wall();
  const DepositionParams p;
  for (double tilt : {0.0, 0.5}) {  // perpendicular; tilted 29 degrees about a diagonal
    Deposition dep(w, kPsi, p);
    constexpr int kCycles = 50;
    for (int k = 0; k < kCycles; ++k) {
      const double u = -0.1 + 0.2 * k / kCycles;
      const Nozzle z = tilted(w, u, 0.05, 0.25, (w.e_u + w.e_v).normalized(), tilt);
      dep.deposit(z.o, z.a, 0.02);
    }
    const double emitted = p.Q * kCycles * 0.02;
    EXPECT_NEAR(dep.emitted(), emitted, 1e-12 * emitted);
    EXPECT_NEAR(dep.on_grid(), emitted, 0.01 * emitted) << "tilt " << tilt;
    EXPECT_NEAR(grid_total(dep.grid()), dep.on_grid(), 1e-12 * emitted);
    EXPECT_NEAR(dep.lost(), 0.0, 0.01 * emitted);
  }
}

TEST(Deposition, StillNozzleGivesTheModelFootprint) {
  const Wall w = plane_wall();
  const DepositionParams p;
  Deposition dep(w, kPsi, p);
  const SprayGrid& g = dep.grid();
  const int ic = g.nu / 2, jc = g.nv / 2;  // aim at a cell centre, so the footprint is symmetric
  const Vec2 c = g.centre(ic, jc);
  const double d = 0.25, t = 1.0;
  const Nozzle z = facing(w, c.x(), c.y(), d);
  dep.deposit(z.o, z.a, t);

  // Centre: gamma = 0, normal incidence, so h = Q t rho(0) / d^2.
  EXPECT_NEAR(g.h[g.index(ic, jc)], p.Q * t * dep.rho(0) / (d * d), 1e-9 * g.h[g.index(ic, jc)]);
  // Off the axis at r: distance sqrt(d^2 + r^2), gamma = atan(r / d), cos(incidence) = d / dist.
  const double r = 10 * g.du, dist = std::hypot(d, r);
  EXPECT_NEAR(g.h[g.index(ic + 10, jc)], p.Q * t * dep.rho(std::atan(r / d)) * (d / dist) / (dist * dist),
              1e-9 * g.h[g.index(ic, jc)]);

  // The footprint ends at the cone's edge, d tan(psi): the last cell with material is the last
  // whose centre lies inside.
  int k = 0;
  while (g.h[g.index(ic + k + 1, jc)] > 0) ++k;
  const double radius = d * std::tan(kPsi);
  EXPECT_LE(k * g.du, radius);
  EXPECT_GT((k + 1) * g.du, radius);

  // Symmetric along u and v, and the same profile in both.
  for (int m = 1; m <= k + 1; ++m) {
    const double h = g.h[g.index(ic + m, jc)], tol = 1e-9 * g.h[g.index(ic, jc)];
    EXPECT_NEAR(g.h[g.index(ic - m, jc)], h, tol);
    EXPECT_NEAR(g.h[g.index(ic, jc + m)], h, tol);
    EXPECT_NEAR(g.h[g.index(ic, jc - m)], h, tol);
    EXPECT_LT(h, g.h[g.index(ic + m - 1, jc)]);  // falls off monotonically
  }
}

TEST(Deposition, StandoffWidensAndLowersTiltElongates) {
  const Wall w = plane_wall();
  const auto spray = [&](const Nozzle& z) {
    auto dep = std::make_unique<Deposition>(w, kPsi);
    dep->deposit(z.o, z.a, 1.0);
    return dep;
  };
  const Vec2 c = SprayGrid(w.extent, DepositionParams{}.cell).centre(120, 100);
  const auto near = spray(facing(w, c.x(), c.y(), 0.2));
  const auto far = spray(facing(w, c.x(), c.y(), 0.3));
  const auto at = [](const Deposition& dep) { return dep.grid().h[dep.grid().index(120, 100)]; };
  EXPECT_NEAR(at(*far) / at(*near), (0.2 * 0.2) / (0.3 * 0.3), 1e-9);  // centre ~ 1 / d^2
  const CellBox bn = sprayed_box(near->grid()), bf = sprayed_box(far->grid());
  EXPECT_GT(bf.i1 - bf.i0, bn.i1 - bn.i0 + 8);  // radius 0.3 tan(psi) vs 0.2 tan(psi): 18 vs 12 cells
  EXPECT_NEAR(far->on_grid(), near->on_grid(), 0.01 * near->on_grid());

  // Tilted 30 degrees about e_v: the footprint stretches along u. Its expected extent comes from
  // the cone's rim, intersected with the plane here directly.
  const double theta = 0.5236, d = 0.25;
  const Nozzle z = tilted(w, c.x(), c.y(), d, w.e_v, theta);
  const auto tilt = spray(z);
  const Vec3 p1 = w.e_v, p2 = z.a.cross(p1);
  double u_lo = 1e9, u_hi = -1e9, v_lo = 1e9, v_hi = -1e9;
  for (int k = 0; k < 10000; ++k) {
    const double phi = 2 * std::numbers::pi * k / 10000;
    const Vec3 dir = std::cos(kPsi) * z.a + std::sin(kPsi) * (std::cos(phi) * p1 + std::sin(phi) * p2);
    const Vec3 hit = z.o + (w.n.dot(w.c - z.o) / w.n.dot(dir)) * dir;
    u_lo = std::min(u_lo, (hit - w.c).dot(w.e_u)), u_hi = std::max(u_hi, (hit - w.c).dot(w.e_u));
    v_lo = std::min(v_lo, (hit - w.c).dot(w.e_v)), v_hi = std::max(v_hi, (hit - w.c).dot(w.e_v));
  }
  const SprayGrid& g = tilt->grid();
  const CellBox b = sprayed_box(g);
  const double width_u = (b.i1 - b.i0 + 1) * g.du, width_v = (b.j1 - b.j0 + 1) * g.dv;
  EXPECT_NEAR(width_u, u_hi - u_lo, 2 * g.du);
  EXPECT_NEAR(width_v, v_hi - v_lo, 2 * g.dv);
  EXPECT_GT(width_u / width_v, 1.1);
}

TEST(Wall, ChartsRoundTripAndNormalsAreRight) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.55, 0.55);
  for (const Wall& w : {plane_wall(), tunnel_wall(Wall::Arc::V), tunnel_wall(Wall::Arc::U)}) {
    for (int k = 0; k < 200; ++k) {
      const double u = U(rng), v = U(rng);
      const Vec3 p = wall_point(w, u, v);
      EXPECT_LT((wall_chart(w, p) - Vec2(u, v)).norm(), 1e-12);
      const Vec3 n = wall_normal(w, u, v);
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      // Off the surface along the normal projects back to the same chart point.
      EXPECT_LT((wall_chart(w, p + 0.1 * n) - Vec2(u, v)).norm(), 1e-12);
      // The chart is isometric and n is orthogonal to it.
      constexpr double e = 1e-6;
      const Vec3 tu = (wall_point(w, u + e, v) - wall_point(w, u - e, v)) / (2 * e);
      const Vec3 tv = (wall_point(w, u, v + e) - wall_point(w, u, v - e)) / (2 * e);
      EXPECT_NEAR(tu.norm(), 1.0, 1e-8);
      EXPECT_NEAR(tv.norm(), 1.0, 1e-8);
      EXPECT_NEAR(tu.dot(tv), 0.0, 1e-8);
      EXPECT_TRUE(tu.cross(tv).isApprox(n, 1e-8));  // right-handed: u right, v up seen from the robot
      if (w.kind == Wall::Kind::Cylinder) {
        const Vec3 q = p - w.axis_point();
        EXPECT_NEAR((q - q.dot(w.axis_dir()) * w.axis_dir()).norm(), 1.2, 1e-12);
        EXPECT_GT(n.dot(w.axis_point() - p), 0);  // concave: the normal points at the axis
      }
    }
  }
  // The tunnel lining of the scene: axis on x = -0.1, z = 0.81 along y; the arc runs up (v).
  const Wall t = tunnel_wall();
  EXPECT_TRUE(t.axis_point().isApprox(Vec3(-0.1, 0, 0.81), 1e-12));
  EXPECT_TRUE(
      wall_point(t, 0, 1.2 * 0.6).isApprox(Vec3(-0.1 + 1.2 * std::cos(0.6), 0, 0.81 + 1.2 * std::sin(0.6)), 1e-12));
  EXPECT_TRUE(wall_point(t, 0.3, 0).isApprox(Vec3(1.1, -0.3, 0.81), 1e-12));
}

TEST(Wall, RaysHitTheSprayedSideOnly) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  for (const Wall& w : {plane_wall(), tunnel_wall()}) {
    const Nozzle z = facing(w, 0.05, -0.02, 0.3);
    for (int k = 0; k < 100; ++k) {
      const double u = U(rng), v = U(rng);
      const Vec3 p = wall_point(w, u, v);
      const auto hit = wall_ray(w, z.o, 3.0 * (p - z.o));  // any length of direction
      ASSERT_TRUE(hit);
      EXPECT_LT((hit->uv - Vec2(u, v)).norm(), 1e-12);
      EXPECT_NEAR(hit->dist, (p - z.o).norm(), 1e-12);
    }
    EXPECT_FALSE(wall_ray(w, z.o, -z.a));  // away from the wall
    // Beyond the wall's edge: no hit on the wall, but one on the unbounded surface.
    const Vec3 off = wall_point(w, 0.7, 0.0) - z.o;
    EXPECT_FALSE(wall_ray(w, z.o, off));
    ASSERT_TRUE(wall_ray(w, z.o, off, false));
    EXPECT_NEAR(wall_ray(w, z.o, off, false)->uv.x(), 0.7, 1e-12);
    // From behind the wall, towards it: that is the back of the wall, not the sprayed side.
    const Vec3 behind = wall_point(w, 0, 0) - 0.2 * wall_normal(w, 0, 0);
    EXPECT_FALSE(wall_ray(w, behind, wall_normal(w, 0, 0)));
  }
}

TEST(Deposition, MassIsConservedOnTheTunnelLining) {
  const Wall w = tunnel_wall();
  const DepositionParams p;
  const std::vector<Nozzle> nozzles = {
      facing(w, 0.1, 0.2, 0.25),                 // at the standoff
      tilted(w, -0.05, -0.1, 0.25, w.e_u, 0.4),  // tilted along the arc
      {w.axis_point() + Vec3(0, 0.02, 0.05), (wall_point(w, 0, 0) - w.axis_point()).normalized()},  // from the axis
  };
  for (const Nozzle& z : nozzles) {
    Deposition dep(w, kPsi, p);
    for (int k = 0; k < 20; ++k) dep.deposit(z.o + Vec3(0, 0.002 * k, 0), z.a, 0.02);
    EXPECT_NEAR(dep.on_grid(), dep.emitted(), 0.01 * dep.emitted()) << "nozzle at " << z.o.transpose();
    EXPECT_NEAR(dep.emitted(), p.Q * 20 * 0.02, 1e-15);
  }
}

TEST(Deposition, MaterialOffTheWallIsLost) {
  const Wall w = plane_wall();
  Deposition dep(w, kPsi);
  const Nozzle z = facing(w, 0.6, 0.0, 0.25);  // aimed at the wall's edge: half the cone misses
  dep.deposit(z.o, z.a, 1.0);
  EXPECT_NEAR(dep.lost() / dep.emitted(), 0.5, 0.02);
  Deposition away(w, kPsi);
  away.deposit(z.o, -z.a, 1.0);  // pointing away from the wall
  EXPECT_EQ(away.on_grid(), 0.0);
  EXPECT_EQ(away.lost(), away.emitted());
}

TEST(Deposition, PassesCountRunsOfCycles) {
  const Wall w = plane_wall();
  Deposition dep(w, kPsi);
  const SprayGrid& g = dep.grid();
  const int k = g.index(g.nu / 2, g.nv / 2);
  const Vec2 c = g.centre(g.nu / 2, g.nv / 2);
  const Nozzle on = facing(w, c.x(), c.y(), 0.25), off = facing(w, c.x() + 0.4, c.y(), 0.25);
  for (int i = 0; i < 5; ++i) dep.deposit(on.o, on.a, 0.02);
  EXPECT_EQ(g.passes[k], 1);
  dep.deposit(off.o, off.a, 0.02);  // elsewhere for one cycle
  for (int i = 0; i < 3; ++i) dep.deposit(on.o, on.a, 0.02);
  EXPECT_EQ(g.passes[k], 2);
  dep.deposit(on.o, on.a, 0.0);  // spray off for a cycle: ends the pass too
  dep.deposit(on.o, on.a, 0.02);
  EXPECT_EQ(g.passes[k], 3);
}

// A 20 x 20 grid of 1 cm cells with a 10 x 10 target in the middle.
struct HandGrid {
  SprayGrid g{centred_rect(0.1, 0.1), 0.01};
  Rect target = centred_rect(0.05, 0.05);
  template <class F>
  void fill(F&& f) {
    for (int j = 0; j < g.nv; ++j)
      for (int i = 0; i < g.nu; ++i) {
        const Vec2 uv = g.centre(i, j);
        f(target.contains(uv.x(), uv.y()), uv, g.h[g.index(i, j)], g.passes[g.index(i, j)]);
      }
  }
};

TEST(CoverageMetrics, UniformAndHalfCoveredGrids) {
  constexpr double kH = 0.002, kArea = 0.01;  // target area 0.1 m x 0.1 m
  HandGrid u;
  u.fill([](bool in, const Vec2&, double& h, int& n) { h = in ? kH : 0.0, n = in ? 1 : 0; });
  CoverageMetrics m = coverage_metrics(u.g, u.target, kH * kArea);
  EXPECT_EQ(m.target_cells, 100);
  EXPECT_NEAR(m.h_star, kH, 1e-15);
  EXPECT_DOUBLE_EQ(m.coverage, 1.0);
  EXPECT_NEAR(m.cv, 0.0, 1e-12);
  EXPECT_NEAR(m.overspray, 0.0, 1e-12);
  EXPECT_EQ(m.sprayed_cells, 100);
  EXPECT_DOUBLE_EQ(m.overlap_passes, 0.0);
  m = coverage_metrics(u.g, u.target, kH * kArea, {0.5, 1.5 * kH});  // h* above the layer
  EXPECT_DOUBLE_EQ(m.overlap_thickness, 0.0);
  m = coverage_metrics(u.g, u.target, kH * kArea, {0.5, 0.5 * kH});  // h* below it: all overlap
  EXPECT_DOUBLE_EQ(m.overlap_thickness, 1.0);

  // Left half of the target sprayed twice as thick, in two passes; the right half bare.
  HandGrid half;
  half.fill([](bool in, const Vec2& uv, double& h, int& n) { h = in && uv.x() < 0 ? 2 * kH : 0.0, n = h > 0 ? 2 : 0; });
  m = coverage_metrics(half.g, half.target, kH * kArea);
  EXPECT_DOUBLE_EQ(m.coverage, 0.5);
  EXPECT_NEAR(m.cv, 1.0, 1e-12);  // values 0 and 2h equally often: std = mean
  EXPECT_DOUBLE_EQ(m.overlap_thickness, 1.0);
  EXPECT_DOUBLE_EQ(m.overlap_passes, 1.0);
  EXPECT_NEAR(m.overspray, 0.0, 1e-12);

  // A quarter of the material outside the target, and a quarter lost: overspray 0.5.
  HandGrid spill;
  spill.fill([](bool in, const Vec2& uv, double& h, int& n) {
    h = in ? kH : (uv.x() > 0.05 && uv.y() > 0.05 ? 2 * kH : 0.0), n = h > 0;
  });
  // On the target kH A_T; outside, 25 cells of 1 cm^2 at 2 kH: 0.5 kH A_T; emitted 2 kH A_T.
  m = coverage_metrics(spill.g, spill.target, 2 * kH * kArea, {0.45, 0});
  EXPECT_NEAR(m.in_target / m.emitted, 0.5, 1e-12);
  EXPECT_NEAR(m.lost / m.emitted, 0.25, 1e-12);
  EXPECT_NEAR(m.overspray, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(m.coverage, 1.0);  // h* = 2 kH: kH covers at threshold 0.45, not at 0.6
  m = coverage_metrics(spill.g, spill.target, 2 * kH * kArea, {0.6, 0});
  EXPECT_DOUBLE_EQ(m.coverage, 0.0);

  // Nothing sprayed: undefined shares are NaN and null in the JSON.
  HandGrid none;
  m = coverage_metrics(none.g, none.target, 0.0);
  EXPECT_DOUBLE_EQ(m.coverage, 0.0);
  EXPECT_TRUE(std::isnan(m.overspray));
  const nlohmann::json j = to_json(m);
  EXPECT_TRUE(j["overspray"].is_null());
  EXPECT_TRUE(j["thickness_cv"].is_null());
  EXPECT_EQ(j["target_cells"], 100);
  EXPECT_EQ(to_json(coverage_metrics(u.g, u.target, kH * kArea))["coverage"], 1.0);
}

TEST(CoverageImage, ShowsMaterialTargetAndPolylines) {
  const Wall w = plane_wall();
  Deposition dep(w, kPsi);
  const Nozzle z = facing(w, -0.2, 0.0, 0.25);
  dep.deposit(z.o, z.a, 1.0);
  const SprayGrid& g = dep.grid();
  const std::vector<Vec2> input = {{0.05, 0.3}, {0.45, 0.3}}, sprayed = {{0.05, -0.3}, {0.45, -0.3}};
  const CoverageImageOptions opt{3, 0};
  const Image img = coverage_image(g, w.target, input, sprayed, opt);

  // The map is nu x nv cells of 3 px, inside the image.
  const Vec2 tl = coverage_pixel(g, opt, g.u0, g.v0 + g.nv * g.dv);
  const Vec2 br = coverage_pixel(g, opt, g.u0 + g.nu * g.du, g.v0);
  EXPECT_EQ(br - tl, Vec2(g.nu * 3, g.nv * 3));
  EXPECT_GT(tl.minCoeff(), 0);
  EXPECT_LT(br.x(), img.width);
  EXPECT_LT(br.y(), img.height);
  ASSERT_EQ(img.rgb.size(), static_cast<size_t>(img.width) * img.height * 3);

  const auto pixel = [&](double u, double v) {
    const Vec2 p = coverage_pixel(g, opt, u, v);
    const std::uint8_t* q = &img.rgb[(static_cast<size_t>(p.y()) * img.width + static_cast<size_t>(p.x())) * 3];
    return Eigen::Vector3i(q[0], q[1], q[2]);
  };
  EXPECT_LT(pixel(0.5, -0.45).maxCoeff(), 10);                          // bare wall: black
  EXPECT_GT(pixel(-0.2, 0.0).head<2>().minCoeff(), 200);                // the peak: pale yellow
  EXPECT_EQ(pixel(0.25, -0.3), Eigen::Vector3i(86, 180, 233));          // sprayed: sky blue
  EXPECT_LT(pixel(0.25, 0.3 + 0.02).maxCoeff(), 10);                    // lines are thin
  EXPECT_EQ(pixel(0.0, w.target.v_max), Eigen::Vector3i(0, 158, 115));  // target outline: bluish green
  // The input: black and white dashes of 8 px, so about as many of each along it.
  int white = 0, black = 0;
  for (double u = 0.06; u < 0.44; u += g.du / 3) {
    const Eigen::Vector3i c = pixel(u, 0.3);
    white += c == Eigen::Vector3i(255, 255, 255);
    black += c == Eigen::Vector3i(0, 0, 0);
  }
  EXPECT_GT(white, 30);
  EXPECT_GT(black, 30);
  EXPECT_LT(std::abs(white - black), 20);

  // The scale bar below the map: the longest black run of a row there, 20 cm (the map is 1.2 m
  // wide: 1, 2 or 5 x 10^k m, at most a fifth of it) at 3 px a cell.
  int longest = 0;
  for (int y = static_cast<int>(br.y()); y < img.height; ++y)
    for (int x = 0, run = 0; x < img.width; ++x) {
      const std::uint8_t* q = &img.rgb[(static_cast<size_t>(y) * img.width + x) * 3];
      run = q[0] + q[1] + q[2] == 0 ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  ASSERT_NEAR(g.nu * g.du, 1.2, 1e-9);
  EXPECT_NEAR(longest, 0.2 / g.du * 3, 0.5);
  // v up: the top image row holds the highest v.
  EXPECT_LT(coverage_pixel(g, opt, 0, 0.4).y(), coverage_pixel(g, opt, 0, -0.4).y());

  const auto path = std::filesystem::temp_directory_path() / "sa_coverage_test.png";
  png_write(path.string(), img);
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
}

TEST(Deposition, ParamsFromConfig) {
  Config c;
  c.set("deposition.cell=0.01");
  c.set("coverage.threshold=0.8");
  const Settings s = experiment_settings("spray", c);
  DepositionParams d;
  CoverageParams cv;
  s.read([&](KeyVisitor& v) {
    deposition_keys(v, d);
    coverage_keys(v, cv);
  });
  EXPECT_DOUBLE_EQ(d.cell, 0.01);
  EXPECT_DOUBLE_EQ(d.sigma_ratio, 0.5);
  EXPECT_DOUBLE_EQ(cv.threshold, 0.8);
  // Ranges that keep the thickness sums finite (issue 16: 1e300 and 1e-300 gave NaN metrics).
  for (const char* bad :
       {"deposition.flow=-1", "deposition.flow=1e300", "deposition.sigma_ratio=1e-300", "coverage.threshold=1.5"}) {
    Config b;
    b.set(bad);
    EXPECT_THROW(experiment_settings("spray", b), InputError) << bad;
  }
}

TEST(Wall, FromModelNumerics) {
  const auto model = [](const std::string& custom) {
    const auto path = std::filesystem::temp_directory_path() / "sa_wall_model.xml";
    std::ofstream(path) << "<mujoco><custom>" << custom << "</custom><worldbody/></mujoco>";
    return scene_load(path.string());
  };
  const auto error_of = [&](const std::string& custom) -> std::string {
    try {
      wall_from_model(model(custom).get());
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  const Wall p = wall_from_model(
      model(R"(<numeric name="wall_plane" data="1.1 0 0.81  0 -1 0  0 0 1  0.6 0.5  0.3 0.25"/>)").get());
  EXPECT_EQ(p.kind, Wall::Kind::Plane);
  EXPECT_TRUE(p.n.isApprox(Vec3(-1, 0, 0)));
  EXPECT_DOUBLE_EQ(p.extent.v_max, 0.5);
  EXPECT_DOUBLE_EQ(p.target.u_min, -0.3);
  const Wall c = wall_from_model(
      model(R"(<numeric name="wall_cylinder" data="1.1 0 0.81  0 -1 0  0 0 1  1.2 1  0.6 0.72  0.3 0.24"/>)").get());
  EXPECT_EQ(c.kind, Wall::Kind::Cylinder);
  EXPECT_EQ(c.arc, Wall::Arc::V);
  EXPECT_TRUE(c.axis_point().isApprox(Vec3(-0.1, 0, 0.81)));

  EXPECT_NE(error_of("").find("wall_plane"), std::string::npos);
  EXPECT_NE(error_of(R"(<numeric name="wall_plane" data="1 2 3"/>)").find("3 values, expected 13"), std::string::npos);
  EXPECT_NE(error_of(R"(<numeric name="wall_plane" data="1.1 0 0.81  0 -1 0  0 1 0  0.6 0.5  0.3 0.25"/>)")
                .find("orthogonal"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"(<numeric name="wall_plane" data="1.1 0 0.81  0 -1 0  0 0 1  0.6 0.5  0.7 0.25"/>)").find("inside"),
      std::string::npos);
  EXPECT_NE(error_of(R"(<numeric name="wall_cylinder" data="1.1 0 0.81  0 -1 0  0 0 1  1.2 2  0.6 0.72  0.3 0.24"/>)")
                .find("arc must be 0 or 1"),
            std::string::npos);
}

}  // namespace
}  // namespace sa

#include "spray/deposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "util/error.hpp"

namespace sa {

SprayGrid::SprayGrid(const Rect& r, double cell) {
  const double cells_u = std::max(1.0, std::round((r.u_max - r.u_min) / cell));
  const double cells_v = std::max(1.0, std::round((r.v_max - r.v_min) / cell));
  if (!(cell > 0) || cells_u * cells_v > 1e7)
    throw InputError("key 'deposition.cell': " + value_text(cell) + " m gives " +
                     std::to_string(static_cast<long long>(cells_u * cells_v)) + " cells on the wall (" +
                     value_text(r.u_max - r.u_min) + " m by " + value_text(r.v_max - r.v_min) +
                     " m): expected at most 10^7 cells");
  nu = static_cast<int>(cells_u);
  nv = static_cast<int>(cells_v);
  u0 = r.u_min;
  v0 = r.v_min;
  du = (r.u_max - r.u_min) / nu;
  dv = (r.v_max - r.v_min) / nv;
  h.assign(static_cast<size_t>(nu) * nv, 0.0);
  passes.assign(h.size(), 0);
}

std::string thickness_csv(const SprayGrid& g, const Rect& target) {
  std::string out;
  out.reserve(static_cast<std::size_t>(g.nu) * g.nv * 8 + 256);
  char buf[128];
  std::snprintf(buf, sizeof buf, "# grid nu=%d nv=%d u0=%.9g v0=%.9g du=%.9g dv=%.9g\n", g.nu, g.nv, g.u0, g.v0, g.du,
                g.dv);
  out += buf;
  std::snprintf(buf, sizeof buf, "# target u_min=%.9g u_max=%.9g v_min=%.9g v_max=%.9g\n", target.u_min, target.u_max,
                target.v_min, target.v_max);
  out += buf;
  out += "# thickness h in mm per cell: row j (v from v0 up), column i (u from u0)\n";
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      std::snprintf(buf, sizeof buf, "%.4f%c", g.h[g.index(i, j)] * 1e3, i + 1 < g.nu ? ',' : '\n');
      out += buf;
    }
  return out;
}

void deposition_keys(KeyVisitor& v, DepositionParams& p) {
  v.number(p.cell, {"deposition.cell", "m", "edge of the thickness grid's cells"}, Range{1e-4, 0.1});
  // Bounded so that thickness sums stay finite: 1 m^3/s is far beyond any shotcrete pump.
  v.number(p.Q, {"deposition.flow", "m^3/s", "volume flow Q of material that stays on the wall"}, Range{1e-9, 1});
  v.number(p.sigma_ratio, {"deposition.sigma_ratio", "1", "width of the cone's Gaussian angular density, over psi"},
           Range{0.05, 10});
}

Deposition::Deposition(const Wall& wall, double psi, const DepositionParams& p)
    : wall_(wall),
      psi_(psi),
      sigma_(p.sigma_ratio * psi),
      Q_(p.Q),
      cos_psi_(std::cos(psi)),
      grid_(wall.extent, p.cell) {
  if (!(psi > 0 && psi < std::numbers::pi / 2))
    throw InputError("deposition: cone half-angle psi = " + std::to_string(psi) + " must be in (0, pi/2)");
  if (!(sigma_ > 0) || !(Q_ > 0)) throw InputError("deposition: sigma_ratio and flow must be positive");

  // K = 1 / int_0^psi exp(-g^2 / (2 sigma^2)) 2 pi sin(g) dg, by composite Simpson: the integrand
  // is smooth, so 2000 intervals leave an error far below 1e-10.
  constexpr int kN = 2000;
  const auto f = [this](double g) {
    return std::exp(-g * g / (2 * sigma_ * sigma_)) * 2 * std::numbers::pi * std::sin(g);
  };
  const double step = psi_ / kN;
  double sum = f(0) + f(psi_);
  for (int k = 1; k < kN; ++k) sum += (k % 2 ? 4 : 2) * f(k * step);
  K_ = 1.0 / (sum * step / 3);

  p_.resize(grid_.h.size());
  n_.resize(grid_.h.size());
  for (int j = 0; j < grid_.nv; ++j)
    for (int i = 0; i < grid_.nu; ++i) {
      const Vec2 uv = grid_.centre(i, j);
      p_[grid_.index(i, j)] = wall_point(wall_, uv.x(), uv.y());
      n_[grid_.index(i, j)] = wall_normal(wall_, uv.x(), uv.y());
    }
  last_.assign(grid_.h.size(), -2);
  for (int k = 0; k < kRing; ++k) {
    ring_cos_[k] = std::cos(2 * std::numbers::pi * k / kRing);
    ring_sin_[k] = std::sin(2 * std::numbers::pi * k / kRing);
  }
}

double Deposition::rho(double gamma) const {
  return gamma <= psi_ ? K_ * std::exp(-gamma * gamma / (2 * sigma_ * sigma_)) : 0.0;
}

void Deposition::deposit(const Vec3& o, const Vec3& a_in, double dt) {
  ++cycle_;
  if (!(dt > 0)) return;
  emitted_ += Q_ * dt;
  const Vec3 a = a_in.normalized();
  deposit_cells(o, a, dt, footprint_cells(o, a));
}

Deposition::Cells Deposition::footprint_cells(const Vec3& o, const Vec3& a) const {
  // Where rays along the cone's rim meet the unbounded surface. The rim's image encloses the
  // footprint and stays within one chord of the samples between them, hence the pad. A rim ray
  // that misses means the footprint is unbounded: the whole grid.
  const Cells all{0, grid_.nu - 1, 0, grid_.nv - 1};
  const Vec3 p1 = a.cross(std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).normalized();
  const Vec3 p2 = a.cross(p1);
  const double sin_psi = std::sin(psi_);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double u_lo = kInf, u_hi = -kInf, v_lo = kInf, v_hi = -kInf, chord = 0;
  Vec2 first(0, 0), prev(0, 0);
  for (int k = 0; k < kRing; ++k) {
    const Vec3 dir = cos_psi_ * a + sin_psi * (ring_cos_[k] * p1 + ring_sin_[k] * p2);
    const auto hit = wall_ray(wall_, o, dir, false);
    if (!hit) return all;
    const Vec2 uv = hit->uv;
    u_lo = std::min(u_lo, uv.x()), u_hi = std::max(u_hi, uv.x());
    v_lo = std::min(v_lo, uv.y()), v_hi = std::max(v_hi, uv.y());
    if (k == 0) first = uv;
    else chord = std::max(chord, (uv - prev).norm());
    prev = uv;
  }
  const double pad = std::max(chord, (first - prev).norm()) + std::max(grid_.du, grid_.dv);
  // Clamped in double first: an off-grid footprint may lie arbitrarily far away.
  const auto cell = [](double x, double x0, double dx, int n) {
    return static_cast<int>(std::floor(std::clamp((x - x0) / dx, -1.0, static_cast<double>(n))));
  };
  return {std::max(0, cell(u_lo - pad, grid_.u0, grid_.du, grid_.nu)),
          std::min(all.i1, cell(u_hi + pad, grid_.u0, grid_.du, grid_.nu)),
          std::max(0, cell(v_lo - pad, grid_.v0, grid_.dv, grid_.nv)),
          std::min(all.j1, cell(v_hi + pad, grid_.v0, grid_.dv, grid_.nv))};
}

void Deposition::deposit_cells(const Vec3& o, const Vec3& a, double dt, const Cells& c) {
  const double cos2_psi = cos_psi_ * cos_psi_, area = grid_.cell_area();
  for (int j = c.j0; j <= c.j1; ++j)
    for (int i = c.i0; i <= c.i1; ++i) {
      const int k = grid_.index(i, j);
      const Vec3 w = p_[k] - o;
      const double aw = a.dot(w), d2 = w.squaredNorm();
      if (aw <= 0 || aw * aw < cos2_psi * d2) continue;  // outside the cone
      const double nw = -n_[k].dot(w);
      if (nw <= 0) continue;  // the cell faces away from the nozzle
      const double d = std::sqrt(d2);
      const double gamma = std::atan2(a.cross(w).norm(), aw);  // accurate near the axis, unlike acos
      const double dh = Q_ * dt * rho(gamma) * (nw / d) / d2;
      if (!(dh > 0)) continue;
      grid_.h[k] += dh;
      on_grid_ += dh * area;
      if (last_[k] != cycle_ - 1) ++grid_.passes[k];  // not sprayed in the previous cycle: a new pass
      last_[k] = cycle_;
    }
}

}  // namespace sa

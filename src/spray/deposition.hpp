#pragma once
// Material deposition on the wall chart, with a spray-cone model from the spray-painting
// literature. The nozzle at o with unit axis a emits a volume flow Q (m^3/s of material that stays
// on the wall) into a cone of half-angle psi, with angular density (per steradian)
//   rho(gamma) = K exp(-gamma^2 / (2 sigma_gamma^2))  for gamma <= psi, else 0,
// gamma the angle from the axis and K set so that the integral over the cone is 1:
//   int_0^psi rho(gamma) 2 pi sin(gamma) dgamma = 1   (1-D quadrature, once).
// A cell of area A at distance d, seen under incidence angle i, subtends dOmega = A cos(i) / d^2,
// so per cycle of length dt it receives the volume Q dt rho(gamma) A cos(i) / d^2, i.e. its
// thickness grows by Q dt rho(gamma) cos(i) / d^2 (midpoint rule: evaluated at the cell centre).
// Standoff and tilt thus shape the footprint. The grid total is not renormalised: that it matches
// Q t is a check of the discretisation. Material that misses the grid is "lost".
#include <array>
#include <vector>

#include "spray/wall.hpp"
#include "util/keys.hpp"

namespace sa {

// Thickness per chart cell over a rectangle. Cell (i, j) covers u in [u0 + i du, u0 + (i+1) du) and
// v in [v0 + j dv, ...); storage is row-major by v: index j nu + i.
struct SprayGrid {
  int nu = 0, nv = 0;
  double u0 = 0, v0 = 0, du = 0, dv = 0;
  std::vector<double> h;    // thickness, m
  std::vector<int> passes;  // distinct passes that deposited on the cell (runs of consecutive cycles)

  SprayGrid() = default;
  // Cells as close to cell x cell as tile the rectangle exactly. Throws InputError beyond 10^7 cells.
  SprayGrid(const Rect& r, double cell);
  int index(int i, int j) const { return j * nu + i; }
  Vec2 centre(int i, int j) const { return {u0 + (i + 0.5) * du, v0 + (j + 0.5) * dv}; }
  double cell_area() const { return du * dv; }
};

struct DepositionParams {
  double cell = 0.005;       // grid cell edge, m
  double Q = 1e-4;           // volume flow, m^3/s
  double sigma_ratio = 0.5;  // sigma_gamma / psi
};
// deposition.cell, deposition.flow, deposition.sigma_ratio.
void deposition_keys(KeyVisitor& v, DepositionParams& p);

// The grid as thickness.csv (docs/fields.md): '#' lines with the grid's and the target's geometry,
// then one row per v cell from v0 up, one column per u cell, thickness in mm to 0.1 um. What the
// difference maps of Fig. 6 are made from (record.thickness).
std::string thickness_csv(const SprayGrid& g, const Rect& target);

class Deposition {
 public:
  Deposition(const Wall& wall, double psi, const DepositionParams& p = {});

  // One control cycle of length dt with the nozzle at o, axis a (normalised here). dt = 0 for a
  // cycle with the spray off: nothing lands, but the cycle counts, so it ends passes. No allocation.
  void deposit(const Vec3& o, const Vec3& a, double dt);

  double rho(double gamma) const;  // sr^-1
  double psi() const { return psi_; }
  double sigma() const { return sigma_; }
  const Wall& wall() const { return wall_; }
  const SprayGrid& grid() const { return grid_; }
  double emitted() const { return emitted_; }  // Q times the total time, m^3
  double on_grid() const { return on_grid_; }  // sum of h A over the grid, m^3
  // Missed the wall or landed off the grid, plus the discretisation error (may be slightly < 0).
  double lost() const { return emitted_ - on_grid_; }

 private:
  static constexpr int kRing = 64;  // rays along the cone's rim that bound the footprint
  struct Cells {
    int i0, i1, j0, j1;  // inclusive; empty when i0 > i1 or j0 > j1
  };
  Cells footprint_cells(const Vec3& o, const Vec3& a) const;
  void deposit_cells(const Vec3& o, const Vec3& a, double dt, const Cells& c);

  Wall wall_;
  double psi_, sigma_, Q_, K_ = 0, cos_psi_;
  SprayGrid grid_;
  std::vector<Vec3> p_, n_;  // cell centres and normals (world), fixed
  std::vector<int> last_;    // last cycle in which each cell received material
  std::array<double, kRing> ring_cos_{}, ring_sin_{};
  int cycle_ = 0;
  double emitted_ = 0, on_grid_ = 0;
};

}  // namespace sa

#pragma once
// The regime in which each mechanism of the spraying job acts, worked out from the planned raster.
//
// A raster of passes s apart (row spacing), the input advancing a per cycle and e_t logged D
// cycles late (history.delay), puts the newest logged point L = D a behind the aim on a straight
// pass. A mechanism that looks a distance rho around the aim therefore sees the previous pass
// only for rho > s, and its own trail only for rho > L (at a square corner of the raster from
// rho > L / sqrt(2)). The window in which it acts on the previous pass and not on its own trail
// is s < rho < L (default job: s 7.17 cm, a 8.8 mm, L 8.8 cm).
//
// The rule for the defaults (spray_acting_defaults; docs/spraying.md "The acting regime"):
//   r      = s + min((L - s) / 4, m / (rows - 1))   AvoidLookAtSphere's radius. The constraint
//            pushes each pass r - s away from the previous one, and the pushes add up over the
//            passes, so the push is a quarter of the window, and at most what keeps the last pass
//            within the raster's margin m of the target. The rest of the window is the margin on
//            the own trail: the aim must keep moving faster than r / D a cycle, or its own newest
//            logged point catches it and no joint state within one cycle's motion is feasible
//            (measured on the default job: r 8.5 cm, at 96 % of L, fails 22-24 solves that way;
//            7.5 cm none).
//   cutoff = min(L, 2 s)                            the kernel's support: it reaches the previous
//            pass, not its own trail on a straight pass, nor the pass before the previous one.
//   sigma  = cutoff / 3                             the project's 3-sigma truncation.
//   beta_0 (kernel only) such that a straight previous pass at distance r pushes the aim by the
//            constraint's r - s: -(alpha_H / alpha_A) (r - s) / F(r), F(d) = sum over the pass's
//            points (every a) of w(rho) d, w the kernel. So both local mechanisms are set to the
//            same intended effect; the trade-off sweep (bench/spray_tradeoff.toml) compares them
//            at equal measured effect.
// Without a window (one pass, or L <= s) no default can act on a previous pass without acting on
// its own trail: the defaults then stay clear of the own trail (r = 3 L / 4, cutoff L; with no
// logging delay 3 cm and 6 cm, the former defaults) and the run warns. Constant beta keeps the
// paper's tuning (beta_0 = -1e-4): it acts on every point, wherever they are.
//
// spray_acting_check then walks the planned raster (the input, noise included, as if the aim
// followed it exactly) and counts the cycles on which each mechanism has something to act on.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/modulation.hpp"
#include "spray/raster_operator.hpp"
#include "spray/wall.hpp"

namespace sa {

struct ActingDefaults {
  double row_spacing = 0, advance = 0, lag = 0;  // s, a, L = D a, m
  bool window = false;                           // s < L: a radius can act on the previous pass alone
  double avoid_radius = 0, cutoff = 0, sigma = 0;
};
ActingDefaults spray_acting_defaults(const RasterGeometry& g, int delay);

// The constant beta_0 of the paper's tuning (docs/spraying.md "The acting regime"): the spray default for
// modulation.beta = constant.
inline constexpr double kConstantBeta0 = -1e-4;

// The push from a straight pass of points every `advance` at distance d from the aim, per unit
// beta_0 alpha_A: F(d) of the rule above (m), for the kernel of `mod` (sigma, cutoff).
double kernel_pass_push(const Modulation& mod, double advance, double d);
// The kernel's beta_0 of the rule, or 0 if the kernel cannot reach a pass at d.avoid_radius.
double kernel_default_beta_0(const ActingDefaults& d, const Modulation& mod);

struct ActingCheck {
  int cycles = 0;                  // planned spraying cycles
  double nearest_min = 0;          // m, over the cycles with a logged point (infinity without)
  double constraint_fraction = 0;  // of cycles with a logged point within r
  double own_trail_fraction = 0;   // of cycles whose newest logged point is within r
  double kernel_fraction = 0;      // of cycles with a non-zero kernel weight
};
// Distances are between world points on the wall (wall_point of the chart input): for a nozzle
// held along the normal they are the axis distances of AvoidLookAtSphere on the plane and to
// within the sagitta on the curved wall.
ActingCheck spray_acting_check(const Wall& w, const std::vector<Vec2>& input, int delay, double r,
                               const Modulation& mod);

// metrics.json's "acting" object, and the warnings for a mechanism of the mode that can never act
// on the planned raster (one line each, without a prefix). uses(key): whether the mode's arbiter
// reads the key (ArbiterDef::uses): task.avoid_radius for constraint rows, modulation.beta_0 for
// g_A, so a new arbiter that uses either mechanism gets its warnings.
nlohmann::json acting_json(const ActingDefaults& d, const ActingCheck& c, double r, const Modulation& mod);
std::vector<std::string> acting_warnings(const std::function<bool(const std::string&)>& uses, const ActingDefaults& d,
                                         const ActingCheck& c, double r, const Modulation& mod);

}  // namespace sa

#include "episode/posture.hpp"

namespace sa {

void posture_keys(KeyVisitor& v, PostureParams& p) {
  v.number(p.rho_nominal, {"task.rho.nominal", "1", "weight of Nominal (eq. 12), 0 = off"}, kNonNegative);
  v.number(p.rho_smooth, {"task.rho.smooth", "1", "weight of MotionSmooth (eq. 13), 0 = off"}, kNonNegative);
  v.numbers(p.omega,
            {"task.omega", "1", "MotionSmooth's weights omega_1..3 of velocity, acceleration, jerk (per cycle)"},
            kNonNegative, 3);
  v.numbers(p.nominal, {"task.nominal", "rad", "nominal posture x_n of Nominal"}, kAnyNumber, kArmDof,
            "the scene's home keyframe");
}

void Posture::add_to(Problem& problem, const PostureParams& p) {
  nominal.x_n = Eigen::Map<const Vec7>(p.nominal.value().data());
  smooth.omega = {p.omega[0], p.omega[1], p.omega[2]};
  problem.add_cost(nominal, p.rho_nominal);
  problem.add_cost(smooth, p.rho_smooth);
}

}  // namespace sa

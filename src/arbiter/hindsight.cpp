// Hindsight optimisation (Javdani, Srinivasa & Bagnell, "Shared autonomy via hindsight
// optimization", RSS 2015; Javdani et al., IJRR 37(7), 2018; their public implementation
// personalrobotics/ada_assistance_policy, AssistancePolicy.get_assisted_action): the assisted
// command is the user's plus every candidate goal's policy weighted by the goal's probability,
//   u_t = u_H + sum_g p(g) u_A,g / sum_g p(g),
// u_A,g minus the gradient of goal g's Q-value at the state after the user's action (the task's:
// grasp/cost_to_go.hpp, the distribution from grasp/goal_predictor.hpp). Position: both are
// displacements this cycle, target = h_t + sum_g p(g) step_g, u_t = alpha_H (target - phi_t).
// Orientation (hindsight.orientation): the user commands none (a gamepad), so
//   goal (default): the predicted goal's grasp orientation g_t (eq. 8), as blending and modulation
//     have it. Measured: with Javdani's rotation policy (at most 0.07 x 0.21 / 0.05 = 0.29 rad/s
//     far from the goal, less within pi/12) the gripper is still turning when the operator comes
//     down, and it lands with the fingers on a box's top (expert, seed 2: 28 s in descent over
//     green_1, 21 table contacts, the trial 59 s against direct control's 34 s).
//   policy: the paper's, the current orientation turned by sum_g p(g) omega_g for one cycle.
// Without candidate goals this cycle (an object held), u_t is the operator's and the orientation
// the task's policy's (the grasp kept). A task without discrete goals
// (spraying) is refused (episode/episode.cpp).
#include <Eigen/Geometry>

#include "arbiter/arbiter.hpp"

namespace sa {

namespace {

struct HindsightParams {
  std::string orientation = "goal";
};

void hindsight_keys(KeyVisitor& v, HindsightParams& p) {
  v.choice(
      p.orientation,
      {"hindsight.orientation", "",
       "the orientation goal: goal (the predicted goal's g_t, eq. 8) or policy (Javdani et al.'s sum_g p(g) omega_g)"},
      {"goal", "policy"});
}

class Hindsight final : public Arbiter {
 public:
  Hindsight(const Modulation& m, const HindsightParams& p) : mod_(m), policy_rotation_(p.orientation == "policy") {}
  const char* name() const override { return "hindsight"; }
  unsigned policy_need() const override { return kPolicyRotation | kPolicyGoals; }
  void control(const ArbiterIn& in, ArbiterOut& out) override {
    Vec3 step = Vec3::Zero(), omega = Vec3::Zero();
    double z = 0;
    for (int g = 0; g < in.a.n_goals; ++g) {
      const GoalAssist& a = in.a.goals[static_cast<std::size_t>(g)];
      step += a.p * a.step;
      omega += a.p * a.omega;
      z += a.p;
    }
    if (z > 0) step /= z, omega /= z;
    out.u = g_H(mod_, in.h + step, in.phi);
    out.g_A = out.u - g_H(mod_, in.h, in.phi);
    out.alpha = 0;
    out.R = in.a.has_rotation ? in.a.R : in.R_h;
    if (z > 0 && policy_rotation_) {
      const double w = omega.norm();
      if (w > 0) out.R = Eigen::AngleAxisd(w * in.dt, omega / w).toRotationMatrix() * in.R_phi;
      else out.R = in.R_phi;
    }
  }

 private:
  Modulation mod_;
  bool policy_rotation_;
};

std::unique_ptr<Arbiter> make_hindsight(const Modulation& m, const HindsightParams& p) {
  return std::make_unique<Hindsight>(m, p);
}

const bool registered = arbiter_register(arbiter_def<HindsightParams, hindsight_keys, make_hindsight>(
    "hindsight", "hindsight optimisation (Javdani et al. 2015/2018): u_t = u_H + sum_g p(g) u_A,g", {}, {},
    "gA_nonzero_cycles_fraction"));

}  // namespace

}  // namespace sa

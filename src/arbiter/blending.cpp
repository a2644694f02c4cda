// Policy blending (Dragan & Srinivasa, "A policy-blending formalism for shared control", IJRR
// 32(7), 2013): the executed command is a blend of the operator's and an autonomous policy's
// commands of the same kind. Both are displacements this cycle: the operator's h_t - phi_t (its
// velocity times dt) and the policy's Autonomy::step (a velocity bounded like the operator's,
// the task's), so
//   target = phi_t + (1 - alpha) (h_t - phi_t) + alpha step_A,   u_t = alpha_H (target - phi_t),
// with the orientation goal slerped from the operator's to the policy's by the same alpha. The
// arbitration weight alpha is a function of the confidence c in the predicted goal (the task's:
// with the MaxEnt predictor the distribution's margin p1 - p2, grasp/goal_predictor.hpp):
//   margin (default): alpha = alpha_max when c > c_0, else 0, c_0 = 0.4: Javdani et al.'s blending
//     baseline (IJRR 2018; ada_assistance_policy, blend_confidence_function_prob_diff), which adds
//     the top goal's policy to the user's command when p1 - p2 > 0.4; alpha_max 0.5 is that sum in
//     D&S's convex form (equal weights: the same direction, half the length).
//   timid / aggressive: D&S's linear arbitration, a ramp
//     alpha(c) = alpha_max clamp((c - c_0) / (c_1 - c_0), 0, 1); timid assists little and only
//     when confident (c_0 0.5, c_1 1, alpha_max 0.5), aggressive takes over as confidence rises
//     (c_0 0, c_1 0.5, alpha_max 1). D&S name the variants, not these values (ours).
// Each can be set (blending.confidence_low, .confidence_high, .alpha_max). Without a policy command
// this cycle (nothing predicted), alpha is 0: direct control.
#include <Eigen/Geometry>

#include "arbiter/arbiter.hpp"
#include "util/error.hpp"

namespace sa {

namespace {

struct BlendingParams {
  std::string arbitration = "margin";
  std::optional<double> c0, c1, alpha_max;
};

void blending_keys(KeyVisitor& v, BlendingParams& p) {
  v.choice(
      p.arbitration,
      {"blending.arbitration", "",
       "the arbitration function: margin (Javdani et al.'s threshold on p1 - p2), or D&S's timid or aggressive ramp"},
      {"margin", "timid", "aggressive"});
  v.number(
      p.c0,
      {"blending.confidence_low", "1", "confidence at or below which alpha is 0 (margin: 0.4, Javdani et al. 2018)"},
      kFraction, "the variant");
  v.number(p.c1, {"blending.confidence_high", "1", "ramps: confidence from which alpha is alpha_max"}, kFraction,
           "the variant");
  v.number(p.alpha_max,
           {"blending.alpha_max", "1", "the largest arbitration weight (margin: 0.5, the convex form of u_H + u_A)"},
           kFraction, "the variant");
}

class Blending final : public Arbiter {
 public:
  Blending(const Modulation& m, const BlendingParams& p) : mod_(m) {
    step_ = p.arbitration == "margin";
    const bool timid = p.arbitration == "timid";
    c0_ = p.c0.value_or(step_ ? 0.4 : timid ? 0.5 : 0.0);
    c1_ = p.c1.value_or(step_ ? 1.0 : timid ? 1.0 : 0.5);
    alpha_max_ = p.alpha_max.value_or(step_ || timid ? 0.5 : 1.0);
    if (!step_ && !(c1_ > c0_))
      throw InputError("key 'blending.confidence_high': expected more than blending.confidence_low (" +
                       std::to_string(c0_) + "), got " + std::to_string(c1_));
  }
  const char* name() const override { return "blending"; }
  unsigned policy_need() const override { return kPolicyRotation | kPolicyPoint; }

  double alpha(double confidence) const {
    if (step_) return confidence > c0_ ? alpha_max_ : 0.0;
    return alpha_max_ * std::clamp((confidence - c0_) / (c1_ - c0_), 0.0, 1.0);
  }

  void control(const ArbiterIn& in, ArbiterOut& out) override {
    out.alpha = in.a.has_step || in.a.has_rotation ? alpha(in.a.confidence) : 0.0;
    const Vec3 u_H = in.h - in.phi;
    const Vec3 step = in.a.has_step ? (1 - out.alpha) * u_H + out.alpha * in.a.step : u_H;
    out.u = g_H(mod_, in.phi + step, in.phi);
    out.g_A = out.u - g_H(mod_, in.h, in.phi);
    out.R = in.R_h;
    if (in.a.has_rotation)
      out.R = Eigen::Quaterniond(in.R_h).slerp(out.alpha, Eigen::Quaterniond(in.a.R)).toRotationMatrix();
  }

 private:
  Modulation mod_;
  bool step_ = true;
  double c0_ = 0, c1_ = 1, alpha_max_ = 1;
};

std::unique_ptr<Arbiter> make_blending(const Modulation& m, const BlendingParams& p) {
  return std::make_unique<Blending>(m, p);
}

const bool registered = arbiter_register(arbiter_def<BlendingParams, blending_keys, make_blending>(
    "blending",
    "policy blending (Dragan & Srinivasa 2013): (1 - alpha) u_H + alpha u_A, commands of one kind, alpha from the "
    "confidence",
    {}, {}, "alpha_nonzero_cycles_fraction", {{"blending.arbitration"}}, "blending.alpha_max"));

}  // namespace

}  // namespace sa

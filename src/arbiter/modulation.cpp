// Input modulation, the paper's method, eq. (3): u_t = g_H(h_t) + g_A(e_{0:t}). Where the task's
// policy has an orientation goal (the grasp orientation g_t of the predicted object, eq. 8), that
// is the orientation goal: the operator commands translations only. The prediction is the paper's
// closest-object rule (kPolicyClosest), whatever task.predictor says.
#include "arbiter/arbiter.hpp"

namespace sa {

namespace {

class Modulating final : public Arbiter {
 public:
  explicit Modulating(const Modulation& m) : mod_(m) {}
  const char* name() const override { return "modulation"; }
  unsigned policy_need() const override { return kPolicyRotation | kPolicyClosest; }
  void control(const ArbiterIn& in, ArbiterOut& out) override {
    out.g_A = g_A(mod_, *in.e, in.phi);
    out.u = g_H(mod_, in.h, in.phi) + out.g_A;
    out.R = in.a.has_rotation ? in.a.R : in.R_h;
  }

 private:
  Modulation mod_;
};

std::unique_ptr<Arbiter> make_modulating(const Modulation& m, const NoParams&) {
  return std::make_unique<Modulating>(m);
}

const bool registered = arbiter_register(arbiter_def<NoParams, no_keys, make_modulating>(
    "modulation", "input modulation (eq. 3): u_t = g_H(h_t) + g_A(e_{0:t})",
    {"modulation.sigma", "modulation.cutoff", "modulation.beta_0"},
    // The whole arm's clearance as a cost, where the task has it: the
    // paper's "collision-free null-space motion ... by an additional cost
    // term"; 1e3: a 1 cm violation of a bound costs as much as 8 cm of
    // EffPos error. Off in the other modes, so that direct control stays
    // the operator alone and the constraint mode its rows.
    {{"task.rho.clearance", 1e3, "the paper's collision-free null-space cost"}}, "gA_nonzero_cycles_fraction",
    {{"modulation.beta", "beta"}}, "modulation.beta_0"));

}  // namespace

}  // namespace sa

// Direct control: u_t = g_H(h_t) = alpha_H (h_t - phi_t); the target follows the operator alone,
// with the orientation the operator commands.
#include "arbiter/arbiter.hpp"

namespace sa {

namespace {

class Direct final : public Arbiter {
 public:
  explicit Direct(const Modulation& m) : mod_(m) {}
  const char* name() const override { return "direct"; }
  bool assists() const override { return false; }
  void control(const ArbiterIn& in, ArbiterOut& out) override {
    out.u = g_H(mod_, in.h, in.phi);
    out.g_A.setZero();
    out.R = in.R_h;
  }

 private:
  Modulation mod_;
};

const bool registered = arbiter_register(
    {"direct", "direct control: u_t = g_H(h_t)", modulation_params_keys,
     [](const KeySource& s) -> std::unique_ptr<Arbiter> { return std::make_unique<Direct>(modulation_params(s)); }});

}  // namespace

}  // namespace sa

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

std::unique_ptr<Arbiter> make_direct(const Modulation& m, const NoParams&) { return std::make_unique<Direct>(m); }

const bool registered =
    arbiter_register(arbiter_def<NoParams, no_keys, make_direct>("direct", "direct control: u_t = g_H(h_t)"));

}  // namespace

}  // namespace sa

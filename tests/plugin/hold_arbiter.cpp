// A trivial arbiter from one file, linked into a test binary only (tests/plugin/CMakeLists.txt):
// the extension claim's test. "hold" passes on a share of the operator's command, u_t =
// hold.share * g_H(h_t), the rest held back. Nothing else in the project names it: registered
// here, it is a mode of every experiment, in the schema, the sweeps and the command line
// (tests/plugin/test_plugin.sh runs it through all of them).
#include "arbiter/arbiter.hpp"

namespace sa {

namespace {

struct HoldParams {
  double share = 0.5;
};

void hold_keys(KeyVisitor& v, HoldParams& p) {
  v.number(p.share, {"hold.share", "1", "the test arbiter: the share of g_H(h_t) it passes on"}, Range{0.0, 1.0});
}

class Hold final : public Arbiter {
 public:
  Hold(const Modulation& m, const HoldParams& p) : mod_(m), p_(p) {}
  const char* name() const override { return "hold"; }
  void control(const ArbiterIn& in, ArbiterOut& out) override {
    out.u = p_.share * g_H(mod_, in.h, in.phi);
    out.R = in.R_h;
  }

 private:
  Modulation mod_;
  HoldParams p_;
};

std::unique_ptr<Arbiter> make_hold(const Modulation& m, const HoldParams& p) { return std::make_unique<Hold>(m, p); }

const bool registered = arbiter_register(arbiter_def<HoldParams, hold_keys, make_hold>(
    "hold", "the test arbiter (tests/plugin): u_t = hold.share g_H(h_t)"));

}  // namespace

}  // namespace sa

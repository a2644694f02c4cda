// Inequality constraints: u_t = g_H(h_t), and e_{0:t} enters the problem as constraint rows in the
// form the task gives (spraying: one AvoidLookAtSphere per logged point, eq. 14).
#include "arbiter/arbiter.hpp"
#include "util/error.hpp"

namespace sa {

namespace {

class Constrained final : public Arbiter {
 public:
  explicit Constrained(const Modulation& m) : mod_(m) {}
  const char* name() const override { return "constraint"; }
  void attach(Problem& p, HistoryConstraint* e_rows) override {
    if (!e_rows) throw InputError("mode 'constraint': this task has no constraint form of e_{0:t}");
    rows_ = e_rows;
    rows_->attach(p);
  }
  void control(const ArbiterIn& in, ArbiterOut& out) override {
    out.u = g_H(mod_, in.h, in.phi);
    out.g_A.setZero();
    out.R = in.R_h;
  }
  SolveStats solve(Problem& p, Solver& s, Vec7& x) override { return rows_->solve(p, s, x); }
  void activity(const Problem& p, int& rows, int& active) const override { rows_->activity(p, rows, active); }

 private:
  Modulation mod_;
  HistoryConstraint* rows_ = nullptr;
};

std::unique_ptr<Arbiter> make_constrained(const Modulation& m, const NoParams&) {
  return std::make_unique<Constrained>(m);
}

const bool registered = arbiter_register(arbiter_def<NoParams, no_keys, make_constrained>(
    "constraint", "inequality constraints: u_t = g_H(h_t), e_{0:t} as constraint rows (eq. 14)", {"task.avoid_radius"},
    {}, "constraint_active_cycles_fraction", {}, "task.avoid_radius"));

}  // namespace

}  // namespace sa

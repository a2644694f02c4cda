// NLopt LD_SLSQP backend (Debian's NLopt 2.7.1): a dense SQP method with a BFGS Hessian, like the
// SNOPT the paper used. Primal warm start only (NLopt has no dual or Hessian warm start).
//
// Variables: SLSQP starts every solve from the identity as its Hessian estimate, while the spray
// costs have Gauss-Newton curvatures from about 1 to 1e5 per joint and strongly coupled joints: its
// first QP steps are then far off (74 evaluations and a roundoff-limited stop on the 5-point
// constraint reference cycle, tests/test_solvers.cpp, in plain x; 14-16 a cycle with a diagonal
// scaling). So it solves in y with x = x0 + T y, T = L^-T and L L^T = H the problem's Gauss-Newton
// Hessian at the warm start x0: its identity start is then exactly H in x, the curvature Ipopt
// gets from the same problem, and its first step the Gauss-Newton step. The box lo <= x <= hi is
// no box in y: it enters as 14 linear rows after the problem's constraints (SLSQP's QP treats its
// own bounds as such rows anyway), and y is unbounded. Linear rows are linearised exactly, so
// iterates keep the box to rounding; the result is clamped into it. Per cycle (callgrind,
// modulation at 10^4 points): 1.34 M instructions before, 0.48 M; kinematics 36% of it, SLSQP's
// least-squares QP 45%.
// If H is not positive definite (no smoothing or nominal term), T falls back to diag(H)^-1/2.
//
// Mapping of the shared limits and options:
//  - solver.max_iter -> maxeval. SLSQP counts objective evaluations (one per SQP iteration plus
//    any line-search backtracks), so this caps the SQP iterations at max_iter too; the reported
//    iterations are the evaluations.
//  - solver.time_limit (if > 0) -> a thread-CPU deadline checked in the objective callback, stopping with
//    nlopt_force_stop. NLopt's maxtime is wall time, which counts time the thread was preempted
//    on these 2 shared cores; the Ipopt backend uses thread CPU as well.
//  - slsqp.ftol_rel, .ftol_abs, .xtol_rel, .xtol_abs: NLopt's stopping tolerances (defaults below);
//    slsqp.constraint_tol: NLopt's per-row feasibility tolerance and the largest violation
//    (bounds and constraints) still reported ok.
#include <cmath>

#include <Eigen/Cholesky>
#include <nlopt.h>

#include "core/solver.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"
#include "util/registry.hpp"

namespace sa {

namespace {

class SlsqpSolver final : public Solver {
 public:
  explicit SlsqpSolver(const SolverParams& p) : limits_(p) {
    // NLopt checks convergence only at feasible iterates after a line search, as
    // |f - f_prev| < ftol_rel |f| or |dx_i| < xtol_rel |x_i|. At the optimum f is flat to second
    // order, so ftol_rel 1e-10 still resolves x to about 1e-5 |x| on the spray problems (see
    // test_solvers.cpp); the xtol stops a solve whose steps fell below a microradian.
    ftol_rel_ = p.slsqp.ftol_rel;
    ftol_abs_ = p.slsqp.ftol_abs;
    xtol_rel_ = p.slsqp.xtol_rel;
    xtol_abs_ = p.slsqp.xtol_abs;
    constraint_tol_ = p.slsqp.constraint_tol;
    opt_ = nlopt_create(NLOPT_LD_SLSQP, kArmDof);
    if (!opt_) throw std::runtime_error("nlopt_create(LD_SLSQP) failed");
    nlopt_set_min_objective(opt_, objective, this);
    nlopt_set_ftol_rel(opt_, ftol_rel_);
    nlopt_set_ftol_abs(opt_, ftol_abs_);
    nlopt_set_xtol_rel(opt_, xtol_rel_);
    nlopt_set_xtol_abs1(opt_, xtol_abs_);
    nlopt_set_maxeval(opt_, limits_.max_iter);
  }
  ~SlsqpSolver() override { nlopt_destroy(opt_); }
  SlsqpSolver(const SlsqpSolver&) = delete;
  SlsqpSolver& operator=(const SlsqpSolver&) = delete;

  const char* name() const override { return "slsqp"; }
  void reset() override {}  // primal warm start only: nothing kept between solves

  SolveStats solve(Problem& p, Vec7& x) override {
    p.prepare();
    p_ = &p;
    set_constraints(p.n_constraints() + 2 * kArmDof);
    x0_ = x.cwiseMax(p.lo()).cwiseMin(p.hi());
    p.eval(x0_);  // the first evaluation SLSQP asks for: cached, so free
    set_transform(p.hessian());
    // No bounds on y (the box is in the rows): SLSQP skips infinite bounds in its QP.
    nlopt_set_lower_bounds1(opt_, -HUGE_VAL);
    nlopt_set_upper_bounds1(opt_, HUGE_VAL);
    // slsqp.xtol_abs is in rad; a step dy moves x by T dy, |T dy|_i <= sum_j |T_ij| |dy_j|, so
    // dy_j below xtol_abs / max_i |T_ij| keeps every joint's step below it.
    const Vec7 xtol_abs = xtol_abs_ / T_.cwiseAbs().colwise().maxCoeff().array();
    nlopt_set_xtol_abs(opt_, xtol_abs.data());
    Vec7 y = Vec7::Zero();
    timed_out_ = false;
    wall_start_ = wall_s();
    cpu_start_ = thread_cpu_s();
    double f = 0;
    const nlopt_result r = nlopt_optimize(opt_, y.data(), &f);

    SolveStats s;
    s.iterations = nlopt_get_numevals(opt_);
    // NLopt's best point (the start point if it never got a finite one), into the box it keeps to
    // rounding.
    x = to_x(y).cwiseMax(p.lo()).cwiseMin(p.hi());
    p.eval(x);
    s.cost = p.cost();
    s.violation = p.violation();
    const bool converged =
        r == NLOPT_SUCCESS || r == NLOPT_FTOL_REACHED || r == NLOPT_XTOL_REACHED || r == NLOPT_STOPVAL_REACHED;
    const bool feasible = s.violation <= constraint_tol_;
    s.ok = converged && feasible && x.allFinite() && std::isfinite(s.cost);
    s.status = status_word(r, converged, feasible);
    return s;
  }

 private:
  const char* status_word(nlopt_result r, bool converged, bool feasible) const {
    if (timed_out_) return "time_limit";
    if (converged) return feasible ? "success" : "infeasible";
    switch (r) {
      case NLOPT_MAXEVAL_REACHED: return "max_iter";
      case NLOPT_MAXTIME_REACHED: return "time_limit";
      case NLOPT_ROUNDOFF_LIMITED: return "roundoff_limited";        // SLSQP's line search or LSQ failed
      case NLOPT_FAILURE: return feasible ? "error" : "infeasible";  // incl. incompatible constraints
      case NLOPT_INVALID_ARGS: return "invalid_args";                // e.g. lo > hi
      default: return "error";
    }
  }

  // One vector-valued constraint of m rows. NLopt copies the tolerances and allocates when a
  // constraint is added, so the constraint is replaced only when m changes (the history grew).
  void set_constraints(int m) {
    if (m == m_) return;
    nlopt_remove_inequality_constraints(opt_);
    if (static_cast<int>(tol_.size()) < m)
      tol_.assign(std::max<size_t>(static_cast<size_t>(m), 2 * tol_.size()), constraint_tol_);
    if (m > 0 && nlopt_add_inequality_mconstraint(opt_, static_cast<unsigned>(m), constraints, this, tol_.data()) !=
                     NLOPT_SUCCESS)
      throw std::runtime_error("nlopt_add_inequality_mconstraint failed");
    m_ = m;
  }

  // T = L^-T from H = L L^T, or the diagonal fallback (see the top).
  void set_transform(const Mat7& H) {
    const Eigen::LLT<Mat7> llt(H);
    if (llt.info() == Eigen::Success && H.allFinite()) {
      T_ = llt.matrixU().solve(Mat7::Identity());
      return;
    }
    T_ = H.diagonal()
             .unaryExpr([](double h) { return h > 0 && std::isfinite(h) ? 1 / std::sqrt(h) : 1.0; })
             .asDiagonal();
  }
  Vec7 to_x(const double* y) const { return x0_ + T_ * Eigen::Map<const Vec7>(y); }
  Vec7 to_x(const Vec7& y) const { return to_x(y.data()); }

  // SLSQP evaluates the objective first at every iterate, then the constraints at the same x:
  // Problem::eval does the work once, the constraint callback reads its cache.
  // In y (see the top): d/dy = T^T d/dx.
  static double objective(unsigned, const double* y, double* grad, void* data) {
    auto& self = *static_cast<SlsqpSolver*>(data);
    Problem& p = *self.p_;
    p.eval(self.to_x(y));
    if (grad) Eigen::Map<Vec7>{grad}.noalias() = self.T_.transpose() * p.gradient();
    self.check_deadline();
    return p.cost();
  }

  // Rows: the problem's m constraints, then lo - x <= 0 and x - hi <= 0.
  static void constraints(unsigned rows, double* result, unsigned, const double* y, double* grad, void* data) {
    auto& self = *static_cast<SlsqpSolver*>(data);
    Problem& p = *self.p_;
    const Vec7 x = self.to_x(y);
    p.eval(x);
    const Eigen::Index m = static_cast<Eigen::Index>(rows) - 2 * kArmDof;
    Eigen::Map<VecX> c{result, static_cast<Eigen::Index>(rows)};
    c.head(m) = p.g();
    c.segment<kArmDof>(m) = p.lo() - x;
    c.tail<kArmDof>() = x - p.hi();
    if (grad) {  // row-major rows x 7, as NLopt wants
      Eigen::Map<TermJac> J{grad, static_cast<Eigen::Index>(rows), kArmDof};
      J.topRows(m).noalias() = p.g_jac() * self.T_;
      J.middleRows<kArmDof>(m) = -self.T_;
      J.bottomRows<kArmDof>() = self.T_;
    }
  }

  // Thread CPU time never exceeds the wall time elapsed, so the thread-CPU clock (a syscall,
  // 0.2 us here) is read only once the cheap wall clock has passed the limit.
  void check_deadline() {
    if (limits_.time_limit <= 0) return;
    if (wall_s() - wall_start_ <= limits_.time_limit || thread_cpu_s() - cpu_start_ <= limits_.time_limit) return;
    timed_out_ = true;
    nlopt_force_stop(opt_);
  }

  SolverParams limits_;
  double ftol_rel_, ftol_abs_, xtol_rel_, xtol_abs_, constraint_tol_;
  nlopt_opt opt_ = nullptr;
  int m_ = 0;                // rows of the constraint currently added to opt_
  std::vector<double> tol_;  // per-row feasibility tolerances, capacity >= m_
  Problem* p_ = nullptr;
  Vec7 x0_ = Vec7::Zero();     // the warm start, x at y = 0
  Mat7 T_ = Mat7::Identity();  // x = x0 + T y
  double wall_start_ = 0;
  double cpu_start_ = 0;
  bool timed_out_ = false;
};

}  // namespace

namespace {

const bool registered = Registry<SolverDef>::add(
    {"slsqp", [](const SolverParams& p) -> std::unique_ptr<Solver> { return std::make_unique<SlsqpSolver>(p); }});

}  // namespace

}  // namespace sa

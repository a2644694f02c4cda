// NLopt LD_SLSQP backend (Debian's NLopt 2.7.1): a dense SQP method with a BFGS Hessian, like the
// SNOPT the paper used. Primal warm start only (NLopt has no dual or Hessian warm start).
//
// Scaling: SLSQP starts every solve from the identity as its Hessian estimate, while the spray
// costs have Gauss-Newton curvatures from about 1 to 1e5 per joint: its first QP steps are then far
// off and, with an active avoid constraint, it crawls (74 evaluations and a roundoff-limited stop
// on the 5-point reference cycle, tests/test_solvers.cpp). So it solves in y = s .* x with s_i the
// power of two nearest sqrt(H_ii), H the problem's Gauss-Newton Hessian at the warm start: its
// identity start is then diag(H) in x, the curvature information Ipopt gets from the same problem.
// Powers of two are exact in floating point, so x = y ./ s reproduces the iterates bit for bit
// and the problem, its derivatives and the warm start stay the same.
//
// Mapping of the shared limits and options:
//  - solver.max_iter -> maxeval. SLSQP counts objective evaluations (one per SQP iteration plus
//    any line-search backtracks), so this caps the SQP iterations at max_iter too; the reported
//    iterations are the evaluations.
//  - solver.time_limit -> a thread-CPU deadline checked in the objective callback, stopping with
//    nlopt_force_stop. NLopt's maxtime is wall time, which counts time the thread was preempted
//    on these 2 shared cores; the Ipopt backend uses thread CPU as well.
//  - slsqp.ftol_rel, .ftol_abs, .xtol_rel, .xtol_abs: NLopt's stopping tolerances (defaults below);
//    slsqp.constraint_tol: NLopt's per-row feasibility tolerance and the largest violation
//    (bounds and constraints) still reported ok.
#include <time.h>

#include <chrono>
#include <cmath>
#include <set>

#include <nlopt.h>

#include "core/solver.hpp"
#include "util/error.hpp"

namespace sa {

namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class SlsqpSolver final : public Solver {
 public:
  SlsqpSolver(const SolverLimits& limits, Config& c) : limits_(limits) {
    // NLopt checks convergence only at feasible iterates after a line search, as
    // |f - f_prev| < ftol_rel |f| or |dx_i| < xtol_rel |x_i|. At the optimum f is flat to second
    // order, so ftol_rel 1e-10 still resolves x to about 1e-5 |x| on the spray problems (see
    // test_solvers.cpp); the xtol stops a solve whose steps fell below a microradian.
    ftol_rel_ = c.get("slsqp.ftol_rel", 1e-10, kNonNegative);
    ftol_abs_ = c.get("slsqp.ftol_abs", 0.0, kNonNegative);
    xtol_rel_ = c.get("slsqp.xtol_rel", 1e-6, kNonNegative);
    xtol_abs_ = c.get("slsqp.xtol_abs", 0.0, kNonNegative);
    // Constraints are squared distances (m^2): 1e-8 m^2 is about 0.2 um at the 3 cm avoid radius.
    constraint_tol_ = c.get("slsqp.constraint_tol", 1e-8, kNonNegative);
    static const std::set<std::string> known{"ftol_rel", "ftol_abs", "xtol_rel", "xtol_abs", "constraint_tol"};
    for (const auto& [key, value] : c.section("slsqp"))
      if (!known.contains(key))
        throw InputError(c.origin("slsqp." + key) + ": key 'slsqp." + key +
                         "': not an slsqp option (ftol_rel, ftol_abs, xtol_rel, xtol_abs, constraint_tol)");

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
    set_constraints(p.n_constraints());
    const Vec7 x0 = x.cwiseMax(p.lo()).cwiseMin(p.hi());
    p.eval(x0);  // the first evaluation SLSQP asks for: cached, so free
    for (int i = 0; i < kArmDof; ++i) {
      const double h = p.hessian()(i, i);
      scale_[i] = h > 0 && std::isfinite(h) ? std::exp2(std::round(0.5 * std::log2(h))) : 1.0;
    }
    const Vec7 lo = p.lo().cwiseProduct(scale_), hi = p.hi().cwiseProduct(scale_);
    nlopt_set_lower_bounds(opt_, lo.data());
    nlopt_set_upper_bounds(opt_, hi.data());
    const Vec7 xtol_abs = xtol_abs_ * scale_;  // slsqp.xtol_abs is in rad, the steps are in y
    nlopt_set_xtol_abs(opt_, xtol_abs.data());
    Vec7 ys = x0.cwiseProduct(scale_);
    timed_out_ = false;
    wall_start_ = std::chrono::steady_clock::now();
    cpu_start_ = thread_cpu_seconds();
    double f = 0;
    const nlopt_result r = nlopt_optimize(opt_, ys.data(), &f);

    SolveStats s;
    s.iterations = nlopt_get_numevals(opt_);
    x = ys.cwiseQuotient(scale_);  // NLopt's best point (the start point if it never got a finite one)
    p.eval(x);
    s.cost = p.cost();
    s.violation = p.violation();
    const bool converged = r == NLOPT_SUCCESS || r == NLOPT_FTOL_REACHED || r == NLOPT_XTOL_REACHED ||
                           r == NLOPT_STOPVAL_REACHED;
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
      case NLOPT_ROUNDOFF_LIMITED: return "roundoff_limited";  // SLSQP's line search or LSQ failed
      case NLOPT_FAILURE: return feasible ? "error" : "infeasible";  // incl. incompatible constraints
      case NLOPT_INVALID_ARGS: return "invalid_args";  // e.g. lo > hi
      default: return "error";
    }
  }

  // One vector-valued constraint of m rows. NLopt copies the tolerances and allocates when a
  // constraint is added, so the constraint is replaced only when m changes (the history grew).
  void set_constraints(int m) {
    if (m == m_) return;
    nlopt_remove_inequality_constraints(opt_);
    if (static_cast<int>(tol_.size()) < m) tol_.assign(std::max<size_t>(static_cast<size_t>(m), 2 * tol_.size()), constraint_tol_);
    if (m > 0 && nlopt_add_inequality_mconstraint(opt_, static_cast<unsigned>(m), constraints, this,
                                                  tol_.data()) != NLOPT_SUCCESS)
      throw std::runtime_error("nlopt_add_inequality_mconstraint failed");
    m_ = m;
  }

  // SLSQP evaluates the objective first at every iterate, then the constraints at the same x:
  // Problem::eval does the work once, the constraint callback reads its cache.
  // In y = s .* x (see the top): d/dy = (d/dx) ./ s.
  static double objective(unsigned, const double* ys, double* grad, void* data) {
    auto& self = *static_cast<SlsqpSolver*>(data);
    Problem& p = *self.p_;
    p.eval(Eigen::Map<const Vec7>(ys).cwiseQuotient(self.scale_));
    if (grad) Eigen::Map<Vec7>{grad} = p.gradient().cwiseQuotient(self.scale_);
    self.check_deadline();
    return p.cost();
  }

  static void constraints(unsigned m, double* result, unsigned, const double* ys, double* grad, void* data) {
    auto& self = *static_cast<SlsqpSolver*>(data);
    Problem& p = *self.p_;
    p.eval(Eigen::Map<const Vec7>(ys).cwiseQuotient(self.scale_));
    const auto rows = static_cast<Eigen::Index>(m);
    Eigen::Map<VecX>{result, rows} = p.g();
    if (grad)  // row-major m x 7, as NLopt wants
      Eigen::Map<TermJac>{grad, rows, kArmDof} = p.g_jac() * self.scale_.cwiseInverse().asDiagonal();
  }

  // Thread CPU time never exceeds the wall time elapsed, so the thread-CPU clock (a syscall,
  // 0.2 us here) is read only once the cheap wall clock has passed the limit.
  void check_deadline() {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    if (wall <= limits_.time_limit || thread_cpu_seconds() - cpu_start_ <= limits_.time_limit) return;
    timed_out_ = true;
    nlopt_force_stop(opt_);
  }

  SolverLimits limits_;
  double ftol_rel_, ftol_abs_, xtol_rel_, xtol_abs_, constraint_tol_;
  nlopt_opt opt_ = nullptr;
  int m_ = 0;                // rows of the constraint currently added to opt_
  std::vector<double> tol_;  // per-row feasibility tolerances, capacity >= m_
  Problem* p_ = nullptr;
  Vec7 scale_ = Vec7::Ones();  // s: y = s .* x, powers of two
  std::chrono::steady_clock::time_point wall_start_;
  double cpu_start_ = 0;
  bool timed_out_ = false;
};

}  // namespace

std::unique_ptr<Solver> slsqp_solver_make(const SolverLimits& limits, Config& c) {
  return std::make_unique<SlsqpSolver>(limits, c);
}

}  // namespace sa

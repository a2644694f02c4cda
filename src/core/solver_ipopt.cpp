// Ipopt backend (Debian's 3.11.9 with MUMPS). Exact-Hessian mode fed with the problem's
// Lagrangian Hessian in the form solver.hessian chooses (core/problem.hpp, docs/ipopt-hessian.md),
// or Ipopt's limited-memory quasi-Newton. Primal and dual warm start from the previous cycle.
#include <time.h>

#include <cmath>
#include <limits>
#include <mutex>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "core/solver.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"
#include "util/registry.hpp"

namespace sa {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Debian's MUMPS (sequential, libmpiseq) keeps its state in Fortran module variables: two solves at
// once in one process (two threads of the Python module's sabench.run) crashed in DMUMPS_LOAD_INIT.
// One MUMPS call at a time per process (a solve makes or uses its instance, an application's
// destruction ends it); a sweep's runs are processes of their own.
std::mutex& mumps_mutex() {
  static std::mutex m;
  return m;
}

// Adapts a Problem to Ipopt's TNLP for one solve.
class Nlp final : public Ipopt::TNLP {
 public:
  Problem* p = nullptr;
  HessianForm form = HessianForm::CostsGaussNewton;
  Vec7 x0;
  // Warm start: multipliers of the previous solve (constraints keep their order, new ones last).
  Vec7 z_l, z_u;
  VecX lambda;
  int lambda_n = 0;
  bool have_duals = false;
  // Result.
  Vec7 x;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  // Thread-CPU deadline (Ipopt 3.11's own max_cpu_time counts every thread of the process); 0: none.
  double deadline = 0;
  bool timed_out = false;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = kArmDof;
    m = p->n_constraints();
    nnz_jac = m * kArmDof;
    nnz_h = kArmDof * (kArmDof + 1) / 2;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = p->lo()[i];
      x_u[i] = p->hi()[i];
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = -2e19;  // below nlp_lower_bound_inf: no lower bound
      g_u[j] = 0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool, Number* xs, bool init_z, Number* zl, Number* zu, Index m, bool init_lambda,
                          Number* lam) override {
    for (Index i = 0; i < n; ++i) xs[i] = std::clamp(x0[i], p->lo()[i], p->hi()[i]);
    if (init_z)
      for (Index i = 0; i < n; ++i) {
        zl[i] = z_l[i];
        zu[i] = z_u[i];
      }
    if (init_lambda)
      for (Index j = 0; j < m; ++j) lam[j] = j < lambda_n ? lambda[j] : 0.0;
    return true;
  }

  bool eval_f(Index, const Number* xs, bool, Number& f) override {
    p->eval(Eigen::Map<const Vec7>(xs));
    f = p->cost();
    return std::isfinite(f);
  }

  bool eval_grad_f(Index, const Number* xs, bool, Number* g) override {
    p->eval(Eigen::Map<const Vec7>(xs));
    Eigen::Map<Vec7>{g} = p->gradient();
    return true;
  }

  bool eval_g(Index, const Number* xs, bool, Index m, Number* g) override {
    p->eval(Eigen::Map<const Vec7>(xs));
    Eigen::Map<VecX>{g, m} = p->g();
    return true;
  }

  bool eval_jac_g(Index, const Number* xs, bool, Index m, Index, Index* rows, Index* cols, Number* values) override {
    if (!values) {
      for (Index j = 0, k = 0; j < m; ++j)
        for (Index i = 0; i < kArmDof; ++i, ++k) {
          rows[k] = j;
          cols[k] = i;
        }
      return true;
    }
    p->eval(Eigen::Map<const Vec7>(xs));
    Eigen::Map<TermJac>{values, m, kArmDof} = p->g_jac();  // row-major, as the structure above
    return true;
  }

  bool eval_h(Index, const Number* xs, bool, Number sigma, Index m, const Number* lam, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    Index k = 0;
    if (!values) {
      for (Index r = 0; r < kArmDof; ++r)
        for (Index c = 0; c <= r; ++c, ++k) {
          rows[k] = r;
          cols[k] = c;
        }
      return true;
    }
    p->eval(Eigen::Map<const Vec7>(xs));
    // Ipopt's Lagrangian is sigma f + lambda^T g, so the rows enter with its lambda as given.
    // Without rows (m = 0: grasping's direct and modulation modes, a constraint cycle whose
    // working set is empty) Ipopt passes no lambda; the costs' curvature is the same form then.
    // (It used to fall back to the costs' Gauss-Newton Hessian there: Ipopt's second-order
    // checker flagged every grasping solve with a residual, e.g. obj_hess[0,0] 6471.9 ~ 6437.3.)
    static const VecX kNone;
    const Eigen::Map<const VecX> lam_v(m > 0 ? lam : kNone.data(), m > 0 ? m : 0);
    const Mat7& H = p->lagrangian_hessian(sigma, lam_v, form);
    for (Index r = 0; r < kArmDof; ++r)
      for (Index c = 0; c <= r; ++c) values[k++] = H(r, c);
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    timed_out = deadline > 0 && thread_cpu_s() > deadline;
    return !timed_out;
  }

  void finalize_solution(Ipopt::SolverReturn st, Index n, const Number* xs, const Number* zl, const Number* zu, Index m,
                         const Number*, const Number* lam, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = st;
    x = Eigen::Map<const Vec7>(xs);
    if (st == Ipopt::SUCCESS || st == Ipopt::STOP_AT_ACCEPTABLE_POINT) {
      for (Index i = 0; i < n; ++i) {
        z_l[i] = zl[i];
        z_u[i] = zu[i];
      }
      if (lambda.size() < m) lambda.resize(std::max<Index>(m, 2 * static_cast<Index>(lambda.size())));
      for (Index j = 0; j < m; ++j) lambda[j] = lam[j];
      lambda_n = m;
      have_duals = true;
    }
  }
};

const char* status_word(Ipopt::ApplicationReturnStatus s, bool timed_out) {
  if (timed_out) return "time_limit";
  switch (s) {
    case Ipopt::Solve_Succeeded: return "success";
    case Ipopt::Solved_To_Acceptable_Level: return "acceptable";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible";
    case Ipopt::Maximum_Iterations_Exceeded: return "max_iter";
    case Ipopt::Maximum_CpuTime_Exceeded: return "time_limit";
    case Ipopt::Restoration_Failed: return "restoration_failed";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "step_too_small";
    case Ipopt::Diverging_Iterates: return "diverging";
    case Ipopt::Error_In_Step_Computation: return "step_error";
    case Ipopt::Invalid_Number_Detected: return "invalid_number";
    default: return "error";
  }
}

// Sets ipopt.<name> = v on o, checked against Ipopt's registered options: "" or what is wrong.
std::string set_option(Ipopt::IpoptApplication& app, const std::string& name, const Value& v) {
  const auto reg = app.RegOptions()->GetOption(name);
  if (!Ipopt::IsValid(reg)) return "not an Ipopt option";
  auto& o = *app.Options();
  switch (reg->Type()) {
    case Ipopt::OT_String: {
      const auto* s = std::get_if<std::string>(&v);
      if (s && o.SetStringValue(name, *s)) return "";
      return "expected one of Ipopt's string values for this option";
    }
    case Ipopt::OT_Integer: {
      const auto* i = std::get_if<std::int64_t>(&v);
      if (i && *i >= std::numeric_limits<Index>::min() && *i <= std::numeric_limits<Index>::max() &&
          o.SetIntegerValue(name, static_cast<Index>(*i)))
        return "";
      return "expected an integer in the option's range";
    }
    default: {
      double d = NAN;
      if (const auto* i = std::get_if<std::int64_t>(&v)) d = static_cast<double>(*i);
      if (const auto* x = std::get_if<double>(&v)) d = *x;
      if (std::isfinite(d) && o.SetNumericValue(name, d)) return "";
      return "expected a number in the option's range";
    }
  }
}

// Our defaults, then the given ipopt.* options. Throws InputError naming a bad option.
void configure(Ipopt::IpoptApplication& app, const SolverParams& p) {
  auto& o = *app.Options();
  o.SetStringValue("sb", "yes");  // no banner
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("hessian_approximation", p.hessian == "limited_memory" ? "limited-memory" : "exact");
  o.SetIntegerValue("max_iter", p.max_iter);
  o.SetNumericValue("tol", 1e-6);
  // Warm start from the previous cycle: start close to the solution, so small mu and pushes.
  o.SetNumericValue("mu_init", 1e-4);
  o.SetNumericValue("warm_start_bound_push", 1e-6);
  o.SetNumericValue("warm_start_mult_bound_push", 1e-6);
  o.SetNumericValue("bound_push", 1e-6);
  o.SetNumericValue("bound_frac", 1e-6);
  // MUMPS settings, from callgrind instruction counts of a spraying cycle (bench/cycle_loop.hpp;
  // the same iterations and solutions with and without):
  //  - no forced iterative refinement: Ipopt still refines when the residual test asks for it;
  //    each refinement is one more MUMPS call, whose fixed cost (Fortran string handling in its
  //    driver) dominates these tiny systems: -25% in the modulation cycle, -22% constraint@469.
  //  - AMD ordering (mumps_pivot_order 0) instead of MUMPS' automatic choice, whose analysis
  //    costs more than the factorisation it orders here: a further -29% at 469 constraints.
  o.SetIntegerValue("min_refinement_steps", 0);
  o.SetIntegerValue("mumps_pivot_order", 0);
  for (const auto& [name, value] : p.ipopt)
    if (const std::string why = set_option(app, name, value); !why.empty())
      throw InputError("key 'ipopt." + name + "': " + why);
  if (app.Initialize() != Ipopt::Solve_Succeeded)
    throw InputError("Ipopt failed to initialise with the given ipopt.* options");
}

// min (x - 1)^2 over [-10, 10]: solved by any working configuration in a few iterations.
class Probe final : public Ipopt::TNLP {
 public:
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = 1, m = 0, nnz_jac = 0, nnz_h = 1, style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    x_l[0] = -10, x_u[0] = 10;
    return true;
  }
  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    x[0] = 0;
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = (x[0] - 1) * (x[0] - 1);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    g[0] = 2 * (x[0] - 1);
    return true;
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }
  bool eval_h(Index, const Number*, bool, Number sigma, Index, const Number*, bool, Index, Index* r, Index* c,
              Number* v) override {
    if (!v) r[0] = c[0] = 0;
    else v[0] = 2 * sigma;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*, Index, const Number*,
                         const Number*, Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}
};

// A solve with the given options, minus those that write files: a value Ipopt accepts but this
// build cannot honour (linear_solver = ma57 in Debian's Ipopt) fails every solve of a run.
void probe(const SolverParams& p) {
  SolverParams q = p;
  for (const char* quiet : {"output_file", "print_level", "file_print_level", "print_user_options",
                            "print_options_documentation", "max_iter", "derivative_test"})
    q.ipopt.erase(quiet);
  q.max_iter = 100;
  Ipopt::ApplicationReturnStatus st{};
  {
    const std::lock_guard<std::mutex> mumps(mumps_mutex());  // the application is destroyed under it too
    const Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();  // raw pointer: own it
    configure(*app, q);
    st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(new Probe));
  }
  // Algorithmic outcomes (a limit, an infeasible point) are the options' business; from
  // Invalid_Problem_Definition (-11) on, Ipopt could not set up the solve at all.
  if (st > Ipopt::Invalid_Problem_Definition) return;
  std::string given;
  for (const auto& [k, v] : p.ipopt) given += (given.empty() ? "" : ", ") + ("ipopt." + k + " = " + value_text(v));
  const char* word = st == Ipopt::Invalid_Option            ? "Invalid_Option"
                     : st == Ipopt::Invalid_Number_Detected ? "Invalid_Number_Detected"
                     : st == Ipopt::Insufficient_Memory     ? "Insufficient_Memory"
                                                            : "an internal error";
  throw InputError("Ipopt cannot solve with the given options (" + (given.empty() ? "none" : given) +
                   "): a probe problem ended with Ipopt's status " + word + " (" +
                   std::to_string(static_cast<int>(st)) +
                   "), e.g. a linear_solver this build of Ipopt does not have (Debian's has mumps)");
}

class IpoptSolver final : public Solver {
 public:
  explicit IpoptSolver(const SolverParams& p) : params_(p), nlp_(new Nlp) {
    nlp_->form = p.hessian == "exact"           ? HessianForm::Exact
                 : p.hessian == "lagrangian_gn" ? HessianForm::LagrangianGaussNewton
                                                : HessianForm::CostsGaussNewton;
    if (p.hessian != "exact" && p.hessian != "lagrangian_gn" && p.hessian != "gauss_newton_costs" &&
        p.hessian != "limited_memory")
      throw InputError("key 'solver.hessian': '" + p.hessian +
                       "': expected gauss_newton_costs, lagrangian_gn, exact or limited_memory");
    probe(p);
    app_ = IpoptApplicationFactory();
    configure(*app_, p);
  }

  ~IpoptSolver() override {
    const std::lock_guard<std::mutex> mumps(mumps_mutex());
    app_ = nullptr;
  }
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  const char* name() const override { return "ipopt"; }

  void reset() override {
    nlp_->have_duals = false;
    nlp_->lambda_n = 0;
  }

  SolveStats solve(Problem& p, Vec7& x) override {
    p.prepare();
    nlp_->p = &p;
    nlp_->x0 = x;
    nlp_->timed_out = false;
    nlp_->deadline = params_.time_limit > 0 ? thread_cpu_s() + params_.time_limit : 0;
    app_->Options()->SetStringValue("warm_start_init_point", nlp_->have_duals ? "yes" : "no");
    Ipopt::ApplicationReturnStatus st{};
    {
      const std::lock_guard<std::mutex> mumps(mumps_mutex());
      st = app_->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(nlp_));
    }

    SolveStats s;
    s.status = status_word(st, nlp_->timed_out);
    s.ok = !nlp_->timed_out && (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level);
    if (Ipopt::IsValid(app_->Statistics())) s.iterations = app_->Statistics()->IterationCount();
    if (nlp_->status != Ipopt::INTERNAL_ERROR) x = nlp_->x;
    p.eval(x);
    s.cost = p.cost();
    s.violation = p.violation();
    s.ok = s.ok && x.allFinite();
    return s;
  }

 private:
  SolverParams params_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<Nlp> nlp_;
};

}  // namespace

namespace {

const bool registered = Registry<SolverDef>::add(
    {"ipopt", [](const SolverParams& p) -> std::unique_ptr<Solver> { return std::make_unique<IpoptSolver>(p); }});

}  // namespace

std::string ipopt_option_check(const std::string& name, const Value& v) {
  // A throwaway application: its registered options and their ranges.
  static const Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  return set_option(*app, name, v);
}

}  // namespace sa

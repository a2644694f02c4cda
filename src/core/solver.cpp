#include "core/solver.hpp"

#include "util/error.hpp"
#include "util/registry.hpp"

namespace sa {

void solver_keys(KeyVisitor& v, SolverParams& p) {
  v.choice(p.backend, {"solver.backend", "", "the NLP backend: Ipopt (interior point) or NLopt's SLSQP (SQP)"},
           Registry<SolverDef>::names());
  v.integer(p.max_iter, {"solver.max_iter", "1", "iteration limit per solve (SLSQP: evaluations)"}, Range{1, 1e6});
  v.number(p.time_limit,
           {"solver.time_limit", "s", "thread-CPU time limit per solve, 0 = none (makes results load-dependent)"},
           kNonNegative);
  v.choice(p.hessian,
           {"solver.hessian", "",
            "Ipopt's Lagrangian Hessian: the costs' Gauss-Newton part only, plus the constraint rows' Gauss-Newton "
            "part, the exact one, or Ipopt's limited-memory quasi-Newton (docs/ipopt-hessian.md)"},
           {"gauss_newton_costs", "lagrangian_gn", "exact", "limited_memory"});
  v.options(p.ipopt, {"ipopt", "", "any Ipopt option, checked against Ipopt's registered options"}, ipopt_option_check);
  v.number(p.slsqp.ftol_rel, {"slsqp.ftol_rel", "1", "SLSQP: stop when the cost changes by less than this, relative"},
           kNonNegative);
  v.number(p.slsqp.ftol_abs, {"slsqp.ftol_abs", "1", "SLSQP: stop when the cost changes by less than this"},
           kNonNegative);
  v.number(p.slsqp.xtol_rel, {"slsqp.xtol_rel", "1", "SLSQP: stop when every joint moves by less than this, relative"},
           kNonNegative);
  v.number(p.slsqp.xtol_abs, {"slsqp.xtol_abs", "rad", "SLSQP: stop when every joint moves by less than this"},
           kNonNegative);
  v.number(p.slsqp.constraint_tol, {"slsqp.constraint_tol", "", "SLSQP: feasibility tolerance of a constraint row"},
           kNonNegative);
}

std::unique_ptr<Solver> solver_make(const SolverParams& p) {
  if (const SolverDef* d = Registry<SolverDef>::find(p.backend)) return d->make(p);
  throw InputError("solver.backend '" + p.backend + "': expected one of " + Registry<SolverDef>::list());
}

}  // namespace sa

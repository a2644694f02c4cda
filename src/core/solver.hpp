#pragma once
// The solver interface: a backend takes the assembled Problem and the previous solution and
// returns the next joint state. Backends keep their own warm-start data between cycles.
#include <map>
#include <memory>
#include <string>

#include "core/problem.hpp"
#include "util/keys.hpp"

namespace sa {

struct SolveStats {
  bool ok = false;     // converged; otherwise the controller must not use x
  std::string status;  // backend's word for the outcome, e.g. "success", "max_iter", "time_limit"
  int iterations = 0;
  double cost = 0;       // at the returned x
  double violation = 0;  // max constraint/bound violation at the returned x
};

// NLopt's stopping rules for SLSQP (see solver_slsqp.cpp for the choice).
struct SlsqpParams {
  double ftol_rel = 1e-10, ftol_abs = 0, xtol_rel = 1e-6, xtol_abs = 0;
  double constraint_tol = 1e-8;  // m^2 for the squared-distance constraints: ~0.2 um at r = 3 cm
};

struct SolverParams {
  std::string backend = "ipopt";  // "ipopt" | "slsqp"
  int max_iter = 100;
  // s of thread CPU time per solve, 0 = none. None by default: a limit makes results depend on
  // the machine's load; the runs report the solves that exceed a cycle's period instead.
  double time_limit = 0;
  // Ipopt's Hessian (docs/ipopt-hessian.md): gauss_newton_costs (sigma times the costs' Gauss-Newton
  // Hessian, the multipliers unused), lagrangian_gn (+ the rows' Gauss-Newton part), exact (the
  // Lagrangian's Hessian), limited_memory (Ipopt's quasi-Newton, eval_h unused). SLSQP: unused.
  std::string hessian = "exact";       // chosen by the measurements in docs/ipopt-hessian.md
  std::map<std::string, Value> ipopt;  // ipopt.<option> = value, any of Ipopt's registered options
  SlsqpParams slsqp;
};
void solver_keys(KeyVisitor& v, SolverParams& p);

class Solver {
 public:
  virtual ~Solver() = default;
  virtual const char* name() const = 0;
  // Solves from the warm start x (the previous cycle's solution); x is overwritten with the result.
  virtual SolveStats solve(Problem& p, Vec7& x) = 0;
  // Forgets warm-start data (a new run).
  virtual void reset() = 0;
};

// A registered NLP backend (util/registry.hpp): its name is solver.backend's value. Each registers
// itself in its own file (core/solver_NAME.cpp). make throws InputError when the backend cannot
// honour its options (an Ipopt option value this build does not have, e.g. linear_solver = ma57,
// is found by a probe solve there, before any run, and without the probe writing Ipopt's
// output_file).
struct SolverDef {
  static constexpr const char* kKind = "solver backend";
  const char* name;
  std::unique_ptr<Solver> (*make)(const SolverParams& p);
};

// The backend of p.backend (InputError for an unregistered one).
std::unique_ptr<Solver> solver_make(const SolverParams& p);
// "" if name is one of Ipopt's registered options and v a valid value for it, else why not.
std::string ipopt_option_check(const std::string& name, const Value& v);

}  // namespace sa

#pragma once
// The solver interface: a backend takes the assembled Problem and the previous solution and
// returns the next joint state. Backends keep their own warm-start data between cycles.
#include <memory>
#include <string>

#include "core/problem.hpp"
#include "util/config.hpp"

namespace sa {

struct SolveStats {
  bool ok = false;        // converged; otherwise the controller must not use x
  std::string status;     // backend's word for the outcome, e.g. "success", "max_iter", "time_limit"
  int iterations = 0;
  double cost = 0;        // at the returned x
  double violation = 0;   // max constraint/bound violation at the returned x
};

// Limits every backend honours, read from the config (solver.*).
struct SolverLimits {
  int max_iter = 100;
  double time_limit = 0.02;  // s of thread CPU time per solve: one 50 Hz cycle
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual const char* name() const = 0;
  // Solves from the warm start x (the previous cycle's solution); x is overwritten with the result.
  virtual SolveStats solve(Problem& p, Vec7& x) = 0;
  // Forgets warm-start data (a new run).
  virtual void reset() = 0;
};

// The backend named by solver.backend ("ipopt" or "slsqp"), configured from solver.* and its own
// section (ipopt.<option> = value, slsqp.<option> = value). Throws InputError on an unknown
// backend or option.
std::unique_ptr<Solver> solver_make(Config& c);

std::unique_ptr<Solver> ipopt_solver_make(const SolverLimits& limits, Config& c);
std::unique_ptr<Solver> slsqp_solver_make(const SolverLimits& limits, Config& c);

}  // namespace sa

#include "core/solver.hpp"

#include "util/error.hpp"

namespace sa {

std::unique_ptr<Solver> solver_make(Config& c) {
  const std::string backend = c.get("solver.backend", std::string("ipopt"), {"ipopt", "slsqp"});
  SolverLimits limits;
  limits.max_iter = c.get("solver.max_iter", limits.max_iter, Range{1, 1e6});
  limits.time_limit = c.get("solver.time_limit", limits.time_limit, kPositive);
  if (backend == "slsqp") return slsqp_solver_make(limits, c);
  return ipopt_solver_make(limits, c);
}

}  // namespace sa

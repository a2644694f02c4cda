#include "grasp/grasp_task.hpp"

namespace sa {

GraspTask::GraspTask(const Arm& arm, int tcp_site, const Vec7& x_home, Config& c)
    : problem(arm, tcp_site) {
  const auto x_n = c.get("task.nominal", std::vector<double>(x_home.begin(), x_home.end()), kAnyNumber, kArmDof);
  nominal.x_n = Eigen::Map<const Vec7>(x_n.data());
  const auto omega = c.get("task.omega", std::vector<double>{1e2, 1e1, 1.0}, kNonNegative, 3);
  smooth.omega = {omega[0], omega[1], omega[2]};

  problem.add_cost(eff_pos, c.get("task.rho.eff_pos", 1e4, kNonNegative));
  problem.add_cost(eff_ori, c.get("task.rho.eff_ori", 1e2, kNonNegative));
  problem.add_cost(nominal, c.get("task.rho.nominal", 1e-2, kNonNegative));
  problem.add_cost(smooth, c.get("task.rho.smooth", 1.0, kNonNegative));
}

}  // namespace sa

#pragma once
// The per-cycle problem (2) with cost (6):
//   x_{t+1} = argmin_x  sum_i rho_i ||phi_i(x)||^2   s.t.  c_j(x) <= 0,  lo <= x <= hi,
// where lo/hi combine the joint position limits with the per-cycle velocity limit
// |x - x_t| <= v_max dt. Every term reads one shared EffFrame per iterate.
//
// Derivatives are analytic: gradient 2 sum rho J^T phi; cost Hessian Gauss-Newton, 2 sum rho J^T J.
// The Lagrangian's Hessian (lagrangian_hessian, Ipopt's eval_h) adds the constraint rows'
// curvature weighted by their multipliers, and in its exact form the costs' second-order term
// (core/curvature.hpp, docs/ipopt-hessian.md).
#include <vector>

#include "core/term.hpp"

namespace sa {

// What the Lagrangian's Hessian holds (solver.hessian):
//   CostsGaussNewton:      sigma 2 sum rho J^T J, the multipliers unused;
//   LagrangianGaussNewton: + sum_j lambda_j (row j's outer part: its Gauss-Newton part);
//   Exact:                 + the rows' second-order part and the costs' sigma 2 sum rho phi . d^2 phi.
enum class HessianForm { CostsGaussNewton, LagrangianGaussNewton, Exact };

class Problem {
 public:
  // Terms are owned by the caller and outlive the problem; their goals may change between solves.
  Problem(const Arm& arm, int eff_site);

  // rho <= 0 turns the term off.
  void add_cost(const Term& t, double rho);
  void add_constraint(const Term& t);

  // Bounds for this cycle: position limits intersected with x_prev +- v_max dt.
  void set_bounds(const Vec7& x_prev, double dt);
  const Vec7& lo() const { return lo_; }
  const Vec7& hi() const { return hi_; }

  // Call after the goals were set and before solving: sizes the buffers for the terms' rows as
  // they are now (Term::dim() may change between cycles; a cost's too). Grows capacity
  // geometrically, so the hot loop allocates only when the rows outgrow every earlier cycle's.
  // Rows must not change from here to the end of the solve: eval() throws std::logic_error if they did.
  void prepare();
  int n_constraints() const { return m_; }

  // Evaluates kinematics once and every term at x; repeated calls at the same x are free.
  void eval(const Vec7& x);
  double cost() const { return cost_; }
  const Vec7& gradient() const { return grad_; }
  const Mat7& hessian() const { return hess_; }  // Gauss-Newton, of the cost only
  Eigen::Ref<const VecX> g() const { return g_.head(m_); }
  Eigen::Ref<const TermJac> g_jac() const { return g_jac_.topRows(m_); }
  double violation() const;  // max(0, max_j c_j(x)) at the last eval
  // sigma d^2 f + sum_j lambda_j d^2 c_j at the last eval, in the given form (lambda: n_constraints()
  // multipliers). A term without analytic curvature (Term::curvature false) gets it from central
  // differences of its analytic Jacobian (14 kinematics evaluations).
  const Mat7& lagrangian_hessian(double sigma, Eigen::Ref<const VecX> lambda, HessianForm form);

  const EffFrame& frame() const { return frame_; }
  const Arm& arm() const { return arm_; }

 private:
  void prepared_check() const;
  struct Weighted {
    const Term* term;
    double rho;
  };
  const Arm& arm_;
  ArmKin kin_;
  int site_;
  std::vector<Weighted> costs_;
  std::vector<const Term*> constraints_;
  Vec7 lo_, hi_;

  EffFrame frame_;
  bool evaluated_ = false;
  double cost_ = 0;
  Vec7 grad_;
  Mat7 hess_, lag_;
  ArmKin kin_fd_;  // kinematics at the differenced states, so kin_ keeps the iterate's
  EffFrame frame_fd_;
  int m_ = 0;
  VecX phi_, g_;       // scratch residuals, constraint values (capacity >= m_)
  TermJac J_, g_jac_;  // scratch Jacobian, constraint Jacobian
  VecX phi_fd_;        // scratch for the differenced curvature (capacity >= every term's rows)
  TermJac J_fd_;
  // d/dx (J^T w) of t by central differences of its analytic Jacobian, symmetrised, into H.
  void add_differenced_curvature(const Term& t, Eigen::Ref<const VecX> w, Mat7& H);
};

}  // namespace sa

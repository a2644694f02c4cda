#include "grasp/goal_predictor.hpp"

#include <algorithm>
#include <cmath>

namespace sa {

void predictor_keys(KeyVisitor& v, PredictorParams& p) {
  v.choice(p.rule,
           {"task.predictor", "",
            "the goal prediction the policies use (blending, hindsight): maxent (Javdani et al.'s MaxEnt IOC update) "
            "or closest (the paper's rule)"},
           {"maxent", "closest"});
  v.number(p.cap,
           {"task.predictor_cap", "1",
            "maxent: the largest probability of any goal (0.99: Javdani et al., ada_assistance_policy GoalPredictor)"},
           Range{0.5, 1.0});
}

GoalPredictor::GoalPredictor(const std::string& rule, double cap)
    : maxent_(rule == "maxent"), log_cap_(std::log(cap)) {}

void GoalPredictor::reset() {
  logp_.clear();
  p_.clear();
  restart_ = true;
  predicted_ = -1;
  confidence_ = 0;
}

double GoalPredictor::entropy() const {
  double h = 0;
  for (double q : p_)
    if (q > 0) h -= q * std::log(q);
  return h;
}

int GoalPredictor::update(const OperatorView& v, int held, const Vec3& phi, const double* advantage) {
  const std::size_t n = v.objects.size();
  if (p_.size() != n) p_.assign(n, 0.0), logp_.assign(n, 0.0);  // the first cycle only
  if (held >= 0) {
    std::fill(p_.begin(), p_.end(), 0.0);
    p_[static_cast<std::size_t>(held)] = 1;
    restart_ = true;
    confidence_ = 1;
    return predicted_ = held;
  }
  int m = 0;
  for (std::size_t k = 0; k < n; ++k) m += !v.placed[k];
  if (m == 0) {
    std::fill(p_.begin(), p_.end(), 0.0);
    confidence_ = 0;
    return predicted_ = -1;
  }
  if (!maxent_ || !advantage) {
    int best = -1;
    double d1 = INFINITY, d2 = INFINITY;
    for (std::size_t k = 0; k < n; ++k) {
      if (v.placed[k]) continue;
      const double d = (v.objects[k] - phi).norm();
      if (d < d1) d2 = d1, d1 = d, best = static_cast<int>(k);
      else if (d < d2) d2 = d;
    }
    std::fill(p_.begin(), p_.end(), 0.0);
    p_[static_cast<std::size_t>(best)] = 1;
    confidence_ = std::isfinite(d2) && d2 > 0 ? 1 - d1 / d2 : 1.0;
    return predicted_ = best;
  }
  // MaxEnt IOC: uniform at a (re)start, then the evidence of the operator's action.
  for (std::size_t k = 0; k < n; ++k) {
    if (v.placed[k]) logp_[k] = -INFINITY;
    else
      logp_[k] = (restart_ || !std::isfinite(logp_[k]) ? -std::log(static_cast<double>(m)) : logp_[k]) - advantage[k];
  }
  restart_ = false;
  double top = -INFINITY;
  bool nan = false;
  for (std::size_t k = 0; k < n; ++k) top = std::max(top, logp_[k]), nan = nan || std::isnan(logp_[k]);
  // Evidence that rules out every goal (each advantage infinite: a point beyond the range of
  // doubles, e.g. operator.gain = 1e300) or is no number tells nothing: the uniform prior again.
  if (nan || top == -INFINITY) {
    top = -std::log(static_cast<double>(m));
    for (std::size_t k = 0; k < n; ++k)
      if (!v.placed[k]) logp_[k] = top;
  }
  double z = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (!v.placed[k]) z += std::exp(logp_[k] - top);
  // z >= 1: m > 0 goals are not placed, and the top one adds exp(0).
  // cppcheck-suppress invalidFunctionArg
  const double log_z = top + std::log(z);
  int arg = -1;
  for (std::size_t k = 0; k < n; ++k) {
    if (v.placed[k]) continue;
    logp_[k] -= log_z;
    if (arg < 0 || logp_[k] > logp_[static_cast<std::size_t>(arg)]) arg = static_cast<int>(k);
  }
  // The cap: the excess of the largest spread evenly, in probability, over the others.
  const std::size_t a = static_cast<std::size_t>(arg);
  if (m > 1 && logp_[a] > log_cap_) {
    const double per = (std::exp(logp_[a]) - std::exp(log_cap_)) / (m - 1);
    for (std::size_t k = 0; k < n; ++k)
      if (!v.placed[k] && k != a) logp_[k] = std::log(std::exp(logp_[k]) + per);
    logp_[a] = log_cap_;
  }
  double p1 = 0, p2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    p_[k] = v.placed[k] ? 0.0 : std::exp(logp_[k]);
    if (k == a) continue;
    p2 = std::max(p2, p_[k]);
  }
  p1 = p_[a];
  confidence_ = m > 1 ? p1 - p2 : 1.0;
  return predicted_ = arg;
}

}  // namespace sa

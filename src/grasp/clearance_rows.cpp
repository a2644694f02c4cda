#include "grasp/clearance_rows.hpp"

#include <algorithm>

namespace sa {

namespace {

// Distance beyond d_i within which a pair joins the first round, m: more than the gripper moves
// in a cycle at the gamepad's speed (5 mm), so a re-solve is rare.
constexpr double kNear = 0.01;
constexpr int kMaxRounds = 4;

}  // namespace

void damper_keys(KeyVisitor& v, DamperParams& p) {
  v.number(p.d_s,
           {"task.clearance.d_safe", "m", "the whole arm's clearance never given up (Kanehiro's velocity damper, d_s)"},
           Range{0.0, 0.2});
  v.number(p.d_i, {"task.clearance.d_influence", "m", "the clearance where the velocity damper begins, d_i"},
           Range{0.005, 0.5});
  v.number(p.xi,
           {"task.clearance.xi", "m/s", "the approach speed the damper allows at d_influence, falling to 0 at d_safe"},
           kPositive);
}

ClearanceRows::ClearanceRows(const DamperParams& p, double dt) : p_(p), dt_(dt) { term_.set = &work_; }

void ClearanceRows::bounds() {
  d_t_.clear();
  for (ClearancePair& k : cand_.pairs) {
    d_t_.push_back(k.d_lo);  // the clearance at x_t
    k.d_lo = damper_bound(k.d_lo, p_, dt_);
  }
}

SolveStats ClearanceRows::solve(Problem& p, Solver& s, Vec7& x) {
  work_.spheres = cand_.spheres;
  work_.shapes = cand_.shapes;
  work_.pairs.clear();
  in_.assign(cand_.pairs.size(), 0);
  // The first round: the pairs near the damper's zone at x_t (lo is below the clearance there).
  for (std::size_t i = 0; i < cand_.pairs.size(); ++i) {
    if (d_t_[i] < p_.d_i + kNear) {
      work_.pairs.push_back(cand_.pairs[i]);
      in_[i] = 1;
    }
  }
  // Then every candidate the solution comes within the tolerance of.
  return working_set_solve(
      p, s, x,
      [&](const EffFrame& f) {
        int added = 0;
        Vec3 c, n;
        for (std::size_t i = 0; i < cand_.pairs.size(); ++i) {
          const ClearancePair& k = cand_.pairs[i];
          if (in_[i] || pair_clearance(f, cand_, k, c, n) >= k.d_lo + kActiveTol) continue;
          work_.pairs.push_back(k);
          in_[i] = 1;
          ++added;
        }
        return added;
      },
      rounds_, kMaxRounds);
}

void ClearanceRows::activity(const Problem& p, int& rows, int& active) const {
  rows = term_.dim();
  active = 0;
  Vec3 c, n;
  for (const ClearancePair& k : work_.pairs) active += pair_clearance(p.frame(), work_, k, c, n) < k.d_lo + kActiveTol;
}

}  // namespace sa

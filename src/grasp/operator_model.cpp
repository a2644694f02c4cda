#include "grasp/operator_model.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <optional>

#include "grasp/operator_profile.hpp"

namespace sa {

void operator_keys(KeyVisitor& v, OperatorParams& p) {
  v.choice(p.profile,
           {"operator.profile", "",
            "the simulated operator (docs/grasping.md \"Operator profiles\"): the defaults of its keys below"},
           operator_profile_names());
  // A key whose default is the profile's.
  const auto profiled = [&](double& f, const Key& k, const Range& r) {
    std::optional<double> o;
    v.number(o, k, r, "operator.profile");
    if (o) f = *o;
  };
  profiled(p.delay, {"operator.delay", "s", "reaction time: a decision reaches the robot this much later"},
           Range{0, 2});
  profiled(p.sigma_lateral,
           {"operator.sigma_lateral", "m",
            "per thing and trial: how wrong the operator judges its position across the view"},
           kNonNegative);
  profiled(p.sigma_depth,
           {"operator.sigma_depth", "m", "per thing and trial: how wrong along the view direction (depth)"},
           kNonNegative);
  profiled(p.sigma_motor, {"operator.sigma_motor", "1", "signal-dependent stick noise, per unit deflection"},
           kNonNegative);
  profiled(p.fitts_b, {"operator.fitts_b", "s/bit", "Fitts' law slope b: the closed-loop gain is ln 2 / b"}, kPositive);
  profiled(p.tau, {"operator.tau", "s", "steering law near solids: |v| <= W_eff / tau, W_eff = 2 (clearance - margin)"},
           kPositive);
  profiled(p.k_margin,
           {"operator.k_margin", "1", "the margin kept from solids, in spreads of the clearance's misjudgement"},
           kNonNegative);
  profiled(p.rho_0, {"operator.rho_0", "1", "reliance on the assistance at the start (from being told it exists)"},
           kFraction);
  profiled(p.eta, {"operator.eta", "1", "reliance's learning rate: rho <- rho + eta (outcome - rho)"}, kFraction);
  profiled(p.p_noise,
           {"operator.p_noise", "1", "noisy pilot: per axis and cycle, the probability of a random deflection"},
           kFraction);
  profiled(p.p_lag,
           {"operator.p_lag", "1", "laggy pilot: per cycle, the probability of repeating the previous command"},
           Range{0, 0.99});
  v.number(p.latency, {"operator.latency", "s", "display and transmission delay, on top of the reaction time"},
           Range{0, 5});
  v.number(p.wait_latency,
           {"operator.wait_latency", "s", "from this latency on the operator moves and waits (Ferrell 1965)"},
           kPositive);
  v.number(p.move_time, {"operator.move_time", "s", "one move of move-and-wait"}, kPositive);
  v.number(p.v_max, {"operator.v_max", "m/s", "speed at full stick deflection"}, kPositive);
  v.number(p.dead_zone, {"operator.dead_zone", "1", "the gamepad's dead zone, as a share of full deflection"},
           Range{0, 0.9});
  v.number(p.sigma_tremor, {"operator.sigma_tremor", "1", "stick noise independent of the signal"}, kNonNegative);
  v.number(p.sigma_look, {"operator.sigma_look", "m", "noise of each look, per cycle"}, kNonNegative);
  v.number(p.eta_margin,
           {"operator.eta_margin", "1",
            "per collision the margin's gain gamma <- gamma + eta_margin (margin_gain_max - gamma) (assumed, swept)"},
           kFraction);
  v.number(p.margin_gain_max,
           {"operator.margin_gain_max", "1",
            "the most collisions raise the margin to, in multiples of k_margin sigma (assumed)"},
           Range{1, 10});
  v.number(p.backoff_time,
           {"operator.backoff_time", "s",
            "after a protective stop, the longest the operator backs away along the contact's normal"},
           kNonNegative);
  v.number(p.stall_time,
           {"operator.stall_time", "s",
            "coming down to an object or over it, how long the operator goes on without getting closer before "
            "it re-aims and pushes the stick fully (assumed)"},
           kPositive);
  v.choice(p.told,
           {"operator.told", "",
            "whether the operator is told the robot assists: what the arbiter declares, or given (the same for every "
            "mode of a comparison); told none, it keeps rho = 0"},
           {"arbiter", "assists", "none"});
  v.number(p.tol_grasp,
           {"operator.tol_grasp", "m", "lateral error the grasp tolerates, fingers across the narrow side"}, kPositive);
  v.number(p.tol_fine, {"operator.tol_fine", "m", "the finest alignment the operator aims for"}, kPositive);
  v.number(p.tol_coarse, {"operator.tol_coarse", "m", "alignment for waypoints in free space"}, kPositive);
  v.number(p.approach_height, {"operator.approach_height", "m", "tcp above the object's centre before coming down"},
           kPositive);
  v.number(p.grasp_offset, {"operator.grasp_offset", "m", "tcp above the object's centre when closing"},
           Range{-0.05, 0.05});
  v.number(p.carry_height, {"operator.carry_height", "m", "tcp above the table while carrying"}, kPositive);
  v.number(p.release_height, {"operator.release_height", "m", "tcp above the bin's rim when opening"}, kPositive);
  v.number(p.close_time, {"operator.close_time", "s", "wait after pressing close"}, kNonNegative);
  v.number(p.open_time, {"operator.open_time", "s", "wait after opening"}, kNonNegative);
  v.number(p.lift_check, {"operator.lift_check", "m", "lift after which the operator checks the object came along"},
           kPositive);
  v.number(p.tol_askew,
           {"operator.tol_askew", "m",
            "after lifting, the held object's offset from the gripper's axis beyond which the operator puts it down "
            "and grasps again (assumed)"},
           kPositive);
  v.integer(p.max_attempts, {"operator.max_attempts", "1", "attempts per object, then it is skipped"}, Range{1, 100});
  v.choice(p.controls,
           {"operator.controls", "",
            "what the gamepad commands: the three translations (the paper) or also the gripper's yaw (a second stick)"},
           {"translation", "translation_yaw"});
  v.number(p.omega_max, {"operator.omega_max", "rad/s", "yaw rate at full deflection of the yaw stick (assumed)"},
           kPositive);
  v.number(p.tol_yaw,
           {"operator.tol_yaw", "rad",
            "the yaw error the operator accepts before it comes down and closes (assumed, swept)"},
           kPositive);
}

OperatorModel::OperatorModel(const OperatorParams& p, const GraspScene& s, std::vector<int> order, double dt,
                             std::uint64_t seed, const AssistanceMeasure& a, const Vec3& view_axis, int static_shapes,
                             const OperatorRoute& route, bool told_assists)
    : p_(p),
      s_(s),
      order_(std::move(order)),
      dt_(dt),
      k_fitts_(std::log(2.0) / p.fitts_b),
      a_(a),
      w_(view_axis.normalized()),
      rng_(seed),
      pilot_(p.p_noise, p.p_lag, p.controls == "translation_yaw" ? 4 : 3),
      rho_(told_assists ? p.rho_0 : 0.0),
      told_assists_(told_assists),
      yaw_ctl_(p.controls == "translation_yaw"),
      route_(route) {
  bias_.resize(s.objects.size());
  given_up_.assign(s.objects.size(), 0);
  for (Vec3& b : bias_) b = bias(p_.sigma_lateral, p_.sigma_depth);
  static_bias_.resize(static_cast<std::size_t>(std::max(0, static_shapes)));
  for (Vec3& b : static_bias_) b = bias(p_.sigma_lateral, p_.sigma_depth);
  // The route's solids as it sees them: each off by its own bias.
  for (RouteSolid& so : route_.solids) {
    const Vec3 e = bias(p_.sigma_lateral, p_.sigma_depth);
    so.c += e.head<2>();
    so.top += e.z();
  }
  n_static_ = route_.solids.size();
  seen_ = route_.solids;
  seen_.resize(n_static_ + s.objects.size());
  fifo_.resize(static_cast<std::size_t>(std::lround((p_.delay + p_.latency) / dt_)));
  target_ = order_.empty() ? -1 : order_[0];
  next_ = 1;
  if (target_ < 0) phase_ = Phase::Done;
}

const char* OperatorModel::phase_name(Phase p) {
  switch (p) {
    case Phase::Approach: return "approach";
    case Phase::Descend: return "descend";
    case Phase::Close: return "close";
    case Phase::Lift: return "lift";
    case Phase::Carry: return "carry";
    case Phase::Release: return "release";
    case Phase::Done: return "done";
    case Phase::Stopped: return "stopped";
  }
  return "?";
}

int OperatorModel::target() const { return phase_ == Phase::Done ? -1 : target_; }

Vec3 OperatorModel::bias(double lateral, double depth) {
  // Two directions across the view and the view itself.
  Vec3 u = w_.cross(Vec3::UnitZ());
  if (u.norm() < 1e-6) u = w_.cross(Vec3::UnitX());
  u.normalize();
  const Vec3 v = w_.cross(u);
  const double a = n01_(rng_), b = n01_(rng_), c = n01_(rng_);
  return lateral * (a * u + b * v) + depth * c * w_;
}

double OperatorModel::sigma_perc(const Vec3& n) const {
  const double c2 = std::pow(n.dot(w_), 2);
  const double s2 = p_.sigma_lateral * p_.sigma_lateral * (1 - c2) + p_.sigma_depth * p_.sigma_depth * c2;
  if (std::isfinite(s2)) return std::sqrt(s2);
  // The squares of a spread of 1e300 m overflow (and inf * 0 made the margin NaN): hypot does not.
  return std::hypot(p_.sigma_lateral * std::sqrt(std::max(0.0, 1 - c2)), p_.sigma_depth * std::sqrt(std::max(0.0, c2)));
}

// The draws are named: the arguments of one call are evaluated in an unspecified order (gcc right
// to left, clang left to right), so Vec3(n01_(rng_), ...) gave one seed other trials under clang.
// z, y, x is gcc's order, the one the reference results were recorded in.
Vec3 OperatorModel::look_error() {
  const double z = n01_(rng_), y = n01_(rng_), x = n01_(rng_);
  return p_.sigma_look * Vec3(x, y, z);
}

Vec3 OperatorModel::perceived_object(const OperatorView& v, int k) { return v.objects[k] + bias_[k] + look_error(); }

Vec3 OperatorModel::velocity_to(const Vec3& from, const Vec3& goal, double room, const Vec3& n, bool grasp) const {
  Vec3 v = k_fitts_ * (goal - from);
  if (push_ && v.norm() > 0) v *= p_.v_max / v.norm();  // held off: the stick pushed fully towards the goal
  // Steering law in its local form, v = W_eff / tau over a tunnel W_eff = 2 room wide, with a
  // creep speed of a tenth of v_max so the operator never stalls. At a grasp the tunnel is at
  // least the grasp's tolerance wide: the grasp itself brings the fingers near the neighbours.
  const double tunnel = grasp ? std::max(room, p_.tol_grasp) : room;
  const double cap = push_ ? p_.v_max : std::min(p_.v_max, std::max(0.1 * p_.v_max, 2 * tunnel / p_.tau));
  const double s = v.norm();
  if (s > cap) v *= cap / s;
  // Its reaction: towards the solid no faster than it can stop within room after it reacts (the
  // robot stops within a cycle of the released stick); inside its margin it backs off. At a grasp
  // it does not back off, but closes only as fast as it could stop within the clearance it
  // perceives (its margin set aside, at most tol_grasp): on a solid it sees touching, not at all.
  const double react = p_.delay + p_.latency + dt_;
  const double stop = grasp ? std::max(room, std::min(c_perc_, p_.tol_grasp)) : room;
  const double lo = stop >= 0 ? -stop / react : std::min(p_.v_max, -k_fitts_ * stop);
  const double vn = v.dot(n);
  if (vn < lo) v += (lo - vn) * n;
  const double m = v.norm();
  if (m > p_.v_max) v *= p_.v_max / m;
  return v;
}

Vec3 OperatorModel::route_to(const OperatorView& v, const Vec3& tcp, const Vec3& goal, double depth, int held) {
  // Close above the goal the way down is the descent's (the goal's neighbours are what it picks
  // its object from); elsewhere over the tallest solid under the straight path, by its margin.
  const Eigen::Vector2d a = tcp.head<2>(), b = goal.head<2>();
  if ((b - a).norm() < p_.tol_coarse) return goal;
  for (std::size_t k = 0; k < s_.objects.size(); ++k) {
    RouteSolid& so = seen_[n_static_ + k];
    const int kk = static_cast<int>(k);
    if (kk == target_ || kk == held || v.placed[k]) {
      so.top = -INFINITY;
      continue;
    }
    const GraspObject& o = s_.objects[k];
    const Vec3 p = v.objects[k] + bias_[k];
    so.c = p.head<2>();
    so.r = o.half.head<2>().norm();
    so.top = p.z() + o.half.z();
  }
  const double m = (1 - delegated()) * gamma_ * p_.k_margin * sigma_perc(Vec3::UnitZ());
  const double pass = route_top(seen_, a, b, route_.side + m) + m + depth;
  if (!(pass > goal.z())) return goal;
  const double z = pass + 0.5 * p_.tol_coarse;
  // Up first, then over (and down once the rest of the way is clear).
  return tcp.z() < pass ? Vec3(tcp.x(), tcp.y(), z) : Vec3(goal.x(), goal.y(), z);
}

double OperatorModel::grasp_tolerance(const OperatorView& v) const {
  const GraspObject& o = s_.objects[target_];
  const double psi = grasp_misalignment(o, v.object_rot[target_], v.tcp_yaw);
  const double a = std::min(o.half.x(), o.half.y()), b = std::max(o.half.x(), o.half.y());
  return std::max(p_.tol_fine, p_.tol_grasp - (a * std::cos(psi) + b * std::sin(psi) - a));
}

double OperatorModel::yaw_to(const OperatorView& v) {
  // The grasp's yaw as the task defines it (the least turn, near home); a cylinder has none.
  e_yaw_ = 0;
  const GraspObject& o = s_.objects[target_];
  if (!yaw_ctl_ || o.cylinder) return 0;
  const double goal = gripper_yaw(grasp_rotation(o, v.object_rot[target_], v.tcp_yaw, route_.yaw_home));
  e_yaw_ = std::remainder(goal - v.tcp_yaw, 2 * M_PI);
  return std::clamp(k_fitts_ * e_yaw_, -p_.omega_max, p_.omega_max);
}

void OperatorModel::next_object(const OperatorView& v) {
  attempts_ = 0;
  put_down_ = false;
  phase_ = Phase::Approach;
  while (next_ < order_.size() && v.placed[order_[next_]]) ++next_;
  if (next_ < order_.size()) {
    target_ = order_[next_++];
    return;
  }
  // Through the colour order, it looks over the table once more, as a person does before calling
  // it done: an object that is not in the bin after all (a drop that did not land, one knocked out)
  // is gone for again, in the order, unless it has given up on it.
  for (int k : order_)
    if (!v.placed[k] && !given_up_[k]) {
      target_ = k;
      return;
    }
  phase_ = Phase::Done;
  target_ = -1;
}

Vec3 OperatorModel::drop_point(const OperatorView& v) {
  // A person does not drop every object on the same spot: of the four quarters of the bin, the
  // one whose nearest object already inside is farthest (as perceived; ties: the first).
  const Vec3 c = 0.5 * (s_.bin_lo + s_.bin_hi), q = 0.25 * (s_.bin_hi - s_.bin_lo);
  Vec3 best = c;
  double best_free = -1;
  for (const Vec3& spot : {Vec3(c.x() - q.x(), c.y() - q.y(), 0), Vec3(c.x() + q.x(), c.y() - q.y(), 0),
                           Vec3(c.x() - q.x(), c.y() + q.y(), 0), Vec3(c.x() + q.x(), c.y() + q.y(), 0)}) {
    double free = 1e9;
    for (std::size_t k = 0; k < v.objects.size(); ++k) {
      if (static_cast<int>(k) == target_) continue;
      const Vec3 p = perceived_object(v, static_cast<int>(k));
      const bool in_bin = (p.head<2>().array() > s_.bin_lo.head<2>().array()).all() &&
                          (p.head<2>().array() < s_.bin_hi.head<2>().array()).all() && p.z() < s_.table_z + 0.1;
      if (in_bin) free = std::min(free, (p - spot).head<2>().norm());
    }
    if (free > best_free + 1e-9) {
      best_free = free;
      best = spot;
    }
  }
  return best;
}

void OperatorModel::to_stick(const Vec3& v, double w, OperatorCommand& c) {
  const auto deflect = [&](double a) {
    // The operator pushes past the dead zone it has learned, as soon as it means to move.
    if (std::abs(a) > 0.02) a = std::copysign(p_.dead_zone + (1 - p_.dead_zone) * std::min(1.0, std::abs(a)), a);
    a += n01_(rng_) * (p_.sigma_motor * std::abs(a) + p_.sigma_tremor);
    return std::clamp(a, -1.0, 1.0);
  };
  for (int i = 0; i < 3; ++i) c.stick[i] = deflect(v[i] / p_.v_max);
  if (yaw_ctl_) c.twist = deflect(w / p_.omega_max);
}

// A failed grasp, a drop on the way or a miss of the bin: open and go for the object again, or
// give up on it after max_attempts.
void OperatorModel::retry_or_next(const OperatorView& view) {
  ++failures_;
  grip_ = false;
  put_down_ = false;
  if (attempts_ >= p_.max_attempts) {
    given_up_[target_] = 1;
    next_object(view);
  } else {
    phase_ = Phase::Approach;
    phase_t0_ = view.t;
  }
}

void OperatorModel::trust(const OperatorView& v, double c, double sigma) {
  // An approach closer than the operator would go alone (k_margin sigma) that ends clear
  // (5 mm beyond it, so that noise at the edge is not an approach) is evidence for the
  // assistance; a collision is evidence against it.
  if (!told_assists_) return;  // told it has nothing to rely on
  const double alone = gamma_ * p_.k_margin * sigma;
  if (v.collision) {
    rho_ += p_.eta * (0 - rho_);
    close_ = false;
  } else if (!close_ && c < alone) {
    close_ = true;
  } else if (close_ && c > alone + 0.005) {
    rho_ += p_.eta * (1 - rho_);
    close_ = false;
    ++approaches_;
  }
}

double OperatorModel::perceive(const OperatorView& view) {
  // The clearance as the operator judges it: off by the nearest solid's bias along n.
  const Vec3* b = nullptr;
  if (view.clearance_object >= 0) b = &bias_[static_cast<std::size_t>(view.clearance_object)];
  else if (view.clearance_shape >= 0 && view.clearance_shape < static_cast<int>(static_bias_.size()))
    b = &static_bias_[static_cast<std::size_t>(view.clearance_shape)];
  c_perc_ = std::max(0.0, view.clearance - (b ? view.clearance_n.dot(*b) : 0.0) + p_.sigma_look * n01_(rng_));
  const double sigma = sigma_perc(view.clearance_n);
  trust(view, c_perc_, sigma);
  if (view.collision) gamma_ += p_.eta_margin * (p_.margin_gain_max - gamma_);  // it learns from the stop
  m_req_ = (1 - delegated()) * gamma_ * p_.k_margin * sigma;
  return c_perc_ - m_req_;  // half the tunnel
}

void OperatorModel::enter(Phase ph, double t) {
  phase_ = ph;
  phase_t0_ = t;
  push_ = false;
  held_off_reset(t);
}

void OperatorModel::held_off_reset(double t) {
  best_e_ = INFINITY;
  best_t_ = t;
}

bool OperatorModel::held_off(double d, double t) {
  if (d < best_e_ - p_.tol_fine) {
    best_e_ = d;
    best_t_ = t;
  }
  return t - best_t_ > p_.stall_time;
}

void OperatorModel::re_aim(const Vec3& n) {
  // Its aim moved away from the solid it came up against (the horizontal part of n, from the solid
  // to the robot), by the lateral error the grasp tolerates.
  Vec3 h(n.x(), n.y(), 0);
  if (h.norm() > 1e-6) bias_[static_cast<std::size_t>(target_)] += p_.tol_grasp * h.normalized();
}

Vec3 OperatorModel::seen_offset(const OperatorView& v) const {
  Vec3 seen = v.objects[target_] - v.tcp;
  seen.z() = 0;
  return seen;
}

void OperatorModel::correct_aim(const Vec3& perceived, const Vec3& tcp, const Vec3& seen) {
  Vec3 off = perceived - (tcp + seen);  // where it judged the object less where it saw it
  off.z() = 0;
  bias_[static_cast<std::size_t>(target_)] -= off;
}

void OperatorModel::begin_stop(const OperatorView& view) {
  // It stops, and what it had sent before goes with the stop.
  if (phase_ != Phase::Stopped) {
    resume_ = phase_;
    stop_t0_ = view.t;
  }
  // A collision on the way down to the object says where its aim is off: it goes back above the
  // object with its aim moved away from what it touched (the contact normal's horizontal part, by
  // the lateral error the grasp tolerates), instead of coming down on the same spot.
  if (resume_ == Phase::Descend && target_ >= 0 && !put_down_) {
    resume_ = Phase::Approach;
    re_aim(view.contact_n);
  }
  phase_ = Phase::Stopped;
  backoff_t0_ = -1;
  stop_n_ = view.contact_n;
  ++stops_;
  for (OperatorCommand& f : fifo_) {
    f.stick.setZero();
    f.twist = 0;
    f.grip = grip_;
  }
}

bool OperatorModel::fell_off(const OperatorView& view, const Vec3& obj) {
  // Below the table top it fell off the table (on the way down to it too): out of reach, it gives
  // up on it.
  if (obj.z() >= s_.table_z) return false;
  attempts_ = p_.max_attempts;
  retry_or_next(view);
  return true;
}

OperatorModel::Motion OperatorModel::approach(const OperatorView& view, const Vec3& tcp, double room) {
  grip_ = false;
  const Vec3 obj = perceived_object(view, target_);
  if (fell_off(view, obj)) return {};
  const Vec3 goal = obj + Vec3(0, 0, p_.approach_height);
  const Vec3 e = goal - tcp;
  // Over the object's surroundings the grasp itself brings the fingers near its neighbours:
  // there it keeps its margin without backing off, as in the descent (velocity_to's grasp).
  const bool near = e.head<2>().norm() < route_.side;
  // After putting an askew grasp down it first rises straight up from it, the open fingers clear
  // of its neighbours, and aims again from above.
  if (rise_ && tcp.z() > goal.z() - p_.tol_coarse) {
    rise_ = push_ = false;
    held_off_reset(view.t);
  }
  const Vec3 to = rise_ ? Vec3(tcp.x(), tcp.y(), goal.z()) : route_to(view, tcp, goal, route_.depth, -1);
  Motion m{velocity_to(tcp, to, room, view.clearance_n, near), yaw_to(view)};
  if (rise_) {  // held on the way up for stall_time (an assistance pulling it back down): it pushes
    if (held_off((to - tcp).norm(), view.t)) push_ = true;
    return m;
  }
  // Above the object is above it at any height up to the approach point's: a tool that is already
  // lower (brought there by the assistance, or by a failed grasp) comes down from where it is.
  if (e.head<2>().norm() < grasp_tolerance(view) + capture() && e.z() > -p_.tol_coarse && yaw_aligned()) {
    enter(Phase::Descend, view.t);
  } else if (!near) {
    held_off_reset(view.t);
  } else if (held_off(e.norm(), view.t)) {
    // Over the target it does not close on a neighbour it perceives: held off from the point above
    // the object for stall_time, it re-aims away from the nearest solid, as coming down, and
    // pushes the stick fully towards its goal (the robot holds it back: neither the Fitts slowing
    // nor its caution near the tunnel's walls sets its speed; its reaction still bounds closing on
    // a solid) until it comes down again.
    re_aim(view.clearance_n);
    push_ = true;
    held_off_reset(view.t);
  }
  return m;
}

OperatorModel::Motion OperatorModel::descend(const OperatorView& view, const Vec3& tcp, double room) {
  if (put_down_) {  // an askew grasp: down to where it closed, still holding, then open
    grip_ = true;
    const Vec3 goal(hold_xy_.x(), hold_xy_.y(), lift_z0_);
    Motion m{velocity_to(tcp, goal, room, view.clearance_n, true), 0};
    if ((goal - tcp).norm() < p_.tol_grasp) enter(Phase::Release, view.t);
    return m;
  }
  grip_ = false;
  const Vec3 obj = perceived_object(view, target_);
  if (fell_off(view, obj)) return {};
  Vec3 goal = obj + Vec3(0, 0, p_.grasp_offset);
  // It brings the open fingertips down to the table, not onto it.
  goal.z() = std::max(goal.z(), s_.table_z + route_.depth + p_.tol_grasp);
  Motion m{velocity_to(tcp, goal, room, view.clearance_n, true), yaw_to(view)};
  const Vec3 e = goal - tcp;
  const double d = std::hypot(std::max(0.0, e.head<2>().norm() - capture()), e.z());
  // Down beside the object it sees how the object sits between the open fingers, as after the
  // lift.
  const Vec3 seen = seen_offset(view);
  const auto close = [&] {
    enter(Phase::Close, view.t);
    ++attempts_;
    ++attempts_total_;
  };
  if (d < grasp_tolerance(view) && yaw_aligned()) {
    // Off the gripper's axis by more than tol_askew it does not close but corrects its aim by what
    // it saw and goes on: a person does not close on an object it sees against one finger (the
    // grasp would push it over or hold it askew). Once an attempt: corrected and then held off
    // the centre by a solid it sees touching (the re-aim moves it away again), it closes where the
    // grasp tolerance lets it, and the look after the lift judges the grasp (an aim corrected on
    // every look fought the re-aim for 80 s).
    if (seen.norm() > p_.tol_askew && centred_at_ != attempts_total_) {
      centred_at_ = attempts_total_;
      correct_aim(obj, tcp, seen);
      return m;
    }
    close();
  } else if (held_off(d, view.t)) {
    // No closer for stall_time: something holds the tool off where it aims (a solid beside a
    // misjudged object, or the assistance keeping it clear of one). Down at the grasp's height
    // with the object between the fingers within tol_askew (the offset it accepts of a held
    // object), it closes there; else it re-aims: back above the object, the aim moved away from
    // the nearest solid.
    if (std::abs(e.z()) < grasp_tolerance(view) && seen.norm() <= p_.tol_askew && yaw_aligned()) {
      close();
    } else {
      re_aim(view.clearance_n);
      enter(Phase::Approach, view.t);
    }
  }
  return m;
}

void OperatorModel::close_grip(const OperatorView& view, const Vec3& tcp) {
  grip_ = true;
  if (view.t - phase_t0_ < p_.close_time) return;
  enter(Phase::Lift, view.t);
  lift_z0_ = tcp.z();
  obj_z0_ = perceived_object(view, target_).z();
  hold_xy_ = tcp;
}

OperatorModel::Motion OperatorModel::lift(const OperatorView& view, const Vec3& tcp) {
  grip_ = true;
  const Vec3 goal(hold_xy_.x(), hold_xy_.y(), s_.table_z + p_.carry_height);
  Motion m{velocity_to(tcp, goal, 1.0, view.clearance_n), 0};
  if (tcp.z() - lift_z0_ > p_.lift_check) {
    if (perceived_object(view, target_).z() - obj_z0_ > 0.5 * p_.lift_check) {
      // Lifted, it sees how the object hangs between the fingers: its offset from the gripper's
      // axis, judged against the fingers beside it (two things in contact: no depth bias; the
      // look's 2 mm noise is left out against a tolerance of centimetres). Beyond tol_askew the
      // object may slide out on the way: it puts it down and grasps again, its aim corrected by
      // what it saw (while it has attempts left; on the last it carries it as it is).
      const Vec3 seen = seen_offset(view);
      if (seen.norm() > p_.tol_askew && attempts_ < p_.max_attempts) {
        correct_aim(perceived_object(view, target_), tcp, seen);
        put_down_ = true;
        ++askew_;
        enter(Phase::Descend, view.t);
        return m;
      }
      enter(Phase::Carry, view.t);
      drop_ = drop_point(view);
    } else {  // it did not come along: open and try again, or give up on it
      retry_or_next(view);
    }
  }
  return m;
}

OperatorModel::Motion OperatorModel::carry(const OperatorView& view, const Vec3& tcp, double room) {
  grip_ = true;
  const Vec3 goal(drop_.x(), drop_.y(), s_.bin_hi.z() + p_.release_height);
  // What it holds hangs below the tcp.
  const GraspObject& o = s_.objects[target_];
  const double depth = std::max(route_.depth, p_.grasp_offset + o.half.z());
  Motion m{velocity_to(tcp, route_to(view, tcp, goal, depth, target_), room, view.clearance_n), 0};
  if (perceived_object(view, target_).z() < tcp.z() - 0.1) {  // dropped on the way
    retry_or_next(view);
  } else if ((goal - tcp).norm() < p_.tol_coarse && speed_ * (p_.delay + p_.latency) < p_.tol_coarse) {
    // Over the drop spot and slow enough that the opening, reaching the robot after its reaction,
    // still finds the tool there: an object let go in passing is thrown.
    enter(Phase::Release, view.t);
  }
  return m;
}

void OperatorModel::release(const OperatorView& view) {
  grip_ = false;
  const double waited = view.t - phase_t0_;
  if (put_down_) {  // put down askew: once open, it goes for the object again, from above
    if (waited >= p_.open_time) {
      retry_or_next(view);
      rise_ = phase_ == Phase::Approach;
    }
    return;
  }
  if (waited >= p_.open_time && view.placed[target_]) next_object(view);
  else if (waited >= p_.open_time + 1.5) retry_or_next(view);  // it missed the bin: go and get it again
}

OperatorModel::Motion OperatorModel::back_away(const OperatorView& view) {
  if (view.stopped) return {};  // the robot holds
  const double t = view.t;
  if (backoff_t0_ < 0) backoff_t0_ = t;
  if (c_perc_ < m_req_ + 0.5 * p_.tol_fine && t - backoff_t0_ < p_.backoff_time)
    return {std::max(0.1 * p_.v_max, k_fitts_ * (m_req_ + p_.tol_fine - c_perc_)) * stop_n_, 0};
  // Clear: go on where it was, its waits not counting the stop.
  phase_ = resume_;
  phase_t0_ += t - stop_t0_;
  return {};
}

void OperatorModel::move_and_wait(double t, Motion& m) {
  // Under a long latency: a move, then still until its result has come back.
  const bool moving =
      phase_ == Phase::Approach || phase_ == Phase::Descend || phase_ == Phase::Lift || phase_ == Phase::Carry;
  if (!moving || p_.latency < p_.wait_latency) return;
  if (t >= wait_end_) {
    move_end_ = t + p_.move_time;
    wait_end_ = move_end_ + p_.latency + p_.delay;
  } else if (t >= move_end_) {
    m = {};
  }
}

OperatorCommand OperatorModel::send(const Motion& m) {
  // Through the gamepad and the pilot, then the delay line: what reaches the robot now.
  OperatorCommand c;
  c.grip = grip_;
  if (phase_ != Phase::Done) {
    to_stick(m.v, m.w, c);
    c = pilot_.apply(c, rng_);
  }
  if (fifo_.empty()) return c;
  OperatorCommand out = fifo_[fifo_head_];
  fifo_[fifo_head_] = c;
  fifo_head_ = (fifo_head_ + 1) % fifo_.size();
  return out;
}

OperatorCommand OperatorModel::step(const OperatorView& view) {
  const Vec3 tcp = view.tcp + look_error();
  const double room = perceive(view);
  // The tool's speed as it is seen move (motion is judged well; the position's bias cancels).
  if (view.t > 0) speed_ = (view.tcp - tcp_last_).norm() / dt_;
  tcp_last_ = view.tcp;
  e_yaw_ = 0;
  if (view.collision && phase_ != Phase::Done) begin_stop(view);
  if (phase_ != Phase::Done && phase_ != Phase::Carry && phase_ != Phase::Release && phase_ != Phase::Stopped &&
      view.placed[target_])
    next_object(view);  // it ended up in the bin anyway
  Motion m;
  switch (phase_) {
    case Phase::Approach: m = approach(view, tcp, room); break;
    case Phase::Descend: m = descend(view, tcp, room); break;
    case Phase::Close: close_grip(view, tcp); break;
    case Phase::Lift: m = lift(view, tcp); break;
    case Phase::Carry: m = carry(view, tcp, room); break;
    case Phase::Release: release(view); break;
    case Phase::Done: grip_ = false; break;
    case Phase::Stopped: m = back_away(view); break;
  }
  move_and_wait(view.t, m);
  return send(m);
}

}  // namespace sa

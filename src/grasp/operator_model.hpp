#pragma once
// The simulated operator: one model of a person clearing the table with a gamepad, in every mode
// alike (same parameters, same plan, same rules; it never sees the mode). What it does follows
// from what it perceives and from what it has learned of the assistance: the protective margin
// m_A and the capture radius R_c the assistance gave when the robot was probed at the start
// (grasp/assistance_probe.hpp; both 0 in direct control, measured the same way), weighed by its
// reliance rho, which it updates from what it sees happen. The parameters, their values and
// sources: docs/grasping.md "The simulated operator"; profiles: grasp/operator_profile.hpp.
//
// Per 50 Hz cycle:
//  1. Perception (a screen view): every thing's position with a per-trial bias, sigma_lateral
//     across the camera's view direction and sigma_depth along it (depth is the hardest to judge
//     on a screen), plus per-look noise sigma_look; the clearance of the robot to the nearest
//     solid (other than its target and what that rests on) is misjudged by that solid's bias
//     along the clearance direction n, whose spread is sigma_perc(n) = sqrt(sigma_lateral^2 (1 -
//     (n.w)^2) + sigma_depth^2 (n.w)^2).
//  2. Plan (the colour order is known only to the operator): for each object, go above it, come
//     down, close, lift (a grasp that did not lift the object is a failure: open, retry), carry
//     over the emptiest quarter of the bin, open once over it and slow (speed x reaction within
//     tol_coarse), next; through the order, it looks over the table once more and goes again for
//     any object not in the bin (a drop that did not land) it has not given up on. Above an object
//     is above it at any height up to the approach point's: from lower it comes down from there.
//     Down beside the object with the open fingers, it sees how the object sits between them
//     (relative, against the fingers: no depth bias, the look's noise only) and closes only within
//     tol_askew of the gripper's axis; beyond it, it corrects its aim by what it saw (once an
//     attempt) and goes on. Held off there for stall_time with the object within tol_askew, it
//     closes where it is.
//     Lifted, it sees the held object's offset from the axis the same way (an object the closing
//     fingers pushed); beyond tol_askew it puts the object down where it
//     closed, opens, rises straight up and grasps again, its aim at that object corrected by the
//     offset it saw (on the last attempt it carries it as it is).
//  3. Speed. Alignment by Fitts' law, closed loop: v = k e with k = ln 2 / b (an exponential
//     approach from D to within W takes b log2(D/W)); W over an object is what the grasp leaves
//     for the lateral error (tol_grasp with the fingers across the narrow side, less what a box
//     turned by psi sticks out), at least tol_fine, plus rho R_c. Near solids, two bounds: the
//     Accot-Zhai steering law, local form, |v| <= W_eff / tau with the tunnel W_eff = 2 (c -
//     m_req), c the perceived clearance (a creep speed of a tenth of v_max: it never stalls
//     along a solid); and its own reaction: the speed towards the nearest solid is at most what
//     lets it stop within c - m_req after its reaction, v (delay + latency + dt) <= c - m_req
//     (the robot stops within a cycle of the released stick); inside its margin it backs off.
//     Over the target's surroundings and coming down, the grasp itself brings the fingers near
//     its neighbours: there the tunnel is at least tol_grasp wide and inside its margin it does
//     not back off, but it closes on a solid no faster than it could stop within the clearance it
//     perceives, v (delay + latency + dt) <= min(c, tol_grasp): on one it sees touching, not at all.
//     The margin m_req = (1 - rho) gamma k_margin sigma_perc: it delegates its margin as it
//     relies on an assistance that keeps the tool clear (m_A > 0; with m_A = 0 it keeps all of it,
//     whatever rho; none kept at full reliance; assumed, swept), and gamma, 1 at the
//     start, rises after every collision, gamma <- gamma + eta_margin (margin_gain_max - gamma).
//     A route: going over to an object or to the bin, it carries the tool (and what it holds)
//     over the tallest solid it perceives under the straight path (within the gripper's reach to
//     the side plus its margin) by its margin: it climbs first, then goes over, then down.
//  4. Reliance (trust calibration, Lee & Moray 1992, Lee & See 2004): rho <- rho + eta (o - rho),
//     o = 1 after a close approach (c below gamma k_margin sigma_perc, closer than it would go
//     alone) that ended without a collision, o = 0 after a collision; rho starts at rho_0. Told
//     that the robot does not assist (operator.told), it has nothing to rely on: rho = 0 throughout.
//  4b. Protective stop: after a collision the robot holds the command (GraspEnv, the same in
//     every mode); the operator stops (what it had sent before is dropped with the stop), waits
//     while the robot holds and then, its decisions reaching the robot after its reaction time,
//     backs away along the contact's normal until it is outside its margin (at most
//     backoff_time), and goes on with what it was doing; after a collision on the way down to
//     the object it goes back above it, its aim moved away from the contact by tol_grasp; so it
//     does too when coming down, or over the object on its way to the point above it, it has got
//     no closer for stall_time (held off by a solid or by the assistance keeping the arm clear of
//     one): it re-aims away from the nearest solid.
//  5. Gamepad: the velocity becomes stick deflections (v / v_max per axis), signal-dependent
//     motor noise (sigma_motor |a| + sigma_tremor), saturation at 1 and a dead zone.
//  5b. Yaw (operator.controls = "translation_yaw", a second stick): in the approach and the
//     descent it turns the gripper towards the target's grasp yaw (grasp_rotation's, the least
//     turn), Fitts' law closed loop as for position (rate (ln 2 / b) e_yaw, at most omega_max at
//     full deflection), and comes down and closes only within tol_yaw; it holds the yaw in the
//     other phases. With "translation" (the paper) it never turns the gripper.
//  6. Pilots (Reddy, Dragan & Levine 2018, grasp/pilot.hpp): with p_noise an axis's deflection is
//     random; with p_lag the previous command is repeated.
//  7. Delay: what the operator decides reaches the robot delay + latency seconds later; from a
//     latency of wait_latency on, it moves and waits (Ferrell 1965): a move of move_time, then
//     still until it has seen the result (latency + delay).
// Everything comes from one seeded std::mt19937_64.
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "grasp/grasp_scene.hpp"
#include "grasp/pilot.hpp"
#include "util/keys.hpp"

namespace sa {

struct OperatorParams {
  std::string profile = "expert";  // operator.profile: the defaults of the profile's keys
  // The profile's (grasp/operator_profile.hpp); these values are the expert's.
  double delay = 0.25;           // s, reaction time
  double sigma_lateral = 0.003;  // m, per thing and trial, across the view
  double sigma_depth = 0.010;    // m, per thing and trial, along the view
  double sigma_motor = 0.08;     // signal-dependent stick noise, per unit deflection
  double fitts_b = 0.35;         // s/bit
  double tau = 0.3;              // s, steering law |v| <= W_eff / tau
  double k_margin = 2.5;         // the margin kept, in perception spreads
  double rho_0 = 0.2;            // reliance at the start
  double eta = 0.1;              // reliance's learning rate per outcome
  double p_noise = 0;            // per axis and cycle: a random deflection
  double p_lag = 0;              // per cycle: the previous command again
  // The same for every profile.
  double latency = 0;             // s, display and transmission delay
  double wait_latency = 0.3;      // s: move-and-wait from this latency on (Ferrell 1965)
  double move_time = 0.5;         // s, one move of move-and-wait
  double v_max = 0.25;            // m/s at full stick deflection
  double dead_zone = 0.1;         // fraction of full deflection
  double sigma_tremor = 0.02;     // stick noise independent of the signal
  double sigma_look = 0.002;      // m, per cycle: noise of each look
  double eta_margin = 0.5;        // per collision: gamma <- gamma + eta_margin (margin_gain_max - gamma)
  double margin_gain_max = 2;     // the most collisions raise the margin to, in multiples of k_margin sigma
  double backoff_time = 1.0;      // s, the longest it backs away after a protective stop
  double stall_time = 2.0;        // s held off (coming down, or over the object) before it re-aims
  std::string told = "arbiter";   // operator.told: whether it is told the robot assists: "arbiter" (what the arbiter
                                  // declares), "assists", "none"
  double tol_grasp = 0.01;        // m, lateral error the grasp tolerates, fingers across the narrow side
  double tol_fine = 0.003;        // m, the finest alignment the operator aims for
  double tol_coarse = 0.03;       // m, for waypoints in free space (above the bin, above an object)
  double approach_height = 0.14;  // m of the tcp above the object's centre before coming down
  double grasp_offset = 0.006;    // m of the tcp above the object's centre when closing
  double carry_height = 0.22;     // m of the tcp above the table while carrying
  double release_height = 0.08;   // m of the tcp above the bin's rim when opening: lowered in, not dropped
  double close_time = 0.6;        // s the operator waits after pressing close
  double open_time = 0.4;         // s after opening
  double lift_check = 0.05;       // m of lift after which the operator checks the object came along
  int max_attempts = 4;           // per object, then it is skipped
  double tol_askew = 0.02;        // m, a held object's offset from the gripper's axis it puts down and grasps again
  // Yaw (issue 21 item 4): what the gamepad commands, and aligning the yaw as a Fitts task.
  std::string controls = "translation";  // operator.controls: "translation" (the paper) | "translation_yaw"
  double omega_max = 1.0;                // rad/s of yaw at full deflection of the yaw stick
  double tol_yaw = 0.1;                  // rad, the yaw error it accepts for a grasp
};

// operator.* (every field above, same names; the profile's keys default to the profile).
void operator_keys(KeyVisitor& v, OperatorParams& p);

// What the operator has learned of the assistance when the robot was probed at the start.
struct AssistanceMeasure {
  double margin = 0;   // m_A, m: the clearance the assistance keeps when the tool is driven at an obstacle
  double capture = 0;  // R_c, m: how much nearer the object the assistance brings a tool aimed beside it
};

// What the operator can look at this cycle (ground truth: the model adds its errors).
struct OperatorView {
  double t = 0;
  Vec3 tcp = Vec3::Zero();
  std::vector<Vec3> objects;     // object centres
  std::vector<char> placed;      // object rests in the bin
  double tcp_yaw = 0;            // gripper yaw (closing direction), world z
  std::vector<Mat3> object_rot;  // object orientations
  // The robot's clearance to the nearest solid other than the operator's target and its support
  // (filled by the caller for OperatorModel::target()): the distance, its gradient (from the
  // solid to the robot), the solid (grasp/clearance_model.hpp's shape index) and its object (-1
  // static).
  double clearance = 1.0;
  Vec3 clearance_n = Vec3::UnitZ();
  int clearance_shape = -1, clearance_object = -1;
  bool collision = false;          // a collision began in the last cycle
  bool stopped = false;            // the robot holds in a protective stop
  Vec3 contact_n = Vec3::UnitZ();  // the last collision's normal, from the solid to the robot
};

// What the operator knows of the scene's solids for its route, and of its gripper.
struct OperatorRoute {
  std::vector<RouteSolid> solids;  // static (grasp_scene.hpp route_solids)
  double side = 0;                 // m, the gripper's reach to the side of the tcp
  double depth = 0;                // m, how far the open fingertips reach below the tcp
  double yaw_home = 0;             // rad, the gripper's yaw at home (grasp yaws are chosen near it)
};

// Gamepad deflection per axis in [-1, 1], and the grip button (closed).
using OperatorCommand = PilotCommand;

class OperatorModel {
 public:
  enum class Phase { Approach, Descend, Close, Lift, Carry, Release, Done, Stopped };

  // view_axis: the direction the operator's screen looks along (world); static_shapes: how many
  // solids that are not objects it may misjudge.
  // route: the solids it carries the tool over (none: the straight path); told_assists: whether
  // it was told the robot assists (else rho = 0 throughout).
  OperatorModel(const OperatorParams& p, const GraspScene& s, std::vector<int> order, double dt, std::uint64_t seed,
                const AssistanceMeasure& a, const Vec3& view_axis, int static_shapes, const OperatorRoute& route = {},
                bool told_assists = true);

  // One cycle: perceives `view`, decides, and returns what reaches the robot now (the decision of
  // delay + latency ago).
  OperatorCommand step(const OperatorView& view);
  bool controls_yaw() const { return yaw_ctl_; }
  double yaw_error() const { return e_yaw_; }  // of the last cycle, rad: grasp yaw minus the tcp's (0 if none)

  int target() const;  // object the operator is after, -1 when done
  Phase phase() const { return phase_; }
  static const char* phase_name(Phase p);
  int attempts() const { return attempts_total_; }
  int failures() const { return failures_; }
  bool done() const { return phase_ == Phase::Done; }
  double reliance() const { return rho_; }
  double margin() const { return m_req_; }                // m_req of the last cycle, m
  double margin_gain() const { return gamma_; }           // gamma: what its collisions raised the margin by
  int stops() const { return stops_; }                    // protective stops it went through
  double perceived_clearance() const { return c_perc_; }  // of the last cycle, m
  int approaches() const { return approaches_; }          // close approaches that ended clear
  int askew() const { return askew_; }                    // grasps it saw askew after lifting and put down again
  const Pilot& pilot() const { return pilot_; }
  const Vec3& object_bias(int k) const { return bias_[static_cast<std::size_t>(k)]; }  // how wrong it sees object k, m

 private:
  struct Motion {
    Vec3 v = Vec3::Zero();  // m/s
    double w = 0;           // yaw rate, rad/s
  };
  // One cycle, in order: perceive (returns the room, perceived clearance less the margin), a stop
  // begun, the phase's own decision, move-and-wait, and what is sent through the delay line.
  double perceive(const OperatorView& v);
  void begin_stop(const OperatorView& v);
  void enter(Phase ph, double t);
  Motion approach(const OperatorView& v, const Vec3& tcp, double room);
  Motion descend(const OperatorView& v, const Vec3& tcp, double room);
  void close_grip(const OperatorView& v, const Vec3& tcp);
  Motion lift(const OperatorView& v, const Vec3& tcp);
  Motion carry(const OperatorView& v, const Vec3& tcp, double room);
  void release(const OperatorView& v);
  Motion back_away(const OperatorView& v);
  void move_and_wait(double t, Motion& m);
  OperatorCommand send(const Motion& m);
  // What the capture of the assistance is worth to the alignment, as the operator relies on it.
  double capture() const { return rho_ * a_.capture; }
  // The share of its margin it leaves to the assistance: its reliance, if the assistance was seen
  // to keep the tool clear of an obstacle (m_A > 0); one that keeps none (m_A = 0, a goal-directed
  // pull) it relies on for the alignment only.
  double delegated() const { return a_.margin > 0 ? rho_ : 0.0; }
  Vec3 bias(double lateral, double depth);
  // A look's error: sigma_look times three normal draws, taken in a fixed order.
  Vec3 look_error();
  Vec3 perceived_object(const OperatorView& v, int k);
  double sigma_perc(const Vec3& n) const;
  // grasp: over the target's surroundings and in the descent (the tunnel at least tol_grasp wide;
  // inside its margin it does not back off and closes no faster than it could stop within c).
  Vec3 velocity_to(const Vec3& from, const Vec3& goal, double room, const Vec3& n, bool grasp = false) const;
  Vec3 route_to(const OperatorView& v, const Vec3& tcp, const Vec3& goal, double depth, int held);
  double grasp_tolerance(const OperatorView& v) const;
  double yaw_to(const OperatorView& v);
  bool yaw_aligned() const { return !yaw_ctl_ || std::abs(e_yaw_) < p_.tol_yaw; }
  void next_object(const OperatorView& v);
  void retry_or_next(const OperatorView& v);
  void to_stick(const Vec3& v, double w, OperatorCommand& c);
  Vec3 drop_point(const OperatorView& v);
  void trust(const OperatorView& v, double c, double sigma);
  bool fell_off(const OperatorView& view, const Vec3& obj);
  // Coming to its goal (d from it, m) at t: no closer by tol_fine for stall_time.
  bool held_off(double d, double t);
  void held_off_reset(double t);  // the held-off clock from now, no best distance yet
  void re_aim(const Vec3& n);
  // The target's horizontal offset from the gripper's axis as it sees it between the fingers (two
  // things side by side: no depth bias), and its aim corrected by it: perceived is where it judged
  // the object, tcp + seen where it saw it.
  Vec3 seen_offset(const OperatorView& v) const;
  void correct_aim(const Vec3& perceived, const Vec3& tcp, const Vec3& seen);

  OperatorParams p_;
  const GraspScene& s_;
  std::vector<int> order_;
  std::size_t next_ = 0;
  std::vector<char> given_up_;  // per object: its attempts are spent (or it fell off the table)
  double dt_, k_fitts_;
  AssistanceMeasure a_;
  Vec3 w_;  // view axis
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  std::vector<Vec3> bias_, static_bias_;  // per object, per static solid
  Pilot pilot_;
  Phase phase_ = Phase::Approach;
  int target_ = -1;
  double phase_t0_ = 0;
  double lift_z0_ = 0, obj_z0_ = 0;
  Vec3 hold_xy_ = Vec3::Zero();
  Vec3 drop_ = Vec3::Zero();  // where over the bin this object is released
  int attempts_ = 0, attempts_total_ = 0, failures_ = 0;
  int centred_at_ = -1;  // attempts_total_ when it last corrected its aim before closing
  bool grip_ = false;
  bool put_down_ = false;  // putting an askew grasp down again (Descend, then Release)
  bool rise_ = false;      // after it: straight up to the approach height first
  int askew_ = 0;
  // Reliance.
  double rho_ = 0, m_req_ = 0, c_perc_ = 0;
  Vec3 tcp_last_ = Vec3::Zero();
  double best_e_ = INFINITY, best_t_ = 0;  // the descent's closest to its goal so far, and when
  bool push_ = false;  // held off over the target: it pushes the stick past the steering law's speed
  double speed_ = 0;   // m/s, the tool's, last cycle
  bool close_ = false;
  int approaches_ = 0;
  double gamma_ = 1;
  // Protective stop: the phase it interrupted, when, the contact's normal.
  Phase resume_ = Phase::Approach;
  double stop_t0_ = 0, backoff_t0_ = -1;
  Vec3 stop_n_ = Vec3::UnitZ();
  int stops_ = 0;
  bool told_assists_ = true;
  bool yaw_ctl_ = false;  // operator.controls includes yaw
  double e_yaw_ = 0;
  // Route: the static solids and this cycle's objects, as perceived.
  OperatorRoute route_;
  std::vector<RouteSolid> seen_;
  std::size_t n_static_ = 0;
  // Move-and-wait.
  double move_end_ = -1, wait_end_ = -1;
  std::vector<OperatorCommand> fifo_;  // delay line
  std::size_t fifo_head_ = 0;
};

}  // namespace sa

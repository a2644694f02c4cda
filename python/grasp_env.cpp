// The grasping environment with Gymnasium's conventions, in two seats (docs/python.md "The
// environment"): the operator's (the action is the gamepad's velocity and grip, h_t = phi_t +
// gain v dt, through the config's arbiter) and the arbiter's (the action is u_t, given h_t of the
// simulated operator, phi_t and the task's policy). The episode and its thread: seat.hpp. The
// reward, per cycle: +1 for an object placed, -1 for a collision's onset.
#include <limits>
#include <utility>

#include "grasp/grasp_experiment.hpp"
#include "seat.hpp"
#include "util/error.hpp"
#include "util/hash.hpp"

namespace sa::py {

namespace {

class GraspSeat final : public Seat {
 public:
  GraspSeat(const pyb::dict& config, const std::string& seat)
      : Seat(seat, {"operator", "arbiter"}),
        schema_(schema_make("grasp")),
        s_(std::make_unique<Settings>(settings_make("grasp", schema_, config))) {
    // The operator's seat has no simulated operator, so nothing to probe the assistance for.
    g_ = grasp_setup(*s_, /*probe=*/seat_ == "arbiter");
    if (seat_ == "arbiter" && g_->p.source.source != "simulated")
      throw InputError("operator.source '" + g_->p.source.source +
                       "': the arbiter's seat takes h_t from the simulated operator (operator.source = \"simulated\")");
    const double inf = std::numeric_limits<double>::infinity();
    const auto n_obj = static_cast<int>(g_->scene.objects.size());
    std::vector<double> obs_lo, obs_hi;
    if (seat_ == "operator") {
      // phi_t, held object, clearance, protective stop, each object's position and placed, the bin.
      obs_lo = {-inf, -inf, -inf, -1, -inf, 0};
      obs_hi = {inf, inf, inf, static_cast<double>(n_obj - 1), inf, 1};
      for (int k = 0; k < n_obj; ++k) {
        obs_lo.insert(obs_lo.end(), {-inf, -inf, -inf, 0});
        obs_hi.insert(obs_hi.end(), {inf, inf, inf, 1});
      }
      obs_lo.insert(obs_lo.end(), {-inf, -inf, -inf});
      obs_hi.insert(obs_hi.end(), {inf, inf, inf});
      const double v = g_->p.op.v_max;
      spaces(obs_lo, obs_hi, {-v, -v, -v, 0}, {v, v, v, 1});
    } else {
      // phi_t, h_t, the policy's step and point, its confidence and goal, the held object.
      obs_lo.assign(12, -inf);
      obs_hi.assign(12, inf);
      obs_lo.insert(obs_lo.end(), {0, -1, -1});
      obs_hi.insert(obs_hi.end(), {1, static_cast<double>(n_obj - 1), static_cast<double>(n_obj - 1)});
      const double u = g_->p.task.u_max;
      spaces(obs_lo, obs_hi, {-u, -u, -u}, {u, u, u});
    }
  }
  ~GraspSeat() override {
    try {
      close();
    } catch (...) {  // join() throws only for a thread that is not joinable or is this one: neither here
    }
  }
  GraspSeat(const GraspSeat&) = delete;
  GraspSeat& operator=(const GraspSeat&) = delete;

  // The trial's per-cycle record so far (trial_<n>.csv's text); its results once it ended.
  std::string record() const { return trial_ ? trial_->rec.csv() : ""; }
  pyb::dict result() const {
    pyb::dict d;
    if (!ended()) return d;
    const TrialResult& r = result_;
    d["completed"] = r.completed;
    d["completion_time_s"] = r.completion_time;
    d["stop_reason"] = r.stop_reason;
    d["objects_placed"] = r.tally.objects_placed;
    d["objects_target"] = r.tally.objects_target;
    d["collisions"] = r.tally.collisions();
    d["grasp_attempts"] = r.tally.grasp_attempts;
    d["solver"] = r.solver.dump();
    d["activity"] = r.activity.dump();
    d["cycles_digest"] = hash_hex(trial_->rec.csv(/*timing=*/false));  // a one-trial run's cycles_digest
    return d;
  }

  double dt() const { return g_->p.common.dt; }
  const std::vector<int>& order() const { return g_->order; }
  double time_limit() const { return g_->p.time_limit; }

 private:
  // The operator's seat: the command source whose commands are Python's.
  class Pilot final : public CommandSource {
   public:
    explicit Pilot(GraspSeat& s) : s_(s) {}
    const char* name() const override { return "python"; }
    bool next(const OperatorView& view, GripCommand& c) override {
      s_.observe(view);
      s_.ask();
      c.v = Vec3(s_.act_[0], s_.act_[1], s_.act_[2]);
      c.grip = s_.act_[3] > 0.5;
      return true;
    }

   private:
    GraspSeat& s_;
  };

  void start(std::uint64_t seed) override {
    trial_.reset();
    seed_ = seed;
    t_ = 0;
    placed_ = collisions_ = k_ = 0;
    std::unique_ptr<CommandSource> src;
    std::unique_ptr<Arbiter> arb;
    if (seat_ == "operator") src = std::make_unique<Pilot>(*this);
    else {
      src = command_source_make(g_->p.source, g_->p.op, g_->scene, g_->order, g_->p.common.dt, seed, g_->op, g_->log);
      arb = copilot(modulation_params(*s_));
    }
    trial_ = std::make_unique<GraspTrial>(*g_, *s_, std::move(src), std::move(arb));
  }
  void run() override {
    result_ = trial_->run(1, seed_, [this](const Cycle& c) { after_cycle(c); });
  }
  bool done() const override { return result_.stop_reason == "completed"; }

  void observe(const OperatorView& v) {
    std::size_t i = 0;
    for (int j = 0; j < 3; ++j) obs_[i++] = v.tcp[j];
    obs_[i++] = trial_->env.held_object();
    obs_[i++] = v.clearance;  // to the nearest solid (GraspOperator's view: this source has no target)
    obs_[i++] = v.stopped ? 1 : 0;
    for (std::size_t k = 0; k < v.objects.size(); ++k) {
      for (int j = 0; j < 3; ++j) obs_[i++] = v.objects[k][j];
      obs_[i++] = v.placed[k];
    }
    // The bin: the centre of its inside, and its rim's height.
    obs_[i++] = 0.5 * (g_->scene.bin_lo.x() + g_->scene.bin_hi.x());
    obs_[i++] = 0.5 * (g_->scene.bin_lo.y() + g_->scene.bin_hi.y());
    obs_[i++] = g_->scene.bin_hi.z();
  }
  void observe(const ArbiterIn& in) override {
    std::size_t i = 0;
    for (const Vec3* v : {&in.phi, &in.h, &in.a.step, &in.a.p})
      for (int j = 0; j < 3; ++j) obs_[i++] = (*v)[j];
    obs_[i++] = in.a.confidence;
    obs_[i++] = in.a.goal;
    obs_[i++] = trial_->env.held_object();
  }
  // After each cycle's physics, on the episode's thread: the reward's terms.
  void after_cycle(const Cycle& c) {
    const GraspTally& t = trial_->env.tally();
    reward_ += (t.objects_placed - placed_) - (t.collisions() - collisions_);
    placed_ = t.objects_placed;
    collisions_ = t.collisions();
    t_ = c.t + trial_->env.dt();
    k_ = c.k + 1;
  }
  pyb::dict info() const override {
    pyb::dict d;
    d["t"] = t_;
    d["cycle"] = k_;
    d["placed"] = placed_;
    d["collisions"] = collisions_;
    d["objects"] = trial_->env.tally().objects_target;
    d["held"] = trial_->env.held_object();
    if (ended()) d["stop_reason"] = result_.stop_reason;
    return d;
  }

  Schema schema_;
  std::unique_ptr<Settings> s_;
  std::unique_ptr<GraspSetup> g_;
  std::unique_ptr<GraspTrial> trial_;
  std::uint64_t seed_ = 1;
  double t_ = 0;
  int placed_ = 0, collisions_ = 0, k_ = 0;
  TrialResult result_;
};

}  // namespace

void bind_grasp_env(pyb::module_& m) {
  bind_seat<GraspSeat>(m, "GraspSeat")
      .def("record", &GraspSeat::record, InC())
      .def("result", &GraspSeat::result, InC())
      .def_property_readonly("dt", &GraspSeat::dt)
      .def_property_readonly("order", &GraspSeat::order)
      .def_property_readonly("time_limit", &GraspSeat::time_limit);
}

}  // namespace sa::py

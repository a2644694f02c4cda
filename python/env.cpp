// The grasping environment with Gymnasium's conventions, in two seats (docs/python.md "The
// environment"): the operator's (the action is the gamepad's velocity and grip, h_t = phi_t +
// gain v dt, through the config's arbiter) and the arbiter's (the action is u_t, given h_t of the
// simulated operator, phi_t and the task's policy). The episode is Episode::run itself, unchanged,
// on a thread of its own that stops where the seat's action is needed (in the command source or
// the arbiter) until Python gives it: one side runs at a time, so results are those of a run with
// the same inputs. The reward, per cycle: +1 for an object placed, -1 for a collision's onset.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "grasp/grasp_experiment.hpp"
#include "util/error.hpp"

namespace sa::py {

namespace {

struct Abort {};  // unwinds the episode's thread when the episode is dropped (reset, close)

// Whose turn it is: the episode's thread or Python's.
class Rendezvous {
 public:
  // Before the episode's thread starts: its turn.
  void start() {
    std::lock_guard l(m_);
    turn_ = Turn::kEpisode;
    abort_ = false;
    error_ = nullptr;
  }
  // The episode's thread: the observation is ready; waits for the action. Throws Abort.
  void ask() {
    std::unique_lock l(m_);
    turn_ = Turn::kPython;
    cv_.notify_all();
    cv_.wait(l, [&] { return turn_ == Turn::kEpisode || abort_; });
    if (abort_) throw Abort{};
  }
  // The episode's thread, last: the episode ended (error: what it threw).
  void end(std::exception_ptr error) {
    std::lock_guard l(m_);
    turn_ = Turn::kEnded;
    error_ = std::move(error);
    cv_.notify_all();
  }
  // Python's thread: the episode runs on (go: the action is given) until it asks again or ends;
  // true if it ended. What the episode threw is thrown here.
  bool wait(bool go) {
    std::unique_lock l(m_);
    if (go) turn_ = Turn::kEpisode;
    cv_.notify_all();
    cv_.wait(l, [&] { return turn_ != Turn::kEpisode; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return turn_ == Turn::kEnded;
  }
  void abort() {
    std::lock_guard l(m_);
    abort_ = true;
    cv_.notify_all();
  }

 private:
  enum class Turn { kEpisode, kPython, kEnded };
  std::mutex m_;
  std::condition_variable cv_;
  Turn turn_ = Turn::kEnded;
  bool abort_ = false;
  std::exception_ptr error_;
};

using Array = pyb::array_t<double>;

Array array_of(const std::vector<double>& v) { return Array(static_cast<pyb::ssize_t>(v.size()), v.data()); }

class GraspSeat {
 public:
  GraspSeat(const pyb::dict& config, const std::string& seat)
      : seat_(seat),
        schema_(schema_make("grasp")),
        s_(std::make_unique<Settings>(settings_make("grasp", schema_, config))) {
    if (seat_ != "operator" && seat_ != "arbiter")
      throw InputError("seat '" + seat_ + "': expected operator or arbiter");
    // The operator's seat has no simulated operator, so nothing to probe the assistance for.
    g_ = grasp_setup(*s_, /*probe=*/seat_ == "arbiter");
    if (seat_ == "arbiter" && g_->p.source.source != "simulated")
      throw InputError("operator.source '" + g_->p.source.source +
                       "': the arbiter's seat takes h_t from the simulated operator (operator.source = \"simulated\")");
    mod_ = modulation_params(*s_);
    const double inf = std::numeric_limits<double>::infinity();
    const auto n_obj = static_cast<int>(g_->scene.objects.size());
    if (seat_ == "operator") {
      const double v = g_->p.op.v_max;
      act_lo_ = {-v, -v, -v, 0};
      act_hi_ = {v, v, v, 1};
      // phi_t, held object, clearance, protective stop, each object's position and placed, the bin.
      obs_lo_ = {-inf, -inf, -inf, -1, -inf, 0};
      obs_hi_ = {inf, inf, inf, static_cast<double>(n_obj - 1), inf, 1};
      for (int k = 0; k < n_obj; ++k) {
        obs_lo_.insert(obs_lo_.end(), {-inf, -inf, -inf, 0});
        obs_hi_.insert(obs_hi_.end(), {inf, inf, inf, 1});
      }
      obs_lo_.insert(obs_lo_.end(), {-inf, -inf, -inf});
      obs_hi_.insert(obs_hi_.end(), {inf, inf, inf});
    } else {
      const double u = g_->p.task.u_max;
      act_lo_ = {-u, -u, -u};
      act_hi_ = {u, u, u};
      // phi_t, h_t, the policy's step and point, its confidence and goal, the held object.
      obs_lo_.assign(12, -inf);
      obs_hi_.assign(12, inf);
      obs_lo_.insert(obs_lo_.end(), {0, -1, -1});
      obs_hi_.insert(obs_hi_.end(), {1, static_cast<double>(n_obj - 1), static_cast<double>(n_obj - 1)});
    }
    obs_.assign(obs_lo_.size(), 0.0);
    act_.assign(act_lo_.size(), 0.0);
  }
  ~GraspSeat() {
    try {
      stop();
    } catch (...) {  // join() throws only for a thread that is not joinable or is this one: neither here
    }
  }
  GraspSeat(const GraspSeat&) = delete;
  GraspSeat& operator=(const GraspSeat&) = delete;

  pyb::tuple reset(std::uint64_t seed) {
    stop();
    trial_.reset();
    seed_ = seed;
    reward_ = t_ = 0;
    placed_ = collisions_ = k_ = 0;
    ended_ = false;
    std::unique_ptr<CommandSource> src;
    std::unique_ptr<Arbiter> arb;
    if (seat_ == "operator") src = std::make_unique<Pilot>(*this);
    else {
      src = command_source_make(g_->p.source, g_->p.op, g_->scene, g_->order, g_->p.common.dt, seed, g_->op);
      arb = std::make_unique<Copilot>(*this);
    }
    trial_ = std::make_unique<GraspTrial>(*g_, *s_, std::move(src), std::move(arb));
    rv_.start();
    thread_ = std::thread([this] {
      try {
        result_ = trial_->run(1, seed_, [this](const Cycle& c) { after_cycle(c); });
        rv_.end(nullptr);
      } catch (const Abort&) {
        rv_.end(nullptr);
      } catch (...) {
        rv_.end(std::current_exception());
      }
    });
    advance(false);
    return pyb::make_tuple(array_of(obs_), info());
  }

  pyb::tuple step(const Array& action) {
    if (!trial_) throw InputError("step: call reset first");
    if (ended_) throw InputError("step: the episode has ended (terminated or truncated): call reset");
    if (action.size() != static_cast<pyb::ssize_t>(act_.size()))
      throw InputError("step: action of " + std::to_string(action.size()) + " numbers: expected " +
                       std::to_string(act_.size()));
    const auto a = action.unchecked<1>();
    for (std::size_t i = 0; i < act_.size(); ++i) {
      const double v = a(static_cast<pyb::ssize_t>(i));
      if (!std::isfinite(v)) throw InputError("step: action[" + std::to_string(i) + "] is not finite");
      act_[i] = std::clamp(v, act_lo_[i], act_hi_[i]);  // the seat's bounds, as a gamepad's
    }
    advance(true);
    const double r = std::exchange(reward_, 0.0);
    const bool terminated = ended_ && result_.stop_reason == "completed";
    return pyb::make_tuple(array_of(obs_), r, terminated, ended_ && !terminated, info());
  }

  // The trial's per-cycle record so far (trial_<n>.csv's text); its results once it ended.
  std::string record() const { return trial_ ? trial_->rec.csv() : ""; }
  pyb::dict result() const {
    pyb::dict d;
    if (!ended_) return d;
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
    return d;
  }

  void close() { stop(); }
  const std::vector<double>& act_lo() const { return act_lo_; }
  const std::vector<double>& act_hi() const { return act_hi_; }
  const std::vector<double>& obs_lo() const { return obs_lo_; }
  const std::vector<double>& obs_hi() const { return obs_hi_; }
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
      s_.rv_.ask();
      c.v = Vec3(s_.act_[0], s_.act_[1], s_.act_[2]);
      c.grip = s_.act_[3] > 0.5;
      return true;
    }

   private:
    GraspSeat& s_;
  };

  // The arbiter's seat: u_t is Python's; the orientation goal the operator's, as direct control's.
  class Copilot final : public Arbiter {
   public:
    explicit Copilot(GraspSeat& s) : s_(s) {}
    const char* name() const override { return "python-seat"; }
    unsigned policy_need() const override { return kPolicyPoint; }
    void control(const ArbiterIn& in, ArbiterOut& out) override {
      s_.observe(in);
      s_.rv_.ask();
      out.u = Vec3(s_.act_[0], s_.act_[1], s_.act_[2]);
      out.g_A = out.u - g_H(s_.mod_, in.h, in.phi);
      out.R = in.R_h;
    }

   private:
    GraspSeat& s_;
  };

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
  void observe(const ArbiterIn& in) {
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
  void advance(bool go) {
    pyb::gil_scoped_release free;  // the episode's thread may run an arbiter written in Python
    try {
      ended_ = rv_.wait(go);
    } catch (...) {  // what the episode threw: it has ended
      ended_ = true;
      thread_.join();
      throw;
    }
    if (ended_) thread_.join();
  }
  void stop() {
    if (!thread_.joinable()) return;
    rv_.abort();
    pyb::gil_scoped_release free;
    thread_.join();
  }
  pyb::dict info() const {
    pyb::dict d;
    d["t"] = t_;
    d["cycle"] = k_;
    d["placed"] = placed_;
    d["collisions"] = collisions_;
    d["objects"] = trial_->env.tally().objects_target;
    d["held"] = trial_->env.held_object();
    if (ended_) d["stop_reason"] = result_.stop_reason;
    return d;
  }

  std::string seat_;
  Schema schema_;
  std::unique_ptr<Settings> s_;
  std::unique_ptr<GraspSetup> g_;
  Modulation mod_;
  std::unique_ptr<GraspTrial> trial_;
  std::thread thread_;
  Rendezvous rv_;
  std::vector<double> obs_, act_, obs_lo_, obs_hi_, act_lo_, act_hi_;
  std::uint64_t seed_ = 1;
  double reward_ = 0, t_ = 0;
  int placed_ = 0, collisions_ = 0, k_ = 0;
  bool ended_ = false;
  TrialResult result_;
};

}  // namespace

void bind_env(pyb::module_& m) {
  pyb::class_<GraspSeat>(m, "GraspSeat")
      .def(pyb::init<const pyb::dict&, const std::string&>(), pyb::arg("config"), pyb::arg("seat"))
      .def("reset", &GraspSeat::reset, pyb::arg("seed"))
      .def("step", &GraspSeat::step, pyb::arg("action"))
      .def("record", &GraspSeat::record)
      .def("result", &GraspSeat::result)
      .def("close", &GraspSeat::close)
      .def_property_readonly("action_low", &GraspSeat::act_lo)
      .def_property_readonly("action_high", &GraspSeat::act_hi)
      .def_property_readonly("observation_low", &GraspSeat::obs_lo)
      .def_property_readonly("observation_high", &GraspSeat::obs_hi)
      .def_property_readonly("dt", &GraspSeat::dt)
      .def_property_readonly("order", &GraspSeat::order)
      .def_property_readonly("time_limit", &GraspSeat::time_limit);
}

}  // namespace sa::py

// The spraying environment with Gymnasium's conventions (docs/python.md "The spraying
// environment"), in the arbiter's seat: the action is u_t, given phi_t, h_t of the raster operator,
// the task's policy and e_{0:t} near the nozzle's aim. The episode and its thread: seat.hpp. The
// reward, per cycle: the material laid usefully on the target this cycle (thickness up to h*) as a
// share of what the whole target needs, minus the material that missed the target this cycle as
// a share of the job's material.
#include <algorithm>
#include <cmath>
#include <limits>

#include "seat.hpp"
#include "spray/spray_experiment.hpp"
#include "util/error.hpp"
#include "util/hash.hpp"

namespace sa::py {

namespace {

class SpraySeat final : public Seat {
 public:
  SpraySeat(const pyb::dict& config, const std::string& seat)
      : Seat(seat, {"arbiter"}),
        schema_(schema_make("spray")),
        s_(std::make_unique<Settings>(settings_make("spray", schema_, config))),
        g_(spray_setup(*s_)) {
    const double inf = std::numeric_limits<double>::infinity();
    // u_t may put p_t = phi_t + u_t anywhere on the wall: at most the wall's larger side a component.
    const Rect& w = g_->wall.extent;
    const double u = std::max(w.u_max - w.u_min, w.v_max - w.v_min);
    // phi_t, h_t, the policy's step and point, its confidence, the spray on, the standoff |phi_t - o|,
    // the nozzle's angle to the wall normal, |e_{0:t}|, the points of e_{0:t} within task.avoid_radius
    // of phi_t, the nearest one's offset from phi_t.
    std::vector<double> lo(12, -inf), hi(12, inf);
    lo.insert(lo.end(), {0, 0, 0, 0, 0, 0, -inf, -inf, -inf});
    hi.insert(hi.end(), {1, 1, inf, M_PI, inf, inf, inf, inf, inf});
    spaces(lo, hi, {-u, -u, -u}, {u, u, u});
  }
  ~SpraySeat() override {
    try {
      close();
    } catch (...) {  // join() throws only for a thread that is not joinable or is this one: neither here
    }
  }
  SpraySeat(const SpraySeat&) = delete;
  SpraySeat& operator=(const SpraySeat&) = delete;

  // The per-cycle record so far (cycles.csv's text).
  std::string record() const { return trial_ ? trial_->rec.csv() : ""; }
  // Once ended: the job's coverage metrics (metrics.json's "coverage"), the stop reason, the cycles
  // and the trajectory's digest (the run's cycles_digest for the same job), as JSON; "" before.
  std::string result() const {
    if (!ended()) return "";
    const Deposition& dep = trial_->env.deposition();
    const nlohmann::json j = {
        {"stop_reason", trial_->end.reason},
        {"cycles", trial_->end.cycles},
        {"coverage", to_json(coverage_metrics(dep.grid(), g_->wall.target, dep.emitted(), g_->p.cov))},
        {"cycles_digest", hash_hex(trial_->rec.csv(/*timing=*/false))}};
    return j.dump();
  }
  // e_{0:t}, the sprayed points visible to the arbiters (after history.delay), n x 3.
  pyb::array_t<double> history() const {
    const std::size_t n = trial_ ? trial_->task.history().points().size() : 0;
    pyb::array_t<double> a({static_cast<pyb::ssize_t>(n), static_cast<pyb::ssize_t>(3)});
    auto v = a.mutable_unchecked<2>();
    for (std::size_t k = 0; k < n; ++k)
      for (int j = 0; j < 3; ++j) v(static_cast<pyb::ssize_t>(k), j) = trial_->task.history().points()[k][j];
    return a;
  }
  double dt() const { return g_->p.common.dt; }
  double standoff() const { return *g_->p.task.standoff; }
  double avoid_radius() const { return *g_->p.task.avoid_radius; }
  int approach_cycles() const { return g_->p.op.approach_cycles; }
  int points() const { return g_->p.op.points; }

 private:
  void start(std::uint64_t seed) override {
    trial_.reset();
    input_ = operator_raster(g_->wall.target, g_->p.op, seed);
    trial_ = std::make_unique<SprayTrial>(*g_, *s_, input_, copilot(g_->mod));
    // The reward's terms: the target cells (centres in the target, as coverage_metrics counts them)
    // and h*, the target thickness (given, or what a uniform job with the raster's material lays).
    const SprayGrid& grid = trial_->env.deposition().grid();
    target_.clear();
    for (int j = 0; j < grid.nv; ++j)
      for (int i = 0; i < grid.nu; ++i)
        if (g_->wall.target.contains(grid.centre(i, j).x(), grid.centre(i, j).y())) target_.push_back(grid.index(i, j));
    v_job_ = g_->p.dep.Q * g_->p.common.dt * static_cast<double>(input_.size());
    a_target_ = static_cast<double>(target_.size()) * grid.cell_area();
    h_star_ = g_->p.cov.target_thickness > 0 ? g_->p.cov.target_thickness : v_job_ / a_target_;
    useful_ = off_ = in_target_ = 0;
    covered_ = k_ = 0;
    t_ = 0;
  }
  void run() override {
    trial_->run([this](const Cycle& c) { after_cycle(c); });
  }
  bool done() const override { return !trial_->end.unstable(); }  // the raster sprayed to its end

  void observe(const ArbiterIn& in) override {
    std::size_t i = 0;
    for (const Vec3* v : {&in.phi, &in.h, &in.a.step, &in.a.p})
      for (int j = 0; j < 3; ++j) obs_[i++] = (*v)[j];
    obs_[i++] = in.a.confidence;
    // The raster's schedule: the spray is off during the approach.
    obs_[i++] = k_ >= g_->p.op.approach_cycles ? 1 : 0;
    obs_[i++] = trial_->env.standoff();
    obs_[i++] = trial_->env.angle();
    const std::span<const Vec3> e = in.e->points();
    const double r2 = avoid_radius() * avoid_radius();
    int near = 0;
    Vec3 nearest = Vec3::Zero();
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& p : e) {
      const double d2 = (p - in.phi).squaredNorm();
      near += d2 <= r2 ? 1 : 0;
      if (d2 < best) {
        best = d2;
        nearest = p - in.phi;
      }
    }
    obs_[i++] = static_cast<double>(e.size());
    obs_[i++] = near;
    for (int j = 0; j < 3; ++j) obs_[i++] = nearest[j];
  }
  // After each cycle's physics, on the episode's thread: the reward's terms over the target cells.
  void after_cycle(const Cycle& c) {
    const SprayGrid& grid = trial_->env.deposition().grid();
    const double covered_h = g_->p.cov.threshold * h_star_;
    double useful = 0, in_target = 0;
    int covered = 0;
    for (const int k : target_) {
      const double h = grid.h[static_cast<std::size_t>(k)];
      useful += std::min(h, h_star_);
      in_target += h;
      covered += h > 0 && h >= covered_h ? 1 : 0;
    }
    useful *= grid.cell_area();
    in_target *= grid.cell_area();
    const double off = trial_->env.deposition().emitted() - in_target;
    reward_ += (useful - useful_) / (h_star_ * a_target_) - (off - off_) / v_job_;
    useful_ = useful;
    off_ = off;
    in_target_ = in_target;
    covered_ = covered;
    t_ = c.t + g_->p.common.dt;
    k_ = c.k + 1;
  }
  pyb::dict info() const override {
    pyb::dict d;
    d["t"] = t_;
    d["cycle"] = k_;
    const double emitted = trial_->env.deposition().emitted();
    // So far, against the job's h*: the coverage metric, the useful share, the overspray.
    d["coverage"] = target_.empty() ? 0.0 : static_cast<double>(covered_) / static_cast<double>(target_.size());
    d["useful"] = useful_ / (h_star_ * a_target_);
    d["overspray"] = emitted > 0 ? 1 - in_target_ / emitted : 0.0;
    if (ended()) d["stop_reason"] = trial_->end.reason;
    return d;
  }

  Schema schema_;
  std::unique_ptr<Settings> s_;
  std::unique_ptr<SpraySetup> g_;
  std::vector<Vec2> input_;
  std::unique_ptr<SprayTrial> trial_;
  std::vector<int> target_;  // grid indices of the target cells
  double v_job_ = 0, a_target_ = 0, h_star_ = 0;
  double useful_ = 0, off_ = 0, in_target_ = 0, t_ = 0;
  int covered_ = 0, k_ = 0;
};

}  // namespace

void bind_spray_env(pyb::module_& m) {
  bind_seat<SpraySeat>(m, "SpraySeat")
      .def("record", &SpraySeat::record, InC())
      .def("result", &SpraySeat::result, InC())
      .def("history", &SpraySeat::history, InC())
      .def_property_readonly("dt", &SpraySeat::dt)
      .def_property_readonly("standoff", &SpraySeat::standoff)
      .def_property_readonly("avoid_radius", &SpraySeat::avoid_radius)
      .def_property_readonly("approach_cycles", &SpraySeat::approach_cycles)
      .def_property_readonly("points", &SpraySeat::points);
}

}  // namespace sa::py

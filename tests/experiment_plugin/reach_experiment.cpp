// A trivial experiment from one folder, linked into a test binary only (CMakeLists.txt here): the
// extension claim's test for experiments (docs/architecture.md "How to add a part"). "reach": the
// operator moves h_t along the world x axis by reach.step a cycle for reach.cycles cycles from
// where the flange starts; the task is EffPos towards p_t = phi_t + u_t with the posture terms,
// and e_{0:t} the flange's path (so input modulation's g_A acts). Nothing else in the project
// names it: registered here, it is a subcommand, a config listing, a sweep's experiment
// (test_experiment_plugin.sh runs it through all of them).
#include <cstdio>
#include <memory>

#include "arbiter/arbiter.hpp"
#include "core/terms/eff_pos.hpp"
#include "episode/environment.hpp"
#include "episode/episode.hpp"
#include "episode/experiment.hpp"
#include "episode/operator.hpp"
#include "episode/posture.hpp"
#include "episode/recorder.hpp"
#include "episode/task.hpp"
#include "robot/arm.hpp"
#include "robot/scene.hpp"
#include "util/registry.hpp"
#include "util/stats.hpp"

namespace sa {

namespace {

struct ReachParams {
  CommonParams common;
  PostureParams posture;
  int cycles = 20;
  double step = 0.002;  // m per cycle
  double rho = 1e3;     // EffPos weight
};

void reach_keys(KeyVisitor& v, ReachParams& p) {
  common_keys(v, p.common);
  posture_keys(v, p.posture);
  v.integer(p.cycles, {"reach.cycles", "1", "cycles the operator moves h_t"}, Range{1, 10000});
  v.number(p.step, {"reach.step", "m", "how far h_t moves along x each cycle"}, Range{0.0, 0.01});
  v.number(p.rho, {"reach.rho", "1", "weight of EffPos towards p_t = phi_t + u_t"}, kPositive);
}

Schema reach_schema() {
  Schema s = experiment_schema([](KeyVisitor& v) {
    ReachParams p;
    reach_keys(v, p);
  });
  s.set_default("mode", std::string("direct"));
  s.set_default("scene", std::string("spray"));
  s.set_default("render.enabled", false);
  return s;
}

// phi_t: the flange's position.
class ReachEnv final : public Environment {
 public:
  ReachEnv(const mjModel* m, const Arm& arm, double dt) : Environment(m, arm, dt) {}
  void perceive(Cycle& c) override {
    const int f = arm().flange;
    c.phi = Eigen::Map<const Vec3>(data()->site_xpos + 3 * f);
    c.R_phi = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data()->site_xmat + 9 * f);
  }
};

class ReachOperator final : public Operator {
 public:
  ReachOperator(int cycles, double step) : cycles_(cycles), step_(step) {}
  bool next(const Cycle& c, OperatorInput& in) override {
    if (c.k >= cycles_) return false;
    if (c.k == 0) start_ = c.phi, R_ = c.R_phi;
    in.h = start_ + (c.k + 1) * step_ * Vec3::UnitX();
    in.R_h = R_;
    return true;
  }

 private:
  int cycles_;
  double step_;
  Vec3 start_ = Vec3::Zero();
  Mat3 R_ = Mat3::Identity();
};

class ReachTask final : public Task {
 public:
  ReachTask(const Arm& arm, const ReachParams& p) : problem_(arm, arm.flange), history_(5, 0.06) {
    problem_.add_cost(pos_, p.rho);
    posture_.add_to(problem_, p.posture);
  }
  Problem& problem() override { return problem_; }
  void reset(const Vec7& x) override {
    posture_.smooth.reset(x);
    history_.clear();
  }
  void observe(const Cycle& c) override { history_.log(c.phi); }
  const History& history() const override { return history_; }
  void set_goal(Cycle& c) override {
    pos_.y = c.phi + c.out.u;
    problem_.prepare();
  }
  void sent(const Vec7& x) override { posture_.smooth.push(x); }

 private:
  Problem problem_;
  EffPos pos_;
  Posture posture_;
  History history_;
};

class ReachTrial final : public ExperimentTrial {
 public:
  ReachTrial(const mjModel* m, const Arm& arm, const ReachParams& p, const Settings& s)
      : env(m, arm, p.common.dt),
        task(arm, p),
        op(p.cycles, p.step),
        arbiter(arbiter_make(p.common.mode, s)),
        solver(solver_make(p.common.solver)),
        episode(env, op, *arbiter, task, *solver, rec) {}
  void run(const std::function<void(const Cycle&)>& on_cycle) override { end = episode.run({}, on_cycle); }
  const mjData* data() const override { return env.data(); }
  const Recorder& recorder() const override { return rec; }

  ReachEnv env;
  ReachTask task;
  ReachOperator op;
  std::unique_ptr<Arbiter> arbiter;
  std::unique_ptr<Solver> solver;
  Recorder rec;
  Episode episode;
  EpisodeEnd end;
};

class ReachRun final : public ExperimentJob {
 public:
  ReachRun(Settings& s, std::uint64_t seed)
      : s_(s), seed_(seed), m_(scene_load(std::get<std::string>(*s.get("scene")))), arm_(arm_make(m_.get())) {
    arbiter_defaults_resolve(s);
    const Vec7 home = arm_home(m_.get(), arm_);
    s.resolve("task.nominal", std::vector<double>(home.begin(), home.end()), scene_name(m_.get()) + ": keyframe home");
    s.read([&](KeyVisitor& v) { reach_keys(v, p_); });
  }
  const mjModel* model() const override { return m_.get(); }
  const CommonParams& common() const override { return p_.common; }
  double trial_cycles() const override { return p_.cycles; }
  std::unique_ptr<ExperimentTrial> trial(int) override { return std::make_unique<ReachTrial>(m_.get(), arm_, p_, s_); }
  std::string after(int i, ExperimentTrial& t, OutputDir& out, OffscreenRenderer*) override {
    auto& r = static_cast<ReachTrial&>(t);
    if (i == 0) write_text(out.file("cycles.csv"), r.rec.csv());
    const CycleRow& last = r.rec.rows().back();
    error_.push_back((last.phi - last.h).norm());
    travel_.push_back((last.phi - r.rec.rows().front().phi).norm());
    cycles_ = static_cast<int>(r.rec.rows().size());
    end_ = r.end.reason;
    activity_ = activity_summary(r.rec.rows());
    return r.rec.csv(/*timing=*/false);
  }
  nlohmann::json finish(OutputDir&, OffscreenRenderer*) override {
    nlohmann::json j = {{"mode", p_.common.mode}, {"seed", seed_},
                        {"cycles", cycles_},      {"end", end_},
                        {"completed", 1},         {"error_final_mm", 1e3 * stats_mean(error_)}};
    j["travel_mm"] = 1e3 * stats_mean(travel_);  // how far phi_t went from its first cycle
    j["activity"] = activity_;
    arbiter_acted(p_.common.mode, j["activity"]);
    return j;
  }

 private:
  const Settings& s_;
  std::uint64_t seed_;
  ModelPtr m_;
  Arm arm_;
  ReachParams p_;
  std::vector<double> error_, travel_;
  int cycles_ = 0;
  std::string end_;
  nlohmann::json activity_;
};

std::string reach_summary(const nlohmann::json& m, const std::string& out) {
  char line[256];
  std::snprintf(line, sizeof(line), "reach %s: %d cycles, final error %.2f mm -> %s",
                m["method"].get<std::string>().c_str(), m["cycles"].get<int>(), m["error_final_mm"].get<double>(),
                out.c_str());
  return line;
}

const bool registered =
    Registry<ExperimentDef>::add({"reach",
                                  "The test experiment (tests/experiment_plugin): the flange follows h_t along x",
                                  reach_schema,
                                  [](Settings& s, std::uint64_t seed, bool) -> std::unique_ptr<ExperimentJob> {
                                    return std::make_unique<ReachRun>(s, seed);
                                  },
                                  reach_summary,
                                  {},
                                  nullptr,
                                  "metrics.json, cycles.csv (one row a cycle)"});

}  // namespace

}  // namespace sa

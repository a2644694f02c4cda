#include "grasp/grasp_experiment.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "arbiter/arbiter.hpp"
#include "render/offscreen.hpp"
#include "util/error.hpp"
#include "util/hash.hpp"
#include "util/output_dir.hpp"
#include "util/registry.hpp"
#include "util/png.hpp"
#include "util/stats.hpp"
#include "util/clock.hpp"
#include "grasp/operator_profile.hpp"

namespace sa {

void grasp_keys(KeyVisitor& v, GraspParams& p) {
  common_keys(v, p.common);
  grasp_env_keys(v, p.env);
  grasp_task_keys(v, p.task);
  grasp_source_keys(v, p.source);
  operator_keys(v, p.op);
  v.number(p.time_limit, {"run.time_limit", "s", "simulated time limit of a trial"},
           Range{0, 3600, true, false, "a trial simulates and records every cycle up to it: at most an hour"});
  v.choice(p.cycles_csv, {"record.cycles", "", "which trials write trial_<n>.csv"}, {"all", "first", "none"});
}

Schema grasp_schema() {
  Schema s = experiment_schema([](KeyVisitor& v) {
    GraspParams p;
    grasp_keys(v, p);
  });
  s.set_default("mode", std::string("direct"));
  s.set_default("scene", std::string("grasp"));
  s.set_default("run.trials", std::int64_t{5});  // the paper's protocol
  // SLSQP: a grasping cycle's problem (7 variables, no or a few dozen rows) solves in about 0.05 ms,
  // against Ipopt's 1.3 ms (its per-iteration floor, reference facts), which was half of a trial's
  // time; a trial must run at least 20 times faster than real time.
  s.set_default("solver.backend", std::string("slsqp"));
  // A kernel: a constant beta summed over ~7000 map points would be unbounded.
  s.set_default("modulation.beta", std::string("kernel"));
  s.set_default("modulation.beta_0", -0.05);
  s.set_default("modulation.sigma", 0.02);
  s.set_default("modulation.cutoff", 0.06);
  // The operator model's keys before the literature-based model (their meaning changed).
  for (const auto& [o, n] :
       std::initializer_list<std::pair<const char*, const char*>>{{"operator.sigma_bias", "operator.sigma_lateral"},
                                                                  {"operator.k_fitts", "operator.fitts_b"},
                                                                  {"operator.tau_steer", "operator.tau"}})
    s.rename(o, n);
  // Keys of earlier versions (grasp.* and grasp.operator.*) and their names now.
  for (const auto& [o, n] :
       std::initializer_list<std::pair<const char*, const char*>>{{"grasp.mode", "mode"},
                                                                  {"grasp.scene", "scene"},
                                                                  {"grasp.objects", "task.objects"},
                                                                  {"grasp.order", "task.order"},
                                                                  {"grasp.time_limit", "run.time_limit"},
                                                                  {"grasp.dt", "run.dt"},
                                                                  {"grasp.gain", "operator.gain"},
                                                                  {"grasp.u_max", "task.u_max"},
                                                                  {"grasp.omega_max", "task.omega_max"},
                                                                  {"grasp.source", "operator.source"},
                                                                  {"grasp.log", "operator.log"},
                                                                  {"grasp.grasp_radius", "contacts.grasp_radius"},
                                                                  {"grasp.v_rest", "task.v_rest"},
                                                                  {"grasp.probe_far", "contacts.clearance_far"},
                                                                  {"grasp.cycles_csv", "record.cycles"},
                                                                  {"grasp.render", "render.enabled"},
                                                                  {"grasp.render_width", "render.width"},
                                                                  {"grasp.render_height", "render.height"},
                                                                  {"grasp.camera", "render.camera"}})
    s.rename(o, n);
  for (const KeySpec& k : std::vector<KeySpec>(s.keys()))
    for (const char* prefix : {"operator.", "map."})
      if (k.name.rfind(prefix, 0) == 0) s.rename("grasp." + k.name, k.name);
  return s;
}

std::unique_ptr<GraspSetup> grasp_setup(Settings& s, bool probe) {
  auto g = std::make_unique<GraspSetup>();
  // The derived defaults in one pass, from the keys they derive from (the operator's profile, the
  // scene's home posture, the mode's own defaults; task.rho.clearance off unless the mode has
  // one), then every params struct filled once.
  operator_profile_resolve(s, std::get<std::string>(*s.get("operator.profile")));
  g->m = scene_load(std::get<std::string>(*s.get("scene")));
  g->arm = arm_make(g->m.get());
  const Vec7 home = arm_home(g->m.get(), g->arm);
  s.resolve("task.nominal", std::vector<double>(home.begin(), home.end()), scene_name(g->m.get()) + ": keyframe home");
  arbiter_defaults_resolve(s);
  s.resolve("task.rho.clearance", 0.0,
            "mode \"" + std::get<std::string>(*s.get("mode")) + "\" (no default for it: off)");
  s.read([&](KeyVisitor& v) { grasp_keys(v, g->p); });
  g->scene = grasp_scene_make(g->m.get());
  g->order = grasp_order(g->scene, g->p.env);
  // One grasp pose and one speed limit: the policy goes where the operator closes, no faster than it.
  g->p.task.policy.v_max = g->p.op.v_max;
  g->p.task.policy.grasp_offset = g->p.op.grasp_offset;
  g->p.task.policy.approach_height = g->p.op.approach_height;
  // Once, with every key resolved: what differs from the recording.
  g->log = replay_rows(s, g->p.source, g->p.common.dt, g->p.time_limit, g->m.get());
  const ClearanceModel geometry(g->scene, g->arm, g->p.env.clearance);
  g->cover_protrusion = geometry.protrusion();
  if (g->p.source.source == "simulated") {
    g->op.view_axis = camera_axis(g->m.get(), g->p.common.render.camera);
    g->op.static_shapes = geometry.static_shapes();
    // What the operator sees of the scene at the start (its route) and what it is told of the robot.
    DataPtr d = data_make(g->m.get());
    scene_reset(g->m.get(), d.get(), "home");
    g->op.route = {route_solids(g->scene, d.get()), gripper_side_reach(g->scene, d.get()),
                   fingertip_depth(g->scene, d.get()),
                   gripper_yaw(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat +
                                                                                              9 * g->scene.tcp_site))};
    const std::string& told = g->p.op.told;
    g->op.told_assists = told == "arbiter" ? arbiter_make(g->p.common.mode, s)->assists() : told == "assists";
    if (probe) {
      g->probe = assistance_probe(*g, s);
      g->op.assist = g->probe.measure;
    }
  }
  return g;
}

std::vector<std::string> GraspRecorder::extra_columns() const {
  return {"phase",
          "target",
          "predicted",
          "predicted_confidence",
          "held_obj",
          "placed",
          "v_x_mps",
          "v_y_mps",
          "v_z_mps",
          "obj_x_m",
          "obj_y_m",
          "obj_z_m",
          "obj_speed_mps",
          "yaw_goal_rad",
          "clearance_m",
          "clearance_perceived_m",
          "margin_m",
          "reliance",
          "clearance_pairs",
          "clearance_acting",
          "contacts",
          "predicted_closest",
          "predicted_maxent",
          "maxent_p_top",
          "maxent_entropy_nats",
          "protective_stop"};
}

void GraspRecorder::extra(const Cycle&, std::vector<double>& v) const {
  const int target = op_.target();
  Vec3 obj = Vec3::Zero();
  double speed = 0;
  if (target >= 0) {
    obj = env_.view().objects[static_cast<std::size_t>(target)];
    speed = object_speed(env_.scene(), env_.data(), target);
  }
  int placed = 0;
  for (char c : env_.view().placed) placed += c;
  const OperatorModel* om = op_.model();
  double p_top = 0;
  for (double q : task_.maxent().p()) p_top = std::max(p_top, q);
  v = {static_cast<double>(op_.phase()),
       static_cast<double>(target),
       static_cast<double>(task_.predicted()),
       task_.confidence(),
       static_cast<double>(env_.held_object()),
       static_cast<double>(placed),
       op_.v().x(),
       op_.v().y(),
       op_.v().z(),
       obj.x(),
       obj.y(),
       obj.z(),
       speed,
       task_.yaw_goal(),
       op_.clearance(),
       om ? om->perceived_clearance() : NAN,
       om ? om->margin() : NAN,
       om ? om->reliance() : NAN,
       static_cast<double>(task_.clearance_pairs()),
       static_cast<double>(task_.clearance_acting()),
       static_cast<double>(env_.contacts()),
       static_cast<double>(task_.closest().predicted()),
       static_cast<double>(task_.maxent().predicted()),
       p_top,
       task_.maxent().entropy(),
       env_.stopped() ? 1.0 : 0.0};
}

void prediction_summary(const Recorder& rec, nlohmann::json& out) {
  const std::vector<double> target = rec.column("target"), held = rec.column("held_obj"),
                            entropy = rec.column("maxent_entropy_nats");
  for (const char* rule : {"closest", "maxent"}) {
    const std::vector<double> pred = rec.column(std::string("predicted_") + rule);
    // Cycles the operator is going for an object with none held: the top goal is its target.
    int going = 0, right = 0;
    // Turns to a new object: cycles until the prediction is that object (a turn the prediction
    // has not followed by the next turn or the end counts as not followed).
    int turns = 0, followed = 0, missed = 0;
    double lag_sum = 0;
    int since = -1;
    double last = -1;
    for (std::size_t i = 0; i < target.size(); ++i) {
      if (target[i] != last) {
        if (since >= 0) ++missed;
        since = target[i] >= 0 ? 0 : -1;
        turns += target[i] >= 0;
        last = target[i];
      }
      if (target[i] < 0 || held[i] >= 0) continue;
      ++going;
      right += pred[i] == target[i];
      if (since >= 0 && pred[i] == target[i]) {
        lag_sum += since;
        ++followed;
        since = -1;
      } else if (since >= 0) {
        ++since;
      }
    }
    if (since >= 0) ++missed;
    const std::string k = std::string("prediction_") + rule + "_";
    out[k + "correct_cycles_fraction"] = going ? static_cast<double>(right) / going : 0.0;
    out[k + "follow_cycles_mean"] = followed ? lag_sum / followed : 0.0;
    out[k + "turns_not_followed"] = missed;
    out[k + "turns"] = turns;
  }
  double h = 0;
  int n = 0;
  for (std::size_t i = 0; i < entropy.size(); ++i)
    if (held[i] < 0 && target[i] >= 0) h += entropy[i], ++n;
  out["prediction_maxent_entropy_mean_nats"] = n ? h / n : 0.0;
}

void contact_summary(const Recorder& rec, nlohmann::json& out) {
  using Ph = OperatorModel::Phase;
  constexpr int kPhases = static_cast<int>(Ph::Stopped) + 1;
  const std::vector<double> contacts = rec.column("contacts"), phase = rec.column("phase"),
                            target = rec.column("target"), pred = rec.column("predicted"),
                            held = rec.column("held_obj");
  const std::vector<CycleRow>& rows = rec.rows();
  std::array<std::array<int, kPhases>, kClasses> by{};
  std::array<int, kClasses> wrong{}, assisted{};
  std::uint64_t prev = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const auto mask = static_cast<std::uint64_t>(contacts[i]);
    const std::uint64_t on = mask & ~prev;  // GraspEnv::after_step's onsets
    prev = mask;
    if (!on) continue;
    const int ph = phase[i] < 0 ? static_cast<int>(Ph::Done) : std::clamp(static_cast<int>(phase[i]), 0, kPhases - 1);
    const bool goal_wrong = target[i] >= 0 && held[i] < 0 && pred[i] != target[i];
    const bool acted = rows[i].g_A.squaredNorm() > 0;
    for (int k = 0; k < kClasses; ++k) {
      const int n = std::popcount(on & GraspEnv::kClassBits[k]);
      by[static_cast<std::size_t>(k)][static_cast<std::size_t>(ph)] += n;
      wrong[static_cast<std::size_t>(k)] += goal_wrong ? n : 0;
      assisted[static_cast<std::size_t>(k)] += acted ? n : 0;
    }
  }
  for (int k = 0; k < kClasses; ++k) {
    const std::string c = std::string("collisions_") + contact_class_name(k) + "_";
    for (int ph = 0; ph < kPhases; ++ph)
      out[c + OperatorModel::phase_name(static_cast<Ph>(ph))] =
          by[static_cast<std::size_t>(k)][static_cast<std::size_t>(ph)];
    out[c + "goal_wrong"] = wrong[static_cast<std::size_t>(k)];
    out[c + "assisted"] = assisted[static_cast<std::size_t>(k)];
  }
}

GraspTrial::GraspTrial(const GraspSetup& g, const Settings& s, std::uint64_t seed)
    : GraspTrial(g, s, command_source_make(g.p.source, g.p.op, g.scene, g.order, g.p.common.dt, seed, g.op, g.log)) {}

GraspTrial::GraspTrial(const GraspSetup& g, const Settings& s, std::unique_ptr<CommandSource> src,
                       std::unique_ptr<Arbiter> arb)
    : env(g.m.get(), g.arm, g.scene, g.order, g.p.env, g.p.common.dt),
      source(std::move(src)),
      op(env, *source, g.p.source.gain),
      task(env, g.p.task),
      arbiter(arb ? std::move(arb) : arbiter_make(g.p.common.mode, s)),
      solver(solver_make(g.p.common.solver)),
      rec(env, op, task),
      episode(env, op, *arbiter, task, *solver, rec) {
  limits.time_limit = g.p.time_limit;
  limits.u_max = g.p.task.u_max;
  limits.grace = 2.0;
  op_params = g.p.op;
}

TrialResult GraspTrial::run(int trial, std::uint64_t seed, const std::function<void(const Cycle&)>& on_cycle) {
  const double w0 = wall_s(), c0 = thread_cpu_s();
  const EpisodeEnd end = episode.run(limits, on_cycle);
  env.finish();
  TrialResult r;
  r.trial = trial;
  r.seed = seed;
  r.stop_reason = end.reason;
  r.sim_time = end.t;
  r.completed = end.reason == "completed";
  // A trial that did not finish counts with the time limit, however it ended.
  r.completion_time = r.completed ? end.t : limits.time_limit;
  r.tally = env.tally();
  r.wall_s = wall_s() - w0;
  r.cpu_s = thread_cpu_s() - c0;
  if (const OperatorModel* m = op.model()) {
    r.reliance = m->reliance();
    r.approaches = m->approaches();
  }
  const OperatorParams& o = op_params;
  r.operation["protective_stop_robot_s"] = r.tally.stop_cycles * env.dt();
  operator_summary(rec, env.dt(), o.v_max, o.close_time * r.tally.grasp_attempts + o.open_time * r.tally.objects_placed,
                   r.completion_time, r.operation);
  r.solver = solver_summary(rec.rows(), env.dt());
  r.activity = activity_summary(rec.rows());
  arbiter_acted(arbiter->name(), r.activity);
  const std::vector<double> acting = rec.column("clearance_acting");
  prediction_summary(rec, r.activity);
  contact_summary(rec, r.contacts);
  r.activity["clearance_acting_cycles_fraction"] =
      acting.empty()
          ? 0.0
          : static_cast<double>(std::count_if(acting.begin(), acting.end(), [](double a) { return a > 0; })) /
                static_cast<double>(acting.size());
  return r;
}

nlohmann::json grasp_phase_stall(const std::vector<nlohmann::json>& trials) {
  nlohmann::json worst = {{"ratio", 0.0}, {"phase", ""}};
  for (const char* ph : {"approach", "descend", "close", "lift", "carry", "release"}) {
    const std::string key = std::string("phase_time_") + ph + "_s";
    std::vector<double> t;
    for (const nlohmann::json& r : trials)
      if (r.contains(key)) t.push_back(r[key].get<double>());
    const double med = t.empty() ? 0.0 : stats_median(t);
    if (!(med > 0)) continue;
    const double ratio = *std::max_element(t.begin(), t.end()) / med;
    if (ratio > worst["ratio"].get<double>()) worst = {{"ratio", ratio}, {"phase", ph}};
  }
  return worst;
}

namespace {

nlohmann::json result_json(const TrialResult& r) {
  const GraspTally& t = r.tally;
  nlohmann::json j = {{"trial", r.trial},
                      {"seed", r.seed},
                      {"completed", r.completed},
                      {"completion_time_s", r.completion_time},
                      {"sim_time_s", r.sim_time},
                      {"trial_wall_s", r.wall_s},
                      {"trial_cpu_s", r.cpu_s},
                      {"stop_reason", r.stop_reason},
                      {"objects_target", t.objects_target},
                      {"objects_placed", t.objects_placed},
                      {"collisions", t.collisions()},
                      {"contact_cycles", t.contact_cycles},
                      {"target_table_onsets", t.target_table_onsets},
                      {"target_table_cycles", t.target_table_cycles},
                      {"min_clearance_m", t.min_clearance_all()},
                      {"grasp_attempts", t.grasp_attempts},
                      {"grasp_failures", t.grasp_failures},
                      {"reliance_final", r.reliance},
                      {"close_approaches", r.approaches},
                      {"protective_stops", t.stops},
                      {"solver", r.solver},
                      {"activity", r.activity}};
  j.update(r.operation);
  for (int k = 0; k < kClasses; ++k) {
    const std::string c = contact_class_name(k);
    j["collisions_" + c] = t.onsets[static_cast<std::size_t>(k)];
    j["contact_cycles_" + c] = t.cycles[static_cast<std::size_t>(k)];
    j["min_clearance_" + c + "_m"] = t.min_clearance[static_cast<std::size_t>(k)];
  }
  j.update(r.contacts);
  return j;
}

nlohmann::json mean_std(const std::vector<double>& v) {
  return {{"mean", stats_mean(v)}, {"std", stats_std(v)}, {"n", v.size()}};
}

Image side_by_side(const Image& a, const Image& b) {
  Image out;
  out.width = a.width + b.width;
  out.height = std::max(a.height, b.height);
  out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 255);
  for (int y = 0; y < a.height; ++y)
    std::copy_n(a.rgb.begin() + static_cast<std::ptrdiff_t>(y) * a.width * 3, a.width * 3,
                out.rgb.begin() + static_cast<std::ptrdiff_t>(y) * out.width * 3);
  for (int y = 0; y < b.height; ++y)
    std::copy_n(b.rgb.begin() + static_cast<std::ptrdiff_t>(y) * b.width * 3, b.width * 3,
                out.rgb.begin() + (static_cast<std::ptrdiff_t>(y) * out.width + a.width) * 3);
  return out;
}

}  // namespace

namespace {

// One trial of a grasping run: seed + i, its plug points anew (trial n of a run is the trial of
// its seed run alone).
class GraspTrialRun final : public ExperimentTrial {
 public:
  GraspTrialRun(const GraspSetup& g, const Settings& s, int i, std::uint64_t seed)
      : trial(g, s, seed), i_(i), seed_(seed) {}
  void run(const std::function<void(const Cycle&)>& on_cycle) override { result = trial.run(i_ + 1, seed_, on_cycle); }
  const mjData* data() const override { return trial.env.data(); }
  const Recorder& recorder() const override { return trial.rec; }

  GraspTrial trial;
  TrialResult result;

 private:
  int i_;
  std::uint64_t seed_;
};

class GraspRun final : public ExperimentJob {
 public:
  GraspRun(Settings& s, std::uint64_t seed, bool check_only) : s_(s), seed_(seed), g_(grasp_setup(s, !check_only)) {
    // Trial n has seed + n - 1: past 2^64 - 1 it would wrap to 0, another run's first trial.
    if (const auto more = static_cast<std::uint64_t>(g_->p.common.trials - 1); seed > UINT64_MAX - more)
      throw InputError("seed " + std::to_string(seed) + " with " + std::to_string(more + 1) +
                       " trials: trial n has seed + n - 1, past 2^64 - 1; expected a seed of at most " +
                       std::to_string(UINT64_MAX - more));
  }

  const mjModel* model() const override { return g_->m.get(); }
  const CommonParams& common() const override { return g_->p.common; }
  double trial_cycles() const override { return std::ceil(g_->p.time_limit / g_->p.common.dt); }
  std::unique_ptr<ExperimentTrial> trial(int i) override {
    return std::make_unique<GraspTrialRun>(*g_, s_, i, seed_ + static_cast<std::uint64_t>(i));
  }

  void before(int i, ExperimentTrial& t, OffscreenRenderer* renderer) override {
    if (i > 0 || !g_->p.common.render.enabled) return;
    GraspTrial& trial = static_cast<GraspTrialRun&>(t).trial;
    trial.env.reset();
    start_ = renderer->render(trial.env.data(), g_->p.common.render.camera);
  }

  std::string after(int i, ExperimentTrial& t, OutputDir& out, OffscreenRenderer* renderer) override {
    const GraspParams& p = g_->p;
    auto& run = static_cast<GraspTrialRun&>(t);
    GraspTrial& trial = run.trial;
    const TrialResult& r = run.result;
    if (p.common.render.enabled && i == 0)
      png_write(out.file("scene.png"),
                side_by_side(start_, renderer->render(trial.env.forward(), p.common.render.camera)));
    if (p.cycles_csv == "all" || (p.cycles_csv == "first" && i == 0))
      write_text(out.file("trial_" + std::to_string(i + 1) + ".csv"), trial.rec.csv());
    write_text(out.file("commands_" + std::to_string(i + 1) + ".csv"),
               command_log_format(trial.op.commands(),
                                  command_log_header(s_, i + 1, seed_ + static_cast<std::uint64_t>(i), g_->m.get())));
    per_trial_.push_back(result_json(r));
    const GraspTally& c = r.tally;
    completed_ += r.completed ? 1 : 0;
    if (failure_.empty() && r.stop_reason.rfind("simulation unstable", 0) == 0) failure_ = r.stop_reason;
    std::ostringstream line;
    line << "trial " << (i + 1) << "/" << p.common.trials << " (" << p.common.mode << "): " << r.stop_reason << ", "
         << c.objects_placed << "/" << c.objects_target << " placed, time " << r.completion_time << " s, collisions "
         << c.collisions() << " (" << c.onsets[kObstacle] << " obstacles, " << c.onsets[kBin] << " bin, "
         << c.onsets[kObject] << " objects, " << c.onsets[kTable] << " table; " << c.target_table_onsets
         << " fingers on the table at the target, not counted), min clearance " << c.min_clearance_all()
         << " m, grasps " << c.grasp_attempts << " (" << c.grasp_failures << " failed)";
    line_ = line.str();
    return trial.rec.csv(/*timing=*/false);
  }

  nlohmann::json finish(OutputDir&, OffscreenRenderer*) override {
    const GraspParams& p = g_->p;
    nlohmann::json metrics = {{"mode", p.common.mode},
                              {"source", p.source.source},
                              {"operator_profile", p.op.profile},
                              {"trials", p.common.trials},
                              {"seed", seed_},
                              {"completed", completed_}};
    // Mean, std and n over the trials of every per-trial number that is not the trial's identity.
    // (A number a trial lacks, e.g. margin_kept_m of a trial never near a solid, is left out.)
    for (const auto& [key, value] : per_trial_[0].items()) {
      if (key == "trial" || key == "seed" || value.is_object() || value.is_array() || value.is_string() ||
          value.is_boolean())
        continue;
      std::vector<double> v;
      for (const nlohmann::json& t : per_trial_)
        if (t[key].is_number()) v.push_back(t[key].get<double>());
      metrics[key] = mean_std(v);
    }
    metrics["phase_stall"] = grasp_phase_stall(per_trial_);
    std::vector<double> iters;
    for (const nlohmann::json& t : per_trial_) iters.push_back(t["solver"]["iterations_mean"].get<double>());
    metrics["solver_iterations"] = mean_std(iters);
    // What each mechanism did (activity_summary and the clearance cost), over the trials: a
    // comparison counts only where the compared mechanism acted.
    for (const auto& [key, value] : per_trial_[0]["activity"].items()) {
      std::vector<double> v;
      for (const nlohmann::json& t : per_trial_) v.push_back(t["activity"][key].get<double>());
      metrics["activity"][key] = mean_std(v);
    }
    const AssistanceProbe& a = g_->probe;
    metrics["assistance"] = {{"margin_m", a.measure.margin},   {"capture_m", a.measure.capture},
                             {"capture_offsets_m", a.offsets}, {"capture_errors_m", a.errors},
                             {"probe_sim_s", a.sim_s},         {"cover_protrusion_m", g_->cover_protrusion}};
    metrics["per_trial"] = per_trial_;
    return metrics;
  }

  std::string trial_line(int) const override { return line_; }
  std::string failure() const override { return failure_.empty() ? "" : "a trial stopped: " + failure_; }

 private:
  const Settings& s_;
  std::uint64_t seed_;
  std::unique_ptr<GraspSetup> g_;
  std::string line_;  // the last trial's line
  Image start_;       // trial 1 before it starts, for scene.png
  std::vector<nlohmann::json> per_trial_;
  int completed_ = 0;
  std::string failure_;  // the first trial's instability
};

std::string grasp_summary(const nlohmann::json& m, const std::string& out) {
  return "grasp " + m["mode"].get<std::string>() + ": " + std::to_string(m["completed"].get<int>()) + "/" +
         std::to_string(m["trials"].get<int>()) + " trials completed -> " + out;
}

const bool registered = Registry<ExperimentDef>::add(
    {"grasp",
     "Clearing task (paper Fig. 2, 4): the arbiters compared with an operator",
     grasp_schema,
     [](Settings& s, std::uint64_t seed, bool check_only) -> std::unique_ptr<ExperimentJob> {
       return std::make_unique<GraspRun>(s, seed, check_only);
     },
     grasp_summary,
     {{"--log",
       "Replay a recorded 50 Hz command log (CSV t,vx,vy,vz,grip)",
       "operator.log",
       {"operator.source=\"replay\""},
       true},
      {"--joystick",
       "Drive with a Linux joystick device, e.g. /dev/input/js0",
       "operator.joystick.device",
       {"operator.source=\"joystick\""},
       false,
       "--log"}},
     // A replay runs under the config its command log was recorded with, for the keys not given now.
     replay_config,
     "metrics.json, trial_<n>.csv (one row a cycle), commands_<n>.csv (the operator's commands, replayable "
     "with --log) and scene.png"});

}  // namespace

}  // namespace sa

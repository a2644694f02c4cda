#include "spray/spray_experiment.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "arbiter/arbiter.hpp"
#include "episode/episode.hpp"
#include "spray/coverage_image.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"
#include "util/hash.hpp"
#include "util/output_dir.hpp"
#include "util/png.hpp"
#include "util/registry.hpp"
#include "util/stats.hpp"

namespace sa {

void spray_keys(KeyVisitor& v, SprayParams& p) {
  common_keys(v, p.common);
  raster_keys(v, p.op);
  spray_task_keys(v, p.task);
  deposition_keys(v, p.dep);
  coverage_keys(v, p.cov);
  v.number(p.image_h_max,
           {"coverage.image_h_max", "m", "thickness at the top of coverage.png's colour scale, 0 = the maximum"},
           kNonNegative);
  // Off by default: about 340 kB a run, which only Fig. 6's difference maps need.
  v.flag(p.thickness_csv, {"record.thickness", "", "write thickness.csv: the sprayed thickness of every grid cell"});
}

Schema spray_schema() {
  Schema s = experiment_schema([](KeyVisitor& v) {
    SprayParams p;
    spray_keys(v, p);
  });
  s.set_default("mode", std::string("modulation"));
  s.set_default("scene", std::string("spray"));
  // The local mechanisms' defaults follow the planned raster (spray_resolve).
  s.set_derived("modulation.beta_0",
                "constant beta: -1e-4 (the paper's tuning); kernel: the push of the "
                "constraint's default, docs/spraying.md \"The acting regime\"");
  s.set_derived("modulation.sigma", "the planned raster: cutoff / 3, docs/spraying.md \"The acting regime\"");
  s.set_derived("modulation.cutoff", "the planned raster: min(L, 2 s), docs/spraying.md \"The acting regime\"");
  s.set_default("solver.time_limit", 0.0);
  s.rename("run.repetitions", "run.trials");  // one key for every experiment's trials
  return s;
}

SprayTrial::SprayTrial(const SpraySetup& g, const Settings& s, const std::vector<Vec2>& input,
                       std::unique_ptr<Arbiter> arb)
    : env(g.m.get(), g.arm, g.nozzle, g.wall, g.p.task.psi, g.p.dep, g.p.common.dt),
      task(env, g.p.task),
      op(env.wall(), input, g.p.op.approach_cycles),
      arbiter(arb ? std::move(arb) : arbiter_make(g.p.common.mode, s)),
      solver(solver_make(g.p.common.solver)),
      rec(env, task, op),
      episode(env, op, *arbiter, task, *solver, rec),
      // The video's colour scale: twice the thickness a perfectly uniform job would lay, so
      // overlap shows bright.
      h_video_(2 * g.p.dep.Q * g.p.common.dt * static_cast<double>(input.size()) / g.wall.target.area()) {}

std::vector<Marker> SprayTrial::markers() const {
  return coverage_markers(env.deposition().grid(), env.wall(), 0.025, h_video_);
}

std::vector<std::string> SprayRecorder::extra_columns() const {
  return {"h_u_m", "h_v_m", "phi_u_m", "phi_v_m", "p_u_m", "p_v_m", "standoff_m", "angle_deg", "off_wall"};
}

void SprayRecorder::extra(const Cycle& c, std::vector<double>& v) const {
  const Vec2 phi = wall_chart(env_.wall(), c.phi);
  v = {op_.h_uv().x(),
       op_.h_uv().y(),
       phi.x(),
       phi.y(),
       task_.p_uv().x(),
       task_.p_uv().y(),
       env_.standoff(),
       env_.angle() * 180 / M_PI,
       env_.off_wall() ? 1.0 : 0.0};
}

namespace {

std::string timing_csv(const std::vector<std::vector<CycleRow>>& reps) {
  std::string t =
      "repetition,cycle,n_points,setup_wall_s,solve_wall_s,setup_cpu_s,solve_cpu_s,iterations,active,status\n";
  char buf[200];
  for (std::size_t rep = 0; rep < reps.size(); ++rep)
    for (std::size_t k = 0; k < reps[rep].size(); ++k) {
      const CycleRow& r = reps[rep][k];
      std::snprintf(buf, sizeof(buf), "%zu,%zu,%d,%.3e,%.3e,%.3e,%.3e,%d,%d,%s\n", rep, k, r.n_points, r.r.setup_s,
                    r.r.solve_s, r.r.setup_cpu_s, r.r.solve_cpu_s, r.r.solve.iterations, r.active,
                    r.r.solve.status.c_str());
      t += buf;
    }
  return t;
}

// The spraying cycles of a record (the approach has the spray off).
std::vector<CycleRow> spraying(const std::vector<CycleRow>& rows) {
  std::vector<CycleRow> out;
  for (const CycleRow& r : rows)
    if (r.tool) out.push_back(r);
  return out;
}

// The paper's Fig. 7 statistics over the repetitions: iterations mean and std over all cycles;
// mean-variance = the variance over repetitions of each cycle's time, averaged over cycles.
nlohmann::json timing_json(const std::vector<std::vector<CycleRow>>& reps) {
  std::vector<double> iters, var_setup, var_solve, var_setup_cpu, var_solve_cpu;
  for (std::size_t k = 0; k < reps[0].size(); ++k) {
    std::vector<double> su, so, suc, soc;
    for (const auto& rep : reps) {
      if (k >= rep.size()) continue;
      su.push_back(rep[k].r.setup_s);
      so.push_back(rep[k].r.solve_s);
      suc.push_back(rep[k].r.setup_cpu_s);
      soc.push_back(rep[k].r.solve_cpu_s);
      iters.push_back(rep[k].r.solve.iterations);
    }
    var_setup.push_back(std::pow(stats_std(su), 2));
    var_solve.push_back(std::pow(stats_std(so), 2));
    var_setup_cpu.push_back(std::pow(stats_std(suc), 2));
    var_solve_cpu.push_back(std::pow(stats_std(soc), 2));
  }
  return {{"repetitions", reps.size()},
          {"iterations_mean", stats_mean(iters)},
          {"iterations_std", stats_std(iters)},
          {"setup_wall_mean_variance_s2", stats_mean(var_setup)},
          {"solve_wall_mean_variance_s2", stats_mean(var_solve)},
          {"setup_cpu_mean_variance_s2", stats_mean(var_setup_cpu)},
          {"solve_cpu_mean_variance_s2", stats_mean(var_solve_cpu)}};
}

}  // namespace

ActingDefaults spray_resolve(Settings& s, const mjModel* m) {
  arbiter_defaults_resolve(s);
  SprayParams p;
  s.read([&](KeyVisitor& v) { spray_keys(v, p); });
  const Arm arm = arm_make(m);
  const Vec7 home = arm_home(m, arm);
  s.resolve("task.standoff", spray_standoff(m), scene_name(m) + ": numeric spray_standoff");
  s.resolve("task.nominal", std::vector<double>(home.begin(), home.end()), scene_name(m) + ": keyframe home");
  const ActingDefaults d = spray_acting_defaults(raster_geometry(wall_from_model(m).target, p.op), p.task.delay);
  const std::string from = "the planned raster (docs/spraying.md \"The acting regime\")";
  // A derived default is checked only where the mode's mechanism reads it (ArbiterDef::uses):
  // direct control with a huge history.delay does not fail on a radius it never uses.
  const auto used = [&](const char* key) { return arbiter_uses(p.common.mode, key); };
  s.resolve("task.avoid_radius", d.avoid_radius, from, used("task.avoid_radius"));
  s.resolve("modulation.sigma", d.sigma, from, used("modulation.sigma"));
  s.resolve("modulation.cutoff", d.cutoff, from, used("modulation.cutoff"));
  Modulation mod = modulation_params(s);  // sigma and cutoff as they now are
  if (mod.beta == Modulation::Beta::Kernel) {
    if (const double b = kernel_default_beta_0(d, mod); b != 0)
      s.resolve("modulation.beta_0", b, from, used("modulation.beta_0"));
  }
  s.resolve("modulation.beta_0", kConstantBeta0,
            "the paper's constant tuning (docs/spraying.md \"The acting regime\")");
  return d;
}

std::unique_ptr<SpraySetup> spray_setup(Settings& s) {
  auto g = std::make_unique<SpraySetup>();
  g->m = scene_load(std::get<std::string>(*s.get("scene")));
  g->arm = arm_make(g->m.get());
  g->nozzle = scene_id(g->m.get(), mjOBJ_SITE, "nozzle");
  g->wall = wall_from_model(g->m.get());
  wall_geom_check(g->m.get(), g->wall);
  g->acting = spray_resolve(s, g->m.get());
  s.read([&](KeyVisitor& v) { spray_keys(v, g->p); });
  g->mod = modulation_params(s);
  return g;
}

namespace {

// A spraying run: the scene and params read once, the job's metrics from its first trial, the
// timing statistics over all of them.
class SprayRun final : public ExperimentJob {
 public:
  SprayRun(Settings& s, std::uint64_t seed) : s_(s), seed_(seed), g_(spray_setup(s)) {
    input_ = operator_raster(g_->wall.target, g_->p.op, seed);
    can_ = spray_acting_check(g_->wall, input_, g_->p.task.delay, *g_->p.task.avoid_radius, g_->mod);
  }

  const mjModel* model() const override { return g_->m.get(); }
  const CommonParams& common() const override { return g_->p.common; }
  double trial_cycles() const override { return g_->p.op.approach_cycles + static_cast<double>(input_.size()); }
  std::unique_ptr<ExperimentTrial> trial(int) override { return std::make_unique<SprayTrial>(*g_, s_, input_); }

  void before(int i, ExperimentTrial&, OffscreenRenderer*) override {
    if (i > 0) return;
    // Whether the mode's mechanism can act on the planned raster at all (spray/acting_regime.hpp).
    const auto uses = [&](const std::string& key) { return arbiter_uses(g_->p.common.mode, key); };
    for (const std::string& w : acting_warnings(uses, g_->acting, can_, *g_->p.task.avoid_radius, g_->mod))
      std::fprintf(stderr, "sabench spray: warning: %s\n", w.c_str());
  }

  std::string after(int i, ExperimentTrial& t, OutputDir& out, OffscreenRenderer* renderer) override {
    auto& job = static_cast<SprayTrial&>(t);
    reps_.push_back(spraying(job.rec.rows()));
    if (i > 0) return "";  // the same trajectory again: only the clocks differ, and they are not in the digest
    end_ = job.end;
    job_metrics(job);
    write_text(out.file("cycles.csv"), job.rec.csv());
    std::vector<Vec2> input_uv, sprayed_uv;
    const std::vector<double> hu = job.rec.column("h_u_m"), hv = job.rec.column("h_v_m"),
                              pu = job.rec.column("phi_u_m"), pv = job.rec.column("phi_v_m");
    for (std::size_t k = 0; k < job.rec.rows().size(); ++k)
      if (job.rec.rows()[k].tool) {
        input_uv.emplace_back(hu[k], hv[k]);
        sprayed_uv.emplace_back(pu[k], pv[k]);
      }
    CoverageImageOptions img_opt;
    img_opt.h_max = g_->p.image_h_max;
    png_write(out.file("coverage.png"),
              coverage_image(job.env.deposition().grid(), g_->wall.target, input_uv, sprayed_uv, img_opt));
    if (g_->p.thickness_csv)
      write_text(out.file("thickness.csv"), thickness_csv(job.env.deposition().grid(), g_->wall.target));
    if (g_->p.common.render.enabled)
      png_write(out.file("scene.png"), renderer->render(job.env.forward(), g_->p.common.render.camera));
    return job.rec.csv(/*timing=*/false);
  }

  bool stop() const override { return end_.unstable(); }

  nlohmann::json finish(OutputDir& out, OffscreenRenderer*) override {
    // A job that ran to its end but whose quality metrics are not numbers has no result. (One that
    // stopped, unstable, is written with what it has and says so.)
    std::string bad;
    for (const char* k : {"coverage", "overlap_thickness", "overlap_passes", "thickness_cv", "overspray"})
      if (!end_.unstable() && !j_["coverage"][k].is_number()) bad += (bad.empty() ? "" : ", ") + std::string(k);
    if (!bad.empty()) {
      // Why, from what is defined: the shares of sprayed cells need one, the CV material on the target.
      const nlohmann::json& c = j_["coverage"];
      const auto m = [&](const char* k) { return c[k].is_number() ? value_text(c[k].get<double>()) + " m" : "?"; };
      std::string why;
      if (c["sprayed_cells"] == 0)
        why = "no cell got 0.1% of the target thickness h* = " + m("target_thickness_m") + " (the thickest " +
              m("thickness_max_m") + "; coverage.target_thickness, or a spot of task.psi smaller than deposition.cell)";
      else if (!c["thickness_cv"].is_number()) why = "the target got no material";
      throw RuntimeError("the job's metrics are not finite (" + bad + ")" + (why.empty() ? "" : ": " + why) +
                         "; nothing was written to '" + out.final_path() + "'");
    }
    write_text(out.file("timing.csv"), timing_csv(reps_));
    j_["timing"] = timing_json(reps_);
    return j_;
  }

  std::string failure() const override { return end_.unstable() ? "the job stopped: " + end_.reason : ""; }

 private:
  // The job's metrics, over its spraying cycles.
  void job_metrics(const SprayTrial& job) {
    const std::vector<CycleRow>& rows = reps_[0];
    const Deposition& dep = job.env.deposition();
    const CoverageMetrics cm = coverage_metrics(dep.grid(), g_->wall.target, dep.emitted(), g_->p.cov);
    const std::vector<double> angle_col = job.rec.column("angle_deg"), standoff_col = job.rec.column("standoff_m"),
                              off_col = job.rec.column("off_wall");
    std::vector<double> angle, standoff_err, track;
    int off_wall = 0;
    for (std::size_t k = 0; k < job.rec.rows().size(); ++k) {
      if (!job.rec.rows()[k].tool) continue;
      angle.push_back(angle_col[k]);
      standoff_err.push_back(std::abs(standoff_col[k] - *g_->p.task.standoff));
      track.push_back(job.rec.rows()[k].tracking_error);
      off_wall += off_col[k] > 0;
    }
    nlohmann::json solver = solver_summary(rows, g_->p.common.dt);
    solver["backend"] = g_->p.common.solver.backend;
    j_["mode"] = g_->p.common.mode;
    j_["scene"] = g_->p.common.scene;
    j_["seed"] = seed_;
    j_["completed"] = !end_.unstable();
    j_["stop_reason"] = end_.unstable() ? end_.reason : "";
    j_["cycles"] = rows.size();
    j_["coverage"] = to_json(cm);
    j_["angle_mean_deg"] = stats_mean(angle);
    j_["angle_max_deg"] = stats_max(angle);
    j_["standoff_error_mean_mm"] = 1e3 * stats_mean(standoff_err);
    j_["standoff_error_max_mm"] = 1e3 * stats_max(standoff_err);
    j_["tracking_error_mean_rad"] = stats_mean(track);
    j_["tracking_error_max_rad"] = stats_max(track);
    j_["off_wall_cycles"] = off_wall;
    j_["solver"] = solver;
    j_["activity"] = activity_summary(rows);
    arbiter_acted(g_->p.common.mode, j_["activity"]);
    j_["acting"] = acting_json(g_->acting, can_, *g_->p.task.avoid_radius, g_->mod);
  }

  const Settings& s_;
  std::uint64_t seed_;
  std::unique_ptr<SpraySetup> g_;
  std::vector<Vec2> input_;
  ActingCheck can_;
  std::vector<std::vector<CycleRow>> reps_;
  EpisodeEnd end_;
  nlohmann::json j_;
};

std::string spray_summary(const nlohmann::json& m, const std::string& out) {
  const auto& cov = m["coverage"];
  const auto num = [](const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; };
  char line[512];
  std::snprintf(line, sizeof(line),
                "spray %s on %s: %d cycles, coverage %.3f, overlap %.3f, thickness cv %.3f, overspray %.3f, "
                "solver failures %d, run %.2f s -> %s",
                m["mode"].get<std::string>().c_str(), m["scene"].get<std::string>().c_str(), m["cycles"].get<int>(),
                num(cov["coverage"]), num(cov["overlap_thickness"]), num(cov["thickness_cv"]), num(cov["overspray"]),
                m["solver"]["failures"].get<int>(), m["run_time_s"].get<double>(), out.c_str());
  return line;
}

const bool registered =
    Registry<ExperimentDef>::add({"spray",
                                  "Run one spraying job (paper Fig. 5-7)",
                                  spray_schema,
                                  [](Settings& s, std::uint64_t seed, bool) -> std::unique_ptr<ExperimentJob> {
                                    return std::make_unique<SprayRun>(s, seed);
                                  },
                                  spray_summary,
                                  {},
                                  nullptr,
                                  "metrics.json, cycles.csv (one row a cycle), timing.csv (every trial's cycles), "
                                  "coverage.png, scene.png and, with record.thickness, thickness.csv"});

}  // namespace

}  // namespace sa

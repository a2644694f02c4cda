#pragma once
// The spraying experiment of section VI-B: one spraying job in a spray scene, composed of the
// episode's plug points: SprayEnv (physics, phi_t by ray cast, deposition), RasterOperator (the
// synthetic input), the arbiter of `mode`, SprayTask (the terms, e_{0:t}) and SprayRecorder.
// Registered as experiment "spray" (episode/experiment.hpp runs it). Its trials (run.trials > 1)
// run the same job again for timing (same input and seed: only the clocks differ), as the paper's
// Fig. 7 protocol; the metrics are the first trial's, the timing statistics over all of them.
//
// Writes into DIR (all or nothing, util/output_dir.hpp): cycles.csv (every cycle, approach
// included), metrics.json, coverage.png, scene.png, and timing.csv (every trial's spraying
// cycles).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "episode/episode.hpp"
#include "episode/experiment.hpp"
#include "robot/scene.hpp"
#include "spray/acting_regime.hpp"
#include "spray/coverage_metrics.hpp"
#include "spray/raster_operator.hpp"
#include "spray/spray_task.hpp"
#include "util/config.hpp"

namespace sa {

struct SprayParams {
  CommonParams common;   // mode, scene, run.dt, solver.*, render.*
  RasterParams op;       // operator.*, run.approach_cycles
  SprayTaskParams task;  // task.*, history.*
  DepositionParams dep;
  CoverageParams cov;
  double image_h_max = 0;      // m, the coverage map's colour scale (0: the grid's maximum)
  bool thickness_csv = false;  // record.thickness
};
void spray_keys(KeyVisitor& v, SprayParams& p);
// Every key of a spraying run, with this experiment's defaults.
Schema spray_schema();

// Values a spraying run takes from elsewhere, entered into s with their origin (validated like the
// config keys they stand for; a key the config gives wins): task.standoff and task.nominal from the
// scene, task.avoid_radius, modulation.sigma, .cutoff and .beta_0 from the planned raster
// (spray/acting_regime.hpp). Returns the raster's acting regime.
ActingDefaults spray_resolve(Settings& s, const mjModel* m);

// What the trials of a spraying run share: the scene and the params, resolved from the settings
// (spray_resolve). The raster (operator_raster) is the caller's: it depends on the seed.
struct SpraySetup {
  ModelPtr m;
  Arm arm;
  int nozzle = -1;
  Wall wall;
  ActingDefaults acting;
  SprayParams p;
  Modulation mod;
};
std::unique_ptr<SpraySetup> spray_setup(Settings& s);

// The spraying columns besides the common ones: chart coordinates of h_t, phi_t and p_t, and the
// nozzle's standoff and angle.
class SprayRecorder final : public Recorder {
 public:
  SprayRecorder(const SprayEnv& env, const SprayTask& task, const RasterOperator& op)
      : env_(env), task_(task), op_(op) {}

 protected:
  std::vector<std::string> extra_columns() const override;
  void extra(const Cycle& c, std::vector<double>& v) const override;

 private:
  const SprayEnv& env_;
  const SprayTask& task_;
  const RasterOperator& op_;
};

// One trial's plug points, composed: every trial of a spraying run is the same job (the same
// input and seed), so that only the clocks differ between them (the paper's Fig. 7 protocol).
// arb: an arbiter of the caller's instead of the mode's (null: the mode's; the Python
// environment's arbiter seat).
class SprayTrial final : public ExperimentTrial {
 public:
  SprayTrial(const SpraySetup& g, const Settings& s, const std::vector<Vec2>& input,
             std::unique_ptr<Arbiter> arb = nullptr);

  void run(const std::function<void(const Cycle&)>& on_cycle) override { end = episode.run({}, on_cycle); }
  const mjData* data() const override { return env.data(); }
  const Recorder& recorder() const override { return rec; }
  std::vector<Marker> markers() const override;

  SprayEnv env;
  SprayTask task;
  RasterOperator op;
  std::unique_ptr<Arbiter> arbiter;
  std::unique_ptr<Solver> solver;
  SprayRecorder rec;
  Episode episode;
  EpisodeEnd end;

 private:
  double h_video_;
};

}  // namespace sa

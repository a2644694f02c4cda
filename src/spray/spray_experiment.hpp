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
#include <string>

#include <nlohmann/json.hpp>

#include "episode/experiment.hpp"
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

}  // namespace sa

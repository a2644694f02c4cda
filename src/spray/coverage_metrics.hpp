#pragma once
// Quality of a spray job from its thickness grid, as in spray-painting research. Target cells are
// those whose centre lies in the target rectangle; A_T is their total area. Undefined shares
// (nothing emitted, nothing sprayed) are NaN, written as null.
//   h*                 target thickness: given, or by default what a perfectly uniform job with
//                      the same material would lay on the target, h* = V_emitted / A_T. The default
//                      makes runs of equal length and flow comparable without tuning.
//   coverage           share of target cells with h >= threshold h* (and h > 0)
//   sprayed cell       any grid cell with h > 1e-3 h*: visibly reached by the spray
//   overlap_thickness  share of sprayed cells with h > h*: sprayed more than needed
//   overlap_passes     share of sprayed cells that received material in >= 2 passes, a pass being a
//                      run of consecutive cycles depositing on the cell: sprayed more than once
//   cv                 std / mean of h over the target cells (uniformity; 0 is perfect)
//   overspray          1 - V_target / V_emitted: material off the target, whether on the wall
//                      outside it or lost
#include <nlohmann/json.hpp>

#include "spray/deposition.hpp"
#include "util/keys.hpp"

namespace sa {

struct CoverageParams {
  double threshold = 0.5;         // fraction of h* a cell needs to count as covered
  double target_thickness = 0.0;  // h*, m; 0 = V_emitted / A_T
};
// coverage.threshold, coverage.target_thickness.
void coverage_keys(KeyVisitor& v, CoverageParams& p);

struct CoverageMetrics {
  double h_star = 0;  // m
  double coverage = 0, overlap_thickness = 0, overlap_passes = 0, cv = 0, overspray = 0;
  double emitted = 0, on_grid = 0, in_target = 0, lost = 0;  // volumes, m^3
  double h_mean_target = 0, h_max = 0;                       // m
  int target_cells = 0, sprayed_cells = 0;
};

// emitted: the volume the nozzle emitted (Deposition::emitted()).
CoverageMetrics coverage_metrics(const SprayGrid& g, const Rect& target, double emitted, const CoverageParams& p = {});

nlohmann::json to_json(const CoverageMetrics& m);

}  // namespace sa

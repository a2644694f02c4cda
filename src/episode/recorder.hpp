#pragma once
// The record of an episode: one row per cycle with the columns every experiment has (the paper's
// symbols: h_t, phi_t, u_t, g_A, the solve and both phases' times), plus the columns the
// experiment adds (Recorder::extra_columns/extra). Its summaries give the solver statistics and
// the activity of each mechanism (constraint rows active, g_A non-zero, how far the path left the
// operator's input), so a comparison can say whether the mechanism acted at all.
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "episode/cycle.hpp"

namespace sa {

// The common columns of one cycle.
struct CycleRow {
  int k = 0;
  double t = 0;
  bool tool = false;
  Vec3 h = Vec3::Zero(), phi = Vec3::Zero(), u = Vec3::Zero(), g_A = Vec3::Zero();
  double alpha = 0, confidence = 0;
  int goal = -1;
  int n_points = 0, rows = 0, active = 0;
  CycleReport r;
  double tracking_error = 0;  // rad
};

class Recorder {
 public:
  virtual ~Recorder() = default;
  void add(const Cycle& c, double tracking_error);
  void clear();
  const std::vector<CycleRow>& rows() const { return rows_; }
  // The CSV, one line per cycle; without the timing columns (the last ones) when timing = false.
  std::string csv(bool timing = true) const;
  // An extra column, one value per row (std::logic_error for a name extra_columns() lacks).
  std::vector<double> column(const std::string& name) const;

 protected:
  virtual std::vector<std::string> extra_columns() const { return {}; }
  virtual void extra(const Cycle& c, std::vector<double>& values) const {
    (void)c;
    (void)values;
  }

 private:
  std::vector<CycleRow> rows_;
  std::vector<double> extra_;  // extra_columns().size() per row
  std::vector<double> scratch_;
};

// Solver statistics over rows: failures, commands clamped or held, iterations, and both phases'
// times (wall and thread CPU: median, MAD, 99th percentile, mean) with the cycles whose setup and
// solve took more CPU than the period dt (a real-time miss).
nlohmann::json solver_summary(std::span<const CycleRow> rows, double dt);
// Activity of each mechanism over rows (docs/spraying.md "Outputs and metrics": the metric table): constraint rows
// active at the solution, g_A non-zero and its size, alpha (where it changed the position command), and how far phi_t
// left the operator's input: path_offset |phi_t - h_t| (tracking lag included) and path_deflection below.
nlohmann::json activity_summary(std::span<const CycleRow> rows);

// The deflection of phi_t (row i) from the operator's path: its distance to the polyline through
// the inputs h of the rows i - W .. i + W, W = kDeflectionWindow. Unlike |phi_t - h_t| it leaves
// out where along the path the aim is (the tracking lag, about one cycle's advance under direct
// control, or a lead) and keeps what an arbiter adds across the path; W is small next to a pass,
// so the polyline does not reach a neighbouring one around a corner.
inline constexpr std::size_t kDeflectionWindow = 5;
double path_deflection(std::span<const CycleRow> rows, std::size_t i);

}  // namespace sa

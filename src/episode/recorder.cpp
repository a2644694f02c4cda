#include "episode/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <cstdio>

#include "util/stats.hpp"

namespace sa {

namespace {

const char* const kCommon[] = {
    "k",        "t_s",   "tool",   "h_x_m",      "h_y_m",  "h_z_m",   "phi_x_m", "phi_y_m",   "phi_z_m",
    "u_x_m",    "u_y_m", "u_z_m",  "gA_x_m",     "gA_y_m", "gA_z_m",  "alpha",   "goal",      "confidence",
    "n_points", "rows",  "active", "iterations", "status", "command", "cost",    "violation", "tracking_error_rad"};
const char* const kTiming[] = {"setup_wall_s", "solve_wall_s", "setup_cpu_s", "solve_cpu_s"};

void put(std::string& out, double v) {
  char buf[40];
  v += 0.0;  // -0 prints as 0
  // Integral values (indices, counts, bit masks) as integers, the rest with 9 significant digits.
  if (v == std::floor(v) && std::abs(v) < 1e15) std::snprintf(buf, sizeof(buf), ",%.0f", v);
  else std::snprintf(buf, sizeof(buf), ",%.9g", v);
  out += buf;
}

}  // namespace

void Recorder::add(const Cycle& c, double tracking_error) {
  CycleRow r;
  r.k = c.k;
  r.t = c.t;
  r.tool = c.in.tool;
  r.h = c.in.h;
  r.phi = c.phi;
  r.u = c.out.u;
  r.g_A = c.out.g_A;
  r.alpha = c.out.alpha;
  r.confidence = c.a.confidence;
  r.goal = c.a.goal;
  r.n_points = c.report.n_points;
  r.rows = c.rows;
  r.active = c.active;
  r.r = c.report;
  r.tracking_error = tracking_error;
  rows_.push_back(std::move(r));
  scratch_.clear();
  extra(c, scratch_);
  scratch_.resize(extra_columns().size(), NAN);
  extra_.insert(extra_.end(), scratch_.begin(), scratch_.end());
}

void Recorder::clear() {
  rows_.clear();
  extra_.clear();
}

std::vector<double> Recorder::column(const std::string& name) const {
  const std::vector<std::string> extras = extra_columns();
  const auto it = std::find(extras.begin(), extras.end(), name);
  if (it == extras.end()) throw std::logic_error("Recorder::column: no column " + name);
  const auto j = static_cast<std::size_t>(it - extras.begin());
  std::vector<double> v;
  v.reserve(rows_.size());
  for (std::size_t i = 0; i < rows_.size(); ++i) v.push_back(extra_[i * extras.size() + j]);
  return v;
}

std::string Recorder::csv(bool timing) const {
  const std::vector<std::string> extras = extra_columns();
  std::string out;
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "," + std::string(c).
  for (const char* c : kCommon) (out += out.empty() ? "" : ",") += c;
  for (const auto& c : extras) (out += ',') += c;
  if (timing)
    for (const char* c : kTiming) (out += ',') += c;
  out += '\n';
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const CycleRow& r = rows_[i];
    out += std::to_string(r.k);
    put(out, r.t);
    put(out, r.tool);
    for (const Vec3* v : {&r.h, &r.phi, &r.u, &r.g_A})
      for (int j = 0; j < 3; ++j) put(out, (*v)[j]);
    put(out, r.alpha);
    put(out, r.goal);
    put(out, r.confidence);
    put(out, r.n_points);
    put(out, r.rows);
    put(out, r.active);
    put(out, r.r.solve.iterations);
    out += "," + r.r.solve.status;
    out += r.r.held ? ",held" : r.r.clamped ? ",clamped" : ",solution";
    put(out, r.r.solve.cost);
    put(out, r.r.solve.violation);
    put(out, r.tracking_error);
    for (std::size_t j = 0; j < extras.size(); ++j) put(out, extra_[i * extras.size() + j]);
    if (timing)
      for (double v : {r.r.setup_s, r.r.solve_s, r.r.setup_cpu_s, r.r.solve_cpu_s}) {
        char buf[32];
        std::snprintf(buf, sizeof(buf), ",%.3e", v);
        out += buf;
      }
    out += '\n';
  }
  return out;
}

namespace {

nlohmann::json spread(const std::vector<double>& v) {
  return {{"median", stats_median(v)},
          {"mad", stats_mad(v)},
          {"p99", stats_quantile(v, 0.99)},
          {"mean", stats_mean(v)},
          {"max", stats_max(v)}};
}

}  // namespace

nlohmann::json solver_summary(std::span<const CycleRow> rows, double dt) {
  std::vector<double> iters, setup_w, solve_w, setup_c, solve_c;
  int failures = 0, clamped = 0, held = 0, bad_input = 0, over = 0;
  for (const CycleRow& r : rows) {
    iters.push_back(r.r.solve.iterations);
    setup_w.push_back(r.r.setup_s);
    solve_w.push_back(r.r.solve_s);
    setup_c.push_back(r.r.setup_cpu_s);
    solve_c.push_back(r.r.solve_cpu_s);
    failures += !r.r.solve.ok;
    clamped += r.r.clamped;
    held += r.r.held;
    bad_input += r.r.bad_input;
    over += r.r.setup_cpu_s + r.r.solve_cpu_s > dt;
  }
  return {{"cycles", rows.size()},
          {"failures", failures},
          {"clamped", clamped},
          {"held", held},
          {"bad_input", bad_input},
          {"iterations_mean", stats_mean(iters)},
          {"iterations_std", stats_std(iters)},
          {"iterations_max", stats_max(iters)},
          {"over_period_cycles", over},
          {"setup_wall_s", spread(setup_w)},
          {"solve_wall_s", spread(solve_w)},
          {"setup_cpu_s", spread(setup_c)},
          {"solve_cpu_s", spread(solve_c)}};
}

namespace {

// Distance from p to the segment [a, b].
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

double path_deflection(std::span<const CycleRow> rows, std::size_t i) {
  const std::size_t lo = i >= kDeflectionWindow ? i - kDeflectionWindow : 0;
  const std::size_t hi = std::min(rows.size() - 1, i + kDeflectionWindow);
  double d = (rows[i].phi - rows[lo].h).norm();
  for (std::size_t j = lo; j < hi; ++j) d = std::min(d, segment_distance(rows[i].phi, rows[j].h, rows[j + 1].h));
  return d;
}

nlohmann::json activity_summary(std::span<const CycleRow> rows) {
  const double n = std::max<double>(1, static_cast<double>(rows.size()));
  int with_rows = 0, with_active = 0, with_gA = 0, with_alpha = 0;
  double rows_sum = 0, active_sum = 0, active_max = 0, gA_sum = 0, gA_max = 0, off_sum = 0, off_max = 0, alpha_sum = 0;
  double defl_sum = 0, defl_max = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double defl = path_deflection(rows, i);
    defl_sum += defl;
    defl_max = std::max(defl_max, defl);
  }
  for (const CycleRow& r : rows) {
    with_rows += r.rows > 0;
    with_active += r.active > 0;
    rows_sum += r.rows;
    active_sum += r.active;
    active_max = std::max<double>(active_max, r.active);
    const double g = r.g_A.norm();
    with_gA += g > 0;
    gA_sum += g;
    gA_max = std::max(gA_max, g);
    const double off = (r.phi - r.h).norm();
    off_sum += off;
    off_max = std::max(off_max, off);
    // alpha counts where it changed the position command (g_A: u_t minus the operator's g_H), not
    // where only the orientation was blended.
    const bool blended = r.alpha > 0 && g > 1e-9;
    with_alpha += blended;
    alpha_sum += blended ? r.alpha : 0.0;
  }
  return {{"cycles", rows.size()},
          {"constraint_rows_mean", rows_sum / n},
          {"constraint_active_cycles_fraction", with_active / n},
          {"constraint_active_per_cycle_mean", active_sum / n},
          {"constraint_active_per_cycle_max", active_max},
          {"gA_nonzero_cycles_fraction", with_gA / n},
          {"gA_norm_mean_mm", 1e3 * gA_sum / n},
          {"gA_norm_mean_when_nonzero_mm", with_gA ? 1e3 * gA_sum / with_gA : 0.0},
          {"gA_norm_max_mm", 1e3 * gA_max},
          {"alpha_nonzero_cycles_fraction", with_alpha / n},
          {"alpha_mean", alpha_sum / n},
          {"path_offset_mean_mm", 1e3 * off_sum / n},
          {"path_offset_max_mm", 1e3 * off_max},
          {"path_deflection_mean_mm", 1e3 * defl_sum / n},
          {"path_deflection_max_mm", 1e3 * defl_max},
          {"rows_cycles_fraction", with_rows / n}};
}

}  // namespace sa

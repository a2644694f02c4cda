// The spraying experiment end to end: short jobs in every mode on both walls, the paper's claim on
// the full default job, determinism, and config errors before anything is written.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "harness/experiments.hpp"
#include "util/clock.hpp"
#include "spray/spray_experiment.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& name) {
  const auto p = fs::temp_directory_path() / ("sabench_test_" + name);
  fs::remove_all(p);
  return p.string();
}

nlohmann::json run(const std::string& mode, const std::vector<std::string>& sets, const std::string& out,
                   std::uint64_t seed = 1, const std::string& config = "") {
  Config c = config.empty() ? Config() : Config::load(config);
  c.set("render.enabled=false");
  c.set("mode=\"" + mode + "\"");
  for (const auto& s : sets) c.set(s);
  Settings s = experiment_settings("spray", c);
  return experiment_run("spray", s, seed, out).metrics;
}

// cycles.csv without its timing columns.
std::string cycles_without_timing(const std::string& dir) {
  std::ifstream in(dir + "/cycles.csv");
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t col = 0; std::getline(ss, cell, ','); ++col) {
      if (keep.size() <= col) keep.push_back(!is_timing_name(cell));
      if (keep[col]) out += cell + ",";
    }
    out += "\n";
  }
  return out;
}

struct Short {
  const char* mode;
  const char* scene;
};

class ShortJob : public ::testing::TestWithParam<Short> {};

TEST_P(ShortJob, FinishesWithSaneMetrics) {
  const auto [mode, scene] = GetParam();
  const std::string out = temp_dir(std::string("short_") + mode + "_" + scene);
  const auto m = run(
      mode, {std::string("scene=") + scene, "operator.points=60", "operator.rows=1", "run.approach_cycles=60"}, out);
  EXPECT_TRUE(m["completed"].get<bool>()) << m["stop_reason"];
  EXPECT_EQ(m["cycles"].get<int>(), 60);
  EXPECT_EQ(m["solver"]["failures"].get<int>(), 0);
  EXPECT_EQ(m["off_wall_cycles"].get<int>(), 0);
  const auto& cov = m["coverage"];
  EXPECT_GT(cov["coverage"].get<double>(), 0.02);  // one row across the middle
  EXPECT_LT(cov["coverage"].get<double>(), 0.5);
  EXPECT_GE(cov["overspray"].get<double>(), 0.0);
  EXPECT_LE(cov["overspray"].get<double>(), 1.0);
  EXPECT_LT(m["angle_mean_deg"].get<double>(), 15.0);
  EXPECT_LT(m["standoff_error_max_mm"].get<double>(), 20);
  EXPECT_LT(m["tracking_error_max_rad"].get<double>(), 0.02);
  for (const char* f : {"cycles.csv", "metrics.json", "coverage.png", "timing.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  // Every cycle is a row (the approach's too); the history grows one point a spraying cycle after
  // the logging delay.
  std::ifstream in(out + "/cycles.csv");
  std::string header, line, last;
  std::getline(in, header);
  int lines = 0;
  while (std::getline(in, line)) last = line, ++lines;
  EXPECT_EQ(lines, 120);
  std::stringstream hs(header), ls(last);
  std::string h, v;
  while (std::getline(hs, h, ',') && std::getline(ls, v, ','))
    if (h == "n_points") {
      EXPECT_EQ(v, "50");  // 60 spraying cycles - 10 delay
    }
}

std::string short_name(const ::testing::TestParamInfo<Short>& p) {
  return std::string(p.param.mode) + "_" + p.param.scene;
}

INSTANTIATE_TEST_SUITE_P(Modes, ShortJob,
                         ::testing::Values(Short{"direct", "spray"}, Short{"modulation", "spray"},
                                           Short{"constraint", "spray"}, Short{"direct", "spray_curved"},
                                           Short{"modulation", "spray_curved"}, Short{"constraint", "spray_curved"}),
                         short_name);

// The paper's claim (Fig. 6): input modulation gives more coverage and less overlap than direct
// control on the full default job. Measured numbers are in the failure message and docs/spraying.md "Results on both
// walls".
TEST(SprayClaim, ModulationCoversMoreWithLessOverlapThanDirect) {
  const auto direct = run("direct", {}, temp_dir("full_direct"));
  const auto mod = run("modulation", {}, temp_dir("full_modulation"));
  const auto& d = direct["coverage"];
  const auto& m = mod["coverage"];
  EXPECT_GT(m["coverage"].get<double>(), d["coverage"].get<double>())
      << "direct " << d.dump() << "\nmodulation " << m.dump();
  EXPECT_LT(m["overlap_thickness"].get<double>(), d["overlap_thickness"].get<double>())
      << "direct " << d.dump() << "\nmodulation " << m.dump();
  EXPECT_EQ(direct["solver"]["failures"].get<int>(), 0);
  EXPECT_EQ(mod["solver"]["failures"].get<int>(), 0);
}

// Every mode's mechanism acts at its defaults on the full default job (docs/spraying.md "The acting regime"):
// the constraint and both modulation variants (and aggressive blending) leave direct control's
// path and reduce its overlap; timid blending acts in some cycles. SLSQP keeps it short; the
// constraint's default solves without a failure with both backends.
TEST(SprayClaim, EveryMechanismActsAtItsDefaultsAndReducesOverlap) {
  const std::vector<std::string> slsqp{"solver.backend=\"slsqp\""};
  const std::string d = temp_dir("act_direct");
  const auto direct = run("direct", slsqp, d);
  const double overlap = direct["coverage"]["overlap_thickness"].get<double>();
  struct Mode {
    const char* mode;
    std::vector<std::string> sets;
    const char* activity;  // the mechanism's activity metric
  };
  const Mode modes[] = {{"constraint", {}, "constraint_active_cycles_fraction"},
                        {"modulation", {"modulation.beta=\"constant\""}, "gA_nonzero_cycles_fraction"},
                        {"modulation", {"modulation.beta=\"kernel\""}, "gA_nonzero_cycles_fraction"},
                        {"blending", {"blending.arbitration=\"aggressive\""}, "alpha_nonzero_cycles_fraction"},
                        {"blending", {"blending.arbitration=\"timid\""}, "alpha_nonzero_cycles_fraction"}};
  for (const Mode& m : modes) {
    std::vector<std::string> sets = slsqp;
    sets.insert(sets.end(), m.sets.begin(), m.sets.end());
    const std::string what = std::string(m.mode) + (m.sets.empty() ? "" : " " + m.sets[0]);
    const std::string out = temp_dir(std::string("act_") + m.mode + std::to_string(&m - modes));
    const auto r = run(m.mode, sets, out);
    EXPECT_EQ(r["solver"]["failures"].get<int>(), 0) << what;
    EXPECT_GT(r["activity"][m.activity].get<double>(), 0.05) << what;
    EXPECT_NE(cycles_without_timing(out), cycles_without_timing(d)) << what;
    if (std::string(m.mode) != "blending" || m.sets[0].find("aggressive") != std::string::npos) {
      EXPECT_LT(r["coverage"]["overlap_thickness"].get<double>(), 0.9 * overlap)
          << what << ": " << r["coverage"].dump();
      EXPECT_GT(r["activity"]["path_deflection_mean_mm"].get<double>(),
                direct["activity"]["path_deflection_mean_mm"].get<double>() + 2)
          << what;
    }
    EXPECT_TRUE(r["acting"]["constraint_can_act"].get<bool>());
    EXPECT_TRUE(r["acting"]["kernel_can_act"].get<bool>());
  }
  const auto ipopt = run("constraint", {}, temp_dir("act_constraint_ipopt"));
  EXPECT_EQ(ipopt["solver"]["failures"].get<int>(), 0);
  EXPECT_GT(ipopt["activity"]["constraint_active_cycles_fraction"].get<double>(), 0.5);
}

// A mechanism that can never act on the planned raster is said so on stderr and in metrics.json.
TEST(SprayRun, AMechanismThatCannotActIsWarnedAbout) {
  const std::vector<std::string> small{"operator.points=120", "run.approach_cycles=40", "solver.backend=\"slsqp\""};
  auto sets = small;
  sets.push_back("task.avoid_radius=0.03");
  ::testing::internal::CaptureStderr();
  const auto m = run("constraint", sets, temp_dir("cannot_act"));
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("warning: AvoidLookAtSphere (r = 3.00 cm) can never act"), std::string::npos) << err;
  EXPECT_FALSE(m["acting"]["constraint_can_act"].get<bool>());
  EXPECT_EQ(m["activity"]["constraint_active_cycles_fraction"].get<double>(), 0.0);
  ::testing::internal::CaptureStderr();
  const auto k = run("modulation",
                     {"operator.points=120", "run.approach_cycles=40", "solver.backend=\"slsqp\"",
                      "modulation.beta=\"kernel\"", "modulation.cutoff=0.03", "modulation.sigma=0.01"},
                     temp_dir("cannot_act_kernel"));
  const std::string err_k = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err_k.find("the kernel (sigma 1.00 cm, cut-off 3.00 cm"), std::string::npos) << err_k;
  EXPECT_EQ(k["activity"]["gA_nonzero_cycles_fraction"].get<double>(), 0.0);
  // At the defaults: no warning, and the derived values in the effective config.
  ::testing::internal::CaptureStderr();
  const auto ok = run("constraint", small, temp_dir("can_act"));
  EXPECT_EQ(::testing::internal::GetCapturedStderr().find("warning"), std::string::npos);
  EXPECT_NEAR(ok["config"]["task"]["avoid_radius"].get<double>(), ok["acting"]["avoid_radius_m"].get<double>(), 1e-15);
  EXPECT_GT(ok["acting"]["avoid_radius_m"].get<double>(), ok["acting"]["row_spacing_m"].get<double>());
}

TEST(SprayRun, SameSeedGivesIdenticalCycles) {
  const std::vector<std::string> sets{"operator.points=40", "operator.rows=1", "run.approach_cycles=40",
                                      "operator.noise=0.005"};
  const std::string a = temp_dir("det_a"), b = temp_dir("det_b"), c = temp_dir("det_c");
  run("modulation", sets, a, 7);
  run("modulation", sets, b, 7);
  run("modulation", sets, c, 8);
  EXPECT_EQ(cycles_without_timing(a), cycles_without_timing(b));
  EXPECT_NE(cycles_without_timing(a), cycles_without_timing(c));  // the seed drives the noise
}

TEST(SprayRun, RepetitionsReportThePapersTimingStatistics) {
  const std::string out = temp_dir("reps");
  const auto m =
      run("constraint", {"operator.points=30", "operator.rows=1", "run.approach_cycles=30", "run.trials=3"}, out);
  EXPECT_EQ(m["timing"]["repetitions"].get<int>(), 3);
  EXPECT_GT(m["timing"]["iterations_mean"].get<double>(), 0);
  EXPECT_GT(m["timing"]["solve_wall_mean_variance_s2"].get<double>(), 0);
  EXPECT_GT(m["timing"]["solve_cpu_mean_variance_s2"].get<double>(), 0);
  std::ifstream in(out + "/timing.csv");
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, 1 + 3 * 30);
}

TEST(SprayRun, BadConfigFailsBeforeWritingAnything) {
  const std::string out = temp_dir("bad");
  for (const std::string bad : {"task.rho.look_at=-1", "task.psi=0", "operator.rows=0", "no.such.key=1", "run.dt=0.003",
                                "render.camera=\"nope\"", "render.width=1921", "scene=\"grasp\""}) {
    Config c;
    c.set(bad);
    c.set("render.enabled=true");
    EXPECT_THROW(
        {
          Settings s = experiment_settings("spray", c);
          experiment_run("spray", s, 1, out);
        },
        InputError)
        << bad;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
}

// `sabench config spray` prints every key with its default: as a config file it gives the default run.
TEST(SprayRun, ThePrintedDefaultsAreTheDefaults) {
  const std::string cfg = (fs::temp_directory_path() / "sabench_test_spray_defaults.toml").string();
  std::ofstream(cfg) << schema_toml(experiment_schema_of("spray"), "spray");
  const std::vector<std::string> sets{"operator.points=40", "operator.rows=1", "run.approach_cycles=20"};
  const std::string a = temp_dir("defaults_a"), b = temp_dir("defaults_b");
  auto ma = run("modulation", sets, a), mb = run("modulation", sets, b, 1, cfg);
  EXPECT_EQ(cycles_without_timing(a), cycles_without_timing(b));
  EXPECT_EQ(ma["coverage"], mb["coverage"]);
  EXPECT_EQ(ma["config"], mb["config"]);
}

}  // namespace
}  // namespace sa

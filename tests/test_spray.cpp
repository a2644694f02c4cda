// The spraying experiment end to end: short jobs in every mode on both walls, the paper's claim on
// the full default job, determinism, and config errors before anything is written.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "spray/spray_run.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& name) {
  const auto p = fs::temp_directory_path() / ("sabench_test_" + name);
  fs::remove_all(p);
  return p.string();
}

// Under the sanitizers (scripts/sanitize) the code runs many times slower and the default 20 ms
// CPU-time budget of a solve (solver.time_limit) would fail most cycles; that run sets
// SABENCH_TEST_TIME_FACTOR and the budget is scaled by it. Unset (every other run): the default
// budget, as a user gets it, which the tests below hold the solver to.
void scale_time_budget(Config& c) {
  const char* f = std::getenv("SABENCH_TEST_TIME_FACTOR");
  if (f && *f) c.set("solver.time_limit=" + std::to_string(0.02 * std::stod(f)));
}

nlohmann::json run(Mode mode, const std::vector<std::string>& sets, const std::string& out, std::uint64_t seed = 1) {
  Config c;
  c.set("render.enabled=false");
  scale_time_budget(c);
  for (const auto& s : sets) c.set(s);
  return spray_run(c, mode, seed, out);
}

// Everything but the timing columns (setup_s, solve_s) of cycles.csv.
std::string cycles_without_timing(const std::string& dir) {
  std::ifstream in(dir + "/cycles.csv");
  std::string line, out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (int col = 0; std::getline(ss, cell, ','); ++col)
      if (col != 9 && col != 10) out += cell + ",";
    out += "\n";
  }
  return out;
}

struct Short {
  Mode mode;
  const char* scene;
};

class ShortJob : public ::testing::TestWithParam<Short> {};

TEST_P(ShortJob, FinishesWithSaneMetrics) {
  const auto [mode, scene] = GetParam();
  const std::string out = temp_dir(std::string("short_") + mode_name(mode) + "_" + scene);
  const auto m = run(mode, {std::string("scene=") + scene, "operator.points=60", "operator.rows=1", "run.approach_cycles=60"}, out);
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
  EXPECT_LT(m["standoff_error_max"].get<double>(), 0.02);
  EXPECT_LT(m["tracking_error_max"].get<double>(), 0.02);
  for (const char* f : {"cycles.csv", "metrics.json", "coverage.png", "timing.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  // The history grows one point a cycle after the logging delay.
  std::ifstream in(out + "/cycles.csv");
  std::string line, last;
  int lines = 0;
  while (std::getline(in, line)) last = line, ++lines;
  EXPECT_EQ(lines, 61);
  EXPECT_NE(last.find(",50,"), std::string::npos) << last;  // 60 cycles - 10 delay
}

std::string short_name(const ::testing::TestParamInfo<Short>& p) {
  return std::string(mode_name(p.param.mode)) + "_" + p.param.scene;
}

INSTANTIATE_TEST_SUITE_P(Modes, ShortJob,
                         ::testing::Values(Short{Mode::Direct, "spray"}, Short{Mode::Modulation, "spray"},
                                           Short{Mode::Constraint, "spray"}, Short{Mode::Direct, "spray_curved"},
                                           Short{Mode::Modulation, "spray_curved"},
                                           Short{Mode::Constraint, "spray_curved"}),
                         short_name);

// The paper's claim (Fig. 6): input modulation gives more coverage and less overlap than direct
// control on the full default job. Measured numbers are in the failure message and the README.
TEST(SprayClaim, ModulationCoversMoreWithLessOverlapThanDirect) {
  const auto direct = run(Mode::Direct, {}, temp_dir("full_direct"));
  const auto mod = run(Mode::Modulation, {}, temp_dir("full_modulation"));
  const auto& d = direct["coverage"];
  const auto& m = mod["coverage"];
  EXPECT_GT(m["coverage"].get<double>(), d["coverage"].get<double>())
      << "direct " << d.dump() << "\nmodulation " << m.dump();
  EXPECT_LT(m["overlap_thickness"].get<double>(), d["overlap_thickness"].get<double>())
      << "direct " << d.dump() << "\nmodulation " << m.dump();
  EXPECT_EQ(direct["solver"]["failures"].get<int>(), 0);
  EXPECT_EQ(mod["solver"]["failures"].get<int>(), 0);
}

TEST(SprayRun, SameSeedGivesIdenticalCycles) {
  const std::vector<std::string> sets{"operator.points=40", "operator.rows=1", "run.approach_cycles=40", "operator.noise=0.005"};
  const std::string a = temp_dir("det_a"), b = temp_dir("det_b"), c = temp_dir("det_c");
  run(Mode::Modulation, sets, a, 7);
  run(Mode::Modulation, sets, b, 7);
  run(Mode::Modulation, sets, c, 8);
  EXPECT_EQ(cycles_without_timing(a), cycles_without_timing(b));
  EXPECT_NE(cycles_without_timing(a), cycles_without_timing(c));  // the seed drives the noise
}

TEST(SprayRun, RepetitionsReportThePapersTimingStatistics) {
  const std::string out = temp_dir("reps");
  const auto m = run(Mode::Constraint, {"operator.points=30", "operator.rows=1", "run.approach_cycles=30", "run.repetitions=3"}, out);
  EXPECT_EQ(m["timing"]["repetitions"].get<int>(), 3);
  EXPECT_GT(m["timing"]["iterations_mean"].get<double>(), 0);
  EXPECT_GT(m["timing"]["solve_mean_variance"].get<double>(), 0);
  std::ifstream in(out + "/timing.csv");
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, 1 + 3 * 30);
}

TEST(SprayRun, BadConfigFailsBeforeWritingAnything) {
  const std::string out = temp_dir("bad");
  fs::create_directories(out);
  std::ofstream(out + "/keep.txt") << "complete results";
  for (const std::string bad : {"task.rho.look_at=-1", "task.psi=0", "operator.rows=0", "no.such.key=1"}) {
    Config c;
    c.set(bad);
    EXPECT_THROW(spray_run(c, Mode::Direct, 1, out), InputError) << bad;
  }
  EXPECT_TRUE(fs::exists(out + "/keep.txt"));
  EXPECT_FALSE(fs::exists(out + "/cycles.csv"));
}

}  // namespace
}  // namespace sa

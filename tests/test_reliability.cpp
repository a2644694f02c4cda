// Reliability properties of whole runs (issue 8):
//  - every command sent, in every mode of both experiments, stays inside the joint position limits
//    and within one cycle's velocity limit of x_t (|x - x_t| <= v_max dt), also when the solver
//    fails (iteration and time limits, infeasible constraints);
//  - the same config and seed give byte-identical outputs, timing columns and keys aside.
// The commands are seen through core/cycle.hpp's CommandObserver; the limits are read from a
// separately loaded scene, not from the problem's bounds, so a wrong bound would be caught.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "arbiter/arbiter.hpp"
#include "core/cycle.hpp"
#include "grasp/grasp_experiment.hpp"
#include "harness/experiments.hpp"
#include "spray/spray_experiment.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"
#include "util/registry.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

// Checks every command against the arm's limits; counts cycles and the failures the solver had.
struct LimitChecker final : CommandObserver {
  Arm arm;
  int cycles = 0, clamped = 0, held = 0, violations = 0;
  std::string first_violation;
  bool chain = false;  // x_t of each cycle must be the previous command (the spraying experiment)
  Vec7 last = Vec7::Constant(NAN);

  explicit LimitChecker(const mjModel* m) : arm(arm_make(m)) {}

  void sent(const Vec7& x_t, double dt, const Command& cmd, const CycleReport&) override {
    ++cycles;
    clamped += cmd.clamped;
    held += cmd.held;
    const double tol = 1e-12;  // rounding of x_t + v dt; a real violation is many orders larger
    std::ostringstream why;
    for (int i = 0; i < kArmDof; ++i) {
      if (!std::isfinite(cmd.x[i])) why << " joint " << i + 1 << " not finite;";
      if (cmd.x[i] < arm.q_min[i] - tol || cmd.x[i] > arm.q_max[i] + tol)
        why << " joint " << i + 1 << " at " << cmd.x[i] << " outside [" << arm.q_min[i] << ", " << arm.q_max[i] << "];";
      if (std::abs(cmd.x[i] - x_t[i]) > arm.v_max[i] * dt + tol)
        why << " joint " << i + 1 << " moves " << std::abs(cmd.x[i] - x_t[i]) << " > v_max dt " << arm.v_max[i] * dt
            << ";";
    }
    if (chain && last.allFinite() && x_t != last) why << " x_t is not the previous command;";
    last = cmd.x;
    if (!why.str().empty()) {
      if (violations++ == 0) first_violation = "cycle " + std::to_string(cycles - 1) + ":" + why.str();
    }
  }
};

// Installs a checker for the current thread, for the scope.
struct Observe {
  explicit Observe(CommandObserver* o) { command_observer = o; }
  ~Observe() { command_observer = nullptr; }
};

// An output directory of its own: the pid keeps concurrent test processes (other build dirs on
// the same machine) apart; removed at the end of the test.
struct TempDir {
  std::string path;
  explicit TempDir(const std::string& name)
      : path((fs::temp_directory_path() / ("sabench_rel_" + name + "_" + std::to_string(getpid()))).string()) {
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

// The checker itself must catch a violation, or the property tests below could never fail.
TEST(LimitChecker, CatchesCommandsOutsideTheLimits) {
  ModelPtr m = scene_load("spray");
  LimitChecker k(m.get());
  const Vec7 x_t = Vec7::Zero();
  Command ok{Vec7::Constant(0.001)}, too_fast{Vec7::Zero()}, outside{Vec7::Zero()};
  too_fast.x[2] = 1.5 * k.arm.v_max[2] * 0.02;
  outside.x[3] = k.arm.q_max[3] + 0.01;
  CycleReport r;
  k.sent(x_t, 0.02, ok, r);
  EXPECT_EQ(k.violations, 0) << k.first_violation;
  k.sent(x_t, 0.02, too_fast, r);
  EXPECT_EQ(k.violations, 1);
  EXPECT_NE(k.first_violation.find("joint 3 moves"), std::string::npos) << k.first_violation;
  k.sent(k.arm.q_max, 0.02, outside, r);
  EXPECT_EQ(k.violations, 2);
}

struct SprayCase {
  const char* mode;
  const char* name;
  std::vector<std::string> sets;  // stress on top of the short job
};

class SprayLimits : public ::testing::TestWithParam<SprayCase> {};

// Many seeded short jobs: the seed drives the operator noise (5 cm: jumpy input the arm cannot
// follow within a cycle). Every cycle, the approach included, is checked.
TEST_P(SprayLimits, EveryCommandWithinPositionAndVelocityLimits) {
  const SprayCase& sc = GetParam();
  ModelPtr m = scene_load("spray");
  int cycles = 0, failures = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    LimitChecker k(m.get());
    k.chain = true;
    Config c;
    for (const char* s : {"render.enabled=false", "operator.points=30", "operator.rows=2", "run.approach_cycles=10",
                          "operator.noise=0.05"})
      c.set(s);
    c.set(std::string("mode=\"") + sc.mode + "\"");
    for (const auto& s : sc.sets) c.set(s);
    Settings settings = experiment_settings("spray", c);
    nlohmann::json metrics;
    {
      Observe on(&k);
      const TempDir out(std::string("limits_") + sc.name);
      metrics = experiment_run("spray", settings, seed, out.path).metrics;
    }
    EXPECT_EQ(k.violations, 0) << sc.name << " seed " << seed << ": " << k.first_violation;
    EXPECT_TRUE(metrics["completed"].get<bool>()) << metrics["stop_reason"];
    EXPECT_EQ(k.cycles, 10 + 30);
    // The run's own counts agree with what was sent (approach cycles are not in the metrics).
    EXPECT_LE(metrics["solver"]["clamped"].get<int>(), k.clamped);
    cycles += k.cycles;
    failures += metrics["solver"]["failures"].get<int>();
  }
  std::printf("[ %s ] %d cycles checked, %d solver failures\n", sc.name, cycles, failures);
  if (!sc.sets.empty() && std::string(sc.mode) != "blending") {
    EXPECT_GT(failures, 0) << "the stress did not make the solver fail";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Modes, SprayLimits,
    ::testing::Values(SprayCase{"direct", "direct", {}}, SprayCase{"modulation", "modulation", {}},
                      SprayCase{"constraint", "constraint", {}},
                      SprayCase{"modulation", "modulation_max_iter", {"solver.max_iter=2"}},
                      SprayCase{"direct", "direct_time_limit", {"solver.time_limit=1e-6"}},
                      SprayCase{"constraint", "constraint_infeasible", {"task.avoid_radius=0.3"}},
                      SprayCase{"blending", "blending_aggressive", {"blending.arbitration=\"aggressive\""}}),
    [](const auto& p) { return std::string(p.param.name); });

class GraspLimits : public ::testing::TestWithParam<const char*> {};

// Short trials of the simulated operator (the seed drives its noise and timing).
TEST_P(GraspLimits, EveryCommandWithinPositionAndVelocityLimits) {
  ModelPtr m = scene_load("grasp");
  int cycles = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    LimitChecker k(m.get());
    Config c;
    c.set(std::string("mode=\"") + GetParam() + "\"");
    c.set("task.objects=1");
    c.set("run.time_limit=4");
    c.set("render.enabled=false");
    Settings settings = experiment_settings("grasp", c);
    const auto g = grasp_setup(settings);
    GraspTrial trial(*g, settings, seed);
    TrialResult r;
    {
      Observe on(&k);
      r = trial.run(1, seed);
    }
    EXPECT_EQ(k.violations, 0) << GetParam() << " seed " << seed << ": " << k.first_violation;
    EXPECT_EQ(k.cycles, r.solver["cycles"].get<int>());
    EXPECT_GT(k.cycles, 100);
    cycles += k.cycles;
  }
  std::printf("[ grasp %s ] %d cycles checked\n", GetParam(), cycles);
}

INSTANTIATE_TEST_SUITE_P(Modes, GraspLimits, ::testing::Values("direct", "modulation", "blending"));

// ---- determinism

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A CSV without the columns whose header names one of `drop`.
std::string csv_without(const std::string& path, const std::vector<std::string>& drop) {
  std::ifstream in(path);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t col = 0; std::getline(ss, cell, ','); ++col) {
      if (keep.size() <= col) keep.push_back(std::find(drop.begin(), drop.end(), cell) == drop.end());
      if (keep[col]) out += cell + ",";
    }
    out += "\n";
  }
  return out;
}

// metrics.json without the clocks: run time, setup and solve times and their variances.
nlohmann::json without_timing(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto& [k, v] : j.items()) {
      const bool timing = k == "run_time_s" || k.find("_wall") != std::string::npos ||
                          k.find("_cpu") != std::string::npos || k.find("_variance") != std::string::npos ||
                          k == "over_period_cycles";
      if (!timing) out[k] = without_timing(v);
    }
    return out;
  }
  if (j.is_array())
    for (auto& v : j) v = without_timing(v);
  return j;
}

nlohmann::json metrics_file(const std::string& dir) {
  return without_timing(nlohmann::json::parse(read(dir + "/metrics.json")));
}

class SprayDeterminism : public ::testing::TestWithParam<const char*> {};

TEST_P(SprayDeterminism, SameConfigAndSeedGiveIdenticalFiles) {
  const std::string mode = GetParam();
  const TempDir tmp[3] = {TempDir("det_" + mode + "0"), TempDir("det_" + mode + "1"), TempDir("det_" + mode + "2")};
  std::string dirs[3];
  for (int i = 0; i < 3; ++i) {
    dirs[i] = tmp[i].path;
    Config c;
    for (const char* s : {"render.enabled=false", "operator.points=40", "operator.rows=2", "run.approach_cycles=20",
                          "operator.noise=0.01", "run.trials=2"})
      c.set(s);
    c.set("mode=\"" + mode + "\"");
    Settings settings = experiment_settings("spray", c);
    experiment_run("spray", settings, i < 2 ? 11 : 12, dirs[i]);
  }
  const std::vector<std::string> clocks{"setup_wall_s", "solve_wall_s", "setup_cpu_s", "solve_cpu_s"};
  EXPECT_EQ(csv_without(dirs[0] + "/cycles.csv", clocks), csv_without(dirs[1] + "/cycles.csv", clocks));
  EXPECT_EQ(csv_without(dirs[0] + "/timing.csv", clocks), csv_without(dirs[1] + "/timing.csv", clocks));
  EXPECT_EQ(metrics_file(dirs[0]).dump(1), metrics_file(dirs[1]).dump(1));
  EXPECT_EQ(read(dirs[0] + "/coverage.png"), read(dirs[1] + "/coverage.png"));
  // And the comparison can fail: another seed, other noise.
  EXPECT_NE(csv_without(dirs[0] + "/cycles.csv", clocks), csv_without(dirs[2] + "/cycles.csv", clocks));
  EXPECT_NE(metrics_file(dirs[0]).dump(1), metrics_file(dirs[2]).dump(1));
}

INSTANTIATE_TEST_SUITE_P(Modes, SprayDeterminism, ::testing::Values("direct", "modulation", "constraint", "blending"),
                         [](const auto& p) { return std::string(p.param); });

class GraspDeterminism : public ::testing::TestWithParam<const char*> {};

// Through the experiment's run, so the files themselves are compared: two trials each.
TEST_P(GraspDeterminism, SameConfigAndSeedGiveIdenticalFiles) {
  const std::string name = std::string("det_grasp_") + GetParam();
  const TempDir tmp[3] = {TempDir(name + "0"), TempDir(name + "1"), TempDir(name + "2")};
  std::string dirs[3];
  for (int i = 0; i < 3; ++i) {
    dirs[i] = tmp[i].path;
    Config c;
    c.set(std::string("mode=\"") + GetParam() + "\"");
    c.set("task.objects=1");
    c.set("run.time_limit=3");
    c.set("render.enabled=false");
    c.set("run.trials=2");
    Settings settings = experiment_settings("grasp", c);
    experiment_run("grasp", settings, i < 2 ? 5 : 6, dirs[i]);
  }
  const std::vector<std::string> clocks{"setup_wall_s", "solve_wall_s", "setup_cpu_s", "solve_cpu_s"};
  for (const char* f : {"trial_1.csv", "trial_2.csv"})
    EXPECT_EQ(csv_without(dirs[0] + "/" + f, clocks), csv_without(dirs[1] + "/" + f, clocks)) << f;
  for (const char* f : {"commands_1.csv", "commands_2.csv"})
    EXPECT_EQ(read(dirs[0] + "/" + f), read(dirs[1] + "/" + f)) << f;
  EXPECT_EQ(metrics_file(dirs[0]).dump(1), metrics_file(dirs[1]).dump(1));
  EXPECT_NE(csv_without(dirs[0] + "/trial_1.csv", clocks), csv_without(dirs[2] + "/trial_1.csv", clocks));
}

INSTANTIATE_TEST_SUITE_P(Modes, GraspDeterminism, ::testing::Values("direct", "modulation", "blending"));

// One registration mechanism (util/registry.hpp): definitions sorted by name, found by name, and a
// second definition of a name stops the program naming it (two files claiming one mode).
struct TestDef {  // its members are read by Registry's template, which cppcheck does not follow
  static constexpr const char* kKind = "test definition";  // cppcheck-suppress unusedStructMember
  const char* name;                                        // cppcheck-suppress unusedStructMember
};

TEST(Registry, SortedFoundAndADuplicateNameStopsTheProgram) {
  Registry<TestDef>::add({"b"});
  Registry<TestDef>::add({"a"});
  EXPECT_EQ(Registry<TestDef>::list(), "a, b");
  ASSERT_NE(Registry<TestDef>::find("b"), nullptr);
  EXPECT_STREQ(Registry<TestDef>::find("b")->name, "b");
  EXPECT_EQ(Registry<TestDef>::find("c"), nullptr);
  EXPECT_DEATH(Registry<TestDef>::add({"a"}), "test definition 'a' is registered twice");
  // The arbiters are registered through it: every mode once.
  const auto names = arbiter_names();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
}

// Two writers of one new path (two first compare --update into a reference that does not exist,
// two runs into one new --out, two reports into one new file): the second to finish refuses to
// replace what the first made meanwhile, and leaves it as it is.
TEST(OutputDir, ANewPathMadeMeanwhileIsNotReplaced) {
  const TempDir tmp("appeared");
  fs::create_directories(tmp.path);
  const auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  // The other writer is another process (the hidden sibling is named by the pid).
  const auto in_child = [](const std::function<void()>& write) {
    const pid_t pid = fork();
    if (pid == 0) {
      try {
        write();
      } catch (...) {
        _exit(1);
      }
      _exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the other writer failed";
  };
  const auto refused = [](const std::function<void()>& commit, const std::string& what) {
    try {
      commit();
      ADD_FAILURE() << what << ": replaced what appeared meanwhile";
    } catch (const RuntimeError& e) {
      EXPECT_NE(std::string(e.what()).find("appeared while this ran"), std::string::npos) << e.what();
    }
  };
  const std::string marker = std::string(kReferenceMarkerText) + " (";
  const std::string ref = tmp.path + "/R";
  {
    OutputDir mine(ref, OutputKind::Reference);
    write_text(mine.file(kReferenceMarker), marker + "mine)\n");
    in_child([&] {
      OutputDir other(ref, OutputKind::Reference);
      write_text(other.file(kReferenceMarker), marker + "the other's)\n");
      other.commit();
    });
    refused([&] { mine.commit(); }, "a reference");
  }
  EXPECT_EQ(slurp(ref + "/" + kReferenceMarker), marker + "the other's)\n");
  const std::string run = tmp.path + "/o";
  {
    OutputDir mine(run, OutputKind::Run);
    write_text(mine.file("metrics.json"), "{\"mine\": 1}\n");
    in_child([&] {
      OutputDir other(run, OutputKind::Run);
      write_text(other.file("metrics.json"), "{\"other\": 1}\n");
      other.commit();
    });
    refused([&] { mine.commit(); }, "a run's --out");
  }
  EXPECT_EQ(slurp(run + "/metrics.json"), "{\"other\": 1}\n");
  const std::string report = tmp.path + "/rep.md";
  const std::string magic(kReportFormat.magic);
  {
    OutputFile mine(report, kReportFormat, "--report");
    write_text(mine.tmp(), magic + " mine\n");
    in_child([&] {
      OutputFile other(report, kReportFormat, "--report");
      write_text(other.tmp(), magic + " the other's\n");
      other.commit();
    });
    refused([&] { mine.commit(); }, "a --report file");
  }
  EXPECT_EQ(slurp(report), magic + " the other's\n");
  // An existing result is replaced as before (compare --update's lock keeps two apart there).
  {
    OutputDir again(run, OutputKind::Run);
    write_text(again.file("metrics.json"), "{\"again\": 1}\n");
    again.commit();
  }
  EXPECT_EQ(slurp(run + "/metrics.json"), "{\"again\": 1}\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path), fs::directory_iterator()), 3) << "hidden siblings left";
}

}  // namespace
}  // namespace sa

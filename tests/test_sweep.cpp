// Sweep files, their expansion into runs, shards and the results table, without running anything
// (the runs themselves go through the real binary: tests/test_sweep_cli.sh).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "util/clock.hpp"

#include "harness/atomic_file.hpp"
#include "harness/compare.hpp"
#include "harness/shard.hpp"
#include "harness/sweep_file.hpp"
#include "harness/sweep_plan.hpp"
#include "harness/sweep_results.hpp"
#include "util/error.hpp"

namespace sa {
namespace {

namespace fs = std::filesystem;

std::string write_sweep(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "sabench_test_sweep";
  fs::create_directories(dir);
  std::string path = (dir / (name + ".toml")).string();
  std::ofstream(path) << text;
  return path;
}

// The InputError message of loading `text`, or "" if it loads.
std::string load_error(const std::string& text, bool quick = false) {
  try {
    sweep_file_load(write_sweep("bad", text), quick);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"(
experiment = "spray"
description = "test"
repetitions = 2
seed = 7
[base]
"render.enabled" = false
operator = { points = 20 }
[grid]
mode = ["direct", "modulation"]
scene = ["spray", "spray_curved"]
[[cases]]
"modulation.eval" = "direct"
[[cases]]
"modulation.eval" = "fast"
[quick]
repetitions = 1
base = { "operator.rows" = 1 }
)";

TEST(SweepFile, ExpandsCasesGridAndSeedsInOrder) {
  const SweepFile s = sweep_file_load(write_sweep("good", kGood));
  EXPECT_EQ(s.name, "good");
  EXPECT_EQ(s.experiment, "spray");
  ASSERT_EQ(s.base.size(), 2u);
  EXPECT_EQ(s.base[0].set(), "operator.points=20");  // TOML tables are kept in key order
  EXPECT_EQ(s.base[1].set(), "render.enabled=false");
  const auto runs = sweep_runs(s);
  ASSERT_EQ(runs.size(), 2u * 2 * 2 * 2);
  EXPECT_EQ(runs[0].id, "0000");
  EXPECT_EQ(runs[15].id, "0015");
  // Case slowest, then grid (last key fastest), then seed.
  EXPECT_EQ(runs[0].params[0].set(), "modulation.eval=\"direct\"");
  EXPECT_EQ(runs[0].params[1].set(), "mode=\"direct\"");
  EXPECT_EQ(runs[0].params[2].set(), "scene=\"spray\"");
  EXPECT_EQ(runs[0].seed, 7u);
  EXPECT_EQ(runs[1].seed, 8u);
  EXPECT_EQ(runs[2].params[2].set(), "scene=\"spray_curved\"");
  EXPECT_EQ(runs[4].params[1].set(), "mode=\"modulation\"");
  EXPECT_EQ(runs[8].params[0].set(), "modulation.eval=\"fast\"");
  std::set<std::string> keys;
  for (const auto& r : runs) keys.insert(r.key);
  EXPECT_EQ(keys.size(), runs.size());

  const auto argv = run_command(s, runs[3], "/bin/sabench", "/tmp/x");
  const std::vector<std::string> want{"/bin/sabench", "spray",
                                      "--set",        "operator.points=20",
                                      "--set",        "render.enabled=false",
                                      "--set",        "modulation.eval=\"direct\"",
                                      "--set",        "mode=\"direct\"",
                                      "--set",        "scene=\"spray_curved\"",
                                      "--seed",       "8",
                                      "--out",        "/tmp/x"};
  EXPECT_EQ(argv, want);
  EXPECT_EQ(shell_line({"a", "mode=\"x\"", "it's"}), "a 'mode=\"x\"' 'it'\\''s'");
}

TEST(SweepFile, HashFollowsTheDefinitionAndQuickIsAnotherSweep) {
  const SweepFile a = sweep_file_load(write_sweep("h1", kGood));
  const SweepFile b = sweep_file_load(write_sweep("h2", std::string(kGood) + "\n# a comment changes nothing\n"));
  EXPECT_EQ(a.hash, b.hash);
  std::string changed = kGood;
  changed.replace(changed.find("points = 20"), 11, "points = 21");
  EXPECT_NE(sweep_file_load(write_sweep("h3", changed)).hash, a.hash);
  const SweepFile q = sweep_file_load(write_sweep("h1", kGood), /*quick=*/true);
  EXPECT_NE(q.hash, a.hash);
  EXPECT_EQ(q.seeds.size(), 1u);
  EXPECT_EQ(q.base.size(), 3u);  // operator.points, operator.rows, render.enabled
  EXPECT_EQ(sweep_runs(q).size(), 8u);
}

// Trials are the config key run.trials for every experiment: passed on as any other --set, with
// no branch on the experiment's name.
TEST(SweepFile, SeedsAndTrials) {
  const SweepFile s = sweep_file_load(
      write_sweep("g", "experiment = \"grasp\"\nseeds = [3, 9]\njobs = 2\n[base]\n\"run.trials\" = 5\n"));
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{3, 9}));
  EXPECT_EQ(s.jobs, 2);
  const auto runs = sweep_runs(s);
  ASSERT_EQ(runs.size(), 2u);  // no grid, no cases: one setting
  const auto argv = run_command(s, runs[1], "sabench", "out");
  EXPECT_EQ(argv[1], "grasp");
  EXPECT_EQ(argv[2], "--set");
  EXPECT_EQ(argv[3], "run.trials=5");
}

TEST(SweepFile, ErrorsNameFileLineAndKey) {
  std::string e = load_error("experiment = \"spray\"\nrepetitons = 3\n");
  EXPECT_NE(e.find("bad.toml:2: key 'repetitons': unknown key"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\n[grid]\nmode = []\n");
  EXPECT_NE(e.find(":3: key 'grid.mode': the list is empty"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\n[grid]\n");
  EXPECT_NE(e.find("key 'grid': the grid is empty"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\nrepetitions = 0\n");
  EXPECT_NE(e.find(":2: key 'repetitions': value 0 is out of range"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\nrepetitions = 2\nseeds = [1]\n");
  EXPECT_NE(e.find("either seeds"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\nseeds = [1, 1]\n");
  EXPECT_NE(e.find("listed twice"), std::string::npos) << e;
  // A seed in the list has the bound of `seed`: 2^53 passes, 2^53 + 1 and 2^63 - 1 do not.
  EXPECT_EQ(load_error("experiment = \"spray\"\nseeds = [9007199254740992]\n"), "");
  for (const char* big : {"9007199254740993", "9223372036854775807"}) {
    e = load_error(std::string("experiment = \"spray\"\nseeds = [1, ") + big + "]\n");
    EXPECT_NE(
        e.find("key 'seeds': expected integers from 0 to 9007199254740992 (2^53, as seed), got " + std::string(big)),
        std::string::npos)
        << e;
  }
  e = load_error("experiment = \"grasp\"\ntrials = 5\n");  // the old name, refused with the new one
  EXPECT_NE(e.find(":2: key 'trials': renamed: the trials of a run are the config key run.trials"), std::string::npos)
      << e;
  e = load_error("experiment = \"grasp\"\n[quick]\ntrials = 1\n");
  EXPECT_NE(e.find(":3: key 'quick.trials': renamed"), std::string::npos) << e;
  e = load_error("experiment = \"paint\"\n");
  EXPECT_NE(e.find("value 'paint' is not one of: grasp, spray"), std::string::npos) << e;
  e = load_error("description = \"x\"\n");
  EXPECT_NE(e.find("missing required key 'experiment'"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\n[grid]\nmode = \"direct\"\n");
  EXPECT_NE(e.find("key 'grid.mode': expected a list"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\n[grid]\nmode = [\"direct\", \"direct\"]\n");
  EXPECT_NE(e.find("listed twice"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\n[grid]\nmode = [\"direct\"]\n[[cases]]\nmode = \"modulation\"\n");
  EXPECT_NE(e.find("in both [grid] and [[cases]]"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\nconfig = \"nope.toml\"\n");
  EXPECT_NE(e.find("key 'config': no such file"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\n[quick]\nexperimnt = \"grasp\"\n", true);
  EXPECT_NE(e.find("key 'quick.experimnt': unknown key"), std::string::npos) << e;
  e = load_error("experiment = \"spray\"\nrepetitions = [\n");
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
  EXPECT_EQ(load_error(kGood), "");
}

TEST(Shard, ParsesIOverNAndPartitionsTheRuns) {
  const Shard s = shard_parse("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  for (const char* bad : {"0/2", "3/2", "1/0", "a/b", "1", "1/2/3", "-1/2", " 1/2", "1/", "/2", ""}) {
    try {
      shard_parse(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--shard '" + std::string(bad) + "': expected I/N"), std::string::npos);
    }
  }
  // Every run in exactly one shard, for several N.
  for (int n = 1; n <= 5; ++n)
    for (int run = 0; run < 23; ++run) {
      int owners = 0;
      for (int i = 1; i <= n; ++i) owners += Shard{i, n}.has(run);
      EXPECT_EQ(owners, 1);
    }
}

TEST(SweepResults, TimingColumns) {
  for (const char* t : {"wall_s", "run_time_s", "solver.setup_wall_s.median", "solver.solve_cpu_s.max", "setup_wall_s",
                        "timing.setup_wall_mean_variance_s2", "solver.over_period_cycles"})
    EXPECT_TRUE(is_timing_name(t)) << t;
  for (const char* m : {"coverage.coverage", "completion_time_s.mean", "solver.iterations_mean",
                        "timing.iterations_std", "activity.gA_norm_mean_mm", "tracking_error_mean_rad"})
    EXPECT_FALSE(is_timing_name(m)) << m;
}

// A sweep directory's summary.json rebuilt from runs.csv alone (what a reference keeps) equals the
// one written from the run records: numbers at full precision, booleans, a text metric (the
// method), a null (NaN in metrics.json), a failed run, a run that gives one parameter fewer, and a
// setting with two seeds (a spread).
TEST(SweepResults, SummaryFromRunsCsvEqualsTheOneFromTheRecords) {
  const fs::path dir = fs::temp_directory_path() / "sabench_test_summary";
  fs::remove_all(dir);
  fs::create_directories(dir / "runs");
  std::ofstream(dir / "sweep.json")
      << R"({"sweep": "s", "file": "s.toml", "experiment": "spray", "hash": "h", "runs": 4, "quick": false})";
  const auto run = [&](int i, const std::string& params, int seed, const std::string& status,
                       const std::string& metrics) {
    char id[8];
    std::snprintf(id, sizeof(id), "%04d", i);
    std::ofstream(dir / "runs" / (std::string(id) + ".json"))
        << R"({"index": )" << i << R"(, "id": ")" << id << R"(", "key": "k", "status": ")" << status
        << R"(", "params": )" << params << R"(, "seed": )" << seed
        << R"(, "wall_s": 1.5, "error": "", "host": "h", "context": {}})";
    if (status == "failed") return;
    fs::create_directories(dir / "runs" / id);
    std::ofstream(dir / "runs" / id / "metrics.json") << metrics;
  };
  const std::string both = R"([["mode", "\"direct\"", "direct"], ["task.psi", "0.2", "0.2"]])";
  run(0, both, 1, "ok", R"({"method": "direct", "a": 0.1234567890123456789, "ok": true, "n": 3, "x": null})");
  run(1, both, 2, "ok", R"({"method": "direct", "a": 1e-300, "ok": false, "n": 4, "x": 2.5})");
  run(2, R"([["mode", "\"modulation\"", "modulation"]])", 1, "stopped",
      R"({"method": "modulation, fast", "a": -7.0, "ok": true, "n": 5, "nested": {"b": 0.3}})");
  run(3, both, 3, "failed", "");
  sweep_results_write(dir.string());
  EXPECT_EQ(sweep_summary(dir.string()), nlohmann::json::parse(read_text((dir / "summary.json").string())));
  EXPECT_EQ(sweep_summary(dir.string())["groups"].size(), 2u);

  std::ofstream(dir / "runs.csv") << "run,mode,seed\n0000,direct,1\n";  // not what a sweep writes
  EXPECT_THROW(sweep_summary(dir.string()), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sa

namespace sa {
namespace {

namespace cfs = std::filesystem;

// A reproduce root with one sweep "s" of two runs, by hand.
void fake_root(const std::string& root, const std::string& coverage, const std::string& digest,
               const std::string& solve) {
  cfs::create_directories(root + "/s");
  std::ofstream(root + "/s/sweep.json") << R"({"sweep": "s", "hash": "abc", "runs": 2, "file": "/abs/bench/s.toml"})";
  std::ofstream(root + "/s/summary.json") << "{}\n";  // derived from runs.csv: no reference keeps it
  std::ofstream(root + "/s/summary_timing.json") << "{}\n";
  std::ofstream(root + "/s/runs.csv") << "run,status,mode,seed,coverage.coverage,cycles_digest,error\n"
                                      << "0000,ok,direct,1," << coverage << "," << digest << ",\n"
                                      << "0001,ok,modulation,1,0.5,\"d,2\",\n";
  std::ofstream(root + "/s/runs_timing.csv")
      << "run,solver.solve_cpu_s.median,wall_s\n0000," << solve << ",3\n0001,0.002,3\n";
  std::ofstream(root + "/REPORT.md") << "report\n";
}

TEST(Compare, EqualWithinToleranceAndDifferingValuesDigestsAndTimingBands) {
  const std::string base = (cfs::temp_directory_path() / "sabench_compare").string();
  cfs::remove_all(base);
  fake_root(base + "/ref_src", "0.961", "d1", "0.002");
  reference_write(base + "/ref_src", base + "/ref");
  EXPECT_TRUE(is_reference(base + "/ref"));
  EXPECT_EQ(read_text(base + "/ref/s/sweep.json").find("/abs/"), std::string::npos);  // no machine path
  EXPECT_FALSE(cfs::exists(base + "/ref/s/summary.json"));

  fake_root(base + "/same", "0.961", "d1", "0.003");  // a timing 1.5x: within the band
  Comparison c = reference_compare(base + "/same", base + "/ref");
  ASSERT_EQ(c.sweeps.size(), 1u);
  EXPECT_TRUE(c.matches()) << c.markdown();
  EXPECT_EQ(c.sweeps[0].values_differ, 0);
  EXPECT_EQ(c.sweeps[0].digests_equal, 2);
  EXPECT_EQ(c.sweeps[0].timings_in_band, 2);

  fake_root(base + "/close", "0.9610000001", "d9", "0.02");  // rounding, another trajectory, 10x slower
  c = reference_compare(base + "/close", base + "/ref");
  EXPECT_TRUE(c.matches()) << c.markdown();
  EXPECT_EQ(c.sweeps[0].values_within, 1);
  EXPECT_EQ(c.sweeps[0].digests_differ, 1);
  EXPECT_EQ(c.sweeps[0].timings_out, 1);

  fake_root(base + "/spelled", "0.96099999999999997", "d1", "0.002");  // 0.961 in 17 digits: one double, equal
  c = reference_compare(base + "/spelled", base + "/ref");
  EXPECT_EQ(c.sweeps[0].values_within, 0);
  EXPECT_EQ(c.sweeps[0].values_differ, 0);

  fake_root(base + "/nan", "0.961", "d1", "nan");  // a timing median that is no number: said, not dropped
  c = reference_compare(base + "/nan", base + "/ref");
  EXPECT_TRUE(c.matches()) << c.markdown();
  EXPECT_EQ(c.sweeps[0].timings_in_band + c.sweeps[0].timings_out, 1);
  EXPECT_EQ(c.sweeps[0].timings_skipped, 1);
  EXPECT_NE(c.markdown().find("- s: 1 timing medians not compared (no positive number on one side"), std::string::npos)
      << c.markdown();

  fake_root(base + "/other", "0.955", "d1", "0.002");
  c = reference_compare(base + "/other", base + "/ref");
  EXPECT_FALSE(c.matches());
  EXPECT_EQ(c.sweeps[0].values_differ, 1);
  EXPECT_NE(c.markdown().find("run 0000 coverage.coverage: 0.961 (reference) vs 0.955"), std::string::npos)
      << c.markdown();
  EXPECT_NE(c.markdown().find("DIFFER"), std::string::npos);

  // A sweep the reference lacks is new; the reference is never written over a foreign directory.
  cfs::create_directories(base + "/foreign");
  std::ofstream(base + "/foreign/thesis.tex") << "x";
  EXPECT_THROW(reference_write(base + "/same", base + "/foreign"), InputError);
  EXPECT_TRUE(cfs::exists(base + "/foreign/thesis.tex"));

  // Completeness: a reference cut to its header (or a run without a file) is a difference, never a
  // match, and the line says what is missing.
  cfs::copy(base + "/ref", base + "/cut", cfs::copy_options::recursive);
  std::ofstream(base + "/cut/s/runs.csv") << "run,status,mode,seed,coverage.coverage,cycles_digest,error\n";
  c = reference_compare(base + "/same", base + "/cut");
  EXPECT_FALSE(c.matches());
  EXPECT_NE(c.markdown().find("missing: the reference's runs.csv has 0 rows (0 runs) of the sweep's 2"),
            std::string::npos)
      << c.markdown();
  cfs::remove(base + "/same/s/summary_timing.json");
  c = reference_compare(base + "/same", base + "/ref");
  EXPECT_FALSE(c.matches());
  EXPECT_NE(c.markdown().find("missing: the run lacks summary_timing.json"), std::string::npos) << c.markdown();

  // compare --update: never from itself or an incomplete run; the old reference stays as it was.
  const std::string before = read_text(base + "/ref/s/runs.csv");
  EXPECT_THROW(reference_write(base + "/ref", base + "/ref"), InputError);
  EXPECT_THROW(reference_write(base + "/same", base + "/ref"), InputError);  // lacks summary_timing.json
  EXPECT_EQ(read_text(base + "/ref/s/runs.csv"), before);
  // What an old reference holds besides sweeps (results/microbench) is carried over.
  cfs::create_directories(base + "/ref/microbench");
  std::ofstream(base + "/ref/microbench/bench.json") << "{}\n";
  reference_write(base + "/other", base + "/ref");
  EXPECT_TRUE(cfs::exists(base + "/ref/microbench/bench.json"));
  EXPECT_NE(read_text(base + "/ref/s/runs.csv"), before);
  EXPECT_TRUE(is_reference(base + "/ref"));
  cfs::remove_all(base);
}

}  // namespace
}  // namespace sa

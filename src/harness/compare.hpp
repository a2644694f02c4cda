#pragma once
// A fresh `sabench reproduce` against the committed reference (results/), and the reference made
// from a fresh one.
//
// The reference is small and stable: per sweep its sweep.json, runs.csv (what the runs computed,
// among it each run's cycles_digest: a hash of its per-cycle record without the clocks),
// runs_timing.csv (what the clocks measured, with where and when), summary.json and
// summary_timing.json, figure_data.json where scripts/make-figures wrote it; and REPORT.md,
// figures/, scenes/, reproduce.json. No per-cycle logs and no absolute paths: a rerun that
// computes the same leaves every file but the timing ones byte-identical.
//
// Comparing: every value of runs.csv equal, or within a tolerance (a different CPU or library
// build may change floating point in the last digits: relative tol), trajectories (digests)
// identical or not; timings (the medians of runs_timing.csv) as ratios new/reference within a
// band (machines differ: a timing outside the band is reported, not a failure).
#include <functional>
#include <string>
#include <vector>

#include "harness/sweep_dir.hpp"

namespace sa {

struct CompareOptions {
  double rel_tol = 1e-6, abs_tol = 1e-12;  // for values
  double timing_band = 3;                  // new/reference within [1/band, band]
};

struct SweepComparison {
  std::string sweep, status;  // status: "compared", "new (no reference)", "not run", "sweep changed"
  int runs_new = 0, runs_ref = 0, runs_missing = 0;
  int values_equal = 0, values_within = 0, values_differ = 0;
  int digests_equal = 0, digests_differ = 0;
  int timings_in_band = 0, timings_out = 0;
  int timings_skipped = 0;               // medians not compared: no positive number on one side (NaN, empty, 0)
  std::vector<std::string> differences;  // "run 0003 coverage.coverage: 0.961 (reference) vs 0.955"
  std::vector<std::string> missing;      // what either side lacks: files, rows, runs, sweeps (a difference)
};

struct Comparison {
  std::vector<SweepComparison> sweeps;
  bool matches() const;          // every compared value equal or within tolerance, nothing missing on either side
  std::string markdown() const;  // a table and the verdict
};

// A shared lock on each sweep directory of root, held while compare reads it: InputError naming the
// directory if a sweep or merge is writing into it (a sweep in progress is no result to compare).
[[nodiscard]] std::vector<DirLock> compare_lock(const std::string& root);
// A lock on the reference root itself, exclusive for compare --update (update), else shared:
// InputError naming it while another compare --update replaces it (two at once: the last won, or the
// other failed with "cannot copy ...: No such file or directory"). Empty when ref does not exist.
[[nodiscard]] DirLock reference_lock(const std::string& ref, bool update);

// Compares the sweeps of the reproduce root `fresh` with those of the reference root `ref`.
// A root of compare (a run's or the reference's) that is a sweep directory itself, one level too
// deep, is bad input: compare takes roots holding sweeps by name.
void compare_root_check(const std::string& root);

Comparison reference_compare(const std::string& fresh, const std::string& ref, const CompareOptions& o = {});

// Writes the reference of the reproduce root `fresh` into `ref` (the files above): built beside
// ref and swapped in whole when complete (util/output_dir.hpp, OutputKind::Reference). What an
// earlier reference holds besides sweeps and the run's files (microbench/, baseline/) is carried
// over; its sweeps that the fresh run does not have are dropped. InputError, with ref untouched,
// when fresh is not a complete reproduce output, overlaps ref, or ref is not a reference.
// `committed` runs right after the swap with SIGINT, SIGTERM and SIGHUP held (SignalsBlocked): once
// the new reference is in place, what the caller says of it (the report, the line) is not cut off.
void reference_write(const std::string& fresh, const std::string& ref, const std::function<void()>& committed = {});

// Whether dir is the root of a reference written by reference_write (its REFERENCE marker).
bool is_reference(const std::string& dir);

}  // namespace sa

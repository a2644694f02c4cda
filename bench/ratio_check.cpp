// sabench-ratios: the timing ratios that CI guards, measured in one run so machine speed and load
// cancel out (never an absolute wall time):
//   cycle/<mode>/<backend>[/<screening>][/binding]/<points>  median cycle time (setup + solve,
//                                                 thread CPU) in kinematics + Jacobian evaluations;
//                                                 binding: the constraint acts in every cycle
//                                                 (bench/cycle_loop.hpp), else no row binds
//   constraint_full_over_screened/<backend>/<n>   what screening saves at n points (and the
//   constraint_full_over_working_set/...           working set)
//   constraint_working_set/<b>/10000_over_469  growth of the working set's cycle
//   constraint_binding_over_free/<b>/469          what a binding constraint costs the working set
//   constraint_binding_working_set/<b>/10000_over_469, constraint_binding_full_over_working_set/<b>/469
//                                                 the same two ratios as above, binding
//   slsqp_over_ipopt/<mode>/<n>                   the backends against each other
//   gA_fast_<beta>[_raster]/1e5_over_1e3          growth of the fast g_A with the history (points
//                                                 over a fixed square, or laid as sprayed)
//   ipopt_hessian/exact_over_gauss_newton_costs/<screening>/binding/469
//                                                 the exact Lagrangian Hessian's cycle against the
//                                                 costs' Gauss-Newton one (solver.hessian; cases
//                                                 .../hessian_<variant>/... measure a variant)
//   ipopt_iterations/constraint_over_modulation/binding/469
//                                                 the iteration claim: Ipopt's constraint-mode
//                                                 iterations over modulation's, binding (a count)
// Usage:
//   sabench-ratios --write FILE            measure and write FILE (results/baseline/timing.json)
//   sabench-ratios --check FILE [--factor F]  measure, fail (exit 1) if a ratio exceeds F times
//                                          (default 3) the one in FILE
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "bench_scene.hpp"
#include "core/modulation.hpp"
#include "cycle_loop.hpp"
#include "harness/atomic_file.hpp"

namespace sa {
namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct CycleResult {
  double cycle_s = 0, iterations = 0, rows = 0, active = 0;  // active: constraint rows active at the solution, mean
  int failures = 0;
};

// Median over `cycles` cycles after a few warm-up ones (the first solve has no dual warm start).
CycleResult measure_cycle(const CycleLoopOptions& o, int cycles) {
  CycleLoop loop(o);
  for (int i = 0; i < 5; ++i) loop.step();
  std::vector<double> t;
  double it = 0, rows = 0;
  const double active0 = loop.active;
  const int failures0 = loop.failures;
  for (int i = 0; i < cycles; ++i) {
    const CycleReport& r = loop.step();
    t.push_back(loop.last_cpu_s);
    it += r.solve.iterations;
  }
  rows = loop.rows / loop.cycles;
  return {median(t), it / cycles, rows, (loop.active - active0) / cycles, loop.failures - failures0};
}

// Median seconds of one g_A at n points (as BM_gA).
double measure_gA(Modulation::Beta beta, int n, GaLayout layout = GaLayout::Uniform) {
  Modulation mod;
  mod.eval = Modulation::Eval::Fast;
  mod.beta = beta;
  mod.sigma = 0.01;
  mod.cutoff = 0.03;
  History e(0, mod.cutoff);
  Vec3 phi = ga_history(e, n, layout), acc = Vec3::Zero();
  std::vector<double> batches;
  for (int b = 0; b < 9; ++b) {
    const double t0 = thread_cpu_s();
    for (int i = 0; i < 2000; ++i) {
      phi.y() += 1e-7;
      acc += g_A(mod, e, phi);
    }
    batches.push_back((thread_cpu_s() - t0) / 2000);
  }
  if (!acc.allFinite()) std::printf("g_A not finite\n");
  return median(batches);
}

nlohmann::json measure() {
  const double kin = kinematics_jacobian_s();
  nlohmann::json ratios = nlohmann::json::object(), info = nlohmann::json::object();
  std::map<std::string, CycleResult> cyc;
  struct Case {
    const char* mode;
    const char* backend;
    const char* screening;
    int points, cycles;
    bool binding = false;
    const char* hessian = "";  // solver.hessian, "" = the default
  };
  const Case cases[] = {
      {"direct", "ipopt", "", 0, 40},
      {"direct", "slsqp", "", 0, 200},
      {"modulation", "ipopt", "", 10000, 40},
      {"modulation", "slsqp", "", 10000, 200},
      {"constraint", "ipopt", "working_set", 469, 40},
      {"constraint", "ipopt", "working_set", 10000, 40},
      {"constraint", "ipopt", "reachable", 469, 40},
      {"constraint", "ipopt", "full", 469, 20},
      {"constraint", "slsqp", "working_set", 469, 40},
      {"constraint", "slsqp", "working_set", 10000, 40},
      {"constraint", "slsqp", "reachable", 469, 40},
      {"constraint", "slsqp", "full", 469, 20},
      {"constraint", "ipopt", "working_set", 469, 40, true},
      {"constraint", "ipopt", "working_set", 10000, 40, true},
      {"constraint", "ipopt", "full", 469, 20, true},
      {"constraint", "slsqp", "working_set", 469, 100, true},
      {"constraint", "slsqp", "working_set", 10000, 100, true},
      {"constraint", "slsqp", "full", 469, 40, true},
      {"modulation", "ipopt", "", 469, 40, true},
      {"constraint", "ipopt", "working_set", 469, 40, true, "gauss_newton_costs"},
      {"constraint", "ipopt", "working_set", 469, 40, true, "exact"},
      {"constraint", "ipopt", "full", 469, 20, true, "gauss_newton_costs"},
      {"constraint", "ipopt", "full", 469, 20, true, "exact"},
  };
  for (const Case& c : cases) {
    const bool constraint = std::string(c.mode) == "constraint";
    const std::string name = std::string("cycle/") + c.mode + "/" + c.backend +
                             (constraint ? std::string("/") + c.screening : "") + (c.binding ? "/binding" : "") +
                             (*c.hessian ? std::string("/hessian_") + c.hessian : "") + "/" + std::to_string(c.points);
    const CycleResult r = measure_cycle(
        {c.mode, c.backend, *c.screening ? c.screening : "working_set", c.points, c.binding, c.hessian}, c.cycles);
    cyc[name] = r;
    ratios[name] = r.cycle_s / kin;
    info[name] = {{"cycle_us", 1e6 * r.cycle_s},
                  {"iterations", r.iterations},
                  {"rows", r.rows},
                  {"active", r.active},
                  {"failures", r.failures}};
  }
  for (const std::string b : {"ipopt", "slsqp"}) {
    const std::string c = "cycle/constraint/" + b;
    ratios["constraint_full_over_screened/" + b + "/469"] =
        cyc[c + "/full/469"].cycle_s / cyc[c + "/reachable/469"].cycle_s;
    ratios["constraint_full_over_working_set/" + b + "/469"] =
        cyc[c + "/full/469"].cycle_s / cyc[c + "/working_set/469"].cycle_s;
    // Flatness: the working set's cycle from 469 to 10^4 points in the history.
    ratios["constraint_working_set/" + b + "/10000_over_469"] =
        cyc[c + "/working_set/10000"].cycle_s / cyc[c + "/working_set/469"].cycle_s;
    ratios["constraint_binding_over_free/" + b + "/469"] =
        cyc[c + "/working_set/binding/469"].cycle_s / cyc[c + "/working_set/469"].cycle_s;
    ratios["constraint_binding_working_set/" + b + "/10000_over_469"] =
        cyc[c + "/working_set/binding/10000"].cycle_s / cyc[c + "/working_set/binding/469"].cycle_s;
    ratios["constraint_binding_full_over_working_set/" + b + "/469"] =
        cyc[c + "/full/binding/469"].cycle_s / cyc[c + "/working_set/binding/469"].cycle_s;
  }
  for (const std::string s : {"working_set", "full"}) {
    const std::string c = "cycle/constraint/ipopt/" + s + "/binding/hessian_";
    ratios["ipopt_hessian/exact_over_gauss_newton_costs/" + s + "/binding/469"] =
        cyc[c + "exact/469"].cycle_s / cyc[c + "gauss_newton_costs/469"].cycle_s;
  }
  ratios["ipopt_iterations/constraint_over_modulation/binding/469"] =
      cyc["cycle/constraint/ipopt/working_set/binding/469"].iterations /
      std::max(cyc["cycle/modulation/ipopt/binding/469"].iterations, 1.0);
  ratios["slsqp_over_ipopt/modulation/10000"] =
      cyc["cycle/modulation/slsqp/10000"].cycle_s / cyc["cycle/modulation/ipopt/10000"].cycle_s;
  ratios["gA_fast_constant/1e5_over_1e3"] =
      measure_gA(Modulation::Beta::Constant, 100000) / measure_gA(Modulation::Beta::Constant, 1000);
  ratios["gA_fast_kernel/1e5_over_1e3"] =
      measure_gA(Modulation::Beta::Kernel, 100000) / measure_gA(Modulation::Beta::Kernel, 1000);
  ratios["gA_fast_kernel_raster/1e5_over_1e3"] = measure_gA(Modulation::Beta::Kernel, 100000, GaLayout::Raster) /
                                                 measure_gA(Modulation::Beta::Kernel, 1000, GaLayout::Raster);
  nlohmann::json j;
  j["what"] =
      "timing ratios measured in one run by build/sabench-ratios (bench/ratio_check.cpp); cycle/* are "
      "median cycle times (thread CPU) in kinematics+Jacobian evaluations";
  j["ratios"] = ratios;
  j["info"] = info;  // absolute times and iterations of this run, for reading, never checked
  j["info"]["kinematics_jacobian_us"] = 1e6 * kin;
  return j;
}

}  // namespace
}  // namespace sa

namespace {

int run(int argc, char** argv) {
  std::string write, check;
  double factor = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--write")) write = argv[i + 1];
    else if (!std::strcmp(argv[i], "--check")) check = argv[i + 1];
    else if (!std::strcmp(argv[i], "--factor")) factor = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: sabench-ratios --write FILE | --check FILE [--factor F]\n");
      return 2;
    }
  }
  if (write.empty() == check.empty() || !(factor >= 1)) {
    std::fprintf(stderr, "usage: sabench-ratios --write FILE | --check FILE [--factor F]\n");
    return 2;
  }
  // Read the baseline before measuring, so a bad file fails in a second, not after the run.
  nlohmann::json base;
  if (!check.empty()) {
    base = nlohmann::json::parse(sa::read_text(check), nullptr, false);
    if (base.is_discarded() || !base.contains("ratios") || !base["ratios"].is_object()) {
      std::fprintf(stderr, "sabench-ratios: %s: expected a JSON object with \"ratios\" (write one with --write)\n",
                   check.c_str());
      return 2;
    }
  }
  const nlohmann::json now = sa::measure();
  if (!write.empty()) {
    sa::write_text_atomic(write, now.dump(2) + "\n");
    std::printf("%s", now.dump(2).c_str());
    return 0;
  }
  int bad = 0;
  for (const auto& [name, b] : base["ratios"].items()) {
    // A guarded ratio that is no longer measured is a failure, not a silent pass.
    if (!now["ratios"].contains(name) || !b.is_number()) {
      std::printf("%-48s not measured or not a number in %s  MISSING\n", name.c_str(), check.c_str());
      ++bad;
      continue;
    }
    const double r = now["ratios"][name].get<double>(), limit = factor * b.get<double>();
    const bool ok = r <= limit;
    bad += !ok;
    std::printf("%-48s %10.3f  baseline %10.3f  limit %10.3f  %s\n", name.c_str(), r, b.get<double>(), limit,
                ok ? "ok" : "REGRESSION");
  }
  return bad ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // a scene or file the measurement needs
    std::fprintf(stderr, "sabench-ratios: %s\n", e.what());
    return 1;
  }
}

// The microbenchmarks' main: Google Benchmark's own flags (--benchmark_out=F.json
// --benchmark_out_format=json, --benchmark_filter=...), plus --set key=value, repeatable, applied
// to every config the benchmarks build: e.g. --set ipopt.mu_strategy=\"adaptive\" measures an option.
#include <benchmark/benchmark.h>

#include <cstring>

#include "bench_scene.hpp"

int main(int argc, char** argv) {
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--set") == 0 && i + 1 < argc) sa::bench_sets().push_back(argv[++i]);
    else if (std::strncmp(argv[i], "--set=", 6) == 0) sa::bench_sets().push_back(argv[i] + 6);
    else rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

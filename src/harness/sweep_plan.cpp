#include "harness/sweep_plan.hpp"

#include <algorithm>

#include "util/hash.hpp"

namespace sa {

std::vector<RunSpec> sweep_runs(const SweepFile& s) {
  // Grid combinations as an odometer over the axes, the last axis fastest.
  std::vector<std::vector<Assignment>> combos;
  std::vector<size_t> at(s.grid.size(), 0);
  for (bool more = true; more;) {
    std::vector<Assignment> c;
    for (size_t i = 0; i < s.grid.size(); ++i) c.push_back({s.grid[i].key, s.grid[i].values[at[i]]});
    combos.push_back(std::move(c));
    more = false;
    for (size_t i = s.grid.size(); i-- > 0;) {
      if (++at[i] < s.grid[i].values.size()) {
        more = true;
        break;
      }
      at[i] = 0;
    }
  }

  const size_t total = s.cases.size() * combos.size() * s.seeds.size();
  const size_t width = std::max<size_t>(4, std::to_string(total ? total - 1 : 0).size());
  std::vector<RunSpec> runs;
  for (const auto& c : s.cases)
    for (const auto& g : combos)
      for (std::uint64_t seed : s.seeds) {
        RunSpec r;
        r.index = static_cast<int>(runs.size());
        r.id = std::to_string(r.index);
        r.id.insert(0, width - r.id.size(), '0');
        r.params = c;
        r.params.insert(r.params.end(), g.begin(), g.end());
        r.seed = seed;
        std::string canon = s.hash + "|" + std::to_string(r.index) + "|" + std::to_string(seed);
        for (const auto& a : r.params) (canon += "|") += a.set();
        r.key = hash_hex(canon);
        runs.push_back(std::move(r));
      }
  return runs;
}

namespace {

// The experiment's command line without --seed and --out.
std::vector<std::string> run_args(const SweepFile& s, const RunSpec& r, const std::string& binary) {
  std::vector<std::string> argv{binary, s.experiment};
  if (!s.config.empty()) {
    argv.push_back("--config");
    argv.push_back(s.config);
  }
  auto add_set = [&](const Assignment& a) {
    argv.push_back("--set");
    argv.push_back(a.set());
  };
  // A key of [base] that the run's case or grid sets is given once, the run's value (two --set of a
  // key are refused).
  for (const auto& a : s.base)
    if (std::none_of(r.params.begin(), r.params.end(), [&](const Assignment& p) { return p.key == a.key; })) add_set(a);
  for (const auto& a : r.params) add_set(a);
  return argv;
}

}  // namespace

std::vector<std::string> run_command(const SweepFile& s, const RunSpec& r, const std::string& binary,
                                     const std::string& out_dir) {
  std::vector<std::string> argv = run_args(s, r, binary);
  argv.insert(argv.end(), {"--seed", std::to_string(r.seed), "--out", out_dir});
  return argv;
}

std::vector<std::string> check_command(const SweepFile& s, const RunSpec& r, const std::string& binary) {
  std::vector<std::string> argv = run_args(s, r, binary);
  argv.insert(argv.begin() + 2, "--check");
  return argv;
}

std::string shell_line(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    bool plain = !a.empty();
    for (char c : a)
      plain = plain &&
              (std::isalnum(static_cast<unsigned char>(c)) || std::string("_-./=:,+").find(c) != std::string::npos);
    if (!out.empty()) out += ' ';
    if (plain) {
      out += a;
    } else {
      out += '\'';
      for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
      out += '\'';
    }
  }
  return out;
}

}  // namespace sa

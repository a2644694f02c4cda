#include "grasp/operator_profile.hpp"

#include <map>

namespace sa {

namespace {

using Profile = std::vector<std::pair<const char*, double>>;

const std::map<std::string, Profile>& profiles() {
  static const std::map<std::string, Profile> all = [] {
    const Profile expert{{"operator.delay", 0.25},        {"operator.sigma_lateral", 0.003},
                         {"operator.sigma_depth", 0.010}, {"operator.sigma_motor", 0.08},
                         {"operator.fitts_b", 0.35},      {"operator.tau", 0.3},
                         {"operator.k_margin", 2.5},      {"operator.rho_0", 0.2},
                         {"operator.eta", 0.1},           {"operator.p_noise", 0.0},
                         {"operator.p_lag", 0.0}};
    const Profile novice{{"operator.delay", 0.3},         {"operator.sigma_lateral", 0.005},
                         {"operator.sigma_depth", 0.020}, {"operator.sigma_motor", 0.15},
                         {"operator.fitts_b", 0.45},      {"operator.tau", 0.2},
                         {"operator.k_margin", 2.0},      {"operator.rho_0", 0.8},
                         {"operator.eta", 0.3},           {"operator.p_noise", 0.0},
                         {"operator.p_lag", 0.0}};
    const auto with = [](Profile p, const char* key, double v) {
      for (auto& [k, x] : p)
        if (std::string(k) == key) x = v;
      return p;
    };
    return std::map<std::string, Profile>{{"expert", expert},
                                          {"novice", novice},
                                          {"noisy", with(expert, "operator.p_noise", 0.15)},
                                          {"laggy", with(expert, "operator.p_lag", 0.8)}};
  }();
  return all;
}

}  // namespace

const std::vector<std::string>& operator_profile_names() {
  static const std::vector<std::string> names{"expert", "novice", "noisy", "laggy"};
  return names;
}

const std::vector<std::pair<const char*, double>>& operator_profile(const std::string& name) {
  return profiles().at(name);
}

void operator_profile_resolve(Settings& s, const std::string& name) {
  for (const auto& [key, value] : operator_profile(name))
    if (!s.get(key)) s.resolve(key, value, "operator.profile \"" + name + "\"");
}

}  // namespace sa

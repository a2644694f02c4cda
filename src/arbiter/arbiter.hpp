#pragma once
// The arbiter: how the operator's input h_t, the perceived phi_t, the environment history e_{0:t}
// and, where the task has one, an autonomous policy's command become the control input u_t, the
// orientation goal, and any constraint rows it adds to the problem. The paper's three modes are
// arbiters (direct.cpp, modulation.cpp, constraint.cpp), and so are policy blending and hindsight
// optimisation (blending.cpp, hindsight.cpp); each lives in
// one file and registers itself under its name, which is the config's `mode`.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/history.hpp"
#include "core/history_constraint.hpp"
#include "core/modulation.hpp"
#include "core/solver.hpp"
#include "util/config.hpp"
#include "util/keys.hpp"

namespace sa {

// Hindsight optimisation's view of one candidate goal g (arbiter/hindsight.cpp): its policy
// u_A,g as a displacement this cycle (velocity times dt) and an angular velocity, and p(g).
struct GoalAssist {
  Vec3 step = Vec3::Zero();   // m per cycle
  Vec3 omega = Vec3::Zero();  // rad/s, world
  double p = 0;
};
inline constexpr int kMaxGoals = 16;

// What an autonomous policy would command this cycle (Task::policy), in the task space.
struct Autonomy {
  bool has_point = false;  // p: the point it is going to now (a waypoint)
  Vec3 p = Vec3::Zero();
  bool has_step = false;      // its command, of the same kind as the operator's h_t - phi_t: a
  Vec3 step = Vec3::Zero();   // displacement this cycle, bounded like the operator's
  bool has_rotation = false;  // R: its orientation goal (tasks with one)
  Mat3 R = Mat3::Identity();
  double confidence = 0;  // in the goal it predicts, [0, 1]
  int goal = -1;          // which goal (the task's index), -1 none
  int n_goals = 0;        // hindsight: every candidate goal (kPolicyGoals)
  std::array<GoalAssist, kMaxGoals> goals{};
};

// What an arbiter asks of the task's policy; the spraying policy's search costs setup time, so
// only an arbiter that uses it asks for it.
// kPolicyPoint asks for the point and the step, kPolicyGoals for every goal's GoalAssist;
// kPolicyClosest for the goal of the paper's closest-object rule (input modulation's g_t, eq. 8)
// instead of the task's predictor.
enum PolicyNeed : unsigned {
  kPolicyNone = 0,
  kPolicyRotation = 1,
  kPolicyPoint = 2,
  kPolicyGoals = 4,
  kPolicyClosest = 8
};

struct ArbiterIn {
  Vec3 phi = Vec3::Zero();        // phi_t
  Vec3 h = Vec3::Zero();          // h_t
  Mat3 R_h = Mat3::Identity();    // the orientation the operator commands (tasks with one)
  Mat3 R_phi = Mat3::Identity();  // the effector's orientation, perceived
  const History* e = nullptr;     // e_{0:t}
  Autonomy a;                     // the policy's command, as far as policy_need() asked for it
  double dt = 0;                  // the control period, s
};

struct ArbiterOut {
  Vec3 u = Vec3::Zero();      // u_t
  Vec3 g_A = Vec3::Zero();    // the part of u_t that is not the operator's g_H (the assistance)
  Mat3 R = Mat3::Identity();  // the orientation goal
  double alpha = 0;           // the policy's arbitration weight (blending), else 0
};

class Arbiter {
 public:
  virtual ~Arbiter() = default;
  virtual const char* name() const = 0;
  virtual unsigned policy_need() const { return kPolicyNone; }
  // Whether it changes the operator's command at all: what an operator is told of the robot
  // (operator.told = "arbiter"); direct control does not.
  virtual bool assists() const { return true; }
  // Once, before an episode: the arbiter's rows. e_rows is the task's constraint form of e_{0:t}
  // (null if it has none; an arbiter that needs it throws InputError).
  virtual void attach(Problem& p, HistoryConstraint* e_rows) {
    (void)p;
    (void)e_rows;
  }
  // Setup phase: u_t and the orientation goal.
  virtual void control(const ArbiterIn& in, ArbiterOut& out) = 0;
  // Solve phase: default one solve of the backend.
  virtual SolveStats solve(Problem& p, Solver& s, Vec7& x) { return s.solve(p, x); }
  // After the solve, for the record: the arbiter's constraint rows and how many are active.
  virtual void activity(const Problem& p, int& rows, int& active) const {
    (void)p;
    rows = active = 0;
  }
};

// A default the arbiter gives a key of an experiment's task (a key an experiment without it does
// not have is skipped): in effect where the config does not give the key.
struct ArbiterDefault {
  const char* key;
  Value value;
  const char* why;  // the origin the effective config records
};

// A key whose resolved value names a variant of the arbiter's method (one the literature names:
// the paper's constant beta against a distance kernel, D&S's arbitration functions), and the word
// that follows the value in the run's method: {"modulation.beta", "beta"} -> "constant beta".
struct ArbiterVariant {
  const char* key;
  const char* word = "";
};

// A registered arbiter: its name (the config's mode), a line saying what it is, its keys (declared
// on a throwaway params struct, for the schema) and how to make it from checked settings.
struct ArbiterDef {
  static constexpr const char* kKind = "arbiter";  // for Registry's messages
  const char* name;
  const char* meaning;
  void (*keys)(KeyVisitor& v);
  std::unique_ptr<Arbiter> (*make)(const KeySource& s);
  // Keys outside its own that its mechanism reads (the constraint's radius, g_A's kernel): a
  // default an experiment derives for one of these is checked only where this arbiter runs.
  std::vector<std::string> uses = {};
  std::vector<ArbiterDefault> defaults = {};
  // The activity_summary signal (episode/recorder.hpp) that shows its own mechanism acted, e.g.
  // "gA_nonzero_cycles_fraction"; null for an arbiter without one (direct control).
  const char* acts = nullptr;
  // The keys naming its variant (in order), for the run's method (arbiter_method): the figures and
  // tables tell its variants apart by it. Keys that choose how the same result is computed (g_A's
  // evaluation, the screening of rows, the backend) name no variant.
  std::vector<ArbiterVariant> variant = {};
  // The key whose magnitude sets how strongly its mechanism acts (the constraint's radius, g_A's
  // beta_0, blending's alpha_max): the strength a trade-off sweep varies, recorded in metrics.json
  // ("strength", arbiter_strength) so that a front is ordered without knowing the mode; null for
  // an arbiter without one.
  const char* strength = nullptr;
};

// The modulation's params (g_H's alpha_H, g_A's kernel), for an experiment that needs them itself.
Modulation modulation_params(const KeySource& s);

// An arbiter made from plain params, as a solver backend is from SolverParams: the modulation's
// (every arbiter has g_H) and its own P, declared once by Keys. ArbiterDef's keys (the schema) and
// make (one read of the checked settings through the same declaration) come from them, so a
// factory sees values, never the settings. An arbiter without keys of its own takes NoParams.
struct NoParams {};
inline void no_keys(KeyVisitor& v, NoParams& p) {
  (void)v;
  (void)p;
}
template <class P, void (*Keys)(KeyVisitor&, P&), std::unique_ptr<Arbiter> (*Make)(const Modulation&, const P&)>
ArbiterDef arbiter_def(const char* name, const char* meaning, std::vector<std::string> uses = {},
                       std::vector<ArbiterDefault> defaults = {}, const char* acts = nullptr,
                       std::vector<ArbiterVariant> variant = {}, const char* strength = nullptr) {
  const auto keys = [](KeyVisitor& v) {
    Modulation m;
    P p;
    modulation_keys(v, m);
    Keys(v, p);
  };
  const auto make = [](const KeySource& s) -> std::unique_ptr<Arbiter> {
    Modulation m;
    P p;
    s.read([&](KeyVisitor& v) {
      modulation_keys(v, m);
      Keys(v, p);
    });
    return Make(m, p);
  };
  return {name, meaning, keys, make, std::move(uses), std::move(defaults), acts, std::move(variant), strength};
}

// Called once per arbiter by a namespace-scope initialiser in its own file (util/registry.hpp:
// a second arbiter of the same name stops the program at start-up, naming it).
bool arbiter_register(const ArbiterDef& d);
// Every registered arbiter, by name.
const std::vector<ArbiterDef>& arbiter_defs();
std::vector<std::string> arbiter_names();
// Whether arbiter `name` lists `key` in ArbiterDef::uses.
bool arbiter_uses(const std::string& name, const std::string& key);
// Throws InputError for an unknown name.
std::unique_ptr<Arbiter> arbiter_make(const std::string& name, const KeySource& s);
// activity (an activity_summary) with "has_mechanism" (1 if mode has one, 0 for direct control)
// and "acted_cycles_fraction": the signal of its own mechanism (ArbiterDef::acts; 0 without one),
// so that reports ask every mode the same question.
void arbiter_acted(const std::string& mode, nlohmann::json& activity);
// The run's method: its mode, and the resolved values of the mode's variant keys (defaults
// included) where it declares any: "direct", "blending (margin)", "modulation (kernel beta)".
// Recorded in metrics.json ("method") and the sweeps' runs.csv and summary.json.
std::string arbiter_method(const Settings& s);
// The magnitude of the resolved value of the settings' mode's strength key (ArbiterDef::strength),
// 0 where the mode has none, the experiment lacks the key or it has no value (an optional key
// left to its variant's default); direct control's 0 starts every front.
double arbiter_strength(const Settings& s);
// The name of mode's activity signal (ArbiterDef::acts), "" without one: recorded in metrics.json
// ("acts"), so that a report says what acted without knowing the mode.
std::string arbiter_acts(const std::string& mode);
// The defaults of the settings' mode (ArbiterDef::defaults) for the keys s's schema has, where s
// has no value: part of an experiment's resolution of derived defaults.
void arbiter_defaults_resolve(Settings& s);

}  // namespace sa

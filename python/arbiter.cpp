// An arbiter written in Python (sabench.register_arbiter): registered like a C++ one
// (arbiter/arbiter.hpp), so its name is a value of `mode` in sabench.run, the environment and the
// schema, with the modulation's keys (g_H's alpha_H) as its own. Each cycle its function gets an
// ArbiterInput (phi_t, h_t, g_H(h_t), the task's policy as far as asked) and returns u_t: three
// numbers. The orientation goal is the operator's (as direct control's); g_A is recorded as
// u_t - g_H(h_t), the part of u_t that is not the operator's.
#include <algorithm>
#include <array>
#include <deque>
#include <utility>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "arbiter/arbiter.hpp"
#include "bind.hpp"
#include "util/error.hpp"
#include "util/keys.hpp"
#include "util/registry.hpp"

namespace sa::py {

namespace {

// What a Python arbiter's function sees each cycle.
struct ArbiterInput {
  Vec3 phi = Vec3::Zero(), h = Vec3::Zero(), g_H = Vec3::Zero();
  double dt = 0;
  Autonomy a;
};

struct PythonArbiterDef {
  std::string name, meaning;
  pyb::function fn;
  unsigned need = kPolicyNone;
  bool assists = true;
};

// ArbiterDef::make is a plain function pointer: one per slot, each making the arbiter of its slot.
constexpr int kSlots = 32;
std::deque<PythonArbiterDef>& slots() {
  static std::deque<PythonArbiterDef> s;  // a deque: the names registered stay where they are
  return s;
}

class PythonArbiter final : public Arbiter {
 public:
  PythonArbiter(const PythonArbiterDef& d, const Modulation& m) : d_(d), mod_(m) {}
  const char* name() const override { return d_.name.c_str(); }
  unsigned policy_need() const override { return d_.need; }
  bool assists() const override { return d_.assists; }
  void control(const ArbiterIn& in, ArbiterOut& out) override {
    in_.phi = in.phi;
    in_.h = in.h;
    in_.g_H = g_H(mod_, in.h, in.phi);
    in_.dt = in.dt;
    in_.a = in.a;
    pyb::gil_scoped_acquire gil;  // the environment runs an episode on its own thread
    const pyb::object r = d_.fn(&in_);
    std::array<double, 3> u{};
    try {
      u = r.cast<std::array<double, 3>>();
    } catch (const pyb::cast_error&) {
      throw InputError("arbiter '" + d_.name + "': its function returned " +
                       text_cut(pyb::repr(r).cast<std::string>()) + ": expected u_t, three numbers");
    }
    if (!Vec3(u[0], u[1], u[2]).allFinite())
      throw InputError("arbiter '" + d_.name + "': its function returned a u_t that is not finite");
    out.u = Vec3(u[0], u[1], u[2]);
    out.g_A = out.u - in_.g_H;
    out.R = in.R_h;
    out.alpha = 0;
  }

 private:
  const PythonArbiterDef& d_;
  Modulation mod_;
  ArbiterInput in_;
};

// ArbiterDef's factory is a plain function pointer: one per slot.
template <int N>
std::unique_ptr<Arbiter> make_slot(const Modulation& m, const NoParams&) {
  return std::make_unique<PythonArbiter>(slots()[N], m);
}
template <int N>
ArbiterDef def_slot(const char* name, const char* meaning) {
  return arbiter_def<NoParams, no_keys, make_slot<N>>(name, meaning);
}

template <int... N>
constexpr std::array<ArbiterDef (*)(const char*, const char*), kSlots> slot_defs(std::integer_sequence<int, N...>) {
  return {&def_slot<N>...};
}
constexpr auto kSlotDefs = slot_defs(std::make_integer_sequence<int, kSlots>{});

unsigned need_bits(const std::vector<std::string>& policy) {
  unsigned need = kPolicyNone;
  for (const std::string& p : policy) {
    if (p == "point") need |= kPolicyPoint;
    else if (p == "rotation") need |= kPolicyRotation;
    else if (p == "goals") need |= kPolicyGoals;
    else if (p == "closest") need |= kPolicyClosest;
    else throw InputError("register_arbiter: policy '" + p + "': expected any of point, rotation, goals, closest");
  }
  return need;
}

void register_arbiter(const std::string& name, const pyb::function& fn, const std::string& meaning,
                      const std::vector<std::string>& policy, bool assists) {
  for (PythonArbiterDef& d : slots())
    if (d.name == name) {  // a Python arbiter again (a notebook cell run twice): its new function
      d.fn = fn;
      d.need = need_bits(policy);
      d.assists = assists;
      return;
    }
  if (name.empty() || name.find_first_of(" \t\n\"'=") != std::string::npos)
    throw InputError("register_arbiter: name '" + name + "': expected a word (it becomes a value of mode)");
  if (Registry<ArbiterDef>::find(name)) {
    // The built-in ones only: the registry holds the Python arbiters registered so far too.
    std::vector<std::string> built_in;
    for (const std::string& n : Registry<ArbiterDef>::names())
      if (std::none_of(slots().begin(), slots().end(), [&](const PythonArbiterDef& d) { return d.name == n; }))
        built_in.push_back(n);
    throw InputError("register_arbiter: '" + name + "' is a built-in arbiter (" + join(built_in) +
                     "): choose another name");
  }
  // A mode is matched as written: "MODULATION" beside "modulation" would be two modes one letter case apart.
  for (const std::string& n : Registry<ArbiterDef>::names())
    if (ascii_lower(n) == ascii_lower(name)) {
      const bool python =
          std::any_of(slots().begin(), slots().end(), [&](const PythonArbiterDef& d) { return d.name == n; });
      throw InputError("register_arbiter: '" + name + "' is the " + (python ? "Python" : "built-in") + " arbiter '" +
                       n + "' in another case: choose another name" +
                       (python ? " (or register '" + n + "' again to replace its function)" : ""));
    }
  if (slots().size() >= kSlots)
    throw InputError("register_arbiter: at most " + std::to_string(kSlots) + " Python arbiters in one process, and " +
                     std::to_string(kSlots) +
                     " are registered: registering one of their names again replaces its function");
  slots().push_back({name, meaning.empty() ? "a Python arbiter" : meaning, fn, need_bits(policy), assists});
  const PythonArbiterDef& d = slots().back();
  arbiter_register(kSlotDefs[slots().size() - 1](d.name.c_str(), d.meaning.c_str()));
}

}  // namespace

void bind_arbiter(pyb::module_& m) {
  pyb::class_<ArbiterInput>(m, "ArbiterInput", "What a Python arbiter sees each cycle (vectors in m, world frame)")
      .def_property_readonly(
          "phi", [](const ArbiterInput& i) { return i.phi; }, "phi_t: the effector, perceived")
      .def_property_readonly(
          "h", [](const ArbiterInput& i) { return i.h; }, "h_t: the operator's input")
      .def_property_readonly(
          "g_H", [](const ArbiterInput& i) { return i.g_H; }, "g_H(h_t) = alpha_H (h_t - phi_t): direct control's u_t")
      .def_readonly("dt", &ArbiterInput::dt, "the control period, s")
      .def_property_readonly(
          "policy_step", [](const ArbiterInput& i) { return i.a.step; },
          "the task's policy: its displacement this cycle (asked with policy=['point'])")
      .def_property_readonly(
          "policy_point", [](const ArbiterInput& i) { return i.a.p; },
          "the task's policy: the point it is going to (asked with policy=['point'])")
      .def_property_readonly(
          "has_policy", [](const ArbiterInput& i) { return i.a.has_step; }, "the policy gave a step this cycle")
      .def_property_readonly(
          "confidence", [](const ArbiterInput& i) { return i.a.confidence; }, "in the predicted goal, [0, 1]")
      .def_property_readonly(
          "goal", [](const ArbiterInput& i) { return i.a.goal; }, "the predicted goal (the task's index), -1 none");
  m.def("register_arbiter", &register_arbiter, pyb::arg("name"), pyb::arg("fn"), pyb::arg("meaning") = "",
        pyb::arg("policy") = std::vector<std::string>{}, pyb::arg("assists") = true);
  m.def("arbiters", [] { return arbiter_names(); });
  // The functions are Python objects: released while the interpreter can still take them (the
  // deque's own destructor runs after it is gone).
  pyb::module_::import("atexit").attr("register")(pyb::cpp_function([] {
    for (PythonArbiterDef& d : slots()) d.fn = pyb::function();
  }));
}

}  // namespace sa::py

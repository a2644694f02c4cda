#pragma once
// The Python module _sabench (python/sabench/ wraps it; docs/python.md): what the binding files
// share. One file a concept: module.cpp (run, the experiments, the errors), arbiter.cpp (an arbiter
// written in Python), seat.cpp (what the environments share), grasp_env.cpp and
// spray_env.cpp (the environments and their seats).
#include <locale.h>

#include <cstdint>
#include <string>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>  // in every file of the module: one set of type casters (ODR)

#include "util/config.hpp"

namespace sa::py {

namespace pyb = pybind11;

// A config dict as the keys a TOML config or --set gives: {"task.objects": 1} and
// {"task": {"objects": 1}} are one key; each key's origin is "config['KEY']" (InputError messages
// name it so). InputError for a value that is no config value (None, a dict in a list, a mixed list).
Config config_from_dict(const pyb::dict& d);
// The settings of experiment `name` from a config dict, checked against a schema made now (so that
// an arbiter registered from Python since is a value of `mode`). The schema is kept by the caller.
Settings settings_make(const std::string& name, const Schema& schema, const pyb::dict& config);
// The experiment's schema with every arbiter registered now.
Schema schema_make(const std::string& name);

// The C locale on this thread while sabench's code runs (pyb::call_guard<CLocale>() on each entry
// point, and the episode's thread): a Python program may have set another (locale.setlocale(
// locale.LC_ALL, "") with LANG=de_DE.UTF-8), and C's printf and strtod then wrote and read 0,5 in
// sabench's files (pandas could not read a run's cycles). Restored on return: Python's own
// formatting keeps the user's locale.
class CLocale {
 public:
  CLocale() : old_(uselocale(c_locale())) {}
  ~CLocale() { uselocale(old_); }
  CLocale(const CLocale&) = delete;
  CLocale& operator=(const CLocale&) = delete;

 private:
  static locale_t c_locale() {
    static const locale_t c = newlocale(LC_ALL_MASK, "C", nullptr);
    return c;
  }
  locale_t old_;
};
using InC = pyb::call_guard<CLocale>;

void bind_arbiter(pyb::module_& m);
void bind_grasp_env(pyb::module_& m);
void bind_spray_env(pyb::module_& m);

}  // namespace sa::py

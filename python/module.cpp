// The Python module _sabench: sabench.run's engine, the experiments and their schemas, and the
// errors (python/sabench/__init__.py is the package a user imports; docs/python.md).
#include <cstring>
#include <string>
#include <vector>

#include "bind.hpp"
#include "episode/experiment.hpp"
#include "harness/sweep_results.hpp"
#include "util/build_info.hpp"
#include "util/error.hpp"
#include "util/output_dir.hpp"

namespace sa::py {

namespace {

// One run of experiment `name` (experiment_run: the lifecycle of `sabench NAME`) into out_dir;
// returns the metrics (as JSON text) and each trial's per-cycle record (its CSV text, kept in
// memory as the trial ends: the same text as the run's cycles.csv / trial_<n>.csv).
pyb::tuple run(const std::string& name, const pyb::dict& config, std::uint64_t seed, const std::string& out_dir,
               bool progress) {
  const Schema schema = schema_make(name);
  Settings s = settings_make(name, schema, config);
  std::vector<std::string> records;
  RunView view;
  view.progress = progress;
  view.trial_lines = progress;  // quiet unless asked: the trial lines are the command line's
  view.on_trial = [&](int, const ExperimentTrial& t) { records.push_back(t.recorder().csv()); };
  // Ctrl-C (Python's SIGINT handler, and any other it has) acts at the next cycle: the run ends
  // with KeyboardInterrupt, its partial output removed as a failed run's (it ran on to the end).
  view.on_cycle = [] {
    const pyb::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw pyb::error_already_set();
  };
  const ExperimentResult r = [&] {
    try {
      // The run touches no Python object but in on_cycle and a Python arbiter (each takes the
      // GIL): other threads (a threading.Timer, a GUI) run meanwhile.
      const pyb::gil_scoped_release free;
      return experiment_run(name, s, seed, out_dir, false, view);
    } catch (const RuntimeError& e) {  // named as the command line names it: no hidden partial path
      throw RuntimeError(output_paths_shown(e.what()));
    }
  }();
  return pyb::make_tuple(r.metrics.dump(), records, r.failure);
}

}  // namespace

}  // namespace sa::py

PYBIND11_MODULE(_sabench, m) {
  namespace py = sa::py;
  m.doc() = "sabench's C++ core (use the package sabench)";
  // Bad input (a config key, a value, a scene): the InputError text of the command line, naming the key.
  static auto& input_error = py::pyb::register_exception<sa::InputError>(m, "InputError", PyExc_ValueError);
  static auto& run_error = py::pyb::register_exception<sa::RuntimeError>(m, "RunError", PyExc_RuntimeError);
  // Tried before those two: a message's bytes that are no UTF-8 (a path's) escaped, where pybind11's
  // strict decoding would raise the exception with no message at all.
  // pybind11's translator type takes the exception_ptr by value.
  py::pyb::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
    const auto raise = [](PyObject* type, const char* what) {
      PyObject* text = PyUnicode_DecodeUTF8(what, static_cast<Py_ssize_t>(std::strlen(what)), "backslashreplace");
      PyErr_SetObject(type, text);
      Py_XDECREF(text);
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sa::InputError& e) {
      raise(input_error.ptr(), e.what());
    } catch (const sa::RuntimeError& e) {
      raise(run_error.ptr(), e.what());
    }
  });
  m.def("run", &py::run, py::pyb::arg("experiment"), py::pyb::arg("config"), py::pyb::arg("seed"), py::pyb::arg("out"),
        py::pyb::arg("progress") = false, py::InC());
  m.def("experiments", [] {
    std::vector<std::string> names;
    for (const sa::ExperimentDef& d : sa::experiment_defs()) names.emplace_back(d.name);
    return names;
  });
  m.def(
      "schema", [](const std::string& name) { return sa::schema_json(py::schema_make(name)).dump(); }, py::InC());
  m.def("version", [] { return sa::build_info().version; });
  // summary.json of a sweep directory that keeps only runs.csv (the committed reference), as JSON text.
  m.def(
      "sweep_summary", [](const std::string& dir) { return sa::sweep_summary(dir).dump(); }, py::pyb::arg("dir"),
      py::InC());
  py::bind_arbiter(m);
  py::bind_grasp_env(m);
  py::bind_spray_env(m);
}

// A Python config dict as a Config (python/bind.hpp).
#include <vector>

#include "bind.hpp"
#include "episode/experiment.hpp"
#include "util/error.hpp"
#include "util/keys.hpp"
#include "util/registry.hpp"

namespace sa::py {

namespace {

Value value_of(const pyb::handle& v, const std::string& key) {
  const std::string what = "config['" + text_cut(key) + "']";
  // bool before int: Python's True is an int.
  if (pyb::isinstance<pyb::bool_>(v)) return v.cast<bool>();
  if (pyb::isinstance<pyb::int_>(v)) return v.cast<std::int64_t>();
  if (pyb::isinstance<pyb::float_>(v)) return v.cast<double>();
  if (pyb::isinstance<pyb::str>(v)) return v.cast<std::string>();
  // numpy scalars and arrays, lists and tuples: through their numbers or strings.
  if (pyb::hasattr(v, "tolist") && !pyb::isinstance<pyb::list>(v)) return value_of(v.attr("tolist")(), key);
  if (pyb::isinstance<pyb::list>(v) || pyb::isinstance<pyb::tuple>(v)) {
    const auto seq = pyb::reinterpret_borrow<pyb::sequence>(v);
    bool all_str = !seq.empty(), all_num = true;
    for (const pyb::handle& e : seq) {
      const bool s = pyb::isinstance<pyb::str>(e);
      all_str = all_str && s;
      all_num = all_num && !s && !pyb::isinstance<pyb::bool_>(e) &&
                (pyb::isinstance<pyb::int_>(e) || pyb::isinstance<pyb::float_>(e));
    }
    if (all_num) return seq.cast<std::vector<double>>();
    if (all_str) return seq.cast<std::vector<std::string>>();
    throw InputError(what + ": expected a list of numbers or a list of strings, got " +
                     text_cut(pyb::str(v).cast<std::string>()));
  }
  throw InputError(what + ": expected a bool, number, string or a list of numbers or strings, got " +
                   std::string(pyb::str(pyb::type::of(v)).cast<std::string>()));
}

void flatten(const pyb::dict& d, const std::string& prefix, Config& c) {
  for (const auto& [k, v] : d) {
    if (!pyb::isinstance<pyb::str>(k))
      throw InputError("config: key " + text_cut(pyb::repr(k).cast<std::string>()) +
                       ": expected a string (a dotted key)");
    const std::string key = prefix + k.cast<std::string>();
    if (pyb::isinstance<pyb::dict>(v)) flatten(pyb::reinterpret_borrow<pyb::dict>(v), key + ".", c);
    else c.put(key, value_of(v, key), "config['" + text_cut(key) + "']");  // a NUL cut the message there
  }
}

}  // namespace

Config config_from_dict(const pyb::dict& d) {
  Config c;
  flatten(d, "", c);
  return c;
}

Schema schema_make(const std::string& name) {
  const ExperimentDef* def = experiment_find(name);
  if (!def)
    throw InputError("experiment '" + text_cut(name) + "'" + did_you_mean(name, Registry<ExperimentDef>::names()) +
                     ": expected one of " + Registry<ExperimentDef>::list());
  Schema s = def->schema();
  for (const ExperimentDef& other : experiment_defs())
    if (std::string(other.name) != name) s.add_foreign(other.schema(), other.name);
  return s;
}

Settings settings_make(const std::string& name, const Schema& schema, const pyb::dict& config) {
  const ExperimentDef* def = experiment_find(name);
  const Config c = config_from_dict(config);
  return Settings(schema, def && def->given ? def->given(c) : c, name);
}

}  // namespace sa::py

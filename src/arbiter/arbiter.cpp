#include "arbiter/arbiter.hpp"

#include <algorithm>
#include <cmath>

#include "util/error.hpp"
#include "util/registry.hpp"

namespace sa {

Modulation modulation_params(const KeySource& s) {
  Modulation m;
  s.read([&](KeyVisitor& v) { modulation_keys(v, m); });
  return m;
}

bool arbiter_register(const ArbiterDef& d) { return Registry<ArbiterDef>::add(d); }

const std::vector<ArbiterDef>& arbiter_defs() { return Registry<ArbiterDef>::all(); }

std::vector<std::string> arbiter_names() { return Registry<ArbiterDef>::names(); }

bool arbiter_uses(const std::string& name, const std::string& key) {
  const ArbiterDef* d = Registry<ArbiterDef>::find(name);
  return d && std::find(d->uses.begin(), d->uses.end(), key) != d->uses.end();
}

std::unique_ptr<Arbiter> arbiter_make(const std::string& name, const KeySource& s) {
  if (const ArbiterDef* d = Registry<ArbiterDef>::find(name)) return d->make(s);
  throw InputError("mode '" + name + "': expected one of " + Registry<ArbiterDef>::list());
}

void arbiter_acted(const std::string& mode, nlohmann::json& activity) {
  const ArbiterDef* d = Registry<ArbiterDef>::find(mode);
  const bool has = d && d->acts;
  activity["has_mechanism"] = has ? 1 : 0;
  activity["acted_cycles_fraction"] = has ? activity.at(d->acts).get<double>() : 0.0;
}

std::string arbiter_method(const Settings& s) {
  const Value* mode = s.get("mode");
  if (!mode) return "";
  const std::string name = std::get<std::string>(*mode);
  const ArbiterDef* d = Registry<ArbiterDef>::find(name);
  std::string values;
  for (const ArbiterVariant& k : d ? d->variant : std::vector<ArbiterVariant>{}) {
    const Value* v = s.get(k.key);
    if (!v) continue;
    const nlohmann::json j = value_json(*v);
    std::string text = j.is_string() ? j.get<std::string>() : j.dump();
    if (*k.word) text += std::string(" ") + k.word;
    values += (values.empty() ? "" : ", ") + text;
  }
  return values.empty() ? name : name + " (" + values + ")";
}

double arbiter_strength(const Settings& s) {
  const Value* mode = s.get("mode");
  const ArbiterDef* d = mode ? Registry<ArbiterDef>::find(std::get<std::string>(*mode)) : nullptr;
  const Value* v = d && d->strength ? s.get(d->strength) : nullptr;
  if (const double* x = v ? std::get_if<double>(v) : nullptr) return std::abs(*x);
  if (const std::int64_t* n = v ? std::get_if<std::int64_t>(v) : nullptr) return std::abs(static_cast<double>(*n));
  return 0.0;
}

std::string arbiter_acts(const std::string& mode) {
  const ArbiterDef* d = Registry<ArbiterDef>::find(mode);
  return d && d->acts ? d->acts : "";
}

void arbiter_defaults_resolve(Settings& s) {
  const Value* mode = s.get("mode");
  const ArbiterDef* d = mode ? Registry<ArbiterDef>::find(std::get<std::string>(*mode)) : nullptr;
  if (!d) return;  // the mode's own check names it
  for (const ArbiterDefault& k : d->defaults)
    if (s.schema().find(k.key)) s.resolve(k.key, k.value, "mode \"" + std::string(d->name) + "\" (" + k.why + ")");
}

}  // namespace sa

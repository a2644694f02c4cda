#include "core/mode.hpp"

#include "util/error.hpp"

namespace sa {

Mode mode_parse(const std::string& name) {
  if (name == "direct") return Mode::Direct;
  if (name == "modulation") return Mode::Modulation;
  if (name == "constraint") return Mode::Constraint;
  throw InputError("mode '" + name + "': expected direct, modulation or constraint");
}

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::Direct: return "direct";
    case Mode::Modulation: return "modulation";
    case Mode::Constraint: return "constraint";
  }
  return "?";
}

}  // namespace sa

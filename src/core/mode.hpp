#pragma once
// The three modes the paper compares. All share terms, problem and solver; they differ only in
// the control input u_t and in whether e_{0:t} enters as constraints.
//   direct:     u_t = g_H(h_t)                       the target follows the operator alone
//   modulation: u_t = g_H(h_t) + g_A(e_{0:t})        eq. (3)
//   constraint: u_t = g_H(h_t), plus one AvoidLookAtSphere constraint per logged point, eq. (14)
#include <string>

#include "core/modulation.hpp"

namespace sa {

enum class Mode { Direct, Modulation, Constraint };

Mode mode_parse(const std::string& name);  // "direct" | "modulation" | "constraint"
const char* mode_name(Mode m);

// u_t for the mode.
inline Vec3 control_input(Mode mode, const Modulation& mod, const History& e, const Vec3& h, const Vec3& phi) {
  Vec3 u = g_H(mod, h, phi);
  if (mode == Mode::Modulation) u += g_A(mod, e, phi);
  return u;
}

}  // namespace sa

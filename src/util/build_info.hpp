#pragma once
// What this binary is: sabench's version, the git revision it was built from and whether the
// source tree (results/ aside) had local changes then, recorded at build time (cmake/build_info.cmake),
// and the versions of the libraries it runs with. The one source for `sabench --version` and for
// the machine context of sweeps (harness/machine_context.hpp).
#include <optional>
#include <string>

namespace sa {

struct BuildInfo {
  std::string version;            // the project's version (CMakeLists.txt)
  std::string git_revision;       // "unknown" when built outside a git checkout
  std::optional<bool> git_dirty;  // empty when the revision is unknown
  std::string build_type, compiler;
  std::string mujoco, ipopt, nlopt;
};

const BuildInfo& build_info();

// The text `sabench --version` prints: one line per item.
std::string version_text();

}  // namespace sa

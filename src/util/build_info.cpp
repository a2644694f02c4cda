#include "util/build_info.hpp"

#include <coin/IpoptConfig.h>
#include <mujoco/mujoco.h>
#include <nlopt.h>

namespace sa {

namespace build_generated {
extern const char* const kVersion;
extern const char* const kGitRevision;
extern const int kGitDirty;
extern const char* const kBuildType;
}  // namespace build_generated

const BuildInfo& build_info() {
  static const BuildInfo info = [] {
    namespace g = build_generated;
    BuildInfo b;
    b.version = g::kVersion;
    b.git_revision = g::kGitRevision;
    if (g::kGitDirty >= 0) b.git_dirty = g::kGitDirty == 1;
    b.build_type = g::kBuildType;
#if defined(__clang__)
    b.compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
    b.compiler = std::string("gcc ") + __VERSION__;
#else
    b.compiler = "unknown";
#endif
    b.mujoco = mj_versionString();  // the library loaded at run time, not the header's
    b.ipopt = IPOPT_VERSION;        // Ipopt 3.11 has no run-time query; Debian's header and library come together
    int major = 0, minor = 0, bugfix = 0;
    nlopt_version(&major, &minor, &bugfix);
    b.nlopt = std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
    return b;
  }();
  return info;
}

std::string version_text() {
  const BuildInfo& b = build_info();
  std::string dirty = " (source tree state unknown)";
  if (b.git_dirty) dirty = *b.git_dirty ? " (source tree with local changes)" : " (source tree clean)";
  return "sabench " + b.version + "\n" + "git revision " + b.git_revision + (b.git_revision == "unknown" ? "" : dirty) +
         "\n" + "build " + b.build_type + ", " + b.compiler + "\n" + "MuJoCo " + b.mujoco + "\n" + "Ipopt " + b.ipopt +
         "\n" + "NLopt " + b.nlopt;
}

}  // namespace sa

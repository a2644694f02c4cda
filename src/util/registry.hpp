#pragma once
// One registration mechanism for every plug point: arbiters, NLP backends, experiments and
// subcommands. A definition registers itself with a namespace-scope initialiser in its own file
//
//   const bool registered = Registry<ArbiterDef>::add({"direct", ...});
//
// so adding one is its file and nothing else. Definitions are kept sorted by name. A second
// definition of a name stops the program at start-up, before main, with a line naming it: two
// files claim one name (EXOTica's REGISTER_TASKMAP_TYPE refuses an existing name the same way).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace sa {

template <class Def>  // Def has a `const char* name`
class Registry {
 public:
  static bool add(const Def& d) {
    auto& defs = all_mutable();
    const auto at = std::lower_bound(defs.begin(), defs.end(), d, [](const Def& a, const Def& b) {
      return std::string_view(a.name) < std::string_view(b.name);
    });
    if (at != defs.end() && std::string_view(at->name) == d.name) {
      std::fprintf(stderr, "sabench: %s '%s' is registered twice (two definitions claim one name)\n", Def::kKind,
                   d.name);
      std::abort();
    }
    defs.insert(at, d);
    return true;
  }
  static const std::vector<Def>& all() { return all_mutable(); }
  // The definition named `name`, or null.
  static const Def* find(std::string_view name) {
    for (const Def& d : all())
      if (name == d.name) return &d;
    return nullptr;
  }
  static std::vector<std::string> names() {
    std::vector<std::string> out;
    out.reserve(all().size());
    for (const Def& d : all()) out.emplace_back(d.name);
    return out;
  }
  // "a, b, c": for messages listing what there is.
  static std::string list() {
    std::string s;
    for (const Def& d : all()) s += (s.empty() ? "" : ", ") + std::string(d.name);
    return s;
  }

 private:
  // Built on first use: registrations run during static initialisation, in any order.
  static std::vector<Def>& all_mutable() {
    static std::vector<Def> defs;
    return defs;
  }
};

}  // namespace sa

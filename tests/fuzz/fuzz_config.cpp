// libFuzzer harness for the config parser (util/config.cpp): a TOML file, then --set strings, then
// every kind of getter on a few keys, finish() and the effective configuration. Only InputError
// may come out; any other exception, a crash, undefined behaviour, or a getter returning a value
// outside the range it was asked for is a bug.
// Input: the TOML text, optionally followed by a line "%%" and one --set string per line.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "util/config.hpp"
#include "util/error.hpp"

namespace {

// Keys the getters try: short ones the fuzzer finds (see config.dict) and real ones.
const char* const kKeys[] = {"a", "b", "a.b", "a.b.c", "x.y", "run.repetitions", "task.psi", "task.omega", "ipopt"};

void check(bool ok) {
  if (!ok) std::abort();  // a getter broke its contract
}

void read_everything(sa::Config& c) {
  const sa::Range unit{0.0, 1.0};
  for (const char* key : kKeys) {
    try { check(c.get(key, 0.5, unit) >= 0 && c.get(key, 0.5, unit) <= 1); } catch (const sa::InputError&) {}
    try { const double v = c.get(key, 1.0, sa::kPositive); check(std::isfinite(v) && v > 0); } catch (const sa::InputError&) {}
    try { const int v = c.get(key, 3, sa::Range{-5, 5}); check(v >= -5 && v <= 5); } catch (const sa::InputError&) {}
    try { c.get(key, true); } catch (const sa::InputError&) {}
    try { c.get(key, "text"); } catch (const sa::InputError&) {}
    try { check(!c.get(key, std::string("p"), {"p", "q"}).empty()); } catch (const sa::InputError&) {}
    try {
      const auto v = c.get(key, std::vector<double>{1, 2, 3}, sa::kNonNegative, 3);
      check(v.size() == 3);
      for (double e : v) check(std::isfinite(e) && e >= 0);
    } catch (const sa::InputError&) {}
    try { c.section(key); } catch (const sa::InputError&) {}
    c.has(key);
    c.origin(key);
  }
  try { c.finish(); } catch (const sa::InputError&) {}
  c.used().dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::size_t split = in.find("\n%%\n");
  // Config::load reads a file (its messages name it); one per process, rewritten each input.
  static const std::string path = "/tmp/sabench-fuzz-config-" + std::to_string(getpid()) + ".toml";
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << in.substr(0, split);
  }
  sa::Config c;
  try {
    c = sa::Config::load(path);
  } catch (const sa::InputError&) {
    return 0;
  }
  if (split != std::string::npos) {
    std::size_t pos = split + 4;
    while (pos <= in.size()) {
      std::size_t end = in.find('\n', pos);
      if (end == std::string::npos) end = in.size();
      try {
        c.set(in.substr(pos, end - pos));
      } catch (const sa::InputError&) {
      }
      pos = end + 1;
    }
  }
  read_everything(c);
  return 0;
}

#include "harness/shard.hpp"

#include <cctype>

#include "util/error.hpp"

namespace sa {

namespace {

// A plain decimal integer of at most 6 digits (no sign, no spaces), or -1.
int parse_count(const std::string& s) {
  if (s.empty() || s.size() > 6) return -1;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
  return std::stoi(s);
}

}  // namespace

Shard shard_parse(const std::string& text) {
  const auto slash = text.find('/');
  const int i = slash == std::string::npos ? -1 : parse_count(text.substr(0, slash));
  const int n = slash == std::string::npos ? -1 : parse_count(text.substr(slash + 1));
  if (i < 1 || n < 1 || i > n)
    throw InputError("--shard '" + text +
                     "': expected I/N with integers 1 <= I <= N, e.g. --shard 1/4 for the first of 4 slices");
  return Shard{i, n};
}

}  // namespace sa

#pragma once
// --shard I/N: the I-th of N deterministic slices of a sweep's runs (I from 1). Runs are dealt
// round-robin by index (run k belongs to shard k mod N + 1), so every shard gets a similar mix of
// the varied parameters and the slices depend only on the sweep file, never on the machine.
#include <string>

namespace sa {

struct Shard {
  int index = 1;  // 1..count
  int count = 1;
  bool all() const { return count == 1; }
  bool has(int run_index) const { return run_index % count == index - 1; }
  std::string str() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// Parses "I/N" (1 <= I <= N, both plain decimal integers). Throws InputError otherwise.
Shard shard_parse(const std::string& text);

}  // namespace sa

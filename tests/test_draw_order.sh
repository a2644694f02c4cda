#!/usr/bin/env bash
# Random draws are named locals, never two arguments of one call: the order in which a call's
# arguments are evaluated is unspecified (gcc right to left, clang left to right), so
# Vec3(n01_(rng_), n01_(rng_), n01_(rng_)) gives a clang build other trials for the same seed
# (docs/reliability.md "Determinism"). Fails naming each line of src/, python/ or bench/ whose
# parentheses hold two calls on a generator (a name ending in rng or rng_).
# Usage: test_draw_order.sh SOURCE_DIR
set -u
cd "$1" || exit 2
if grep -rnE '\([^()]*\([^()]*\brng_?\)[^()]*,[^()]*\([^()]*\brng_?\)' src python bench --include='*.cpp' --include='*.hpp'; then
  echo "FAIL: two random draws in one call's arguments (above): draw them into named locals first" >&2
  exit 1
fi
echo "ok: no call takes two random draws as arguments"

#!/usr/bin/env bash
# The extension claim (docs/architecture.md "How to add a part"): an arbiter added from one file
# (hold_arbiter.cpp, linked into this test binary only) is a mode of every experiment, in the
# schema and the listings, spraying, grasping and a sweep, with nothing else changed; and its
# mechanism acts (its runs differ from direct control's).
# Usage: test_plugin.sh path/to/sabench_plugin
set -u
sabench=$1
# shellcheck source=tests/lib_cli.sh
source "$(dirname "$0")/../lib_cli.sh"

# The schema: its key, and the mode among the choices, in both experiments.
for e in spray grasp; do
  listing=$("$sabench" config "$e" 2>&1)
  grep -q "hold.share" <<<"$listing" && grep -q "hold" <<<"$(grep -A3 '^mode' <<<"$listing")$listing" &&
    ok "config $e lists hold.share" || fail "config $e: no hold.share: $listing"
done
"$sabench" spray --check --mode hold --set hold.share=2 >"$tmp/e" 2>&1
[ $? -eq 2 ] && grep -q "hold.share" "$tmp/e" && ok "hold.share's range is checked" || fail "hold.share=2: $(cat "$tmp/e")"

# Spraying and grasping with the new mode, against direct control.
spray=(--set render.enabled=false --set operator.points=30 --set operator.rows=1 --set run.approach_cycles=20 --quiet)
grasp=(--trials 1 --set render.enabled=false --set task.objects=1 --set run.time_limit=4 --set record.cycles=none --quiet)
for m in direct hold; do
  "$sabench" spray --mode "$m" "${spray[@]}" --out "$tmp/spray_$m" >/dev/null 2>"$tmp/e" || fail "spray --mode $m: $(cat "$tmp/e")"
  "$sabench" grasp --mode "$m" "${grasp[@]}" --out "$tmp/grasp_$m" >/dev/null 2>"$tmp/e" || fail "grasp --mode $m: $(cat "$tmp/e")"
done
for e in spray grasp; do
  mode=$(json_value "$tmp/${e}_hold/metrics.json" "d['mode']")
  a=$(json_value "$tmp/${e}_hold/metrics.json" "d['cycles_digest']")
  b=$(json_value "$tmp/${e}_direct/metrics.json" "d['cycles_digest']")
  [ "$mode" = hold ] && [ -n "$a" ] && [ "$a" != "$b" ] && ok "$e --mode hold runs, and differs from direct control" ||
    fail "$e --mode hold: mode '$mode', digest '$a' against direct's '$b'"
done

# A sweep over it: its runs exec this same binary.
cat >"$tmp/sw.toml" <<EOT
experiment = "spray"
description = "the test arbiter in a sweep"
[base]
"render.enabled" = false
"operator.points" = 30
"operator.rows" = 1
"run.approach_cycles" = 20
[grid]
mode = ["direct", "hold"]
"hold.share" = [0.25, 0.5]
EOT
if "$sabench" sweep "$tmp/sw.toml" --out "$tmp/sw" --jobs 2 >"$tmp/e" 2>&1; then
  rows=$(grep -c ",hold," "$tmp/sw/runs.csv")
  [ "$rows" -eq 2 ] && ok "a sweep runs the mode (2 hold runs in runs.csv)" || fail "sweep: $rows hold rows: $(cat "$tmp/sw/runs.csv")"
else
  fail "sweep: $(cat "$tmp/e")"
fi

finish test_plugin

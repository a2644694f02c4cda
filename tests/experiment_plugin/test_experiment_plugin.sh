#!/usr/bin/env bash
# The extension claim for experiments (docs/architecture.md "How to add a part"): an experiment
# added from one folder (reach_experiment.cpp, linked into this test binary only) is a subcommand
# with its own keys in the listings, goes through the check gate, runs and writes its files, is a
# sweep's experiment, and refuses a bad key (exit 2, nothing written); and the mode matters in it
# (input modulation's g_A acts on its e_{0:t}: its run differs from direct control's).
# Usage: test_experiment_plugin.sh path/to/sabench_experiment_plugin
set -u
sabench=$1
# shellcheck source=tests/lib_cli.sh
source "$(dirname "$0")/../lib_cli.sh"

# The listings: the subcommand, its keys (and the shared ones) in `config reach`, the JSON schema.
"$sabench" --help | grep -q "^ *reach " && ok "sabench --help lists reach" || fail "--help: no reach: $("$sabench" --help)"
listing=$("$sabench" config reach 2>&1)
for k in reach.cycles reach.step mode run.trials solver.backend modulation.beta; do
  grep -q "$k" <<<"$listing" || fail "config reach: no $k"
done
ok "config reach lists its keys and the shared ones"
n=$("$sabench" config --format json | /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin); print(sorted(d))')
[ "$n" = "['grasp', 'reach', 'spray']" ] && ok "config --format json has the three experiments" || fail "config json: $n"
"$sabench" config spray 2>&1 | grep -q "reach.cycles" && fail "config spray lists reach.cycles" || ok "spray's schema has no reach key"

# The check gate: a good config passes and writes nothing; bad keys exit 2 naming the key.
"$sabench" reach --check --set reach.cycles=5 --out "$tmp/checked" >"$tmp/e" 2>&1 && [ ! -e "$tmp/checked" ] &&
  ok "reach --check passes, writes nothing" || fail "reach --check: $? $(cat "$tmp/e")"
for bad in reach.cycles=0 reach.step=0.5 reach.cyclez=3; do
  "$sabench" reach --set "$bad" --out "$tmp/bad" >"$tmp/e" 2>&1
  rc=$?
  [ $rc -eq 2 ] && grep -q "${bad%%=*}" "$tmp/e" && [ ! -e "$tmp/bad" ] && ok "--set $bad: exit 2 naming the key" ||
    fail "--set $bad: exit $rc: $(cat "$tmp/e")"
done
"$sabench" reach --check --set task.objects=2 >"$tmp/e" 2>&1
[ $? -eq 2 ] && grep -q "grasp" "$tmp/e" && ok "a grasping key is named as another experiment's" || fail "task.objects: $(cat "$tmp/e")"
"$sabench" reach --mode constraint --out "$tmp/bad" >"$tmp/e" 2>&1
[ $? -eq 2 ] && grep -q "constraint" "$tmp/e" && [ ! -e "$tmp/bad" ] &&
  ok "a mode the task cannot serve (constraint: no rows of e_{0:t}) exits 2 before anything is written" ||
  fail "--mode constraint: $(cat "$tmp/e")"

# Runs: its files and metrics, the recorded method, and the mode matters.
for m in direct modulation; do
  "$sabench" reach --mode "$m" --set reach.cycles=12 --out "$tmp/$m" >"$tmp/e" 2>&1 || fail "reach --mode $m: $(cat "$tmp/e")"
done
if [ -s "$tmp/direct/metrics.json" ] && [ -s "$tmp/direct/cycles.csv" ]; then
  rows=$(($(wc -l <"$tmp/direct/cycles.csv") - 1))
  exp=$(json_value "$tmp/direct/metrics.json" "d['experiment'], d['method'], d['cycles'], d['config']['reach']['cycles']")
  [ "$rows" -eq 12 ] && [ "$exp" = "('reach', 'direct', 12, 12)" ] && ok "a run writes metrics.json and 12 cycles" ||
    fail "run: $rows rows, $exp"
  # h_t went 12 x 2 mm; the flange follows it (a few cycles behind: the velocity bounds and MotionSmooth).
  err=$(json_value "$tmp/direct/metrics.json" "d['travel_mm'] > 12 and d['error_final_mm'] < 12")
  [ "$err" = True ] && ok "direct control follows h_t (moved over 12 of 24 mm, under 12 mm behind)" ||
    fail "travel, final error: $(json_value "$tmp/direct/metrics.json" "d['travel_mm'], d['error_final_mm']")"
  a=$(json_value "$tmp/modulation/metrics.json" "d['method'], d['activity']['acted_cycles_fraction'] > 0, d['cycles_digest']")
  b=$(json_value "$tmp/direct/metrics.json" "d['cycles_digest']")
  [[ "$a" == "('modulation (constant beta)', True, '"* ]] && [[ "$a" != *"$b"* ]] &&
    ok "modulation's g_A acts on the task's e_{0:t}; its run differs from direct control's" || fail "modulation: $a vs $b"
else
  fail "no metrics.json or cycles.csv: $(ls "$tmp/direct" 2>&1)"
fi

# A sweep over it (its runs exec this same binary), and --quick.
cat >"$tmp/sw.toml" <<EOT
experiment = "reach"
description = "the test experiment in a sweep"
[base]
"reach.cycles" = 6
[grid]
mode = ["direct", "modulation"]
"reach.step" = [0.001, 0.002]
[quick]
base = { "reach.cycles" = 3 }
EOT
if "$sabench" sweep "$tmp/sw.toml" --out "$tmp/sw" --jobs 2 --quiet >"$tmp/e" 2>&1; then
  got=$(/usr/bin/python3 -c '
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/runs.csv")))
s = json.load(open(sys.argv[1] + "/summary.json"))
print(len(rows), sorted({r["method"] for r in rows}), sorted({g["method"] for g in s["groups"]}), s["experiment"])' "$tmp/sw")
  [ "$got" = "4 ['direct', 'modulation (constant beta)'] ['direct', 'modulation (constant beta)'] reach" ] &&
    ok "a sweep runs it: 4 runs, the method in runs.csv and summary.json" || fail "sweep: $got"
else
  fail "sweep: $(cat "$tmp/e")"
fi
if "$sabench" sweep "$tmp/sw.toml" --quick --out "$tmp/swq" --jobs 2 --quiet >"$tmp/e" 2>&1; then
  c=$(json_value "$tmp/swq/runs/0000/metrics.json" "d['cycles']")
  [ "$c" = 3 ] && ok "sweep --quick takes the [quick] table" || fail "--quick: $c cycles"
else
  fail "sweep --quick: $(cat "$tmp/e")"
fi
sed -i 's/"reach.step" = \[0.001, 0.002\]/"reach.stepp" = [0.001]/' "$tmp/sw.toml"
"$sabench" sweep "$tmp/sw.toml" --out "$tmp/swbad" >"$tmp/e" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "reach.stepp" "$tmp/e" && [ ! -e "$tmp/swbad/runs.csv" ] && ok "a sweep with a bad key exits 2 naming it" ||
  fail "bad sweep key: exit $rc: $(cat "$tmp/e")"

finish test_experiment_plugin

#!/usr/bin/env bash
# Sweeps through the real binary (issue 6, and the sweep parts of issue 8): the files a sweep
# writes, resume without redoing finished runs, a changed sweep file refused, --jobs 1 and 2 and
# shards 1/2 + 2/2 merged giving the same results as one unsharded run, SIGINT/SIGTERM (prompt
# exit, finished runs kept, the run in progress discarded, a resume hint), SIGKILL and rerun, and
# bad sweep files and --shard strings. Runs are tiny spraying jobs (20 + 20 cycles).
# Usage: test_sweep_cli.sh path/to/sabench
set -u
sabench=$1
# shellcheck source=tests/lib_cli.sh
source "$(dirname "$0")/lib_cli.sh"
compare="/usr/bin/python3 $here/sweep_compare.py"

# A sweep of 4 tiny runs: 2 modes x 2 seeds, with operator noise so the seeds differ.
tiny() {  # tiny FILE [POINTS]
  cat >"$1" <<EOT
experiment = "spray"
description = "test sweep"
repetitions = 2
[base]
"render.enabled" = false
"operator.points" = ${2:-20}
"operator.rows" = 1
"operator.noise" = 0.002
"run.approach_cycles" = 20
[grid]
mode = ["direct", "modulation"]
EOT
}
tiny "$tmp/tiny.toml"

# --- files and resume ---
"$sabench" sweep "$tmp/tiny.toml" --jobs 2 --out "$tmp/a" >"$tmp/a.out" 2>&1 || fail "sweep exit $?: $(cat "$tmp/a.out")"
for f in sweep.json runs.csv runs_timing.csv summary.json summary_timing.json runs/0000/metrics.json runs/0003/cycles.csv runs/0003/coverage.png runs/0003.json logs/0003.log; do
  [ -e "$tmp/a/$f" ] || fail "missing $f"
done
[ "$(wc -l <"$tmp/a/runs.csv")" -eq 5 ] || fail "runs.csv has $(wc -l <"$tmp/a/runs.csv") lines, want 5"
grep -q '"git_revision"' "$tmp/a/summary_timing.json" && grep -q '"mujoco":"2.2.2"' "$tmp/a/summary_timing.json" ||
  fail "summary_timing.json lacks the machine context"
grep -q '"context"' "$tmp/a/runs/0000.json" || fail "the run record lacks where it ran"
# Timings in their own files: runs.csv holds what the runs computed only.
! head -1 "$tmp/a/runs.csv" | grep -qE '_wall|_cpu|variance|wall_s' || fail "runs.csv has clock columns: $(head -1 "$tmp/a/runs.csv")"
head -1 "$tmp/a/runs.csv" | grep -q '^run,status,mode,seed,.*coverage.coverage' || fail "runs.csv header: $(head -1 "$tmp/a/runs.csv")"
[ -z "$(find "$tmp/a" -name '.*' ! -name .sabench-run)" ] || fail "temporary files left: $(find "$tmp/a" -name '.*' ! -name .sabench-run)"
# One line a metric (summaries are the bulk of a reference): as many lines with a mean as metrics.
/usr/bin/python3 -c '
import json, sys
p = sys.argv[1]
n = sum(len(g["metrics"]) for g in json.load(open(p))["groups"])
lines = sum("\"mean\":" in l for l in open(p))
sys.exit(0 if n > 20 and lines == n else "%s: %d metrics on %d lines" % (p, n, lines))' "$tmp/a/summary.json" || fail "summary.json is not one line a metric"
ok "sweep of 4 runs with --jobs 2 writes runs/, runs.csv, summary.json (one line a metric)"

before=$(stat -c %Y "$tmp/a/runs/0000/metrics.json")
out=$("$sabench" sweep "$tmp/tiny.toml" --out "$tmp/a" 2>&1)
grep -q "4 already finished, 0 run" <<<"$out" || fail "rerun: $out"
rm "$tmp/a/runs/0002.json"  # as if cut off after the run's directory, before its record
out=$("$sabench" sweep "$tmp/tiny.toml" --out "$tmp/a" 2>&1)
grep -q "3 already finished, 1 run" <<<"$out" || fail "resume: $out"
[ "$(stat -c %Y "$tmp/a/runs/0000/metrics.json")" = "$before" ] || fail "a finished run was redone"
ok "rerun skips finished runs and completes the rest"

# --- scripts/make-figures on real sweep outputs (the tiny sweep standing in for fig6 and fig7) ---
mkdir -p "$tmp/fig"
cp -r "$tmp/a" "$tmp/fig/fig6"
cp -r "$tmp/a" "$tmp/fig/fig7"
/usr/bin/python3 "$here/../scripts/make-figures" "$tmp/fig" >"$tmp/fig.out" 2>&1 || fail "make-figures: $(cat "$tmp/fig.out")"
for f in figures/fig6.png figures/fig7a.png figures/fig7b.png REPORT.md; do [ -s "$tmp/fig/$f" ] || fail "make-figures wrote no $f"; done
grep -q "claims hold in this run" "$tmp/fig/REPORT.md" || fail "REPORT.md has no verdict line"
ok "make-figures writes fig6.png, fig7a.png, fig7b.png and REPORT.md from sweep outputs"
# A committed reference (REFERENCE marker: tables only) is rebuilt in place (its figures/ and
# REPORT.md, nothing else touched: test_make_figures.sh checks the numbers); another run's output
# is never written into it, nor an OUT inside it (refused, the reference untouched).
mkdir -p "$tmp/committed/fig6" && cp "$tmp/a/runs.csv" "$tmp/committed/fig6/" && echo 'The committed reference of `scripts/run` (a test)' >"$tmp/committed/REFERENCE"
before=$(ls -R "$tmp/committed")
for args in "$tmp/fig $tmp/committed" "$tmp/committed $tmp/committed/sub"; do
  # shellcheck disable=SC2086
  if /usr/bin/python3 "$here/../scripts/make-figures" $args >"$tmp/committed.out" 2>&1; then fail "make-figures wrote into a reference"; fi
  grep -q "inside the committed reference" "$tmp/committed.out" || fail "make-figures into a reference: $(cat "$tmp/committed.out")"
done
[ "$(ls -R "$tmp/committed")" = "$before" ] || fail "make-figures changed a reference it refused"
/usr/bin/python3 "$here/../scripts/make-figures" "$tmp/committed" >"$tmp/committed.out" 2>&1 || fail "make-figures on a reference: $(cat "$tmp/committed.out")"
[ -s "$tmp/committed/REPORT.md" ] && [ -s "$tmp/committed/fig6/runs.csv" ] || fail "make-figures did not rebuild the reference's REPORT.md in place"
ok "make-figures rebuilds the committed reference in place, and writes nothing else into it"

# --- a changed sweep file is refused; --fresh starts over ---
sed 's/"operator.points" = 20/"operator.points" = 21/' "$tmp/tiny.toml" >"$tmp/changed.toml"
cp "$tmp/changed.toml" "$tmp/tiny2.toml"
out=$("$sabench" sweep "$tmp/changed.toml" --out "$tmp/a" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "holds the results of a different sweep" <<<"$out" || fail "changed sweep file: exit $rc: $out"
[ "$(wc -l <"$tmp/a/runs.csv")" -eq 5 ] || fail "the refused sweep touched runs.csv"
ok "a changed sweep file is refused (exit 2), the old results untouched"
cp -r "$tmp/a" "$tmp/f"
"$sabench" sweep "$tmp/changed.toml" --fresh --jobs 2 --out "$tmp/f" >/dev/null 2>&1 || fail "--fresh exit $?"
grep -q '"operator.points=21"\|operator.points=21' "$tmp/f/runs/0000.json" || fail "--fresh did not rerun with the new sweep file"
ok "--fresh discards the old results and runs the new sweep"

# --- --jobs 1 gives the same results as --jobs 2; shards 1/2 + 2/2 merged equal the whole ---
"$sabench" sweep "$tmp/tiny.toml" --jobs 1 --out "$tmp/j1" >/dev/null 2>&1 || fail "jobs 1 exit $?"
$compare "$tmp/a" "$tmp/j1" >"$tmp/cmp" 2>&1 || fail "--jobs 1 vs 2: $(cat "$tmp/cmp")"
ok "--jobs 1 and --jobs 2: equal runs.csv and cycles.csv (timing columns aside)"
"$sabench" sweep "$tmp/tiny.toml" --shard 1/2 --out "$tmp/s1" >/dev/null 2>&1 || fail "shard 1/2 exit $?"
"$sabench" sweep "$tmp/tiny.toml" --shard 2/2 --out "$tmp/s2" >/dev/null 2>&1 || fail "shard 2/2 exit $?"
[ "$(ls -d "$tmp"/s1/runs/*/ | wc -l)" -eq 2 ] || fail "shard 1/2 ran $(ls -d "$tmp"/s1/runs/*/ | wc -l) runs, want 2"
out=$("$sabench" merge "$tmp/s1" --out "$tmp/half" 2>&1); rc=$?
[ $rc -eq 1 ] && grep -q "2 runs are finished in no input (0001, 0003)" <<<"$out" || fail "incomplete merge: exit $rc: $out"
"$sabench" merge "$tmp/s1" "$tmp/s2" --out "$tmp/m" >/dev/null 2>&1 || fail "merge exit $?"
$compare "$tmp/a" "$tmp/m" >"$tmp/cmp" 2>&1 || fail "shards merged vs whole: $(cat "$tmp/cmp")"
ok "shards 1/2 and 2/2 merged equal the unsharded sweep; one shard alone is reported incomplete"
# The command an incomplete merge prints completes it, for the sweep's --quick form too (it left
# --quick out, and the sweep refused the merged directory as another sweep's).
hint() { sed -n 's/.*complete them with: sabench //p' <<<"$1"; }
eval "\"\$sabench\" $(hint "$out") --quiet" >/dev/null 2>&1 || fail "the merge's hint '$(hint "$out")' failed"
$compare "$tmp/a" "$tmp/half" >"$tmp/cmp" 2>&1 || fail "the merge completed by its hint vs whole: $(cat "$tmp/cmp")"
"$sabench" sweep "$tmp/tiny.toml" --quick --shard 1/2 --out "$tmp/q1" >/dev/null 2>&1 || fail "quick shard 1/2 exit $?"
out=$("$sabench" merge "$tmp/q1" --out "$tmp/qhalf" 2>&1)
[[ "$(hint "$out")" == *" --quick --out "* ]] || fail "the merge's hint for a --quick sweep: $out"
eval "\"\$sabench\" $(hint "$out") --quiet" >/dev/null 2>&1 || fail "the merge's hint '$(hint "$out")' failed"
ok "the command an incomplete merge prints completes it (its --quick form too)"
"$sabench" sweep "$tmp/tiny2.toml" --shard 1/2 --out "$tmp/other" >/dev/null 2>&1
out=$("$sabench" merge "$tmp/s1" "$tmp/other" --out "$tmp/mixed" 2>&1); rc=$?
[ $rc -eq 2 ] && grep -q "comes from a different sweep" <<<"$out" || fail "merging two sweeps: exit $rc: $out"
ok "shards of different sweeps are not merged (exit 2)"

# --- signals: longer runs (120 points), stopped once the first run finished ---
tiny "$tmp/long.toml" 120
"$sabench" sweep "$tmp/long.toml" --jobs 1 --out "$tmp/ref" >/dev/null 2>&1 || fail "uninterrupted long sweep exit $?"
wait_first() {  # wait_first DIR: until one run is finished (at most 60 s)
  for _ in $(seq 600); do
    [ -n "$(ls "$1"/runs/*.json 2>/dev/null)" ] && return 0
    sleep 0.1
  done
  return 1
}
for sig in INT TERM; do
  # A script's background job starts with SIGINT ignored, which the sweep keeps (as under nohup):
  # at its default, as a terminal's Ctrl-C finds it.
  env --default-signal="$sig" "$sabench" sweep "$tmp/long.toml" --jobs 1 --out "$tmp/sig$sig" >"$tmp/sig.out" 2>"$tmp/sig.err" &
  pid=$!
  wait_first "$tmp/sig$sig" || fail "SIG$sig: no run finished"
  t0=$(date +%s%N)
  kill -$sig $pid
  wait $pid; rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
  want=$([ $sig = INT ] && echo 130 || echo 143)
  [ $rc -eq $want ] || fail "SIG$sig: exit $rc, want $want"
  [ $ms -lt 3000 ] || fail "SIG$sig: took $ms ms to exit"
  grep -q "interrupted by SIG$sig: .* discarded. Resume with: sabench sweep $tmp/long.toml --out $tmp/sig$sig" "$tmp/sig.err" \
    || fail "SIG$sig message: $(cat "$tmp/sig.err")"
  [ -z "$(find "$tmp/sig$sig/runs" -name '.*' ! -name .sabench-run)" ] || fail "SIG$sig: partial directories left: $(find "$tmp/sig$sig/runs" -name '.*' ! -name .sabench-run)"
  kept=$(ls "$tmp/sig$sig"/runs/*.json | wc -l)
  [ "$kept" -ge 1 ] && [ "$kept" -lt 4 ] || fail "SIG$sig: $kept finished runs kept"
  out=$("$sabench" sweep "$tmp/long.toml" --out "$tmp/sig$sig" 2>&1)
  grep -q "$kept already finished, $((4 - kept)) run" <<<"$out" || fail "SIG$sig resume: $out"
  $compare "$tmp/ref" "$tmp/sig$sig" >"$tmp/cmp" 2>&1 || fail "SIG$sig resumed vs uninterrupted: $(cat "$tmp/cmp")"
  ok "SIG$sig: exit $rc in $ms ms, $kept runs kept, run in progress discarded, resumed to equal results"
done
"$sabench" sweep "$tmp/long.toml" --jobs 2 --out "$tmp/kill" >/dev/null 2>&1 &
pid=$!
wait_first "$tmp/kill" || fail "SIGKILL: no run finished"
kill -KILL $pid
wait $pid 2>/dev/null
sleep 0.5  # the children get SIGTERM from PR_SET_PDEATHSIG
"$sabench" sweep "$tmp/long.toml" --out "$tmp/kill" >"$tmp/kill.out" 2>&1 || fail "rerun after SIGKILL: $(cat "$tmp/kill.out")"
grep -q "already finished" "$tmp/kill.out" || fail "rerun after SIGKILL: $(cat "$tmp/kill.out")"
$compare "$tmp/ref" "$tmp/kill" >"$tmp/cmp" 2>&1 || fail "SIGKILL + rerun vs uninterrupted: $(cat "$tmp/cmp")"
[ -z "$(find "$tmp/kill/runs" -name '.*' ! -name .sabench-run)" ] || fail "SIGKILL: leftovers after rerun: $(find "$tmp/kill/runs" -name '.*' ! -name .sabench-run)"
ok "SIGKILL halfway, rerun: completes, equal to an uninterrupted sweep"

# --- bad input: exit 2, one line naming the culprit, nothing written ---
expect() {  # expect PATTERN -- command...
  local pattern=$1
  shift 2
  local out rc
  out=$("$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 2 ] || ! grep -qF -- "$pattern" <<<"$out" || [ "$(wc -l <<<"$out")" -ne 1 ]; then
    fail "$* -> exit $rc, stderr: $out (want exit 2 and one line containing: $pattern)"
  else
    ok "$pattern"
  fi
}
printf 'experiment = "spray"\nrepetitons = 2\n' >"$tmp/typo.toml"
printf 'experiment = "spray"\n[grid]\nmode = []\n' >"$tmp/empty.toml"
printf 'experiment = "spray"\nrepetitions = 0\n' >"$tmp/zero.toml"
printf 'experiment = "spray"\n[base]\n"operator.pionts" = 5\n"render.enabled" = false\n' >"$tmp/badkey.toml"
expect "$tmp/typo.toml:2: key 'repetitons': unknown key" -- "$sabench" sweep "$tmp/typo.toml" --out "$tmp/x1"
expect "$tmp/empty.toml:3: key 'grid.mode': the list is empty" -- "$sabench" sweep "$tmp/empty.toml" --out "$tmp/x2"
expect "$tmp/zero.toml:2: key 'repetitions': value 0 is out of range" -- "$sabench" sweep "$tmp/zero.toml" --out "$tmp/x3"
expect "--shard '3/2': expected I/N" -- "$sabench" sweep "$tmp/tiny.toml" --shard 3/2 --out "$tmp/x4"
expect "--shard '1-2': expected I/N" -- "$sabench" sweep "$tmp/tiny.toml" --shard 1-2 --out "$tmp/x5"
expect "sweep file '$tmp/none.toml': no such file" -- "$sabench" sweep "$tmp/none.toml" --out "$tmp/x6"
expect "unknown key 'operator.pionts'" -- "$sabench" sweep "$tmp/badkey.toml" --out "$tmp/x7"
# x7: the sweep made the directory, its run refused the config key: the directory goes again.
for d in x1 x2 x3 x4 x5 x6 x7; do [ ! -e "$tmp/$d" ] || fail "$d was written"; done

# --- the committed reference: compare --update writes one, nothing runs into it
mkdir -p "$tmp/root" && cp -r "$tmp/a" "$tmp/root/tiny"
"$sabench" compare "$tmp/root" "$tmp/the_ref" --update >/dev/null || fail "compare --update exit $?"
[ -f "$tmp/the_ref/REFERENCE" ] && [ -f "$tmp/the_ref/tiny/runs.csv" ] && [ ! -e "$tmp/the_ref/tiny/runs" ] ||
  fail "the reference's files: $(ls -R "$tmp/the_ref")"
"$sabench" compare "$tmp/root" "$tmp/the_ref" >"$tmp/cmp.out" 2>&1 || fail "a run against its own reference differs: $(cat "$tmp/cmp.out")"
# What a run does not make (baseline/, microbench/) survives the next --update.
mkdir -p "$tmp/the_ref/microbench" && echo '{}' >"$tmp/the_ref/microbench/bench.json"
"$sabench" compare "$tmp/root" "$tmp/the_ref" --update >/dev/null || fail "a second compare --update exit $?"
[ -f "$tmp/the_ref/microbench/bench.json" ] || fail "compare --update removed the reference's microbench/"
"$sabench" compare "$tmp/root" "$tmp/a" --update >"$tmp/cmp.out" 2>&1
[ $? -eq 2 ] && [ -d "$tmp/a/runs" ] || fail "compare --update over a sweep directory: $(cat "$tmp/cmp.out")"
"$sabench" reproduce --quick --out "$tmp/the_ref" >"$tmp/rp.out" 2>&1
[ $? -eq 2 ] && grep -q "is inside the committed reference" "$tmp/rp.out" || fail "reproduce into a reference: $(cat "$tmp/rp.out")"
"$sabench" sweep "$tmp/tiny.toml" --out "$tmp/the_ref/tiny" >"$tmp/rp.out" 2>&1
[ $? -eq 2 ] && grep -q "committed reference" "$tmp/rp.out" || fail "a sweep into a reference: $(cat "$tmp/rp.out")"
echo "ok: compare --update writes a reference; a run equals it; reproduce and sweep refuse to run into it"

finish test_sweep_cli

#!/usr/bin/env bash
# scripts/make-figures rebuilds the figures from a sweep's tables alone (issue 24): a small Fig. 7
# sweep, its figures and REPORT.md made from its runs' files (which writes figure_data.json); then
# a reference-shaped copy holding only the tables, figure_data.json and the REFERENCE marker is
# rebuilt in place: fig7a-c.png are there and its Fig. 7 section is the run's, number for number, as
# is the History sizes table of a run with more rows of timing than the reference keeps; the
# report opens with its findings and contents. Usage: test_make_figures.sh path/to/sabench
set -u
sabench=$1
# shellcheck source=tests/lib_cli.sh
source "$(dirname "$0")/lib_cli.sh"
cat >"$tmp/fig7.toml" <<'TOML'
experiment = "spray"
[base]
"run.trials" = 2
"render.enabled" = false
"operator.points" = 80
"operator.rows" = 2
"solver.backend" = "slsqp"
[[cases]]
mode = "modulation"
"modulation.eval" = "direct"
[[cases]]
mode = "constraint"
"task.avoid_screening" = "full"
TOML
"$sabench" sweep "$tmp/fig7.toml" --jobs 1 --quiet --out "$tmp/run/fig7" >/dev/null 2>&1 || fail "the sweep failed"
# A history-sized run: more rows of timing than figure_data.json keeps (HISTORY_ROWS), so the
# reference's History sizes table must come from the medians kept over every row.
cat >"$tmp/history.toml" <<'TOML'
experiment = "spray"
[base]
"render.enabled" = false
"operator.points" = 800
"operator.rows" = 3
"solver.backend" = "slsqp"
[[cases]]
mode = "modulation"
"modulation.eval" = "direct"
TOML
"$sabench" sweep "$tmp/history.toml" --jobs 1 --quiet --out "$tmp/run/history" >/dev/null 2>&1 || fail "the history sweep failed"
/usr/bin/python3 "$here/../scripts/make-figures" "$tmp/run" >/dev/null || fail "make-figures on the run failed"
[ -s "$tmp/run/fig7/figure_data.json" ] || fail "make-figures wrote no figure_data.json"
for sweep in fig7 history; do
  mkdir -p "$tmp/ref/$sweep"
  for f in sweep.json runs.csv runs_timing.csv summary_timing.json figure_data.json; do
    cp "$tmp/run/$sweep/$f" "$tmp/ref/$sweep/" || fail "no $f in the $sweep sweep"
  done
done
cp "$here/../results/REFERENCE" "$tmp/ref/"
/usr/bin/python3 "$here/../scripts/make-figures" "$tmp/ref" >/dev/null || fail "make-figures on the summaries failed"
for f in fig7a fig7b fig7c; do
  [ -s "$tmp/ref/figures/$f.png" ] && echo "ok: $f.png from the tables" || fail "no $f.png from the tables"
done
section() { sed -n '/^## Fig. 7/,/^## [^F]/p' "$1"; }
[ -n "$(section "$tmp/run/REPORT.md")" ] || fail "the run's REPORT.md has no Fig. 7 section"
if diff <(section "$tmp/run/REPORT.md") <(section "$tmp/ref/REPORT.md") >"$tmp/diff"; then
  echo "ok: the Fig. 7 section from the tables is the run's"
else
  fail "the Fig. 7 section from the tables differs: $(head -5 "$tmp/diff")"
fi
kept=$(sed -n 's/^HISTORY_ROWS = \([0-9]*\).*/\1/p' "$here/../scripts/figures_spray.py")
read -r full rows < <(/usr/bin/python3 -c '
import csv, json, sys
full = len({r["n_points"] for r in csv.DictReader(open(sys.argv[1] + "/runs/0000/timing.csv"))})
print(full, len(json.load(open(sys.argv[1] + "/figure_data.json"))["runs"]["0000"]["timing_by_points"]))' "$tmp/run/history")
[ "${full:-0}" -gt "${kept:-0}" ] && [ "${rows:-0}" -le $((kept + 1)) ] &&
  echo "ok: the history run has $full rows of timing, figure_data.json keeps $rows" ||
  fail "the history run has ${full:-?} rows of timing and figure_data.json keeps ${rows:-?} (HISTORY_ROWS $kept): no thinning tested"
history() { sed -n '/^### History sizes/,/^$/p' "$1"; }
[ -n "$(history "$tmp/run/REPORT.md")" ] || fail "the run's REPORT.md has no History sizes table"
if diff <(history "$tmp/run/REPORT.md") <(history "$tmp/ref/REPORT.md") >"$tmp/diff"; then
  echo "ok: the History sizes table from the tables is the run's"
else
  fail "the History sizes table from the tables differs: $(head -5 "$tmp/diff")"
fi
grep -q '^## Findings' "$tmp/ref/REPORT.md" && grep -q '^\*\*\[Fig. 7: ' "$tmp/ref/REPORT.md" && grep -q '^## Contents' "$tmp/ref/REPORT.md" &&
  echo "ok: findings and contents" || fail "REPORT.md opens without findings or contents"
out=$(/usr/bin/python3 "$here/../scripts/make-figures" "$tmp/ref" "$tmp/ref/elsewhere" 2>&1) &&
  fail "an OUT inside the reference was accepted" || grep -q "inside the committed reference" <<<"$out" && echo "ok: no other OUT inside the reference"
finish test_make_figures

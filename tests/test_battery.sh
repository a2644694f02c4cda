#!/usr/bin/env bash
# The reliability battery of issue 16 through the real binary, one section per class: data loss
# (sabench never deletes, replaces or moves what it did not write), crashes, joystick devices,
# resource runaway, misleading success, nothing run or written on exit 2 (--check and the sweep's
# check pass), signals, exit codes and messages. Each case checks the exit code, the one error
# line's fragments, and that nothing outside the run's own output changed: the names, types,
# modes and contents of everything in the watched directory before and after.
# Usage: test_battery.sh path/to/sabench
set -u
sabench=$1
# shellcheck source=tests/lib_cli.sh
source "$(dirname "$0")/lib_cli.sh"

# snap DIR [EXCLUDED]: names, types, modes and contents of everything under DIR but EXCLUDED (a
# path relative to DIR).
snap() {
  local prune=()
  [ -n "${2:-}" ] && prune=(-path "./$2" -prune -o)
  (cd "$1" && find . -mindepth 1 "${prune[@]}" -printf '%y %m %p\n' | LC_ALL=C sort &&
    find . -mindepth 1 "${prune[@]}" -type f -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum)
}

# holds CODE WATCH EXCLUDED FRAGMENT... -- command...: the exit code; unless 0, one error line with
# every fragment; WATCH unchanged but EXCLUDED ("" for nothing).
holds() {
  local code=$1 watch=$2 ex=$3 frags=() before after err rc line missing
  shift 3
  while [ "$1" != "--" ]; do frags+=("$1"); shift; done
  shift
  cases=$((cases + 1))
  before=$(snap "$watch" "$ex")
  err=$("$@" 2>&1 >"$tmp/stdout")
  rc=$?
  after=$(snap "$watch" "$ex")
  line=$(error_line "$err")
  if [ "$rc" -ne "$code" ]; then
    fail "exit $rc, want $code: $*"$'\n'"  stderr: $err"
  elif [ "$code" -ne 0 ] && [ "$(grep -c . <<<"$line")" -ne 1 ]; then
    fail "want one error line: $*"$'\n'"  stderr: $err"
  elif ! missing=$(has_fragments "$line" "${frags[@]}"); then
    fail "error lacks '$missing': $*"$'\n'"  stderr: $err"
  elif [ "$before" != "$after" ]; then
    fail "$watch changed: $*"$'\n'"$(diff <(echo "$before") <(echo "$after") | head -n 10)"
  else
    echo "ok: [$code] ${frags[0]:-$*}"
  fi
}

# A user's directory: a thesis, a config, a copy of the scenes, an earlier sabench result.
w="$tmp/w"
mkdir -p "$w/d" "$w/scenes" "$w/empty"
echo 'the thesis' >"$w/d/thesis.tex"
printf '[run]\ntrials = 1\n' >"$w/d/cfg.toml"
cp "$scenes"/*.xml "$w/scenes/"
"${spray[@]}" --out "$w/res" >/dev/null 2>&1 || fail "the short job failed"
: >"$w/a_file"
printf 'experiment = "spray"\n[base]\n"render.enabled" = false\n"operator.points" = 20\n"operator.rows" = 1\n"run.approach_cycles" = 5\n[grid]\nmode = ["direct", "modulation"]\n' >"$tmp/tiny.toml"
tiny="$tmp/tiny.toml"

echo "--- 1. data loss: --out never replaces what sabench did not write"
holds 2 "$w" "" "--out '$w/d' is not empty and is not a sabench result" "thesis.tex" -- "${spray[@]}" --out "$w/d"
holds 2 "$w" "" "--out '$w/d' is not empty" -- "${spray[@]}" --config "$w/d/cfg.toml" --out "$w/d"
holds 2 "$w" "" "is not empty and is not a sabench result" -- "$sabench" grasp --out "$w/d"
holds 2 "$w" "" "--out '$w' is not empty" -- "${spray[@]}" --out "$w"
(cd "$w" && holds 2 "$w" "" "--out '.' is not empty" -- "${spray[@]}" --out .) || failures=$((failures + 1))
cases=$((cases + 1))
holds 2 "$w" "" "--out '$w/scenes' is not empty and is not a sabench result" -- "${spray[@]}" --out "$w/scenes"
cp -r "$w/res" "$w/res_notes" && echo 'mine' >"$w/res_notes/notes.txt"
holds 2 "$w" "" "--out '$w/res_notes' is not empty and is not a sabench result (it holds 'notes.txt')" -- "${spray[@]}" --out "$w/res_notes"
holds 0 "$w" res -- "${spray[@]}" --out "$w/res"
[ -f "$w/res/.sabench-run" ] && [ -f "$w/res/metrics.json" ] || fail "the replaced result has no manifest or metrics"
mkdir "$w/legacy" && echo '{"experiment": "spray"}' >"$w/legacy/metrics.json" && : >"$w/legacy/cycles.csv"
holds 0 "$w" legacy -- "${spray[@]}" --out "$w/legacy"
mkdir "$w/legacy2" && echo '{"experiment": "spray"}' >"$w/legacy2/metrics.json" && : >"$w/legacy2/chapter.tex"
holds 2 "$w" "" "(it holds 'chapter.tex')" -- "${spray[@]}" --out "$w/legacy2"
holds 0 "$w" empty -- "${spray[@]}" --out "$w/empty"
ln -s "$w/res" "$w/link"
holds 2 "$w" "" "--out '$w/link' exists and is a symbolic link" -- "${spray[@]}" --out "$w/link"
holds 2 "$w" "" "--out '$w/a_file' exists and is a regular file" -- "${spray[@]}" --out "$w/a_file"
holds 2 "$w" "" "--out '$w/a_file' exists and is a regular file" -- "$sabench" grasp --out "$w/a_file"
holds 2 "$w" "" "--out '$w/a_file' exists and is a regular file" -- "$sabench" sweep "$tiny" --out "$w/a_file"
"$sabench" sweep "$tiny" --out "$tmp/sw" >/dev/null 2>&1 || fail "the tiny sweep failed"
holds 2 "$w" "" "--out '$w/a_file' exists and is a regular file" -- "$sabench" merge "$tmp/sw" --out "$w/a_file"
holds 2 "$w" "" "'$w/a_file' is a regular file, not a directory" -- "${spray[@]}" --out "$w/a_file/sub"
holds 2 "$w" "" "--out '$w/d' is not empty and is not a sabench sweep directory" "thesis.tex" -- "$sabench" sweep "$tiny" --out "$w/d"
mkdir -p "$w/proj/runs" "$w/proj/logs" && echo 'data' >"$w/proj/runs/measurements.txt"
holds 2 "$w" "" "is not a sabench sweep directory" "runs/measurements.txt" -- "$sabench" sweep "$tiny" --fresh --out "$w/proj"
holds 2 "$w" "" "merge: --out '$w/d' is not empty and is not a sweep directory" -- "$sabench" merge "$tmp/sw" --out "$w/d"
holds 2 "$w" "" "--out '$w' is not empty and holds no reproduce.json" -- "$sabench" reproduce --quick --out "$w"
holds 2 "$w" "" "--out '$w/d/..': give the directory by its name, not by '..'" -- "${spray[@]}" --out "$w/d/.."
holds 2 "$w" "" "--out '$w/d/thesis.tex': expected a file name ending in .png" -- \
  "$sabench" render --scene spray --width 32 --height 24 --out "$w/d/thesis.tex"
cp "$w/d/thesis.tex" "$w/d/thesis.png"
holds 2 "$w" "" "--out '$w/d/thesis.png' exists and is not a file sabench wrote (not a PNG image)" -- \
  "$sabench" render --scene spray --width 32 --height 24 --out "$w/d/thesis.png"
"$sabench" render --scene spray --width 32 --height 24 --out "$w/img.png" >/dev/null 2>&1 || fail "render failed"
holds 0 "$w" img.png -- "$sabench" render --scene spray --width 48 --height 24 --out "$w/img.png"
mkfifo "$w/fifo"
holds 2 "$w" "" "--out '$w/fifo' exists and is a FIFO" -- timeout 20 "$sabench" render --scene spray --width 32 --height 24 --out "$w/fifo"
# /dev/null stays the device it is (as root a replaced /dev/null would break the system).
holds 2 "$w" "" "--out '/dev/null' exists and is a character device" -- "$sabench" render --scene spray --width 32 --height 24 --out /dev/null
[ -c /dev/null ] && [ "$(stat -c %t:%T /dev/null)" = "1:3" ] || fail "/dev/null is no longer the null device"

echo "--- 2. crashes: a worker's exception and a render context that cannot be made"
cp -r "$tmp/sw" "$tmp/sw_logs"
rm -r "$tmp/sw_logs/logs" "$tmp/sw_logs/runs/0001.json"
holds 0 "$tmp/sw_logs/runs/0000" "" -- "$sabench" sweep "$tiny" --out "$tmp/sw_logs"  # the finished run stays
[ -f "$tmp/sw_logs/logs/0001.log" ] && [ "$(wc -l <"$tmp/sw_logs/runs.csv")" -eq 3 ] || fail "resume after deleting logs/: incomplete"
rm "$tmp/sw_logs/runs/0001.json" "$tmp/sw_logs/logs/0001.log" && mkdir "$tmp/sw_logs/logs/0001.log"
holds 1 "$w" "" "the sweep stopped: cannot write '$tmp/sw_logs/logs/0001.log'" -- "$sabench" sweep "$tiny" --out "$tmp/sw_logs"
holds 1 "$w" "" "OSMesa cannot create an OpenGL context: it crashed" "GALLIUM_DRIVER='bogus'" -- \
  env GALLIUM_DRIVER=bogus "$sabench" render --scene spray --width 32 --height 24 --out "$w/new/dir/x.png"
holds 1 "$w" "" "OSMesa cannot create an OpenGL context" -- \
  env GALLIUM_DRIVER=bogus "$sabench" spray --set operator.points=20 --set operator.rows=1 --set run.approach_cycles=5 --out "$w/res"

echo "--- 3. joystick: only a joystick, never a blocked cycle, one command source"
holds 2 "$w" "" "joystick '/dev/null': not a joystick" "JSIOCGVERSION" -- "$sabench" grasp --joystick /dev/null --out "$w/js"
holds 2 "$w" "" "joystick '/dev/zero': not a joystick" -- timeout 20 "$sabench" grasp --check --joystick /dev/zero
holds 2 "$w" "" "joystick '$w/d/thesis.tex': not a joystick: not a device" -- "$sabench" grasp --check --joystick "$w/d/thesis.tex"
holds 2 "$w" "" "joystick '$w/none': cannot open" -- "$sabench" grasp --check --joystick "$w/none"
mkfifo "$tmp/js_fifo"
holds 0 "$w" "" -- timeout 20 "$sabench" grasp --check --joystick "$tmp/js_fifo"
printf 't,vx,vy,vz,grip\n0,0,0,0,0\n' >"$tmp/log.csv"
holds 2 "$w" "" "--log excludes --joystick" -- "$sabench" grasp --log "$tmp/log.csv" --joystick /dev/null --out "$w/js"

echo "--- 4. resource runaway: the sweep's size is capped before any run is built"
vals=$(seq -s, 0 999)
printf 'experiment = "spray"\n[grid]\n"a.x" = [%s]\n"a.y" = [%s]\n"a.z" = [%s]\n' "$vals" "$vals" "$vals" >"$tmp/huge.toml"
# 10^9 runs under a 400 MB address-space limit: refused without building them. Under ASan
# (scripts/sanitize sets ASAN_OPTIONS) the limit goes: its shadow memory alone reserves terabytes.
limit='ulimit -v 400000;'
[ -n "${ASAN_OPTIONS:-}" ] && limit=''
holds 2 "$w" "" "the sweep has more than max_runs = 10000 runs (the default)" "1000 (a.x) x 1000 (a.y) x 1000 (a.z)" -- \
  bash -c "$limit"' exec "$@"' - "$sabench" sweep "$tmp/huge.toml" --out "$w/huge"
sed 's/^experiment = "spray"$/&\nmax_runs = 1/' "$tiny" >"$tmp/cap1.toml"
holds 2 "$w" "" "the sweep has more than max_runs = 1 runs: 1 case(s) x 2 (mode) x 1 seed(s)" -- "$sabench" sweep "$tmp/cap1.toml" --out "$w/cap"
sed 's/^experiment = "spray"$/&\nmax_runs = 0/' "$tiny" >"$tmp/cap0.toml"
holds 2 "$w" "" "key 'max_runs': value 0 is out of range" -- "$sabench" sweep "$tmp/cap0.toml" --out "$w/cap"
sed 's/^experiment = "spray"$/&\nmax_runs = 2/' "$tiny" >"$tmp/cap2.toml"
holds 0 "$w" cap -- "$sabench" sweep "$tmp/cap2.toml" --out "$w/cap"

echo "--- 5. misleading success"
holds 2 "$w" "" "--seed '18446744073709551616': expected an integer from 0 to 18446744073709551615" -- "${spray[@]}" --seed 18446744073709551616 --out "$w/s"
holds 2 "$w" "" "--seed '-5': expected an integer from 0" -- "${spray[@]}" --seed -5 --out "$w/s"
holds 2 "$w" "" "--seed '1e3': expected an integer" -- "${spray[@]}" --seed 1e3 --out "$w/s"
holds 2 "$w" "" "--seed '0x10': expected an integer" -- "$sabench" grasp --seed 0x10 --out "$w/s"
holds 0 "$w" s -- "${spray[@]}" --seed 18446744073709551615 --out "$w/s"
cp -r "$tmp/sw" "$tmp/sw_lost" && rm "$tmp/sw_lost/sweep.json"
sed 's/"operator.points" = 20/"operator.points" = 21/' "$tiny" >"$tmp/other.toml"
holds 2 "$tmp/sw_lost" "" "holds runs of a different sweep: '$tmp/sw_lost/runs/0000.json' has key" -- "$sabench" sweep "$tmp/other.toml" --out "$tmp/sw_lost"
holds 0 "$tmp/sw_lost/runs" "" -- "$sabench" sweep "$tiny" --out "$tmp/sw_lost"
[ -f "$tmp/sw_lost/sweep.json" ] || fail "the same sweep did not restore sweep.json"
holds 1 "$w" s "cannot write to standard output: No space left on device" -- bash -c 'exec "$@" >/dev/full' - "${spray[@]}" --out "$w/s"
holds 1 "$w" "" "cannot write to standard output" -- bash -c 'exec "$@" >/dev/full' - "$sabench" spray --check

echo "--- 6. nothing run or written on exit 2: --check and the sweep's check pass"
holds 0 "$w" "" -- "${spray[@]}" --check
holds 0 "$w" "" -- "$sabench" grasp --check --mode modulation
holds 2 "$w" "" "--set task.psi=0: key 'task.psi'" -- "${spray[@]}" --check --set task.psi=0
mkdir -p "$tmp/small" && cp "$scenes"/*.xml "$tmp/small/" && sed -i 's/offwidth="1920" offheight="1080"/offwidth="640" offheight="480"/' "$tmp/small/spray.xml"
holds 2 "$w" "" "render size 1920x1080 is outside the scene's off-screen buffer 1..640" -- \
  "$sabench" spray --check --set "scene=\"$tmp/small/spray.xml\"" --set render.width=1920 --set render.height=1080
mkdir -p "$tmp/nocam" && cp "$scenes"/*.xml "$tmp/nocam/" && sed -i 's/name="overview"/name="side"/' "$tmp/nocam/spray.xml"
holds 2 "$w" "" "has no camera named 'overview'" -- "$sabench" spray --check --set "scene=\"$tmp/nocam/spray.xml\""
holds 2 "$w" "" "--out '$w/d' is not empty" -- "${spray[@]}" --check --out "$w/d"
printf 'experiment = "spray"\n[base]\n"render.enabled" = false\n[grid]\n"task.psi" = [0.25, 0.3, 0]\nmode = ["direct", "modulation"]\n' >"$tmp/psi.toml"
holds 2 "$w" "" "run 0002 (mode=\"direct\", task.psi=0) refused its configuration, nothing was run or written" \
  "--set task.psi=0: key 'task.psi': value 0 is out of range" -- "$sabench" sweep "$tmp/psi.toml" --out "$w/psi"
printf 'experiment = "spray"\n[grid]\nscene = ["spray", "%s"]\n' "$tmp/nocam/spray.xml" >"$tmp/cam.toml"
holds 2 "$w" "" "run 0001 (scene=\"$tmp/nocam/spray.xml\") refused its configuration" "has no camera named 'overview'" -- \
  "$sabench" sweep "$tmp/cam.toml" --out "$w/cam"
# --fresh discards nothing when a run's configuration is refused.
holds 2 "$tmp/sw" "" "run 0002 (mode=\"direct\", task.psi=0) refused its configuration" -- "$sabench" sweep "$tmp/psi.toml" --fresh --out "$tmp/sw"
printf 'experiment = "grasp"\n[grid]\n"solver.backend" = ["ipopt", "snopt"]\n' >"$tmp/grasp.toml"
holds 2 "$w" "" "run 0001 (solver.backend=\"snopt\") refused its configuration" "expected one of ipopt, slsqp, got string \"snopt\"" -- "$sabench" sweep "$tmp/grasp.toml" --out "$w/g"

echo "--- 7. signals, exit codes and messages"
for cmd in "render --scene spray" "spray" "grasp" "sweep $tiny" "merge $tmp/sw" "reproduce"; do
  # shellcheck disable=SC2086
  holds 2 "$w" "" "--out: the path is empty" -- "$sabench" $cmd --out ""
done
long=$(printf '/x%.0s' $(seq 2500))
holds 2 "$w" "" "--out '/x/x/x" "the path is too long: 5000 characters as an absolute path: expected at most 3840" -- "${spray[@]}" --out "$long"
holds 2 "$w" "" "--out '$w/" "the path is too long: it has a name of 300 characters" "a file name has at most 255 (NAME_MAX)" -- \
  "$sabench" sweep "$tiny" --out "$w/$(printf 'n%.0s' $(seq 300))"
holds 2 "$w" "" "--config: the path" "is 5000 characters long" -- "${spray[@]}" --config "$long" --out "$w/s"
holds 2 "$w" "" "--width: value 0 is out of range: expected an integer from 1 to 1920" -- "$sabench" render --width 0 --out "$w/x.png"
holds 2 "$w" "" "--height: value 'tall': expected an integer from 1 to 1080" -- "$sabench" render --height tall --out "$w/x.png"
cp -r "$tmp/sw" "$tmp/m_trunc" && head -c 100 "$tmp/sw/sweep.json" >"$tmp/m_trunc/sweep.json"
holds 2 "$w" "" "'$tmp/m_trunc/sweep.json': not valid JSON" -- "$sabench" merge "$tmp/m_trunc" --out "$w/m"
grep -q 'json.exception' "$tmp/stdout" && fail "a json.exception text reached stdout"
cp -r "$tmp/sw" "$tmp/m_type" && sed -i 's/"runs": 2/"runs": "two"/' "$tmp/m_type/sweep.json"
holds 2 "$w" "" "'$tmp/m_type/sweep.json': field 'runs': expected a non-negative integer, got \"two\"" -- "$sabench" merge "$tmp/m_type" --out "$w/m"
cp -r "$tmp/sw" "$tmp/m_rec" && sed -i 's/"status": "ok"/"status": 0/' "$tmp/m_rec/runs/0001.json"
holds 2 "$w" "" "'$tmp/m_rec/runs/0001.json': field 'status': expected a string, got 0" -- "$sabench" merge "$tmp/m_rec" --out "$w/m"
holds 2 "$w" "" "sweep file '$w/d': is a directory, not a file" -- "$sabench" sweep "$w/d" --out "$w/x"
holds 2 "$w" "" "sweep file '$w/fifo': is a FIFO, not a file" -- timeout 20 "$sabench" sweep "$w/fifo" --out "$w/x"
holds 2 "$w" "" "--config: '$w/fifo' is a FIFO: expected a regular file" -- timeout 20 "${spray[@]}" --config "$w/fifo" --out "$w/x"
holds 2 "$w" "" "--log: '$w/fifo' is a FIFO: expected a regular file" -- timeout 20 "$sabench" grasp --log "$w/fifo" --out "$w/x"

# signal_after SIG SECONDS PID CONDITION...: once CONDITION holds (at most SECONDS), SIG to PID; its
# exit status. hup_after PID CONDITION...: SIGHUP within a minute.
signal_after() {
  local sig=$1 tries=$(($2 * 100)) pid=$3
  shift 3
  for _ in $(seq "$tries"); do "$@" && break; sleep 0.01; done
  kill "-$sig" "$pid"
  wait "$pid"
}
hup_after() { signal_after HUP 60 "$@"; }
exists() { [ -n "$(compgen -G "$1")" ]; }
# stopped RC WANT ERRFILE MESSAGE WHAT: a run stopped by a signal exited WANT with MESSAGE in
# ERRFILE, and left $w as it was ($before).
stopped() {
  cases=$((cases + 1))
  if [ "$1" -ne "$2" ] || ! grep -qF "$4" "$3"; then
    fail "$5: exit $1, stderr: $(cat "$3")"
  elif [ "$before" != "$(snap "$w")" ]; then
    fail "$5 changed $w: $(diff <(echo "$before") <(snap "$w") | head -n 5)"
  else
    echo "ok: [$2] $5"
  fi
}

# SIGHUP during a single run: handled as SIGINT and SIGTERM are (exit 128 + 1, partial removed).
before=$(snap "$w")
env --default-signal=HUP "$sabench" spray --set render.enabled=false --out "$w/res" >/dev/null 2>"$tmp/hup.err" &
hup_after $! exists "$w/.res.partial-*"
stopped $? 129 "$tmp/hup.err" "sabench: interrupted by SIGHUP: the partial results were removed, --out '$w/res' is as it was" \
  "SIGHUP during a run: partial directory removed, the old result as it was"

# A second sweep, and a merge, into the --out of a sweep that runs; then SIGHUP to that sweep.
printf 'experiment = "spray"\nrepetitions = 3\n[base]\n"render.enabled" = false\n' >"$tmp/long.toml"
"$sabench" sweep "$tmp/long.toml" --jobs 1 --out "$tmp/long" >/dev/null 2>"$tmp/long.err" &
pid=$!
for _ in $(seq 300); do [ -f "$tmp/long/sweep.json" ] && break; sleep 0.1; done
holds 2 "$w" "" "--out '$tmp/long' is in use: another sabench sweep or merge is writing into it" -- \
  "$sabench" sweep "$tmp/long.toml" --out "$tmp/long"
holds 2 "$w" "" "--out '$tmp/long' is in use" -- "$sabench" merge "$tmp/sw" --out "$tmp/long"
hup_after $pid exists "$tmp/long/runs/*.json"
rc=$?
cases=$((cases + 1))
if [ $rc -ne 129 ] || ! grep -q "interrupted by SIGHUP: .* Resume with: sabench sweep $tmp/long.toml --out $tmp/long" "$tmp/long.err"; then
  fail "sweep SIGHUP: exit $rc, stderr: $(cat "$tmp/long.err")"
elif ! exists "$tmp/long/runs/*.json" || [ -n "$(find "$tmp/long/runs" -name '.*' ! -name .sabench-run)" ]; then
  fail "sweep SIGHUP: no finished run kept, or left $(find "$tmp/long/runs" -name '.*' ! -name .sabench-run)"
else
  echo "ok: [129] SIGHUP during a sweep: finished runs kept, the run in progress discarded"
fi

echo "--- 8. one rule for every written path (issue 19): the reference, --report, --video, compare --update"
# A reproduce-like root F (one sweep) and its reference R, made by compare --update.
mkdir -p "$tmp/F" && cp -r "$tmp/sw" "$tmp/F/tiny"
holds 0 "$w" "" -- "$sabench" compare "$tmp/F" "$tmp/R" --update
[ -f "$tmp/R/REFERENCE" ] && [ -f "$tmp/R/tiny/runs.csv" ] && [ ! -e "$tmp/R/tiny/runs" ] || fail "compare --update: no reference made"
R="$tmp/R"
holds 0 "$R" "" -- "$sabench" compare "$tmp/F" "$R"
# compare --update never reads from what it replaces, and refuses an incomplete run: R stays.
holds 2 "$R" "" "compare --update: the run '$R' and the reference '$R' are the same directory" -- "$sabench" compare "$R" "$R" --update
holds 2 "$R" "" "is inside the committed reference '$R'" -- "$sabench" compare "$tmp/F" "$R/tiny" --update
cp -r "$tmp/F" "$tmp/F_badjson" && echo '{' >"$tmp/F_badjson/tiny/sweep.json"
holds 2 "$R" "" "sweep.json is not what a sweep writes" "nothing was changed" -- "$sabench" compare "$tmp/F_badjson" "$R" --update
cp -r "$tmp/F" "$tmp/F_nocsv" && rm "$tmp/F_nocsv/tiny/runs.csv"
holds 2 "$R" "" "the run's sweep tiny lacks runs.csv" "nothing was changed" -- "$sabench" compare "$tmp/F_nocsv" "$R" --update
mkdir -p "$tmp/NR" && echo 'mine' >"$tmp/NR/notes.txt"
holds 2 "$w" "" "compare --update: the reference '$tmp/NR' is not empty and is not a reference written by sabench" -- \
  "$sabench" compare "$tmp/F" "$tmp/NR" --update --report "$w/rep.md"
[ -e "$w/rep.md" ] && fail "compare --update exit 2 wrote --report"
# --report: inside the reference, a user's file, a directory, another extension.
holds 2 "$R" "" "--report '$R/REPORT.md' is inside the committed reference '$R'" -- "$sabench" compare "$tmp/F" "$R" --report "$R/REPORT.md"
echo '# my notes' >"$w/notes.md"
holds 2 "$w" "" "--report '$w/notes.md' exists and is not a file sabench wrote (not a sabench compare report)" -- \
  "$sabench" compare "$tmp/F" "$R" --report "$w/notes.md"
holds 2 "$w" "" "--report '$w/empty' exists and is a directory" -- "$sabench" compare "$tmp/F" "$R" --report "$w/empty"
holds 2 "$w" "" "--report '$w/rep.txt': expected a file name ending in .md" -- "$sabench" compare "$tmp/F" "$R" --report "$w/rep.txt"
holds 0 "$w" rep.md -- "$sabench" compare "$tmp/F" "$R" --report "$w/rep.md"
holds 0 "$w" rep.md -- "$sabench" compare "$tmp/F" "$R" --report "$w/rep.md"  # its own report: replaced
# The reference by every spelling, in every subcommand that writes.
ln -s "$R/tiny" "$tmp/tiny_link"
for o in "$R/tiny/" "$R/tiny/." "$tmp/tiny_link" "$R/tiny/sub" "$R/./tiny"; do
  holds 2 "$R" "" "is inside the committed reference '$R'" -- "$sabench" sweep "$tiny" --out "$o"
done
holds 2 "$R" "" "is inside the committed reference '$R'" -- "$sabench" sweep "$tiny" --fresh --out "$R/tiny/"
holds 2 "$R" "" "--out '$R/tiny' is inside the committed reference '$R'" -- "$sabench" merge "$tmp/sw" --out "$R/tiny"
holds 2 "$R" "" "is inside the committed reference '$R'" -- "$sabench" merge "$tmp/sw" --out "$tmp/tiny_link/"
holds 2 "$R" "" "--out '$R/new' is inside the committed reference '$R'" -- "${spray[@]}" --out "$R/new"
holds 2 "$R" "" "--out '$R/x.png' is inside the committed reference '$R'" -- "$sabench" render --scene spray --width 32 --height 24 --out "$R/x.png"
holds 2 "$R" "" "is inside the committed reference '$R'" -- "$sabench" reproduce --quick --out "$R/"
holds 2 "$R" "" "--video '$R/v.mp4' is inside the committed reference '$R'" -- "${spray[@]}" --out "$w/v1" --video "$R/v.mp4"
# A user's file named REFERENCE is not the marker: it protects nothing and blocks nothing.
mkdir -p "$w/mine" && echo 'my references' >"$w/mine/REFERENCE"
holds 0 "$w" mine/run -- "${spray[@]}" --out "$w/mine/run"
# --video: a user's file, another extension, a directory (also under --check), no ffmpeg.
echo 'notes' >"$w/notes.txt" && echo 'notes' >"$w/notes.mp4"
holds 2 "$w" "" "--video '$w/notes.txt': expected a file name ending in .mp4" -- "${spray[@]}" --out "$w/v2" --video "$w/notes.txt"
holds 2 "$w" "" "--video '$w/notes.mp4' exists and is not a file sabench wrote (not an MP4 video)" -- "${spray[@]}" --out "$w/v2" --video "$w/notes.mp4"
holds 2 "$w" "" "--video '$w/v.avi': expected a file name ending in .mp4" -- "${spray[@]}" --out "$w/v2" --video "$w/v.avi"
holds 2 "$w" "" "--video 'v.avi': expected a file name ending in .mp4" -- "${spray[@]}" --out "$w/v2" --video v.avi
holds 2 "$w" "" "--video '$w/empty' exists and is a directory" -- "${spray[@]}" --check --video "$w/empty"
holds 1 "$w" "" "--video 'v.mp4': ffmpeg is not on PATH" -- env PATH=/nonexistent "$sabench" spray --check --video v.mp4
# A video inside --out is part of the run's output: nothing is lost after the work.
mkdir "$w/o"
holds 0 "$w" o -- "${spray[@]}" --out "$w/o" --video "$w/o/v.mp4"
[ -s "$w/o/v.mp4" ] && grep -qx 'v.mp4' "$w/o/.sabench-run" || fail "--video inside --out: not written with the run"

echo "--- 9. compare checks completeness: a missing row, file or sweep is a difference"
for cut in header empty missing row; do
  rm -rf "$tmp/R_$cut" && cp -r "$R" "$tmp/R_$cut"
  f="$tmp/R_$cut/tiny/runs.csv"
  case $cut in
    header) head -n 1 "$R/tiny/runs.csv" >"$f" ;;
    empty) : >"$f" ;;
    missing) rm "$f" ;;
    row) head -c "$(($(wc -c <"$R/tiny/runs.csv") - 40))" "$R/tiny/runs.csv" >"$f" ;;
  esac
  cases=$((cases + 1))
  "$sabench" compare "$tmp/F" "$tmp/R_$cut" >"$tmp/cmp.out" 2>&1
  rc=$?
  if [ $rc -ne 1 ] || ! grep -q "missing: the reference" "$tmp/cmp.out" || grep -q "results match" "$tmp/cmp.out"; then
    fail "compare against a reference with runs.csv $cut: exit $rc"$'\n'"$(cat "$tmp/cmp.out")"
  else
    echo "ok: [1] a reference whose runs.csv is $cut differs: $(grep -m1 'missing:' "$tmp/cmp.out")"
  fi
done
rm -rf "$tmp/F_less" && cp -r "$tmp/F" "$tmp/F_less" && mv "$tmp/F_less/tiny" "$tmp/F_less/other"
cases=$((cases + 1))
if "$sabench" compare "$tmp/F_less" "$R" >"$tmp/cmp.out" 2>&1 || ! grep -q "missing: the run has no sweep tiny" "$tmp/cmp.out"; then
  fail "a run without the reference's sweep: $(cat "$tmp/cmp.out")"
else
  echo "ok: [1] a run without one of the reference's sweeps differs"
fi

echo "--- 10. bounded work, bounded messages, the right exit code"
python3 -c "print('[' + '.'.join(['a'] * 20000) + ']')" >"$tmp/deep.toml"
holds 2 "$w" "" "$tmp/deep.toml:1: the TOML document is nested more than 32 levels deep" -- "$sabench" spray --check --config "$tmp/deep.toml"
python3 -c "print('x = ' + '[' * 5000 + ']' * 5000)" >"$tmp/deep2.toml"
holds 2 "$w" "" "$tmp/deep2.toml:1: the TOML document is nested more than 32 levels deep" -- "$sabench" spray --check --config "$tmp/deep2.toml"
printf 'experiment = "spray"\n[%s]\n' "$(python3 -c "print('.'.join(['a'] * 20000))")" >"$tmp/deep_sweep.toml"
holds 2 "$w" "" "nested more than 32 levels deep" -- "$sabench" sweep "$tmp/deep_sweep.toml" --out "$w/x"
# A kernel cut-off of 100 m (or 1e300) is bounded work: the hash grid visits the occupied cells.
holds 0 "$w" k1 -- timeout 120 "${spray[@]}" --set modulation.beta=kernel --set modulation.cutoff=100 --out "$w/k1"
holds 0 "$w" k2 -- timeout 120 "${spray[@]}" --set modulation.beta=kernel --set modulation.beta_0=-0.5 --set modulation.cutoff=1e300 --out "$w/k2"
holds 0 "$w" k3 -- timeout 120 "${spray[@]}" --set modulation.beta=kernel --set modulation.beta_0=-0.5 --set modulation.cutoff=1e300 --set modulation.eval=direct --out "$w/k3"
cases=$((cases + 1))
d2=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['cycles_digest'])" "$w/k2/metrics.json")
d3=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['cycles_digest'])" "$w/k3/metrics.json")
# Summed in another order, the two agree to rounding: every activity value within 1e-9 relative.
if ! python3 - "$w/k2/metrics.json" "$w/k3/metrics.json" <<'PY'
import json, math, sys
a, b = (json.load(open(f))["activity"] for f in sys.argv[1:3])
bad = [k for k in a if isinstance(a[k], (int, float)) and not math.isclose(a[k], b[k], rel_tol=1e-9, abs_tol=1e-12)]
assert a and not bad, bad
PY
then fail "fast and direct g_A differ at cutoff 1e300"; else echo "ok: fast and direct g_A agree at cutoff 1e300 (digests $d2 / $d3)"; fi
holds 2 "$w" "" "key 'scene'" "is too long for a file name" -- "${spray[@]}" --set "scene=$(printf 's%.0s' $(seq 300))" --out "$w/x"
printf 'experiment = "spray"\n[grid]\n"task.psi" = [0.2]\n[grid.task]\npsi = [0.3]\n' >"$tmp/twice.toml"
holds 2 "$w" "" "task.psi" "given twice" -- "$sabench" sweep "$tmp/twice.toml" --out "$w/x"
printf 'experiment = "spray"\nconfig = "/dev/null"\n' >"$tmp/devnull.toml"
holds 2 "$w" "" "'/dev/null' is a character device: expected a regular file" -- "$sabench" sweep "$tmp/devnull.toml" --out "$w/x"
holds 2 "$w" "" "--rel-tol: value nan is out of range: expected a finite number from 0.0 to 1.0" -- "$sabench" compare "$tmp/F" "$R" --rel-tol nan
holds 2 "$w" "" "--timing-band: value nan is out of range: expected a finite number from 1.0 to 1000000.0" -- "$sabench" compare "$tmp/F" "$R" --timing-band nan
big=$(head -c 100000 /dev/zero | tr '\0' x)
cases=$((cases + 1))
err=$("${spray[@]}" --set "task.psi=$big" --out "$w/x" 2>&1 >/dev/null)
if [ ${#err} -gt 1000 ] || ! grep -qF "key 'task.psi'" <<<"$err" || ! grep -qF "(100009 characters)" <<<"$err"; then
  fail "a 100 kB --set value: ${#err} characters: ${err:0:300}"
else
  echo "ok: [2] a 100 kB --set value gives a ${#err}-character error naming the key and the value's length"
fi
python3 -c "print('\n'.join('k%d = 1' % i for i in range(100000)))" >"$tmp/many.toml"
cases=$((cases + 1))
err=$("$sabench" spray --check --config "$tmp/many.toml" 2>&1 >/dev/null)
if [ ${#err} -gt 2100 ] || ! grep -qF "more problems" <<<"$err"; then fail "10^5 unknown keys: ${#err} characters"; else echo "ok: [2] 10^5 unknown keys: a ${#err}-character error"; fi
holds 2 "$w" "" "--set blending.confidence_low=0.9" -- "$sabench" spray --check --mode blending --set blending.arbitration=timid --set blending.confidence_low=0.9 --set blending.confidence_high=0.5
holds 1 "$w" "" "--report '/proc/x.md': cannot create a file beside it: No such file or directory" -- "$sabench" compare "$tmp/F" "$R" --report "/proc/x.md"
# A derived default the mode does not use does not fail the run.
holds 0 "$w" dd1 -- "${spray[@]}" --mode direct --set history.delay=1000000 --out "$w/dd1"
holds 0 "$w" dd2 -- "$sabench" spray --set operator.points=40 --set operator.rows=1 --set run.approach_cycles=5 --set render.enabled=false --mode direct --set history.delay=100 --out "$w/dd2"
# Leftovers: a sweep that cannot write (file size limit) leaves no hidden temporary file.
rm -rf "$tmp/fsz"
cases=$((cases + 1))
bash -c 'ulimit -f 1; exec "$@"' - "$sabench" sweep "$tiny" --out "$tmp/fsz" >/dev/null 2>&1
rc=$?
left=$(find "$tmp/fsz" -name '.*tmp-*' 2>/dev/null)
if [ $rc -eq 0 ] || [ -n "$left" ]; then fail "ulimit -f 1: exit $rc, left $left"; else echo "ok: [$rc] a sweep under ulimit -f 1 leaves no temporary file"; fi
touch "$tmp/fsz/runs/.0000.json.tmp-999999"
holds 0 "$w" "" -- "$sabench" sweep "$tiny" --out "$tmp/fsz"
[ -z "$(find "$tmp/fsz" -name '.*tmp-*')" ] || fail "a later sweep kept a dead process's temporary file"

echo "--- 11. third round (issue 19): single output files written whole, FIFOs never read, messages"
# --report with compare --update making the first reference: written (it said nothing and wrote none).
holds 0 "$w" rep_first.md -- "$sabench" compare "$tmp/F" "$tmp/R_first" --update --report "$w/rep_first.md"
head -n 1 "$w/rep_first.md" 2>/dev/null | grep -qxF '<!-- sabench compare report -->' && grep -q "nothing was compared" "$w/rep_first.md" ||
  fail "compare --update of a first reference wrote no --report"
holds 2 "$w" "" "--report '$tmp/R_new/rep.md' is inside the reference '$tmp/R_new' that --update writes" -- \
  "$sabench" compare "$tmp/F" "$tmp/R_new" --update --report "$tmp/R_new/rep.md"
[ -e "$tmp/R_new" ] && fail "a refused compare --update made the reference"
holds 2 "$R" "" "compare: the run '$R' and the reference '$R' are the same directory" -- "$sabench" compare "$R" "$R"
holds 2 "$w" "" "--report '$w/.md': expected a file name ending in .md after a name" -- "$sabench" compare "$tmp/F" "$R" --report "$w/.md"
# Missing parent directories of a single output file are made (as render's), and go again on failure.
holds 0 "$w" rep -- "$sabench" compare "$tmp/F" "$R" --report "$w/rep/sub/r.md"
[ -s "$w/rep/sub/r.md" ] || fail "--report into new directories: not written"
holds 0 "$w" vnew -- "${spray[@]}" --out "$w/vnew/o" --video "$w/vnew/videos/v.mp4"
[ -s "$w/vnew/videos/v.mp4" ] && [ -z "$(find "$w/vnew" -name '.*partial-*')" ] || fail "--video into a new directory: $(find "$w/vnew")"
holds 1 "$w" "" "--video '/proc/v.mp4': cannot create a file beside it" -- "${spray[@]}" --out "$w/vproc" --video /proc/v.mp4
# SIGTERM while a video outside --out is written: its hidden file goes too.
mkdir -p "$w/vsig"
before=$(snap "$w")
"$sabench" spray --set render.enabled=false --set render.width=64 --set render.height=48 --out "$w/vsig_o" \
  --video "$w/vsig/v.mp4" >/dev/null 2>"$tmp/vsig.err" &
pid=$!
for _ in $(seq 600); do exists "$w/vsig/.v.mp4.partial-*/.v.mp4.partial-*" && break; sleep 0.1; done
kill -TERM $pid
wait $pid
stopped $? 143 "$tmp/vsig.err" "the partial results were removed, --video '$w/vsig/v.mp4' is as it was" \
  "SIGTERM with --video outside --out: no hidden video left"
# A FIFO where sabench reads back what it wrote (or a command log) is refused, never read (a hang).
cp -r "$R" "$tmp/R_fifo" && rm "$tmp/R_fifo/tiny/runs.csv" && mkfifo "$tmp/R_fifo/tiny/runs.csv"
holds 2 "$w" "" "'$tmp/R_fifo/tiny/runs.csv' is a FIFO: expected a regular file" -- timeout 20 "$sabench" compare "$tmp/F" "$tmp/R_fifo"
cp -r "$tmp/sw" "$tmp/sw_fifo" && rm "$tmp/sw_fifo/sweep.json" && mkfifo "$tmp/sw_fifo/sweep.json"
holds 2 "$w" "" "'$tmp/sw_fifo/sweep.json' is a FIFO" -- timeout 20 "$sabench" merge "$tmp/sw_fifo" --out "$w/m"
cp -r "$tmp/sw" "$tmp/sw_fifo2" && rm "$tmp/sw_fifo2/runs/0000.json" && mkfifo "$tmp/sw_fifo2/runs/0000.json"
holds 2 "$tmp/sw_fifo2" "" "'$tmp/sw_fifo2/runs/0000.json' is a FIFO" -- timeout 20 "$sabench" sweep "$tiny" --out "$tmp/sw_fifo2"
cp -r "$w/res" "$w/res_fifo" && rm "$w/res_fifo/.sabench-run" && mkfifo "$w/res_fifo/.sabench-run"
holds 2 "$w" "" "--out '$w/res_fifo' is not empty and is not a sabench result (it holds '.sabench-run')" -- \
  timeout 20 "${spray[@]}" --out "$w/res_fifo"
mkdir -p "$w/rp_fifo" && mkfifo "$w/rp_fifo/reproduce.json"
holds 2 "$w" "" "'$w/rp_fifo/reproduce.json' is a FIFO" -- timeout 20 "$sabench" reproduce --quick --out "$w/rp_fifo"
# A sweep's config file edited while the sweep runs: the runs read the file, so later runs were
# another sweep's under this one's hash (exit 0). Now the sweep stops: exit 2, the run that may have
# read the edit goes, the finished ones stay, and with the file restored the same command resumes.
printf '[operator]\npoints = 20\nrows = 1\n[run]\napproach_cycles = 5\n[render]\nenabled = false\n' >"$tmp/cfg_edit.toml"
printf 'experiment = "spray"\nconfig = "cfg_edit.toml"\nrepetitions = 4\njobs = 1\n' >"$tmp/sw_edit.toml"
"$sabench" sweep "$tmp/sw_edit.toml" --out "$tmp/sw_edit" --quiet >/dev/null 2>"$tmp/sw_edit.err" &
pid=$!
for _ in $(seq 6000); do [ -e "$tmp/sw_edit/runs/0000.json" ] && break; sleep 0.01; done
sed -i 's/points = 20/points = 40/' "$tmp/cfg_edit.toml"
wait $pid
rc=$?
cases=$((cases + 1))
if [ $rc -ne 2 ] || ! grep -qF "the config file '$tmp/cfg_edit.toml' changed while the sweep ran" "$tmp/sw_edit.err"; then
  fail "a config file edited during its sweep: exit $rc: $(cat "$tmp/sw_edit.err")"
elif [ "$(ls "$tmp/sw_edit/runs" | grep -c json)" -ne "$(($(wc -l <"$tmp/sw_edit/runs.csv") - 1))" ] ||
  [ -n "$(comm -13 <(ls "$tmp/sw_edit/runs" | sed -n 's/\.json$//p') <(ls "$tmp/sw_edit/runs" | grep -v json))" ]; then
  fail "a config file edited during its sweep left a run without its record: $(ls "$tmp/sw_edit/runs")"
else
  echo "ok: [2] a config file edited during its sweep stops it"
fi
sed -i 's/points = 40/points = 20/' "$tmp/cfg_edit.toml"
holds 0 "$w" "" -- "$sabench" sweep "$tmp/sw_edit.toml" --out "$tmp/sw_edit" --quiet
[ "$(grep -c '^000[0-3],ok,' "$tmp/sw_edit/runs.csv")" -eq 4 ] || fail "the resumed sweep: $(cat "$tmp/sw_edit/runs.csv" | cut -c1-40)"
# A scene file edited between two sessions of a sweep: the resume mixed runs of two scenes. A
# comment compiles to the same model and resumes.
rm -rf "$tmp/scn" && mkdir "$tmp/scn" && cp "$scenes"/*.xml "$tmp/scn/"
printf 'experiment = "spray"\nrepetitions = 2\njobs = 1\n[base]\nscene = "%s"\n"operator.points" = 20\n"operator.rows" = 1\n"run.approach_cycles" = 5\n"render.enabled" = false\n' \
  "$tmp/scn/spray.xml" >"$tmp/sw_scene.toml"
"$sabench" sweep "$tmp/sw_scene.toml" --out "$tmp/sw_scene" --quiet >/dev/null 2>&1 || fail "the scene sweep failed"
rm -rf "$tmp/sw_scene/runs/0001" "$tmp/sw_scene/runs/0001.json"
echo '<!-- a comment -->' >>"$tmp/scn/spray.xml"
holds 0 "$w" "" -- "$sabench" sweep "$tmp/sw_scene.toml" --out "$tmp/sw_scene" --quiet
rm -rf "$tmp/sw_scene/runs/0001" "$tmp/sw_scene/runs/0001.json"
sed -i 's/name="pedestal" type="cylinder" size="0.12 0.245" pos="0 0 0.245"/name="pedestal" type="cylinder" size="0.12 0.245" pos="0.01 0 0.245"/' "$tmp/scn/spray.xml"
holds 2 "$tmp/sw_scene" "" "holds runs of another scene: '$tmp/sw_scene/runs/0000.json' ran scene '$tmp/scn/spray.xml'" -- \
  "$sabench" sweep "$tmp/sw_scene.toml" --out "$tmp/sw_scene" --quiet
# An interrupted reproduce is resumed by the command it prints: its root had no reproduce.json until
# the end, and the resume was refused as "not empty". The resume is stopped once it is past that check.
before=$(snap "$w")
"$sabench" reproduce --quick --jobs 1 --no-figures --out "$tmp/rp_int" >/dev/null 2>"$tmp/rp_int.err" &
# Past the check pass of every sweep (a minute and more under the sanitizers), into the first runs.
signal_after HUP 600 $! exists "$tmp/rp_int/fig6/runs/0000.json"
stopped $? 129 "$tmp/rp_int.err" "sabench: reproduce interrupted; resume with: sabench reproduce --quick --out $tmp/rp_int" \
  "SIGHUP during a reproduce: its root is an earlier reproduce's"
json "$tmp/rp_int/reproduce.json" 'm["finished"] is False and m["command"] == "sabench reproduce --quick"'
"$sabench" reproduce --quick --jobs 1 --no-figures --out "$tmp/rp_int" >/dev/null 2>"$tmp/rp_int2.err" &
pid=$!
sleep 1
kill -HUP $pid 2>/dev/null
wait $pid
rc=$?
cases=$((cases + 1))
if [ $rc -eq 129 ] || [ $rc -eq 0 ]; then echo "ok: [$rc] the resume it prints is taken"; else fail "the resume of an interrupted reproduce: exit $rc: $(cat "$tmp/rp_int2.err")"; fi
holds 2 "$w" "" "command log '$w/fifo' is a FIFO" -- timeout 20 "$sabench" grasp --check --set operator.source=replay --set "operator.log=$w/fifo"
# Messages: a scene that is no file named as what it is; a number that is no integer as such.
holds 2 "$w" "" "scene '$w/d' is a directory: expected an MJCF .xml file" -- "${spray[@]}" --check --set "scene=$w/d"
holds 2 "$w" "" "--trials: value '1e3': expected an integer from 1 to 100000" -- "${spray[@]}" --check --trials 1e3
holds 2 "$w" "" "--jobs: value '2.5': expected an integer from 1 to 4096" -- "$sabench" sweep "$tiny" --jobs 2.5 --out "$w/x"
# A merge that fails part-way (a FIFO in the second input run) leaves no new directory. A symbolic
# link in a run is copied as a link, never followed (a loop made merge fail).
cp -r "$tmp/sw" "$tmp/sw_fifo11" && mkfifo "$tmp/sw_fifo11/runs/0001/fifo"
holds 1 "$w" "" "cannot copy '$tmp/sw_fifo11/runs/0001' to '$w/m_fifo/runs/0001': '$tmp/sw_fifo11/runs/0001/fifo' is a FIFO" \
  -- "$sabench" merge "$tmp/sw_fifo11" --out "$w/m_fifo"
cp -r "$tmp/sw" "$tmp/sw_loop" && ln -s .. "$tmp/sw_loop/runs/0000/loop"
holds 0 "$w" m_loop -- "$sabench" merge "$tmp/sw_loop" --out "$w/m_loop"
[ "$(readlink "$w/m_loop/runs/0000/loop")" = .. ] && echo "ok: a link in a merged run is copied as the link" ||
  fail "merge: the link is not copied as a link: $(ls -l "$w/m_loop/runs/0000")"
rm -rf "$w/m_loop"
# A disk that fills (a 60 kB tmpfs, where mount is allowed): the system's reason, and nothing left
# there (merge's copy said "Input/output error": libstdc++ reports sendfile's short count as EIO).
if mkdir -p "$tmp/full" && mount -t tmpfs -o size=60k tmpfs "$tmp/full" 2>/dev/null; then
  holds 1 "$tmp/full" "" "cannot copy '$tmp/sw/runs/" "No space left on device" -- "$sabench" merge "$tmp/sw" --out "$tmp/full/m"
  mount -o remount,size=20k "$tmp/full"
  holds 1 "$tmp/full" "" "No space left on device" -- "${spray[@]}" --out "$tmp/full/o"
  # ffmpeg exits 0 after it could not write the trailer: a cut-off MP4 and exit 0 before.
  if command -v ffmpeg >/dev/null && mount -o remount,size=8k "$tmp/full"; then
    holds 1 "$tmp/full" "" "video '$tmp/full/v.mp4': ffmpeg reported an error" "No space left on device" -- \
      "${spray[@]}" --out "$w/vfull" --video "$tmp/full/v.mp4"
    [ ! -e "$w/vfull" ] || fail "a run whose video failed left its --out"
  fi
  # compare --update onto a reference on a full disk: the new copy cannot be made beside it.
  mount -o remount,size=1m "$tmp/full" && cp -r "$R" "$tmp/full/R" && { head -c 2m /dev/zero >"$tmp/full/fill"; } 2>/dev/null
  holds 1 "$tmp/full" "" "No space left on device; the reference '$tmp/full/R' is as it was" -- \
    "$sabench" compare "$tmp/F" "$tmp/full/R" --update
  umount "$tmp/full"
else
  echo "skip: no tmpfs can be mounted here (a disk that fills)"
fi

echo "--- 12. fourth round (issue 19): another result never changed, true hints, bounded keys, read as typed"
# A path inside an earlier result that is not --out: refused before anything runs (it would be lost or
# make the next run into that result refuse it).
holds 2 "$w" "" "--video '$w/res/v.mp4' is inside '$w/res', an earlier sabench result" -- "${spray[@]}" --out "$w/v3" --video "$w/res/v.mp4"
holds 2 "$w" "" "--out '$w/res/sub' is inside '$w/res', an earlier sabench result" -- "${spray[@]}" --out "$w/res/sub"
holds 2 "$w" "" "--out '$w/res/x.png' is inside '$w/res'" -- "$sabench" render --scene spray --width 32 --height 24 --out "$w/res/x.png"
holds 2 "$w" "" "--report '$w/res/r.md' is inside '$w/res'" -- "$sabench" compare "$tmp/F" "$R" --report "$w/res/r.md"
# compare --update copies figures/ and scenes/: a link that loops or names a device is bad input.
for kind in loop zero; do
  rm -rf "$tmp/F_$kind" && cp -r "$tmp/F" "$tmp/F_$kind" && mkdir -p "$tmp/F_$kind/figures"
  if [ $kind = loop ]; then ln -s . "$tmp/F_$kind/figures/self"; else ln -s /dev/zero "$tmp/F_$kind/figures/z.png"; fi
  holds 2 "$R" "" "compare --update: '$tmp/F_$kind/figures/" "is a symbolic link: a reference holds only files and directories; nothing was changed" -- \
    "$sabench" compare "$tmp/F_$kind" "$R" --update
done
# merge's hint names a sweep file that exists, or says it is not found (a reference names bench/tiny.toml).
holds 1 "$R" "" "complete them by running the sweep file they came from (sweep.json names 'bench/tiny.toml', which is not found)" -- \
  "$sabench" merge "$R/tiny" --out "$tmp/m_ref"
printf 'experiment = "spray"\n[quick]\nexperiment = "grasp"\n' >"$tmp/quick_exp.toml"
holds 2 "$w" "" "$tmp/quick_exp.toml:3: key 'quick.experiment': not allowed in [quick]" -- "$sabench" sweep "$tmp/quick_exp.toml" --quick --out "$w/x"
holds 2 "$w" "" "key 'run.time_limit'" "expected a finite number > 0 and <= 3600 (a trial simulates and records every cycle" -- \
  "$sabench" grasp --check --set run.time_limit=1e300
holds 2 "$w" "" "expected an MJCF .xml path or a scene name (grasp, grasp_rotated, spray, spray_curved)" -- "${spray[@]}" --check --set scene=nope
# The kernel's warning agrees with the run: a plan on the cut-off is no "can never act"; 1e308 m is readable.
cases=$((cases + 1))
"${spray[@]}" --set modulation.beta=kernel --set modulation.sigma=1e308 --out "$w/ks" >/dev/null 2>"$tmp/ks.err"
acted=$(json_value "$w/ks/metrics.json" "d['activity']['gA_nonzero_cycles_fraction']" 2>/dev/null)
if grep -q "can never act" "$tmp/ks.err" || ! grep -qF "sigma 1e+308 m" "$tmp/ks.err" || ! grep -qF "lies exactly on the cut-off" "$tmp/ks.err"; then
  fail "kernel sigma 1e308 (acted on $acted of the cycles): $(cat "$tmp/ks.err")"
else
  echo "ok: the kernel on its cut-off: no 'can never act' (the run acts on $acted of the cycles), sigma shown as 1e+308 m"
fi
# An integer option is read as typed: 010 is ten, not octal 8.
holds 0 "$w" o10.png -- "$sabench" render --scene spray --width 010 --height 24 --out "$w/o10.png"
[ "$(file -b "$w/o10.png" | grep -o '[0-9]* x [0-9]*')" = "10 x 24" ] || fail "--width 010: $(file -b "$w/o10.png")"
# Command logs: a byte-order mark is read as TOML reads it; a trailing comma is a value; a NUL or a
# 1 MB value is shown escaped and cut on one line.
printf '\xef\xbb\xbft,vx,vy,vz,grip\n0,0,0,0,0\n' >"$tmp/bom.csv"
holds 0 "$w" "" -- "$sabench" grasp --check --log "$tmp/bom.csv"
printf 't,vx,vy,vz,grip\n0,0,0,0,0,\n' >"$tmp/comma.csv"
holds 2 "$w" "" "command log $tmp/comma.csv:2: row '0,0,0,0,0,': expected 5 comma-separated values t,vx,vy,vz,grip, got 6" -- \
  "$sabench" grasp --check --log "$tmp/comma.csv"
printf 't,vx,vy,vz,grip\n0,0,0,0\x000\n' >"$tmp/nul.csv"
holds 2 "$w" "" "command log $tmp/nul.csv:2: row '0,0,0,0\\x000': expected 5 comma-separated values" -- "$sabench" grasp --check --log "$tmp/nul.csv"
python3 -c "print('t,vx,vy,vz,grip'); print('0,' + '1' * 1000000 + ',0,0,0')" >"$tmp/long.csv"
holds 2 "$w" "" "vx '1111" "(1000000 characters)': out of range" -- "$sabench" grasp --check --log "$tmp/long.csv"
holds 2 "$w" "" "command log 'a\x0ab': cannot open" -- "$sabench" grasp --check --set operator.source=replay --set "operator.log=a"$'\n'"b"

echo "--- 13. a sweep's runs are written by the sweep alone"
# Another run's --out, a video or a report inside a sweep would replace a run the sweep recorded
# (the record then names a configuration its folder no longer holds): refused, the sweep unchanged.
holds 2 "$tmp/sw" "" "--out '$tmp/sw/runs/0000' is inside the sweep '$tmp/sw': its runs are written by sabench sweep alone" -- \
  "${spray[@]}" --mode modulation --out "$tmp/sw/runs/0000"
holds 2 "$tmp/sw" "" "--out '$tmp/sw/extra' is inside the sweep '$tmp/sw'" -- "${spray[@]}" --out "$tmp/sw/extra"
holds 2 "$tmp/sw" "" "--video '$tmp/sw/v.mp4' is inside the sweep '$tmp/sw'" -- "${spray[@]}" --out "$w/v13" --video "$tmp/sw/v.mp4"
holds 2 "$tmp/sw" "" "--out '$tmp/sw/sub' is inside the sweep '$tmp/sw'" -- "$sabench" sweep "$tiny" --out "$tmp/sw/sub"
# The sweep itself still reruns its own runs (the child's --out is the run the sweep started).
rm -rf "$tmp/sw/runs/0001" "$tmp/sw/runs/0001.json"
holds 0 "$w" "" -- "$sabench" sweep "$tiny" --out "$tmp/sw"
cases=$((cases + 1))
[ -s "$tmp/sw/runs/0001/metrics.json" ] && echo "ok: a resumed sweep writes its own run" || fail "the resumed sweep did not rerun run 0001"

echo "--- 14. fifth round (issue 19): one value per key, --check as the run, messages name the user's paths"
# A flag and a --set of its key: refused when they disagree (both spellings named), accepted when they agree.
holds 2 "$w" "" "--mode modulation and --set mode=direct give the key 'mode' two values: give it once" -- \
  "${spray[@]}" --set mode=direct --mode modulation --out "$w/x"
holds 0 "$w" "" -- "${spray[@]}" --check --set mode=direct --mode direct
holds 2 "$w" "" "--trials 3 and --set run.trials=2 give the key 'run.trials' two values" -- "${spray[@]}" --check --set run.trials=2 --trials 3
holds 0 "$w" "" -- "${spray[@]}" --check --set run.trials=3 --trials 3
holds 2 "$w" "" "--log $tmp/log.csv and --set operator.source=gamepad give the key 'operator.source' two values" -- \
  "$sabench" grasp --check --set operator.source=gamepad --log "$tmp/log.csv"
holds 2 "$w" "" "--log $tmp/log.csv and --set operator.log=other.csv give the key 'operator.log' two values" -- \
  "$sabench" grasp --check --set operator.log=other.csv --log "$tmp/log.csv"
holds 2 "$w" "" "--width 64 and --set render.width=32 give the key 'render.width' two values" -- \
  "$sabench" render --scene spray --set render.width=32 --width 64 --height 24 --out "$w/x.png"
holds 0 "$w" x.png -- "$sabench" render --scene spray --set render.width=32 --width 32 --height 24 --out "$w/x.png"
# --check tests what the run needs of the file system: the hidden directory it makes first (made and removed).
holds 1 "$w" "" "--video '/proc/v.mp4': cannot create a file beside it: No such file or directory" -- "${spray[@]}" --check --video /proc/v.mp4
holds 1 "$w" "" "--out '/proc/x': cannot create directory" -- "${spray[@]}" --check --out /proc/x
holds 1 "$w" "" "--out '/sys/x': cannot create directory" -- "$sabench" grasp --check --out /sys/x
holds 0 "$w" "" -- "${spray[@]}" --check --out "$w/new/run" --video "$w/new/v.mp4"
[ -e "$w/new" ] && fail "--check left '$w/new'"
# Messages: a path that cannot be made is named by its own option; a failed write by the user's path
# (never the hidden partial one) and the system's reason.
holds 1 "$w" "" "--video '/proc/a/v.mp4': cannot create directory" -- "${spray[@]}" --check --video /proc/a/v.mp4
holds 1 "$w" "" "--report '/proc/a/x.md': cannot create directory" -- "$sabench" compare "$tmp/F" "$R" --report /proc/a/x.md
holds 1 "$w" "" "cannot write PNG '$w/big.png': libpng: Write Error: File too large" -- \
  bash -c 'trap "" XFSZ; ulimit -f 4; exec "$@"' - "$sabench" render --scene spray --width 320 --height 240 --out "$w/big.png"
holds 1 "$w" "" "cannot write '$w/g/trial_1.csv': File too large" -- \
  bash -c 'trap "" XFSZ; ulimit -f 4; exec "$@"' - "$sabench" grasp --set task.objects=1 --trials 1 --set render.enabled=false --out "$w/g"
# The sweep's run variable opens a sweep only to its own runs while it runs (it holds the lock).
holds 2 "$tmp/sw" "" "--out '$tmp/sw/runs/0000' is inside the sweep '$tmp/sw'" -- \
  env "SABENCH_SWEEP_RUN=$tmp/sw/runs/0000" "${spray[@]}" --out "$tmp/sw/runs/0000"
holds 2 "$tmp/sw" "" "--out '$tmp/sw/runs/0001' is inside the sweep '$tmp/sw'" -- \
  env SABENCH_SWEEP_RUN=/ "${spray[@]}" --out "$tmp/sw/runs/0001"
# Files named as what they are: a command log of comments only, a UTF-16 config.
printf '# sabench command log\n# nothing else\n' >"$tmp/comments.csv"
holds 2 "$w" "" "command log $tmp/comments.csv:2: only comments or blank lines: expected the header" -- "$sabench" grasp --check --log "$tmp/comments.csv"
printf '[task]\npsi = 0.3\n' | iconv -t UTF-16 >"$tmp/u16.toml"
holds 2 "$w" "" "$tmp/u16.toml:1: the file is UTF-16 or binary" -- "${spray[@]}" --check --config "$tmp/u16.toml"

echo "--- 15. sixth round (issue 19): listings that load, one spelling per thing, messages that say what"
# sabench config without an experiment says it is no config file; each experiment's listing loads.
cases=$((cases + 1))
"$sabench" config >"$tmp/all.toml" && "$sabench" config spray >"$tmp/spray_all.toml"
if ! head -n 2 "$tmp/all.toml" | grep -qF "This text is not a config file" || ! grep -qF "sabench config grasp > grasp.toml" "$tmp/all.toml"; then
  fail "sabench config without an experiment: no header saying how to get a config file"
else echo "ok: sabench config without an experiment says to name one"; fi
holds 0 "$w" "" -- "$sabench" spray --check --config "$tmp/spray_all.toml"
"$sabench" config grasp >"$tmp/grasp_all.toml"
holds 0 "$w" "" -- "$sabench" grasp --check --config "$tmp/grasp_all.toml"
# An empty name: the camera's documented meaning (the free camera); a scene has none.
holds 0 "$w" free.png -- "$sabench" render --scene spray --camera '' --width 32 --height 24 --out "$w/free.png"
grep -qF "the free camera" "$tmp/stdout" || fail "render --camera '': $(cat "$tmp/stdout")"
holds 2 "$w" "" "--scene: the path is empty" -- "$sabench" render --scene '' --width 32 --height 24 --out "$w/x.png"
holds 2 "$w" "" "--out: '--' is no path" -- "${spray[@]}" --out --
# merge: one shard given twice, by any spelling.
ln -s "$tmp/sw" "$tmp/sw_link2"
for again in "$tmp/sw" "$tmp/sw/" "$tmp/sw_link2"; do
  holds 2 "$w" "" "merge: '$again' and '$tmp/sw' are the same directory: give each shard once" -- "$sabench" merge "$tmp/sw" "$again" --out "$w/m2"
done
# compare names what changed in a changed sweep.
rm -rf "$tmp/R_changed" && cp -r "$R" "$tmp/R_changed"
python3 - "$tmp/R_changed/tiny/sweep.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["hash"], j["text"] = "0", j["text"].replace('"operator.points" = 20', '"operator.points" = 30')
json.dump(j, open(sys.argv[1], "w"))
PY
cases=$((cases + 1))
"$sabench" compare "$tmp/F" "$tmp/R_changed" >"$tmp/cmp.out" 2>&1
rc=$?
if [ $rc -ne 1 ] || ! grep -qF "line 4 of the sweep file is '\"operator.points\" = 20' in the run, '\"operator.points\" = 30' in the reference" "$tmp/cmp.out"; then
  fail "compare of a changed sweep: exit $rc"$'\n'"$(cat "$tmp/cmp.out")"
else echo "ok: [1] compare of a changed sweep names the line that changed"; fi
# Command-line messages: unexpected arguments in order, an empty one shown.
holds 2 "$w" "" "spray: not expected: 'a' 'b' ''" -- "${spray[@]}" --check a b ''
# A number out of range named as such (was "got string"), in --set and in a file.
holds 2 "$w" "" "--set task.psi=1e999: key 'task.psi': the number 1e999 is out of range for a double" -- "${spray[@]}" --check --set task.psi=1e999
holds 2 "$w" "" "--set run.trials=18446744073709551616: key 'run.trials': the integer 18446744073709551616 is out of range" -- "${spray[@]}" --check --set run.trials=18446744073709551616
printf '[task]\npsi = 1e999\n' >"$tmp/huge_num.toml"
holds 2 "$w" "" "$tmp/huge_num.toml:2: key 'task.psi': the number 1e999 is out of range for a double" -- "${spray[@]}" --check --config "$tmp/huge_num.toml"
# A path key compared as a path: ./x.csv and x.csv are one file.
(cd "$tmp" && holds 0 "$w" "" -- "$sabench" grasp --check --set operator.log=./log.csv --log log.csv) || failures=$((failures + 1))
cases=$((cases + 1))
holds 2 "$w" "" "--log $tmp/log.csv and --set operator.log=$tmp/other.csv give the key 'operator.log' two values" -- \
  "$sabench" grasp --check --set "operator.log=$tmp/other.csv" --log "$tmp/log.csv"
# An error about a very long path keeps its end: what went wrong.
holds 1 "$w" "" "... (" "characters in all) ..." "/x': cannot create directory: No such file or directory" -- \
  "$sabench" sweep "$tiny" --out "/proc/$(printf 'd%.0s/' $(seq 1900))x"
# A file path with a trailing slash names a directory: refused, nothing written (was: w.png written).
holds 2 "$w" "" "--out '$w/w.png/': ends in '/', which names a directory: expected a file path" -- \
  "$sabench" render --scene spray --width 32 --height 24 --out "$w/w.png/"
# An option before the subcommand is named (was: "A subcommand is required").
holds 2 "$w" "" "'--bogus' is not an option of sabench itself (only --help and --version): expected a subcommand first" -- \
  "$sabench" --bogus

echo "--- 16. seventh round (issue 19): paths as the system takes them, compare's columns, merge's inputs, Python"
# A number out of range in a file, shown as written (toml++ drops the sign) with its key; in a sweep file too.
printf '[task]\npsi = -1e999\n' >"$tmp/neg.toml"
holds 2 "$w" "" "$tmp/neg.toml:2: key 'task.psi': the number -1e999 is out of range for a double" -- "${spray[@]}" --check --config "$tmp/neg.toml"
printf 'experiment = "spray"\n[grid]\n"task.psi" = [0.3, -1_0e999]\n' >"$tmp/neg_sweep.toml"
holds 2 "$w" "" "$tmp/neg_sweep.toml:3: key 'grid.task.psi': the number -1_0e999 is out of range" -- "$sabench" sweep "$tmp/neg_sweep.toml" --out "$w/x"
# An output path is measured as the system opens it, absolute: 451 characters from a working
# directory of 3600 are too long (the sweep ran, its runs failed, exit 1); 1200 levels are made (the
# C++ library's create_directories gives up past 1000); a file inside --out has names of at most 255.
deep="$w/deep/$(printf "%0200d/" $(seq 18) | tr 0 e)"
mkdir -p "$deep"
(cd "$deep" && holds 2 "$w" "" "--out 'f" "the path is too long:" "characters as an absolute path (with the working directory): expected at most 3840" -- \
  "$sabench" sweep "$tiny" --out "$(printf 'f%.0s' $(seq 225))/$(printf 'g%.0s' $(seq 225))") || failures=$((failures + 1))
cases=$((cases + 1))
holds 0 "$w" "" -- "${spray[@]}" --check --out "$w/nest/$(printf 'd%.0s/' $(seq 1200))x"
[ -e "$w/nest" ] && fail "--check left '$w/nest'"
holds 2 "$w" "" "--video '$w/v16/" "it has a name of 300 characters" -- "${spray[@]}" --out "$w/v16" --video "$w/v16/$(printf 'n%.0s' $(seq 300))/v.mp4"
# merge takes --quiet as sweep does (no progress lines).
holds 0 "$w" mq -- "$sabench" merge --quiet "$tmp/sw" --out "$w/mq"
[ -s "$tmp/stdout" ] && [ -f "$w/mq/runs.csv" ] || fail "merge --quiet: no merged sweep"
# Paths no output may have: a control character, bytes that are no UTF-8 (a sweep records its
# paths in JSON: it stopped after its first run, exit 1), only blanks, a leading '-' (an option, or
# the value missing), a loop of symbolic links (was exit 1).
holds 2 "$w" "" "--out '$w/a\x0ab': the path holds the control character \x0a: expected a path without one" -- "${spray[@]}" --out "$w/a"$'\n'"b"
holds 2 "$w" "" "--report '$w/r\x09.md': the path holds the control character \x09" -- "$sabench" compare "$tmp/F" "$R" --report "$w/r"$'\t'".md"
holds 2 "$w" "" "--out '$w/s\xff': the path is not valid UTF-8: expected a UTF-8 path (sabench records it in JSON)" -- "$sabench" sweep "$tiny" --out "$w/s"$'\xff'
# ... and the error line shows such a byte as \xNN, never raw (it garbles a terminal; round 7).
cases=$((cases + 1))
if "$sabench" sweep "$tiny" --out "$w/s"$'\xff' 2>&1 >/dev/null | LC_ALL=C grep -q $'\xff'; then
  fail "a byte that is no UTF-8 reached stderr raw"
fi
cp "$tiny" "$tmp/t"$'\xff'".toml"
holds 2 "$w" "" "is not valid UTF-8: expected a UTF-8 path" -- "$sabench" sweep "$tmp/t"$'\xff'".toml" --out "$w/s16"
(cd "$w" && holds 2 "$w" "" "--out '   ': the path is only blanks: expected a path" -- "${spray[@]}" --out '   ') || failures=$((failures + 1))
cases=$((cases + 1))
(cd "$w" && holds 2 "$w" "" "--out: '-x' begins with '-' (another option, or the value missing?): give a path that does not, e.g. './-x'" -- \
  "${spray[@]}" --out -x) || failures=$((failures + 1))
cases=$((cases + 1))
(cd "$w" && holds 2 "$w" "" "--out: '-x.png' begins with '-'" -- "$sabench" render --scene spray --width 32 --height 24 --out=-x.png) || failures=$((failures + 1))
cases=$((cases + 1))
(cd "$w" && holds 2 "$w" "" "--report: '-r.md' begins with '-'" -- "$sabench" compare "$tmp/F" "$R" --report=-r.md) || failures=$((failures + 1))
cases=$((cases + 1))
ln -s loop2 "$tmp/loop1" && ln -s loop1 "$tmp/loop2"
holds 2 "$w" "" "--out '$tmp/loop1/x': '$tmp/loop1' is a loop of symbolic links" -- "${spray[@]}" --check --out "$tmp/loop1/x"
# compare: a column either side lacks is a difference named once (an extra one "matched"); a
# byte-order mark is read; a summary that is no JSON, a sweep.json without its hash, an empty cell named.
csv_edit() {  # csv_edit DIR PYTHON: a copy of F as DIR with PYTHON run over the lines L of its runs.csv
  rm -rf "$1" && cp -r "$tmp/F" "$1"
  /usr/bin/python3 -c "import sys; p = sys.argv[1]; L = open(p, newline='', encoding='utf-8').read().split('\n')[:-1]; $2; open(p, 'w', newline='', encoding='utf-8').write('\n'.join(L) + '\n')" "$1/tiny/runs.csv"
}
differs() {  # differs RUN LINE: compare RUN "$R" exits 1 (a difference) and prints LINE; R unchanged
  local before rc
  cases=$((cases + 1))
  before=$(snap "$R")
  "$sabench" compare "$1" "$R" >"$tmp/cmp16.out" 2>&1
  rc=$?
  if [ $rc -ne 1 ] || ! grep -qF -- "$2" "$tmp/cmp16.out" || [ "$before" != "$(snap "$R")" ]; then
    fail "compare $1: exit $rc, want 1 and '$2'"$'\n'"$(cat "$tmp/cmp16.out")"
  else echo "ok: [1] $2"; fi
}
csv_edit "$tmp/G1" 'L = [l + (",extra" if i == 0 else ",1") for i, l in enumerate(L)]'
differs "$tmp/G1" "- tiny: missing: column 'extra' is in the run's runs.csv, not in the reference's"
csv_edit "$tmp/G2" 'L = [",".join(l.split(",")[:5] + l.split(",")[6:]) for l in L]'
differs "$tmp/G2" "- tiny: missing: column 'acting.avoid_radius_m' is in the reference's runs.csv, not in the run's"
csv_edit "$tmp/G3" 'L[0] = "\ufeff" + L[0]'
holds 0 "$R" "" -- "$sabench" compare "$tmp/G3" "$R"
csv_edit "$tmp/G4" 'c = L[1].split(","); c[4] = ""; L[1] = ",".join(c)'
differs "$tmp/G4" "(reference) vs ''"
rm -rf "$tmp/G5" && cp -r "$tmp/F" "$tmp/G5" && echo 'not json' >"$tmp/G5/tiny/summary_timing.json"
differs "$tmp/G5" "- tiny: missing: the run's summary_timing.json is not what a sweep writes (a JSON object)"
rm -rf "$tmp/G6" && cp -r "$tmp/F" "$tmp/G6" && echo '{"a": 1}' >"$tmp/G6/tiny/sweep.json"
differs "$tmp/G6" "- tiny: missing: the run's sweep.json is not what a sweep writes"
# merge: an input a sweep is writing (its lock held) is refused, and a sweep into an input is
# refused while the merge reads it; a sweep.json edited to another run count (order decided the result).
holds 2 "$tmp/sw" "" "merge: '$tmp/sw' is in use: a sabench sweep or merge is writing into it" -- flock -x "$tmp/sw" "$sabench" merge "$tmp/sw" --out "$w/m16"
holds 2 "$tmp/sw" "" "--out '$tmp/sw' is in use: another sabench sweep or merge is writing into it, or a merge reading it" -- \
  flock -s "$tmp/sw" "$sabench" sweep "$tiny" --out "$tmp/sw"
rm -rf "$tmp/sw_runs3" && cp -r "$tmp/sw" "$tmp/sw_runs3" && sed -i 's/"runs": 2/"runs": 3/' "$tmp/sw_runs3/sweep.json"
holds 2 "$w" "" "merge: '$tmp/sw_runs3/sweep.json' and '$tmp/sw/sweep.json' have the same hash but differ in 'runs' (3, 2)" -- \
  "$sabench" merge "$tmp/sw" "$tmp/sw_runs3" --out "$w/m16"
# A replay whose recorded scene is gone names where the scene came from: the log.
cp "$scenes"/*.xml "$tmp/" && rm -rf "$tmp/rec16"
"$sabench" grasp --set task.objects=1 --trials 1 --set render.enabled=false --set run.time_limit=2 --set "scene=$tmp/grasp.xml" --quiet --out "$tmp/rec16" >/dev/null 2>&1 ||
  fail "the recording for the replay failed"
rm "$tmp/grasp.xml"
holds 2 "$w" "" "command log $tmp/rec16/commands_1.csv (recorded): key 'scene': scene '$tmp/grasp.xml': no such file" -- \
  "$sabench" grasp --log "$tmp/rec16/commands_1.csv" --out "$w/rp16"
# Python: a config, seed or experiment of the wrong kind named (a file name as config gave
# "dictionary update sequence element #0"; seed=1.5 ran seed 1; seed=-1 a pybind11 signature dump);
# a path that is no UTF-8 named (the message was empty).
pymod="$(dirname "$sabench")/python"
if [ -d "$pymod/sabench" ]; then
  py() {  # py EXPR: sabench.EXPR; InputError: its message on stderr, exit 2
    # Under the sanitizers (tests/CMakeLists.txt) the interpreter needs the ASan runtime preloaded.
    # shellcheck disable=SC2086
    (cd "$w" && PYTHONPATH="$pymod" env ${SABENCH_TEST_PYTHON_ENV:-} /usr/bin/python3 -c "import sys, sabench
try: sabench.$1
except sabench.InputError as e: sys.exit(f'{type(e).__name__}: {e}' if str(e) else 'InputError without a message')")
  }
  c16='{"operator.points": 20, "operator.rows": 1, "run.approach_cycles": 5, "render.enabled": False}'
  holds 1 "$w" "" "InputError: config 'missing.toml': expected a dict of config keys" -- py "run('spray', 'missing.toml')"
  holds 1 "$w" "" "InputError: seed 1.5: expected an integer from 0 to 18446744073709551615" -- py "run('spray', $c16, seed=1.5)"
  holds 1 "$w" "" "InputError: seed -1: expected an integer" -- py "run('spray', $c16, seed=-1)"
  holds 1 "$w" "" "InputError: experiment None: expected its name, one of grasp, spray" -- py "run(None, $c16)"
  holds 1 "$w" "" "InputError: --out 'x\\xff': the path is not valid UTF-8" -- py "run('spray', $c16, out=b'x\\xff')"
  holds 1 "$w" "" "InputError: seed 1.5" -- py "GraspEnv('operator', {'task.objects': 1}).reset(seed=1.5)"
  holds 0 "$w" py16 -- py "run('spray', $c16, out=b'py16')"
else
  echo "skip: the Python module is not built"
fi

echo "--- 17. eighth round (issue 19): the scene a log was recorded in, one sabench per sweep, compare's lock, new inputs"
# A replay says before the trials when its scene compiles to another model than the recorded one
# (its digest); a comment added or the same scene unchanged says nothing.
mkdir -p "$tmp/sc17" && cp "$scenes"/*.xml "$tmp/sc17/"
"$sabench" grasp --set task.objects=1 --trials 1 --set render.enabled=false --set run.time_limit=2 --set "scene=$tmp/sc17/grasp.xml" \
  --quiet --out "$tmp/rec17" >/dev/null 2>&1 || fail "the recording for the replay failed"
log17=$tmp/rec17/commands_1.csv
grep -qE '^# sabench scene digest: [0-9a-f]{16}$' "$log17" || fail "the command log records no scene digest: $(head -n 5 "$log17")"
replay_says() {  # replay_says WHAT PATTERN|'' : grasp --check --log of the recording warns PATTERN (or nothing)
  cases=$((cases + 1))
  local err rc
  err=$("$sabench" grasp --check --log "$log17" 2>&1 >/dev/null)
  rc=$?
  if [ $rc -ne 0 ]; then fail "$1: exit $rc: $err"
  elif [ -z "$2" ] && [ -n "$err" ]; then fail "$1: a warning: $err"
  elif [ -n "$2" ] && ! grep -qF -- "$2" <<<"$err"; then fail "$1: no '$2': $err"
  else echo "ok: [0] $1"; fi
}
replay_says "a replay in the scene it was recorded in says nothing" ""
echo '<!-- a note -->' >>"$tmp/sc17/grasp.xml"
replay_says "a comment added to the scene changes no model: nothing said" ""
sed -i 's|name="obstacle_1" type="box" size="0.02 0.02 0.09" pos="0.52 |name="obstacle_1" type="box" size="0.02 0.02 0.09" pos="0.53 |' "$tmp/sc17/grasp.xml"
replay_says "a geom moved by 1 cm: the scene named, both digests" \
  "warning: replay of $log17: scene '$tmp/sc17/grasp.xml' differs from the one the log was recorded in (scene digest "
# ... before the work: the warning is the first line, and the replay runs (exit 0).
cases=$((cases + 1))
"$sabench" grasp --log "$log17" --quiet --out "$w/rp17" >"$tmp/rp17.out" 2>"$tmp/rp17.err"
rc=$?
if [ $rc -ne 0 ] || ! head -n 1 "$tmp/rp17.err" | grep -qF "differs from the one the log was recorded in"; then
  fail "replay in a changed scene: exit $rc: $(cat "$tmp/rp17.err")"
else echo "ok: [0] the replay in a changed scene warns first, then runs"; fi
sed 's/^# sabench scene digest: .*/# sabench scene digest: xyz/' "$log17" >"$tmp/bad_digest.csv"
holds 2 "$w" "" "command log $tmp/bad_digest.csv:4: '# sabench scene digest:' is followed by 'xyz': expected 16 hex digits" -- \
  "$sabench" grasp --check --log "$tmp/bad_digest.csv"
# The runs of one sweep come from one sabench: a record of another git revision is refused in a
# resume and in a merge (naming the record and both); a rebuild of the same revision (another
# compiler, host, local changes) resumes.
rev0=0000000000000000000000000000000000000000
rm -rf "$tmp/sw17" && cp -r "$tmp/sw" "$tmp/sw17" && sed -i "s/\"git_revision\": \"[^\"]*\"/\"git_revision\": \"$rev0\"/" "$tmp/sw17/runs/0001.json"
holds 2 "$tmp/sw17" "" "--out '$tmp/sw17' holds runs of another sabench: '$tmp/sw17/runs/0001.json' was recorded by sabench" \
  "at git revision $rev0, this is sabench" "pass --fresh to run them all again with this one" -- "$sabench" sweep "$tiny" --out "$tmp/sw17"
rm -rf "$tmp/sw17a" "$tmp/sw17b" && cp -r "$tmp/sw" "$tmp/sw17a" && cp -r "$tmp/sw17" "$tmp/sw17b"
rm -r "$tmp/sw17a/runs/0001" "$tmp/sw17a/runs/0001.json" "$tmp/sw17b/runs/0000" "$tmp/sw17b/runs/0000.json"
holds 2 "$w" "" "merge: '$tmp/sw17b/runs/0001.json' was recorded by sabench" "at git revision $rev0, '$tmp/sw17a/runs/0000.json' by sabench" \
  "the runs of one sweep come from one sabench" -- "$sabench" merge "$tmp/sw17a" "$tmp/sw17b" --out "$w/m17"
rm -rf "$tmp/sw17c" && cp -r "$tmp/sw" "$tmp/sw17c"
sed -i -e 's/"git_dirty": [a-z]*/"git_dirty": true/' -e 's/"compiler": "[^"]*"/"compiler": "clang 14"/' -e 's/"host": "[^"]*"/"host": "elsewhere"/' "$tmp/sw17c/runs/0001.json"
holds 0 "$tmp/sw17c/runs" "" -- "$sabench" sweep "$tiny" --out "$tmp/sw17c"
# compare reads a sweep under its lock, as merge does: a sweep still writing is refused, and
# --update changes nothing.
holds 2 "$R" "" "compare: '$tmp/F/tiny' is in use: a sabench sweep or merge is writing into it" -- flock -x "$tmp/F/tiny" "$sabench" compare "$tmp/F" "$R"
holds 2 "$R" "" "compare: '$tmp/F/tiny' is in use" -- flock -x "$tmp/F/tiny" "$sabench" compare "$tmp/F" "$R" --update
# One value per key on the command line: two --set of one key with two values (the last won), or a
# table dropping a key another --set gave; the same value twice is one. A sweep's [base] key that its
# grid sets is passed once.
holds 2 "$w" "" "--set task.psi=0.3 and --set task.psi=0.2 give the key 'task.psi' two values: give it once" -- \
  "${spray[@]}" --check --set task.psi=0.2 --set task.psi=0.3
holds 0 "$w" "" -- "${spray[@]}" --check --set task.psi=0.2 --set task.psi=0.2
holds 2 "$w" "" "--set task={psi=0.2} replaces the key 'task.standoff' that --set task.standoff=0.3 gives: give each key once" -- \
  "${spray[@]}" --check --set task.standoff=0.3 --set 'task={psi=0.2}'
sed 's/^\[base\]$/&\nmode = "constraint"/' "$tiny" >"$tmp/base17.toml"
holds 0 "$w" bg17 -- "$sabench" sweep "$tmp/base17.toml" --out "$w/bg17" --quiet
[ "$(grep -o -- 'mode=' "$w/bg17/runs/0000.json" | wc -l)" = 1 ] || fail "a [base] key the grid sets was passed twice: $(grep command "$w/bg17/runs/0000.json")"
# A sweep's config file: a comment added there is the same sweep (it was refused as another); an edited
# value is refused naming the file.
printf '[task]\npsi = 0.25\n' >"$tmp/cfg17.toml"
printf 'experiment = "spray"\nconfig = "cfg17.toml"\n[base]\n"render.enabled" = false\n"operator.points" = 20\n"operator.rows" = 1\n"run.approach_cycles" = 5\n' >"$tmp/cs17.toml"
"$sabench" sweep "$tmp/cs17.toml" --out "$tmp/cs17" --quiet >/dev/null 2>&1 || fail "the sweep with a config file failed"
printf '# tuned\n[task]\npsi = 0.25  # as before\n' >"$tmp/cfg17.toml"
holds 0 "$tmp/cs17/runs" "" -- "$sabench" sweep "$tmp/cs17.toml" --out "$tmp/cs17" --quiet
printf '[task]\npsi = 0.3\n' >"$tmp/cfg17.toml"
holds 2 "$tmp/cs17" "" "(its text is the same: the config file it names, '$tmp/cfg17.toml', changed)" -- "$sabench" sweep "$tmp/cs17.toml" --out "$tmp/cs17"
# A relative output path with the working directory deleted (output_parents_make looped for ever).
mkdir "$tmp/gone17"
(cd "$tmp/gone17" && rmdir "$tmp/gone17" &&
  holds 2 "$w" "" "--out 'x': a relative path, and the working directory cannot be found" "give an absolute path" -- timeout 60 "${spray[@]}" --out x) ||
  failures=$((failures + 1))
cases=$((cases + 1))
# A grasping run's trial seeds seed + n - 1 stay within 2^64 - 1 (trial 2 of 2^64 - 1 wrapped to 0).
holds 2 "$w" "" "seed 18446744073709551615 with 2 trials: trial n has seed + n - 1, past 2^64 - 1; expected a seed of at most 18446744073709551614" -- \
  "$sabench" grasp --check --seed 18446744073709551615 --trials 2
# A reference that cannot be replaced is named as the reference (was --out); it stays as it was.
rm -rf "$tmp/R17" && cp -r "$R" "$tmp/R17"
if chattr +i "$tmp/R17" 2>/dev/null; then
  holds 1 "$tmp/R17" "" "the reference '$tmp/R17': cannot replace the old results" "it is as it was" -- "$sabench" compare "$tmp/F" "$tmp/R17" --update
  chattr -i "$tmp/R17"
else
  echo "skip: chattr +i is not available here"
fi
# SIGTERM during a merge into a new directory: it stops between two runs, says so, and leaves nothing
# (a half-merged directory and a hidden copy stayed, exit 143 without a word).
rm -rf "$tmp/sw17m" && cp -r "$tmp/sw" "$tmp/sw17m" && mkdir "$tmp/sw17m/runs/0001/many"
(cd "$tmp/sw17m/runs/0001/many" && seq 20000 | xargs touch)
before=$(snap "$w")
env --default-signal=TERM "$sabench" merge "$tmp/sw17m" --out "$w/m17" >/dev/null 2>"$tmp/m17.err" &
signal_after TERM 30 $! exists "$w/m17/runs/0000.json"
stopped $? 143 "$tmp/m17.err" "sabench: interrupted by SIGTERM: the merge stopped between two runs; --out '$w/m17' was new and is removed" \
  "SIGTERM during a merge: no half-merged directory"
# Python: a step after close waited for ever; an action, a seat, an out or an arbiter function of the
# wrong kind is an InputError naming it (numpy's words, pybind11's signature dump).
if [ -d "$pymod/sabench" ]; then
  g17='GraspEnv("operator", {"task.objects": 1, "run.time_limit": 2})'
  printf 'import sys, sabench\ne = sabench.%s\ne.reset(seed=1)\ne.close()\ntry:\n    e.step([0, 0, 0, 0])\nexcept sabench.InputError as x:\n    sys.exit(f"InputError: {x}")\n' \
    "$g17" >"$tmp/closed17.py"
  # shellcheck disable=SC2086
  holds 1 "$w" "" "InputError: step: no episode (none was started, or close ended it): call reset first" -- \
    env PYTHONPATH="$pymod" ${SABENCH_TEST_PYTHON_ENV:-} timeout 60 /usr/bin/python3 "$tmp/closed17.py"
  holds 1 "$w" "" "InputError: step: action 'abcd' is not 4 numbers" -- py "$g17.step('abcd')"
  holds 1 "$w" "" "InputError: seat None: expected its name (a str)" -- py "GraspEnv(None, {})"
  holds 1 "$w" "" "InputError: out 3: expected a path (str, bytes or pathlib.Path)" -- py "run('spray', $c16, out=3)"
  holds 1 "$w" "" "InputError: register_arbiter: fn 3: expected a function of ArbiterInput" -- py "register_arbiter('mine', 3)"
fi

echo "--- 18. ninth round (issue 19): a signal after compare --update's swap, a closed stdout, new inputs"
# A signal at any moment of compare --update --report: either nothing changed (the reference as it
# was, no report) or the new reference and its report are both in place and said so (stdout's line,
# or the signal's line); never the new reference alone, nor without a word (round 8: exit 143, the
# report lost). The old reference's 20000 files make the time after the swap (their removal) long.
rm -rf "$tmp/R18" && cp -r "$R" "$tmp/R18" && mkdir "$tmp/R18/microbench" && (cd "$tmp/R18/microbench" && seq 20000 | xargs touch)
t0=$(date +%s%N)
"$sabench" compare "$tmp/F" "$tmp/R18" --update --report "$tmp/rep18.md" >/dev/null 2>&1 || fail "compare --update of R18 failed"
ms=$((($(date +%s%N) - t0) / 1000000))
declare -A ended=()
for sig in TERM INT HUP; do
  for pct in 15 35 50 65 80 95; do
    cases=$((cases + 1))
    rm -f "$tmp/rep18.md"
    ino=$(stat -c %i "$tmp/R18")
    env --default-signal="$sig" "$sabench" compare "$tmp/F" "$tmp/R18" --update --report "$tmp/rep18.md" >"$tmp/u18.out" 2>"$tmp/u18.err" &
    pid=$!
    sleep "$(printf '%d.%03d' $((ms * pct / 100000)) $((ms * pct / 100 % 1000)))"
    kill -"$sig" $pid 2>/dev/null
    wait $pid
    rc=$?
    what="SIG$sig at $pct% of ${ms} ms: exit $rc"
    left=$(find "$tmp" -maxdepth 1 -name '.R18.*' -o -maxdepth 1 -name '.rep18.md.*')
    if [ "$(stat -c %i "$tmp/R18")" = "$ino" ]; then
      if [ -e "$tmp/rep18.md" ] || [ $rc -eq 0 ] || grep -qF "was complete" "$tmp/u18.err" || grep -qF "is now the reference" "$tmp/u18.out"; then
        fail "$what, the reference as it was, but: report $(ls "$tmp/rep18.md" 2>/dev/null), $(cat "$tmp/u18.err")"
        continue
      fi
      ended[unchanged]=$((${ended[unchanged]:-0} + 1))
    # Said: stdout's line comes before a signal can act; the signal's own line only if it came while
    # the update's outputs were alive (under ASan one came after, in the old reference's removal).
    elif [ ! -s "$tmp/rep18.md" ] || ! grep -qF "is now the reference" "$tmp/u18.out"; then
      fail "$what, the reference updated, but: report $(ls "$tmp/rep18.md" 2>/dev/null), $(cat "$tmp/u18.out" "$tmp/u18.err")"
      continue
    else
      ended[updated]=$((${ended[updated]:-0} + 1))
    fi
    [ -z "$left" ] || fail "$what: left $left"
  done
done
echo "ok: compare --update --report under SIGTERM, SIGINT, SIGHUP at 6 moments: ${ended[unchanged]:-0} left all as it was, ${ended[updated]:-0} updated both and said so"
# A closed stdout (>&-): grasp said "cannot write to standard output" without the reason (its trial
# line's failed write came first), spray with it; the same for a full disk. Both keep their results.
g18=(--set task.objects=1 --trials 1 --set render.enabled=false --set run.time_limit=2 --quiet)
holds 1 "$w" g18 "sabench: error: cannot write to standard output: Bad file descriptor" -- bash -c 'exec "$@" >&-' - "$sabench" grasp "${g18[@]}" --out "$w/g18"
[ -s "$w/g18/metrics.json" ] || fail "grasp >&-: the results are gone"
holds 1 "$w" s18 "sabench: error: cannot write to standard output: Bad file descriptor" -- bash -c 'exec "$@" >&-' - "${spray[@]}" --out "$w/s18"
[ -s "$w/s18/metrics.json" ] || fail "spray >&-: the results are gone"
holds 1 "$w" g18 "sabench: error: cannot write to standard output: No space left on device" -- bash -c 'exec "$@" >/dev/full' - "$sabench" grasp "${g18[@]}" --out "$w/g18"

# The command line as a new user types it: `help`, an option twice (CLI11's "At Most 1 required but
# received 2"), an empty value ("1 required TEXT:FILE:FILE:FILE missing"), arguments after "--"
# (listed as nothing), an option mistyped (no suggestion), no subcommand ("A subcommand is required").
holds 0 "$w" "" -- "$sabench" help spray
grep -q "Usage: .*spray \[OPTIONS\]" "$tmp/stdout" || fail "sabench help spray: $(head -n 3 "$tmp/stdout")"
holds 2 "$w" "" "'nope' is not a subcommand" -- "$sabench" help nope
holds 2 "$w" "" "--out is given 2 times ('$w/a18', '$w/b18'): give it once" -- "${spray[@]}" --out "$w/a18" --out "$w/b18"
holds 2 "$w" "" "--config: the value is missing: give one after it" -- "${spray[@]}" --check --config=
holds 2 "$w" "" "spray: not expected: 'extra'" -- "${spray[@]}" --check -- extra
holds 2 "$w" "" "spray: not expected: '--checkk' (did you mean --check?)" -- "${spray[@]}" --checkk
holds 2 "$w" "" "expected a subcommand, one of compare, config" -- "$sabench"
# A string grid value with a comma, a quote and a tab: runs.csv holds the value itself (it showed the
# TOML escapes, a,b\"c); a number listed twice by another spelling is refused (two identical runs).
mkdir -p "$tmp/sc 18,\"q" && cp "$scenes"/*.xml "$tmp/sc 18,\"q/"
/usr/bin/python3 - "$tmp/sc 18,\"q/spray.xml" "$tmp/esc18.toml" <<'PY'
import sys
scene = sys.argv[1].replace("\\", "\\\\").replace('"', '\\"')
open(sys.argv[2], "w").write('experiment = "spray"\n[base]\n"render.enabled" = false\n"operator.points" = 20\n'
                             '"operator.rows" = 1\n"run.approach_cycles" = 5\n[grid]\nscene = ["%s"]\n'
                             '"render.camera" = ["a,b\\"c\\td"]\n' % scene)
PY
holds 0 "$w" esc18 -- "$sabench" sweep "$tmp/esc18.toml" --out "$w/esc18" --quiet
cases=$((cases + 1))
if ! /usr/bin/python3 - "$w/esc18/runs.csv" "$tmp/sc 18,\"q/spray.xml" <<'PY'
import csv, sys
r = list(csv.DictReader(open(sys.argv[1], newline="", encoding="utf-8")))
assert [(x["scene"], x["render.camera"]) for x in r] == [(sys.argv[2], 'a,b"c\td')], r[0]["scene"]
PY
then fail "runs.csv does not hold the grid's string values as given"; else echo "ok: runs.csv holds a scene path a,b\"c and a camera name with a tab as they are"; fi
for twice in '[1, 1.0]' '[0.0, -0.0]'; do
  sed "s/^mode = .*/\"modulation.beta_0\" = $twice/" "$tiny" >"$tmp/twice18.toml"
  holds 2 "$w" "" "key 'grid.modulation.beta_0': value" "is listed twice" -- "$sabench" sweep "$tmp/twice18.toml" --out "$w/x"
done
# compare's table: a '|' in a sweep's folder name split the row of the report.
rm -rf "$tmp/FP18" "$tmp/RP18" && mkdir "$tmp/FP18" && cp -r "$tmp/sw" "$tmp/FP18/a|b"
"$sabench" compare "$tmp/FP18" "$tmp/RP18" --update >/dev/null 2>&1 || fail "compare --update of FP18"
holds 0 "$w" "" -- "$sabench" compare "$tmp/FP18" "$tmp/RP18"
grep -qF '| a\|b | compared |' "$tmp/stdout" || fail "a '|' in a sweep's name: $(grep compared "$tmp/stdout")"
# A file there that cannot be read (no permission; as another user, root reads everything): named
# with the system's reason. A sweep file was "missing required key 'experiment'" (read as empty), a
# config "cannot open file", a scene MuJoCo's XML_ERROR_FILE_NOT_FOUND.
if command -v setpriv >/dev/null && [ "$(id -u)" = 0 ]; then
  nobody=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  mkdir -p "$tmp/np18" && chmod 755 "$tmp" && cp "$tiny" "$tmp/np18/t.toml" && printf '[task]\npsi = 0.3\n' >"$tmp/np18/c.toml" &&
    cp "$scenes"/*.xml "$tmp/np18/" && chmod 000 "$tmp/np18/t.toml" "$tmp/np18/c.toml" "$tmp/np18/spray.xml"
  holds 2 "$w" "" "cannot read '$tmp/np18/t.toml': Permission denied" -- "${nobody[@]}" "$sabench" sweep "$tmp/np18/t.toml" --out "$tmp/np18/x"
  holds 2 "$w" "" "config '$tmp/np18/c.toml': cannot open file: Permission denied" -- "${nobody[@]}" "$sabench" spray --check --config "$tmp/np18/c.toml"
  holds 2 "$w" "" "key 'scene': scene '$tmp/np18/spray.xml': cannot read: Permission denied" -- \
    "${nobody[@]}" "$sabench" spray --check --set "scene=$tmp/np18/spray.xml"
else
  echo "skip: no setpriv, or not root"
fi
# A reader gone (| head) and a file past ulimit -f: a failed write with its reason, exit 1, the
# results kept; SIGPIPE and SIGXFSZ killed the run mid-way and left its hidden partial directory.
g18b=(--set task.objects=1 --trials 2 --set render.enabled=false --set run.time_limit=2 --quiet)
holds 1 "$w" g18p "cannot write to standard output: Broken pipe" -- bash -c '"$@" | head -c 1 >/dev/null; exit "${PIPESTATUS[0]}"' - "$sabench" grasp "${g18b[@]}" --out "$w/g18p"
[ -s "$w/g18p/trial_2.csv" ] || fail "grasp | head: the second trial's results are missing"
holds 1 "$w" "" "cannot write '$w/g18f/trial_1.csv': File too large" -- bash -c 'ulimit -f 4; exec "$@"' - "$sabench" grasp "${g18b[@]}" --out "$w/g18f"
# The other signals whose default ends the process: the partial directory removed, one line (it
# stayed, without a word).
for sig in QUIT USR1; do
  before=$(snap "$w")
  env --default-signal="$sig" "$sabench" spray --set render.enabled=false --out "$w/res" >/dev/null 2>"$tmp/sig18.err" &
  pid=$!
  for _ in $(seq 600); do exists "$w/.res.partial-*" && break; sleep 0.1; done
  sleep 0.3  # past output_writable_check's own hidden directory: the run's
  kill -"$sig" $pid
  wait $pid
  rc=$?
  stopped $rc $((128 + $(kill -l "$sig"))) "$tmp/sig18.err" "sabench: interrupted by SIG$sig: the partial results were removed, --out '$w/res' is as it was" \
    "SIG$sig during a run: partial directory removed, the old result as it was"
done
# Memory and stack limits: std::bad_alloc said as such (it was "std::bad_alloc"); a stack limit
# too small was SIGSEGV: raised where the hard limit allows, else refused before anything runs.
# (Not under ASan: its shadow memory and its deeper frames need more of both.)
if [ -z "${ASAN_OPTIONS:-}" ]; then
  holds 1 "$w" "" "out of memory: an allocation failed (std::bad_alloc)" -- \
    bash -c 'ulimit -v 400000; exec "$@"' - "$sabench" spray --check --set operator.points=10000000 --set render.enabled=false
  holds 1 "$w" "" "the stack limit is 64 KiB (ulimit -s): expected at least 256 KiB" -- bash -c 'ulimit -s 64; exec "$@"' - "${spray[@]}" --out "$w/st18"
  holds 0 "$w" st18 -- bash -c 'ulimit -S -s 64; exec "$@"' - "$sabench" spray --set operator.points=20 --set operator.rows=1 \
    --set run.approach_cycles=5 --out "$w/st18"  # rendering: the deepest calls
fi
# One compare --update at a time, and none while a compare reads the reference (two at once: the
# last won, or the other failed with "cannot copy ...: No such file or directory").
holds 2 "$R" "" "compare: the reference '$R' is in use: another sabench compare --update is replacing it, or a compare reading it" -- \
  flock -s "$R" "$sabench" compare "$tmp/F" "$R" --update
holds 2 "$R" "" "compare: the reference '$R' is in use: another sabench compare --update is replacing it; wait" -- \
  flock -x "$R" "$sabench" compare "$tmp/F" "$R"
# A sweep's child killed (SIGKILL): the run failed, and its hidden partial directory is gone at once.
rm -rf "$tmp/k18"
"$sabench" sweep "$tmp/long.toml" --jobs 1 --out "$tmp/k18" >/dev/null 2>"$tmp/k18.err" &
pid=$!
child=
for _ in $(seq 600); do
  child=$(pgrep -P $pid | head -n 1)
  [ -n "$child" ] && exists "$tmp/k18/runs/.0000.partial-*" && break
  sleep 0.1
done
kill -KILL "$child"
wait $pid
rc=$?
cases=$((cases + 1))
if [ $rc -ne 1 ] || ! grep -qF "run 0000 failed: killed by signal 9" "$tmp/k18.err" || exists "$tmp/k18/runs/.*partial-*"; then
  fail "a sweep's child killed: exit $rc, $(cat "$tmp/k18.err"), left $(ls -a "$tmp/k18/runs")"
else echo "ok: [1] a sweep's child killed by SIGKILL: the run failed, no hidden partial directory left"; fi
# Python: two threads in one environment (one step waited for ever), a step in a child forked after
# reset (for ever), a complex or 2-D action (read as its real part, flat), Ctrl-C in sabench.run (the
# job ran on with its partial directory removed and failed writing), a runs.csv cut off (loaded with NaN).
if [ -d "$pymod/sabench" ]; then
  pyrun() {  # pyrun FILE: the script under the module, its InputError as one line, exit 2
    # shellcheck disable=SC2086
    env PYTHONPATH="$pymod" ${SABENCH_TEST_PYTHON_ENV:-} timeout 120 /usr/bin/python3 "$1"
  }
  pyrun_c() {  # pyrun_c CODE: the code under the module; an exception as one line "Type: message", exit 1
    # shellcheck disable=SC2086
    env PYTHONPATH="$pymod" ${SABENCH_TEST_PYTHON_ENV:-} timeout 120 /usr/bin/python3 -c "import sys
try: exec(sys.argv[1])
except Exception as e: sys.exit(f'{type(e).__name__}: {e}')" "$1"
  }
  cat >"$tmp/thr18.py" <<PY
import sys, threading, sabench
e = sabench.$g17
e.reset(seed=1)
err = []
def steps():
    try:
        for _ in range(30): e.step([0.1, 0, 0, 0])
    except sabench.InputError as x: err.append(str(x))
ts = [threading.Thread(target=steps) for _ in range(4)]
[t.start() for t in ts]; [t.join() for t in ts]
sys.exit(f"InputError: {next((x for x in err if 'in use' in x), err[0])}" if err else 0)
PY
  holds 1 "$w" "" "InputError: step: the environment is in use by another thread's call: one call at a time" -- pyrun "$tmp/thr18.py"
  cat >"$tmp/fork18.py" <<PY
import os, sys, sabench
e = sabench.$g17
e.reset(seed=1)
pid = os.fork()
if pid == 0:
    try: e.step([0, 0, 0, 0])
    except sabench.InputError as x: print(f"InputError: {x}", file=sys.stderr); os._exit(1)
    os._exit(0)
sys.exit(os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1]))
PY
  holds 1 "$w" "" "InputError: step: this environment's episode runs in process" "make a new environment here" -- pyrun "$tmp/fork18.py"
  holds 1 "$w" "" "InputError: step: action" "of complex128 shape (4,): expected a flat list or array of real numbers" -- py "$g17.step([1j, 0, 0, 0])"
  late18=3  # the whole run takes 6.5 s: a KeyboardInterrupt only after it is 5 s late (ASan: 10 times slower)
  [ -n "${ASAN_OPTIONS:-}" ] && late18=20
  cat >"$tmp/int18.py" <<PY
import os, subprocess, sys, time, sabench
# From another process, as a terminal's Ctrl-C: a Python thread would wait for the GIL the run holds.
subprocess.Popen(["sh", "-c", f"sleep 1.5; kill -INT {os.getpid()}"])
sent = time.time() + 1.5
try:
    sabench.run("spray", {"operator.points": 3000, "operator.rows": 4, "render.enabled": False}, out="$w/py18")
except KeyboardInterrupt:
    late = time.time() - sent
    sys.exit(0 if late < $late18 else f"KeyboardInterrupt {late:.1f} s after the signal")
sys.exit("the run was not interrupted")
PY
  holds 0 "$w" "" -- pyrun "$tmp/int18.py"
  rm -rf "$tmp/cut18" && cp -r "$tmp/sw" "$tmp/cut18" && head -c -200 "$tmp/sw/runs.csv" >"$tmp/cut18/runs.csv"
  holds 1 "$w" "" "InputError: $tmp/cut18/runs.csv: row 3 has" "of the header's" "cells: cut off" -- py "load('$tmp/cut18')"
fi

echo "--- 19. tenth round (issue 19): a scene edited while a sweep runs, the stop signals of a sweep, one writer of a new path"
# A scene file edited while one session of a sweep runs (a geom moved 1 cm after run 0000): the
# runs after it ran another model under the sweep's hash, found only at the next resume.
rm -rf "$tmp/scn19" "$tmp/sw19" && mkdir "$tmp/scn19" && cp "$scenes"/*.xml "$tmp/scn19/"
printf 'experiment = "spray"\nrepetitions = 4\njobs = 1\n[base]\nscene = "%s"\n"operator.points" = 150\n"operator.rows" = 1\n"run.approach_cycles" = 5\n"render.enabled" = false\n' \
  "$tmp/scn19/spray.xml" >"$tmp/sw19.toml"
(
  for _ in $(seq 60000); do exists "$tmp/sw19/runs/0000.json" && break; sleep 0.01; done
  sed -i 's/name="pedestal" type="cylinder" size="0.12 0.245" pos="0 0 0.245"/name="pedestal" type="cylinder" size="0.12 0.245" pos="0.01 0 0.245"/' "$tmp/scn19/spray.xml"
) &
editor=$!
holds 2 "$w" "" "sweep: the scene '$tmp/scn19/spray.xml' changed while the sweep ran" "was not recorded" "kept in $tmp/sw19" \
  -- "$sabench" sweep "$tmp/sw19.toml" --out "$tmp/sw19" --quiet
wait $editor
cases=$((cases + 1))
if ! exists "$tmp/sw19/runs/0000.json" || exists "$tmp/sw19/runs/0003.json" || exists "$tmp/sw19/runs/.*partial-*"; then
  fail "the sweep whose scene changed kept: $(ls -a "$tmp/sw19/runs")"
else echo "ok: a scene edited during a sweep: the run that compiled it not recorded, the ones before kept"; fi
cp "$scenes/spray.xml" "$tmp/scn19/spray.xml"
holds 0 "$w" "" -- "$sabench" sweep "$tmp/sw19.toml" --out "$tmp/sw19" --quiet
[ "$(grep -c '^000[0-3],ok,' "$tmp/sw19/runs.csv")" -eq 4 ] || fail "the resumed sweep after the scene was restored: $(cut -c1-40 "$tmp/sw19/runs.csv")"
# The stop signals of a sweep are the single run's: SIGUSR1 (and SIGQUIT, ...) killed it by their
# default action, its run in progress left as a hidden directory. An ignored SIGHUP (nohup) stays
# ignored: it stopped the sweep.
rm -rf "$tmp/sw19s"
before=$(snap "$w")
"$sabench" sweep "$tmp/sw19.toml" --out "$tmp/sw19s" >/dev/null 2>"$tmp/sw19s.err" &
signal_after USR1 600 $! exists "$tmp/sw19s/runs/0000.json"
stopped $? 138 "$tmp/sw19s.err" "sabench: interrupted by SIGUSR1: " "SIGUSR1 during a sweep: it stops as under SIGTERM"
cases=$((cases + 1))
if exists "$tmp/sw19s/runs/.*partial-*" || ! grep -qF "Resume with: sabench sweep $tmp/sw19.toml --out $tmp/sw19s" "$tmp/sw19s.err"; then
  fail "SIGUSR1 during a sweep left $(ls -a "$tmp/sw19s/runs"); $(cat "$tmp/sw19s.err")"
else echo "ok: SIGUSR1 during a sweep: no partial directory, the resume named"; fi
holds 0 "$w" "" -- "$sabench" sweep "$tmp/sw19.toml" --out "$tmp/sw19s" --quiet
rm -rf "$tmp/sw19h"
env --ignore-signal=HUP "$sabench" sweep "$tmp/sw19.toml" --out "$tmp/sw19h" --quiet >/dev/null 2>"$tmp/sw19h.err" &
signal_after HUP 600 $! exists "$tmp/sw19h/runs/0000.json"
rc=$?
cases=$((cases + 1))
if [ $rc -ne 0 ] || [ "$(grep -c ',ok,' "$tmp/sw19h/runs.csv" 2>/dev/null)" -ne 4 ]; then
  fail "a sweep under nohup got SIGHUP: exit $rc, $(cat "$tmp/sw19h.err")"
else echo "ok: [0] a sweep with SIGHUP ignored (nohup) runs on through a hangup"; fi
# A sweep file or its config given as a descriptor: recorded by that name, a resume read stdin again.
holds 2 "$w" "" "sweep file '/dev/stdin' names a file descriptor, not a file" "give the file's own path" -- \
  bash -c 'exec "$@" <"$0"' "$tiny" "$sabench" sweep /dev/stdin --out "$tmp/sw19d"
printf 'experiment = "spray"\nconfig = "/dev/stdin"\n[grid]\nmode = ["direct"]\n' >"$tmp/sw19c.toml"
holds 2 "$w" "" "$tmp/sw19c.toml:2: key 'config': '/dev/stdin' names a file descriptor, not a file" -- \
  bash -c 'exec "$@" <"$0"' "$w/d/cfg.toml" "$sabench" sweep "$tmp/sw19c.toml" --out "$tmp/sw19d"
# A near name is offered only when it is near: sweep --check suggested "--help, --quick".
holds 2 "$w" "" "sweep: not expected: '--check' (see --help)" -- "$sabench" sweep "$tiny" --check
# scripts/make-figures under the rule of every writer: a user's REPORT.md in OUT was overwritten
# (exit 0), a figure set was half written on an error or a signal, a corrupt figure_data.json drew
# the figures without it (exit 0, nothing said), a runs.csv cut off gave a traceback.
mf="$here/../scripts/make-figures"
rm -rf "$tmp/mf19" && mkdir -p "$tmp/mf19/root" "$w/mf" && cp -r "$here/../results/fig6" "$tmp/mf19/root/"
echo '# my report' >"$w/mf/REPORT.md"
holds 2 "$w" "" "scripts/make-figures: error: '$w/mf/REPORT.md' exists and is not a report make-figures wrote" -- \
  /usr/bin/python3 "$mf" "$tmp/mf19/root" "$w/mf"
rm "$w/mf/REPORT.md" && mkdir "$w/mf/figures" && echo 'mine' >"$w/mf/figures/notes.txt"
holds 2 "$w" "" "'$w/mf/figures' holds 'notes.txt', which is not a PNG make-figures wrote" -- \
  /usr/bin/python3 "$mf" "$tmp/mf19/root" "$w/mf"
rm -r "$w/mf/figures" && ln -s "$w/d/thesis.tex" "$w/mf/REPORT.md"
holds 2 "$w" "" "'$w/mf/REPORT.md' exists and is not a report make-figures wrote" -- \
  /usr/bin/python3 "$mf" "$tmp/mf19/root" "$w/mf"
rm "$w/mf/REPORT.md"
holds 0 "$w" mf -- /usr/bin/python3 "$mf" "$tmp/mf19/root" "$w/mf"
[ -f "$w/mf/REPORT.md" ] && [ -f "$w/mf/figures/fig6.png" ] && [ "$(ls -A "$w/mf" | wc -l)" -eq 2 ] || fail "make-figures wrote $(ls -A "$w/mf")"
holds 0 "$w" mf -- /usr/bin/python3 "$mf" "$tmp/mf19/root" "$w/mf"  # its own output is replaced
cp -r "$tmp/mf19/root" "$tmp/mf19/bad" && echo '{bad' >"$tmp/mf19/bad/fig6/figure_data.json"
holds 2 "$w" "" "scripts/make-figures: error: $tmp/mf19/bad/fig6/figure_data.json: not JSON" -- \
  /usr/bin/python3 "$mf" "$tmp/mf19/bad" "$w/mf_new"
cp "$tmp/mf19/root/fig6/figure_data.json" "$tmp/mf19/bad/fig6/" && head -c -300 "$tmp/mf19/root/fig6/runs.csv" >"$tmp/mf19/bad/fig6/runs.csv"
holds 2 "$w" "" "scripts/make-figures: error: $tmp/mf19/bad/fig6/runs.csv: row" "cells: cut off or edited" -- \
  /usr/bin/python3 "$mf" "$tmp/mf19/bad" "$w/mf"
for sig in TERM INT; do
  before=$(snap "$w")
  env --default-signal=INT /usr/bin/python3 "$mf" "$tmp/mf19/root" "$w/mf" >/dev/null 2>"$tmp/mf19.err" &
  signal_after "$sig" 60 $! exists "$w/mf/.make-figures.partial-*"
  stopped $? $((128 + $(kill -l "$sig"))) "$tmp/mf19.err" "scripts/make-figures: interrupted by SIG$sig: no figure or report was written, OUT is as it was" \
    "SIG$sig during make-figures: its earlier output as it was, nothing staged left"
done
# What a make-figures killed with SIGKILL left: its staging directory goes, the old figures/ it had
# set aside is put back where figures/ is missing.
rm -rf "$w/mf" && mkdir -p "$w/mf/.make-figures.partial-999999999/figures" "$w/mf/.figures.old-999999998"
cp "$here/../results/figures/fig6.png" "$w/mf/.figures.old-999999998/old.png"
holds 0 "$w" mf -- /usr/bin/python3 "$mf" "$tmp/mf19/root" "$w/mf"
[ "$(ls -A "$w/mf" | tr '\n' ' ')" = "REPORT.md figures " ] || fail "make-figures left $(ls -A "$w/mf")"
# scripts/run took a relative --out from the checkout, not from where it was called: a user's
# non-empty folder of that name was not seen (and one in the checkout was refused instead).
holds 2 "$w" "" "scripts/run: --out '$w/d' is not empty" -- bash -c 'cd "$0" && exec "$@"' "$w" "$here/../scripts/run" --out d
# scripts/plot-bench replaced a user's file named as one of its figures (a text file, exit 0).
mkdir -p "$w/pb" && echo 'my notes' >"$w/pb/gA_vs_points.png"
holds 2 "$w" "" "scripts/plot-bench: error: '$w/pb/gA_vs_points.png' exists and is not a PNG" -- \
  /usr/bin/python3 "$here/../scripts/plot-bench" "$here/../results/microbench/bench.json" "$w/pb"
# scripts/cluster/gnu-parallel-sweep removed any file named as its joblog in --out.
if command -v parallel >/dev/null; then
  mkdir -p "$w/cl" && echo 'my notes' >"$w/cl/tiny.joblog"
  holds 2 "$w" "" "gnu-parallel-sweep: error: '$w/cl/tiny.joblog' exists and is not a GNU parallel joblog" -- \
    env SABENCH="$sabench" bash "$here/../scripts/cluster/gnu-parallel-sweep" --out "$w/cl" "$tiny" 2 :
fi
# Two writers of one new path: the last replaced the first's (two first compare --update into a
# reference that did not exist, nothing to lock). Unit-tested: Reliability.OutputDirAppearedMeanwhileIsNotReplaced.
if [ -d "$pymod/sabench" ]; then
  # copy.copy(env) gave a second object stepping the same episode, without a word.
  holds 1 "$w" "" "TypeError: cannot copy or pickle a GraspEnv" -- \
    pyrun_c "import copy, sabench; copy.copy(sabench.$g17)"
  holds 1 "$w" "" "TypeError: cannot copy or pickle a SprayEnv" -- \
    pyrun_c "import pickle, sabench; pickle.dumps(sabench.SprayEnv())"
  # sabench.run held the GIL: a threading.Timer waited until the run returned.
  cat >"$tmp/gil19.py" <<PY
import threading, time, sabench
fired = []
t = threading.Timer(0.2, lambda: fired.append(time.time()))
t.start()
sabench.run("spray", {"operator.points": 600, "operator.rows": 2, "render.enabled": False})
done = time.time()
t.join()
assert fired and fired[0] < done - 0.5, f"the timer fired {fired[0] - done:+.2f} s after the run returned"
PY
  holds 0 "$w" "" -- pyrun "$tmp/gil19.py"
fi

echo "--- 20. tenth round (issue 19, the helper's cases): every key at its ends, spellings, options, replays, Python threads"
# Keys at the ends of their ranges (sabench config --format json, each at its minimum, maximum and
# beyond): in range, a value the run cannot use is named by its key and said as a number (a margin
# of 1e300 m printed 300 digits; a cell of 0.1 mm named no key).
holds 2 "$w" "" "--set operator.margin=1e300: key 'operator.margin': 1e+300 m leaves no raster" "(0.6 m by 0.5 m)" -- \
  "${spray[@]}" --set operator.margin=1e300 --out "$w/x"
holds 2 "$w" "" "--set deposition.cell=0.0001: key 'deposition.cell': 0.0001 m gives 120000000 cells" "at most 10^7 cells" -- \
  "${spray[@]}" --set deposition.cell=0.0001 --out "$w/x"
# A job whose overlap is undefined (no cell sprayed to 0.1% of h*) says why (it named the metrics only).
holds 1 "$w" "" "the job's metrics are not finite (overlap_thickness, overlap_passes): no cell got 0.1% of the target thickness h* = 1.0 m" \
  "nothing was written to '$w/x'" -- "${spray[@]}" --set coverage.target_thickness=1 --out "$w/x"
holds 1 "$w" "" "no cell got 0.1% of the target thickness" "a spot of task.psi smaller than deposition.cell" -- \
  "${spray[@]}" --set task.psi=0.001 --out "$w/x"
# In range, beyond the range of doubles: the operator's point at 1e298 m made the MaxEnt predictor's
# confidence NaN (every advantage infinite), a spread of 1e300 m the margin NaN (inf * 0).
g20=(--set task.objects=1 --set run.time_limit=1 --set run.trials=1 --set render.enabled=false --quiet)
for kv in operator.gain=1e300 task.cost_to_go.apply_time=1e300 operator.sigma_lateral=1e300 operator.sigma_depth=1e300; do
  rm -rf "$tmp/g20"
  holds 0 "$w" "" -- "$sabench" grasp "${g20[@]}" --set "$kv" --out "$tmp/g20"
  cases=$((cases + 1))
  if grep -Eq '(^|,)-?nan(,|$)' "$tmp/g20/trial_1.csv"; then fail "$kv: NaN in trial_1.csv: $(grep -m1 nan "$tmp/g20/trial_1.csv" | cut -c1-200)"
  else echo "ok: $kv: no NaN in the trial's record"; fi
done
# A command log's velocity of 1e300 m/s: the same (only the documented columns of a replay are nan).
rm -rf "$tmp/g20" "$tmp/g20r"
"$sabench" grasp "${g20[@]}" --out "$tmp/g20" >/dev/null 2>&1
awk -F, 'BEGIN { OFS = "," } /^0\.04/ { $2 = "1e300" } { print }' "$tmp/g20/commands_1.csv" >"$tmp/big20.csv"
holds 0 "$w" "" -- "$sabench" grasp "${g20[@]}" --log "$tmp/big20.csv" --out "$tmp/g20r"
cases=$((cases + 1))
pc20=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "predicted_confidence") c = i; next } { print $c }' "$tmp/g20r/trial_1.csv")
if [ -z "$pc20" ] || grep -q nan <<<"$pc20"; then
  fail "a replay at 1e300 m/s: predicted_confidence $(sort <<<"$pc20" | uniq -c | head -3)"
else echo "ok: a replay at 1e300 m/s: predicted_confidence finite"; fi
# A command log given to the simulated operator was ignored in silence (exit 0, no replay).
holds 2 "$w" "" "--set operator.log=$tmp/big20.csv: key 'operator.log'" "is replayed only with operator.source = \"replay\"" \
  -- "$sabench" grasp "${g20[@]}" --set "operator.log=$tmp/big20.csv" --out "$w/x"
# Names in another case are suggested (task.PSI, MODULATION and SPRAY were 3 to 10 edits away).
holds 2 "$w" "" "--set task.PSI=0.3: unknown key 'task.PSI' (did you mean task.psi?)" -- "${spray[@]}" --set task.PSI=0.3 --out "$w/x"
holds 2 "$w" "" "--mode: 'MODULATION' is not a mode (did you mean modulation?)" -- "${spray[@]}" --mode MODULATION --out "$w/x"
holds 2 "$w" "" "'SPRAY' is not a subcommand (did you mean spray?)" -- "$sabench" SPRAY --out "$w/x"
# An empty value says how an empty string is written; a missing camera or keyframe what there is.
holds 2 "$w" "" "--set 'render.camera=': the value is empty" "an empty string is written --set 'render.camera=\"\"'" -- \
  "${spray[@]}" --set render.camera= --out "$w/x"
holds 2 "$w" "" "has no camera named 'nosuch': expected one of overview" -- "$sabench" render --camera nosuch --out "$w/x.png"
holds 2 "$w" "" "has no keyframe named 'nosuch': expected one of home" -- \
  "$sabench" render --scene grasp --set render.keyframe=nosuch --out "$w/x.png"
# compare's number options said as the integer options are (was CLI11's "Value -1 not in range 0.000000 to 1.000000").
for v in -1 inf 2; do
  holds 2 "$w" "" "--rel-tol: value $v is out of range: expected a finite number from 0.0 to 1.0" -- "$sabench" compare "$tmp/F" "$R" --rel-tol "$v"
done
holds 2 "$w" "" "--rel-tol: value 'abc': expected a finite number from 0.0 to 1.0" -- "$sabench" compare "$tmp/F" "$R" --rel-tol abc
holds 2 "$w" "" "--timing-band: value 0.5 is out of range: expected a finite number from 1.0 to 1000000.0" -- \
  "$sabench" compare "$tmp/F" "$R" --timing-band 0.5
# A sweep directory given to compare as a root: "neither holds sweep results" (both did, one level down).
holds 2 "$w" "" "compare: '$tmp/F/tiny' is a sweep directory, not a root of sweep directories" -- "$sabench" compare "$tmp/F/tiny" "$R"
holds 2 "$w" "" "compare: '$R/tiny' is a sweep directory" -- "$sabench" compare "$tmp/F" "$R/tiny"
holds 2 "$w" "" "compare: '$tmp/F/tiny' is a sweep directory" -- "$sabench" compare "$tmp/F/tiny" "$tmp/R20" --update
# A sweep new to the reference shows its runs (the table said 0 / 0).
rm -rf "$tmp/F20" && mkdir "$tmp/F20" && cp -r "$tmp/F/tiny" "$tmp/F20/tiny20"
"$sabench" compare "$tmp/F20" "$R" >"$tmp/stdout" 2>&1
rc=$?
cases=$((cases + 1))
if [ $rc -eq 1 ] && grep -q '^| tiny20 | new (no reference) | 2 / 0 |' "$tmp/stdout"; then echo "ok: [1] a new sweep's runs in compare's table"
else fail "compare's row of a new sweep: exit $rc, $(grep tiny20 "$tmp/stdout")"; fi
# Sweep files: a sweep's own key below [base] or in [grid] (TOML puts it into that table: the run
# refused "unknown key 'repetitions'"), two identical [[cases]] (one run twice, as a grid value listed twice).
printf 'experiment = "spray"\n[base]\n"operator.points" = 20\nrepetitions = 3\n' >"$tmp/sw20a.toml"
holds 2 "$w" "" "$tmp/sw20a.toml:4: key 'base.repetitions': a key of the sweep file itself, not a config key" \
  "put it above the first table header" -- "$sabench" sweep "$tmp/sw20a.toml" --out "$w/x"
printf 'experiment = "spray"\n[grid]\nseeds = [1, 2]\n' >"$tmp/sw20b.toml"
holds 2 "$w" "" "$tmp/sw20b.toml:3: key 'grid.seeds': a key of the sweep file itself" -- "$sabench" sweep "$tmp/sw20b.toml" --out "$w/x"
printf 'experiment = "spray"\n[[cases]]\nmode = "direct"\n"task.psi" = 0.5\n[[cases]]\nmode = "modulation"\n[[cases]]\n"task.psi" = 0.5\nmode = "direct"\n' >"$tmp/sw20c.toml"
holds 2 "$w" "" "$tmp/sw20c.toml:7: key 'cases': case 3 is case 1 again (mode=\"direct\", task.psi=0.5)" -- \
  "$sabench" sweep "$tmp/sw20c.toml" --out "$w/x"
# merge of a sweep and its --quick form with the same runs (the same hash): "one of them was changed
# after the sweep wrote it", which neither was.
printf 'experiment = "spray"\n[base]\n"render.enabled" = false\n"operator.points" = 20\n"operator.rows" = 1\n"run.approach_cycles" = 5\n[grid]\nmode = ["direct", "modulation"]\n[quick]\nrepetitions = 1\n' >"$tmp/q20.toml"
rm -rf "$tmp/q20a" "$tmp/q20b"
"$sabench" sweep "$tmp/q20.toml" --shard 1/2 --out "$tmp/q20a" --quiet >/dev/null 2>&1
"$sabench" sweep "$tmp/q20.toml" --shard 2/2 --quick --out "$tmp/q20b" --quiet >/dev/null 2>&1
holds 2 "$w" "" "merge: '$tmp/q20b' is the sweep's --quick form and '$tmp/q20a' is not" "merge shards of one form" -- \
  "$sabench" merge "$tmp/q20a" "$tmp/q20b" --out "$w/x"
if [ -d "$pymod/sabench" ]; then
  # Two sabench.run at once in two threads (the GIL released since round 10): Debian's MUMPS keeps
  # its state in Fortran module variables, and the process died ("Fortran runtime error", exit 2).
  cat >"$tmp/thr20.py" <<PY
import threading, sabench
c = {"operator.points": 60, "operator.rows": 1, "run.approach_cycles": 5, "render.enabled": False}
got = []
def one():
    got.append(sabench.run("spray", c).metrics["cycles_digest"])
def env():
    e = sabench.SprayEnv("arbiter", c)
    e.reset(seed=1)
    while not any(e.step([0.0] * len(e.action_space.low))[2:4]):
        pass
    got.append("env")
ts = [threading.Thread(target=f) for f in (one, one, env)]
[t.start() for t in ts]
[t.join() for t in ts]
digests = [g for g in got if g != "env"]
assert "env" in got and len(digests) == 2 and digests[0] == digests[1], got
PY
  holds 0 "$w" "" -- pyrun "$tmp/thr20.py"
  # Two runs of one process into one out (two threads): they shared one .NAME.partial-PID, the second
  # removing the first's in use ("cannot write ... No such file or directory", files of both mixed).
  cat >"$tmp/same20.py" <<PY
import json, threading, sabench
c = {"operator.points": 20, "operator.rows": 1, "run.approach_cycles": 5, "render.enabled": False}
started, tried, got = threading.Event(), threading.Event(), []
def hold(x):  # the first run waits in its first cycle, its output directory made, until the second tried
    if not started.is_set():
        started.set()
        tried.wait(60)
    return x.g_H
sabench.register_arbiter("hold20", hold, assists=False)
def first():
    got.append(sabench.run("spray", dict(c, mode="hold20"), out="$tmp/same20").metrics["mode"])
def second():
    started.wait(60)
    try:
        sabench.run("spray", c, out="$tmp/same20")
        got.append("the second ran")
    except sabench.InputError as e:
        got.append(str(e))
    finally:
        tried.set()
ts = [threading.Thread(target=f) for f in (first, second)]
[t.start() for t in ts]
[t.join() for t in ts]
assert got[0].startswith("--out '$tmp/same20' is being written by another run of this process"), got
assert got[1:] == ["hold20"] and json.load(open("$tmp/same20/metrics.json"))["mode"] == "hold20", got
PY
  holds 0 "$w" "" -- pyrun "$tmp/same20.py"
  # reset(options=...) of a config-like dict was ignored in silence.
  holds 1 "$w" "" "InputError: reset: options \"{'task.objects': 2}\": this environment takes none" -- \
    py "GraspEnv('operator', {'task.objects': 1}).reset(seed=1, options={'task.objects': 2})"
  holds 0 "$w" "" -- py "GraspEnv('operator', {'task.objects': 1}).reset(seed=1, options={})"
  # A built-in name refused, listing the built-in arbiters only (the Python ones were listed as built-in).
  holds 1 "$w" "" "InputError: register_arbiter: 'direct' is a built-in arbiter (blending, constraint, direct, hindsight, modulation): choose another name" -- \
    pyrun_c "import sabench; sabench.register_arbiter('p20', lambda x: x.g_H); sabench.register_arbiter('direct', lambda x: x.g_H)"
fi

echo "--- 21. eleventh round (issue 19, main's cases): a command log read as far as a trial replays it, --jobs bounded, messages"
# A command log is read no further than the trial replays: 2*10^5 rows to 10^4 s for a 1 s trial
# were all read (10^7 rows took 44 s and 0.9 GB for a 2 s trial), on every trial. Now the rows a
# replay applies (the last of those that first apply at one cycle) up to the first past
# run.time_limit; what follows is not read, here a line that is no row.
awk 'BEGIN { print "t,vx,vy,vz,grip"; for (i = 0; i < 200000; ++i) printf "%.6f,0.02,0,0,0\n", i * 0.05; print "not,a,row" }' >"$tmp/long21.csv"
holds 0 "$w" "" -- "$sabench" grasp --log "$tmp/long21.csv" --set run.time_limit=1 --trials 2 --quiet --out "$tmp/long21"
cases=$((cases + 1))
if [ "$(grep -vc '^#' "$tmp/long21/commands_2.csv")" -gt 53 ]; then
  fail "a replay of 1 s kept $(grep -vc '^#' "$tmp/long21/commands_2.csv") command rows"
else echo "ok: [0] a long command log replays a 1 s trial from the rows it applies"; fi
awk 'BEGIN { print "t,vx,vy,vz,grip"; for (i = 0; i < 5000; ++i) printf "%.7f,0.02,0,0,0\n", i * 0.0002; print "0.5,x,0,0,0" }' >"$tmp/dense21.csv"
holds 2 "$w" "" "command log $tmp/dense21.csv:5002: vx 'x': expected a number" -- \
  "$sabench" grasp --log "$tmp/dense21.csv" --set run.time_limit=1 --out "$tmp/dense21"
# Messages: a time going backwards was said as "previous row 0.040000 s"; a missing --log or
# --config in CLI11's words ("--log: File does not exist: ...").
printf 't,vx,vy,vz,grip\n0.04,0,0,0,0\n0.02,0,0,0,0\n' >"$tmp/back21.csv"
holds 2 "$w" "" "back21.csv:3: t 0.02 goes backwards (previous row t 0.04): expected non-decreasing times" -- \
  "$sabench" grasp --log "$tmp/back21.csv" --out "$tmp/back21"
holds 2 "$w" "" "--log: '$tmp/none21.csv': no such file: expected a regular file" -- \
  "$sabench" grasp --log "$tmp/none21.csv" --out "$tmp/none21"
# A sweep's values as written: 0.3 was shown as 0.29999999999999999 (toml++'s 17 digits) in an
# error and in runs.csv.
printf 'experiment = "spray"\n[base]\n"render.enabled" = false\n"operator.points" = 20\n"operator.rows" = 1\n"run.approach_cycles" = 5\n[grid]\n"task.psi" = [0.3]\n"operator.rowz" = [2]\n' >"$tmp/val21.toml"
holds 2 "$w" "" "run 0000 (operator.rowz=2, task.psi=0.3) refused its configuration" -- \
  "$sabench" sweep "$tmp/val21.toml" --out "$tmp/val21"
sed -i '/rowz/d' "$tmp/val21.toml"
holds 0 "$w" "" -- "$sabench" sweep "$tmp/val21.toml" --quiet --out "$tmp/val21"
cases=$((cases + 1))
if [ "$(cut -d, -f3 "$tmp/val21/runs.csv" | sed -n 2p)" != "0.3" ]; then
  fail "runs.csv shows task.psi as $(cut -d, -f3 "$tmp/val21/runs.csv" | sed -n 2p)"
else echo "ok: [0] runs.csv shows task.psi = 0.3 as 0.3"; fi
# --jobs had no bound tied to the machine (4096 children possible): more than 4 a CPU is refused
# before anything runs, here on one CPU.
if command -v taskset >/dev/null; then
  printf 'experiment = "spray"\nseeds = [1, 2, 3, 4, 5]\n[base]\n"render.enabled" = false\n"operator.points" = 20\n"operator.rows" = 1\n' >"$tmp/jobs21.toml"
  holds 2 "$w" "" "--jobs 5: 5 runs at a time on 1 CPU(s) this process may use: expected at most 4 per CPU" -- \
    taskset -c 0 "$sabench" sweep "$tmp/jobs21.toml" --jobs 5 --out "$tmp/jobs21"
  [ ! -e "$tmp/jobs21" ] || fail "the refused sweep made $tmp/jobs21"
fi
# Python: the config given as the seat, an experiment or seat in another case (no suggestion), an
# arbiter named as a built-in in another case (accepted: two modes one letter case apart).
if [ -d "$pymod/sabench" ]; then
  holds 1 "$w" "" "InputError: seat {'operator.points': 20}: expected its name (a str); a dict is a config: give it as config=..." -- \
    py "SprayEnv({'operator.points': 20})"
  holds 1 "$w" "" "InputError: experiment 'SPRAY' (did you mean spray?)" -- py "run('SPRAY')"
  holds 1 "$w" "" "InputError: seat 'Operator' (did you mean operator?): expected operator or arbiter" -- py "GraspEnv('Operator')"
  holds 1 "$w" "" "InputError: register_arbiter: 'MODULATION' is the built-in arbiter 'modulation' in another case" -- \
    py "register_arbiter('MODULATION', lambda x: x.g_H)"
  holds 1 "$w" "" "InputError: register_arbiter: 'P21' is the Python arbiter 'p21' in another case" -- \
    pyrun_c "import sabench; sabench.register_arbiter('p21', lambda x: x.g_H); sabench.register_arbiter('P21', lambda x: x.g_H)"
fi

echo "--- 22. eleventh round (the helper's): a user's scene, fake ffmpeg, locale, mounts, links, sticky, a link changed"
# A user's scene with nan or inf (MuJoCo compiles it, warning only for NaN): the wall at nan was
# never hit, every cycle "off the wall", exit 0; a wall of size inf gave "no cell got 0.1% of h*".
sc22="$tmp/sc22" && mkdir -p "$sc22" && cp "$scenes"/*.xml "$sc22/"
sed 's|size="0.01 0.6 0.5" pos="1.11 0 0.81"|size="0.01 0.6 0.5" pos="nan 0 0.81"|' "$scenes/spray.xml" >"$sc22/nanpos.xml"
holds 2 "$w" "" "scene '$sc22/nanpos.xml': geom 'wall': geom_pos is nan: expected finite numbers" -- \
  "${spray[@]}" --check --set "scene=$sc22/nanpos.xml"
sed 's|size="0.01 0.6 0.5" pos="1.11 0 0.81"|size="inf 0.6 0.5" pos="1.11 0 0.81"|' "$scenes/spray.xml" >"$sc22/infsize.xml"
holds 2 "$w" "" "scene '$sc22/infsize.xml': geom 'wall': geom_size is inf" -- "${spray[@]}" --out "$w/x" --set "scene=$sc22/infsize.xml"
sed 's|timestep="0.002"|timestep="0.002" gravity="0 0 -inf"|' "$scenes/spray.xml" >"$sc22/grav.xml"
holds 2 "$w" "" "scene '$sc22/grav.xml': option: gravity is -inf" -- "${spray[@]}" --check --set "scene=$sc22/grav.xml"
sed 's|0.42 0.13 0.725 0.988771 0 0 0.149438|nan 0.13 0.725 0.988771 0 0 0.149438|' "$scenes/grasp.xml" >"$sc22/keynan.xml"
holds 2 "$w" "" "scene '$sc22/keynan.xml': keyframe 'home': key_qpos is nan" -- "$sabench" grasp --check --set "scene=$sc22/keynan.xml"
# The wall geom missing or not where the scene's wall chart is: material laid on the chart, every
# cycle counted off the wall (exit 0).
sed 's|<geom name="wall" type="box"[^>]*>||' "$scenes/spray.xml" >"$sc22/nowall.xml"
holds 2 "$w" "" "scene '$sc22/nowall.xml': the wall chart's centre (1.1 0 0.81) is on no geom of group 2" -- \
  "${spray[@]}" --check --set "scene=$sc22/nowall.xml"
sed 's|size="0.01 0.6 0.5" pos="1.11 0 0.81"|size="0.01 0.6 0.5" pos="1.21 0 0.81"|' "$scenes/spray.xml" >"$sc22/moved.xml"
holds 2 "$w" "" "is 0.1 m from the nearest geom of group 2" "where its numeric 'wall_plane' or 'wall_cylinder' puts it" -- \
  "${spray[@]}" --check --set "scene=$sc22/moved.xml"
# A FIFO named by a scene's include or mesh file: MuJoCo's open waited for a writer for ever.
mkfifo "$sc22/fifo.xml" "$sc22/fifo.stl"
sed 's|<include file="lwr4.xml"/>|<include file="lwr4.xml"/><include file="fifo.xml"/>|' "$scenes/spray.xml" >"$sc22/incfifo.xml"
holds 2 "$w" "" "scene '$sc22/incfifo.xml': file '$sc22/fifo.xml' (named in '$sc22/incfifo.xml') is a FIFO: expected a regular file" -- \
  timeout 30 "${spray[@]}" --check --set "scene=$sc22/incfifo.xml"
sed 's|<geom name="floor" type="plane"|<geom name="m" type="mesh" mesh="f"/><geom name="floor" type="plane"|; s|</asset>|<mesh name="f" file="fifo.stl"/></asset>|' \
  "$scenes/spray.xml" >"$sc22/meshfifo.xml"
holds 2 "$w" "" "file '$sc22/fifo.stl' (named in '$sc22/meshfifo.xml') is a FIFO" -- \
  timeout 30 "$sabench" render --scene "$sc22/meshfifo.xml" --width 8 --height 8 --out "$w/r22.png"
# Fine: MuJoCo refuses these itself (no recursion, no crash), the message names the scene.
sed 's|<include file="lwr4.xml"/>|<include file="lwr4.xml"/><include file="self.xml"/>|' "$scenes/spray.xml" >"$sc22/self.xml"
holds 2 "$w" "" "scene '$sc22/self.xml': not a valid MJCF model: XML Error: File '$sc22/self.xml' already included" -- \
  "${spray[@]}" --check --set "scene=$sc22/self.xml"
sed -i 's|range="-2.96705972839036 2.96705972839036" damping="2.0"|range="0.5 0.5" damping="2.0"|' "$sc22/lwr4.xml"
holds 2 "$w" "" "scene '$sc22/spray.xml': not a valid MJCF model: Error: range[0] should be smaller than range[1] in joint 'lwr_a1'" -- \
  "${spray[@]}" --check --set "scene=$sc22/spray.xml"
# An ffmpeg on PATH that is not Debian's: one that writes garbage was a success with an 8-byte
# "video" (exit 0), one that writes nothing "cannot move the finished video into place", one that
# hangs hung the run for ever. Now exit 1 naming what ffmpeg did, nothing left (the video and --out).
mkdir -p "$tmp/ff22/garbage" "$tmp/ff22/none" "$tmp/ff22/hang"
printf '#!/bin/sh\ncat >/dev/null\nfor a; do last=$a; done\necho garbage >"$last"\n' >"$tmp/ff22/garbage/ffmpeg"
printf '#!/bin/sh\ncat >/dev/null\n' >"$tmp/ff22/none/ffmpeg"
printf '#!/bin/sh\nexec sleep 1000\n' >"$tmp/ff22/hang/ffmpeg"
chmod +x "$tmp"/ff22/*/ffmpeg
holds 1 "$w" "" "video '$w/v22.mp4': ffmpeg exited 0 but wrote no MP4 video (8 bytes)" -- \
  env PATH="$tmp/ff22/garbage:$PATH" "${spray[@]}" --out "$w/o22" --video "$w/v22.mp4"
holds 1 "$w" "" "video '$w/v22.mp4': ffmpeg exited 0 but wrote no file" -- \
  env PATH="$tmp/ff22/none:$PATH" "${spray[@]}" --out "$w/o22" --video "$w/v22.mp4"
holds 1 "$w" "" "video '$w/o22/v.mp4': ffmpeg made no progress for 10 s" "and was stopped" -- \
  env PATH="$tmp/ff22/hang:$PATH" timeout 60 "${spray[@]}" --out "$w/o22" --video "$w/o22/v.mp4"
# SABENCH_DATA_DIR pointing nowhere on a resume: said as such (was "holds runs of another scene").
holds 2 "$tmp/sw" "" "error: SABENCH_DATA_DIR='nowhere22': no scenes/ directory in it" -- \
  env SABENCH_DATA_DIR=nowhere22 "$sabench" sweep "$tiny" --out "$tmp/sw"
# An environment variable echoed in a message is cut (5000 characters on one line).
holds 1 "$w" "" "GALLIUM_DRIVER='xxxxxxxx" "... (5000 characters)')" -- \
  env GALLIUM_DRIVER="$(printf 'x%.0s' {1..5000})" "$sabench" render --scene spray --width 8 --height 8 --out "$w/r22.png"
# Under ulimit -n a merge into a new directory made it and left it (exit 1), or refused the one it
# had just made as "not empty and is not a sweep directory" (exit 2: an unreadable directory was "not
# empty"). Now exit 1 with the system's reason and nothing left.
rm -rf "$tmp/sh22a" "$tmp/sh22b"
"$sabench" sweep "$tiny" --shard 1/2 --out "$tmp/sh22a" --quiet >/dev/null 2>&1
"$sabench" sweep "$tiny" --shard 2/2 --out "$tmp/sh22b" --quiet >/dev/null 2>&1
# (Not under the sanitizers: UBSan's vptr check itself needs a descriptor, and without one reports
# every virtual call as "invalid vptr".)
if [ -z "${ASAN_OPTIONS:-}" ]; then
  for n22 in 5 6; do
    holds 1 "$w" "" "Too many open files" -- \
      bash -c 'ulimit -n "$0" && exec "$1" merge "$2" "$3" --out "$4" --quiet' "$n22" "$sabench" "$tmp/sh22a" "$tmp/sh22b" "$w/m22"
  done
fi
# A sweep's log that is a hard link of a user's copy (cp -al, rsync --link-dest): a resume wrote
# through it. The user's copy stays as it was.
rm -rf "$tmp/hl22" && "$sabench" sweep "$tiny" --out "$tmp/hl22" --quiet >/dev/null 2>&1
rm -rf "$tmp/hl22/runs/0001.json" "$tmp/hl22/runs/0001" && ln "$tmp/hl22/logs/0001.log" "$w/mylog22.txt"
holds 0 "$w" "" -- "$sabench" sweep "$tiny" --out "$tmp/hl22" --quiet
rm -f "$w/mylog22.txt"
# Where mount is allowed (root): an --out, a reference or a file that is a mount point cannot be
# renamed over (EBUSY): the whole job ran, then "cannot replace the old results", the work lost.
if mkdir -p "$tmp/mnt22" && mount -t tmpfs -o size=1m tmpfs "$tmp/mnt22" 2>/dev/null; then
  holds 2 "$w" "" "--out '$tmp/mnt22' is a mount point" "give a path inside it" -- "${spray[@]}" --out "$tmp/mnt22"
  holds 2 "$w" "" "the reference '$tmp/mnt22' is a mount point" -- "$sabench" compare "$tmp/F" "$tmp/mnt22" --update
  holds 0 "$w" "" -- "${spray[@]}" --out "$tmp/mnt22/in"
  cp "$w/img.png" "$tmp/bind22.png" && cp "$w/img.png" "$tmp/src22.png" && mount --bind "$tmp/src22.png" "$tmp/bind22.png"
  holds 2 "$w" "" "--out '$tmp/bind22.png' is a mount point" -- \
    "$sabench" render --scene spray --width 8 --height 8 --out "$tmp/bind22.png"
  umount "$tmp/bind22.png"
  umount "$tmp/mnt22"
else
  echo "skip: no tmpfs mount (not root or no CAP_SYS_ADMIN)"
fi
# As another user (root here): a result of root's in a sticky directory cannot be replaced by
# nobody (ran, then "Operation not permitted"; --check said valid); an existing directory whose
# parent nobody cannot write is named as what fails (was "cannot create directory").
if command -v setpriv >/dev/null && [ "$(id -u)" = 0 ]; then
  nobody=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  chmod 755 "$tmp" && mkdir -m 1777 "$tmp/st22" && "${spray[@]}" --out "$tmp/st22/res" >/dev/null 2>&1 && chmod 777 "$tmp/st22/res"
  holds 2 "$tmp/st22" "" "--out '$tmp/st22/res' belongs to another user (uid 0)" "a directory with the sticky bit" -- \
    "${nobody[@]}" "${spray[@]}" --out "$tmp/st22/res"
  holds 2 "$tmp/st22" "" "--out '$tmp/st22/res' belongs to another user (uid 0)" -- "${nobody[@]}" "${spray[@]}" --check --out "$tmp/st22/res"
  mkdir -p "$tmp/ro22/d" && chmod 755 "$tmp/ro22" && chmod 777 "$tmp/ro22/d"
  holds 1 "$tmp/ro22" "" "--out '$tmp/ro22/d': cannot create the hidden directory beside it that replaces it when complete: Permission denied" -- \
    "${nobody[@]}" "${spray[@]}" --out "$tmp/ro22/d"
else
  echo "skip: no setpriv, or not root"
fi
if [ -d "$pymod/sabench" ]; then
  # A symbolic link in --out's path re-pointed while the run works (here by the arbiter's first
  # cycle): the later writes went through the new link (exit 1, the hidden partial directory left
  # where the link first pointed). The result goes where the path led when the run began.
  mkdir -p "$tmp/A22" "$tmp/B22" && ln -sfn "$tmp/A22" "$tmp/lnk22"
  cat >"$tmp/lnk22.py" <<PY
import os, sabench
def swap(x):
    if os.readlink("$tmp/lnk22") != "$tmp/B22":
        os.remove("$tmp/lnk22")
        os.symlink("$tmp/B22", "$tmp/lnk22")
    return x.g_H
sabench.register_arbiter("swap22", swap, assists=False)
c = {"operator.points": 20, "operator.rows": 1, "run.approach_cycles": 5, "render.enabled": False, "mode": "swap22"}
sabench.run("spray", c, out="$tmp/lnk22/res")
assert sorted(os.listdir("$tmp/A22")) == ["res"] and os.listdir("$tmp/B22") == [], (os.listdir("$tmp/A22"), os.listdir("$tmp/B22"))
PY
  holds 0 "$w" "" -- pyrun "$tmp/lnk22.py"
  # A key or an experiment name holding a NUL: the message ended at it ("config['task.psi").
  holds 1 "$w" "" "InputError: config['task.psi\\x00x']: unknown key 'task.psi\\x00x'" -- \
    pyrun_c "import sabench; sabench.run('spray', {'task.psi\0x': 0.3})"
  holds 1 "$w" "" "InputError: experiment 'spr\\x00ay' (did you mean spray?): expected one of" -- pyrun_c "import sabench; sabench.run('spr\0ay', {})"
  # A Python program in another locale (locale.setlocale(LC_ALL, "") with LANG=de_DE.UTF-8): C's
  # printf wrote 0,5 in the run's CSV and pandas failed reading it. Where localedef can make one.
  if mkdir -p "$tmp/loc22" && localedef -i de_DE -f UTF-8 "$tmp/loc22/de_DE.UTF-8" >/dev/null 2>&1; then
    cat >"$tmp/loc22.py" <<PY
import locale, sabench
c = {"operator.points": 20, "operator.rows": 1, "run.approach_cycles": 5, "render.enabled": False}
a = sabench.run("spray", c, seed=1)
locale.setlocale(locale.LC_ALL, "de_DE.UTF-8")
b = sabench.run("spray", c, seed=1)
e = sabench.SprayEnv("arbiter", c)
e.reset(seed=1)
e.step([0.0, 0.0, 0.0])
assert a.metrics["cycles_digest"] == b.metrics["cycles_digest"] and len(b.cycles) == len(a.cycles), b.metrics
assert locale.format_string("%.1f", 0.5) == "0,5"  # Python's own formatting keeps the user's locale
PY
    pyloc() { LOCPATH="$tmp/loc22" pyrun "$1"; }
    holds 0 "$w" "" -- pyloc "$tmp/loc22.py"
  else
    echo "skip: localedef cannot make de_DE.UTF-8 here"
  fi
fi

finish test_battery

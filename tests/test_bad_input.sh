#!/usr/bin/env bash
# Bad input and run-time faults through the real binary (issue 8). Each case checks the exit code
# (2: usage, config, scene or input file; 1: run-time failure), that stderr has exactly one
# "sabench: error:" line containing every expected fragment (the file and line or the key, the bad
# value, what was expected), and, on exit 2, that nothing was written.
# Usage: test_bad_input.sh path/to/sabench
set -u
sabench=$1
# shellcheck source=tests/lib_cli.sh
source "$(dirname "$0")/lib_cli.sh"

echo "--- config files"
printf '[run]\ntrials = 2\n\n[tsak]\npsi = 0.3\n' >"$tmp/unknown.toml"
printf '[run]\ntrials = "many"\n' >"$tmp/type.toml"
printf '[task\npsi = 0.3\n' >"$tmp/syntax.toml"
printf '[task]\npsi = 0.2\npsi = 0.3\n' >"$tmp/dup.toml"
printf '# weights must not be negative\n[task.rho]\nlook_at = -1e-3\n' >"$tmp/negative.toml"
printf '[task]\npsi = 0\n' >"$tmp/psi0.toml"
printf '[task]\npsi = nan\n' >"$tmp/nan.toml"
printf '[task]\n\npsi = -inf\n' >"$tmp/inf.toml"
printf '[run]\ntrials = 0\n' >"$tmp/reps0.toml"
printf '[render]\nenabled = "yes"\n' >"$tmp/bool.toml"
printf 'scene = 3\n' >"$tmp/string.toml"
printf '[task]\nomega = 1\n' >"$tmp/array.toml"
printf '\xff\xfe[run]\n' >"$tmp/binary.toml"
expect 2 "$tmp/unknown.toml:5: unknown key 'tsak.psi'" -- "${spray[@]}" --config "$tmp/unknown.toml" --out "$out"
expect 2 "$tmp/type.toml:2: key 'run.trials'" "expected an integer >= 1 and <= 100000, got string \"many\"" -- "${spray[@]}" --config "$tmp/type.toml" --out "$out"
expect 2 "$tmp/syntax.toml:1: TOML syntax error" "expected ']'" -- "${spray[@]}" --config "$tmp/syntax.toml" --out "$out"
expect 2 "$tmp/dup.toml:3: TOML syntax error" "psi" -- "${spray[@]}" --config "$tmp/dup.toml" --out "$out"
expect 2 "$tmp/negative.toml:3: key 'task.rho.look_at'" "value -0.001" "expected a non-negative number" -- "${spray[@]}" --config "$tmp/negative.toml" --out "$out"
expect 2 "$tmp/psi0.toml:2: key 'task.psi'" "value 0 is out of range" "expected a finite number > 0" -- "${spray[@]}" --config "$tmp/psi0.toml" --out "$out"
expect 2 "$tmp/nan.toml:2: key 'task.psi'" "value nan" "finite" -- "${spray[@]}" --config "$tmp/nan.toml" --out "$out"
expect 2 "$tmp/inf.toml:3: key 'task.psi'" "value -inf" "finite" -- "${spray[@]}" --config "$tmp/inf.toml" --out "$out"
expect 2 "$tmp/reps0.toml:2: key 'run.trials'" "value 0" ">= 1" -- "${spray[@]}" --config "$tmp/reps0.toml" --out "$out"
expect 2 "$tmp/bool.toml:2: key 'render.enabled'" "expected true or false, got string \"yes\"" -- "$sabench" spray --config "$tmp/bool.toml" --out "$out"
expect 2 "$tmp/string.toml:1: key 'scene'" "expected a string, got integer 3" -- "$sabench" spray --config "$tmp/string.toml" --out "$out"
expect 2 "$tmp/array.toml:2: key 'task.omega'" "expected an array of 3 numbers, each a non-negative number, got integer 1" -- "${spray[@]}" --config "$tmp/array.toml" --out "$out"
expect 2 "$tmp/binary.toml:1: the file is UTF-16 or binary" -- "${spray[@]}" --config "$tmp/binary.toml" --out "$out"
expect 2 "--config: '$tmp/none.toml': no such file: expected a regular file" -- "${spray[@]}" --config "$tmp/none.toml" --out "$out"

echo "--- --set strings and flags"
expect 2 "--set 'run.dt': expected key=value" -- "${spray[@]}" --set run.dt --out "$out"
expect 2 "--set '=3': expected key=value" -- "${spray[@]}" --set =3 --out "$out"
expect 2 "--set 'a..b=3': expected key=value" -- "${spray[@]}" --set a..b=3 --out "$out"
expect 2 "--set 'scene=': the value is empty" -- "${spray[@]}" --set scene= --out "$out"
expect 2 "--set task.nope=1: unknown key 'task.nope'" -- "${spray[@]}" --set task.nope=1 --out "$out"
expect 2 "--set task.rho.look_at=-1: key 'task.rho.look_at'" "value -1" "non-negative" -- "${spray[@]}" --set task.rho.look_at=-1 --out "$out"
expect 2 "--set task.psi=0: key 'task.psi'" "value 0 is out of range" -- "${spray[@]}" --set task.psi=0 --out "$out"
expect 2 "--set task.psi=inf: key 'task.psi'" "value inf" -- "${spray[@]}" --set task.psi=inf --out "$out"
expect 2 "--set run.trials=0: key 'run.trials'" "value 0" -- "${spray[@]}" --set run.trials=0 --out "$out"
expect 2 "run.repetitions" "renamed" "run.trials" -- "${spray[@]}" --set run.repetitions=3 --out "$out"
expect 2 "--set run.trials=1.5: key 'run.trials'" "expected an integer >= 1 and <= 100000, got floating-point 1.5" -- "${spray[@]}" --set run.trials=1.5 --out "$out"
expect 2 "--set run.dt=1e400: key 'run.dt'" "the number 1e400 is out of range for a double" -- "${spray[@]}" --set run.dt=1e400 --out "$out"
expect 2 "--set task.omega=[1,2]: key 'task.omega'" "expected an array of 3 numbers, each a non-negative number, got array [1.0, 2.0]" -- "${spray[@]}" --set 'task.omega=[1,2]' --out "$out"
expect 2 "--set task.psi.x=3: unknown key 'task.psi.x' (did you mean task.psi?)" -- "${spray[@]}" --set task.psi.x=3 --out "$out"
expect 2 "--set solver.backend=snopt: key 'solver.backend'" "expected one of ipopt, slsqp, got string \"snopt\"" -- "${spray[@]}" --set solver.backend=snopt --out "$out"
expect 2 "--set ipopt.nonsense=1: key 'ipopt.nonsense': not an Ipopt option" -- "${spray[@]}" --set ipopt.nonsense=1 --out "$out"
expect 2 "--mode: 'bogus' is not a mode: expected one of blending, constraint, direct, hindsight, modulation" -- "${spray[@]}" --mode bogus --out "$out"
expect 2 "--mode: 'modulaton' is not a mode (did you mean modulation?)" -- "${spray[@]}" --mode modulaton --out "$out"
expect 2 "'spary' is not a subcommand (did you mean spray?)" -- "$sabench" spary
# Hindsight optimisation needs discrete goals, which spraying has not: refused, nothing written.
expect 2 "mode 'hindsight': this task has no discrete candidate goals" -- "${spray[@]}" --mode hindsight --out "$out"
expect 2 "--seed" "-1" -- "${spray[@]}" --seed -1 --out "$out"
expect 2 "--seed" "abc" -- "${spray[@]}" --seed abc --out "$out"
expect 2 "--out is required" -- "${spray[@]}"
expect 2 "expected a subcommand, one of compare, config" -- "$sabench"
expect 2 "key 'operator.source' = \"replay\" needs operator.log" -- "$sabench" grasp --set operator.source=replay --set render.enabled=false --out "$out"
expect 2 "--set grasp.mode=\"direct\": key 'grasp.mode' was renamed to 'mode'" -- "$sabench" grasp --set 'grasp.mode="direct"' --out "$out"

echo "--- sweep files and --shard (more in test_sweep_cli.sh: unknown key, empty list, repetitions 0)"
printf 'description = "no experiment"\n' >"$tmp/sw_noexp.toml"
printf 'experiment = "paint"\n' >"$tmp/sw_exp.toml"
printf 'experiment = "spray"\nrepetitions = "two"\n' >"$tmp/sw_type.toml"
printf 'experiment = "spray"\n[grid\nmode = ["direct"]\n' >"$tmp/sw_syntax.toml"
printf 'experiment = "spray"\n[grid]\n' >"$tmp/sw_grid.toml"
printf 'experiment = "spray"\n[grid]\nmode = "direct"\n' >"$tmp/sw_list.toml"
printf 'experiment = "spray"\nseeds = [1, 1]\n' >"$tmp/sw_seeds.toml"
printf 'experiment = "spray"\n[base]\n"task.rho.look_at" = -1\n' >"$tmp/sw_negative.toml"
printf 'experiment = "spray"\n[grid]\n"task.psi" = [nan]\n' >"$tmp/sw_nan.toml"
printf 'experiment = "spray"\n[base]\n"render.enabled" = false\n' >"$tmp/sw_ok.toml"
printf 'experiment = "spray"\n[base]\n"task.psi" = 0.25 \xc2\xb0\n' >"$tmp/sw_deg.toml"
expect 2 "$tmp/sw_noexp.toml: missing required key 'experiment'" "expected one of grasp, spray" -- "$sabench" sweep "$tmp/sw_noexp.toml" --out "$out"
expect 2 "$tmp/sw_exp.toml:1: key 'experiment'" "value 'paint' is not one of: grasp, spray" -- "$sabench" sweep "$tmp/sw_exp.toml" --out "$out"
expect 2 "$tmp/sw_type.toml:2: key 'repetitions'" "expected an integer" -- "$sabench" sweep "$tmp/sw_type.toml" --out "$out"
expect 2 "$tmp/sw_syntax.toml:2" "TOML syntax error" -- "$sabench" sweep "$tmp/sw_syntax.toml" --out "$out"
expect 2 "$tmp/sw_grid.toml:2: key 'grid'" "the grid is empty" -- "$sabench" sweep "$tmp/sw_grid.toml" --out "$out"
expect 2 "$tmp/sw_list.toml:3: key 'grid.mode'" "expected a list of values" -- "$sabench" sweep "$tmp/sw_list.toml" --out "$out"
expect 2 "$tmp/sw_seeds.toml:2: key 'seeds'" "seed 1 is listed twice" -- "$sabench" sweep "$tmp/sw_seeds.toml" --out "$out"
expect 2 "key 'task.rho.look_at'" "value -1" "non-negative" -- "$sabench" sweep "$tmp/sw_negative.toml" --out "$out"
expect 2 "key 'task.psi'" "value nan" "finite" -- "$sabench" sweep "$tmp/sw_nan.toml" --out "$out"
expect 2 "$tmp/sw_deg.toml:3: TOML syntax error: a non-ASCII character" -- "$sabench" sweep "$tmp/sw_deg.toml" --out "$out"
expect 2 "--shard '0/2': expected I/N" -- "$sabench" sweep "$tmp/sw_ok.toml" --shard 0/2 --out "$out"
expect 2 "--shard '1/0': expected I/N" -- "$sabench" sweep "$tmp/sw_ok.toml" --shard 1/0 --out "$out"
expect 2 "--shard '': expected I/N" -- "$sabench" sweep "$tmp/sw_ok.toml" --shard "" --out "$out"
expect 2 "--shard '1/2/3': expected I/N" -- "$sabench" sweep "$tmp/sw_ok.toml" --shard 1/2/3 --out "$out"

echo "--- scenes"
cp "$scenes"/*.xml "$tmp/"
sed -i 's/name="flange"/name="not_flange"/' "$tmp"/lwr4_*.xml
expect 2 "scene 'no/such/scene.xml': no such file" -- "${spray[@]}" --set scene=no/such/scene.xml --out "$out"
expect 2 "scene '$data/scenes/malformed.xml': not a valid MJCF model" "Line number=4" -- "${spray[@]}" --set "scene=\"$data/scenes/malformed.xml\"" --out "$out"
expect 2 "scene '$data/scenes/bad_attribute.xml': not a valid MJCF model" "unrecognized attribute: 'colour'" -- "${spray[@]}" --set "scene=\"$data/scenes/bad_attribute.xml\"" --out "$out"
expect 2 "scene '$tmp/spray.xml' has no site named 'flange'" -- "${spray[@]}" --set "scene=\"$tmp/spray.xml\"" --out "$out"
expect 2 "scene '$scenes/grasp.xml' has no site named 'nozzle'" -- "${spray[@]}" --set scene=grasp --out "$out"
expect 2 "scene '$scenes/spray.xml' has no objects" -- "$sabench" grasp --set scene=spray --set render.enabled=false --out "$out"
expect 2 "scene '$data/scenes/arm6.xml' has no joint named 'lwr_a7'" "expected a 7-joint arm" -- "${spray[@]}" --set "scene=\"$data/scenes/arm6.xml\"" --out "$out"
expect 2 "scene '$data/scenes/arm8.xml' has joint 'lwr_a8'" "expected a 7-joint arm" -- "${spray[@]}" --set "scene=\"$data/scenes/arm8.xml\"" --out "$out"
expect 2 "scene '$data/scenes/arm_slide.xml': joint 'lwr_a4'" "expected a hinge joint with a range" -- "$sabench" render --scene "$data/scenes/arm_slide.xml" --out "$out.png"
mkdir -p "$tmp/notcp"
cp "$scenes"/*.xml "$tmp/notcp/"
sed -i 's/name="tcp"/name="not_tcp"/' "$tmp/notcp/gripper.xml"
expect 2 "scene '$tmp/notcp/grasp.xml' has no site named 'tcp'" -- "$sabench" grasp --set "scene=\"$tmp/notcp/grasp.xml\"" --set render.enabled=false --out "$out"

echo "--- operator logs (sabench grasp --log)"
grasp=("$sabench" grasp --set render.enabled=false --set task.objects=1)
: >"$tmp/empty.csv"
printf 't,vx,vy,vz,grip\n' >"$tmp/header_only.csv"
printf 'time,x,y,z,g\n0,0,0,0,0\n' >"$tmp/header.csv"
printf 't,vx,vy,vz,grip\n0,0,0,0,0\n0.02,0,0,0\n' >"$tmp/short_row.csv"
printf 't,vx,vy,vz,grip\n0,0,0,0,0\n0.02,fast,0,0,0\n' >"$tmp/word.csv"
printf 't,vx,vy,vz,grip\n0,0,nan,0,0\n' >"$tmp/nan.csv"
printf '# comment\nt,vx,vy,vz,grip\n0,0,0,-inf,0\n' >"$tmp/inf.csv"
printf 't,vx,vy,vz,grip\n0.04,0,0,0,0\n0.02,0,0,0,0\n' >"$tmp/backwards.csv"
printf 't,vx,vy,vz,grip\n0,0,0,0,2\n' >"$tmp/grip.csv"
expect 2 "command log $tmp/empty.csv" "empty file" "expected the header 't,vx,vy,vz,grip'" -- "${grasp[@]}" --log "$tmp/empty.csv" --out "$out"
expect 2 "command log $tmp/header_only.csv:1: no rows" -- "${grasp[@]}" --log "$tmp/header_only.csv" --out "$out"
expect 2 "command log $tmp/header.csv:1: header 'time,x,y,z,g'" "expected 't,vx,vy,vz,grip'" -- "${grasp[@]}" --log "$tmp/header.csv" --out "$out"
expect 2 "command log $tmp/short_row.csv:3: row '0.02,0,0,0'" "expected 5 comma-separated values" -- "${grasp[@]}" --log "$tmp/short_row.csv" --out "$out"
expect 2 "command log $tmp/word.csv:3: vx 'fast': expected a number" -- "${grasp[@]}" --log "$tmp/word.csv" --out "$out"
expect 2 "command log $tmp/nan.csv:2: vy 'nan': expected a finite number" -- "${grasp[@]}" --log "$tmp/nan.csv" --out "$out"
expect 2 "command log $tmp/inf.csv:3: vz '-inf': expected a finite number" -- "${grasp[@]}" --log "$tmp/inf.csv" --out "$out"
expect 2 "command log $tmp/backwards.csv:3: t 0.02 goes backwards" "expected non-decreasing times" -- "${grasp[@]}" --log "$tmp/backwards.csv" --out "$out"
expect 2 "command log $tmp/grip.csv:2: grip '2': expected 0 (open) or 1 (closed)" -- "${grasp[@]}" --log "$tmp/grip.csv" --out "$out"
printf 't,vx,vy,vz,grip\n0,0,0x10,0,0\n' >"$tmp/hex.csv"
printf 't,vx,vy,vz,grip\n0,0,1e999,0,0\n' >"$tmp/huge.csv"
expect 2 "command log $tmp/hex.csv:2: vy '0x10': expected a number" -- "${grasp[@]}" --log "$tmp/hex.csv" --out "$out"
expect 2 "command log $tmp/huge.csv:2: vy '1e999': out of range: expected a finite number" -- "${grasp[@]}" --log "$tmp/huge.csv" --out "$out"
# A subnormal, as command_log_format may write one, is a number (std::stod had refused it).
printf 't,vx,vy,vz,grip\n0,4.9406564584124654e-324,0,0,0\n0.02,0,0,0,0\n' >"$tmp/subnormal.csv"
"${grasp[@]}" --log "$tmp/subnormal.csv" --out "$tmp/subnormal" >/dev/null 2>&1 || fail "a log with a subnormal velocity was refused"
cases=$((cases + 1))
expect 2 "--log: '$tmp/none.csv': no such file: expected a regular file" -- "${grasp[@]}" --log "$tmp/none.csv" --out "$out"

echo "--- output directories"
: >"$tmp/a_file"
expect 1 "--out '/proc/nope/x': cannot create directory" -- "${spray[@]}" --out /proc/nope/x
expect 2 "--out '$tmp/a_file' exists and is a regular file" -- "${spray[@]}" --out "$tmp/a_file"
expect 2 "--out '$tmp/a_file/sub': '$tmp/a_file' is a regular file, not a directory" -- "${spray[@]}" --out "$tmp/a_file/sub"
expect 1 "--out '/proc/nope/x': cannot create directory" -- "$sabench" sweep "$tmp/sw_ok.toml" --out /proc/nope/x
expect 1 "--out '/proc/nope/x': cannot create directory" -- "$sabench" grasp --set render.enabled=false --set task.objects=1 --out /proc/nope/x
expect 1 "--out '/proc/nope.png': cannot create a file beside it" -- "$sabench" render --scene spray --width 64 --height 48 --out /proc/nope.png
# A complete result directory (an earlier sabench result) survives a run that fails, whether on
# bad input or while writing.
mkdir -p "$tmp/complete"
echo '{"experiment": "spray", "complete": true}' >"$tmp/complete/metrics.json"
expect 2 "key 'task.psi'" -- "${spray[@]}" --set task.psi=0 --out "$tmp/complete"
# A file size limit makes the writes fail part-way (SIGXFSZ ignored: write() returns EFBIG).
(trap '' XFSZ; ulimit -f 8; expect 1 "cannot write" -- "${spray[@]}" --out "$tmp/complete") || failures=$((failures + 1))
cases=$((cases + 1))
[ "$(cat "$tmp/complete/metrics.json")" = '{"experiment": "spray", "complete": true}' ] || fail "a failed run changed $tmp/complete"
[ "$(ls -A "$tmp/complete")" = "metrics.json" ] || fail "a failed run left files in $tmp/complete: $(ls -A "$tmp/complete")"
ls -A "$tmp" | grep -q '\.partial-' && fail "a failed run left a partial directory: $(ls -A "$tmp")"

echo "--- SIGINT, SIGTERM and SIGKILL during a single run"
# The default job (569 cycles, a few seconds) is stopped once its hidden partial directory exists:
# exit by the signal, one line on stderr, the partial directory removed, the old results untouched.
mkdir -p "$tmp/sig"
echo '{"experiment": "spray", "complete": true}' >"$tmp/sig/metrics.json"
partials() { find "$tmp" -maxdepth 1 \( -name ".$1.partial-*" -o -name ".$1.old-*" \) | sort; }
wait_partial() {  # wait_partial NAME: until the run's partial directory exists (at most 30 s)
  for _ in $(seq 300); do
    [ -n "$(partials "$1")" ] && return 0
    sleep 0.1
  done
  return 1
}
for sig in INT TERM; do
  # A background job of a script starts with SIGINT ignored (and sabench keeps an ignored signal
  # ignored): env gives it the default action back.
  env --default-signal=INT "$sabench" spray --set render.enabled=false --out "$tmp/sig" >/dev/null 2>"$tmp/sig.err" &
  pid=$!
  wait_partial sig || fail "SIG$sig: no partial directory appeared"
  sleep 0.3
  kill -$sig $pid
  wait $pid
  rc=$?
  want=$([ $sig = INT ] && echo 130 || echo 143)
  [ $rc -eq $want ] || fail "SIG$sig: exit $rc, want $want (stderr: $(cat "$tmp/sig.err"))"
  grep -qF "sabench: interrupted by SIG$sig: the partial results were removed, --out '$tmp/sig' is as it was" "$tmp/sig.err" ||
    fail "SIG$sig: message: $(cat "$tmp/sig.err")"
  [ -z "$(partials sig)" ] || fail "SIG$sig left $(partials sig)"
  [ "$(cat "$tmp/sig/metrics.json")" = '{"experiment": "spray", "complete": true}' ] && [ "$(ls -A "$tmp/sig")" = metrics.json ] ||
    fail "SIG$sig changed the old results: $(ls -A "$tmp/sig")"
  echo "ok: SIG$sig: exit $rc, partial directory removed, old results kept"
done
# SIGKILL cannot be handled: the partial directory stays, and the next run of the same --out
# removes it (and the stale ones of dead processes, not those of other directories or live ones).
"$sabench" spray --set render.enabled=false --out "$tmp/sig" >/dev/null 2>&1 &
pid=$!
wait_partial sig || fail "SIGKILL: no partial directory appeared"
kill -KILL $pid
wait $pid 2>/dev/null
[ -n "$(partials sig)" ] || fail "SIGKILL: expected a partial directory left behind"
mkdir "$tmp/.sig.partial-999999999" "$tmp/.sig.old-999999998" "$tmp/.sig2.partial-999999999" "$tmp/.sig.partial-$$"
"${spray[@]}" --out "$tmp/sig" >/dev/null 2>&1 || fail "rerun after SIGKILL failed"
[ "$(partials sig)" = "$tmp/.sig.partial-$$" ] || fail "rerun after SIGKILL: left $(partials sig), want only the live process's"
[ -d "$tmp/.sig2.partial-999999999" ] || fail "rerun after SIGKILL removed another directory's partial"
[ -f "$tmp/sig/cycles.csv" ] || fail "rerun after SIGKILL: no results"
rm -rf "$tmp/.sig.partial-$$" "$tmp/.sig2.partial-999999999"
# Killed between commit's two renames: DIR is gone, the old results sit in .DIR.old-PID. The next
# run puts them back first, so a run that then fails (writes failing) leaves them as they were.
mkdir "$tmp/.gone.old-999999999"
echo '{"experiment": "spray", "complete": "old"}' >"$tmp/.gone.old-999999999/metrics.json"
(trap '' XFSZ; ulimit -f 8; "${spray[@]}" --out "$tmp/gone" >/dev/null 2>&1) && fail "a run under ulimit -f 8 succeeded"
[ "$(cat "$tmp/gone/metrics.json" 2>/dev/null)" = '{"experiment": "spray", "complete": "old"}' ] || fail "stale .gone.old-PID was not put back as gone/"
[ -z "$(partials gone)" ] || fail "left $(partials gone)"
echo "ok: SIGKILL: the rerun removes stale partial directories, puts back stale old results"

echo "--- faults at run time"
# Solver failures (iteration limit, time limit, infeasible constraints) are flagged and counted, the
# command stays safe (clamped last iterate) and the job goes on to the end: exit 0.
"${spray[@]}" --mode modulation --set solver.max_iter=1 --out "$tmp/max_iter" >/dev/null 2>&1 || fail "max_iter=1 run failed"
json "$tmp/max_iter/metrics.json" "m['completed'] and m['cycles'] == 20 and m['solver']['failures'] == 20 and m['solver']['clamped'] == 20"
grep -q ',max_iter,clamped,' "$tmp/max_iter/cycles.csv" || fail "cycles.csv does not flag max_iter cycles"
"${spray[@]}" --mode direct --set solver.time_limit=1e-7 --out "$tmp/time_limit" >/dev/null 2>&1 || fail "time_limit run failed"
json "$tmp/time_limit/metrics.json" "m['completed'] and m['solver']['failures'] == 20"
grep -q ',time_limit,clamped,' "$tmp/time_limit/cycles.csv" || fail "cycles.csv does not flag time_limit cycles"
# The operator's target inside the sprayed points: with a 30 cm avoidance radius every aim point is
# forbidden a few cycles after it was sprayed, the constraint set becomes infeasible.
"$sabench" spray --set operator.rows=1 --set run.approach_cycles=5 --set render.enabled=false --mode constraint --set task.avoid_radius=0.3 --set operator.points=40 --out "$tmp/infeasible" >/dev/null 2>&1 ||
  fail "infeasible constraint run failed"
json "$tmp/infeasible/metrics.json" "m['completed'] and m['cycles'] == 40 and m['solver']['failures'] > 10"
grep -q ',infeasible,clamped,' "$tmp/infeasible/cycles.csv" || fail "cycles.csv does not flag infeasible cycles"
cases=$((cases + 3))

# Simulation instability: stiff actuators without force limits, explicit Euler. The job stops, its
# result says why ("completed": false, stop_reason), exit 1.
mkdir -p "$tmp/unstable"
cp "$scenes"/*.xml "$tmp/unstable/"
sed -i 's/ forcerange="[^"]*"//; s/kp="[0-9]*"/kp="1e7"/' "$tmp/unstable/lwr4.xml"
sed -i 's/integrator="implicit"/integrator="Euler"/' "$tmp/unstable/spray.xml" "$tmp/unstable/grasp.xml"
grep -q 'integrator="Euler"' "$tmp/unstable/spray.xml" || fail "the unstable scene was not made (spray.xml changed?)"
expect 1 "the job stopped: simulation unstable: MuJoCo warning: bad qacc" "in cycle 0" -- "${spray[@]}" --set "scene=\"$tmp/unstable/spray.xml\"" --out "$tmp/unstable_spray"
json "$tmp/unstable_spray/metrics.json" "m['completed'] is False and 'bad qacc' in m['stop_reason']"
expect 1 "a trial stopped: simulation unstable: MuJoCo warning: bad qacc" -- "${grasp[@]}" --set "scene=\"$tmp/unstable/grasp.xml\"" --out "$tmp/unstable_grasp"
json "$tmp/unstable_grasp/metrics.json" "m['completed'] == 0 and 'bad qacc' in m['per_trial'][0]['stop_reason']"

finish test_bad_input

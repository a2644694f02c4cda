#!/usr/bin/env bash
# A command log carries the config it was recorded under, and a replay uses it (issue 24: a 1-object
# trial replayed against the default 6 objects gave "1/6 placed", exit 0). Recorded: a 1-object trial
# under modulation. Replayed with nothing but --log: the recording's config (1 object, modulation),
# the same outcome to the last digit, no warning. Replayed with another mode and object count: it
# runs, and warns naming each key that differs. A log without the config lines (hand-written,
# earlier sabench) warns that none is recorded; a recorded config line that is no JSON object is
# refused (exit 2, naming the file and line). Usage: test_replay.sh path/to/sabench
set -u
sabench=$1
# shellcheck source=tests/lib_cli.sh
source "$(dirname "$0")/lib_cli.sh"
value() {  # value FILE KEY: metrics.json's mean over the trials of KEY, or the top-level KEY
  /usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1])); v=m[sys.argv[2]]; print(v['mean'] if isinstance(v, dict) else v)" "$1" "$2"
}

"$sabench" grasp --mode modulation --trials 1 --set task.objects=1 --set render.enabled=false --quiet --out "$tmp/rec" >/dev/null 2>&1 ||
  fail "the recording run failed"
log=$tmp/rec/commands_1.csv
grep -q '^# sabench given: {.*"task.objects":1' "$log" || fail "commands_1.csv does not carry the given config: $(head -3 "$log")"
grep -q '^# sabench config: {' "$log" || fail "commands_1.csv does not carry the effective config"

# The replay as a user types it: the recording's config, its outcome, no warning.
"$sabench" grasp --trials 1 --log "$log" --quiet --out "$tmp/same" >/dev/null 2>"$tmp/same.err" || fail "the replay failed: $(cat "$tmp/same.err")"
[ -s "$tmp/same.err" ] && fail "a replay under the recorded config warned: $(cat "$tmp/same.err")"
for k in objects_target objects_placed completion_time_s collisions min_clearance_m; do
  a=$(value "$tmp/rec/metrics.json" "$k") b=$(value "$tmp/same/metrics.json" "$k")
  [ "$a" = "$b" ] && echo "ok: replay $k = $b" || fail "replay $k = $b, recorded $a"
done
[ "$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/same/metrics.json'))['config']['mode'])")" = modulation ] ||
  fail "the replay did not run under the recorded mode"

# Another config: runs, and every key that differs is named.
"$sabench" grasp --trials 1 --log "$log" --mode direct --set task.objects=2 --quiet --out "$tmp/other" >/dev/null 2>"$tmp/other.err" ||
  fail "the replay under another config failed: $(cat "$tmp/other.err")"
for pat in 'mode is "direct", the log was recorded under "modulation"' 'task.objects is 2, the log was recorded under 1'; do
  grep -qF "warning: replay of $log: $pat" "$tmp/other.err" && echo "ok: warns: $pat" || fail "no warning '$pat': $(cat "$tmp/other.err")"
done
[ "$(value "$tmp/other/metrics.json" objects_target)" = 2.0 ] || fail "the replay under task.objects=2 did not have 2 objects"

# A log without the config lines; a broken one.
grep -v '^# sabench' "$log" >"$tmp/bare.csv"
out=$("$sabench" grasp --trials 1 --log "$tmp/bare.csv" --check 2>&1 >/dev/null)
grep -qF "the log records no config" <<<"$out" && echo "ok: a log without its config warns" || fail "no warning for a log without config: $out"
sed 's/^# sabench given: {/# sabench given: [/' "$log" >"$tmp/broken.csv"
out=$("$sabench" grasp --trials 1 --log "$tmp/broken.csv" --check 2>&1 >/dev/null)
rc=$?
[ "$rc" = 2 ] && grep -qF "$tmp/broken.csv:2: '# sabench given:' is not followed by a JSON object" <<<"$out" &&
  echo "ok: a broken config line is refused" || fail "broken config line: exit $rc, $out"

finish test_replay

#!/usr/bin/env bash
# Bad input through the real binary: each case must exit non-zero with a one-line error that names
# the culprit. Usage: test_cli.sh path/to/sabench
set -u
sabench=$1
# shellcheck source=tests/lib_cli.sh
source "$(dirname "$0")/lib_cli.sh"

# expect_line CODE PATTERN -- command...: the exit code, and stderr one line holding PATTERN.
expect_line() {
  local code=$1 pattern=$2
  shift 3
  local out rc
  out=$("$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -ne "$code" ] || ! grep -qF -- "$pattern" <<<"$out" || [ "$(wc -l <<<"$out")" -ne 1 ]; then
    echo "FAIL: $* -> exit $rc (want $code), stderr: $out (want one line containing: $pattern)"
    failures=$((failures + 1))
  else
    echo "ok: $pattern"
  fi
}

printf '<mujoco><worldbody><body></mujoco>\n' >"$tmp/malformed.xml"
cp "$scenes"/*.xml "$tmp/"
sed -i 's/name="flange"/name="not_flange"/' "$tmp"/lwr4_*.xml
printf '[render]\nwidht = 10\n' >"$tmp/typo.toml"
printf '[render]\nwidth = "wide"\n' >"$tmp/type.toml"

expect_line 2 "scene 'no/such/scene.xml': no such file" -- "$sabench" render --scene no/such/scene.xml --out "$tmp/a.png"
expect_line 2 "not a valid MJCF model" -- "$sabench" render --scene "$tmp/malformed.xml" --out "$tmp/a.png"
expect_line 2 "scene '$tmp/spray.xml' has no site named 'flange'" -- "$sabench" render --scene "$tmp/spray.xml" --out "$tmp/a.png"
expect_line 2 "unknown key 'render.nope'" -- "$sabench" render --scene spray --set render.nope=1 --out "$tmp/a.png"
expect_line 2 "--set 'render.width': expected key=value" -- "$sabench" render --set render.width --out "$tmp/a.png"
expect_line 2 "$tmp/typo.toml:2: unknown key 'render.widht'" -- "$sabench" render --config "$tmp/typo.toml" --out "$tmp/a.png"
expect_line 2 "key 'render.width': expected an integer" -- "$sabench" render --config "$tmp/type.toml" --out "$tmp/a.png"
expect_line 2 "no camera named 'nope'" -- "$sabench" render --scene spray --camera nope --out "$tmp/a.png"
expect_line 2 "out of range" -- "$sabench" render --scene spray --width 5000 --out "$tmp/a.png"
expect_line 1 "cannot create directory" -- "$sabench" render --scene spray --width 32 --height 24 --out /proc/nope/a.png
[ -e "$tmp/a.png" ] && { echo "FAIL: a failed run left $tmp/a.png behind"; failures=$((failures + 1)); }

# And the good path: a PNG of the requested size.
if "$sabench" render --scene spray --width 64 --height 48 --out "$tmp/ok.png" >/dev/null; then
  size=$(od -An -tu1 -j16 -N8 "$tmp/ok.png" | tr -s ' ')
  [ "$size" = " 0 0 0 64 0 0 0 48" ] || { echo "FAIL: PNG header size is$size"; failures=$((failures + 1)); }
else
  echo "FAIL: render of spray failed"; failures=$((failures + 1))
fi

# Videos of runs: 25 frames per simulated second, encoded by ffmpeg, a bare name inside --out.
short=(--set operator.points=20 --set operator.rows=1 --set run.approach_cycles=5 --set render.enabled=false
       --set render.width=160 --set render.height=120)
video_check() {  # FILE SECONDS: the video lasts SECONDS at 25 fps
  local frames duration
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$1")
  duration=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$1")
  # A frame at t = 0, 0.04, ... up to the end: int(25 s) + 1 of them, each 0.04 s long.
  if [ "$frames" = "$(awk -v s="$2" 'BEGIN { print int(s * 25 + 1e-9) + 1 }')" ] &&
     awk -v d="$duration" -v f="$frames" 'BEGIN { exit !(d > f / 25 - 0.005 && d < f / 25 + 0.005) }'; then
    echo "ok: $1: $frames frames, $duration s"
  else
    echo "FAIL: $1: $frames frames, $duration s (want $2 s at 25 fps)"; failures=$((failures + 1))
  fi
}
if "$sabench" spray "${short[@]}" --quiet --video run.mp4 --out "$tmp/v_spray" >/dev/null; then
  video_check "$tmp/v_spray/run.mp4" 0.5  # 25 cycles of 20 ms
else
  echo "FAIL: spray --video"; failures=$((failures + 1))
fi
if "$sabench" grasp --trials 2 --set task.objects=1 --set run.time_limit=1 --set render.enabled=false \
    --set render.width=160 --set render.height=120 --quiet --video "$tmp/grasp.mp4" --out "$tmp/v_grasp" >/dev/null; then
  video_check "$tmp/grasp.mp4" 1.0  # trial 1 only
else
  echo "FAIL: grasp --video"; failures=$((failures + 1))
fi
ls -a "$tmp" | grep -q "partial" && { echo "FAIL: a video left a partial file"; failures=$((failures + 1)); }

# Progress: without a terminal, a line every 5 s and a last one; --quiet: none.
err=$("$sabench" spray --trials 5 --set render.enabled=false --out "$tmp/p_spray" 2>&1 >/dev/null)
if grep -q "^spray modulation: .*/2845 cycles, .* cycles/s, elapsed .*, left" <<<"$err" &&
   grep -q "^spray modulation: 2845/2845 cycles" <<<"$err"; then
  echo "ok: progress lines without a terminal"
else
  echo "FAIL: progress without a terminal: $err"; failures=$((failures + 1))
fi
err=$("$sabench" spray "${short[@]}" --quiet --out "$tmp/q_spray" 2>&1 >/dev/null)
[ -z "$err" ] && echo "ok: --quiet prints nothing" || { echo "FAIL: --quiet printed: $err"; failures=$((failures + 1)); }

# --- the help as a person reads it: one value name (not CLI11's TEXT:FILE:FILE), no {false}, the
# required options marked, an example and the files written in every subcommand's help.
for c in spray grasp sweep reproduce compare merge render config; do
  h=$("$sabench" "$c" --help 2>&1)
  bad=$(grep -nE 'TEXT:|:FILE:|\{false\}|\{true\}|INT:INT|FLOAT:FLOAT' <<<"$h")
  if [ -n "$bad" ] || ! grep -q '^Example' <<<"$h" || ! grep -qE '^Writes|Writes nothing|Writes the|Writes into' <<<"$h"; then
    echo "FAIL: $c --help: artefacts '$bad' or no Example/Writes line"
    failures=$((failures + 1))
  else
    echo "ok: $c --help names each value once and has an example and what it writes"
  fi
done
for c in "sweep:file FILE REQUIRED" "compare:fresh DIR REQUIRED" "merge:--out PATH REQUIRED" "render:--out PATH REQUIRED" "spray:required unless --check"; do
  "$sabench" "${c%%:*}" --help | grep -qF -- "${c#*:}" && echo "ok: ${c%%:*} --help marks '${c#*:}'" ||
    { echo "FAIL: ${c%%:*} --help lacks '${c#*:}'"; failures=$((failures + 1)); }
done

# --- compare finds the committed reference from the data directory, whatever the working directory:
# the committed results/ against itself (the default reference) matches.
mkdir -p "$tmp/elsewhere"
# A copy of it as the fresh run: compare refuses a directory against itself.
cp -r "$here/../results" "$tmp/fresh"
out=$(cd "$tmp/elsewhere" && "$sabench" compare "$tmp/fresh" 2>&1)
rc=$?
if [ $rc -eq 0 ] && grep -q "against the reference .*/results:" <<<"$out"; then
  echo "ok: compare outside the checkout takes the checkout's results/ as its reference"
else
  echo "FAIL: compare outside the checkout: exit $rc: $(head -3 <<<"$out")"; failures=$((failures + 1))
fi

finish test_cli

#!/usr/bin/env bash
# Bad input through the real binary: each case must exit non-zero with a one-line error that names
# the culprit. Usage: test_cli.sh path/to/sabench
set -u
sabench=$1
here=$(cd "$(dirname "$0")" && pwd)
scenes="$here/../scenes"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

# expect CODE PATTERN -- command...
expect() {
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

expect 2 "scene 'no/such/scene.xml': no such file" -- "$sabench" render --scene no/such/scene.xml --out "$tmp/a.png"
expect 2 "not a valid MJCF model" -- "$sabench" render --scene "$tmp/malformed.xml" --out "$tmp/a.png"
expect 2 "scene '$tmp/spray.xml' has no site named 'flange'" -- "$sabench" render --scene "$tmp/spray.xml" --out "$tmp/a.png"
expect 2 "unknown key 'render.nope'" -- "$sabench" render --scene spray --set render.nope=1 --out "$tmp/a.png"
expect 2 "--set 'render.width': expected key=value" -- "$sabench" render --set render.width --out "$tmp/a.png"
expect 2 "$tmp/typo.toml:2: unknown key 'render.widht'" -- "$sabench" render --config "$tmp/typo.toml" --out "$tmp/a.png"
expect 2 "key 'render.width': expected an integer" -- "$sabench" render --config "$tmp/type.toml" --out "$tmp/a.png"
expect 2 "no camera named 'nope'" -- "$sabench" render --scene spray --camera nope --out "$tmp/a.png"
expect 2 "out of range" -- "$sabench" render --scene spray --width 5000 --out "$tmp/a.png"
expect 1 "cannot create directory" -- "$sabench" render --scene spray --width 32 --height 24 --out /proc/nope/a.png
[ -e "$tmp/a.png" ] && { echo "FAIL: a failed run left $tmp/a.png behind"; failures=$((failures + 1)); }

# And the good path: a PNG of the requested size.
if "$sabench" render --scene spray --width 64 --height 48 --out "$tmp/ok.png" >/dev/null; then
  size=$(od -An -tu1 -j16 -N8 "$tmp/ok.png" | tr -s ' ')
  [ "$size" = " 0 0 0 64 0 0 0 48" ] || { echo "FAIL: PNG header size is$size"; failures=$((failures + 1)); }
else
  echo "FAIL: render of spray failed"; failures=$((failures + 1))
fi

[ "$failures" -eq 0 ] && echo "all CLI cases passed" || exit 1

#!/usr/bin/env bash
# An installed copy stands alone (README "Installing"): `cmake --install` into a temporary prefix,
# nothing else copied, then the installed binary, run from another directory, renders a scene, runs
# a tiny spraying job and a three-run sweep (children: the installed binary again), its scripts run,
# a copy of the prefix moved elsewhere still works, and SABENCH_DATA_DIR points it at other data.
# No path of the checkout or the build tree is compiled into the installed binaries.
# Usage: tests/test_install.sh BUILD_DIR
set -euo pipefail
if [ $# -ne 1 ] || [ ! -d "$1" ]; then
  echo "usage: tests/test_install.sh BUILD_DIR   (a configured and built build directory)" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
bin=$prefix/bin/sabench
data=$prefix/share/sabench
for f in "$bin" "$prefix/bin/sabench-microbench" "$prefix/bin/sabench-ratios" "$data/scenes/spray.xml" \
  "$data/bench/fig7.toml" "$data/bench/paper.toml" "$data/scripts/make-figures" "$data/scripts/figures_grasp.py" "$data/scripts/cluster/slurm-sweep.sbatch"; do
  [ -e "$f" ] || fail "cmake --install did not install $f"
done

# Compiled-in paths: the binaries' own strings (debug info, which names the sources, left out).
for f in "$prefix"/bin/*; do
  strip --strip-debug -o "$tmp/stripped" "$f"
  if strings "$tmp/stripped" | grep -F -e "$src" -e "$build"; then
    fail "$f holds a path of the checkout ($src) or the build tree ($build)"
  fi
done
echo "ok: installed binaries hold no path of the checkout or the build tree"

work=$tmp/elsewhere
mkdir "$work"
cd "$work"
"$bin" --version >version.txt
for what in "sabench " "git revision " "MuJoCo " "Ipopt " "NLopt "; do
  grep -q "^$what" version.txt || fail "sabench --version lacks '$what': $(cat version.txt)"
done
"$bin" render --scene spray --camera overview --width 64 --height 48 --out scene.png >/dev/null
[ -s scene.png ] || fail "render wrote no scene.png"
tiny=(--set operator.points=20 --set operator.rows=1 --set run.approach_cycles=5 --set render.enabled=false)
"$bin" spray --mode modulation "${tiny[@]}" --out job >/dev/null
[ -s job/metrics.json ] || fail "spray wrote no metrics.json"
"$bin" sweep --help >/dev/null || fail "sweep --help failed"
"$bin" sweep "$src/tests/data/tiny_sweep.toml" --jobs 2 --out sweep >/dev/null
[ "$(grep -c ',ok,' sweep/runs.csv)" -eq 3 ] || fail "the sweep did not finish its 3 runs: $(cat sweep/runs.csv)"
echo "ok: the installed binary renders, sprays and sweeps from $work"
# A copy of the installed results/ as the run (compare R R is refused: a run matches itself).
cp -r "$data/results" fresh
"$bin" compare fresh >compare.txt || fail "installed compare of a copy of the installed results/ against its default reference: exit $?"
grep -qF "against the reference $data/results" compare.txt || fail "installed compare did not default to $data/results: $(head -2 compare.txt)"
echo "ok: the installed compare finds the installed reference share/sabench/results by itself"

# The installed scripts find the installed sweep files (bench/paper.toml) and run.
/usr/bin/python3 "$data/scripts/make-figures" --help >/dev/null || fail "installed make-figures --help failed"
/usr/bin/python3 "$data/scripts/spray-timing" job --points 0,5 | grep -q '^| modulation' ||
  fail "installed spray-timing gave no table for the job"
/usr/bin/python3 "$data/scripts/plot-bench" --help >/dev/null || fail "installed plot-bench --help failed"
mkdir empty
set +e
err=$(/usr/bin/python3 "$data/scripts/make-figures" empty 2>&1)
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "holds no sweep results" <<<"$err" || fail "installed make-figures on an empty root: exit $rc: $err"
[ -z "$(ls -A empty)" ] || fail "make-figures wrote into an empty root it refused"
echo "ok: the installed scripts run (make-figures found bench/paper.toml and figure_style.py)"

# The Python package, where it was built (SABENCH_PYTHON): imported from the prefix, from
# elsewhere, it finds the prefix's scenes and runs a small job; its module names no build path.
pkg=$prefix/lib/python3/site-packages
if [ -f "$build/python/sabench/__init__.py" ]; then
  [ -f "$pkg/sabench/__init__.py" ] && ls "$pkg"/sabench/_sabench*.so >/dev/null 2>&1 ||
    fail "cmake --install did not install the Python package into $pkg/sabench"
  strip --strip-debug -o "$tmp/stripped" "$pkg"/sabench/_sabench*.so
  if strings "$tmp/stripped" | grep -F -e "$src" -e "$build"; then
    fail "the installed Python module holds a path of the checkout ($src) or the build tree ($build)"
  fi
  out=$(env -u SABENCH_DATA_DIR PYTHONPATH="$pkg" /usr/bin/python3 -c '
import os, sabench
r = sabench.run("spray", {"mode": "modulation", "operator.points": 20, "operator.rows": 1,
                          "run.approach_cycles": 5, "render.enabled": False})
print(sabench.__file__, os.environ["SABENCH_DATA_DIR"], r.metrics["completed"], len(r.cycles))') ||
    fail "the installed Python package did not import and run from $work"
  grep -qF "$pkg/sabench/__init__.py $data True" <<<"$out" ||
    fail "the installed Python package should be imported from $pkg with the data in $data: $out"
  echo "ok: the installed Python package imports from the prefix and runs with its data"
fi

# Relocatable: the data is found relative to the binary, wherever the prefix is.
mv "$prefix" "$tmp/moved"
"$tmp/moved/bin/sabench" render --scene grasp --camera overview --width 32 --height 24 --out moved.png >/dev/null ||
  fail "a moved prefix does not find its scenes"

# SABENCH_DATA_DIR comes first: a scene only there is found, and only with it set.
cp -r "$tmp/moved/share/sabench" "$tmp/other"
cp "$tmp/other/scenes/spray.xml" "$tmp/other/scenes/probe.xml"
SABENCH_DATA_DIR=$tmp/other "$tmp/moved/bin/sabench" render --scene probe --camera overview --width 32 --height 24 \
  --out probe.png >/dev/null || fail "SABENCH_DATA_DIR=$tmp/other: the scene 'probe' there was not found"
set +e
err=$("$tmp/moved/bin/sabench" render --scene probe --out probe2.png 2>&1)
rc=$?
err_env=$(SABENCH_DATA_DIR=$tmp/nowhere "$tmp/moved/bin/sabench" render --scene spray --out x.png 2>&1)
rc_env=$?
set -e
[ $rc -eq 2 ] && grep -qF "moved/share/sabench/scenes" <<<"$err" ||
  fail "without SABENCH_DATA_DIR 'probe' should be unknown in the installed scenes (exit 2): exit $rc: $err"
[ $rc_env -eq 2 ] && grep -qF "SABENCH_DATA_DIR='$tmp/nowhere'" <<<"$err_env" ||
  fail "a SABENCH_DATA_DIR without scenes/ should be exit 2 naming it: exit $rc_env: $err_env"
echo "ok: a moved prefix works; SABENCH_DATA_DIR is used first, and a bad one is named"

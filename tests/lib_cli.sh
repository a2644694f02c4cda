# shellcheck shell=bash disable=SC2034  # sourced: the variables are the callers'
# The one preamble of the script tests (tests/*.sh, tests/plugin/, tests/experiment_plugin/),
# sourced after `sabench=$1`: sets here (tests/), scenes, data, tmp (removed on exit), out,
# failures, cases, short and spray; fail, ok, json, json_value and finish; and the helpers of the
# command-line cases (error_line, has_fragments, expect).
sabench=$(realpath "$sabench")  # the cases may run from another directory
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
scenes=$(cd "$here/../scenes" && pwd)
data="$here/data"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
cases=0
out="$tmp/out"  # expect's cases write here; it must not exist after an exit-2 case

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
  return 1
}
ok() { echo "ok: $*"; }

# finish NAME: the summary line; exit status 0 when nothing failed.
finish() {
  if [ "$cases" -gt 0 ]; then echo "$1: $cases cases, $failures failures"
  elif [ "$failures" -eq 0 ]; then echo "$1: all passed"
  else echo "$1: $failures failure(s)"; fi
  [ "$failures" -eq 0 ] || exit 1
}

# error_line STDERR: sabench's one error line, or CLI11's first line (no prefix, then a hint line).
error_line() {
  local line
  line=$(grep -aF "sabench: error:" <<<"$1" || true)  # -a: a path's bytes that are no UTF-8 are text too
  [ -z "$line" ] && line=$(head -n1 <<<"$1")
  printf '%s' "$line"
}

# has_fragments LINE FRAGMENT...: every fragment is in LINE (else prints the missing one).
has_fragments() {
  local line=$1 f
  shift
  for f in "$@"; do
    grep -aqF -- "$f" <<<"$line" || { echo "$f"; return 1; }
  done
}

# expect CODE FRAGMENT... -- command...: the exit code, one error line holding every fragment, and
# on exit 2 nothing at $out.
expect() {
  local code=$1 frags=() err rc line missing
  shift
  while [ "$1" != "--" ]; do frags+=("$1"); shift; done
  shift
  cases=$((cases + 1))
  rm -rf "$out"
  err=$("$@" 2>&1 >/dev/null)
  rc=$?
  line=$(error_line "$err")
  if [ "$rc" -ne "$code" ]; then
    fail "exit $rc, want $code: $*"$'\n'"  stderr: $err"
    return
  fi
  if [ "$(grep -c . <<<"$line")" -ne 1 ]; then
    fail "want one error line: $*"$'\n'"  stderr: $err"
    return
  fi
  if ! missing=$(has_fragments "$line" "${frags[@]}"); then
    fail "error lacks '$missing': $*"$'\n'"  stderr: $err"
    return
  fi
  if [ "$code" -eq 2 ] && [ -e "$out" ]; then
    fail "exit 2 but $out was written: $*"
    return
  fi
  echo "ok: [$code] ${frags[0]}"
}

# json FILE PYTHON-EXPR: the expression over the parsed file `m` must be true.
json() {
  /usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1])); sys.exit(0 if ($2) else 1)" "$1" ||
    fail "$1: not true: $2 ($(head -c 400 "$1" 2>/dev/null))"
}

# json_value FILE PYTHON-EXPR: prints the expression over the parsed file `d`.
json_value() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# A short spraying job: 5 approach and 20 spraying cycles, no scene render.
short=(--set operator.points=20 --set operator.rows=1 --set run.approach_cycles=5 --set render.enabled=false)
spray=("$sabench" spray "${short[@]}")

# Helpers for the end-to-end scripts: a temporary directory and assertions with clear messages.
set -euo pipefail
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { echo "PASS: $(basename "$0")"; }
expect_contains() { grep -qF -- "$2" "$1" || { echo "--- $1:" >&2; head -c 2000 "$1" >&2; fail "'$2' not found in $1"; }; }
expect_not_contains() { ! grep -qF -- "$2" "$1" || fail "'$2' unexpectedly found in $1"; }
# expect_exit CODE cmd...: runs cmd with stdout to $T/stdout and stderr to $T/stderr.
expect_exit() {
  local want=$1; shift
  local got=0
  "$@" > "$T/stdout" 2> "$T/stderr" || got=$?
  [ "$got" = "$want" ] || { cat "$T/stderr" >&2; fail "'$*' exited $got, expected $want"; }
}
# json FILE FILTER: a jq filter applied to the JSON object in FILE (raw output).
json() { jq -er "$2" "$1" || fail "jq '$2' failed on $1"; }
# near A B TOL: |A - B| <= TOL
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }' || fail "$1 is not within $3 of $2"; }

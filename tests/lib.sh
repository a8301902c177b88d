# lib.sh — helpers for black-box tests of the dentsim program.
# Source it; $DENTSIM is the program.  Each check prints ok/FAIL and counts.
# End a script with `finish`, which prints "N passed, N failed" and exits.
PASSED=0
FAILED=0
ok()   { echo "ok    $*"; PASSED=$((PASSED + 1)); }
fail() { echo "FAIL  $*"; FAILED=$((FAILED + 1)); }
finish() { echo "$PASSED passed, $FAILED failed"; [ "$FAILED" -eq 0 ]; exit $?; }
# expect_fail NAME STATUS NEEDLE -- ARGS...: run dentsim, expect exit STATUS and
# NEEDLE (grep -F) in its stderr.
expect_fail() {
  local name=$1 want=$2 needle=$3; shift 4
  local err rc
  err=$("$DENTSIM" "$@" 2>&1 >/dev/null); rc=$?
  if [ "$rc" -ne "$want" ]; then fail "$name: exit $rc, want $want ($err)"; return; fi
  if ! printf '%s' "$err" | grep -qF -- "$needle"; then fail "$name: message '$err' lacks '$needle'"; return; fi
  ok "$name"
}
# json_get FILE-OR-- EXPR: evaluate a Python expression on the JSON object `j`.
json_get() { "$PYTHON" -c "import json,sys; j=json.load(open(sys.argv[1]) if sys.argv[1]!='-' else sys.stdin); print($2)" "$1"; }
# close A B REL: |A-B| <= REL*|B|
close() { "$PYTHON" -c "import sys; a,b,r=map(float,sys.argv[1:]); sys.exit(0 if abs(a-b)<=r*abs(b) else 1)" "$1" "$2" "$3"; }

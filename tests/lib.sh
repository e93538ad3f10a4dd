# Helpers the shell tests share, sourced after they set T (their scratch folder):
# fail counts a failed check; expect_error checks a command's one-line error.
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error DESCRIPTION EXPECTED-SUBSTRING COMMAND...: COMMAND exits 1 with exactly one
# line on stderr besides warnings, "octrace: error: ..." holding EXPECTED-SUBSTRING.
expect_error() {
  local desc=$1 want=$2
  shift 2
  "$@" > "$T/out" 2> "$T/err"
  local rc=$?
  [ $rc -eq 1 ] || { fail "$desc: exit $rc, expected 1 ($(head -c 300 "$T/err"))"; return; }
  [ "$(grep -vc '^octrace: warning: ' "$T/err")" -eq 1 ] || { fail "$desc: expected one error line, got: $(cat "$T/err")"; return; }
  grep -q '^octrace: error: ' "$T/err" || fail "$desc: no 'octrace: error:' prefix: $(cat "$T/err")"
  grep -qF -- "$want" "$T/err" || fail "$desc: '$want' not in: $(cat "$T/err")"
}

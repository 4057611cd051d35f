# Shared by the shell tests (sourced): a private $tmp, a failure count, and `expect`.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }

# expect CODE STDERR-SUBSTRING -- command...: the exit code, and (with a substring) an error
# that is exactly one "srse: " line containing it. Returns non-zero on a mismatch.
expect() {
  local code=$1 pattern=$2
  shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" -ne "$code" ]; then
    fail "'$*' exited $got, expected $code: $(head -3 "$tmp/err")"; return 1
  fi
  if [ -n "$pattern" ]; then
    if ! grep -qF -- "$pattern" "$tmp/err"; then
      fail "'$*': stderr lacks '$pattern': $(cat "$tmp/err")"; return 1
    fi
    if [ "$(wc -l <"$tmp/err")" -ne 1 ] || ! grep -q '^srse: ' "$tmp/err"; then
      fail "'$*': error is not one 'srse: ' line: $(cat "$tmp/err")"; return 1
    fi
  fi
  ok "$*"
}

# Shared by the CLI test scripts: a scratch folder removed on exit, and `check NAME CONDITION`,
# which counts and reports, then `finish` prints the closing line and sets the exit status.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0 passed=0
check() { if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; failed=$((failed + 1)); fi; }
finish() {
  echo "$passed passed, $failed failed"
  [[ $failed -eq 0 ]]
}

#!/usr/bin/env bash
# Runs every case of tests/inputs/bad/ through `millopt simulate` (scene-*), `millopt calibrate`
# (calibration-*) or `millopt optimize` (study-*): each must exit 2, name its file and the expected fragment
# (file: /json/path: message) on stderr, and write nothing.
set -u
millopt=$1
corpus=$2
failed=0 passed=0
for input in "$corpus"/scene-*.json "$corpus"/calibration-*.json "$corpus"/study-*.json; do
  case $(basename "$input") in scene-*) command=simulate ;; calibration-*) command=calibrate ;; *) command=optimize ;; esac
  expect_file=${input%.json}.expect
  expected=$(cat "$expect_file")
  out=$(mktemp -d)/never-created
  err=$("$millopt" $command "$input" --out "$out" 2>&1 >/dev/null)
  rc=$?
  problem=""
  [[ $rc -eq 2 ]] || problem="exit status $rc, expected 2"
  [[ -z $problem && $err != *"$input"* ]] && problem="message does not name the file"
  [[ -z $problem && $err != *"$expected"* ]] && problem="message lacks: $expected"
  [[ -z $problem && -e $out ]] && problem="output directory was created"
  if [[ -n $problem ]]; then
    echo "FAIL $(basename "$input"): $problem"
    echo "     got: $err"
    failed=$((failed + 1))
  else
    passed=$((passed + 1))
  fi
done
echo "$passed passed, $failed failed"
[[ $failed -eq 0 && $passed -gt 0 ]]

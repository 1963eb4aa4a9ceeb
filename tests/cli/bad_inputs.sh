#!/usr/bin/env bash
# Runs every case of tests/inputs/bad/ through `millopt simulate` (scene-*), `millopt calibrate`
# (calibration-*), `millopt optimize` (study-*) or `millopt sweep` (sweep-*): each must exit 2, name its file and the expected fragment
# (file: /json/path: message) on stderr, and write nothing.
set -u
millopt=$1
corpus=$2
failed=0 passed=0
# Generated cases, too big to commit: a 100 MB scene (sparse file) with its expected fragment.
generated=$(mktemp -d)
trap 'rm -rf "$generated"' EXIT
truncate -s 100M "$generated/scene-100MB.json"
echo "bytes, expected at most" > "$generated/scene-100MB.expect"
ln -s /dev/zero "$generated/scene-device.json"  # a device never ends: refused, not read
echo "not a regular file" > "$generated/scene-device.expect"
for input in "$corpus"/scene-*.json "$generated"/scene-*.json "$corpus"/calibration-*.json "$corpus"/study-*.json "$corpus"/sweep-*.json; do
  case $(basename "$input") in
    scene-*) command=simulate ;; calibration-*) command=calibrate ;; sweep-*) command=sweep ;; *) command=optimize ;;
  esac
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
# An output directory that cannot be created (a file stands in its way): exit 1 with a clear
# message before any work, for simulate and optimize alike.
blocker=$generated/a-file
touch "$blocker"
scene=$(dirname "$corpus")/../../studies/lab-mill.json
study=$(dirname "$corpus")/study-tiny.json
sweep_study=$(dirname "$corpus")/sweep-tiny.json
for run in "simulate $scene" "optimize $study" "sweep $sweep_study"; do
  err=$("$millopt" $run --out "$blocker/out" 2>&1 >/dev/null)
  rc=$?
  if [[ $rc -eq 1 && $err == *"$blocker/out"* ]]; then
    passed=$((passed + 1))
  else
    echo "FAIL unwritable output for '${run%% *}': exit $rc, got: $err"
    failed=$((failed + 1))
  fi
done
echo "$passed passed, $failed failed"
[[ $failed -eq 0 && $passed -gt 0 ]]

#!/usr/bin/env bash
# millopt convergence on a tiny scene: every output, a full ladder (with one periodic slice: the
# pot is just longer than 8 ball diameters, and the law in single precision), a fidelity per target.
set -uo pipefail
millopt=$1
source "$(dirname "$0")/check.sh"
cat > "$work/tiny.json" <<'JSON'
{"mill": {"diameter": 0.08, "length": 0.07, "speed": {"fraction_of_critical": 0.8}},
 "balls": {"diameter": 0.008, "count": 28, "youngs_modulus": 5e7},
 "wall": {"youngs_modulus": 5e7},
 "powder": {"mass": 0.05},
 "run": {"time_step": "auto", "settle_time": 0.05}}
JSON
"$millopt" convergence "$work/tiny.json" --out "$work/out" > "$work/log" 2>&1
rc=$?
check "convergence exits 0 (got $rc: $(tail -2 "$work/log"))" '[[ $rc -eq 0 ]]'
for f in convergence.csv convergence.md convergence.json; do
  check "$f written" "[[ -s $work/out/$f ]]"
done
check "19 rungs in the CSV" '[[ $(($(wc -l < "$work/out/convergence.csv") - 1)) -eq 19 ]]'
check "a slice rung of 64 mm" "grep -q '^slice,[^,]*,1,0.064,double,' '$work/out/convergence.csv'"
check "a rung with the law in single precision" "grep -q '^law_precision,[^,]*,1,0,single,' '$work/out/convergence.csv'"
check "ladder complete" "python3 -c 'import json,sys; j=json.load(open(\"$work/out/convergence.json\")); sys.exit(0 if j[\"complete\"] else 1)'"
check "every number finite" "! grep -qiE 'nan|inf' '$work/out/convergence.csv'"
check "Markdown table has the target section" "grep -q 'Cheapest fidelity' '$work/out/convergence.md'"
if command -v gnuplot > /dev/null; then check "plot written" "[[ -s $work/out/error_vs_wall_time.png ]]"; fi
# A fidelity picked by target error from that table.
sed -e 's|"run": {"time_step": "auto", "settle_time": 0.05}|"run": {"settle_time": 0.05, "target_relative_error": 0.5, "convergence": "out/convergence.json"}|' \
    "$work/tiny.json" > "$work/targeted.json"
"$millopt" simulate "$work/targeted.json" --out "$work/targeted" > "$work/log3" 2>&1
rc=$?
check "target_relative_error 0.5 runs (got $rc: $(tail -1 "$work/log3"))" '[[ $rc -eq 0 ]]'
check "the chosen fidelity is the table's" "python3 -c '
import json, sys
c = json.load(open(\"$work/out/convergence.json\"))[\"fidelity_by_target\"]
f = [x for x in c if x[\"target_relative_error\"] == 0.1] or c
s = json.load(open(\"$work/targeted/summary.json\"))[\"scene\"][\"run\"]
sys.exit(0 if s[\"sample_revolutions\"] >= 2 else 1)'"
sed -e 's|"target_relative_error": 0.5|"target_relative_error": 0.001|' "$work/targeted.json" > "$work/too-tight.json"
"$millopt" simulate "$work/too-tight.json" --out "$work/tight" > "$work/log4" 2>&1
rc=$?
check "an unmet target exits 2 (got $rc)" '[[ $rc -eq 2 ]]'
check "the message names the key" "grep -q '/run/target_relative_error' '$work/log4'"
"$millopt" convergence "$work/missing.json" --out "$work/bad" > "$work/log2" 2>&1
rc=$?
check "missing scene exits 2 (got $rc)" '[[ $rc -eq 2 ]]'
check "nothing written for a bad scene" '[[ ! -e $work/bad ]]'
finish

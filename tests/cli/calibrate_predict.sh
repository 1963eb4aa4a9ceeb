#!/usr/bin/env bash
# `millopt calibrate` and `millopt predict` end to end on a tiny calibration: calibration.json with
# its keys, the report, finished DEM runs reused on a second run, predictions with uncertainty,
# and refusals (target below the grinding limit, E_W far outside the calibrated range).
set -u
millopt=$1
input=$2
source "$(dirname "$0")/check.sh"

"$millopt" calibrate "$input" --out "$work/cal" > "$work/log1" 2>&1
rc=$?
check "calibrate exits 0 (got $rc: $(tail -3 "$work/log1"))" '[[ $rc -eq 0 ]]'
for key in form coefficients coefficients_stderr r_squared fitted_range experiments kp kp_stderr \
           specific_impact_energy specific_impact_energy_stderr scene_hash illustrative provenance; do
  check "calibration.json has $key" "grep -q '\"$key\"' '$work/cal/calibration.json'"
done
check "illustrative data said so in the report" "grep -q 'ILLUSTRATIVE' '$work/cal/report.md'"
check "no NaN (null) in calibration.json" "! grep -q null '$work/cal/calibration.json'"
if command -v gnuplot > /dev/null; then check "Kp-E_W plot written" '[[ -s $work/cal/kp_vs_ew.png ]]'; fi
cp "$work/cal/calibration.json" "$work/first.json"
"$millopt" calibrate "$input" --out "$work/cal" > "$work/log2" 2>&1
check "second run reuses the finished DEM runs" "[[ \$(grep -c 'reused finished run' '$work/log2') -eq 2 ]]"
check "same calibration on reuse" "cmp -s '$work/first.json' '$work/cal/calibration.json'"

summary=$(ls "$work"/cal/runs/*/summary.json | head -1)
"$millopt" predict --calibration "$work/cal/calibration.json" --summary "$summary" --initial-d50 40e-6 --target-d50 10e-6 > "$work/p" 2>&1
rc=$?
check "predict exits 0 (got $rc: $(cat "$work/p"))" '[[ $rc -eq 0 ]]'
check "predict prints Kp with its error" "grep -qE '^Kp  = .* \+- ' '$work/p'"
check "predict prints the time to target" "grep -q 'time to D50' '$work/p'"
"$millopt" predict --calibration "$work/cal/calibration.json" --summary "$summary" --initial-d50 40e-6 --target-d50 5e-6 > "$work/p2" 2>&1
rc=$?
check "target below the grinding limit refused with exit 2 (got $rc)" '[[ $rc -eq 2 ]] && grep -q "grinding limit" "$work/p2"'
"$millopt" predict --calibration "$work/cal/calibration.json" --summary "$summary" --initial-d50 40e-6 --target-d50 50e-6 > "$work/p4" 2>&1
rc=$?
check "target above D_0 refused with exit 2 (got $rc)" '[[ $rc -eq 2 ]] && grep -q "above the initial D50" "$work/p4"'
# A grinding rate stated in min^-0.5 is converted: 0.3 min^-0.5 = 0.3/sqrt(60) s^-0.5.
python3 - "$input" "$work/stated.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
c["experiments"][0].pop("grinding_curve")
c["experiments"][0]["kp"] = {"value": 0.3, "stderr": 0.01, "unit": "min^-0.5"}
json.dump(c, open(sys.argv[2], "w"))
PY
"$millopt" calibrate "$work/stated.json" --out "$work/cal2" > "$work/log3" 2>&1
check "stated Kp converted from min^-0.5" "python3 -c \"import json,sys; e=json.load(open('$work/cal2/calibration.json'))['experiments'][0]; sys.exit(abs(e['kp']-0.3/60**0.5)>1e-12 or e['kp_source']!='stated')\""
sed 's/"specific_impact_energy": [0-9][0-9.e+-]*/"specific_impact_energy": 1e6/' "$summary" > "$work/far.json"
"$millopt" predict --calibration "$work/cal/calibration.json" --summary "$work/far.json" --initial-d50 40e-6 --target-d50 10e-6 > "$work/p3" 2>&1
rc=$?
check "E_W far outside the calibrated range refused (got $rc)" '[[ $rc -eq 2 ]] && grep -q "outside the calibrated range" "$work/p3"'

finish

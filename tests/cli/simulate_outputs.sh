#!/usr/bin/env bash
# `millopt simulate` end to end on tiny scenes: summary.json with its keys, snapshots in CSV, VTP
# and PVD, and a numerical blow-up ending in exit 3 with the diagnosis in summary.json.
set -u
millopt=$1
source "$(dirname "$0")/check.sh"

cat > "$work/tiny.json" <<'JSON'
{"mill": {"diameter": 0.08, "length": 0.04, "fins": {"count": 2, "height": 0.005, "width": 0.004},
          "speed": {"fraction_of_critical": 0.8}},
 "balls": {"diameter": 0.008, "count": 30, "youngs_modulus": 5e7},
 "wall": {"youngs_modulus": 5e7},
 "powder": {"mass": 0.05},
 "run": {"time_step": "auto", "settle_time": 0.05, "warmup_revolutions": 0.2, "sample_revolutions": 2},
 "output": {"snapshot_times": [0.1, 0.3]}}
JSON
"$millopt" simulate "$work/tiny.json" --out "$work/out" > "$work/log" 2>&1
rc=$?
check "stability figures in summary.json" "grep -q '\"steps_per_contact\"' '$work/out/summary.json'"
check "tiny scene exits 0 (got $rc: $(tail -2 "$work/log"))" '[[ $rc -eq 0 ]]'
for key in specific_impact_energy specific_impact_energy_stderr collisions collision_rate power power_stderr balls \
           time_step steps sampled_time wall_time particle_steps_per_second scene provenance collision_energy_spectrum; do
  check "summary.json has $key" "grep -q '\"$key\"' '$work/out/summary.json'"
done
check "no NaN in summary.json (written as null)" "! grep -q 'null' '$work/out/summary.json'"
check "two CSV snapshots" '[[ $(ls "$work/out/snapshots/"*.csv 2>/dev/null | wc -l) -eq 2 ]]'
check "CSV has 30 balls" '[[ $(grep -vc "^[#b]" "$work/out/snapshots/snapshot_0000.csv") -eq 30 ]]'
check "two VTP snapshots" '[[ $(ls "$work/out/snapshots/"*.vtp 2>/dev/null | wc -l) -eq 2 ]]'
check "PVD indexes both" '[[ $(grep -c "<DataSet" "$work/out/snapshots/snapshots.pvd") -eq 2 ]]'
check "no temporary files left" '[[ -z $(find "$work/out" -name "*.tmp.*") ]]'

# Far too stiff for the step: the run must stop with exit 3 and a diagnosis, never a NaN.
sed -e 's/"youngs_modulus": 5e7}/"youngs_modulus": 1e13}/' -e 's/"time_step": "auto"/"time_step": 1e-3/' \
    -e 's/, "output": {"snapshot_times": \[0.1, 0.3\]}//' "$work/tiny.json" > "$work/stiff.json"
"$millopt" simulate "$work/stiff.json" --out "$work/refused" > "$work/log2" 2>&1
rc=$?
check "step beyond the stability limit refused with exit 2 (got $rc)" '[[ $rc -eq 2 ]]'
check "refusal names the limit and the suggested step" "grep -q 'stability limit' '$work/log2' && grep -q 'suggested: \"auto\"' '$work/log2'"
check "nothing written on refusal" '[[ ! -e $work/refused ]]'
"$millopt" simulate "$work/stiff.json" --out "$work/stiff" --allow-unstable > "$work/log2" 2>&1
rc=$?
check "unstable scene exits 3 (got $rc)" '[[ $rc -eq 3 ]]'
check "failure diagnosis in summary.json" "grep -q '\"failure\"' '$work/stiff/summary.json'"
check "diagnosis names step and ball" "grep -q 'numerical failure at step' '$work/log2'"

finish

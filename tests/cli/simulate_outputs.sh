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
for key in specific_impact_energy_stderr collision_rate power power_stderr wall_time particle_steps_per_second provenance; do
  check "summary.json has $key" "python3 -c 'import json,sys; sys.exit(\"$key\" not in json.load(open(sys.argv[1])))' '$work/out/summary.json'"
done
# The values, from the scene's own numbers (50 g of powder, 30 balls, 0.8 N_c of an 80 mm pot,
# 0.2 + 2 revolutions after settling) and sums over summary.json's own parts.
cat > "$work/values.py" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
failed = []
def expect(ok, what):
    if not ok: failed.append(what)
def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b))
expect(s['balls'] == 30 and s['scene']['balls']['count'] == 30, 'ball count 30, got %s' % s['balls'])
# Eq. 10: E_W = sum of impact energies / (powder mass x sampled time).
W, T = 0.05, s['sampled_time']
expect(s['impact_energy_total'] > 0, 'impact energy %g > 0' % s['impact_energy_total'])
expect(close(s['specific_impact_energy'], s['impact_energy_total'] / (W * T), 1e-9),
       'E_W %g = impact energy / (W T) = %g' % (s['specific_impact_energy'], s['impact_energy_total'] / (W * T)))
expect(close(s['specific_impact_energy'], s['specific_impact_energy_full_once'], 1e-12), 'E_W with the full speed once a collision by default')
expect(s['specific_impact_energy_full'] >= s['specific_impact_energy_normal'], 'full relative speed >= its normal part')
expect(close(sum(s['impact_energy_by_kind'].values()), s['impact_energy_total'], 1e-9), 'energy by kind sums to the total')
expect(close(sum(b['energy'] for b in s['collision_energy_spectrum']), s['impact_energy_total'], 1e-9), 'spectrum energy sums to the total')
n = s['collisions_total']
expect(n > 0, 'collisions %d > 0' % n)
expect(sum(s['collisions'].values()) == n, 'collisions by kind sum to the total')
expect(sum(b['collisions'] for b in s['batches']) == n, 'collisions of the batches sum to the total')
counted = s['collision_rule']['collisions_counted'] if s['impact_speed'] == 'full_once' else n
expect(s['impact_speed'] != 'full_once' or 0 < counted < n, 'full_once counts some onsets as new collisions, not all (%d of %d)' % (counted, n))
expect(sum(b['collisions'] for b in s['collision_energy_spectrum']) == counted, 'spectrum counts sum to the collisions E_W counts')
expect(close(s['collision_rate_total'], n / T, 1e-9), 'collision rate = collisions / sampled time')
# Sampled time: 2 revolutions at 0.8 N_c, N_c = (60 / pi) sqrt(g / (2 D)) rpm (Eq. 11), to a step.
period = 60 / (0.8 * 60 / math.pi * math.sqrt(9.80665 / (2 * 0.08)))
dt = s['time_step']
expect(abs(T - 2 * period) <= 2 * dt, 'sampled time %g = 2 revolutions %g' % (T, 2 * period))
expect(len(s['batches']) == 2 and all(abs(b['duration'] - period) <= dt for b in s['batches']), 'two batches of a revolution')
expect(close(s['specific_impact_energy'], sum(b['specific_impact_energy'] for b in s['batches']) / 2, 1e-9), 'E_W the batch mean')
expect(close(dt, s['stability']['auto_time_step'], 1e-12), 'time step the auto step')
expect(abs(s['steps'] * dt - (s['settle_time'] + 2.2 * period)) <= 3 * dt, 'steps cover settling, 0.2 + 2 revolutions')
expect(s['settle_time'] >= 0.05, 'settled at least 0.05 s')
for f in failed: print('  ' + f)
sys.exit(1 if failed else 0)
PY
check "summary.json values agree with the scene and with each other" "python3 '$work/values.py' '$work/out/summary.json'"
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

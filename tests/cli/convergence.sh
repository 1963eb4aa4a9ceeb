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
# The cheapest fidelity of the table for a target, picked here from its rungs by the rules of
# mill/convergence.h: a time-step rung, a slice (the whole pot, or a periodic one with its
# deviation and its cost relative to the whole pot), a law precision (likewise) and a sampling
# rung of two or more samples; their errors in quadrature, the cost the sampling rung's wall time
# over the step factor times the slice's and the precision's cost shares.
cat > "$work/pick.py" <<'PY'
import json, math, sys
def deviation_error(g):
    if g['reference']: return 0.0
    return max(abs(g['energy_deviation']) / abs(g['specific_impact_energy'] - g['energy_deviation']),
               abs(g['power_deviation']) / abs(g['power'] - g['power_deviation']))
def pick(rungs, target):
    slices = [(0.0, 0.0, 1.0)]
    whole = [g for g in rungs if g['axis'] == 'slice' and g['reference']]
    for g in rungs:
        if g['axis'] == 'slice' and not g['reference'] and whole and whole[0]['wall_time'] > 0:
            slices.append((g['periodic_slice'], deviation_error(g), g['wall_time'] / whole[0]['wall_time']))
    own = rungs[0]['law_precision']
    precisions = [(own, 0.0, 1.0)]
    base = [g for g in rungs if g['axis'] == 'law_precision' and g['law_precision'] == own]
    if base and base[0]['wall_time'] > 0:
        precisions = [(g['law_precision'], deviation_error(g), g['wall_time'] / base[0]['wall_time'])
                      for g in rungs if g['axis'] == 'law_precision']
    best = None
    for dt in (g for g in rungs if g['axis'] == 'time_step'):
        for sl, e_sl, c_sl in slices:
            for pr, e_pr, c_pr in precisions:
                for s in (g for g in rungs if g['axis'] == 'sampling' and g['sample_revolutions'] >= 2):
                    e_s = max(s['energy_relative_error'], s['power_relative_error'])
                    err = math.sqrt(e_s ** 2 + deviation_error(dt) ** 2 + e_sl ** 2 + e_pr ** 2)
                    cost = s['wall_time'] / dt['time_step_factor'] * c_sl * c_pr
                    if err <= target and (best is None or cost < best['wall_time']):
                        best = {'time_step_factor': dt['time_step_factor'], 'periodic_slice': sl, 'law_precision': pr,
                                'warmup_revolutions': s['warmup_revolutions'], 'sample_revolutions': s['sample_revolutions'],
                                'relative_error': err, 'wall_time': cost}
    return best
table = json.load(open(sys.argv[1]))
failed = []
for listed in table['fidelity_by_target']:  # the table's own list, target by target
    mine = pick(table['rungs'], listed['target_relative_error'])
    if mine is None or any(mine[k] != listed[k] for k in ('time_step_factor', 'periodic_slice', 'law_precision',
                                                          'warmup_revolutions', 'sample_revolutions')):
        failed.append('target %g: table lists %s, picked here %s' % (listed['target_relative_error'], listed, mine))
if len(sys.argv) > 2:  # the run a scene with run.target_relative_error made
    s = json.load(open(sys.argv[2]))
    target = float(sys.argv[3])
    mine = pick(table['rungs'], target)
    run = s['scene']['run']
    ran = {'time_step_factor': s['time_step'] / s['stability']['auto_time_step'], 'periodic_slice': run.get('periodic_slice', 0.0),
           'law_precision': run['law_precision'], 'warmup_revolutions': run['warmup_revolutions'],
           'sample_revolutions': run['sample_revolutions']}
    if mine is None or abs(ran['time_step_factor'] - mine['time_step_factor']) > 1e-12 or \
            any(ran[k] != mine[k] for k in ('periodic_slice', 'law_precision', 'warmup_revolutions', 'sample_revolutions')):
        failed.append('target %g: ran %s, picked here %s' % (target, ran, mine))
    if mine is not None and len(s['batches']) != mine['sample_revolutions']:
        failed.append('ran %d batches, not %d' % (len(s['batches']), mine['sample_revolutions']))
for f in failed: print('  ' + f)
sys.exit(1 if failed else 0)
PY
check "the table's fidelity list is its cheapest rungs per target" "python3 '$work/pick.py' '$work/out/convergence.json'"
check "target 0.5 ran the table's cheapest fidelity for 0.5" \
  "python3 '$work/pick.py' '$work/out/convergence.json' '$work/targeted/summary.json' 0.5"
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

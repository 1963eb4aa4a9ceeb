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
# The numbers, refitted here from the input: Kp per experiment by least squares on its D50 values
# (Eq. 12, D_l = limit_ratio D_0), the proportional slope a of Kp = a E_W through the origin on
# the runs' E_W, then the predicted Kp, time to target and their errors from Eq. 12.
cat > "$work/refit.py" <<'PY'
import glob, json, math, re, sys
inp, cal, runs, out = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), sys.argv[3], open(sys.argv[4]).read()
summary = json.load(open(sys.argv[5]))
failed = []
def expect(ok, what):
    if not ok: failed.append(what)
def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b))
def printed(x, shown, digits):  # x printed with %.<digits>g: within half a unit of the last digit
    return abs(x - shown) <= 0.51 * 10 ** (math.floor(math.log10(abs(x))) - digits + 1)
assert inp['form'] == 'proportional'
ratio = inp['limit_ratio']
run_ew = sorted(json.load(open(f))['specific_impact_energy'] for f in glob.glob(runs + '/*/summary.json'))
ew, kp = [], []
for x, c in zip(inp['experiments'], cal['experiments']):
    t, d = x['grinding_curve']['time'], x['grinding_curve']['d50']
    d0, dl = d[0], ratio * d[0]
    sse = lambda k: sum((dk - dl - (d0 - dl) * math.exp(-k * math.sqrt(tk))) ** 2 for tk, dk in zip(t[1:], d[1:]))
    lo, hi = 1e-6, 1.0  # golden section on the sum of squares (one minimum in Kp > 0)
    g = (math.sqrt(5) - 1) / 2
    for _ in range(200):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        if sse(a) < sse(b): hi = b
        else: lo = a
    k = 0.5 * (lo + hi)
    jac = sum(((d0 - dl) * math.sqrt(tk) * math.exp(-k * math.sqrt(tk))) ** 2 for tk in t[1:])
    k_se = math.sqrt(sse(k) / (len(t) - 2) / jac)
    expect(close(c['kp'], k, 1e-6), '%s: Kp %.10g, refitted %.10g' % (x['name'], c['kp'], k))
    expect(close(c['kp_stderr'], k_se, 1e-4), '%s: Kp stderr %.6g, refitted %.6g' % (x['name'], c['kp_stderr'], k_se))
    expect(any(close(c['specific_impact_energy'], e, 1e-12) for e in run_ew), '%s: E_W is a run summary\'s' % x['name'])
    ew.append(c['specific_impact_energy']); kp.append(k)
n = len(ew)
a = sum(e * k for e, k in zip(ew, kp)) / sum(e * e for e in ew)
a_se = math.sqrt(sum((k - a * e) ** 2 for e, k in zip(ew, kp)) / (n - 1) / sum(e * e for e in ew))
expect(close(cal['coefficients']['a'], a, 1e-6), 'slope a %.10g, refitted %.10g' % (cal['coefficients']['a'], a))
expect(close(cal['coefficients_stderr']['a'], a_se, 1e-4), 'slope stderr %.6g, refitted %.6g' % (cal['coefficients_stderr']['a'], a_se))
# predict --initial-d50 40e-6 --target-d50 10e-6 on this summary's E_W.
e, e_se = summary['specific_impact_energy'], summary['specific_impact_energy_stderr']
k = a * e
k_se = math.hypot(a * e_se, e * a_se)
d0, dt = 40e-6, 10e-6
dl = ratio * d0
time = (math.log((d0 - dl) / (dt - dl)) / k) ** 2  # Eq. 12 solved for t
time_se = 2 * time * k_se / k  # t ~ Kp^-2
m = re.search(r'^Kp  = (\S+) \+- (\S+) s', out, re.M)
expect(m and printed(k, float(m[1]), 4), 'Kp %.4g, printed %s' % (k, m and m[0]))
expect(m and printed(k_se, float(m[2]), 2), 'its error %.2g, printed %s' % (k_se, m and m[0]))
m = re.search(r'time to D50 = \S+ m: (\S+) \+- (\S+) s', out)
expect(m and printed(time, float(m[1]), 4), 'time %.4g s, printed %s' % (time, m and m[0]))
expect(m and printed(time_se, float(m[2]), 2), 'its error %.2g s, printed %s' % (time_se, m and m[0]))
rows = re.findall(r'^(\d+) +(\S+)$', out, re.M)
expect(len(rows) >= 5, 'grinding curve printed')
for tr, dr in rows:
    expect(printed(dl + (d0 - dl) * math.exp(-k * math.sqrt(float(tr))), float(dr), 4), 'D50 at %s s: printed %s' % (tr, dr))
for f in failed: print('  ' + f)
sys.exit(1 if failed else 0)
PY
check "Kp, slope, predicted time and errors agree with a refit and Eq. 12" \
  "python3 '$work/refit.py' '$input' '$work/cal/calibration.json' '$work/cal/runs' '$work/p' '$summary'"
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

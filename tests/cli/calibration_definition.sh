#!/usr/bin/env bash
# The calibration's E_W definition and its check, the errors-in-variables fit as calibrate writes
# it, and predict's two intervals, end to end on tiny scenes (docs/calibration.md):
#  - calibrate records ew_definition (settings, hash) and the relation's full covariance, with
#    York's fit as an independent refit here computes it;
#  - optimize and sweep refuse (exit 2) a study that differs in any must-match setting, naming
#    it with both values, before any DEM run; a sweep over friction is refused at the swept
#    values; --allow-calibration-mismatch runs and marks summary.md, best.json, the resolved
#    study and the report;
#  - predict refuses a mismatching scene, marks its output with the override, warns on a
#    calibration without a definition, refuses one whose settings were edited after the fact.
set -u
millopt=$1
inputs=$2
source "$(dirname "$0")/check.sh"

# A calibration with a definition, fitted by York's regression (the tiny input without "fit",
# its balls filled as the tiny study's).
python3 - "$inputs/calibration-tiny.json" "$work/cal-input.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d.pop("fit", None)
for x, speed in zip(d["experiments"], (0.6, 0.9)):  # charged as the tiny study's designs, to cover their E_W
    del x["scene"]["balls"]["count"]
    x["scene"]["balls"]["fill"] = 0.3
    x["scene"]["mill"]["speed"] = {"fraction_of_critical": speed}
json.dump(d, open(sys.argv[2], "w"))
PY
"$millopt" calibrate "$work/cal-input.json" --out "$work/cal" > "$work/log" 2>&1
rc=$?
check "calibrate exits 0 (got $rc: $(tail -3 "$work/log"))" '[[ $rc -eq 0 ]]'
cal=$work/cal/calibration.json
python3 - "$cal" > "$work/refit" 2>&1 <<'PY'
import json, math, sys
c = json.load(open(sys.argv[1]))
bad = []
d = c["ew_definition"]
want = {"contact": {"model": "voigt", "damping": 1.0}, "run": {"impact_speed": "full_once", "collision_hold_time": "auto", "collision_min_normal_speed": "auto"},
        "balls": {"friction": 0.8, "density": 3452.0, "youngs_modulus": 5e7, "poisson_ratio": 0.23},
        "wall": {"friction": 0.8, "youngs_modulus": 5e7, "poisson_ratio": 0.23},
        "powder": {"initial_d50": [4e-5, 4e-5], "limit_ratio": 0.135}}
if d["must_match"] != want: bad.append("must_match %s" % d["must_match"])
for k in ["time_step", "law_precision", "sample_revolutions", "warmup_revolutions"]:
    if k not in d["recorded"]["run"]: bad.append("recorded lacks run." + k)
if d["recorded"]["run"]["time_step"] != "auto": bad.append("time step policy %s" % d["recorded"]["run"]["time_step"])
if len(d["hash"]) != 16: bad.append("hash %s" % d["hash"])
r = c["relation"]
if r["fit"] != "errors_in_variables": bad.append("fit %s" % r["fit"])
# York's regression through the origin with the Paule-Mandel scatter, refitted here.
x = [(e["specific_impact_energy"], e["specific_impact_energy_stderr"], e["kp"], e["kp_stderr"]) for e in c["experiments"]]
def york(tau2):
    a = sum(u * v for u, _, v, _ in x) / sum(u * u for u, _, _, _ in x)
    for _ in range(1000):
        w = [1 / (sv * sv + tau2 + a * a * su * su) for u, su, v, sv in x]
        b = [wi * (u * (sv * sv + tau2) + a * v * su * su) for wi, (u, su, v, sv) in zip(w, x)]
        a = sum(wi * bi * v for wi, bi, (u, su, v, sv) in zip(w, b, x)) / sum(wi * bi * u for wi, bi, (u, su, v, sv) in zip(w, b, x))
    w = [1 / (sv * sv + tau2 + a * a * su * su) for u, su, v, sv in x]
    b = [wi * (u * (sv * sv + tau2) + a * v * su * su) for wi, (u, su, v, sv) in zip(w, x)]
    chi2 = sum(wi * (v - a * u) ** 2 for wi, (u, su, v, sv) in zip(w, x))
    return a, 1 / sum(wi * bi * bi for wi, bi in zip(w, b)), chi2
dof = len(x) - 1
a, var, chi2 = york(0.0)
tau2 = 0.0
if chi2 > dof:
    lo, hi = 0.0, sum((v - a * u) ** 2 for u, _, v, _ in x) / dof
    while york(hi)[2] > dof: lo, hi = hi, 2 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if york(mid)[2] > dof else (lo, mid)
    tau2 = 0.5 * (lo + hi)
    a, var, chi2 = york(tau2)
def close(p, q, rel): return abs(p - q) <= rel * max(abs(p), abs(q), 1e-300)
if not close(r["coefficients"]["a"], a, 1e-8): bad.append("a %.12g, refitted %.12g" % (r["coefficients"]["a"], a))
if not close(r["covariance"]["matrix"][0][0], var, 1e-6): bad.append("var(a) %.6g, refitted %.6g" % (r["covariance"]["matrix"][0][0], var))
if not close(r["scatter"]["value"], math.sqrt(tau2), 1e-5) and tau2 > 0: bad.append("scatter %g, refitted %g" % (r["scatter"]["value"], math.sqrt(tau2)))
if r["covariance"]["parameters"] != ["a"] or r["degrees_of_freedom"] != dof: bad.append("covariance %s dof %s" % (r["covariance"], r["degrees_of_freedom"]))
print("\n".join(bad) if bad else "ok")
PY
check "calibration.json: definition and York's fit as refitted ($(cat "$work/refit"))" '[[ $(cat "$work/refit") == ok ]]'

# Study variants: the tiny study and sweep pointed at this calibration, one setting changed each.
variant() {  # variant BASE OUT PYTHON-EXPRESSION-ON-d
  python3 - "$1" "$2" "$cal" "$3" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["calibration"] = sys.argv[3]
exec(sys.argv[4])
json.dump(d, open(sys.argv[2], "w"))
PY
}
refused() {  # refused COMMAND STUDY EXPECTED-LINE
  local err rc never
  never=$(mktemp -u "$work/never.XXXXXX")
  err=$("$millopt" "$1" "$2" --out "$never" 2>&1 >/dev/null)
  rc=$?
  [[ $rc -eq 2 && $err == *"$3"* && ! -e $never ]] || { echo "     got (exit $rc): $err"; return 1; }
}
variant "$inputs/study-tiny.json" "$work/study.json" "pass"
mkdir -p "$work/held" && echo '{}' > "$work/held/journal.jsonl"  # stops optimize right after the check
"$millopt" optimize "$work/study.json" --out "$work/held" > "$work/log" 2>&1
check "a matching study passes the check ($(head -3 "$work/log"))" "! grep -q 'another E_W' '$work/log' && grep -q 'exists' '$work/log'"
declare -A change=(
  [contact_model]='d["contact"] = {"model": "hertz-mindlin"}|/contact/model: study "hertz-mindlin", calibration "voigt"'
  [damping]='d["contact"] = {"model": "voigt", "damping": {"damping_ratio": 0.5}}|/contact/damping: study 0.5, calibration 1.0'
  [impact_speed]='d["run"]["impact_speed"] = "full"|/run/impact_speed: study "full", calibration "full_once"'
  [ball_friction]='d["balls"]["friction"] = 0.5|/balls/friction: study 0.5, calibration 0.8'
  [wall_friction]='d["wall"]["friction"] = 0.3|/wall/friction: study 0.3, calibration 0.8'
  [density]='d["balls"]["density"] = 7800|/balls/density: study 7800.0, calibration 3452.0'
  [ball_modulus]='d["balls"]["youngs_modulus"] = 1e8|/balls/youngs_modulus: study 100000000.0, calibration 50000000.0'
  [ball_poisson]='d["balls"]["poisson_ratio"] = 0.3|/balls/poisson_ratio: study 0.3, calibration 0.23'
  [wall_modulus]='d["wall"]["youngs_modulus"] = 2e8|/wall/youngs_modulus: study 200000000.0, calibration 50000000.0'
  [wall_poisson]='d["wall"]["poisson_ratio"] = 0.25|/wall/poisson_ratio: study 0.25, calibration 0.23'
  [initial_d50]='d["powder"]["initial_d50"] = 8e-5; d["powder"]["target_d50"] = 2e-5|/powder/initial_d50: study 8e-05, calibration [4e-05,4e-05]'
  [limit_ratio]='d["powder"]["limit_ratio"] = 0.2|/powder/limit_ratio: study 0.2, calibration 0.135'
)
for key in "${!change[@]}"; do
  IFS='|' read -r edit line <<< "${change[$key]}"
  variant "$inputs/study-tiny.json" "$work/study-$key.json" "$edit"
  check "optimize refuses a study with another $key, naming both values" "refused optimize '$work/study-$key.json' '$line'"
done
variant "$inputs/study-tiny.json" "$work/study-near-d50.json" 'd["powder"]["initial_d50"] = 4.2e-5'
"$millopt" optimize "$work/study-near-d50.json" --out "$work/held" > "$work/log" 2>&1
check "a D_0 within 10 % of the calibrated one passes" "! grep -q 'another E_W' '$work/log'"
variant "$inputs/study-tiny.json" "$work/study-fixed-step.json" 'd["run"]["time_step"] = 1e-6'
"$millopt" optimize "$work/study-fixed-step.json" --out "$work/held" > "$work/log" 2>&1
check "a fixed time step against the calibration's auto is a note, not a refusal" \
  "grep -q 'note: /run/time_step: study 1e-06, calibration \"auto\"' '$work/log' && ! grep -q 'another E_W' '$work/log'"
variant "$inputs/sweep-tiny.json" "$work/sweep-friction.json" 'd["sweep"] = [{"variable": "friction", "values": [0.5, 0.8]}]; d["variables"]["fin_height"] = 0.005; d["variables"]["speed_fraction"] = 0.8'
check "sweep refuses swept friction values other than the calibration's" \
  "refused sweep '$work/sweep-friction.json' '/balls/friction: swept 0.5, calibration 0.8'"
old=$(ls "$inputs"/calibration-fitted-tiny.json)
"$millopt" optimize "$inputs/study-tiny.json" --out "$work/held" > /dev/null 2> "$work/log"
check "a calibration without a definition is read with a warning" "grep -q 'records no E_W definition' '$work/log'"

# The override marks every output: the run's own, the resolved study and the report.
overridden() {  # overridden COMMAND STUDY OUT WHAT FILE...
  local command=$1 study=$2 out=$3 what=$4 rc f
  shift 4
  "$millopt" "$command" "$study" --out "$out" --allow-calibration-mismatch > "$work/log" 2>&1
  rc=$?
  check "$what with --allow-calibration-mismatch runs (got $rc: $(tail -3 "$work/log"))" '[[ $rc -eq 0 ]]'
  "$millopt" report "$out" > "$work/log" 2>&1
  for f in "$@" study.resolved.json report.md; do
    check "$what: $f says so" "grep -q 'CALIBRATION MISMATCH.*/balls/friction: study 0.75, calibration 0.8' '$out/$f'"
  done
}
variant "$inputs/sweep-tiny.json" "$work/sweep-mismatch.json" 'd["balls"]["friction"] = 0.75; d["sweep"] = [{"variable": "fin_height", "values": [0, 0.005]}]; d["variables"]["speed_fraction"] = 0.8'
overridden sweep "$work/sweep-mismatch.json" "$work/sweep" "the sweep" summary.md
variant "$inputs/study-tiny.json" "$work/study-mismatch.json" 'd["balls"]["friction"] = 0.75; d["optimizer"]["max_evaluations"] = 2'
overridden optimize "$work/study-mismatch.json" "$work/opt" "the optimisation" summary.md best.json

# predict: the scene's definition, the override, the two intervals.
python3 - "$work/cal-input.json" "$work" <<'PY'
import json, sys
scene = json.load(open(sys.argv[1]))["experiments"][0]["scene"]
json.dump(scene, open(sys.argv[2] + "/scene.json", "w"))
scene["run"]["impact_speed"] = "full"
json.dump(scene, open(sys.argv[2] + "/scene-full.json", "w"))
del scene["run"]["impact_speed"]
scene["balls"]["friction"] = 0.75
json.dump(scene, open(sys.argv[2] + "/scene-friction.json", "w"))
PY
"$millopt" predict --calibration "$cal" --scene "$work/scene-full.json" --initial-d50 40e-6 --target-d50 10e-6 \
  --runs "$work/runs" > "$work/p" 2>&1
rc=$?
check "predict refuses a scene of another E_W before its DEM (exit $rc)" \
  "[[ $rc -eq 2 ]] && grep -q '/run/impact_speed: scene \"full\", calibration \"full_once\"' '$work/p' && [[ ! -e $work/runs ]]"
"$millopt" predict --calibration "$cal" --scene "$work/scene-friction.json" --initial-d50 40e-6 --target-d50 10e-6 \
  --runs "$work/runs" --allow-calibration-mismatch > "$work/p" 2>&1
rc=$?
check "predict --allow-calibration-mismatch runs and says so (exit $rc: $(tail -3 "$work/p"))" \
  "[[ $rc -eq 0 ]] && grep -q '^CALIBRATION MISMATCH.*/balls/friction: scene 0.75, calibration 0.8' '$work/p'"
summary=$(ls "$work"/cal/runs/*/summary.json | head -1)
"$millopt" predict --calibration "$cal" --summary "$summary" --initial-d50 40e-6 --target-d50 10e-6 > "$work/p" 2>&1
rc=$?
check "predict on the calibration's own run: no mismatch, both intervals (exit $rc: $(cat "$work/p"))" \
  "[[ $rc -eq 0 ]] && ! grep -q MISMATCH '$work/p' && grep -q 'Kp 95 % intervals: mean relation \[.*\], a new mill \[' '$work/p' && grep -q 'time 95 % intervals' '$work/p'"
"$millopt" predict --calibration "$old" --summary "$summary" --initial-d50 40e-6 --target-d50 10e-6 > "$work/p" 2>&1
check "predict warns on a calibration without a definition" "grep -q 'records no E_W definition' '$work/p'"
python3 - "$cal" "$work/tampered.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
c["ew_definition"]["must_match"]["balls"]["friction"] = 0.5
json.dump(c, open(sys.argv[2], "w"))
PY
"$millopt" predict --calibration "$work/tampered.json" --summary "$summary" --initial-d50 40e-6 --target-d50 10e-6 > "$work/p" 2>&1
rc=$?
check "a definition edited after the calibration is refused (exit $rc)" \
  "[[ $rc -eq 2 ]] && grep -q 'tampered.json: /ew_definition/hash: .*the settings were changed' '$work/p'"

finish

#!/usr/bin/env bash
# `millopt optimize` at study level, each promise checked against the journal the run wrote
# (journal.jsonl, read here with python3, apart from the code that wrote best.json):
#  - a max_power limit below some designs' power: exactly the records above it are infeasible;
#    best.json's answer ("recommended", and its fields flat at the top) is a feasible evaluated
#    record of the journal, its power within the limit; the exploration ranking holds the
#    feasible records and no other, in the order of their posterior means, the answer first; the
#    journal's best feasible record is among them; evaluations.csv says what the journal says;
#  - the journal stands for the study and its calibration: a resume with a changed scene or a
#    changed calibration is refused (exit 2) and leaves the journal and best.json as they were;
#    a resume of the same study evaluates nothing again;
#  - the DEM cache of `millopt calibrate` (DIR/runs/<scene hash>): a changed scene is simulated
#    again, an unchanged one reused, and a cache entry whose scene is not the one asked for (a
#    hash collision, a hand-edited entry) is simulated again, not reused.
set -u
millopt=$1
inputs=$2
source "$(dirname "$0")/check.sh"

# The tiny surrogate study with a power limit between its designs' powers (0.13-0.21 W over fill
# 0.2-0.35 and N/Nc 0.6-0.9; 0.175 W cuts off the two with the shortest grinding times), next to
# its own calibration.
max_power=0.175
cp "$inputs/calibration-fitted-tiny.json" "$work/calibration.json"
edit_study() {  # edit_study OUT PYTHON-STATEMENTS (on the study s)
  python3 - "$inputs/study-tiny-surrogate.json" "$1" "$max_power" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["calibration"] = "calibration.json"
s["constraints"] = {"max_power": float(sys.argv[3])}
exec(sys.argv[4])
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
}
edit_study "$work/study.json" ""
"$millopt" optimize "$work/study.json" --out "$work/run" > "$work/run.log" 2>&1
rc=$?
check "optimize exits 0 (got $rc: $(tail -3 "$work/run.log"))" '[[ $rc -eq 0 ]]'

cat > "$work/answer.py" <<'PY'
import csv, json, math, sys
out, max_power = sys.argv[1], float(sys.argv[2])
lines = open(out + "/journal.jsonl").read().splitlines()
records = [json.loads(l) for l in lines[1:]]
best = json.load(open(out + "/best.json"))
at = {r["index"]: r for r in records}
failed = []
def expect(ok, what):
    if not ok: failed.append(what)
# Feasible, recomputed: a prediction (status ok) and the measured power within the limit.
def feasible(r): return r["status"] == "ok" and "objective" in r and r["power"] <= max_power
for r in records:
    expect(r["feasible"] == feasible(r), f"record {r['index']}: feasible {r['feasible']}, power {r.get('power')} W")
ok = [r for r in records if feasible(r)]
expect(len(ok) >= 3, f"at least 3 feasible records ({len(ok)})")
expect(any(r["status"] == "ok" and r["power"] > max_power for r in records),
       f"the limit {max_power} W must cut some designs off (powers {sorted(r.get('power', 0) for r in records)}):"
       " lower it in the test")
rec = best.get("recommended")
expect(rec is not None, "best.json recommends a design")
if rec:
    r = at.get(rec["index"])
    expect(r is not None and feasible(r), f"the answer, record {rec['index']}, is a feasible evaluated record")
    expect(rec["power"] <= max_power, f"the answer's power {rec['power']} W is within max_power {max_power} W")
    if r:
        for k in ("design", "power", "grinding_time", "specific_energy", "ball_mass"):
            expect(rec[k] == r[k], f"recommended {k}: {rec[k]} against the journal's {r[k]}")
        for k in ("index", "design", "power", "objective", "grinding_time", "specific_impact_energy", "feasible", "balls"):
            expect(best.get(k) == r[k], f"best.json {k}: {best.get(k)} against the journal's {r[k]}")
    expect(rec["interval95"][0] <= rec["objective"] <= rec["interval95"][1], f"the answer within its interval {rec['interval95']}")
ranking = best["exploration"]["ranking"]
ranked = [e["index"] for e in ranking]
expect(sorted(ranked) == sorted(r["index"] for r in ok)[:10] if len(ok) <= 10 else len(ranked) == 10 and set(ranked) <= {r["index"] for r in ok},
       f"the ranking {ranked} holds the feasible records {[r['index'] for r in ok]} and no other")
expect(all(a["objective"] <= b["objective"] for a, b in zip(ranking, ranking[1:])), "the ranking by posterior mean, best first")
expect(rec is not None and ranked[:1] == [rec["index"]], f"the ranking's first {ranked[:1]} is the answer")
for e in ranking:
    r = at[e["index"]]
    expect(e["design"] == r["design"] and e["power"] == r["power"], f"ranked record {e['index']} is the journal's")
journal_best = min(ok, key=lambda r: r["objective"])["index"] if ok else None
expect(journal_best in ranked, f"the journal's best feasible record {journal_best} is ranked")
for size, r in best["best_per_ball_diameter"].items():
    first = next(e["index"] for e in ranking if at[e["index"]]["design"]["ball_diameter"] == r["design"]["ball_diameter"])
    expect(r["index"] == first, f"best of size {size}: record {r['index']}, the ranking's first of that size {first}")
# The grinding time's 95 % intervals by Eq. 12 from the calibration (Kp = a E_W, a = 1e-3 +- 1e-4,
# no scatter of mills or degrees of freedom recorded: the normal quantile; the new mill's interval
# is then the mean relation's) and the record's E_W with its standard error.
d0, dt = 40e-6, 10e-6
dl = 0.135 * d0
def time_at(kp): return (math.log((d0 - dl) / (dt - dl)) / kp) ** 2
for r in ok:
    e, se = r["specific_impact_energy"], r["specific_impact_energy_stderr"]
    h = 1.959963984540054 * math.hypot(e * 1e-4, 1e-3 * se)
    want = [time_at(1e-3 * e + h), time_at(1e-3 * e - h)]
    for k in ("grinding_time_mean95", "grinding_time_new_mill95"):
        got = r.get(k)
        expect(got is not None and all(abs(g - w) <= 1e-9 * w for g, w in zip(got, want)),
               f"record {r['index']}: {k} {got} against Eq. 12 at Kp's ends {want}")
if rec:
    expect(rec.get("grinding_time_new_mill95") == at[rec["index"]].get("grinding_time_new_mill95"),
           f"best.json's new-mill interval {rec.get('grinding_time_new_mill95')} is the journal's")
rows = list(csv.DictReader(open(out + "/evaluations.csv")))
expect(len(rows) == len(records), f"evaluations.csv has {len(rows)} rows for {len(records)} records")
for row in rows:
    r = at[int(row["index"])]
    expect(row["feasible"] == ("true" if feasible(r) else "false") and row["status"] == r["status"]
           and (row["power_W"] == "" or abs(float(row["power_W"]) - r["power"]) <= 1e-9 * abs(r["power"])),
           f"evaluations.csv row {row['index']} against the journal")
    if r["status"] == "ok":
        expect(abs(float(row["grinding_time_new_mill95_high_s"]) - r["grinding_time_new_mill95"][1]) <= 1e-9 * r["grinding_time"],
               f"evaluations.csv row {row['index']}: the new mill's upper end against the journal")
print(f"{len(records)} records, {len(ok)} feasible, answer {rec and rec['index']}, journal's best {journal_best}")
for f in failed: print("  " + f)
sys.exit(1 if failed else 0)
PY
python3 "$work/answer.py" "$work/run" "$max_power" > "$work/answer.log" 2>&1
rc=$?
check "best.json, the ranking and evaluations.csv against the journal: $(cat "$work/answer.log")" '[[ $rc -eq 0 ]]'

# The journal is the study's cache of DEM runs: never reused for another scene or calibration.
cp "$work/run/journal.jsonl" "$work/journal.before"
cp "$work/run/best.json" "$work/best.before"
edit_study "$work/stiffer.json" 's["balls"]["youngs_modulus"] = 6e7'
"$millopt" optimize "$work/stiffer.json" --out "$work/run" --resume > "$work/stiffer.log" 2>&1
rc=$?
check "resume with a changed scene refused (exit $rc: $(tail -1 "$work/stiffer.log"))" \
  '[[ $rc -eq 2 ]] && grep -q "belongs to another study" "$work/stiffer.log"'
check "the refused resume left the journal and best.json alone" \
  'cmp -s "$work/journal.before" "$work/run/journal.jsonl" && cmp -s "$work/best.before" "$work/run/best.json"'
cp "$work/calibration.json" "$work/calibration.saved"
python3 -c "
import json, sys
c = json.load(open(sys.argv[1])); c['relation']['coefficients']['a'] *= 1.01; json.dump(c, open(sys.argv[1], 'w'))" "$work/calibration.json"
"$millopt" optimize "$work/study.json" --out "$work/run" --resume > "$work/recal.log" 2>&1
rc=$?
check "resume with a changed calibration refused (exit $rc: $(tail -1 "$work/recal.log"))" \
  '[[ $rc -eq 2 ]] && grep -q "belongs to another study" "$work/recal.log"'
check "the journal is untouched" 'cmp -s "$work/journal.before" "$work/run/journal.jsonl"'
cp "$work/calibration.saved" "$work/calibration.json"
"$millopt" optimize "$work/study.json" --out "$work/run" --resume > "$work/same.log" 2>&1
rc=$?
check "resume of the same study exits 0 and evaluates nothing again ($rc: $(grep 'evaluations this run' "$work/same.log"))" \
  '[[ $rc -eq 0 ]] && grep -q "^0 evaluations this run" "$work/same.log" && cmp -s "$work/journal.before" "$work/run/journal.jsonl"'

# The DEM cache of calibrate: two experiments, then one of them changed, then a cache entry
# whose scene is not its name's.
cal_in=$work/cal-input.json
python3 -c "
import json, sys
c = json.load(open(sys.argv[1])); json.dump(c, open(sys.argv[2], 'w'))" "$inputs/calibration-tiny.json" "$cal_in"
"$millopt" calibrate "$cal_in" --out "$work/cal" > "$work/cal1.log" 2>&1
rc=$?
check "calibrate exits 0 with two runs (got $rc: $(tail -1 "$work/cal1.log"))" '[[ $rc -eq 0 ]] && [[ $(ls "$work/cal/runs" | wc -l) -eq 2 ]]'
python3 -c "
import json, sys
c = json.load(open(sys.argv[1])); c['experiments'][1]['scene']['mill']['speed']['fraction_of_critical'] = 0.7
json.dump(c, open(sys.argv[1], 'w'))" "$cal_in"
"$millopt" calibrate "$cal_in" --out "$work/cal" > "$work/cal2.log" 2>&1
check "a changed scene is simulated again, the unchanged one reused ($(grep -c 'reused finished run' "$work/cal2.log") reused)" \
  '[[ $(grep -c "reused finished run" "$work/cal2.log") -eq 1 ]] && [[ $(ls "$work/cal/runs" | wc -l) -eq 3 ]]'
python3 - "$work/cal" > "$work/cal-tamper.log" 2>&1 <<'PY'
import json, sys
# The changed experiment's entry gets the summary of the other scene under its own name.
cal = json.load(open(sys.argv[1] + "/calibration.json"))
changed, other = cal["experiments"][1]["scene_hash"], cal["experiments"][0]["scene_hash"]
foreign = json.load(open(f"{sys.argv[1]}/runs/{other}/summary.json"))
json.dump(foreign, open(f"{sys.argv[1]}/runs/{changed}/summary.json", "w"))
print(changed, other)
PY
read -r changed other < "$work/cal-tamper.log"
"$millopt" calibrate "$cal_in" --out "$work/cal" > "$work/cal3.log" 2>&1
check "an entry holding another scene is simulated again, not reused ($(grep -c 'reused finished run' "$work/cal3.log") reused)" \
  '[[ $(grep -c "reused finished run" "$work/cal3.log") -eq 1 ]]'
same_scene() { python3 -c "
import json, sys
a, b = (json.load(open(f))['scene'] for f in sys.argv[1:3])
sys.exit(0 if a == b else 1)" "$1" "$2"; }
check "and holds its own scene again" \
  '! same_scene "$work/cal/runs/$changed/summary.json" "$work/cal/runs/$other/summary.json"'

finish

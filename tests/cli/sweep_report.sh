#!/usr/bin/env bash
# millopt sweep and millopt report end to end on a tiny study: the CSV, the HTML and Markdown
# report and every plot file, non-empty; a partial sweep's report says it is partial, and the
# resumed sweep gives the uninterrupted numbers; reports of an optimisation and a convergence
# run; the table-only fallback without gnuplot; a directory that holds no run is an error.
set -euo pipefail
millopt=$1
inputs=$2
results=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$millopt" sweep "$inputs/sweep-tiny.json" --out "$work/full" > "$work/sweep.log" || fail "sweep exited $?"
[[ $(wc -l < "$work/full/evaluations.csv") -eq 5 ]] || fail "evaluations.csv does not hold 4 points"
grep -qi nan "$work/full/evaluations.csv" && fail "NaN in evaluations.csv"
[[ $(grep -c '^[0-9]*,ok,' "$work/full/evaluations.csv") -eq 4 ]] || fail "not every point ok"
# Every E_W definition and the normal dissipation, in the journal and evaluations.csv, whatever
# the study's (full_once here, the default): full_once counts a subset of the onsets the full
# reading counts.
python3 - "$work/full" <<'PY' || fail "the E_W definitions in the journal or evaluations.csv"
import csv, json, sys
d = sys.argv[1]
records = [json.loads(l) for l in open(d + "/journal.jsonl").read().splitlines()[1:]]
rows = {int(r["index"]): r for r in csv.DictReader(open(d + "/evaluations.csv"))}
assert len(records) == 4, len(records)
for r in records:
    n, f, o, q = (r[k] for k in ("specific_impact_energy_normal", "specific_impact_energy_full",
                                 "specific_impact_energy_full_once", "specific_dissipation_normal"))
    assert r["specific_impact_energy"] == o, ("the study's reading is the full_once one", r["index"])
    assert 0 < n <= f and 0 < o <= f and q > 0, (r["index"], n, f, o, q)
    for k in ("specific_impact_energy_full_once", "specific_dissipation_normal"):
        assert r[k + "_stderr"] > 0, (r["index"], k)
        assert abs(float(rows[r["index"]][k]) / r[k] - 1) < 1e-9, (r["index"], k, rows[r["index"]][k], r[k])
PY
"$millopt" report "$work/full" > "$work/report.log" || fail "report exited $?"
grep -q PARTIAL "$work/report.log" && fail "a finished sweep reported as partial"
for f in report.html report.md; do [[ -s $work/full/$f ]] || fail "$f missing or empty"; done
for fig in specific_impact_energy power grinding_time specific_energy grinding_curves spectra charge_0 charge_3; do
  [[ -s $work/full/figures/$fig.png ]] || fail "figure $fig.png missing or empty"
  grep -q "figures/$fig.png" "$work/full/report.md" || fail "report.md does not show $fig"
done
figures=$(ls "$work/full/figures" | wc -l)
[[ $(grep -o 'data:image/png;base64,' "$work/full/report.html" | wc -l) -eq $figures ]] ||
  fail "report.html does not embed all $figures figures"
grep -q 'ILLUSTRATIVE' "$work/full/report.md" || fail "the illustrative calibration is not flagged"
grep -q 'Study as given' "$work/full/report.md" || fail "the resolved study is missing"

# A third axis makes panels: the 4 points again at another fill, as a 3-axis sweep (journal and
# resolved study rewritten, no DEM): one figure per fill value, each naming its panel, with one
# curve per value of the second axis.
mkdir "$work/three"
python3 - "$work/full" "$work/three" <<'PY'
import json, sys
src, dst = sys.argv[1], sys.argv[2]
resolved = json.load(open(src + "/study.resolved.json"))
fill = resolved["resolved"]["fixed"]["fill"]
resolved["resolved"]["sweep"].append({"variable": "fill", "unit": "-", "values": [fill, fill + 0.05]})
resolved["resolved"]["points"] *= 2
json.dump(resolved, open(dst + "/study.resolved.json", "w"))
lines = open(src + "/journal.jsonl").read().splitlines()
records = [json.loads(l) for l in lines[1:]]
with open(dst + "/journal.jsonl", "w") as out:
    out.write(lines[0] + "\n")
    for k, f in enumerate([fill, fill + 0.05]):
        for r in records:
            r = dict(r, index=r["index"] + k * len(records), point=dict(r["point"], fill=f))
            r["design"] = dict(r["design"], fill=f)
            out.write(json.dumps(r) + "\n")
PY
"$millopt" report "$work/three" > "$work/three.log" || fail "report of a 3-axis sweep exited $? ($(tail -2 "$work/three.log"))"
grep -q "one figure per fill (2)" "$work/three/report.md" || fail "the 3-axis sweep's report does not name its panels"
for k in 1 2; do
  [[ -s $work/three/figures/specific_impact_energy_$k.png ]] || fail "panel $k of E_W missing"
done
[[ $(grep -c "Specific impact energy E_W (Eq. 10) against .* (fill = " "$work/three/report.md") -ge 2 ]] ||
  fail "the panels' captions do not name their fill"
[[ -e $work/three/figures/specific_impact_energy.png ]] && fail "a 3-axis sweep also drew the unpanelled figure"

# A sweep cut after two points: the report says so; the resumed sweep matches the full one.
mkdir "$work/part"
cp "$work/full/study.resolved.json" "$work/part/"
# Points 0 and 1 by index (the journal is in completion order), so that the resume computes 2 and 3.
python3 - "$work/full/journal.jsonl" "$work/part/journal.jsonl" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
with open(sys.argv[2], "w") as out:
    out.write(lines[0] + "\n")
    for l in lines[1:]:
        if json.loads(l)["index"] in (0, 1):
            out.write(l + "\n")
PY
"$millopt" report "$work/part" > "$work/part.log" || fail "report of a partial sweep exited $?"
grep -q PARTIAL "$work/part.log" || fail "partial sweep not reported as partial"
grep -q 'PARTIAL RUN: 2 of 4 points' "$work/part/report.md" || fail "report.md does not say 2 of 4 points"
"$millopt" sweep "$inputs/sweep-tiny.json" --out "$work/part" --resume > /dev/null || fail "resume exited $?"
cut -d, -f1-20 "$work/full/evaluations.csv" > "$work/a.csv"
cut -d, -f1-20 "$work/part/evaluations.csv" > "$work/b.csv"
cmp -s "$work/a.csv" "$work/b.csv" || fail "the resumed sweep differs from the uninterrupted one"
# Points journaled by another build: the report names each point's build.
# The journal is in completion order (two workers on two cores), so pick the points by index.
sed -i -E '/"index":(0|1),/s/"build":"[^"]*"/"build":"older-build"/' "$work/part/journal.jsonl"
grep -q '"build":"older-build"' "$work/part/journal.jsonl" || fail "the journal records no build"
"$millopt" report "$work/part" > /dev/null || fail "report of a resumed sweep exited $?"
grep -q 'evaluations by build older-build | 0, 1 ' "$work/part/report.md" ||
  fail "the report does not name the older build's points (report: $(grep 'by build' "$work/part/report.md" | tr '\n' ' ');" \
       "journal: $(grep -o '"build":"[^"]*"\|"index":[0-9]*' "$work/part/journal.jsonl" | tr '\n' ' '))"
# The journal's order is the workers' completion order: the same records in another order give the same report.
cp -r "$work/part" "$work/reversed"
{ head -n 1 "$work/part/journal.jsonl"; tail -n +2 "$work/part/journal.jsonl" | tac; } > "$work/reversed/journal.jsonl"
"$millopt" report "$work/reversed" > /dev/null || fail "report of a reordered journal exited $?"
diff <(sed "s#$work/part#DIR#g" "$work/part/report.md") <(sed "s#$work/reversed#DIR#g" "$work/reversed/report.md") > "$work/order.diff" ||
  fail "the journal's order changed the report: $(head -c 600 "$work/order.diff")"

# A point whose E_W lies far outside the calibration keeps what the DEM measured (E_W, power,
# collisions) without a Kp or grinding time, and the report plots it and says why.
"$millopt" sweep "$inputs/sweep-tiny-outside-calibration.json" --out "$work/outside" > /dev/null || fail "sweep outside the calibration exited $?"
IFS=, read -r -a row < <(sed -n 2p "$work/outside/evaluations.csv")
[[ ${row[1]} == no_prediction ]] || fail "point outside the calibration has status ${row[1]}, expected no_prediction"
[[ -n ${row[11]} && -n ${row[13]} && -z ${row[15]} && -z ${row[17]} ]] ||
  fail "point outside the calibration: E_W '${row[11]}', power '${row[13]}', Kp '${row[15]}', time '${row[17]}'"
grep -q '"specific_impact_energy_full":' "$work/outside/journal.jsonl" || fail "the journal lacks the full-speed E_W"
"$millopt" report "$work/outside" > /dev/null || fail "report of a point outside the calibration exited $?"
[[ -s $work/outside/figures/specific_impact_energy.png ]] || fail "E_W outside the calibration not plotted"
grep -q 'no grinding prediction: E_W = ' "$work/outside/report.md" || fail "the report does not say why there is no prediction"

# Reports of the shipped optimisation and convergence runs.
cp -r "$results/quickstart" "$work/opt"
"$millopt" report "$work/opt" > /dev/null || fail "optimisation report exited $?"
# Its journal holds every reading: the report reranks under the normal one from the records.
grep -q '^| E_W with the normal impact speed (the study used the full_once one) | #[0-9]* | [0-9]* |' "$work/opt/report.md" ||
  fail "the optimisation report does not rerank under the normal E_W: $(grep -o 'E_W with the normal[^|]*|[^|]*|[^|]*' "$work/opt/report.md")"
# A journal from before the full_once reading (the 60 L run, normal): its reranking under it asks for new runs.
cp -r "$results/optimize/paper-60L-tumbling" "$work/old"
"$millopt" report "$work/old" > /dev/null || fail "report of the older optimisation exited $?"
grep -q 'E_W with the full_once impact speed (the study used the normal one) .*needs new runs' "$work/old/report.md" ||
  fail "the older optimisation's report does not say that the full_once reranking needs new runs: $(grep -o 'E_W with the full_once[^|]*|[^|]*|[^|]*' "$work/old/report.md")"
for fig in history ew_vs_fill ew_vs_speed_fraction time_vs_energy grinding_curves; do
  [[ -s $work/opt/figures/$fig.png ]] || fail "optimisation figure $fig.png missing"
done
cp -r "$results/paper-60L-tumbling/convergence-0.8Nc" "$work/conv"
"$millopt" report "$work/conv" > /dev/null || fail "convergence report exited $?"
[[ -s $work/conv/figures/error_vs_wall_time.png ]] || fail "convergence figure missing"

# No gnuplot: tables only, with a note.
cp -r "$work/part" "$work/noplot"
rm -rf "$work/noplot/figures"
PATH=/nonexistent "$millopt" report "$work/noplot" > "$work/noplot.log" || fail "report without gnuplot exited $?"
grep -q 'gnuplot was not found' "$work/noplot/report.md" || fail "no note about the missing gnuplot"
[[ -e $work/noplot/figures ]] && fail "figures written without gnuplot"

# A directory that holds no run.
mkdir "$work/empty"
set +e
err=$("$millopt" report "$work/empty" 2>&1 >/dev/null)
rc=$?
set -e
[[ $rc -eq 2 && $err == *"holds no millopt run"* && $err == *"$work/empty"* ]] || fail "empty directory: exit $rc, $err"
[[ -z $(ls "$work/empty") ]] || fail "report wrote into a directory that holds no run"
echo "sweep and report: all checks passed"

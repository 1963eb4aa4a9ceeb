#!/usr/bin/env bash
# millopt convergence on a tiny scene: every output, a full ladder, a fidelity per target.
set -uo pipefail
millopt=$1
source "$(dirname "$0")/check.sh"
cat > "$work/tiny.json" <<'JSON'
{"mill": {"diameter": 0.08, "length": 0.03, "speed": {"fraction_of_critical": 0.8}},
 "balls": {"diameter": 0.008, "count": 12, "youngs_modulus": 5e7},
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
check "15 rungs in the CSV" '[[ $(($(wc -l < "$work/out/convergence.csv") - 1)) -eq 15 ]]'
check "ladder complete" "python3 -c 'import json,sys; j=json.load(open(\"$work/out/convergence.json\")); sys.exit(0 if j[\"complete\"] else 1)'"
check "every number finite" "! grep -qiE 'nan|inf' '$work/out/convergence.csv'"
check "Markdown table has the target section" "grep -q 'Cheapest fidelity' '$work/out/convergence.md'"
if command -v gnuplot > /dev/null; then check "plot written" "[[ -s $work/out/error_vs_wall_time.png ]]"; fi
"$millopt" convergence "$work/missing.json" --out "$work/bad" > "$work/log2" 2>&1
rc=$?
check "missing scene exits 2 (got $rc)" '[[ $rc -eq 2 ]]'
check "nothing written for a bad scene" '[[ ! -e $work/bad ]]'
finish

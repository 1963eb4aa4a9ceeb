#!/usr/bin/env bash
# The report pages of the shipped runs, remade with this millopt: the HTML is well formed (a
# strict tag-balance check with python3's html.parser), every figure embedded; the decision
# summary sits at the top with the study's name as the title; and, where Debian's chromium is
# installed, a headless screenshot of the page is not blank (skipped, saying so, where it is not).
set -euo pipefail
millopt=$1
results=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cp -r "$results/quickstart" "$work/opt"
rm -rf "$work/opt/sensitivity"
cp -r "$results/sweeps/paper-60L-fin-height" "$work/sweep"
for run in opt sweep; do
  "$millopt" report "$work/$run" > "$work/$run.log" || fail "report of $run exited $?"
  python3 "$here/html_check.py" page "$work/$run/report.html" || fail "$run: report.html is not well formed"
  figures=$(grep -o '](figures/[^)]*\.png)' "$work/$run/report.md" | sort -u | wc -l)
  [[ $(grep -o 'data:image/png;base64,' "$work/$run/report.html" | wc -l) -eq $figures ]] ||
    fail "$run: report.html does not embed the $figures figures report.md shows"
  # The decision summary is the first section.
  [[ $(grep -m1 '^## ' "$work/$run/report.md") == "## Decision summary"* ]] || fail "$run: the decision summary is not first"
done
[[ $(head -1 "$work/opt/report.md") == "# Optimisation: quickstart-lab-mill" ]] || fail "optimisation title: $(head -1 "$work/opt/report.md")"
[[ $(head -1 "$work/sweep/report.md") == "# Sweep: paper-60L-fin-height (Fig. 11)" ]] || fail "sweep title: $(head -1 "$work/sweep/report.md")"
grep -q 'Recommended: #8, 10 mm balls, fin 6 mm, J 0.4, 0.803 Nc' "$work/opt/report.md" || fail "the quickstart's recommended design"
grep -q 'EXTRAPOLATED' "$work/sweep/report.md" || fail "the fin-height sweep's extrapolated best point is not flagged"
grep -q "The paper's findings and ours" "$work/sweep/report.md" || fail "no comparison with the paper"
grep -q '^| #10 | 10 mm balls, fin 6 mm, J 0.4, 0.9 Nc | 2.6 ± 0.5 | 16 ± 3 |' "$work/opt/report.md" ||
  fail "the quickstart's Pareto front (#10 first) is not tabled with its parameters"
# The sensitivity's friction sweeps, written for --run-sensitivity: three, each naming a
# calibration that exists from its own folder although ctest runs elsewhere than the run was made.
studies=("$work"/opt/sensitivity/friction-*.json)
[[ ${#studies[@]} -eq 3 ]] || fail "${#studies[@]} friction studies written, expected 3"
for s in "${studies[@]}"; do
  calibration=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["calibration"])' "$s")
  [[ -f $(dirname "$s")/$calibration ]] || fail "$s: its calibration $calibration does not exist from its folder"
done
for fig in time_vs_energy kp_vs_ew history; do
  [[ -s $work/opt/figures/$fig.png ]] || fail "optimisation figure $fig.png missing"
done

browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z $browser ]]; then
  echo "SKIP the screenshot: no chromium here (Debian: apt install chromium); the HTML checks above ran"
else
  for run in opt sweep; do
    timeout 120 "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,1600 \
      --screenshot="$work/$run.png" "file://$work/$run/report.html" > "$work/$run.chromium.log" 2>&1 ||
      fail "chromium exited $? on $run (log: $(tail -3 "$work/$run.chromium.log"))"
    python3 "$here/html_check.py" screenshot "$work/$run.png" || fail "$run: the screenshot is blank"
  done
  echo "screenshots of both pages checked with $browser"
fi
echo "report pages: all checks passed"

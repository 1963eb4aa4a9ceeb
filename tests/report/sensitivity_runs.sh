#!/usr/bin/env bash
# millopt report --run-sensitivity on a copy of the shipped quickstart run: it runs the friction
# sweeps the report wrote (three designs at friction 0.7 and 0.9: six DEM runs, about a minute on
# 2 cores), and the report made after them computes both friction conditions from those runs; a
# second call resumes the finished sweeps and runs nothing.
set -euo pipefail
millopt=$1
results=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cp -r "$results/quickstart" "$work/run"
rm -rf "$work/run/sensitivity"
"$millopt" report "$work/run" --run-sensitivity --workers 2 > "$work/first.log" 2>&1 ||
  fail "report --run-sensitivity exited $? ($(tail -3 "$work/first.log"))"
sweeps=$(ls -d "$work"/run/sensitivity/friction-*/ | wc -l)
[[ $sweeps -eq 3 ]] || fail "$sweeps friction sweeps, expected 3"
for j in "$work"/run/sensitivity/friction-*/journal.jsonl; do
  [[ $(($(wc -l < "$j") - 1)) -eq 2 ]] || fail "$j: not two records"
done
rows=$(grep -c '^| ball and wall friction 0\.[79] (the study: 0\.8) | #[0-9]* | [0-9]* |.*from the runs in sensitivity/' "$work/run/report.md" || true)
[[ $rows -eq 2 ]] || fail "the friction conditions are not computed from the runs: $(grep '^| ball and wall' "$work/run/report.md")"
grep -q 'Robust under every condition\|NOT robust under' "$work/run/report.md" || fail "no robustness verdict"
"$millopt" report "$work/run" --run-sensitivity > "$work/second.log" 2>&1 || fail "the second call exited $?"
grep -q -- '--resume' "$work/second.log" || fail "the second call did not resume the sweeps"
! grep -q '^evaluation ' "$work/second.log" || fail "the second call ran evaluations again"
echo "report --run-sensitivity: all checks passed"

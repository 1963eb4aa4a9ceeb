#!/usr/bin/env bash
# `millopt optimize` on a tiny study: an uninterrupted run, then runs killed with SIGKILL at
# several moments and resumed; the final journal must hold every evaluation exactly once, with
# the same designs and numbers, and the same best design. Also: SIGINT stops cleanly, a journal
# is not overwritten without --resume, and invalid studies exit 2 with nothing written.
set -u
millopt=$1
study=$2
source "$(dirname "$0")/check.sh"
# The journal without its timings: what must agree between runs.
numbers() { python3 -c "
import json, sys
for line in open(sys.argv[1]):
    r = json.loads(line); r.pop('wall_time', None); print(json.dumps(r, sort_keys=True))" "$1"; }
# The recommended design and its objective; prints nothing (and fails) when best.json is missing
# or has no recommendation, so that two missing answers never compare equal.
best_of() { python3 -c "import json,sys; b=json.load(open(sys.argv[1]))['recommended']; print(json.dumps([b['design'], b['objective']], sort_keys=True))" "$1" 2>/dev/null; }

"$millopt" optimize "$study" --out "$work/full" > "$work/full.log" 2>&1
rc=$?  # taken at once: the $(tail ...) in the check's message would reset $?
check "uninterrupted run exits 0 (got $rc: $(tail -2 "$work/full.log"))" '[[ $rc -eq 0 ]]'
evaluations=$(($(wc -l < "$work/full/journal.jsonl") - 1))
check "the run made evaluations ($evaluations)" '[[ $evaluations -ge 4 ]]'

# Kill at four random moments (0.3-3 s into each attempt; the seed is printed to replay a
# failure), resuming each time.
seed=${MILLOPT_KILL_SEED:-$RANDOM}
echo "kill delays from seed $seed"
delays=$(python3 -c "import random; random.seed($seed); print(' '.join(f'{random.uniform(0.3, 3.0):.2f}' for _ in range(4)))")
"$millopt" optimize "$study" --out "$work/killed" > /dev/null 2>&1 &
pid=$!; sleep "${delays%% *}"; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
for delay in ${delays#* }; do
  "$millopt" optimize "$study" --out "$work/killed" --resume > /dev/null 2>&1 &
  pid=$!; sleep "$delay"; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
done
"$millopt" optimize "$study" --out "$work/killed" --resume > "$work/resume.log" 2>&1
rc=$?
check "final resume exits 0 (got $rc: $(tail -2 "$work/resume.log"))" '[[ $rc -eq 0 ]]'
check "resumed journal equals the uninterrupted one, each evaluation once" \
  'cmp -s <(numbers "$work/full/journal.jsonl") <(numbers "$work/killed/journal.jsonl")'
best_full=$(best_of "$work/full/best.json"); best_killed=$(best_of "$work/killed/best.json")
check "best.json of the uninterrupted run has a design and objective" '[[ -n $best_full ]]'
check "best.json of the resumed run has a design and objective" '[[ -n $best_killed ]]'
check "same best design ($best_full against $best_killed)" '[[ -n $best_full && $best_full == "$best_killed" ]]'

# A torn last line (power cut mid-write) is dropped on resume.
cp -r "$work/full" "$work/torn"
head -c -40 "$work/full/journal.jsonl" > "$work/torn/journal.jsonl"
"$millopt" optimize "$study" --out "$work/torn" --resume > "$work/torn.log" 2>&1
check "torn line reported" 'grep -q "dropped a torn last line" "$work/torn.log"'
check "torn journal completed to the same numbers" 'cmp -s <(numbers "$work/full/journal.jsonl") <(numbers "$work/torn/journal.jsonl")'

# SIGINT: stops between evaluations with a message on how to resume.
"$millopt" optimize "$study" --out "$work/int" > "$work/int.log" 2>&1 &
pid=$!; sleep 2; kill -INT $pid; wait $pid; rc=$?
check "SIGINT exits 130 (got $rc)" '[[ $rc -eq 130 ]]'
check "SIGINT says how to resume" 'grep -q -- "--resume" "$work/int.log"'

# An existing journal is not overwritten without --resume.
"$millopt" optimize "$study" --out "$work/full" > "$work/again.log" 2>&1
rc=$?
check "existing journal refused without --resume (got $rc)" '[[ $rc -eq 2 ]] && grep -q "pass --resume" "$work/again.log"'

# Invalid studies: exit 2, message names the path, nothing written.
sed 's/"LN_BOBYQA"/"LN_BOBYQAA"/' "$study" > "$(dirname "$study")/.bad-study-$$.json"
"$millopt" optimize "$(dirname "$study")/.bad-study-$$.json" --out "$work/bad" > "$work/bad.log" 2>&1
rc=$?
rm -f "$(dirname "$study")/.bad-study-$$.json"
check "unknown algorithm: exit 2 (got $rc)" '[[ $rc -eq 2 ]] && grep -q "/optimizer/algorithm" "$work/bad.log"'
check "nothing written for an invalid study" '[[ ! -e $work/bad ]]'

finish

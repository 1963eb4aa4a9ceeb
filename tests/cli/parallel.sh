#!/usr/bin/env bash
# Evaluations in parallel give the records of a serial run: a sweep and a surrogate optimisation
# on 1 and 2 local workers and, where millopt was built with MPI, on 3 MPI ranks. Under MPI: the
# whole job killed with SIGKILL mid-run and resumed on another number of ranks completes with
# every evaluation once and the serial numbers; a worker rank killed with SIGKILL stops the job
# with a message naming the evaluations lost, and --resume completes. --estimate writes its JSON
# and no journal.
set -u
millopt=$1
inputs=$2
source "$(dirname "$0")/check.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=passive
# The records by index, without their timings: what must agree between runs.
numbers() { python3 -c "
import json, sys
rs = [json.loads(l) for l in open(sys.argv[1]).read().splitlines()[1:]]
for r in sorted(rs, key=lambda r: r['index']):
    r.pop('wall_time', None); print(json.dumps(r, sort_keys=True))" "$1"; }
indices() { python3 -c "
import json, sys
print(' '.join(sorted((str(json.loads(l)['index']) for l in open(sys.argv[1]).read().splitlines()[1:]), key=int)))" "$1"; }
same() { cmp -s <(numbers "$1/journal.jsonl") <(numbers "$2/journal.jsonl"); }

"$millopt" sweep "$inputs/sweep-tiny.json" --out "$work/s1" --workers 1 > /dev/null 2>&1
check "sweep on 1 worker exits 0" '[[ $? -eq 0 ]]'
"$millopt" sweep "$inputs/sweep-tiny.json" --out "$work/s2" --workers 2 > "$work/s2.log" 2>&1
check "sweep on 2 workers exits 0" '[[ $? -eq 0 ]]'
check "sweep: 2 workers journal the records of 1" 'same "$work/s1" "$work/s2"'

study=$inputs/study-tiny-surrogate.json
"$millopt" optimize "$study" --out "$work/o1" --workers 1 > "$work/o1.log" 2>&1
check "optimisation on 1 worker exits 0 ($(tail -1 "$work/o1.log"))" '[[ $? -eq 0 ]]'
serial=$(indices "$work/o1/journal.jsonl")
check "the optimisation made its 8 evaluations ($serial)" '[[ $serial == "0 1 2 3 4 5 6 7" ]]'
"$millopt" optimize "$study" --out "$work/o2" --workers 2 > /dev/null 2>&1
check "optimisation: 2 workers journal the records of 1" 'same "$work/o1" "$work/o2"'

"$millopt" optimize "$study" --out "$work/est" --estimate > "$work/est.log" 2>&1
check "--estimate exits 0" '[[ $? -eq 0 ]]'
check "--estimate writes estimate.json and no journal" '[[ -s $work/est/estimate.json && ! -e $work/est/journal.jsonl ]]'
check "--estimate prices the run" 'grep -q "wall time" "$work/est.log"'
# Priced at a given rate instead of probed: each size's seconds are its work over that rate.
"$millopt" optimize "$study" --out "$work/rate" --estimate --rate 2e6 > "$work/rate.log" 2>&1
check "--estimate --rate exits 0" '[[ $? -eq 0 ]]'
priced_at() { python3 - "$1" "$2" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
rate = float(sys.argv[2])
rows = e["per_ball_size"]
sys.exit(0 if e["rates"] == "given with --rate" and rows and all(
    r["particle_steps_per_second"] == rate and abs(r["explore_seconds"] * rate / r["explore_work"] - 1) < 1e-12
    for r in rows) else 1)
PY
}
check "--estimate --rate prices each size at the rate given" 'priced_at "$work/rate/estimate.json" 2e6'
"$millopt" optimize "$study" --out "$work/rate-alone" --rate 2e6 > "$work/rate-alone.log" 2>&1
check "--rate without --estimate is refused" '[[ $? -ne 0 && ! -e $work/rate-alone ]] && grep -q -- "--estimate" "$work/rate-alone.log"'

if ! command -v mpirun > /dev/null || ! ldd "$millopt" | grep -q libmpi; then
  echo "(MPI: not built or no mpirun, its checks are skipped)"
  finish
  exit $?
fi
mpi() { mpirun --oversubscribe -n "$@"; }
mpi 3 "$millopt" sweep "$inputs/sweep-tiny.json" --out "$work/m3" > "$work/m3.log" 2>&1
check "sweep on 3 MPI ranks exits 0 ($(tail -1 "$work/m3.log"))" '[[ $? -eq 0 ]]'
check "sweep: 3 ranks journal the serial records" 'same "$work/s1" "$work/m3"'

# The whole job killed mid-run, then resumed on 2 ranks.
setsid bash -c "mpirun --oversubscribe -n 3 '$millopt' optimize '$study' --out '$work/k' > '$work/k1.log' 2>&1" &
job=$!
for _ in $(seq 100); do [[ $(($(wc -l < "$work/k/journal.jsonl" 2>/dev/null || echo 1) - 1)) -ge 3 ]] && break; sleep 0.2; done
# The whole job: mpirun and its ranks (Open MPI gives each rank a process group of its own).
kill -9 -- -"$job" 2>/dev/null; pkill -9 -f "millopt optimize $study --out $work/k" ; wait "$job" 2>/dev/null
before=$(($(wc -l < "$work/k/journal.jsonl") - 1))
check "the job was killed mid-run ($before of 8 journaled)" '[[ $before -ge 1 && $before -lt 8 ]]'
mpi 2 "$millopt" optimize "$study" --out "$work/k" --resume > "$work/k2.log" 2>&1
check "resume on 2 ranks exits 0 ($(tail -1 "$work/k2.log"))" '[[ $? -eq 0 ]]'
check "each evaluation once after the resume" '[[ $(indices "$work/k/journal.jsonl") == "$serial" ]]'
check "the resumed records equal the serial run's" 'same "$work/o1" "$work/k"'
# A second writer on a journal in use is refused.
"$millopt" optimize "$study" --out "$work/lock" > /dev/null 2>&1 &
job=$!
for _ in $(seq 50); do [[ -e $work/lock/journal.jsonl ]] && break; sleep 0.1; done
"$millopt" optimize "$study" --out "$work/lock" --resume > "$work/lock.log" 2>&1
rc=$?
kill -9 "$job" 2>/dev/null; wait "$job" 2>/dev/null
check "a second run on a journal in use exits 2 (got $rc)" '[[ $rc -eq 2 ]] && grep -q "being written by another millopt" "$work/lock.log"'

# One worker rank killed: the job stops, naming what it lost; a resume completes.
mpi 3 "$millopt" optimize "$study" --out "$work/r" > "$work/r1.log" 2>&1 &
job=$!
rank1=""
for _ in $(seq 100); do
  for p in $(pgrep -f "millopt optimize $study --out $work/r"); do
    grep -qz '^OMPI_COMM_WORLD_RANK=1$' "/proc/$p/environ" 2>/dev/null && rank1=$p
  done
  [[ -n $rank1 && -e $work/r/journal.jsonl ]] && break
  sleep 0.2
done
# Killed while it evaluates (rank 0 names it in in_flight.json), not between two batches.
for _ in $(seq 200); do grep -q "rank 1" "$work/r/in_flight.json" 2>/dev/null && break; sleep 0.05; done
kill -9 "$rank1" 2>/dev/null
wait "$job"
rc=$?
check "a dead worker rank stops the job with a non-zero status (got $rc)" '[[ $rc -ne 0 ]]'
# mpirun kills rank 0 two milliseconds after its SIGTERM, before it can say much: the evaluations
# in flight are on disk (in_flight.json), and the resume names the lost ones.
check "in_flight.json names the evaluation on the dead rank" 'grep -q "rank 1" "$work/r/in_flight.json"'
"$millopt" optimize "$study" --out "$work/r" --resume > "$work/r2.log" 2>&1
check "--resume after the lost rank completes ($(tail -1 "$work/r2.log"))" '[[ $? -eq 0 ]]'
check "the resume names the evaluations lost" 'grep -q "evaluations in flight, lost and run again now: .*[0-9] (rank 1)" "$work/r2.log"'
check "and removes in_flight.json when done" '[[ ! -e $work/r/in_flight.json ]]'
check "and gives the serial records" 'same "$work/o1" "$work/r"'
finish

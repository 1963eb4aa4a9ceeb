#!/usr/bin/env bash
# Evaluations per hour of a study on this machine's cores (issue 30): 1 worker x 2 threads
# against 2 workers x 1 thread, and the MPI backend against local workers on the same cores
# (mpirun -n K: rank 0 coordinates, K - 1 ranks evaluate). Each configuration runs the whole
# study into OUTDIR/<config> and is timed; the table gives evaluations and particle-steps
# (simulated balls x steps, from the journal) per hour of wall time, so that runs whose
# proposals differ (another thread count, another trajectory) still compare by work done.
#
#   bench/parallel_throughput.sh MILLOPT STUDY OUTDIR CONFIG...
#   CONFIG: w<workers>t<threads> (local) or mpi<ranks>t<threads>
#   e.g. bench/parallel_throughput.sh build/src/millopt studies/quickstart.json /tmp/tp w1t2 w2t1 w1t2 w2t1
# A configuration named twice runs twice (alternate them: the VM's speed drifts). Sweeps
# (a study with a "sweep" section) run with `millopt sweep`, the others with `millopt optimize`.
set -euo pipefail
millopt=$(realpath "$1")
study=$2
out=$3
shift 3
command=optimize
grep -q '"sweep"' "$study" && command=sweep
# OpenMP waits as a user's run does (no OMP_WAIT_POLICY): passive waiting made a 2-thread
# evaluation of the quickstart 3x slower than a 1-thread one (its barriers come every few microseconds).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
unset OMP_WAIT_POLICY
mkdir -p "$out"
rm -f "$out/times.txt"
n=0
for config in "$@"; do
  n=$((n + 1))
  dir=$out/$n-$config
  rm -rf "$dir"
  if [[ $config =~ ^w([0-9]+)t([0-9]+)$ ]]; then
    run=("$millopt" "$command" "$study" --out "$dir" --workers "${BASH_REMATCH[1]}" --threads "${BASH_REMATCH[2]}")
  elif [[ $config =~ ^mpi([0-9]+)t([0-9]+)$ ]]; then
    run=(mpirun --oversubscribe -n "${BASH_REMATCH[1]}" "$millopt" "$command" "$study" --out "$dir" --threads "${BASH_REMATCH[2]}")
  else
    echo "unknown configuration $config (expected w<N>t<M> or mpi<K>t<M>)" >&2
    exit 2
  fi
  start=$(date +%s.%N)
  "${run[@]}" > "$out/$n-$config.log" 2>&1 || { echo "$config failed: see $out/$n-$config.log" >&2; exit 1; }
  end=$(date +%s.%N)
  echo "$config $start $end" >> "$out/times.txt"
done
python3 - "$out" <<'PY'
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
print("| run | configuration | evaluations | wall [s] | evaluations/h | particle-steps/h | evaluation time / wall |")
print("|---|---|---|---|---|---|---|")
for n, line in enumerate(open(out / "times.txt").read().split("\n")):
    if not line: continue
    config, start, end = line.split()
    wall = float(end) - float(start)
    records = [json.loads(l) for l in open(out / f"{n + 1}-{config}" / "journal.jsonl").read().splitlines()[1:] if l.strip()]
    work = sum((r.get("simulated_balls") or r["balls"]) * r.get("steps", 0) for r in records)
    busy = sum(r["wall_time"] for r in records)
    print(f"| {n + 1} | {config} | {len(records)} | {wall:.0f} | {3600 * len(records) / wall:.1f} | {3600 * work / wall:.3g} | {busy / wall:.2f} |")
PY

#!/usr/bin/env python3
"""The DEM grid that surrogate_bench --grid (or --refine) replays, from sweeps' journals.

    bench/grid_from_journal.py results/surrogate-grid/journal.jsonl > results/surrogate-grid/grid.csv
    bench/grid_from_journal.py results/surrogate-grid-refined/journal.jsonl results/surrogate-grid-refined/*/journal.jsonl \
        > results/surrogate-grid-refined/grid.csv

One row a design: the four design variables, the objective (grinding time, s) and the relative
standard deviation of its DEM noise (`objective_log_noise`: the batch-means error of E_W carried
through Kp(E_W), without the calibration's own error, which is the same for every optimiser).
The journals' records together must fill a full factorial grid; a design measured at several
seeds (replicates at one fidelity; the count may differ between designs, and each row's sd says
what it has) is the geometric mean of its replicates (the mean of ln time, equal weights, since
weighting by the noisy variances would favour the lucky draws), with the root of the summed
variances over the count as its relative sd. Refuses a failed point, since the replay
interpolates a full factorial, and a design twice at one seed (a repeat, not a replicate).
"""
import json
import math
import sys

VARS = ("ball_diameter", "fin_height", "fill", "speed_fraction")


def records_of(path):
    with open(path) as f:
        lines = [json.loads(l) for l in f if l.strip()]
    records = [r for r in lines[1:] if "design" in r]
    bad = [r["index"] for r in records if r.get("status") != "ok" or not r.get("objective")]
    if bad:
        sys.exit(f"{path}: records {bad} failed or have no objective; the grid must be complete")
    return sorted(records, key=lambda r: r["index"])


def main(paths):
    designs = {}  # design -> [(seed, time, relative sd)], in the order of the journals and records
    for p in paths:
        for r in records_of(p):
            designs.setdefault(tuple(r["design"][v] for v in VARS), []).append((r["seed"], r["objective"], r["objective_log_noise"]))
    size = 1
    for a in range(len(VARS)):
        size *= len({k[a] for k in designs})
    if len(designs) != size:
        sys.exit(f"{' '.join(paths)}: {len(designs)} designs do not fill their {size}-point factorial grid")
    if any(len({s for s, _, _ in v}) != len(v) for v in designs.values()):
        sys.exit(f"{' '.join(paths)}: a design twice at one seed is a repeat, not a replicate")
    print(",".join(VARS) + ",objective,objective_log_sd")
    for k, v in designs.items():
        n = len(v)
        t = v[0][1] if n == 1 else math.exp(sum(math.log(x) for _, x, _ in v) / n)
        s = v[0][2] if n == 1 else math.sqrt(sum(x * x for _, _, x in v)) / n
        print(",".join(repr(x) for x in k) + f",{t!r},{s!r}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])

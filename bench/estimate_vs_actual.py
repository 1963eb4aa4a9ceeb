#!/usr/bin/env python3
"""How well `millopt optimize --estimate` priced a run: its cost model against the journal.

    bench/estimate_vs_actual.py results/optimize/paper-60L-tumbling

Reads DIR/estimate.json (the probes' particle-steps per second by ball size) and
DIR/journal.jsonl. For each record: the work the planner predicted for it when it proposed it
(`proposal.predicted_work`, particle-steps; absent for confirmations), the work it did
(steps x simulated balls), and its wall time. Two ratios per record, printed with their medians
by fidelity and ball size:
  - work: predicted / done (the step count and ball count the model foresaw);
  - rate: wall time / (work done / the probe's rate) (the speed the probe measured).
Their product is the whole error of a per-evaluation price. Also the estimate's totals against
the run's: evaluations, evaluation seconds and wall time.
"""
import json
import statistics
import sys


def main(out):
    est = json.load(open(out + "/estimate.json"))
    rate = {round(p["ball_diameter"], 6): p["particle_steps_per_second"] for p in est["per_ball_size"]}
    lines = [json.loads(l) for l in open(out + "/journal.jsonl") if l.strip()]
    records = [r for r in lines[1:] if "design" in r]
    rows = []
    for r in sorted(records, key=lambda r: r["index"]):
        d = round(r["design"]["ball_diameter"], 6)
        if r.get("status") == "failed" or d not in rate or not r.get("steps"):
            continue
        done = r["steps"] * r["simulated_balls"]
        predicted = r.get("proposal", {}).get("predicted_work")
        rows.append({
            "index": r["index"], "fidelity": r["fidelity"], "d": d, "wall": r["wall_time"],
            "work_ratio": predicted / done if predicted else None,
            "rate_ratio": r["wall_time"] / (done / rate[d]),
            "threads": r.get("threads", 1),
        })
    print("index fidelity   d[mm]  wall[s]  work pred/done  wall/(work/probe rate)")
    for x in rows:
        w = "%.3f" % x["work_ratio"] if x["work_ratio"] else "  -  "
        print("%5d %-9s %5.0f %8.0f  %14s  %.3f" % (x["index"], x["fidelity"], x["d"] * 1e3, x["wall"], w, x["rate_ratio"]))
    print("\nmedians by fidelity and ball size (n):")
    for fid in sorted({x["fidelity"] for x in rows}):
        for d in sorted({x["d"] for x in rows if x["fidelity"] == fid}):
            g = [x for x in rows if x["fidelity"] == fid and x["d"] == d]
            w = [x["work_ratio"] for x in g if x["work_ratio"]]
            print("  %-9s %4.0f mm (%2d): work %s, rate %.3f" % (
                fid, d * 1e3, len(g), "%.3f" % statistics.median(w) if w else "  -  ",
                statistics.median(x["rate_ratio"] for x in g)))
    total = sum(x["wall"] for x in rows)
    print("\nestimate: %d evaluations, %.2f h of evaluation time, %.2f h wall with %d at once" % (
        est["evaluations"], est["evaluation_seconds"] / 3600, est["wall_seconds"] / 3600, est["parallel_evaluations"]))
    print("journal:  %d evaluations, %.2f h of evaluation time" % (len(rows), total / 3600))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

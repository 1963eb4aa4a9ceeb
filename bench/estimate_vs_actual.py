#!/usr/bin/env python3
"""How well `millopt optimize --estimate` priced a run: its cost model against the journal.

    bench/estimate_vs_actual.py results/optimize/paper-60L-tumbling [WALL_SECONDS [WORKERS]]

Reads DIR/estimate.json (the probes' particle-steps per second by ball size) and
DIR/journal.jsonl. For each record: the work the planner predicted for it when it proposed it
(`proposal.predicted_work`, particle-steps; absent for confirmations), the work it did
(steps x simulated balls), and its wall time. Two ratios per record, printed with their medians
by fidelity and ball size:
  - work: predicted / done (the step count and ball count the model foresaw; the probe's work
    factor, the settling's overrun, left out);
  - rate: wall time / (work done / the probe's rate) (the speed the probe measured).
Their product is the whole error of a per-evaluation price. Also the estimate's totals against
the run's: evaluations, evaluation seconds and wall time. With WALL_SECONDS (the run's measured
wall time, from its log's "N evaluations this run in ..."): the run's own evaluations priced by
the cost model and replayed on the runner's schedule (bench/schedule_replay.py) on WORKERS
(default: the estimate's) against it.
"""
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from schedule_replay import replay  # noqa: E402


def main(out, wall=None, workers=None):
    est = json.load(open(out + "/estimate.json"))
    rate = {round(p["ball_diameter"], 6): p["particle_steps_per_second"] for p in est["per_ball_size"]}
    # The settling's overrun the probe saw (estimate.json before 2026-12-18 has none: 1).
    factor = {round(p["ball_diameter"], 6): p.get("work_factor", 1.0) for p in est["per_ball_size"]}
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
    # The run's own sequence priced by the cost model (predicted work, or the work done where a
    # record has none, over the probe's rate) and replayed on the runner's schedule: the estimate
    # the run would have had, had it known how many evaluations of which size it would make.
    if wall:
        by_index = {r["index"]: r for r in records}
        lag = 10**9  # a sweep: no wait
        try:
            lag = json.load(open(out + "/study.resolved.json"))["resolved"]["optimizer"].get("batch_size", 1)
        except (OSError, KeyError):
            pass
        price = lambda x: (x["work_ratio"] or 1.0) * factor[x["d"]] * x["wall"] / x["rate_ratio"]
        explore = [price(x) for x in rows if by_index[x["index"]].get("proposal", {}).get("source") != "confirm"]
        confirm = [price(x) for x in rows if by_index[x["index"]].get("proposal", {}).get("source") == "confirm"]
        workers = workers or est["parallel_evaluations"]
        span, _ = replay(explore, confirm, workers, lag)
        print("this run's evaluations priced by the cost model (with the probes' work factors) and scheduled on %d workers: %.0f s; measured wall %.0f s"
              " (measured / predicted %.2f)" % (workers, span, wall, wall / span))


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3, 4):
        sys.exit(__doc__)
    main(sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else None, int(sys.argv[3]) if len(sys.argv) > 3 else None)

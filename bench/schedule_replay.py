#!/usr/bin/env python3
"""The study runner's schedule replayed on recorded costs: with K workers, evaluation k may start
once evaluations 0 .. k - lag are complete (lag = optimizer.batch_size; a sweep: no wait) and a
worker is free, as in runner/plan.cpp; the confirmations wait for the whole exploration. Gives the
makespan and the workers' idle share (idle worker-seconds over K x makespan).

  bench/schedule_replay.py JOURNAL [--workers 1,4,16,64] [--lag 2]
      [--cost-by-size SIZE_MM=SECONDS,...] [--confirm-cost-by-size SIZE_MM=SECONDS,...] [--repeat N]

--cost-by-size prices each record by its ball size instead of its own wall time (a projection to
another mill: the same sequence of designs, that mill's cost per size), and the confirmations by
--confirm-cost-by-size (default: the same as the exploration's); --repeat stretches the
journal to N evaluations by cycling its records (for budgets larger than a recorded run)."""
import argparse, json, sys


def replay(costs, confirm, workers, lag):
    """costs: exploration wall times in index order; confirm: the confirmations' wall times."""
    n = len(costs)
    finish = [None] * n
    free = [0.0] * workers  # when each worker is next free
    busy = 0.0
    t_explore = 0.0
    # Dispatch in index order: task k starts at max(its worker free time, the finish of k - lag).
    for k in range(n):
        w = min(range(workers), key=lambda i: free[i])
        ready = max([finish[j] for j in range(0, max(0, k + 1 - lag))], default=0.0)
        start = max(free[w], ready)
        finish[k] = start + costs[k]
        free[w] = finish[k]
        busy += costs[k]
        t_explore = max(t_explore, finish[k])
    free = [max(f, t_explore) for f in free]
    for c in confirm:
        w = min(range(workers), key=lambda i: free[i])
        free[w] += c
        busy += c
    makespan = max(free + [t_explore])
    return makespan, 1 - busy / (workers * makespan) if makespan > 0 else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("journal")
    ap.add_argument("--workers", default="1,4,16,64")
    ap.add_argument("--lag", type=int, default=None, help="optimizer.batch_size (default: the journal's study.resolved.json)")
    ap.add_argument("--cost-by-size", default="")
    ap.add_argument("--confirm-cost-by-size", default="")
    ap.add_argument("--repeat", type=int, default=0)
    a = ap.parse_args()
    records = [json.loads(l) for l in open(a.journal).read().splitlines()[1:] if l.strip()]
    records.sort(key=lambda r: r["index"])
    lag = a.lag
    if lag is None:
        try:
            resolved = json.load(open(a.journal.rsplit("/", 1)[0] + "/study.resolved.json"))
            lag = resolved["resolved"]["optimizer"].get("batch_size", 1)
        except (OSError, KeyError):
            lag = 1
    def sizes(text):
        table = {}
        for item in filter(None, text.split(",")):
            size, seconds = item.split("=")
            table[round(float(size), 3)] = float(seconds)
        return table
    by_size = sizes(a.cost_by_size)
    confirm_by_size = sizes(a.confirm_cost_by_size) or by_size
    mm = lambda r: round(r["design"]["ball_diameter"] * 1e3, 3)
    cost = lambda r: by_size[mm(r)] if by_size else r["wall_time"]
    explore = [r for r in records if r.get("proposal", {}).get("source") != "confirm"]
    confirm = [r for r in records if r.get("proposal", {}).get("source") == "confirm"]
    costs = [cost(r) for r in explore]
    if a.repeat > len(costs):
        costs = [costs[i % len(costs)] for i in range(a.repeat)]
    confirm_costs = [confirm_by_size[mm(r)] if confirm_by_size else r["wall_time"] for r in confirm]
    total = sum(costs) + sum(confirm_costs)
    print(f"{len(costs)} exploration and {len(confirm_costs)} confirmation evaluations, {total / 3600:.2f} h of evaluation "
          f"time, lag {lag}")
    print("| workers | makespan [h] | idle share | speed-up |\n|---|---|---|---|")
    base = None
    for k in map(int, a.workers.split(",")):
        m, idle = replay(costs, confirm_costs, k, lag)
        base = base or m
        print(f"| {k} | {m / 3600:.2f} | {100 * idle:.0f} % | {base / m:.1f}x |")


if __name__ == "__main__":
    sys.exit(main())

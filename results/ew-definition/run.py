#!/usr/bin/env python3
"""The runs behind results/ew-definition/README.md (millopt simulate, 1 thread each, two at a time).
usage: results/ew-definition/run.py MILLOPT OUT"""
import json, os, subprocess, sys
from concurrent.futures import ThreadPoolExecutor

millopt, out = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
os.makedirs(out, exist_ok=True)

def run(name, base, extra):
    s = json.load(open(os.path.join(here, "scenes", base + ".json")))
    s["run"].update(extra)
    path = os.path.join(out, name + ".scene.json")
    json.dump(s, open(path, "w"), indent=1)
    d = os.path.join(out, name)
    subprocess.run([millopt, "simulate", path, "--out", d], check=True, stdout=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_WAIT_POLICY="passive"))
    return json.load(open(os.path.join(d, "summary.json")))

pool = ThreadPoolExecutor(2)
base = {k: pool.submit(run, k, k, {}) for k in ("q4", "q5", "q0")}
base["q5s2"] = pool.submit(run, "q5s2", "q5", {"seed": 2})
base = {k: f.result() for k, f in base.items()}
jobs = {}
dt = base["q5"]["time_step"]
for f in (2, 4):
    jobs[f"q5_dt{f}"] = pool.submit(run, f"q5_dt{f}", "q5", {"time_step": dt / f})
for k in ("q4", "q5"):
    rule = base[k]["collision_rule"]
    for f in (0.5, 2):
        jobs[f"{k}_hold{f}"] = pool.submit(run, f"{k}_hold{f}", k, {"collision_hold_time": rule["hold_time"] * f,
                                                                     "collision_min_normal_speed": rule["min_normal_speed"]})
        jobs[f"{k}_vmin{f}"] = pool.submit(run, f"{k}_vmin{f}", k, {"collision_hold_time": rule["hold_time"],
                                                                     "collision_min_normal_speed": rule["min_normal_speed"] * f})
res = dict(base, **{k: f.result() for k, f in jobs.items()})
keys = ["specific_impact_energy_normal", "specific_impact_energy_full", "specific_impact_energy_full_once",
        "specific_dissipation_normal"]
table = {}
for k, s in res.items():
    table[k] = {"time_step": s["time_step"], "collision_rule": s["collision_rule"], "wall_time": s["wall_time"],
                "collisions_total": s["collisions_total"], "energy_balance_relative_error": s["stability"]["measured"]["energy_balance"]["relative_error"]}
    for q in keys:
        table[k][q] = [s[q], s[q + "_stderr"]]
    table[k]["batches"] = [{q: b[q] for q in keys} for b in s["batches"]]
json.dump(table, open(os.path.join(here, "results.json"), "w"), indent=1)
for k, r in table.items():
    print(k, r["time_step"], " ".join("%s %.3g +- %.2g" % (q.replace("specific_impact_energy_", "").replace("specific_", ""), *r[q]) for q in keys),
          "counted", r["collision_rule"]["collisions_counted"], "of", r["collisions_total"])

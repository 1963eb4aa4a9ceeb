#!/usr/bin/env python3
"""The time-step check of results/ew-definition/README.md ("Time step, 24 fin-period batches"):
design #5 of the quickstart pot at the auto step, auto/2 and auto/4, seeds 1 and 2, 1 + 8
revolutions in 3 batches a revolution (one a fin period), 1 thread, one run at a time.
usage: results/ew-definition/timestep.py MILLOPT OUT   (writes timestep.json beside this script)"""
import json, os, subprocess, sys

millopt, out = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
os.makedirs(out, exist_ok=True)
keys = ["specific_impact_energy_normal", "specific_impact_energy_full", "specific_impact_energy_full_once",
        "specific_dissipation_normal"]


def run(name, extra):
    s = json.load(open(os.path.join(here, "scenes", "q5.json")))
    s["run"].update({"warmup_revolutions": 1, "sample_revolutions": 8, "batches_per_revolution": 3}, **extra)
    path = os.path.join(out, name + ".scene.json")
    json.dump(s, open(path, "w"), indent=1)
    d = os.path.join(out, name)
    if not os.path.exists(os.path.join(d, "summary.json")):
        subprocess.run([millopt, "simulate", path, "--out", d], check=True, stdout=subprocess.DEVNULL,
                       env=dict(os.environ, OMP_WAIT_POLICY="passive"))
    return json.load(open(os.path.join(d, "summary.json")))


table = {}
for seed in (1, 2):
    auto = None
    for f in (1, 2, 4):
        name = f"q5_seed{seed}_dt{f}"
        s = run(name, {"seed": seed} if f == 1 else {"seed": seed, "time_step": auto / f})
        auto = auto or s["time_step"]
        table[name] = {"time_step": s["time_step"], "wall_time": s["wall_time"], "batches": len(s["batches"]),
                       **{q: [s[q], s[q + "_stderr"]] for q in keys},
                       "batch_means": [{q: b[q] for q in keys} for b in s["batches"]]}
        json.dump(table, open(os.path.join(here, "timestep.json"), "w"), indent=1)
        print(name, "%.3g us" % (s["time_step"] * 1e6), " ".join(
            "%s %.4g +- %.2g" % (q.replace("specific_impact_energy_", "").replace("specific_", ""), *table[name][q]) for q in keys),
            "wall %.0f s" % s["wall_time"], flush=True)

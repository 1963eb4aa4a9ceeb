#!/usr/bin/env python3
"""The paper's four findings from the runs of results/paper-comparison/ (issue 35).

    results/paper-comparison/analyse.py RUNS_DIR

RUNS_DIR holds one folder per scene of scenes/ (millopt simulate SCENE --out RUNS_DIR/NAME), each
with its summary.json. Writes, beside this file, points.csv (every run, the four E_W definitions,
with standard errors from all batches and from batches merged in pairs, and the lag-1
autocorrelation of the batch means) and findings.json (the comparisons), and prints both as
Markdown tables.
"""
import csv
import json
import math
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFINITIONS = [  # summary.json key of the batch figure, label
    ("specific_impact_energy_normal", "normal"),
    ("specific_impact_energy_full", "full"),
    ("specific_impact_energy_full_once", "full_once"),
    ("specific_dissipation_normal", "normal dissipation"),
]


def mean(x):
    return sum(x) / len(x)


def stderr(x):
    m = mean(x)
    return math.sqrt(sum((v - m) ** 2 for v in x) / (len(x) - 1) / len(x))


def lag1(x):
    """Lag-1 autocorrelation of a series (about -1/n when uncorrelated)."""
    m = mean(x)
    den = sum((v - m) ** 2 for v in x)
    return sum((x[i] - m) * (x[i + 1] - m) for i in range(len(x) - 1)) / den if den > 0 else float("nan")


def merged(x, k):
    """Means of k consecutive batches (the batches are equally long)."""
    return [mean(x[i:i + k]) for i in range(0, len(x) - len(x) % k, k)]


def statistics(x):
    """Mean, standard error (all batches; from pairs of batches), lag-1 and drift of batch means x."""
    pairs = merged(x, 2)
    h = len(x) // 2  # drift: the second half of the window against the first
    first = mean(x[:h])
    return {"mean": mean(x), "stderr": stderr(x), "stderr_pairs": stderr(pairs) if len(pairs) > 1 else None,
            "lag1": lag1(x), "drift": mean(x[len(x) - h:]) / first - 1 if first else float("nan"),
            "drift_stderr": math.hypot(stderr(x[:h]), stderr(x[len(x) - h:])) / first if h > 1 and first else None,
            "batches": x}


def load(runs):
    points = {}
    for name in sorted(os.listdir(runs)):
        path = os.path.join(runs, name, "summary.json")
        if not os.path.exists(path):
            continue
        s = json.load(open(path))
        p = {"name": name, "batches": len(s["batches"]), "sampled_time": s["sampled_time"],
             "wall_time": s["wall_time"], "balls": s["balls"], "build": s["provenance"]["git_describe"],
             "power": s["power"], "power_stderr": s["power_stderr"], "swing_power": s.get("swing_power", 0.0)}
        # A rocking run's batches are quarter swings, whose means follow the swing's phase (the
        # charge runs one way, then back): its statistics come from half swings, mirror images of
        # each other, two batches merged.
        merge = 2 if name.startswith("rocking") else 1
        p["batches"] = len(s["batches"]) // merge
        p["batches_per_revolution"] = s["scene"]["run"].get("batches_per_revolution", 1)
        p["amplitude_deg"] = round(s["scene"]["mill"].get("rocking", {}).get("amplitude_deg", 0.0), 6)
        p["sample_revolutions"] = s["scene"]["run"]["sample_revolutions"]
        for key, label in DEFINITIONS:
            p[label] = statistics(merged([b[key] for b in s["batches"]], merge))
        # The powers in the same batches (a rocking run's summary.json power_stderr comes from its
        # quarter swings, which follow the phase): the drive, the swing and their sum.
        for key, series in (("drive_power", [b["power"] for b in s["batches"]]),
                            ("swing_power_batches", [b.get("swing_power", 0.0) for b in s["batches"]]),
                            ("total_power", [b["power"] + b.get("swing_power", 0.0) for b in s["batches"]])):
            st = statistics(merged(series, merge)) if any(series) else None
            keep = ("mean", "stderr", "stderr_pairs") + (("batches",) if key == "total_power" else ())  # for E_W per watt
            p[key] = {k: st[k] for k in keep} if st else None
        # The quarter batches themselves (normal E_W, drive power): at a rocking run's turning
        # points (odd quarters, phases 0.21-0.46 and 0.71-0.96) and through horizontal (even).
        q = [b["specific_impact_energy_normal"] for b in s["batches"]]
        qp = [b["power"] for b in s["batches"]]
        p["quarters"] = {"normal_odd": mean(q[0::2]), "normal_even": mean(q[1::2]),
                         "power_odd": mean(qp[0::2]), "power_even": mean(qp[1::2])} if len(q) > 1 else None
        points[name] = p
    return points


def ratio(a, b):
    """a / b - 1 and its standard error (independent runs)."""
    r = a["mean"] / b["mean"]
    e = r * math.hypot(a["stderr"] / a["mean"], b["stderr"] / b["mean"])
    return r - 1, e


# F3 over the paper's friction range (issue 35): 1.0 / 0.8 Nc in the 120 mm slice, both after 3
# warm-up and 3 sampled revolutions, at ball and wall friction mu (0.8 is Table 1's); the slice
# against the whole pot at 1.0 Nc; and the 1.0 Nc charge over 9 sampled revolutions (its drift).
F3_FRICTION = [  # mu, 1.0 Nc run, 0.8 Nc run
    (0.3, "tumbling-1.0Nc-slice120-warm3-mu0.3", "tumbling-0.8Nc-slice120-warm3-mu0.3"),
    (0.5, "tumbling-1.0Nc-slice120-warm3-mu0.5", "tumbling-0.8Nc-slice120-warm3-mu0.5"),
    (0.8, "tumbling-1.0Nc-slice120-warm3", "tumbling-0.8Nc-slice120-warm3"),
]
F3_CHECKS = [  # what, point, reference: the slice against the whole pot at 1.0 Nc, and a second seed
    ("check: slice 120 mm / whole pot, 1.0 Nc, 3 + 3 revolutions, mu 0.8", "tumbling-1.0Nc-slice120-warm3",
     "tumbling-1.0Nc-whole-warm3"),
    ("check: the same, slice with seed 2", "tumbling-1.0Nc-slice120-warm3-seed2", "tumbling-1.0Nc-whole-warm3"),
    ("check: seed 2 / seed 1, slice 120 mm, 1.0 Nc, mu 0.8", "tumbling-1.0Nc-slice120-warm3-seed2",
     "tumbling-1.0Nc-slice120-warm3"),
    ("check: the mean of the two seeds' slices / whole pot", ("tumbling-1.0Nc-slice120-warm3",
     "tumbling-1.0Nc-slice120-warm3-seed2"), "tumbling-1.0Nc-whole-warm3"),
]
F3_LONGEST = "tumbling-1.0Nc-slice120-warm3-sample30"  # mu 0.8, 3 + 30 revolutions: where the drift goes
F3_SEED2 = ["tumbling-1.0Nc-slice120-warm3-sample9-mu0.3-seed2", "tumbling-1.0Nc-slice120-warm3-sample9-mu0.5-seed2"]
F3_LONG = [  # mu, the 1.0 Nc and 0.8 Nc runs of 3 + 9 revolutions
    (0.3, "tumbling-1.0Nc-slice120-warm3-sample9-mu0.3", "tumbling-0.8Nc-slice120-warm3-sample9-mu0.3"),
    (0.5, "tumbling-1.0Nc-slice120-warm3-sample9-mu0.5", "tumbling-0.8Nc-slice120-warm3-sample9-mu0.5"),
    (0.8, "tumbling-1.0Nc-slice120-warm3-sample9", "tumbling-0.8Nc-slice120-warm3-sample9"),
]

def verdict(d, e, sign):
    """The summary table's verdict on d +- e where the paper shows sign (-1 a drop, +1 a rise, 0 equal):
    R (its way) or N (the other way) at 3 se or more ("differs" where it shows 0), noise within 2 se."""
    z = d / e if e > 0 else math.copysign(math.inf, d)
    if abs(z) < 2:
        return "noise"
    if abs(z) < 3:
        return f"{z:+.1f} se"
    if sign == 0:
        return "differs"
    return "R" if z * sign > 0 else "N"


def f3_friction(points, runs):
    """Prints F3's tables (1.0 / 0.8 Nc per friction, the slice check, the long run's drift) and
    returns their rows in the shape of findings.json's comparisons, with a verdict per definition."""
    rows = []

    def figure(pt, l):  # {"mean", "stderr"} of a definition, or of the drive power ("power")
        return pt[l] if l != "power" else {"mean": pt["power"], "stderr": pt["power_stderr"]}

    def compare(what, a, b, paper, sign, pa=None, pb=None):
        pa, pb = pa or points[a], pb or points[b]
        row = {"comparison": what, "point": a, "reference": b, "paper": paper}
        for _, l in DEFINITIONS + [(None, "power")]:
            d, e = ratio(figure(pa, l), figure(pb, l))
            row[l] = {"relative_difference": d, "stderr": e, "z": d / e if e > 0 else None, "verdict": verdict(d, e, sign)}
        rows.append(row)
        return row

    def cells(row, keys):
        return " | ".join(f"{100 * row[k]['relative_difference']:+.1f} +- {100 * row[k]['stderr']:.1f} % "
                          f"**{row[k]['verdict']}**" for k in keys)

    labels = [l for _, l in DEFINITIONS]
    if not any(a in points and b in points for _, a, b in F3_FRICTION):
        return rows
    print("\nF3: 1.0 / 0.8 Nc, 120 mm slice, both after 3 warm-up revolutions, 3 sampled (9 batches), ball and wall "
          "friction mu; verdict R = a drop at 3 se or more")
    print("\n| mu | " + " | ".join(labels) + " | drive power | 1.0 Nc: 2nd half / 1st half - 1 (n / fo) |")
    print("|---|" + "---|" * (len(labels) + 2))
    for mu, a, b in F3_FRICTION:
        if a in points and b in points:
            row = compare(f"F3 1.0 Nc / 0.8 Nc, slice 120 mm, 3 + 3 revolutions, mu {mu}", a, b, "< 0 (a drop)", -1)
            drift = " / ".join(f"{100 * points[a][l]['drift']:+.1f} +- {100 * points[a][l]['drift_stderr']:.1f} %"
                               for l in ("normal", "full_once"))
            print(f"| {mu} | " + cells(row, labels + ["power"]) + f" | {drift} |")
    print("\n| check, 1.0 Nc, mu 0.8 | " + " | ".join(labels) + " | drive power |")
    print("|---|" + "---|" * (len(labels) + 1))
    for what, a, b in F3_CHECKS:
        runs_a = a if isinstance(a, tuple) else (a,)  # several runs: the mean of their means (independent)
        if all(n in points for n in runs_a + (b,)):
            pa = {l: {"mean": mean([figure(points[n], l)["mean"] for n in runs_a]),
                      "stderr": math.sqrt(sum(figure(points[n], l)["stderr"] ** 2 for n in runs_a)) / len(runs_a)}
                  for l in labels + ["power"]}
            pa["power_stderr"], pa["power"] = pa["power"]["stderr"], pa["power"]["mean"]
            a = " + ".join(runs_a)
            print(f"| {a} / {b} | " + cells(compare(what, a, b, "0", 0, pa), labels + ["power"]) + " |")
    def powers(name):  # the drive power of each batch
        return [b["power"] for b in json.load(open(os.path.join(runs, name, "summary.json")))["batches"]]

    def window(name, part):  # a run's figures over part of its batches
        w = {l: statistics(part(points[name][l]["batches"])) for l in labels}
        pw = statistics(part(powers(name)))
        w["power"], w["power_stderr"] = pw["mean"], pw["stderr"]
        return w

    halves = {}
    for name in [n for _, a, b in F3_LONG for n in (a, b)] + F3_SEED2 + [F3_LONGEST]:
        if name not in points:
            continue
        p, power = points[name], powers(name)
        k, h = p["batches_per_revolution"], p["batches"] // 2  # the halves of the window, as in load's drift
        halves[name] = {"all": p, "first half": window(name, lambda x: x[:h]), "second half": window(name, lambda x: x[-h:])}
        print(f"\nF3 drift: {name}, 3 warm-up + {len(power) // k} sampled revolutions; means of each revolution ({k} batches)")
        print("\n| sampled revolution | " + " | ".join(labels) + " | drive power [W] |")
        print("|---|" + "---|" * (len(labels) + 1))
        for i, rev in enumerate(zip(*[merged(p[l]["batches"], k) for l in labels] + [merged(power, k)])):
            print(f"| {i + 1} | " + " | ".join(f"{v:.2f}" for v in rev[:-1]) + f" | {rev[-1]:.1f} |")
    if halves:
        print("\n| F3 drift, 2nd half / 1st half of the sampled window | " + " | ".join(labels) + " | drive power |")
        print("|---|" + "---|" * (len(labels) + 1))
    for name in halves:
        h = points[name]["batches"] // 2
        drift = compare(f"F3 drift: {name}, second half / first half of the sampled window ({h} batches each)",
                        name, name, "0 if stationary", 0, halves[name]["second half"], halves[name]["first half"])
        print(f"| {name} | " + cells(drift, labels + ["power"]) + " |")
    long = [(mu, a, b) for mu, a, b in F3_LONG if a in halves and b in halves]
    if long:
        print("\n| 1.0 / 0.8 Nc, both 3 + 9 revolutions | window | " + " | ".join(labels) + " | drive power |")
        print("|---|---|" + "---|" * (len(labels) + 1))
    for mu, a, b in long:
        for what in ("all", "first half", "second half"):
            row = compare(f"F3 1.0 Nc / 0.8 Nc, slice 120 mm, mu {mu}, 3 + 9 revolutions: {what} of the sampled window",
                          a, b, "< 0 (a drop)", -1, halves[a][what], halves[b][what])
            print(f"| mu {mu} | {what} | " + cells(row, labels + ["power"]) + " |")
    a, b = F3_LONGEST, F3_LONG[-1][2]
    if a in points and b in points:  # where the drift goes: blocks of 3 revolutions against the 0.8 Nc 3 + 9 run
        k = 3 * points[a]["batches_per_revolution"]
        print(f"\n| {a}: sampled revolutions | " + " | ".join(labels) + " | drive power |")
        print("|---|" + "---|" * (len(labels) + 1))
        for i in range(0, points[a]["batches"] - k + 1, k):
            block = window(a, lambda x: x[i:i + k])
            row = compare(f"F3 1.0 Nc, sampled revolutions {i // k * 3 + 1}-{i // k * 3 + 3} / 0.8 Nc (3 + 9, all), mu 0.8",
                          a, b, "< 0 (a drop)", -1, block, points[b])
            print(f"| {i // k * 3 + 1}-{i // k * 3 + 3} | " + " | ".join(
                f"{block[l]['mean']:.2f} +- {block[l]['stderr']:.2f} ({100 * row[l]['relative_difference']:+.1f} %)"
                for l in labels) + f" | {block['power']:.1f} ({100 * row['power']['relative_difference']:+.1f} %) |")
        row = compare("F3 1.0 Nc, second half of 30 sampled revolutions / 0.8 Nc (3 + 9, all), mu 0.8", a, b, "< 0 (a drop)", -1,
                      halves[a]["second half"], points[b])
        print("| second half / 0.8 Nc | " + cells(row, labels + ["power"]) + " |")
    return rows


COMPARISONS = [  # finding, (point, reference point), what the paper shows
    ("F1 rocking / tumbling, 0.8 Nc (whole pot, 20 mm fins)", "rocking-0.8Nc-whole", "tumbling-0.8Nc-whole-k3",
     "about equal (same Kp at 0.8 Nc, one Kp-E_W line)"),
    ("F2 fin 5 mm / fin 10 mm, 0.8 Nc (slice, end correction)", "fin05-0.8Nc-slice120-ec", "fin10-0.8Nc-slice120-ec",
     "> 0 (maximum near 5 mm)"),
    ("F2 fin 5 mm / fin 0 mm", "fin05-0.8Nc-slice120-ec", "fin00-0.8Nc-slice120-ec", "> 0 (fins raise E_W somewhat)"),
    ("F2 fin 5 mm / fin 20 mm", "fin05-0.8Nc-slice120-ec", "fin20-0.8Nc-slice120-ec", "> 0 (maximum near 5 mm)"),
    ("F3 tumbling 1.0 Nc / 0.8 Nc (whole pot)", "tumbling-1.0Nc-whole", "tumbling-0.8Nc-whole-k3", "< 0 (a drop)"),
    ("F2 seed 2: fin 5 mm / fin 10 mm", "fin05-0.8Nc-slice120-ec-seed2", "fin10-0.8Nc-slice120-ec-seed2", "> 0"),
    ("check: seed 2 / seed 1, fin 5 mm", "fin05-0.8Nc-slice120-ec-seed2", "fin05-0.8Nc-slice120-ec", "0"),
    ("check: seed 2 / seed 1, fin 10 mm", "fin10-0.8Nc-slice120-ec-seed2", "fin10-0.8Nc-slice120-ec", "0"),
    ("F3 1.0 Nc after 3 warm-up revolutions / 0.8 Nc", "tumbling-1.0Nc-whole-warm3", "tumbling-0.8Nc-whole-k3", "< 0 (a drop)"),
    ("F3 1.0 Nc / 0.8 Nc, both after 3 warm-up revolutions (0.8 Nc: slice 120 mm)", "tumbling-1.0Nc-whole-warm3",
     "tumbling-0.8Nc-slice120-warm3", "< 0 (a drop)"),
    ("check: 0.8 Nc after 3 / after 1 warm-up revolution (slice)", "tumbling-0.8Nc-slice120-warm3", "tumbling-0.8Nc-slice120",
     "0 if stationary"),
    ("F3 check: 1.0 Nc after 3 / after 1 warm-up revolution", "tumbling-1.0Nc-whole-warm3", "tumbling-1.0Nc-whole", "< 0 if it drifts"),
    ("time step: auto/2 / auto (slice, 15 mm, 0.8 Nc)", "tumbling-0.8Nc-slice120-dt2", "tumbling-0.8Nc-slice120", "0"),
    ("time step: auto/4 / auto", "tumbling-0.8Nc-slice120-dt4", "tumbling-0.8Nc-slice120", "0"),
    ("time step: auto/4 / auto/2", "tumbling-0.8Nc-slice120-dt4", "tumbling-0.8Nc-slice120-dt2", "0"),
    ("F4 10 mm / 15 mm balls, equal mass, 0.8 Nc (slice 120 mm)", "balls10-0.8Nc-slice120", "tumbling-0.8Nc-slice120",
     "> 0 (smaller balls, larger E_W)"),
    ("check: slice 120 mm / whole pot, 15 mm, 0.8 Nc", "tumbling-0.8Nc-slice120", "tumbling-0.8Nc-whole-k3", "0"),
    ("check: end-corrected slice / whole pot, 20 mm fins", "fin20-0.8Nc-slice120-ec", "tumbling-0.8Nc-whole-k3", "0"),
    ("check: quarter-revolution batches / fin-period batches, same scene (2 against 3 revolutions)", "tumbling-0.8Nc-whole",
     "tumbling-0.8Nc-whole-k3", "0"),
]


# F1's amplitude sensitivity: the rocking runs of the F1 scene at each amplitude (the 30 deg scene is
# rocking-0.8Nc-whole, the others rocking-0.8Nc-whole-aNN), against the tumbling run at the same
# speed, which is also the 0 deg limit (theta = A sin(2 pi f t) with A = 0 is the tumbling mill).
ROCKING_SCENE, TUMBLING_REFERENCE = "rocking-0.8Nc-whole", "tumbling-0.8Nc-whole-k3"
INVERSE_TARGETS = (0.0, -0.05, -0.10)  # rocking / tumbling - 1 at which the amplitude is estimated
INVERSE_SAMPLES = 4000


def crossing(curve, target, square_first=False):
    """The smallest amplitude above 0 where a piecewise-linear curve [(A, d)] (A ascending, the first
    point the 0 deg anchor) reaches d = target, or None. square_first: interpolate in A^2 on the
    first interval (an E_W even in A, as theta -> -theta is a phase shift of half a swing, goes as
    A^2 near 0 if it is smooth there)."""
    for (a0, d0), (a1, d1) in zip(curve, curve[1:]):
        if a0 == 0 and target == d0:
            continue  # the anchor itself: equality at 0 deg holds by construction
        if (d0 - target) * (d1 - target) <= 0 and d1 != d0:
            f = (target - d0) / (d1 - d0)
            if square_first and a0 == 0:
                return a1 * math.sqrt(f)
            return a0 + f * (a1 - a0)
    return None


def amplitude_sensitivity(points):
    """Rocking E_W (four definitions) and drive + swing power against amplitude, each against the
    tumbling reference, and the inverse estimate: the amplitude at which rocking / tumbling - 1
    reaches each INVERSE_TARGETS value, by interpolation between the measured amplitudes with the
    0 deg anchor; its error from INVERSE_SAMPLES draws of every run's mean (independent normals
    with the run's standard error; the reference's is shared by all points, as it should be)."""
    ref = points.get(TUMBLING_REFERENCE)
    rock = sorted((p for n, p in points.items() if n == ROCKING_SCENE or n.startswith(ROCKING_SCENE + "-a")),
                  key=lambda p: p["amplitude_deg"])
    if ref is None or not rock:
        return None
    rows = []
    for p in rock:
        row = {"run": p["name"], "amplitude_deg": p["amplitude_deg"], "swings": p["sample_revolutions"],
               "half_swings": p["batches"], "wall_time_s": p["wall_time"], "build": p["build"]}
        for _, l in DEFINITIONS:
            d, e = ratio(p[l], ref[l])
            row[l] = {"mean": p[l]["mean"], "stderr": p[l]["stderr"], "relative_difference": d, "stderr_difference": e}
        for key in ("drive_power", "swing_power_batches", "total_power"):
            row[key] = p[key]
        d, e = ratio(p["total_power"], ref["total_power"])
        row["total_power"] = dict(p["total_power"], relative_difference=d, stderr_difference=e)
        # E_W per watt of drive + swing, batch by batch, against the tumbling run's
        row["per_watt_relative"] = {}
        for _, l in DEFINITIONS:
            per_watt = [statistics([x / w for x, w in zip(q[l]["batches"], q["total_power"]["batches"])]) for q in (p, ref)]
            d, e = ratio(*per_watt)
            row["per_watt_relative"][l] = {"relative_difference": d, "stderr_difference": e}
        row["quarters"] = p["quarters"]
        rows.append(row)
    rng = random.Random(1)
    inverse = {}
    for _, l in DEFINITIONS:
        amps = [0.0] + [p["amplitude_deg"] for p in rock]
        central = [(0.0, 0.0)] + [(p["amplitude_deg"], p[l]["mean"] / ref[l]["mean"] - 1) for p in rock]
        draws = []
        for _ in range(INVERSE_SAMPLES):
            t = rng.gauss(ref[l]["mean"], ref[l]["stderr"])
            draws.append([(0.0, 0.0)] + [(p["amplitude_deg"], rng.gauss(p[l]["mean"], p[l]["stderr"]) / t - 1) for p in rock])
        inverse[l] = []
        for target in INVERSE_TARGETS:
            for square in (False, True):
                a = crossing(central, target, square)
                found = [x for x in (crossing(c, target, square) for c in draws) if x is not None]
                inverse[l].append({
                    "target": target, "first_interval": "A^2" if square else "A", "amplitude_deg": a,
                    "sd_deg": stderr(found) * math.sqrt(len(found)) if len(found) > 1 else None,
                    "share_of_draws_with_a_crossing": len(found) / INVERSE_SAMPLES,
                    "below_smallest_measured_amplitude": a is not None and a < min(amps[1:]),  # rests on the 0 deg anchor
                    "bracket_deg": next(([a0, a1] for (a0, _), (a1, _) in zip(central, central[1:])
                                         if a is not None and a0 <= a <= a1), None)})
    return {"reference": TUMBLING_REFERENCE, "rows": rows,
            "reference_points": {k: {"mean": ref[k]["mean"], "stderr": ref[k]["stderr"]}
                                 for k in [l for _, l in DEFINITIONS] + ["total_power"]},
            "inverse_estimate": inverse,
            "note": "an inverse estimate of the amplitude at which our rocking mill would match our tumbling "
                    "mill, by interpolation; not a measurement of the paper's mill"}


def print_amplitude_sensitivity(a):
    print(f"\nF1 amplitude sensitivity, against {a['reference']} (the 0 deg limit); half-swing batches")
    print("\n| amplitude [deg] | swings | " + " | ".join(l for _, l in DEFINITIONS) +
          " | drive [W] | swing [W] | drive + swing [W] | quarters at turning points / through horizontal (n; drive W) |")
    print("|---|---|" + "---|" * (len(DEFINITIONS) + 4))
    ref = a["reference_points"]
    print(f"| 0 ({a['reference']}) | | " + " | ".join(f"{ref[l]['mean']:.2f} +- {ref[l]['stderr']:.2f}" for _, l in DEFINITIONS) +
          f" | {ref['total_power']['mean']:.1f} +- {ref['total_power']['stderr']:.1f} | 0 | "
          f"{ref['total_power']['mean']:.1f} +- {ref['total_power']['stderr']:.1f} | |")
    for r in a["rows"]:
        cells = [f"{r[l]['mean']:.2f} +- {r[l]['stderr']:.2f} ({100 * r[l]['relative_difference']:+.1f} +- "
                 f"{100 * r[l]['stderr_difference']:.1f} %)" for _, l in DEFINITIONS]
        tp, q = r["total_power"], r["quarters"]
        print(f"| {r['amplitude_deg']:g} | {r['swings']:g} | " + " | ".join(cells) +
              f" | {r['drive_power']['mean']:.1f} +- {r['drive_power']['stderr']:.1f}"
              f" | {r['swing_power_batches']['mean']:.2f} +- {r['swing_power_batches']['stderr']:.2f}"
              f" | {tp['mean']:.1f} +- {tp['stderr']:.1f} ({100 * tp['relative_difference']:+.1f} +- {100 * tp['stderr_difference']:.1f} %)"
              f" | {q['normal_odd']:.2f} / {q['normal_even']:.2f}; {q['power_odd']:.0f} / {q['power_even']:.0f} |")
    print("\nE_W per watt of drive + swing, rocking / tumbling - 1:\n\n| amplitude [deg] | " +
          " | ".join(l for _, l in DEFINITIONS) + " |\n|---|" + "---|" * len(DEFINITIONS))
    for r in a["rows"]:
        print(f"| {r['amplitude_deg']:g} | " + " | ".join(
            f"{100 * r['per_watt_relative'][l]['relative_difference']:+.1f} +- {100 * r['per_watt_relative'][l]['stderr_difference']:.1f} %"
            for _, l in DEFINITIONS) + " |")
    print(f"\nINVERSE ESTIMATE ({a['note']}): amplitude [deg] at which rocking / tumbling - 1 reaches the target,"
          " first interval (0 deg anchor to the smallest measured amplitude) linear in A or in A^2")
    print("\n| definition | target | linear in A | in A^2 on the first interval |")
    print("|---|---|---|---|")
    for _, l in DEFINITIONS:
        by = {}
        for e in a["inverse_estimate"][l]:
            by.setdefault(e["target"], {})[e["first_interval"]] = e
        for target, es in by.items():
            cells = []
            for k in ("A", "A^2"):
                e = es[k]
                if e["amplitude_deg"] is None:
                    cells.append(f"no crossing above 0 deg ({100 * e['share_of_draws_with_a_crossing']:.0f} % of draws cross)")
                else:
                    cells.append(f"{e['amplitude_deg']:.1f} +- {e['sd_deg'] or 0:.1f} (between {e['bracket_deg'][0]:g} and "
                                 f"{e['bracket_deg'][1]:g} deg; {100 * e['share_of_draws_with_a_crossing']:.0f} % of draws cross)")
            print(f"| {l} | {100 * target:+.0f} % | " + " | ".join(cells) + " |")


def main():
    runs = sys.argv[1]
    points = load(runs)
    with open(os.path.join(HERE, "points.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "batches", "sampled_time_s", "balls", "wall_time_s", "build", "power_W", "power_stderr_W",
                    "swing_power_W", "definition", "E_W", "stderr", "stderr_from_pairs", "lag1_autocorrelation"])
        for p in points.values():
            for _, label in DEFINITIONS:
                d = p[label]
                w.writerow([p["name"], p["batches"], f"{p['sampled_time']:.4f}", p["balls"], f"{p['wall_time']:.0f}",
                            p["build"], f"{p['power']:.2f}", f"{p['power_stderr']:.2f}", f"{p['swing_power']:.2f}", label,
                            f"{d['mean']:.4f}", f"{d['stderr']:.4f}",
                            "" if d["stderr_pairs"] is None else f"{d['stderr_pairs']:.4f}", f"{d['lag1']:.3f}"])
    print("| run | batches | " + " | ".join(l for _, l in DEFINITIONS) +
          " | lag-1 (n / f / fo / d) | SE pairs / SE (n) | 2nd half / 1st half - 1 (n / fo) |")
    print("|---|---|" + "---|" * (len(DEFINITIONS) + 3))
    for p in points.values():
        cells = [f"{p[l]['mean']:.3f} +- {p[l]['stderr']:.3f}" for _, l in DEFINITIONS]
        lags = " / ".join(f"{p[l]['lag1']:+.2f}" for _, l in DEFINITIONS)
        sp = p["normal"]["stderr_pairs"]
        print(f"| {p['name']} | {p['batches']} | " + " | ".join(cells) + f" | {lags} | "
              + ("" if sp is None else f"{sp / p['normal']['stderr']:.2f}") + " | "
              + " / ".join(f"{100 * p[l]['drift']:+.1f} +- {100 * (p[l]['drift_stderr'] or 0):.1f} %" for l in ("normal", "full_once"))
              + " |")
    # Pooled autocorrelation: the mean lag-1 over the tumbling runs in fin-period batches (3 a
    # revolution, 3 fins), per definition, against the
    # -1/n an uncorrelated series of n batches gives on average, and the spread the mean has then.
    pooled = {}
    for _, l in DEFINITIONS:
        fp = [p for p in points.values() if not p["name"].startswith("rocking") and p["batches_per_revolution"] == 3]
        rs = [(p[l]["lag1"], p["batches"]) for p in fp]
        if rs:
            expected = mean([-1 / n for _, n in rs])
            spread = math.sqrt(sum(1 / n for _, n in rs)) / len(rs)  # sd of a lag-1 estimate ~ 1/sqrt(n)
            ratios = [p[l]["stderr_pairs"] / p[l]["stderr"] for p in fp if p[l]["stderr_pairs"]]
            pooled[l] = {"mean_lag1": mean([r for r, _ in rs]), "expected_if_uncorrelated": expected,
                         "sd_of_mean_if_uncorrelated": spread, "runs": len(rs),
                         "mean_stderr_ratio_pairs_over_all": mean(ratios) if ratios else None}
    print("\npooled lag-1 over the tumbling runs in fin-period batches:", json.dumps(pooled, indent=1))
    findings = []
    print("\n| comparison | paper | " + " | ".join(l for _, l in DEFINITIONS) + " |")
    print("|---|---|" + "---|" * len(DEFINITIONS))
    for what, a, b, paper in COMPARISONS:
        if a not in points or b not in points:
            continue
        row = {"comparison": what, "point": a, "reference": b, "paper": paper}
        cells = []
        for _, l in DEFINITIONS:
            d, e = ratio(points[a][l], points[b][l])
            row[l] = {"relative_difference": d, "stderr": e, "z": d / e if e > 0 else None}
            cells.append(f"{100 * d:+.1f} +- {100 * e:.1f} % ({d / e:+.1f} se)")
        findings.append(row)
        print(f"| {what} | {paper} | " + " | ".join(cells) + " |")
    findings += f3_friction(points, runs)
    # Where each definition's energy comes from: the share of each contact kind in E_W, from
    # summary.json's impact_energy_by_kind (the run's own definition): the *-fullonce runs give
    # full_once's split, their seed-1 twins (run.impact_speed normal) the normal one.
    print("\n| fins | definition | ball-ball | ball-wall | ball-fin | E_W of the run |")
    print("|---|---|---|---|---|---|")
    for fins in ("fin00", "fin05", "fin10"):
        for suffix, label in (("", "normal"), ("-fullonce", "full_once")):
            name = f"{fins}-0.8Nc-slice120-ec{suffix}"
            path = os.path.join(runs, name, "summary.json")
            if not os.path.exists(path):
                continue
            s = json.load(open(path))
            k = s["impact_energy_by_kind"]
            total = sum(k.values())
            print(f"| {fins} | {label} | {k['ball_ball'] / total:.3f} | {k['ball_wall'] / total:.3f} | "
                  f"{k['ball_fin'] / total:.3f} | {s['specific_impact_energy']:.2f} |")
    amplitudes = amplitude_sensitivity(points)
    if amplitudes:
        print_amplitude_sensitivity(amplitudes)
    json.dump({"pooled_lag1": pooled, "findings": findings, "f1_amplitude_sensitivity": amplitudes,
               "points": {k: {kk: vv for kk, vv in v.items()} for k, v in points.items()}},
              open(os.path.join(HERE, "findings.json"), "w"), indent=1)


if __name__ == "__main__":
    main()

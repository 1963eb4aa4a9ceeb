#!/usr/bin/env python3
"""Centrifuged fraction of a tumbling charge from a run's snapshots (issue 35, the 1.0 Nc plateau).

    results/paper-comparison/centrifuged.py RUN_DIR [RUN_DIR ...]

RUN_DIR holds summary.json and snapshots/snapshot_*.csv (pot frame) of a tumbling run. A ball
counts as carried by the shell when it is in the upper half of the pot (world y > 0) and moves at
least 0.8 times the speed of the pot's material at its radius (omega rho): a cascading charge
releases its balls at or below the shoulder, a centrifuging one carries them over the top. Also
given: the same for the top cap (world y > 0.7 R). Prints one line per snapshot and the mean.
"""
import glob
import json
import math
import os
import sys


def fractions(run):
    s = json.load(open(os.path.join(run, "summary.json")))
    sc = s["scene"]
    R = 0.5 * sc["mill"]["diameter"]
    omega = sc["mill"]["speed"]["rpm"] * 2 * math.pi / 60
    out = []
    for path in sorted(glob.glob(os.path.join(run, "snapshots", "snapshot_*.csv"))):
        t = None
        balls = []
        for line in open(path):
            if line.startswith("#"):
                t = float(line.split("time_s=")[1].split()[0])
            elif line[0].isdigit():
                _, x, y, z, v = line.split(",")
                balls.append((float(x), float(y), float(v)))
        phi = omega * t  # the pot has turned by omega t since spin-up (pot frame -> world)
        c, sn = math.cos(phi), math.sin(phi)
        upper = top = 0
        for x, y, v in balls:
            yw = sn * x + c * y
            rho = math.hypot(x, y)
            carried = v >= 0.8 * omega * rho
            upper += carried and yw > 0
            top += carried and yw > 0.7 * R
        out.append((t, upper / len(balls), top / len(balls)))
    return out


def main():
    for run in sys.argv[1:]:
        f = fractions(run)
        for t, u, tp in f:
            print(f"{os.path.basename(run.rstrip('/'))} t={t:.2f} s upper half {u:.3f} top cap {tp:.3f}")
        if f:
            print(f"{os.path.basename(run.rstrip('/'))} mean upper half {sum(u for _, u, _ in f) / len(f):.3f} "
                  f"top cap {sum(tp for _, _, tp in f) / len(f):.3f} over {len(f)} snapshots")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Pictures of a wave_flume run: OUT/gauges.png (eta(t) at each gauge against theory) and
OUT/wave_height.png (wave height along the flume against theory). Needs python3-matplotlib.

usage: plot_wave_flume.py OUT
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def records(path):
    series = defaultdict(lambda: ([], []))
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t, e = series[float(row["x"])]
            t.append(float(row["t"]))
            e.append(float(row["eta"]))
    return series


def main(out):
    measured = records(f"{out}/gauges.csv")
    theory = records(f"{out}/gauges_theory.csv")
    xs = sorted(measured)
    fig, axes = plt.subplots(len(xs), 1, figsize=(9, 1.8 * len(xs) + 0.6), sharex=True, squeeze=False)
    for ax, x in zip(axes[:, 0], xs):
        ax.plot(*theory.get(x, ([], [])), color="0.6", lw=1.0, label="theory")
        ax.plot(*measured[x], color="C0", lw=1.0, label="shoal")
        ax.set_ylabel(f"eta (m)\nx = {x:.2f} m")
    axes[0, 0].legend(loc="upper left", fontsize=8)
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(f"{out}/gauges.png", dpi=110)

    with open(f"{out}/waves.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(7, 3.2))
    x = [float(r["x"]) for r in rows]
    ax.plot(x, [float(r["theory_height"]) for r in rows], "s--", color="0.5", label="theory")
    ax.plot(x, [float(r["wave_height"]) for r in rows], "o-", color="C0", label="shoal, zero-crossing")
    if rows and "harmonic_height" in rows[0]:
        ax.plot(x, [float(r["harmonic_height"]) for r in rows], "^-", color="C1", label="shoal, first harmonic x 2")
    ax.set_xlabel("x (m from the paddle)")
    ax.set_ylabel("wave height (m)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{out}/wave_height.png", dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

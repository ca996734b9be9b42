#!/usr/bin/env python3
"""Pictures of the beach runs written by examples/open_beach and examples/seawall.

usage:
  plot_beach.py snapshots RUN_DIR
      RUN_DIR/snapshot_K.png for every particles_K.vtu listed in RUN_DIR/particles.pvd:
      particles coloured by phase like the paper's Figs. 2 and 4 (water blue, sand ochre,
      walls and piston grey).
  plot_beach.py profiles OUT.png DEPTH RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]
      The final sand profile of each run like the paper's Fig. 3: distance from the initial
      still-water shoreline against the bed's depth below still water (DEPTH: still-water depth
      at the wave-maker, m), with the initial profile of the first run dashed.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def snapshots(run):
    import meshio

    run = Path(run)
    series = ET.parse(run / "particles.pvd").getroot().iter("DataSet")
    for k, item in enumerate(series):
        mesh = meshio.read(run / item.get("file"))
        x, y = mesh.points[:, 0], mesh.points[:, 1]
        kind, phase = mesh.point_data["kind"].ravel(), mesh.point_data["phase"].ravel()
        colour = np.where(kind != 0, "0.55", np.where(phase == 0, "#3b7dd8", "#c8a046"))
        fig, ax = plt.subplots(figsize=(12, 2.6))
        ax.scatter(x, y, c=colour, s=1.2, marker="s", linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlabel("x from the wave-maker (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"t = {float(item.get('timestep')):.2f} s   (water blue, sand ochre, walls grey)")
        fig.tight_layout()
        fig.savefig(run / f"snapshot_{k}.png", dpi=130)
        plt.close(fig)


def read_profiles(run):
    rows = np.loadtxt(Path(run) / "profile.csv", delimiter=",", skiprows=1, ndmin=2)
    times = np.unique(rows[:, 0])
    first = rows[rows[:, 0] == times[0]]
    last = rows[rows[:, 0] == times[-1]]
    return times[-1], first[:, 1:], last[:, 1:]


def shoreline(profile, depth):
    above = np.nonzero(profile[:, 1] >= depth)[0]
    if len(above) == 0:
        return profile[-1, 0]
    k = above[0]
    if k == 0:
        return profile[0, 0]
    (x0, y0), (x1, y1) = profile[k - 1], profile[k]
    return x0 + (depth - y0) / (y1 - y0) * (x1 - x0)


def profiles(out, depth, runs):
    fig, ax = plt.subplots(figsize=(9, 4))
    for k, arg in enumerate(runs):
        run, label = arg.split("=", 1) if "=" in arg else (arg, Path(arg).name)
        t_end, first, last = read_profiles(run)
        x_shore = shoreline(first, depth)
        if k == 0:
            ax.plot(first[:, 0] - x_shore, depth - first[:, 1], "k--", lw=1, label="initial")
        ax.plot(last[:, 0] - x_shore, depth - last[:, 1], lw=1.3, label=f"{label}, t = {t_end:.1f} s")
    ax.axhline(0, color="0.6", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("distance from the initial shoreline (m)")
    ax.set_ylabel("depth below still water (m)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=130)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "snapshots":
        snapshots(sys.argv[2])
    elif len(sys.argv) >= 5 and sys.argv[1] == "profiles":
        profiles(sys.argv[2], float(sys.argv[3]), sys.argv[4:])
    else:
        sys.exit(__doc__)

#!/usr/bin/env python3
"""Plots dam-break surge fronts against Martin & Moyce (1952).

usage: plot_dam_break.py OUT.png COLUMN_WIDTH DATA_DIR RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Each RUN_DIR holds a front.csv (t,front_x,column_height) written by examples/dam_break. Fronts
are drawn in Martin & Moyce's variables T = t sqrt(2 g / a), Z = x_front / a, with their Table 2
(and Koshizuka & Oka 1996's experiment) from DATA_DIR (../shared/data/validation). Two panels:
Z(T), and the relative error of Z against Martin & Moyce at their tabulated times.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def table(path):
    rows = [l.strip().split(",") for l in open(path) if l[:1].isdigit()]
    return np.array(rows, dtype=float)


out, a, data_dir = Path(sys.argv[1]), float(sys.argv[2]), Path(sys.argv[3])
runs = [arg.split("=", 1) if "=" in arg else (arg, Path(arg).name) for arg in sys.argv[4:]]
g = 9.81
mm = table(data_dir / "dambreak_martin_moyce_1952_front.csv")
fig, (ax, ax_err) = plt.subplots(1, 2, figsize=(11, 4.2))
ax.plot(mm[:, 0], mm[:, 1], "ko", label="Martin & Moyce 1952 (Table 2)")
ko = data_dir / "dambreak_koshizuka_oka_1996_front_exp.csv"
if ko.exists():
    k = table(ko)
    ax.plot(k[:, 0], k[:, 1], "ks", mfc="none", label="Koshizuka & Oka 1996 (exp.)")
for run_dir, label in runs:
    d = np.loadtxt(Path(run_dir) / "front.csv", delimiter=",", skiprows=1, ndmin=2)
    T, Z = d[:, 0] * np.sqrt(2 * g / a), d[:, 1] / a
    ax.plot(T, Z, "-", label=label)
    inside = mm[:, 0] <= T[-1]
    err = (np.interp(mm[inside, 0], T, Z) - mm[inside, 1]) / mm[inside, 1] * 100
    ax_err.plot(mm[inside, 0], err, "o-", label=label)
ax.set_xlabel(r"$T = t\sqrt{2g/a}$")
ax.set_ylabel(r"$Z = x_{front}/a$")
ax.set_xlim(0, 3.5)
ax.grid(alpha=0.3)
ax.legend()
ax_err.axhspan(-5, 5, color="0.9", label="5 % band")
ax_err.set_xlabel(r"$T$")
ax_err.set_ylabel("front error against Martin & Moyce, %")
ax_err.grid(alpha=0.3)
ax_err.legend()
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"wrote {out}")

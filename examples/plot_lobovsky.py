#!/usr/bin/env python3
"""Wall pressure of a dam break against Lobovsky et al. (2014), H = 300 mm.

usage: plot_lobovsky.py OUT_PREFIX H DATA_DIR RUN_DIR[=LABEL] [...]

RUN_DIR holds wall_pressure.csv (t,y,p) from examples/dam_break run with
--column-width 2H --column-height H --tank-length 1.61 --probe-heights 0.003,0.03,0.08
(sensors 1, 3 and 4 of the experiment). Writes OUT_PREFIX_pressure.png (P* = p/(rho g H)
against T* = t sqrt(g/H), simulation and experiment per sensor) and OUT_PREFIX_error.png
(simulated minus measured P* at the measured times), and prints the RMS and peak errors.
There is no pass/fail threshold: impact pressures are noisy in experiment and in SPH.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

prefix, H, data_dir = sys.argv[1], float(sys.argv[2]), Path(sys.argv[3])
runs = [arg.split("=", 1) if "=" in arg else (arg, Path(arg).name) for arg in sys.argv[4:]]
g, rho = 9.81, 1000.0
sensors = {1: 0.003, 3: 0.03, 4: 0.08}


def table(path):
    return np.array([l.strip().split(",") for l in open(path) if l[:1].isdigit()], dtype=float)


fig, axes = plt.subplots(len(sensors), 1, figsize=(8, 9), sharex=True)
fig_e, axes_e = plt.subplots(len(sensors), 1, figsize=(8, 9), sharex=True)
for (sensor, height), ax, ax_e in zip(sensors.items(), axes, axes_e):
    exp = table(data_dir / f"dambreak_lobovsky_2014_H300_pressure_sensor{sensor}.csv")
    ax.plot(exp[:, 0], exp[:, 1], "k.", ms=4, label=f"Lobovsky et al. 2014, sensor {sensor} (y = {height * 1000:g} mm)")
    for run_dir, label in runs:
        d = np.loadtxt(Path(run_dir) / "wall_pressure.csv", delimiter=",", skiprows=1)
        d = d[np.abs(d[:, 1] - height) < 1e-9]
        T, P = d[:, 0] * np.sqrt(g / H), d[:, 2] / (rho * g * H)
        ax.plot(T, P, "-", lw=1, label=label)
        inside = (exp[:, 0] >= T[0]) & (exp[:, 0] <= T[-1])
        err = np.interp(exp[inside, 0], T, P) - exp[inside, 1]
        ax_e.plot(exp[inside, 0], err, ".-", lw=0.8, label=label)
        print(f"sensor {sensor}, {label}: RMS error {np.sqrt(np.mean(err ** 2)):.3f} rho g H, "
              f"peak P* simulated {P.max():.2f} vs measured {exp[:, 1].max():.2f}")
    ax.set_ylabel(r"$P^* = p/(\rho g H)$")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax_e.set_ylabel(r"$P^*_{sim} - P^*_{exp}$")
    ax_e.grid(alpha=0.3)
    ax_e.legend(fontsize=8, title=f"sensor {sensor}")
axes[-1].set_xlabel(r"$T^* = t\sqrt{g/H}$")
axes_e[-1].set_xlabel(r"$T^* = t\sqrt{g/H}$")
fig.tight_layout()
fig_e.tight_layout()
fig.savefig(f"{prefix}_pressure.png", dpi=110)
fig_e.savefig(f"{prefix}_error.png", dpi=110)
print(f"wrote {prefix}_pressure.png and {prefix}_error.png")

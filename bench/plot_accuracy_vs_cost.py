#!/usr/bin/env python3
"""Draws the speed-versus-accuracy study written by bench/accuracy_vs_cost.

usage: plot_accuracy_vs_cost.py RESULTS.csv OUT.png OUT.md

OUT.png: one panel per problem, error against wall time (both logarithmic), one marker per
configuration (shape: solver; filled: double, open: float), the Pareto front (the finished runs
that no other finished run beats on both time and error) drawn as a line; runs that did not
finish are counted in the panel's title.
OUT.md: per problem, the recommended configurations (fastest run, fastest within 5 % and 2 %
error, most accurate within 2x the fastest run's time, most accurate), the Pareto front, and
the runs that did not finish with their reason.
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ERROR_NAME = {
    "dam_break": "max relative front error vs Martin & Moyce (T <= 3)",
    "poiseuille": "relative L2 error of u vs the series (t = 0.2 s)",
}
MARKERS = {"wcsph": "o", "isph": "s", "isph-paper": "^"}


def label(r):
    parts = [r["solver"], r["kernel"], f"h/dx {r['h_over_dx']}", f"res {r['resolution']}"]
    if r["solver"] != "wcsph":
        parts.append("explicit pressure" if r["pressure"] == "explicit" else f"tol {r['ppe_tolerance']}")
    parts.append("dt " + r["dt"])
    parts.append(r["scalar"])
    return ", ".join(parts)


def pareto(rows):
    front, best = [], float("inf")
    for r in sorted(rows, key=lambda r: (r["wall_s"], r["error"])):
        if r["error"] < best:
            front.append(r)
            best = r["error"]
    return front


def pick(rows, key, condition=lambda r: True):
    chosen = [r for r in rows if condition(r)]
    return min(chosen, key=key) if chosen else None


def main():
    csv_path, png_path, md_path = map(Path, sys.argv[1:4])
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["finished"] = r["finished"] == "1"
        r["error"] = float(r["error"])
        r["wall_s"] = float(r["wall_s"])
    problems = [p for p in ERROR_NAME if any(r["problem"] == p for r in rows)]
    if not problems:
        sys.exit("plot_accuracy_vs_cost: no rows in " + str(csv_path))

    fig, axes = plt.subplots(1, len(problems), figsize=(6.5 * len(problems), 5), squeeze=False)
    md = ["# Speed against accuracy", "",
          f"Measured by `bench/accuracy_vs_cost` ({csv_path.name}); wall time of the run alone, "
          f"{rows[0]['threads']} OpenMP threads. Errors are fractions (0.05 = 5 %).", ""]
    for ax, problem in zip(axes[0], problems):
        all_rows = [r for r in rows if r["problem"] == problem]
        ok = [r for r in all_rows if r["finished"] and r["error"] == r["error"] and r["error"] != float("inf")]
        failed = [r for r in all_rows if r not in ok]
        for solver, marker in MARKERS.items():
            for scalar in ("double", "float"):
                sel = [r for r in ok if r["solver"] == solver and r["scalar"] == scalar]
                if sel:
                    ax.scatter([r["wall_s"] for r in sel], [r["error"] for r in sel], marker=marker,
                               facecolors="none" if scalar == "float" else None,
                               edgecolors="C%d" % list(MARKERS).index(solver),
                               color="C%d" % list(MARKERS).index(solver), label=f"{solver} ({scalar})")
        front = pareto(ok)
        if front:
            ax.plot([r["wall_s"] for r in front], [r["error"] for r in front], "k--", lw=1, label="Pareto front")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.legend(fontsize=8)
        else:
            ax.text(0.5, 0.5, "no run finished", ha="center", transform=ax.transAxes)
        ax.set_xlabel("wall time, s")
        ax.set_ylabel(ERROR_NAME[problem])
        ax.set_title(f"{problem}: {len(ok)} finished, {len(failed)} did not")
        ax.grid(True, which="both", alpha=0.3)

        md += [f"## {problem}", "", f"Error: {ERROR_NAME[problem]}. {len(ok)} runs finished, {len(failed)} did not.", ""]
        fastest = pick(ok, key=lambda r: r["wall_s"])
        picks = [
            ("fastest run", fastest),
            ("fastest within 5 % error", pick(ok, lambda r: r["wall_s"], lambda r: r["error"] <= 0.05)),
            ("fastest within 2 % error", pick(ok, lambda r: r["wall_s"], lambda r: r["error"] <= 0.02)),
            ("most accurate within 2x the fastest run's time",
             pick(ok, lambda r: r["error"], lambda r: fastest and r["wall_s"] <= 2 * fastest["wall_s"])),
            ("most accurate within 10x the fastest run's time",
             pick(ok, lambda r: r["error"], lambda r: fastest and r["wall_s"] <= 10 * fastest["wall_s"])),
            ("most accurate", pick(ok, key=lambda r: r["error"])),
        ]
        md += ["| recommendation | configuration | error | wall s |", "|---|---|---|---|"]
        for name, r in picks:
            md.append(f"| {name} | {label(r)} | {r['error']:.3g} | {r['wall_s']:.3g} |" if r else f"| {name} | none | | |")
        md += ["", "Pareto front (no other finished run is both faster and more accurate):", "",
               "| configuration | error | wall s | steps | particles |", "|---|---|---|---|---|"]
        md += [f"| {label(r)} | {r['error']:.3g} | {r['wall_s']:.3g} | {r['steps']} | {r['particles']} |" for r in front]
        if failed:
            md += ["", "Did not finish:", "", "| configuration | reason |", "|---|---|"]
            md += [f"| {label(r)} | {r['failure'][:160] or 'no front history'} |" for r in failed]
        md.append("")
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    md_path.write_text("\n".join(md))


if __name__ == "__main__":
    main()

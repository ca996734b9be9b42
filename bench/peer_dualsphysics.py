#!/usr/bin/python3
"""Peer benchmark: shoal against DualSPHysics (CPU) and, where installed, PySPH on the 2D dam break,
each code with its defaults and like for like, the codes alternated in one run.

usage: peer_dualsphysics.py DAM_BREAK_DRIVER OUT_DIR --dualsphysics BIN --case CASE
                            [--t-end 1] [--rounds 1] [--validation-data DIR] [--no-pysph]

The case is Martin & Moyce's 1 m x 2 m water column in a 4 m x 3 m tank at dx = 0.01 m.
DualSPHysics reads it from CASE.xml and CASE.bi4, which its GenCase writes from its own example
examples/main/01_DamBreak/CaseDambreakVal2D_Def.xml (exactly this geometry and spacing):
`GenCase CaseDambreakVal2D_Def CASE_DIR/CaseDambreakVal2D -save:all`, then pass
--case CASE_DIR/CaseDambreakVal2D. Nothing of DualSPHysics is part of shoal: give the paths to
your own build (its CPU binary, e.g. bin/linux/DualSPHysics5.4CPU_linux64) and case.

Rows, each run once per round and the codes alternated so that a drifting machine hits them alike:
  DualSPHysics: Verlet (the case's scheme, its default) on 2 threads and on 1, symplectic on 2;
  shoal dam_break: its defaults (WCSPH, symplectic) on 2 threads, Verlet on 2 and 1, ISPH on 2;
  PySPH (python3-pysph, when importable): WCSPH and SISPH for a fixed number of steps (its
  adaptive step crashes Debian's build), particle-steps per second only.
Each row gives the wall time per simulated second (DualSPHysics: its "Simulation Runtime", set-up
excluded; shoal: the summary line's wall_s, which excludes the scene's set-up as well), the steps,
particle-steps per second and, where the code writes the surge front, its largest relative error
against Martin & Moyce (T <= 3; the raw error and after the conventional start-up shift).
DualSPHysics's front is its swl gauge "Swl_z003" (the fluid's end along z = 0.03 m, as in its
example) when the case defines it.

Writes OUT_DIR/peer_dualsphysics.csv (code,scheme,threads,particles,steps,sim_time,wall_s,
wall_s_per_sim_s,particle_steps_per_s,front_error,front_error_shifted) and prints the table in
Markdown with the ratios: time to solution against DualSPHysics's default, particle-steps per
second like for like, and each code's speed-up from 1 to 2 threads.
"""
import argparse
import csv
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
COLUMN_WIDTH = 1.0  # a, m
G = 9.81


def read_martin_moyce(folder):
    """(T, Z) rows of Martin & Moyce's Table 2 (T = t sqrt(2g/a), Z = front / a)."""
    rows = []
    for line in (Path(folder) / "dambreak_martin_moyce_1952_front.csv").read_text().splitlines():
        if line[:1].isdigit():
            T, Z = line.split(",")[:2]
            rows.append((float(T), float(Z)))
    return rows


def max_front_error(history, experiment, t_max=3.0):
    """max |Z_sim(T) - Z_exp| / Z_exp over the experiment's 0 < T <= t_max that history spans."""
    worst, any_point = 0.0, False
    for T, Z in experiment:
        if not 0 < T <= t_max:
            continue
        for (T0, Z0), (T1, Z1) in zip(history, history[1:]):
            if T0 < T <= T1:
                z = Z0 + (Z1 - Z0) * (T - T0) / (T1 - T0)
                worst, any_point = max(worst, abs(z - Z) / Z), True
                break
    return worst if any_point else math.inf


def shifted_front_error(history, experiment, max_shift=1.0):
    """The error after the start-up time shift that minimises it (shoal/scenes/dam_break.hpp)."""
    best = math.inf
    for k in range(-round(max_shift / 0.002), round(max_shift / 0.002) + 1):
        shift = 0.002 * k
        delayed = ([(0.0, history[0][1])] if shift > 0 else []) + [(T + shift, Z) for T, Z in history if T + shift >= 0]
        best = min(best, max_front_error(delayed, experiment))
    return best


def front_history(times_and_fronts):
    scale = math.sqrt(2 * G / COLUMN_WIDTH)
    return [(t * scale, x / COLUMN_WIDTH) for t, x in times_and_fronts]


def run_dualsphysics(binary, case, scheme, threads, t_end, out):
    work = out / f"dsph_{scheme}_{threads}"
    cmd = [binary, str(case), str(work), "-svres", f"-ompthreads:{threads}", f"-tmax:{t_end}"]
    if scheme == "symplectic":
        cmd.append("-symplectic")
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"DualSPHysics {scheme} exited {done.returncode}: {done.stdout[-400:]}")
    log = (work / "Run.out").read_text(errors="replace")

    def number(label):
        found = re.findall(re.escape(label) + r"\.*: ([0-9.,eE+-]+)", log)
        if not found:
            raise RuntimeError(f"DualSPHysics: no '{label}' in {work / 'Run.out'}")
        return float(found[-1].replace(",", ""))

    wall = number("Simulation Runtime")
    steps = int(number("Steps of simulation"))
    particles = int(number("Particles of simulation (initial)"))
    front = []
    gauge = work / "GaugesSWL_Swl_z003.csv"
    if gauge.exists():
        for line in gauge.read_text().splitlines()[1:]:
            cells = line.split(";")
            front.append((float(cells[0]), float(cells[1])))
    return {"code": "DualSPHysics", "scheme": scheme, "threads": threads, "particles": particles, "steps": steps,
            "sim_time": t_end, "wall_s": wall, "front": front}


def run_shoal(driver, solver, scheme, threads, t_end, out):
    work = out / f"shoal_{solver}_{scheme or 'default'}_{threads}"
    cmd = [driver, "--solver", solver, "--dx", "0.01", "--t-end", str(t_end), "--out", str(work), "--vtu-every", "100",
           "--threads", str(threads)]
    if scheme:
        cmd += ["--wcsph-scheme", scheme]
    done = subprocess.run(cmd, env=dict(os.environ, OMP_NUM_THREADS=str(threads)), capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"shoal {solver} exited {done.returncode}: {done.stderr[-400:]}")
    line = [l for l in done.stderr.splitlines() if l.startswith("summary: ")][-1]
    fields = dict(item.split("=", 1) for item in line[len("summary: "):].split())
    front = []
    with open(work / "front.csv") as f:
        for row in csv.DictReader(f):
            front.append((float(row["t"]), float(row["front_x"])))
    label = solver if solver == "isph" else (scheme or "symplectic (its default)")
    return {"code": "shoal", "scheme": label, "threads": threads, "particles": int(fields["particles"]),
            "steps": int(fields["steps"]), "sim_time": float(fields["sim_time"]), "wall_s": float(fields["wall_s"]), "front": front}


def run_pysph_rows(threads, out):
    sys.path.insert(0, str(HERE))
    import peer_pysph
    if not peer_pysph.pysph_available():
        print("peer_dualsphysics: PySPH is not installed (Debian package python3-pysph): its rows are left out")
        return []
    rows = []
    for scheme, steps in (("wcsph", 200), ("sisph", 20)):
        try:
            r = peer_pysph.run_pysph(scheme, 0.01, steps, threads, out)
        except (subprocess.CalledProcessError, RuntimeError, OSError) as e:
            print(f"peer_dualsphysics: PySPH {scheme} failed: {e}")
            continue
        rows.append({"code": "PySPH", "scheme": scheme, "threads": threads, "particles": r["particles"], "steps": r["steps"],
                     "sim_time": math.nan, "wall_s": r["wall_s"], "front": []})
    return rows


def finish(row, experiment):
    row["particle_steps_per_s"] = row["particles"] * row["steps"] / row["wall_s"]
    row["wall_s_per_sim_s"] = row["wall_s"] / row["sim_time"]  # NaN where the code ran a fixed step count (PySPH)
    history = front_history(row.pop("front"))
    row["front_error"] = max_front_error(history, experiment) if len(history) > 1 else math.nan
    row["front_error_shifted"] = shifted_front_error(history, experiment) if len(history) > 1 else math.nan
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("driver", help="shoal's dam_break driver (build/examples/dam_break)")
    parser.add_argument("out", type=Path)
    parser.add_argument("--dualsphysics", required=True, help="DualSPHysics CPU binary")
    parser.add_argument("--case", required=True, help="the case's path without extension (CASE.xml, CASE.bi4)")
    parser.add_argument("--t-end", type=float, default=1.0, help="simulated time, s (default 1)")
    parser.add_argument("--rounds", type=int, default=1, help="times each row is run (the table gives the fastest)")
    parser.add_argument("--validation-data", default=str(HERE.parent.parent / "shared" / "data" / "validation"))
    parser.add_argument("--no-pysph", action="store_true")
    args = parser.parse_args()
    for path, what in ((args.driver, "the dam_break driver"), (args.dualsphysics, "the DualSPHysics binary")):
        if not os.access(path, os.X_OK):
            parser.error(f"{what} '{path}' is not an executable file")
    if not Path(args.case + ".xml").exists() or not Path(args.case + ".bi4").exists():
        parser.error(f"--case '{args.case}': expected {args.case}.xml and {args.case}.bi4 (GenCase's output)")
    if not args.t_end > 0 or args.rounds < 1:
        parser.error("--t-end must be > 0 s and --rounds >= 1")
    experiment = read_martin_moyce(args.validation_data)
    args.out.mkdir(parents=True, exist_ok=True)
    runs = [
        lambda: run_dualsphysics(args.dualsphysics, args.case, "verlet", 2, args.t_end, args.out),
        lambda: run_shoal(args.driver, "wcsph", None, 2, args.t_end, args.out),
        lambda: run_dualsphysics(args.dualsphysics, args.case, "verlet", 1, args.t_end, args.out),
        lambda: run_shoal(args.driver, "wcsph", "verlet", 2, args.t_end, args.out),
        lambda: run_dualsphysics(args.dualsphysics, args.case, "symplectic", 2, args.t_end, args.out),
        lambda: run_shoal(args.driver, "wcsph", "verlet", 1, args.t_end, args.out),
        lambda: run_shoal(args.driver, "isph", None, 2, args.t_end, args.out),
    ]
    start = time.time()
    best = {}
    for _ in range(args.rounds):
        for run in runs:
            row = finish(run(), experiment)
            key = (row["code"], row["scheme"], row["threads"])
            if key not in best or row["wall_s"] < best[key]["wall_s"]:
                best[key] = row
    rows = list(best.values())
    if not args.no_pysph:
        rows += [finish(r, experiment) for r in run_pysph_rows(2, args.out)]
    fields = ["code", "scheme", "threads", "particles", "steps", "sim_time", "wall_s", "wall_s_per_sim_s", "particle_steps_per_s",
              "front_error", "front_error_shifted"]
    with open(args.out / "peer_dualsphysics.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)

    def pct(e):
        return "" if math.isnan(e) else f"{100 * e:+.1f} %" if e != math.inf else "none"

    print(f"dam break 1 m x 2 m, dx = 0.01 m, {args.t_end:g} s simulated, {args.rounds} round(s), "
          f"{time.strftime('%Y-%m-%d %H:%M', time.gmtime(start))} UTC, {os.uname().nodename}, {os.cpu_count()} CPUs; "
          f"total {time.time() - start:.0f} s")
    print()
    print("| code, scheme | threads | particles | steps | wall s per simulated s | particle-steps/s | front error (raw / shifted) |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        per = "" if math.isnan(r["wall_s_per_sim_s"]) else f"{r['wall_s_per_sim_s']:.1f}"
        front = "" if math.isnan(r["front_error"]) else f"{pct(r['front_error'])} / {pct(r['front_error_shifted'])}"
        print(f"| {r['code']}, {r['scheme']} | {r['threads']} | {r['particles']} | {r['steps']} | {per} | "
              f"{r['particle_steps_per_s']:.3g} | {front} |")
    print()
    get = {(r["code"], r["scheme"], r["threads"]): r for r in rows}
    default = get.get(("DualSPHysics", "verlet", 2))
    for key, label in ((("shoal", "symplectic (its default)", 2), "shoal's defaults (WCSPH)"), (("shoal", "isph", 2), "shoal ISPH")):
        if default and key in get:
            print(f"- time to solution, {label} against DualSPHysics's default (Verlet), 2 threads: "
                  f"{default['wall_s_per_sim_s'] / get[key]['wall_s_per_sim_s']:.2f}x sooner")
    for ours, theirs in (((("shoal", "verlet", 2)), ("DualSPHysics", "verlet", 2)), (("shoal", "verlet", 1), ("DualSPHysics", "verlet", 1)),
                         (("shoal", "symplectic (its default)", 2), ("DualSPHysics", "symplectic", 2))):
        if ours in get and theirs in get:
            print(f"- particle-steps/s, shoal {ours[1]} / DualSPHysics {theirs[1]}, {ours[2]} thread(s): "
                  f"{get[ours]['particle_steps_per_s'] / get[theirs]['particle_steps_per_s']:.2f}")
    for code in ("shoal", "DualSPHysics"):
        one, two = get.get((code, "verlet", 1)), get.get((code, "verlet", 2))
        if one and two:
            print(f"- {code} Verlet, 1 -> 2 threads: {two['particle_steps_per_s'] / one['particle_steps_per_s']:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Peer benchmark: shoal against PySPH (Debian's python3-pysph) on the 2D dam break, timed in one
run so that the ratios hold on a noisy machine.

usage: peer_pysph.py DAM_BREAK_DRIVER OUT_DIR [--dx 0.01] [--threads 1] [--pysph-steps 200] [--pysph-isph-steps 20]

Both codes collapse a 1 m x 2 m water column at the same spacing dx (PySPH's dam_break_2d
example: a 4 m x 4 m container, WendlandQuintic kernel, h = 1.3 dx; shoal's dam_break driver: a
4 m x 3 m tank, the cubic spline for both solvers, the driver's default). Each PySPH scheme runs once for
a single step (Cython compiles its kernels on first use; not timed), then for --pysph-steps steps (WCSPH) or --pysph-isph-steps (ISPH);
its "Run took" time and the particle count of its last output give particle-steps per second.
shoal runs its driver for a short simulated time and reports the same from its summary line.
Writes OUT_DIR/peer_pysph.csv (code,scheme,particles,steps,wall_s,particle_steps_per_s) and
prints a table with the ratios. Exits 0 with a note when PySPH is not installed (the peer run is
optional in CI).
"""
import argparse
import csv
import glob
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

PYSPH_SCHEMES = ["wcsph", "sisph", "iisph"]  # sisph (Muta et al. 2020) and iisph (Ihmsen et al. 2014): PySPH's ISPH variants


def pysph_available():
    try:
        import pysph  # noqa: F401
    except ImportError:
        return False
    return True


def run_pysph(scheme, dx, steps, threads, out):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    work = out / f"pysph_{scheme}"
    # --no-adaptive-timestep: with adaptive steps Debian's PySPH 1.0b1 dies with a segmentation
    # fault within 30-60 steps of this example (measured 2026-12-13); each scheme then keeps the
    # example's own fixed dt (WCSPH 0.125 h / c0).
    base = [sys.executable, "-m", "pysph.examples.dam_break_2d", "--scheme", scheme, "--dx", str(dx),
            "--tf", "10", "--pfreq", "100000000", "-d", str(work), "--no-adaptive-timestep"]
    if threads > 1:
        base.append("--openmp")
    # First use compiles the scheme's kernels (Cython): one untimed step.
    subprocess.run(base + ["--max-steps", "1"], env=env, check=True, capture_output=True, text=True)
    shutil.rmtree(work, ignore_errors=True)
    subprocess.run(base + ["--max-steps", str(steps)], env=env, check=True, capture_output=True, text=True)
    log = (work / "dam_break_2d.log").read_text()
    took = re.findall(r"Run took: ([0-9.eE+-]+) secs", log)
    if not took:
        raise RuntimeError(f"PySPH {scheme}: no 'Run took' line in its log")
    from pysph.solver.utils import load
    files = sorted((f for f in glob.glob(str(work / "dam_break_2d_*")) if f.endswith((".npz", ".hdf5"))),
                   key=lambda f: int(re.findall(r"_(\d+)\.", f)[-1]))
    data = load(files[-1])
    particles = sum(a.get_number_of_particles() for a in data["arrays"].values())
    iterations = int(data["solver_data"]["count"])
    wall = float(took[-1])
    return {"code": "pysph", "scheme": scheme, "particles": particles, "steps": iterations, "wall_s": wall,
            "particle_steps_per_s": particles * iterations / wall}


def run_shoal(driver, solver, dx, t_end, threads, out):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    cmd = [driver, "--solver", solver, "--dx", str(dx), "--t-end", str(t_end), "--out", str(out / f"shoal_{solver}"),
           "--vtu-every", "100", "--threads", str(threads)]
    done = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"shoal {solver} exited {done.returncode}: {done.stderr[-500:]}")
    line = [l for l in done.stderr.splitlines() if l.startswith("summary: ")][-1]
    fields = dict(item.split("=", 1) for item in line[len("summary: "):].split())
    return {"code": "shoal", "scheme": solver, "particles": int(fields["particles"]), "steps": int(fields["steps"]),
            "wall_s": float(fields["wall_s"]), "particle_steps_per_s": float(fields["particle_steps_per_s"])}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("driver")
    parser.add_argument("out", type=Path)
    parser.add_argument("--dx", type=float, default=0.01)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--pysph-steps", type=int, default=200, help="steps of PySPH's WCSPH")
    parser.add_argument("--pysph-isph-steps", type=int, default=20, help="steps of PySPH's ISPH schemes (about 3 s each)")
    parser.add_argument("--shoal-wcsph-t-end", type=float, default=0.02)
    parser.add_argument("--shoal-isph-t-end", type=float, default=0.1)
    args = parser.parse_args()
    if not pysph_available():
        print("peer_pysph: PySPH is not installed (Debian package python3-pysph): peer run skipped")
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    start = time.time()
    rows = [run_shoal(args.driver, "wcsph", args.dx, args.shoal_wcsph_t_end, args.threads, args.out),
            run_shoal(args.driver, "isph", args.dx, args.shoal_isph_t_end, args.threads, args.out)]
    for scheme in PYSPH_SCHEMES:
        try:
            rows.append(run_pysph(scheme, args.dx, args.pysph_steps if scheme == "wcsph" else args.pysph_isph_steps, args.threads, args.out))
        except (subprocess.CalledProcessError, RuntimeError, OSError) as e:  # a peer that fails is reported, not fatal
            tail = getattr(e, "stderr", "") or ""
            print(f"peer_pysph: PySPH {scheme} failed: {e}; {tail.strip().splitlines()[-1] if tail.strip() else ''}")
    with open(args.out / "peer_pysph.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"dam break, dx = {args.dx} m, {args.threads} thread(s); total {time.time() - start:.0f} s")
    print(f"{'code':6} {'scheme':6} {'particles':>9} {'steps':>6} {'wall_s':>8} {'p-steps/s':>10}")
    for r in rows:
        print(f"{r['code']:6} {r['scheme']:6} {r['particles']:9d} {r['steps']:6d} {r['wall_s']:8.2f} {r['particle_steps_per_s']:10.3g}")
    rate = {(r["code"], r["scheme"]): r["particle_steps_per_s"] for r in rows}
    for ours, theirs in (("wcsph", "wcsph"), ("isph", "sisph"), ("isph", "iisph")):
        if ("pysph", theirs) in rate:
            print(f"shoal {ours.upper()} / PySPH {theirs.upper()}: {rate['shoal', ours] / rate['pysph', theirs]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

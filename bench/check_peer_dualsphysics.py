#!/usr/bin/python3
"""Checks bench/peer_dualsphysics.py without DualSPHysics: bad paths are refused naming the option;
the front error matches the library's definition on a made-up history; and a run against a
stand-in for the DualSPHysics binary (a script that writes its Run.out and swl gauge the way
DualSPHysics 5.4 does) with shoal's real dam_break driver, 2 ms simulated, writes the CSV header
and the table with the ratios.

usage: check_peer_dualsphysics.py DAM_BREAK_DRIVER WORK_DIR
"""
import csv
import math
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import peer_dualsphysics as peer  # noqa: E402

driver, work = sys.argv[1], Path(sys.argv[2])
work.mkdir(parents=True, exist_ok=True)
failures = []


def report(ok, what, detail=""):
    print(("PASS " if ok else "FAIL ") + what + ("" if ok else f": {detail}"))
    if not ok:
        failures.append(what)


script = [sys.executable, str(HERE / "peer_dualsphysics.py")]

# Bad paths: exit 2 before any run, the message naming the option.
r = subprocess.run(script + [driver, str(work / "bad"), "--dualsphysics", "/nonexistent/DualSPHysics", "--case", "x"],
                   capture_output=True, text=True)
report(r.returncode == 2 and "DualSPHysics binary" in r.stderr, "a missing DualSPHysics binary is refused", r.stderr[-300:])
r = subprocess.run(script + [driver, str(work / "bad"), "--dualsphysics", sys.executable, "--case", str(work / "nocase")],
                   capture_output=True, text=True)
report(r.returncode == 2 and "--case" in r.stderr, "a missing case is refused naming --case", r.stderr[-300:])

# The front error: a history that is the experiment itself has none; one 10 % ahead everywhere
# has 10 %; delayed by T = 0.2 it is found again by the shift (its shifted error is the interpolation's).
experiment = [(0.5, 1.2), (1.0, 1.5), (2.0, 2.5), (3.0, 3.5)]
history = [(0.1 * k, 1 + 0.1 * k * (1 + 0.1 * k) / 2) for k in range(0, 40)]
report(peer.max_front_error(experiment, experiment) == 0.0, "the experiment against itself has no front error")
ahead = [(T, 1.1 * Z) for T, Z in experiment]
report(abs(peer.max_front_error(ahead, experiment) - 0.1) < 1e-12, "a front 10 % ahead has a 10 % error")
fine = [(0.01 * k, 1 + 0.01 * k) for k in range(0, 400)]  # Z = 1 + T
line = [(T, 1 + T) for T, _ in experiment]
early = [(T - 0.2, Z) for T, Z in fine if T >= 0.2]
err = peer.shifted_front_error(early, line)
report(err < 1e-9, f"the start-up shift recovers a front 0.2 early (shifted error {err:.2e})")
report(peer.max_front_error(history, [(5.0, 1.0)]) == math.inf, "no experimental point in the history's span: no error")

# A stand-in for DualSPHysics: writes Run.out and the swl gauge as DualSPHysics 5.4 does.
fake = work / "fake_dualsphysics"
fake.write_text("""#!/usr/bin/python3
import sys
from pathlib import Path
out = Path(sys.argv[2]); out.mkdir(parents=True, exist_ok=True)
threads = [a for a in sys.argv if a.startswith("-ompthreads:")][0].split(":")[1]
steps = 100 if "-symplectic" in sys.argv else 200
runtime = 2.0 / int(threads)
(out / "Run.out").write_text(
    "Particles of simulation (initial): 21,001\\n"
    f"Simulation Runtime...............: {runtime} sec.\\n"
    f"Steps of simulation..............: {steps:,}\\n")
rows = ["time [s];swlx [m];swly [m];swlz [m]"] + [f"{0.005 * k:.6f};{1 + 0.004 * k:.5f};0;0.03" for k in range(0, 3)]
(out / "GaugesSWL_Swl_z003.csv").write_text("\\n".join(rows) + "\\n")
""")
fake.chmod(0o755)
case = work / "Case"
for ext in (".xml", ".bi4"):
    Path(str(case) + ext).write_text("stand-in\n")
out = work / "run"
r = subprocess.run(script + [driver, str(out), "--dualsphysics", str(fake), "--case", str(case), "--t-end", "0.002", "--no-pysph"],
                   capture_output=True, text=True)
report(r.returncode == 0, "the benchmark runs against the stand-in", (r.stdout + r.stderr)[-600:])
if r.returncode == 0:
    with open(out / "peer_dualsphysics.csv") as f:
        rows = list(csv.DictReader(f))
    report(list(rows[0]) == ["code", "scheme", "threads", "particles", "steps", "sim_time", "wall_s", "wall_s_per_sim_s",
                             "particle_steps_per_s", "front_error", "front_error_shifted"], "peer_dualsphysics.csv has its header")
    report(len(rows) == 7, f"seven rows (three DualSPHysics, four shoal): {len(rows)}")
    dsph = [row for row in rows if row["code"] == "DualSPHysics" and row["threads"] == "2" and row["scheme"] == "verlet"][0]
    report(abs(float(dsph["particle_steps_per_s"]) - 21001 * 200 / 1.0) < 1e-6 * 21001 * 200,
           "DualSPHysics's particle-steps per second from its Run.out", dsph["particle_steps_per_s"])
    report(abs(float(dsph["wall_s_per_sim_s"]) - 1.0 / 0.002) < 1e-6, "wall time per simulated second", dsph["wall_s_per_sim_s"])
    report("x sooner" in r.stdout and "1 -> 2 threads" in r.stdout and "| code, scheme |" in r.stdout,
           "the table and the ratios are printed", r.stdout[-400:])

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all checks passed")

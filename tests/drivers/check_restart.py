#!/usr/bin/env python3
"""A beach run killed with SIGINT or SIGTERM writes a final checkpoint and exits with 130 / 143;
restarted from it (--restart) it ends with the same files, byte for byte, as an uninterrupted
run: gauges.csv, profile.csv, metrics.csv, the coastal outputs (runup.csv, surface.csv, features.csv,
envelope.csv; the seawall's scour.csv and overtopping.csv), the last VTU snapshot (and for dam_break, front.csv). So does an
open-tank dam_break resumed from a checkpoint that lacks the particles its outflow removed. A mismatched checkpoint
is refused with exit code 2 and a message naming --restart.

usage: check_restart.py OPEN_BEACH SEAWALL DAM_BREAK WORK_DIR
"""
import filecmp
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from check_report import finish, report

open_beach, seawall, dam_break, work = sys.argv[1], sys.argv[2], sys.argv[3], Path(sys.argv[4])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
common = ["--quick", "--t-end", "0.8", "--vtu-every", "0.4", "--no-pictures", "--threads", "1"]


def stop_and_restart(label, exe, args, files, every, sig, code, progress_file):
    whole = work / f"{label}_whole"
    if not whole.exists():
        run = subprocess.run([exe, *args, "--out", str(whole)], capture_output=True, text=True, timeout=300)
        report(run.returncode == 0, f"{label}: uninterrupted run", run.stderr.strip()[-200:])
    out = work / f"{label}_stopped_{sig.name}"
    child = subprocess.Popen([exe, *args, "--checkpoint-every", every, "--out", str(out)], stderr=subprocess.PIPE, text=True)
    progress = out / progress_file
    deadline = time.time() + 120
    while time.time() < deadline:  # wait until the run is well under way (a few output rows)
        if progress.exists() and len(progress.read_text().splitlines()) > 4:
            break
        time.sleep(0.05)
    child.send_signal(sig)
    _, err = child.communicate(timeout=120)
    report(child.returncode == code and (out / "checkpoint.bin").exists() and "stopped by signal" in err,
           f"{label} {sig.name}: exit {child.returncode} (expected {code}), final checkpoint", err.strip()[-200:])
    resumed = subprocess.run([exe, *args, "--out", str(out), "--restart", str(out / "checkpoint.bin")], capture_output=True,
                             text=True, timeout=300)
    report(resumed.returncode == 0, f"{label} {sig.name}: restart", resumed.stderr.strip()[-200:])
    same_outputs(f"{label} {sig.name}", whole, out, files)


def same_outputs(label, whole, resumed, files):
    """Reports whether `files`, the .pvd series and the last VTU snapshot of the two runs are byte-identical."""
    last_vtu = sorted(whole.glob("particles_*.vtu"), key=lambda p: int(p.stem.split("_")[1]))[-1].name
    for name in (*files, "particles.pvd", last_vtu):
        report((resumed / name).exists() and filecmp.cmp(whole / name, resumed / name, shallow=False),
               f"{label}: {name} identical to the uninterrupted run")


# SIGINT on the open beach, SIGTERM on the seawall.
stop_and_restart("open_beach", open_beach, common, ("gauges.csv", "profile.csv", "metrics.csv", "runup.csv", "surface.csv",
                                                    "features.csv", "envelope.csv"), "0.1", signal.SIGINT, 130, "metrics.csv")
stop_and_restart("seawall", seawall, common, ("gauges.csv", "profile.csv", "metrics.csv", "runup.csv", "surface.csv", "features.csv",
                                              "scour.csv", "overtopping.csv", "envelope.csv"), "0.1", signal.SIGTERM, 143, "metrics.csv")
stop_and_restart("dam_break", dam_break, ["--dx", "0.1", "--t-end", "0.6", "--output-every", "0.02", "--vtu-every", "0.2",
                                          "--threads", "1"], ("front.csv",), "0.1", signal.SIGINT, 130, "front.csv")

# An open tank loses the fluid thrown over its walls (outflow), so a checkpoint written after a
# removal holds fewer particles than the tank is built with. A short tank with walls just above
# the column: the ISPH surge runs up the far wall and over its top, two particles are removed
# by t = 0.55 s. The run to 0.6 s ends with a checkpoint; resumed to 0.8 s, it must end with the
# files of the uninterrupted run to 0.8 s.
def summary_field(err, name):
    line = [l for l in err.splitlines() if l.startswith("summary:")][-1]
    return int(dict(f.split("=") for f in line.split()[1:])[name])


tank = [dam_break, "--solver", "isph", "--dx", "0.1", "--tank-length", "1.5", "--tank-height", "2.1", "--output-every", "0.02",
        "--vtu-every", "0.2", "--threads", "1"]
whole, part = work / "outflow_whole", work / "outflow_resumed"
first = subprocess.run([*tank, "--t-end", "0.8", "--out", str(whole)], capture_output=True, text=True, timeout=300)
second = subprocess.run([*tank, "--t-end", "0.6", "--checkpoint-every", "0.6", "--out", str(part)], capture_output=True, text=True,
                        timeout=300)
removed = summary_field(second.stderr, "removed") if second.returncode == 0 else -1
report(first.returncode == 0 and removed > 0, f"dam_break outflow: {removed} particles removed before the checkpoint at t = 0.6 s",
       second.stderr.strip()[-200:])
resumed = subprocess.run([*tank, "--t-end", "0.8", "--out", str(part), "--restart", str(part / "checkpoint.bin")], capture_output=True,
                         text=True, timeout=300)
built = summary_field(first.stderr, "particles") if first.returncode == 0 else 0
count = summary_field(resumed.stderr, "particles") if resumed.returncode == 0 else -1
report(resumed.returncode == 0 and count == built - removed,
       f"dam_break outflow: restart from a checkpoint of {count} particles (the tank is built with {built})", resumed.stderr.strip()[-200:])
if first.returncode == 0:
    same_outputs("dam_break outflow", whole, part, ("front.csv",))

# A checkpoint of another flume (the seawall) is refused before anything is written.
wall = work / "wall"
subprocess.run([seawall, *common, "--t-end", "0.1", "--checkpoint-every", "0.05", "--out", str(wall)], capture_output=True,
               timeout=300)
fresh = work / "refused"
run = subprocess.run([open_beach, *common, "--out", str(fresh), "--restart", str(wall / "checkpoint.bin")], capture_output=True,
                     text=True, timeout=300)
report(run.returncode == 2 and "--restart" in run.stderr and not fresh.exists(), "a seawall checkpoint given to open_beach",
       run.stderr.strip())
run = subprocess.run([open_beach, *common, "--out", str(fresh), "--restart", str(work / "none.bin")], capture_output=True,
                     text=True, timeout=300)
report(run.returncode == 2 and "--restart" in run.stderr and not fresh.exists(), "a missing checkpoint", run.stderr.strip())
finish()

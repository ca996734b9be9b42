#!/usr/bin/env python3
"""The still beach under the yield law on WCSPH: open_beach --solver wcsph --still for 20 s, the
bed change over the submerged slope (from its toe to the still-water shoreline) and over the dry
beach above it, from the last row of metrics.csv. Limits fixed before the runs: RMS change below
dx/4 and the largest local change below dx/2 on each part. Slow (2 minutes at --quick, a quarter
of an hour at the paper's dx = 0.04 m on one core); ctest runs it only with -DSHOAL_SLOW_TESTS=ON.

usage: check_still_beach.py OPEN_BEACH WORK_DIR [--quick]
"""
import csv
import subprocess
import sys
from pathlib import Path

from check_report import finish, report

exe, work = sys.argv[1], Path(sys.argv[2])
quick = "--quick" in sys.argv[3:]
dx = 0.075 if quick else 0.04  # --quick: 0.08 m rounded to divide the 0.6 m depth
out = work / ("still_quick" if quick else "still_paper_dx")
args = [exe, "--solver", "wcsph", *(["--quick"] if quick else []), "--still", "--t-end", "20", "--no-pictures", "--threads", "1",
        "--out", str(out)]
run = subprocess.run(args, capture_output=True, text=True, timeout=7200)
report(run.returncode == 0, " ".join(Path(a).name if k == 0 else a for k, a in enumerate(args)), run.stderr.strip()[-300:])
rows = list(csv.DictReader(open(out / "metrics.csv"))) if (out / "metrics.csv").exists() else []
last = rows[-1] if rows else {}
for part in ("submerged", "dry"):
    rms, largest = float(last.get(f"rms_change_{part}", "nan")), float(last.get(f"max_change_{part}", "nan"))
    report(rms < dx / 4 and largest < dx / 2, f"{part}: RMS change {1e3 * rms:.2f} mm (limit {1e3 * dx / 4:.0f}), largest "
           f"{1e3 * largest:.2f} mm (limit {1e3 * dx / 2:.0f}) at t = {last.get('t')} s, dx = {dx} m")
finish()

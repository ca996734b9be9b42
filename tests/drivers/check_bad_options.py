#!/usr/bin/env python3
"""Every bad dam_break option exits with code 2, names the option on stderr and writes nothing.

usage: check_bad_options.py DAM_BREAK_EXECUTABLE WORK_DIR
"""
import subprocess
import sys
from pathlib import Path

exe, work = sys.argv[1], Path(sys.argv[2])
work.mkdir(parents=True, exist_ok=True)
cases = [  # (arguments, text the message must contain)
    (["--dx", "-1"], "--dx"),
    (["--dx", "abc"], "--dx"),
    (["--dx", "0.9"], "dx"),                      # more than half the 1 m column
    (["--dx"], "--dx"),                           # no value
    (["--t-end", "0"], "--t-end"),
    (["--t-end", "nan"], "--t-end"),
    (["--dt", "0"], "--dt"),
    (["--solver", "sph"], "--solver"),
    (["--ppe-operator", "jacobi"], "--ppe-operator"),
    (["--kernel", "gauss"], "--kernel"),
    (["--column-width", "0"], "--column-width"),
    (["--column-width", "5"], "column_width"),    # wider than the 4 m tank
    (["--column-height", "4"], "column_height"),  # taller than the 3 m tank
    (["--tank-length", "-2"], "--tank-length"),
    (["--probe-heights", "0.1,9"], "--probe-heights"),
    (["--probe-heights", "0.1,x"], "--probe-heights"),
    (["--alpha", "3"], "--alpha"),
    (["--threads", "-1"], "--threads"),
    (["--threads", "1.5"], "--threads"),
    (["--output-every", "-1"], "--output-every"),
    (["--ppe-refactor-every", "0"], "--ppe-refactor-every"),
    (["--ppe-refactor-every", "2.5"], "--ppe-refactor-every"),
    (["--colum-width", "1"], "--colum-width"),    # a typo
    (["stray"], "stray"),
]
failures = 0
for k, (args, needle) in enumerate(cases):
    out = work / f"case_{k}"
    run = subprocess.run([exe, *args, "--out", str(out)] if args != ["--dx"] else [exe, "--out", str(out), *args],
                         capture_output=True, text=True, timeout=60)
    ok = run.returncode == 2 and needle in run.stderr and not out.exists()
    failures += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {' '.join(args):28s} exit {run.returncode}  {run.stderr.strip()}")
sys.exit(1 if failures else 0)

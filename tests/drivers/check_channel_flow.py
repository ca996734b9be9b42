#!/usr/bin/env python3
"""channel_flow: bad options exit 2, name the option and write nothing; a short run writes
profile.csv with the header t,y,u (one row per band and output time) and the summary line.

usage: check_channel_flow.py CHANNEL_FLOW_EXECUTABLE WORK_DIR
"""
import csv
import subprocess
import sys
from pathlib import Path

exe, work = sys.argv[1], Path(sys.argv[2])
work.mkdir(parents=True, exist_ok=True)
bad = [  # (arguments, text the message must contain)
    (["--rheology", "maxwell"], "--rheology"),
    (["--mu", "-1"], "--mu"),
    (["--tau-b", "-5"], "--tau-b"),
    (["--n", "0"], "--n"),
    (["--k", "nan"], "--k"),
    (["--mu0-factor", "0.5"], "--mu0-factor"),
    (["--width", "0"], "--width"),
    (["--rho", "-1000"], "--rho"),
    (["--dx", "1e-3"], "dx"),                        # more than width / 4
    (["--t-end", "0"], "--t-end"),
    (["--rheology", "cross", "--tau-b", "0"], "--tau-b"),  # the Cross law needs tau_B > 0
    (["--body-force"], "--body-force"),              # no value
]
failures = 0
for k, (args, needle) in enumerate(bad):
    out = work / f"bad_{k}"
    cmd = [exe, "--out", str(out), *args]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    ok = run.returncode == 2 and needle in run.stderr and not out.exists()
    failures += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {' '.join(args):36s} exit {run.returncode}  {run.stderr.strip()}")

out = work / "run"
run = subprocess.run([exe, "--rheology", "power-law", "--n", "1.5", "--k", "3.16e-3", "--mu0-factor", "1",
                      "--t-end", "0.02", "--output-every", "0.01", "--out", str(out)],
                     capture_output=True, text=True, timeout=120)
rows = list(csv.reader(open(out / "profile.csv"))) if (out / "profile.csv").exists() else []
summary = [line for line in run.stderr.splitlines() if line.startswith("summary: particles=")]
ok = (run.returncode == 0 and rows and rows[0] == ["t", "y", "u"] and len(rows) - 1 == 3 * 20 and len(summary) == 1
      and all(abs(float(r[2])) < 1e-3 for r in rows[1:]))
failures += not ok
print(f"{'ok  ' if ok else 'FAIL'} short power-law run: exit {run.returncode}, {len(rows) - 1} profile rows, "
      f"header {rows[0] if rows else None}, {summary[0] if summary else 'no summary line'}")
sys.exit(1 if failures else 0)

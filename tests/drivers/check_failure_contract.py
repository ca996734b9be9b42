#!/usr/bin/env python3
"""The drivers' bad-input and failure contract, and what a user repeats a run with.

- An --out that is a file or cannot be created exits 2 naming --out, before any work; a missing
  --validation-data folder exits 2 naming it.
- A fixed --dt above the stability limits at the start is bad input (exit 2, naming --dt); one
  that the flow outgrows later is a numerical failure (exit 3) naming the step, the time and the
  fastest particle, with the last good state written.
- A run continued from its final checkpoint (--restart, a later --t-end) ends with the same
  front.csv, byte for byte, as the run made in one go (ISPH, default options); checkpoints
  (--checkpoint-every) do not change the results; --config OUT/run.toml repeats a run.
- Every driver's --help: lines of at most 100 columns, --quick and --out first, exit codes,
  outputs and examples at the end.

usage: check_failure_contract.py DAM_BREAK OPEN_BEACH SEAWALL CHANNEL_FLOW WORK_DIR
"""
import filecmp
import re
import shutil
import subprocess
import sys
from pathlib import Path

from check_report import finish, report

dam_break, open_beach, seawall, channel_flow, work = *sys.argv[1:5], Path(sys.argv[5])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)


def run(*args):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=600)


# --out
a_file = work / "a_file"
a_file.write_text("not a folder\n")
for out, why in ((a_file, "a file"), (Path("/proc/shoal_cannot_create"), "/proc/...")):
    r = run(dam_break, "--dx", "0.1", "--t-end", "0.01", "--out", out)
    report(r.returncode == 2 and "--out" in r.stderr and "summary:" not in r.stderr, f"--out naming {why}: exit {r.returncode}",
           r.stderr.strip()[-160:])
report(a_file.read_text() == "not a folder\n", "the file given as --out is untouched")
r = run(open_beach, "--quick", "--out", a_file)
report(r.returncode == 2 and "--out" in r.stderr and "particles" not in r.stderr, f"open_beach --out naming a file: exit {r.returncode}",
       r.stderr.strip()[-160:])

# --validation-data
out = work / "no_data"
r = run(dam_break, "--dx", "0.1", "--t-end", "0.01", "--validation-data", "/nonexistent", "--out", out)
report(r.returncode == 2 and "--validation-data" in r.stderr and not out.exists() and "Traceback" not in r.stderr,
       f"--validation-data /nonexistent: exit {r.returncode}", r.stderr.strip()[-160:])

# A fixed dt: refused up front above the limit, a numerical failure once the flow outgrows it.
r = run(dam_break, "--dx", "0.05", "--dt", "0.01", "--out", work / "dt_big")
limit = re.search(r"\(0, ([0-9.e+-]+)\]", r.stderr)
report(r.returncode == 2 and "--dt" in r.stderr and limit is not None, f"--dt above the limit at the start: exit {r.returncode}",
       r.stderr.strip()[-200:])
if limit:
    out = work / "dt_outgrown"
    r = run(dam_break, "--dx", "0.05", "--dt", limit.group(1), "--t-end", "1", "--out", out)
    report(r.returncode == 3 and "no longer meets the" in r.stderr and "after step" in r.stderr
           and "t = " in r.stderr and "fastest fluid particle" in r.stderr and (out / "last_good_state.bin").exists()
           and "is invalid" not in r.stderr,
           f"--dt {limit.group(1)} outgrown by the flow: exit {r.returncode}", r.stderr.strip()[-300:])

# Restart from the final checkpoint, checkpoints, --config.
isph = [dam_break, "--solver", "isph", "--dx", "0.05", "--output-every", "0.01", "--vtu-every", "1", "--threads", "1"]
whole, part, checked, repeated = (work / n for n in ("whole", "part", "checkpointed", "repeated"))
r1 = run(*isph, "--t-end", "0.2", "--out", whole)
r2 = run(*isph, "--t-end", "0.1", "--checkpoint-every", "0.1", "--out", part)
r3 = run(*isph, "--t-end", "0.2", "--out", part, "--restart", part / "checkpoint.bin")
report(r1.returncode == 0 and r2.returncode == 0 and r3.returncode == 0 and filecmp.cmp(whole / "front.csv", part / "front.csv", shallow=False),
       "ISPH dam break stopped at 0.1 s and continued to 0.2 s: front.csv identical to the run in one go",
       (r1.stderr + r2.stderr + r3.stderr).strip()[-200:])
r4 = run(*isph, "--t-end", "0.2", "--checkpoint-every", "0.03", "--out", checked)
report(r4.returncode == 0 and filecmp.cmp(whole / "front.csv", checked / "front.csv", shallow=False),
       "checkpoints every 0.03 s leave front.csv unchanged", r4.stderr.strip()[-200:])
r5 = run(dam_break, "--config", whole / "run.toml", "--out", repeated)
report(r5.returncode == 0 and filecmp.cmp(whole / "front.csv", repeated / "front.csv", shallow=False)
       and (repeated / "run.toml").read_text().replace(str(repeated), str(whole)) == (whole / "run.toml").read_text(),
       "--config OUT/run.toml repeats the run (the same front.csv and options)", r5.stderr.strip()[-200:])

# --help of every driver.
for exe in (dam_break, open_beach, seawall, channel_flow):
    r = run(exe, "--help")
    lines = r.stdout.splitlines()
    widest = max(len(l) for l in lines) if lines else 0
    options = [l.split()[0] for l in lines if l.startswith("  --")]
    tail = r.stdout[r.stdout.find("  --help"):]
    ok = (r.returncode == 0 and widest <= 100 and options[:2] == ["--quick", "--out"] and "(default )" not in r.stdout
          and " VALUE" not in r.stdout and "exit codes:" in tail and "outputs in --out:" in tail and tail.count(Path(exe).name + " ") >= 2)
    report(ok, f"{Path(exe).name} --help: {len(lines)} lines, widest {widest} columns, first options {options[:2]}")
finish()

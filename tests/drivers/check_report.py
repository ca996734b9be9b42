"""The driver checks' report: one line per check (ok or FAIL, what, detail) and the exit status."""
import sys

failures = 0


def report(ok, what, detail=""):
    global failures
    failures += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {what}  {detail}")


def finish():
    """Exits 1 if any check failed, else 0."""
    sys.exit(1 if failures else 0)

#!/usr/bin/env python3
"""docs/options.md is what docs/options_table.py makes from the drivers' --help today.

usage: check_options_doc.py SOURCE_DIR BUILD_DIR
"""
import subprocess
import sys
from pathlib import Path

source, build = Path(sys.argv[1]), sys.argv[2]
made = subprocess.run([sys.executable, source / "docs" / "options_table.py", build], capture_output=True, text=True, check=True).stdout
kept = (source / "docs" / "options.md").read_text()
if made != kept:
    sys.exit("docs/options.md is out of date: run  docs/options_table.py build > docs/options.md")
print("docs/options.md matches the drivers' --help")

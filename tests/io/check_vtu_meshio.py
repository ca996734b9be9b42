#!/usr/bin/env python3
"""Reads a dam_break run's ParaView output back with meshio (a real VTK reader, not ours).

usage: check_vtu_meshio.py DAM_BREAK_EXECUTABLE WORK_DIR
Runs a tiny dam break, then checks: the PVD lists every VTU, each VTU parses, has one point per
particle, carries velocity (3 components), pressure, density, kind and phase, and its values
agree with front.csv (the largest fluid x + dx/2 is front_x at the same time).
"""
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

exe, work = sys.argv[1], Path(sys.argv[2])
dx = 0.1
for solver in ("wcsph", "isph"):
    out = work / solver
    run = subprocess.run([exe, "--solver", solver, "--dx", str(dx), "--t-end", "0.05", "--output-every", "0.025",
                          "--vtu-every", "0.025", "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    summary = [l for l in run.stderr.splitlines() if l.startswith("summary: ")][-1]
    particles = int(summary.split("particles=")[1].split()[0])
    datasets = ET.parse(out / "particles.pvd").getroot().findall(".//DataSet")
    assert len(datasets) == 3, f"expected 3 snapshots, the PVD lists {len(datasets)}"
    fronts = np.loadtxt(out / "front.csv", delimiter=",", skiprows=1)
    for ds, row in zip(datasets, fronts):
        mesh = meshio.read(out / ds.get("file"))
        assert mesh.points.shape == (particles, 3), mesh.points.shape
        data = mesh.point_data
        for name in ("velocity", "pressure", "density", "kind", "phase"):
            assert name in data, f"{name} missing from {ds.get('file')}: {list(data)}"
        assert data["velocity"].shape == (particles, 3)
        assert np.all(np.isfinite(mesh.points)) and np.all(np.isfinite(data["pressure"]))
        fluid = data["kind"].ravel() == 0
        front = mesh.points[fluid, 0].max() + dx / 2
        assert abs(front - row[1]) < 1e-6, (front, row[1])
        assert abs(float(ds.get("timestep")) - row[0]) < 1e-9
    print(f"{solver}: {len(datasets)} VTU files read back with meshio {meshio.__version__}, {particles} points each, "
          f"front_x matches front.csv")

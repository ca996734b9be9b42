#!/usr/bin/env python3
"""Pictures of the beach runs written by examples/open_beach and examples/seawall.

usage:
  plot_beach.py snapshots RUN_DIR
      RUN_DIR/snapshot_K.png for every particles_K.vtu listed in RUN_DIR/particles.pvd:
      particles coloured by phase like the paper's Figs. 2 and 4 (water blue, sand ochre,
      walls and piston grey), the still-water line, the piston and the gauges marked, a colour
      key, drawn with the run's --vertical-exaggeration (from RUN_DIR/run.toml); with the run's
      --animate also RUN_DIR/animation.mp4 (Debian's ffmpeg; exit code 4 where it is missing).
  plot_beach.py profiles OUT.png DEPTH RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]
      The final sand profile of each run like the paper's Fig. 3: distance from the initial
      still-water shoreline against the bed's depth below still water (DEPTH: still-water depth
      at the wave-maker, m), with the initial profile of the first run dashed.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def run_options(run):
    """The options of the run (RUN_DIR/run.toml, written by the driver); {} where it is missing."""
    path = Path(run) / "run.toml"
    if not path.exists():
        return {}
    import tomllib

    return tomllib.loads(path.read_text())


def snapshots(run):
    """snapshot_K.png per VTU; with the run's --animate, animation.mp4 from them (ffmpeg)."""
    import meshio
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    run = Path(run)
    opt = run_options(run)
    depth = float(opt.get("depth", 0.6))
    exaggeration = float(opt.get("vertical-exaggeration", 1.0))
    gauges = [float(g) for g in str(opt.get("gauges", "")).split(",") if g.strip()]
    dx = float(opt.get("dx", 0.04))
    series = list(ET.parse(run / "particles.pvd").getroot().iter("DataSet"))
    frames = []
    for k, item in enumerate(series):
        mesh = meshio.read(run / item.get("file"))
        x, y = mesh.points[:, 0], mesh.points[:, 1]
        kind, phase = mesh.point_data["kind"].ravel(), mesh.point_data["phase"].ravel()
        colour = np.where(kind != 0, "0.55", np.where(phase == 0, "#3b7dd8", "#c8a046"))
        span_x, span_y = np.ptp(x) or 1.0, (np.ptp(y) or 1.0) * exaggeration
        fig, ax = plt.subplots(figsize=(12, min(9.0, max(2.4, 12 * span_y / span_x + 1.6))))
        # Squares about a particle spacing wide (points: 72 per inch over about 11 inches of axes).
        side = 0.9 * dx * 72 * 11 / span_x
        ax.scatter(x, y, c=colour, s=max(0.5, side * side), marker="s", linewidths=0)
        ax.axhline(depth, color="#1b3f7a", lw=0.8, ls="--")
        # The piston's face: the rightmost wall particle above the bottom within 1 m of x = 0.
        piston = (kind != 0) & (y > 0) & (x < 1.0)
        if np.any(piston):
            face = np.max(x[piston])
            ax.annotate("piston", (face, np.max(y[piston])), xytext=(3, 3), textcoords="offset points", fontsize=8, va="bottom")
        for n, g in enumerate(gauges):
            ax.axvline(g, color="#7a1b1b", lw=0.6, ls=":")
            ax.annotate(f"G{n + 1}", (g, np.max(y)), xytext=(2, -2), textcoords="offset points", fontsize=7, va="top",
                        color="#7a1b1b")
        ax.set_aspect(exaggeration)
        ax.set_xlabel("x from the wave-maker (m)")
        ax.set_ylabel("y (m)" + (f", vertical exaggeration {exaggeration:g}x" if exaggeration != 1 else ""))
        ax.set_title(f"t = {float(item.get('timestep')):.2f} s")
        key = [Patch(color="#3b7dd8", label="water"), Patch(color="#c8a046", label="sand"), Patch(color="0.55", label="walls, piston"),
               Line2D([], [], color="#1b3f7a", lw=0.8, ls="--", label="still water")]
        if gauges:
            key.append(Line2D([], [], color="#7a1b1b", lw=0.6, ls=":", label="gauges"))
        fig.legend(handles=key, loc="lower center", fontsize=7, ncol=len(key), frameon=False)
        fig.tight_layout(rect=(0, 0.07, 1, 1))
        frame = run / f"snapshot_{k}.png"
        fig.savefig(frame, dpi=130)
        plt.close(fig)
        frames.append(frame)
    if opt.get("animate", False) and frames:
        animate(run, len(frames), float(opt.get("vtu-every", 1.0)))


def animate(run, count, every):
    """animation.mp4 from snapshot_0..count-1.png at one simulated second per second of film
    (2 to 30 frames a second), with Debian's ffmpeg; exit 4 where it is missing or fails."""
    import shutil
    import subprocess

    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        print("plot_beach.py: ffmpeg not found (Debian package ffmpeg): no animation.mp4", file=sys.stderr)
        sys.exit(4)
    rate = min(30.0, max(2.0, 1.0 / every))
    done = subprocess.run([ffmpeg, "-y", "-loglevel", "error", "-framerate", f"{rate:g}", "-i", str(run / "snapshot_%d.png"),
                           "-frames:v", str(count), "-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2", "-pix_fmt", "yuv420p",
                           str(run / "animation.mp4")], capture_output=True, text=True)
    if done.returncode != 0:
        print(f"plot_beach.py: ffmpeg failed: {done.stderr.strip()[-300:]}", file=sys.stderr)
        sys.exit(4)


def read_profiles(run):
    rows = np.loadtxt(Path(run) / "profile.csv", delimiter=",", skiprows=1, ndmin=2)
    times = np.unique(rows[:, 0])
    first = rows[rows[:, 0] == times[0]]
    last = rows[rows[:, 0] == times[-1]]
    return times[-1], first[:, 1:], last[:, 1:]


def shoreline(profile, depth):
    above = np.nonzero(profile[:, 1] >= depth)[0]
    if len(above) == 0:
        return profile[-1, 0]
    k = above[0]
    if k == 0:
        return profile[0, 0]
    (x0, y0), (x1, y1) = profile[k - 1], profile[k]
    return x0 + (depth - y0) / (y1 - y0) * (x1 - x0)


def profiles(out, depth, runs):
    fig, ax = plt.subplots(figsize=(9, 4))
    for k, arg in enumerate(runs):
        run, label = arg.split("=", 1) if "=" in arg else (arg, Path(arg).name)
        t_end, first, last = read_profiles(run)
        x_shore = shoreline(first, depth)
        if k == 0:
            ax.plot(first[:, 0] - x_shore, depth - first[:, 1], "k--", lw=1, label="initial")
        ax.plot(last[:, 0] - x_shore, depth - last[:, 1], lw=1.3, label=f"{label}, t = {t_end:.1f} s")
    ax.axhline(0, color="0.6", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("distance from the initial shoreline (m)")
    ax.set_ylabel("depth below still water (m)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=130)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "snapshots":
        snapshots(sys.argv[2])
    elif len(sys.argv) >= 5 and sys.argv[1] == "profiles":
        profiles(sys.argv[2], float(sys.argv[3]), sys.argv[4:])
    else:
        sys.exit(__doc__)

"""Design study for the report: maps of a step metric over two parameters
from `actuator-fmus sweep` grids of 1200 designs each, with the wall time
each sweep took.

* E2 loop (dist/HydraulicForceLoop.ssp): 2 % settling time of the force
  step over the controller's compensation_gain x the plant's load_mass
  (the controller keeps its nominal 50 kg load model, so the mass axis is a
  model error);
* SEA loop (dist/SeaImpedanceLoop.ssp): overshoot of the joint-angle step
  over the controller's natural_frequency x gain_scale (designs the
  controller refuses, no critically damped gains below about 9.5 Hz, or
  whose steps diverge, are error rows: grey on the map).

Writes design_study_e2.csv, design_study_sea.csv (the sweeps' CSVs),
design_study.png and design_study.txt (commands, sizes, wall times) into
OUT_DIR and prints the summary lines.

    python scripts/experiments/design_study.py RUNNER DIST OUT_DIR [--size full|small]

`small` (8 x 6 designs each) is for the report's test, which must stay
short; scripts/main.sh runs `full`.
"""

from __future__ import annotations

import argparse
import csv
import re
import subprocess
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from report_figure import save as save_figure

SIZES = {"full": (40, 30), "small": (8, 6)}


def studies(dist: Path, nx: int, ny: int):
    return [
        {
            "name": "e2",
            "title": "E2 force step: 2 % settling time",
            "system": dist / "HydraulicForceLoop.ssp",
            "x": ("ctrl.compensation_gain", 0.0, 1.2, nx, "compensation gain"),
            "y": ("plant.load_mass", 10.0, 200.0, ny, "plant load mass [kg] (controller model: 50 kg)"),
            "metrics": ["settling_time=settling_time(plant.force,reference.signal)",
                        "settled=settled(plant.force,reference.signal)",
                        "overshoot=overshoot(plant.force,reference.signal)"],
            "show": ("settling_time", 1e3, "settling time [ms] (hatched: not settled in 0.3 s)", None),
            "grey": "grey: auto-tuning finds no PID (over-compensation)",
            # The plant's mass varies under a controller whose model keeps 50 kg.
            "model_error": True,
        },
        {
            "name": "sea",
            "title": "SEA joint-angle step: overshoot",
            "system": dist / "SeaImpedanceLoop.ssp",
            "x": ("ctrl.natural_frequency", 8.0, 30.0, nx, "natural frequency f_n [Hz]"),
            "y": ("ctrl.gain_scale", 0.4, 1.6, ny, "gain scale GS"),
            "metrics": ["overshoot=overshoot(plant.joint_angle,reference.signal)",
                        "settling_time=settling_time(plant.joint_angle,reference.signal)"],
            "show": ("overshoot", 100.0, "overshoot [%] (red: above 50 %, growing oscillation)", 50.0),
            "grey": "grey: no critically damped gains (f_n < 9.5 Hz) or a diverged step",
        },
    ]


def run_sweep(runner: str, s: dict, out: Path) -> dict:
    csv_path = out / f"design_study_{s['name']}.csv"
    cmd = [runner, "sweep", str(s["system"])]
    for var, lo, hi, n, _ in (s["x"], s["y"]):
        cmd += ["--vary", f"{var}={lo}:{hi}:{n}"]
    for m in s["metrics"]:
        cmd += ["--metric", m]
    if s.get("model_error"):
        cmd += ["--model-error"]
    cmd += ["--out", str(csv_path)]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    summary = r.stderr.strip().splitlines()[-1]
    threads = int(re.search(r"on (\d+) thread", summary).group(1))
    rows = list(csv.DictReader(open(csv_path)))
    shown = ["actuator-fmus" if i == 0 else (Path(c).name if c.endswith((".ssp", ".csv")) else c)
             for i, c in enumerate(cmd)]
    return {"rows": rows, "wall": wall, "threads": threads, "csv": csv_path.name,
            "command": " ".join(f"'{c}'" if "(" in c else c for c in shown), "summary": summary}


def grid(rows, s):
    (xv, *_), (yv, *_) = s["x"], s["y"]
    xs = sorted({float(r[xv]) for r in rows})
    ys = sorted({float(r[yv]) for r in rows})
    key, scale, _, _ = s["show"]
    z = np.full((len(ys), len(xs)), np.nan)
    unsettled = np.zeros_like(z, dtype=bool)
    for r in rows:
        i, j = ys.index(float(r[yv])), xs.index(float(r[xv]))
        if not r["error"]:
            z[i, j] = float(r[key]) * scale
            unsettled[i, j] = r.get("settled", "1") == "0"
    return np.array(xs), np.array(ys), z, unsettled


def edges(v):
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runner")
    p.add_argument("dist")
    p.add_argument("out")
    p.add_argument("--size", choices=sorted(SIZES), default="full")
    a = p.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    nx, ny = SIZES[a.size]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    lines = []
    for ax, s in zip(axes, studies(Path(a.dist), nx, ny)):
        res = run_sweep(a.runner, s, out)
        rows = res["rows"]
        failed = sum(1 for r in rows if r["error"])
        xs, ys, z, unsettled = grid(rows, s)
        ax.set_facecolor("#c8c8c8")
        cmap = plt.get_cmap("viridis").with_extremes(over="tab:red")
        vmax = s["show"][3]
        mesh = ax.pcolormesh(edges(xs), edges(ys), np.ma.masked_invalid(z), cmap=cmap, shading="flat",
                             vmin=0, vmax=vmax)
        if unsettled.any():
            ax.contourf(xs, ys, unsettled.astype(float), levels=[0.5, 1.5], colors="none", hatches=["///"])
        fig.colorbar(mesh, ax=ax, label=s["show"][2], extend="max" if vmax else "neither")
        ax.set_xlabel(s["x"][4] + "\n" + s["grey"])
        ax.set_ylabel(s["y"][4])
        ax.set_title(f"{s['title']}\n{len(rows)} designs in {res['wall']:.1f} s on {res['threads']} threads "
                     f"({len(rows) / res['wall']:.0f} designs/s), {failed} error rows", fontsize=9)
        line = (f"design study {s['name']}: {s['title']} over {s['x'][0]} x {s['y'][0]}: {len(rows)} designs "
                f"({len(xs)} x {len(ys)}) in {res['wall']:.2f} s on {res['threads']} threads "
                f"= {len(rows) / res['wall']:.0f} designs/s, {failed} error rows; {res['csv']}")
        lines += [line, f"  command: {res['command']}", f"  runner: {res['summary']}"]
        print(line, flush=True)
    fig.tight_layout()
    save_figure(fig, out / "design_study.png", dpi=110)
    plt.close(fig)
    (out / "design_study.txt").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()

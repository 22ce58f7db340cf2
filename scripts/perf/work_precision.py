"""Work-precision of the HydraulicActuator integrator: the open-loop
scenario of tests/hydraulic_accuracy.rs (valve +0.3, -0.3, +0.05 with a
200 N external force, 0.2 s) through fmpy at several fmi2SetupExperiment
tolerances and communication steps, against scipy solve_ivp Radau at
rtol 1e-10 of the same equations (hydraulic_model.py). Error: max |force
error| at the 1 ms points relative to the force range; cost: median wall
time of the whole fmpy run (instantiate to terminate, Python master
included) of 3 repetitions. Writes report/perf_work_precision.{png,csv}.

    .venv/bin/python scripts/perf/work_precision.py
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import hydraulic_model as hm  # noqa: E402

TOLERANCES = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
STEPS = [5e-5, 1e-4, 5e-4, 1e-3]
DEFAULT = (1e-7, 1e-4)  # the FMU's DefaultExperiment tolerance and step


def main() -> int:
    out = hm.ROOT / "report"
    out.mkdir(exist_ok=True)
    model = hm.Model(hm.parameters())
    times = np.arange(int(round(hm.STOP / 1e-3)) + 1) * 1e-3
    t0 = time.perf_counter()
    ref = hm.solve_scipy(model, times, 1e-10)
    print(f"reference: scipy Radau rtol 1e-10 in {time.perf_counter() - t0:.1f} s")
    f_range = float(np.max(np.abs(ref)))
    fmu = hm.FmpyActuator()
    rows = []
    for h in STEPS:
        k = int(round(1e-3 / h))
        for tol in TOLERANCES:
            walls, err = [], None
            for _ in range(3):
                _, f, wall = fmu.run(h, tol)
                walls.append(wall)
                err = float(np.max(np.abs(f[::k] - ref))) / f_range
            rows.append((h, tol, err, statistics.median(walls)))
            print(f"h = {h:g} s, tolerance {tol:g}: relative force error {err:.2e}, "
                  f"median wall {statistics.median(walls) * 1e3:.1f} ms")
    fmu.close()
    with open(out / "perf_work_precision.csv", "w") as fh:
        fh.write("step,tolerance,relative_force_error,wall_s\n")
        for r in rows:
            fh.write(",".join(repr(x) for x in r) + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5))
    for h in STEPS:
        rs = [r for r in rows if r[0] == h]
        ax.loglog([r[3] * 1e3 for r in rs], [r[2] for r in rs], "o-", label=f"h = {h * 1e3:g} ms")
        for r in rs:
            ax.annotate(f"{r[1]:.0e}", (r[3] * 1e3, r[2]), fontsize=6, xytext=(3, 2),
                        textcoords="offset points")
    d = [r for r in rows if (r[1], r[0]) == DEFAULT][0]
    ax.loglog([d[3] * 1e3], [d[2]], "k*", ms=16, label="default (tol 1e-7, h 0.1 ms)")
    ax.set_xlabel("wall time of the 0.2 s run through fmpy [ms]")
    ax.set_ylabel("max |force error| / force range")
    ax.set_title("HydraulicActuator work-precision vs scipy Radau rtol 1e-10\n(labels: fmi2SetupExperiment tolerance)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "perf_work_precision.png", dpi=120)
    print(f"wrote {out / 'perf_work_precision.png'} and .csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())

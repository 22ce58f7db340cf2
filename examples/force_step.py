"""A 100 N force step on the hydraulic cylinder, with and without load motion
compensation (Boaventura et al., Fig. 5), co-simulated with fmpy and plotted.

Wires dist/HydraulicForceController.fmu to dist/HydraulicActuator.fmu as
dist/HydraulicForceLoop.ssp does and steps both at 0.1 ms for 0.3 s. Prints
each run's final force and 2 % settling time, and writes the plot and the
data. Run it after scripts/main.sh (or scripts/build.sh) has written dist/:

    .venv/bin/python examples/force_step.py [OUT_DIR]    # default: the current folder
"""

import csv
import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

DIST = Path(__file__).resolve().parents[1] / "dist"
STEP = 1e-4  # s; the controller's sample_period must equal the communication step
STOP = 0.3  # s
FORCE = 100.0  # N, the reference step at t = 0

# (from FMU, output) -> (to FMU, input), as in dist/HydraulicForceLoop.ssp
WIRING = [
    ("ctrl", "valve_command", "plant", "valve_command"),
    ("plant", "force", "ctrl", "force_measured"),
    ("plant", "position", "ctrl", "position_measured"),
    ("plant", "velocity", "ctrl", "velocity_measured"),
    ("plant", "pressure_a", "ctrl", "pressure_a_measured"),
    ("plant", "pressure_b", "ctrl", "pressure_b_measured"),
]


class Fmu:
    """One FMU instantiated and initialised with real-valued parameters."""

    def __init__(self, name: str, instance: str, parameters: dict):
        path = DIST / f"{name}.fmu"
        if not path.exists():
            sys.exit(f"{path} is missing: run scripts/main.sh (or scripts/build.sh) first")
        md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=self.dir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance)
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        for k, v in parameters.items():
            self.set(k, v)
        self.slave.exitInitializationMode()

    def get(self, name: str) -> float:
        return self.slave.getReal([self.vr[name]])[0]

    def set(self, name: str, value: float) -> None:
        self.slave.setReal([self.vr[name]], [float(value)])

    def free(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def force_step(compensation_gain: float):
    """Time [s] and the cylinder's force [N] at every communication point."""
    fmus = {"ctrl": Fmu("HydraulicForceController", "ctrl",
                        {"compensation_gain": compensation_gain, "sample_period": STEP}),
            "plant": Fmu("HydraulicActuator", "plant", {})}
    n = int(round(STOP / STEP))
    t = np.arange(n + 1) * STEP
    force = np.empty(n + 1)
    try:
        for k in range(n + 1):
            # Every input from the outputs at this communication point, then every FMU steps.
            fmus["ctrl"].set("force_reference", FORCE)
            values = [fmus[src].get(out) for src, out, _, _ in WIRING]
            for (_, _, dst, inp), v in zip(WIRING, values):
                fmus[dst].set(inp, v)
            force[k] = fmus["plant"].get("force")
            if k < n:
                for f in fmus.values():
                    f.slave.doStep(currentCommunicationPoint=t[k], communicationStepSize=STEP)
    finally:
        for f in fmus.values():
            f.free()
    return t, force


def settling_time(t, y, target, band=0.02):
    """First time after which y stays within band x target; None if it never does within the run."""
    outside = np.nonzero(np.abs(y - target) > band * abs(target))[0]
    if len(outside) == 0:
        return 0.0
    return None if outside[-1] + 1 >= len(t) else float(t[outside[-1] + 1])


def main(out_dir: str = ".") -> None:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    runs = {"compensated": force_step(1.0), "not compensated": force_step(0.0)}
    t = runs["compensated"][0]
    for label, (_, f) in runs.items():
        ts = settling_time(t, f, FORCE)
        print(f"{label}: final force {f[-1]:.2f} N, 2 % settling time "
              + (f"{ts * 1e3:.1f} ms" if ts is not None else f"more than the {STOP:g} s run"))
    with open(out / "force_step.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["time_s", "reference_N", "compensated_N", "not_compensated_N"])
        w.writerows(zip(t, np.full_like(t, FORCE), runs["compensated"][1], runs["not compensated"][1]))
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.plot(t, np.full_like(t, FORCE), "r-", lw=1, label="reference")
    ax.plot(t, runs["not compensated"][1], "k--", label="not compensated")
    ax.plot(t, runs["compensated"][1], "b-.", label="compensated")
    ax.set(xlabel="time [s]", ylabel="force [N]", title="100 N force step, hydraulic cylinder, 50 kg load")
    ax.grid(True)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(out / "force_step.png", dpi=120)
    print(f"wrote {out / 'force_step.png'} and {out / 'force_step.csv'}")


if __name__ == "__main__":
    main(*sys.argv[1:2])

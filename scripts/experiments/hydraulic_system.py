"""The hydraulic system kit in closed loop, with our runner on the packaged
systems (docs/model-reference.md, HydraulicCylinder, LoadMass,
HydraulicPowerUnit):

1. dist/CylinderOnLoad.ssp against dist/HydraulicForceLoop.ssp: the E2
   force step on a HydraulicCylinder driving a LoadMass through its rod
   port, and on HydraulicActuator, Gauss-Seidel at 0.2, 0.1 and 0.05 ms;
   the largest difference of each signal as a fraction of its range, and
   the order it shrinks with.
2. dist/HydraulicForceLoopOnPowerUnit.ssp: the E2 step on the default power
   unit (10 l/min pump, 0.5 l accumulator) and with a 0.05 l accumulator,
   beside the ideal 160 bar supply: 2 % settling times, supply pressure.
3. A large motion: a 1 kN step that runs the load into the end stop at
   x = L, on a 2 l/min pump (less than the valve passes at full opening),
   with the 0.5 l and the 0.05 l accumulator: the supply pressure sags
   while the piston moves and recovers once it stands at the stop.

Writes hydraulic_system.{png,csv} into the report folder and prints lines
starting with "system:". Usage: hydraulic_system.py RUNNER DIST OUT_DIR
"""

import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from cosim import step_metrics  # noqa: E402
from report_figure import save as save_figure  # noqa: E402

SMALL_ACCUMULATOR = 5e-5  # m3: 0.05 l, a tenth of the default
SMALL_PUMP = 3.3333e-5  # m3/s: 2 l/min
LARGE_STEP = 1000.0  # N


def run(runner: str, ssp: Path, record: list[str], *extra: str) -> dict[str, np.ndarray]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run.csv"
        subprocess.run([runner, "run", str(ssp), "--record", ",".join(record), "--out", str(out), *extra],
                       check=True, capture_output=True, text=True)
        header = out.read_text().splitlines()[0].split(",")
        data = np.loadtxt(out, delimiter=",", skiprows=1)
    return {h: data[:, i] for i, h in enumerate(header)}


def cylinder_on_load(runner: str, dist: Path) -> dict:
    """Largest difference / range per signal at each step, Gauss-Seidel."""
    pairs = [("cylinder.piston_force", "plant.force"), ("load.position", "plant.position"),
             ("load.velocity", "plant.velocity"), ("cylinder.pressure_a", "plant.pressure_a"),
             ("cylinder.pressure_b", "plant.pressure_b"), ("ctrl.valve_command", "ctrl.valve_command")]
    errors, runs = {}, {}
    for h in (2e-4, 1e-4, 5e-5):
        gs = ("--order", "gauss-seidel", "--step", str(h))
        split = run(runner, dist / "CylinderOnLoad.ssp", [a for a, _ in pairs], *gs)
        whole = run(runner, dist / "HydraulicForceLoop.ssp", [b for _, b in pairs], *gs)
        errors[h] = {b: float(np.max(np.abs(split[a] - whole[b])) / np.ptp(whole[b])) for a, b in pairs}
        runs[h] = (split, whole)
    return {"errors": errors, "runs": runs}


def power_unit_runs(runner: str, dist: Path) -> dict:
    record = ["plant.force", "plant.position", "plant.supply_flow", "supply.supply_pressure",
              "supply.accumulator_oil_volume"]
    small = f"supply.accumulator_volume={SMALL_ACCUMULATOR}"
    large = [f"reference.amplitude={LARGE_STEP}", f"supply.pump_flow={SMALL_PUMP}"]
    ssp = dist / "HydraulicForceLoopOnPowerUnit.ssp"
    return {
        "ideal": run(runner, dist / "HydraulicForceLoop.ssp", ["plant.force", "plant.position"]),
        "default unit": run(runner, ssp, record),
        "0.05 l accumulator": run(runner, ssp, record, "--set", small),
        "1 kN, 2 l/min, 0.5 l": run(runner, ssp, record, "--set", ",".join(large)),
        "1 kN, 2 l/min, 0.05 l": run(runner, ssp, record, "--set", ",".join(large + [small])),
    }


def report_cylinder(c: dict) -> None:
    e = c["errors"]
    for s in e[1e-4]:
        order = np.log2([e[2e-4][s] / e[1e-4][s], e[1e-4][s] / e[5e-5][s]])
        print(f"system: CylinderOnLoad vs HydraulicForceLoop, {s}: max difference / range "
              f"{e[2e-4][s]:.2e}, {e[1e-4][s]:.2e}, {e[5e-5][s]:.2e} at 0.2, 0.1, 0.05 ms "
              f"(order {order[0]:.2f}, {order[1]:.2f})")
    worst = max(e[1e-4].values())
    print(f"system: CylinderOnLoad reproduces HydraulicActuator within {worst:.2%} of each signal's range at 0.1 ms "
          f"(criterion 1 %): {'holds' if worst <= 0.01 else 'FAILS'}")


def report_power_unit(r: dict) -> dict:
    settle = {}
    for name in ("ideal", "default unit", "0.05 l accumulator"):
        m = step_metrics(r[name]["time"], r[name]["plant.force"], 0.0, 100.0)
        settle[name] = m["settling_time"]
        sag = ""
        if "supply.supply_pressure" in r[name]:
            p = r[name]["supply.supply_pressure"]
            sag = f", supply {p[0] / 1e5:.2f} bar at start, lowest {p.min() / 1e5:.2f} bar"
        print(f"system: E2 on {name}: 2 % settling {m['settling_time'] * 1e3:.1f} ms, "
              f"overshoot {m['overshoot']:.1%}{sag}")
    for name in ("default unit", "0.05 l accumulator"):
        ratio = settle[name] / settle["ideal"]
        print(f"system: E2 settling on the {name} / ideal supply = {ratio:.3f} (criterion within 10 %): "
              f"{'holds' if abs(ratio - 1) <= 0.1 else 'FAILS'}")
    for name in ("1 kN, 2 l/min, 0.5 l", "1 kN, 2 l/min, 0.05 l"):
        d = r[name]
        p, x = d["supply.supply_pressure"], d["plant.position"]
        at_stop = d["time"][np.argmax(x >= 0.08)]
        print(f"system: large motion ({name}): supply {p[0] / 1e5:.2f} bar, sags to {p.min() / 1e5:.2f} bar "
              f"at {d['time'][p.argmin()] * 1e3:.0f} ms; the piston reaches the stop at {at_stop * 1e3:.0f} ms; "
              f"{p[-1] / 1e5:.2f} bar at {d['time'][-1]:.1f} s; peak demand "
              f"{d['plant.supply_flow'].max() * 6e4:.2f} l/min")
    return settle


def figure(c: dict, r: dict, out: Path) -> None:
    fig, ax = plt.subplots(2, 3, figsize=(15, 7.5))
    split, whole = c["runs"][1e-4]
    t = whole["time"] * 1e3
    ax[0, 0].plot(t, whole["plant.force"], label="HydraulicActuator")
    ax[0, 0].plot(t, split["cylinder.piston_force"], "--", label="HydraulicCylinder + LoadMass")
    ax[0, 0].set(title="E2 step, Gauss-Seidel, 0.1 ms", xlabel="t [ms]", ylabel="force [N]")
    ax[0, 0].legend()
    for h, (s, w) in c["runs"].items():
        ax[1, 0].plot(w["time"] * 1e3, s["cylinder.piston_force"] - w["plant.force"], label=f"{h * 1e3:g} ms")
    ax[1, 0].set(title="force difference: split - whole", xlabel="t [ms]", ylabel="N")
    ax[1, 0].legend(title="step")
    for name, d in r.items():
        if not name.startswith("1 kN"):
            ax[0, 1].plot(d["time"] * 1e3, d["plant.force"], label=name)
            if "supply.supply_pressure" in d:
                ax[1, 1].plot(d["time"] * 1e3, d["supply.supply_pressure"] / 1e5, label=name)
    ax[0, 1].set(title="E2 step on a power unit", xlabel="t [ms]", ylabel="force [N]", xlim=(0, 60))
    ax[0, 1].legend()
    ax[1, 1].set(title="supply pressure", xlabel="t [ms]", ylabel="bar")
    ax[1, 1].legend()
    for name, d in r.items():
        if name.startswith("1 kN"):
            ax[0, 2].plot(d["time"] * 1e3, d["plant.position"] * 1e3, label=name)
            ax[1, 2].plot(d["time"] * 1e3, d["supply.supply_pressure"] / 1e5, label=name)
    ax[0, 2].axhline(80, color="grey", lw=0.8, ls=":")
    ax[0, 2].set(title="1 kN step into the end stop (x = 80 mm)", xlabel="t [ms]", ylabel="position [mm]")
    ax[0, 2].legend()
    ax[1, 2].set(title="supply pressure sags while the piston moves", xlabel="t [ms]", ylabel="bar")
    ax[1, 2].legend()
    for a in ax.flat:
        a.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out / "hydraulic_system.png", dpi=110)
    plt.close(fig)


def write_csv(r: dict, out: Path) -> None:
    rows = ["case,time,force,position,supply_pressure"]
    for name, d in r.items():
        p = d.get("supply.supply_pressure", np.full_like(d["time"], 16e6))
        rows += [f"{name},{t:.6g},{f:.10g},{x:.10g},{q:.10g}"
                 for t, f, x, q in zip(d["time"], d["plant.force"], d["plant.position"], p)]
    (out / "hydraulic_system.csv").write_text("\n".join(rows) + "\n")


def main(runner: str, dist: str, out_dir: str) -> None:
    out, dist_path = Path(out_dir), Path(dist)
    out.mkdir(parents=True, exist_ok=True)
    c = cylinder_on_load(runner, dist_path)
    report_cylinder(c)
    r = power_unit_runs(runner, dist_path)
    report_power_unit(r)
    figure(c, r, out)
    write_csv(r, out)


if __name__ == "__main__":
    main(*sys.argv[1:4])

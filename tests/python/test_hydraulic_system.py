"""The hydraulic system kit in closed loop (dist/CylinderOnLoad.ssp and
dist/HydraulicForceLoopOnPowerUnit.ssp), against independent references:

* CylinderOnLoad (HydraulicCylinder's rod port driving a LoadMass) against
  HydraulicForceLoop (HydraulicActuator: the same equations as one system),
  Gauss-Seidel: within 1 % of each signal's range at a 0.1 ms step, the
  difference halving with the step (first order: the coupling's one-step
  lag), in our runner and in fmpy (cosim.py's Gauss-Seidel loop);
* the E2 loop on the default power unit settles as on the ideal supply
  (2 % settling time, computed here from the recorded force, within 10 %);
* a large motion on a small pump: the supply sags while the piston moves,
  more with a smaller accumulator, and the oil the accumulator gives is the
  flow balance the runner recorded (independent of the unit's equations:
  the demand minus the pump flow plus the relief flow, integrated).
"""

import subprocess
import sys

import numpy as np
import pytest

from conftest import DIST, ROOT
from test_three_masters import System, compare

sys.path.insert(0, str(ROOT / "scripts" / "experiments"))
from cosim import Loop, Slave  # noqa: E402

BINARY = ROOT / "target" / "release" / "actuator-fmus"
# (CylinderOnLoad signal, HydraulicForceLoop signal)
PAIRS = [("cylinder.piston_force", "plant.force"), ("load.position", "plant.position"),
         ("load.velocity", "plant.velocity"), ("cylinder.pressure_a", "plant.pressure_a"),
         ("cylinder.pressure_b", "plant.pressure_b"), ("ctrl.valve_command", "ctrl.valve_command")]


def runner(ssp, record, tmp_path, *extra):
    if not BINARY.exists():
        pytest.fail(f"{BINARY} missing: run scripts/build.sh")
    out = tmp_path / f"{ssp}.csv".replace("/", "_")
    r = subprocess.run([str(BINARY), "run", str(DIST / f"{ssp}.ssp"), "--record", ",".join(record),
                        "--out", str(out), *extra], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    header = out.read_text().splitlines()[0].split(",")
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    return {h: data[:, i] for i, h in enumerate(header)}


def differences(split, whole):
    return {b: float(np.max(np.abs(split[a] - whole[b])) / np.ptp(whole[b])) for a, b in PAIRS}


def test_cylinder_on_load_reproduces_the_actuator_in_gauss_seidel(tmp_path):
    errors = {}
    for h in (2e-4, 1e-4, 5e-5):
        gs = ("--order", "gauss-seidel", "--step", str(h))
        split = runner("CylinderOnLoad", [a for a, _ in PAIRS], tmp_path, *gs)
        whole = runner("HydraulicForceLoop", [b for _, b in PAIRS], tmp_path, *gs)
        errors[h] = differences(split, whole)
    for s in errors[1e-4]:
        e = [errors[h][s] for h in (2e-4, 1e-4, 5e-5)]
        order = np.log2([e[0] / e[1], e[1] / e[2]])
        print(f"{s}: {e[0]:.2e} {e[1]:.2e} {e[2]:.2e} of range at 0.2, 0.1, 0.05 ms; order {order}")
        assert e[1] <= 0.01, (s, e)
        assert np.all(order > 0.8), (s, e, order)  # first order: the coupling's lag


def fmpy_gauss_seidel(name, tmp_path, record):
    system = System(DIST / f"{name}.ssp", tmp_path / name)
    slaves = {}
    try:
        for c, (fmu, _, values) in system.components.items():
            slaves[c] = Slave(str(fmu), c, values)
        loop = Loop(slaves=slaves, connections=system.connections, order="gauss-seidel")
        return loop.run(system.stop, system.step, [tuple(s.split(".", 1)) for s in record])
    finally:
        for s in slaves.values():
            s.free()


def test_cylinder_on_load_in_fmpy(tmp_path):
    (tmp_path / "CylinderOnLoad").mkdir()
    (tmp_path / "HydraulicForceLoop").mkdir()
    split = fmpy_gauss_seidel("CylinderOnLoad", tmp_path, [a for a, _ in PAIRS])
    whole = fmpy_gauss_seidel("HydraulicForceLoop", tmp_path, [b for _, b in PAIRS])
    worst = differences(split, whole)
    print("fmpy, Gauss-Seidel, 0.1 ms: CylinderOnLoad vs HydraulicForceLoop:", worst)
    assert max(worst.values()) <= 0.01, worst
    # fmpy's loop and our runner are the same Gauss-Seidel master.
    ours = runner("CylinderOnLoad", [a for a, _ in PAIRS], tmp_path, "--order", "gauss-seidel")
    agree = compare("CylinderOnLoad fmpy vs runner, Gauss-Seidel", split["time"], split, ours["time"], ours,
                    [a for a, _ in PAIRS])
    assert max(agree.values()) <= 1e-9, agree


def settling_time(t, y, final, band=0.02):
    """The last time |y/final - 1| > band, plus one sample."""
    outside = np.nonzero(np.abs(y / final - 1.0) > band)[0]
    return t[outside[-1] + 1]


def test_e2_on_the_default_power_unit_settles_as_on_the_ideal_supply(tmp_path):
    ideal = runner("HydraulicForceLoop", ["plant.force"], tmp_path)
    unit = runner("HydraulicForceLoopOnPowerUnit", ["plant.force", "supply.supply_pressure"], tmp_path)
    t_ideal = settling_time(ideal["time"], ideal["plant.force"], 100.0)
    t_unit = settling_time(unit["time"], unit["plant.force"], 100.0)
    p = unit["supply.supply_pressure"]
    print(f"2 % settling: ideal {t_ideal * 1e3:.1f} ms, power unit {t_unit * 1e3:.1f} ms; "
          f"supply {p[0] / 1e5:.2f} .. {p.min() / 1e5:.2f} bar")
    assert abs(t_unit / t_ideal - 1) <= 0.1
    # The pump delivers more than the valve draws: the relief valve holds the
    # pressure near p_relief + (Q_pump - Q_demand) / K_r.
    assert p[0] == pytest.approx(16e6 + 1.6667e-4 / 1e-9, rel=1e-9)
    assert 16e6 < p.min() < p[0]


def test_a_large_motion_on_a_small_pump_makes_the_supply_sag(tmp_path):
    record = ["plant.position", "plant.supply_flow", "supply.supply_pressure", "supply.relief_flow",
              "supply.accumulator_oil_volume"]
    pump = 3.3333e-5
    runs = {}
    for v0 in (5e-4, 5e-5):
        runs[v0] = runner("HydraulicForceLoopOnPowerUnit", record, tmp_path, "--set",
                          f"reference.amplitude=1000,supply.pump_flow={pump},supply.accumulator_volume={v0}")
    sags = {}
    for v0, d in runs.items():
        t, p = d["time"], d["supply.supply_pressure"]
        sags[v0] = p[0] - p.min()
        assert d["plant.position"].max() > 0.0799  # ran into the stop at x = L = 0.08 m
        assert abs(p[-1] - p[0]) < 0.1e5  # recovered at the stop
        # Oil given by the accumulator = integral of (demand - pump + relief),
        # less what the line's oil gives by decompressing (V_line / beta dp).
        k = int(np.argmin(p))
        # The unit holds each step's demand (Jacobi: read at the step's
        # start), so the demand integrates as a left sum; the relief flow,
        # a function of the pressure, by the trapezoidal rule.
        h = t[1] - t[0]
        delivered = np.sum(d["plant.supply_flow"][:k]) * h
        relieved = np.trapezoid(d["supply.relief_flow"][: k + 1], t[: k + 1])
        line = 1e-4 / 1.3e9 * (p[0] - p[k])  # V_line / beta dp
        given = delivered + relieved - pump * t[k] - line
        drained = d["supply.accumulator_oil_volume"][0] - d["supply.accumulator_oil_volume"][k]
        print(f"V_0 = {v0 * 1e3:g} l: supply {p[0] / 1e5:.2f} -> {p.min() / 1e5:.2f} bar; accumulator gave "
              f"{drained * 1e6:.3f} cm3, flow balance {given * 1e6:.3f} cm3")
        assert drained == pytest.approx(given, rel=5e-3)
    assert sags[5e-4] > 2e5  # visible: bar, not millibar
    assert sags[5e-5] > 5 * sags[5e-4]

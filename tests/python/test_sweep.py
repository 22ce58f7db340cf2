"""`actuator-fmus sweep`: every metric of every design equals the value
numpy computes, independently, from the signals `actuator-fmus run`
records for that design (same --set values), following the definitions
in tools/src/runner/metrics.rs: on the SEA loop (reference step at 0.05 s,
so step times, rise and settling are measured from it) and on the
hydraulic force loop (step at t = 0, reference constant)."""

import csv
import io
import subprocess

import numpy as np
import pytest

from conftest import DIST, ROOT

RUNNER = ROOT / "target" / "release" / "actuator-fmus"

CASES = {
    "SeaImpedanceLoop": {
        "vary": ["ctrl.natural_frequency=12,18", "ctrl.gain_scale=0.7,1.3"],
        "stop": "0.4",
        "metrics": [
            "os=overshoot(plant.joint_angle,reference.signal)",
            "tr=rise_time(plant.joint_angle,reference.signal)",
            "ts=settling_time(plant.joint_angle,reference.signal)",
            "ok=settled(plant.joint_angle,reference.signal)",
            "ts_own=settling_time(plant.joint_angle)",
            "os_own=overshoot(plant.joint_angle)",
            "rms=rms_error(plant.joint_angle,reference.signal)",
            "peak_i=peak(ctrl.motor_current)",
            "min_tau=min(plant.spring_torque)",
            "max_q=max(plant.joint_angle)",
            "q_end=final(plant.joint_angle)",
        ],
    },
    "HydraulicForceLoop": {
        "vary": ["ctrl.compensation_gain=0.5,1", "plant.load_mass=40"],
        "stop": "0.3",
        "metrics": [
            "os=overshoot(plant.force,reference.signal)",
            "tr=rise_time(plant.force,reference.signal)",
            "ts=settling_time(plant.force,reference.signal)",
            "ok=settled(plant.force,reference.signal)",
            "rms=rms_error(plant.force,reference.signal)",
            "peak_u=peak(ctrl.valve_command)",
            "f_end=final(plant.force)",
        ],
    },
}


def numpy_metric(kind, t, y, r):
    """The metric as metrics.rs defines it, in numpy."""
    if kind == "final":
        return y[-1]
    if kind == "peak":
        return np.max(np.abs(y))
    if kind == "max":
        return np.max(y)
    if kind == "min":
        return np.min(y)
    if kind == "rms_error":
        return np.sqrt(np.mean((y - r) ** 2))
    target = y[-1] if r is None else r[-1]
    d = target - y[0]
    changed = np.flatnonzero(r != r[0]) if r is not None else np.array([], dtype=int)
    t_step = t[changed[0]] if changed.size else t[0]
    band = 0.02 * abs(d)
    if kind == "overshoot":
        return max(0.0, np.max((y - target) / d))
    if kind == "rise_time":
        frac = (y - y[0]) / d
        return t[np.argmax(frac >= 0.9)] - t[np.argmax(frac >= 0.1)]
    inside = np.abs(y - target) <= band
    if kind == "settled":
        return 1.0 if inside[-1] else 0.0
    if kind == "settling_time":
        out = np.flatnonzero(~inside)
        if out.size == 0:
            return 0.0
        k = out[-1]
        return max(0.0, (t[k + 1] if k + 1 < len(t) else t[k]) - t_step)
    raise ValueError(kind)


def parse_metric(text):
    name, expr = text.split("=", 1)
    kind, args = expr[:-1].split("(")
    args = args.split(",")
    return name, kind, args[0], args[1] if len(args) > 1 else None


@pytest.mark.parametrize("name", sorted(CASES))
def test_sweep_metrics_equal_numpy_on_the_recorded_signals(name):
    if not RUNNER.exists():
        pytest.fail(f"{RUNNER} is missing: run scripts/build.sh first")
    case = CASES[name]
    ssp = str(DIST / f"{name}.ssp")
    args = [str(RUNNER), "sweep", ssp, "--stop", case["stop"]]
    for v in case["vary"]:
        args += ["--vary", v]
    for m in case["metrics"]:
        args += ["--metric", m]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    assert len(rows) == np.prod([len(v.split("=")[1].split(",")) for v in case["vary"]])
    varied = [v.split("=")[0] for v in case["vary"]]
    metrics = [parse_metric(m) for m in case["metrics"]]
    signals = sorted({s for _, _, y, r in metrics for s in (y, r) if s})
    checked = 0
    for row in rows:
        assert row["error"] == "", row
        sets = ",".join(f"{v}={row[v]}" for v in varied)
        rec = subprocess.run([str(RUNNER), "run", ssp, "--stop", case["stop"], "--set", sets,
                              "--record", ",".join(signals)], check=True, capture_output=True, text=True).stdout
        data = np.genfromtxt(io.StringIO(rec), delimiter=",", names=True)
        t = data["time"]
        col = {s: data[s.replace(".", "")] for s in signals}
        for mname, kind, y, r in metrics:
            expected = numpy_metric(kind, t, col[y], col[r] if r else None)
            got = float(row[mname])
            assert np.isfinite(expected), (name, mname)
            assert got == pytest.approx(expected, rel=1e-12, abs=1e-12), (name, row["design"], mname, got, expected)
            checked += 1
    assert checked == len(rows) * len(metrics)
    # The designs differ in what the metrics see.
    assert len({row["os"] for row in rows}) == len(rows)

"""The HydraulicActuator equations (src/physics/hydraulic.rs, docs/model-reference.md)
written out in Python for scipy, with the parameters read from the FMU's
modelDescription.xml, and an fmpy driver for the FMU itself. Used by
work_precision.py and compare_masters.py."""

from __future__ import annotations

import math
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[2]
FMU = ROOT / "dist" / "HydraulicActuator.fmu"

CAVITATION_PRESSURE = -1e5
FLOW_REGULARISATION_DP = 1e5
STOP_STIFFNESS = 1e8
STOP_DAMPING_RATIO = 0.7

# The open-loop scenario of tests/hydraulic_accuracy.rs: valve steps both
# ways under a 200 N external force, 0.2 s. (t_start, valve_command).
SCENARIO = [(0.0, 0.3), (0.05, -0.3), (0.1, 0.05)]
STOP = 0.2
EXTERNAL_FORCE = 200.0


def parameters(fmu=FMU) -> dict:
    md = read_model_description(str(fmu))
    return {v.name: float(v.start) for v in md.modelVariables
            if v.causality in ("parameter", "input") and v.type == "Real" and v.start is not None}


class Model:
    def __init__(self, p: dict):
        self.p = p
        self.aa = math.pi * p["piston_diameter"] ** 2 / 4
        self.ab = math.pi * (p["piston_diameter"] ** 2 - p["rod_diameter"] ** 2) / 4
        self.kv = p["nominal_flow"] / math.sqrt(p["nominal_pressure_drop"])
        self.c_stop = 2 * STOP_DAMPING_RATIO * math.sqrt(STOP_STIFFNESS * p["load_mass"])

    def initial_state(self) -> np.ndarray:
        pb = self.p["pressure_b_start"]
        return np.array([0.0, 0.0, self.ab / self.aa * pb, pb, self.p["position_start"], 0.0])

    def force(self, s) -> float:
        return self.aa * s[2] - self.ab * s[3]

    @staticmethod
    def ssqrt(dp):
        return dp / math.sqrt(math.sqrt(dp * dp + FLOW_REGULARISATION_DP ** 2))

    def rhs(self, t, s, u, f_ext):
        p = self.p
        xs, vs, pa, pb, x, v = s
        wv, dv = p["valve_natural_frequency"], p["valve_damping"]
        cmd = min(max(u, -1.0), 1.0)
        dxs, dvs = vs, wv * wv * (cmd - xs) - 2 * dv * wv * vs
        if (xs >= 1 and vs >= 0 and dvs > 0) or (xs <= -1 and vs <= 0 and dvs < 0):
            dxs = dvs = 0.0
        xc = min(max(xs, -1.0), 1.0)
        k = self.kv * xc
        ps, pt = p["supply_pressure"], p["tank_pressure"]
        if xc >= 0:
            qa, qb = k * self.ssqrt(ps - pa), k * self.ssqrt(pb - pt)
        else:
            qa, qb = k * self.ssqrt(pa - pt), k * self.ssqrt(ps - pb)
        va = p["dead_volume_a"] + self.aa * x
        vb = p["dead_volume_b"] + self.ab * (p["stroke"] - x)
        beta = p["bulk_modulus"]
        dpa = beta / va * (qa - self.aa * v)
        dpb = beta / vb * (-qb + self.ab * v)
        if pa <= CAVITATION_PRESSURE and dpa < 0:
            dpa = 0.0
        if pb <= CAVITATION_PRESSURE and dpb < 0:
            dpb = 0.0
        if x < 0:
            stop = max(-STOP_STIFFNESS * x - self.c_stop * v, 0.0)
        elif x > p["stroke"]:
            stop = min(-STOP_STIFFNESS * (x - p["stroke"]) - self.c_stop * v, 0.0)
        else:
            stop = 0.0
        f = self.aa * pa - self.ab * pb
        spring = p["load_stiffness"] * (x - p["position_start"])
        dvdt = (f - p["load_damping"] * v - spring + f_ext + stop) / p["load_mass"]
        return [dxs, dvs, dpa, dpb, v, dvdt]


# Absolute tolerance scale per state: spool, spool velocity, p_a, p_b, x, v.
SCALE = np.array([1.0, 1e3, 1e7, 1e7, 0.1, 1.0])


def solve_scipy(model: Model, times: np.ndarray, rtol: float, method="Radau", scenario=SCENARIO,
                stop=STOP, f_ext=EXTERNAL_FORCE) -> np.ndarray:
    """Force at `times`, integrating piecewise between the valve steps."""
    from scipy.integrate import solve_ivp

    s = model.initial_state()
    forces = np.full(len(times), np.nan)
    edges = [t for t, _ in scenario] + [stop]
    for (t0, u), t1 in zip(scenario, edges[1:]):
        m = (times >= t0 - 1e-12) & (times < t1 - 1e-12)
        t_eval = np.append(np.clip(times[m], t0, t1), t1)
        r = solve_ivp(model.rhs, (t0, t1), s, method=method, t_eval=t_eval, args=(u, f_ext),
                      rtol=rtol, atol=rtol * SCALE)
        if not r.success:
            raise RuntimeError(r.message)
        forces[m] = (model.aa * r.y[2] - model.ab * r.y[3])[:-1]
        s = r.y[:, -1]
    last = np.abs(times - stop) < 1e-12
    forces[last] = model.force(s)
    return forces


def valve(t: float, scenario=SCENARIO) -> float:
    u = scenario[0][1]
    for t0, v in scenario:
        if t >= t0 - 1e-12:
            u = v
    return u


class FmpyActuator:
    """The FMU through fmpy's FMU2Slave (extracted once)."""

    def __init__(self, fmu=FMU):
        self.md = read_model_description(str(fmu))
        self.dir = extract(str(fmu), unzipdir=tempfile.mkdtemp(prefix="hyd-"))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def run(self, h: float, tolerance: float | None, scenario=SCENARIO, stop=STOP,
            f_ext=EXTERNAL_FORCE) -> tuple[np.ndarray, np.ndarray, float]:
        """(times, force, wall seconds of instantiate..terminate)."""
        n = int(round(stop / h))
        forces = np.empty(n + 1)
        vr_u, vr_f, vr_fx = self.vr["valve_command"], self.vr["force"], self.vr["external_force"]
        t_wall = time.perf_counter()
        fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                        modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="h")
        fmu.instantiate()
        fmu.setupExperiment(tolerance=tolerance, startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.setReal([vr_fx], [f_ext])
        forces[0] = fmu.getReal([vr_f])[0]
        for k in range(n):
            t = k * h
            fmu.setReal([vr_u], [valve(t, scenario)])
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            forces[k + 1] = fmu.getReal([vr_f])[0]
        fmu.terminate()
        fmu.freeInstance()
        wall = time.perf_counter() - t_wall
        return np.arange(n + 1) * h, forces, wall

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)

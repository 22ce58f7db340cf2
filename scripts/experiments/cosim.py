"""A small fixed-step co-simulation master on fmpy's FMU2Slave, used by the
experiments and the tests: FMUs by path, parameters by name, connections
output -> input, Jacobi order (every FMU reads the others' outputs at the
start of a step, then all step) or Gauss-Seidel order (in the order of
`slaves`, each FMU reads its inputs just before it steps, so it sees the
outputs of the FMUs before it at the end of the step)."""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass, field

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


class Slave:
    """One instantiated, initialised FMU."""

    def __init__(self, path: str, name: str, params: dict | None = None, start_time: float = 0.0):
        self.md = read_model_description(path)
        self.dir = extract(path, unzipdir=tempfile.mkdtemp(prefix=f"{name}-"))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=start_time)
        self.fmu.enterInitializationMode()
        for k, v in (params or {}).items():
            self.set(k, v)
        self.fmu.exitInitializationMode()

    def _var(self, name):
        if name not in self.vars:
            raise KeyError(f"{self.md.modelName} has no variable {name!r}")
        return self.vars[name]

    def set(self, name: str, value) -> None:
        v = self._var(name)
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        else:
            raise TypeError(f"{name}: {v.type} not supported")

    def get(self, name: str) -> float:
        v = self._var(name)
        if v.type == "Real":
            return self.fmu.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([v.valueReference])[0]
        return float(self.fmu.getBoolean([v.valueReference])[0])

    def free(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


@dataclass
class Loop:
    """FMUs and the connections between them: (src, output, dst, input)."""

    slaves: dict[str, Slave]
    connections: list[tuple[str, str, str, str]]
    drive: list = field(default_factory=list)  # callables t -> [(slave, input, value)]
    order: str = "jacobi"  # or "gauss-seidel"

    def run(self, t_end: float, h: float, record: list[tuple[str, str]]) -> dict[str, np.ndarray]:
        n = int(round(t_end / h))
        out = {f"{s}.{v}": np.empty(n + 1) for s, v in record}
        out["time"] = np.arange(n + 1) * h
        for k in range(n + 1):
            t = k * h
            for f in self.drive:
                for s, var, value in f(t):
                    self.slaves[s].set(var, value)
            if self.order == "jacobi":
                self._pass_outputs()
            for s, v in record:
                out[f"{s}.{v}"][k] = self.slaves[s].get(v)
            if k < n:
                for name, slave in self.slaves.items():
                    if self.order != "jacobi":
                        self._pass_outputs(to=name)
                    slave.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        return out

    def _pass_outputs(self, to: str | None = None) -> None:
        """Set connected inputs (of slave `to` only, if given) from the outputs now."""
        wired = [c for c in self.connections if to is None or c[2] == to]
        values = [self.slaves[src].get(o) for src, o, _, _ in wired]
        for (_, _, dst, i), value in zip(wired, values):
            self.slaves[dst].set(i, value)

    def free(self) -> None:
        for s in self.slaves.values():
            s.free()


SEA_CONNECTIONS = [
    ("ctrl", "motor_current", "plant", "motor_current"),
    ("plant", "joint_angle", "ctrl", "joint_angle_measured"),
    ("plant", "spring_torque", "ctrl", "spring_torque_measured"),
]


def sea_loop(dist: str, ctrl_params: dict | None = None, plant_params: dict | None = None) -> Loop:
    """SeaImpedanceController + SeaPlant wired as in seed 002 Fig. 3."""
    return Loop(
        slaves={
            "ctrl": Slave(f"{dist}/SeaImpedanceController.fmu", "ctrl", ctrl_params),
            "plant": Slave(f"{dist}/SeaPlant.fmu", "plant", plant_params),
        },
        connections=SEA_CONNECTIONS,
    )


def step_input(slave: str, var: str, amplitude: float, t_step: float):
    return lambda t: [(slave, var, amplitude if t >= t_step - 1e-12 else 0.0)]


def step_metrics(t: np.ndarray, y: np.ndarray, t_step: float, final: float) -> dict:
    """Rise time 10-90 %, overshoot and 2 % settling time of a step applied at t_step."""
    m = t >= t_step
    tt, yy = t[m] - t_step, y[m] / final
    rise = tt[np.argmax(yy >= 0.9)] - tt[np.argmax(yy >= 0.1)]
    outside = np.nonzero(np.abs(yy - 1.0) > 0.02)[0]
    settle = tt[outside[-1] + 1] if len(outside) and outside[-1] + 1 < len(tt) else (0.0 if not len(outside) else np.inf)
    return {"rise_time": float(rise), "overshoot": float(max(yy.max() - 1.0, 0.0)), "settling_time": float(settle)}


HYDRAULIC_CONNECTIONS = [
    ("ctrl", "valve_command", "plant", "valve_command"),
    ("plant", "force", "ctrl", "force_measured"),
    ("plant", "position", "ctrl", "position_measured"),
    ("plant", "velocity", "ctrl", "velocity_measured"),
    ("plant", "pressure_a", "ctrl", "pressure_a_measured"),
    ("plant", "pressure_b", "ctrl", "pressure_b_measured"),
]

ELECTRIC_CONNECTIONS = [
    ("ctrl", "voltage", "plant", "voltage"),
    ("plant", "torque", "ctrl", "torque_measured"),
    ("plant", "angular_velocity", "ctrl", "velocity_measured"),
]


def hydraulic_loop(dist: str, ctrl_params: dict | None = None, plant_params: dict | None = None) -> Loop:
    """HydraulicForceController + HydraulicActuator (seed 000 Fig. 3 with H(10))."""
    return Loop(
        slaves={
            "ctrl": Slave(f"{dist}/HydraulicForceController.fmu", "ctrl", ctrl_params),
            "plant": Slave(f"{dist}/HydraulicActuator.fmu", "plant", plant_params),
        },
        connections=HYDRAULIC_CONNECTIONS,
    )


def electric_loop(dist: str, ctrl_params: dict | None = None, plant_params: dict | None = None) -> Loop:
    """ElectricTorqueController + ElectricActuator (seed 000 Fig. 4 with H(11))."""
    return Loop(
        slaves={
            "ctrl": Slave(f"{dist}/ElectricTorqueController.fmu", "ctrl", ctrl_params),
            "plant": Slave(f"{dist}/ElectricActuator.fmu", "plant", plant_params),
        },
        connections=ELECTRIC_CONNECTIONS,
    )


def force_step(kind: str, dist: str, amplitude: float, ctrl_params=None, plant_params=None, t_end=0.3, h=1e-4):
    """Closed-loop response to a reference step at t = 0: (recorded signals, controller figures)."""
    loop = (hydraulic_loop if kind == "hydraulic" else electric_loop)(dist, ctrl_params, plant_params)
    ref, meas = ("force_reference", "force") if kind == "hydraulic" else ("torque_reference", "torque")
    loop.drive.append(step_input("ctrl", ref, amplitude, 0.0))
    try:
        ctrl = loop.slaves["ctrl"]
        figures = {n: ctrl.get(n) for n in ("proportional_gain_used", "integral_gain_used", "derivative_gain_used",
                                            "derivative_filter_time_used", "phase_margin", "predicted_settling_time",
                                            "gain_margin", "gain_reduction_margin")}
        r = loop.run(t_end, h, [("plant", meas)])
    finally:
        loop.free()
    return r["time"], r[f"plant.{meas}"], figures


class Fmu:
    """One FMU extracted once, for the characterisation scripts' open-loop
    runs; `run` instantiates, sets, steps and records."""

    def __init__(self, path: str, tmp: str):
        self.md = read_model_description(path)
        self.dir = extract(path, unzipdir=tmp)
        self.var = {v.name: v for v in self.md.modelVariables}

    def run(self, params: dict, inputs, stop: float, step: float, outputs: list[str], every: int = 1,
            initial: bool = False):
        """Rows [t, *outputs] after every `every`-th step (and at t = 0 if `initial`);
        inputs(t) -> dict set before each step. Parameters are set as Real or, for
        Integer and Enumeration variables, as Integer."""
        s = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                      modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="c")
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for k, v in params.items():
            var = self.var[k]
            if var.type == "Real":
                s.setReal([var.valueReference], [float(v)])
            else:
                s.setInteger([var.valueReference], [int(v)])
        s.exitInitializationMode()
        out_vrs = [self.var[o].valueReference for o in outputs]
        rows = [[0.0] + s.getReal(out_vrs)] if initial else []
        n = int(round(stop / step))
        for i in range(n):
            t = i * step
            u = inputs(t)
            if u:
                s.setReal([self.var[k].valueReference for k in u], [float(x) for x in u.values()])
            s.doStep(t, step)
            if (i + 1) % every == 0 or i == n - 1:
                rows.append([t + step] + s.getReal(out_vrs))
        s.terminate()
        s.freeInstance()
        return np.array(rows)

    def steady(self, params: dict, inputs: dict, stop: float, step: float, outputs: list[str]):
        """Outputs at the end of a run with constant inputs."""
        return self.run(params, lambda t: inputs, stop, step, outputs, every=int(round(stop / step)))[-1, 1:]

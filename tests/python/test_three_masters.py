"""Each closed loop of dist/*.ssp gives the same outputs
in three independent FMI 2.0 masters:

(a) fmpy: the FMU2Slave master of scripts/experiments/cosim.py (`Loop`),
    wired from the SSP's components, parameter values and connections;
(b) our Rust runner, `actuator-fmus run SYSTEM.ssp --order jacobi`;
(c) libcosim (the Open Simulation Platform's C++ master) through libcosimpy,
    with its fixed-step algorithm.

All three run the FMUs carried in the .ssp archive, in Jacobi order at the
system's 0.1 ms step: every FMU reads the others' outputs at the
communication point, then all step. Every recorded sample (3001 or 5001 per
signal) must agree within REL_TOL of the signal's largest magnitude.

Why not fmpy's own `fmpy.ssp.simulation.simulate_ssp`: it ignores the
components' inline ParameterBindings (it only takes an external parameter
set), starts every connector at 0 instead of the FMUs' initial outputs, and
records each step's result under the time the step started, so it does not
simulate the system these files describe. Why libcosim is wired through its
API rather than `CosimExecution.from_ssp_file`: libcosim's SSP parser
aborts the process on `ssv:Enumeration` parameter values (ssp_parser.cpp,
`COSIM_PANIC()` in parse_parameter_set), which SSP 1.0 allows and our
systems use (`reference.shape`, `ctrl.gain_mode`); the test gives libcosim
the same components, values (enumerations, which libcosimc cannot set, are checked
to equal the FMUs' start values) and connections read from the same SystemStructure.ssd.
"""

import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd

from conftest import DIST, ROOT

sys.path.insert(0, str(ROOT / "scripts" / "experiments"))
from cosim import Loop, Slave  # noqa: E402

BINARY = ROOT / "target" / "release" / "actuator-fmus"

# Every system, with the signals compared: the plant's measured output, the
# controller's command and the reference.
RECORD = {
    "HydraulicForceLoop": ["plant.force", "plant.position", "ctrl.valve_command", "reference.signal"],
    "ElectricTorqueLoop": ["plant.torque", "plant.angular_velocity", "ctrl.voltage", "reference.signal"],
    "SeaImpedanceLoop": ["plant.joint_angle", "plant.spring_torque", "ctrl.motor_current", "reference.signal"],
}
# Same FMUs, same order, same floating-point operations: the masters differ
# only in how they pass doubles around, so agreement is to rounding.
REL_TOL = 1e-9  # observed: at most 5e-14, i.e. rounding


class System:
    """A SystemStructure.ssd read by fmpy, with its FMUs extracted."""

    def __init__(self, path, tmp_path):
        self.path = path
        ssd = read_ssd(str(path))
        self.stop = float(ssd.defaultExperiment.stopTime) if ssd.defaultExperiment else None
        self.components = {}  # name -> (fmu path, model description, {parameter: value})
        with zipfile.ZipFile(path) as z:
            for c in ssd.system.elements:
                fmu = tmp_path / f"{c.name}.fmu"
                fmu.write_bytes(z.read(c.source))
                md = read_model_description(str(fmu))
                variables = {v.name: v for v in md.modelVariables}
                values = {}
                for b in c.parameterBindings:
                    for p in b.parameterValues[0].parameters:
                        v = variables[p.name]
                        if p.type == "Enumeration":
                            values[p.name] = next(int(i.value) for i in v.declaredType.items if i.name == p.value)
                        elif p.type == "Real":
                            values[p.name] = float(p.value)
                        elif p.type == "Integer":
                            values[p.name] = int(p.value)
                        else:
                            values[p.name] = p.value in ("true", True)
                self.components[c.name] = (fmu, md, values)
        self.connections = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
                            for c in ssd.system.connections]


def stop_time(system):
    # ssd:DefaultExperiment stopTime; fmpy may not expose it on every version.
    with zipfile.ZipFile(system.path) as z:
        text = z.read("SystemStructure.ssd").decode()
    return float(text.split("<ssd:DefaultExperiment", 1)[1].split('stopTime="', 1)[1].split('"', 1)[0])


def run_fmpy(system, stop, h, record):
    slaves = {}
    try:
        for name, (fmu, _, values) in system.components.items():
            slaves[name] = Slave(str(fmu), name, values)
        loop = Loop(slaves=slaves, connections=system.connections)
        r = loop.run(stop, h, [tuple(s.split(".", 1)) for s in record])
    finally:
        for s in slaves.values():
            s.free()
    return r["time"], {s: r[s] for s in record}


def run_runner(ssp, record, tmp_path):
    if not BINARY.exists():
        pytest.fail(f"{BINARY} missing: run scripts/build.sh")
    out = tmp_path / "runner.csv"
    r = subprocess.run([str(BINARY), "run", str(ssp), "--order", "jacobi", "--record", ",".join(record),
                        "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(out) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    cols = {h: data[:, i] for i, h in enumerate(header)}
    return cols["time"], {s: cols[s] for s in record}


def run_libcosim(system, stop, h, record):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    step_ns = int(round(h * 1e9))
    ex = CosimExecution.from_step_size(step_size=step_ns)
    index, vrs = {}, {}
    for name, (fmu, md, values) in system.components.items():
        index[name] = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name=name))
        assert index[name] >= 0, name
        vrs[name] = {v.name: v for v in md.modelVariables}
        for p, value in values.items():
            v = vrs[name][p]
            if v.type == "Enumeration":
                # libcosimc has no setter for FMI enumerations (its integer
                # setter refuses them); the systems only bind them to their
                # start values, which libcosim's FMUs then have anyway.
                assert value == int(v.start), f"{name}.{p}: libcosim cannot set enumeration {value}"
                continue
            if v.type == "Real":
                ok = ex.real_initial_value(index[name], v.valueReference, value)
            elif v.type == "Integer":
                ok = ex.integer_initial_value(index[name], v.valueReference, value)
            else:
                ok = ex.boolean_initial_value(index[name], v.valueReference, value)
            assert ok, f"libcosim refused {name}.{p} = {value}"
    for src, o, dst, i in system.connections:
        # (libcosimpy returns libcosimc's status here: 0 = success)
        status = ex.connect_real_variables(index[src], vrs[src][o].valueReference,
                                           index[dst], vrs[dst][i].valueReference)
        assert status == 0, (src, o, dst, i)
    obs = CosimObserver.create_time_series(buffer_size=int(round(stop / h)) + 10)
    assert ex.add_observer(obs)
    for s in record:
        c, v = s.split(".", 1)
        assert obs.start_time_series(index[c], vrs[c][v].valueReference, CosimVariableType.REAL), s
    n = int(round(stop / h))
    assert ex.simulate_until(n * step_ns), "libcosim simulation failed"
    out, time = {}, None
    for s in record:
        c, v = s.split(".", 1)
        vr = vrs[c][v].valueReference
        # libcosimpy trims its sample arrays by counting step numbers equal
        # to 0, which drops one real sample (step 0) when all n + 1 are
        # there: read the last one on its own.
        t_ns, _, values = obs.time_series_real_samples(index[c], vr, 0, n + 1)
        assert len(values) == n, len(values)
        t_last, step_last, v_last = obs.time_series_real_samples(index[c], vr, n, 1)
        assert list(step_last) == [n]
        t = np.array(list(t_ns) + list(t_last)) * 1e-9
        values = list(values) + list(v_last)
        time = t if time is None else time
        assert np.array_equal(t, time)
        out[s] = np.array(values)
    return time, out


def libcosim_available():
    try:
        import libcosimpy.CosimExecution  # noqa: F401
    except Exception as e:  # noqa: BLE001 - any import failure means "not here"
        return f"libcosimpy cannot be imported: {e!r}"
    return None


def compare(name, t_a, a, t_b, b, record):
    """Largest sample difference per signal, relative to the signal's scale."""
    assert len(t_a) == len(t_b), f"{name}: {len(t_a)} vs {len(t_b)} samples"
    assert np.allclose(t_a, t_b, rtol=0, atol=1e-9), name
    worst = {}
    for s in record:
        scale = max(np.max(np.abs(a[s])), np.max(np.abs(b[s])), 1e-300)
        worst[s] = float(np.max(np.abs(a[s] - b[s])) / scale)
    return worst


@pytest.mark.parametrize("system_name", sorted(RECORD))
def test_three_masters_agree(system_name, tmp_path):
    ssp = DIST / f"{system_name}.ssp"
    if not ssp.exists():
        pytest.fail(f"{ssp} missing: run scripts/build.sh")
    record = RECORD[system_name]
    system = System(ssp, tmp_path)
    stop, h = stop_time(system), 1e-4

    t_py, py = run_fmpy(system, stop, h, record)
    t_rs, rs = run_runner(ssp, record, tmp_path)
    assert len(t_py) == int(round(stop / h)) + 1
    for s in record:
        assert np.all(np.isfinite(py[s])), s
        assert np.max(np.abs(py[s])) > 0, f"{s} never moves"
    worst = compare("fmpy vs runner", t_py, py, t_rs, rs, record)
    print(f"{system_name}: max |fmpy - runner| / max |signal|: " + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    assert max(worst.values()) <= REL_TOL, worst

    reason = libcosim_available()
    if reason:
        pytest.skip(reason)
    t_lc, lc = run_libcosim(system, stop, h, record)
    worst = compare("fmpy vs libcosim", t_py, py, t_lc, lc, record)
    print(f"{system_name}: max |fmpy - libcosim| / max |signal|: "
          + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    assert max(worst.values()) <= REL_TOL, worst

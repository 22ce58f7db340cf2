"""Each closed loop of dist/*.ssp, loaded unchanged by independent FMI 2.0
masters, gives our runner's outputs:

(a) libcosim (the Open Simulation Platform's C++ master, libcosimpy):
    `CosimExecution.from_ssp_file(SYSTEM.ssp)` with no step size, so the
    step comes from the file's osp:FixedStepAlgorithm annotation, and the
    parameter values from its inline bindings; against
    `actuator-fmus run SYSTEM.ssp --first-inputs propagated`: libcosim
    passes the outputs' initial values to the connected inputs in
    Initialization Mode until they settle, so every FMU initialises with
    them (FMI 2.0 section 4.2.4 lets a master set inputs and get outputs
    there interchangeably).
(b) fmpy's own SSP master, `fmpy.ssp.simulation.simulate_ssp`, with the
    parameter set the archive ships (resources/parameters.ssv, read with
    `fmpy.ssp.ssd.read_ssv`; simulate_ssp ignores inline bindings). Its
    conventions differ from ours in two stated ways, which the comparison
    follows rather than hides: every connector starts at 0 in its first
    step (our `--first-inputs zero`), and each row holds the outputs after
    the step under the time the step started (its row k is our row k + 1).
(c) the fmpy master of scripts/experiments/cosim.py (`Loop`), wired by hand
    from the SSP's components, values and connections; against
    `actuator-fmus run SYSTEM.ssp`.

All run the FMUs carried in the .ssp archive, in Jacobi order: every FMU
reads the others' outputs at the communication point, then all step. Every
recorded sample (3001 or 5001 per signal) must agree within REL_TOL of the
signal's range (max - min; its magnitude for a constant signal).

What the files do so that libcosim and fmpy load them unchanged
(tools/src/packaging/ssd_build.rs): enumeration parameter values are
written as ssv:Integer item values (libcosim's parser aborts the process
on ssv:Enumeration; libcosim then skips FMI 2.0 enumeration variables with
a warning, and our systems bind enumerations only to their start values,
which this test checks); the step is an osp:FixedStepAlgorithm annotation;
only connected inputs are connectors (fmpy wires an unconnected input
connector to the previous connector's source).
"""

import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd, read_ssv
from lxml import etree

from conftest import DIST, ROOT

sys.path.insert(0, str(ROOT / "scripts" / "experiments"))
from cosim import Loop, Slave  # noqa: E402

BINARY = ROOT / "target" / "release" / "actuator-fmus"
SSV = "resources/parameters.ssv"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

# Every system, with the signals compared: the plant's measured output, the
# controller's command and the reference.
RECORD = {
    "HydraulicForceLoop": ["plant.force", "plant.position", "ctrl.valve_command", "reference.signal"],
    "ElectricTorqueLoop": ["plant.torque", "plant.angular_velocity", "ctrl.voltage", "reference.signal"],
    "SeaImpedanceLoop": ["plant.joint_angle", "plant.spring_torque", "ctrl.motor_current", "reference.signal"],
    "CylinderOnLoad": ["cylinder.piston_force", "cylinder.force", "load.position", "ctrl.valve_command"],
    # Not plant.supply_flow: it depends directly on the supply pressure input,
    # and libcosim and simulate_ssp sample it before their step's new input
    # is set (it then differs by the supply's change over one step, 5e-7 of
    # its range), our runner after; the states it comes from agree to rounding.
    "HydraulicForceLoopOnPowerUnit": ["plant.force", "supply.supply_pressure", "plant.position",
                                      "ctrl.valve_command"],
}
# Same FMUs, same order, same floating-point operations: the masters differ
# only in how they pass doubles around, so agreement is to rounding.
REL_TOL = 1e-9  # observed: at most 7.5e-14 (printed with -s), i.e. rounding


class System:
    """A SystemStructure.ssd read by fmpy (which validates it against the
    SSP 1.0 schema), with its FMUs extracted, and its experiment read from
    the raw XML."""

    def __init__(self, path, tmp_path):
        self.path = path
        ssd = read_ssd(str(path))
        self.components = {}  # name -> (fmu path, model description, {parameter: value})
        with zipfile.ZipFile(path) as z:
            root = etree.fromstring(z.read("SystemStructure.ssd"))
            for c in ssd.system.elements:
                fmu = tmp_path / f"{c.name}.fmu"
                fmu.write_bytes(z.read(c.source))
                md = read_model_description(str(fmu))
                variables = {v.name: v for v in md.modelVariables}
                values = {}
                for b in c.parameterBindings:
                    for p in b.parameterValues[0].parameters:
                        v = variables[p.name]
                        if p.type == "Real":
                            values[p.name] = float(p.value)
                        elif p.type == "Integer":
                            values[p.name] = int(p.value)
                        else:
                            values[p.name] = p.value in ("true", True)
                self.components[c.name] = (fmu, md, values)
        self.connections = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
                            for c in ssd.system.connections]
        e = root.find("ssd:DefaultExperiment", NS)
        self.stop = float(e.get("stopTime"))
        self.step = float(e.find("ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']"
                                 "/osp:Algorithm/osp:FixedStepAlgorithm", NS).get("baseStepSize"))


def run_runner(ssp, record, tmp_path, *extra):
    if not BINARY.exists():
        pytest.fail(f"{BINARY} missing: run scripts/build.sh")
    out = tmp_path / "runner.csv"
    r = subprocess.run([str(BINARY), "run", str(ssp), "--order", "jacobi", "--record", ",".join(record),
                        "--out", str(out), *extra], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(out) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    cols = {h: data[:, i] for i, h in enumerate(header)}
    return cols["time"], {s: cols[s] for s in record}


def run_fmpy_loop(system, record):
    slaves = {}
    try:
        for name, (fmu, md, values) in system.components.items():
            slaves[name] = Slave(str(fmu), name, values)
        loop = Loop(slaves=slaves, connections=system.connections)
        r = loop.run(system.stop, system.step, [tuple(s.split(".", 1)) for s in record])
    finally:
        for s in slaves.values():
            s.free()
    return r["time"], {s: r[s] for s in record}


def run_fmpy_ssp(system, record):
    from fmpy.ssp.simulation import simulate_ssp

    parameters = read_ssv(str(system.path), SSV)  # validates against the SSV schema
    r = simulate_ssp(str(system.path), stop_time=system.stop, step_size=system.step, parameter_set=parameters)
    return r["time"], {s: r[s] for s in record}


def run_libcosim_ssp(system, record):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    # Warnings off: libcosim warns that it skips enumeration variables.
    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(system.path))  # no step size: the file's
    n = int(round(system.stop / system.step))
    obs = CosimObserver.create_time_series(buffer_size=n + 10)
    assert ex.add_observer(obs)
    index, vrs = {}, {}
    for name, (_, md, _) in system.components.items():
        index[name] = ex.slave_index_from_instance_name(name)
        assert index[name] is not None, name
        vrs[name] = {v.name: v.valueReference for v in md.modelVariables}
    for s in record:
        c, v = s.split(".", 1)
        assert obs.start_time_series(index[c], vrs[c][v], CosimVariableType.REAL), s
    assert ex.simulate_until(int(round(system.stop * 1e9))), "libcosim simulation failed"
    out, time = {}, None
    for s in record:
        c, v = s.split(".", 1)
        vr = vrs[c][v]
        # libcosimpy trims its sample arrays by counting step numbers equal
        # to 0, which drops one real sample (step 0) when all n + 1 are
        # there: read the last one on its own.
        t_ns, _, values = obs.time_series_real_samples(index[c], vr, 0, n + 1)
        assert len(values) == n, (s, len(values), "libcosim did not take the file's step")
        t_last, step_last, v_last = obs.time_series_real_samples(index[c], vr, n, 1)
        assert list(step_last) == [n]
        t = np.array(list(t_ns) + list(t_last)) * 1e-9
        time = t if time is None else time
        assert np.array_equal(t, time)
        out[s] = np.array(list(values) + list(v_last))
    return time, out


def libcosim_available():
    try:
        import libcosimpy.CosimExecution  # noqa: F401
    except Exception as e:  # noqa: BLE001 - any import failure means "not here"
        return f"libcosimpy cannot be imported: {e!r}"
    return None


def compare(name, t_a, a, t_b, b, record):
    """Largest sample difference per signal, relative to the signal's range."""
    assert len(t_a) == len(t_b), f"{name}: {len(t_a)} vs {len(t_b)} samples"
    assert np.allclose(t_a, t_b, rtol=0, atol=1e-9), name
    worst = {}
    for s in record:
        assert np.all(np.isfinite(a[s])) and np.all(np.isfinite(b[s])), (name, s)
        scale = np.ptp(b[s]) or np.max(np.abs(b[s])) or 1.0
        worst[s] = float(np.max(np.abs(a[s] - b[s])) / scale)
    print(f"{name}: max |difference| / range: " + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    return worst


@pytest.fixture(params=sorted(RECORD))
def system(request, tmp_path):
    ssp = DIST / f"{request.param}.ssp"
    if not ssp.exists():
        pytest.fail(f"{ssp} missing: run scripts/build.sh")
    return System(ssp, tmp_path), RECORD[request.param]


def test_libcosim_loads_and_runs_the_file_unchanged(system, tmp_path):
    system, record = system
    reason = libcosim_available()
    if reason:
        pytest.skip(reason)
    # libcosim cannot set FMI 2.0 enumerations: the files bind them only to
    # their start values, so libcosim simulates the same system.
    for name, (_, md, values) in system.components.items():
        for v in md.modelVariables:
            if v.type == "Enumeration" and v.name in values:
                assert values[v.name] == int(v.start), f"{name}.{v.name}: libcosim would not set {values[v.name]}"
    t_lc, lc = run_libcosim_ssp(system, record)
    # libcosim passes the outputs' initial values to the connected inputs in
    # Initialization Mode, so the FMUs initialise with them: our runner's
    # --first-inputs propagated.
    t_rs, rs = run_runner(system.path, record, tmp_path, "--first-inputs", "propagated")
    assert len(t_rs) == int(round(system.stop / system.step)) + 1
    worst = compare(f"{system.path.stem} libcosim from_ssp_file vs runner", t_lc, lc, t_rs, rs, record)
    assert max(worst.values()) <= REL_TOL, worst


def test_fmpy_simulate_ssp_with_the_shipped_parameter_set(system, tmp_path):
    system, record = system
    t_py, py = run_fmpy_ssp(system, record)
    t_rs, rs = run_runner(system.path, record, tmp_path, "--first-inputs", "zero")
    n = len(t_rs) - 1
    # simulate_ssp accumulates time += step and may take one step past stop.
    assert len(t_py) >= n, len(t_py)
    worst = compare(f"{system.path.stem} fmpy simulate_ssp vs runner --first-inputs zero",
                    t_py[:n] + system.step, {s: py[s][:n] for s in record},
                    t_rs[1:], {s: rs[s][1:] for s in record}, record)
    assert max(worst.values()) <= REL_TOL, worst
    # The parameter set matters: without it the reference has its default
    # amplitude and the loop another response.
    from fmpy.ssp.simulation import simulate_ssp

    bare = simulate_ssp(str(system.path), stop_time=system.stop, step_size=system.step)
    s = record[0]
    assert np.max(np.abs(bare[s][:n] - rs[s][1:])) > 1e-3 * (np.ptp(rs[s]) or 1.0), "the .ssv changed nothing"


def test_fmpy_loop_of_cosim_py_and_the_runner_agree(system, tmp_path):
    system, record = system
    t_py, py = run_fmpy_loop(system, record)
    t_rs, rs = run_runner(system.path, record, tmp_path)
    assert len(t_py) == int(round(system.stop / system.step)) + 1
    for s in record:
        assert np.max(np.abs(py[s])) > 0, f"{s} never moves"
    worst = compare(f"{system.path.stem} cosim.py Loop vs runner", t_py, py, t_rs, rs, record)
    assert max(worst.values()) <= REL_TOL, worst

"""The SSP systems written by `actuator-fmus package`: fmpy reads them (and
validates them against the SSP 1.0 schemas: the .ssd and the shipped
resources/parameters.ssv), every connection and parameter names real FMU
variables with the right causality, type and unit, the .ssv holds the same
values as the inline bindings, and the Rust runner reproduces the fmpy
master of scripts/experiments/cosim.py."""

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
from cosim import sea_loop, step_input  # noqa: E402

SYSTEMS = sorted(DIST.glob("*.ssp"))
BINARY = ROOT / "target" / "release" / "actuator-fmus"


def test_there_are_systems():
    assert {"SeaImpedanceLoop", "HydraulicForceLoop", "ElectricTorqueLoop"} <= {p.stem for p in SYSTEMS}, "run scripts/build.sh"


def unit_of(v):
    """A variable's unit: its own attribute or its declared type's."""
    if v.unit:
        return v.unit
    if v.declaredType is not None and getattr(v.declaredType, "unit", None):
        return v.declaredType.unit
    return None


def connector_units(path):
    """{(component, connector): unit} from the raw XML (fmpy's Connector keeps no type)."""
    ns = {
        "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
        "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    }
    with zipfile.ZipFile(path) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    units = {}
    for comp in root.iterfind(".//ssd:Component", ns):
        for k in comp.iterfind("ssd:Connectors/ssd:Connector", ns):
            real = k.find("ssc:Real", ns)
            units[(comp.get("name"), k.get("name"))] = None if real is None else real.get("unit")
    return units


@pytest.fixture(params=SYSTEMS, ids=lambda p: p.stem)
def system(request, tmp_path):
    """(ssd, {component: {variable name: variable}}, {(component, connector): unit})."""
    path = request.param
    ssd = read_ssd(str(path))  # validates against SystemStructureDescription.xsd
    variables = {}
    with zipfile.ZipFile(path) as z:
        for c in ssd.system.elements:
            fmu = tmp_path / c.source.replace("/", "_")
            fmu.write_bytes(z.read(c.source))
            md = read_model_description(str(fmu))
            variables[c.name] = {v.name: v for v in md.modelVariables}
            # The archive carries the packaged FMU itself (same GUID).
            assert z.read(c.source) == (DIST / c.source.split("/")[-1]).read_bytes()
    return ssd, variables, connector_units(path)


def test_connections_go_output_to_input_with_matching_units(system):
    ssd, variables, units_of = system
    connectors = {(c.name, k.name): k for c in ssd.system.elements for k in c.connectors}
    assert ssd.system.connections, "a system without connections"
    driven = set()
    for con in ssd.system.connections:
        start = (con.startElement, con.startConnector)
        end = (con.endElement, con.endConnector)
        a = variables[start[0]][start[1]]
        b = variables[end[0]][end[1]]
        assert (a.causality, b.causality) == ("output", "input"), con
        assert a.type == b.type, con
        assert connectors[start].kind == "output" and connectors[end].kind == "input"
        # The system's unit of each end: the connector's; the FMU's must
        # agree unless the FMU leaves it open (ReferenceSignal.signal).
        units = []
        for (comp, name), v in ((start, a), (end, b)):
            unit = units_of[(comp, name)]
            assert unit_of(v) in (None, unit), f"{comp}.{name}: {unit_of(v)} vs connector {unit}"
            units.append(unit)
        assert units[0] == units[1], f"{con}: {units}"
        assert end not in driven, f"{end} driven twice"
        driven.add(end)


def test_connectors_are_the_outputs_and_connected_inputs_with_their_units(system):
    """Every output is a connector, and every connected input; an
    unconnected input is not (fmpy's simulate_ssp would wire it to the
    previous connector's source)."""
    ssd, variables, units_of = system
    connected = {(c.endElement, c.endConnector) for c in ssd.system.connections}
    for c in ssd.system.elements:
        outputs = {n for n, v in variables[c.name].items() if v.causality == "output"}
        inputs = {n for n, v in variables[c.name].items() if v.causality == "input" and (c.name, n) in connected}
        assert {k.name for k in c.connectors} == outputs | inputs, c.name
        for k in c.connectors:
            v = variables[c.name][k.name]
            assert k.kind == v.causality
            if unit_of(v) is not None:
                assert units_of[(c.name, k.name)] == unit_of(v), (c.name, k.name)


def binding_values(ssd):
    """{(component, parameter): (type, value text, unit)} of the inline bindings."""
    out = {}
    for c in ssd.system.elements:
        for b in c.parameterBindings:
            for p in b.parameterValues[0].parameters:
                out[(c.name, p.name)] = (p.type, p.value, p.unit)
    return out


def test_parameter_bindings_name_parameters_with_valid_values(system):
    ssd, variables, _ = system
    values = binding_values(ssd)
    for (comp, name), (ty, value, unit) in values.items():
        v = variables[comp][name]
        assert v.causality == "parameter", (comp, name)
        if v.type == "Enumeration":
            # Written as the item's Integer value (libcosim aborts on
            # ssv:Enumeration); it must be one of the items.
            assert ty == "Integer", (comp, name, ty)
            assert int(value) in [int(i.value) for i in v.declaredType.items], (comp, name, value)
        else:
            assert ty == v.type, (comp, name, ty, v.type)
        if ty == "Real":
            float(value)
            if unit is not None:
                assert unit == unit_of(v), (comp, name)
    assert values


def test_the_shipped_parameter_set_holds_the_inline_values(system):
    ssd, _, _ = system
    path = [p for p in SYSTEMS if p.stem == ssd.name][0]
    ps = read_ssv(str(path), "resources/parameters.ssv")  # validates against the SSV schema
    shipped = {tuple(p.name.split(".", 1)): (p.type, p.value, p.unit) for p in ps.parameters}
    assert shipped == binding_values(ssd)


def run_binary(*args):
    if not BINARY.exists():
        pytest.fail(f"{BINARY} missing: run scripts/build.sh")
    r = subprocess.run([str(BINARY), "run", *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def test_rust_runner_reproduces_the_fmpy_master(tmp_path):
    """Same FMUs, same Jacobi order: the runner's SeaImpedanceLoop.ssp run and
    cosim.py's hand-wired loop (driven by a Python step) agree to rounding."""
    out = tmp_path / "run.csv"
    run_binary(DIST / "SeaImpedanceLoop.ssp", "--record", "plant.joint_angle,ctrl.motor_current",
               "--order", "jacobi", "--out", out)
    rust = np.genfromtxt(out, delimiter=",", names=True)
    loop = sea_loop(str(DIST), {"natural_frequency": 14.0})
    loop.drive.append(step_input("ctrl", "joint_angle_reference", 0.1, 0.05))
    try:
        py = loop.run(0.5, 1e-4, [("plant", "joint_angle"), ("ctrl", "motor_current")])
    finally:
        loop.free()
    assert np.allclose(rust["time"], py["time"], rtol=0, atol=1e-12)
    q_err = np.max(np.abs(rust["plantjoint_angle"] - py["plant.joint_angle"]))
    i_err = np.max(np.abs(rust["ctrlmotor_current"] - py["ctrl.motor_current"]))
    print(f"max |runner - cosim.py|: q_j {q_err:.1e} rad, i_m {i_err:.1e} A")
    assert q_err < 1e-12
    assert i_err < 1e-9 * np.max(np.abs(py["ctrl.motor_current"]))

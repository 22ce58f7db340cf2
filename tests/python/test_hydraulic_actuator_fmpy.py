"""HydraulicActuator in fmpy: validation, the default experiment, rollback
and the error paths a master can hit."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import fmu_path

NAME = "HydraulicActuator"


def test_fmpy_validation_reports_no_problem():
    assert validate_fmu(str(fmu_path(NAME))) == []


def test_default_experiment_runs_and_stays_at_rest():
    r = simulate_fmu(str(fmu_path(NAME)))
    assert math.isclose(r["time"][-1], 0.3, rel_tol=1e-9)
    # No valve command and no external force: the piston stays at mid stroke with F = 0.
    assert np.all(np.abs(r["force"]) < 1e-6)
    assert np.allclose(r["position"], 0.04, atol=1e-12)


def test_valve_command_extends_the_piston():
    r = simulate_fmu(str(fmu_path(NAME)), stop_time=0.1, start_values={"valve_command": 0.2},
                     output=["position", "velocity", "pressure_a", "pressure_b"])
    assert r["position"][-1] > 0.04 + 1e-3
    assert np.all(r["velocity"] >= -1e-9)


def test_rollback_gives_identical_outputs(master):
    m = master(NAME)
    s = m.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    vrs = [m.vr[n] for n in ("force", "position", "pressure_a", "pressure_b")]
    s.setReal([m.vr["valve_command"]], [0.3])
    t, h = 0.0, 1e-4
    for _ in range(100):
        s.doStep(t, h)
        t += h
    state = s.getFMUState()
    t1 = t
    for _ in range(200):
        s.doStep(t, h)
        t += h
    first = s.getReal(vrs)
    s.setFMUState(state)
    t = t1
    for _ in range(200):
        s.doStep(t, h)
        t += h
    assert s.getReal(vrs) == first
    # Serialised state continues identically in a second instance.
    s.setFMUState(state)
    blob = s.serializeFMUstate(state)
    other = m.instantiate(instance_name="other")
    other.setupExperiment(startTime=0.0)
    other.enterInitializationMode()
    other.exitInitializationMode()
    restored = other.deSerializeFMUstate(blob)
    other.setFMUState(restored)
    t = t1
    for _ in range(200):
        other.doStep(t, h)
        t += h
    assert other.getReal(vrs) == first
    s.freeFMUState(state)
    other.freeFMUState(restored)
    other.terminate()
    other.freeInstance()
    s.terminate()
    s.freeInstance()


def initialised(m):
    s = m.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s


def expect_error(m, call, *words):
    before = len(m.messages)
    with pytest.raises(FMICallException):
        call()
    new = " ".join(msg for (status, _, msg) in m.messages[before:] if status >= 3)
    for w in words:
        assert w in new, f"{w!r} not in log: {new!r}"


def test_bad_input_is_rejected_with_a_message_and_the_instance_survives(master):
    m = master(NAME)
    s = initialised(m)
    expect_error(m, lambda: s.setReal([m.vr["valve_command"]], [float("nan")]), "valve_command", "finite")
    expect_error(m, lambda: s.setReal([m.vr["external_force"]], [float("inf")]), "external_force")
    expect_error(m, lambda: s.setReal([9999], [1.0]), "unknown value reference 9999")
    expect_error(m, lambda: s.setReal([m.vr["force"]], [1.0]), "force", "output")
    expect_error(m, lambda: s.setReal([m.vr["load_mass"]], [10.0]), "load_mass", "fixed parameter")
    expect_error(m, lambda: s.doStep(0.0, 0.0), "communicationStepSize")
    expect_error(m, lambda: s.doStep(0.0, -1e-3), "communicationStepSize")
    expect_error(m, lambda: s.doStep(0.5, 1e-3), "currentCommunicationPoint")
    expect_error(m, lambda: s.enterInitializationMode(), "fmi2EnterInitializationMode", "not allowed")
    # Nothing was lost: the instance still steps and its inputs are unchanged.
    s.doStep(0.0, 1e-3)
    assert s.getReal([m.vr["valve_command"]]) == [0.0]
    assert s.getReal([m.vr["position"]])[0] == pytest.approx(0.04)
    s.terminate()
    s.freeInstance()


def test_wrong_guid_fails_to_instantiate_with_a_message(master):
    m = master(NAME)
    with pytest.raises(Exception):
        m.instantiate(guid="{00000000-0000-0000-0000-000000000000}")
    assert any("GUID" in e for e in m.errors())


@pytest.mark.parametrize(
    "name,value",
    [("load_mass", 0.0), ("piston_diameter", 0.0), ("dead_volume_a", 0.0), ("bulk_modulus", 0.0),
     ("position_start", -0.01)],
)
def test_out_of_range_parameter_is_rejected_when_set(master, name, value):
    # Outside the range the model description declares (min): refused by
    # fmi2SetReal, and the parameter keeps its value.
    m = master(NAME)
    s = m.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    expect_error(m, lambda: s.setReal([m.vr[name]], [value]), name, "outside the physical range")
    default = next(v.start for v in m.md.modelVariables if v.name == name)
    assert s.getReal([m.vr[name]]) == [float(default)]
    s.exitInitializationMode()
    s.doStep(0.0, 1e-3)
    s.terminate()
    s.freeInstance()


@pytest.mark.parametrize(
    "name,value",
    [("rod_diameter", 0.02), ("position_start", 0.1), ("coulomb_friction", 10.0)],
)
def test_parameter_breaking_a_rule_between_parameters_is_rejected_at_initialisation(master, name, value):
    # (coulomb_friction 10 N against the default breakaway_friction 0.)
    m = master(NAME)
    s = m.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([m.vr[name]], [value])
    expect_error(m, s.exitInitializationMode, name)
    # Correcting the value lets initialisation finish.
    default = next(v.start for v in m.md.modelVariables if v.name == name)
    s.setReal([m.vr[name]], [float(default)])
    s.exitInitializationMode()
    s.doStep(0.0, 1e-3)
    s.terminate()
    s.freeInstance()


def test_supply_below_tank_pressure_is_an_input_the_valve_passes_backwards(master):
    # supply_pressure and tank_pressure are inputs: a power unit may drop the
    # supply below the tank; the signed orifices then pass oil back into the
    # supply port (negative supply_flow) and every output stays finite.
    m = master(NAME)
    s = m.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([m.vr["valve_underlap"]], [0.02])
    s.exitInitializationMode()
    outputs = [v.valueReference for v in m.md.modelVariables if v.causality == "output"]
    s.setReal([m.vr["supply_pressure"], m.vr["tank_pressure"]], [1e5, 20e5])
    t, h = 0.0, 1e-3
    for _ in range(300):
        s.doStep(t, h)
        t += h
        assert all(math.isfinite(y) for y in s.getReal(outputs))
    assert s.getReal([m.vr["supply_flow"]])[0] < 0
    s.terminate()
    s.freeInstance()

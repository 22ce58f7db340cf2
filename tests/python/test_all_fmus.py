"""Every FMU the project declares (one modelDescription/<Name>.xml each) is
packaged, passes fmpy's validation, and runs its default experiment."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT, fmu_path

NAMES = sorted(p.stem for p in (ROOT / "modelDescription").glob("*.xml"))


def test_there_are_fmus():
    assert "HydraulicActuator" in NAMES


@pytest.mark.parametrize("name", NAMES)
def test_validates_and_runs_default_experiment(name):
    path = str(fmu_path(name))
    assert validate_fmu(path) == []
    md = read_model_description(path)
    # The packaged description is the committed one.
    committed = (ROOT / "modelDescription" / f"{name}.xml").read_text()
    assert md.guid in committed
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    # At the default experiment's step: fmpy would otherwise coarsen it to
    # at most 1000 steps (0.4 ms for 0.3 s), which the sampled controllers,
    # designed for their 0.1 ms sample_period, refuse.
    r = simulate_fmu(path, output=outputs, output_interval=float(md.defaultExperiment.stepSize))
    assert r["time"][-1] == pytest.approx(float(md.defaultExperiment.stopTime))
    for o in outputs:
        assert np.all(np.isfinite(r[o])), o


@pytest.mark.parametrize("name", NAMES)
def test_rollback_and_serialised_state_continue_identically(name, master):
    m = master(name)
    md = m.md
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]

    def started(instance_name):
        s = m.instantiate(instance_name=instance_name)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s

    a = started("a")
    t, h = 0.0, 1e-4

    def run(s, t0, n, phase):
        t = t0
        for k in range(n):
            # Inputs that change every step, so the state matters.
            s.setReal([v.valueReference for v in inputs], [0.1 * np.sin(50 * (t + phase * i)) for i, _ in enumerate(inputs)])
            s.doStep(t, h)
            t += h
        return t

    t = run(a, t, 50, 0.0)
    state = a.getFMUState()
    t1 = t
    run(a, t1, 100, 0.3)
    first = a.getReal(outputs)
    a.setFMUState(state)
    run(a, t1, 100, 0.3)
    assert a.getReal(outputs) == first
    blob = a.serializeFMUstate(state)
    b = started("b")
    restored = b.deSerializeFMUstate(blob)
    b.setFMUState(restored)
    run(b, t1, 100, 0.3)
    assert b.getReal(outputs) == first
    for s, st in ((a, state), (b, restored)):
        s.freeFMUState(st)
        s.terminate()
        s.freeInstance()

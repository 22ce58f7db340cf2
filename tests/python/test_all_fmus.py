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
    r = simulate_fmu(path, output=outputs)
    assert r["time"][-1] == pytest.approx(float(md.defaultExperiment.stopTime))
    for o in outputs:
        assert np.all(np.isfinite(r[o])), o

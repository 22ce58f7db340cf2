"""`actuator-fmus info --json` of every packaged FMU against fmpy's own
reading of the archive (fmpy.read_model_description): a second, independent
reader beside tests/tools/info.rs."""

import json
import subprocess

import pytest
from fmpy import read_model_description

from conftest import DIST, ROOT

RUNNER = ROOT / "target" / "release" / "actuator-fmus"
FMUS = sorted(DIST.glob("*.fmu"))


def typed(v, text):
    """fmpy keeps attribute values as the file's text; info types them."""
    if text is None:
        return None
    if v.type == "Real":
        return float(text)
    if v.type in ("Integer", "Enumeration"):
        return int(text)
    if v.type == "Boolean":
        return text in ("true", "1")
    return text


def test_dist_holds_fmus():
    assert len(FMUS) >= 10, FMUS


@pytest.mark.parametrize("path", FMUS, ids=lambda p: p.stem)
def test_info_json_matches_fmpy(path):
    out = subprocess.run([str(RUNNER), "info", str(path), "--json"], capture_output=True, text=True, check=True)
    info = json.loads(out.stdout)
    md = read_model_description(str(path))
    assert info["model_name"] == md.modelName
    assert info["guid"] == md.guid
    assert info["fmi_version"] == md.fmiVersion
    assert info["description"] == md.description
    assert info["generation_tool"] == md.generationTool
    e = md.defaultExperiment
    for key, value in [("start_time", e.startTime), ("stop_time", e.stopTime), ("step_size", e.stepSize),
                       ("tolerance", e.tolerance)]:
        assert info["default_experiment"][key] == (None if value is None else float(value)), key
    assert ("CoSimulation" in info["interfaces"]) == (md.coSimulation is not None)
    assert ("ModelExchange" in info["interfaces"]) == (md.modelExchange is not None)
    units = {u.name: u for u in md.unitDefinitions}
    assert len(info["variables"]) == len(md.modelVariables)
    for got, v in zip(info["variables"], md.modelVariables):
        what = f"{md.modelName}.{v.name}"
        assert got["name"] == v.name
        assert got["value_reference"] == v.valueReference, what
        assert got["causality"] == v.causality, what
        assert got["variability"] == v.variability, what
        # info shows initial as written; fmpy fills in FMI's default where the file has none.
        assert got["initial"] in (v.initial, None), what
        assert got["type"] == v.type, what
        assert got["description"] == v.description, what
        assert got["declared_type"] == (v.declaredType.name if v.declaredType else None), what
        assert got["unit"] == v.unit, what
        assert got["display_unit"] == v.displayUnit, what
        assert got["start"] == typed(v, v.start), what
        for attr in ("min", "max"):
            # fmpy leaves the declared type's bounds on the type.
            want = getattr(v, attr)
            if want is None and v.declaredType is not None:
                want = getattr(v.declaredType, attr, None)
            assert got[attr] == typed(v, want), f"{what} {attr}"
        want_units = [{"name": d.name, "factor": d.factor, "offset": d.offset}
                      for d in (units[v.unit].displayUnits if v.unit in units else [])]
        assert got["display_units"] == want_units, what
        if v.type == "Enumeration":
            items = [{"name": i.name, "value": int(i.value), "description": i.description}
                     for i in v.declaredType.items]
            assert got["items"] == items, what

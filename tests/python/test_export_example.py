"""The fmi2-export crate's example model (a first-order lag), packaged from
what the crate alone generates, passes fmpy's validator and simulates to
the closed-form response."""

import math
import shutil
from pathlib import Path

import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
UNPACKED = ROOT / "target" / "example-fmu" / "FirstOrder"


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    if not (UNPACKED / "modelDescription.xml").exists():
        pytest.fail(f"{UNPACKED} is missing: run scripts/build.sh first")
    base = tmp_path_factory.mktemp("example") / "FirstOrder"
    archive = shutil.make_archive(str(base), "zip", UNPACKED)
    fmu = str(base) + ".fmu"
    Path(archive).rename(fmu)
    return fmu


def test_the_example_fmu_validates_with_no_problem(fmu):
    assert validate_fmu(fmu) == []


def test_the_example_fmu_follows_the_lag_closed_form(fmu):
    r = simulate_fmu(
        fmu,
        stop_time=0.5,
        output_interval=1e-3,
        start_values={"u": 2.0, "time_constant": 0.1},
        output=["y"],
    )
    for t, y in zip(r["time"], r["y"]):
        assert y == pytest.approx(2.0 * (1.0 - math.exp(-t / 0.1)), abs=1e-12)

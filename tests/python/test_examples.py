"""What the README promises a new user, checked:

* examples/force_step.py runs as it is and its result is the physics'
  (the compensated force settles at the 100 N reference within 2 %, within
  10 % of the settling time the controller's linear design predicts; the
  uncompensated one shows seed 000's early peak and drop and, as its design
  predicts, does not settle within the run);
* the README's wiring tables are the connections of the shipped dist/*.ssp;
* the README's relative links and anchors resolve, the two commands are
  there with CROSS=0, and nothing points outside the repository.
"""

import csv
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from conftest import DIST, ROOT, fmu_path

README = ROOT / "README.md"
SSD_NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}


def settling(t, y, target):
    """2 % settling time, inf when the last sample is outside the band."""
    outside = np.nonzero(np.abs(y - target) > 0.02 * target)[0]
    return 0.0 if not len(outside) else (np.inf if outside[-1] + 1 >= len(t) else t[outside[-1] + 1])


@pytest.fixture(scope="module")
def force_step(tmp_path_factory):
    fmu_path("HydraulicForceController")
    out = tmp_path_factory.mktemp("example")
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "force_step.py"), str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    rows = list(csv.DictReader(open(out / "force_step.csv")))
    data = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    return out, r.stdout, data


def predicted_settling_time(compensation_gain: float) -> float:
    """The controller's own linear-design prediction, read from its FMU after initialisation."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    path = str(fmu_path("HydraulicForceController"))
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="ctrl")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([vr["compensation_gain"]], [compensation_gain])
    s.exitInitializationMode()
    value = s.getReal([vr["predicted_settling_time"]])[0]
    s.terminate()
    s.freeInstance()
    return value


def test_force_step_example_settles_at_the_reference(force_step):
    out, stdout, d = force_step
    assert (out / "force_step.png").read_bytes().startswith(b"\x89PNG")
    t, cmp_, unc = d["time_s"], d["compensated_N"], d["not_compensated_N"]
    assert t[-1] == pytest.approx(0.3) and np.all(d["reference_N"] == 100.0)
    assert abs(cmp_[-1] - 100.0) <= 2.0, cmp_[-1]
    ts_cmp = settling(t, cmp_, 100.0)
    # The linearised loop the controller was designed on predicts the settling time (8.44 ms);
    # the co-simulated nonlinear plant (valve orifice, chamber volumes) settles within 10 % of it.
    predicted = predicted_settling_time(1.0)
    assert abs(ts_cmp - predicted) <= 0.1 * predicted, (ts_cmp, predicted)
    # Without compensation: seed 000's early peak, then a drop as the load moves (>= 20 N) ...
    i_peak = int(np.argmax(unc[t < 0.05]))
    assert unc[i_peak] - unc[i_peak:].min() >= 20.0
    # ... and, as its own design predicts a settling time beyond the 0.3 s run (0.47 s), it
    # is still outside the band at the end.
    assert predicted_settling_time(0.0) > t[-1]
    assert settling(t, unc, 100.0) == np.inf
    assert "compensated: final force" in stdout and "not compensated: final force" in stdout


def readme_wiring() -> dict[str, set[tuple[str, str]]]:
    """{system: {(from, to)}} from the README's tables under each **`Name.ssp`** paragraph."""
    tables, current = {}, None
    for line in README.read_text().splitlines():
        m = re.match(r"\*\*`(\w+)\.ssp`\*\*", line)
        if m:
            current = tables.setdefault(m.group(1), set())
        elif current is not None and (cells := re.fullmatch(r"\| `([\w.]+)` \| `([\w.]+)` \|", line)):
            current.add((cells.group(1), cells.group(2)))
        elif line.startswith("## "):
            current = None
    return tables


def ssp_wiring(path: Path) -> set[tuple[str, str]]:
    with zipfile.ZipFile(path) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    return {(f"{c.get('startElement')}.{c.get('startConnector')}", f"{c.get('endElement')}.{c.get('endConnector')}")
            for c in root.iterfind(".//ssd:Connection", SSD_NS)}


def test_readme_wiring_tables_are_the_shipped_connections():
    shipped = sorted(DIST.glob("*.ssp"))
    assert shipped, "no dist/*.ssp: run scripts/build.sh"
    tables = readme_wiring()
    assert set(tables) == {p.stem for p in shipped}
    for p in shipped:
        assert tables[p.stem] == ssp_wiring(p), p.stem


def anchors(markdown: str) -> set[str]:
    """GitHub's heading anchors: lower case, punctuation dropped, spaces to hyphens."""
    out = set()
    for h in re.findall(r"^#+ (.+)$", markdown, re.MULTILINE):
        out.add(re.sub(r"[^\w\- ]", "", h.strip().lower()).replace(" ", "-"))
    return out


@pytest.mark.parametrize("doc", ["README.md"] + [f"docs/{p.name}" for p in sorted((ROOT / "docs").glob("*.md"))])
def test_relative_links_and_anchors_resolve(doc):
    path = ROOT / doc
    text = path.read_text()
    # Links to files (a name with an extension) or anchors; not equations like "[z, v](t)".
    for target in re.findall(r"\]\(((?:[\w./-]+\.\w+)?(?:#[\w-]+)?)\)", text):
        if not target:
            continue
        file, _, anchor = target.partition("#")
        dest = (path.parent / file).resolve() if file else path
        assert dest.exists(), f"{doc}: link to {target}: no such file"
        if anchor and dest.suffix == ".md":
            assert anchor in anchors(dest.read_text()), f"{doc}: link to {target}: no such heading"


def test_readme_gives_the_two_commands_with_cross_0_and_points_nowhere_outside():
    text = README.read_text()
    assert "scripts/main.sh" in text and "scripts/test.sh" in text
    assert re.search(r"CROSS=0 scripts/main\.sh", text) and re.search(r"CROSS=0 scripts/test\.sh", text)
    assert "/work/" not in text and "/home/" not in text
    first_screen = "\n".join(text.splitlines()[:25])
    assert "for" in first_screen and "engineers" in first_screen


def readme_blocks(language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", README.read_text(), re.MULTILINE | re.DOTALL)


@pytest.fixture
def user_dir(tmp_path):
    """A folder where the README's relative paths (dist/, target/, .venv/) resolve, as in a checkout."""
    fmu_path("HydraulicActuator")
    for name in ["dist", "target", ".venv"]:
        (tmp_path / name).symlink_to(ROOT / name)
    return tmp_path


def test_readme_quick_start_runs_the_loop_and_plots_it(user_dir):
    block = next(b for b in readme_blocks("sh") if "actuator-fmus run dist/HydraulicForceLoop.ssp" in b)
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", block], cwd=user_dir, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(user_dir / "force.csv")))
    assert float(rows[-1]["reference.signal"]) == 100.0
    assert abs(float(rows[-1]["plant.force"]) - 100.0) <= 2.0
    assert (user_dir / "force.png").read_bytes().startswith(b"\x89PNG")


def test_readme_single_fmu_example_runs(user_dir):
    block = next(b for b in readme_blocks("python") if "simulate_fmu" in b)
    r = subprocess.run([sys.executable, "-c", block], cwd=user_dir, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    # 0.2 s at valve command 0.2 from mid stroke: the piston has moved, and stays within the 80 mm stroke.
    position = float(r.stdout.split()[-1])
    assert 0.04 < position <= 0.08, r.stdout

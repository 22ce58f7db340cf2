"""The reproduction report: checks that report/index.html is built, shows the
paper's Table I beside ours correctly, and renders in a browser.

The report is generated once per test session into a temporary folder by
scripts/experiments/run_all.sh (the experiments E1-E8, then report.py, as
scripts/main.sh runs them into report/; about 20 s), so the tests do not
depend on an earlier main job. Then:

* index.html's Table I matches the paper's printed values (seed 002 Table I,
  Fig. 6 caption for 30 Hz): gains within 1 %, phase margins within 0.5 deg;
* every PNG the experiments wrote is a non-empty PNG, and every one is shown;
* every experiment E1-E8 has a section with a verdict from criteria.txt;
* headless Chromium (Debian's chromium) renders the page and every <img>
  decodes (naturalWidth > 0), counted by the page's own script into the DOM;
  a copy with one PNG removed is reported broken, so the check can fail;
* each badge is the worst of its own lines (a note that says DIFFERS makes
  it "partly"), with the line that made it so beside it;
* what a reader sees, screenshot-level: no text of any figure is cut off
  by the figure's edge (the text boxes matplotlib drew, which
  scripts/experiments/report_figure.py stores in each PNG, and no ink on the
  PNG's outermost pixels), and every legend is at least 9 px high as the page
  shows it in a 1400 px wide window (the legend font's pixels in the PNG
  times the shown width over the PNG's width, from Chromium's layout).
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
from lxml import html as lxml_html
from PIL import Image

from conftest import DIST, ROOT

sys.path.insert(0, str(ROOT / "scripts" / "experiments"))
import report as report_py  # noqa: E402

# Seed 002 Table I (12-20 Hz) and the Fig. 6 caption (30 Hz), typed from the
# paper independently of report.py: K_q, B_q, K_t, B_t, phase margin (deg).
PAPER = {
    12: (65, 0.46, 1.18, 0.057, 49.1),
    14: (83, 0.76, 1.80, 0.067, 47.0),
    16: (103, 1.02, 2.56, 0.077, 43.6),
    18: (124, 1.26, 3.45, 0.087, 39.9),
    20: (148, 1.49, 4.48, 0.097, 36.4),
    30: (293.6, 2.49, 11.71, 0.146, None),
}
COLUMNS = ["k_q", "b_q", "k_t", "b_t", "phase_margin_deg"]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
WINDOW = (1400, 4000)  # a laptop screen's width; tall, so every figure is laid out
MIN_LEGEND_PX = 9.0
# The PNG text chunks scripts/experiments/report_figure.py writes.
CUT_OFF_KEY = "actuator-fmus:text-cut-off"
LEGEND_PX_KEY = "actuator-fmus:min-legend-font-px"


@pytest.fixture(scope="session")
def report(tmp_path_factory):
    for f in [DIST / "HydraulicActuator.fmu", ROOT / "target" / "release" / "actuator-fmus"]:
        if not f.exists():
            pytest.fail(f"{f} missing: run scripts/build.sh")
    out = tmp_path_factory.mktemp("report")
    # The design study's small maps (8 x 6 designs) keep this test short.
    env = dict(os.environ, DESIGN_STUDY="small")
    r = subprocess.run([str(ROOT / "scripts" / "experiments" / "run_all.sh"), str(out)],
                       capture_output=True, text=True, timeout=600, env=env)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-4000:]
    assert (out / "index.html").exists()
    return out


def page(report):
    return lxml_html.fromstring((report / "index.html").read_text())


def number(cell):
    text = cell.text_content() if cell.find("span") is None else cell.text
    text = (text or "").strip()
    return None if text in ("", "\u2013", "-") else float(text)


def test_table1_in_the_report_matches_the_paper(report):
    doc = page(report)
    rows = doc.xpath('//table[@id="table1"]/tbody/tr')
    assert sorted(int(r.get("data-fn")) for r in rows) == sorted(PAPER)
    for r in rows:
        fn = int(r.get("data-fn"))
        for col, printed in zip(COLUMNS, PAPER[fn]):
            paper_cell = r.xpath(f'td[@class="paper"][@data-col="{col}"]')[0]
            ours_cell = r.xpath(f'td[@class="ours"][@data-col="{col}"]')[0]
            ours = number(ours_cell)
            if printed is None:
                assert number(paper_cell) is None, (fn, col)
                continue
            # The page quotes the paper as printed ...
            assert number(paper_cell) == pytest.approx(printed, rel=1e-12), (fn, col)
            # ... and ours is within E5's limits of it.
            assert ours is not None, (fn, col)
            if col == "phase_margin_deg":
                assert abs(ours - printed) <= 0.5, (fn, ours, printed)
            else:
                assert abs(ours - printed) <= 0.01 * printed, (fn, col, ours, printed)


def test_every_png_is_a_non_empty_png_and_shown(report):
    pngs = sorted(report.glob("*.png"))
    assert len(pngs) >= 15, [p.name for p in pngs]
    for p in pngs:
        data = p.read_bytes()
        assert len(data) > 1000 and data.startswith(PNG_MAGIC), p.name
    shown = {img.get("src") for img in page(report).iter("img")}
    assert shown == {p.name for p in pngs}


def test_every_experiment_has_a_section_with_a_verdict(report):
    doc = page(report)
    crit = (report / "criteria.txt").read_text()
    for i in range(1, 9):
        e = f"E{i}"
        assert any(line.startswith((f"{e} ", f"{e}:")) for line in crit.splitlines()), f"{e}: no criterion line"
        sec = doc.xpath(f'//section[@id="{e}"]')
        assert sec, e
        badge = sec[0].xpath('.//h2/span[contains(@class, "badge")]')[0].text
        assert badge in ("holds", "partly", "FAILS"), (e, badge)
        assert sec[0].xpath('.//pre[@class="crit"]')[0].text_content().startswith(e)
        assert sec[0].xpath('.//div[@class="paperbox"]')[0].text_content().strip()
        for a in sec[0].xpath('.//ul[@class="data"]//a'):
            assert (report / a.get("href")).stat().st_size > 0, a.get("href")


def render(index: Path) -> str:
    """index.html's DOM after load, from headless Chromium."""
    with tempfile.TemporaryDirectory(prefix="chromium-profile-") as profile:
        r = subprocess.run(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={profile}", f"--window-size={WINDOW[0]},{WINDOW[1]}",
             "--virtual-time-budget=10000", "--dump-dom", index.as_uri()],
            capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-3000:]
    return r.stdout


def image_status(dom: str):
    status = lxml_html.fromstring(dom).xpath('//*[@id="img-status"]')[0]
    assert status.get("data-total") is not None, "the page's image check did not run: " + status.text_content()
    return int(status.get("data-total")), int(status.get("data-broken")), status.text_content()


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (scripts/setup.sh installs Debian's chromium)")
def test_the_report_renders_in_chromium_with_every_figure_loaded(report, tmp_path):
    total, broken, text = image_status(render(report / "index.html"))
    assert total == len(list(report.glob("*.png"))), text
    assert broken == 0, text
    # The check can fail: without one PNG the same page reports it broken.
    copy = tmp_path / "copy"
    shutil.copytree(report, copy)
    (copy / "e8_ball_drop.png").unlink()
    total, broken, text = image_status(render(copy / "index.html"))
    assert broken == 1 and "e8_ball_drop.png" in text, text


def figure_facts(png: Path) -> dict:
    """The text chunks report_figure.save wrote into the PNG."""
    text = Image.open(png).text
    assert CUT_OFF_KEY in text and LEGEND_PX_KEY in text, f"{png.name}: not saved with report_figure.save"
    return {"cut_off": json.loads(text[CUT_OFF_KEY]),
            "legend_px": float(text[LEGEND_PX_KEY]) if text[LEGEND_PX_KEY] else None}


def edge_ink(png: Path) -> int:
    """Pixels on the image's outermost rows and columns that differ from the
    figure background (white): text running over the edge leaves ink there."""
    a = np.asarray(Image.open(png).convert("L"), dtype=int)
    edges = np.concatenate([a[0], a[-1], a[:, 0], a[:, -1]])
    return int(np.count_nonzero(edges < 200))


def test_no_text_of_any_figure_is_cut_off(report):
    for png in sorted(report.glob("*.png")):
        facts = figure_facts(png)
        assert facts["cut_off"] == [], f"{png.name}: text cut off by the figure's edge: {facts['cut_off']}"
        assert edge_ink(png) == 0, f"{png.name}: {edge_ink(png)} dark pixels on the image's edge"


def test_verdict_is_the_worst_of_its_own_lines():
    crit = report_py.parse_criteria(
        "E1: min 0.9e7: criterion holds\n"
        "E2 (a): holds: drop 40 N\nE2 (b): holds\nE2 note (paper): 3 deg -> DIFFERS (ball mass assumed)\n"
        "E3 (a): holds\nE3 (b): partly: drop 12 %\n"
        "E4 (a): holds\nE4 (b): FAILS: unstable\nE4 note (x): -> DIFFERS\n"
        "E5 note (x): -> matches\n"
        "E6 (a): holds\nE6 note (x): -> matches\n")
    assert report_py.verdict(crit["E1"]) == ("holds", "")
    assert report_py.verdict(crit["E2"]) == ("partly", "E2 note (paper): 3 deg -> DIFFERS (ball mass assumed)")
    assert report_py.verdict(crit["E3"]) == ("partly", "E3 (b): partly: drop 12 %")
    assert report_py.verdict(crit["E4"])[0] == "FAILS"
    assert report_py.verdict(crit["E5"])[0] == "missing"
    assert report_py.verdict(crit["E6"]) == ("holds", "")


def test_each_badge_shows_the_worst_line_and_why(report):
    doc = page(report)
    criteria = (report / "criteria.txt").read_text().splitlines()
    for i in range(1, 9):
        e = f"E{i}"
        own = [line for line in criteria if line.startswith((f"{e} ", f"{e}:"))]
        h2 = doc.xpath(f'//section[@id="{e}"]//h2')[0]
        badge = h2.xpath('span[contains(@class, "badge")]')[0].text
        reason = h2.xpath('span[@class="reason"]')
        if any(re.search(r"\bfails\b", line, re.IGNORECASE) for line in own if " note " not in line):
            assert badge == "FAILS", (e, own)
        elif any("DIFFERS" in line for line in own):
            assert badge == "partly", (e, own)
            assert reason and "DIFFERS" in reason[0].text_content(), (e, own)
        if badge != "holds":
            assert reason and reason[0].text_content().strip() in own, (e, badge)
    # The paper's ball-drop amplitude stands beside ours.
    e8 = doc.xpath('//section[@id="E8"]//pre[@class="crit"]')[0].text_content()
    assert "2.5 deg" in e8


@pytest.fixture(scope="session")
def shown(report):
    """{png: (shown width, natural width)} from Chromium's layout of the page."""
    if CHROMIUM is None:
        pytest.skip("chromium not installed (scripts/setup.sh installs Debian's chromium)")
    imgs = lxml_html.fromstring(render(report / "index.html")).iter("img")
    return {i.get("src"): (float(i.get("data-shown-width")), float(i.get("data-natural-width"))) for i in imgs}


def test_every_legend_is_at_least_9_px_as_the_page_shows_it(report, shown):
    assert set(shown) == {p.name for p in report.glob("*.png")}
    small = {}
    for png, (width, natural) in shown.items():
        legend_px = figure_facts(report / png)["legend_px"]
        if legend_px is not None and legend_px * width / natural < MIN_LEGEND_PX:
            small[png] = round(legend_px * width / natural, 1)
    assert not small, f"legend font height on the page [px], below {MIN_LEGEND_PX}: {small}"


def test_the_stribeck_peak_is_the_breakaway_plus_seal_friction(report):
    """The documented law peaks at F_brk' = F_brk + f_p (p_a + p_b) (docs/model-reference.md,
    HydraulicActuator); the characterisation's title and summary line name that peak."""
    line = next(line for line in (report / "criteria.txt").read_text().splitlines()
                if line.startswith("characterisation: Stribeck peak"))
    peak, f_brk, seal = (float(x) for x in re.findall(r"([\d.]+) N", line)[:3])
    assert f_brk == 80.0 and seal > 0
    assert abs(peak - (f_brk + seal)) <= 0.02 * (f_brk + seal), line

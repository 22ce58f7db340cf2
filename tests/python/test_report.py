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
  a copy with one PNG removed is reported broken, so the check can fail.
"""

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest
from lxml import html as lxml_html

from conftest import DIST, ROOT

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
             f"--user-data-dir={profile}", "--virtual-time-budget=10000", "--dump-dom", index.as_uri()],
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

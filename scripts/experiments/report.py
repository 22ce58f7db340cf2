"""The reproduction report: report/index.html from the files the experiment
scripts wrote into report/ and the criterion lines they printed (which
scripts/main.sh tees into report/criteria.txt).

One section per experiment E1-E8 of docs/model-reference.md: what the paper's figure shows
(the seeds carry no images, so a sentence or two and the numbers the paper
prints), our figures beside it, links to the CSV data, and the criterion
verdict lines. Table I (seed 002) is an HTML table with the paper's numbers
and ours side by side. Everything the page needs is in this script and
report/: it reads nothing outside the repository.

    python scripts/experiments/report.py [report_dir]
"""

from __future__ import annotations

import csv
import html
import re
import sys
from datetime import datetime, timezone
from pathlib import Path

# Seed 002 Table I (12-20 Hz) and the Fig. 6 caption (30 Hz): K_q [N.m/rad],
# B_q [N.m.s/rad], K_t [A/N.m], B_t [A.s/N.m], phase margin [deg] (None =
# not printed).
PAPER_TABLE1 = {  # as printed (strings keep the printed digits)
    12: ("65", "0.46", "1.18", "0.057", "49.1"),
    14: ("83", "0.76", "1.80", "0.067", "47.0"),
    16: ("103", "1.02", "2.56", "0.077", "43.6"),
    18: ("124", "1.26", "3.45", "0.087", "39.9"),
    20: ("148", "1.49", "4.48", "0.097", "36.4"),
    30: ("293.6", "2.49", "11.71", "0.146", None),
}
TABLE1_COLUMNS = [("k_q", "K<sub>q</sub> [N.m/rad]", 2), ("b_q", "B<sub>q</sub> [N.m.s/rad]", 4),
                  ("k_t", "K<sub>&tau;</sub> [A/N.m]", 4), ("b_t", "B<sub>&tau;</sub> [A.s/N.m]", 5),
                  ("phase_margin_deg", "phase margin [deg]", 2)]

SEED000 = "seed 000: Boaventura et al., <i>On the role of load motion compensation in high-performance force control</i>"
SEED002 = "seed 002: Zhao, Paine and Sentis, <i>Feedback parameter selection for impedance control of series elastic actuators</i>"

# Each experiment: set-up and acceptance criterion (docs/model-reference.md), what the paper's figure shows
# (with the numbers it prints), and our files. Figures: (png, caption) beside the paper's description, or
# (png, caption, "wide") below it at the page's full width (multi-panel figures, so their legends stay legible).
EXPERIMENTS = [
    {
        "id": "E1", "title": "Hydraulic stiffness over the stroke", "paper": "seed 000 Fig. 9", "seed": SEED000,
        "setup": "hydraulic_stiffness output of HydraulicActuator, K<sub>th</sub>A<sub>e</sub> = &beta;A<sub>a</sub><sup>2</sup>"
                 "(1/V<sub>a</sub> + &alpha;<sup>2</sup>/V<sub>b</sub>), over the 80 mm stroke.",
        "criterion": "minimum 0.85e7-0.95e7 N/m near mid stroke, rising towards both ends.",
        "figure": "Fig. 9 plots the hydraulic stiffness of HyQ's asymmetric cylinder against the rod position: a "
                  "U-shaped curve, steep near both ends of the stroke (where only the pipe volume is left) and flat "
                  "and lowest in the middle. The text prints its minimum: <q>a minimum value of 0.9&middot;10<sup>7</sup> N/m</q>.",
        "figures": [("e1_stiffness.png", "hydraulic_stiffness of the FMU over the stroke")],
        "data": ["e1_stiffness.csv"],
    },
    {
        "id": "E2", "title": "Hydraulic force step", "paper": "seed 000 Fig. 5", "seed": SEED000,
        "setup": "100 N force step at t = 0 from rest at mid stroke, M<sub>l</sub> = 50 kg, B<sub>l</sub> = 700 N.s/m, "
                 "0.3 s at a 0.1 ms step; HydraulicForceController (auto-tuned, PM &ge; 60 deg) with and without load "
                 "motion compensation (dist/HydraulicForceLoop.ssp is the compensated loop).",
        "criterion": "uncompensated: an early peak, then a drop by at least 20 % of the step as the load starts to "
                     "move; compensated: 2 % settling time at least 5x shorter.",
        "figure": "Fig. 5 shows the force reference (solid red), the uncompensated response (dashed black) and the "
                  "compensated one (dot-dashed blue), and <q>the zoom view, around 0.1 s, clearly shows the force drop due to the load motion "
                  "influence</q>. The text: the uncompensated "
                  "force <q>raises as quickly as the compensated one, but after a short period the force magnitude "
                  "drops drastically</q>, and <q>the velocity-compensated system has a much smaller settling time</q>. "
                  "Gains chosen for <q>the fastest non-oscillatory closed-loop response possible (margin phase of at "
                  "least 60 deg)</q>. No settling times are printed.",
        "figures": [("e2_hydraulic_force_step.png", "force steps, compensated and not, with a zoom of the first 30 ms")],
        "data": ["e2_hydraulic_force_step.csv", "tune_hydraulic.txt"],
    },
    {
        "id": "E3", "title": "Electric torque step", "paper": "seed 000 Fig. 6", "seed": SEED000,
        "setup": "10 N.m torque step at t = 0, J<sub>l</sub> = 1 kg.m<sup>2</sup>, B<sub>l</sub> = 1 N.m.s/rad; "
                 "ElectricTorqueController with and without compensation (dist/ElectricTorqueLoop.ssp is the "
                 "compensated loop).",
        "criterion": "the same pattern as E2.",
        "figure": "Fig. 6 has the same three curves as Fig. 5 for the HyQ HAA electric drive; the text says <q>the "
                  "behavior of both responses are very similar to the hydraulic case</q>: compensation <q>increases "
                  "significantly the force/torque bandwidth and tracking capabilities</q>. No numbers are printed.",
        "figures": [("e3_electric_torque_step.png", "torque steps, compensated and not")],
        "data": ["e3_electric_torque_step.csv", "tune_electric.txt"],
    },
    {
        "id": "E4", "title": "Under- and over-compensation", "paper": "seed 000 Fig. 8", "seed": SEED000,
        "setup": "compensation_gain 0.5 ... 1.5 on the electric loop: open-loop dominant poles, and co-simulated steps "
                 "with the gains tuned for nominal compensation.",
        "criterion": "under-compensation puts both dominant poles left of the load zero, over-compensation one on "
                     "each side; the steps show the bandwidth gain and the loss of robustness.",
        "figure": "Fig. 8 is a zero-pole map of the open-loop poles of the electric actuation, under-compensation on the "
                  "left, over-compensation on the right, coloured by the percentage of mis-compensation. The text: "
                  "<q>An under compensation places both dominant open-loop poles at the left side of the zero, and an "
                  "over compensation places one at its left and one at its right</q>, and <q>a slight "
                  "over-compensation can make the system unstable for certain controller gains</q>.",
        "figures": [("e4_fig8.png", "open-loop poles against the compensation gain, and 1 N.m steps")],
        "data": ["e4_fig8_poles.csv", "e4_compensation_steps.csv"],
    },
    {
        "id": "E5", "title": "Critically damped gains, Table I", "paper": "seed 002 Table I", "seed": SEED002,
        "setup": "f<sub>n</sub> = 12, 14, 16, 18, 20 Hz and 30 Hz (Fig. 6); phase margins with 50/100 Hz filters and "
                 "0.5 ms delays, outer loop broken at &tau;<sub>des</sub>, inner loop closed.",
        "criterion": "K<sub>q</sub>, B<sub>q</sub>, K<sub>&tau;</sub>, B<sub>&tau;</sub> within 1 % of the printed "
                     "values; phase margins within 0.5 deg.",
        "figure": "Table I (<q>critically-damped gain selection rule</q>) prints, for five natural frequencies, the "
                  "impedance gains K<sub>q</sub>, B<sub>q</sub>, the torque gains K<sub>&tau;</sub>, B<sub>&tau;</sub> "
                  "and the phase margin, computed with <q>filters f<sub>vd</sub> = 50 Hz, f<sub>&tau;d</sub> = 100 Hz "
                  "and feedback delays T<sub>&tau;</sub> = T<sub>qs</sub> = T<sub>qd</sub> = 0.5 ms</q>. The Fig. 6 "
                  "caption adds f<sub>n</sub> = 30 Hz: K<sub>q</sub> = 293.6, B<sub>q</sub> = 2.49, K<sub>&tau;</sub> "
                  "= 11.71, B<sub>&tau;</sub> = 0.146. Both are in the table below beside ours.",
        "figures": [("e5_table1.png", "Table I, ours against the paper's")],
        "data": ["e5_table1.csv", "e5_table1.txt"],
        "table1": True,
    },
    {
        "id": "E6", "title": "Steps, gain scale and feedback delays", "paper": "seed 002 Figs. 4, 5, 8", "seed": SEED002,
        "setup": "joint-angle steps applied after t = 0 (so the torque-derivative kick of S(14)'s zero is seen) for "
                 "several f<sub>n</sub>, gain scales GS and 8 ms stiffness or damping delays; closed-loop Bode data.",
        "criterion": "larger f<sub>n</sub> gives higher bandwidth; GS &gt; 1 slows the rise and raises the overshoot; "
                     "an 8 ms damping delay costs more phase margin than an 8 ms stiffness delay (co-simulated "
                     "steps too).",
        "figure": "Fig. 4 shows step responses: (a) for several f<sub>n</sub>, where <q>the solid magenta line with the "
                  "largest f<sub>n</sub> already shows distortion and its phase margin value is 36.4&deg;</q> and the "
                  "extra zero of (14) <q>induces an overshoot</q>; (b, c) with long stiffness and damping delays: "
                  "<q>system stability is more sensitive to damping feedback delays than its stiffness "
                  "counterpart</q>. Fig. 5 (a) plots phase margin against GS (the critically damped choice is "
                  "<q>the second best</q>, <q>GS = 0.4 has a phase margin around 34&deg;</q>) and (b) steps: "
                  "<q>increasing GS will slow down the rise time and cause larger overshoot</q>. Fig. 8 shows Bode "
                  "diagrams: <q>increasing f<sub>n</sub> increases closed-loop bandwidth</q>.",
        "figures": [("e6_steps_fn.png", "co-simulated steps for f_n = 12 ... 20 Hz (Fig. 4a)"),
                    ("e6_delays.png", "phase margin against stiffness and damping delays (Fig. 4b, c)"),
                    ("e6_steps_delays.png", "co-simulated steps with 8 ms delays"),
                    ("e6_gain_scale.png", "phase margin and step metrics against GS (Fig. 5a)"),
                    ("e6_steps_gs.png", "co-simulated steps for several GS (Fig. 5b)"),
                    ("fig8_bode.png", "closed-loop Bode diagrams and bandwidth (Fig. 8)")],
        "data": ["e6_steps_fn.csv", "e6_delays.csv", "e6_delays.txt", "e6_steps_delays.csv", "e6_gain_scale.csv",
                 "e6_gain_scale.txt", "e6_steps_gs.csv", "fig8_bode.csv", "fig8_bode.txt"],
    },
    {
        "id": "E7", "title": "Impedance", "paper": "seed 002 Figs. 6, 7", "seed": SEED002,
        "setup": "Z(j&omega;) = &tau;<sub>j</sub> / (-s q<sub>j</sub>) at f<sub>n</sub> = 30 Hz, ideal, filtered, "
                 "delayed; with load inertias.",
        "criterion": "low-frequency asymptote ~ virtual stiffness K<sub>q</sub>/j&omega;, high-frequency behaviour as "
                     "S(21-23); with a load inertia it tends to I<sub>j</sub>j&omega;.",
        "figure": "Fig. 6 plots |Z| with the physical spring k and the virtual stiffness as dashed asymptotes: <q>At low "
                  "frequencies, SEA impedance approaches the virtual stiffness</q>, at medium and high frequencies <q>it "
                  "converges to another impedance asymptote</q>; (b) adds the filter, (c) the delays; f<sub>n</sub> = "
                  "30 Hz, <q>K<sub>q</sub> = 293.6 Nm/rad, B<sub>q</sub> = 2.49 Nms/rad, K<sub>&tau;</sub> = 11.71 "
                  "A/Nm, B<sub>&tau;</sub> = 0.146 As/Nm</q>. Fig. 7, three load inertias: <q>At high frequencies, SEA "
                  "impedance approaches the load inertia impedance I<sub>j</sub>&middot;s</q>.",
        "figures": [("e7_impedance_torque_filter.png", "Fig. 6 (a) with the 100 Hz torque-derivative filter"),
                    ("e7_impedance.png", "impedance with asymptotes (Fig. 6)", "wide"),
                    ("e7_impedance_load.png", "impedance with load inertias (Fig. 7)", "wide")],
        "data": ["e7_impedance.csv", "e7_impedance.txt", "e7_impedance_torque_filter.csv",
                 "e7_impedance_torque_filter.txt", "e7_impedance_load.csv", "e7_impedance_load.txt"],
    },
    {
        "id": "E8", "title": "Ball drop", "paper": "seed 002 Fig. 10", "seed": SEED002,
        "setup": "torque impulse on the joint, a ball dropped from 20 cm, co-simulated.",
        "criterion": "the joint returns to its reference within about 0.3 s.",
        "figure": "Fig. 10 shows the measured joint angle and torque of the UT-SEA arm when <q>a ball is dropped from a "
                  "height (20 cm)</q> onto the end-effector: <q>The maximum angle deviation is around 2.5 degrees. The "
                  "arm recovers its initial position within 0.3 seconds. Joint torque exhibits accurate torque "
                  "tracking.</q>",
        "figures": [("e8_ball_drop.png", "joint angle and torque after the impulse")],
        "data": ["e8_ball_drop.csv"],
    },
]

# Not an experiment of the papers: a design study over two parameters from
# `actuator-fmus sweep` (scripts/experiments/design_study.py), shown when
# its files are there.
DESIGN_STUDY = {
    "figure": "design_study.png",
    "summary": "design_study.txt",
    "data": ["design_study_e2.csv", "design_study_sea.csv"],
}

# Sections that are not experiments of the papers, shown after E1-E8 in this
# order when their figure is there. Adding one is one entry here: its script
# (run by run_all.sh) writes the figures and data into the report folder and
# prints its summary lines starting with `prefix`, which run_all.sh keeps in
# criteria.txt and the section shows. `intro` is HTML.
SECTIONS = [
    {
        # HydraulicActuator's datasheet curves (scripts/experiments/hydraulic_characterisation.py).
        "id": "hydraulic-characterisation",
        "title": "HydraulicActuator for hydraulics engineers: datasheet curves",
        "how": "co-simulated",
        "intro": (
            '<p>The curves a servo-valve datasheet or a Simscape block page shows, each computed by co-simulating\n'
            '<code>dist/HydraulicActuator.fmu</code> with fmpy, defaults unless stated (docs/model-reference.md, HydraulicActuator).\n'
            'Flow gain: steady flow into the cylinder versus valve command, free piston, against 0, 500 and 1000 N. Pressure gain and\n'
            'internal leakage: the piston held (ports blocked), load pressure p<sub>a</sub> - p<sub>b</sub> and supply flow versus\n'
            'command, critically centred and with underlap 0.005 and 0.02. Stribeck curve: friction force versus velocity along a slow\n'
            'command ramp through zero (underlap 0.5, the hydraulic force at null balanced), beside the documented law. Relief\n'
            "characteristic: a dead-headed chamber's pressure versus the flow its relief valve passes, beside p<sub>cr</sub> + Q/K<sub>r</sub>.\n"
            'Stiffness over the stroke: pure oil and 1 % entrained air, at the default start pressures and at p<sub>b</sub> = 10 bar.</p>\n'
            '<p>Datasheet-native additions: the relief valve\'s p-Q curve at the default gain (referenced to tank) beside its datasheet\n'
            'override; the spool\'s frequency response at +-10, 25 and 100 % command with a spool velocity limit, where large commands\n'
            'respond slower; a load held below breakaway with the smooth curve (it creeps) and LuGre (it stays put); and the oil\n'
            'balance of a 3 kN apply/release with the valve closed, before (the -1 bar clamp created oil) and after (the cavity).</p>'),
        "figures": [("hydraulic_characterisation.png", "HydraulicActuator characterisation"),
                    ("hydraulic_datasheet.png", "Datasheet-native additions: relief to tank, spool velocity limit, "
                     "LuGre, the cavity's oil balance")],
        "data": ["hydraulic_characterisation.csv", "hydraulic_datasheet.csv"],
        "prefix": "characterisation:",
    },
    {
        # ElectricActuator's catalogue and datasheet curves (scripts/experiments/electric_characterisation.py).
        "id": "electric-characterisation",
        "title": "ElectricActuator for drive engineers: catalogue and datasheet curves",
        "how": "co-simulated",
        "intro": (
            '<p>Each curve co-simulates <code>dist/ElectricActuator.fmu</code> with fmpy (docs/model-reference.md, ElectricActuator:\n'
            "drive effects): torque against torsion under a slow torque cycle with the motor held, beside the catalogue's three-region\n"
            'line; gear efficiency against output torque at three voltages; the torque-speed envelope under the 48 V and 20 A limits;\n'
            'the winding temperature under a repeated duty cycle; the current-loop step; and E3 with and without load motion\n'
            'compensation on the paper\'s drive and on a realistic one (friction, hysteresis, mesh loss, inductance, current limit).</p>'),
        "figures": [("electric_characterisation.png", "ElectricActuator characterisation")],
        "data": ["electric_characterisation.csv"],
        "prefix": "electric characterisation:",
    },
    {
        # The hydraulic system kit (scripts/experiments/hydraulic_system.py).
        "id": "hydraulic-system",
        "title": "A hydraulic system kit: rod port, load mass, power unit",
        "how": "actuator-fmus run",
        "intro": (
            '<p>Left: <code>dist/CylinderOnLoad.ssp</code>, the E2 force step with the plant split into a\n'
            '<code>HydraulicCylinder</code> whose rod port drives a <code>LoadMass</code>, against\n'
            '<code>dist/HydraulicForceLoop.ssp</code> (HydraulicActuator, the same equations as one system), both Gauss-Seidel;\n'
            "the difference is the coupling's one-step lag and halves with the step. Middle: <code>dist/HydraulicForceLoopOnPowerUnit.ssp</code>,\n"
            'the E2 step supplied by a <code>HydraulicPowerUnit</code> (defaults: 10 l/min pump, relief at 160 bar, 0.5 l accumulator\n'
            'precharged to 100 bar) and with a 0.05 l accumulator, beside the ideal 160 bar supply; the pump delivers more than the\n'
            'valve draws, so the relief valve sets the pressure and the accumulator does not matter. Right: a 1 kN step on a 2 l/min\n'
            'pump (the valve draws up to 4.7 l/min at full opening): the accumulator makes up the difference while the piston moves,\n'
            'the supply pressure sags, and it recovers once the piston stands at the end stop.</p>'),
        "figures": [("hydraulic_system.png", "Hydraulic system kit")],
        "data": ["hydraulic_system.csv"],
        "prefix": "system:",
    },
]

LINE = re.compile(r"^(E[1-8])\b")


def parse_criteria(text: str) -> dict[str, list[dict]]:
    """{experiment: [{"line": str, "note": bool, "details": [str]}]} from the
    scripts' output: a line starting with E1..E8 is a criterion (or, "E7
    note ...", a remark); indented lines that follow are its details."""
    out: dict[str, list[dict]] = {}
    last = None
    for raw in text.splitlines():
        line = raw.rstrip()
        m = LINE.match(line)
        if m:
            last = {"line": line, "note": line.split()[1:2] == ["note"], "details": []}
            out.setdefault(m.group(1), []).append(last)
        elif last is not None and line[:1].isspace() and line.strip():
            last["details"].append(line)
        else:
            last = None
    return out


def verdict(entries: list[dict]) -> tuple[str, str]:
    """(verdict, reason) for one experiment: the worst of its own lines.

    FAILS when a criterion line says so; partly when a criterion line does
    not say it holds, or a note says the paper DIFFERS; holds when every
    criterion line holds and no note differs; missing without a criterion
    line. The reason is the first line that sets a verdict worse than holds."""
    lines = [e["line"] for e in entries if not e["note"]]
    notes = [e["line"] for e in entries if e["note"]]
    if not lines:
        return "missing", "no criterion line was printed"
    failing = [l for l in lines if re.search(r"\bfails\b", l, re.IGNORECASE)]
    if failing:
        return "FAILS", failing[0]
    partial = [l for l in lines if not re.search(r"\bholds\b", l)] + [n for n in notes if "DIFFERS" in n]
    if partial:
        return "partly", partial[0]
    return "holds", ""


def badge(entries: list[dict]) -> str:
    """The verdict badge, with the line that made it worse than holds beside it."""
    v, reason = verdict(entries)
    why = f' <span class="reason">{html.escape(reason)}</span>' if reason else ""
    return f'<span class="badge {v}">{v}</span>{why}'


def table1_html(report: Path) -> str:
    rows = {int(float(r["f_n_hz"])): r for r in csv.DictReader(open(report / "e5_table1.csv"))}
    head = "".join(f'<th colspan="2">{label}</th>' for _, label, _ in TABLE1_COLUMNS)
    sub = "".join("<th>paper</th><th>ours</th>" for _ in TABLE1_COLUMNS)
    body = []
    for fn, paper in PAPER_TABLE1.items():
        r = rows.get(fn)
        cells = []
        for (key, _, digits), printed in zip(TABLE1_COLUMNS, paper):
            p = None if printed is None else float(printed)
            ours = float(r[key]) if r and r.get(key) not in (None, "") else None
            p_txt = "&ndash;" if printed is None else printed
            o_txt = "&ndash;" if ours is None else f"{ours:.{digits}f}"
            dev = ""
            if p is not None and ours is not None:
                dev = f"{ours - p:+.2f} deg" if key == "phase_margin_deg" else f"{(ours - p) / p:+.2%}"
            cells.append(f'<td class="paper" data-col="{key}">{p_txt}</td>'
                         f'<td class="ours" data-col="{key}" title="{dev}">{o_txt}'
                         + (f'<span class="dev">{dev}</span>' if dev else "") + "</td>")
        body.append(f'<tr data-fn="{fn}"><th>{fn}</th>{"".join(cells)}</tr>')
    return (f'<table id="table1" class="t1"><thead><tr><th rowspan="2">f<sub>n</sub> [Hz]</th>{head}</tr>'
            f'<tr>{sub}</tr></thead><tbody>{"".join(body)}</tbody></table>'
            '<p class="small">Paper: Table I (12-20 Hz) and the Fig. 6 caption (30 Hz; no phase margin printed). '
            'Small figures: our deviation from the printed value.</p>')


CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:0 auto;max-width:1500px;padding:0 24px 48px;
     color:#222;line-height:1.45}
h1{margin-bottom:4px} h2{border-top:2px solid #ccd;padding-top:18px;margin-top:36px}
.small{font-size:85%;color:#555}
table.summary{border-collapse:collapse;margin:12px 0} table.summary td,table.summary th{border:1px solid #ccc;
  padding:4px 10px;text-align:left}
.badge{display:inline-block;padding:1px 9px;border-radius:10px;font-weight:600;font-size:90%}
.holds{background:#d7f2d7;color:#185c18} .partly{background:#fbeec2;color:#6b5300}
.FAILS,.missing{background:#f8d2d2;color:#7a1010}
.reason{font-size:60%;font-weight:400;color:#555;margin-left:8px} table.summary .reason{font-size:80%;display:block;margin:2px 0 0}
.pair{display:grid;grid-template-columns:minmax(260px,1fr) 2.2fr;gap:24px;align-items:start}
.paperbox{background:#f5f6fa;border-left:4px solid #8892b0;padding:10px 14px}
.paperbox q{font-style:italic}
figure{margin:0 0 16px} figure img{max-width:100%;border:1px solid #ddd;background:#fff}
figcaption{font-size:85%;color:#444}
pre.crit{background:#f7f7f2;border:1px solid #e2e2d5;padding:8px 10px;white-space:pre-wrap;font-size:85%}
table.t1{border-collapse:collapse;margin:10px 0;font-variant-numeric:tabular-nums}
table.t1 td,table.t1 th{border:1px solid #ccc;padding:3px 8px;text-align:right}
table.t1 td.paper{background:#f5f6fa} table.t1 .dev{display:block;font-size:70%;color:#777}
ul.data{margin:4px 0 0 0;padding-left:18px;font-size:90%}
"""

# Counts the figures the browser could not decode, for tests/python/test_report.py
# (headless Chromium --dump-dom) and for a reader who opens the page, and
# marks each figure with the width it is shown at (the test scales the
# legend font sizes report_figure.py stored in the PNG by it).
IMG_CHECK = """
<script>
window.addEventListener("load", function () {
  var imgs = Array.prototype.slice.call(document.images);
  imgs.forEach(function (i) {
    i.setAttribute("data-shown-width", i.width);
    i.setAttribute("data-natural-width", i.naturalWidth);
  });
  var broken = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });
  var s = document.getElementById("img-status");
  s.setAttribute("data-total", imgs.length);
  s.setAttribute("data-broken", broken.length);
  s.textContent = imgs.length + " figures, " + broken.length + " failed to load"
    + (broken.length ? ": " + broken.map(function (i) { return i.getAttribute("src"); }).join(", ") : "");
  document.title = document.title + " [" + imgs.length + " figures, " + broken.length + " broken]";
});
</script>
"""


def section(exp: dict, report: Path, criteria: dict[str, list[dict]]) -> str:
    entries = criteria.get(exp["id"], [])
    figs, wide = [], []
    for png, caption, *layout in exp["figures"]:
        if (report / png).exists():
            fig = (f'<figure><a href="{png}"><img src="{png}" alt="{html.escape(caption)}"></a>'
                   f"<figcaption>Ours: {html.escape(caption)} (<code>{png}</code>)</figcaption></figure>")
        else:
            fig = f'<p class="badge FAILS">missing: {png}</p>'
        (wide if layout == ["wide"] else figs).append(fig)
    data = "".join(f'<li><a href="{f}">{f}</a></li>' if (report / f).exists() else f"<li>{f} (missing)</li>"
                   for f in exp["data"])
    crit = "\n".join(html.escape(e["line"]) + "".join("\n" + html.escape(d) for d in e["details"])
                     for e in entries) or "no criterion line was printed (run scripts/main.sh)"
    table = table1_html(report) if exp.get("table1") and (report / "e5_table1.csv").exists() else ""
    return f"""
<section id="{exp['id']}">
<h2>{exp['id']}: {exp['title']} <span class="small">({exp['paper']})</span> {badge(entries)}</h2>
<div class="pair">
 <div>
  <div class="paperbox"><b>The paper ({exp['paper']})</b><br><span class="small">{exp['seed']}</span>
   <p>{exp['figure']}</p></div>
  <p><b>Set-up.</b> {exp['setup']}</p>
  <p><b>Acceptance criterion.</b> {exp['criterion']}</p>
  <p><b>Data</b></p><ul class="data">{data}</ul>
 </div>
 <div>{''.join(figs)}</div>
</div>
{''.join(wide)}
{table}
<p><b>Verdict printed by the experiment script</b></p>
<pre class="crit">{crit}</pre>
</section>"""


def design_study_html(report: Path) -> str:
    d = DESIGN_STUDY
    if not (report / d["figure"]).exists():
        return ""
    summary = (report / d["summary"]).read_text() if (report / d["summary"]).exists() else ""
    data = "".join(f'<li><a href="{f}">{f}</a></li>' for f in d["data"] if (report / f).exists())
    return f"""
<section id="design-study">
<h2>Design study: step metrics over two parameters <span class="small">(actuator-fmus sweep)</span></h2>
<p>Each map is one <code>actuator-fmus sweep</code> of the packaged system over a grid of two parameters, one
simulation per design (0.3 s or 0.5 s at a 0.1 ms step) on this machine's threads, with the metric computed from the
recorded signals; designs an FMU refuses (no PID design for over-compensation, no critically damped gains below
about 9.5 Hz) are error rows of the CSV, grey on the map. The title of each map gives the number of designs and the
wall time of its sweep; the lines below give the commands and the runner's own timing (where a design's time goes).</p>
<figure><a href="{d['figure']}"><img src="{d['figure']}" alt="design study maps"></a>
<figcaption>Left: E2 loop, 2 % settling time of the 100 N force step over compensation gain x plant load mass (the
controller's load model stays at 50 kg). Right: SEA loop, overshoot of the 0.1 rad step over f<sub>n</sub> x GS.
(<code>{d['figure']}</code>)</figcaption></figure>
<p><b>Data</b></p><ul class="data">{data}</ul>
<pre class="crit">{html.escape(summary)}</pre>
</section>"""


def extra_section_html(sec: dict, report: Path) -> str:
    """One entry of SECTIONS: intro, figures, data links and its summary lines."""
    if not any((report / png).exists() for png, _ in sec["figures"]):
        return ""
    crit = report / "criteria.txt"
    lines = [l for l in (crit.read_text() if crit.exists() else "").splitlines() if l.startswith(sec["prefix"])]
    figs = "".join(f'<figure><a href="{png}"><img src="{png}" alt="{html.escape(caption)}"></a>'
                   f"<figcaption>{html.escape(caption)} (<code>{png}</code>)</figcaption></figure>"
                   for png, caption in sec["figures"] if (report / png).exists())
    data = "".join(f'<li><a href="{f}">{f}</a></li>' for f in sec["data"] if (report / f).exists())
    return f"""
<section id="{sec['id']}">
<h2>{sec['title']} <span class="small">({sec['how']})</span></h2>
{sec['intro']}
{figs}
<p><b>Data</b></p><ul class="data">{data}</ul>
<pre class="crit">{html.escape(chr(10).join(lines))}</pre>
</section>"""

def main(report_dir: str = "report") -> Path:
    report = Path(report_dir)
    crit_file = report / "criteria.txt"
    criteria = parse_criteria(crit_file.read_text() if crit_file.exists() else "")
    rows = "".join(
        f'<tr><td><a href="#{e["id"]}">{e["id"]}</a></td><td>{e["title"]}</td><td>{e["paper"]}</td>'
        f'<td>{badge(criteria.get(e["id"], []))}</td></tr>'
        for e in EXPERIMENTS)
    referenced = ({f[0] for e in EXPERIMENTS for f in e["figures"]} | {DESIGN_STUDY["figure"]}
                  | {png for sec in SECTIONS for png, _ in sec["figures"]})
    extra = sorted(p.name for p in report.glob("*.png") if p.name not in referenced)
    extra_html = "" if not extra else "<h2>Other figures</h2>" + "".join(
        f'<figure><img src="{p}" alt="{p}"><figcaption>{p}</figcaption></figure>' for p in extra)
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>actuator-fmus: reproduction report</title>
<style>{CSS}</style></head>
<body>
<h1>actuator-fmus: reproduction report</h1>
<p class="small">Generated {stamp} by <code>scripts/experiments/report.py</code> from the files in this folder
(<code>scripts/main.sh</code>). Every figure is ours, made with the packaged FMUs; the paper's figures are described
in words with the numbers they print. <span id="img-status">figure check runs when the page has loaded</span></p>
<p>{SEED000}<br>{SEED002}</p>
<table class="summary"><tr><th>experiment</th><th>what</th><th>paper</th><th>verdict</th></tr>{rows}</table>
<p class="small">Verdicts are parsed from <a href="criteria.txt">criteria.txt</a>, the lines the experiment scripts
print, and each is the worst of its own lines: <i>FAILS</i> when a criterion line says so, <i>partly</i> when a
criterion line does not hold or a note (<q>E7 note</q>, comparing with the paper's text beyond the acceptance
criterion) says DIFFERS, <i>holds</i> only when every line holds; the line that made a verdict worse is beside it.</p>
{''.join(section(e, report, criteria) for e in EXPERIMENTS)}
{design_study_html(report)}
{''.join(extra_section_html(sec, report) for sec in SECTIONS)}
{extra_html}
{IMG_CHECK}
</body></html>
"""
    out = report / "index.html"
    out.write_text(page)
    print(f"report: wrote {out} ({len(EXPERIMENTS)} experiments, "
          + ", ".join(f"{e['id']} {verdict(criteria.get(e['id'], []))[0]}" for e in EXPERIMENTS) + ")")
    return out


if __name__ == "__main__":
    main(*sys.argv[1:2])

"""E5-E7 and Fig. 8 of seed 002 (Zhao, Paine & Sentis, SEA impedance control)
from the actuator-fmus analysis subcommands: each one writes a CSV into the
report directory, this script plots it in the style of the paper's figure
and prints whether the acceptance criterion (docs/model-reference.md) holds, judged on the CSV.

usage: sea_figures.py <path to actuator-fmus> <report dir>
"""

import csv
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches
import matplotlib.pyplot as plt
import numpy as np

from report_figure import save as save_figure

# Fig. 7 load scenarios [kg.m2]: the SEA's own joint inertia, a
# 0.05 kg.m2 link and a heavy link; their I_j w lines cross K_q/w at 23, 12, 6 Hz.
LOADS = [0.014, 0.05, 0.2]
CASES = ["ideal", "filter", "delay", "filter_delay"]
CASE_LABEL = {
    "ideal": "(I) ideal: no velocity filter, no delay",
    "filter": "(II) 50 Hz velocity filter",
    "delay": "(III) 0.5 ms delays",
    "filter_delay": "(IV) filter and delays",
}
CASE_STYLE = {"ideal": "r--", "filter": "b-", "delay": "g-", "filter_delay": "m-"}


def ok(flag: bool) -> str:
    return "criterion holds" if flag else "CRITERION FAILS"


def run(binary: str, out: Path, name: str, *args: str) -> dict:
    """Runs one subcommand with --csv <out>/<name>.csv, keeps its stdout in <name>.txt."""
    path = out / f"{name}.csv"
    r = subprocess.run([binary, *args, "--csv", str(path)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{binary} {' '.join(args)} failed:\n{r.stderr}")
    (out / f"{name}.txt").write_text(r.stdout)
    return read_csv(path)


def read_csv(path: Path) -> dict:
    """Columns by name; numbers as float arrays, empty cells as NaN."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return {h: np.array([float(r[i]) if r[i] else np.nan for r in body]) for i, h in enumerate(head)}


def db(x):
    return 20.0 * np.log10(x)


def log_axes(ax, ylabel: str):
    ax.set_xscale("log")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)


# ---------------------------------------------------------------- E5, Table I
def printed(x: float, min_decimals: int) -> str:
    """A paper value with the paper's digits (1.80, 47.0, 293.6); '-' if not printed."""
    if np.isnan(x):
        return "-"
    d = next((d for d in range(min_decimals, 6) if abs(round(x, d) - x) <= 1e-9 * max(abs(x), 1.0)), 6)
    return f"{x:.{d}f}"


def e5_table1(t: dict, out: Path) -> None:
    names = ["k_q", "b_q", "k_t", "b_t"]
    heads = ["K_q [N.m/rad]", "B_q [N.m.s/rad]", "K_t [A/N.m]", "B_t [A.s/N.m]", "PM [deg]"]
    digits = [2, 4, 4, 5, 2]
    printed_digits = [0, 2, 2, 3, 1]  # fewest decimals the paper prints per column
    cells, colours = [], []
    gains_ok, pm_ok = True, True
    worst_gain, worst_pm = 0.0, 0.0
    for i, f_n in enumerate(t["f_n_hz"]):
        row, col = [f"{f_n:g}"], ["w"]
        for j, n in enumerate(names + ["phase_margin_deg"]):
            ours, paper = t[n][i], t[f"paper_{n}"][i]
            row += [f"{ours:.{digits[j]}f}", printed(paper, printed_digits[j])]
            if np.isnan(paper):
                good = None
            elif n == "phase_margin_deg":
                worst_pm = max(worst_pm, abs(ours - paper))
                good = abs(ours - paper) <= 0.5
                pm_ok &= good
            else:
                err = abs(ours / paper - 1.0)
                worst_gain = max(worst_gain, err)
                good = err <= 0.01
                gains_ok &= good
            col += ["w" if good is None else "#d9f2d9" if good else "#f7c6c6", "#eeeeee"]
        cells.append(row)
        colours.append(col)
    fig, ax = plt.subplots(figsize=(11, 2.9))
    ax.axis("off")
    col_labels = ["f_n [Hz]"] + [f"{h}\n{w}" for h in heads for w in ("ours", "paper")]
    tab = ax.table(cellText=cells, cellColours=colours, colLabels=col_labels, loc="center", cellLoc="center")
    tab.auto_set_font_size(False)
    tab.set_fontsize(8)
    tab.scale(1.0, 1.9)
    ax.set_title("E5: seed 002 Table I, critically damped gains and phase margins (ours vs paper)\n"
                 "green: within 1 % (gains) / 0.5 deg (PM) of the printed value; 30 Hz row: Fig. 6 caption",
                 fontsize=9)
    handles = [matplotlib.patches.Patch(color="#d9f2d9", label="ours, within tolerance"),
               matplotlib.patches.Patch(color="#f7c6c6", label="ours, outside tolerance"),
               matplotlib.patches.Patch(color="#eeeeee", label="paper (printed)")]
    ax.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, bbox_to_anchor=(0.5, -0.12))
    fig.tight_layout()
    save_figure(fig, out / "e5_table1.png", dpi=120)
    plt.close(fig)
    print(f"E5: gains within {100 * worst_gain:.2f} % of Table I / Fig. 6 (limit 1 %), phase margins "
          f"within {worst_pm:.2f} deg (limit 0.5 deg): {ok(gains_ok and pm_ok)}")


# ------------------------------------------------------- E6, Fig. 5a, Fig. 4
def e6_gain_scale(g: dict, out: Path) -> None:
    gs, pm = g["gs"], g["phase_margin_deg"]
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    ax.plot(gs, pm, "bo-", label="outer-loop phase margin (ours)")
    i1 = int(np.argmin(abs(gs - 1.0)))
    ax.plot(gs[i1], pm[i1], "r*", ms=14, label="GS = 1 (critically damped)")
    ax.plot([0.4], [34.0], "ks", mfc="none", ms=9, label="paper: GS = 0.4, PM around 34 deg")
    ax.set_xlabel("gain scale GS [-]")
    ax.set_ylabel("phase margin [deg]")
    ax.set_title("E6: phase margin vs gain scale, f_n = 14 Hz (seed 002 Fig. 5a)\nfilters and delays ignored",
                 fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    save_figure(fig, out / "e6_gain_scale.png", dpi=120)
    plt.close(fig)
    above = gs > 1.0
    rise, over = g["rise_time_10_90_s"], g["overshoot_percent"]
    slower = bool(np.all(rise[above] > rise[i1]))
    higher = bool(np.all(over[above] > over[i1]))
    rank = int(np.sum(pm > pm[i1]))
    pm04 = pm[int(np.argmin(abs(gs - 0.4)))]
    print(f"E6 (Fig. 5): every GS > 1 slows the 10-90 % rise ({1e3 * rise[i1]:.1f} -> {1e3 * rise[above].max():.1f} ms) "
          f"and raises the overshoot ({over[i1]:.1f} -> {over[above].max():.1f} %): {ok(slower and higher)}; "
          f"GS = 1 PM rank {rank + 1} of {len(gs)} (paper: second best), GS = 0.4 PM {pm04:.1f} deg (paper ~34)")


def e6_delays(d: dict, out: Path) -> None:
    f_n = d["f_n_hz"]
    ms = 1e3 * d["delay_s"][0]
    a, b, c = (d["phase_margin_default_deg"], d["phase_margin_stiffness_delay_deg"],
               d["phase_margin_damping_delay_deg"])
    fig, ax = plt.subplots(figsize=(6, 3.8))
    x, wbar = np.arange(len(f_n)), 0.27
    ax.bar(x - wbar, a, wbar, color="0.6", label="defaults (0.5 ms delays)")
    ax.bar(x, b, wbar, color="tab:blue", label=f"stiffness delay T_qs = {ms:g} ms")
    ax.bar(x + wbar, c, wbar, color="tab:red", label=f"damping delay T_qd = {ms:g} ms")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xticks(x, [f"{v:g}" for v in f_n])
    ax.set_xlabel("natural frequency f_n [Hz]")
    ax.set_ylabel("outer-loop phase margin [deg]")
    ax.set_title("E6: phase margin with an 8 ms impedance-loop delay\n(seed 002 Fig. 4 b, c; PM < 0: unstable)",
                 fontsize=10)
    ax.grid(True, axis="y", alpha=0.3)
    ax.set_ylim(min(0.0, np.min(c)) - 5.0, 1.45 * np.max(a))
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    save_figure(fig, out / "e6_delays.png", dpi=120)
    plt.close(fig)
    more = c < b
    where = ", ".join(f"{v:g}" for v in f_n[more]) or "none"
    not_where = ", ".join(f"{v:g}" for v in f_n[~more])
    i14 = np.flatnonzero(f_n == 14.0)
    at14 = bool(more[i14[0]]) if len(i14) else bool(np.all(more))
    print(f"E6 (Fig. 4 b, c): an {ms:g} ms damping delay costs more phase margin than an {ms:g} ms stiffness "
          f"delay at f_n = {where} Hz" + (f" (not at {not_where} Hz)" if not_where else "") +
          f"; at the default f_n = 14 Hz PM {b[i14[0]] if len(i14) else np.nan:.1f} deg (stiffness) vs "
          f"{c[i14[0]] if len(i14) else np.nan:.1f} deg (damping): {ok(at14)}")


# ------------------------------------------------------------------- Fig. 8
def bandwidth_hz(f, mag_db):
    """First -3 dB crossing, log-linear interpolation on the CSV grid."""
    i = int(np.flatnonzero(mag_db < -3.0)[0])
    x0, x1 = np.log10(f[i - 1]), np.log10(f[i])
    t = (-3.0 - mag_db[i - 1]) / (mag_db[i] - mag_db[i - 1])
    return 10 ** (x0 + t * (x1 - x0))


def fig8_bode(b: dict, out: Path) -> None:
    f = b["f_hz"]
    fns = [float(h[len("magnitude_db_fn"):]) for h in b if h.startswith("magnitude_db_fn")]
    fig, (am, ap) = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True)
    bws = []
    for f_n in fns:
        mag, ph = b[f"magnitude_db_fn{f_n:g}"], b[f"phase_deg_fn{f_n:g}"]
        bw = bandwidth_hz(f, mag)
        bws.append(bw)
        line, = am.plot(f, mag, label=f"f_n = {f_n:g} Hz (BW {bw:.1f} Hz)")
        ap.plot(f, ph, color=line.get_color(), label=f"f_n = {f_n:g} Hz")
    am.axhline(-3.0, color="k", ls=":", lw=0.8, label="-3 dB")
    am.set_ylim(-60, 10)
    ap.set_ylim(-540, 20)
    ap.set_yticks(np.arange(-540, 1, 90))
    log_axes(am, "magnitude |q_j/q_des| [dB]")
    log_axes(ap, "phase [deg]")
    am.set_xlabel("")
    am.legend(fontsize=8, loc="lower left")
    ap.legend(fontsize=8, loc="lower left")
    am.set_title("Closed-loop Bode diagram q_j/q_des for different f_n (seed 002 Fig. 8)\n"
                 "simulation only: 50/100 Hz filters, 0.5 ms delays", fontsize=10)
    ap.set_xlim(f[0], f[-1])
    fig.tight_layout()
    save_figure(fig, out / "fig8_bode.png", dpi=120)
    plt.close(fig)
    rising = all(y > x for x, y in zip(bws, bws[1:]))
    print("E6 (Fig. 8): -3 dB bandwidth " + ", ".join(f"{bw:.1f}" for bw in bws) +
          f" Hz for f_n = {', '.join(f'{v:g}' for v in fns)} Hz, larger f_n gives higher bandwidth: {ok(rising)}")


# --------------------------------------------------------------- E7, Fig. 6
def impedance_figure(z: dict, path: Path, panels, title: str, show_s21: bool = True) -> None:
    """Fig. 6 layout: magnitude (top) and phase (bottom) of Z per panel, with the asymptotes."""
    f = z["f_hz"]
    fig, axes = plt.subplots(2, len(panels), figsize=(4.7 * len(panels) + 0.6, 7.5), sharex=True, squeeze=False)
    for k, (sub, cases) in enumerate(panels):
        am, ap = axes[0, k], axes[1, k]
        for c in cases:
            am.plot(f, db(z[f"{c}_mag"]), CASE_STYLE[c], label=CASE_LABEL[c])
            ap.plot(f, z[f"{c}_phase_deg"], CASE_STYLE[c], label=CASE_LABEL[c])
        am.plot(f, db(z["s20_virtual_stiffness_mag"]), "c--", lw=1, label="S(20) virtual stiffness K_q/(jw)")
        am.plot(f, db(z["s23_spring_mag"]), "y--", lw=1.5, label="S(23) spring k/(jw)")
        if show_s21:
            am.plot(f, db(z["s21_ideal_mag"]), "k:", lw=1.2, label="S(21) k(I_m+beta B_t B_q)/(I_m jw)")
        if show_s21 and cases == ["ideal", "delay"]:
            am.plot(f, db(z["s22_delay_mag"]), color="0.5", ls="-.", lw=1,
                    label="S(22) k(I_m+beta B_t B_q e^(-T_qd jw))/(I_m jw)")
        ap.axhspan(-90, 90, color="tab:blue", alpha=0.08, label="passive region |phase| <= 90 deg")
        log_axes(am, "|Z| [dB re 1 N.m.s/rad]")
        log_axes(ap, "phase of Z [deg]")
        am.set_xlabel("")
        am.set_title(sub, fontsize=10)
        am.set_ylim(-60, 70)
        ap.set_ylim(-460, 110)
        ap.set_yticks(np.arange(-450, 91, 90))
        am.legend(fontsize=8, loc="lower left")
        ap.legend(fontsize=8, loc="lower left")
        ap.set_xlim(f[0], f[-1])
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)
    plt.close(fig)


def case_phase_margins(txt: Path) -> dict:
    """Outer-loop phase margin per case, from the summary sea-impedance printed."""
    pms = {}
    for line in txt.read_text().splitlines():
        cells = line.split()
        if cells and cells[0] in CASES:
            pms[cells[0]] = float(cells[1])
    return pms


def e7_impedance(z: dict, zt: dict, out: Path) -> None:
    f = z["f_hz"]
    panels = [("(a) all four cases", CASES), ("(b) effect of the velocity filter", ["ideal", "filter"]),
              ("(c) effect of the delays", ["ideal", "delay"])]
    impedance_figure(z, out / "e7_impedance.png", panels,
                     "E7: SEA impedance Z = tau_j/(-s q_j), S(19), affected by filtering and feedback delays, "
                     "f_n = 30 Hz (seed 002 Fig. 6)\nno torque-derivative filter, as S(21)-(22) assume")
    impedance_figure(zt, out / "e7_impedance_torque_filter.png", panels[:1],
                     "E7 variant: Fig. 6 (a) with the 100 Hz\ntorque-derivative filter in all four cases",
                     show_s21=False)

    lo, hi = 0, len(f) - 1
    low = {c: z[f"{c}_mag"][lo] / z["s20_virtual_stiffness_mag"][lo] - 1.0 for c in CASES}
    low_ok = all(abs(v) <= 0.05 for v in low.values())
    hi_ideal = z["ideal_mag"][hi] / z["s21_ideal_mag"][hi] - 1.0
    hi_delay = z["delay_mag"][hi] / z["s22_delay_mag"][hi] - 1.0
    # Filtered cases: |Z| w / k falls towards 1 over the last decade (S(23) is the limit w -> inf).
    i100 = int(np.argmin(abs(f - 100.0)))
    spring = {c: z[f"{c}_mag"] / z["s23_spring_mag"] for c in ("filter", "filter_delay")}
    conv = {c: abs(r[hi] - 1.0) < 0.2 and abs(r[hi] - 1.0) < abs(r[i100] - 1.0) for c, r in spring.items()}
    hi_ok = abs(hi_ideal) <= 0.05 and abs(hi_delay) <= 0.05 and all(conv.values())
    print(f"E7 (Fig. 6): at 0.1 Hz |Z| within {100 * max(abs(v) for v in low.values()):.2f} % of S(20) K_q/(jw) "
          f"in all four cases (limit 5 %); at 1 kHz ideal {100 * hi_ideal:+.1f} % from S(21), delays only "
          f"{100 * hi_delay:+.1f} % from S(22) (limit 5 %), filtered cases "
          + ", ".join(f"{100 * (r[hi] - 1):+.0f} %" for r in spring.values())
          + f" from S(23) k/(jw) and falling towards it (limit 20 %): {ok(low_ok and hi_ok)}")
    # The Fig. 6 text's phase margins and passivity remark, with and without the torque filter.
    for label, data, name in [("without", z, "e7_impedance"), ("with", zt, "e7_impedance_torque_filter")]:
        pms = case_phase_margins(out / f"{name}.txt")
        passive = [c for c in CASES if data[f"{c}_phase_deg"].min() >= -90.0]
        pm_ok = min(pms["ideal"], pms["delay"]) > 54.0 and min(pms["filter"], pms["filter_delay"]) > 16.0
        print(f"E7 note (Fig. 6 text: PM > 54 deg without / > 16 deg with the velocity filter; all four cases "
              f"non-passive), {label} the 100 Hz torque-derivative filter: PM "
              + ", ".join(f"{c} {pms[c]:.1f}" for c in CASES) + " deg"
              + f", passive cases: {', '.join(passive) or 'none'} -> {'matches' if pm_ok and not passive else 'DIFFERS'}")


# --------------------------------------------------------------- E7, Fig. 7
def e7_impedance_load(z: dict, out: Path) -> None:
    f = z["f_hz"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
    colours = ["tab:blue", "tab:green", "tab:red"]
    for ax, case in zip(axes, ["ideal", "filter_delay"]):
        ax.plot(f, db(z[f"{case}_mag"]), "k-", lw=1.2, label="no load: Z")
        for i, col in zip(LOADS, colours):
            ax.plot(f, db(z[f"{case}_load{i:g}_mag"]), color=col, label=f"Z + I_j s, I_j = {i:g} kg.m2")
            ax.plot(f, db(z[f"load{i:g}_inertia_mag"]), color=col, ls=":", lw=1, label=f"asymptote I_j w, {i:g}")
        ax.plot(f, db(z["s20_virtual_stiffness_mag"]), "c--", lw=1, label="K_q/(jw)")
        log_axes(ax, "|Z_l| [dB re 1 N.m.s/rad]")
        ax.set_title(CASE_LABEL[case], fontsize=10)
        ax.set_xlim(f[0], f[-1])
        ax.set_ylim(-60, 70)
        ax.legend(fontsize=7, loc="upper left", ncol=2)
    fig.suptitle("E7: effect of load inertia on the SEA impedance, Z_l = Z + I_j s, f_n = 30 Hz (seed 002 Fig. 7)",
                 fontsize=11)
    fig.tight_layout()
    save_figure(fig, out / "e7_impedance_load.png", dpi=120)
    plt.close(fig)
    hi = len(f) - 1
    dev = [z[f"{c}_load{i:g}_mag"][hi] / z[f"load{i:g}_inertia_mag"][hi] - 1.0 for c in CASES for i in LOADS]
    worst = max(abs(v) for v in dev)
    print(f"E7 (Fig. 7): with I_j = {', '.join(f'{i:g}' for i in LOADS)} kg.m2, |Z + I_j s| at 1 kHz within "
          f"{100 * worst:.2f} % of I_j w in all four cases (limit 5 %): {ok(worst <= 0.05)}")


def main(binary: str, out_dir: str) -> None:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    e5_table1(run(binary, out, "e5_table1", "table1"), out)
    e6_gain_scale(run(binary, out, "e6_gain_scale", "gain-scale"), out)
    e6_delays(run(binary, out, "e6_delays", "sea-delays"), out)
    fig8_bode(run(binary, out, "fig8_bode", "sea-bode"), out)
    e7_impedance(run(binary, out, "e7_impedance", "sea-impedance"),
                 run(binary, out, "e7_impedance_torque_filter", "sea-impedance", "--torque-filter", "100"), out)
    loads = ",".join(f"{i:g}" for i in LOADS)
    e7_impedance_load(run(binary, out, "e7_impedance_load", "sea-impedance", "--load-inertia", loads), out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])

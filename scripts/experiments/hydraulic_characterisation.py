"""HydraulicActuator as a hydraulics engineer characterises a servo cylinder:
the curves a valve datasheet or a Simscape block page shows, each computed by
co-simulating dist/HydraulicActuator.fmu with fmpy (docs/model-reference.md,
HydraulicActuator).

1. flow gain: steady flow versus valve command at several opposing loads
   (the load pressure the cylinder then works against);
2. pressure gain: load pressure p_a - p_b versus command with the ports
   blocked (the piston held), critically centred and underlapped;
3. internal leakage: supply flow versus command with blocked ports;
4. Stribeck curve: friction force versus velocity along a slow command ramp;
5. relief characteristic: chamber pressure versus relief flow, dead-headed;
6. hydraulic stiffness over the stroke, pure oil and with entrained air.

And the datasheet-native additions (hydraulic_datasheet.{png,csv}):

7. relief p-Q characteristic at the default gain, beside its datasheet
   override (10 bar at 20 l/min);
8. spool frequency response at +-10, +-25 and +-100 % with a spool velocity
   limit (large signals respond slower);
9. a load held below breakaway, smooth curve against LuGre;
10. oil balance of 3 kN applied to a closed valve and released: chamber A's
    oil and cavity (the clamp this replaced created 2.25 %, as documented).

Writes hydraulic_characterisation.{png,csv} (one CSV, a `curve` column per
row) and hydraulic_datasheet.{png,csv} into the report folder and prints a
summary whose lines start with "characterisation:". Usage:
hydraulic_characterisation.py FMU OUT_DIR
"""

import csv
import math
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np

from cosim import Fmu
from report_figure import save as save_figure

# Documented defaults, for the closed forms printed beside the measurements.
D_P, D_R = 0.016, 0.010
A_A = math.pi * D_P ** 2 / 4
A_B = math.pi * (D_P ** 2 - D_R ** 2) / 4
P_S = 16e6
K_V = 4.1667e-5 / math.sqrt(3.5e6)
BLOCKED = {"load_stiffness": 1e8, "load_damping": 1e6}  # the piston held: ports blocked


def flow_gain(fmu: Fmu):
    """Steady supply flow versus command, extending and retracting against opposing loads."""
    curves = []
    for load in [0.0, 500.0, 1000.0]:
        pts = []
        for u in np.concatenate([-np.geomspace(1, 0.02, 8), np.geomspace(0.02, 1, 8)]):
            extending = u > 0
            params = {"position_start": 0.002 if extending else 0.078}
            f_ext = -load if extending else load
            stop = 0.06 if abs(u) >= 0.1 else 0.3
            q, pa, pb, v = fmu.steady(params, {"valve_command": u, "external_force": f_ext}, stop, 1e-3,
                                      ["supply_flow", "pressure_a", "pressure_b", "velocity"])
            p_load = (A_A * pa - A_B * pb) / A_A
            pts.append((u, q if extending else -q, p_load, v))
        curves.append((load, np.array(pts)))
    return curves


def blocked_ports(fmu: Fmu):
    """Load pressure and supply flow versus command with the piston held."""
    curves = []
    for x_u in [0.0, 0.005, 0.02]:
        pts = []
        for u in np.linspace(-0.04, 0.04, 33):
            pa, pb, q = fmu.steady({**BLOCKED, "valve_underlap": x_u}, {"valve_command": u}, 1.5, 2e-3,
                                   ["pressure_a", "pressure_b", "supply_flow"])
            pts.append((u, pa - pb, q))
        curves.append((x_u, np.array(pts)))
    return curves


def stribeck(fmu: Fmu):
    """Friction force and velocity along a slow command ramp through zero
    (an underlapped valve keeps the motion smooth through the Stribeck region)."""
    params = {"valve_underlap": 0.5, "coulomb_friction": 50.0, "breakaway_friction": 80.0,
              "breakaway_velocity": 5e-3, "friction_pressure_coefficient": 1e-6}
    # An external force balances the hydraulic force at null, (A_a - A_b) p_s / 2.
    f_null = (A_A - A_B) * P_S / 2
    rows = fmu.run(params, lambda t: {"valve_command": -0.03 + 0.06 * t / 2.0, "external_force": -f_null},
                   2.0, 1e-4, ["velocity", "friction_force", "pressure_a", "pressure_b"], every=10)
    return params, rows


def relief(fmu: Fmu):
    """Dead-headed chamber A: its pressure and the flow the relief passes."""
    p_cr, k_r = 10e6, 1e-11
    pts = []
    for u in np.linspace(0.05, 1.0, 12):
        pa, qt, qs = fmu.steady({"relief_pressure": p_cr, "relief_flow_gain": k_r, "position_start": 0.079},
                                {"valve_command": u}, 0.3, 1e-3, ["pressure_a", "tank_flow", "supply_flow"])
        pts.append((u, pa, qs))
    return p_cr, k_r, np.array(pts)


def stiffness(fmu: Fmu):
    """At the default start pressures (p_b 80 bar) and at 10 bar, where air matters more."""
    xs = np.linspace(0.0, 0.08, 33)
    curves = []
    for p_b in [8e6, 1e6]:
        for eps in [0.0, 0.01]:
            k = [fmu.steady({"position_start": x, "air_fraction": eps, "pressure_b_start": p_b}, {}, 1e-4, 1e-4,
                            ["hydraulic_stiffness"])[0] for x in xs]
            curves.append(((eps, p_b), np.array(k)))
    return xs, curves


def run_with(fmu: Fmu, params: dict, ints: dict, inputs, stop: float, step: float, outputs: list[str]):
    """As Fmu.run, also setting Integer (Enumeration) parameters; a row at t = 0 and per step."""
    return fmu.run({**params, **ints}, inputs, stop, step, outputs, initial=True)


RELIEF_GAIN = 3.3e-10  # the default relief_flow_gain: 20 l/min at 10 bar override


def relief_datasheet(fmu: Fmu):
    """Dead-headed chamber A at the default relief gain: pressure against relief flow."""
    p_cr = 100e5
    pts = []
    for u in np.linspace(0.1, 1.0, 10):
        pa, qs = fmu.steady({"relief_pressure": p_cr, "position_start": 0.079}, {"valve_command": u}, 0.3, 1e-3,
                            ["pressure_a", "supply_flow"])
        pts.append((u, pa, qs))
    return p_cr, np.array(pts)


SPOOL_LIMIT = 500.0  # 1/s: above the +-25 % response's peak speed at w_v (400 1/s), below +-100 %'s (1600)


def spool_response(fmu: Fmu):
    """Amplitude ratio and phase of the spool to a command sine, per amplitude, with a velocity limit."""
    freqs = np.geomspace(20.0, 600.0, 12)
    curves = []
    for amp in [0.1, 0.25, 1.0]:
        pts = []
        for f in freqs:
            w = 2 * math.pi * f
            h = min(1e-5, 1 / (f * 200))
            stop = max(0.03, 8 / f)
            r = run_with(fmu, dict(BLOCKED, spool_velocity_limit=SPOOL_LIMIT), {},
                         lambda t: {"valve_command": amp * math.sin(w * (t + h / 2))}, stop, h, ["spool_position"])
            keep = r[:, 0] > stop / 2
            t, y = r[keep, 0], r[keep, 1]
            m = np.column_stack([np.sin(w * t), np.cos(w * t)])
            (a, b), *_ = np.linalg.lstsq(m, y, rcond=None)
            pts.append((f, math.hypot(a, b) / amp, math.degrees(math.atan2(b, a))))
        curves.append((amp, np.array(pts)))
    return curves


def held_load(fmu: Fmu):
    """40 N below a 50 N Coulomb friction, the oil neither pushing nor springing the piston
    (equal areas, chambers joined by a leak): smooth curve (1) and LuGre (2)."""
    params = {"rod_diameter_a": D_R, "piston_leakage": 1e-8, "coulomb_friction": 50.0, "breakaway_friction": 75.0}
    out = {}
    for model in [1, 2]:
        out[model] = run_with(fmu, params, {"friction_model": model}, lambda t: {"external_force": 40.0}, 1.0, 1e-4,
                              ["position", "friction_force"])
    return out


def oil_balance(fmu: Fmu):
    """3 kN on a closed valve for 0.1 s, then released: oil in chamber A, (V_a - V_cav) exp(p_a/beta)."""
    r = run_with(fmu, {}, {}, lambda t: {"external_force": 3000.0 if t < 0.1 - 1e-9 else 0.0}, 1.0, 1e-4,
                 ["position", "pressure_a", "cavity_volume_a"])
    v_a = 1e-6 + A_A * r[:, 1]
    oil = (v_a - r[:, 3]) * np.exp(r[:, 2] / 1.3e9)
    return r, oil / oil[0] - 1.0


def datasheet_page(fmu: Fmu, out_dir: Path) -> None:
    """The datasheet-native additions' figure, CSV and summary lines."""
    p_cr, rl = relief_datasheet(fmu)
    sp = spool_response(fmu)
    held = held_load(fmu)
    ob, oil = oil_balance(fmu)

    rows = [["curve", "parameter", "x", "y", "z"]]
    rows += [["relief_default_gain", f"p_cr={p_cr:g}", qs, pa, u] for u, pa, qs in rl]
    for amp, pts in sp:
        rows += [["spool_response", f"amplitude={amp:g};spool_velocity_limit={SPOOL_LIMIT:g}", f, g, ph]
                 for f, g, ph in pts]
    for model, r in held.items():
        rows += [["held_load", "friction_model=" + ("smooth" if model == 1 else "lugre"), t, x, fr]
                 for t, x, fr in r[::50]]
    rows += [["oil_balance_a", "3kN_release", t, d, c] for (t, _, _, c), d in zip(ob[::50], oil[::50])]
    with open(out_dir / "hydraulic_datasheet.csv", "w", newline="") as f:
        csv.writer(f).writerows(rows)

    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    ax = axes[0, 0]
    ax.plot(rl[:, 2] * 6e4, rl[:, 1] / 1e5, "o", ms=4, label="FMU: dead-headed chamber A")
    q = np.linspace(0, 20 / 6e4, 50)
    ax.plot(q * 6e4, (p_cr + q / RELIEF_GAIN) / 1e5, "k--", lw=0.8,
            label="p_t + p_cr + Q / K_r, K_r = 20 l/min / 10 bar")
    ax.plot([20], [(p_cr + 20 / 6e4 / RELIEF_GAIN) / 1e5], "rs", label="datasheet: 10 bar override at 20 l/min")
    ax.set(xlabel="relief flow [l/min]", ylabel="chamber pressure [bar]",
           title=f"Relief p-Q at the default gain (p_cr {p_cr / 1e5:.0f} bar)")
    ax.legend(fontsize=8)
    styles = {0.1: ("o-", 6), 0.25: ("s--", 3), 1.0: ("^-", 3)}
    ax = axes[0, 1]
    for amp, pts in sp:
        mark, ms = styles[amp]
        ax.semilogx(pts[:, 0], 20 * np.log10(pts[:, 1]), mark, ms=ms, label=f"+-{amp * 100:g} %")
    ax.set(xlabel="frequency [Hz]", ylabel="spool / command [dB]",
           title=f"Spool amplitude, velocity limit {SPOOL_LIMIT:g} 1/s")
    ax.legend(fontsize=8)
    ax = axes[0, 2]
    for amp, pts in sp:
        mark, ms = styles[amp]
        ax.semilogx(pts[:, 0], pts[:, 2], mark, ms=ms, label=f"+-{amp * 100:g} %")
    ax.axhline(-90, color="k", lw=0.6, ls=":")
    ax.set(xlabel="frequency [Hz]", ylabel="phase [deg]",
           title="Spool phase (a datasheet's frequency: -90 deg)")
    ax.legend(fontsize=8)
    ax = axes[1, 0]
    for model, r in held.items():
        ax.plot(r[:, 0], (r[:, 1] - 0.04) * 1e6, label=("smooth curve: creeps" if model == 1 else "LuGre: sticks"))
    ax.axhline(40.0 / 1e7 * 1e6, color="k", lw=0.6, ls=":", label="F / sigma_0 (bristle deflection)")
    ax.set(xlabel="time [s]", ylabel="displacement [um]", title="40 N held below a 50 N Coulomb friction")
    ax.legend(fontsize=8)
    ax = axes[1, 1]
    ax.plot(ob[:, 0], oil * 100, label="after (cavity): change of chamber A's oil")
    ax.axhline(2.25, color="r", ls="--", lw=0.8, label="before (clamp): +2.25 % after release, as documented")
    ax.set(xlabel="time [s]", ylabel="chamber A's oil, change [%]", ylim=(-0.2, 2.6),
           title="3 kN on a closed valve for 0.1 s, released")
    ax.legend(fontsize=8, loc="center right")
    ax = axes[1, 2]
    ax.plot(ob[:, 0], ob[:, 3] * 1e6, color="tab:orange")
    ax.set(xlabel="time [s]", ylabel="cavity_volume_a [cm3]", title="The same: chamber A's cavity")
    for a in (axes[0, 1], axes[0, 2]):
        a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    for a in axes.flat:
        a.grid(True, alpha=0.4)
    fig.tight_layout()
    save_figure(fig, out_dir / "hydraulic_datasheet.png", dpi=110)

    print(f"characterisation: relief at the default gain, u = 1: {rl[-1, 1] / 1e5:.3f} bar passing "
          f"{rl[-1, 2] * 6e4:.3f} l/min (p_cr + Q/K_r = {(p_cr + rl[-1, 2] / RELIEF_GAIN) / 1e5:.3f} bar)")
    for amp, pts in sp:
        f90 = np.interp(-90.0, pts[::-1, 2], pts[::-1, 0])
        print(f"characterisation: spool +-{amp * 100:g} % with a {SPOOL_LIMIT:g} 1/s limit: -90 deg at {f90:.1f} Hz")
    drift = {m: r[-1, 1] - 0.04 for m, r in held.items()}
    print(f"characterisation: 40 N below breakaway for 1 s: smooth curve moves {drift[1] * 1e3:.4f} mm, "
          f"LuGre {drift[2] * 1e6:.3f} um (F/sigma_0 = 4 um)")
    print(f"characterisation: 3 kN apply/release: chamber A's oil changes by at most {np.abs(oil).max():.2e}, "
          f"piston ends {(ob[-1, 1] - 0.04) * 1e6:.4f} um from its start; largest cavity {ob[:, 3].max() * 1e6:.4f} cm3")


def main(fmu_path: str, out: str) -> None:
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        fmu = Fmu(fmu_path, tmp)
        fg = flow_gain(fmu)
        bp = blocked_ports(fmu)
        fr_params, fr = stribeck(fmu)
        p_cr, k_r, rl = relief(fmu)
        xs, st = stiffness(fmu)
        datasheet_page(fmu, out_dir)

    rows = [["curve", "parameter", "x", "y", "z"]]
    for load, pts in fg:
        rows += [["flow_gain", f"load_N={load:g}", u, q, pl] for u, q, pl, _ in pts]
    for x_u, pts in bp:
        rows += [["blocked_ports", f"valve_underlap={x_u:g}", u, pl, q] for u, pl, q in pts]
    rows += [["stribeck", "v_brk=5e-3", v, f, ""] for _, v, f, _, _ in fr]
    rows += [["relief", f"p_cr={p_cr:g}", pa, qs, u] for u, pa, qs in rl]
    for (eps, p_b), k in st:
        rows += [["stiffness", f"air_fraction={eps:g};pressure_b_start={p_b:g}", x, kk, ""] for x, kk in zip(xs, k)]
    with open(out_dir / "hydraulic_characterisation.csv", "w", newline="") as f:
        csv.writer(f).writerows(rows)

    fig, axes = plt.subplots(2, 3, figsize=(14, 8))
    ax = axes[0, 0]
    for load, pts in fg:
        ax.plot(pts[:, 0], pts[:, 1] * 6e4, "o-", ms=3,
                label=f"{load:g} N against the motion (extending: p_L = {load / A_A / 1e5:.0f} bar)")
    ax.set(xlabel="valve command u", ylabel="flow into the cylinder [l/min]",
           title="Flow gain: steady flow, free piston")
    ax.legend(fontsize=8)
    ax = axes[0, 1]
    for x_u, pts in bp:
        ax.plot(pts[:, 0], pts[:, 1] / 1e5, "o-", ms=3, label=f"underlap {x_u:g}")
    ax.set(xlabel="valve command u", ylabel="load pressure p_a - p_b [bar]", title="Pressure gain, ports blocked")
    ax.legend(fontsize=8)
    ax = axes[0, 2]
    for x_u, pts in bp:
        ax.plot(pts[:, 0], pts[:, 2] * 6e4, "o-", ms=3, label=f"underlap {x_u:g}")
    ax.set(xlabel="valve command u", ylabel="supply flow [l/min]", title="Internal leakage, ports blocked")
    ax.legend(fontsize=8)
    ax = axes[1, 0]
    ax.plot(fr[:, 1] * 1e3, fr[:, 2], ".", ms=2, label="FMU: friction_force vs velocity")
    v = np.linspace(fr[:, 1].min(), fr[:, 1].max(), 400)
    seal = fr_params["friction_pressure_coefficient"] * (np.median(fr[:, 3]) + np.median(fr[:, 4]))
    fc, fb, vb = fr_params["coulomb_friction"] + seal, fr_params["breakaway_friction"] + seal, fr_params["breakaway_velocity"]
    law = math.sqrt(2 * math.e) * (fb - fc) * np.exp(-(v / (math.sqrt(2) * vb)) ** 2) * v / (math.sqrt(2) * vb) \
        + fc * np.tanh(v / (vb / 10))
    ax.plot(v * 1e3, law, "k--", lw=0.8, label="the documented law")
    # The title gives the levels the curve shows: the set F_C and F_brk plus the seal friction
    # f_p (p_a + p_b) at the ramp's median chamber pressures.
    ax.set(xlabel="velocity [mm/s]", ylabel="friction force [N]",
           title=f"Stribeck curve: peak F_brk + seal = {fb:.0f} N, F_C + seal = {fc:.0f} N\n"
                 f"(F_brk {fr_params['breakaway_friction']:.0f} N, F_C {fr_params['coulomb_friction']:.0f} N, "
                 f"seal f_p (p_a + p_b) = {seal:.0f} N)")
    ax.legend(fontsize=8)
    ax = axes[1, 1]
    ax.plot(rl[:, 2] * 6e4, rl[:, 1] / 1e5, "o-", ms=3, label="FMU: dead-headed chamber")
    q = np.linspace(0, rl[:, 2].max(), 50)
    ax.plot(q * 6e4, (p_cr + q / k_r) / 1e5, "k--", lw=0.8, label="p_cr + Q / K_r")
    ax.set(xlabel="relief flow [l/min]", ylabel="chamber pressure [bar]",
           title=f"Relief characteristic (p_cr {p_cr / 1e5:.0f} bar)")
    ax.legend(fontsize=8)
    ax = axes[1, 2]
    for (eps, p_b), k in st:
        ax.plot(xs * 1e3, k / 1e6, "-" if eps == 0 else "--",
                label=f"air {eps * 100:g} %, p_b {p_b / 1e5:.0f} bar, p_a = alpha p_b")
    ax.set(xlabel="piston position [mm]", ylabel="hydraulic stiffness [MN/m]", title="Stiffness over the stroke")
    ax.legend(fontsize=8)
    for a in axes.flat:
        a.grid(True, alpha=0.4)
    fig.tight_layout()
    save_figure(fig, out_dir / "hydraulic_characterisation.png", dpi=110)

    # Summary, each beside the closed form the documentation gives.
    q_null = 2 * K_V * 0.02 * math.sqrt(P_S / 2)
    leak = dict(bp)[0.02]
    q0 = leak[np.argmin(np.abs(leak[:, 0])), 2]
    du = leak[17, 0]
    gain = (leak[17, 1] - leak[15, 1]) / (2 * du)
    secant = P_S * 2 * 0.02 / (0.02 ** 2 + du ** 2)
    stiff = dict(st)
    i0 = int(np.argmin(stiff[(0.0, 8e6)]))
    print(f"characterisation: internal leakage at null, underlap 0.02: {q0 * 6e4:.4f} l/min "
          f"(2 K_v x_u sqrt(p_s/2) = {q_null * 6e4:.4f} l/min)")
    print(f"characterisation: pressure gain at null, underlap 0.02: {gain:.4g} Pa per unit command between "
          f"u = +-{du:g} (orifice balance {secant:.4g}; linearised at null 2 p_s / x_u = {2 * P_S / 0.02:.4g})")
    print(f"characterisation: rated extending flow at u = 1, no load: {fg[0][1][-1, 1] * 6e4:.3f} l/min")
    seal = fr_params["friction_pressure_coefficient"] * (np.median(fr[:, 3]) + np.median(fr[:, 4]))
    print(f"characterisation: Stribeck peak {np.abs(fr[:, 2]).max():.1f} N: breakaway_friction "
          f"{fr_params['breakaway_friction']:g} N plus seal friction f_p (p_a + p_b) = {seal:.1f} N")
    print(f"characterisation: relief at u = 1: {rl[-1, 1] / 1e5:.2f} bar passing {rl[-1, 2] * 6e4:.3f} l/min "
          f"(p_cr + Q/K_r = {(p_cr + rl[-1, 2] / k_r) / 1e5:.2f} bar)")
    print(f"characterisation: minimum stiffness {stiff[(0.0, 8e6)][i0]:.4g} N/m at {xs[i0] * 1e3:.1f} mm (pure oil), "
          f"{stiff[(0.01, 8e6)].min():.4g} N/m with 1 % air; at p_b = 10 bar {stiff[(0.0, 1e6)].min():.4g} "
          f"and {stiff[(0.01, 1e6)].min():.4g} N/m")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])

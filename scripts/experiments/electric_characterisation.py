"""ElectricActuator as a drive engineer characterises a robot-joint drive:
the curves a harmonic-drive catalogue, a motor datasheet and an amplifier's
data show, each computed by co-simulating dist/ElectricActuator.fmu with
fmpy (docs/model-reference.md, ElectricActuator: drive effects).

1. torque against torsion under a slow torque cycle with the motor held,
   beside the catalogue's three-region line, with the hysteresis loop's
   width at zero torque and the lost motion marked;
2. efficiency against output torque at three speeds;
3. the torque-speed envelope under the voltage and current limits;
4. winding temperature under a repeated torque duty cycle, and the time to
   max_winding_temperature;
5. the current-loop step response, blocked rotor;
6. E3 on a realistic drive (friction, hysteresis, current limit, mesh loss)
   with and without load motion compensation (ElectricTorqueController).

Writes electric_characterisation.{png,csv} into the report folder and
prints lines starting with "electric characterisation:".
Usage: electric_characterisation.py DIST OUT_DIR
"""

import csv
import math
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from cosim import Fmu, force_step, step_metrics  # noqa: E402
from report_figure import save as save_figure  # noqa: E402

# Documented defaults, for the closed forms drawn beside the measurements.
N, K1, K_I, K_W, R, V_MAX, B_M = 100.0, 2.7e4, 0.1, 0.1, 1.0, 48.0, 1e-4
ARCMIN = math.pi / (180 * 60)
# A catalogue-like harmonic drive (three stiffness regions, 1 arcmin hysteresis).
CATALOGUE = {"torque_t1": 15.0, "torque_t2": 40.0, "stiffness_k2": 3.5e4, "stiffness_k3": 4.5e4,
             "hysteresis_loss": 1.0 * ARCMIN}
FRICTION = {"no_load_running_torque": 0.05, "no_load_starting_torque": 0.08, "gear_efficiency": 0.8}
HELD = {"motor_inertia": 1e9, "load_damping": 300.0}
CURRENT_MODE = 2
DUTY_RUN = 3000.0  # s


def catalogue_torsion(t):
    """The catalogue's torsion curve (odd in T)."""
    t1, t2, k2, k3 = (CATALOGUE[k] for k in ("torque_t1", "torque_t2", "stiffness_k2", "stiffness_k3"))
    a = np.abs(t)
    phi = np.where(a <= t1, a / K1, np.where(a <= t2, t1 / K1 + (a - t1) / k2,
                                             t1 / K1 + (t2 - t1) / k2 + (a - t2) / k3))
    return np.sign(t) * phi


def torsion_cycle(fmu):
    amp, period = 60.0, 4.0
    rows = fmu.run({**HELD, **CATALOGUE}, lambda t: {"external_torque": -amp * math.sin(2 * math.pi * t / period)},
                   2 * period, 1e-3, ["torsion", "torque"])
    second = rows[rows[:, 0] > period]
    phi, tq = second[:, 1], second[:, 2]
    cross = [phi[i] + (phi[i + 1] - phi[i]) * (-tq[i]) / (tq[i + 1] - tq[i])
             for i in range(len(tq) - 1) if (tq[i] < 0) != (tq[i + 1] < 0)]
    width = max(cross) - min(cross)
    # Lost motion as catalogues measure it: the torsion between +-4 % of the (rated) torque.
    small = 0.04 * amp
    band = np.abs(tq) <= small
    lost = phi[band].max() - phi[band].min()
    return phi, tq, width, lost, small


def efficiency(fmu):
    """Efficiency of the gear (output power over the power the motor puts into it) against output torque."""
    curves = []
    for v in (12.0, 24.0, 40.0):
        pts = []
        for load in (2, 5, 10, 20, 40, 60, 90, 120):
            y = fmu.steady({**FRICTION}, {"voltage": v, "external_torque": -float(load)}, 2.0, 1e-3,
                           ["torque", "angular_velocity", "motor_torque", "motor_velocity"])
            t_out, w_l, t_m, w_m = y
            if w_m <= 1.0:
                continue
            eta = t_out * w_l / ((t_m - B_M * w_m) * w_m)
            pts.append((t_out, eta, w_m))
        curves.append((v, np.array(pts)))
    return curves


def envelope(fmu, i_max):
    """Steady speed against output torque with the current reference beyond the limit (current mode, L = 0)."""
    pts = []
    # Up to just below the stall torque N K_i I_max: beyond it the load back-drives the motor.
    for load in np.linspace(0, 0.97 * N * K_I * i_max, 12):
        y = fmu.steady({"drive_mode": CURRENT_MODE, "current_limit": i_max, "load_damping": 0.0},
                       {"current_reference": 10 * i_max, "external_torque": -float(load)}, 3.0, 1e-3,
                       ["torque", "angular_velocity", "current", "applied_voltage"])
        pts.append(y)
    return np.array(pts)


def duty_cycle(fmu):
    """A repeated torque profile, 5 A (50 N.m at the joint) for 2 s then 0 for 3 s, the rotor blocked,
    copper's temperature coefficient."""
    params = {**HELD, "drive_mode": CURRENT_MODE, "resistance_temperature_coefficient": 3.93e-3}
    rows = fmu.run(params, lambda t: {"current_reference": 5.0 if (t % 5.0) < 2.0 else 0.0},
                   DUTY_RUN, 0.1, ["winding_temperature", "housing_temperature", "copper_loss"], every=10)
    return rows


def current_step(fmu, l, f_c, i_ref):
    params = {**HELD, "drive_mode": CURRENT_MODE, "winding_inductance": l, "current_loop_bandwidth": f_c}
    return fmu.run(params, lambda t: {"current_reference": i_ref}, 1e-3, 2e-6, ["current", "applied_voltage"])


def realistic_e3(dist):
    plant = {**CATALOGUE, **FRICTION, "current_limit": 20.0, "winding_inductance": 0.5e-3}
    out = {}
    for name, plant_params in (("paper", None), ("realistic", plant)):
        for c in (0.0, 1.0):
            t, tq, _ = force_step("electric", dist, 10.0, {"compensation_gain": c}, plant_params, t_end=0.3)
            out[(name, c)] = (t, tq, step_metrics(t, tq, 0.0, 10.0))
    return out


def main(dist: str, out_dir: str):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        fmu = Fmu(f"{dist}/ElectricActuator.fmu", tmp)
        phi, tq, width, lost, small = torsion_cycle(fmu)
        eff = efficiency(fmu)
        i_max = 20.0
        env = envelope(fmu, i_max)
        heat = duty_cycle(fmu)
        l, f_c, i_ref = 1e-3, 2000.0, 2.0
        cl = current_step(fmu, l, f_c, i_ref)
    e3 = realistic_e3(dist)

    with open(out / "electric_characterisation.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["curve", "x", "y", "z"])
        w.writerows(("torsion_rad_torque_Nm", a, b, "") for a, b in zip(phi, tq))
        for v, pts in eff:
            w.writerows((f"efficiency_{v:g}V_torque_eta_motor_speed", *p) for p in pts)
        w.writerows(("envelope_torque_speed_current", p[0], p[1], p[2]) for p in env)
        w.writerows(("duty_time_winding_K_housing_K", *p[:3]) for p in heat)
        w.writerows(("current_step_time_current_voltage", *p) for p in cl)
        for (name, c), (t, y, _) in e3.items():
            w.writerows((f"e3_{name}_c{c:g}_time_torque", a, b, "") for a, b in zip(t, y))

    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    ax = axes[0, 0]
    ax.plot(phi / ARCMIN, tq, "b-", lw=1, label="FMU: slow +-60 N.m cycle, motor held")
    tt = np.linspace(-60, 60, 400)
    ax.plot(catalogue_torsion(tt) / ARCMIN, tt, "k--", lw=0.8, label="catalogue: K1, K2, K3 with T1, T2")
    ax.axhspan(-small, small, color="orange", alpha=0.2, label=f"+-4 %: lost motion {lost / ARCMIN:.2f} arcmin")
    ax.annotate("", xy=(width / 2 / ARCMIN, 0), xytext=(-width / 2 / ARCMIN, 0),
                arrowprops=dict(arrowstyle="<->", color="r"))
    ax.text(0, 3, f"hysteresis {width / ARCMIN:.2f} arcmin", color="r", ha="center", fontsize=8)
    ax.set(xlabel="torsion [arcmin]", ylabel="transmitted torque [N.m]", title="Torque against torsion")
    ax.legend(fontsize=8)
    ax = axes[0, 1]
    for v, pts in eff:
        if len(pts):
            ax.plot(pts[:, 0], pts[:, 1] * 100, "o-", ms=3,
                    label=f"{v:g} V (motor {pts[:, 2].min() * 30 / math.pi:.0f}-{pts[:, 2].max() * 30 / math.pi:.0f} rpm)")
    ax.axhline(FRICTION["gear_efficiency"] * 100, color="k", ls="--", lw=0.8, label="gear_efficiency")
    ax.set(xlabel="output torque [N.m]", ylabel="efficiency [%]", title="Efficiency (T_nl 5 N.cm, eta 80 %)")
    ax.legend(fontsize=8)
    ax = axes[0, 2]
    ax.plot(env[:, 0], env[:, 1] * 30 / math.pi, "o", ms=4, label="FMU: steady points")
    w_corner = (V_MAX - R * i_max) / K_W / N
    w = np.linspace(0, V_MAX / K_W / N, 100)
    t_lim = np.minimum(N * K_I * i_max, N * K_I * (V_MAX - K_W * N * w) / R)
    ax.plot(t_lim, w * 30 / math.pi, "k--", lw=0.8, label="N K_i min(I_max, (V_max - K_w N w) / R)")
    ax.axhline(w_corner * 30 / math.pi, color="gray", lw=0.6)
    ax.set(xlabel="output torque [N.m]", ylabel="joint speed [rpm]",
           title=f"Torque-speed envelope (48 V, {i_max:g} A)")
    ax.legend(fontsize=8)
    ax = axes[1, 0]
    ax.plot(heat[:, 0] / 60, heat[:, 1] - 273.15, label="winding")
    ax.plot(heat[:, 0] / 60, heat[:, 2] - 273.15, label="housing")
    t_max = 428.15
    hot = np.nonzero(heat[:, 1] > t_max)[0]
    t_cross = heat[hot[0], 0] if len(hot) else math.inf
    ax.axhline(t_max - 273.15, color="r", ls="--", lw=0.8, label="max_winding_temperature")
    if math.isfinite(t_cross):
        ax.axvline(t_cross / 60, color="r", lw=0.6)
    ax.set(xlabel="time [min]", ylabel="temperature [degC]", title="Duty cycle: 5 A 2 s on, 3 s off")
    ax.legend(fontsize=8)
    ax = axes[1, 1]
    ax.plot(cl[:, 0] * 1e3, cl[:, 1], "b-", label="FMU: current")
    ax.plot(cl[:, 0] * 1e3, i_ref * (1 - np.exp(-2 * math.pi * f_c * cl[:, 0])), "k--", lw=0.8,
            label="1 - exp(-2 pi f_c t)")
    ax.set(xlabel="time [ms]", ylabel="current [A]", title="Current-loop step, blocked rotor (2 kHz, 1 mH)")
    ax.legend(fontsize=8)
    ax = axes[1, 2]
    for (name, c), (t, y, _) in e3.items():
        ax.plot(t, y, ("-" if c else "--"), color=("b" if name == "realistic" else "gray"),
                label=f"{name} drive, {'compensated' if c else 'not compensated'}")
    ax.axhline(10.0, color="r", lw=0.6)
    ax.set(xlabel="time [s]", ylabel="torque [N.m]", title="E3 on a realistic drive")
    ax.legend(fontsize=8)
    for a in axes.flat:
        a.grid(True, alpha=0.4)
    fig.tight_layout()
    save_figure(fig, out / "electric_characterisation.png", dpi=110)

    tau = np.interp(i_ref * (1 - math.exp(-1)), cl[:, 1], cl[:, 0])
    print(f"electric characterisation: hysteresis loop width at zero torque {width / ARCMIN:.3f} arcmin "
          f"(hysteresis_loss 1 arcmin); lost motion at +-{small:g} N.m {lost / ARCMIN:.3f} arcmin")
    for v, pts in eff:
        if len(pts):
            print(f"electric characterisation: efficiency at {v:g} V: {pts[0, 1]:.1%} at {pts[0, 0]:.1f} N.m, "
                  f"{pts[-1, 1]:.1%} at {pts[-1, 0]:.1f} N.m")
    print(f"electric characterisation: envelope corner at {w_corner * 30 / math.pi:.1f} rpm "
          f"(V_max - R I_max) / (K_w N); largest current {env[:, 2].max():.3f} A (limit {i_max:g} A), "
          f"largest voltage {np.abs(env[:, 3]).max():.3f} V")
    print(f"electric characterisation: duty cycle reaches max_winding_temperature (155 degC) after "
          + (f"{t_cross:.0f} s" if math.isfinite(t_cross) else f"more than the {DUTY_RUN:.0f} s run"))
    print(f"electric characterisation: current-loop time constant {tau * 1e6:.2f} us (1/(2 pi f_c) = "
          f"{1e6 / (2 * math.pi * f_c):.2f} us)")
    for name in ("paper", "realistic"):
        s0, s1 = e3[(name, 0.0)][2]["settling_time"], e3[(name, 1.0)][2]["settling_time"]
        fmt = lambda s: f"{s * 1e3:.1f} ms" if math.isfinite(s) else "not within 0.3 s"
        ratio = f", {s0 / s1:.1f}x faster" if math.isfinite(s0) and s1 > 0 else ""
        print(f"electric characterisation: E3 on the {name} drive: 2 % settling {fmt(s1)} compensated, "
              f"{fmt(s0)} without{ratio}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])

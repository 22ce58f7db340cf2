"""E6 (seed 002 Figs. 4, 5b) and E8 (Fig. 10) as co-simulations of
SeaImpedanceController + SeaPlant: CSV data and PNG figures in report/."""

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from cosim import sea_loop, step_input, step_metrics
from report_figure import save as save_figure

T_STEP, AMP, H = 0.05, 0.1, 1e-4


def run_step(dist, params, t_end=0.5):
    loop = sea_loop(dist, params)
    loop.drive.append(step_input("ctrl", "joint_angle_reference", AMP, T_STEP))
    try:
        r = loop.run(t_end, H, [("plant", "joint_angle"), ("plant", "spring_torque"), ("ctrl", "motor_current")])
        pm = np.degrees(loop.slaves["ctrl"].get("phase_margin"))
    finally:
        loop.free()
    return r, pm


def write_csv(path, columns: dict):
    keys = list(columns)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        w.writerows(zip(*(columns[k] for k in keys)))


def step_figure(dist, out, name, title, cases):
    fig, ax = plt.subplots(figsize=(6, 3.6))
    cols, rows = {}, []
    for label, params in cases:
        r, pm = run_step(dist, params)
        t = r["time"]
        q = r["plant.joint_angle"]
        cols.setdefault("time_s", t)
        cols[f"joint_angle_rad[{label}]"] = q
        m = step_metrics(t, q, T_STEP, AMP)
        rows.append((label, pm, m))
        ax.plot(t, q / AMP, label=f"{label} (PM {pm:.1f} deg)")
    ax.plot(t, np.where(t >= T_STEP, 1.0, 0.0), "k--", lw=0.8, label="reference")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("q_j / q_des step [1]")
    ax.set_title(title, fontsize=10)
    ax.grid(True)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, out / f"{name}.png", dpi=120)
    plt.close(fig)
    write_csv(out / f"{name}.csv", cols)
    return rows


def describe(rows):
    for label, pm, m in rows:
        print(f"    {label:>28}: PM {pm:5.1f} deg, rise {m['rise_time'] * 1e3:5.1f} ms, "
              f"overshoot {m['overshoot'] * 100:5.1f} %, 2 % settling {m['settling_time'] * 1e3:6.1f} ms")


def main(dist, out_dir):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = step_figure(dist, out, "e6_steps_fn", "E6: step responses for f_n (seed 002 Fig. 4a)",
                       [(f"f_n = {f:g} Hz", {"natural_frequency": f}) for f in (12, 14, 16, 18, 20)])
    rises = [m["rise_time"] for _, _, m in rows]
    print(f"E6 (bandwidth grows with f_n): {'holds' if all(a > b for a, b in zip(rises, rises[1:])) else 'FAILS'}")
    describe(rows)
    # As in the paper's Fig. 5, filters and delays are taken out of the way
    # (5 kHz corners, no delays); with them, GS = 0.4 is unstable.
    ideal = {"velocity_filter_frequency": 5000.0, "torque_derivative_filter_frequency": 5000.0,
             "torque_feedback_delay": 0.0, "stiffness_feedback_delay": 0.0, "damping_feedback_delay": 0.0}
    rows = step_figure(dist, out, "e6_steps_gs", "E6: gain scale GS at f_n = 14 Hz, no filters or delays (Fig. 5b)",
                       [(f"GS = {g:g}", {"natural_frequency": 14.0, "gain_scale": g, **ideal})
                        for g in (0.4, 1.0, 1.5, 2.0)])
    m1 = next(m for label, _, m in rows if label == "GS = 1")
    m2 = next(m for label, _, m in rows if label == "GS = 2")
    ok = m2["rise_time"] > m1["rise_time"] and m2["overshoot"] > m1["overshoot"]
    print(f"E6 (GS = 2 rises slower and overshoots more than GS = 1): {'holds' if ok else 'FAILS'}")
    describe(rows)
    rows = step_figure(dist, out, "e6_steps_delays", "E6: 8 ms feedback delays at f_n = 14 Hz (seed 002 Fig. 4b, c)",
                       [("all delays 0.5 ms", {"natural_frequency": 14.0}),
                        ("damping delay 8 ms", {"natural_frequency": 14.0, "damping_feedback_delay": 8e-3}),
                        ("stiffness delay 8 ms", {"natural_frequency": 14.0, "stiffness_feedback_delay": 8e-3})])
    pm = {label: p for label, p, _ in rows}
    ok = pm["damping delay 8 ms"] < pm["stiffness delay 8 ms"]
    print(f"E6 (an 8 ms damping delay costs more phase margin than an 8 ms stiffness delay): "
          f"{'holds' if ok else 'FAILS'}")
    describe(rows)
    worse = max(rows[1:], key=lambda r: r[2]["overshoot"])[0]
    print(f"    in the time domain the {worse} case overshoots more")

    # E8: a 0.2 kg ball falls 20 cm onto the arm 0.3 m from the joint (inelastic, 10 ms contact).
    m_ball, h_drop, arm, contact, t0 = 0.2, 0.20, 0.3, 0.01, 0.05
    impulse = m_ball * np.sqrt(2 * 9.81 * h_drop) * arm
    loop = sea_loop(dist, {"natural_frequency": 14.0})
    loop.drive.append(lambda t: [("plant", "external_torque", -impulse / contact if t0 <= t < t0 + contact else 0.0)])
    try:
        r = loop.run(0.6, H, [("plant", "joint_angle"), ("plant", "spring_torque"), ("ctrl", "torque_command")])
    finally:
        loop.free()
    t, q = r["time"], np.degrees(r["plant.joint_angle"])
    write_csv(out / "e8_ball_drop.csv", {"time_s": t, "joint_angle_deg": q, "spring_torque_Nm": r["plant.spring_torque"],
                                         "torque_command_Nm": r["ctrl.torque_command"]})
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 4.5), sharex=True)
    a1.plot(t, q, "b-")
    a1.set_ylabel("joint angle [deg]")
    a1.set_title(f"E8: ball dropped from 20 cm on the arm (seed 002 Fig. 10)\npeak deviation "
                 f"{np.max(np.abs(q)):.2f} deg; the paper's: about 2.5 deg", fontsize=10)
    a1.grid(True)
    a2.plot(t, r["plant.spring_torque"], "b-", label="spring torque")
    a2.plot(t, r["ctrl.torque_command"], "r--", label="desired torque")
    a2.set_xlabel("time [s]")
    a2.set_ylabel("torque [N.m]")
    a2.grid(True)
    a2.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, out / "e8_ball_drop.png", dpi=120)
    plt.close(fig)
    peak = np.max(np.abs(q))
    settled = t[np.nonzero(np.abs(q) > 0.05 * peak)[0][-1]] - t0
    ok = settled <= 0.35
    print(f"E8 (returns to the reference within about 0.3 s): {'holds' if ok else 'FAILS'}: "
          f"impulse {impulse:.3f} N.m.s, peak deviation {peak:.2f} deg (paper: about 2.5 deg), "
          f"within 5 % of the peak {settled * 1e3:.0f} ms after impact")
    # The paper's only printed amplitude; "around" read as within 20 %.
    print(f"E8 note (Fig. 10 text: maximum angle deviation around 2.5 deg): ours {peak:.2f} deg, "
          f"{peak / 2.5 - 1:+.0%} from the paper's -> {'matches' if abs(peak / 2.5 - 1) <= 0.2 else 'DIFFERS'} "
          f"(the paper gives only the 20 cm drop height; the {m_ball:g} kg ball, its {arm:g} m lever arm and the "
          f"{contact * 1e3:g} ms inelastic contact are our assumptions)")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])

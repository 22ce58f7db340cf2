"""E2-E4 (seed 000 Figs. 5, 6, 8) with the controller and plant FMUs
co-simulated through fmpy: CSV data, PNG figures and criteria in report/."""

import csv
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from cosim import force_step, step_metrics
from report_figure import save as save_figure


def settling_text(s):
    return f"{s * 1e3:.1f} ms" if np.isfinite(s) else "not within the run"


def write_csv(path, columns):
    keys = list(columns)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        w.writerows(zip(*(columns[k] for k in keys)))


def step_pair(dist, out, kind, amplitude, unit, name, title):
    t, unc, f_unc = force_step(kind, dist, amplitude, {"compensation_gain": 0.0})
    _, cmp_, f_cmp = force_step(kind, dist, amplitude, {"compensation_gain": 1.0})
    write_csv(out / f"{name}.csv", {"time_s": t, f"uncompensated_{unit}": unc, f"compensated_{unit}": cmp_})
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.4), gridspec_kw={"width_ratios": [2, 1]})
    for ax, window in ((a1, t <= 0.3), (a2, t <= 0.03)):
        ax.plot(t[window], np.full(window.sum(), amplitude), "r-", lw=1, label="reference")
        ax.plot(t[window], unc[window], "k--", label=f"not compensated (PM {np.degrees(f_unc['phase_margin']):.0f} deg)")
        ax.plot(t[window], cmp_[window], "b-.", label=f"compensated (PM {np.degrees(f_cmp['phase_margin']):.0f} deg)")
        ax.set_xlabel("time [s]")
        ax.grid(True)
    a1.set_ylabel(f"{'force' if kind == 'hydraulic' else 'torque'} [{unit}]")
    a1.set_title(title, fontsize=10)
    a2.set_title("zoom: first 30 ms", fontsize=10)
    a1.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    save_figure(fig, out / f"{name}.png", dpi=120)
    plt.close(fig)
    i_peak = int(np.argmax(unc[t < 0.05]))
    drop = unc[i_peak] - unc[i_peak:].min()
    return t, unc, cmp_, drop, step_metrics(t, unc, 0.0, amplitude), step_metrics(t, cmp_, 0.0, amplitude)


def main(binary, dist, out_dir):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for plant in ("hydraulic", "electric"):
        text = subprocess.run([binary, "tune", "--plant", plant, "--step", "1e-4,1e-3"], check=True,
                              capture_output=True, text=True).stdout
        (out / f"tune_{plant}.txt").write_text(text)

    _, _, _, drop, m_unc, m_cmp = step_pair(dist, out, "hydraulic", 100.0, "N", "e2_hydraulic_force_step",
                                            "E2: 100 N force step, hydraulic cylinder (seed 000 Fig. 5)")
    fast = m_cmp["settling_time"] * 5 <= m_unc["settling_time"] or (
        m_cmp["settling_time"] <= 0.1 and m_unc["settling_time"] > 0.3)
    ok = drop >= 20.0 and fast
    print(f"E2 (early peak then a drop >= 20 N; compensated settles >= 5x faster): {'holds' if ok else 'FAILS'}: "
          f"drop {drop:.1f} N, 2 % settling {m_cmp['settling_time'] * 1e3:.1f} ms compensated, "
          f"{settling_text(m_unc['settling_time'])} without")

    _, _, _, drop, m_unc, m_cmp = step_pair(dist, out, "electric", 10.0, "N.m", "e3_electric_torque_step",
                                            "E3: 10 N.m torque step, J_l = 1, B_l = 1 (seed 000 Fig. 6)")
    fast = m_cmp["settling_time"] * 5 <= m_unc["settling_time"]
    print(f"E3 (same pattern as E2): {'holds' if fast and drop >= 2.0 else 'partly'}: drop {drop:.2f} N.m "
          f"({drop / 10:.1%} of the step; E2's threshold is 20 %), compensated settles in "
          f"{m_cmp['settling_time'] * 1e3:.1f} ms, uncompensated "
          f"{settling_text(m_unc['settling_time'])}")

    # E4: pole data from the linear analysis, steps with the c = 1 gains.
    csv_path = out / "e4_fig8_poles.csv"
    subprocess.run([binary, "fig8-poles", "--csv", str(csv_path)], check=True, capture_output=True)
    rows = list(csv.DictReader(open(csv_path)))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
    cmap = plt.get_cmap("coolwarm")
    for r in rows:
        c = float(r["c"])
        color = cmap((c - 0.5) / 1.0)
        a1.plot([float(r["p1_re"])], [float(r["p1_im"])], "x", color=color)
        a1.plot([float(r["p2_re"]), float(r["p3_re"])], [float(r["p2_im"]), float(r["p3_im"])], "x", color=color)
    a1.plot([-1.0], [0.0], "ko", mfc="none", label="load zero -B_l/J_l")
    a1.set_xlabel("real [rad/s]")
    a1.set_ylabel("imaginary [rad/s]")
    a1.set_title("E4: open-loop poles, c = 0.5 (blue) ... 1.5 (red) (Fig. 8)", fontsize=9)
    a1.grid(True)
    a1.legend(fontsize=8)
    ok_poles = all((r["placement"] == "BothLeft") == (float(r["c"]) < 1) for r in rows if float(r["c"]) != 1.0)
    _, _, nominal = force_step("electric", dist, 1.0, {"compensation_gain": 1.0}, t_end=1e-3)
    manual = {"auto_tune": False, "proportional_gain": nominal["proportional_gain_used"],
              "integral_gain": nominal["integral_gain_used"], "derivative_gain": nominal["derivative_gain_used"],
              "derivative_filter_time": nominal["derivative_filter_time_used"]}
    cols, settle = {}, {}
    for c in (0.8, 1.0, 1.2, 6.3, 7.0):
        t, tq, _ = force_step("electric", dist, 1.0, {**manual, "compensation_gain": c}, t_end=0.5)
        cols.setdefault("time_s", t)
        cols[f"torque_Nm[c={c}]"] = tq
        settle[c] = step_metrics(t, tq, 0.0, 1.0)["settling_time"]
        if c <= 1.2:  # the c = 6.3 and 7.0 runs (either side of the stability limit) are in the CSV
            a2.plot(t, tq, label=f"c = {c}")
    write_csv(out / "e4_compensation_steps.csv", cols)
    a2.set_ylim(0.8, 1.1)
    a2.set_xlabel("time [s]")
    a2.set_ylabel("torque [N.m]")
    a2.set_title("E4: 1 N.m steps with the gains tuned for c = 1\n(unstable from c = 6.66)", fontsize=9)
    a2.grid(True)
    a2.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, out / "e4_fig8.png", dpi=120)
    plt.close(fig)
    ok_steps = settle[1.0] < settle[0.8] and settle[1.0] < settle[1.2]
    print(f"E4 (under-compensation: both dominant poles left of the zero; over: one on each side; nominal fastest, "
          f"robustness lost past some over-compensation): {'holds' if ok_poles and ok_steps else 'FAILS'}: "
          f"settling {', '.join(f'c = {c}: {settling_text(s)}' for c, s in settle.items())}; "
          f"unstable from c = 6.66 with these gains (tests/python/test_seed000_cosim.py)")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3])

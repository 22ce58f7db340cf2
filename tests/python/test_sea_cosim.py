"""E6 and E8 of docs/model-reference.md as co-simulations of SeaImpedanceController + SeaPlant
through fmpy, checked against the paper's claims and an independent linear
model of S(14) built here with python-control."""

import sys

import control
import numpy as np
import pytest

from conftest import DIST, ROOT

sys.path.insert(0, str(ROOT / "scripts" / "experiments"))
from cosim import sea_loop, step_input, step_metrics  # noqa: E402

T_STEP, AMP, H = 0.05, 0.1, 1e-4
SEA = dict(I_m=0.2223, b_m=1.383, k=219.0, I_j=0.0140, b_j=0.0959, beta=5.134)


def step(ctrl_params=None, t_end=0.5, h=H):
    loop = sea_loop(str(DIST), ctrl_params)
    loop.drive.append(step_input("ctrl", "joint_angle_reference", AMP, T_STEP))
    try:
        gains = [loop.slaves["ctrl"].get(n) for n in
                 ("stiffness_gain_used", "damping_gain_used", "torque_gain_used", "torque_derivative_gain_used")]
        pm = np.degrees(loop.slaves["ctrl"].get("phase_margin"))
        r = loop.run(t_end, h, [("plant", "joint_angle"), ("ctrl", "motor_current")])
    finally:
        loop.free()
    return r, gains, pm


def linear_loop(gains, fqd=50.0, ftd=100.0, delays=(0.5e-3, 0.5e-3, 0.5e-3), extra_delay=0.0):
    """q_j from q_des and tau_ext: the documented plant equations in state space and the
    Fig. 3 controller in continuous time, wired with python-control; delays
    as Pade approximants (order 4, or 2 for the sampling delay)."""
    K_q, B_q, K_t, B_t = gains
    I_m, b_m, k, I_j, b_j, beta = (SEA[n] for n in ("I_m", "b_m", "k", "I_j", "b_j", "beta"))
    # x = [q_m, w_m, q_j, w_j]; I_m w_m' = beta i - b_m w_m - k (q_m - q_j);
    # I_j w_j' = k (q_m - q_j) - b_j w_j + tau_ext (S(2) plus the external torque).
    A = [[0, 1, 0, 0], [-k / I_m, -b_m / I_m, k / I_m, 0], [0, 0, 0, 1], [k / I_j, 0, -k / I_j, -b_j / I_j]]
    plant = control.ss(A, [[0, 0], [beta / I_m, 0], [0, 0], [0, 1 / I_j]], [[k, 0, -k, 0], [0, 0, 1, 0]],
                       np.zeros((2, 2)), inputs=["i", "tau_ext"], outputs=["tau_k", "q_j"], name="plant")

    def delay(T, u, y, order=4):
        sys = control.tf(*control.pade(T, order)) if T > 0 else control.tf([1], [1])
        return control.tf2ss(sys, inputs=[u], outputs=[y], name=f"delay_{y}")

    def rate(f, u, y):
        a = 2 * np.pi * f
        return control.tf2ss(control.tf([a, 0], [1, a]), inputs=[u], outputs=[y], name=f"rate_{y}")

    T_t, T_qs, T_qd = delays
    tau_des = control.summing_junction(inputs=["r_k", "r_b"], output="tau_des", name="tau_des")
    parts = [
        plant,
        delay(T_qs, "q_j", "q_s"),
        delay(T_qd, "q_j", "q_d"),
        delay(T_t, "tau_k", "tau_d"),
        delay(extra_delay, "i_cmd", "i", order=2),
        rate(fqd, "q_d", "v"),
        rate(ftd, "e", "edot"),
        control.ss([], [], [], [[K_q, -K_q]], inputs=["q_des", "q_s"], outputs=["r_k"], name="stiffness"),
        control.ss([], [], [], [[-B_q]], inputs=["v"], outputs=["r_b"], name="damping"),
        tau_des,
        control.summing_junction(inputs=["tau_des", "-tau_d"], output="e", name="error"),
        control.ss([], [], [], [[1 / beta, K_t, B_t]], inputs=["tau_des", "e", "edot"], outputs=["i_cmd"],
                   name="torque_pd"),
    ]
    return control.interconnect(parts, inputs=["q_des", "tau_ext"], outputs=["q_j"])


def linear_step(gains, t, fqd=50.0, ftd=100.0, delays=(0.5e-3, 0.5e-3, 0.5e-3), extra_delay=0.0):
    """q_j for a q_des step, from linear_loop."""
    cl = linear_loop(gains, fqd, ftd, delays, extra_delay)[0, 0]
    _, y = control.forced_response(cl, T=t, U=np.where(t >= T_STEP, AMP, 0.0))
    return np.asarray(y).ravel()


@pytest.mark.parametrize("f_n", [12.0, 20.0])
def test_cosimulated_step_agrees_with_linear_s14(f_n):
    r, gains, _ = step({"natural_frequency": f_n})
    t = r["time"]
    # 1.5 steps: one step of Jacobi delay plus half a step of hold.
    y_lin = linear_step(gains, t, extra_delay=1.5 * H)
    err = np.max(np.abs(r["plant.joint_angle"] - y_lin))
    print(f"f_n = {f_n}: max |co-sim - linear S(14)| = {err:.2e} rad ({err / AMP:.2%} of the step)")
    # Stated tolerance: 0.1 % of the step (measured: about 3e-5 of it).
    assert err < 1e-3 * AMP


def test_bandwidth_grows_with_natural_frequency():
    rise = []
    for f_n in (12.0, 14.0, 16.0, 18.0, 20.0):
        r, _, _ = step({"natural_frequency": f_n})
        m = step_metrics(r["time"], r["plant.joint_angle"], T_STEP, AMP)
        rise.append(m["rise_time"])
    print("rise times [ms]:", [round(x * 1e3, 2) for x in rise])
    assert all(a > b for a, b in zip(rise, rise[1:]))


def test_gain_scale_two_rises_slower_and_overshoots_more():
    m = {}
    for gs in (1.0, 2.0):
        r, _, _ = step({"natural_frequency": 14.0, "gain_scale": gs})
        m[gs] = step_metrics(r["time"], r["plant.joint_angle"], T_STEP, AMP)
    print(m)
    assert m[2.0]["rise_time"] > m[1.0]["rise_time"]
    assert m[2.0]["overshoot"] > m[1.0]["overshoot"]


def independent_phase_margin(gains, fqd=50.0, ftd=100.0, T_t=0.5e-3, T_qs=0.5e-3, T_qd=0.5e-3):
    """Outer loop broken at tau_des, inner loop closed, delays exact: numpy only."""
    K_q, B_q, K_t, B_t = gains
    w = np.logspace(0, 4, 200001)
    s = 1j * w
    P_L = 1 / (SEA["I_j"] * s**2 + SEA["b_j"] * s)
    r = (SEA["I_j"] * s**2 + SEA["b_j"] * s) / (SEA["I_j"] * s**2 + SEA["b_j"] * s + SEA["k"])
    P_F = SEA["beta"] * r * SEA["k"] / (SEA["I_m"] * s**2 + SEA["b_m"] * s + r * SEA["k"])
    Q = lambda f: 2 * np.pi * f / (s + 2 * np.pi * f)  # noqa: E731
    C = K_t + B_t * Q(ftd) * s
    P_C = P_F * (1 / SEA["beta"] + C) / (1 + P_F * C * np.exp(-T_t * s))
    L = P_C * P_L * (np.exp(-T_qd * s) * B_q * Q(fqd) * s + np.exp(-T_qs * s) * K_q)
    i = np.nonzero(np.diff(np.sign(np.abs(L) - 1)))[0][0]
    phase = np.unwrap(np.angle(L))
    return 180.0 + np.degrees(phase[i])


def test_e5_phase_margins_match_table1_independently():
    printed = {12: 49.1, 14: 47.0, 16: 43.6, 18: 39.9, 20: 36.4}
    for f_n, pm_paper in printed.items():
        r, gains, pm_fmu = step({"natural_frequency": float(f_n)}, t_end=1e-3)
        pm_numpy = independent_phase_margin(gains)
        assert abs(pm_fmu - pm_numpy) < 0.05, (f_n, pm_fmu, pm_numpy)
        assert abs(pm_numpy - pm_paper) < 0.5, (f_n, pm_numpy, pm_paper)


def test_damping_delay_costs_more_phase_margin_than_stiffness_delay():
    """Seed 002 Fig. 4(b), (c) at f_n = 14 Hz: 8 ms in the damping loop versus
    8 ms in the stiffness loop (torque delay 0.5 ms in both)."""
    res = {}
    for case, params in {
        "damping": {"damping_feedback_delay": 8e-3},
        "stiffness": {"stiffness_feedback_delay": 8e-3},
    }.items():
        r, gains, pm = step({"natural_frequency": 14.0, **params}, t_end=1.0)
        delays = (0.5e-3, params.get("stiffness_feedback_delay", 0.5e-3), params.get("damping_feedback_delay", 0.5e-3))
        assert abs(pm - independent_phase_margin(gains, T_qs=delays[1], T_qd=delays[2])) < 0.05
        m = step_metrics(r["time"], r["plant.joint_angle"], T_STEP, AMP)
        res[case] = (pm, m)
    print("8 ms delay cases (PM [deg], step metrics):", res)
    assert res["damping"][0] < res["stiffness"][0]


def test_e8_ball_drop_recovers_within_about_0_3_s():
    """The co-simulated deviation against linear_loop driven by the same torque
    pulse on tau_ext, and the recovery of the paper's Fig. 10."""
    # A 0.2 kg ball falling 20 cm onto the arm 0.3 m from the joint, fully
    # inelastic, transfers its momentum over 10 ms.
    m, h_drop, arm, contact = 0.2, 0.20, 0.3, 0.01
    impulse = m * np.sqrt(2 * 9.81 * h_drop) * arm  # N.m.s
    t0 = 0.05
    pulse = lambda t: np.where((t0 <= t) & (t < t0 + contact), -impulse / contact, 0.0)  # noqa: E731
    loop = sea_loop(str(DIST), {"natural_frequency": 14.0})
    loop.drive.append(lambda t: [("plant", "external_torque", float(pulse(t)))])
    try:
        gains = [loop.slaves["ctrl"].get(n) for n in
                 ("stiffness_gain_used", "damping_gain_used", "torque_gain_used", "torque_derivative_gain_used")]
        r = loop.run(0.6, H, [("plant", "joint_angle"), ("plant", "spring_torque"), ("ctrl", "torque_command")])
    finally:
        loop.free()
    q = np.degrees(r["plant.joint_angle"])
    peak = np.max(np.abs(q))
    after = np.abs(q[r["time"] >= t0 + 0.3])
    print(f"E8: impulse {impulse:.3f} N.m.s, peak deviation {peak:.2f} deg, "
          f"largest deviation 0.3 s after impact {after.max():.3f} deg")
    assert peak > 0.1
    assert after.max() < 0.1 * peak
    # The master holds external_torque over each step, so tau_ext enters the linear loop through a ZOH at H;
    # the controller's sampling is the 1.5 H of test_cosimulated_step_agrees_with_linear_s14.
    t = r["time"]
    cl = control.c2d(control.ss(linear_loop(gains, extra_delay=1.5 * H)[0, 1]), H, "zoh")
    _, q_lin = control.forced_response(cl, T=t, U=pulse(t))
    q_lin = np.degrees(np.asarray(q_lin).ravel())
    i_sim, i_lin = np.argmax(np.abs(q)), np.argmax(np.abs(q_lin))
    err = np.max(np.abs(q - q_lin)) / abs(q_lin[i_lin])
    print(f"E8: linear deviation {q_lin[i_lin]:.4f} deg at {t[i_lin] * 1e3:.1f} ms (co-sim {q[i_sim]:.4f} deg at "
          f"{t[i_sim] * 1e3:.1f} ms); max |co-sim - linear| = {err:.1e} of the peak")
    # Stated tolerance: 0.1 % of the predicted peak over the whole 0.6 s (measured: about 4e-6 of it; the
    # prediction with tau_ext's sign flipped is off by 200 %, scaled by 2 by 50 %, by 1/2 by 100 %, and without
    # the 1.5 H sampling delay by 0.3 %).
    assert err < 1e-3


@pytest.mark.parametrize("f_n", [12.0, 14.0, 20.0, 30.0])
def test_fmu_gains_make_the_characteristic_polynomial_critically_damped(f_n):
    """Expand S(14)'s delay- and filter-free denominator with numpy from the
    block diagram: D_F + beta k D_L C + beta k (1/beta + C)(B_q s + K_q),
    D_L = I_j s^2 + b_j s, D_F = (I_m s^2 + b_m s)(D_L + k) + k D_L, C = K_t + B_t s."""
    _, gains, _ = step({"natural_frequency": f_n}, t_end=1e-4)
    K_q, B_q, K_t, B_t = gains
    P = np.polynomial.Polynomial
    I_m, b_m, k, I_j, b_j, beta = (SEA[n] for n in ("I_m", "b_m", "k", "I_j", "b_j", "beta"))
    D_L = P([0, b_j, I_j])
    D_F = P([0, b_m, I_m]) * (D_L + k) + k * D_L
    C = P([K_t, B_t])
    char = D_F + beta * k * D_L * C + beta * k * (1 / beta + C) * P([K_q, B_q])
    w = 2 * np.pi * f_n
    want = I_m * I_j * P([w, 1]) ** 4
    assert np.allclose(char.coef, want.coef, rtol=1e-9, atol=0), (char.coef, want.coef)

"""E2-E4 of docs/model-reference.md as co-simulations of the seed 000 controller FMUs with
their plants through fmpy, and the tuned loops' margins recomputed with
python-control on a linear model written out here from H(5), H(7), H(12)-H(15)."""

import sys

import control
import numpy as np
import pytest

from conftest import DIST, ROOT

sys.path.insert(0, str(ROOT / "scripts" / "experiments"))
from cosim import force_step, step_metrics  # noqa: E402

H = 1e-4

# The documented defaults (docs/model-reference.md).
HYD = dict(d_p=0.016, d_r=0.010, L=0.08, V0=1e-6, beta=1.3e9, p_s=16e6, p_t=0.0, Q_n=4.1667e-5, dp_n=3.5e6,
           w_v=1600.0, D_v=0.5, M=50.0, B=700.0, x0=0.04, p_b0=8e6)
ELE = dict(N=100.0, K_te=2.7e4, J_m=4e-5, B_m=1e-4, K_i=0.1, K_w=0.1, R=1.0, J_l=1.0, B_l=1.0)


def hydraulic_models(K=0.0):
    """(F/u, v/u, A_e/K_qe) at the E2 start point, valve opening P->A; a load
    spring K [N/m] adds K/s to the load's impedance F/v."""
    p = HYD
    A_a = np.pi * p["d_p"] ** 2 / 4
    A_b = np.pi * (p["d_p"] ** 2 - p["d_r"] ** 2) / 4
    alpha = A_b / A_a
    V_a, V_b = p["V0"] + A_a * p["x0"], p["V0"] + A_b * (p["L"] - p["x0"])
    p_b, p_a = p["p_b0"], alpha * p["p_b0"]
    K_v = p["Q_n"] / np.sqrt(p["dp_n"])
    K_qa, K_qb = K_v * np.sqrt(p["p_s"] - p_a), K_v * np.sqrt(p_b - p["p_t"])
    K_th = A_a * p["beta"] * (1 / V_a + alpha / V_b)                      # H(12)
    A_e = A_a * (V_b + alpha**2 * V_a) / (V_b + alpha * V_a)              # H(14)
    K_qe = (V_b * K_qa + alpha * V_a * K_qb) / (V_b + alpha * V_a)        # H(15)
    s = control.tf("s")
    load = p["M"] * s + p["B"] + (K / s if K else 0)
    valve = p["w_v"] ** 2 / (s**2 + 2 * p["D_v"] * p["w_v"] * s + p["w_v"] ** 2)
    F_per_xs = K_th * K_qe * load / (s * load + K_th * A_e)               # H(5), K_pe = 0 (centred valve)
    F_per_u = valve * F_per_xs
    if K:
        F_per_u = control.minreal(F_per_u, verbose=False)
    # With a spring the algebra leaves common factors s (load = M s + B + K/s)
    # that would be hidden modes at z = 1 of the sampled loop: cancel them.
    velocity = F_per_u / load
    if K:
        velocity = control.minreal(velocity, verbose=False)
    return F_per_u, velocity, A_e / K_qe


def electric_models():
    """(T/V of H(7), w_l/V, velocity gain of H(11))."""
    e = ELE
    s = control.tf("s")
    load = e["J_l"] * s + e["B_l"]
    psi = e["J_l"] * s**2 + e["B_l"] * s + e["K_te"]
    T_per_V = e["K_i"] * e["K_te"] * load * e["N"] / (
        psi * e["N"] ** 2 * (e["R"] * (e["J_m"] * s + e["B_m"]) + e["K_i"] * e["K_w"]) + e["R"] * e["K_te"] * load)
    k_v = e["N"] * e["R"] / e["K_i"] * (e["K_i"] * e["K_w"] / e["R"] + e["B_m"])
    return T_per_V, T_per_V / load, k_v


def pid_z(f, h):
    """C(z) from the controller's difference equations: u_k = K_p e_k + I_k + D_k,
    I_k = I_(k-1) + K_i h e_k, D_k = (T_f D_(k-1) + K_d (e_k - e_(k-1))) / (T_f + h)."""
    z = control.tf([1, 0], [1], h)
    kp, ki, kd, tf = (f[n] for n in ("proportional_gain_used", "integral_gain_used", "derivative_gain_used",
                                     "derivative_filter_time_used"))
    c = kp + ki * h * z / (z - 1)
    if kd > 0:
        c = c + kd * (z - 1) / ((tf + h) * z - tf)
    return c


def sampled_loop(plant, velocity, k_fb, c, figures, h, k_acc=0.0, f_acc=100.0):
    """Open loop L(z) in state space: PID, one step of delay, ZOH plant; the
    compensation c k_fb v from the sampled velocity is applied one step late
    together with the PID output. With k_acc the acceleration term c k_acc a
    is added, a = (2 pi f_acc s / (s + 2 pi f_acc)) v on the sampled velocity,
    discretised by scipy with a first-order (triangle) hold: the velocity
    taken linear between samples, as the controller's filter assumes."""
    delay = control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], h)
    G = control.c2d(control.ss(plant), h, "zoh")
    u_per_pid = delay
    if c:
        Gv = control.c2d(control.ss(velocity), h, "zoh")
        comp = k_fb * Gv
        if k_acc:
            a = 2 * np.pi * f_acc
            comp = comp + k_acc * control.series(Gv, control.c2d(control.ss(control.tf([a, 0], [1, a])), h, "foh"))
        u_per_pid = control.feedback(delay, c * comp, sign=1)
    return control.series(control.ss(pid_z(figures, h)), u_per_pid, G)


def independent_margin_deg(L, h):
    """Smallest angle between L(e^jwh) and -1 over the gain crossovers."""
    w = np.logspace(-1, np.log10(np.pi / h) - 1e-6, 40000)
    resp = L(np.exp(1j * w * h)).ravel()
    mag = np.abs(resp)
    idx = np.nonzero(np.diff(np.sign(mag - 1)))[0]
    return min(180 - abs(np.degrees(np.angle(resp[i]))) for i in idx)


@pytest.mark.parametrize("kind", ["hydraulic", "electric"])
@pytest.mark.parametrize("c", [0.0, 1.0])
def test_tuned_loops_have_60_degrees_by_python_control(kind, c):
    _, _, fig = force_step(kind, str(DIST), 1.0, {"compensation_gain": c}, t_end=1e-3)
    plant, velocity, k_fb = hydraulic_models() if kind == "hydraulic" else electric_models()
    L = sampled_loop(plant, velocity, k_fb, c, fig, H)
    pm = independent_margin_deg(L, H)
    poles = control.poles(control.feedback(L, 1))
    print(f"{kind} c = {c}: PM FMU {np.degrees(fig['phase_margin']):.2f} deg, python-control loop {pm:.2f} deg")
    assert np.all(np.abs(poles) < 1), "closed loop unstable"
    assert pm >= 60.0 - 0.05
    assert abs(pm - np.degrees(fig["phase_margin"])) < 0.5


@pytest.mark.parametrize("K", [100.0, 1e4])
def test_a_load_spring_tunes_conditionally_stable_by_python_control(K):
    """With a load spring the force integrates the valve flow; the tuned loop
    is conditionally stable. python-control, on the linear model written out
    here, must find the FMU's phase margin, and instability just beyond both
    of its gain margins (up: gain_margin; down: gain_reduction_margin)."""
    p = {"load_stiffness": K}
    _, _, fig = force_step("hydraulic", str(DIST), 1.0, dict(p), dict(p), t_end=1e-3)
    plant, velocity, k_fb = hydraulic_models(K)
    L = sampled_loop(plant, velocity, k_fb, 1.0, fig, H)

    def stable(scale):
        return bool(np.all(np.abs(control.poles(control.feedback(scale * L, 1))) < 1))

    up, down = fig["gain_margin"], fig["gain_reduction_margin"]
    print(f"K = {K} N/m: PM {np.degrees(fig['phase_margin']):.2f} deg, gain margin {up:.3f}, reduction {down:.1f}")
    assert 2.0 <= down < np.inf and up >= 2.0
    assert stable(1.0)
    assert stable(0.95 * up) and not stable(1.05 * up)
    assert stable(1 / (0.95 * down)) and not stable(1 / (1.05 * down))
    pm = independent_margin_deg(L, H)
    assert pm >= 60.0 - 0.05 and abs(pm - np.degrees(fig["phase_margin"])) < 0.5


def test_a_stiff_load_spring_cosimulates_to_its_static_deflection():
    """100 N step against a 1e4 N/m spring: the force settles as the tuned
    linear loop predicts and the piston comes to rest at x0 + F / K."""
    from cosim import hydraulic_loop, step_input

    K, F = 1e4, 100.0
    loop = hydraulic_loop(str(DIST), {"load_stiffness": K}, {"load_stiffness": K})
    loop.drive.append(step_input("ctrl", "force_reference", F, 0.0))
    try:
        predicted = loop.slaves["ctrl"].get("predicted_settling_time")
        r = loop.run(1.0, H, [("plant", "force"), ("plant", "position")])
    finally:
        loop.free()
    m = step_metrics(r["time"], r["plant.force"], 0.0, F)
    print(f"settling {m['settling_time'] * 1e3:.1f} ms (predicted {predicted * 1e3:.1f} ms), "
          f"position {r['plant.position'][-1] * 1e3:.3f} mm")
    # Observed 69.4 ms against the linear prediction's 57.7 ms (1.20 x: the
    # spring moves the operating point off the linearisation); both sides
    # bounded, so a loop faster than the tuned one fails too.
    assert 0.8 * predicted < m["settling_time"] < 1.5 * predicted
    assert abs(r["plant.position"][-1] - (HYD["x0"] + F / K)) < 2e-5


def linear_step(kind, c, figures, t_end):
    """Unit-step response of the sampled linear loop (python-control, the
    model written out above) with the FMU's gains, at the steps of H."""
    plant, velocity, k_fb = hydraulic_models() if kind == "hydraulic" else electric_models()
    closed = control.feedback(sampled_loop(plant, velocity, k_fb, c, figures, H), 1)
    t = np.arange(int(round(t_end / H)) + 1) * H
    _, y = control.step_response(closed, t)
    return t, np.ravel(y)


# Largest deviation of the co-simulated step from the linear loop's, as a
# fraction of the step (compensated, uncompensated), as printed: E2
# 7.81e-3 / 2.31e-2 (the valve's square-root flow and the chambers'
# volumes are not linear), allowed 1.5 times that; E3 4.6e-12 / 5.4e-12
# (the electric plant is linear: rounding only), allowed 5e-11.
DEVIATION = {"hydraulic": (0.012, 0.035), "electric": (5e-11, 5e-11)}


def check_against_the_linear_loops(label, kind, t, y_cmp, y_unc, amplitude, fig_cmp, fig_unc):
    """The co-simulated steps against the linear loops' (python-control):
    the compensated settling time to the sample, the FMU's own
    predicted_settling_time to within a sample of it, both responses close
    to their linear ones; and the uncompensated linear loop, run until it
    settles, at least 5 times slower than the compensated one."""
    m_cmp = step_metrics(t, y_cmp, 0.0, amplitude)["settling_time"]
    m_unc = step_metrics(t, y_unc, 0.0, amplitude)["settling_time"]
    t_lin, lin_cmp = linear_step(kind, 1.0, fig_cmp, t[-1])
    _, lin_unc = linear_step(kind, 0.0, fig_unc, t[-1])
    assert len(t_lin) == len(t) and np.allclose(t_lin, t, atol=1e-9)
    s_cmp = step_metrics(t_lin, lin_cmp, 0.0, 1.0)["settling_time"]
    t_long, long_unc = linear_step(kind, 0.0, fig_unc, 5.0)
    s_unc = step_metrics(t_long, long_unc, 0.0, 1.0)["settling_time"]
    dev_cmp = np.max(np.abs(y_cmp / amplitude - lin_cmp))
    dev_unc = np.max(np.abs(y_unc / amplitude - lin_unc))
    predicted = fig_cmp["predicted_settling_time"]
    print(f"{label}: compensated settling {m_cmp * 1e3:.4f} ms, linear {s_cmp * 1e3:.4f} ms, "
          f"FMU's prediction {predicted * 1e3:.4f} ms; uncompensated linear {s_unc * 1e3:.1f} ms "
          f"(co-simulation {m_unc}); deviation from the linear steps {dev_cmp:.2e} / {dev_unc:.2e}")
    assert np.isfinite(s_cmp) and np.isfinite(s_unc)
    # The settling times are sample times (step_metrics): the same sample.
    assert abs(m_cmp - s_cmp) < 0.5 * H
    assert abs(predicted - s_cmp) < H
    assert dev_cmp < DEVIATION[kind][0] and dev_unc < DEVIATION[kind][1]
    assert s_cmp * 5 <= s_unc
    # Not settled within the run, as its linear model predicts.
    assert (m_unc > t[-1]) == (s_unc > t[-1])


def test_e2_hydraulic_force_step():
    """Seed 000 Fig. 5: 100 N step from rest at mid stroke, 0.3 s, 0.1 ms."""
    t, f_unc, fig_unc = force_step("hydraulic", str(DIST), 100.0, {"compensation_gain": 0.0})
    _, f_cmp, fig_cmp = force_step("hydraulic", str(DIST), 100.0, {"compensation_gain": 1.0})
    i_peak = int(np.argmax(f_unc[t < 0.05]))
    drop = f_unc[i_peak] - f_unc[i_peak:].min()
    print(f"E2: uncompensated peak {f_unc[i_peak]:.1f} N at {t[i_peak] * 1e3:.1f} ms, drop {drop:.1f} N")
    assert drop >= 20.0
    check_against_the_linear_loops("E2", "hydraulic", t, f_cmp, f_unc, 100.0, fig_cmp, fig_unc)


def test_e3_electric_torque_step():
    """Seed 000 Fig. 6: 10 N.m step, J_l = 1, B_l = 1."""
    t, tq_unc, fig_unc = force_step("electric", str(DIST), 10.0, {"compensation_gain": 0.0})
    _, tq_cmp, fig_cmp = force_step("electric", str(DIST), 10.0, {"compensation_gain": 1.0})
    i_peak = int(np.argmax(tq_unc[t < 0.05]))
    drop = tq_unc[i_peak] - tq_unc[i_peak:].min()
    print(f"E3: uncompensated peak {tq_unc[i_peak]:.2f} N.m, drop {drop:.2f} N.m ({drop / 10:.0%} of the step)")
    # The same pattern as E2: an early peak, a drop as the load starts to move, and a much faster compensated loop.
    assert drop >= 0.15 * 10.0
    check_against_the_linear_loops("E3", "electric", t, tq_cmp, tq_unc, 10.0, fig_cmp, fig_unc)


def open_loop_poles(c):
    """Poles of H(7) with the compensation c k_v w_l fed back (velocity term)."""
    e = ELE
    P = np.polynomial.Polynomial
    load = P([e["B_l"], e["J_l"]])
    psi = P([e["K_te"], e["B_l"], e["J_l"]])
    den = psi * e["N"] ** 2 * P([e["R"] * e["B_m"] + e["K_i"] * e["K_w"], e["R"] * e["J_m"]]) + e["R"] * e["K_te"] * load
    k_v = electric_models()[2]
    return (den - c * k_v * e["K_i"] * e["K_te"] * e["N"]).roots()


def test_e4_pole_placement_relative_to_the_load_zero():
    zero = -ELE["B_l"] / ELE["J_l"]
    for c in (0.5, 0.7, 0.9, 1.1, 1.3, 1.5):
        poles = sorted(open_loop_poles(c), key=abs)[:2]
        real = sorted(p.real for p in poles)
        if c < 1:
            assert all(r < zero for r in real), (c, poles)
        else:
            assert real[0] < zero < real[1], (c, poles)


def nominal_manual_gains():
    _, _, nominal = force_step("electric", str(DIST), 1.0, {"compensation_gain": 1.0}, t_end=1e-3)
    manual = {"auto_tune": False, "proportional_gain": nominal["proportional_gain_used"],
              "integral_gain": nominal["integral_gain_used"], "derivative_gain": nominal["derivative_gain_used"],
              "derivative_filter_time": nominal["derivative_filter_time_used"]}
    return nominal, manual


def test_e4_compensation_gain_orders_speed_and_loses_robustness():
    """Electric loop with the gains tuned at c = 1, then run at c = 0.8, 1.0, 1.2;
    and the c from which the loop is unstable with those gains."""
    nominal, manual = nominal_manual_gains()
    m = {}
    for c in (0.8, 1.0, 1.2):
        t, tq, _ = force_step("electric", str(DIST), 1.0, {**manual, "compensation_gain": c}, t_end=0.5)
        m[c] = step_metrics(t, tq, 0.0, 1.0)
        m[c]["error_at_0.5s"] = abs(tq[-1] - 1.0)
    print("E4 with the nominal gains:", m)
    # Nominal compensation is the fastest; under-compensation leaves the slow
    # pole near the load zero (a creeping tail), over-compensation overshoots
    # and creeps back from above.
    assert m[1.0]["settling_time"] < m[0.8]["settling_time"]
    assert m[1.0]["settling_time"] < m[1.2]["settling_time"]
    assert m[1.2]["overshoot"] > m[1.0]["overshoot"]
    # Linear stability boundary of the sampled loop with these gains (bisection).
    plant, velocity, k_v = electric_models()

    def stable(c):
        L = sampled_loop(plant, velocity, k_v, c, nominal, H)
        return np.abs(control.poles(control.feedback(L, 1))).max() < 1.0

    lo, hi = 1.0, 10.0
    assert stable(lo) and not stable(hi)
    while hi - lo > 0.01:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    print(f"E4: with the nominal gains the loop is unstable from c = {hi:.2f} (linear, sampled)")
    # The co-simulation agrees: it converges just below the boundary and, just
    # above it, ends in a voltage-saturated limit cycle.
    for c, converges in ((lo - 0.3, True), (hi + 0.3, False)):
        t, tq, _ = force_step("electric", str(DIST), 1.0, {**manual, "compensation_gain": c}, t_end=2.0)
        assert (np.abs(tq[t > 1.5] - 1.0).max() < 0.05) == converges, (c, converges)


@pytest.mark.parametrize("kind,amplitude", [("hydraulic", 1.0), ("electric", 0.1)])
@pytest.mark.parametrize("c", [0.0, 1.0])
def test_linear_prediction_matches_cosimulated_small_step(kind, amplitude, c):
    t, y, fig = force_step(kind, str(DIST), amplitude, {"compensation_gain": c}, t_end=0.1)
    plant, velocity, k_fb = hydraulic_models() if kind == "hydraulic" else electric_models()
    cl = control.feedback(sampled_loop(plant, velocity, k_fb, c, fig, H), 1)
    _, y_lin = control.forced_response(cl, T=t, U=np.full(len(t), amplitude))
    # The co-simulation records the plant at t_k after the controller saw t_(k-1): same sampling as the model.
    err = np.max(np.abs(y - np.asarray(y_lin).ravel())) / amplitude
    print(f"{kind} c = {c}: max |co-sim - linear| = {err:.2%} of the step")
    # Stated tolerance: 3 % of the step (the hydraulic valve's flow-pressure gain is neglected at x_s = 0).
    assert err < 0.03


# 20 N keeps the piston inside the stroke for the second simulated (against
# the 1e8 N/m end stop a force loop sampled at 1 kHz is not the loop it was
# tuned for), and 1 N.m keeps the motor below its 48 V limit (10 N.m on the
# free load needs 100 V in steady state).
@pytest.mark.parametrize("kind,amplitude", [("hydraulic", 20.0), ("electric", 1.0)])
@pytest.mark.parametrize("c", [0.0, 1.0])
def test_loops_tuned_for_one_millisecond_stay_stable(kind, amplitude, c):
    t, y, fig = force_step(kind, str(DIST), amplitude, {"compensation_gain": c, "sample_period": 1e-3},
                           t_end=1.0, h=1e-3)
    print(f"{kind} c = {c} at 1 ms: PM {np.degrees(fig['phase_margin']):.1f} deg, "
          f"final {y[-1]:.3f}, max {y.max():.3f}")
    assert np.all(np.isfinite(y)) and np.abs(y).max() < 1.5 * amplitude
    # No growing oscillation: the last 0.2 s vary less than the 0.2 s before them.
    assert np.ptp(y[t > 0.8]) <= np.ptp(y[(t > 0.6) & (t <= 0.8)]) + 1e-9 * amplitude
    assert np.degrees(fig["phase_margin"]) >= 60.0 - 1e-6


def test_acceleration_term_changes_the_electric_response_only_in_the_transient():
    """Seed 000 calls the J_m a_l term of H(11) negligible in the frequency
    range of interest. Measured on the 10 N.m step: it matters while the load
    accelerates (the first tens of ms) and vanishes after. The change it makes
    is checked against the sampled linear loop with the documented term
    (N R / K_i) J_m a_l, a_l the 100 Hz filtered derivative of the sampled
    load velocity."""
    t, without, fig = force_step("electric", str(DIST), 10.0, {"compensation_gain": 1.0})
    _, with_acc, _ = force_step("electric", str(DIST), 10.0,
                                {"compensation_gain": 1.0, "include_acceleration_term": True})
    d = np.abs(with_acc - without)
    print(f"acceleration term: peak change {d.max():.3f} N.m ({d.max() / 10:.1%} of the step) at "
          f"{t[np.argmax(d)] * 1e3:.1f} ms; after 20 ms {d[t > 0.02].max():.3f} N.m, after 50 ms {d[t > 0.05].max():.4f} N.m")
    assert d[t > 0.05].max() < 0.01 * 10.0
    plant, velocity, k_v = electric_models()
    k_a = ELE["N"] * ELE["R"] / ELE["K_i"] * ELE["J_m"]

    def linear(k_acc):
        cl = control.feedback(sampled_loop(plant, velocity, k_v, 1.0, fig, H, k_acc=k_acc), 1)
        return np.asarray(control.forced_response(cl, T=t, U=np.full(len(t), 10.0))[1]).ravel()

    d_sim, d_lin = with_acc - without, linear(k_a) - linear(0.0)
    i_sim, i_lin = np.argmax(np.abs(d_sim)), np.argmax(np.abs(d_lin))
    err = np.max(np.abs(d_sim - d_lin)) / abs(d_lin[i_lin])
    print(f"linear prediction: change {d_lin[i_lin]:.4f} N.m at {t[i_lin] * 1e3:.1f} ms (co-sim {d_sim[i_sim]:.4f} N.m "
          f"at {t[i_sim] * 1e3:.1f} ms); max |co-sim - linear| over 0.3 s = {err:.1e} of the peak change")
    # The step stays below the voltage limit (the loops match the linear model to 5e-11 N.m), so the whole
    # difference trajectory is compared. Stated tolerance: 0.1 % of the predicted peak change (measured: about
    # 7e-12 of it; the prediction with the term's sign flipped is off by 210 %, scaled by 2 by 53 %, by 1/2 by
    # 110 %, and with the filter discretised by ZOH instead of the first-order hold by 3.3 %).
    assert err < 1e-3

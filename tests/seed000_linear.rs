//! Seed 000 linear analysis and PID tuning against independent references:
//! hand formulas from docs/model-reference.md and the paper (constants restated here), the
//! nonlinear plant models simulated in-process, and a second evaluation of
//! the sampled loops that shares no code with the tuner (the ZOH frequency
//! response as an aliasing sum of the continuous plant, the PID's C(z)
//! written from its difference equation, a closed-loop simulation driving
//! the `Pid` runtime).

mod common;

use actuator_fmus::analysis::electric_linear::{self, Compensation, Placement};
use actuator_fmus::analysis::hydraulic_linear::{linearise, OperatingPoint};
use actuator_fmus::analysis::sampled::{DelayedLoop, SampledPlant};
use actuator_fmus::analysis::step::{settling_time, step_response, StateSpace};
use actuator_fmus::analysis::tf::Tf;
use actuator_fmus::control::pid::{Pid, PidGains};
use actuator_fmus::control::pid_tuning::{tune_sampled, Criterion, Tuning};
use actuator_fmus::fmi2::instance::Simulation;
use actuator_fmus::models::{ElectricActuator, HydraulicActuator};
use common::{close, Sim};
use nalgebra::{Complex, DMatrix, DVector, Matrix3};
use std::f64::consts::PI;

type C64 = Complex<f64>;

// docs/model-reference.md defaults, restated so the tests do not read them
// from the code.
const D_P: f64 = 0.016;
const D_R: f64 = 0.010;
const STROKE: f64 = 0.08;
const V0: f64 = 1.0e-6;
const BETA: f64 = 1.3e9;
const P_S: f64 = 16e6;
const Q_N: f64 = 4.1667e-5;
const DP_N: f64 = 3.5e6;
const W_V: f64 = 1600.0;
const D_V: f64 = 0.5;
const M: f64 = 50.0;
const B: f64 = 700.0;
const X0: f64 = 0.04;
const P_B0: f64 = 8e6;

const N: f64 = 100.0;
const K_TE: f64 = 2.7e4;
const J_M: f64 = 4.0e-5;
const B_M: f64 = 1.0e-4;
const K_I: f64 = 0.1;
const K_W: f64 = 0.1;
const R: f64 = 1.0;
const J_L: f64 = 1.0;
const B_L: f64 = 1.0;

/// Hand values at the E2 start point (x = 0.04, p_b = 80 bar, p_a = alpha p_b,
/// spool centred, opening P->A), from H(12)-H(15) with the plain square root.
struct E2 {
    k_th: f64,
    a_e: f64,
    k_qe: f64,
}

fn e2_by_hand() -> E2 {
    let a_a = PI * D_P * D_P / 4.0;
    let a_b = PI * (D_P * D_P - D_R * D_R) / 4.0;
    let alpha = a_b / a_a;
    let (v_a, v_b) = (V0 + a_a * X0, V0 + a_b * (STROKE - X0));
    let p_a = alpha * P_B0;
    let k_v = Q_N / DP_N.sqrt();
    let (k_qa, k_qb) = (k_v * (P_S - p_a).sqrt(), k_v * P_B0.sqrt());
    let w = v_b + alpha * v_a;
    E2 {
        k_th: a_a * BETA * (1.0 / v_a + alpha / v_b),
        a_e: a_a * (v_b + alpha * alpha * v_a) / w,
        k_qe: (v_b * k_qa + alpha * v_a * k_qb) / w,
    }
}

fn hydraulic_defaults() -> actuator_fmus::physics::hydraulic::Parameters {
    Simulation::<HydraulicActuator>::with_start_values().model.p
}

fn electric_defaults() -> actuator_fmus::physics::electric::Parameters {
    Simulation::<ElectricActuator>::with_start_values().model.p
}

#[test]
fn h5_coefficients_at_the_e2_point_match_hand_values() {
    let e = e2_by_hand();
    // Printed once by hand (4 digits) as a guard on the formulas themselves.
    close(e.k_th, 5.590e10, 1e-3, "K_th [Pa/m]");
    close(e.a_e, 1.6314e-4, 1e-4, "A_e [m2]");
    close(e.k_qe, 6.883e-5, 1e-3, "K_qe [m3/s]");
    close(e.k_th * e.a_e, 9.119e6, 1e-3, "K_th A_e [N/m]");

    let p = hydraulic_defaults();
    let lin = linearise(&p, &OperatingPoint::at_start(&p, 1.0));
    // The model's regularised root differs from sqrt by < 4e-5 at 80 bar.
    close(lin.k_th, e.k_th, 1e-12, "K_th");
    close(lin.a_e, e.a_e, 1e-12, "A_e");
    close(lin.k_qe, e.k_qe, 1e-4, "K_qe");
    assert_eq!(lin.k_pe, 0.0, "critically centred valve: K_pe = 0");

    // H(5) at K_pe = 0: K_th K_qe (M s + B) / (M s^2 + B s + K_th A_e).
    let g = lin.force_per_spool(0.0);
    let lead = g.den.leading();
    let num: Vec<f64> = g.num.coeffs().iter().map(|c| c / lead).collect();
    let den: Vec<f64> = g.den.coeffs().iter().map(|c| c / lead).collect();
    let want_num = [e.k_th * e.k_qe * B / M, e.k_th * e.k_qe];
    let want_den = [e.k_th * e.a_e / M, B / M, 1.0];
    assert_eq!((num.len(), den.len()), (2, 3));
    for (a, b) in num.iter().zip(want_num) {
        close(*a, b, 1e-4, "H(5) numerator");
    }
    for (a, b) in den.iter().zip(want_den) {
        close(*a, b, 1e-12, "H(5) denominator");
    }
    // Compensated (A_e -> 0): K_th K_qe / s.
    let c = lin.force_per_spool(1.0);
    close(
        c.num.coeff(0) / c.den.coeff(1),
        e.k_th * e.k_qe,
        1e-4,
        "K_th K_qe",
    );
    assert_eq!(c.den.coeff(0), 0.0);
}

/// max |F_nonlinear - u F_linear| / max |u F_linear| over `t_end` for command
/// `u`, the linear model taken at the E2 point with the spool at `spool`.
fn linear_vs_nonlinear_at(u: f64, t_end: f64, spool: f64) -> (f64, f64) {
    let p = hydraulic_defaults();
    let op = OperatingPoint {
        spool,
        ..OperatingPoint::at_start(&p, u.signum())
    };
    let lin = linearise(&p, &op);
    let h = 1e-4;
    let r = step_response(&lin.force_per_command(0.0), t_end, h).unwrap();
    let mut sim = Sim::<HydraulicActuator>::new(&[]);
    sim.set("valve_command", u);
    let mut k = 0;
    let (mut worst, mut peak): (f64, f64) = (0.0, 0.0);
    sim.run_until(t_end, h, |s| {
        k += 1;
        let f_lin = u * r.y[k];
        worst = worst.max((s.get("force") - f_lin).abs());
        peak = peak.max(f_lin.abs());
    });
    (worst / peak, peak)
}

#[test]
fn linear_force_step_matches_the_nonlinear_cylinder() {
    // A 0.1 % valve step from the E2 point, both directions (different K_qa),
    // over 0.1 s: the rise, the first force peak and seven periods of the
    // lightly damped (zeta = 0.016) 427 rad/s load resonance.
    let (err_up, peak_up) = linear_vs_nonlinear(1e-3, 0.1);
    let (err_down, peak_down) = linear_vs_nonlinear(-1e-3, 0.1);
    let (err_first, _) = linear_vs_nonlinear(1e-3, 0.01);
    // Four times the command: the neglected terms grow with the amplitude.
    let (err_big, _) = linear_vs_nonlinear(4e-3, 0.1);
    println!(
        "linear vs nonlinear over 0.1 s: u = +1e-3: {:.3} % of {peak_up:.2} N; \
         u = -1e-3: {:.3} % of {peak_down:.2} N; u = 4e-3: {:.3} %; first 10 ms: {:.3} %",
        100.0 * err_up,
        100.0 * err_down,
        100.0 * err_big,
        100.0 * err_first
    );
    assert!(err_up < 0.025 && err_down < 0.025, "{err_up} {err_down}");
    assert!(err_first < 0.005, "{err_first}");
    // The residual is the first neglected order, not a model mismatch: the
    // flow-pressure gain opens with the spool (K_pe ~ |x_s|, zero in the
    // linearisation at x_s = 0) and damps the resonance, so the error
    // scales with u (4x the command, about 4x the relative error).
    let ratio = err_big / err_up;
    assert!((3.0..5.0).contains(&ratio), "ratio {ratio}");
    // Linearised at the opening the step reaches (x_s = u: K_pe of H(16) no
    // longer zero) the model follows the cylinder several times closer,
    // which checks H(16) and its sign (K_pe < 0 damps) on the nonlinear model.
    let (open_up, _) = linear_vs_nonlinear_at(1e-3, 0.1, 1e-3);
    let (open_down, _) = linear_vs_nonlinear_at(-1e-3, 0.1, -1e-3);
    println!(
        "with K_pe at x_s = u: {:.3} %, {:.3} %",
        100.0 * open_up,
        100.0 * open_down
    );
    assert!(
        open_up < 0.005 && open_down < 0.005,
        "{open_up} {open_down}"
    );
    assert!(open_up < err_up / 3.0 && open_down < err_down / 3.0);
}

/// As above with the spool centred (the E2 start point itself).
fn linear_vs_nonlinear(u: f64, t_end: f64) -> (f64, f64) {
    linear_vs_nonlinear_at(u, t_end, 0.0)
}

fn cubic_roots(d: [f64; 4]) -> [C64; 3] {
    let [d3, d2, d1, d0] = d;
    let m = Matrix3::new(-d2 / d3, -d1 / d3, -d0 / d3, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let e = m.complex_eigenvalues();
    [e[0], e[1], e[2]]
}

/// Denominator of H(7) with compensation c (a = 1: with the J_m s term),
/// expanded by hand, [s^3, s^2, s, 1]:
/// N^2 (R J_m s + R B_m + K_i K_w)(J_l s^2 + B_l s + K_te)
/// - c N^2 K_te (a R J_m s + R B_m + K_i K_w) + R K_te (J_l s + B_l).
fn h7_den(c: f64, a: f64) -> [f64; 4] {
    let (m1, m0) = (R * J_M * N * N, (R * B_M + K_I * K_W) * N * N);
    [
        m1 * J_L,
        m1 * B_L + m0 * J_L,
        m1 * K_TE + m0 * B_L + R * K_TE * J_L - c * a * K_TE * m1,
        m0 * K_TE + R * K_TE * B_L - c * K_TE * m0,
    ]
}

#[test]
fn h7_poles_match_the_damped_resonance_of_the_electric_model() {
    // Voltage step on the nonlinear ElectricActuator; the torque's
    // oscillation measured by Prony (as tests/electric_physics.rs does).
    let dt = 5e-4;
    let mut sim = Sim::<ElectricActuator>::new(&[]);
    sim.set("voltage", 10.0);
    let mut y = vec![sim.get("torque")];
    sim.run_until(0.06, dt, |s| y.push(s.get("torque")));
    let rows = y.len() - 4;
    let a = DMatrix::from_fn(rows, 4, |i, j| y[i + j]);
    let b = DVector::from_fn(rows, |i, _| y[i + 4]);
    let c = a.svd(true, true).solve(&b, 1e-14).unwrap();
    let comp = nalgebra::Matrix4::new(
        c[3], c[2], c[1], c[0], 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
    );
    let measured: Vec<C64> = comp
        .complex_eigenvalues()
        .iter()
        .map(|z| z.ln() / dt)
        .collect();
    let osc = measured.iter().find(|p| p.im > 1.0).unwrap();

    let p = electric_defaults();
    let g = electric_linear::torque_per_voltage(&p, Compensation::NONE);
    let poles = g.poles();
    let osc_h7 = poles.iter().find(|p| p.im > 1.0).unwrap();
    println!("H(7) resonance {osc_h7}, measured {osc}");
    close(osc.im, osc_h7.im, 1e-2, "damped resonance frequency");
    close(osc.re, osc_h7.re, 1e-2, "resonance decay rate");
    // Same poles as the hand-expanded denominator.
    for q in cubic_roots(h7_den(0.0, 0.0)) {
        assert!(
            poles.iter().any(|z| (z - q).norm() < 1e-8 * q.norm()),
            "{q}"
        );
    }
    // The load zero -B_l / J_l.
    let z = g.zeros();
    assert!(z.len() == 1 && (z[0].re + B_L / J_L).abs() < 1e-12);
}

#[test]
fn e4_under_compensation_keeps_both_dominant_poles_left_of_the_zero() {
    let p = electric_defaults();
    let zero = -B_L / J_L;
    for accel in [true, false] {
        let a = if accel { 1.0 } else { 0.0 };
        for c in [0.5, 0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3, 1.4, 1.5] {
            // Independent: the hand-expanded cubic, its two roots of smallest modulus.
            let mut roots = cubic_roots(h7_den(c, a)).to_vec();
            roots.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
            let left = roots[..2].iter().filter(|q| q.re < zero).count();
            let f = electric_linear::fig8_poles(
                &p,
                Compensation {
                    gain: c,
                    acceleration: accel,
                },
            );
            for q in &roots {
                assert!(f.poles.iter().any(|z| (z - q).norm() < 1e-7 * q.norm()));
            }
            if c < 1.0 {
                assert_eq!(left, 2, "c = {c}: {roots:?}");
                assert_eq!(f.placement, Placement::BothLeft, "c = {c}");
            } else {
                assert_eq!(left, 1, "c = {c}: {roots:?}");
                assert_eq!(f.placement, Placement::OneEachSide, "c = {c}");
                // The pole right of the zero is the slow real one.
                assert!(roots[0].im.abs() < 1e-9 && roots[0].re > zero);
            }
        }
    }
}

/// The continuous plants written out by hand, as functions of s: valve
/// command to force (uncompensated, or compensated in the ideal form
/// A_e -> 0) and to load velocity.
fn hydraulic_plant(compensated: bool) -> impl Fn(C64) -> C64 {
    let e = e2_by_hand();
    move |s: C64| {
        let valve = W_V * W_V / (s * s + 2.0 * D_V * W_V * s + W_V * W_V);
        let force = if compensated {
            e.k_th * e.k_qe / s
        } else {
            (s * M + B) * (e.k_th * e.k_qe) / ((s * M + B) * s + e.k_th * e.a_e)
        };
        valve * force
    }
}

fn hydraulic_velocity(s: C64) -> C64 {
    hydraulic_plant(false)(s) / (s * M + B)
}

/// H(7); compensated = velocity-only law of H(11), c = 1, ideal form.
fn electric_plant(compensated: bool) -> impl Fn(C64) -> C64 {
    let d = h7_den(if compensated { 1.0 } else { 0.0 }, 0.0);
    move |s: C64| {
        let num = (s * J_L + B_L) * (K_I * K_TE * N);
        num / (((s * d[0] + d[1]) * s + d[2]) * s + d[3])
    }
}

fn electric_velocity(s: C64) -> C64 {
    electric_plant(false)(s) / (s * J_L + B_L)
}

/// ZOH-sampled plant on the unit circle as the aliasing sum
/// G_d(e^{jwh}) = (1 - e^{-jwh}) / h * sum_k G(j w_k) / (j w_k), w_k = w + 2 pi k / h.
fn zoh_by_aliasing(g: &dyn Fn(C64) -> C64, w: f64, h: f64, terms: i64) -> C64 {
    let ws = 2.0 * PI / h;
    let mut sum = C64::new(0.0, 0.0);
    for k in -terms..=terms {
        let s = C64::new(0.0, w + k as f64 * ws);
        sum += g(s) / s;
    }
    (C64::new(1.0, 0.0) - C64::from_polar(1.0, -w * h)) / h * sum
}

/// C(z) of the PID's difference equation (pid.rs module doc), written out:
/// v_k = K_p e_k + I_{k+1} + D_k, I_{k+1} = I_k + K_i h e_k,
/// (T_f + h) D_k = T_f D_{k-1} + K_d (e_k - e_{k-1}).
fn pid_z(g: &PidGains, z: C64, h: f64) -> C64 {
    let one = C64::new(1.0, 0.0);
    let zi = one / z;
    C64::new(g.kp, 0.0)
        + one * (g.ki * h) / (one - zi)
        + (one - zi) * g.kd / ((g.tf + h) - zi * g.tf)
}

/// One loop to check: the model the tuner gets, and the same loop written
/// out independently.
struct Case<'a> {
    name: &'static str,
    /// Continuous plant (command -> force/torque) for the tuner and the runtime loop.
    plant: &'a Tf,
    /// Sampled compensation: (command -> load velocity, gain), fed back one step late.
    compensation: Option<(&'a Tf, f64)>,
    /// Hand-written plant and velocity (for the sampled compensation) of s.
    hand: &'a dyn Fn(C64) -> C64,
    hand_velocity: Option<(&'a dyn Fn(C64) -> C64, f64)>,
}

impl Case<'_> {
    /// Sampled plant seen by the PID at w: G_d, or G_d / (1 - k z^-1 Gv_d).
    fn hand_sampled(&self, w: f64, h: f64, terms: i64) -> C64 {
        let g = zoh_by_aliasing(self.hand, w, h, terms);
        match self.hand_velocity {
            None => g,
            Some((v, k)) => {
                let gv = zoh_by_aliasing(v, w, h, terms);
                g / (1.0 - gv * k * C64::from_polar(1.0, -w * h))
            }
        }
    }

    fn sampled(&self, h: f64) -> SampledPlant {
        match self.compensation {
            None => SampledPlant::new(self.plant, h).unwrap(),
            Some((v, k)) => SampledPlant::with_delayed_feedback(self.plant, v, k, h).unwrap(),
        }
    }
}

/// Smallest angle between L and -1 over all |L| = 1 crossings of the
/// sampled loop C(z) z^-1 G_d(z), 0 < w < pi/h, found on a dense grid.
fn independent_phase_margin(case: &Case, gains: &PidGains, h: f64) -> (f64, f64) {
    let l = |w: f64, terms: i64| {
        let z = C64::from_polar(1.0, w * h);
        pid_z(gains, z, h) * case.hand_sampled(w, h, terms) / z
    };
    let n = 4000;
    let (lo, hi) = (1e-3f64, 0.999 * PI / h);
    let ws: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    let mags: Vec<f64> = ws.iter().map(|&w| l(w, 60).norm().ln()).collect();
    let mut worst = (f64::INFINITY, 0.0);
    for i in 0..n - 1 {
        if (mags[i] > 0.0) != (mags[i + 1] > 0.0) {
            let (mut a, mut b) = (ws[i], ws[i + 1]);
            let fa = l(a, 4000).norm().ln();
            for _ in 0..60 {
                let m = (a * b).sqrt();
                if (l(m, 4000).norm().ln() > 0.0) == (fa > 0.0) {
                    a = m;
                } else {
                    b = m;
                }
            }
            let wc = (a * b).sqrt();
            let pm = 180.0 - l(wc, 4000).arg().abs().to_degrees();
            if pm < worst.0 {
                worst = (pm, wc);
            }
        }
    }
    worst
}

/// Closed loop at step h driven by the `Pid` runtime: plant ZOH-exact, the
/// controller's output (PID plus compensation feedforward k v_k, as the
/// controller FMU forms it) applied one step later. Returns y at the steps.
fn simulate_with_pid(case: &Case, gains: PidGains, h: f64, t_end: f64) -> Vec<f64> {
    let ss = StateSpace::from_tf(case.plant).unwrap();
    let (ad, bd) = ss.discretize_zoh(h);
    let vel = case
        .compensation
        .map(|(v, k)| (StateSpace::from_tf(v).unwrap(), k));
    let mut x = DVector::zeros(ss.order());
    let mut pid = Pid::new(gains, (f64::NEG_INFINITY, f64::INFINITY));
    let mut u_applied = 0.0;
    let n = (t_end / h).round() as usize + 1;
    let mut y = Vec::with_capacity(n);
    for _ in 0..n {
        let yk = ss.c.dot(&x) + ss.d * u_applied;
        y.push(yk);
        let ff = vel
            .as_ref()
            .map_or(0.0, |(v, k)| k * (v.c.dot(&x) + v.d * u_applied));
        let out = pid.update(1.0 - yk, ff, h);
        x = &ad * &x + &bd * u_applied;
        u_applied = out;
    }
    y
}

fn check_loop(case: &Case, h: f64) -> Tuning {
    let name = case.name;
    let t = tune_sampled(case.sampled(h), &Criterion::default()).unwrap();
    let (pm, wc) = independent_phase_margin(case, &t.gains, h);
    println!(
        "{name} h={h:e}: PM {:.3} deg at {wc:.1} rad/s (tuner {:.3} at {:.1}), t_s {:.4} s",
        pm, t.margins.phase_margin_deg, t.margins.gain_crossover, t.settling_time
    );
    assert!(pm >= 60.0 - 1e-3, "{name}: PM {pm}");
    assert!(
        (pm - t.margins.phase_margin_deg).abs() < 0.05,
        "{name}: {pm} vs tuner"
    );
    // Stable, and the same settling time from the runtime PID.
    let t_end = 3.0 * t.settling_time + 0.05;
    let y = simulate_with_pid(case, t.gains, h, t_end);
    let time: Vec<f64> = (0..y.len()).map(|k| k as f64 * h).collect();
    let ts = settling_time(&time, &y, 1.0, 0.02).unwrap();
    close(
        ts,
        t.settling_time,
        1e-6,
        "settling time of the runtime loop",
    );
    let tail = &y[y.len() * 2 / 3..];
    assert!(
        tail.iter().all(|v| (v - 1.0).abs() <= 0.02),
        "{name}: not settled"
    );
    assert!(t.overshoot <= 0.05);
    t
}

/// Tunes and checks the three loops of one plant at h; returns the settling
/// times (uncompensated, compensated ideal, compensated sampled).
fn check_plant(cases: &[Case; 3], h: f64) -> [f64; 3] {
    let mut ts = [0.0; 3];
    for (c, t) in cases.iter().zip(ts.iter_mut()) {
        *t = check_loop(c, h).settling_time;
    }
    ts
}

#[test]
fn tuned_hydraulic_loops_are_stable_with_60_deg_and_compensation_is_5x_faster() {
    let p = hydraulic_defaults();
    let lin = linearise(&p, &OperatingPoint::at_start(&p, 1.0));
    let e = e2_by_hand();
    let (unc, ideal, vel) = (
        lin.force_per_command(0.0),
        lin.force_per_command(1.0),
        lin.velocity_per_command(0.0),
    );
    let (h_unc, h_ideal) = (hydraulic_plant(false), hydraulic_plant(true));
    let cases = [
        Case {
            name: "hydraulic uncompensated",
            plant: &unc,
            compensation: None,
            hand: &h_unc,
            hand_velocity: None,
        },
        Case {
            name: "hydraulic compensated (ideal)",
            plant: &ideal,
            compensation: None,
            hand: &h_ideal,
            hand_velocity: None,
        },
        Case {
            name: "hydraulic compensated (sampled)",
            plant: &unc,
            compensation: Some((&vel, lin.a_e / lin.k_qe)),
            hand: &h_unc,
            hand_velocity: Some((&hydraulic_velocity, e.a_e / e.k_qe)),
        },
    ];
    for h in [1e-4, 1e-3] {
        let [u, ideal, sampled] = check_plant(&cases, h);
        assert!(u >= 5.0 * ideal, "h = {h}: {u} vs {ideal}");
        // At the E2 step the compensation as run settles 5x faster too; at
        // 1 ms it arrives 1.5 ms late against the 427 rad/s load resonance
        // and gains little (the loops are only required to be stable there).
        if h == 1e-4 {
            assert!(u >= 5.0 * sampled, "h = {h}: {u} vs {sampled}");
        }
    }
}

#[test]
fn tuned_electric_loops_are_stable_with_60_deg_and_compensation_is_5x_faster() {
    let p = electric_defaults();
    let unc = electric_linear::torque_per_voltage(&p, Compensation::NONE);
    let ideal = electric_linear::torque_per_voltage(&p, Compensation::velocity_only(1.0));
    let vel = electric_linear::load_velocity_per_voltage(&p, Compensation::NONE);
    let (h_unc, h_ideal) = (electric_plant(false), electric_plant(true));
    // H(11) velocity gain (N R / K_i)(K_i K_w / R + B_m) by hand.
    let k_v = N * R / K_I * (K_I * K_W / R + B_M);
    let cases = [
        Case {
            name: "electric uncompensated",
            plant: &unc,
            compensation: None,
            hand: &h_unc,
            hand_velocity: None,
        },
        Case {
            name: "electric compensated (ideal)",
            plant: &ideal,
            compensation: None,
            hand: &h_ideal,
            hand_velocity: None,
        },
        Case {
            name: "electric compensated (sampled)",
            plant: &unc,
            compensation: Some((&vel, electric_linear::compensation_gains(&p).0)),
            hand: &h_unc,
            hand_velocity: Some((&electric_velocity, k_v)),
        },
    ];
    for h in [1e-4, 1e-3] {
        let [u, ideal, sampled] = check_plant(&cases, h);
        assert!(
            u >= 5.0 * ideal && u >= 5.0 * sampled,
            "h = {h}: {u} vs {ideal}, {sampled}"
        );
    }
}

#[test]
fn a_load_spring_tunes_and_the_poles_confirm_its_gain_reduction_margin() {
    // A spring makes the force integrate the valve flow: with the PID's
    // integrator L has a phase near -180 deg at low frequency where |L| >> 1.
    // The tuner accepts that conditional stability when the loop gain can
    // fall by at least 2 before it goes unstable; the closed-loop eigenvalues
    // (not the frequency response the margin came from) must show that limit.
    let h = 1e-4;
    for k in [1.0, 100.0, 1e4] {
        let mut p = hydraulic_defaults();
        p.load_stiffness = k;
        let sp = actuator_fmus::control::load_compensation::hydraulic_loop(&p, 1.0, h).unwrap();
        let t = tune_sampled(sp.clone(), &Criterion::default()).unwrap();
        let m = t.margins;
        assert!(
            m.phase_margin_deg >= 60.0 && m.gain_margin >= 2.0,
            "{k} N/m: {m:?}"
        );
        let reduction = m.gain_reduction_margin;
        assert!(reduction.is_finite() && reduction >= 2.0, "{k} N/m: {m:?}");
        let largest_pole = |scale: f64| {
            let g = PidGains {
                kp: t.gains.kp * scale,
                ki: t.gains.ki * scale,
                kd: t.gains.kd * scale,
                tf: t.gains.tf,
            };
            let poles = DelayedLoop::new(&sp, g.realisation(h)).poles().unwrap();
            poles.iter().map(|z| z.norm()).fold(0.0, f64::max)
        };
        assert!(largest_pole(1.0) < 1.0);
        assert!(largest_pole(1.0 / (0.9 * reduction)) < 1.0, "{k} N/m");
        assert!(largest_pole(1.0 / (1.1 * reduction)) > 1.0, "{k} N/m");
        // And up: the gain margin is where the loop goes unstable the other way.
        assert!(largest_pole(0.9 * m.gain_margin) < 1.0, "{k} N/m");
        assert!(largest_pole(1.1 * m.gain_margin) > 1.0, "{k} N/m");
    }
}

/// Unit checks of `analysis::electric_linear` on the ElectricActuator
/// defaults (here because the defaults are the FMU's declared start values).
mod electric_linear_forms {
    use super::electric_defaults;
    use actuator_fmus::analysis::electric_linear::{
        compensation_gains, denominator, fig8_poles, load_velocity_per_voltage, load_zero,
        torque_per_voltage, Compensation, Placement,
    };
    use actuator_fmus::analysis::poly::Poly;
    use actuator_fmus::analysis::tf::{FreqResponse, Tf};
    use nalgebra::Complex;

    #[test]
    fn h7_equals_the_h17_equations_solved_at_each_frequency() {
        // Solve H(17) as a 2x2 linear system in (theta_m, theta_l) at s.
        let p = electric_defaults();
        let g = torque_per_voltage(&p, Compensation::NONE);
        let (n, kte) = (p.gear_ratio, p.transmission_stiffness);
        for w in [0.3, 10.0, 250.0, 4000.0] {
            let s = Complex::new(0.0, w);
            let bm = p.motor_damping + p.torque_constant * p.back_emf_constant / p.resistance;
            // [a11 a12; a21 a22] [th_m; th_l] = [K_i/R V; 0], V = 1
            let a11 = s * s * p.motor_inertia + s * bm + kte / (n * n);
            let a12 = Complex::new(-kte / n, 0.0);
            let a21 = Complex::new(-kte / n, 0.0);
            let a22 = s * s * p.load_inertia + s * p.load_damping + kte;
            let det = a11 * a22 - a12 * a21;
            let rhs = p.torque_constant / p.resistance;
            let th_m = a22 * rhs / det;
            let th_l = -a21 * rhs / det;
            let t_l = (th_m / n - th_l) * kte;
            assert!((g.eval(s) - t_l).norm() < 1e-10 * t_l.norm(), "w {w}");
        }
    }

    #[test]
    fn exact_compensation_cancels_the_load_pole() {
        let p = electric_defaults();
        let full = denominator(&p, Compensation::EXACT);
        assert!(full.eval_real(load_zero(&p)).abs() < 1e-9 * full.coeff(0).abs().max(1.0));
        let reduced = torque_per_voltage(&p, Compensation::EXACT);
        let cubic = Tf::new(
            Poly::new(vec![p.load_damping, p.load_inertia])
                .scale(p.torque_constant * p.transmission_stiffness * p.gear_ratio),
            full,
        );
        for w in [1.0, 100.0, 1000.0] {
            let s = Complex::new(0.0, w);
            assert!((reduced.eval(s) - cubic.eval(s)).norm() < 1e-9 * reduced.eval(s).norm());
        }
        // No load parameter left in the reduced form.
        let mut q = p;
        q.load_inertia = 7.0;
        q.load_damping = 0.2;
        assert_eq!(torque_per_voltage(&q, Compensation::EXACT), reduced);
    }

    #[test]
    fn load_velocity_is_torque_over_the_load_impedance() {
        let p = electric_defaults();
        let t = torque_per_voltage(&p, Compensation::NONE);
        let w = load_velocity_per_voltage(&p, Compensation::NONE);
        assert_eq!(t.den, w.den);
        for x in [0.5, 50.0, 5000.0] {
            let s = Complex::new(0.0, x);
            let z = s * p.load_inertia + p.load_damping;
            assert!((w.eval(s) * z - t.eval(s)).norm() < 1e-12 * t.eval(s).norm());
        }
    }

    #[test]
    fn compensation_gains_match_h11() {
        let p = electric_defaults();
        let (kv, ka) = compensation_gains(&p);
        // Defaults: N R / K_i = 1000; K_i K_w / R + B_m = 0.0101; J_m = 4e-5.
        assert!((kv - 10.1).abs() < 1e-12 && (ka - 0.04).abs() < 1e-15);
    }

    #[test]
    fn fig8_ordering_under_and_over() {
        let p = electric_defaults();
        for c in [0.5, 0.8, 0.95] {
            let f = fig8_poles(
                &p,
                Compensation {
                    gain: c,
                    acceleration: true,
                },
            );
            assert_eq!(f.placement, Placement::BothLeft, "c = {c}: {:?}", f.poles);
        }
        for c in [1.05, 1.2, 1.5] {
            let f = fig8_poles(
                &p,
                Compensation {
                    gain: c,
                    acceleration: true,
                },
            );
            assert_eq!(
                f.placement,
                Placement::OneEachSide,
                "c = {c}: {:?}",
                f.poles
            );
        }
        assert_eq!(
            fig8_poles(&p, Compensation::EXACT).placement,
            Placement::Cancelled
        );
    }
}

/// Unit checks of `analysis::hydraulic_linear` on the HydraulicActuator
/// defaults (here because the defaults are the FMU's declared start values).
mod hydraulic_linear_forms {
    use super::hydraulic_defaults;
    use actuator_fmus::analysis::hydraulic_linear::{linearise, OperatingPoint};
    use actuator_fmus::analysis::tf::FreqResponse;
    use nalgebra::Complex;

    #[test]
    fn gains_are_the_derivatives_of_the_orifice_law() {
        // Open spool, both directions: finite differences of valve_flows.
        let p = hydraulic_defaults();
        for (xs, pa, pb) in [(0.3, 6e6, 7e6), (-0.4, 5e6, 9e6)] {
            let op = OperatingPoint {
                position: 0.03,
                pressure_a: pa,
                pressure_b: pb,
                spool: xs,
                direction: 0.0,
            };
            let l = linearise(&p, &op);
            let (dx, dpr) = (1e-6, 10.0);
            let q = |x: f64, a: f64, b: f64| p.valve_flows(x, a, b);
            let kqa = (q(xs + dx, pa, pb).0 - q(xs - dx, pa, pb).0) / (2.0 * dx);
            let kqb = (q(xs + dx, pa, pb).1 - q(xs - dx, pa, pb).1) / (2.0 * dx);
            let kpa = (q(xs, pa + dpr, pb).0 - q(xs, pa - dpr, pb).0) / (2.0 * dpr);
            let kpb = (q(xs, pa, pb + dpr).1 - q(xs, pa, pb - dpr).1) / (2.0 * dpr);
            for (got, want) in [(l.k_qa, kqa), (l.k_qb, kqb), (l.k_pa, kpa), (l.k_pb, kpb)] {
                assert!((got - want).abs() < 1e-6 * want.abs(), "{got} vs {want}");
            }
            assert!(l.k_pa < 0.0 && l.k_pb > 0.0 && l.k_pe < 0.0);
        }
    }

    #[test]
    fn k_pe_is_df_derivative_of_q_e_under_the_steady_pressure_split() {
        // H(16) = dQ_e/dF along dp_a = dF/(A_p(1+alpha^3)), dp_b = -alpha^2 dp_a.
        let p = hydraulic_defaults();
        let op = OperatingPoint {
            position: 0.05,
            pressure_a: 7e6,
            pressure_b: 6e6,
            spool: 0.2,
            direction: 0.0,
        };
        let l = linearise(&p, &op);
        let df = 1.0;
        let dpa = df / (l.area_p * (1.0 + l.alpha.powi(3)));
        let qe = |s: f64| {
            let o = OperatingPoint {
                pressure_a: op.pressure_a + s * dpa,
                pressure_b: op.pressure_b - s * l.alpha * l.alpha * dpa,
                ..op
            };
            linearise(&p, &o).q_e
        };
        let fd = (qe(1.0) - qe(-1.0)) / (2.0 * df);
        assert!(
            (fd - l.k_pe).abs() < 1e-6 * l.k_pe.abs(),
            "{fd} vs {}",
            l.k_pe
        );
    }

    #[test]
    fn centred_valve_has_no_flow_pressure_gain_and_h5_stays_finite() {
        let p = hydraulic_defaults();
        for dir in [1.0, -1.0] {
            let l = linearise(&p, &OperatingPoint::at_start(&p, dir));
            assert!(l.k_pa == 0.0 && l.k_pb == 0.0 && l.k_pe == 0.0);
            let g = l.force_per_spool(0.0);
            // DC gain K_qe B / A_e: steady load speed K_qe x_s / A_e times B.
            let dc = l.k_qe * l.damping / l.a_e;
            assert!((g.dc_gain() - dc).abs() < 1e-9 * dc);
            // Compensated: pure integrator K_th K_qe / s.
            let c = l.force_per_spool(1.0);
            let s = Complex::new(0.0, 7.0);
            let want = l.k_th * l.k_qe / s;
            assert!((c.eval(s) - want).norm() < 1e-12 * want.norm());
        }
        // The retracting branch sees the lower drop p_a - p_t into A.
        let up = linearise(&p, &OperatingPoint::at_start(&p, 1.0));
        let down = linearise(&p, &OperatingPoint::at_start(&p, -1.0));
        assert!(down.k_qa < up.k_qa && (down.k_qb - up.k_qb).abs() < 1e-3 * up.k_qb);
    }

    #[test]
    fn h5_matches_the_papers_form_when_k_pe_is_not_zero() {
        let p = hydraulic_defaults();
        let op = OperatingPoint {
            position: 0.02,
            pressure_a: 9e6,
            pressure_b: 5e6,
            spool: 0.1,
            direction: 0.0,
        };
        let l = linearise(&p, &op);
        let g = l.force_per_spool(0.0);
        for w in [1.0, 30.0, 400.0, 5e3] {
            let s = Complex::new(0.0, w);
            let load = s * l.mass + l.damping;
            let paper = (load * (l.k_qe / l.k_pe))
                / (load * (s / (l.k_th * l.k_pe) - 1.0) + l.a_e / l.k_pe);
            assert!((g.eval(s) - paper).norm() < 1e-9 * paper.norm());
        }
        // Under-compensation keeps a fraction of the load feedback.
        let half = l.force_per_spool(0.5);
        let s = Complex::new(0.0, 50.0);
        let load = s * l.mass + l.damping;
        let want = load * (l.k_th * l.k_qe) / (load * (s - l.k_th * l.k_pe) + 0.5 * l.k_th * l.a_e);
        assert!((half.eval(s) - want).norm() < 1e-9 * want.norm());
    }

    #[test]
    fn velocity_is_force_over_the_load_impedance() {
        let mut p = hydraulic_defaults();
        for k_l in [0.0, 2e5] {
            p.load_stiffness = k_l;
            let l = linearise(&p, &OperatingPoint::at_start(&p, 1.0));
            let (f, v) = (l.force_per_command(0.0), l.velocity_per_command(0.0));
            assert_eq!(f.den, v.den);
            for w in [2.0, 300.0, 3000.0] {
                let s = Complex::new(0.0, w);
                let z = s * l.mass + l.damping + l.stiffness / s;
                assert!((v.eval(s) * z - f.eval(s)).norm() < 1e-9 * f.eval(s).norm());
            }
        }
    }

    #[test]
    fn load_spring_form_equals_the_damper_form_when_the_spring_vanishes() {
        let mut p = hydraulic_defaults();
        let l0 = linearise(&p, &OperatingPoint::at_start(&p, 1.0));
        p.load_stiffness = 1e-9;
        let l1 = linearise(&p, &OperatingPoint::at_start(&p, 1.0));
        let (g0, g1) = (l0.force_per_command(0.0), l1.force_per_command(0.0));
        for w in [3.0, 100.0, 2000.0] {
            let s = Complex::new(0.0, w);
            assert!((g0.eval(s) - g1.eval(s)).norm() < 1e-6 * g0.eval(s).norm());
        }
    }
}

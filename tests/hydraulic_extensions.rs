//! The HydraulicActuator's effects beyond seed 000 (docs/model-reference.md,
//! HydraulicActuator: underlap, piston leakage, relief valves, entrained
//! air, friction, end stops, hydraulic ports, equilibrium start), each
//! against a calculation written out here from the documented equations:
//! orifice balances, oil balances, closed forms, an energy balance. None
//! reads the model's own functions except the accuracy test, whose
//! reference is an independent integrator (Dormand–Prince at 1e-11).

mod common;

use actuator_fmus::fmi2::instance::{Simulation, Value};
use actuator_fmus::fmi2::{BaseType, FmuModel, Instance, Kind};
use actuator_fmus::models::hydraulic_actuator::TOLERANCES;
use actuator_fmus::models::HydraulicActuator;
use actuator_fmus::solver::{self, StepControl};
use common::hydraulic_defaults::*;
use common::{solve, vr, Sim};
use std::f64::consts::PI;

type H = HydraulicActuator;
type Hyd = Sim<H>;

// The other documented defaults, restated so the tests do not read them from the model.
const M: f64 = 50.0;
const B: f64 = 700.0;
const X0: f64 = 0.04;
const P_B0: f64 = 8e6;
const P_ATM: f64 = 101_325.0;

fn areas() -> (f64, f64) {
    (PI * D_P * D_P / 4.0, PI * (D_P * D_P - D_R * D_R) / 4.0)
}

fn k_v() -> f64 {
    Q_N / DP_N.sqrt()
}

/// The regularised signed root of the orifice law, dp / (dp^2 + dp0^2)^(1/4), dp0 = 1 bar.
fn root(dp: f64) -> f64 {
    dp / (dp * dp + 1e10).sqrt().sqrt()
}

/// Q_PA, Q_AT, Q_PB, Q_BT of the 4-edge valve.
fn edges(x_s: f64, x_u: f64, p_s: f64, p_t: f64, p_a: f64, p_b: f64) -> [f64; 4] {
    let (a1, a2) = ((x_u + x_s).max(0.0), (x_u - x_s).max(0.0));
    let k = k_v();
    [
        k * a1 * root(p_s - p_a),
        k * a2 * root(p_a - p_t),
        k * a2 * root(p_s - p_b),
        k * a1 * root(p_b - p_t),
    ]
}

/// Volume of oil-air mixture per unit volume of its oil at p_atm, at gauge
/// pressure p: exp(-p/beta) + R p_atm / (p + p_atm), R = eps / (1 - eps).
fn specific_volume(p: f64, eps: f64) -> f64 {
    (-p / BETA).exp() + eps / (1.0 - eps) * P_ATM / (p + P_ATM)
}

/// beta_eff = -v / (dv/dP), from the same equation of state.
fn bulk_modulus(p: f64, eps: f64) -> f64 {
    let r = eps / (1.0 - eps);
    let big_p = p + P_ATM;
    let e = (-p / BETA).exp();
    (e + r * P_ATM / big_p) / (e / BETA + r * P_ATM / (big_p * big_p))
}

fn volumes(x: f64) -> (f64, f64) {
    let (aa, ab) = areas();
    (V0 + aa * x, V0 + ab * (L - x))
}

/// Instantiate with Real parameters (and inputs set before initialisation)
/// and optionally start_in_equilibrium, then initialise.
fn start(reals: &[(&str, f64)], equilibrium: bool) -> Result<Hyd, String> {
    start_with_tolerance(reals, equilibrium, None)
}

/// `start` with a relative tolerance passed to fmi2SetupExperiment.
fn start_with_tolerance(
    reals: &[(&str, f64)],
    equilibrium: bool,
    tolerance: Option<f64>,
) -> Result<Hyd, String> {
    let mut inst = Instance::<H>::in_process("test");
    inst.setup_experiment(tolerance, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    for (name, value) in reals {
        inst.set(BaseType::Real, &[vr::<H>(name)], |_| Value::Real(*value))
            .map_err(|e| e.message)?;
    }
    if equilibrium {
        inst.set(
            BaseType::Boolean,
            &[vr::<H>("start_in_equilibrium")],
            |_| Value::Boolean(true),
        )
        .map_err(|e| e.message)?;
    }
    inst.exit_initialization_mode().map_err(|e| e.message)?;
    Ok(Sim { inst, time: 0.0 })
}

fn sim(reals: &[(&str, f64)]) -> Hyd {
    start(reals, false).expect("initialisation")
}

/// The outputs a test needs, read after a step.
#[derive(Debug, Clone, Copy)]
struct Sample {
    t: f64,
    x_s: f64,
    p_a: f64,
    p_b: f64,
    x: f64,
    v: f64,
    supply_flow: f64,
    tank_flow: f64,
    power: f64,
    friction: f64,
    cav_a: f64,
    cav_b: f64,
}

fn sample(s: &mut Hyd) -> Sample {
    Sample {
        t: s.time,
        x_s: s.get("spool_position"),
        p_a: s.get("pressure_a"),
        p_b: s.get("pressure_b"),
        x: s.get("position"),
        v: s.get("velocity"),
        supply_flow: s.get("supply_flow"),
        tank_flow: s.get("tank_flow"),
        power: s.get("hydraulic_power"),
        friction: s.get("friction_force"),
        cav_a: s.get("cavity_volume_a"),
        cav_b: s.get("cavity_volume_b"),
    }
}

/// Step to t_end with inputs from `inputs(t)` set before each step; the samples after each step.
fn record(
    s: &mut Hyd,
    t_end: f64,
    h: f64,
    inputs: impl FnMut(f64) -> common::StepInputs,
) -> Vec<Sample> {
    common::record(s, t_end, h, inputs, sample)
}

/// The pressure drop dp >= 0 whose regularised root is r.
fn drop_for(r: f64) -> f64 {
    solve(0.0, 1e9, |dp| root(dp) - r)
}

// ---------------------------------------------------------------------------
// Defaults: the trajectories of the model before the effects existed.

/// Rows of tests/data/hydraulic_defaults_before_extensions.csv: every
/// output of the default model, recorded through fmpy with the
/// HydraulicActuator built from commit f8735a5 (the last one before the
/// effects were added), in four scenarios.
fn recorded() -> Vec<(String, usize, [f64; 7])> {
    common::recorded_rows(include_str!(
        "data/hydraulic_defaults_before_extensions.csv"
    ))
}

#[test]
fn defaults_reproduce_the_trajectories_recorded_before_the_effects_existed() {
    const OUT: [&str; 7] = [
        "force",
        "position",
        "velocity",
        "pressure_a",
        "pressure_b",
        "spool_position",
        "hydraulic_stiffness",
    ];
    let rows = recorded();
    let mut worst = 0.0f64;
    let mut total = 0;
    for scenario in ["acc_1e-4", "acc_1e-3", "f3k", "params"] {
        let want: Vec<_> = rows.iter().filter(|r| r.0 == scenario).collect();
        assert!(!want.is_empty(), "{scenario}");
        let (params, h, steps): (&[(&str, f64)], f64, usize) = match scenario {
            "acc_1e-4" => (&[], 1e-4, 2000),
            "acc_1e-3" => (&[], 1e-3, 200),
            "f3k" => (&[], 1e-4, 3000),
            _ => (
                &[
                    ("load_stiffness", 1e4),
                    ("position_start", 0.07),
                    ("load_mass", 5.0),
                    ("pressure_b_start", 2e6),
                    ("tank_pressure", 2e5),
                ],
                1e-4,
                3000,
            ),
        };
        // Where a chamber reached the -1 bar floor the recording clamped the
        // pressure (creating oil); the cavity replaces that, so compare
        // up to the first sample at the floor.
        let floor = want
            .iter()
            .filter(|r| r.2[3].min(r.2[4]) <= -1e5 * (1.0 - 1e-9))
            .map(|r| r.1)
            .min()
            .unwrap_or(usize::MAX);
        let compared = want.iter().filter(|r| r.1 < floor).count();
        println!(
            "{scenario}: {compared} of {} recorded rows before any chamber reaches the floor",
            want.len()
        );
        total += compared;
        let mut s = sim(params);
        let mut got = Vec::new();
        for i in 0..steps {
            let t = i as f64 * h;
            let (u, f) = match scenario {
                "f3k" => (0.0, if t < 0.1 { 3000.0 } else { 0.0 }),
                "params" => (if t < 0.1 { -0.2 } else { 0.4 }, -500.0),
                _ => (
                    if t < 0.05 {
                        0.3
                    } else if t < 0.1 {
                        -0.3
                    } else {
                        0.05
                    },
                    200.0,
                ),
            };
            s.set("valve_command", u);
            s.set("external_force", f);
            // The communication points fmpy passed: i h, not a running sum.
            s.inst.do_step(t, h).unwrap();
            got.push(OUT.map(|o| s.get(o)));
        }
        for (_, step, y) in want.iter().filter(|r| r.1 < floor) {
            let g = got[step - 1];
            for k in 0..7 {
                let range = rows
                    .iter()
                    .filter(|r| r.0 == scenario)
                    .map(|r| r.2[k].abs())
                    .fold(0.0, f64::max)
                    .max(1e-12);
                worst = worst.max((g[k] - y[k]).abs() / range);
            }
        }
    }
    println!("largest difference from the recorded trajectories: {worst:e} of each signal's range");
    // acc_*: 25 rows each before the valve reversal draws A to the floor at
    // 52 ms; params: all 100; f3k: none (3 kN draws A there within 3 ms).
    assert!(total >= 150, "only {total} rows compared");
    assert!(worst <= 1e-12, "defaults changed: {worst:e} of range");
}

// ---------------------------------------------------------------------------
// Underlap and overlap.

/// Parameters that hold the piston still (a stiff, heavily damped spring
/// to ground): the chamber ports are blocked once it has settled.
fn blocked(x_u: f64) -> Vec<(&'static str, f64)> {
    vec![
        ("valve_underlap", x_u),
        ("load_stiffness", 1e8),
        ("load_damping", 1e6),
    ]
}

#[test]
fn underlapped_valve_with_blocked_ports_leaks_q_null_at_null() {
    for x_u in [0.005, 0.02, 0.1] {
        let mut s = sim(&blocked(x_u));
        let out = record(&mut s, 3.0, 1e-3, |_| vec![]);
        let end = out.last().unwrap();
        let q_null = 2.0 * k_v() * x_u * (P_S / 2.0).sqrt();
        let err = (end.supply_flow - q_null).abs() / q_null;
        println!(
            "x_u = {x_u}: supply_flow {:.5e} m3/s ({:.4} l/min), Q_null {:.5e}: {:.2e} relative; p_a {:.4} bar, p_b {:.4} bar",
            end.supply_flow,
            end.supply_flow * 6e4,
            q_null,
            err,
            end.p_a / 1e5,
            end.p_b / 1e5
        );
        // Settled: the piston takes no measurable part of the flow.
        assert!(
            areas().0 * end.v.abs() < 1e-4 * q_null,
            "not settled: v = {}",
            end.v
        );
        assert!(
            err < 5e-3,
            "x_u = {x_u}: {} vs Q_null {q_null}",
            end.supply_flow
        );
        // Both ports settle half-way between supply and tank, and what the
        // supply gives the tank takes.
        assert!(
            (end.p_a - P_S / 2.0).abs() < 1e-3 * P_S && (end.p_b - P_S / 2.0).abs() < 1e-3 * P_S
        );
        assert!((end.tank_flow - end.supply_flow).abs() < 1e-6 * q_null);
    }
}

#[test]
fn underlap_pressure_gain_is_finite_and_matches_the_linearised_four_edge_valve() {
    // Blocked ports, spool held at x_s: Q_A = 0 gives
    // (x_u + x_s)^2 (p_s - p_a) = (x_u - x_s)^2 (p_a - p_t) (and B alike), so
    // p_L = p_a - p_b = (p_s - p_t) 2 x_u x_s / (x_u^2 + x_s^2): slope 2 (p_s - p_t) / x_u at null.
    let x_u = 0.02;
    let load_pressure = |cmd: f64| {
        let mut s = sim(&blocked(x_u));
        s.set("valve_command", cmd);
        let out = record(&mut s, 1.0, 1e-3, |_| vec![]);
        let end = *out.last().unwrap();
        assert!((end.x_s - cmd).abs() < 1e-9, "spool {}", end.x_s);
        end.p_a - end.p_b
    };
    for r in [-0.5, 0.1, 0.5] {
        let x_s = r * x_u;
        let want = P_S * 2.0 * x_u * x_s / (x_u * x_u + x_s * x_s);
        let got = load_pressure(x_s);
        println!(
            "x_s = {x_s}: p_L {:.4} bar, orifice balance {:.4} bar",
            got / 1e5,
            want / 1e5
        );
        assert!((got - want).abs() < 5e-3 * want.abs(), "{got} vs {want}");
    }
    let dx = 0.01 * x_u;
    let gain = (load_pressure(dx) - load_pressure(-dx)) / (2.0 * dx);
    let linear = 2.0 * P_S / x_u;
    println!("pressure gain at null {gain:.5e} Pa per unit spool, linearised 2 (p_s - p_t)/x_u = {linear:.5e}");
    assert!(gain.is_finite() && (gain - linear).abs() < 5e-3 * linear);
}

/// Steady extending velocity of a free load with an effective opening a:
/// K_v a sqrt(p_s - p_a) = A_a v, K_v a sqrt(p_b) = A_b v, A_a p_a - A_b p_b = B v + friction(v, p_a, p_b).
fn orifice_balance_velocity(a: f64, friction: impl Fn(f64, f64, f64) -> f64) -> f64 {
    let (aa, ab) = areas();
    let k = k_v() * a;
    let residual = |v: f64| {
        let p_a = P_S - drop_for(aa * v / k);
        let p_b = drop_for(ab * v / k);
        aa * p_a - ab * p_b - B * v - friction(v, p_a, p_b)
    };
    solve(1e-9, 2.0, residual)
}

#[test]
fn overlapped_valve_has_a_dead_band_of_the_overlap() {
    let x_u = -0.05;
    // Inside the band nothing flows and nothing moves: the command creeps
    // up to just inside the band (slowly, so the spool does not overshoot).
    let mut s = sim(&[("valve_underlap", x_u)]);
    let out = record(&mut s, 0.5, 1e-3, |t| {
        vec![("valve_command", 0.0499 * (t / 0.3).min(1.0))]
    });
    let end = out.last().unwrap();
    assert!(out
        .iter()
        .all(|o| o.supply_flow == 0.0 && o.tank_flow == 0.0));
    assert_eq!(end.x, X0);
    assert!((end.x_s - 0.0499).abs() < 1e-6, "{}", end.x_s);
    // Outside it, the valve meters with the opening beyond the overlap.
    for cmd in [0.06, 0.1] {
        let mut s = sim(&[("valve_underlap", x_u), ("position_start", 0.002)]);
        let out = record(&mut s, 2.0, 1e-3, |_| vec![("valve_command", cmd)]);
        let (v1, v2) = (out[out.len() - 101].v, out.last().unwrap().v);
        let want = orifice_balance_velocity(cmd + x_u, |_, _, _| 0.0);
        println!(
            "command {cmd}: v = {v2:.6e}, orifice balance with opening {} = {want:.6e}",
            cmd + x_u
        );
        assert!((v1 - v2).abs() < 1e-4 * v2, "not steady: {v1} {v2}");
        assert!((v2 - want).abs() < 5e-3 * want, "{v2} vs {want}");
    }
}

// ---------------------------------------------------------------------------
// Cross-piston leakage.

#[test]
fn piston_leakage_equalises_the_chambers_and_moves_the_piston_by_the_oil_balance() {
    // Closed, critically centred valve; a constant retracting force. The
    // seal passes oil until p_a = p_b = -F_ext / (A_a - A_b); what leaves
    // one chamber enters the other, so V_a dp_a / beta + A_a dx (oil
    // leaving A) = V_b dp_b / beta - A_b dx (oil entering B) along the way.
    // Extra damping keeps the path monotonic, so the volumes at the middle
    // of the travel integrate it (to second order in the tiny travel).
    let (aa, ab) = areas();
    let f_ext = -500.0;
    let p_end = -f_ext / (aa - ab);
    let p_a0 = ab / aa * P_B0;
    let mut s = sim(&[("piston_leakage", 1e-13), ("load_damping", 2e4)]);
    let out = record(&mut s, 3.0, 1e-3, |_| vec![("external_force", f_ext)]);
    let end = out.last().unwrap();
    let dx = {
        let mut dx = 0.0;
        for _ in 0..50 {
            let (va, vb) = volumes(X0 + dx / 2.0);
            dx = -(va * (p_end - p_a0) + vb * (p_end - P_B0)) / (BETA * (aa - ab));
        }
        dx
    };
    println!(
        "p_a {:.5} bar, p_b {:.5} bar, -F_ext/(A_a - A_b) = {:.5} bar; displacement {:.6e} m, oil balance {dx:.6e} m",
        end.p_a / 1e5,
        end.p_b / 1e5,
        p_end / 1e5,
        end.x - X0
    );
    assert!((end.p_a - p_end).abs() < 1e-4 * p_end && (end.p_b - p_end).abs() < 1e-4 * p_end);
    assert!(
        ((end.x - X0) - dx).abs() < 5e-3 * dx.abs(),
        "{} vs {dx}",
        end.x - X0
    );
    // Without the seal leak the sealed chambers are a spring: the piston
    // ends at F_ext / K_h instead, 46 % further.
    let mut s = sim(&[("load_damping", 2e4)]);
    let out = record(&mut s, 3.0, 1e-3, |_| vec![("external_force", f_ext)]);
    let sealed = out.last().unwrap().x - X0;
    println!("without leakage: displacement {sealed:.6e} m");
    assert!((sealed - dx).abs() > 0.3 * dx.abs());
}

// ---------------------------------------------------------------------------
// Relief valves.

#[test]
fn relief_valve_limits_a_dead_headed_chamber_to_its_orifice_balance() {
    // Valve open P -> A, piston held at the far stop: the supply flow into
    // A leaves through the relief, K_v x_s sqrt~(p_s - p_a) = K_r (p_a - p_cr).
    let (p_cr, k_r, cmd) = (10e6, 1e-11, 0.5);
    let mut s = sim(&[
        ("relief_pressure", p_cr),
        ("relief_flow_gain", k_r),
        ("position_start", 0.079),
    ]);
    let out = record(&mut s, 0.5, 1e-3, |_| vec![("valve_command", cmd)]);
    let end = out.last().unwrap();
    let want = solve(p_cr, P_S, |p| {
        k_v() * cmd * root(P_S - p) - k_r * (p - p_cr)
    });
    println!(
        "dead-headed p_a {:.5} bar, orifice-relief balance {:.5} bar; relief passes {:.4} l/min",
        end.p_a / 1e5,
        want / 1e5,
        k_r * (want - p_cr) * 6e4
    );
    assert!(end.x > L, "at the stop");
    assert!(
        (end.p_a - want).abs() < 1e-4 * want,
        "{} vs {want}",
        end.p_a
    );
    // All the supply flow returns to tank, through the relief and B -> T.
    assert!((end.supply_flow - end.tank_flow).abs() < 1e-6 * end.supply_flow);
}

#[test]
fn relief_valves_keep_the_3_kn_case_under_the_cracking_pressure_plus_the_flow_margin() {
    // 3 kN on a closed valve for 0.1 s, then released. Without relief B
    // reaches 405 bar. With relief p_b <= p_cr + Q/K_r, Q the flow the
    // relief must pass: at most what the piston displaces, A_b v.
    let (_, ab) = areas();
    let force = |t: f64| vec![("external_force", if t < 0.1 { 3000.0 } else { 0.0 })];
    let mut s = sim(&[]);
    let without = record(&mut s, 0.3, 1e-5, force);
    let peak_without = without.iter().map(|o| o.p_b).fold(f64::MIN, f64::max);
    let (p_cr, k_r) = (20e6, 1e-11);
    let mut s = sim(&[("relief_pressure", p_cr), ("relief_flow_gain", k_r)]);
    let with = record(&mut s, 0.3, 1e-5, force);
    let (i_peak, peak) = with
        .iter()
        .enumerate()
        .map(|(i, o)| (i, o.p_b))
        .fold((0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
    let q_max = with.iter().map(|o| ab * o.v).fold(0.0, f64::max);
    let bound = p_cr + q_max / k_r;
    // At the peak p_b' = 0: the relief passes exactly what the piston displaces.
    let at_peak = p_cr + ab * with[i_peak].v / k_r;
    println!(
        "3 kN: p_b peaks at {:.2} bar without relief, {:.2} bar with p_cr = {:.0} bar \
         (bound p_cr + max(A_b v)/K_r = {:.2} bar; p_cr + A_b v/K_r at the peak {:.2} bar)",
        peak_without / 1e5,
        peak / 1e5,
        p_cr / 1e5,
        bound / 1e5,
        at_peak / 1e5
    );
    assert!(peak_without > 400e5);
    assert!(peak <= bound * (1.0 + 1e-6), "{peak} > {bound}");
    assert!(
        (peak - at_peak).abs() < 1e-3 * (peak - p_cr),
        "{peak} vs {at_peak}"
    );
}

// ---------------------------------------------------------------------------
// Entrained air: the oil balance is exact.

/// Oil in each chamber (m3 at p_atm) from the equation of state; pure oil
/// fills the chamber less its cavity.
fn contents(o: &Sample, eps: f64) -> (f64, f64) {
    let (va, vb) = volumes(o.x);
    (
        (va - o.cav_a) / specific_volume(o.p_a, eps),
        (vb - o.cav_b) / specific_volume(o.p_b, eps),
    )
}

/// Oil that entered each chamber through the valve (critically centred,
/// as the orifice law gives it from the spool position and pressures),
/// measured at p_atm: integral of Q / v(P), Simpson's rule over pairs of
/// samples.
fn oil_through_valve(out: &[Sample], eps: f64) -> (f64, f64) {
    let rate = |o: &Sample| {
        let q = edges(o.x_s, 0.0, P_S, 0.0, o.p_a, o.p_b);
        (
            (q[0] - q[1]) / specific_volume(o.p_a, eps),
            (q[2] - q[3]) / specific_volume(o.p_b, eps),
        )
    };
    let (mut a, mut b) = (0.0, 0.0);
    for w in out.windows(3).step_by(2) {
        let h = w[2].t - w[0].t;
        let (r0, r1, r2) = (rate(&w[0]), rate(&w[1]), rate(&w[2]));
        a += h / 6.0 * (r0.0 + 4.0 * r1.0 + r2.0);
        b += h / 6.0 * (r0.1 + 4.0 * r1.1 + r2.1);
    }
    (a, b)
}

#[test]
fn entrained_air_conserves_oil_in_the_valve_reversal_and_the_3_kn_release() {
    let reversal = |t: f64| {
        vec![
            ("valve_command", if t < 0.05 { 0.3 } else { -0.3 }),
            ("external_force", 200.0),
        ]
    };
    for eps in [0.0, 0.01] {
        let mut s = sim(&[("air_fraction", eps)]);
        // 10 us steps, an even number of them per valve phase for Simpson.
        let out = record(&mut s, 0.1, 1e-5, reversal);
        let (a0, b0) = contents(&out[0], eps);
        let (a1, b1) = contents(out.last().unwrap(), eps);
        let (qa, qb) = oil_through_valve(&out, eps);
        let (created_a, created_b) = (a1 - a0 - qa, b1 - b0 - qb);
        let lowest = out
            .iter()
            .map(|o| o.p_a.min(o.p_b))
            .fold(f64::MAX, f64::min);
        println!(
            "valve reversal, eps = {eps}: oil created in A {:.4} mm3, in B {:.4} mm3 \
             ({:.1e} and {:.1e} of the chamber volume); lowest pressure {:.4} bar absolute",
            created_a * 1e9,
            created_b * 1e9,
            created_a / a0,
            created_b / b0,
            (lowest + P_ATM) / 1e5
        );
        // Pure oil holds -1 bar and opens a cavity instead of creating oil.
        assert!(created_a.abs() < 1e-6 * a0 && created_b.abs() < 1e-6 * b0);
        if eps > 0.0 {
            assert!(lowest + P_ATM > 0.0);
        } else {
            assert!(lowest >= -1e5 && out.iter().any(|o| o.cav_a > 0.0 || o.cav_b > 0.0));
        }
    }
    // 3 kN applied for 0.1 s on a closed valve, then released: no flow at
    // all, so the contents stay and the piston returns to where it started.
    for eps in [0.0, 0.01] {
        let mut s = sim(&[("air_fraction", eps)]);
        let mut out = record(&mut s, 0.1, 1e-4, |_| vec![("external_force", 3000.0)]);
        out.extend(record(&mut s, 3.0, 1e-3, |_| vec![("external_force", 0.0)]));
        let (a0, b0) = contents(&out[0], eps);
        let drift = out
            .iter()
            .map(|o| {
                let (a, b) = contents(o, eps);
                ((a - a0) / a0).abs().max(((b - b0) / b0).abs())
            })
            .fold(0.0, f64::max);
        let end = out.last().unwrap();
        let lowest = out
            .iter()
            .map(|o| o.p_a.min(o.p_b))
            .fold(f64::MAX, f64::min);
        println!(
            "3 kN release, eps = {eps}: largest change of a chamber's oil {drift:.2e}; \
             piston ends {:.4e} m from its start; lowest pressure {:.4} bar absolute",
            end.x - X0,
            (lowest + P_ATM) / 1e5
        );
        assert!(drift < 1e-6, "{drift}");
        assert!((end.x - X0).abs() < 1e-6, "{}", end.x - X0);
        if eps > 0.0 {
            assert!(lowest + P_ATM > 0.0);
        }
    }
}

// ---------------------------------------------------------------------------
// Friction.

/// The friction law, written out: F_C' = F_C + f_p (max(p_a,0) + max(p_b,0)),
/// F_brk' likewise, v_St = sqrt(2) v_brk, v_Coul = v_brk / 10,
/// F = sqrt(2e) (F_brk' - F_C') exp(-(v/v_St)^2) v/v_St + F_C' tanh(v/v_Coul).
fn stribeck(f_c: f64, f_brk: f64, v_brk: f64, f_p: f64) -> impl Fn(f64, f64, f64) -> f64 {
    move |v, p_a, p_b| {
        let seal = f_p * (p_a.max(0.0) + p_b.max(0.0));
        let (fc, fb) = (f_c + seal, f_brk + seal);
        let (v_st, v_coul) = (2f64.sqrt() * v_brk, v_brk / 10.0);
        (2.0 * std::f64::consts::E).sqrt() * (fb - fc) * (-(v / v_st).powi(2)).exp() * v / v_st
            + fc * (v / v_coul).tanh()
    }
}

#[test]
fn friction_steady_velocity_solves_the_orifice_balance_with_friction() {
    let (f_c, f_brk, v_brk, f_p) = (300.0, 400.0, 1e-3, 2e-6);
    let mut s = sim(&[
        ("coulomb_friction", f_c),
        ("breakaway_friction", f_brk),
        ("breakaway_velocity", v_brk),
        ("friction_pressure_coefficient", f_p),
        ("position_start", 0.01),
    ]);
    let out = record(&mut s, 0.4, 1e-3, |_| vec![("valve_command", 0.2)]);
    let end = out.last().unwrap();
    let law = stribeck(f_c, f_brk, v_brk, f_p);
    let want = orifice_balance_velocity(0.2, &law);
    let frictionless = orifice_balance_velocity(0.2, |_, _, _| 0.0);
    println!(
        "u = 0.2: v = {:.6e} m/s, orifice balance with friction {want:.6e} (without {frictionless:.6e}); \
         friction_force {:.3} N, law {:.3} N",
        end.v,
        end.friction,
        law(end.v, end.p_a, end.p_b)
    );
    assert!((end.v - want).abs() < 5e-3 * want, "{} vs {want}", end.v);
    assert!((end.friction - law(end.v, end.p_a, end.p_b)).abs() < 1e-9 * end.friction);
    // The friction is far larger than the tolerance.
    assert!(
        frictionless - want > 5.0 * 5e-3 * want,
        "{frictionless} vs {want}"
    );
}

#[test]
fn breakaway_under_a_force_ramp_happens_at_the_breakaway_force() {
    // A centred, underlapped valve holds the chambers near p_s/2, so the
    // piston sees F_null = (A_a - A_b) p_s/2 plus the external force; the
    // ramp adds net force r t. While |v| < v_brk the Stribeck curve (plus
    // the valve's damping c_h = A_a^2/g + A_b^2/g, g = K_v x_u / sqrt(p_s/2)
    // per port, and B) holds the load; past its peak the friction falls and
    // the piston breaks away.
    let (aa, ab) = areas();
    let (x_u, f_c, f_brk, v_brk, f_p) = (0.5, 100.0, 150.0, 1e-4, 1e-6);
    let f_null = (aa - ab) * P_S / 2.0;
    let g = k_v() * x_u / (P_S / 2.0).sqrt();
    let c = (aa * aa + ab * ab) / g + B;
    let law = stribeck(f_c, f_brk, v_brk, f_p);
    let holding = (1..10_000)
        .map(|i| {
            let v = i as f64 * v_brk / 2000.0;
            law(v, P_S / 2.0, P_S / 2.0) + c * v
        })
        .fold(0.0, f64::max);
    let f_brk_seal = f_brk + f_p * P_S;
    for sign in [1.0, -1.0] {
        let rate = 300.0;
        let mut s = sim(&[
            ("valve_underlap", x_u),
            ("coulomb_friction", f_c),
            ("breakaway_friction", f_brk),
            ("breakaway_velocity", v_brk),
            ("friction_pressure_coefficient", f_p),
        ]);
        // Settle at null with the hydraulic force balanced, then ramp.
        let settle = record(&mut s, 0.05, 1e-4, |_| vec![("external_force", -f_null)]);
        assert!(settle.last().unwrap().v.abs() < 1e-6);
        let out = record(&mut s, 1.05, 1e-4, |t| {
            vec![("external_force", -f_null + sign * rate * (t - 0.05))]
        });
        let moving = out
            .iter()
            .find(|o| sign * o.v > 3.0 * v_brk)
            .expect("breaks away");
        let net = rate * (moving.t - 0.05);
        println!(
            "ramp {sign:+}: breaks away at a net force of {net:.2} N; F_brk' = {f_brk_seal:.2} N, \
             peak of F_fr(v) + c_h v = {holding:.2} N"
        );
        assert!((net - holding).abs() < 0.01 * holding, "{net} vs {holding}");
        assert!((net - f_brk_seal).abs() < 0.02 * f_brk_seal);
    }
}

// ---------------------------------------------------------------------------
// Hydraulic ports.

#[test]
fn ports_carry_the_flows_and_the_power_of_the_motion() {
    let (aa, ab) = areas();
    let p_t = 3e5;
    let mut s = sim(&[("position_start", 0.01), ("tank_pressure", p_t)]);
    let out = record(&mut s, 0.4, 1e-3, |_| vec![("valve_command", 0.2)]);
    let end = out.last().unwrap();
    println!(
        "steady extension v = {:.6e} m/s: supply_flow {:.6e} (A_a v {:.6e}), tank_flow {:.6e} (A_b v {:.6e}), \
         hydraulic_power {:.3} W",
        end.v,
        end.supply_flow,
        aa * end.v,
        end.tank_flow,
        ab * end.v,
        end.power
    );
    assert!((end.supply_flow - aa * end.v).abs() < 5e-3 * aa * end.v);
    assert!((end.tank_flow - ab * end.v).abs() < 5e-3 * ab * end.v);
    for o in &out {
        let q = edges(o.x_s, 0.0, P_S, p_t, o.p_a, o.p_b);
        let (q_p, q_t) = (q[0] + q[2], q[1] + q[3]);
        let scale = P_S * aa * 0.2;
        assert!(
            (o.supply_flow - q_p).abs() <= 1e-12 * aa && (o.tank_flow - q_t).abs() <= 1e-12 * aa
        );
        assert!((o.power - (P_S * q_p - p_t * q_t)).abs() <= 1e-9 * scale);
    }
}

#[test]
fn integrated_hydraulic_power_is_the_work_the_losses_and_the_stored_energy() {
    // Every effect on, a moving valve and load, inside the stroke.
    let (x_u, c_l, p_cr, k_r, eps) = (0.02, 1e-13, 15e6, 1e-11, 0.005);
    let (f_c, f_brk, v_brk, f_p, k_l, p_t) = (50.0, 75.0, 1e-3, 1e-6, 2e4, 2e5);
    let mut s = sim(&[
        ("valve_underlap", x_u),
        ("piston_leakage", c_l),
        ("relief_pressure", p_cr),
        ("relief_flow_gain", k_r),
        ("air_fraction", eps),
        ("coulomb_friction", f_c),
        ("breakaway_friction", f_brk),
        ("breakaway_velocity", v_brk),
        ("friction_pressure_coefficient", f_p),
        ("load_stiffness", k_l),
        ("tank_pressure", p_t),
    ]);
    let f_ext = |t: f64| 300.0 * (2.0 * PI * 4.0 * t).sin() - 2000.0 * (t > 0.2) as i32 as f64;
    let out = record(&mut s, 0.4, 1e-5, |t| {
        vec![
            ("valve_command", 0.2 * (2.0 * PI * 5.0 * t).sin()),
            ("external_force", f_ext(t)),
        ]
    });
    let law = stribeck(f_c, f_brk, v_brk, f_p);
    // Relief valves crack at p_cr above the tank pressure.
    let relief = |p: f64| k_r * (p - p_t - p_cr).max(0.0);
    // Powers at a sample, from the documented equations.
    let powers = |o: &Sample| {
        let q = edges(o.x_s, x_u, P_S, p_t, o.p_a, o.p_b);
        let (q_ra, q_rb) = (relief(o.p_a), relief(o.p_b));
        let input = P_S * (q[0] + q[2]) - p_t * (q[1] + q[3] + q_ra + q_rb);
        let valve = q[0] * (P_S - o.p_a)
            + q[1] * (o.p_a - p_t)
            + q[2] * (P_S - o.p_b)
            + q[3] * (o.p_b - p_t);
        let relief_loss = q_ra * (o.p_a - p_t) + q_rb * (o.p_b - p_t);
        let leakage = c_l * (o.p_a - o.p_b).powi(2);
        let friction = law(o.v, o.p_a, o.p_b) * o.v;
        let damper = B * o.v * o.v;
        [input, valve + relief_loss + leakage, friction + damper]
    };
    let mut e = [0.0; 3];
    let (mut work, mut stored) = (0.0, 0.0);
    for w in out.windows(2) {
        let (a, b) = (powers(&w[0]), powers(&w[1]));
        let h = w[1].t - w[0].t;
        for k in 0..3 {
            e[k] += 0.5 * h * (a[k] + b[k]);
        }
        // Work done on the load: against the force held over this step.
        work -= f_ext(w[0].t) * 0.5 * h * (w[0].v + w[1].v);
        // Compression: p V dp / beta_eff in each chamber.
        let g = |o: &Sample| {
            let (va, vb) = volumes(o.x);
            (
                o.p_a * va / bulk_modulus(o.p_a, eps),
                o.p_b * vb / bulk_modulus(o.p_b, eps),
            )
        };
        let (g0, g1) = (g(&w[0]), g(&w[1]));
        stored += 0.5 * (g0.0 + g1.0) * (w[1].p_a - w[0].p_a)
            + 0.5 * (g0.1 + g1.1) * (w[1].p_b - w[0].p_b);
    }
    let (first, last) = (out[0], *out.last().unwrap());
    let kinetic = 0.5 * M * (last.v.powi(2) - first.v.powi(2));
    let spring = 0.5 * k_l * ((last.x - 0.04).powi(2) - (first.x - 0.04).powi(2));
    let [input, hydraulic_losses, mechanical_losses] = e;
    let balance = hydraulic_losses + mechanical_losses + work + stored + kinetic + spring;
    let mut from_output = 0.0;
    for w in out.windows(2) {
        from_output += 0.5 * (w[1].t - w[0].t) * (w[0].power + w[1].power);
    }
    println!(
        "integrated hydraulic power {input:.4} J (from the output {from_output:.4} J) = valve, relief and \
         leakage losses {hydraulic_losses:.4} + friction and damper {mechanical_losses:.4} + work on the load \
         {work:.4} + compression {stored:.4} + kinetic {kinetic:.4} + spring {spring:.4} = {balance:.4} J \
         ({:.2e} of the input)",
        (balance - input) / input
    );
    assert!(
        out.iter().all(|o| o.x > 0.0 && o.x < L),
        "stays off the stops"
    );
    assert!(
        out.iter().any(|o| o.p_a > p_t + p_cr || o.p_b > p_t + p_cr),
        "relief opens"
    );
    assert!((from_output - input).abs() < 1e-6 * input.abs());
    assert!((balance - input).abs() < 0.01 * input.abs());
}

// ---------------------------------------------------------------------------
// Bad input.

#[test]
fn out_of_range_effect_parameters_are_refused_naming_them() {
    let cases: &[(&[(&str, f64)], &str)] = &[
        (&[("valve_underlap", 1.5)], "valve_underlap"),
        (&[("valve_underlap", -1.5)], "valve_underlap"),
        (&[("piston_leakage", -1e-13)], "piston_leakage"),
        (&[("relief_pressure", -1.0)], "relief_pressure"),
        (&[("relief_flow_gain", 0.0)], "relief_flow_gain"),
        (&[("air_fraction", 1.0)], "air_fraction"),
        (&[("air_fraction", -0.01)], "air_fraction"),
        (&[("coulomb_friction", -1.0)], "coulomb_friction"),
        (&[("breakaway_friction", -1.0)], "breakaway_friction"),
        (
            &[("coulomb_friction", 50.0), ("breakaway_friction", 40.0)],
            "breakaway_friction",
        ),
        (&[("breakaway_velocity", 0.0)], "breakaway_velocity"),
        (
            &[("friction_pressure_coefficient", -1e-6)],
            "friction_pressure_coefficient",
        ),
        (&[("end_stop_stiffness", 0.0)], "end_stop_stiffness"),
        (
            &[("end_stop_damping_ratio", -0.1)],
            "end_stop_damping_ratio",
        ),
        (&[("tank_pressure", -2e5)], "tank_pressure"),
    ];
    for (params, name) in cases {
        let err = start(params, false)
            .err()
            .unwrap_or_else(|| panic!("{params:?} accepted"));
        println!("{params:?}: {err}");
        assert!(err.contains(name), "{params:?}: {err}");
    }
    // An equilibrium start that would need p_a(0) below the cavitation floor.
    let err = start(&[("external_force", 2000.0)], true)
        .err()
        .expect("refused");
    println!("start_in_equilibrium with 2 kN: {err}");
    for word in ["pressure_b_start", "start_in_equilibrium", "external_force"] {
        assert!(err.contains(word), "{err}");
    }
}

#[test]
fn supply_below_tank_pressure_drives_oil_backwards_through_the_valve() {
    // The orifices are signed: with p_s < p_t an underlapped valve with
    // blocked ports passes Q_P = -2 K_v x_u sqrt~((p_t - p_s)/2) back into
    // the supply port; nothing is refused and nothing becomes NaN.
    let x_u = 0.02;
    let (p_s, p_t) = (1e5, 20e5);
    let mut params = blocked(x_u);
    params.extend([("supply_pressure", P_S)]);
    let mut s = sim(&params);
    let mut out = record(&mut s, 0.1, 1e-3, |_| vec![("valve_command", 0.3)]);
    out.extend(record(&mut s, 5.0, 1e-3, |_| {
        vec![
            ("valve_command", 0.0),
            ("supply_pressure", p_s),
            ("tank_pressure", p_t),
        ]
    }));
    let end = out.last().unwrap();
    let want = -2.0 * k_v() * x_u * root((p_t - p_s) / 2.0);
    println!(
        "p_s = {} bar < p_t = {} bar: supply_flow {:.5e} m3/s, -2 K_v x_u sqrt~((p_t - p_s)/2) = {want:.5e}; \
         p_a {:.4} bar, p_b {:.4} bar",
        p_s / 1e5,
        p_t / 1e5,
        end.supply_flow,
        end.p_a / 1e5,
        end.p_b / 1e5
    );
    assert!(out.iter().all(
        |o| [o.p_a, o.p_b, o.x, o.v, o.supply_flow, o.tank_flow, o.power]
            .iter()
            .all(|y| y.is_finite())
    ));
    assert!((end.supply_flow - want).abs() < 1e-3 * want.abs());
    assert!((end.p_a - (p_s + p_t) / 2.0).abs() < 1e-3 * p_t);
    // Supply and tank at -1 bar gauge (about absolute zero) with air: the
    // chambers empty towards absolute zero but never reach it.
    let mut s = sim(&[("air_fraction", 0.01), ("valve_underlap", 0.1)]);
    let out = record(&mut s, 1.0, 1e-3, |_| {
        vec![
            ("supply_pressure", -1e5),
            ("tank_pressure", -1e5),
            ("valve_command", 0.5),
        ]
    });
    let lowest = out
        .iter()
        .map(|o| o.p_a.min(o.p_b))
        .fold(f64::MAX, f64::min);
    println!(
        "supply and tank at -1 bar, air 1 %: lowest chamber pressure {:.6} bar absolute",
        (lowest + P_ATM) / 1e5
    );
    assert!(lowest + P_ATM > 0.0 && out.iter().all(|o| o.x.is_finite() && o.power.is_finite()));
}

// ---------------------------------------------------------------------------
// Equilibrium start.

#[test]
fn equilibrium_start_holds_the_load_still_under_its_initial_force() {
    let (aa, ab) = areas();
    let f_ext = 500.0;
    let want = (ab * P_B0 - f_ext) / aa;
    let mut s = start(&[("external_force", f_ext)], true).unwrap();
    assert!((s.get("pressure_a_start") - want).abs() < 1e-9 * want);
    let out = record(&mut s, 0.2, 1e-3, |_| vec![]);
    let moved = out.iter().map(|o| (o.x - X0).abs()).fold(0.0, f64::max);
    // Without it the same force rings the load about F/K_h.
    let mut s = sim(&[("external_force", f_ext)]);
    let out = record(&mut s, 0.2, 1e-3, |_| vec![]);
    let moved_otherwise = out.iter().map(|o| (o.x - X0).abs()).fold(0.0, f64::max);
    println!(
        "p_a(0) = {:.4} bar; largest excursion {moved:.2e} m in equilibrium, {moved_otherwise:.2e} m from F(0) = 0",
        want / 1e5
    );
    assert!(moved < 1e-12, "{moved}");
    assert!(moved_otherwise > 1e-5);
}

// ---------------------------------------------------------------------------
// Ports in the model structure: direct feedthrough from the supply and tank pressures.

#[test]
fn port_outputs_depend_directly_on_the_supply_and_tank_pressures() {
    use fmi2_export::model_description::model_description_xml;
    let vars = H::variables();
    let index = |n: &str| vars.iter().position(|v| v.name == n).unwrap() + 1;
    let xml = model_description_xml::<H>();
    let (p_s, p_t) = (index("supply_pressure"), index("tank_pressure"));
    for (name, inputs) in [
        ("supply_flow", format!("{p_s}")),
        ("tank_flow", format!("{p_t}")),
        ("hydraulic_power", format!("{p_s} {p_t}")),
    ] {
        let want = format!(
            "<Unknown index=\"{}\" dependencies=\"{inputs}\"/>",
            index(name)
        );
        assert!(
            xml.contains(&want),
            "{name}: {want} not in the model structure"
        );
    }
    for name in ["force", "position", "friction_force"] {
        let want = format!("<Unknown index=\"{}\" dependencies=\"\"/>", index(name));
        assert!(xml.contains(&want), "{name}");
    }
    // And so they behave: a new supply pressure changes the flow at once, the state not.
    let mut s = sim(&[("valve_underlap", 0.02)]);
    record(&mut s, 0.02, 1e-3, |_| vec![("valve_command", 0.1)]);
    let before = sample(&mut s);
    s.set("supply_pressure", 10e6);
    let after = sample(&mut s);
    let q = edges(before.x_s, 0.02, 10e6, 0.0, before.p_a, before.p_b);
    assert_eq!((before.x, before.p_a), (after.x, after.p_a));
    assert!((after.supply_flow - (q[0] + q[2])).abs() < 1e-12 * q[0].abs());
    assert!((after.power - 10e6 * after.supply_flow).abs() < 1e-9 * after.power.abs());
}

// ---------------------------------------------------------------------------
// End stops: the external force up to which the piston stays within 0.5 mm of the stroke.

/// Largest penetration beyond the stop the load is driven into from mid
/// stroke by a fully open valve and a constant external force `f` (signed,
/// towards that stop), with end-stop stiffness `k_s`.
fn penetration(f: f64, k_s: f64) -> f64 {
    let mut s = sim(&[("end_stop_stiffness", k_s)]);
    let out = record(&mut s, 0.25, 1e-4, |_| {
        vec![("valve_command", f.signum()), ("external_force", f)]
    });
    out.iter()
        .map(|o| if f > 0.0 { o.x - L } else { -o.x })
        .fold(0.0, f64::max)
}

#[test]
fn end_stops_hold_the_piston_within_half_a_millimetre_up_to_the_stated_force() {
    // docs/model-reference.md, End stops: 9.5 kN extending and 34.6 kN
    // retracting with k_s = 1e8 N/m, 60.6 and 155 kN with 1e9 N/m.
    for (sign, stated, stated_stiffer) in [(1.0, 9.5e3, 60.6e3), (-1.0, 34.6e3, 155e3)] {
        let limit = solve(0.0, 50e3, |f| penetration(sign * f, 1e8) - 0.5e-3);
        let at_10kn = penetration(sign * 10e3, 1e8);
        let stiffer = solve(0.0, 200e3, |f| penetration(sign * f, 1e9) - 0.5e-3);
        println!(
            "{}: within 0.5 mm up to |F_ext| = {:.2} kN (at 10 kN: {:.3} mm); with k_s = 1e9 N/m up to {:.2} kN",
            if sign > 0.0 { "extending into x = L" } else { "retracting into x = 0" },
            limit / 1e3,
            at_10kn * 1e3,
            stiffer / 1e3
        );
        assert!(penetration(sign * 1e3, 1e8) < 0.5e-3);
        // Observed 9.51 and 34.56 kN, 60.56 and 155.04 kN (0.1 % from the
        // doc's rounded numbers); 1 % still leaves the integrator room and
        // catches any change of the stop law (halving c_s moves them by more).
        assert!(
            (limit - stated).abs() < 0.01 * stated,
            "{limit} vs stated {stated}"
        );
        assert!(
            (stiffer - stated_stiffer).abs() < 0.01 * stated_stiffer,
            "{stiffer} vs stated {stated_stiffer}"
        );
    }
}

/// The hydraulic stiffness of the sealed chambers at piston position x,
/// beta (A_a^2 / V_a + A_b^2 / V_b) (seed 000 H(12,14)), with dead volumes v0.
fn sealed_stiffness(x: f64, v0: f64) -> f64 {
    let (aa, ab) = areas();
    BETA * (aa * aa / (v0 + aa * x) + ab * ab / (v0 + ab * (L - x)))
}

/// The static penetration delta >= 0 into the stop at x_stop (0 or L) under
/// |F_ext| = f towards it, valve closed, pure oil, from F(0) = 0 at x_stop.
///
/// The closed valve seals both chambers (critically centred spool at 0, no
/// underlap: every edge shut), so each keeps its oil: dp = -beta dV / V,
/// p_i = p_i0 + beta ln(V_i0 / V_i). At rest (v = 0, no damping force) the
/// load balances F(delta) + F_ext + F_stop = 0, F_stop = k_s delta, i.e.
///   |F_ext| = k_s delta + |F(delta)|,
///   |F(delta)| = A_a beta ln(V_a0 / V_a) + A_b beta ln(V_b / V_b0) (into x = 0),
///   with V_a = V_0 - A_a delta, V_b = V_0 + A_b (L + delta), and mirrored
///   into x = L: the oil, compressed on one side and expanded on the other,
///   pushes back like a spring of about K_h in parallel with k_s, so that the
///   doc's "(|F_ext| + hydraulic force) / k_s" holds with the hydraulic
///   force F(delta) of the balance, not F(0) = 0.
fn static_penetration(f: f64, k_s: f64, into_l: bool) -> f64 {
    let (aa, ab) = areas();
    let oil = |delta: f64| {
        let (va0, vb0) = volumes(if into_l { L } else { 0.0 });
        let x = if into_l { L + delta } else { -delta };
        let (va, vb) = volumes(x);
        (aa * BETA * (va0 / va).ln() - ab * BETA * (vb0 / vb).ln()).abs()
    };
    solve(0.0, 2.0 * f / k_s, |delta| k_s * delta + oil(delta) - f)
}

/// A step of F_ext towards a stop, the piston resting on it, valve closed:
/// (samples, the time step of the first 6 ms).
fn pressed_against_the_stop(f: f64, k_s: f64, into_l: bool) -> Vec<Sample> {
    let x_stop = if into_l { L } else { 0.0 };
    let f_ext = if into_l { f } else { -f };
    let mut s = sim(&[
        ("end_stop_stiffness", k_s),
        ("position_start", x_stop),
        ("external_force", f_ext),
    ]);
    let mut out = record(&mut s, 6e-3, 2e-6, |_| vec![]);
    out.extend(record(&mut s, 0.05, 1e-4, |_| vec![]));
    out
}

#[test]
fn end_stop_penetration_under_a_static_load_and_its_ring_down_match_the_contact_closed_forms() {
    let zeta = 0.7;
    let f = 5e3;
    for (k_s, into_l) in [(1e8, false), (1e8, true), (1e9, false)] {
        let x_stop = if into_l { L } else { 0.0 };
        let out = pressed_against_the_stop(f, k_s, into_l);
        let depth = |o: &Sample| if into_l { o.x - L } else { -o.x };
        // (a) Static: 50 ms is about 50 decay times 1/(zeta_eff w_n) = 1.0 ms.
        let settled = depth(out.last().unwrap());
        let want = static_penetration(f, k_s, into_l);
        let rigid_oil = f / k_s;
        // The balance with the model's own load-cell output F: k_s delta = |F_ext| - |F|.
        let s_end = out.last().unwrap();
        let (aa, ab) = areas();
        let f_oil = (aa * s_end.p_a - ab * s_end.p_b).abs();
        let from_f = (f - f_oil) / k_s;
        println!(
            "k_s = {k_s:e}, into x = {x_stop}: static penetration under {f} N {settled:.6e} m, \
             closed form {want:.6e} m (rel. {:.1e}; |F_ext|/k_s would be {rigid_oil:.3e}), \
             (|F_ext| - |F|)/k_s = {from_f:.6e} m (rel. {:.1e})",
            (settled - want) / want,
            (from_f - settled) / want
        );
        // Observed within 1.2e-12 (settled to rounding); 1e-6 is still far
        // inside the 5-35 % by which |F_ext|/k_s alone (no oil) is off, and a
        // doubled k_s halves delta.
        assert!((settled - want).abs() < 1e-6 * want, "{settled} vs {want}");
        // The doc's form, delta = (|F_ext| - |F|) / k_s with the load-cell
        // output F at rest: observed within 1e-15.
        assert!((from_f - settled).abs() < 1e-6 * want);

        // (b) Ring-down: in contact the load is M d'' + (c_s + B) d' + (k_s + K_h) d = |F_ext|,
        // linearised about the stop (K_h varies by < 1 % over the penetration),
        // with c_s = 2 zeta_s sqrt(k_s M): the hydraulic spring K_h acts in
        // parallel with the stop's (both on the load at its position), so the
        // damping ratio of the contact is zeta_eff = (c_s + B) / (2 sqrt((k_s + K_h) M)),
        // below zeta_s = 0.7 when K_h is not small against k_s.
        let k_h = sealed_stiffness(x_stop, V0);
        let c_s = 2.0 * zeta * (k_s * M).sqrt();
        let k = k_s + k_h;
        let zeta_eff = (c_s + B) / (2.0 * (k * M).sqrt());
        let w_d = (k / M).sqrt() * (1.0 - zeta_eff * zeta_eff).sqrt();
        let overshoot_want = (-zeta_eff * PI / (1.0 - zeta_eff * zeta_eff).sqrt()).exp();
        let (i_peak, peak) = out
            .iter()
            .map(depth)
            .enumerate()
            .fold((0, 0.0), |m, (i, d)| if d > m.1 { (i, d) } else { m });
        let overshoot = peak / settled - 1.0;
        let t_peak = out[i_peak].t;
        // Never leaves the stop (the step response of the contact stays >= 0).
        let left = out[1..].iter().map(depth).fold(f64::INFINITY, f64::min);
        println!(
            "  K_h = {k_h:.4e} N/m ({:.1} % of k_s), zeta_eff = {zeta_eff:.4}: overshoot {overshoot:.5} \
             (closed form {overshoot_want:.5}, rel. {:.1e}; with zeta_s = 0.7 and no K_h {:.5}); \
             peak at {:.4} ms (pi / w_d = {:.4} ms); least penetration after the start {left:.3e} m",
            100.0 * k_h / k_s,
            (overshoot - overshoot_want) / overshoot_want,
            (-zeta * PI / (1.0f64 - zeta * zeta).sqrt()).exp(),
            t_peak * 1e3,
            PI / w_d * 1e3
        );
        assert!(left > 0.0);
        // Observed within 0.25, 0.13 and 0.01 % (the linearised K_h, which
        // stiffens by up to 0.7 % over the penetration, and the peak sampled
        // every 2 us); halving c_s gives 0.39 instead of 0.115 at k_s = 1e8.
        assert!(
            (overshoot - overshoot_want).abs() < 0.01 * overshoot_want,
            "{overshoot} vs {overshoot_want}"
        );
        // Observed 0.16, 0.07 and 0.10 % early (the stiffening K_h, the 2 us
        // sampling); doubling k_s would make it 28-40 % early.
        assert!(
            (t_peak - PI / w_d).abs() < 0.01 * PI / w_d,
            "{t_peak} vs {}",
            PI / w_d
        );
    }
}

#[test]
fn end_stop_impact_rebounds_with_the_restitution_of_a_contact_that_only_pushes() {
    // The load coasts into the stop at x = 0 and bounces off. The chambers
    // are made soft (dead volumes 1 m3: K_h = 72 N/m, 7e-7 of k_s; its
    // 0.07 N after the 1 mm approach changes v_out by 5e-5, where 10 l and
    // their 7 N, acting through the contact, added 0.4 %) and the load
    // damping B zero, so the contact is the stop alone:
    // M d'' + c_s d' + k_s d = 0 for the penetration d, d(0) = 0, d'(0) = v_in,
    // d = v_in/w_d e^(-zeta w_n t) sin(w_d t). The stop only pushes
    // (F_stop = max(0, k_s d + c_s d')), so the load leaves it when
    // k_s d + c_s d' = 0, at w_d t_s = phi = pi - atan(2 zeta sqrt(1 - zeta^2) / (1 - 2 zeta^2))
    // (zeta < 1/sqrt(2)), still inside the stop, and moves out freely at
    // d'(t_s): e = |v_out| / v_in = e^(-zeta phi / sqrt(1 - zeta^2)) |cos phi - zeta/sqrt(1 - zeta^2) sin phi|.
    // (The restitution e^(-zeta pi / sqrt(1 - zeta^2)) of a contact that also
    // pulls, 0.046 for zeta = 0.7, is not this model's.)
    let v0_big = 1.0;
    let restitution = |zeta: f64| {
        let r = (1.0 - zeta * zeta).sqrt();
        let phi = PI - (2.0 * zeta * r / (1.0 - 2.0 * zeta * zeta)).atan();
        (-zeta * phi / r).exp() * (phi.cos() - zeta / r * phi.sin()).abs()
    };
    for zeta in [0.7, 0.3] {
        let mut s = sim(&[
            ("end_stop_damping_ratio", zeta),
            ("dead_volume_a", v0_big),
            ("dead_volume_b", v0_big),
            ("load_damping", 0.0),
            ("position_start", 1e-3),
        ]);
        // 2 kN for 5 ms: 0.2 m/s after 0.5 mm; then 0.5 mm of coasting.
        let out = record(&mut s, 0.02, 1e-4, |t| {
            vec![("external_force", if t < 4.95e-3 { -2e3 } else { 0.0 })]
        });
        let first_in = out.iter().position(|o| o.x < 0.0).unwrap();
        let v_in = out[first_in - 1].v;
        let first_out = first_in + out[first_in..].iter().position(|o| o.x > 0.0).unwrap();
        let v_out = out[first_out].v;
        let depth = out.iter().map(|o| -o.x).fold(0.0, f64::max);
        let e = -v_out / v_in;
        let want = restitution(zeta);
        let k_h = sealed_stiffness(0.0, v0_big);
        println!(
            "zeta_s = {zeta}: impact at {v_in:.5} m/s, rebound {v_out:.5} m/s, e = {e:.5} \
             (closed form {want:.5}, rel. {:.1e}; a pulling contact's {:.5}); deepest {depth:.3e} m; \
             K_h = {k_h:.3e} N/m",
            (e - want) / want,
            (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp()
        );
        assert!(v_in < -0.19 && out[first_in - 1].t > 5e-3);
        // Observed within 1.6e-6 (zeta 0.7) and 1.1e-5 (0.3); halving c_s
        // (zeta 0.35: e = 0.40) or doubling k_s in the law (zeta 0.49: e = 0.30)
        // is far outside 0.1 %.
        assert!((e - want).abs() < 1e-3 * want, "e = {e} vs {want}");
    }
}

// ---------------------------------------------------------------------------
// Accuracy with every effect on, against an independent tight reference.

/// A start-valued model with `reals` set (and start_in_equilibrium), initialised.
fn model(reals: &[(&str, f64)], equilibrium: bool) -> H {
    let mut m = Simulation::<H>::with_start_values().model;
    for (name, x) in reals {
        let v = H::variables().iter().find(|v| v.name == *name).unwrap();
        let Kind::Real { set: Some(set), .. } = v.kind else {
            panic!("{name}")
        };
        set(&mut m, *x);
    }
    m.e.start_in_equilibrium = equilibrium;
    m.validate().unwrap();
    m.initialize().unwrap();
    m
}

/// Every effect on: a datasheet-like servo cylinder.
const EVERY_EFFECT: [(&str, f64); 9] = [
    ("valve_underlap", 0.02),
    ("piston_leakage", 1e-13),
    ("relief_pressure", 20e6),
    ("air_fraction", 0.005),
    ("coulomb_friction", 50.0),
    ("breakaway_friction", 75.0),
    ("breakaway_velocity", 1e-3),
    ("friction_pressure_coefficient", 1e-6),
    ("tank_pressure", 2e5),
];

/// (valve command, external force) at time t of an accuracy scenario.
type Scenario = fn(f64) -> (f64, f64);

/// The open-loop scenario of tests/hydraulic_accuracy.rs.
fn steps_both_ways(t: f64) -> (f64, f64) {
    let u = if t < 0.05 {
        0.3
    } else if t < 0.1 {
        -0.3
    } else {
        0.05
    };
    (u, 200.0)
}

/// Near standstill: a small slow valve command and an oscillating force,
/// so the load sticks and slips.
fn stick_slip(t: f64) -> (f64, f64) {
    (
        0.01 * (2.0 * PI * 2.0 * t).sin(),
        100.0 * (2.0 * PI * 3.0 * t).sin(),
    )
}

/// Max errors (force, position, p_a) of the FMU at its default tolerance
/// against the same equations integrated by Dormand–Prince at rtol 1e-11.
fn errors(
    reals: &[(&str, f64)],
    scenario: Scenario,
    h: f64,
    t_end: f64,
    tolerance: Option<f64>,
) -> ([f64; 3], f64) {
    let mut fmu = start_with_tolerance(reals, true, tolerance).unwrap();
    let mut r = model(reals, true);
    let tol = TOLERANCES.with_relative(1e-11);
    let mut ctl = StepControl::default();
    let mut worst = [0.0f64; 3];
    let mut f_range = 0.0f64;
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        let t = i as f64 * h;
        let (u, f) = scenario(t);
        fmu.set("valve_command", u);
        fmu.set("external_force", f);
        fmu.step(h);
        r.u.valve_command = u;
        r.u.external_force = f;
        let (p, e, inputs) = (r.p, r.e, r.u);
        solver::integrate(
            |_, s| p.derivatives(&e, &inputs, s),
            |s| p.project(&e, s),
            t,
            t + h,
            &mut r.s,
            &mut ctl,
            &tol,
        )
        .unwrap();
        let want = [p.force(&e, &r.s), r.s[4], r.s[2]];
        let got = [fmu.get("force"), fmu.get("position"), fmu.get("pressure_a")];
        for k in 0..3 {
            worst[k] = worst[k].max((got[k] - want[k]).abs());
        }
        f_range = f_range.max(want[0].abs());
    }
    (worst, f_range)
}

#[test]
fn every_effect_default_tolerance_error_against_tight_reference() {
    let light: Vec<(&str, f64)> = [
        ("load_mass", 1.0),
        ("coulomb_friction", 100.0),
        ("breakaway_friction", 150.0),
        ("breakaway_velocity", 1e-4),
    ]
    .into_iter()
    .chain(
        EVERY_EFFECT
            .into_iter()
            .filter(|(n, _)| !n.contains("friction") && !n.contains("breakaway")),
    )
    .chain([("friction_pressure_coefficient", 1e-6)])
    .collect();
    // Bounds: (force / its range, position [m], pressure [Pa]). The first
    // are the default model's documented ones; near standstill ten times
    // them; the light load's breakaways are timing-sensitive (a slip that
    // starts 0.1 ms early shows as a force error while it lasts; a master's
    // tighter tolerance shrinks it, docs/model-reference.md).
    /// (name, parameters, scenario, duration, bounds).
    type Case<'a> = (&'a str, &'a [(&'a str, f64)], Scenario, f64, [f64; 3]);
    let cases: [Case; 3] = [
        (
            "steps both ways",
            &EVERY_EFFECT,
            steps_both_ways,
            0.2,
            [1e-4, 1e-8, 1e3],
        ),
        (
            "stick-slip",
            &EVERY_EFFECT,
            stick_slip,
            0.5,
            [1e-3, 1e-7, 1e4],
        ),
        (
            "stick-slip, 1 kg load, F_C 100 N, v_brk 0.1 mm/s",
            &light,
            stick_slip,
            0.5,
            [2e-2, 1e-6, 2e4],
        ),
    ];
    for (name, reals, scenario, t_end, bound) in cases {
        for h in [1e-4, 1e-3] {
            let (worst, f_range) = errors(reals, scenario, h, t_end, None);
            println!(
                "every effect, {name}, h = {h}: max |error| force {:.3e} N ({:.1e} of {:.0} N), position {:.3e} m, p_a {:.3e} Pa",
                worst[0],
                worst[0] / f_range,
                f_range,
                worst[1],
                worst[2]
            );
            assert!(worst[0] < bound[0] * f_range, "force error {}", worst[0]);
            assert!(worst[1] < bound[1], "position error {}", worst[1]);
            assert!(worst[2] < bound[2], "pressure error {}", worst[2]);
        }
    }
    // A master's tolerance is the knob for the light load's breakaways.
    let mut last = f64::INFINITY;
    for tolerance in [1e-8, 1e-9] {
        let (worst, f_range) = errors(&light, stick_slip, 1e-4, 0.5, Some(tolerance));
        println!(
            "light load at tolerance {tolerance:e}, h = 0.0001: max |error| force {:.3e} N ({:.1e} of range), position {:.3e} m",
            worst[0],
            worst[0] / f_range,
            worst[1]
        );
        assert!(worst[0] < last);
        last = worst[0];
    }
}

#[test]
fn spool_lags_90_degrees_at_the_valve_natural_frequency() {
    // x_s / u = w_v^2 / (s^2 + 2 D_v w_v s + w_v^2): at s = j w_v the phase is
    // -90 deg whatever D_v, and the amplitude ratio 1 / (2 D_v) (the datasheet
    // mapping); the command held over each 10 us step adds w h / 2 of lag.
    let (w, d, h) = (1600.0, 0.5, 1e-5);
    let mut s = sim(&[]);
    let out = record(&mut s, 0.05, h, |t| {
        vec![("valve_command", 0.01 * (w * t).sin())]
    });
    // Least squares of x_s = a sin(w t) + b cos(w t) over the last 20 ms.
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for o in out.iter().filter(|o| o.t > 0.03) {
        let (sn, cs) = ((w * o.t).sin(), (w * o.t).cos());
        ss += sn * sn;
        sc += sn * cs;
        cc += cs * cs;
        ys += o.x_s * sn;
        yc += o.x_s * cs;
    }
    let det = ss * cc - sc * sc;
    let (a, b) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
    let ratio = (a * a + b * b).sqrt() / 0.01;
    let phase = b.atan2(a).to_degrees();
    let want_phase = -90.0 - (w * h / 2.0).to_degrees();
    println!("at w_v: amplitude ratio {ratio:.5} (1/(2 D_v) = {}), phase {phase:.3} deg (-90 - w h/2 = {want_phase:.3})", 1.0 / (2.0 * d));
    assert!((ratio - 1.0 / (2.0 * d)).abs() < 1e-3 && (phase - want_phase).abs() < 0.05);
}

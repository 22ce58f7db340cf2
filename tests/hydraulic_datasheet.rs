//! HydraulicActuator's datasheet-native additions (docs/model-reference.md,
//! "Datasheet-native additions"): the mass-conserving cavity of pure oil,
//! relief valves referenced to tank, make-up check valves, the spool
//! velocity limit, unequal valve edges, double rods and the refusals of bad
//! values. Each against a calculation written out here from the documented
//! equations (oil balances, orifice balances, slopes), not the model's code.

mod common;

use common::hydraulic_defaults::*;
use common::Sim;
use std::f64::consts::PI;

type Hyd = Sim<actuator_fmus::models::HydraulicActuator>;

// The other documented defaults, restated.
const B: f64 = 700.0;
const X0: f64 = 0.04;
const P_V: f64 = -1e5;
const K_R: f64 = 3.3e-10;

fn k_v() -> f64 {
    Q_N / DP_N.sqrt()
}

fn areas(d_a: f64) -> (f64, f64) {
    (
        PI * (D_P * D_P - d_a * d_a) / 4.0,
        PI * (D_P * D_P - D_R * D_R) / 4.0,
    )
}

/// The regularised signed root of the orifice law, dp0 = 1 bar.
fn root(dp: f64) -> f64 {
    dp / (dp * dp + 1e10).sqrt().sqrt()
}

fn sim(reals: &[(&str, f64)]) -> Hyd {
    Hyd::new(reals)
}

#[derive(Debug, Clone, Copy)]
struct Sample {
    t: f64,
    x_s: f64,
    p_a: f64,
    p_b: f64,
    x: f64,
    v: f64,
    cav_a: f64,
    cav_b: f64,
    tank_flow: f64,
}

fn sample(s: &mut Hyd) -> Sample {
    Sample {
        t: s.time,
        x_s: s.get("spool_position"),
        p_a: s.get("pressure_a"),
        p_b: s.get("pressure_b"),
        x: s.get("position"),
        v: s.get("velocity"),
        cav_a: s.get("cavity_volume_a"),
        cav_b: s.get("cavity_volume_b"),
        tank_flow: s.get("tank_flow"),
    }
}

fn record(
    s: &mut Hyd,
    t_end: f64,
    h: f64,
    inputs: impl FnMut(f64) -> common::StepInputs,
) -> Vec<Sample> {
    common::record(s, t_end, h, inputs, sample)
}

// ---------------------------------------------------------------------------
// The cavity: oil balance of pure oil.

/// What a case sets: underlap x_u, leakage C_L, relief p_cr (0 = none).
#[derive(Clone, Copy)]
struct Oil {
    x_u: f64,
    c_l: f64,
    p_cr: f64,
}

impl Oil {
    fn parameters(&self) -> Vec<(&'static str, f64)> {
        let mut p = vec![("valve_underlap", self.x_u), ("piston_leakage", self.c_l)];
        if self.p_cr > 0.0 {
            p.push(("relief_pressure", self.p_cr));
        }
        p
    }

    /// Oil in each chamber [m3 at 0 gauge]: (V - V_cav) exp(p/beta), the
    /// content pure oil's p' = beta/V (Q - V') conserves.
    fn contents(&self, o: &Sample) -> (f64, f64) {
        let (aa, ab) = areas(0.0);
        let (va, vb) = (V0 + aa * o.x, V0 + ab * (L - o.x));
        (
            (va - o.cav_a) * (o.p_a / BETA).exp(),
            (vb - o.cav_b) * (o.p_b / BETA).exp(),
        )
    }

    /// Net oil rates into A and B at a sample: the 4-edge valve, the
    /// piston leak A -> B and the relief valves to tank, each at the
    /// chamber's pressure, times exp(p/beta).
    fn rates(&self, o: &Sample) -> (f64, f64) {
        let (x_s, x_u, k) = (o.x_s, self.x_u, k_v());
        let (a1, a2) = ((x_u + x_s).max(0.0), (x_u - x_s).max(0.0));
        let q_a = k * a1 * root(P_S - o.p_a) - k * a2 * root(o.p_a);
        let q_b = k * a2 * root(P_S - o.p_b) - k * a1 * root(o.p_b);
        let leak = self.c_l * (o.p_a - o.p_b);
        let relief = |p: f64| {
            if self.p_cr > 0.0 {
                K_R * (p - self.p_cr).max(0.0)
            } else {
                0.0
            }
        };
        (
            (q_a - leak - relief(o.p_a)) * (o.p_a / BETA).exp(),
            (q_b + leak - relief(o.p_b)) * (o.p_b / BETA).exp(),
        )
    }

    /// Oil created in each chamber over the run, as a fraction of the
    /// chamber's volume: change of content minus integrated flows
    /// (Simpson over pairs of samples), the largest over the run.
    fn created(&self, out: &[Sample]) -> (f64, f64) {
        let (a0, b0) = self.contents(&out[0]);
        let (mut qa, mut qb) = (0.0, 0.0);
        let (mut worst_a, mut worst_b) = (0.0f64, 0.0f64);
        for w in out.windows(3).step_by(2) {
            let h = w[2].t - w[0].t;
            let r = [self.rates(&w[0]), self.rates(&w[1]), self.rates(&w[2])];
            qa += h / 6.0 * (r[0].0 + 4.0 * r[1].0 + r[2].0);
            qb += h / 6.0 * (r[0].1 + 4.0 * r[1].1 + r[2].1);
            let (a, b) = self.contents(&w[2]);
            worst_a = worst_a.max((a - a0 - qa).abs() / a0);
            worst_b = worst_b.max((b - b0 - qb).abs() / b0);
        }
        (worst_a, worst_b)
    }
}

#[test]
fn pure_oil_conserves_oil_through_the_cavity_in_the_three_cases() {
    // (name, case, force, duration of the force, run length)
    let cases = [
        (
            "closed valve, +3 kN for 0.1 s",
            Oil {
                x_u: 0.0,
                c_l: 0.0,
                p_cr: 0.0,
            },
            3000.0,
            0.1,
            0.3,
        ),
        (
            "x_u 0.02, C_L 1e-13, +3 kN for 0.1 s",
            Oil {
                x_u: 0.02,
                c_l: 1e-13,
                p_cr: 0.0,
            },
            3000.0,
            0.1,
            0.3,
        ),
        (
            "relief 200 bar, x_u 0.01, -10 kN for 0.05 s",
            Oil {
                x_u: 0.01,
                c_l: 0.0,
                p_cr: 2e7,
            },
            -10e3,
            0.05,
            0.2,
        ),
    ];
    // 2 us samples: Simpson's error through the relief case's end-stop
    // impact is 2.4e-6 of chamber A at 10 us, 2.3e-7 at 2 us.
    let h = 2e-6;
    for (name, case, force, on, t_end) in cases {
        let mut s = sim(&case.parameters());
        // An even number of steps in each phase, for Simpson.
        let out = record(&mut s, t_end, h, |t| {
            vec![("external_force", if t < on - 1e-9 { force } else { 0.0 })]
        });
        let (a, b) = case.created(&out);
        let cavity = out.iter().map(|o| o.cav_a.max(o.cav_b)).fold(0.0, f64::max);
        let lowest = out
            .iter()
            .map(|o| o.p_a.min(o.p_b))
            .fold(f64::MAX, f64::min);
        println!(
            "{name}: largest cavity {:.4} cm3, lowest pressure {:.4} bar; oil created: \
             A {a:.2e}, B {b:.2e} of the chamber's oil",
            cavity * 1e6,
            lowest / 1e5
        );
        assert!(cavity > 1e-8, "{name}: the case opens a cavity");
        assert!(lowest >= P_V, "{name}: below the floor");
        assert!(a < 1e-6 && b < 1e-6, "{name}: oil created {a:e} {b:e}");
    }
    // The closed valve's case: no flow at all, so the piston goes back to
    // where it started once the cavity has refilled and the ringing died.
    let mut s = sim(&[]);
    record(&mut s, 0.1, 1e-4, |_| vec![("external_force", 3000.0)]);
    let out = record(&mut s, 3.0, 1e-3, |_| vec![("external_force", 0.0)]);
    let end = out.last().unwrap();
    println!(
        "closed valve after the 3 kN release: piston {:.3e} m from its start, cavity {:.2e} m3",
        end.x - X0,
        end.cav_a
    );
    assert!((end.x - X0).abs() < 1e-6, "{}", end.x - X0);
    assert_eq!(end.cav_a, 0.0);
}

#[test]
fn a_cavity_holds_the_floor_until_refilled_by_the_piston() {
    // Closed valve, +3 kN: chamber A expands at A_a v with no oil in, so
    // the cavity grows by exactly the swept volume once p_a is at the
    // floor: V_cav(t2) - V_cav(t1) = A_a (x(t2) - x(t1)).
    let (aa, _) = areas(0.0);
    let mut s = sim(&[]);
    let out = record(&mut s, 0.1, 1e-4, |_| vec![("external_force", 3000.0)]);
    let open: Vec<_> = out.iter().filter(|o| o.cav_a > 0.0).collect();
    assert!(open.len() > 100, "the cavity opens early");
    let (first, last) = (open[0], open[open.len() - 1]);
    let swept = aa * (last.x - first.x);
    let grown = last.cav_a - first.cav_a;
    println!(
        "cavity grew {:.6e} m3, piston swept A_a dx = {swept:.6e} m3; p_a {:.1} Pa",
        grown, last.p_a
    );
    assert!((grown - swept).abs() < 1e-6 * swept.abs());
    assert!(open.iter().all(|o| o.p_a == P_V));
}

// ---------------------------------------------------------------------------
// Relief valves to tank, make-up valves.

#[test]
fn relief_valves_crack_above_the_tank_pressure() {
    // Locked load, closed valve, p_b(0) = 25 bar, p_a(0) = alpha 25 bar:
    // Q_R = K_r max(0, p_i - p_t - p_cr) for each chamber at t = 0.
    let (aa, ab) = areas(0.0);
    let (p_cr, p_b0) = (1e6, 2.5e6);
    let p_a0 = ab / aa * p_b0;
    for p_t in [2e6, 1e6, 0.5e6, 0.0] {
        let s = &mut sim(&[
            ("relief_pressure", p_cr),
            ("tank_pressure", p_t),
            ("pressure_b_start", p_b0),
            ("load_stiffness", 1e8),
            ("load_damping", 1e6),
        ]);
        let o = sample(s);
        let power = s.get("hydraulic_power");
        let want = K_R * ((p_a0 - p_t - p_cr).max(0.0) + (p_b0 - p_t - p_cr).max(0.0));
        println!(
            "p_t {:.0} bar: tank_flow {:.5e} m3/s, K_r sum max(0, p_i - p_t - p_cr) = {want:.5e}; \
             hydraulic_power {power:.3} W",
            p_t / 1e5,
            o.tank_flow
        );
        assert!((o.tank_flow - want).abs() <= 1e-12 * want.max(1e-6));
        if p_t >= 2e6 {
            // Both chambers below p_t + p_cr: nothing flows into the tank line.
            assert_eq!(o.tank_flow, 0.0);
            assert!(power >= 0.0);
            let out = record(s, 0.05, 1e-3, |_| vec![]);
            let end = out.last().unwrap();
            assert!(out.iter().all(|o| o.tank_flow == 0.0));
            assert!((end.p_b - p_b0).abs() < 1.0 && (end.p_a - p_a0).abs() < 1.0);
        }
    }
}

#[test]
fn makeup_valves_hold_the_chambers_near_tank_under_a_pulling_load() {
    // Closed valve: +3 kN draws chamber A, -3 kN chamber B. With make-up
    // valves p_i >= p_t - p_m - Q/K_m, Q at most the swept flow A_i |v|;
    // no cavity opens.
    let (aa, ab) = areas(0.0);
    let (p_t, p_m, k_m) = (2e5, 0.3e5, 1e-9);
    for (force, area) in [(3000.0, aa), (-3000.0, ab)] {
        let mut s = sim(&[("tank_pressure", p_t), ("makeup_flow_gain", k_m)]);
        let out = record(&mut s, 0.1, 1e-5, |_| vec![("external_force", force)]);
        let pick = |o: &Sample| if force > 0.0 { o.p_a } else { o.p_b };
        let lowest = out.iter().map(pick).fold(f64::MAX, f64::min);
        let q_max = out.iter().map(|o| area * o.v.abs()).fold(0.0, f64::max);
        let bound = p_t - p_m - q_max / k_m;
        let cavity = out.iter().map(|o| o.cav_a.max(o.cav_b)).fold(0.0, f64::max);
        println!(
            "{force} N: lowest chamber pressure {:.5} bar, p_t - p_m = {:.2} bar, bound with \
             the swept flow {:.5} bar; largest cavity {cavity:e} m3",
            lowest / 1e5,
            (p_t - p_m) / 1e5,
            bound / 1e5
        );
        assert!(lowest >= bound - 1.0, "{lowest} < {bound}");
        assert!(lowest < p_t - p_m, "the make-up valve opened");
        assert_eq!(cavity, 0.0);
    }
    // Without them the chamber falls to the floor.
    let mut s = sim(&[("tank_pressure", p_t)]);
    let out = record(&mut s, 0.1, 1e-4, |_| vec![("external_force", 3000.0)]);
    assert!(out.iter().any(|o| o.p_a == P_V));
}

// ---------------------------------------------------------------------------
// Spool velocity limit, unequal edges, double rod.

fn spool_step(limit: f64, amplitude: f64) -> Vec<Sample> {
    let mut s = sim(&[
        ("spool_velocity_limit", limit),
        ("load_stiffness", 1e8),
        ("load_damping", 1e6),
    ]);
    record(&mut s, 0.02, 1e-5, |_| vec![("valve_command", amplitude)])
}

#[test]
fn spool_velocity_limit_sets_the_slope_of_a_large_step_and_spares_a_small_one() {
    let limit = 100.0;
    let out = spool_step(limit, 1.0);
    // Slope through the middle of the travel.
    let at = |x: f64| {
        let k = out.iter().position(|o| o.x_s >= x).unwrap();
        let (a, b) = (out[k - 1], out[k]);
        a.t + (x - a.x_s) / (b.x_s - a.x_s) * (b.t - a.t)
    };
    let slope = 0.6 / (at(0.8) - at(0.2));
    println!("1.0 step with a {limit} 1/s limit: slope {slope:.6} 1/s between 20 and 80 %");
    assert!((slope - limit).abs() < 1e-6 * limit, "{slope}");
    // A 2 % step: x_s'' = w^2 (u - x_s) - 2 D w x_s' peaks at u w e^(-D phi / sqrt(1 - D^2)) ...
    // well below the limit; measured from the unlimited run.
    let free = spool_step(0.0, 0.02);
    let peak = free
        .windows(2)
        .map(|w| ((w[1].x_s - w[0].x_s) / (w[1].t - w[0].t)).abs())
        .fold(0.0, f64::max);
    let limited = spool_step(limit, 0.02);
    let diff = free
        .iter()
        .zip(&limited)
        .map(|(a, b)| (a.x_s - b.x_s).abs())
        .fold(0.0, f64::max);
    println!(
        "0.02 step: peak spool speed {peak:.3} 1/s; largest difference with the limit {diff:e}"
    );
    assert!(peak < 0.5 * limit);
    assert_eq!(diff, 0.0);
}

/// Steady extending velocity with opening a and B-side ratio r on a piston
/// area A_a (double rod d_a): K_v a sqrt~(p_s - p_a) = A_a v,
/// r K_v a sqrt~(p_b) = A_b v, A_a p_a - A_b p_b = B v.
fn balance_velocity(a: f64, r: f64, d_a: f64) -> f64 {
    let (aa, ab) = areas(d_a);
    let k = k_v() * a;
    // p from the root: bisection on the regularised root.
    let drop_for = |q: f64| {
        let (mut lo, mut hi) = (0.0, 1e9);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if root(mid) < q {
                lo = mid
            } else {
                hi = mid
            }
        }
        0.5 * (lo + hi)
    };
    let residual = |v: f64| {
        let p_a = P_S - drop_for(aa * v / k);
        let p_b = drop_for(ab * v / (r * k));
        aa * p_a - ab * p_b - B * v
    };
    let (mut lo, mut hi) = (1e-9, 2.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn flow_ratio_and_double_rod_set_the_steady_velocity_of_the_orifice_balance() {
    for (r, d_a) in [(1.0, 0.0), (0.5, 0.0), (1.0, 0.010), (0.7, 0.006)] {
        let mut s = sim(&[
            ("flow_ratio_b", r),
            ("rod_diameter_a", d_a),
            ("position_start", 0.01),
        ]);
        let out = record(&mut s, 0.3, 1e-3, |_| vec![("valve_command", 0.2)]);
        let end = out.last().unwrap();
        let want = balance_velocity(0.2, r, d_a);
        println!(
            "flow_ratio_b {r}, rod_diameter_a {d_a}: v = {:.6e} m/s, orifice balance {want:.6e}",
            end.v
        );
        assert!(end.x < L, "off the stop");
        assert!((end.v - want).abs() < 5e-3 * want, "{} vs {want}", end.v);
        let area = s.get("piston_area");
        assert!((area - areas(d_a).0).abs() < 1e-15);
    }
}

// ---------------------------------------------------------------------------
// Bad input.

#[test]
fn bad_datasheet_parameters_are_refused_naming_them() {
    let cases: &[(&[(&str, f64)], &str)] = &[
        (&[("makeup_flow_gain", -1e-9)], "makeup_flow_gain"),
        (
            &[("makeup_cracking_pressure", -1.0)],
            "makeup_cracking_pressure",
        ),
        (&[("relief_flow_gain", -1e-10)], "relief_flow_gain"),
        (&[("spool_velocity_limit", -1.0)], "spool_velocity_limit"),
        (&[("flow_ratio_b", 0.0)], "flow_ratio_b"),
        (&[("flow_ratio_b", -0.5)], "flow_ratio_b"),
        (&[("rod_diameter_a", -0.001)], "rod_diameter_a"),
        (&[("rod_diameter_a", D_P)], "rod_diameter_a"),
        (&[("rod_diameter_a", 0.02)], "rod_diameter_a"),
    ];
    for (params, name) in cases {
        let err = Hyd::try_new(params)
            .err()
            .unwrap_or_else(|| panic!("{params:?} accepted"));
        println!("{params:?}: {err}");
        assert!(err.contains(name), "{params:?}: {err}");
    }
}

// ---------------------------------------------------------------------------
// LuGre friction.

/// A load held by friction alone: equal areas (rod_diameter_a =
/// rod_diameter) and chambers joined by a large piston leak, so the oil
/// neither pushes nor springs the piston; friction_model 2 = LuGre.
fn friction_only(model: i32, reals: &[(&str, f64)]) -> Hyd {
    use actuator_fmus::fmi2::instance::Value;
    use actuator_fmus::fmi2::{BaseType, Instance};
    type H = actuator_fmus::models::HydraulicActuator;
    let mut inst = Instance::<H>::in_process("test");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let base = [
        ("rod_diameter_a", D_R),
        ("piston_leakage", 1e-8),
        ("coulomb_friction", 50.0),
        ("breakaway_friction", 75.0),
    ];
    for (name, x) in base.iter().chain(reals) {
        inst.set(BaseType::Real, &[common::vr::<H>(name)], |_| {
            Value::Real(*x)
        })
        .unwrap();
    }
    inst.set(
        BaseType::Integer,
        &[common::vr::<H>("friction_model")],
        |_| Value::Integer(model),
    )
    .unwrap();
    inst.exit_initialization_mode().unwrap();
    Sim { inst, time: 0.0 }
}

#[test]
fn lugre_holds_a_load_below_breakaway_with_the_bristle_deflection_and_no_creep() {
    let (f, sigma_0) = (40.0, 1e7);
    let mut smooth = friction_only(1, &[]);
    let out = record(&mut smooth, 1.0, 1e-4, |_| vec![("external_force", f)]);
    let creep = out.last().unwrap().x - X0;
    let mut lugre = friction_only(2, &[]);
    let out = record(&mut lugre, 1.0, 1e-4, |_| vec![("external_force", f)]);
    let at = |t: f64| out.iter().find(|o| o.t >= t - 1e-9).unwrap().x - X0;
    let (half, end) = (at(0.5), at(1.0));
    let z = lugre.get("bristle_deflection");
    // At rest the bristles carry the whole force, z = F/sigma_0; the piston
    // moved z plus what slipped while the bristles were loaded,
    // int sigma_0 |v| z / g dt, which a quasi-static loading bounds:
    // dz/dx = 1 - sigma_0 z / g gives x = -(g/sigma_0) ln(1 - F/g).
    let bound = -(50.0 / sigma_0) * (1.0 - f / 50.0f64).ln();
    println!(
        "{f} N below 50 N Coulomb: smooth curve creeps {:.4} mm in 1 s; LuGre: bristles {z:.6e} m \
         (F/sigma_0 = {:.6e}), piston {end:.6e} m (quasi-static bound {bound:.6e}), drift over the \
         last 0.5 s {:.2e} m",
        creep * 1e3,
        f / sigma_0,
        end - half
    );
    assert!(creep > 2e-5, "the smooth curve creeps");
    assert!((z - f / sigma_0).abs() < 1e-6 * f / sigma_0, "{z}");
    assert!(end >= f / sigma_0 && end <= bound, "{end}");
    assert!((end - half).abs() < 1e-10);
}

#[test]
fn lugre_slides_with_the_steady_curve_above_breakaway() {
    // F_ext + F - B v = g(v) once sliding steadily, g(v) = F_C + (F_brk -
    // F_C) exp(-(v/v_St)^2), v_St = sqrt(2) v_brk, F the oil's (small) force.
    let (f_c, f_brk, v_brk, b) = (50.0, 75.0, 1e-3, 1e5);
    for f_ext in [130.0, 160.0, 300.0] {
        let mut s = friction_only(2, &[("load_damping", b)]);
        s.set("external_force", f_ext);
        s.run_until(0.3, 1e-4, |_| {});
        let (v, fr, f) = (s.get("velocity"), s.get("friction_force"), s.get("force"));
        let u = v / (2f64.sqrt() * v_brk);
        let g = f_c + (f_brk - f_c) * (-u * u).exp();
        println!(
            "F_ext {f_ext} N: v = {:.5} mm/s, friction_force {fr:.6} N, F_ext + F - B v = {:.6} N, g(v) = {g:.6} N",
            v * 1e3,
            f_ext + f - b * v
        );
        assert!(v > 0.0);
        assert!((fr - g).abs() < 1e-6 * g, "{fr} vs {g}");
        assert!((f_ext + f - b * v - g).abs() < 1e-4 * g);
    }
}

#[test]
fn lugre_without_coulomb_friction_and_unknown_friction_models_are_refused() {
    use actuator_fmus::fmi2::instance::Value;
    use actuator_fmus::fmi2::{BaseType, Instance};
    type H = actuator_fmus::models::HydraulicActuator;
    let mut inst = Instance::<H>::in_process("test");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let model = [common::vr::<H>("friction_model")];
    let err = inst
        .set(BaseType::Integer, &model, |_| Value::Integer(3))
        .unwrap_err()
        .message;
    println!("friction_model = 3: {err}");
    assert!(err.contains("friction_model"), "{err}");
    inst.set(BaseType::Integer, &model, |_| Value::Integer(2))
        .unwrap();
    let err = inst.exit_initialization_mode().unwrap_err().message;
    println!("lugre with coulomb_friction = 0: {err}");
    assert!(err.contains("coulomb_friction"), "{err}");
}

//! HydraulicActuator physics against independent calculations: closed
//! forms written out here from docs/model-reference.md and seed 000, not the model's code.

mod common;

use actuator_fmus::models::HydraulicActuator;
use common::hydraulic_defaults::*;
use common::Sim;
use std::f64::consts::PI;

type Hyd = Sim<HydraulicActuator>;

fn areas() -> (f64, f64) {
    (PI * D_P * D_P / 4.0, PI * (D_P * D_P - D_R * D_R) / 4.0)
}

/// K_th of H(12) times A_e of H(14), with A_p = A_a.
fn stiffness_from_h12_h14(x: f64) -> f64 {
    let (aa, ab) = areas();
    let alpha = ab / aa;
    let (va, vb) = (V0 + aa * x, V0 + ab * (L - x));
    let k_th = aa * BETA * (1.0 / va + alpha / vb);
    let a_e = aa * (vb + alpha * alpha * va) / (vb + alpha * va);
    k_th * a_e
}

#[test]
fn e1_stiffness_map_matches_h12_h14_with_minimum_near_mid_stroke() {
    let xs: Vec<f64> = (0..=80).map(|i| i as f64 * L / 80.0).collect();
    let mut k = Vec::new();
    for &x in &xs {
        let mut sim = Hyd::new(&[("position_start", x)]);
        let got = sim.get("hydraulic_stiffness");
        let want = stiffness_from_h12_h14(x);
        assert!(
            (got - want).abs() <= 1e-9 * want,
            "x = {x}: {got} vs {want}"
        );
        // The documented closed form beta A_a^2 (1/V_a + alpha^2/V_b), too.
        let (aa, ab) = areas();
        let alt = BETA * aa * aa * (1.0 / (V0 + aa * x) + (ab / aa).powi(2) / (V0 + ab * (L - x)));
        assert!((got - alt).abs() <= 1e-9 * alt);
        k.push(got);
    }
    let (i_min, k_min) = k
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!((0.85e7..=0.95e7).contains(&k_min), "minimum {k_min}");
    let x_min = xs[i_min];
    assert!((0.25 * L..=0.75 * L).contains(&x_min), "minimum at {x_min}");
    // Rising monotonically towards both ends.
    assert!(k[..=i_min].windows(2).all(|w| w[0] > w[1]));
    assert!(k[i_min..].windows(2).all(|w| w[0] < w[1]));
    assert!(
        k[0] > 2.0 * k_min && k[80] > 2.0 * k_min,
        "ends {} {}",
        k[0],
        k[80]
    );
}

#[test]
fn spool_step_matches_second_order_closed_form() {
    let (wv, dv, u) = (1600.0f64, 0.5f64, 0.5);
    let wd = wv * (1.0 - dv * dv).sqrt();
    let mut sim = Hyd::new(&[]);
    sim.set("valve_command", u);
    let mut worst: f64 = 0.0;
    sim.run_until(0.01, 1e-4, |s| {
        let t = s.time;
        let exact = u
            * (1.0
                - (-dv * wv * t).exp()
                    * ((wd * t).cos() + dv / (1.0 - dv * dv).sqrt() * (wd * t).sin()));
        worst = worst.max((s.get("spool_position") - exact).abs());
    });
    assert!(worst < 1e-5, "max deviation {worst}");
}

#[test]
fn closed_valve_external_force_gives_static_deflection() {
    // Sealed chambers act as a spring K_h; extra damping makes it settle fast.
    let x0 = 0.04;
    let force = 1000.0;
    let mut sim = Hyd::new(&[("position_start", x0), ("load_damping", 2e4)]);
    sim.set("external_force", force);
    sim.run_until(0.5, 1e-3, |_| {});
    let dx = sim.get("position") - x0;
    let expected = force / stiffness_from_h12_h14(x0);
    assert!(
        (dx - expected).abs() < 0.01 * expected,
        "deflection {dx} vs F/K_h = {expected}"
    );
    // The load cell then carries the external force.
    assert!((sim.get("force") + force).abs() < 0.01 * force);
}

#[test]
fn constant_valve_opening_gives_orifice_balance_velocity() {
    // Steady state: K_v u sqrt(p_s - p_a) = A_a v, K_v u sqrt(p_b) = A_b v,
    // A_a p_a - A_b p_b = B v  =>  c v^2 + B v - A_a p_s = 0.
    for u in [0.2, -0.2] {
        let (aa, ab) = areas();
        let kv = Q_N / DP_N.sqrt() * f64::abs(u);
        let b = 700.0;
        let c = (aa.powi(3) + ab.powi(3)) / (kv * kv);
        // Retracting: supply to B, so the roles of the areas swap.
        let v_expected = if u > 0.0 {
            (-b + (b * b + 4.0 * c * aa * P_S).sqrt()) / (2.0 * c)
        } else {
            -(-b + (b * b + 4.0 * c * ab * P_S).sqrt()) / (2.0 * c)
        };
        let x0 = if u > 0.0 { 0.01 } else { 0.07 };
        let mut sim = Hyd::new(&[("position_start", x0)]);
        sim.set("valve_command", u);
        sim.run_until(0.3, 1e-3, |_| {});
        let v1 = sim.get("velocity");
        sim.run_until(0.4, 1e-3, |_| {});
        let v2 = sim.get("velocity");
        assert!((v1 - v2).abs() < 1e-5 * v2.abs(), "not steady: {v1} {v2}");
        assert!(
            (v2 - v_expected).abs() < 1e-3 * v_expected.abs(),
            "u = {u}: v = {v2}, orifice balance {v_expected}"
        );
    }
}

#[test]
fn fully_open_valve_for_one_second_respects_stroke_and_pressure_floor() {
    for u in [1.0, -1.0] {
        let mut sim = Hyd::new(&[]);
        sim.set("valve_command", u);
        let (mut x_lo, mut x_hi, mut p_lo) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
        let mut all_finite = true;
        sim.run_until(1.0, 1e-4, |s| {
            let x = s.get("position");
            let (pa, pb) = (s.get("pressure_a"), s.get("pressure_b"));
            all_finite &=
                x.is_finite() && pa.is_finite() && pb.is_finite() && s.get("force").is_finite();
            x_lo = x_lo.min(x);
            x_hi = x_hi.max(x);
            p_lo = p_lo.min(pa.min(pb));
        });
        assert!(all_finite);
        assert!(
            x_lo >= -0.5e-3 && x_hi <= L + 0.5e-3,
            "u = {u}: x in [{x_lo}, {x_hi}]"
        );
        assert!(p_lo >= -1e5 - 1e-6, "u = {u}: pressure {p_lo}");
        // It did reach the stop it was driven to.
        let end = if u > 0.0 { x_hi } else { x_lo };
        assert!((end - if u > 0.0 { L } else { 0.0 }).abs() < 0.5e-3);
    }
}

#[test]
fn results_do_not_depend_on_communication_step() {
    // A valve opening and an external force, both constant from t = 0.
    let run = |h: f64| {
        let mut sim = Hyd::new(&[]);
        sim.set("valve_command", 0.05);
        sim.set("external_force", -300.0);
        sim.run_until(0.1, h, |_| {});
        [
            sim.get("force"),
            sim.get("position"),
            sim.get("pressure_a"),
            sim.get("pressure_b"),
        ]
    };
    let reference = run(1e-5);
    // Stated tolerance: 1e-5 relative (force, pressures) and 1e-8 m (position).
    let scale = [1000.0, 1e-3, 1e6, 1e6];
    for h in [1e-4, 1e-3, 1e-2] {
        let r = run(h);
        for i in 0..4 {
            let tol = if i == 1 {
                1e-8
            } else {
                1e-5 * reference[i].abs().max(scale[i])
            };
            assert!(
                (r[i] - reference[i]).abs() <= tol,
                "h = {h}: output {i}: {} vs {}",
                r[i],
                reference[i]
            );
        }
    }
}

#[test]
fn out_of_range_parameters_are_rejected_by_name() {
    let cases: &[(&str, f64)] = &[
        ("load_mass", 0.0),
        ("piston_diameter", 0.0),
        ("rod_diameter", 0.016),
        ("rod_diameter", 0.02),
        ("dead_volume_a", 0.0),
        ("dead_volume_b", 0.0),
        ("bulk_modulus", 0.0),
        ("position_start", 0.09),
        ("position_start", -0.01),
        ("stroke", 0.0),
    ];
    for (name, value) in cases {
        let err = Hyd::try_new(&[(name, *value)])
            .err()
            .unwrap_or_else(|| panic!("{name} = {value} accepted"));
        assert!(err.contains(name), "{name} = {value}: {err}");
    }
}

#[test]
fn stiffness_minimum_is_where_h12_h14_has_zero_slope() {
    // d/dx (1/V_a + alpha^2/V_b) = -A_a/V_a^2 + alpha^2 A_b/V_b^2 = 0 gives
    // V_b = alpha^(3/2) V_a: x* = (V0 + A_b L - alpha^1.5 V0) / (A_b + alpha^1.5 A_a).
    let (aa, ab) = areas();
    let a15 = (ab / aa).powf(1.5);
    let x_min = (V0 + ab * L - a15 * V0) / (ab + a15 * aa);
    let stiffness = |x: f64| Hyd::new(&[("position_start", x)]).get("hydraulic_stiffness");
    let k_min = stiffness(x_min);
    println!(
        "minimum hydraulic stiffness {:.4e} N/m at x = {:.2} mm (closed form {:.4e}); at 40 mm {:.4e} N/m",
        k_min,
        x_min * 1e3,
        stiffness_from_h12_h14(x_min),
        stiffness(0.04)
    );
    assert!((k_min - stiffness_from_h12_h14(x_min)).abs() < 1e-9 * k_min);
    for dx in [-1e-4, 1e-4, -2e-3, 2e-3] {
        assert!(stiffness(x_min + dx) > k_min);
    }
    // What docs/model-reference.md states: 0.890e7 N/m at 47.3 mm.
    assert!((k_min / 0.890e7 - 1.0).abs() < 5e-4 && (x_min * 1e3 - 47.3).abs() < 0.05);
}

#[test]
fn regularised_root_error_is_the_documented_one() {
    // dp / (dp^2 + dp0^2)^(1/4) against sqrt(dp): (1 + (dp0/dp)^2)^(-1/4) - 1, dp0 = 1 bar.
    use actuator_fmus::physics::valve::signed_sqrt;
    let stated = [(1e5, -0.16), (5e5, -0.01), (10e5, -0.0025), (50e5, -1e-4)];
    for (dp, doc) in stated {
        let err = signed_sqrt(dp) / dp.sqrt() - 1.0;
        let closed = (1.0 + (1e5 / dp).powi(2)).powf(-0.25) - 1.0;
        println!(
            "{:>3} bar: regularised root {:+.4} % off sqrt (documented {:+} %)",
            dp / 1e5,
            err * 100.0,
            doc * 100.0
        );
        assert!((err - closed).abs() < 1e-12);
        assert!((err / doc - 1.0).abs() < 0.05, "{dp}: {err} vs {doc}");
    }
    // Within 0.01 % from 50 bar on, not below.
    assert!((signed_sqrt(49e5) / 49e5f64.sqrt() - 1.0).abs() > 1e-4);
}

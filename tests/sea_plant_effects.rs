//! SeaPlant's added effects (docs/model-reference.md, SeaPlant: added
//! effects): off at their defaults the plant computes exactly the
//! trajectories recorded before the effects existed; on, the current limit
//! clamps, the motor friction breaks away at the breakaway torque, and the
//! spring damping decays as the closed form of a damped two-inertia mode.

mod common;

use actuator_fmus::models::SeaPlant;
use common::Sim;

type Sea = Sim<SeaPlant>;

const OUT: [&str; 5] = [
    "spring_torque",
    "joint_angle",
    "joint_velocity",
    "motor_angle",
    "motor_velocity",
];

/// The scenarios of tests/data/sea_defaults_before_effects.csv: name,
/// parameters, step size, steps, and the inputs (current, external torque)
/// held from step i.
type Scenario = (
    &'static str,
    &'static [(&'static str, f64)],
    f64,
    usize,
    fn(f64) -> (f64, f64),
);

fn scenarios() -> [Scenario; 3] {
    fn currents(t: f64) -> (f64, f64) {
        let i = if t < 0.2 {
            0.5
        } else if t < 0.5 {
            -0.3
        } else {
            0.1
        };
        (i, 2.0 * (12.0 * t).sin())
    }
    [
        ("fine", &[], 1e-4, 10_000, currents),
        ("coarse", &[], 1e-3, 1_000, currents),
        (
            "start",
            &[("motor_angle_start", 0.02), ("joint_angle_start", -0.01)],
            1e-4,
            5_000,
            |_| (0.0, -0.5),
        ),
    ]
}

/// Every 50th step's outputs: (scenario, step, outputs).
fn run(extra: &[(&str, f64)]) -> Vec<(String, usize, [f64; 5])> {
    let mut rows = Vec::new();
    for (name, params, h, steps, inputs) in scenarios() {
        let mut all = params.to_vec();
        all.extend_from_slice(extra);
        let mut s = Sea::new(&all);
        for i in 0..steps {
            let t = i as f64 * h;
            let (current, torque) = inputs(t);
            s.set("motor_current", current);
            s.set("external_torque", torque);
            s.inst.do_step(t, h).unwrap();
            if (i + 1) % 50 == 0 {
                rows.push((name.to_string(), i + 1, OUT.map(|o| s.get(o))));
            }
        }
    }
    rows
}

/// Writes the CSV from the model as it is (run once, before the effects
/// were added: `cargo test --release --test sea_plant_effects -- --ignored`).
#[test]
#[ignore]
fn record_the_default_trajectories() {
    let mut text = format!("scenario,step,{}\n", OUT.join(","));
    for (name, step, y) in run(&[]) {
        let cols: Vec<String> = y.iter().map(|v| format!("{v:e}")).collect();
        text += &format!("{name},{step},{}\n", cols.join(","));
    }
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/sea_defaults_before_effects.csv"
    );
    std::fs::write(path, text).unwrap();
}

fn recorded() -> Vec<(String, usize, [f64; 5])> {
    common::recorded_rows(include_str!("data/sea_defaults_before_effects.csv"))
}

#[test]
fn defaults_reproduce_the_trajectories_recorded_before_the_effects_existed() {
    let want = recorded();
    // The effects' parameters set to their defaults explicitly: the same.
    let defaults = [
        ("current_limit", 0.0),
        ("coulomb_friction", 0.0),
        ("breakaway_friction", 0.0),
        ("spring_damping", 0.0),
    ];
    for extra in [&[][..], &defaults[..]] {
        let got = run(extra);
        assert_eq!(got.len(), want.len());
        let mut worst = 0.0f64;
        for k in 0..5 {
            let range = want.iter().map(|r| r.2[k].abs()).fold(0.0, f64::max);
            for (g, w) in got.iter().zip(&want) {
                assert_eq!((&g.0, g.1), (&w.0, w.1));
                worst = worst.max((g.2[k] - w.2[k]).abs() / range);
            }
        }
        println!(
            "largest difference from the recorded trajectories: {worst:e} of each signal's range"
        );
        assert!(worst <= 1e-12, "defaults changed: {worst:e} of range");
    }
}

#[test]
fn the_current_limit_clamps_the_motor_current() {
    // 0.8 A and -0.8 A against a 0.3 A limit move the plant exactly as
    // +-0.3 A without one; 0.2 A is below the limit and passes.
    let trajectory = |limit: f64, current: f64| {
        let mut s = Sea::new(&[("current_limit", limit)]);
        s.set("motor_current", current);
        let mut out = Vec::new();
        s.run_until(0.3, 1e-4, |s| out.push(s.get("motor_angle")));
        out
    };
    assert_eq!(trajectory(0.3, 0.8), trajectory(0.0, 0.3));
    assert_eq!(trajectory(0.3, -0.8), trajectory(0.0, -0.3));
    assert_eq!(trajectory(0.3, 0.2), trajectory(0.0, 0.2));
    assert_ne!(trajectory(0.0, 0.8), trajectory(0.0, 0.3));
}

#[test]
fn friction_holds_the_motor_below_the_breakaway_torque_and_then_slides_at_the_coulomb_level() {
    let (t_c, t_brk, w_brk) = (1.0, 2.0, 0.01);
    let beta = 5.134;
    let friction = [
        ("coulomb_friction", t_c),
        ("breakaway_friction", t_brk),
        ("breakaway_velocity", w_brk),
    ];
    // A slow motor-torque ramp, 1 N.m/s, joint free: the motor creeps below
    // w_brk until the torque passes T_brk, then breaks away.
    let mut s = Sea::new(&friction);
    let h = 1e-4;
    let (mut at_90_percent, mut breakaway) = (f64::NAN, f64::NAN);
    while s.time < 3.0 && breakaway.is_nan() {
        let torque = 1.0 * s.time;
        s.set("motor_current", torque / beta);
        s.step(h);
        let w = s.get("motor_velocity");
        if at_90_percent.is_nan() && torque >= 0.9 * t_brk {
            at_90_percent = w;
        }
        if w > 10.0 * w_brk {
            breakaway = torque;
        }
    }
    println!(
        "motor velocity at 0.9 T_brk: {at_90_percent:.2e} rad/s (w_brk {w_brk}); breaks away (w > 10 w_brk) at {breakaway:.4} N.m (T_brk {t_brk})"
    );
    assert!(at_90_percent < w_brk, "{at_90_percent}");
    assert!(breakaway > t_brk && breakaway < 1.05 * t_brk, "{breakaway}");
    // Sliding at a constant 3 N.m: the steady velocity of
    // beta i = (b_m + b_j) w + T_C (the spring passes the joint's damping).
    let (b_m, b_j) = (1.383, 0.0959);
    let mut s = Sea::new(&friction);
    s.set("motor_current", 3.0 / beta);
    s.run_until(3.0, 1e-4, |_| {});
    let w = s.get("motor_velocity");
    let want = (3.0 - t_c) / (b_m + b_j);
    println!("sliding velocity {w:.9} rad/s, (beta i - T_C)/(b_m + b_j) = {want:.9}");
    assert!(((w - want) / want).abs() < 1e-6, "{w} vs {want}");
    // Refused: breakaway below Coulomb.
    let err = Sea::try_new(&[("coulomb_friction", 2.0), ("breakaway_friction", 1.0)])
        .err()
        .expect("refused");
    assert!(err.contains("breakaway_friction"), "{err}");
}

#[test]
fn spring_damping_decays_the_joint_mode_as_the_closed_form() {
    // The motor held by a huge inertia: the joint is a damped oscillator
    // I_j q'' + (b_j + b_k) q' + k q = 0 from q(0) = q_0, at rest.
    let (i_j, b_j, k, b_k, q0) = (0.014, 0.0959, 219.0, 0.5, -0.01);
    let mut s = Sea::new(&[
        ("motor_inertia", 1e12),
        ("spring_damping", b_k),
        ("joint_angle_start", q0),
    ]);
    let sigma = (b_j + b_k) / (2.0 * i_j);
    let wn = (k / i_j).sqrt();
    let wd = (wn * wn - sigma * sigma).sqrt();
    let mut worst = 0.0f64;
    let mut spring = 0.0f64;
    s.run_until(0.2, 1e-4, |s| {
        let t = s.time;
        let want = q0 * (-sigma * t).exp() * ((wd * t).cos() + sigma / wd * (wd * t).sin());
        worst = worst.max((s.get("joint_angle") - want).abs() / q0.abs());
        let deflection = s.get("motor_angle") - s.get("joint_angle");
        spring = spring.max((s.get("spring_torque") - k * deflection).abs());
    });
    println!(
        "damped joint mode: sigma {sigma:.3} 1/s, w_d {wd:.3} rad/s; max error {worst:.1e} of q_0; spring_torque - k (q_m - q_j) <= {spring:.1e}"
    );
    assert!(worst < 1e-9, "{worst}");
    assert!(spring < 1e-12);
}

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

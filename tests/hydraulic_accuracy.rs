//! Accuracy of the HydraulicActuator integrator at its default tolerance,
//! against the same equations integrated at a 1e-11 relative tolerance.
//! The figures stated in the FMU documentation come from this test.

mod common;

use actuator_fmus::models::HydraulicActuator;
use common::Sim;

/// A demanding open-loop scenario: valve steps both ways, an external force.
fn trajectory(tolerance: Option<f64>, h: f64) -> Vec<[f64; 3]> {
    let mut sim = Sim::<HydraulicActuator>::with_tolerance(&[], tolerance).unwrap();
    sim.set("external_force", 200.0);
    let mut out = Vec::new();
    let n = (0.2 / h).round() as usize;
    for i in 0..n {
        let t = i as f64 * h;
        let u = if t < 0.05 {
            0.3
        } else if t < 0.1 {
            -0.3
        } else {
            0.05
        };
        sim.set("valve_command", u);
        sim.step(h);
        out.push([sim.get("force"), sim.get("position"), sim.get("pressure_a")]);
    }
    out
}

#[test]
fn default_tolerance_error_against_tight_reference() {
    for h in [1e-4, 1e-3] {
        let reference = trajectory(Some(1e-11), h);
        let default = trajectory(None, h);
        let mut worst = [0.0f64; 3];
        for (a, b) in default.iter().zip(&reference) {
            for i in 0..3 {
                worst[i] = worst[i].max((a[i] - b[i]).abs());
            }
        }
        let f_range = reference.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        println!(
            "h = {h}: max |error| force {:.3e} N (of {:.0} N), position {:.3e} m, p_a {:.3e} Pa",
            worst[0], f_range, worst[1], worst[2]
        );
        // Documented bounds: force within 0.01 % of its range, position 1e-8 m, pressure 1 kPa.
        assert!(worst[0] < 1e-4 * f_range, "force error {}", worst[0]);
        assert!(worst[1] < 1e-8, "position error {}", worst[1]);
        assert!(worst[2] < 1e3, "pressure error {}", worst[2]);
    }
}

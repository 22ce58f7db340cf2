//! HydraulicPowerUnit's closed-form pieces (physics::power_unit::step)
//! against the pressure equation of docs/model-reference.md integrated here
//! by classical Runge–Kutta at 1 us (100 substeps of a 0.1 ms step), with
//! the gas law's capacitance written out: the benchmark's square-wave
//! demand, with and without the accumulator, through the relief valve's
//! opening and closing and, without an accumulator, the -1 bar floor.
//! With the relief valve open a piece holds the capacitance at its middle
//! value and the pieces of a move Dp err by about rtol Dp together (the
//! module's bound), so the FMU must agree within rtol P; with no
//! accumulator the pieces are exact.

mod common;

use actuator_fmus::models::HydraulicPowerUnit;
use common::Sim;

const P_ATM: f64 = 101_325.0;
const LPM: f64 = 1.0 / 60_000.0;
const P_V: f64 = -1e5;

struct Line {
    q_pump: f64,
    p_r: f64,
    k_r: f64,
    v_line: f64,
    v_0: f64,
    p_pre: f64,
    n: f64,
    beta: f64,
}

const DEFAULTS: Line = Line {
    q_pump: 1.6667e-4,
    p_r: 16e6,
    k_r: 1e-9,
    v_line: 1e-4,
    v_0: 5e-4,
    p_pre: 10e6,
    n: 1.4,
    beta: 1.3e9,
};

impl Line {
    /// xi' = (Q_pump - K_r max(0, xi - p_r) - Q_d) / C(xi); below the
    /// floor xi carries the cavity with the line's capacitance alone.
    fn rate(&self, xi: f64, q_d: f64) -> f64 {
        let mut c = self.v_line / self.beta;
        let (big_p, p_0) = (xi + P_ATM, self.p_pre + P_ATM);
        if self.v_0 > 0.0 && xi > self.p_pre {
            c += self.v_0 * (p_0 / big_p).powf(1.0 / self.n) / (self.n * big_p);
        }
        (self.q_pump - self.k_r * (xi - self.p_r).max(0.0) - q_d) / c
    }

    /// One step of h, split where xi crosses p_r (the relief flow's kink)
    /// so that no Runge–Kutta step straddles it.
    fn step(&self, xi: f64, q_d: f64, h: f64) -> f64 {
        let y = self.rk4(xi, q_d, h);
        if (xi - self.p_r) * (y - self.p_r) >= 0.0 {
            return y;
        }
        // The crossing located by the secant, twice.
        let mut t = h * (self.p_r - xi) / (y - xi);
        for _ in 0..2 {
            let z = self.rk4(xi, q_d, t);
            t -= (z - self.p_r) / self.rate(z, q_d);
        }
        let t = t.clamp(0.0, h);
        self.rk4(self.rk4(xi, q_d, t), q_d, h - t)
    }

    fn rk4(&self, xi: f64, q_d: f64, h: f64) -> f64 {
        let k1 = self.rate(xi, q_d);
        let k2 = self.rate(xi + 0.5 * h * k1, q_d);
        let k3 = self.rate(xi + 0.5 * h * k2, q_d);
        let k4 = self.rate(xi + h * k3, q_d);
        xi + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    }
}

fn square(t: f64, amplitude: f64) -> f64 {
    if (t * 5.0) as i64 % 2 == 0 {
        amplitude
    } else {
        -amplitude
    }
}

/// Largest |p_FMU - p_RK4| over 1 s of the +-12 l/min square wave, and the
/// pressure range.
fn compare(line: &Line, params: &[(&str, f64)]) -> (f64, f64) {
    let mut sim = Sim::<HydraulicPowerUnit>::new(params);
    let h = 1e-4;
    let mut xi = line.p_r + line.q_pump / line.k_r;
    let (mut worst, mut lo, mut hi) = (0.0f64, f64::MAX, f64::MIN);
    for k in 0..10_000 {
        let q_d = square(k as f64 * h, 12.0 * LPM);
        sim.set("supply_flow", q_d);
        sim.step(h);
        for _ in 0..100 {
            xi = line.step(xi, q_d, h / 100.0);
        }
        let p = sim.get("supply_pressure");
        worst = worst.max((p - xi.max(P_V)).abs());
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (worst, hi - lo)
}

#[test]
fn closed_form_pieces_agree_with_runge_kutta_through_the_relief_valve() {
    let rtol = 1e-7;
    let (worst, range) = compare(&DEFAULTS, &[]);
    println!(
        "accumulator, +-12 l/min: largest difference {worst:.3e} Pa = {:.1e} of the range \
         {:.2} bar, {:.2} rtol P",
        worst / range,
        range * 1e-5,
        worst / (rtol * 16.4e6)
    );
    assert!(range > 5e5, "the relief valve opens and closes");
    assert!(worst < rtol * 16.4e6, "{worst} Pa");
}

#[test]
fn with_no_accumulator_the_pieces_are_exact_through_the_floor() {
    let line = Line {
        v_0: 0.0,
        ..DEFAULTS
    };
    let (worst, range) = compare(&line, &[("accumulator_volume", 0.0)]);
    println!(
        "no accumulator, +-12 l/min: largest difference {worst:.3e} Pa = {:.1e} of the range {:.2} bar",
        worst / range,
        range * 1e-5
    );
    assert!(
        range > 160e5,
        "the line falls to the floor and the relief valve opens"
    );
    assert!(worst < 1e-9 * range, "{worst} Pa");
}

#[test]
fn the_oil_stays_on_the_gas_law_over_a_long_run() {
    // 20 s of the square wave (200 000 steps): the accumulator's oil from
    // the series between evaluations of the power function against the
    // gas law V_0 (1 - (P_0/P)^(1/n)) at every step.
    let line = DEFAULTS;
    let mut sim = Sim::<HydraulicPowerUnit>::new(&[]);
    let h = 1e-4;
    let mut worst = 0.0f64;
    for k in 0..200_000 {
        sim.set("supply_flow", square(k as f64 * h, 12.0 * LPM));
        sim.step(h);
        let p = sim.get("supply_pressure");
        let gas_law = line.v_0 * (1.0 - ((line.p_pre + P_ATM) / (p + P_ATM)).powf(1.0 / line.n));
        worst = worst.max((sim.get("accumulator_oil_volume") - gas_law).abs());
    }
    println!(
        "20 s: accumulator oil off the gas law by at most {worst:.2e} m3 ({:.1e} of V_0)",
        worst / line.v_0
    );
    assert!(worst < 1e-13 * line.v_0, "{worst}");
}

//! HydraulicPowerUnit against calculations written out here from the
//! equations of docs/model-reference.md (not the model's code): the
//! pressure rate from the line and gas capacitances, the steady pressure,
//! the oil balance through the precharge, and the energy balance with the
//! stored energy of the oil and the gas in closed form and by quadrature.

mod common;

use actuator_fmus::models::HydraulicPowerUnit;
use actuator_fmus::physics::power_unit;
use common::Sim;

type Hpu = Sim<HydraulicPowerUnit>;

const P_ATM: f64 = 101_325.0;
const LPM: f64 = 1.0 / 60_000.0;
const H: f64 = 1e-4;

/// A power unit's parameters, restated from docs/model-reference.md.
#[derive(Clone, Copy)]
struct Unit {
    q_pump: f64,
    p_relief: f64,
    k_relief: f64,
    v_line: f64,
    v_0: f64,
    /// Precharge, gauge.
    p_pre: f64,
    n: f64,
    beta: f64,
}

const DEFAULTS: Unit = Unit {
    q_pump: 1.6667e-4,
    p_relief: 16e6,
    k_relief: 1e-9,
    v_line: 1e-4,
    v_0: 5e-4,
    p_pre: 10e6,
    n: 1.4,
    beta: 1.3e9,
};

impl Unit {
    fn parameters(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("pump_flow", self.q_pump),
            ("relief_pressure", self.p_relief),
            ("relief_flow_gain", self.k_relief),
            ("line_volume", self.v_line),
            ("accumulator_volume", self.v_0),
            ("precharge_pressure", self.p_pre),
            ("polytropic_exponent", self.n),
            ("bulk_modulus", self.beta),
        ]
    }

    fn physics(&self) -> power_unit::Parameters {
        power_unit::Parameters {
            pump_flow: self.q_pump,
            relief_pressure: self.p_relief,
            relief_flow_gain: self.k_relief,
            line_volume: self.v_line,
            accumulator_volume: self.v_0,
            precharge_pressure: self.p_pre,
            polytropic_exponent: self.n,
            bulk_modulus: self.beta,
        }
    }

    /// Oil in the accumulator: the gas P V_gas^n = P_0 V_0^n, V_gas <= V_0.
    fn v_oil(&self, p: f64) -> f64 {
        let (big_p, p_0) = (p + P_ATM, self.p_pre + P_ATM);
        if big_p <= p_0 {
            return 0.0;
        }
        self.v_0 - self.v_0 * (p_0 / big_p).powf(1.0 / self.n)
    }

    /// dV_oil/dp by a central difference of the gas law (away from the precharge).
    fn c_acc(&self, p: f64) -> f64 {
        let d = 10.0;
        (self.v_oil(p + d) - self.v_oil(p - d)) / (2.0 * d)
    }

    fn capacitance(&self, p: f64) -> f64 {
        self.v_line / self.beta + self.c_acc(p)
    }

    /// Oil stored beyond the volume at 0 gauge: line compression plus accumulator.
    fn v_stored(&self, p: f64) -> f64 {
        self.v_line * p / self.beta + self.v_oil(p)
    }

    /// Gas energy from 0 gauge in closed form: polytropic compression work
    /// from (P_0, V_0) to (P, V_gas) minus the atmosphere's share p_atm V_oil.
    fn gas_energy(&self, p: f64) -> f64 {
        let (big_p, p_0) = (p + P_ATM, self.p_pre + P_ATM);
        if big_p <= p_0 {
            return 0.0;
        }
        let v_gas = self.v_0 - self.v_oil(p);
        let work = if self.n == 1.0 {
            p_0 * self.v_0 * (self.v_0 / v_gas).ln()
        } else {
            (big_p * v_gas - p_0 * self.v_0) / (self.n - 1.0)
        };
        work - P_ATM * self.v_oil(p)
    }

    /// Stored energy int_0^p q dV_stored(q) by Simpson quadrature of
    /// q dV_stored/dq, split at the precharge where dV_oil/dq jumps.
    fn stored_energy_quadrature(&self, p: f64) -> f64 {
        let line = |q: f64| q * self.v_line / self.beta;
        // Exact derivative of v_oil above the precharge, for the quadrature.
        let gas = |q: f64| {
            let (big_q, p_0) = (q + P_ATM, self.p_pre + P_ATM);
            q * self.v_0 / (self.n * big_q) * (p_0 / big_q).powf(1.0 / self.n)
        };
        let simpson = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| {
            let n = 2000;
            let h = (b - a) / n as f64;
            let mut s = f(a) + f(b);
            for i in 1..n {
                s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            s * h / 3.0
        };
        let mut e = simpson(&line, 0.0, p);
        if self.v_0 > 0.0 && p > self.p_pre {
            e += simpson(&gas, self.p_pre, p);
        }
        e
    }

    fn stored_energy(&self, p: f64) -> f64 {
        self.v_line * p * p / (2.0 * self.beta) + self.gas_energy(p)
    }
}

/// Samples of a run at every communication point.
struct Run {
    t: Vec<f64>,
    p: Vec<f64>,
    relief: Vec<f64>,
    oil: Vec<f64>,
    pump_power: Vec<f64>,
    /// Demand held over [t_k, t_k+1).
    demand: Vec<f64>,
}

fn run(unit: &Unit, t_end: f64, h: f64, demand: impl Fn(f64) -> f64) -> Run {
    let mut sim = Hpu::new(&unit.parameters());
    let mut r = Run {
        t: vec![],
        p: vec![],
        relief: vec![],
        oil: vec![],
        pump_power: vec![],
        demand: vec![],
    };
    let n = (t_end / h).round() as usize;
    for k in 0..=n {
        let t = k as f64 * h;
        r.t.push(t);
        r.p.push(sim.get("supply_pressure"));
        r.relief.push(sim.get("relief_flow"));
        r.oil.push(sim.get("accumulator_oil_volume"));
        r.pump_power.push(sim.get("pump_power"));
        if k < n {
            let q = demand(t);
            r.demand.push(q);
            sim.set("supply_flow", q);
            sim.step(h);
        }
    }
    r
}

/// Index of the first sample with pressure below `p`.
fn first_below(r: &Run, p: f64) -> usize {
    r.p.iter()
        .position(|&x| x < p)
        .unwrap_or_else(|| panic!("the pressure never fell below {p}"))
}

#[test]
fn a_steady_pressure_with_no_demand_is_relief_plus_pump_over_gain() {
    for unit in [
        DEFAULTS,
        Unit {
            q_pump: 40.0 * LPM,
            p_relief: 21e6,
            k_relief: 5e-10,
            ..DEFAULTS
        },
        Unit {
            v_0: 0.0,
            ..DEFAULTS
        },
    ] {
        let steady = unit.p_relief + unit.q_pump / unit.k_relief;
        let mut sim = Hpu::new(&unit.parameters());
        assert_eq!(sim.get("supply_pressure_start"), steady);
        assert_eq!(sim.get("supply_pressure"), steady);
        sim.run_until(0.5, H, |_| {});
        let held = sim.get("supply_pressure");
        assert!((held - steady).abs() <= 1e-9 * steady, "{held} vs {steady}");
        assert!((sim.get("relief_flow") - unit.q_pump).abs() <= 1e-9 * unit.q_pump);
        let oil = sim.get("accumulator_oil_volume");
        assert!((oil - unit.v_oil(steady)).abs() <= 1e-12 * unit.v_0);
        let energy = sim.get("stored_energy");
        assert!((energy - unit.stored_energy_quadrature(steady)).abs() <= 1e-9 * energy);
        println!(
            "V_0 = {} l: at the steady pressure {:.4} l of oil in the accumulator, {:.1} J stored, \
             relief time constant C/K_r = {:.3} ms",
            unit.v_0 * 1e3,
            oil * 1e3,
            energy,
            unit.capacitance(steady) / unit.k_relief * 1e3
        );
        // A 0.1 s demand of 30 l/min, then none: back to the same pressure.
        sim.set("supply_flow", 30.0 * LPM);
        sim.run_until(0.6, H, |_| {});
        let low = sim.get("supply_pressure");
        sim.set("supply_flow", 0.0);
        sim.run_until(2.5, H, |_| {});
        let back = sim.get("supply_pressure");
        println!(
            "steady {:.6} bar (p_r + Q/K_r {:.6} bar); after 0.1 s at 30 l/min {:.3} bar, 1.9 s later {:.6} bar",
            held * 1e-5,
            steady * 1e-5,
            low * 1e-5,
            back * 1e-5
        );
        assert!(low < steady - 1e5);
        assert!((back - steady).abs() <= 1e-6 * steady, "{back} vs {steady}");
    }
}

#[test]
fn b_above_the_precharge_the_gas_and_the_line_set_the_pressure_rate() {
    // 20 l/min against 10 l/min from the pump: once the relief valve has
    // closed, p_s' = (Q_pump - Q_demand) / (V_line/beta + C_acc(p_s)).
    let q_d = 20.0 * LPM;
    for unit in [
        DEFAULTS,
        Unit { n: 1.0, ..DEFAULTS },
        Unit {
            v_0: 2e-3,
            p_pre: 5e6,
            ..DEFAULTS
        },
    ] {
        let r = run(&unit, 3.0, H, |_| q_d);
        for p in [15.5e6, 13e6, 11e6] {
            if p <= unit.p_pre + 0.2e6 {
                continue;
            }
            let k = first_below(&r, p);
            let rate = (r.p[k + 1] - r.p[k - 1]) / (2.0 * H);
            let expected = (unit.q_pump - q_d) / unit.capacitance(r.p[k]);
            let err = (rate - expected).abs() / expected.abs();
            println!(
                "V_0 = {} l, n = {}: at {:.2} bar p' = {:.6e} Pa/s, formula {:.6e}, rel. error {err:.1e}",
                unit.v_0 * 1e3,
                unit.n,
                r.p[k] * 1e-5,
                rate,
                expected
            );
            assert!(err < 0.01, "{rate} vs {expected}");
            assert_eq!(r.relief[k], 0.0);
            assert!((r.oil[k] - unit.v_oil(r.p[k])).abs() < 1e-12 * unit.v_0);
        }
    }
}

#[test]
fn c_below_the_precharge_only_the_line_capacitance_acts() {
    // The accumulator empties; below the precharge p_s' = (Q_pump - Q_d) beta / V_line.
    let q_d = 20.0 * LPM;
    let unit = DEFAULTS;
    let h = 1e-5;
    let r = run(&unit, 0.9, h, |_| q_d);
    let expected = (unit.q_pump - q_d) * unit.beta / unit.v_line;
    for p in [8e6, 5e6, 2e6] {
        let k = first_below(&r, p);
        let rate = (r.p[k + 1] - r.p[k - 1]) / (2.0 * h);
        let err = (rate - expected).abs() / expected.abs();
        println!(
            "below the precharge, at {:.2} bar: p' = {:.6e} Pa/s, (Q_pump - Q_d) beta / V_line = {:.6e}, rel. error {err:.1e}",
            r.p[k] * 1e-5,
            rate,
            expected
        );
        assert!(err < 0.01);
        assert_eq!(r.oil[k], 0.0);
    }
    // The line cavitates at -1 bar and stays there while the demand is not met.
    let last = *r.p.last().unwrap();
    assert_eq!(last, -1e5);
    // With no accumulator the line alone acts at every pressure.
    let none = Unit {
        v_0: 0.0,
        ..DEFAULTS
    };
    let r = run(&none, 0.01, h, |_| q_d);
    let k = first_below(&r, 15e6);
    let rate = (r.p[k + 1] - r.p[k - 1]) / (2.0 * h);
    let err = (rate - expected).abs() / expected.abs();
    println!(
        "no accumulator, at {:.2} bar: rel. error {err:.1e}",
        r.p[k] * 1e-5
    );
    assert!(err < 0.01);
}

#[test]
fn d_oil_is_conserved_through_the_precharge() {
    // With the relief valve closed the stored oil changes by exactly
    // (Q_pump - Q_d) dt, across the jump of the capacitance too.
    let q_d = 20.0 * LPM;
    let unit = DEFAULTS;
    let r = run(&unit, 0.9, H, |_| q_d);
    let k1 = first_below(&r, 15e6);
    let k2 = first_below(&r, 3e6);
    assert!(r.p[k2] > unit.p_pre - 8e6 && r.p[k2] > 0.0);
    let delivered = (unit.q_pump - q_d) * (r.t[k2] - r.t[k1]);
    let stored = unit.v_stored(r.p[k2]) - unit.v_stored(r.p[k1]);
    let err = (stored - delivered).abs() / delivered.abs();
    println!(
        "oil from {:.2} to {:.2} bar in {:.4} s: stored {:.9e} m3, (Q_pump - Q_d) dt {:.9e} m3, rel. error {err:.1e}",
        r.p[k1] * 1e-5,
        r.p[k2] * 1e-5,
        r.t[k2] - r.t[k1],
        stored,
        delivered
    );
    assert!(err < 1e-5, "{err}");
}

#[test]
fn e_pump_work_is_relief_losses_plus_delivered_energy_plus_stored_energy() {
    // 4 l/min for 0.3 s (the relief valve passes the rest of the pump
    // flow), then 0..30 l/min (mean 15) for 0.9 s: the relief valve closes
    // and the accumulator discharges.
    let unit = DEFAULTS;
    let demand = |t: f64| {
        if t < 0.3 {
            4.0 * LPM
        } else {
            15.0 * LPM * (1.0 + (2.0 * std::f64::consts::PI * (t - 0.3) / 0.4).sin())
        }
    };
    let r = run(&unit, 1.2, H, demand);
    let (mut pump, mut relief, mut delivered) = (0.0, 0.0, 0.0);
    for k in 0..r.demand.len() {
        let trapezoid = |a: f64, b: f64| 0.5 * H * (a + b);
        pump += trapezoid(r.pump_power[k], r.pump_power[k + 1]);
        relief += trapezoid(r.p[k] * r.relief[k], r.p[k + 1] * r.relief[k + 1]);
        delivered += r.demand[k] * trapezoid(r.p[k], r.p[k + 1]);
    }
    let (p0, p1) = (r.p[0], *r.p.last().unwrap());
    let stored = unit.stored_energy_quadrature(p1) - unit.stored_energy_quadrature(p0);
    let residual = pump - relief - delivered - stored;
    println!(
        "{:.1} -> {:.1} bar: pump {pump:.3} J = relief {relief:.3} J + delivered {delivered:.3} J \
         + stored {stored:.3} J; residual {residual:.3e} J ({:.1e} of the pump work)",
        p0 * 1e-5,
        p1 * 1e-5,
        residual / pump
    );
    assert!(relief > 0.05 * pump && stored < -0.1 * pump);
    assert!(residual.abs() < 0.01 * pump);
}

#[test]
fn f_stored_energy_and_oil_volume_match_the_gas_law() {
    // The model's closed forms against the polytropic work written out
    // above and against quadrature, n from 1 to 1.7.
    for n in [1.0, 1.0 + 1e-9, 1.2, 1.4, 1.7] {
        let unit = Unit { n, ..DEFAULTS };
        let model = unit.physics();
        let mut worst = 0.0f64;
        for p in [
            -1e5,
            0.0,
            5e6,
            10e6,
            10e6 + 1.0,
            10.5e6,
            13e6,
            16e6,
            16.17e6,
            25e6,
        ] {
            let closed = unit.stored_energy(p);
            let quadrature = unit.stored_energy_quadrature(p);
            let got = model.stored_energy(&[p, model.accumulator_oil(p)]);
            let scale = quadrature.abs().max(1e-3);
            // (P V_gas - P_0 V_0)/(n - 1) cancels for n within 1e-9 of 1.
            if n == 1.0 || n > 1.0 + 1e-3 {
                assert!(
                    (closed - quadrature).abs() < 1e-9 * scale.max(1.0),
                    "n = {n}, p = {p}: {closed} vs {quadrature}"
                );
            }
            worst = worst.max((got - quadrature).abs() / scale);
            let oil = model.accumulator_oil(p);
            assert!(
                (oil - unit.v_oil(p)).abs() <= 1e-12 * unit.v_0,
                "n = {n}, p = {p}"
            );
        }
        println!("n = {n}: stored_energy against quadrature, largest rel. error {worst:.1e}");
        assert!(worst < 1e-9);
    }
}

#[test]
fn g_at_the_floor_a_cavity_meets_the_demand_and_is_refilled_before_the_pressure_rises() {
    // 40 l/min for 0.4 s against a 10 l/min pump empties the accumulator
    // and draws the line to -1 bar; the demand is then met from a cavity
    // V_cav' = Q_d + Q_r - Q_pump. Stored oil less the cavity changes by
    // the integrated net flow, and once the demand stops the pressure
    // rises again only after V_cav / Q_pump.
    let unit = DEFAULTS;
    let (q_d, t_off, h): (f64, f64, f64) = (40.0 * LPM, 0.4, 1e-5);
    let mut sim = Hpu::new(&unit.parameters());
    let held = |sim: &mut Hpu| {
        (
            sim.get("supply_pressure"),
            sim.get("cavity_volume"),
            sim.get("relief_flow"),
        )
    };
    // The balance starts once the relief valve has closed (its kink inside
    // a step is a quadrature error of the test, not of the model).
    let mut start: Option<(f64, f64)> = None;
    let mut net = 0.0;
    let (mut cavity_peak, mut t_rise, mut worst) = (0.0f64, f64::NAN, 0.0f64);
    let n = (1.0 / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        let demand = if t < t_off - 1e-9 { q_d } else { 0.0 };
        sim.set("supply_flow", demand);
        sim.step(h);
        let (p, cavity, relief) = held(&mut sim);
        match start {
            None if relief == 0.0 => start = Some((p, cavity)),
            None => continue,
            Some((p0, c0)) => {
                assert_eq!(relief, 0.0);
                net += h * (unit.q_pump - demand);
                let stored = unit.v_stored(p) - cavity - (unit.v_stored(p0) - c0);
                // Down through the precharge, the floor and back up to it
                // (the upward crossing of the precharge is d's subject).
                if t < t_off || p < unit.p_pre {
                    worst = worst.max((stored - net).abs());
                }
            }
        }
        cavity_peak = cavity_peak.max(cavity);
        if t >= t_off && t_rise.is_nan() && p > -1e5 {
            t_rise = t + h - t_off;
        }
    }
    let refill = cavity_peak / unit.q_pump;
    println!(
        "40 l/min for {t_off} s: cavity {:.3} cm3; stored oil less cavity against the net flow: \
         {worst:.2e} m3 ({:.1e} of the line); pressure rises {t_rise:.5} s after the demand stops, \
         V_cav / Q_pump = {refill:.5} s",
        cavity_peak * 1e6,
        worst / unit.v_line
    );
    assert!(cavity_peak > 1e-5, "the line cavitates");
    assert!(worst < 1e-6 * unit.v_line, "{worst}");
    assert!((t_rise - refill).abs() <= 2.0 * h, "{t_rise} vs {refill}");
}

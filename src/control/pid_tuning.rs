//! PID auto-tuning rule of seed 000 (Boaventura et al., Sec. IV-A: "the
//! gains were chosen to obtain the fastest non-oscillatory closed-loop
//! response possible (phase margin of at least 60 deg)"), on the loop the
//! controller really closes when it runs at the communication step h.
//!
//! **Loop.** L(z) = C(z) z^-1 G(z): G(z) the exact zero-order-hold
//! discretisation of the continuous plant (H(5) or H(7) with the valve or
//! motor dynamics, compensated or not), z^-1 the one-step delay of a
//! controller that samples at the start of a step and holds its output over
//! the next, and C(z) the discrete PID of [`crate::control::pid`] (backward
//! Euler derivative, integrator exact for the held error). A compensated
//! plant is either the paper's algebraic form (A_e -> 0, K_te out of Psi)
//! given as a `Tf` to [`tune`], or the compensation as the controller runs
//! it, sampled and one step late through the valve or motor
//! ([`SampledPlant::with_delayed_feedback`]) given to [`tune_sampled`].
//!
//! **Parametrisation.** A design (w_c, a_i, b_d) gives
//! K_i = K_p w_c / a_i, K_d = K_p b_d / w_c, T_f = K_d / (N_f K_p),
//! N_f = [`DERIVATIVE_FILTER_RATIO`] = 10, with K_p chosen so that
//! |L(e^{j w_c h})| = 1: w_c is a gain crossover by construction, the PI
//! zero w_i = w_c / a_i lies below it (a_i > 1) or above it (a_i < 1, an
//! integral-dominant loop), b_d sets the derivative lead.
//!
//! **Criterion.** Minimise the 2 % settling time t_s of the sampled
//! closed-loop response to a unit reference step from rest (samples at the
//! communication points, i.e. what a co-simulation records; the instant is
//! interpolated between samples), subject to
//!
//! 1. all closed-loop poles strictly inside the unit circle;
//! 2. phase margin >= 60 deg at every gain crossover of L(e^{j w h}),
//!    0 < w < pi/h, the margin being the angle between L and -1,
//!    180 - |arg L| (a crossover with phase lead is as far from -1 as its
//!    lead allows);
//! 3. |L| <= 1/2 at every phase crossover (gain margin >= 6 dB, and no
//!    conditional stability);
//! 4. overshoot <= 5 % ("non-oscillatory", "little overshoot");
//! 5. integral action kept: 1e-3 <= a_i <= 25 (the PI zero at most 25
//!    times below the crossover, so that the integrator removes the
//!    steady-state errors of model error, leakage or a load spring in a
//!    few crossover periods rather than being tuned away), 0 <= b_d <= 3,
//!    w_c in [0.01, 0.5/h] rad/s;
//! 6. the settling time is proven: the residue bound of
//!    [`crate::analysis::sampled`] keeps the response in the band after the
//!    simulated horizon (at most 30 s).
//!
//! **Search.** A grid of 24 w_c (log) x 10 a_i (log) x 7 b_d (0 and six
//! log-spaced values 0.01..1.5), fastest crossovers first. A design is
//! dropped as soon as it fails: the phase margin at w_c (one evaluation of
//! L), then a pre-screen of the margins on the grid (the plant's response
//! there is computed once), then the exact margins (crossovers refined by
//! bisection, [`crate::analysis::freq::margins`]), then the step response,
//! which is given up once any sample after the best t_s so far is outside
//! the band (tested first at 256 exact instants, y_K = y_inf - c A^K x_inf,
//! without simulating). The best grid point is refined by a compass search
//! on (ln w_c, ln a_i, ln b_d), halving the steps six times, at most 300
//! further designs. Ties keep the first found.
//!
//! **Cost.** About 1700 designs, of which a few hundred reach the margins
//! and a few dozen the step response: 30-110 ms per loop for the seed 000
//! plants at h = 0.1 ms and 1 ms (release build, one core;
//! `actuator-fmus tune` prints it).

use std::fmt;

use crate::analysis::freq::{self, wrap_pi, Margins};
use crate::analysis::sampled::{self, DelayedLoop, SampledPlant, StepAbort, StepOptions};
use crate::analysis::tf::{Tf, TfError};
use crate::control::pid::PidGains;
use nalgebra::Complex;

/// Rounds of the compass search (each halves the steps) and its budget of
/// loop evaluations.
const REFINE_ROUNDS: usize = 6;
const REFINE_BUDGET: usize = 300;

/// Smallest non-zero b_d = w_c T_d of the grid (below it: no derivative).
const DERIVATIVE_RATIO_FLOOR: f64 = 0.01;

/// N_f = T_d / T_f of the derivative filter.
pub const DERIVATIVE_FILTER_RATIO: f64 = 10.0;

/// The limits of the tuning rule (module doc, "Criterion").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Criterion {
    pub min_phase_margin_deg: f64,
    /// Smallest admissible 1/|L| at a phase crossover.
    pub min_gain_margin: f64,
    pub max_overshoot: f64,
    /// Settling band (0.02 = 2 %).
    pub band: f64,
    /// Longest step response simulated [s].
    pub t_cap: f64,
    /// Range of a_i = w_c / w_i and of b_d = w_c T_d.
    pub integral_ratio: (f64, f64),
    pub derivative_ratio: (f64, f64),
}

impl Default for Criterion {
    fn default() -> Self {
        Criterion {
            min_phase_margin_deg: 60.0,
            min_gain_margin: 2.0,
            max_overshoot: 0.05,
            band: 0.02,
            t_cap: 30.0,
            integral_ratio: (1e-3, 25.0),
            derivative_ratio: (0.0, 3.0),
        }
    }
}

/// One point of the parametrisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    /// Gain crossover w_c [rad/s].
    pub crossover: f64,
    /// a_i = w_c / w_i.
    pub integral_ratio: f64,
    /// b_d = w_c T_d.
    pub derivative_ratio: f64,
}

/// Margins of the tuned sampled loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopMargins {
    /// Smallest phase margin over all gain crossovers [deg].
    pub phase_margin_deg: f64,
    /// The gain crossover where it occurs [rad/s].
    pub gain_crossover: f64,
    /// Smallest 1/|L| over the phase crossovers (infinite if none).
    pub gain_margin: f64,
    pub phase_crossover: Option<f64>,
}

impl LoopMargins {
    pub fn gain_margin_db(&self) -> f64 {
        20.0 * self.gain_margin.log10()
    }
}

/// Result of [`tune`].
#[derive(Clone, Debug, PartialEq)]
pub struct Tuning {
    pub gains: PidGains,
    pub design: Design,
    pub step: f64,
    pub margins: LoopMargins,
    /// 2 % settling time [s] and fractional overshoot of the linear loop.
    pub settling_time: f64,
    pub overshoot: f64,
    /// Loop designs evaluated (grid and refinement).
    pub evaluations: usize,
}

/// Why no gains were returned.
#[derive(Clone, Debug, PartialEq)]
pub enum TuneError {
    /// The plant cannot be sampled (improper, delayed, zero denominator).
    Plant(TfError),
    /// The step is not positive and finite.
    BadStep(f64),
    /// No design on the grid meets the criterion.
    NoFeasibleDesign,
}

impl fmt::Display for TuneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TuneError::Plant(e) => write!(f, "plant model unusable for tuning: {e}"),
            TuneError::BadStep(h) => write!(f, "communication step {h} must be positive"),
            TuneError::NoFeasibleDesign => f.write_str(
                "no PID design reaches 60 deg phase margin, 6 dB gain margin and \
                 at most 5 % overshoot on this loop",
            ),
        }
    }
}

impl std::error::Error for TuneError {}

/// What one evaluation found.
#[derive(Clone, Debug)]
struct Candidate {
    design: Design,
    gains: PidGains,
    margins: LoopMargins,
    settling_time: f64,
    overshoot: f64,
}

/// The tuning problem for one plant and step.
struct Problem {
    plant: SampledPlant,
    /// Frequency grid of the margins and G(e^{j w h}) on it.
    grid: Vec<f64>,
    plant_on_grid: Vec<Complex<f64>>,
    crit: Criterion,
    h: f64,
    evaluations: usize,
}

impl Problem {
    fn new(plant: SampledPlant, grid: Vec<f64>, crit: Criterion, h: f64) -> Self {
        let plant_on_grid = grid.iter().map(|&w| plant.eval_w(w)).collect();
        Problem {
            plant,
            grid,
            plant_on_grid,
            crit,
            h,
            evaluations: 0,
        }
    }

    /// L(e^{j w h}) = C(z) G(z) / z for `gains`; G from the cache on grid points.
    fn open_loop(&self, gains: &PidGains, w: f64) -> Complex<f64> {
        let (z, zm1) = sampled::unit_circle(w, self.h);
        let g = match self.grid.binary_search_by(|x| x.total_cmp(&w)) {
            Ok(i) => self.plant_on_grid[i],
            Err(_) => self.plant.eval_shifted(zm1),
        };
        gains.eval_shifted(z, zm1, self.h) * g / z
    }

    /// Gains of a design, K_p from |L(e^{j w_c h})| = 1.
    fn gains(&self, d: &Design) -> PidGains {
        let t_d = d.derivative_ratio / d.crossover;
        let unit = PidGains {
            kp: 1.0,
            ki: d.crossover / d.integral_ratio,
            kd: t_d,
            tf: t_d / DERIVATIVE_FILTER_RATIO,
        };
        let (z, zm1) = sampled::unit_circle(d.crossover, self.h);
        let l1 = unit.eval_shifted(z, zm1, self.h) * self.plant.eval_shifted(zm1) / z;
        let kp = 1.0 / l1.norm();
        PidGains {
            kp,
            ki: kp * unit.ki,
            kd: kp * unit.kd,
            tf: unit.tf,
        }
    }

    /// Pre-screen on the cached grid: false when some gain crossover has
    /// both neighbouring grid points more than 1 deg short of the phase
    /// margin, or some phase crossover both neighbours 10 % above the gain
    /// limit (the exact margins follow for the designs that pass).
    fn passes_on_grid(&self, gains: &PidGains) -> bool {
        let crit = &self.crit;
        let l: Vec<Complex<f64>> = self
            .grid
            .iter()
            .zip(&self.plant_on_grid)
            .map(|(&w, g)| {
                let (z, zm1) = sampled::unit_circle(w, self.h);
                gains.eval_shifted(z, zm1, self.h) * g / z
            })
            .collect();
        let pm_limit = crit.min_phase_margin_deg - 1.0;
        let gain_limit = 1.1 / crit.min_gain_margin;
        for pair in l.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let crosses = (a.norm() > 1.0) != (b.norm() > 1.0);
            if crosses
                && distance_to_minus_one_deg(a) < pm_limit
                && distance_to_minus_one_deg(b) < pm_limit
            {
                return false;
            }
            // Phase crossover: the imaginary part changes sign on the negative real side.
            let flips = (a.im > 0.0) != (b.im > 0.0) && a.re < 0.0 && b.re < 0.0;
            if flips && a.norm() > gain_limit && b.norm() > gain_limit {
                return false;
            }
        }
        true
    }

    /// Margins and step metrics of `d`; `None` when it fails the criterion
    /// or cannot settle before `abort_after`.
    fn evaluate(&mut self, d: &Design, abort_after: f64) -> Option<Candidate> {
        self.evaluations += 1;
        let gains = self.gains(d);
        if !(gains.kp.is_finite() && gains.kp > 0.0) {
            return None;
        }
        let crit = &self.crit;
        let l = |w: f64| self.open_loop(&gains, w);
        if distance_to_minus_one_deg(l(d.crossover)) < crit.min_phase_margin_deg {
            return None;
        }
        if !self.passes_on_grid(&gains) {
            return None;
        }
        let m: Margins = freq::margins(&|s: Complex<f64>| l(s.im), &self.grid);
        let (pm, w_pm) = m
            .gain_crossovers
            .iter()
            .map(|&w| (distance_to_minus_one_deg(l(w)), w))
            .fold(
                (f64::INFINITY, d.crossover),
                |a, b| if b.0 < a.0 { b } else { a },
            );
        if pm < crit.min_phase_margin_deg {
            return None;
        }
        let worst_gm = m
            .phase_crossovers
            .iter()
            .map(|&w| 1.0 / l(w).norm())
            .fold(f64::INFINITY, f64::min);
        if worst_gm < crit.min_gain_margin {
            return None;
        }
        let lp = DelayedLoop::new(&self.plant, gains.realisation(self.h));
        let opt = StepOptions {
            band: crit.band,
            abort_after,
            max_overshoot: crit.max_overshoot,
            t_cap: crit.t_cap,
        };
        let st = match lp.step_metrics(&opt) {
            Ok(s) => s,
            Err(StepAbort::Slower | StepAbort::Overshoot | StepAbort::Unstable) => return None,
        };
        if !st.proven {
            return None;
        }
        Some(Candidate {
            design: *d,
            gains,
            margins: LoopMargins {
                phase_margin_deg: pm,
                gain_crossover: w_pm,
                gain_margin: worst_gm,
                phase_crossover: m.phase_crossover,
            },
            settling_time: st.settling_time?,
            overshoot: st.overshoot,
        })
    }

    fn clamp(&self, d: Design) -> Design {
        let c = &self.crit;
        let (lo, hi) = crossover_range(self.h);
        Design {
            crossover: d.crossover.clamp(lo, hi),
            integral_ratio: d
                .integral_ratio
                .clamp(c.integral_ratio.0, c.integral_ratio.1),
            derivative_ratio: d
                .derivative_ratio
                .clamp(c.derivative_ratio.0, c.derivative_ratio.1),
        }
    }
}

/// Range searched for w_c at step h: [0.01, 0.5/h] rad/s.
pub fn crossover_range(h: f64) -> (f64, f64) {
    (1e-2, 0.5 / h)
}

/// Phase margin at a gain crossover as the angle between L and -1,
/// 180 - |arg L| in [0, 180] deg: the smallest phase change, lag or lead,
/// that puts L on -1. (A crossover with phase lead, arg L > 0, is far from
/// -1, not "negative"; stability itself is checked on the poles.)
pub fn distance_to_minus_one_deg(l: Complex<f64>) -> f64 {
    180.0 - wrap_pi(l.arg()).abs().to_degrees()
}

/// Tunes a PID for `plant` at step `h` with the default criterion.
pub fn tune(plant: &Tf, h: f64) -> Result<Tuning, TuneError> {
    tune_with(plant, h, &Criterion::default())
}

/// Tunes a PID for `plant` at step `h` (module doc).
pub fn tune_with(plant: &Tf, h: f64, crit: &Criterion) -> Result<Tuning, TuneError> {
    if !(h > 0.0 && h.is_finite()) {
        return Err(TuneError::BadStep(h));
    }
    let sp = SampledPlant::new(plant, h).map_err(TuneError::Plant)?;
    tune_sampled(sp, crit)
}

/// Tunes a PID for an already sampled plant (e.g. one with the load motion
/// compensation fed back at the step, [`SampledPlant::with_delayed_feedback`]).
pub fn tune_sampled(sp: SampledPlant, crit: &Criterion) -> Result<Tuning, TuneError> {
    let h = sp.h;
    if !(h > 0.0 && h.is_finite()) {
        return Err(TuneError::BadStep(h));
    }
    let grid = sampled::frequency_grid(&sp.continuous, h, 1e-3, 40);
    let mut pb = Problem::new(sp, grid, *crit, h);
    let (w_lo, w_hi) = crossover_range(h);
    let log_grid = |lo: f64, hi: f64, n: usize| -> Vec<f64> {
        (0..n)
            .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
            .collect()
    };
    let (a_lo, a_hi) = crit.integral_ratio;
    let (b_lo, b_hi) = crit.derivative_ratio;
    let ws = log_grid(w_lo, w_hi, 24);
    let ais = log_grid(a_lo, a_hi, 10);
    let mut bds = vec![0.0];
    bds.extend(log_grid(DERIVATIVE_RATIO_FLOOR, b_hi.min(1.5), 6).iter());
    bds.retain(|b| (b_lo..=b_hi).contains(b));

    // Grid, fastest crossovers first so that the early exit bites soon.
    let mut best: Option<Candidate> = None;
    for &w in ws.iter().rev() {
        for &a in &ais {
            for &b in &bds {
                let d = Design {
                    crossover: w,
                    integral_ratio: a,
                    derivative_ratio: b,
                };
                let limit = best.as_ref().map_or(f64::INFINITY, |c| c.settling_time);
                if let Some(c) = pb.evaluate(&d, limit) {
                    if c.settling_time < limit {
                        best = Some(c);
                    }
                }
            }
        }
    }
    let mut best = best.ok_or(TuneError::NoFeasibleDesign)?;

    // Compass search in (ln w_c, ln a_i, ln b_d): try both directions of
    // each axis, moving on every improvement, until no move improves; then
    // halve the steps. b_d below the floor snaps to 0 (no derivative).
    let mut steps = [
        (ws[1] / ws[0]).ln(),
        (ais[1] / ais[0]).ln(),
        (bds[2] / bds[1]).ln(),
    ];
    let budget = pb.evaluations + REFINE_BUDGET;
    for _ in 0..REFINE_ROUNDS {
        let mut improved = true;
        while improved && pb.evaluations < budget {
            improved = false;
            for (axis, &step) in steps.iter().enumerate() {
                for sign in [1.0f64, -1.0] {
                    let mut d = best.design;
                    let factor = (sign * step).exp();
                    match axis {
                        0 => d.crossover *= factor,
                        1 => d.integral_ratio *= factor,
                        _ if d.derivative_ratio > 0.0 => {
                            d.derivative_ratio *= factor;
                            if d.derivative_ratio < DERIVATIVE_RATIO_FLOOR {
                                d.derivative_ratio = 0.0;
                            }
                        }
                        _ if sign > 0.0 => d.derivative_ratio = DERIVATIVE_RATIO_FLOOR,
                        _ => continue,
                    }
                    let d = pb.clamp(d);
                    if d == best.design {
                        continue;
                    }
                    if let Some(c) = pb.evaluate(&d, best.settling_time) {
                        if c.settling_time < best.settling_time {
                            best = c;
                            improved = true;
                        }
                    }
                }
            }
        }
        for s in steps.iter_mut() {
            *s *= 0.5;
        }
    }

    Ok(Tuning {
        gains: best.gains,
        design: best.design,
        step: h,
        margins: best.margins,
        settling_time: best.settling_time,
        overshoot: best.overshoot,
        evaluations: pb.evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::poly::Poly;

    #[test]
    fn first_order_plant_gets_a_fast_well_damped_loop() {
        // a/(s + a) at h = 1 ms: the loop must meet every limit it promises.
        let a = 20.0;
        let g = Tf::new(Poly::constant(a), Poly::new(vec![a, 1.0]));
        let h = 1e-3;
        let t = tune(&g, h).unwrap();
        assert!(t.margins.phase_margin_deg >= 60.0 - 1e-9);
        assert!(t.margins.gain_margin >= 2.0);
        assert!(t.overshoot <= 0.05);
        assert!(t.gains.ki > 0.0 && t.gains.kp > 0.0);
        // Far faster than the open loop's ln(50)/a = 0.2 s.
        assert!(t.settling_time < 0.05, "{t:?}");
    }

    #[test]
    fn bad_inputs_are_refused() {
        assert_eq!(tune(&Tf::gain(1.0), 0.0), Err(TuneError::BadStep(0.0)));
        assert!(matches!(tune(&Tf::s(), 1e-3), Err(TuneError::Plant(_))));
    }
}

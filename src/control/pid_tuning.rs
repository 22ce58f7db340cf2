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
//! 3. 6 dB of gain margin whichever way the gain moves: |L| <= 1/2 or
//!    |L| >= 2 at every phase crossover. A plant with an integrator (the
//!    force of a load spring integrates the valve flow) and the PID's own
//!    integrator give L a phase near -180 deg at low frequency, where
//!    |L| >> 1: the loop is conditionally stable, it would go unstable if
//!    the gain fell by that |L| (the gain reduction margin, often 40 dB);
//!    ruling such loops out would leave no design for any load spring;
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
//! L), then a pre-screen of the margins on the frequency grid, then the
//! exact margins (crossovers bracketed on the grid and refined by Brent's
//! method, [`crate::analysis::freq::gain_crossovers_on`]), then the step
//! response, which is given up once any sample after the best t_s so far is
//! outside the band (tested first at one exact instant before the
//! closed-loop poles are computed, then at up to 256, y_K = y_inf - c A^K
//! x_inf, without simulating). The best grid point is refined by a compass
//! search on (ln w_c, ln a_i, ln b_d), halving the steps six times, at most
//! 300 further designs. Ties keep the first found.
//!
//! **Cost.** L = K_p P + K_i I P + K_d D P is linear in the gains: P = G/z
//! and I P are computed once per grid frequency (and once per crossover
//! w_c), so a design costs a few complex products per frequency, and the
//! plant itself is evaluated only to refine crossovers. About 1700 designs,
//! of which a few hundred reach the exact margins and a few dozen the step
//! response: 5-15 ms per loop for the seed 000 plants at h = 0.1 ms and
//! 1 ms (release build, one core; `actuator-fmus tune` prints it).

use std::fmt;

use crate::analysis::freq::{self, wrap_pi};
use crate::analysis::sampled::{self, DelayedLoop, SampledPlant, StepAbort, StepOptions};
use crate::analysis::tf::{Tf, TfError};
use crate::control::pid::{self, PidGains};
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
    /// Smallest 1/|L| over the phase crossovers where |L| < 1: the gain
    /// increase that destabilises (infinite if none).
    pub gain_margin: f64,
    /// Smallest |L| over the phase crossovers where |L| > 1: the gain
    /// reduction that destabilises a conditionally stable loop (infinite
    /// if none).
    pub gain_reduction_margin: f64,
    /// The phase crossover closest to |L| = 1.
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
    /// No design on the grid meets the criterion: how many failed which test.
    NoFeasibleDesign(Rejections, Criterion),
}

impl fmt::Display for TuneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TuneError::Plant(e) => write!(f, "plant model unusable for tuning: {e}"),
            TuneError::BadStep(h) => write!(f, "communication step {h} must be positive"),
            TuneError::NoFeasibleDesign(r, c) => {
                let gm_db = 20.0 * c.min_gain_margin.log10();
                write!(
                    f,
                    "no PID design reaches {} deg phase margin, {gm_db:.1} dB gain margin and at most \
                     {} % overshoot on this loop: of {} designs tried",
                    c.min_phase_margin_deg,
                    100.0 * c.max_overshoot,
                    r.total()
                )?;
                let reasons = [
                    (r.phase_margin, format!("have a phase margin below {} deg", c.min_phase_margin_deg)),
                    (r.gain_margin, format!("have a gain margin below {gm_db:.1} dB")),
                    (r.unstable, "give an unstable closed loop".to_string()),
                    (r.overshoot, format!("overshoot by more than {} %", 100.0 * c.max_overshoot)),
                    (
                        r.unproven,
                        format!(
                            "cannot be shown to settle in the {} % band within {} s (a very slow closed-loop mode)",
                            100.0 * c.band,
                            c.t_cap
                        ),
                    ),
                ];
                let parts: Vec<String> = reasons
                    .iter()
                    .filter(|(n, _)| *n > 0)
                    .map(|(n, why)| format!("{n} {why}"))
                    .collect();
                write!(f, ", {}", parts.join(", "))
            }
        }
    }
}

/// Designs dropped by each test of the criterion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rejections {
    pub phase_margin: usize,
    pub gain_margin: usize,
    pub unstable: usize,
    pub overshoot: usize,
    /// Settling not proven within the horizon.
    pub unproven: usize,
    /// Slower than the best design so far (not a failure of the criterion).
    pub slower: usize,
}

impl Rejections {
    fn count(&mut self, why: Rejection) {
        let n = match why {
            Rejection::PhaseMargin => &mut self.phase_margin,
            Rejection::GainMargin => &mut self.gain_margin,
            Rejection::Unstable => &mut self.unstable,
            Rejection::Overshoot => &mut self.overshoot,
            Rejection::Unproven => &mut self.unproven,
            Rejection::Slower => &mut self.slower,
        };
        *n += 1;
    }

    pub fn total(&self) -> usize {
        self.phase_margin
            + self.gain_margin
            + self.unstable
            + self.overshoot
            + self.unproven
            + self.slower
    }
}

#[derive(Clone, Copy, Debug)]
enum Rejection {
    PhaseMargin,
    GainMargin,
    Unstable,
    Overshoot,
    Unproven,
    Slower,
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

/// The parts of L(z) = C(z) G(z) / z at one frequency that do not depend
/// on the gains: L = K_p P + K_i I P + K_d D(T_f) P with P = G / z,
/// I and D the PID's terms ([`crate::control::pid::integral_term`]).
#[derive(Clone, Copy, Debug)]
struct LoopTerms {
    z: Complex<f64>,
    zm1: Complex<f64>,
    /// G(z) / z.
    plant: Complex<f64>,
    /// I(z) G(z) / z.
    integral: Complex<f64>,
}

impl LoopTerms {
    fn new(plant: &SampledPlant, w: f64) -> Self {
        let (z, zm1) = sampled::unit_circle(w, plant.h);
        let p = plant.eval_shifted(zm1) / z;
        LoopTerms {
            z,
            zm1,
            plant: p,
            integral: pid::integral_term(z, zm1, plant.h) * p,
        }
    }

    fn open_loop(&self, g: &PidGains, h: f64) -> Complex<f64> {
        let mut l = self.plant * g.kp + self.integral * g.ki;
        if g.kd != 0.0 {
            l += self.plant * (pid::derivative_term(self.z, self.zm1, h, g.tf) * g.kd);
        }
        l
    }
}

/// The tuning problem for one plant and step.
struct Problem {
    plant: SampledPlant,
    /// Frequency grid of the margins and the loop terms on it.
    grid: Vec<f64>,
    terms: Vec<LoopTerms>,
    /// The terms at the last crossover asked for (the grid's inner loops
    /// keep w_c while a_i and b_d vary).
    at_crossover: Option<(f64, LoopTerms)>,
    crit: Criterion,
    h: f64,
    evaluations: usize,
    /// Why designs were dropped, for the error message when none is left.
    rejections: Rejections,
}

impl Problem {
    fn new(plant: SampledPlant, grid: Vec<f64>, crit: Criterion, h: f64) -> Self {
        let terms = grid.iter().map(|&w| LoopTerms::new(&plant, w)).collect();
        Problem {
            plant,
            grid,
            terms,
            at_crossover: None,
            crit,
            h,
            evaluations: 0,
            rejections: Rejections::default(),
        }
    }

    fn terms_at_crossover(&mut self, w: f64) -> LoopTerms {
        match self.at_crossover {
            Some((wc, t)) if wc == w => t,
            _ => {
                let t = LoopTerms::new(&self.plant, w);
                self.at_crossover = Some((w, t));
                t
            }
        }
    }

    /// Gains of a design, K_p from |L(e^{j w_c h})| = 1.
    fn gains(&self, d: &Design, at_wc: &LoopTerms) -> PidGains {
        let t_d = d.derivative_ratio / d.crossover;
        let unit = PidGains {
            kp: 1.0,
            ki: d.crossover / d.integral_ratio,
            kd: t_d,
            tf: t_d / DERIVATIVE_FILTER_RATIO,
        };
        let kp = 1.0 / at_wc.open_loop(&unit, self.h).norm();
        PidGains {
            kp,
            ki: kp * unit.ki,
            kd: kp * unit.kd,
            tf: unit.tf,
        }
    }

    /// Pre-screen on the grid values `l`: refused when some gain crossover has
    /// both neighbouring grid points more than 1 deg short of the phase
    /// margin, or some phase crossover both neighbours 10 % inside the gain
    /// limits (the exact margins follow for the designs that pass).
    fn passes_on_grid(&self, l: &[Complex<f64>]) -> Result<(), Rejection> {
        let crit = &self.crit;
        let pm_limit = crit.min_phase_margin_deg - 1.0;
        // |L| between these at both neighbours of a phase crossover: too close to -1.
        let gain_limit_sqr = (1.1 / crit.min_gain_margin).powi(2);
        let hi_sqr = (crit.min_gain_margin / 1.1).powi(2);
        for pair in l.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let crosses = (a.norm_sqr() > 1.0) != (b.norm_sqr() > 1.0);
            if crosses
                && distance_to_minus_one_deg(a) < pm_limit
                && distance_to_minus_one_deg(b) < pm_limit
            {
                return Err(Rejection::PhaseMargin);
            }
            // Phase crossover: the imaginary part changes sign on the negative real side.
            let flips = (a.im > 0.0) != (b.im > 0.0) && a.re < 0.0 && b.re < 0.0;
            let inside = |x: Complex<f64>| x.norm_sqr() > gain_limit_sqr && x.norm_sqr() < hi_sqr;
            if flips && inside(a) && inside(b) {
                return Err(Rejection::GainMargin);
            }
        }
        Ok(())
    }

    /// Margins and step metrics of `d`; `None` when it fails the criterion
    /// or cannot settle before `abort_after`.
    fn evaluate(&mut self, d: &Design, abort_after: f64) -> Option<Candidate> {
        self.evaluations += 1;
        let at_wc = self.terms_at_crossover(d.crossover);
        let gains = self.gains(d, &at_wc);
        match self.check(d, &gains, &at_wc, abort_after) {
            Ok(c) => Some(c),
            Err(why) => {
                self.rejections.count(why);
                None
            }
        }
    }

    fn check(
        &self,
        d: &Design,
        gains: &PidGains,
        at_wc: &LoopTerms,
        abort_after: f64,
    ) -> Result<Candidate, Rejection> {
        if !(gains.kp.is_finite() && gains.kp > 0.0) {
            // No finite gain makes w_c a crossover: no margin to speak of.
            return Err(Rejection::PhaseMargin);
        }
        let (crit, h) = (&self.crit, self.h);
        if distance_to_minus_one_deg(at_wc.open_loop(gains, h)) < crit.min_phase_margin_deg {
            return Err(Rejection::PhaseMargin);
        }
        let on_grid: Vec<Complex<f64>> = self.terms.iter().map(|t| t.open_loop(gains, h)).collect();
        self.passes_on_grid(&on_grid)?;
        let between = |w: f64| LoopTerms::new(&self.plant, w).open_loop(gains, h);
        let mut worst_pm = (f64::INFINITY, d.crossover);
        for w in freq::gain_crossovers_on(&self.grid, &on_grid, between) {
            let pm = distance_to_minus_one_deg(between(w));
            if pm < crit.min_phase_margin_deg {
                return Err(Rejection::PhaseMargin);
            }
            if pm < worst_pm.0 {
                worst_pm = (pm, w);
            }
        }
        // Gain margins up and down, and the phase crossover closest to
        // |L| = 1 (what freq::margins reports).
        let (mut up, mut down) = (f64::INFINITY, f64::INFINITY);
        let mut closest = None::<(f64, f64)>;
        for w in freq::phase_crossovers_on(&self.grid, &on_grid, between) {
            let mag = between(w).norm();
            let margin = if mag < 1.0 { 1.0 / mag } else { mag };
            if margin < crit.min_gain_margin {
                return Err(Rejection::GainMargin);
            }
            if mag < 1.0 {
                up = up.min(margin);
            } else {
                down = down.min(margin);
            }
            if closest.is_none_or(|(m, _)| margin < m) {
                closest = Some((margin, w));
            }
        }
        let lp = DelayedLoop::new(&self.plant, gains.realisation(h));
        let opt = StepOptions {
            band: crit.band,
            abort_after,
            max_overshoot: crit.max_overshoot,
            t_cap: crit.t_cap,
        };
        let st = lp.step_metrics(&opt).map_err(|e| match e {
            StepAbort::Slower => Rejection::Slower,
            StepAbort::Overshoot => Rejection::Overshoot,
            StepAbort::Unstable => Rejection::Unstable,
        })?;
        let settling_time = match (st.proven, st.settling_time) {
            (true, Some(t)) => t,
            _ => return Err(Rejection::Unproven),
        };
        Ok(Candidate {
            design: *d,
            gains: *gains,
            margins: LoopMargins {
                phase_margin_deg: worst_pm.0,
                gain_crossover: worst_pm.1,
                gain_margin: up,
                gain_reduction_margin: down,
                phase_crossover: closest.map(|c| c.1),
            },
            settling_time,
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
    let mut best = best.ok_or(TuneError::NoFeasibleDesign(pb.rejections, *crit))?;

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
    fn an_impossible_criterion_is_refused_with_the_reason() {
        // No loop on this plant has 179 deg of phase margin at its crossover.
        let g = Tf::new(Poly::constant(20.0), Poly::new(vec![20.0, 1.0]));
        let crit = Criterion {
            min_phase_margin_deg: 179.0,
            ..Criterion::default()
        };
        let Err(TuneError::NoFeasibleDesign(r, c)) = tune_with(&g, 1e-3, &crit) else {
            panic!("a design passed 179 deg");
        };
        assert_eq!(c, crit);
        // The whole grid, 24 crossovers x 10 integral ratios x 7 derivative ratios.
        assert_eq!(r.total(), 1680);
        assert_eq!(r.phase_margin, 1680);
        let text = TuneError::NoFeasibleDesign(r, c).to_string();
        assert!(
            text.contains("179 deg") && text.contains("1680 have a phase margin below 179 deg"),
            "{text}"
        );
    }

    #[test]
    fn bad_inputs_are_refused() {
        assert_eq!(tune(&Tf::gain(1.0), 0.0), Err(TuneError::BadStep(0.0)));
        assert!(matches!(tune(&Tf::s(), 1e-3), Err(TuneError::Plant(_))));
    }
}

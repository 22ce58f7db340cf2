//! Dormand–Prince 5(4) with embedded error estimate and step-size control.
//!
//! Why hand-written: the FMUs need an allocation-free integrator over
//! fixed-size state arrays that carries its step-size estimate from one
//! communication step to the next (and inside FMU states, so rollbacks are
//! exact). Crates we looked at allocate result vectors per call and start
//! each call by choosing a first step. Measured on HydraulicActuator's
//! equations (benches/fmus.rs, 0.5 s in 0.1 ms communication steps, per
//! step, docs/performance.md): the ode_solvers crate's Dopri5, called per
//! communication step as its API is meant, takes 0.54 µs against 0.39 µs
//! here with the defaults, and 0.85 against 0.63 µs with every effect on
//! near standstill.
//!
//! Local error per accepted step is kept below `atol_i + rtol |y_i|` in an
//! RMS norm; the global error is then of order `rtol` over the horizon of a
//! communication step (see the HydraulicActuator documentation for measured
//! figures).

use serde::{Deserialize, Serialize};

use super::step_size;

/// Error tolerances: RMS of `err_i / (atol_i + rtol * |y_i|)` must stay below 1.
#[derive(Debug, Clone, Copy)]
pub struct Tolerances<const N: usize> {
    pub rtol: f64,
    pub atol: [f64; N],
    /// Upper bound on one internal step, seconds.
    pub max_step: f64,
    /// Upper bound on internal steps per call; protects against absurd horizons.
    pub max_steps: usize,
}

/// A master's relative tolerance (fmi2SetupExperiment) as the models
/// take it: tighter than 1e-12 is below rounding, looser than 1e-3 is not
/// a simulation.
pub fn master_rtol(relative: f64) -> f64 {
    relative.clamp(1e-12, 1e-3)
}

impl<const N: usize> Tolerances<N> {
    /// These tolerances moved to relative tolerance `rtol` (0 = unchanged),
    /// absolute tolerances scaled in proportion.
    pub fn with_relative(self, rtol: f64) -> Self {
        if rtol == 0.0 {
            return self;
        }
        let scale = rtol / self.rtol;
        Tolerances {
            rtol,
            atol: self.atol.map(|a| a * scale),
            ..self
        }
    }
}

/// Step-size state carried between calls.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct StepControl {
    /// Suggested next step; 0 = choose one.
    pub next_step: f64,
    pub accepted: u64,
    pub rejected: u64,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SolverError {
    StepSizeUnderflow { time: f64, step: f64 },
    TooManySteps { time: f64, limit: usize },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolverError::StepSizeUnderflow { time, step } => write!(
                f,
                "integrator step size fell to {step:e} s at t = {time}: the state is not finite or the model is too stiff"
            ),
            SolverError::TooManySteps { time, limit } => write!(
                f,
                "integrator needed more than {limit} internal steps (reached t = {time}); use a shorter communication step"
            ),
        }
    }
}

// Dormand–Prince coefficients (Hairer, Nørsett, Wanner, Solving ODE I, Table 5.2).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights minus 4th-order weights: the error estimate.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Integrate `y' = f(t, y)` from `t0` to `t1` in place. `project` is applied
/// after every accepted step (e.g. to enforce physical bounds). On error `y`
/// is unchanged.
pub fn integrate<const N: usize>(
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
    mut project: impl FnMut(&mut [f64; N]),
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    control: &mut StepControl,
    tol: &Tolerances<N>,
) -> Result<(), SolverError> {
    let mut t = t0;
    let mut state = *y;
    let mut ctl = *control;
    let span = t1 - t0;
    let mut h = if ctl.next_step > 0.0 {
        ctl.next_step
    } else {
        (span * 0.1).min(tol.max_step)
    };
    let mut k = [[0.0; N]; 7];
    k[0] = f(t, &state);
    let mut steps = 0usize;
    while t < t1 {
        let remaining = t1 - t;
        let last = h >= remaining * (1.0 - 1e-12);
        let h_try = if last { remaining } else { h.min(tol.max_step) };
        if h_try < 1e-14 * t1.abs().max(1.0) && !last {
            return Err(SolverError::StepSizeUnderflow {
                time: t,
                step: h_try,
            });
        }
        steps += 1;
        if steps > tol.max_steps {
            return Err(SolverError::TooManySteps {
                time: t,
                limit: tol.max_steps,
            });
        }
        for s in 1..7 {
            let mut ys = state;
            for (i, yi) in ys.iter_mut().enumerate() {
                let mut acc = 0.0;
                for (j, kj) in k.iter().enumerate().take(s) {
                    acc += A[s][j] * kj[i];
                }
                *yi += h_try * acc;
            }
            k[s] = f(t + C[s] * h_try, &ys);
        }
        // Stage 7 is evaluated at the 5th-order solution (FSAL).
        let mut y_new = state;
        for (i, yi) in y_new.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (j, kj) in k.iter().enumerate().take(6) {
                acc += A[6][j] * kj[i];
            }
            *yi += h_try * acc;
        }
        let err = step_size::error_norm(tol, &state, &y_new, |i| {
            let mut e = 0.0;
            for (j, kj) in k.iter().enumerate() {
                e += E[j] * kj[i];
            }
            h_try * e
        });
        if err <= 1.0 {
            t = if last { t1 } else { t + h_try };
            project(&mut y_new);
            state = y_new;
            k[0] = f(t, &state);
            ctl.accepted += 1;
            // A short final step to hit t1 says nothing about the step the dynamics allow.
            // (The factor is computed only then: a power function saved.)
            if !last || h_try >= h * 0.5 {
                h = h_try * step_size::grow(err, -0.2, 5.0);
            }
        } else {
            ctl.rejected += 1;
            h = h_try * step_size::shrink(err, -0.2);
            if h < 1e-15 * t1.abs().max(1.0) {
                return Err(SolverError::StepSizeUnderflow { time: t, step: h });
            }
        }
    }
    ctl.next_step = h.min(tol.max_step);
    *control = ctl;
    *y = state;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tol<const N: usize>(rtol: f64) -> Tolerances<N> {
        Tolerances {
            rtol,
            atol: [rtol * 1e-3; N],
            max_step: 1.0,
            max_steps: 1_000_000,
        }
    }

    #[test]
    fn harmonic_oscillator_matches_closed_form() {
        // y'' = -w^2 y, y(0) = 1: y = cos(w t).
        let w = 7.0;
        let mut y = [1.0, 0.0];
        let mut ctl = StepControl::default();
        integrate(
            |_, y| [y[1], -w * w * y[0]],
            |_| {},
            0.0,
            3.0,
            &mut y,
            &mut ctl,
            &tol(1e-8),
        )
        .unwrap();
        assert!((y[0] - (w * 3.0f64).cos()).abs() < 1e-6, "{}", y[0]);
        assert!((y[1] + w * (w * 3.0f64).sin()).abs() < 1e-5);
    }

    #[test]
    fn error_scales_with_tolerance() {
        // y' = -y: exact exp(-t); tightening rtol by 1e3 shrinks the error by at least 100.
        let run = |rtol: f64| {
            let mut y = [1.0];
            let mut ctl = StepControl::default();
            integrate(
                |_, y| [-y[0]],
                |_| {},
                0.0,
                5.0,
                &mut y,
                &mut ctl,
                &tol(rtol),
            )
            .unwrap();
            (y[0] - (-5.0f64).exp()).abs()
        };
        assert!(run(1e-9) * 100.0 < run(1e-6));
    }

    #[test]
    fn too_many_steps_is_an_error_and_leaves_state_untouched() {
        let mut y = [1.0];
        let mut ctl = StepControl::default();
        let t = Tolerances {
            rtol: 1e-6,
            atol: [1e-9],
            max_step: 1e-3,
            max_steps: 10,
        };
        let r = integrate(|_, y| [-y[0]], |_| {}, 0.0, 1.0, &mut y, &mut ctl, &t);
        assert!(matches!(r, Err(SolverError::TooManySteps { .. })));
        assert_eq!(y, [1.0]);
    }
}

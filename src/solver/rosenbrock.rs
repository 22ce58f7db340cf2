//! Rosenbrock-W method ROS34PW2 (Rang and Angermann, BIT 45, 2005): four
//! stages, order 3 with an embedded order-2 error estimate, L-stable,
//! stiffly accurate, and of order 3 whatever Jacobian approximation W it is
//! given (that is what "W" means). Here W is diagonal: the caller gives the
//! stiff diagonal entries d f_i / d y_i (0 where a component is not stiff),
//! so each stage costs one right-hand side and each step one division per
//! component: no matrix and no Newton iteration.
//!
//! Stage i (standard form, Hairer and Wanner II, section IV.7):
//!
//! (1 - h gamma j) k_i = h f(y + sum_{l<i} alpha_il k_l) + h j sum_{l<i} gamma_il k_l,
//! y_1 = y + sum b_i k_i,  error estimate sum (b_i - b^_i) k_i,
//!
//! for the autonomous systems of the plants (inputs are held over a step).
//! Why: friction that is smooth at v = 0 (F_C tanh(v/v_Coul)) acts on the
//! load like a damper F_C / v_Coul, orders of magnitude above the viscous
//! one, so an explicit method's steps are bounded by stability near v = 0,
//! not by accuracy; this method treats that one term implicitly and the rest
//! like an explicit method of order 3. Measured on HydraulicActuator near
//! standstill with every effect on (benches/fmus.rs, 0.5 s in 0.1 ms
//! communication steps, per step, docs/performance.md): 0.40 µs against
//! 0.63 µs for our Dormand–Prince and 0.85 µs for the ode_solvers crate's
//! Dopri5 with a 50 kg load, and 2.2 µs against 43 and 34 µs with a 1 kg
//! load and 100 N of Coulomb friction at v_brk = 0.1 mm/s, where both
//! explicit methods are held to their stability limit. Why hand-written:
//! the same as for [`super::integrate`] (allocation-free fixed-size arrays,
//! the step size carried across calls in [`StepControl`]); the crates'
//! implicit methods (diffsol's BDF and SDIRK) factorise a full Jacobian and
//! iterate, where a diagonal W needs neither (not measured here).

use super::{step_size, SolverError, StepControl, Tolerances};

const GAMMA: f64 = 4.358_665_215_084_59e-1;
/// alpha_il (stage arguments), l < i.
const ALPHA: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [8.717_330_430_169_18e-1, 0.0, 0.0],
    [8.445_706_001_536_942e-1, -1.129_906_423_648_418e-1, 0.0],
    [0.0, 0.0, 1.0],
];
/// gamma_il (Jacobian couplings), l < i.
const GAMMA_LOWER: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [-8.717_330_430_169_18e-1, 0.0, 0.0],
    [-9.033_805_701_304_408e-1, 5.418_067_238_809_533e-2, 0.0],
    [
        2.421_238_070_609_535e-1,
        -1.223_250_583_904_515,
        5.452_602_553_351_021e-1,
    ],
];
/// b_i: the order-3 solution.
const B: [f64; 4] = [
    2.421_238_070_609_535e-1,
    -1.223_250_583_904_515,
    1.545_260_255_335_102,
    4.358_665_215_084_59e-1,
];
/// b^_i: the embedded order-2 solution.
const B_HAT: [f64; 4] = [
    3.781_090_314_581_937e-1,
    -9.604_229_221_242_318e-2,
    0.5,
    2.179_332_607_542_295e-1,
];

/// Integrate the autonomous `y' = f(y)` from `t0` to `t1` in place, with the
/// diagonal Jacobian approximation `jacobian(y)` (evaluated once per step).
/// `project` is applied after every accepted step. On error `y` is
/// unchanged. Same tolerances and step-size state as [`super::integrate`].
// The arguments of `super::integrate` and the Jacobian.
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize>(
    mut f: impl FnMut(&[f64; N]) -> [f64; N],
    mut jacobian: impl FnMut(&[f64; N]) -> [f64; N],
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
    let mut steps = 0usize;
    // After a rejection the next step may not grow (Hairer and Wanner's
    // safeguard against cycles of rejected steps).
    let mut rejected = false;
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
        let j = jacobian(&state);
        let mut w = [0.0; N];
        for (wi, ji) in w.iter_mut().zip(&j) {
            *wi = 1.0 / (1.0 - h_try * GAMMA * ji);
        }
        let mut k = [[0.0; N]; 4];
        for s in 0..4 {
            let mut ys = state;
            let mut coupling = [0.0; N];
            for l in 0..s {
                for i in 0..N {
                    ys[i] += ALPHA[s][l] * k[l][i];
                    coupling[i] += GAMMA_LOWER[s][l] * k[l][i];
                }
            }
            let fs = f(&ys);
            for i in 0..N {
                k[s][i] = w[i] * h_try * (fs[i] + j[i] * coupling[i]);
            }
        }
        let mut y_new = state;
        let mut e = [0.0; N];
        for i in 0..N {
            for s in 0..4 {
                y_new[i] += B[s] * k[s][i];
                e[i] += (B[s] - B_HAT[s]) * k[s][i];
            }
        }
        let err = step_size::error_norm(tol, &state, &y_new, |i| e[i]);
        if err <= 1.0 {
            t = if last { t1 } else { t + h_try };
            project(&mut y_new);
            state = y_new;
            ctl.accepted += 1;
            let max_grow = if rejected { 1.0 } else { 5.0 };
            rejected = false;
            // A short final step to hit t1 says nothing about the step the dynamics allow.
            // (The factor is computed only then: a power function saved.)
            if !last || h_try >= h * 0.5 {
                h = h_try * step_size::grow(err, -1.0 / 3.0, max_grow);
            }
        } else {
            ctl.rejected += 1;
            rejected = true;
            h = h_try * step_size::shrink(err, -1.0 / 3.0);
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
            max_steps: 10_000_000,
        }
    }

    /// One fixed step of size h, for the order checks (huge tolerances so
    /// every step is accepted).
    fn fixed_steps<const N: usize>(
        f: impl Fn(&[f64; N]) -> [f64; N] + Copy,
        jac: impl Fn(&[f64; N]) -> [f64; N] + Copy,
        y0: [f64; N],
        t_end: f64,
        n: usize,
    ) -> [f64; N] {
        let h = t_end / n as f64;
        let mut y = y0;
        let loose = Tolerances {
            rtol: 1e30,
            atol: [1e30; N],
            max_step: h,
            max_steps: 10,
        };
        for i in 0..n {
            let mut ctl = StepControl {
                next_step: h,
                ..Default::default()
            };
            integrate(
                f,
                jac,
                |_| {},
                i as f64 * h,
                (i + 1) as f64 * h,
                &mut y,
                &mut ctl,
                &loose,
            )
            .unwrap();
        }
        y
    }

    #[test]
    fn coefficients_satisfy_the_order_conditions() {
        // Rosenbrock order conditions up to order 3 (Hairer-Wanner IV.7,
        // Table 7.1) with beta_ij = alpha_ij + gamma_ij, beta_ii = gamma.
        let a = |i: usize| (0..i).map(|l| ALPHA[i][l]).sum::<f64>();
        let bp = |i: usize| (0..i).map(|l| ALPHA[i][l] + GAMMA_LOWER[i][l]).sum::<f64>();
        let sum_b: f64 = B.iter().sum();
        let o2: f64 = (0..4).map(|i| B[i] * bp(i)).sum();
        let o3a: f64 = (0..4).map(|i| B[i] * a(i) * a(i)).sum();
        let o3b: f64 = (0..4)
            .map(|i| {
                B[i] * (0..i)
                    .map(|l| (ALPHA[i][l] + GAMMA_LOWER[i][l]) * bp(l))
                    .sum::<f64>()
            })
            .sum();
        assert!((sum_b - 1.0).abs() < 1e-14);
        assert!((o2 - (0.5 - GAMMA)).abs() < 1e-14, "{o2}");
        assert!((o3a - 1.0 / 3.0).abs() < 1e-14, "{o3a}");
        assert!(
            (o3b - (1.0 / 6.0 - GAMMA + GAMMA * GAMMA)).abs() < 1e-14,
            "{o3b}"
        );
        // The embedded solution is of order 2.
        let hat_sum: f64 = B_HAT.iter().sum();
        let hat_o2: f64 = (0..4).map(|i| B_HAT[i] * bp(i)).sum();
        assert!((hat_sum - 1.0).abs() < 1e-14 && (hat_o2 - (0.5 - GAMMA)).abs() < 1e-14);
        // Stiffly accurate: b is the last row of beta.
        for l in 0..3 {
            assert!((B[l] - (ALPHA[3][l] + GAMMA_LOWER[3][l])).abs() < 1e-14);
        }
        assert_eq!(B[3], GAMMA);
    }

    #[test]
    fn third_order_whatever_the_jacobian_approximation() {
        // y1' = y2, y2' = -sin(y1) - 0.3 y2 (a damped pendulum); reference
        // from a very fine run. Halving h divides the error by ~8 with the
        // exact diagonal, with none and with a wrong one (h j = -0.125 at
        // the coarser step; with h j near -2 it is still approaching 8).
        let f = |y: &[f64; 2]| [y[1], -y[0].sin() - 0.3 * y[1]];
        let reference = fixed_steps(f, |_| [0.0, -0.3], [1.0, 0.0], 2.0, 20_000);
        for jac in [
            (|_: &[f64; 2]| [0.0, -0.3]) as fn(&[f64; 2]) -> [f64; 2],
            |_| [0.0, 0.0],
            |_| [-5.0, -40.0],
        ] {
            let err = |n| {
                let y = fixed_steps(f, jac, [1.0, 0.0], 2.0, n);
                ((y[0] - reference[0]).powi(2) + (y[1] - reference[1]).powi(2)).sqrt()
            };
            let ratio = err(320) / err(640);
            assert!(
                (6.5..10.0).contains(&ratio),
                "{:?}: ratio {ratio}",
                jac(&[0.0, 0.0])
            );
        }
    }

    #[test]
    fn stiff_damper_takes_large_stable_steps() {
        // v' = -k (v - sin t) with k = 1e6, like a load held by a stiff
        // friction damper and pushed by a slow force (t is the first state).
        let k = 1e6;
        let f = move |y: &[f64; 2]| [1.0, -k * (y[1] - y[0].sin())];
        let jac = move |_: &[f64; 2]| [0.0, -k];
        let mut y = [0.0, 0.0];
        let mut ctl = StepControl::default();
        integrate(f, jac, |_| {}, 0.0, 1.0, &mut y, &mut ctl, &tol(1e-7)).unwrap();
        // v = sin t - cos t / k + O(1/k^2).
        let want = 1f64.sin() - 1f64.cos() / k;
        assert!((y[1] - want).abs() < 1e-7, "{} vs {want}", y[1]);
        // An explicit method needs ~k/3 = 3e5 steps; this one a few hundred.
        assert!(ctl.accepted < 2_000, "{} steps", ctl.accepted);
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
        let r = integrate(
            |y| [-y[0]],
            |_| [-1.0],
            |_| {},
            0.0,
            1.0,
            &mut y,
            &mut ctl,
            &t,
        );
        assert!(matches!(r, Err(SolverError::TooManySteps { .. })));
        assert_eq!(y, [1.0]);
    }
}

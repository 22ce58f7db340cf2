//! Critically damped feedback gains for the SEA of seed 002 (Zhao, Paine,
//! Sentis, "Feedback Parameter Selection for Impedance Control of Series
//! Elastic Actuators"; equation numbers S(n) are the paper's).
//!
//! Plant (joint coordinates):
//!   I_m q_m'' + b_m q_m' + k (q_m - q_j) = beta i_m,
//!   I_j q_j'' + b_j q_j'  = k (q_m - q_j) = tau_k.
//! Controller (Fig. 3), without filters and delays:
//!   tau_des = K_q (q_des - q_j) - B_q s q_j                               S(13)
//!   i_m = tau_des / beta + (K_t + B_t s) (tau_des - tau_k)              S(10,11)
//! The gains put all four closed-loop poles at -w_n, S(15)-(17); the
//! loops with filters and delays are analysed in [`super::sea_loop`]. The
//! model is the plant's own [`sea::Parameters`] (its defaults
//! [`sea::Parameters::UT_SEA`] are the SeaPlant defaults).

use crate::analysis::poly::real_cubic_roots;
use crate::physics::sea;
use std::f64::consts::PI;
use std::fmt;

/// The four feedback gains of Fig. 3.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gains {
    /// Stiffness gain K_q [N.m/rad].
    pub k_q: f64,
    /// Damping gain B_q [N.m.s/rad].
    pub b_q: f64,
    /// Torque proportional gain K_t [A/N.m].
    pub k_t: f64,
    /// Torque derivative gain B_t [A.s/N.m].
    pub b_t: f64,
}

impl Gains {
    /// Gain scale S(18): torque gains times `gs`, impedance gains divided by `gs`.
    pub fn scaled(&self, gs: f64) -> Gains {
        Gains {
            k_q: self.k_q / gs,
            b_q: self.b_q / gs,
            k_t: self.k_t * gs,
            b_t: self.b_t * gs,
        }
    }
}

/// Why no critically damped gain set could be chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum GainError {
    /// f_n must be finite and positive.
    InvalidFrequency {
        /// The requested natural frequency [Hz].
        f_n: f64,
    },
    /// The closed form overflows: the model's constants and f_n are too far
    /// apart in scale for the coefficients of S(17) to be represented.
    NotRepresentable {
        /// The requested natural frequency [Hz].
        f_n: f64,
    },
    /// S(17) has no solution with all four gains positive.
    NoPositiveSolution {
        /// The requested natural frequency [Hz].
        f_n: f64,
        /// Which gain fails and why.
        reason: String,
    },
}

impl fmt::Display for GainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GainError::InvalidFrequency { f_n } => {
                write!(f, "natural frequency f_n = {f_n} Hz must be finite and > 0")
            }
            GainError::NotRepresentable { f_n } => write!(
                f,
                "the critically damped gain equations at f_n = {f_n} Hz overflow for this model \
                 (its constants and f_n differ too much in scale)"
            ),
            GainError::NoPositiveSolution { f_n, reason } => write!(
                f,
                "no critically damped gain set with all gains positive at f_n = {f_n} Hz: {reason}"
            ),
        }
    }
}

impl std::error::Error for GainError {}

/// Critically damped gains S(15)-(17): closed-loop polynomial = (s + w_n)^4, w_n = 2 pi f_n.
///
/// Closed form. With A = I_m I_j / k, b = beta B_t, P = 1 + beta K_t, S(17) reads
/// (each row of S(17) multiplied by A, w = w_n)
///   s^3: (I_m b_j + I_j b_m)/k + I_j b          = 4 A w
///   s^2: b_m b_j/k + I_m + I_j P + b (b_j + B_q) = 6 A w^2
///   s^1: b_m + (b_j + B_q) P + b K_q             = 4 A w^3
///   s^0: P K_q                                   = A w^4.
/// The s^3 row gives b (hence B_t) directly; the s^2 row gives b_j + B_q
/// linear in P, the s^0 row K_q = A w^4 / P; substituting both into the s^1
/// row and multiplying by b P leaves one cubic in P:
///   -I_j P^3 + E P^2 + b (b_m - 4 A w^3) P + b^2 A w^4 = 0,
///   E = 6 A w^2 - b_m b_j / k - I_m.
/// Among its real roots the one with K_t, B_q, K_q > 0 is taken (if several
/// qualify, the one with the largest P, i.e. the stiffest torque loop).
/// The start angles of `model` play no part.
pub fn critically_damped_gains(model: &sea::Parameters, f_n: f64) -> Result<Gains, GainError> {
    if !(f_n.is_finite() && f_n > 0.0) {
        return Err(GainError::InvalidFrequency { f_n });
    }
    let sea::Parameters {
        motor_inertia: im,
        motor_damping: bm,
        spring_stiffness: k,
        joint_inertia: ij,
        joint_damping: bj,
        current_gain: beta,
        ..
    } = *model;
    let w = 2.0 * PI * f_n;
    let a = im * ij / k;
    let b = (4.0 * a * w - (im * bj + ij * bm) / k) / ij;
    let b_t = b / beta;
    let e = 6.0 * a * w * w - bm * bj / k - im;
    // The cubic in P below, highest power first.
    let cubic = [
        -ij,
        e,
        b * (bm - 4.0 * a * w.powi(3)),
        b * b * a * w.powi(4),
    ];
    if !(b_t.is_finite() && cubic.iter().all(|c| c.is_finite())) {
        return Err(GainError::NotRepresentable { f_n });
    }
    if b_t <= 0.0 {
        return Err(GainError::NoPositiveSolution {
            f_n,
            reason: format!(
                "the s^3 coefficient forces B_t = {b_t:.4e} A.s/N.m <= 0 \
                 (needs w_n > (b_m/I_m + b_j/I_j)/4)"
            ),
        });
    }
    let roots = real_cubic_roots(cubic[0], cubic[1], cubic[2], cubic[3]);
    let mut best: Option<Gains> = None;
    let mut rejected = Vec::new();
    for &p in roots.iter().rev() {
        let g = Gains {
            k_q: a * w.powi(4) / p,
            b_q: (e - ij * p) / b - bj,
            k_t: (p - 1.0) / beta,
            b_t,
        };
        if [g.k_q, g.b_q, g.k_t]
            .iter()
            .all(|x| *x > 0.0 && x.is_finite())
        {
            best = Some(g);
            break;
        }
        rejected.push(format!(
            "root 1+beta*K_t = {p:.4} gives K_q = {:.4}, B_q = {:.4}, K_t = {:.4}",
            g.k_q, g.b_q, g.k_t
        ));
    }
    best.ok_or_else(|| GainError::NoPositiveSolution {
        f_n,
        reason: format!(
            "every real root of the cubic gives a non-positive gain ({})",
            rejected.join("; ")
        ),
    })
}

/// One row of the paper's Table I as printed (gains and phase margin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrintedRow {
    /// Natural frequency f_n [Hz].
    pub f_n: f64,
    /// Stiffness gain K_q [N.m/rad].
    pub k_q: f64,
    /// Damping gain B_q [N.m.s/rad].
    pub b_q: f64,
    /// Torque proportional gain K_t [A/N.m].
    pub k_t: f64,
    /// Torque derivative gain B_t [A.s/N.m].
    pub b_t: f64,
    /// Phase margin with 50/100 Hz filters and 0.5 ms delays [deg], where printed.
    pub phase_margin_deg: Option<f64>,
}

/// The paper's printed values, the single place they are written down:
/// Table I (f_n = 12 ... 20 Hz) and the Fig. 6 caption (30 Hz, no phase
/// margin printed). Each number carries exactly the digits the paper prints.
pub const PAPER_TABLE1: [PrintedRow; 6] = [
    printed(12.0, 65.0, 0.46, 1.18, 0.057, Some(49.1)),
    printed(14.0, 83.0, 0.76, 1.80, 0.067, Some(47.0)),
    printed(16.0, 103.0, 1.02, 2.56, 0.077, Some(43.6)),
    printed(18.0, 124.0, 1.26, 3.45, 0.087, Some(39.9)),
    printed(20.0, 148.0, 1.49, 4.48, 0.097, Some(36.4)),
    printed(30.0, 293.6, 2.49, 11.71, 0.146, None),
];

const fn printed(f_n: f64, k_q: f64, b_q: f64, k_t: f64, b_t: f64, pm: Option<f64>) -> PrintedRow {
    PrintedRow {
        f_n,
        k_q,
        b_q,
        k_t,
        b_t,
        phase_margin_deg: pm,
    }
}

/// The printed row for `f_n`, if the paper prints one.
pub fn paper_row(f_n: f64) -> Option<&'static PrintedRow> {
    PAPER_TABLE1.iter().find(|r| r.f_n == f_n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::poly::Poly;
    use crate::control::sea_loop::{LoopDynamics, SeaLoop};
    use nalgebra::DMatrix;

    /// E5 tolerance: 1 % of the printed value or half a unit of its last
    /// printed digit, whichever is larger (0.46 carries only +-0.005).
    fn tol(printed: f64, decimals: i32) -> f64 {
        (0.01 * printed.abs()).max(0.5 * 10f64.powi(-decimals))
    }

    #[test]
    fn e5_gains_match_table1() {
        let model = sea::Parameters::UT_SEA;
        let table1 = &PAPER_TABLE1[..5];
        assert_eq!(
            table1.iter().map(|r| r.f_n).collect::<Vec<_>>(),
            [12.0, 14.0, 16.0, 18.0, 20.0]
        );
        for p in table1 {
            let f = p.f_n;
            let g = critically_damped_gains(&model, f).unwrap();
            assert!(
                (g.k_q - p.k_q).abs() <= tol(p.k_q, 0),
                "{f} Hz K_q {}",
                g.k_q
            );
            assert!(
                (g.b_q - p.b_q).abs() <= tol(p.b_q, 2),
                "{f} Hz B_q {}",
                g.b_q
            );
            assert!(
                (g.k_t - p.k_t).abs() <= tol(p.k_t, 2),
                "{f} Hz K_t {}",
                g.k_t
            );
            assert!(
                (g.b_t - p.b_t).abs() <= tol(p.b_t, 3),
                "{f} Hz B_t {}",
                g.b_t
            );
        }
    }

    #[test]
    fn e5_gains_at_30_hz_match_fig6_caption() {
        // Fig. 6: K_q = 293.6, B_q = 2.49, K_t = 11.71, B_t = 0.146.
        let p = paper_row(30.0).unwrap();
        assert_eq!((p.k_q, p.b_q, p.k_t, p.b_t), (293.6, 2.49, 11.71, 0.146));
        let g = critically_damped_gains(&sea::Parameters::UT_SEA, 30.0).unwrap();
        assert!((g.k_q - p.k_q).abs() <= tol(p.k_q, 1));
        assert!((g.b_q - p.b_q).abs() <= tol(p.b_q, 2));
        assert!((g.k_t - p.k_t).abs() <= tol(p.k_t, 2));
        assert!((g.b_t - p.b_t).abs() <= tol(p.b_t, 3));
    }

    #[test]
    fn block_diagram_polynomial_is_critically_damped() {
        // Denominator of the delay- and filter-free S(14), expanded by
        // polynomial products from Fig. 3, equals I_m I_j / k (s + w_n)^4.
        let model = sea::Parameters::UT_SEA;
        let a = model.motor_inertia * model.joint_inertia / model.spring_stiffness;
        for f in [10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 30.0, 100.0] {
            let g = critically_damped_gains(&model, f).unwrap();
            let tf = SeaLoop::new(model, g, LoopDynamics::ideal()).closed_loop_without_delays();
            // The expansion carries an overall factor k (no 1/k anywhere).
            let den = tf.den.scale(1.0 / (model.spring_stiffness * a));
            let w = 2.0 * PI * f;
            let expected = Poly::new(vec![w, 1.0]).powi(4);
            assert_eq!(den.degree(), 4, "{f} Hz");
            for i in 0..=4 {
                let (c, e) = (den.coeff(i), expected.coeff(i));
                assert!((c - e).abs() <= 1e-9 * e.abs(), "{f} Hz s^{i}: {c} vs {e}");
            }
        }
    }

    /// Closed-loop A of the plant ODEs with the ideal control law, states (q_m, q_m', q_j, q_j').
    fn ode_state_matrix(m: &sea::Parameters, g: &Gains) -> DMatrix<f64> {
        let deriv = |x: [f64; 4]| -> [f64; 4] {
            let [qm, vm, qj, vj] = x;
            let tau_k = m.spring_stiffness * (qm - qj);
            let aj = (tau_k - m.joint_damping * vj) / m.joint_inertia;
            let tau_des = -g.k_q * qj - g.b_q * vj;
            let tau_des_dot = -g.k_q * vj - g.b_q * aj;
            let e = tau_des - tau_k;
            let e_dot = tau_des_dot - m.spring_stiffness * (vm - vj);
            let i_m = tau_des / m.current_gain + g.k_t * e + g.b_t * e_dot;
            let am = (m.current_gain * i_m - m.motor_damping * vm - tau_k) / m.motor_inertia;
            [vm, am, vj, aj]
        };
        let mut a = DMatrix::zeros(4, 4);
        for col in 0..4 {
            let mut x = [0.0; 4];
            x[col] = 1.0;
            for (row, v) in deriv(x).iter().enumerate() {
                a[(row, col)] = *v;
            }
        }
        a
    }

    #[test]
    fn plant_odes_have_quadruple_pole_at_minus_wn() {
        // Independent of the block diagram: det(sI - A) of the SeaPlant ODEs
        // of docs/model-reference.md under the control law equals
        // (s + w_n)^4 at sample points.
        let model = sea::Parameters::UT_SEA;
        for f in [12.0, 20.0, 30.0] {
            let g = critically_damped_gains(&model, f).unwrap();
            let a = ode_state_matrix(&model, &g);
            let w = 2.0 * PI * f;
            for x in [-3.0 * w, -w, 0.0, 0.5 * w, 2.0 * w] {
                let det = (DMatrix::identity(4, 4) * x - &a).determinant();
                let e = (x + w).powi(4);
                assert!(
                    (det - e).abs() <= 1e-9 * w.powi(4),
                    "{f} Hz at s={x}: {det} vs {e}"
                );
            }
        }
    }

    /// Newton's method on S(17) exactly as printed, unknowns (K_q, B_q, K_t, B_t).
    fn newton_s17(m: &sea::Parameters, f_n: f64, start: [f64; 4]) -> Option<[f64; 4]> {
        let (im, bm, k, ij, bj, be) = (
            m.motor_inertia,
            m.motor_damping,
            m.spring_stiffness,
            m.joint_inertia,
            m.joint_damping,
            m.current_gain,
        );
        let w = 2.0 * PI * f_n;
        let r = |x: &[f64; 4]| -> [f64; 4] {
            let [kq, bq, kt, bt] = *x;
            let d = im * ij;
            [
                (ij * bm + im * bj + ij * be * bt * k) / d / (4.0 * w) - 1.0,
                (k * (ij * (1.0 + be * kt) + im + be * bt * (bj + bq)) + bj * bm)
                    / d
                    / (6.0 * w * w)
                    - 1.0,
                (k * (bj + bq) * (1.0 + be * kt) + k * (bm + be * bt * kq)) / d / (4.0 * w.powi(3))
                    - 1.0,
                (1.0 + be * kt) * k * kq / d / w.powi(4) - 1.0,
            ]
        };
        let mut x = start;
        for _ in 0..100 {
            let f0 = r(&x);
            if f0.iter().all(|v| v.abs() < 1e-13) {
                return Some(x);
            }
            let mut jac = DMatrix::zeros(4, 4);
            for c in 0..4 {
                let h = 1e-7 * x[c].abs().max(1e-3);
                let (mut xp, mut xm) = (x, x);
                xp[c] += h;
                xm[c] -= h;
                let (fp, fm) = (r(&xp), r(&xm));
                for row in 0..4 {
                    jac[(row, c)] = (fp[row] - fm[row]) / (2.0 * h);
                }
            }
            let rhs = nalgebra::DVector::from_iterator(4, f0.iter().map(|v| -v));
            let dx = jac.lu().solve(&rhs)?;
            for c in 0..4 {
                x[c] += dx[c];
            }
        }
        None
    }

    fn newton_solutions(f_n: f64) -> Vec<[f64; 4]> {
        let model = sea::Parameters::UT_SEA;
        let mut sols: Vec<[f64; 4]> = Vec::new();
        for kq in [1.0, 30.0, 300.0, -30.0] {
            for bq in [-10.0, -0.5, 0.5, 5.0] {
                for kt in [-3.0, 0.5, 5.0] {
                    if let Some(x) = newton_s17(&model, f_n, [kq, bq, kt, 0.05]) {
                        if !sols.iter().any(|s| (s[0] - x[0]).abs() < 1e-6 * x[0].abs()) {
                            sols.push(x);
                        }
                    }
                }
            }
        }
        sols
    }

    #[test]
    fn closed_form_agrees_with_newton_on_printed_s17() {
        // The paper used fsolve; Newton from many starts must find the
        // closed-form solution as the only all-positive one.
        for f in [12.0, 20.0] {
            let g = critically_damped_gains(&sea::Parameters::UT_SEA, f).unwrap();
            let positive: Vec<_> = newton_solutions(f)
                .into_iter()
                .filter(|x| x.iter().all(|v| *v > 0.0))
                .collect();
            assert_eq!(positive.len(), 1, "{f} Hz");
            let x = positive[0];
            for (a, b) in x.iter().zip([g.k_q, g.b_q, g.k_t, g.b_t]) {
                assert!((a - b).abs() < 1e-8 * b.abs(), "{f} Hz: {a} vs {b}");
            }
        }
    }

    #[test]
    fn no_positive_gains_below_about_9_44_hz() {
        // Below ~9.4448 Hz the only candidate root needs B_q < 0; Newton on
        // the printed equations confirms every solution has a gain <= 0.
        let model = sea::Parameters::UT_SEA;
        for f in [9.0, 5.0, 1.0] {
            let sols = newton_solutions(f);
            assert!(!sols.is_empty());
            assert!(sols.iter().all(|x| x.iter().any(|v| *v <= 0.0)), "{f} Hz");
            let err = critically_damped_gains(&model, f).unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains(&format!("f_n = {f} Hz")), "{msg}");
            assert!(matches!(err, GainError::NoPositiveSolution { f_n, .. } if f_n == f));
        }
        assert!(critically_damped_gains(&model, 9.44).is_err());
        assert!(critically_damped_gains(&model, 9.45).is_ok());
        // Very low f_n: the s^3 row alone already forces B_t < 0.
        let msg = critically_damped_gains(&model, 0.5)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("f_n = 0.5 Hz") && msg.contains("B_t"), "{msg}");
        assert_eq!(
            critically_damped_gains(&model, 0.0),
            Err(GainError::InvalidFrequency { f_n: 0.0 })
        );
        assert!(critically_damped_gains(&model, f64::NAN).is_err());
    }

    #[test]
    fn extreme_models_give_finite_positive_gains_or_an_error() {
        // Every constant over the whole positive range, one at a time, at
        // extreme and ordinary f_n: never a panic, never a non-finite gain.
        let scales = [
            f64::MIN_POSITIVE,
            1e-300,
            1e-100,
            1e-10,
            1.0,
            1e10,
            1e100,
            1e300,
            f64::MAX,
        ];
        let frequencies = [f64::MIN_POSITIVE, 1e-3, 14.0, 1e6, 1e100, f64::MAX];
        let (mut ok, mut refused) = (0, 0);
        for field in 0..6 {
            for &x in &scales {
                let mut m = sea::Parameters::UT_SEA;
                *[
                    &mut m.motor_inertia,
                    &mut m.motor_damping,
                    &mut m.spring_stiffness,
                    &mut m.joint_inertia,
                    &mut m.joint_damping,
                    &mut m.current_gain,
                ][field] = x;
                for &f in &frequencies {
                    match critically_damped_gains(&m, f) {
                        Ok(g) => {
                            ok += 1;
                            for v in [g.k_q, g.b_q, g.k_t, g.b_t] {
                                assert!(v > 0.0 && v.is_finite(), "{m:?} at {f} Hz: {g:?}");
                            }
                        }
                        Err(_) => refused += 1,
                    }
                }
            }
        }
        assert!(ok > 0 && refused > 0, "{ok} designed, {refused} refused");
    }

    #[test]
    fn gain_scale_keeps_cascaded_products() {
        // S(18): K_ta K_qa = K_tn K_qn and B_ta B_qa = B_tn B_qn.
        let g = critically_damped_gains(&sea::Parameters::UT_SEA, 14.0).unwrap();
        let a = g.scaled(2.5);
        assert!((a.k_t - 2.5 * g.k_t).abs() < 1e-12 && (a.b_q - g.b_q / 2.5).abs() < 1e-12);
        assert!((a.k_t * a.k_q - g.k_t * g.k_q).abs() < 1e-9);
        assert!((a.b_t * a.b_q - g.b_t * g.b_q).abs() < 1e-12);
    }
}

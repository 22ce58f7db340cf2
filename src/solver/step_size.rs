//! The error norm and step-size factors both integrators share (the
//! standard controller of Hairer, Norsett & Wanner, I, II.4), for a method
//! whose error estimate is of order `q`: factors go with err^(-1/q).

use super::Tolerances;

/// Weighted RMS of the local error estimate, 1 at the tolerance:
/// sqrt(mean((error_i / (atol_i + rtol max(|y0_i|, |y1_i|)))^2)).
pub(crate) fn error_norm<const N: usize>(
    tol: &Tolerances<N>,
    y0: &[f64; N],
    y1: &[f64; N],
    error: impl Fn(usize) -> f64,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let scale = tol.atol[i] + tol.rtol * y0[i].abs().max(y1[i].abs());
        let r = error(i) / scale;
        sum += r * r;
    }
    (sum / N as f64).sqrt()
}

/// Factor for the next step after an accepted one (err <= 1), at most `max`.
pub(crate) fn grow(err: f64, exponent: f64, max: f64) -> f64 {
    if err == 0.0 {
        max
    } else {
        (0.9 * err.powf(exponent)).clamp(0.2, max)
    }
}

/// Factor for the retry after a rejected step (err > 1 or not finite).
pub(crate) fn shrink(err: f64, exponent: f64) -> f64 {
    if err.is_finite() {
        (0.9 * err.powf(exponent)).clamp(0.1, 0.9)
    } else {
        0.1
    }
}

//! The exact zero-order-hold step of a linear plant x' = A x + B u with u
//! held over the step: x(t + h) = Phi x(t) + Gamma u, from Van Loan's
//! exp([A B; 0 0] h) = [Phi Gamma; 0 I]. nalgebra's exp is the scaled Padé
//! approximant of Al-Mohy and Higham (2009), accurate to a few ulps of
//! |Phi| for these well-conditioned plants, and exact for nilpotent A.

use nalgebra::{DimMin, SMatrix, SVector};

/// Phi and Gamma of one parameter set `P` and step size.
#[derive(Debug, Clone, PartialEq)]
pub struct StepMap<P, const N: usize, const M: usize> {
    parameters: P,
    h: f64,
    phi: SMatrix<f64, N, N>,
    gamma: SMatrix<f64, N, M>,
}

impl<P: PartialEq + Copy, const N: usize, const M: usize> StepMap<P, N, M> {
    /// The map of A, B over a step of `h` seconds, built for `parameters`.
    /// `S` = N + M (stable Rust cannot write the sum in the type).
    pub fn new<const S: usize>(
        parameters: P,
        h: f64,
        a: &SMatrix<f64, N, N>,
        b: &SMatrix<f64, N, M>,
    ) -> Self
    where
        nalgebra::Const<S>: DimMin<nalgebra::Const<S>, Output = nalgebra::Const<S>>,
    {
        assert_eq!(S, N + M, "StepMap::new::<S>: S must be N + M");
        let mut m = SMatrix::<f64, S, S>::zeros();
        m.fixed_view_mut::<N, N>(0, 0).copy_from(&(a * h));
        m.fixed_view_mut::<N, M>(0, N).copy_from(&(b * h));
        let e = m.exp();
        StepMap {
            parameters,
            h,
            phi: e.fixed_view::<N, N>(0, 0).into_owned(),
            gamma: e.fixed_view::<N, M>(0, N).into_owned(),
        }
    }

    /// Built for exactly these parameters and this step (bitwise: a map
    /// reused for a slightly different step would make a restored FMU
    /// state, which rebuilds its map, continue differently).
    pub fn is_for(&self, p: &P, h: f64) -> bool {
        self.h.to_bits() == h.to_bits() && self.parameters == *p
    }

    /// `cache` when it was built for `p` and `h`, else a new map from `build`
    /// stored there: a model keeps one and rebuilds it only when the step
    /// size or a parameter changes.
    pub fn cached<'a>(
        cache: &'a mut Option<Self>,
        p: &P,
        h: f64,
        build: impl FnOnce() -> Self,
    ) -> &'a Self {
        if !cache.as_ref().is_some_and(|m| m.is_for(p, h)) {
            *cache = Some(build());
        }
        cache.as_ref().expect("built above")
    }

    pub fn advance(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        self.phi * x + self.gamma * u
    }
}

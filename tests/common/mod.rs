//! Helpers shared by the integration tests: drive a model in-process
//! through the same runtime the C ABI uses, addressing variables by name.
#![allow(dead_code)]

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, FmuModel, Instance};

pub struct Sim<M: FmuModel> {
    pub inst: Box<Instance<M>>,
    pub time: f64,
}

pub fn vr<M: FmuModel>(name: &str) -> u32 {
    M::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", M::NAME))
        .value_reference
}

impl<M: FmuModel> Sim<M> {
    /// Instantiate, apply parameters, initialise.
    pub fn new(params: &[(&str, f64)]) -> Self {
        Self::try_new(params).expect("initialisation")
    }

    pub fn try_new(params: &[(&str, f64)]) -> Result<Self, String> {
        Self::with_tolerance(params, None)
    }

    /// As `try_new`, passing a relative tolerance to fmi2SetupExperiment.
    pub fn with_tolerance(params: &[(&str, f64)], tolerance: Option<f64>) -> Result<Self, String> {
        let mut inst = Instance::<M>::in_process("test");
        inst.setup_experiment(tolerance, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        for (name, value) in params {
            inst.set(BaseType::Real, &[vr::<M>(name)], |_| Value::Real(*value))
                .map_err(|e| e.message)?;
        }
        inst.exit_initialization_mode().map_err(|e| e.message)?;
        Ok(Sim { inst, time: 0.0 })
    }

    pub fn set(&mut self, name: &str, value: f64) {
        self.inst
            .set(BaseType::Real, &[vr::<M>(name)], |_| Value::Real(value))
            .unwrap();
    }

    pub fn get(&mut self, name: &str) -> f64 {
        let mut out = f64::NAN;
        self.inst
            .get(BaseType::Real, &[vr::<M>(name)], |_, v| {
                if let Value::Real(x) = v {
                    out = x
                }
            })
            .unwrap();
        out
    }

    pub fn step(&mut self, h: f64) {
        self.inst.do_step(self.time, h).unwrap();
        self.time += h;
    }

    /// Step until `t_end` (communication step `h`), calling `each` after every step.
    pub fn run_until(&mut self, t_end: f64, h: f64, mut each: impl FnMut(&mut Self)) {
        let n = ((t_end - self.time) / h).round() as usize;
        for _ in 0..n {
            self.step(h);
            each(self);
        }
    }
}

/// Inputs set by name before one step.
pub type StepInputs = Vec<(&'static str, f64)>;

/// Step `s` to `t_end` in steps of `h`, setting `inputs(t)` before each
/// step; `sample(s)` at the start and after every step.
pub fn record<M: FmuModel, S>(
    s: &mut Sim<M>,
    t_end: f64,
    h: f64,
    mut inputs: impl FnMut(f64) -> StepInputs,
    sample: impl Fn(&mut Sim<M>) -> S,
) -> Vec<S> {
    let mut out = vec![sample(s)];
    let n = ((t_end - s.time) / h).round() as usize;
    for _ in 0..n {
        for (name, x) in inputs(s.time) {
            s.set(name, x);
        }
        s.step(h);
        out.push(sample(s));
    }
    out
}

/// Rows (scenario, step, N outputs) of a recorded-trajectory CSV with one
/// header line, as tests/data/*_before_*.csv hold them.
pub fn recorded_rows<const N: usize>(csv: &str) -> Vec<(String, usize, [f64; N])> {
    csv.lines()
        .skip(1)
        .map(|line| {
            let cols: Vec<&str> = line.split(',').collect();
            let mut y = [0.0; N];
            for (i, c) in cols[2..].iter().enumerate() {
                y[i] = c.parse().unwrap();
            }
            (cols[0].to_string(), cols[1].parse().unwrap(), y)
        })
        .collect()
}

/// Position, velocity and acceleration of z in m z'' + b z' + k z = u for
/// a unit step of u at t = 0 from rest (a mass or, with m an inertia, a
/// rotational load), written out from the textbook solution; zero before
/// the step; at t = 0 the acceleration just after the step, 1/m.
pub fn mass_spring_damper_step(m: f64, b: f64, k: f64, t: f64) -> [f64; 3] {
    if t < 0.0 {
        return [0.0, 0.0, 0.0];
    }
    if k == 0.0 && b == 0.0 {
        return [t * t / (2.0 * m), t / m, 1.0 / m];
    }
    if k == 0.0 {
        // m v' = 1 - b v: v = (1 - e^(-t/T))/b, T = m/b.
        let tau = m / b;
        let e = (-t / tau).exp();
        return [(t - tau * (1.0 - e)) / b, (1.0 - e) / b, e / m];
    }
    let wn = (k / m).sqrt();
    let zeta = b / (2.0 * (k * m).sqrt());
    assert!(zeta < 1.0, "underdamped cases only");
    let sigma = zeta * wn;
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let (s, c) = (wd * t).sin_cos();
    let e = (-sigma * t).exp();
    [
        (1.0 - e * (c + sigma / wd * s)) / k,
        e * wn * wn / wd * s / k,
        e * wn * wn / wd * (wd * c - sigma * s) / k,
    ]
}

/// Assert `got` is within `rel` of `want`, relative to `want`, naming `what`.
pub fn close(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: {got} vs {want} (relative error {:.2e})",
        (got - want).abs() / want.abs()
    );
}

/// Bisection for f(x) = 0 on [lo, hi] (f changes sign there).
pub fn solve(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let f_lo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (f_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// HydraulicActuator's documented defaults (docs/model-reference.md), restated
/// so the tests do not read them from the model.
pub mod hydraulic_defaults {
    pub const D_P: f64 = 0.016;
    pub const D_R: f64 = 0.010;
    pub const L: f64 = 0.08;
    pub const V0: f64 = 1.0e-6;
    pub const BETA: f64 = 1.3e9;
    pub const P_S: f64 = 16e6;
    pub const Q_N: f64 = 4.1667e-5;
    pub const DP_N: f64 = 3.5e6;
}

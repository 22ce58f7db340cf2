//! Metrics of a recorded run, one number each, for sweeps:
//! `--metric [NAME=]KIND(SIGNAL[,REFERENCE])`.
//!
//! | KIND | value |
//! |---|---|
//! | `final(y)` | y at the stop time |
//! | `peak(y)` | largest \|y\| |
//! | `max(y)`, `min(y)` | largest, smallest y |
//! | `overshoot(y[,r])` | largest excursion beyond the target T, as a fraction of the step d = T - y(start); 0 if none |
//! | `rise_time(y[,r])` | time from the first sample at 10 % of the step to the first at 90 % |
//! | `settling_time(y[,r])` | time from the step until y stays within 2 % of \|d\| of T: the sample after the last one outside the band; the run's length after the step if the last sample is outside |
//! | `settled(y[,r])` | 1 if the last sample is inside that band, else 0 |
//! | `rms_error(y,r)` | root mean square of y - r over every sample |
//!
//! The target T is the reference's final value when a reference is given,
//! else y's own final value; the step happens at the first sample where
//! the reference differs from its initial value (the start time without a
//! reference, or when it never changes). Times are the communication
//! points; no interpolation between samples. NaN where a metric has no
//! value (no step, never reaching 10 % or 90 %).

use anyhow::{anyhow, bail, Result};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Final,
    Peak,
    Max,
    Min,
    Overshoot,
    RiseTime,
    SettlingTime,
    Settled,
    RmsError,
}

const KINDS: [(&str, Kind); 9] = [
    ("final", Kind::Final),
    ("peak", Kind::Peak),
    ("max", Kind::Max),
    ("min", Kind::Min),
    ("overshoot", Kind::Overshoot),
    ("rise_time", Kind::RiseTime),
    ("settling_time", Kind::SettlingTime),
    ("settled", Kind::Settled),
    ("rms_error", Kind::RmsError),
];

/// Half-width of the settling band, as a fraction of the step.
pub const SETTLING_BAND: f64 = 0.02;

impl Kind {
    fn name(self) -> &'static str {
        KINDS
            .iter()
            .find(|(_, k)| *k == self)
            .map(|(n, _)| *n)
            .unwrap_or("?")
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct MetricSpec {
    /// The CSV column.
    pub name: String,
    pub kind: Kind,
    pub signal: String,
    pub reference: Option<String>,
}

/// `[NAME=]KIND(SIGNAL[,REFERENCE])`.
pub fn parse(text: &str) -> Result<MetricSpec> {
    let t = text.trim();
    let (name, expr) = match t.split_once('=') {
        Some((n, e)) if !n.contains('(') => (Some(n.trim().to_string()), e.trim()),
        _ => (None, t),
    };
    let usage = || {
        let kinds: Vec<&str> = KINDS.iter().map(|(n, _)| *n).collect();
        anyhow!(
            "--metric {text}: expected [NAME=]KIND(SIGNAL[,REFERENCE]) with KIND one of {}",
            kinds.join(", ")
        )
    };
    let (kind, args) = expr.split_once('(').ok_or_else(usage)?;
    let args = args.strip_suffix(')').ok_or_else(usage)?;
    let kind = KINDS
        .iter()
        .find(|(n, _)| *n == kind.trim())
        .map(|(_, k)| *k)
        .ok_or_else(usage)?;
    let args: Vec<String> = args.split(',').map(|a| a.trim().to_string()).collect();
    if args.iter().any(|a| a.is_empty()) {
        return Err(usage());
    }
    let (signal, reference) = match (kind, args.as_slice()) {
        (Kind::Final | Kind::Peak | Kind::Max | Kind::Min, [y]) => (y.clone(), None),
        (Kind::RmsError, [y, r]) => (y.clone(), Some(r.clone())),
        (Kind::RmsError, _) => bail!("--metric {text}: rms_error takes two signals"),
        (Kind::Overshoot | Kind::RiseTime | Kind::SettlingTime | Kind::Settled, [y]) => {
            (y.clone(), None)
        }
        (Kind::Overshoot | Kind::RiseTime | Kind::SettlingTime | Kind::Settled, [y, r]) => {
            (y.clone(), Some(r.clone()))
        }
        (k, _) => bail!(
            "--metric {text}: {} takes {}",
            k.name(),
            if matches!(k, Kind::Final | Kind::Peak | Kind::Max | Kind::Min) {
                "one signal"
            } else {
                "a signal and optionally a reference"
            }
        ),
    };
    let name = match name {
        Some(n) if n.is_empty() => bail!("--metric {text}: empty NAME before '='"),
        Some(n) => n,
        None => match (kind, &reference) {
            (Kind::RmsError, Some(r)) => format!("rms_error_{signal}_{r}"),
            _ => format!("{}_{signal}", kind.name()),
        },
    };
    Ok(MetricSpec {
        name,
        kind,
        signal,
        reference,
    })
}

/// Target, initial value, step and step time of a step response.
struct Step {
    target: f64,
    step: f64,
    at: f64,
}

fn step_of(t: &[f64], y: &[f64], r: Option<&[f64]>) -> Step {
    let target = match r {
        Some(r) => r[r.len() - 1],
        None => y[y.len() - 1],
    };
    let at = r
        .and_then(|r| r.iter().position(|&v| v != r[0]))
        .map(|k| t[k])
        .unwrap_or(t[0]);
    Step {
        target,
        step: target - y[0],
        at,
    }
}

/// Metric `kind` of signal `y` (and reference `r`) sampled at times `t`.
pub fn compute(kind: Kind, t: &[f64], y: &[f64], r: Option<&[f64]>) -> f64 {
    if y.is_empty() || t.len() != y.len() || r.is_some_and(|r| r.len() != y.len()) {
        return f64::NAN;
    }
    let fold = |init: f64, f: fn(f64, f64) -> f64, g: fn(f64) -> f64| {
        y.iter().map(|&v| g(v)).fold(init, f)
    };
    match kind {
        Kind::Final => y[y.len() - 1],
        Kind::Peak => fold(0.0, f64::max, f64::abs),
        Kind::Max => fold(f64::NEG_INFINITY, f64::max, |v| v),
        Kind::Min => fold(f64::INFINITY, f64::min, |v| v),
        Kind::RmsError => {
            let Some(r) = r else { return f64::NAN };
            let sum: f64 = y.iter().zip(r).map(|(a, b)| (a - b) * (a - b)).sum();
            (sum / y.len() as f64).sqrt()
        }
        Kind::Overshoot | Kind::RiseTime | Kind::SettlingTime | Kind::Settled => {
            let s = step_of(t, y, r);
            if s.step == 0.0 || !s.step.is_finite() {
                return f64::NAN;
            }
            let y0 = y[0];
            match kind {
                Kind::Overshoot => y
                    .iter()
                    .map(|&v| (v - s.target) / s.step)
                    .fold(0.0, f64::max),
                Kind::RiseTime => {
                    let first = |p: f64| y.iter().position(|&v| (v - y0) / s.step >= p);
                    match (first(0.1), first(0.9)) {
                        (Some(a), Some(b)) => t[b] - t[a],
                        _ => f64::NAN,
                    }
                }
                Kind::SettlingTime => {
                    let band = SETTLING_BAND * s.step.abs();
                    // NaN is outside the band.
                    let inside = |v: f64| (v - s.target).abs() <= band;
                    let outside = y.iter().rposition(|&v| !inside(v));
                    let settled_at = match outside {
                        None => t[0],
                        Some(k) if k + 1 == y.len() => t[k],
                        Some(k) => t[k + 1],
                    };
                    (settled_at - s.at).max(0.0)
                }
                _ => {
                    let band = SETTLING_BAND * s.step.abs();
                    let last = y[y.len() - 1];
                    if (last - s.target).abs() <= band {
                        1.0
                    } else {
                        0.0
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_names_kinds_and_signals() {
        let m = parse("ts=settling_time(plant.force, reference.signal)").unwrap();
        assert_eq!(m.name, "ts");
        assert_eq!(m.kind, Kind::SettlingTime);
        assert_eq!(m.signal, "plant.force");
        assert_eq!(m.reference.as_deref(), Some("reference.signal"));
        assert_eq!(parse("peak(plant.force)").unwrap().name, "peak_plant.force");
        assert_eq!(
            parse("rms_error(a.x,b.y)").unwrap().name,
            "rms_error_a.x_b.y"
        );
        for bad in [
            "overshoot",
            "wobble(a.x)",
            "final(a.x,b.y)",
            "rms_error(a.x)",
            "=max(a.x)",
            "max()",
        ] {
            assert!(parse(bad).is_err(), "{bad}");
        }
        let e = format!("{}", parse("wobble(a.x)").unwrap_err());
        assert!(e.contains("settling_time"), "{e}");
    }

    #[test]
    fn metrics_of_a_known_step_response() {
        // Step of 100 at t = 0.01 (the reference changes there).
        let t = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06];
        let r = [0.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0];
        let y = [0.0, 0.0, 50.0, 110.0, 101.0, 100.0, 100.0];
        let m = |k| compute(k, &t, &y, Some(&r));
        assert!((m(Kind::Overshoot) - 0.1).abs() < 1e-12);
        // 10 % first reached at 0.02 (50), 90 % at 0.03 (110).
        assert!((m(Kind::RiseTime) - 0.01).abs() < 1e-12);
        // Last outside the 2 band: 0.03 (110); settled from 0.04, 0.03 after the step.
        assert!((m(Kind::SettlingTime) - 0.03).abs() < 1e-12);
        assert_eq!(m(Kind::Settled), 1.0);
        assert_eq!(m(Kind::Final), 100.0);
        assert_eq!(m(Kind::Max), 110.0);
        assert_eq!(m(Kind::Min), 0.0);
        let y2 = [0.0, 0.0, 50.0, 110.0, 101.0, 100.0, 97.0];
        let s = compute(Kind::SettlingTime, &t, &y2, Some(&r));
        assert!(
            (s - 0.05).abs() < 1e-12,
            "never settled: the run after the step, {s}"
        );
        assert_eq!(compute(Kind::Settled, &t, &y2, Some(&r)), 0.0);
        let e = compute(Kind::RmsError, &t, &y, Some(&r));
        let expected = ((100.0f64.powi(2) + 50.0f64.powi(2) + 10.0f64.powi(2) + 1.0) / 7.0).sqrt();
        assert!((e - expected).abs() < 1e-12);
        // Against its own final value; no step at all gives NaN.
        assert!((compute(Kind::Overshoot, &t, &y, None) - 0.1).abs() < 1e-12);
        assert!(compute(Kind::Overshoot, &t, &[1.0; 7], None).is_nan());
        assert_eq!(
            compute(Kind::Peak, &t, &[0.0, -3.0, 2.0, 0.0, 0.0, 0.0, 0.0], None),
            3.0
        );
    }
}

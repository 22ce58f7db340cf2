//! The designs of a sweep: which variables vary and the value each takes
//! in each design, as a full grid of `--vary` lists and ranges, or as a
//! Latin hypercube of `--samples` points over `--vary` ranges.
//!
//! `--vary comp.var=0,0.5,1` (a list; enumerations by item name) or
//! `--vary comp.var=START:STOP:COUNT` (COUNT evenly spaced values, both
//! ends included); several variables before the `=`, comma separated, take
//! the same value in every design (`plant.load_mass,ctrl.load_mass=25,50`).
//! The grid is the product of the `--vary` options, the first outermost.
//! With `--samples N --seed S` every `--vary` is a range `LO:HI` and the
//! designs are a Latin hypercube: each variable's range cut into N equal
//! strata, each stratum used once, in an order and at a point inside it
//! drawn from ChaCha8 seeded with S (the same N and S give the same
//! designs on every machine).

use anyhow::{anyhow, bail, Context, Result};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};

use super::model_info::{VarInfo, VarType};
use super::system::System;
use super::values::Value;

/// One varied variable.
#[derive(Debug, Clone)]
pub struct Column {
    /// As given: component.variable.
    pub path: String,
    pub slave: usize,
    pub var: VarInfo,
}

#[derive(Debug, Clone, PartialEq)]
enum Spec {
    List(Vec<String>),
    Range {
        lo: f64,
        hi: f64,
        count: Option<usize>,
    },
}

/// One `--vary`: the variables (tied together) and their values.
#[derive(Debug, Clone, PartialEq)]
struct Vary {
    paths: Vec<String>,
    spec: Spec,
}

fn parse_vary(text: &str) -> Result<Vary> {
    let (lhs, rhs) = text
        .split_once('=')
        .ok_or_else(|| anyhow!("expected component.variable=VALUES"))?;
    let paths: Vec<String> = lhs.split(',').map(|p| p.trim().to_string()).collect();
    if paths.iter().any(|p| p.is_empty()) {
        bail!("empty variable name before '='");
    }
    let rhs = rhs.trim();
    let spec = if rhs.contains(':') {
        let parts: Vec<&str> = rhs.split(':').map(str::trim).collect();
        let num = |s: &str| -> Result<f64> {
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => bail!("{s:?} is not a finite number"),
            }
        };
        match parts.as_slice() {
            [lo, hi] => Spec::Range {
                lo: num(lo)?,
                hi: num(hi)?,
                count: None,
            },
            [lo, hi, n] => {
                let count: usize = n
                    .parse()
                    .ok()
                    .filter(|&c| c >= 1)
                    .ok_or_else(|| anyhow!("count {n:?} is not a whole number >= 1"))?;
                Spec::Range {
                    lo: num(lo)?,
                    hi: num(hi)?,
                    count: Some(count),
                }
            }
            _ => bail!("a range is START:STOP:COUNT (or LO:HI with --samples)"),
        }
    } else {
        let values: Vec<String> = rhs.split(',').map(|v| v.trim().to_string()).collect();
        if values.iter().any(|v| v.is_empty()) {
            bail!("empty value in the list {rhs:?}");
        }
        Spec::List(values)
    };
    Ok(Vary { paths, spec })
}

/// Every design of a sweep, in order; `rows[d][c]` is column `c`'s value.
#[derive(Debug, Clone)]
pub struct Designs {
    pub columns: Vec<Column>,
    pub rows: Vec<Vec<Value>>,
    /// "grid 3 x 3", "Latin hypercube of 100 (seed 1)".
    pub description: String,
    /// Designs per level of the outermost factor (1 for a Latin
    /// hypercube): blocks of this many share the outer values.
    pub block: usize,
    /// Lines for the user: the copies varied with the plant parameters.
    pub notes: Vec<String>,
}

/// `x` as a value of `var` (Real, or an Integer that `x` must equal).
fn number_value(var: &VarInfo, x: f64) -> Result<Value> {
    match var.ty {
        VarType::Real => Ok(Value::Real(x)),
        VarType::Integer => {
            let r = x.round();
            if (x - r).abs() > 1e-9 * x.abs().max(1.0) || r.abs() > i32::MAX as f64 {
                bail!("{x} is not an integer");
            }
            Ok(Value::Integer(r as i32))
        }
        _ => bail!(
            "a range needs a Real or Integer variable ({} is {}); give a list of values",
            var.name,
            var.describe()
        ),
    }
}

/// `count` evenly spaced values from `lo` to `hi`, both exactly included.
pub fn linspace(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![lo];
    }
    (0..count)
        .map(|i| {
            if i == count - 1 {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (count - 1) as f64
            }
        })
        .collect()
}

/// A Latin hypercube of `n` points in [0, 1)^dims: for each dimension in
/// turn, a shuffled order of the strata, then one uniform offset per point.
pub fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut points = vec![vec![0.0; dims]; n];
    for d in 0..dims {
        let mut strata: Vec<usize> = (0..n).collect();
        strata.shuffle(&mut rng);
        for (point, stratum) in points.iter_mut().zip(strata) {
            let u: f64 = rng.random();
            point[d] = (stratum as f64 + u) / n as f64;
        }
    }
    points
}

/// The controllers' copies of the plant parameters among `cols` vary with
/// them (a column each, with a line saying so); a copy varied without its
/// plant parameter is warned about. `--model-error` skips both.
fn tie_copies(sys: &System, text: &str, cols: &mut Vec<Column>, notes: &mut Vec<String>) {
    let mut added = Vec::new();
    for c in cols.clone() {
        for (slave, var) in sys.copies_of(c.slave, c.var.vr) {
            if !cols.iter().any(|k| k.slave == *slave && k.var.vr == var.vr) {
                let path = sys.path(*slave, var);
                added.push(path.clone());
                cols.push(Column {
                    path,
                    slave: *slave,
                    var: var.clone(),
                });
            }
        }
    }
    if !added.is_empty() {
        notes.push(format!(
            "--vary {text}: also varies {} (the controller's copy; --model-error varies only what --vary names)",
            added.join(", ")
        ));
    }
    for c in cols.iter() {
        if let Some((slave, var)) = sys.original_of(c.slave, c.var.vr) {
            if !cols.iter().any(|k| k.slave == *slave && k.var.vr == var.vr) {
                notes.push(format!(
                    "warning: --vary {text}: the controller's model of {} varies but the plant's value does not \
                     (name both before '=' to tie them; --model-error silences this for a model-error study)",
                    sys.path(*slave, var)
                ));
            }
        }
    }
}

/// The designs asked for by `--vary` (and `--samples`, `--seed`).
pub fn build(sys: &System, vary: &[String], samples: Option<usize>, seed: u64) -> Result<Designs> {
    if vary.is_empty() {
        bail!("nothing to sweep: give at least one --vary component.variable=VALUES");
    }
    let mut factors = Vec::new();
    let mut columns: Vec<Column> = Vec::new();
    let mut notes = Vec::new();
    for text in vary {
        let v = parse_vary(text).with_context(|| format!("--vary {text}"))?;
        let mut cols = Vec::new();
        for path in &v.paths {
            let (slave, var) = sys
                .settable(path)
                .with_context(|| format!("--vary {text}"))?;
            if columns
                .iter()
                .chain(cols.iter())
                .any(|c: &Column| c.slave == slave && c.var.vr == var.vr && c.var.ty == var.ty)
            {
                bail!("--vary {text}: {path} is varied twice");
            }
            cols.push(Column {
                path: path.clone(),
                slave,
                var,
            });
        }
        if !sys.model_error {
            tie_copies(sys, text, &mut cols, &mut notes);
        }
        columns.extend(cols.iter().cloned());
        factors.push((text, v, cols));
    }
    match samples {
        None => {
            // Levels of each factor: one value per tied column.
            let mut levels: Vec<Vec<Vec<Value>>> = Vec::new();
            let mut sizes = Vec::new();
            for (text, v, cols) in &factors {
                let context = || format!("--vary {text}");
                let per_level: Vec<Vec<Value>> = match &v.spec {
                    Spec::List(items) => items
                        .iter()
                        .map(|item| {
                            cols.iter()
                                .map(|c| sys.parse_value(c.slave, &c.var, item))
                                .collect::<Result<Vec<_>>>()
                        })
                        .collect::<Result<_>>()
                        .with_context(context)?,
                    Spec::Range { lo, hi, count } => {
                        let Some(count) = count else {
                            bail!("--vary {text}: a grid range needs a count (START:STOP:COUNT); LO:HI is for --samples");
                        };
                        linspace(*lo, *hi, *count)
                            .into_iter()
                            .map(|x| {
                                cols.iter()
                                    .map(|c| number_value(&c.var, x))
                                    .collect::<Result<Vec<_>>>()
                            })
                            .collect::<Result<_>>()
                            .with_context(context)?
                    }
                };
                sizes.push(per_level.len().to_string());
                levels.push(per_level);
            }
            // The product, first factor outermost.
            let mut rows: Vec<Vec<Value>> = vec![Vec::new()];
            for factor in &levels {
                let mut next = Vec::with_capacity(rows.len() * factor.len());
                for row in &rows {
                    for level in factor {
                        let mut r = row.clone();
                        r.extend(level.iter().copied());
                        next.push(r);
                    }
                }
                rows = next;
            }
            let block = rows.len() / levels[0].len().max(1);
            Ok(Designs {
                notes: std::mem::take(&mut notes),
                columns,
                rows,
                description: format!("grid {}", sizes.join(" x ")),
                block: block.max(1),
            })
        }
        Some(n) => {
            if n == 0 {
                bail!("--samples must be at least 1");
            }
            let mut ranges = Vec::new();
            for (text, v, cols) in &factors {
                let Spec::Range { lo, hi, count } = v.spec else {
                    bail!("--vary {text}: with --samples every --vary is a range LO:HI");
                };
                if count.is_some() {
                    bail!("--vary {text}: with --samples a range is LO:HI (no count; the number of designs is --samples)");
                }
                if hi < lo {
                    bail!("--vary {text}: the range {lo}:{hi} is empty (HI < LO)");
                }
                for c in cols {
                    if !matches!(c.var.ty, VarType::Real | VarType::Integer) {
                        bail!(
                            "--vary {text}: {} is {}; a Latin hypercube samples Real and Integer variables",
                            c.path,
                            c.var.describe()
                        );
                    }
                }
                ranges.push((lo, hi, cols.clone()));
            }
            let points = latin_hypercube(n, ranges.len(), seed);
            let rows = points
                .iter()
                .map(|p| {
                    let mut row = Vec::new();
                    for (u, (lo, hi, cols)) in p.iter().zip(&ranges) {
                        let x = lo + (hi - lo) * u;
                        for c in cols {
                            row.push(match c.var.ty {
                                VarType::Integer => Value::Integer(x.round() as i32),
                                _ => Value::Real(x),
                            });
                        }
                    }
                    row
                })
                .collect();
            Ok(Designs {
                notes: std::mem::take(&mut notes),
                columns,
                rows,
                description: format!("Latin hypercube of {n} (seed {seed})"),
                block: 1,
            })
        }
    }
}

/// A design's value as its CSV column shows it: the shortest decimal that
/// reads back as the same number, or the enumeration item's name.
pub fn value_text(var: &VarInfo, value: &Value) -> String {
    match (var.ty, value) {
        (VarType::Enumeration, Value::Integer(v)) => var
            .items
            .iter()
            .find(|(_, x)| x == v)
            .map(|(n, _)| n.clone())
            .unwrap_or_else(|| v.to_string()),
        (_, Value::Boolean(b)) => b.to_string(),
        (_, v) => v.csv(),
    }
}

/// `START:END` (design indices, END excluded) within `0..n`.
pub fn parse_range(text: &str, n: usize) -> Result<std::ops::Range<usize>> {
    let (a, b) = text
        .split_once(':')
        .ok_or_else(|| anyhow!("--range {text}: expected START:END"))?;
    let parse = |s: &str| -> Result<usize> {
        s.trim()
            .parse()
            .map_err(|_| anyhow!("--range {text}: {s:?} is not a design index"))
    };
    let (a, b) = (parse(a)?, parse(b)?);
    if a > b || b > n {
        bail!("--range {text}: needs 0 <= START <= END <= {n} (the number of designs)");
    }
    Ok(a..b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_lists_ranges_and_tied_variables() {
        assert_eq!(
            parse_vary("ctrl.k=0, 0.5,1").unwrap(),
            Vary {
                paths: vec!["ctrl.k".into()],
                spec: Spec::List(vec!["0".into(), "0.5".into(), "1".into()])
            }
        );
        assert_eq!(
            parse_vary("a.x,b.y=-1:2:4").unwrap(),
            Vary {
                paths: vec!["a.x".into(), "b.y".into()],
                spec: Spec::Range {
                    lo: -1.0,
                    hi: 2.0,
                    count: Some(4)
                }
            }
        );
        assert!(parse_vary("a.x").is_err());
        assert!(parse_vary("a.x=1:2:0").is_err());
        assert!(parse_vary("a.x=1:b").is_err());
        assert!(parse_vary("a.x=1,,2").is_err());
    }

    #[test]
    fn linspace_includes_both_ends_exactly() {
        let v = linspace(0.1, 0.7, 7);
        assert_eq!(v.len(), 7);
        assert_eq!(v[0], 0.1);
        assert_eq!(v[6], 0.7);
        assert!((v[3] - 0.4).abs() < 1e-15);
        assert_eq!(linspace(3.0, 5.0, 1), vec![3.0]);
    }

    #[test]
    fn latin_hypercube_uses_every_stratum_once_and_is_seeded() {
        let n = 50;
        let p = latin_hypercube(n, 3, 7);
        assert_eq!(p.len(), n);
        for d in 0..3 {
            let mut strata: Vec<usize> = p.iter().map(|x| (x[d] * n as f64) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>());
        }
        assert_eq!(p, latin_hypercube(n, 3, 7));
        assert_ne!(p, latin_hypercube(n, 3, 8));
    }
}

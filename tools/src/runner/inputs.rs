//! `--input FILE.csv`: inputs driven from a time series. The first column
//! is `time` [s], strictly increasing; every other column names an
//! unconnected Real input `component.variable` (or `variable` for a single
//! FMU). At each communication point the master sets every such input to
//! the file's value at that time: linear interpolation between the two
//! rows around it, or the last row at or before it (`hold`); a time that
//! equals a row's (to 1e-10 relative, the rounding of printed times) takes
//! that row's value exactly, so a recorded run replays bit for bit.

use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};

use super::model_info::{VarInfo, VarType};
use super::system::System;
use super::values::Value;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Interpolation {
    /// Straight line between the rows around the time.
    Linear,
    /// The last row at or before the time (zero-order hold).
    Hold,
}

pub struct Inputs {
    /// (slave, input, column header)
    columns: Vec<(usize, VarInfo, String)>,
    time: Vec<f64>,
    /// One vector per column.
    data: Vec<Vec<f64>>,
    pub interpolation: Interpolation,
    origin: String,
}

/// `a` and `b` are the same time up to the rounding of printed times.
fn same_time(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-10 * a.abs().max(b.abs())
}

impl Inputs {
    /// Read `path` and resolve its columns against `sys`.
    pub fn read(path: &Path, sys: &System, interpolation: Interpolation) -> Result<Inputs> {
        let origin = format!("--input {}", path.display());
        let file = std::fs::File::open(path)
            .with_context(|| format!("{origin}: cannot open {}", path.display()))?;
        Self::from_reader(file, &origin, sys, interpolation)
    }

    pub fn from_reader(
        reader: impl std::io::Read,
        origin: &str,
        sys: &System,
        interpolation: Interpolation,
    ) -> Result<Inputs> {
        let mut csv = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_reader(reader);
        let header = csv
            .headers()
            .map_err(|e| anyhow!("{origin}: cannot read the header: {e}"))?
            .clone();
        match header.get(0) {
            Some("time") => {}
            Some(other) => bail!("{origin}: the first column must be time, found {other:?}"),
            None => bail!("{origin}: empty file"),
        }
        if header.len() < 2 {
            bail!("{origin}: no input columns after time");
        }
        let mut columns: Vec<(usize, VarInfo, String)> = Vec::new();
        for name in header.iter().skip(1) {
            let (i, var) = sys
                .resolve(name)
                .with_context(|| format!("{origin}: column {name:?} names no input"))?;
            let label = sys.slaves[i].label();
            if var.causality != "input" {
                bail!(
                    "{origin}: column {name:?} names no input: {} of {label} is {}",
                    var.name,
                    var.describe()
                );
            }
            if var.ty != VarType::Real {
                bail!("{origin}: column {name:?}: only Real inputs can be driven from a file (it is {})", var.describe());
            }
            if let Some(l) = sys.driver_of(i, var.vr) {
                bail!(
                    "{origin}: column {name:?}: the input is driven by {}.{} in the system",
                    sys.slaves[l.from.0].name,
                    l.from.1.name
                );
            }
            if columns.iter().any(|(j, v, _)| *j == i && v.vr == var.vr) {
                bail!("{origin}: column {name:?} appears twice");
            }
            columns.push((i, var.clone(), name.to_string()));
        }
        let mut time: Vec<f64> = Vec::new();
        let mut data: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
        for (k, record) in csv.records().enumerate() {
            let row = k + 2; // the header is line 1
            let record = record.map_err(|e| anyhow!("{origin}: line {row}: {e}"))?;
            let number = |j: usize| -> Result<f64> {
                let text = record.get(j).unwrap_or("");
                match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => bail!(
                        "{origin}: line {row}, column {}: {text:?} is not a finite number",
                        header.get(j).unwrap_or("?")
                    ),
                }
            };
            let t = number(0)?;
            if let Some(&prev) = time.last() {
                if t <= prev {
                    bail!("{origin}: the time column is not increasing at line {row} (t = {t} s after {prev} s)");
                }
            }
            time.push(t);
            for (j, column) in data.iter_mut().enumerate() {
                column.push(number(j + 1)?);
            }
        }
        if time.is_empty() {
            bail!("{origin}: no data rows");
        }
        Ok(Inputs {
            columns,
            time,
            data,
            interpolation,
            origin: origin.to_string(),
        })
    }

    /// The file must cover [start, stop].
    pub fn check_covers(&self, start: f64, stop: f64) -> Result<()> {
        let (first, last) = (self.time[0], self.time[self.time.len() - 1]);
        let covers_start = first <= start || same_time(first, start);
        let covers_stop = last >= stop || same_time(last, stop);
        if !(covers_start && covers_stop) {
            bail!(
                "{}: the data from {first} s to {last} s does not cover the run from {start} s to {stop} s",
                self.origin
            );
        }
        Ok(())
    }

    /// The number of input columns.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// Column `j`'s value at time `t` (inside the covered interval).
    pub fn value(&self, j: usize, t: f64) -> f64 {
        let ts = &self.time;
        let y = &self.data[j];
        // First row after t (rows equal to t up to rounding count as at or before).
        let after = ts.partition_point(|&x| x <= t || same_time(x, t));
        if after == 0 {
            return y[0];
        }
        let i = after - 1;
        if same_time(ts[i], t) || after == ts.len() || self.interpolation == Interpolation::Hold {
            return y[i];
        }
        let w = (t - ts[i]) / (ts[i + 1] - ts[i]);
        y[i] + w * (y[i + 1] - y[i])
    }

    /// Set every column's input to its value at `t`.
    pub fn apply(&self, sys: &mut System, t: f64) -> Result<()> {
        for (j, (i, var, _)) in self.columns.iter().enumerate() {
            sys.slaves[*i].set(var, Value::Real(self.value(j, t)), t)?;
        }
        Ok(())
    }

    /// The values set at the start time, as (slave, variable, value), for
    /// sweeps that key an FMU's initial state on everything set before
    /// initialisation.
    pub fn at(&self, t: f64) -> Vec<(usize, u32, Value)> {
        self.columns
            .iter()
            .enumerate()
            .map(|(j, (i, var, _))| (*i, var.vr, Value::Real(self.value(j, t))))
            .collect()
    }

    pub fn describe(&self) -> String {
        let names: Vec<&str> = self.columns.iter().map(|c| c.2.as_str()).collect();
        format!(
            "{} from {} ({} rows, {} interpolation)",
            names.join(", "),
            self.origin.trim_start_matches("--input "),
            self.time.len(),
            match self.interpolation {
                Interpolation::Linear => "linear",
                Interpolation::Hold => "hold",
            }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(interpolation: Interpolation) -> Inputs {
        Inputs {
            columns: Vec::new(),
            time: vec![0.0, 0.1, 0.3],
            data: vec![vec![1.0, 3.0, -1.0]],
            interpolation,
            origin: "test".into(),
        }
    }

    #[test]
    fn linear_and_hold_between_rows_and_exact_on_them() {
        let lin = table(Interpolation::Linear);
        assert_eq!(lin.value(0, 0.0), 1.0);
        assert!((lin.value(0, 0.05) - 2.0).abs() < 1e-15);
        assert!((lin.value(0, 0.2) - 1.0).abs() < 1e-15);
        assert_eq!(lin.value(0, 0.3), -1.0);
        // A time that differs from a row's by rounding takes the row's value.
        assert_eq!(lin.value(0, 0.1 + 1e-17), 3.0);
        assert_eq!(lin.value(0, 3.0 * 0.1), -1.0);
        let hold = table(Interpolation::Hold);
        assert_eq!(hold.value(0, 0.05), 1.0);
        assert_eq!(hold.value(0, 0.0999999), 1.0);
        assert_eq!(hold.value(0, 0.1), 3.0);
        assert_eq!(hold.value(0, 0.29), 3.0);
        assert!(hold.check_covers(0.0, 0.3).is_ok());
        let e = format!("{}", hold.check_covers(0.0, 0.5).unwrap_err());
        assert!(
            e.contains("does not cover the run from 0 s to 0.5 s"),
            "{e}"
        );
    }
}

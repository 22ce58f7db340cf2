//! Values that go into an FMU variable: from `--set` text and from SSV
//! parameter values, checked against the variable's type, causality and unit.

use anyhow::{bail, Result};

use super::model_info::{VarInfo, VarType};
use super::ssd::SsvValue;
use super::units;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    /// Integer and Enumeration (both go through fmi2SetInteger).
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// CSV text: the shortest decimal that reads back as the same number.
    pub fn csv(&self) -> String {
        match self {
            Value::Real(v) => fmi2_export::format_real(*v),
            Value::Integer(v) => v.to_string(),
            Value::Boolean(v) => (*v as i32).to_string(),
        }
    }
}

fn enumeration_item(var: &VarInfo, text: &str) -> Result<i32> {
    if let Some((_, v)) = var.items.iter().find(|(name, _)| name == text) {
        return Ok(*v);
    }
    let names: Vec<String> = var
        .items
        .iter()
        .map(|(n, v)| format!("{n} ({v})"))
        .collect();
    match text.parse::<i32>() {
        Ok(v) if var.items.iter().any(|(_, x)| *x == v) => Ok(v),
        _ => bail!("{text:?} is not one of its items: {}", names.join(", ")),
    }
}

/// `text` as a value of `var`; a Real may carry a unit (`160 bar`).
pub fn parse(var: &VarInfo, text: &str) -> Result<Value> {
    let t = text.trim();
    Ok(match var.ty {
        VarType::Real => match units::split(t) {
            (number, Some(unit)) => Value::Real(units::convert(var, number, unit)?),
            _ => match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Value::Real(v),
                _ => bail!("{t:?} is not a finite number"),
            },
        },
        VarType::Integer => match t.parse::<i32>() {
            Ok(v) => Value::Integer(v),
            Err(_) => bail!("{t:?} is not an integer"),
        },
        VarType::Boolean => match t {
            "true" | "1" => Value::Boolean(true),
            "false" | "0" => Value::Boolean(false),
            _ => bail!("{t:?} is not true or false"),
        },
        VarType::Enumeration => Value::Integer(enumeration_item(var, t)?),
        VarType::String => bail!("String variables are not supported"),
    })
}

/// An SSV parameter value for `var`; units must agree (no conversion).
pub fn from_ssv(var: &VarInfo, value: &SsvValue) -> Result<Value> {
    Ok(match (var.ty, value) {
        (VarType::Real, SsvValue::Real(v, unit)) => {
            if let (Some(u), Some(fmu)) = (unit, &var.unit) {
                if u != fmu {
                    bail!("value in {u} but the FMU's unit is {fmu} (no unit conversion)");
                }
            }
            Value::Real(*v)
        }
        (VarType::Integer, SsvValue::Integer(v)) => Value::Integer(*v),
        (VarType::Boolean, SsvValue::Boolean(v)) => Value::Boolean(*v),
        (VarType::Enumeration, SsvValue::Enumeration(item)) => {
            Value::Integer(enumeration_item(var, item)?)
        }
        (VarType::Enumeration, SsvValue::Integer(v)) => {
            Value::Integer(enumeration_item(var, &v.to_string())?)
        }
        (ty, v) => bail!("{v:?} does not fit a {ty:?} variable"),
    })
}

/// Only parameters and inputs take values from the master.
pub fn check_settable(var: &VarInfo) -> Result<()> {
    if !matches!(var.causality.as_str(), "parameter" | "input") {
        bail!(
            "{} is {}; only parameters and inputs can be set",
            var.name,
            var.describe()
        );
    }
    if var.variability == "constant" {
        bail!("{} is a constant", var.name);
    }
    Ok(())
}

/// The closest of `names` to `wanted`, if it is close (a typo).
pub fn suggestion<'a>(wanted: &str, names: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    names
        .map(|n| (edit_distance(wanted, n), n))
        .filter(|(d, n)| *d <= 2.max(n.len() / 4))
        .min_by_key(|(d, _)| *d)
        .map(|(_, n)| n)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + (ca != *cb) as usize).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(ty: VarType) -> VarInfo {
        VarInfo {
            name: "x".into(),
            vr: 0,
            causality: "parameter".into(),
            variability: "fixed".into(),
            ty,
            unit: Some("Hz".into()),
            display_units: Vec::new(),
            items: vec![("step".into(), 1), ("ramp".into(), 2)],
        }
    }

    #[test]
    fn parses_by_type_and_explains_refusals() {
        assert_eq!(parse(&var(VarType::Real), "16").unwrap(), Value::Real(16.0));
        assert!(format!("{}", parse(&var(VarType::Real), "abc").unwrap_err()).contains("finite"));
        assert!(parse(&var(VarType::Real), "inf").is_err());
        let e = var(VarType::Enumeration);
        assert_eq!(parse(&e, "ramp").unwrap(), Value::Integer(2));
        assert_eq!(parse(&e, "1").unwrap(), Value::Integer(1));
        let msg = format!("{}", parse(&e, "sine").unwrap_err());
        assert!(msg.contains("step (1), ramp (2)"), "{msg}");
        assert_eq!(
            parse(&var(VarType::Boolean), "true").unwrap(),
            Value::Boolean(true)
        );
        let msg = format!(
            "{}",
            from_ssv(
                &var(VarType::Real),
                &SsvValue::Real(1.0, Some("rad".into()))
            )
            .unwrap_err()
        );
        assert!(msg.contains("no unit conversion"), "{msg}");
    }

    #[test]
    fn suggests_close_names_only() {
        let names = ["natural_frequency", "gain_scale"];
        assert_eq!(
            suggestion("natural_frequncy", names.into_iter()),
            Some("natural_frequency")
        );
        assert_eq!(suggestion("zzz", names.into_iter()), None);
    }
}

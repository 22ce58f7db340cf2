//! Real values given with a unit (`--set "plant.supply_pressure=160 bar"`):
//! the variable's own unit, or one of the display units its unit declares
//! in modelDescription.xml (FMI 2.0: `display = factor * value + offset`).
//! The conversion is exact on the decimal texts, rounded once to the
//! nearest double: "160 bar" gives 16e6 itself, where 160 / 1e-5 in
//! floating point gives 15999999.999999998.

use anyhow::{bail, Result};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};

use super::model_info::VarInfo;

/// "160 bar" -> ("160", Some("bar")); "16e6" -> ("16e6", None); "5mm"
/// -> ("5", Some("mm")).
pub fn split(text: &str) -> (&str, Option<&str>) {
    let t = text.trim();
    if let Some((number, unit)) = t.split_once(char::is_whitespace) {
        return (number, Some(unit.trim()));
    }
    // The longest prefix that is a number; what follows is the unit.
    let end = (1..=t.len())
        .rev()
        .filter(|&i| t.is_char_boundary(i))
        .find(|&i| {
            t[..i].parse::<f64>().is_ok() && t[..i].bytes().all(|b| b"0123456789+-.eE".contains(&b))
        })
        .unwrap_or(t.len());
    if end == t.len() || end == 0 {
        (t, None)
    } else {
        (&t[..end], Some(t[end..].trim()))
    }
}

/// A decimal number's exact value: [+-]digits[.digits][(e|E)[+-]digits].
fn exact(text: &str) -> Option<BigRational> {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], text[i + 1..].parse::<i32>().ok()?),
        None => (text, 0),
    };
    let (negative, mantissa) = match mantissa.as_bytes().first()? {
        b'-' => (true, &mantissa[1..]),
        b'+' => (false, &mantissa[1..]),
        _ => (false, mantissa),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    if int.is_empty() && frac.is_empty()
        || !(int.bytes().chain(frac.bytes())).all(|b| b.is_ascii_digit())
    {
        return None;
    }
    let digits: BigInt = format!("{int}{frac}").parse().ok()?;
    let shift = exponent.checked_sub(i32::try_from(frac.len()).ok()?)?;
    let ten = BigInt::from(10);
    let scale = num_traits::pow(ten, shift.unsigned_abs() as usize);
    let value = if shift >= 0 {
        BigRational::from_integer(digits * scale)
    } else {
        BigRational::new(digits, scale)
    };
    Some(if negative { -value } else { value })
}

/// The names of the units `var` may be given in, for messages.
fn choices(var: &VarInfo) -> Vec<&str> {
    var.unit
        .iter()
        .map(String::as_str)
        .chain(var.display_units.iter().map(|d| d.name.as_str()))
        .collect()
}

/// `number` given in `unit`, as a value of `var` in its own unit.
pub fn convert(var: &VarInfo, number: &str, unit: &str) -> Result<f64> {
    let Some(own) = &var.unit else {
        bail!(
            "{} has no unit: give a plain number, not {unit:?}",
            var.name
        );
    };
    let plain = || -> Result<f64> {
        match number.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => bail!("{number:?} is not a finite number"),
        }
    };
    if unit == own {
        return plain();
    }
    let Some(display) = var.display_units.iter().find(|d| d.name == unit) else {
        bail!(
            "unknown unit {unit:?}: {} takes {}",
            var.name,
            choices(var).join(", ")
        );
    };
    plain()?;
    let bad = |what: &str| anyhow::anyhow!("display unit {unit}: {what} is not a decimal number");
    let x = exact(number).ok_or_else(|| anyhow::anyhow!("{number:?} is not a decimal number"))?;
    let factor = exact(&display.factor).ok_or_else(|| bad("factor"))?;
    let offset = exact(&display.offset).ok_or_else(|| bad("offset"))?;
    if factor.is_zero() {
        bail!("display unit {unit} has factor 0");
    }
    match ((x - offset) / factor).to_f64() {
        Some(v) if v.is_finite() => Ok(v),
        _ => bail!("{number} {unit} is out of the range of a double"),
    }
}

#[cfg(test)]
mod tests {
    use super::super::model_info::{DisplayUnit, VarType};
    use super::*;

    fn pressure() -> VarInfo {
        let unit = |name: &str, factor: &str, offset: &str| DisplayUnit {
            name: name.into(),
            factor: factor.into(),
            offset: offset.into(),
        };
        VarInfo {
            name: "supply_pressure".into(),
            vr: 0,
            causality: "input".into(),
            variability: "continuous".into(),
            ty: VarType::Real,
            unit: Some("Pa".into()),
            display_units: vec![
                unit("bar", "1e-5", "0"),
                unit("MPa", "1e-6", "0"),
                unit("degX", "2", "-10"),
            ],
            items: Vec::new(),
        }
    }

    #[test]
    fn splits_number_and_unit() {
        assert_eq!(split("160 bar"), ("160", Some("bar")));
        assert_eq!(split(" 5mm "), ("5", Some("mm")));
        assert_eq!(split("1.5e-3"), ("1.5e-3", None));
        assert_eq!(split("10 l/min"), ("10", Some("l/min")));
        assert_eq!(split("2e5Pa"), ("2e5", Some("Pa")));
        assert_eq!(split("abc"), ("abc", None));
    }

    #[test]
    fn converts_exactly_through_factor_and_offset() {
        let p = pressure();
        // The exact decimal quotient, where floating point is off by an ulp.
        assert_eq!(convert(&p, "160", "bar").unwrap(), 16e6);
        assert_ne!(160.0 / 1e-5, 16e6);
        assert_eq!(convert(&p, "35", "bar").unwrap(), 3.5e6);
        assert_eq!(convert(&p, "-2.5", "MPa").unwrap(), -2.5e6);
        assert_eq!(convert(&p, "1e7", "Pa").unwrap(), 1e7);
        // display = 2 value - 10: 0 displayed is 5 Pa.
        assert_eq!(convert(&p, "0", "degX").unwrap(), 5.0);
        // 10 l/min = 10 / 60000 m3/s, correctly rounded.
        let q = VarInfo {
            unit: Some("m3/s".into()),
            display_units: vec![DisplayUnit {
                name: "l/min".into(),
                factor: "60000".into(),
                offset: "0".into(),
            }],
            ..p.clone()
        };
        assert_eq!(convert(&q, "10", "l/min").unwrap(), 1.0 / 6000.0);
        let msg = format!("{}", convert(&p, "160", "psi").unwrap_err());
        assert!(
            msg.contains("supply_pressure takes Pa, bar, MPa, degX"),
            "{msg}"
        );
        assert!(convert(&p, "x", "bar").is_err());
        let none = VarInfo { unit: None, ..p };
        assert!(format!("{}", convert(&none, "1", "bar").unwrap_err()).contains("no unit"));
    }
}

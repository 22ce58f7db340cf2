//! The CSV text of `run`, written straight into a reused byte buffer: the
//! same text as `fmi2_export::format_real` (shortest round-trip digits,
//! plain between 1e-3 and 1e7, exponent form outside), from `zmij`'s
//! digits (shortest round-trip, as std's: the tests below compare the text)
//! without a String per value; times rounded to 13 significant digits as
//! `format!("{t:.12e}")` did, without formatting and parsing them.

use super::values::Value;

/// Shortest round-trip decimal of a finite, non-zero `v`: (negative,
/// digits without leading or trailing zeros, exponent) with
/// |v| = 0.d1d2... x 10^exponent.
struct Decimal {
    negative: bool,
    digits: [u8; 24],
    len: usize,
    exponent: i32,
}

impl Decimal {
    fn of(v: f64, buffer: &mut zmij::Buffer) -> Decimal {
        let text = buffer.format_finite(v).as_bytes();
        let (negative, text) = match text.first() {
            Some(b'-') => (true, &text[1..]),
            _ => (false, text),
        };
        let (mantissa, exp) = match text.iter().position(|&b| b == b'e') {
            Some(i) => (&text[..i], parse_exponent(&text[i + 1..])),
            None => (text, 0),
        };
        let mut d = Decimal {
            negative,
            digits: [0; 24],
            len: 0,
            exponent: exp,
        };
        // Digits before the point raise the exponent; leading zeros after
        // it lower it; trailing zeros ("100.0") are dropped below.
        let mut seen_point = false;
        for &b in mantissa {
            if b == b'.' {
                seen_point = true;
            } else if b == b'0' && d.len == 0 {
                d.exponent -= seen_point as i32;
            } else {
                d.digits[d.len] = b;
                d.len += 1;
                d.exponent += !seen_point as i32;
            }
        }
        while d.len > 1 && d.digits[d.len - 1] == b'0' {
            d.len -= 1;
        }
        d
    }

    /// Rounded to `n` significant digits, or None when the digits shown
    /// cannot decide it (a 5 followed by nothing: the double's exact value
    /// decides, see `write_time`).
    fn rounded(mut self, n: usize) -> Option<Decimal> {
        if self.len <= n {
            return Some(self);
        }
        let next = self.digits[n];
        if next == b'5' && self.len == n + 1 {
            return None;
        }
        self.len = n;
        if next >= b'5' {
            let mut i = n;
            loop {
                if i == 0 {
                    // 99..9 rounded up: 1 x 10^(exponent + 1).
                    self.digits[0] = b'1';
                    self.len = 1;
                    self.exponent += 1;
                    break;
                }
                i -= 1;
                if self.digits[i] == b'9' {
                    self.len = i;
                } else {
                    self.digits[i] += 1;
                    self.len = i + 1;
                    break;
                }
            }
        }
        while self.len > 1 && self.digits[self.len - 1] == b'0' {
            self.len -= 1;
        }
        Some(self)
    }

    /// As `format_real` lays it out: `{}` for 1e-3 <= |v| < 1e7, `{:e}`
    /// otherwise.
    fn write(&self, out: &mut Vec<u8>) {
        if self.negative {
            out.push(b'-');
        }
        let digits = &self.digits[..self.len];
        // |v| in [1e-3, 1e7) <=> exponent in [-2, 7].
        if (-2..=7).contains(&self.exponent) {
            if self.exponent <= 0 {
                out.extend_from_slice(b"0.");
                out.extend(std::iter::repeat_n(b'0', (-self.exponent) as usize));
                out.extend_from_slice(digits);
            } else {
                let e = self.exponent as usize;
                if digits.len() <= e {
                    out.extend_from_slice(digits);
                    out.extend(std::iter::repeat_n(b'0', e - digits.len()));
                } else {
                    out.extend_from_slice(&digits[..e]);
                    out.push(b'.');
                    out.extend_from_slice(&digits[e..]);
                }
            }
        } else {
            out.push(digits[0]);
            if digits.len() > 1 {
                out.push(b'.');
                out.extend_from_slice(&digits[1..]);
            }
            out.push(b'e');
            out.extend_from_slice(itoa::Buffer::new().format(self.exponent - 1).as_bytes());
        }
    }
}

/// "-7", "16" or (as zmij writes it) "+16".
fn parse_exponent(text: &[u8]) -> i32 {
    let (negative, digits) = match text.first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let e = digits
        .iter()
        .fold(0i32, |e, &b| e * 10 + i32::from(b - b'0'));
    if negative {
        -e
    } else {
        e
    }
}

/// Whether the exact value of a finite `v` has at most 18 significant
/// digits, so that it may lie halfway between two shortest decimals of 17
/// or fewer (2086845729129147.25, 0.5 ...): few fractional bits for its
/// size. Conservative: a lower bound of log10 |v|.
fn may_tie(v: f64) -> bool {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: over a thousand fractional bits.
        return false;
    }
    let mantissa = (bits & ((1 << 52) - 1)) | (1 << 52);
    // |v| = mantissa 2^e; fractional bits of the exact value:
    let e = biased - 1075;
    let fractional = -(e + mantissa.trailing_zeros() as i32);
    if fractional <= 0 {
        // An integer: its last digit is even or it has at most 16 digits.
        return false;
    }
    // floor((e + 52) log10 2) - 1 in integers (78913 / 2^18 = log10 2 to
    // 1e-6, exact floors for |e + 52| < 1650), without a libm call per value.
    let log10_lower = ((e + 52) * 78913).div_euclid(1 << 18) - 1;
    fractional + log10_lower < 18
}

/// Zero, infinities and NaN as `{}` prints them.
fn special(v: f64) -> Option<&'static [u8]> {
    if v == 0.0 {
        Some(if v.is_sign_negative() { b"-0" } else { b"0" })
    } else if v.is_nan() {
        Some(b"NaN")
    } else if v.is_infinite() {
        Some(if v > 0.0 { b"inf" } else { b"-inf" })
    } else {
        None
    }
}

/// Formats rows of a CSV into one buffer.
#[derive(Default)]
pub struct RowWriter {
    digits: zmij::Buffer,
    pub line: Vec<u8>,
    /// Per column: the last value and its text (a signal that holds its
    /// value is copied, not formatted again).
    held: Vec<Held>,
    /// floor(log10 |t|) of the last time written: the next is most likely
    /// of the same decade.
    time_exponent: Option<i32>,
}

/// 10^0 ..= 10^22, every one exact in a double.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Longer than any formatted number (`-2.2250738585072014e-308`: 24).
const HELD: usize = 32;

#[derive(Clone, Copy)]
struct Held {
    /// The value whose text is kept.
    bits: u64,
    /// 0: no text kept.
    len: u8,
    text: [u8; HELD],
    /// The column's last value, and whether there was one: a text is kept
    /// only once a value repeats (a signal that changes every row is not
    /// copied for nothing).
    last: u64,
    seen: bool,
}

impl RowWriter {
    /// Appends one line: the time, then each value after a comma, and a
    /// newline.
    pub fn row(&mut self, time: f64, values: &[Value]) {
        self.time(time);
        for (column, v) in values.iter().enumerate() {
            self.line.push(b',');
            self.value(column, v);
        }
        self.line.push(b'\n');
    }

    /// `v` as `fmi2_export::format_real(v)`.
    pub fn real(&mut self, v: f64) {
        if let Some(text) = special(v) {
            self.line.extend_from_slice(text);
            return;
        }
        let a = v.abs();
        if may_tie(v) {
            // Two shortest decimals may be equally close: ryu and zmij may
            // take the even last digit, std (and so every CSV before) the
            // upper one.
            use std::io::Write;
            let _ = if (1e-3..1e7).contains(&a) {
                write!(self.line, "{v}")
            } else {
                write!(self.line, "{v:e}")
            };
            return;
        }
        // Where zmij lays a number out as format_real does (decimals for
        // 1e-3 <= |v| < 1e7, `1.5e-7` below 1e-5), its text is taken as it
        // is, less the ".0" of whole numbers; elsewhere (`1e+16` for 1e16)
        // its digits are laid out again.
        if (1e-3..1e7).contains(&a) {
            let text = self.digits.format_finite(v).as_bytes();
            let text = text.strip_suffix(b".0").unwrap_or(text);
            self.line.extend_from_slice(text);
        } else if a < 1e-5 {
            self.line
                .extend_from_slice(self.digits.format_finite(v).as_bytes());
        } else {
            Decimal::of(v, &mut self.digits).write(&mut self.line);
        }
    }

    /// A communication time: rounded to 13 significant digits first, as
    /// `format_real(format!("{t:.12e}").parse())`, which drops the
    /// rounding noise of k h (0.049800000000000004) from the column.
    pub fn time(&mut self, t: f64) {
        if let Some(text) = special(t) {
            self.line.extend_from_slice(text);
            return;
        }
        if let Some(d) = self.time_by_scaling(t) {
            d.write(&mut self.line);
            return;
        }
        match Decimal::of(t, &mut self.digits).rounded(13) {
            Some(d) => d.write(&mut self.line),
            None => {
                // A tie in the shown digits: the exact binary value decides.
                let shown: f64 = format!("{t:.12e}").parse().unwrap_or(t);
                self.real(shown);
            }
        }
    }

    /// A finite, non-zero `t` rounded to 13 significant digits from one
    /// scaling, |t| 10^k in [1e12, 1e13) with an exact power of ten: the
    /// scaled value is within half an ulp (2^-10) of the exact product, so its nearest
    /// integer is the exact value's unless the fraction is near one half
    /// (None then, and for |t| outside 1e-10 ..= 1e12, where the power of
    /// ten is not exact: `time` formats those digits the long way).
    fn time_by_scaling(&mut self, t: f64) -> Option<Decimal> {
        let a = t.abs();
        let mut e = match self.time_exponent {
            Some(e) => e,
            None => a.log10().floor() as i32,
        };
        for _ in 0..3 {
            let k = 12 - e;
            let q = match usize::try_from(k) {
                Ok(k) if k < POW10.len() => a * POW10[k],
                Err(_) if -k < POW10.len() as i32 => a / POW10[(-k) as usize],
                _ => return None,
            };
            if q < 1e12 {
                e -= 1;
                continue;
            }
            if q >= 1e13 {
                e += 1;
                continue;
            }
            self.time_exponent = Some(e);
            // Integer conversions, not libm's trunc and round (calls on
            // baseline x86-64); q < 2^44, so q + 0.5 is exact.
            let whole = q as u64;
            if (q - whole as f64 - 0.5).abs() < 0.01 {
                return None;
            }
            let mut m = (q + 0.5) as u64;
            if m >= 10_000_000_000_000 {
                return None;
            }
            while m % 10 == 0 {
                m /= 10;
            }
            let mut d = Decimal {
                negative: t < 0.0,
                digits: [0; 24],
                len: 0,
                exponent: e + 1,
            };
            let mut text = itoa::Buffer::new();
            let text = text.format(m).as_bytes();
            d.digits[..text.len()].copy_from_slice(text);
            d.len = text.len();
            return Some(d);
        }
        None
    }

    /// Column `column`'s value.
    pub fn value(&mut self, column: usize, v: &Value) {
        let bits = match *v {
            Value::Real(x) => x.to_bits(),
            Value::Integer(x) => x as u64,
            Value::Boolean(b) => b as u64,
        };
        if self.held.len() <= column {
            let none = Held {
                bits: 0,
                len: 0,
                text: [0; HELD],
                last: 0,
                seen: false,
            };
            self.held.resize(column + 1, none);
        }
        let held = &self.held[column];
        let repeated = held.seen && held.last == bits;
        if held.len > 0 && held.bits == bits {
            // A copy of constant length (no memcpy call), cut to the text.
            let at = self.line.len();
            self.line.extend_from_slice(&held.text);
            self.line.truncate(at + held.len as usize);
            return;
        }
        let start = self.line.len();
        match *v {
            Value::Real(x) => self.real(x),
            Value::Integer(x) => self
                .line
                .extend_from_slice(itoa::Buffer::new().format(x).as_bytes()),
            Value::Boolean(b) => self.line.push(if b { b'1' } else { b'0' }),
        }
        let written = &self.line[start..];
        let held = &mut self.held[column];
        // NaN's bits may repeat with another payload: fine, the text is NaN.
        if repeated && written.len() <= HELD {
            held.text[..written.len()].copy_from_slice(written);
            held.len = written.len() as u8;
            held.bits = bits;
        }
        held.last = bits;
        held.seen = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn real(v: f64) -> String {
        let mut w = RowWriter::default();
        w.real(v);
        String::from_utf8(w.line).unwrap()
    }

    fn time(v: f64) -> String {
        let mut w = RowWriter::default();
        w.time(v);
        String::from_utf8(w.line).unwrap()
    }

    /// What `run` wrote before, through std's formatting and parsing.
    fn old_time(t: f64) -> String {
        fmi2_export::format_real(format!("{t:.12e}").parse().unwrap())
    }

    #[test]
    fn reals_read_as_format_real_writes_them() {
        let fixed = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.001,
            0.000999,
            1e7,
            9999999.0,
            9999999.5,
            1e-3,
            100.0,
            123456.789,
            1.5e-5,
            2.2250738585072014e-308,
            5e-324,
            f64::MAX,
            -1e22,
            1e21,
            0.3,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            16e6,
            4.1667e-5,
        ];
        for v in fixed {
            assert_eq!(real(v), fmi2_export::format_real(v), "{v:e}");
        }
        // Every magnitude: random bit patterns, and ties (an exact value
        // halfway between two shortest decimals, where ryu and std differ).
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..1_000_000 {
            let v = f64::from_bits(rng.random::<u64>());
            assert_eq!(real(v), fmi2_export::format_real(v), "{v:e}");
        }
        for v in [
            2_086_845_729_129_147.0 + 0.25,
            78_449_883_392_237.0 + 0.125,
            932_599_903_106.5 + 0.031_25,
            0.5,
            100.5,
        ] {
            assert!(may_tie(v), "{v}");
            assert_eq!(real(v), fmi2_export::format_real(v), "{v:e}");
        }
        assert!(!may_tie(0.1) && !may_tie(16e6) && !may_tie(1.6e7 + 1e-6));
        // Values of the magnitudes a run records.
        for _ in 0..200_000 {
            let v: f64 = rng.random_range(-1e4..1e4) * 10f64.powi(rng.random_range(-8..9));
            assert_eq!(real(v), fmi2_export::format_real(v), "{v:e}");
        }
    }

    #[test]
    fn times_read_as_the_rounded_text_of_before() {
        for (start, h) in [
            (0.0, 1e-4),
            (0.0, 1e-3),
            (0.0, 3e-4),
            (0.1, 1e-4),
            (0.0, 0.05),
            (-0.5, 0.1 / 3.0),
        ] {
            for k in 0..40_000 {
                let t = start + k as f64 * h;
                assert_eq!(time(t), old_time(t), "start {start}, h {h}, k {k}");
            }
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..100_000 {
            let t: f64 = rng.random_range(0.0..1e3) * 10f64.powi(rng.random_range(-6..4));
            assert_eq!(time(t), old_time(t), "{t:e}");
        }
        // One writer for a whole column, as a run uses it: the decade of
        // the last time is reused, across decades up and down.
        let mut w = RowWriter::default();
        for (start, h, n) in [
            (0.0, 1e-4, 200_000),
            (0.0, 7e-6, 20_000),
            (-2.0, 3e-3, 2_000),
        ] {
            for k in 0..n {
                let t = start + k as f64 * h;
                w.line.clear();
                w.time(t);
                assert_eq!(std::str::from_utf8(&w.line).unwrap(), old_time(t), "{t:e}");
            }
        }
        for _ in 0..100_000 {
            let t: f64 = rng.random_range(-1e3..1e3) * 10f64.powi(rng.random_range(-12..14));
            w.line.clear();
            w.time(t);
            assert_eq!(std::str::from_utf8(&w.line).unwrap(), old_time(t), "{t:e}");
        }
        // Carries through the rounding: 0.99999999999999994 -> 1.
        assert_eq!(time(0.999_999_999_999_999_9), "1");
        assert_eq!(time(9_999_999.999_999_999), old_time(9_999_999.999_999_999));
    }

    #[test]
    fn integer_floor_of_log10_of_powers_of_two() {
        for x in -1200i32..1200 {
            let float = (x as f64 * std::f64::consts::LOG10_2).floor() as i32;
            assert_eq!((x * 78913).div_euclid(1 << 18), float, "2^{x}");
        }
    }

    #[test]
    fn integers_and_booleans() {
        let mut w = RowWriter::default();
        w.value(0, &Value::Integer(-42));
        w.line.push(b',');
        w.value(1, &Value::Boolean(true));
        assert_eq!(w.line, b"-42,1");
    }

    #[test]
    fn a_held_value_is_written_as_before() {
        let mut w = RowWriter::default();
        // Held once, held long, changing, back to an old value.
        for v in [
            0.25, 0.25, -3.5e-9, -3.5e-9, -3.5e-9, 0.25, 0.25, 1e300, 1e300, 1e300, 7.0, 0.25,
            -3.5e-9,
        ] {
            w.line.clear();
            w.value(0, &Value::Real(v));
            assert_eq!(
                String::from_utf8(w.line.clone()).unwrap(),
                fmi2_export::format_real(v)
            );
        }
    }
}

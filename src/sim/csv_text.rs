//! The text of CSV cells, one rule for every table the crate writes (the series, `summary.csv`).
//!
//! Numbers ([`Number`]) read back to the identical `f64` in Rust, pandas (`read_csv`, with its
//! default or `float_precision="round_trip"` parser) and MATLAB (`readtable`, `str2double`):
//! * the shortest decimal that round-trips (Rust's `{}` and `{:e}` both write it);
//! * plain decimal for `1e-4 ≤ |x| < 1e16`, exponent form outside (`2.5e-7`, `1.5e20`): `{}`
//!   alone would write `5e-324` as 324 digits;
//! * `0` for both zeros (never `-0`: a negative zero is an artefact, not a measurement);
//! * `NaN`, `Inf`, `-Inf` for the non-finite values (the spelling both pandas and MATLAB read).
//!
//! Text cells are quoted as in RFC 4180 ([`quoted`]) only when they hold a comma, quote or line
//! break.

use std::borrow::Cow;
use std::fmt;

/// Smallest magnitude written as a plain decimal.
const PLAIN_MIN: f64 = 1e-4;

/// Magnitudes from here on are written in exponent form.
const PLAIN_END: f64 = 1e16;

/// An `f64` as a CSV cell (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let magnitude = x.abs();
        if x == 0.0 {
            f.write_str("0")
        } else if x.is_nan() {
            f.write_str("NaN")
        } else if x.is_infinite() {
            f.write_str(if x > 0.0 { "Inf" } else { "-Inf" })
        } else if (PLAIN_MIN..PLAIN_END).contains(&magnitude) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// RFC 4180: a cell with a comma, quote or line break in double quotes, quotes doubled.
pub fn quoted(cell: &str) -> Cow<'_, str> {
    if cell.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", cell.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(x: f64) -> String {
        Number(x).to_string()
    }

    #[test]
    fn numbers_are_short_plain_in_the_middle_and_exponents_outside() {
        assert_eq!(text(0.0), "0");
        assert_eq!(text(-0.0), "0");
        assert_eq!(text(1.0), "1");
        assert_eq!(text(-2.5), "-2.5");
        assert_eq!(text(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(text(1e-4), "0.0001");
        assert_eq!(text(9.99e-5), "9.99e-5");
        assert_eq!(text(5e-324), "5e-324");
        assert_eq!(text(1e15), "1000000000000000");
        assert_eq!(text(1e16), "1e16");
        assert_eq!(text(-1.5e300), "-1.5e300");
        assert_eq!(text(f64::NAN), "NaN");
        assert_eq!(text(f64::INFINITY), "Inf");
        assert_eq!(text(f64::NEG_INFINITY), "-Inf");
    }

    #[test]
    fn every_written_number_parses_back_to_the_same_bits() {
        // Awkward values of every magnitude, both signs, and the edges of the plain range.
        let mut xs = vec![
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::EPSILON,
            PLAIN_MIN,
            PLAIN_MIN.next_down(),
            PLAIN_END,
            PLAIN_END.next_down(),
            1.0 / 3.0,
        ];
        let mut x = 1.234_567_890_123_456_7e-300;
        while x < 1e300 {
            xs.push(x);
            x *= 7.389_056_098_930_65;
        }
        for x in xs.iter().flat_map(|&x| [x, -x]) {
            let back: f64 = text(x).parse().expect("a number");
            assert_eq!(back.to_bits(), x.to_bits(), "{x:e} written as {}", text(x));
        }
    }

    #[test]
    fn only_cells_that_need_it_are_quoted() {
        assert_eq!(quoted("plain"), "plain");
        assert_eq!(quoted("a,b"), "\"a,b\"");
        assert_eq!(quoted("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(quoted("two\nlines"), "\"two\nlines\"");
    }
}

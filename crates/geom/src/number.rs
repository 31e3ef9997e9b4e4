//! How messages write a number: [`ShortNumber`].
//!
//! Rust's `{}` writes an `f64` without an exponent, so `1e300` comes out as 301 digits, and the
//! number an error message names is often the absurd one at fault. `{:?}` has an exponent
//! but writes every whole number with `.0`, so a count reads `samples is 0.0`. Every crate of
//! the workspace writes the floats of its messages through [`ShortNumber`] (or with `{:?}`);
//! `cargo xtask tidy` checks the error enums.

use std::fmt;

/// An `f64` as a message writes it: as `{}` writes it (`3`, `-0.25`, `NaN`, `inf`) while that
/// is short, with an exponent (`1e300`, `2.5e-7`) where `{}` would write a run of zeros. Either
/// way the text reads back as the same number (both forms are Rust's shortest round trip).
///
/// The switch is where `{:?}` switches: magnitudes from `1e-4` up to but not including `1e16`
/// are written plainly.
///
/// ```
/// use uavplan_geom::ShortNumber;
///
/// assert_eq!(ShortNumber(-1.0).to_string(), "-1");
/// assert_eq!(ShortNumber(0.25).to_string(), "0.25");
/// assert_eq!(ShortNumber(1e300).to_string(), "1e300");
/// assert_eq!(ShortNumber(-2.5e-7).to_string(), "-2.5e-7");
/// assert_eq!(format!("speed {}", ShortNumber(f64::NAN)), "speed NaN");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShortNumber(pub f64);

impl fmt::Display for ShortNumber {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e16).contains(&x.abs()) {
            fmt::Display::fmt(&x, f)
        } else {
            fmt::LowerExp::fmt(&x, f)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn the_switch_is_at_the_ends_of_the_plain_range() {
        assert_eq!(ShortNumber(1e-4).to_string(), "0.0001");
        assert_eq!(ShortNumber(9.9e-5).to_string(), "9.9e-5");
        assert_eq!(
            ShortNumber(9_999_999_999_999_998.0).to_string(),
            "9999999999999998"
        );
        assert_eq!(ShortNumber(1e16).to_string(), "1e16");
        assert_eq!(ShortNumber(-0.0).to_string(), "-0");
        assert_eq!(ShortNumber(f64::NEG_INFINITY).to_string(), "-inf");
        assert_eq!(
            ShortNumber(f64::MIN_POSITIVE).to_string(),
            "2.2250738585072014e-308"
        );
    }

    #[test]
    fn a_width_is_honoured() {
        assert_eq!(format!("[{:>6}]", ShortNumber(2.5)), "[   2.5]");
        assert_eq!(format!("[{:>6}]", ShortNumber(1e20)), "[  1e20]");
    }

    proptest! {
        /// Any finite number reads back exactly, in at most 24 characters (the longest is a
        /// negative 17-digit mantissa with a three-digit exponent).
        #[test]
        fn every_finite_number_reads_back_and_is_short(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            prop_assume!(x.is_finite());
            let text = ShortNumber(x).to_string();
            prop_assert_eq!(text.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{}", text);
            prop_assert!(text.len() <= 24, "{} is {} characters", text, text.len());
        }

        /// A whole number of the plain range is written as an integer.
        #[test]
        fn whole_numbers_have_no_point(n in -1_000_000_000_000_i64..1_000_000_000_000) {
            prop_assert_eq!(ShortNumber(n as f64).to_string(), n.to_string());
        }
    }
}

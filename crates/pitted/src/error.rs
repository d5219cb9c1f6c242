//! The library's one error type: every rejected parameter names itself and its allowed range.

use std::fmt;

/// A rejected input. The message names the parameter and, for angles, gives the allowed range and the
/// offending value in degrees (the library takes radians; users think in degrees).
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A value outside its allowed range (or NaN / ±∞).
    OutOfRange {
        /// Parameter name, e.g. `"aperture"`.
        name: String,
        /// The offending value, already in the units of `range`.
        value: f64,
        /// The allowed range, human readable, e.g. `"(0°, 90°]"`.
        range: String,
        /// Unit suffix for `value` (`"°"` or empty).
        unit: &'static str,
    },
    /// The BRDF has no finite value at the requested geometry (MATH.md §9): e.g. both directions at
    /// the horizon, where it grows like 1/cos θ. Every evaluator reports this same error there.
    Diverges {
        /// Where and how it diverges.
        reason: String,
    },
    /// Any other invalid input (empty list, malformed file, ...).
    Invalid {
        /// What was invalid.
        name: String,
        /// Why.
        reason: String,
    },
}

impl Error {
    /// An [`Error::Invalid`].
    pub fn invalid(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Invalid {
            name: name.into(),
            reason: reason.into(),
        }
    }
    /// An [`Error::OutOfRange`] for a dimensionless value.
    pub fn out_of_range(name: impl Into<String>, value: f64, range: impl Into<String>) -> Self {
        Error::OutOfRange {
            name: name.into(),
            value,
            range: range.into(),
            unit: "",
        }
    }
}

/// A number for a message: at most 10 significant digits (so that 60° converted to radians and
/// back reads "60", not "59.99999999999999"), exponent notation below 10⁻⁶ and from 10¹⁵ on;
/// NaN and ±∞ as Rust prints them.
pub fn format_number(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let rounded: f64 = format!("{x:.9e}").parse().unwrap_or(x);
    if rounded.abs() < 1e-6 || rounded.abs() >= 1e15 {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::OutOfRange {
                name,
                value,
                range,
                unit,
            } => {
                let shown = format_number(*value);
                if value.is_finite() {
                    write!(f, "{name} must be in {range}, got {shown}{unit}")
                } else {
                    write!(f, "{name} must be a finite number in {range}, got {shown}")
                }
            }
            Error::Invalid { name, reason } => write!(f, "{name} {reason}"),
            Error::Diverges { reason } => write!(f, "the BRDF diverges: {reason}"),
        }
    }
}

impl std::error::Error for Error {}

/// Rejects NaN and ±∞.
pub(crate) fn check_finite(name: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            format!("must be a finite number, got {}", format_number(value)),
        ))
    }
}

/// Checks a dimensionless value in `[lo, hi]` (both closed).
pub(crate) fn check_unit_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<(), Error> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Error::out_of_range(name, value, format!("[{lo}, {hi}]")))
    }
}

/// Checks an angle (radians) in `[lo, hi]`, or `(lo, hi]` when `lo_closed` is false. The error reports
/// the value in degrees and the human-readable `range`.
pub(crate) fn check_angle(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    lo_closed: bool,
    range: &'static str,
) -> Result<(), Error> {
    let lo_ok = if lo_closed { value >= lo } else { value > lo };
    // Allow the upper end to be reached from degrees converted with rounding (90° → π/2 + 1 ulp).
    if value.is_finite() && lo_ok && value <= hi * (1.0 + 4.0 * f64::EPSILON) {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            name: name.to_string(),
            value: value.to_degrees(),
            range: range.to_string(),
            unit: "°",
        })
    }
}

//! Measured BRDF data: one list type, [`Measurement`], and readers for the formats the project
//! uses (MATH.md §7).
//!
//! - [`curet`]: the CUReT database, `abrdf.dat` + `table.txt` (61 samples × 205 geometries; negative
//!   values are missing measurements, skipped and counted).
//! - [`nist`]: the NIST sintered-PTFE goniometer data, with its own sign convention (θi negative,
//!   source on the φ = 180° side) converted to the library's (MATH.md §1).
//! - [`generic`]: a CSV `theta_i,phi_i,theta_o,phi_o,brdf[,weight]` in degrees, for a user's own
//!   measurements.
//!
//! All readers take paths and return [`crate::Error`]; a malformed file is reported as
//! `PATH line L, column C: ...`, with the line and the column (both counted from 1, the column in
//! characters) where the offending field starts.

pub mod curet;
pub mod generic;
pub mod nist;

use crate::error::Error;
use crate::geometry::Direction;
use std::path::Path;

/// One BRDF measurement in the library's conventions (MATH.md §1): `incident` points towards the
/// source, `exitant` towards the viewer (both away from the surface), `brdf` in sr⁻¹, and a
/// non-negative least-squares `weight` (1 unless the data says otherwise; 0 excludes the
/// measurement from a fit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Direction towards the source.
    pub incident: Direction,
    /// Direction towards the viewer.
    pub exitant: Direction,
    /// Measured BRDF, sr⁻¹.
    pub brdf: f64,
    /// Least-squares weight, finite and ≥ 0 (for known noise levels use 1/σ², σ in sr⁻¹).
    pub weight: f64,
}

impl Measurement {
    /// A validated measurement: `brdf` must be finite, `weight` finite and non-negative.
    pub fn new(
        incident: Direction,
        exitant: Direction,
        brdf: f64,
        weight: f64,
    ) -> Result<Measurement, Error> {
        if !brdf.is_finite() {
            return Err(Error::invalid(
                "brdf",
                format!("must be a finite number, got {brdf}"),
            ));
        }
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(Error::out_of_range("weight", weight, "[0, ∞) (finite)"));
        }
        Ok(Measurement {
            incident,
            exitant,
            brdf,
            weight,
        })
    }
}

/// The weighted mean of the measured BRDF values with positive weight, sr⁻¹:
/// `Σ w f / Σ w` (the plain mean when every weight is 1). `None` when no weight is positive.
pub fn weighted_mean_brdf(data: &[Measurement]) -> Option<f64> {
    let (mut sw, mut swf) = (0.0, 0.0);
    for m in data.iter().filter(|m| m.weight > 0.0) {
        sw += m.weight;
        swf += m.weight * m.brdf;
    }
    (sw > 0.0).then(|| swf / sw)
}

/// The angle (radians) between the exitant direction and the mirror direction of the incident one
/// about the mega-scale normal, `(−i_x, −i_y, i_z)`: 0 at the specular configuration.
pub fn specular_angle(measurement: &Measurement) -> f64 {
    let i = measurement.incident.vector();
    let mirror = crate::geometry::Vec3::new(-i.x, -i.y, i.z);
    measurement.exitant.vector().angle_to(mirror)
}

/// The measurements whose exitant direction lies at least `min_angle` (radians) from the
/// specular direction ([`specular_angle`]): a way to compare diffuse models on glossy samples
/// without letting a few specular highlights, which none of them describes, dominate the fit.
pub fn without_specular(data: &[Measurement], min_angle: f64) -> Vec<Measurement> {
    data.iter()
        .filter(|m| specular_angle(m) >= min_angle)
        .copied()
        .collect()
}

/// A field of a text line with the 1-based character column where it starts.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Field<'a> {
    pub text: &'a str,
    pub column: usize,
}

/// How the fields of a line are separated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Separator {
    /// Runs of spaces and tabs.
    Whitespace,
    /// Commas; spaces around a field are trimmed (the column is that of the first non-blank).
    Comma,
}

/// Splits `line` into fields, recording where each starts (characters, from 1).
pub(crate) fn split_fields(line: &str, separator: Separator) -> Vec<Field<'_>> {
    let mut fields = Vec::new();
    match separator {
        Separator::Whitespace => {
            let mut start: Option<(usize, usize)> = None; // (byte, column)
            for (column0, (byte, ch)) in line.char_indices().enumerate() {
                let blank = ch == ' ' || ch == '\t' || ch == '\r';
                match (blank, start) {
                    (false, None) => start = Some((byte, column0 + 1)),
                    (true, Some((b, c))) => {
                        fields.push(Field {
                            text: &line[b..byte],
                            column: c,
                        });
                        start = None;
                    }
                    _ => {}
                }
            }
            if let Some((b, c)) = start {
                fields.push(Field {
                    text: &line[b..],
                    column: c,
                });
            }
        }
        Separator::Comma => {
            fn push<'a>(
                line: &'a str,
                from: usize,
                to: usize,
                col: usize,
                out: &mut Vec<Field<'a>>,
            ) {
                let raw = &line[from..to];
                let lead = raw.len() - raw.trim_start().len();
                out.push(Field {
                    text: raw.trim(),
                    column: col + raw[..lead].chars().count(),
                });
            }
            let (mut start_byte, mut start_col) = (0, 1);
            for (column0, (byte, ch)) in line.char_indices().enumerate() {
                if ch == ',' {
                    push(line, start_byte, byte, start_col, &mut fields);
                    start_byte = byte + 1;
                    start_col = column0 + 2;
                }
            }
            push(line, start_byte, line.len(), start_col, &mut fields);
        }
    }
    fields
}

/// The error for a malformed file: `PATH line L, column C: reason`.
pub(crate) fn location_error(
    path: &Path,
    line: usize,
    column: usize,
    reason: impl Into<String>,
) -> Error {
    Error::invalid(
        format!("{} line {line}, column {column}:", path.display()),
        reason,
    )
}

/// The column just after the last character of `line` (where a missing field would start).
pub(crate) fn end_column(line: &str) -> usize {
    line.trim_end_matches(['\r', '\n']).chars().count() + 1
}

/// Parses a field as a finite number, naming `what` it is in the error.
pub(crate) fn parse_number(
    path: &Path,
    line: usize,
    field: Field<'_>,
    what: &str,
) -> Result<f64, Error> {
    match field.text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(location_error(
            path,
            line,
            field.column,
            format!("{what} must be a finite number, got {v}"),
        )),
        Err(_) => Err(location_error(
            path,
            line,
            field.column,
            format!("{what} '{}' is not a number", field.text),
        )),
    }
}

/// Parses a field as a positive integer, naming `what` it is in the error.
pub(crate) fn parse_index(
    path: &Path,
    line: usize,
    field: Field<'_>,
    what: &str,
) -> Result<u32, Error> {
    match field.text.parse::<u32>() {
        Ok(v) if v > 0 => Ok(v),
        _ => Err(location_error(
            path,
            line,
            field.column,
            format!("{what} '{}' is not a positive integer", field.text),
        )),
    }
}

/// Reads a whole text file, naming the file when it cannot be read.
pub(crate) fn read_text(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path)
        .map_err(|e| Error::invalid(path.display().to_string(), format!("cannot be read: {e}")))
}

/// Whether a line carries no data: blank, or a comment starting with `#`.
pub(crate) fn is_blank_or_comment(line: &str) -> bool {
    let t = line.trim();
    t.is_empty() || t.starts_with('#')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whitespace_fields_record_columns() {
        let f = split_fields("  12\t 0.5  abc\r", Separator::Whitespace);
        let got: Vec<(&str, usize)> = f.iter().map(|f| (f.text, f.column)).collect();
        assert_eq!(got, vec![("12", 3), ("0.5", 7), ("abc", 12)]);
    }

    #[test]
    fn comma_fields_record_columns_and_keep_empty_fields() {
        let f = split_fields("1, 2,,x ", Separator::Comma);
        let got: Vec<(&str, usize)> = f.iter().map(|f| (f.text, f.column)).collect();
        assert_eq!(got, vec![("1", 1), ("2", 4), ("", 6), ("x", 7)]);
        // columns count characters, not bytes
        let f = split_fields("θ,ab", Separator::Comma);
        assert_eq!(f[1].column, 3);
    }

    #[test]
    fn measurement_validation() {
        let d = Direction::NORMAL;
        assert!(Measurement::new(d, d, f64::NAN, 1.0).is_err());
        assert!(Measurement::new(d, d, 0.1, -1.0).is_err());
        assert!(Measurement::new(d, d, 0.1, f64::INFINITY).is_err());
        assert!(Measurement::new(d, d, 0.1, 0.0).is_ok());
    }

    #[test]
    fn specular_angle_is_zero_at_the_mirror_direction() {
        let i = Direction::new(0.5, 0.3).unwrap();
        let mirror = Direction::new(0.5, 0.3 + std::f64::consts::PI).unwrap();
        let m = Measurement::new(i, mirror, 0.1, 1.0).unwrap();
        assert!(specular_angle(&m) < 1e-12);
        // backscatter: the angle is θi + θo
        let back = Direction::new(0.2, 0.3).unwrap();
        let m2 = Measurement::new(i, back, 0.1, 1.0).unwrap();
        assert!((specular_angle(&m2) - 0.7).abs() < 1e-12);
        assert_eq!(without_specular(&[m, m2], 0.1), vec![m2]);
    }

    #[test]
    fn weighted_mean_ignores_zero_weights() {
        let d = Direction::NORMAL;
        let data = [
            Measurement::new(d, d, 1.0, 1.0).unwrap(),
            Measurement::new(d, d, 3.0, 3.0).unwrap(),
            Measurement::new(d, d, 100.0, 0.0).unwrap(),
        ];
        assert_eq!(weighted_mean_brdf(&data), Some(2.5));
        assert_eq!(weighted_mean_brdf(&data[2..]), None);
    }
}

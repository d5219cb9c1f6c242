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
///
/// With [`Separator::Comma`] a field may be quoted (`"a, b"`, RFC 4180): commas inside do not
/// separate, the field's text is what lies between the quotes (a doubled quote `""` is kept as
/// it is: no field the readers interpret contains one), and only blanks may follow the closing
/// quote. A quote does not continue onto the next line: a quote left open is an error, so that it
/// cannot swallow the following rows. Errors are `(column, reason)`.
pub(crate) fn split_fields(
    line: &str,
    separator: Separator,
) -> Result<Vec<Field<'_>>, (usize, String)> {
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
            let blank = |c: char| c == ' ' || c == '\t' || c == '\r';
            // (byte, char, column from 1)
            let chars: Vec<(usize, char, usize)> = line
                .char_indices()
                .enumerate()
                .map(|(k, (b, c))| (b, c, k + 1))
                .collect();
            let end_col = chars.len() + 1;
            let mut k = 0;
            loop {
                // leading blanks
                let field_start = k;
                while k < chars.len() && blank(chars[k].1) {
                    k += 1;
                }
                if k < chars.len() && chars[k].1 == '"' {
                    let quote_col = chars[k].2;
                    let inner = chars[k].0 + 1;
                    k += 1;
                    let close = loop {
                        match chars.get(k) {
                            None => {
                                return Err((
                                    quote_col,
                                    "unterminated quote (a quoted field must end on its line)"
                                        .to_string(),
                                ))
                            }
                            Some(&(_, '"', _)) if chars.get(k + 1).is_some_and(|c| c.1 == '"') => {
                                k += 2
                            }
                            Some(&(b, '"', _)) => break b,
                            Some(_) => k += 1,
                        }
                    };
                    k += 1;
                    while k < chars.len() && blank(chars[k].1) {
                        k += 1;
                    }
                    match chars.get(k) {
                        None | Some(&(_, ',', _)) => {}
                        Some(&(_, _, col)) => {
                            return Err((
                                col,
                                "unexpected text after a closing quote (a quote inside a quoted \
                                 field is written twice)"
                                    .to_string(),
                            ))
                        }
                    }
                    fields.push(Field {
                        text: &line[inner..close],
                        column: quote_col,
                    });
                } else {
                    let from = chars.get(field_start).map_or(line.len(), |c| c.0);
                    while k < chars.len() && chars[k].1 != ',' {
                        k += 1;
                    }
                    let to = chars.get(k).map_or(line.len(), |c| c.0);
                    let raw = &line[from..to];
                    let lead = raw.len() - raw.trim_start().len();
                    let column = chars.get(field_start).map_or(end_col, |c| c.2);
                    fields.push(Field {
                        text: raw.trim(),
                        column: column + raw[..lead].chars().count(),
                    });
                }
                // at a comma or the end
                if k >= chars.len() {
                    break;
                }
                k += 1;
            }
        }
    }
    Ok(fields)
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

/// Longest line the readers accept, bytes (without its line end): 1 MiB. A longer line is an
/// error, found after reading at most this much of it, so that memory stays bounded.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Opens a file for [`Lines`], naming the file when it cannot be opened.
pub(crate) fn open(path: &Path) -> Result<std::io::BufReader<std::fs::File>, Error> {
    std::fs::File::open(path)
        .map(std::io::BufReader::new)
        .map_err(|e| Error::invalid(path.display().to_string(), format!("cannot be read: {e}")))
}

/// The lines of a text source, numbered from 1 and without their line ends (`\n` or `\r\n`),
/// one at a time: a UTF-8 byte-order mark before the first is dropped; a line longer than
/// [`MAX_LINE_BYTES`] or not UTF-8 is an error naming the path and the line.
pub(crate) struct Lines<'p, R> {
    path: &'p Path,
    source: R,
    line_no: usize,
    buf: Vec<u8>,
    done: bool,
}

impl<'p, R: std::io::BufRead> Lines<'p, R> {
    /// The lines of `source`; `path` names it in errors.
    pub(crate) fn new(path: &'p Path, source: R) -> Self {
        Lines {
            path,
            source,
            line_no: 0,
            buf: Vec::new(),
            done: false,
        }
    }

    fn fail(&mut self, reason: String) -> Option<Result<(usize, String), Error>> {
        self.done = true;
        Some(Err(Error::invalid(
            format!("{} line {}:", self.path.display(), self.line_no),
            reason,
        )))
    }
}

impl<R: std::io::BufRead> Iterator for Lines<'_, R> {
    type Item = Result<(usize, String), Error>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        self.buf.clear();
        let mut ended = false;
        loop {
            let available = match self.source.fill_buf() {
                Ok(b) => b,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    // a read error (a folder, a vanished device) concerns the file, not a line
                    self.done = true;
                    return Some(Err(Error::invalid(
                        self.path.display().to_string(),
                        format!("cannot be read: {e}"),
                    )));
                }
            };
            if available.is_empty() {
                break;
            }
            let (take, newline) = match available.iter().position(|&b| b == b'\n') {
                Some(k) => (k, true),
                None => (available.len(), false),
            };
            // one byte more than the bound for a `\r` before the `\n`
            if self.buf.len() + take > MAX_LINE_BYTES + 1 {
                self.line_no += 1;
                return self.fail(format!(
                    "is longer than {MAX_LINE_BYTES} bytes (1 MiB), the longest line accepted"
                ));
            }
            self.buf.extend_from_slice(&available[..take]);
            self.source.consume(take + usize::from(newline));
            if newline {
                ended = true;
                break;
            }
        }
        if !ended && self.buf.is_empty() {
            self.done = true;
            return None;
        }
        self.line_no += 1;
        if self.buf.last() == Some(&b'\r') {
            self.buf.pop();
        }
        if self.buf.len() > MAX_LINE_BYTES {
            return self.fail(format!(
                "is longer than {MAX_LINE_BYTES} bytes (1 MiB), the longest line accepted"
            ));
        }
        let mut bytes = std::mem::take(&mut self.buf);
        if self.line_no == 1 && bytes.starts_with(b"\xEF\xBB\xBF") {
            bytes.drain(..3);
        }
        match String::from_utf8(bytes) {
            Ok(line) => Some(Ok((self.line_no, line))),
            Err(e) => {
                let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
                let column = String::from_utf8_lossy(good).chars().count() + 1;
                self.fail(format!("column {column}: is not valid UTF-8 text"))
            }
        }
    }
}

/// Hands each data line of `source` (blank and `#` comment lines skipped) to `record` with its
/// 1-based number, its text and its fields split by `separator`; the first error, a reader's or a
/// record's, ends the reading. `path` names the source in errors.
pub(crate) fn for_each_record(
    path: &Path,
    source: impl std::io::BufRead,
    separator: Separator,
    mut record: impl FnMut(usize, &str, &[Field<'_>]) -> Result<(), Error>,
) -> Result<(), Error> {
    for item in Lines::new(path, source) {
        let (line_no, line) = item?;
        let line = line.as_str();
        if is_blank_or_comment(line) {
            continue;
        }
        let fields = split_fields(line, separator)
            .map_err(|(column, reason)| location_error(path, line_no, column, reason))?;
        record(line_no, line, &fields)?;
    }
    Ok(())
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
        let f = split_fields("  12\t 0.5  abc\r", Separator::Whitespace).unwrap();
        let got: Vec<(&str, usize)> = f.iter().map(|f| (f.text, f.column)).collect();
        assert_eq!(got, vec![("12", 3), ("0.5", 7), ("abc", 12)]);
    }

    #[test]
    fn comma_fields_record_columns_and_keep_empty_fields() {
        let f = split_fields("1, 2,,x ", Separator::Comma).unwrap();
        let got: Vec<(&str, usize)> = f.iter().map(|f| (f.text, f.column)).collect();
        assert_eq!(got, vec![("1", 1), ("2", 4), ("", 6), ("x", 7)]);
        // columns count characters, not bytes
        let f = split_fields("θ,ab", Separator::Comma).unwrap();
        assert_eq!(f[1].column, 3);
    }

    #[test]
    fn quoted_fields() {
        let f = split_fields(r#"1, "a, b" ,"",x"#, Separator::Comma).unwrap();
        let got: Vec<(&str, usize)> = f.iter().map(|f| (f.text, f.column)).collect();
        assert_eq!(got, vec![("1", 1), ("a, b", 4), ("", 12), ("x", 15)]);
        let f = split_fields(r#""say ""hi""",2"#, Separator::Comma).unwrap();
        assert_eq!(f[0].text, r#"say ""hi"""#);
        assert_eq!(f[1].text, "2");
        assert_eq!(
            split_fields(r#"1,"open, 2"#, Separator::Comma)
                .unwrap_err()
                .0,
            3
        );
        assert_eq!(
            split_fields(r#""a"b,2"#, Separator::Comma).unwrap_err().0,
            4
        );
        // a quote inside an unquoted field is a character like any other
        assert_eq!(
            split_fields(r#"ab"c,1"#, Separator::Comma).unwrap()[0].text,
            r#"ab"c"#
        );
    }

    fn lines(bytes: &[u8]) -> Vec<Result<(usize, String), String>> {
        Lines::new(Path::new("f"), bytes)
            .map(|r| r.map_err(|e| e.to_string()))
            .collect()
    }

    #[test]
    fn lines_drop_the_bom_and_line_ends() {
        let got = lines(b"\xEF\xBB\xBFa,b\r\nc\n\nd");
        let want: Vec<Result<(usize, String), String>> = vec![
            Ok((1, "a,b".into())),
            Ok((2, "c".into())),
            Ok((3, String::new())),
            Ok((4, "d".into())),
        ];
        assert_eq!(got, want);
        assert!(lines(b"").is_empty());
        // a BOM is dropped on the first line only
        assert_eq!(lines(b"x\n\xEF\xBB\xBFy")[1], Ok((2, "\u{feff}y".into())));
    }

    #[test]
    fn lines_are_bounded_and_utf8() {
        let mut long = b"ok\n".to_vec();
        long.extend_from_slice(&vec![b'1'; MAX_LINE_BYTES]);
        long.extend_from_slice(b"\r\nnext\n");
        let got = lines(&long);
        assert_eq!(got.len(), 3, "a line of exactly the bound is accepted");
        long.insert(5, b'1');
        let got = lines(&long);
        assert_eq!(got.len(), 2, "reading stops at the error");
        let e = got[1].as_ref().unwrap_err();
        assert!(
            e.starts_with("f line 2:") && e.contains("longer than"),
            "{e}"
        );
        // a reader that never ends: the error comes after about 1 MiB
        let endless = std::io::repeat(b'7');
        let mut it = Lines::new(Path::new("f"), std::io::BufReader::new(endless));
        assert!(it.next().unwrap().is_err());
        assert!(it.next().is_none());
        let got = lines(b"ab\xffc\n");
        let e = got[0].as_ref().unwrap_err();
        assert!(e.contains("line 1:") && e.contains("column 3"), "{e}");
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

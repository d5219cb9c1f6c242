//! A plain CSV for a user's own measurements: `theta_i,phi_i,theta_o,phi_o,brdf[,weight]`.
//!
//! Angles in degrees in the library's convention (MATH.md §1): θ ∈ [0°, 90°] from the normal,
//! both directions pointing away from the surface, `phi_o = phi_i` on the source's side
//! (backscatter). `brdf` in sr⁻¹, finite and ≥ 0 (a BRDF is non-negative: clip or drop the
//! noise of dark measurements before); `weight` finite and ≥ 0, default 1.
//!
//! A header line is optional. With one, columns are found by name (case-insensitive, any order,
//! other columns ignored; `weight` optional). Without one, the first five (or six) columns are
//! taken in the order above. Blank lines and lines starting with `#` are skipped. A UTF-8
//! byte-order mark is accepted; fields may be quoted within a line (see `split_fields`); lines
//! are at most [`super::MAX_LINE_BYTES`] long.

use super::{
    end_column, is_blank_or_comment, location_error, open, parse_number, split_fields, Field,
    Lines, Measurement, Separator,
};
use crate::error::Error;
use crate::geometry::Direction;
use std::path::Path;

/// The column names of the format, in positional order (`weight` is optional).
pub const COLUMNS: [&str; 6] = ["theta_i", "phi_i", "theta_o", "phi_o", "brdf", "weight"];

/// Reads a generic measurement CSV.
pub fn load(path: impl AsRef<Path>) -> Result<Vec<Measurement>, Error> {
    let path = path.as_ref();
    parse(path, open(path)?)
}

/// Reads the format from any byte source (a pipe, bytes in memory); `name` stands for it in
/// error messages. Memory: the measurements and one line (at most
/// [`super::MAX_LINE_BYTES`]).
pub fn from_reader(
    name: impl AsRef<Path>,
    source: impl std::io::Read,
) -> Result<Vec<Measurement>, Error> {
    parse(name.as_ref(), std::io::BufReader::new(source))
}

/// Column positions: the five required ones and the optional weight.
struct Layout {
    required: [usize; 5],
    /// The weight column of a file with a header (headerless rows have it when they have 6 fields).
    weight: Option<usize>,
    /// Fields a row must have at least.
    needed: usize,
    /// Whether the file has no header (its rows then have exactly 5 or 6 fields).
    positional: bool,
}

fn header_layout(path: &Path, line_no: usize, fields: &[Field<'_>]) -> Result<Layout, Error> {
    let find = |name: &str| {
        fields
            .iter()
            .position(|f| f.text.eq_ignore_ascii_case(name))
    };
    let mut required = [0usize; 5];
    for (slot, name) in required.iter_mut().zip(COLUMNS) {
        *slot = find(name).ok_or_else(|| {
            location_error(
                path,
                line_no,
                1,
                format!(
                    "the header has no column '{name}' (expected theta_i,phi_i,theta_o,phi_o,\
                     brdf[,weight])"
                ),
            )
        })?;
    }
    let weight = find("weight");
    let needed = required.iter().chain(weight.iter()).max().unwrap_or(&0) + 1;
    Ok(Layout {
        required,
        weight,
        needed,
        positional: false,
    })
}

fn parse(path: &Path, source: impl std::io::BufRead) -> Result<Vec<Measurement>, Error> {
    let mut layout: Option<Layout> = None;
    let mut out = Vec::new();
    for item in Lines::new(path, source) {
        let (line_no, line) = item?;
        let line = line.as_str();
        if is_blank_or_comment(line) {
            continue;
        }
        let fields = split_fields(line, Separator::Comma)
            .map_err(|(column, reason)| location_error(path, line_no, column, reason))?;
        if layout.is_none() {
            let numeric = fields.iter().all(|f| f.text.parse::<f64>().is_ok());
            if !numeric {
                layout = Some(header_layout(path, line_no, &fields)?);
                continue;
            }
            layout = Some(Layout {
                required: [0, 1, 2, 3, 4],
                weight: None,
                needed: 5,
                positional: true,
            });
        }
        let Some(l) = &layout else { continue };
        if l.positional && !(5..=6).contains(&fields.len()) || fields.len() < l.needed {
            let column = if fields.len() > 6 && l.positional {
                fields[6].column
            } else {
                end_column(line)
            };
            return Err(location_error(
                path,
                line_no,
                column,
                format!(
                    "expected {} fields (theta_i,phi_i,theta_o,phi_o,brdf[,weight]), found {}",
                    if l.positional {
                        "5 or 6".to_string()
                    } else {
                        format!("at least {}", l.needed)
                    },
                    fields.len()
                ),
            ));
        }
        let value = |slot: usize, name: &str| parse_number(path, line_no, fields[slot], name);
        let mut v = [0.0; 5];
        for ((x, &slot), name) in v.iter_mut().zip(&l.required).zip(COLUMNS) {
            *x = value(slot, name)?;
        }
        let direction = |theta: f64, phi: f64, k: usize| {
            let field = fields[l.required[k]];
            if !(0.0..=90.0).contains(&theta) {
                return Err(location_error(
                    path,
                    line_no,
                    field.column,
                    format!(
                        "{} must be in [0°, 90°], got {theta}° (directions point away from the \
                         surface; put a source on the other side with phi + 180)",
                        COLUMNS[k]
                    ),
                ));
            }
            Direction::new(theta.to_radians(), phi.to_radians())
                .map_err(|e| location_error(path, line_no, field.column, e.to_string()))
        };
        let incident = direction(v[0], v[1], 0)?;
        let exitant = direction(v[2], v[3], 2)?;
        let weight_slot = if l.positional {
            (fields.len() == 6).then_some(5)
        } else {
            l.weight.filter(|&slot| !fields[slot].text.is_empty())
        };
        let weight = match weight_slot {
            Some(slot) => {
                let w = value(slot, "weight")?;
                if w < 0.0 {
                    return Err(location_error(
                        path,
                        line_no,
                        fields[slot].column,
                        format!("weight must be ≥ 0, got {w}"),
                    ));
                }
                w
            }
            None => 1.0,
        };
        if v[4] < 0.0 {
            return Err(location_error(
                path,
                line_no,
                fields[l.required[4]].column,
                format!("brdf must be ≥ 0 (a BRDF is non-negative), got {}", v[4]),
            ));
        }
        out.push(Measurement {
            incident,
            exitant,
            brdf: v[4],
            weight,
        });
    }
    if out.is_empty() {
        return Err(Error::invalid(
            path.display().to_string(),
            "contains no measurements",
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_in_any_order_and_optional_weight() {
        let text =
            "# comment\nbrdf, theta_o,phi_o ,theta_i,phi_i,weight,note\n0.2,10,0,20,180,,a\n";
        let m = parse(Path::new("x"), text.as_bytes()).unwrap();
        assert_eq!(m.len(), 1);
        assert!((m[0].incident.theta() - 20f64.to_radians()).abs() < 1e-15);
        assert!((m[0].exitant.theta() - 10f64.to_radians()).abs() < 1e-15);
        assert_eq!(m[0].weight, 1.0);
        assert_eq!(m[0].brdf, 0.2);
    }

    #[test]
    fn headerless_positional() {
        let m = parse(
            Path::new("x"),
            "10,0,20,0,0.3\n10,0,20,0,0.3,2.5\n".as_bytes(),
        )
        .unwrap();
        assert_eq!(m[0].weight, 1.0);
        assert_eq!(m[1].weight, 2.5);
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse(
            Path::new("d.csv"),
            "10,0,20,0,0.3\n10,0,95,0,0.3\n".as_bytes(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("d.csv line 2, column 6:") && e.contains("theta_o"),
            "{e}"
        );
        let e = parse(Path::new("d.csv"), "10,0,20,0,0.3,-1\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1, column 15") && e.contains("weight"),
            "{e}"
        );
        let e = parse(Path::new("d.csv"), "10,0,20,0\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1, column 10") && e.contains("found 4"),
            "{e}"
        );
        let e = parse(
            Path::new("d.csv"),
            "theta_i,phi_i,theta_o,brdf\n".as_bytes(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("phi_o"), "{e}");
        let e = parse(Path::new("d.csv"), "# only a comment\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("no measurements"), "{e}");
    }
}

//! NIST sintered-PTFE BRDF data (T. A. Germer, Applied Optics 56, 2017; MATH.md §7), the
//! near-Lambertian control case.
//!
//! The file is a CSV with a header; the columns used are `lambda` (wavelength, µm), `thetai`,
//! `phii` (or `phi`), `thetar`, `phir` (degrees) and `f_r11` (the unpolarised BRDF, sr⁻¹); the
//! Mueller-matrix columns are ignored.
//!
//! **Sign convention.** NIST gives the source's polar angle as a *negative* number with
//! azimuth 0 (θi = −15°, φi = 0): the source lies on the φ = 180° side, so that φr = 180° is the
//! backscatter side and φr = 0 the specular side. In the library's convention (MATH.md §1) every
//! direction has θ ∈ [0°, 90°]; a signed polar angle θ < 0 at azimuth φ is the direction
//! (|θ|, φ + 180°). This is applied to both directions, so (θi, φi) = (−15°, 0°) becomes the
//! incident direction (15°, 180°), and a viewer at φr = 180° has Δφ = 0 (backscatter).
//!
//! **Wavelengths.** The regular data set has four wavelengths (0.351, 0.532, 0.633, 1.064 µm)
//! at identical geometries. [`Wavelength::Average`] averages `f_r11` over the wavelengths
//! measured at each geometry (one measurement per distinct geometry, weight 1);
//! [`Wavelength::Single`] keeps one wavelength.

use super::{
    end_column, is_blank_or_comment, location_error, open, parse_number, split_fields, Lines,
    Measurement, Separator,
};
use crate::error::Error;
use crate::geometry::Direction;
use std::collections::HashMap;
use std::path::Path;

/// The environment variable naming the NIST PTFE file (`PTFE.data.csv`).
pub const FILE_ENV: &str = "PITTED_NIST_FILE";

/// Where the NIST PTFE file is looked for when no path is given: `$PITTED_NIST_FILE` when set
/// and not empty, else `../shared/data/nist-ptfe-brdf/PTFE.data.csv` relative to the working
/// directory. The data are not part of the project: get them from NIST.
pub fn default_file() -> std::path::PathBuf {
    match std::env::var_os(FILE_ENV) {
        Some(file) if !file.is_empty() => file.into(),
        _ => "../shared/data/nist-ptfe-brdf/PTFE.data.csv".into(),
    }
}

/// Which wavelengths of the NIST data to use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Wavelength {
    /// The mean of `f_r11` over all wavelengths measured at each geometry.
    Average,
    /// One wavelength in µm; it must match a wavelength of the file to within 0.5 nm.
    Single(f64),
}

/// One row of the file in the library's conventions.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Row {
    wavelength: f64,
    incident: Direction,
    exitant: Direction,
    /// The file's angles (degrees) as parsed, to group equal geometries exactly.
    key: [u64; 4],
    brdf: f64,
}

/// The NIST data in memory.
#[derive(Clone, Debug, PartialEq)]
pub struct NistData {
    rows: Vec<Row>,
}

/// Reads a NIST PTFE data file (`PTFE.data.csv` or `PTFE.data.random.csv`).
pub fn load(path: impl AsRef<Path>) -> Result<NistData, Error> {
    let path = path.as_ref();
    parse(path, open(path)?)
}

/// Reads the format from any byte source (a pipe, bytes in memory); `name` stands for it in
/// error messages. Memory: the rows and one line (at most [`super::MAX_LINE_BYTES`]).
pub fn from_reader(name: impl AsRef<Path>, source: impl std::io::Read) -> Result<NistData, Error> {
    parse(name.as_ref(), std::io::BufReader::new(source))
}

/// The direction of a signed NIST polar angle and azimuth (degrees), in the library's
/// convention: θ < 0 at azimuth φ is (|θ|, φ + 180°).
pub fn direction_from_signed(theta_deg: f64, phi_deg: f64) -> Result<Direction, Error> {
    let (theta, phi) = if theta_deg < 0.0 {
        (-theta_deg, phi_deg + 180.0)
    } else {
        (theta_deg, phi_deg)
    };
    Direction::new(theta.to_radians(), phi.to_radians())
}

impl NistData {
    /// The distinct wavelengths of the file, µm, ascending.
    pub fn wavelengths(&self) -> Vec<f64> {
        let mut w: Vec<f64> = self.rows.iter().map(|r| r.wavelength).collect();
        w.sort_by(f64::total_cmp);
        w.dedup();
        w
    }

    /// The number of rows read.
    pub fn row_count(&self) -> usize {
        self.rows.len()
    }

    /// The measurements for the chosen wavelength(s), in the file's order of first appearance of
    /// each geometry, weight 1.
    pub fn measurements(&self, wavelength: Wavelength) -> Result<Vec<Measurement>, Error> {
        match wavelength {
            Wavelength::Single(lambda) => {
                if !lambda.is_finite() {
                    return Err(Error::invalid(
                        "wavelength",
                        format!("must be a finite number of µm, got {lambda}"),
                    ));
                }
                let out: Vec<Measurement> = self
                    .rows
                    .iter()
                    .filter(|r| (r.wavelength - lambda).abs() <= 5e-4)
                    .map(|r| Measurement {
                        incident: r.incident,
                        exitant: r.exitant,
                        brdf: r.brdf,
                        weight: 1.0,
                    })
                    .collect();
                if out.is_empty() {
                    let list: Vec<String> =
                        self.wavelengths().iter().map(|w| w.to_string()).collect();
                    return Err(Error::invalid(
                        "wavelength",
                        format!(
                            "{lambda} µm is not in the data (it has {} µm)",
                            list.join(", ")
                        ),
                    ));
                }
                Ok(out)
            }
            Wavelength::Average => {
                let mut index: HashMap<[u64; 4], usize> = HashMap::new();
                let mut sums: Vec<(Row, f64, usize)> = Vec::new();
                for r in &self.rows {
                    match index.get(&r.key) {
                        Some(&k) => {
                            sums[k].1 += r.brdf;
                            sums[k].2 += 1;
                        }
                        None => {
                            index.insert(r.key, sums.len());
                            sums.push((*r, r.brdf, 1));
                        }
                    }
                }
                Ok(sums
                    .into_iter()
                    .map(|(r, sum, count)| Measurement {
                        incident: r.incident,
                        exitant: r.exitant,
                        brdf: sum / count as f64,
                        weight: 1.0,
                    })
                    .collect())
            }
        }
    }
}

/// Column positions of the file.
struct Columns {
    lambda: usize,
    theta_i: usize,
    phi_i: usize,
    theta_r: usize,
    phi_r: usize,
    brdf: usize,
}

fn find_columns(path: &Path, line_no: usize, header: &str) -> Result<Columns, Error> {
    let fields = split_fields(header, Separator::Comma)
        .map_err(|(column, reason)| location_error(path, line_no, column, reason))?;
    let find = |names: &[&str]| {
        fields
            .iter()
            .position(|f| names.iter().any(|n| f.text.eq_ignore_ascii_case(n)))
            .ok_or_else(|| {
                location_error(
                    path,
                    line_no,
                    1,
                    format!(
                        "the header has no column '{}' (expected lambda, thetai, phii, thetar, \
                         phir, f_r11)",
                        names[0]
                    ),
                )
            })
    };
    Ok(Columns {
        lambda: find(&["lambda"])?,
        theta_i: find(&["thetai"])?,
        phi_i: find(&["phii", "phi"])?,
        theta_r: find(&["thetar"])?,
        phi_r: find(&["phir"])?,
        brdf: find(&["f_r11", "fr11"])?,
    })
}

fn parse(path: &Path, source: impl std::io::BufRead) -> Result<NistData, Error> {
    let mut columns: Option<Columns> = None;
    let mut rows = Vec::new();
    for item in Lines::new(path, source) {
        let (line_no, line) = item?;
        let line = line.as_str();
        if is_blank_or_comment(line) {
            continue;
        }
        let Some(c) = &columns else {
            columns = Some(find_columns(path, line_no, line)?);
            continue;
        };
        let fields = split_fields(line, Separator::Comma)
            .map_err(|(column, reason)| location_error(path, line_no, column, reason))?;
        let needed = [c.lambda, c.theta_i, c.phi_i, c.theta_r, c.phi_r, c.brdf]
            .into_iter()
            .max()
            .unwrap_or(0)
            + 1;
        if fields.len() < needed {
            return Err(location_error(
                path,
                line_no,
                end_column(line),
                format!(
                    "expected at least {needed} comma-separated fields, found {}",
                    fields.len()
                ),
            ));
        }
        let num = |i: usize, what: &str| parse_number(path, line_no, fields[i], what);
        let wavelength = num(c.lambda, "lambda")?;
        if wavelength <= 0.0 {
            return Err(location_error(
                path,
                line_no,
                fields[c.lambda].column,
                format!("lambda must be a positive wavelength in µm, got {wavelength}"),
            ));
        }
        let (ti, pi) = (num(c.theta_i, "thetai")?, num(c.phi_i, "phii")?);
        let (tr, pr) = (num(c.theta_r, "thetar")?, num(c.phi_r, "phir")?);
        let brdf = num(c.brdf, "f_r11")?;
        if brdf < 0.0 {
            return Err(location_error(
                path,
                line_no,
                fields[c.brdf].column,
                format!("f_r11 must be ≥ 0 (a BRDF is non-negative), got {brdf}"),
            ));
        }
        let direction = |theta: f64, phi: f64, col: usize, name: &str| {
            if theta.abs() > 90.0 {
                return Err(location_error(
                    path,
                    line_no,
                    fields[col].column,
                    format!("{name} must be in [-90°, 90°], got {theta}°"),
                ));
            }
            direction_from_signed(theta, phi)
                .map_err(|e| location_error(path, line_no, fields[col].column, e.to_string()))
        };
        let incident = direction(ti, pi, c.theta_i, "thetai")?;
        let exitant = direction(tr, pr, c.theta_r, "thetar")?;
        rows.push(Row {
            wavelength,
            incident,
            exitant,
            key: [ti.to_bits(), pi.to_bits(), tr.to_bits(), pr.to_bits()],
            brdf,
        });
    }
    if rows.is_empty() {
        return Err(Error::invalid(
            path.display().to_string(),
            "contains no measurements",
        ));
    }
    Ok(NistData { rows })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::relative_azimuth;

    const HEADER: &str = "lambda,thetai,phi,thetar,phir,f_r11,m12\n";

    #[test]
    fn sign_convention_puts_phir_180_on_the_backscatter_side() {
        let text = format!("{HEADER}0.5,-30,0,30,180,0.3,0\n0.5,-30,0,30,0,0.4,0\n");
        let d = parse(Path::new("x"), text.as_bytes()).unwrap();
        let m = d.measurements(Wavelength::Average).unwrap();
        assert!((m[0].incident.theta() - 30f64.to_radians()).abs() < 1e-15);
        // viewer at φr = 180°: same side as the source → Δφ = 0 (backscatter)
        assert!(relative_azimuth(&m[0].incident, &m[0].exitant).abs() < 1e-12);
        // viewer at φr = 0: forward, Δφ = 180°
        let dphi = relative_azimuth(&m[1].incident, &m[1].exitant);
        assert!((dphi - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn average_and_single_wavelength() {
        let text = format!("{HEADER}0.5,-30,0,30,180,0.3,0\n0.6,-30,0,30,180,0.5,0\n");
        let d = parse(Path::new("x"), text.as_bytes()).unwrap();
        assert_eq!(d.wavelengths(), vec![0.5, 0.6]);
        let m = d.measurements(Wavelength::Average).unwrap();
        assert_eq!(m.len(), 1);
        assert!((m[0].brdf - 0.4).abs() < 1e-15);
        let m = d.measurements(Wavelength::Single(0.6)).unwrap();
        assert_eq!(m[0].brdf, 0.5);
        let e = d
            .measurements(Wavelength::Single(0.7))
            .unwrap_err()
            .to_string();
        assert!(e.contains("0.5, 0.6"), "{e}");
    }

    #[test]
    fn malformed_rows_name_line_and_column() {
        let text = format!("{HEADER}0.5,-30,0,30,180,0.3,0\n0.5,-30,0,3o,180,0.3,0\n");
        let e = parse(Path::new("p.csv"), text.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("p.csv line 3, column 11:"), "{e}");
        let e = parse(Path::new("p.csv"), "lambda,thetai\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1") && e.contains("phii"), "{e}");
        let text = format!("{HEADER}0.5,-30,0\n");
        let e = parse(Path::new("p.csv"), text.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2, column 10"), "{e}");
    }
}

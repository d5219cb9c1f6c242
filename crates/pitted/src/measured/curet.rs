//! The CUReT BRDF database (Dana, van Ginneken, Nayar & Koenderink, ACM TOG 18(1), 1999), as
//! described in MATH.md §7 and the data folder's `SOURCE.txt`.
//!
//! - `table.txt`: one row per measurement geometry, `index θv φv θi φi` in radians (view polar,
//!   view azimuth, illumination polar, illumination azimuth); indices run 1, 2, … in order.
//! - `abrdf.dat`: one row per sample, the sample number then one BRDF value (sr⁻¹, the average
//!   over R, G, B) per geometry of `table.txt`, in the same order.
//!
//! CUReT's azimuths already follow the library's convention (MATH.md §1): both directions point
//! away from the surface, equal azimuths put source and viewer on the same side (backscatter).
//! Negative values (including `-0.000`) are saturated or failed measurements: they are missing
//! data, skipped by
//! [`CuretDatabase::sample`] and counted by [`CuretDatabase::missing_count`].

use super::{
    end_column, for_each_record, location_error, open, parse_index, parse_number, Measurement,
    Separator,
};
use crate::error::Error;
use crate::geometry::Direction;
use std::path::Path;

/// The environment variable naming the folder with `abrdf.dat` and `table.txt`.
pub const DIR_ENV: &str = "PITTED_CURET_DIR";

/// Where the CUReT folder is looked for when no path is given: `$PITTED_CURET_DIR` when set and
/// not empty, else `../shared/data/curet-brdf` relative to the working directory (where it lies
/// beside a developer's checkout). The data are not part of the project: get them from their
/// publisher (Columbia University's CUReT page).
pub fn default_dir() -> std::path::PathBuf {
    match std::env::var_os(DIR_ENV) {
        Some(dir) if !dir.is_empty() => dir.into(),
        _ => "../shared/data/curet-brdf".into(),
    }
}

/// The one CUReT sample the paper names (§4.2.1, fig. 15): number 11, "rough plaster".
pub const ROUGH_PLASTER: u32 = 11;

/// The name of a CUReT sample where the project has a source for it: only sample 11
/// ("rough plaster", named in the paper and in the data's `SOURCE.txt`); `None` otherwise.
pub fn sample_name(number: u32) -> Option<&'static str> {
    (number == ROUGH_PLASTER).then_some("rough plaster")
}

/// A label for tables: `"11 (rough plaster)"` where the name is known, else the number.
pub fn sample_label(number: u32) -> String {
    match sample_name(number) {
        Some(name) => format!("{number} ({name})"),
        None => number.to_string(),
    }
}

/// Whether a stored value is a missing measurement: negative, including `-0.000` (a negative
/// value rounded to three decimals in the file).
pub fn is_missing(value: f64) -> bool {
    value.is_sign_negative()
}

/// One sample's row of `abrdf.dat`: its number and one value per geometry (negative = missing).
#[derive(Clone, Debug, PartialEq)]
struct SampleRow {
    number: u32,
    values: Vec<f64>,
}

/// The CUReT database in memory: the measurement geometries and every sample's values.
#[derive(Clone, Debug, PartialEq)]
pub struct CuretDatabase {
    /// `(incident, exitant)` per geometry, in `table.txt` order.
    geometries: Vec<(Direction, Direction)>,
    samples: Vec<SampleRow>,
}

/// Reads `abrdf.dat` and `table.txt` from the folder `dir`.
pub fn load(dir: impl AsRef<Path>) -> Result<CuretDatabase, Error> {
    let dir = dir.as_ref();
    load_files(&dir.join("abrdf.dat"), &dir.join("table.txt"))
}

/// Reads the database from explicit paths of `abrdf.dat` and `table.txt`.
pub fn load_files(abrdf: &Path, table: &Path) -> Result<CuretDatabase, Error> {
    let geometries = parse_table(table, open(table)?)?;
    let samples = parse_abrdf(abrdf, open(abrdf)?, geometries.len())?;
    Ok(CuretDatabase {
        geometries,
        samples,
    })
}

/// Reads the database from any two byte sources, `abrdf.dat`'s and `table.txt`'s; the names
/// stand for them in error messages. Memory: the database and one line (at most
/// [`super::MAX_LINE_BYTES`]).
pub fn from_readers(
    abrdf_name: impl AsRef<Path>,
    abrdf: impl std::io::Read,
    table_name: impl AsRef<Path>,
    table: impl std::io::Read,
) -> Result<CuretDatabase, Error> {
    let geometries = parse_table(table_name.as_ref(), std::io::BufReader::new(table))?;
    let samples = parse_abrdf(
        abrdf_name.as_ref(),
        std::io::BufReader::new(abrdf),
        geometries.len(),
    )?;
    Ok(CuretDatabase {
        geometries,
        samples,
    })
}

impl CuretDatabase {
    /// The measurement geometries `(incident, exitant)` in `table.txt` order.
    pub fn geometries(&self) -> &[(Direction, Direction)] {
        &self.geometries
    }

    /// The sample numbers in file order (1 to 61 for the full database).
    pub fn sample_numbers(&self) -> Vec<u32> {
        self.samples.iter().map(|s| s.number).collect()
    }

    /// `(number, name)` of every sample in file order; the name is known only for sample 11
    /// (see [`sample_name`]).
    pub fn sample_names(&self) -> Vec<(u32, Option<&'static str>)> {
        self.samples
            .iter()
            .map(|s| (s.number, sample_name(s.number)))
            .collect()
    }

    fn row(&self, number: u32) -> Result<&SampleRow, Error> {
        self.samples
            .iter()
            .find(|s| s.number == number)
            .ok_or_else(|| {
                let (lo, hi) = (
                    self.samples.iter().map(|s| s.number).min().unwrap_or(0),
                    self.samples.iter().map(|s| s.number).max().unwrap_or(0),
                );
                Error::invalid(
                    "CUReT sample",
                    format!("{number} is not in the database (it has samples {lo} to {hi})"),
                )
            })
    }

    /// The sample's valid measurements (weight 1), in `table.txt` order, without the missing
    /// (negative) values.
    pub fn sample(&self, number: u32) -> Result<Vec<Measurement>, Error> {
        let row = self.row(number)?;
        Ok(row
            .values
            .iter()
            .zip(&self.geometries)
            .filter(|(v, _)| !is_missing(**v))
            .map(|(&brdf, &(incident, exitant))| Measurement {
                incident,
                exitant,
                brdf,
                weight: 1.0,
            })
            .collect())
    }

    /// How many of the sample's values are missing (negative in `abrdf.dat`, see [`is_missing`]).
    pub fn missing_count(&self, number: u32) -> Result<usize, Error> {
        Ok(self
            .row(number)?
            .values
            .iter()
            .filter(|v| is_missing(**v))
            .count())
    }

    /// The sample's raw values as stored (sr⁻¹; negative = missing), one per geometry.
    pub fn raw_values(&self, number: u32) -> Result<&[f64], Error> {
        Ok(&self.row(number)?.values)
    }
}

fn parse_table(
    path: &Path,
    source: impl std::io::BufRead,
) -> Result<Vec<(Direction, Direction)>, Error> {
    let mut geometries = Vec::new();
    for_each_record(
        path,
        source,
        Separator::Whitespace,
        |line_no, line, fields| {
            if fields.len() != 5 {
                let column = fields.get(5).map_or(end_column(line), |f| f.column);
                return Err(location_error(
                    path,
                    line_no,
                    column,
                    format!(
                        "expected 5 fields (index θv φv θi φi, radians), found {}",
                        fields.len()
                    ),
                ));
            }
            let index = parse_index(path, line_no, fields[0], "geometry index")?;
            let expected = geometries.len() + 1;
            if index as usize != expected {
                return Err(location_error(
                    path,
                    line_no,
                    fields[0].column,
                    format!("geometry index {index} out of order, expected {expected}"),
                ));
            }
            let angle = |f: usize, what: &str| parse_number(path, line_no, fields[f], what);
            let (theta_v, phi_v) = (angle(1, "θv")?, angle(2, "φv")?);
            let (theta_i, phi_i) = (angle(3, "θi")?, angle(4, "φi")?);
            let direction = |theta: f64, phi: f64, field: usize, name: &'static str| {
                Direction::named(theta, phi, name, "phi")
                    .map_err(|e| location_error(path, line_no, fields[field].column, e.to_string()))
            };
            let exitant = direction(theta_v, phi_v, 1, "θv")?;
            let incident = direction(theta_i, phi_i, 3, "θi")?;
            geometries.push((incident, exitant));
            Ok(())
        },
    )?;
    if geometries.is_empty() {
        return Err(Error::invalid(
            path.display().to_string(),
            "contains no measurement geometries",
        ));
    }
    Ok(geometries)
}

fn parse_abrdf(
    path: &Path,
    source: impl std::io::BufRead,
    geometry_count: usize,
) -> Result<Vec<SampleRow>, Error> {
    let mut samples: Vec<SampleRow> = Vec::new();
    for_each_record(
        path,
        source,
        Separator::Whitespace,
        |line_no, line, fields| {
            let expected = geometry_count + 1;
            if fields.len() != expected {
                let column = fields.get(expected).map_or(end_column(line), |f| f.column);
                return Err(location_error(
                    path,
                    line_no,
                    column,
                    format!(
                        "expected {expected} fields (sample number and one value per geometry of \
                     table.txt), found {}",
                        fields.len()
                    ),
                ));
            }
            let number = parse_index(path, line_no, fields[0], "sample number")?;
            if samples.iter().any(|s| s.number == number) {
                return Err(location_error(
                    path,
                    line_no,
                    fields[0].column,
                    format!("sample {number} appears twice"),
                ));
            }
            let values = fields[1..]
                .iter()
                .enumerate()
                .map(|(g, &f)| {
                    parse_number(
                        path,
                        line_no,
                        f,
                        &format!("value {} of sample {number}", g + 1),
                    )
                })
                .collect::<Result<Vec<f64>, Error>>()?;
            samples.push(SampleRow { number, values });
            Ok(())
        },
    )?;
    if samples.is_empty() {
        return Err(Error::invalid(
            path.display().to_string(),
            "contains no samples",
        ));
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_small_database_and_skips_negative_values() {
        let p = Path::new("t");
        let g = parse_table(p, "1 0.5 0.0 0.3 0.0\r\n2 0.2 3.14 1.0 -1.0\r\n".as_bytes()).unwrap();
        assert_eq!(g.len(), 2);
        assert_eq!(g[0].1.theta(), 0.5); // exitant = view
        assert_eq!(g[0].0.theta(), 0.3); // incident = illumination
        assert_eq!(g[1].0.phi(), -1.0);
        let s = parse_abrdf(p, "3 0.1 -0.2\n".as_bytes(), 2).unwrap();
        let db = CuretDatabase {
            geometries: g,
            samples: s,
        };
        assert_eq!(db.sample(3).unwrap().len(), 1);
        assert_eq!(db.missing_count(3).unwrap(), 1);
        let e = db.sample(4).unwrap_err().to_string();
        assert!(e.contains("4 is not in the database"), "{e}");
    }

    #[test]
    fn errors_name_line_and_column() {
        let p = Path::new("table.txt");
        let e = parse_table(p, "1 0.5 0 0.3 0\n2 0.5 0 x 0\n".as_bytes()).unwrap_err();
        assert!(
            e.to_string().starts_with("table.txt line 2, column 9:"),
            "{e}"
        );
        let e = parse_table(p, "1 0.5 0 2.0 0\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1, column 9") && e.contains("θi"), "{e}");
        let e = parse_table(p, "2 0.5 0 0.3 0\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("out of order"), "{e}");
        let p = Path::new("abrdf.dat");
        let e = parse_abrdf(p, "1 0.1 0.2 0.3\n".as_bytes(), 2)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1, column 11") && e.contains("found 4"),
            "{e}"
        );
        let e = parse_abrdf(p, "1 0.1\n".as_bytes(), 2)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1, column 6"), "{e}");
    }
}

//! Measured data: the `Measurements` and `CuretDatabase` classes and the readers.

use pitted::measured::{curet, curet::CuretDatabase, generic, nist, Measurement};
use pitted::Direction;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::array::*;

pub(crate) fn degrees_of(x: f64, degrees: bool) -> f64 {
    if degrees {
        x.to_degrees()
    } else {
        x
    }
}

/// BRDF measurements in the library's conventions (MATH.md §1): directions towards the source
/// (theta_i, phi_i) and the viewer (theta_o, phi_o), the BRDF in sr⁻¹ and a least-squares weight
/// (≥ 0; 0 excludes a measurement from fits).
///
/// `Measurements(theta_i, phi_i, theta_o, phi_o, brdf, weight=1.0, *, degrees=True)` builds one
/// from arrays (broadcast like `brdf`); the readers `load_curet(...).sample(n)`, `load_nist` and
/// `load_csv` return one. The properties `theta_i`, `phi_i`, `theta_o`, `phi_o` are in degrees
/// (`angles(degrees=False)` gives radians exactly as stored), `brdf` and `weight` float64 arrays.
#[pyclass(name = "Measurements", module = "pitted", frozen)]
pub(crate) struct PyMeasurements {
    pub(crate) data: Vec<Measurement>,
}

#[pymethods]
impl PyMeasurements {
    #[new]
    #[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, brdf, weight=None, *, degrees=true))]
    #[allow(clippy::too_many_arguments)]
    fn new<'py>(
        py: Python<'py>,
        theta_i: ArrayArg<'py>,
        phi_i: ArrayArg<'py>,
        theta_o: ArrayArg<'py>,
        phi_o: ArrayArg<'py>,
        brdf: ArrayArg<'py>,
        weight: Option<ArrayArg<'py>>,
        degrees: bool,
    ) -> PyResult<Self> {
        let weight = or_one(py, weight)?;
        let extra = [("brdf", brdf.as_array()), ("weight", weight.as_array())];
        let angles = [&theta_i, &phi_i, &theta_o, &phi_o];
        let data = broadcast_directions(angles, &extra, |shape, ops| {
            let n: usize = shape.iter().product();
            (0..n)
                .map(|j| {
                    let (i, e) = directions(ops, j, degrees)?;
                    Measurement::new(i, e, ops[4].at(j), ops[5].at(j))
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(value_error)
        })?;
        Ok(PyMeasurements { data })
    }

    fn __len__(&self) -> usize {
        self.data.len()
    }

    fn __repr__(&self) -> String {
        format!("Measurements(n={})", self.data.len())
    }

    /// The four angles `(theta_i, phi_i, theta_o, phi_o)` as float64 arrays, degrees (radians
    /// as stored with `degrees=False`).
    #[pyo3(signature = (*, degrees=true))]
    fn angles(&self, py: Python<'_>, degrees: bool) -> PyResult<Angles4> {
        let get = |f: &dyn Fn(&Measurement) -> f64| -> PyResult<Py<PyAny>> {
            let v: Vec<f64> = self
                .data
                .iter()
                .map(|m| degrees_of(f(m), degrees))
                .collect();
            to_numpy(py, &[v.len()], v)
        };
        Ok((
            get(&|m| m.incident.theta())?,
            get(&|m| m.incident.phi())?,
            get(&|m| m.exitant.theta())?,
            get(&|m| m.exitant.phi())?,
        ))
    }

    /// Source co-elevation θi, degrees.
    #[getter]
    fn theta_i(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |m| m.incident.theta().to_degrees())
    }
    /// Source azimuth φi, degrees.
    #[getter]
    fn phi_i(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |m| m.incident.phi().to_degrees())
    }
    /// Viewer co-elevation θo, degrees.
    #[getter]
    fn theta_o(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |m| m.exitant.theta().to_degrees())
    }
    /// Viewer azimuth φo, degrees.
    #[getter]
    fn phi_o(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |m| m.exitant.phi().to_degrees())
    }
    /// The measured BRDF, sr⁻¹.
    #[getter]
    fn brdf(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |m| m.brdf)
    }
    /// The least-squares weights.
    #[getter]
    fn weight(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |m| m.weight)
    }

    /// The weighted mean of the BRDF values with positive weight (None if none).
    fn weighted_mean(&self) -> Option<f64> {
        pitted::measured::weighted_mean_brdf(&self.data)
    }

    /// The angle between each exitant direction and the mirror direction of its incident one,
    /// degrees (radians with `degrees=False`): 0 at the specular configuration.
    #[pyo3(signature = (*, degrees=true))]
    fn specular_angle(&self, py: Python<'_>, degrees: bool) -> PyResult<Py<PyAny>> {
        self.column(py, |m| {
            degrees_of(pitted::measured::specular_angle(m), degrees)
        })
    }

    /// The measurements at least `min_angle` (degrees, or radians with `degrees=False`) from
    /// the specular direction: diffuse models compared without the specular highlights.
    #[pyo3(signature = (min_angle, *, degrees=true))]
    fn without_specular(&self, min_angle: f64, degrees: bool) -> PyMeasurements {
        PyMeasurements {
            data: pitted::measured::without_specular(&self.data, angle(min_angle, degrees)),
        }
    }
}

impl PyMeasurements {
    fn column(&self, py: Python<'_>, f: impl Fn(&Measurement) -> f64) -> PyResult<Py<PyAny>> {
        let v: Vec<f64> = self.data.iter().map(f).collect();
        to_numpy(py, &[v.len()], v)
    }
}

/// A readable path, or `FileNotFoundError` (other problems are the library's `ValueError`s).
pub(crate) fn existing(path: &std::path::Path) -> PyResult<()> {
    if path.exists() {
        Ok(())
    } else {
        Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
            "{} does not exist",
            path.display()
        )))
    }
}

/// The CUReT BRDF database (Dana, van Ginneken, Nayar & Koenderink, ACM TOG 1999): 205
/// measurement geometries and, per sample, one BRDF value (RGB average) per geometry; negative
/// values are missing measurements. From `load_curet`.
#[pyclass(name = "CuretDatabase", module = "pitted", frozen)]
pub(crate) struct PyCuret {
    pub(crate) db: CuretDatabase,
}

#[pymethods]
impl PyCuret {
    /// The sample numbers in file order (1 to 61 for the full database).
    fn sample_numbers(&self) -> Vec<u32> {
        self.db.sample_numbers()
    }
    /// The sample's valid measurements (weight 1), in `table.txt` order, missing values left out.
    fn sample(&self, number: u32) -> PyResult<PyMeasurements> {
        Ok(PyMeasurements {
            data: self.db.sample(number).map_err(value_error)?,
        })
    }
    /// How many of the sample's values are missing (negative in `abrdf.dat`).
    fn missing_count(&self, number: u32) -> PyResult<usize> {
        self.db.missing_count(number).map_err(value_error)
    }
    /// The sample's raw values as stored (sr⁻¹; negative = missing), one per geometry.
    fn raw_values(&self, py: Python<'_>, number: u32) -> PyResult<Py<PyAny>> {
        let v = self.db.raw_values(number).map_err(value_error)?.to_vec();
        to_numpy(py, &[v.len()], v)
    }
    /// The measurement geometries `(theta_i, phi_i, theta_o, phi_o)`, float64 arrays in
    /// `table.txt` order, degrees (radians with `degrees=False`).
    #[pyo3(signature = (*, degrees=true))]
    fn geometries(&self, py: Python<'_>, degrees: bool) -> PyResult<Angles4> {
        let g = self.db.geometries();
        let col = |f: &dyn Fn(&(Direction, Direction)) -> f64| -> PyResult<Py<PyAny>> {
            let v: Vec<f64> = g.iter().map(|x| degrees_of(f(x), degrees)).collect();
            to_numpy(py, &[v.len()], v)
        };
        Ok((
            col(&|x| x.0.theta())?,
            col(&|x| x.0.phi())?,
            col(&|x| x.1.theta())?,
            col(&|x| x.1.phi())?,
        ))
    }
    /// The sample's name where the project has a source for it (only 11, "rough plaster").
    #[staticmethod]
    fn sample_name(number: u32) -> Option<&'static str> {
        curet::sample_name(number)
    }
    fn __len__(&self) -> usize {
        self.db.sample_numbers().len()
    }
    fn __repr__(&self) -> String {
        format!(
            "CuretDatabase(samples={}, geometries={})",
            self.db.sample_numbers().len(),
            self.db.geometries().len()
        )
    }
}

/// Reads the CUReT database (`abrdf.dat` and `table.txt`) from `directory`, by default (as the
/// CLI's `pitted fit`) `$PITTED_CURET_DIR`, else `../shared/data/curet-brdf`.
#[pyfunction]
#[pyo3(signature = (directory=None))]
pub(crate) fn load_curet(
    py: Python<'_>,
    directory: Option<std::path::PathBuf>,
) -> PyResult<PyCuret> {
    let dir = directory.unwrap_or_else(curet::default_dir);
    existing(&dir)?;
    let db = py.detach(|| curet::load(&dir)).map_err(value_error)?;
    Ok(PyCuret { db })
}

/// Reads the NIST sintered-PTFE BRDF file (its sign convention converted to the library's):
/// the mean over wavelengths per geometry, or one `wavelength` in µm (e.g. 0.532). `path`
/// defaults to `$PITTED_NIST_FILE`.
#[pyfunction]
#[pyo3(signature = (path=None, *, wavelength=None))]
pub(crate) fn load_nist(
    py: Python<'_>,
    path: Option<std::path::PathBuf>,
    wavelength: Option<f64>,
) -> PyResult<PyMeasurements> {
    let path = match path {
        Some(p) => p,
        None => std::env::var_os(nist::FILE_ENV)
            .map(Into::into)
            .ok_or_else(|| {
                PyValueError::new_err(format!("no path given and {} is not set", nist::FILE_ENV))
            })?,
    };
    existing(&path)?;
    let w = match wavelength {
        Some(w) => nist::Wavelength::Single(w),
        None => nist::Wavelength::Average,
    };
    let data = py
        .detach(|| nist::load(&path).and_then(|d| d.measurements(w)))
        .map_err(value_error)?;
    Ok(PyMeasurements { data })
}

/// Reads a CSV of measurements `theta_i,phi_i,theta_o,phi_o,brdf[,weight]` (degrees, sr⁻¹; header
/// optional, see the library's `measured::generic`).
#[pyfunction]
pub(crate) fn load_csv(py: Python<'_>, path: std::path::PathBuf) -> PyResult<PyMeasurements> {
    existing(&path)?;
    let data = py.detach(|| generic::load(&path)).map_err(value_error)?;
    Ok(PyMeasurements { data })
}

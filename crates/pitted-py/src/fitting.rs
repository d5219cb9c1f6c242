//! Fitting: the native fit result and the fit entry points behind `pitted.fit`.

use pitted::fitting::{self, is_angle_parameter, FitOptions, FitResult, ModelKind};
use pitted::measured::Measurement;
use pitted::OrenNayarVariant;
use pyo3::prelude::*;

use crate::array::*;
use crate::measured::PyMeasurements;

/// A fit as returned by the library (wrapped by the Python `FitResult` dataclass).
#[pyclass(name = "NativeFit", module = "pitted._pitted", frozen)]
pub(crate) struct NativeFit {
    pub(crate) fit: FitResult,
    /// Copies of the result's scalar summaries, exposed as read-only attributes.
    #[pyo3(get)]
    rms: f64,
    #[pyo3(get)]
    rel_rms: f64,
    #[pyo3(get)]
    n: usize,
    #[pyo3(get)]
    free_parameters: usize,
    #[pyo3(get)]
    bic: f64,
    #[pyo3(get)]
    converged: bool,
    #[pyo3(get)]
    at_bound: Vec<String>,
}

impl NativeFit {
    fn new(fit: FitResult) -> Self {
        NativeFit {
            rms: fit.rms,
            rel_rms: fit.rel_rms,
            n: fit.n,
            free_parameters: fit.free_parameters,
            bic: fit.bic,
            converged: fit.converged,
            at_bound: fit.at_bound.clone(),
            fit,
        }
    }
}

#[pymethods]
impl NativeFit {
    /// The model's name: pitted, pitted-mixture, oren-nayar or lambert.
    #[getter]
    fn model(&self) -> &'static str {
        self.fit.model.name()
    }
    /// `[(name, value)]`, angles (`aperture`, `sigma`) in degrees or radians.
    #[pyo3(signature = (*, degrees=true))]
    fn params(&self, degrees: bool) -> Vec<(String, f64)> {
        convert_params(&self.fit.params, degrees)
    }
    /// `[(name, standard error)]`, like `params`.
    #[pyo3(signature = (*, degrees=true))]
    fn stderr(&self, degrees: bool) -> Vec<(String, f64)> {
        convert_params(&self.fit.stderr, degrees)
    }
    #[getter]
    fn residuals(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let v = self.fit.residuals.clone();
        to_numpy(py, &[v.len()], v)
    }
    /// The fitted model's BRDF at the given directions (broadcast like `brdf`).
    #[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, degrees=true))]
    fn predict<'py>(
        &self,
        py: Python<'py>,
        theta_i: ArrayArg<'py>,
        phi_i: ArrayArg<'py>,
        theta_o: ArrayArg<'py>,
        phi_o: ArrayArg<'py>,
        degrees: bool,
    ) -> PyResult<Py<PyAny>> {
        let model = self.fit.model().map_err(value_error)?;
        let angles = [&theta_i, &phi_i, &theta_o, &phi_o];
        broadcast_directions(angles, &[], |shape, ops| {
            map_elements(py, shape, true, |j| {
                let (i, e) = directions(ops, j, degrees)?;
                Ok(model.checked_eval(&i, &e)?.total)
            })
        })
    }
}

pub(crate) fn convert_params(list: &[(String, f64)], degrees: bool) -> Vec<(String, f64)> {
    list.iter()
        .map(|(name, v)| {
            let v = if degrees && is_angle_parameter(name) {
                v.to_degrees()
            } else {
                *v
            };
            (name.clone(), v)
        })
        .collect()
}

pub(crate) fn model_kind(name: &str) -> PyResult<ModelKind> {
    name.parse::<ModelKind>().map_err(value_error)
}

/// Fits every model in `models` to every data set, in parallel: a list (per data set) of lists
/// (per model) of native results or `ValueError`s, each fit as `pitted.fit` documents it (which
/// calls this with one data set and one model).
#[pyfunction]
#[pyo3(signature = (datasets, models, *, use_weights=true, max_iterations=None, starts=None,
    mixture_apertures=None, qualitative=false, degrees=true))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn fit_many_native(
    py: Python<'_>,
    datasets: Vec<PyRef<'_, PyMeasurements>>,
    models: Vec<String>,
    use_weights: bool,
    max_iterations: Option<usize>,
    starts: Option<usize>,
    mixture_apertures: Option<Vec<f64>>,
    qualitative: bool,
    degrees: bool,
) -> PyResult<Vec<Vec<Py<PyAny>>>> {
    let kinds = models
        .iter()
        .map(|m| model_kind(m))
        .collect::<PyResult<Vec<_>>>()?;
    let mut options = FitOptions {
        use_weights,
        ..FitOptions::default()
    };
    if let Some(m) = max_iterations {
        options.max_iterations = m;
    }
    if let Some(k) = starts {
        options.starts = k;
    }
    if let Some(list) = mixture_apertures {
        options.mixture_apertures = list.into_iter().map(|a| angle(a, degrees)).collect();
    }
    if qualitative {
        options.oren_nayar_variant = OrenNayarVariant::Qualitative;
    }
    let sets: Vec<Vec<Measurement>> = datasets.iter().map(|d| d.data.clone()).collect();
    // one fit per (set, model) job, as `fit_many` does, so that Ctrl-C stops between fits
    let results = interruptible(py, sets.len() * kinds.len(), |cancel| {
        use rayon::prelude::*;
        let jobs: Vec<(usize, usize)> = (0..sets.len())
            .flat_map(|d| (0..kinds.len()).map(move |m| (d, m)))
            .collect();
        let flat: Vec<Option<Result<FitResult, pitted::Error>>> = jobs
            .par_iter()
            .map(|&(d, m)| {
                (!cancel.load(std::sync::atomic::Ordering::Relaxed))
                    .then(|| fitting::fit(&sets[d], kinds[m], &options))
            })
            .collect();
        let mut out: Vec<Vec<Result<FitResult, pitted::Error>>> =
            (0..sets.len()).map(|_| Vec::new()).collect();
        for ((d, _), r) in jobs.iter().zip(flat) {
            // every job ran unless cancelled, and a cancelled call returns its signal instead
            out[*d].push(r.unwrap_or_else(|| Err(pitted::Error::invalid("fit", "interrupted"))));
        }
        out
    })?;
    results
        .into_iter()
        .map(|row| {
            row.into_iter()
                .map(|r| match r {
                    Ok(fit) => Ok(Py::new(py, NativeFit::new(fit))?.into_any()),
                    Err(e) => Ok(value_error(e).into_value(py).into_any()),
                })
                .collect()
        })
        .collect()
}

/// The best of several fits to the same data (index into `fits`): models from simple to complex,
/// a more complex one wins only when its rel_rms is lower by more than the fraction `tolerance`.
/// None for no fits.
#[pyfunction]
#[pyo3(signature = (fits, tolerance=0.01))]
pub(crate) fn best_fit_index(fits: Vec<PyRef<'_, NativeFit>>, tolerance: f64) -> Option<usize> {
    let list: Vec<FitResult> = fits.iter().map(|f| f.fit.clone()).collect();
    let best = fitting::best_fit(&list, tolerance)?;
    list.iter().position(|f| std::ptr::eq(f, best))
}

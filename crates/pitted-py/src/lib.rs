//! Python bindings of `pitted`: numpy in, numpy out.
//!
//! Every function broadcasts its array arguments against each other like a numpy ufunc (scalars,
//! lists and arrays of any numeric dtype are accepted and converted to float64), releases the GIL
//! while it computes, and evaluates large arrays in parallel (rayon). Rejected inputs raise
//! `ValueError` with the library's message, the text the `pitted` CLI prints after `error: `; for
//! arrays it is the message of the first offending element in C order.

mod mitsuba_tables;

use numpy::ndarray::{ArrayD, ArrayViewD, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike};
use pitted::brdf::directional_albedo_quadrature;
use pitted::fitting::{self, is_angle_parameter, FitOptions, FitResult, ModelKind};
use pitted::imaging::{
    self, Albedo, DiameterDistribution, HistogramSpec, Layout, LayoutKind, LayoutSpec, PixelRect,
    PlacedPit, Projection, RadianceHistogram, Scene, SpectralAlbedo, TextonRenderer,
    TextonSettings, TextureRenderer, TextureSettings,
};
use pitted::measured::{curet, curet::CuretDatabase, generic, nist, Measurement};
use pitted::{
    ApertureDistribution, Brdf, Closed, Direction, Effects, Exact, Lambert, MonteCarlo, OrenNayar,
    OrenNayarVariant, PathTrace, Surface,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Four float64 arrays `(theta_i, phi_i, theta_o, phi_o)`.
type Angles4 = (Py<PyAny>, Py<PyAny>, Py<PyAny>, Py<PyAny>);

/// Any array-like argument, converted to float64 (numpy's `asarray(x, dtype=float64)`).
type ArrayArg<'py> = PyArrayLike<'py, f64, IxDyn, AllowTypeChange>;

/// Elements per work item; arrays from [`PARALLEL_MIN`] elements up are evaluated in parallel.
const CHUNK: usize = 1024;
const PARALLEL_MIN: usize = 4096;

fn value_error(e: pitted::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

// ---------------------------------------------------------------------------------------------
// Broadcasting

/// One operand, broadcast to the common shape and read by flat (C-order) index.
enum Operand<'a> {
    Const(f64),
    Slice(&'a [f64]),
    Owned(Vec<f64>),
}

impl Operand<'_> {
    #[inline]
    fn at(&self, k: usize) -> f64 {
        match self {
            Operand::Const(v) => *v,
            Operand::Slice(s) => s[k],
            Operand::Owned(v) => v[k],
        }
    }
    fn constant(&self) -> Option<f64> {
        match self {
            Operand::Const(v) => Some(*v),
            _ => None,
        }
    }
}

/// numpy's broadcasting rule; the error names the operands (0-d ones left out) and their shapes.
fn broadcast_shape(shapes: &[&[usize]], names: &[&str]) -> PyResult<Vec<usize>> {
    let ndim = shapes.iter().map(|s| s.len()).max().unwrap_or(0);
    let mut out = vec![1usize; ndim];
    for s in shapes {
        for (k, &d) in s.iter().rev().enumerate() {
            let slot = &mut out[ndim - 1 - k];
            if *slot == 1 {
                *slot = d;
            } else if d != 1 && d != *slot {
                let text: Vec<String> = shapes
                    .iter()
                    .zip(names)
                    .filter(|(s, _)| !s.is_empty())
                    .map(|(s, name)| {
                        let dims: Vec<String> = s.iter().map(|d| d.to_string()).collect();
                        if dims.len() == 1 {
                            format!("{name} ({},)", dims[0])
                        } else {
                            format!("{name} ({})", dims.join(", "))
                        }
                    })
                    .collect();
                return Err(PyValueError::new_err(format!(
                    "operands could not be broadcast together: {}",
                    text.join(", ")
                )));
            }
        }
    }
    Ok(out)
}

fn operand<'a>(view: &'a ArrayViewD<'a, f64>, shape: &[usize]) -> Operand<'a> {
    if view.len() == 1 {
        return Operand::Const(*view.iter().next().expect("one element"));
    }
    if view.shape() == shape {
        if let Some(s) = view.as_slice() {
            return Operand::Slice(s);
        }
    }
    let b = view.broadcast(IxDyn(shape)).expect("shape checked");
    Operand::Owned(b.iter().copied().collect())
}

/// Broadcasts the views (named for errors); returns the common shape and the operands.
fn broadcast<'a>(
    views: &'a [ArrayViewD<'a, f64>],
    names: &[&str],
) -> PyResult<(Vec<usize>, Vec<Operand<'a>>)> {
    let shapes: Vec<&[usize]> = views.iter().map(|v| v.shape()).collect();
    let shape = broadcast_shape(&shapes, names)?;
    let ops = views.iter().map(|v| operand(v, &shape)).collect();
    Ok((shape, ops))
}

// ---------------------------------------------------------------------------------------------
// Evaluation

/// Evaluates `f(state, index, out)` for every index in `0..n`, `k` outputs each, in parallel for
/// large `n`; one `state` (a model cache) per work item. Returns the outputs interleaved, or the
/// error of the smallest failing index (deterministic, whatever the scheduling).
fn evaluate<S, M, F>(n: usize, k: usize, make: M, f: F) -> Result<Vec<f64>, pitted::Error>
where
    M: Fn() -> S + Sync,
    F: Fn(&mut S, usize, &mut [f64]) -> Result<(), pitted::Error> + Sync,
{
    let mut out = vec![0.0; n * k];
    if k == 0 || n == 0 {
        return Ok(out);
    }
    let failed = AtomicUsize::new(usize::MAX);
    let run = |c: usize, chunk: &mut [f64]| {
        let start = c * CHUNK;
        if failed.load(Ordering::Relaxed) < start {
            return;
        }
        let mut state = make();
        for (j, slot) in chunk.chunks_mut(k).enumerate() {
            if f(&mut state, start + j, slot).is_err() {
                failed.fetch_min(start + j, Ordering::Relaxed);
                return;
            }
        }
    };
    if n >= PARALLEL_MIN && rayon::current_num_threads() > 1 {
        out.par_chunks_mut(CHUNK * k)
            .enumerate()
            .for_each(|(c, chunk)| run(c, chunk));
    } else {
        out.chunks_mut(CHUNK * k)
            .enumerate()
            .for_each(|(c, chunk)| run(c, chunk));
    }
    let bad = failed.into_inner();
    if bad != usize::MAX {
        let mut state = make();
        let mut tmp = vec![0.0; k];
        return Err(match f(&mut state, bad, &mut tmp) {
            Err(e) => e,
            Ok(()) => pitted::Error::invalid("evaluation", "failed"),
        });
    }
    Ok(out)
}

/// A float64 array of `shape` from a flat C-order vector; a numpy float64 scalar for shape `()`,
/// as numpy's ufuncs return for scalar inputs.
fn to_numpy(py: Python<'_>, shape: &[usize], data: Vec<f64>) -> PyResult<Py<PyAny>> {
    let arr = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py);
    if shape.is_empty() {
        Ok(arr.as_any().get_item(PyTuple::empty(py))?.unbind())
    } else {
        Ok(arr.into_any().unbind())
    }
}

/// Splits `k` interleaved outputs into `k` arrays.
fn split(py: Python<'_>, shape: &[usize], k: usize, data: Vec<f64>) -> PyResult<Vec<Py<PyAny>>> {
    (0..k)
        .map(|j| to_numpy(py, shape, data.iter().skip(j).step_by(k).copied().collect()))
        .collect()
}

fn angle(x: f64, degrees: bool) -> f64 {
    if degrees {
        x.to_radians()
    } else {
        x
    }
}

// ---------------------------------------------------------------------------------------------
// The pitted models

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Method {
    Exact,
    Closed,
    MonteCarlo,
    PathTrace,
}

impl Method {
    fn parse(name: &str) -> PyResult<Method> {
        Ok(match name.to_ascii_lowercase().replace('_', "-").as_str() {
            "exact" => Method::Exact,
            "closed" => Method::Closed,
            "montecarlo" | "monte-carlo" => Method::MonteCarlo,
            "pathtrace" | "path-trace" => Method::PathTrace,
            _ => return Err(PyValueError::new_err(format!(
                "method must be one of 'exact', 'closed', 'montecarlo', 'pathtrace', got '{name}'"
            ))),
        })
    }
}

/// How the apertures are given (radians).
#[derive(Clone, Debug)]
enum Apertures {
    /// One aperture per element (the `aperture` operand).
    Single,
    /// `apertures=[(aperture, weight), ...]`.
    Weighted(Vec<(f64, f64)>),
    /// `aperture_range=(min, max)`, 24-point Gauss–Legendre like the CLI.
    Range(f64, f64),
}

/// Everything but the per-element operands.
#[derive(Clone, Debug)]
struct ModelSpec {
    apertures: Apertures,
    method: Method,
    effects: Effects,
    samples: u64,
    seed: u64,
}

impl ModelSpec {
    /// The model for one element, validated in the CLI's order (surface, then model).
    fn model(
        &self,
        aperture: f64,
        albedo: f64,
        coverage: f64,
    ) -> Result<Box<dyn Brdf>, pitted::Error> {
        let dist = match &self.apertures {
            Apertures::Single => ApertureDistribution::Single(aperture),
            Apertures::Weighted(list) => ApertureDistribution::Weighted(list.clone()),
            Apertures::Range(min, max) => ApertureDistribution::Uniform {
                min: *min,
                max: *max,
                nodes: 24,
            },
        };
        let surface = Surface::new(albedo, coverage, dist)?;
        Ok(match self.method {
            Method::Exact => Box::new(Exact::new(surface).with_effects(self.effects)),
            Method::Closed => Box::new(Closed::new(surface)?),
            Method::MonteCarlo => Box::new(
                MonteCarlo::new(surface, self.samples, self.seed)?.with_effects(self.effects),
            ),
            Method::PathTrace => Box::new(PathTrace::new(surface, self.samples, self.seed)?),
        })
    }
}

/// The last model built by a work item, reused while the parameters repeat.
struct ModelCache {
    key: [u64; 3],
    model: Option<Box<dyn Brdf>>,
}

impl ModelCache {
    fn new() -> Self {
        ModelCache {
            key: [0; 3],
            model: None,
        }
    }
    fn get(
        &mut self,
        spec: &ModelSpec,
        a: f64,
        r: f64,
        c: f64,
    ) -> Result<&dyn Brdf, pitted::Error> {
        let key = [a.to_bits(), r.to_bits(), c.to_bits()];
        if self.model.is_none() || self.key != key {
            self.model = Some(spec.model(a, r, c)?);
            self.key = key;
        }
        Ok(self.model.as_deref().expect("just set"))
    }
}

#[allow(clippy::too_many_arguments)]
fn spec_from_args(
    aperture: &Option<ArrayArg<'_>>,
    apertures: Option<Vec<(f64, f64)>>,
    aperture_range: Option<(f64, f64)>,
    method: &str,
    degrees: bool,
    interreflection: bool,
    cast_shadow: bool,
    interposition: bool,
    samples: u64,
    seed: u64,
) -> PyResult<ModelSpec> {
    let given = [
        aperture.is_some(),
        apertures.is_some(),
        aperture_range.is_some(),
    ];
    if given.iter().filter(|&&g| g).count() > 1 {
        return Err(PyValueError::new_err(
            "give at most one of aperture, apertures and aperture_range",
        ));
    }
    let apertures = if let Some(list) = apertures {
        Apertures::Weighted(
            list.into_iter()
                .map(|(a, w)| (angle(a, degrees), w))
                .collect(),
        )
    } else if let Some((lo, hi)) = aperture_range {
        Apertures::Range(angle(lo, degrees), angle(hi, degrees))
    } else {
        Apertures::Single
    };
    let method = Method::parse(method)?;
    let effects = Effects {
        interreflection,
        cast_shadow,
        interposition,
    };
    if effects != Effects::default() && !matches!(method, Method::Exact | Method::MonteCarlo) {
        return Err(PyValueError::new_err(
            "interreflection, cast_shadow and interposition can be switched off only with method 'exact' or 'montecarlo'",
        ));
    }
    Ok(ModelSpec {
        apertures,
        method,
        effects,
        samples,
        seed,
    })
}

/// Shared body of `brdf` and `brdf_parts`: `k = 1` gives the total, `k = 2` (single, multiple).
#[allow(clippy::too_many_arguments)]
fn brdf_impl(
    py: Python<'_>,
    k: usize,
    theta_i: ArrayArg<'_>,
    phi_i: ArrayArg<'_>,
    theta_o: ArrayArg<'_>,
    phi_o: ArrayArg<'_>,
    aperture: Option<ArrayArg<'_>>,
    albedo: ArrayArg<'_>,
    coverage: ArrayArg<'_>,
    spec: ModelSpec,
    degrees: bool,
) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let default_aperture = ArrayD::from_elem(IxDyn(&[]), if degrees { 90.0 } else { PI / 2.0 });
    let mut views = vec![
        theta_i.as_array(),
        phi_i.as_array(),
        theta_o.as_array(),
        phi_o.as_array(),
        albedo.as_array(),
        coverage.as_array(),
    ];
    views.push(match &aperture {
        Some(a) => a.as_array(),
        None => default_aperture.view(),
    });
    let names = [
        "theta_i", "phi_i", "theta_o", "phi_o", "albedo", "coverage", "aperture",
    ];
    let (shape, ops) = broadcast(&views, &names)?;
    let n: usize = shape.iter().product();
    let [ti, pi, to, po, rho, cov, ap] = &ops[..] else {
        unreachable!()
    };
    // One model for all elements when the surface parameters are scalars (validated first, as the
    // CLI validates the surface before the directions).
    let shared: Option<Box<dyn Brdf>> = match (ap.constant(), rho.constant(), cov.constant()) {
        (Some(a), Some(r), Some(c)) => {
            Some(spec.model(angle(a, degrees), r, c).map_err(value_error)?)
        }
        _ => None,
    };
    let out = py.detach(|| {
        evaluate(
            n,
            k,
            ModelCache::new,
            |cache: &mut ModelCache, j: usize, slot: &mut [f64]| {
                let model: &dyn Brdf = match &shared {
                    Some(m) => m.as_ref(),
                    None => cache.get(&spec, angle(ap.at(j), degrees), rho.at(j), cov.at(j))?,
                };
                let i = Direction::named(
                    angle(ti.at(j), degrees),
                    angle(pi.at(j), degrees),
                    "theta_i",
                    "phi_i",
                )?;
                let e = Direction::named(
                    angle(to.at(j), degrees),
                    angle(po.at(j), degrees),
                    "theta_o",
                    "phi_o",
                )?;
                let v = model.eval(&i, &e)?;
                if k == 1 {
                    slot[0] = v.total;
                } else {
                    slot[0] = v.single;
                    slot[1] = v.multiple;
                }
                Ok(())
            },
        )
    });
    Ok((shape, out.map_err(value_error)?))
}

/// The BRDF of a thoroughly pitted surface, sr⁻¹, for light from (theta_i, phi_i) seen from
/// (theta_o, phi_o).
///
/// All array arguments broadcast against each other like a numpy ufunc: the four angles and the
/// surface parameters `aperture`, `albedo`, `coverage`. Angles (including `aperture` and
/// `aperture_range`/`apertures`) are in degrees, or radians with `degrees=False`. Returns float64
/// (a numpy scalar for scalar inputs).
///
/// - `aperture`: pit aperture Ψ in (0°, 90°] (default 90°, hemispherical pits); or instead
///   `apertures=[(aperture, weight), ...]` (orifice-area weights) or `aperture_range=(min, max)`
///   (uniform, 24-point Gauss–Legendre), like the CLI's `--apertures` and `--aperture-range`.
/// - `albedo`: micro-scale albedo ρ in [0, 1]; `coverage`: fraction of the area covered by pit
///   orifices, in [0, 1].
/// - `method`: `"exact"` (closed form, any geometry), `"closed"` (the paper's eqs. 26–29:
///   hemispherical pits, plane of incidence), `"montecarlo"` or `"pathtrace"` (seeded, `samples`
///   per evaluation).
/// - `interreflection`, `cast_shadow`, `interposition`: switch effects off (exact, montecarlo).
///
/// Invalid arguments raise `ValueError` with the library's message (the CLI's text after
/// `error: `).
#[pyfunction]
#[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, aperture=None, albedo=None, coverage=None,
    method="exact", degrees=true, apertures=None, aperture_range=None, interreflection=true,
    cast_shadow=true, interposition=true, samples=100_000, seed=1),
    text_signature = "(theta_i, phi_i, theta_o, phi_o, *, aperture=90.0, albedo=1.0, coverage=1.0, \
    method='exact', degrees=True, apertures=None, aperture_range=None, interreflection=True, \
    cast_shadow=True, interposition=True, samples=100000, seed=1)")]
#[allow(clippy::too_many_arguments)]
fn brdf<'py>(
    py: Python<'py>,
    theta_i: ArrayArg<'py>,
    phi_i: ArrayArg<'py>,
    theta_o: ArrayArg<'py>,
    phi_o: ArrayArg<'py>,
    aperture: Option<ArrayArg<'py>>,
    albedo: Option<ArrayArg<'py>>,
    coverage: Option<ArrayArg<'py>>,
    method: &str,
    degrees: bool,
    apertures: Option<Vec<(f64, f64)>>,
    aperture_range: Option<(f64, f64)>,
    interreflection: bool,
    cast_shadow: bool,
    interposition: bool,
    samples: u64,
    seed: u64,
) -> PyResult<Py<PyAny>> {
    let spec = spec_from_args(
        &aperture,
        apertures,
        aperture_range,
        method,
        degrees,
        interreflection,
        cast_shadow,
        interposition,
        samples,
        seed,
    )?;
    let (albedo, coverage) = (or_one(py, albedo)?, or_one(py, coverage)?);
    let (shape, out) = brdf_impl(
        py, 1, theta_i, phi_i, theta_o, phi_o, aperture, albedo, coverage, spec, degrees,
    )?;
    to_numpy(py, &shape, out)
}

/// The BRDF split into its singly and multiply scattered parts: returns `(single, multiple)`,
/// float64, with `single + multiple == brdf(...)`. For a partly covered surface `single` includes
/// the flat plane. Arguments as `brdf`.
#[pyfunction]
#[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, aperture=None, albedo=None, coverage=None,
    method="exact", degrees=true, apertures=None, aperture_range=None, interreflection=true,
    cast_shadow=true, interposition=true, samples=100_000, seed=1),
    text_signature = "(theta_i, phi_i, theta_o, phi_o, *, aperture=90.0, albedo=1.0, coverage=1.0, \
    method='exact', degrees=True, apertures=None, aperture_range=None, interreflection=True, \
    cast_shadow=True, interposition=True, samples=100000, seed=1)")]
#[allow(clippy::too_many_arguments)]
fn brdf_parts<'py>(
    py: Python<'py>,
    theta_i: ArrayArg<'py>,
    phi_i: ArrayArg<'py>,
    theta_o: ArrayArg<'py>,
    phi_o: ArrayArg<'py>,
    aperture: Option<ArrayArg<'py>>,
    albedo: Option<ArrayArg<'py>>,
    coverage: Option<ArrayArg<'py>>,
    method: &str,
    degrees: bool,
    apertures: Option<Vec<(f64, f64)>>,
    aperture_range: Option<(f64, f64)>,
    interreflection: bool,
    cast_shadow: bool,
    interposition: bool,
    samples: u64,
    seed: u64,
) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
    let spec = spec_from_args(
        &aperture,
        apertures,
        aperture_range,
        method,
        degrees,
        interreflection,
        cast_shadow,
        interposition,
        samples,
        seed,
    )?;
    let (albedo, coverage) = (or_one(py, albedo)?, or_one(py, coverage)?);
    let (shape, out) = brdf_impl(
        py, 2, theta_i, phi_i, theta_o, phi_o, aperture, albedo, coverage, spec, degrees,
    )?;
    let mut parts = split(py, &shape, 2, out)?;
    let multiple = parts.pop().expect("two parts");
    let single = parts.pop().expect("two parts");
    Ok((single, multiple))
}

/// The default 1.0 for an omitted array argument.
fn or_one<'py>(py: Python<'py>, a: Option<ArrayArg<'py>>) -> PyResult<ArrayArg<'py>> {
    match a {
        Some(a) => Ok(a),
        None => 1.0f64.into_pyobject(py)?.as_any().extract(),
    }
}

/// The exact BRDF for unit vectors in the local frame (normal +z), sr⁻¹: the kernel of the Mitsuba
/// plugin. `wi` (towards the source) and `wo` (towards the viewer) have shape `(..., 3)` and need
/// not be normalised; their leading shapes broadcast with `aperture` (radians), `albedo` and
/// `coverage`. Returns 0 where either vector is at or below the horizon (z ≤ 0) or not finite,
/// instead of raising.
#[pyfunction]
#[pyo3(signature = (wi, wo, *, aperture=None, albedo=None, coverage=None),
    text_signature = "(wi, wo, *, aperture=1.5707963267948966, albedo=1.0, coverage=1.0)")]
fn brdf_local<'py>(
    py: Python<'py>,
    wi: ArrayArg<'py>,
    wo: ArrayArg<'py>,
    aperture: Option<ArrayArg<'py>>,
    albedo: Option<ArrayArg<'py>>,
    coverage: Option<ArrayArg<'py>>,
) -> PyResult<Py<PyAny>> {
    let (albedo, coverage) = (or_one(py, albedo)?, or_one(py, coverage)?);
    let (wi_arr, wo_arr) = (wi.as_array(), wo.as_array());
    let (wi, wo) = (&wi_arr, &wo_arr);
    for (name, w) in [("wi", wi), ("wo", wo)] {
        if w.ndim() == 0 || *w.shape().last().expect("ndim > 0") != 3 {
            return Err(PyValueError::new_err(format!(
                "{name} must have shape (..., 3), got {:?}",
                w.shape()
            )));
        }
    }
    fn split3<'a>(w: &ArrayViewD<'a, f64>) -> [ArrayViewD<'a, f64>; 3] {
        let last = w.ndim() - 1;
        std::array::from_fn(|c| w.clone().index_axis_move(numpy::ndarray::Axis(last), c))
    }
    let [ix, iy, iz] = split3(wi);
    let [ox, oy, oz] = split3(wo);
    let default_aperture = ArrayD::from_elem(IxDyn(&[]), PI / 2.0);
    let views = vec![
        ix,
        iy,
        iz,
        ox,
        oy,
        oz,
        match &aperture {
            Some(a) => a.as_array(),
            None => default_aperture.view(),
        },
        albedo.as_array(),
        coverage.as_array(),
    ];
    let names = [
        "wi", "wi", "wi", "wo", "wo", "wo", "aperture", "albedo", "coverage",
    ];
    let (shape, ops) = broadcast(&views, &names)?;
    let n: usize = shape.iter().product();
    let spec = ModelSpec {
        apertures: Apertures::Single,
        method: Method::Exact,
        effects: Effects::default(),
        samples: 0,
        seed: 0,
    };
    let (ap, rho, cov) = (&ops[6], &ops[7], &ops[8]);
    let shared: Option<Box<dyn Brdf>> = match (ap.constant(), rho.constant(), cov.constant()) {
        (Some(a), Some(r), Some(c)) => Some(spec.model(a, r, c).map_err(value_error)?),
        _ => None,
    };
    let direction = |x: f64, y: f64, z: f64| -> Option<Direction> {
        if !(z > 0.0 && x.is_finite() && y.is_finite() && z.is_finite()) {
            return None;
        }
        Direction::new(x.hypot(y).atan2(z), y.atan2(x)).ok()
    };
    let out = py.detach(|| {
        evaluate(n, 1, ModelCache::new, |cache: &mut ModelCache, j, slot| {
            let (Some(i), Some(e)) = (
                direction(ops[0].at(j), ops[1].at(j), ops[2].at(j)),
                direction(ops[3].at(j), ops[4].at(j), ops[5].at(j)),
            ) else {
                slot[0] = 0.0;
                return Ok(());
            };
            let model: &dyn Brdf = match &shared {
                Some(m) => m.as_ref(),
                None => cache.get(&spec, ap.at(j), rho.at(j), cov.at(j))?,
            };
            slot[0] = model.eval(&i, &e)?.total;
            Ok(())
        })
    });
    to_numpy(py, &shape, out.map_err(value_error)?)
}

// ---------------------------------------------------------------------------------------------
// Reference models

/// The Oren–Nayar BRDF (MATH.md §6), sr⁻¹: the full model with its interreflection term, or the
/// qualitative model with `qualitative=True`. `albedo` ρ in [0, 1], roughness `sigma` in
/// [0°, 90°] (radians with `degrees=False`); arrays broadcast like `brdf`.
#[pyfunction]
#[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, albedo=None, sigma=None, qualitative=false,
    degrees=true),
    text_signature = "(theta_i, phi_i, theta_o, phi_o, *, albedo=1.0, sigma=30.0, qualitative=False, degrees=True)")]
#[allow(clippy::too_many_arguments)]
fn oren_nayar<'py>(
    py: Python<'py>,
    theta_i: ArrayArg<'py>,
    phi_i: ArrayArg<'py>,
    theta_o: ArrayArg<'py>,
    phi_o: ArrayArg<'py>,
    albedo: Option<ArrayArg<'py>>,
    sigma: Option<ArrayArg<'py>>,
    qualitative: bool,
    degrees: bool,
) -> PyResult<Py<PyAny>> {
    let albedo = or_one(py, albedo)?;
    let default_sigma = ArrayD::from_elem(IxDyn(&[]), angle_default(30.0, degrees));
    let views = vec![
        theta_i.as_array(),
        phi_i.as_array(),
        theta_o.as_array(),
        phi_o.as_array(),
        albedo.as_array(),
        match &sigma {
            Some(s) => s.as_array(),
            None => default_sigma.view(),
        },
    ];
    let names = ["theta_i", "phi_i", "theta_o", "phi_o", "albedo", "sigma"];
    let (shape, ops) = broadcast(&views, &names)?;
    let n: usize = shape.iter().product();
    let variant = if qualitative {
        OrenNayarVariant::Qualitative
    } else {
        OrenNayarVariant::Full
    };
    let out = py.detach(|| {
        evaluate(
            n,
            1,
            || (),
            |_, j, slot| {
                let model = OrenNayar::new(ops[4].at(j), angle(ops[5].at(j), degrees), variant)?;
                let (i, e) = directions(&ops, j, degrees)?;
                slot[0] = model.eval(&i, &e)?.total;
                Ok(())
            },
        )
    });
    to_numpy(py, &shape, out.map_err(value_error)?)
}

fn angle_default(deg: f64, degrees: bool) -> f64 {
    if degrees {
        deg
    } else {
        deg.to_radians()
    }
}

fn directions(
    ops: &[Operand<'_>],
    j: usize,
    degrees: bool,
) -> Result<(Direction, Direction), pitted::Error> {
    let i = Direction::named(
        angle(ops[0].at(j), degrees),
        angle(ops[1].at(j), degrees),
        "theta_i",
        "phi_i",
    )?;
    let e = Direction::named(
        angle(ops[2].at(j), degrees),
        angle(ops[3].at(j), degrees),
        "theta_o",
        "phi_o",
    )?;
    Ok((i, e))
}

/// The Lambertian BRDF ρ/π, sr⁻¹, broadcast over the directions (which are validated) and
/// `albedo` in [0, 1].
#[pyfunction]
#[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, albedo=None, degrees=true),
    text_signature = "(theta_i, phi_i, theta_o, phi_o, *, albedo=1.0, degrees=True)")]
#[allow(clippy::too_many_arguments)]
fn lambert<'py>(
    py: Python<'py>,
    theta_i: ArrayArg<'py>,
    phi_i: ArrayArg<'py>,
    theta_o: ArrayArg<'py>,
    phi_o: ArrayArg<'py>,
    albedo: Option<ArrayArg<'py>>,
    degrees: bool,
) -> PyResult<Py<PyAny>> {
    let albedo = or_one(py, albedo)?;
    let views = vec![
        theta_i.as_array(),
        phi_i.as_array(),
        theta_o.as_array(),
        phi_o.as_array(),
        albedo.as_array(),
    ];
    let names = ["theta_i", "phi_i", "theta_o", "phi_o", "albedo"];
    let (shape, ops) = broadcast(&views, &names)?;
    let n: usize = shape.iter().product();
    let out = py.detach(|| {
        evaluate(
            n,
            1,
            || (),
            |_, j, slot| {
                let model = Lambert::new(ops[4].at(j))?;
                let (i, e) = directions(&ops, j, degrees)?;
                slot[0] = model.eval(&i, &e)?.total;
                Ok(())
            },
        )
    });
    to_numpy(py, &shape, out.map_err(value_error)?)
}

// ---------------------------------------------------------------------------------------------
// Directional albedo

/// The directional albedo `∫ f(i, e) cos θo dω_e` of a pitted surface: the closed form
/// `coverage · Σ w ρ cos²(Ψ/2)/(1 − ρ sin²(Ψ/2)) + (1 − coverage) ρ` (independent of theta_i), or
/// with `integrate=True` the exact BRDF integrated by adaptive quadrature to relative `tolerance`
/// (as `pitted albedo` prints). Arrays `theta_i`, `aperture`, `albedo`, `coverage` broadcast;
/// angles in degrees unless `degrees=False`.
#[pyfunction]
#[pyo3(signature = (theta_i=None, *, aperture=None, albedo=None, coverage=None, apertures=None,
    aperture_range=None, integrate=false, tolerance=1e-9, degrees=true),
    text_signature = "(theta_i=0.0, *, aperture=90.0, albedo=1.0, coverage=1.0, apertures=None, \
    aperture_range=None, integrate=False, tolerance=1e-09, degrees=True)")]
#[allow(clippy::too_many_arguments)]
fn albedo<'py>(
    py: Python<'py>,
    theta_i: Option<ArrayArg<'py>>,
    aperture: Option<ArrayArg<'py>>,
    albedo: Option<ArrayArg<'py>>,
    coverage: Option<ArrayArg<'py>>,
    apertures: Option<Vec<(f64, f64)>>,
    aperture_range: Option<(f64, f64)>,
    integrate: bool,
    tolerance: f64,
    degrees: bool,
) -> PyResult<Py<PyAny>> {
    pitted::brdf::check_albedo_tolerance(tolerance).map_err(value_error)?;
    let spec = spec_from_args(
        &aperture,
        apertures,
        aperture_range,
        "exact",
        degrees,
        true,
        true,
        true,
        0,
        0,
    )?;
    let (albedo, coverage) = (or_one(py, albedo)?, or_one(py, coverage)?);
    let zero = ArrayD::from_elem(IxDyn(&[]), 0.0);
    let default_aperture = ArrayD::from_elem(IxDyn(&[]), angle_default(90.0, degrees));
    let views = vec![
        match &theta_i {
            Some(t) => t.as_array(),
            None => zero.view(),
        },
        match &aperture {
            Some(a) => a.as_array(),
            None => default_aperture.view(),
        },
        albedo.as_array(),
        coverage.as_array(),
    ];
    let names = ["theta_i", "aperture", "albedo", "coverage"];
    let (shape, ops) = broadcast(&views, &names)?;
    let n: usize = shape.iter().product();
    let out = py.detach(|| {
        evaluate(
            n,
            1,
            || (),
            |_, j, slot| {
                let dist = match &spec.apertures {
                    Apertures::Single => ApertureDistribution::Single(angle(ops[1].at(j), degrees)),
                    Apertures::Weighted(list) => ApertureDistribution::Weighted(list.clone()),
                    Apertures::Range(min, max) => ApertureDistribution::Uniform {
                        min: *min,
                        max: *max,
                        nodes: 24,
                    },
                };
                let surface = Surface::new(ops[2].at(j), ops[3].at(j), dist)?;
                let closed = surface.directional_albedo();
                let i = Direction::named(angle(ops[0].at(j), degrees), 0.0, "theta_i", "phi_i")?;
                slot[0] = if integrate {
                    directional_albedo_quadrature(&Exact::new(surface), &i, tolerance)?
                } else {
                    closed
                };
                Ok(())
            },
        )
    });
    to_numpy(py, &shape, out.map_err(value_error)?)
}

// ---------------------------------------------------------------------------------------------
// Measured data

fn degrees_of(x: f64, degrees: bool) -> f64 {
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
struct PyMeasurements {
    data: Vec<Measurement>,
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
        let views = vec![
            theta_i.as_array(),
            phi_i.as_array(),
            theta_o.as_array(),
            phi_o.as_array(),
            brdf.as_array(),
            weight.as_array(),
        ];
        let names = ["theta_i", "phi_i", "theta_o", "phi_o", "brdf", "weight"];
        let (shape, ops) = broadcast(&views, &names)?;
        let n: usize = shape.iter().product();
        let data = (0..n)
            .map(|j| {
                let (i, e) = directions(&ops, j, degrees)?;
                Measurement::new(i, e, ops[4].at(j), ops[5].at(j))
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(value_error)?;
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
fn existing(path: &std::path::Path) -> PyResult<()> {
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
struct PyCuret {
    db: CuretDatabase,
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
fn load_curet(py: Python<'_>, directory: Option<std::path::PathBuf>) -> PyResult<PyCuret> {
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
fn load_nist(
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
fn load_csv(py: Python<'_>, path: std::path::PathBuf) -> PyResult<PyMeasurements> {
    existing(&path)?;
    let data = py.detach(|| generic::load(&path)).map_err(value_error)?;
    Ok(PyMeasurements { data })
}

// ---------------------------------------------------------------------------------------------
// Fitting

/// A fit as returned by the library (wrapped by the Python `FitResult` dataclass).
#[pyclass(name = "NativeFit", module = "pitted._pitted", frozen)]
struct NativeFit {
    fit: FitResult,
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
    fn at_bound(&self) -> Vec<String> {
        self.fit.at_bound.clone()
    }
    #[getter]
    fn rms(&self) -> f64 {
        self.fit.rms
    }
    #[getter]
    fn rel_rms(&self) -> f64 {
        self.fit.rel_rms
    }
    #[getter]
    fn n(&self) -> usize {
        self.fit.n
    }
    #[getter]
    fn free_parameters(&self) -> usize {
        self.fit.free_parameters
    }
    #[getter]
    fn bic(&self) -> f64 {
        self.fit.bic
    }
    #[getter]
    fn converged(&self) -> bool {
        self.fit.converged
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
        let views = vec![
            theta_i.as_array(),
            phi_i.as_array(),
            theta_o.as_array(),
            phi_o.as_array(),
        ];
        let names = ["theta_i", "phi_i", "theta_o", "phi_o"];
        let (shape, ops) = broadcast(&views, &names)?;
        let n: usize = shape.iter().product();
        let out = py.detach(|| {
            evaluate(
                n,
                1,
                || (),
                |_, j, slot| {
                    let (i, e) = directions(&ops, j, degrees)?;
                    slot[0] = model.eval(&i, &e)?.total;
                    Ok(())
                },
            )
        });
        to_numpy(py, &shape, out.map_err(value_error)?)
    }
}

fn convert_params(list: &[(String, f64)], degrees: bool) -> Vec<(String, f64)> {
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

fn fit_options(
    use_weights: bool,
    max_iterations: Option<usize>,
    starts: Option<usize>,
    mixture_apertures: Option<Vec<f64>>,
    qualitative: bool,
    degrees: bool,
) -> FitOptions {
    let mut o = FitOptions {
        use_weights,
        ..FitOptions::default()
    };
    if let Some(m) = max_iterations {
        o.max_iterations = m;
    }
    if let Some(k) = starts {
        o.starts = k;
    }
    if let Some(list) = mixture_apertures {
        o.mixture_apertures = list.into_iter().map(|a| angle(a, degrees)).collect();
    }
    if qualitative {
        o.oren_nayar_variant = OrenNayarVariant::Qualitative;
    }
    o
}

fn model_kind(name: &str) -> PyResult<ModelKind> {
    name.parse::<ModelKind>().map_err(value_error)
}

/// Fits a reflectance model to measurements by weighted least squares (bounded
/// Levenberg–Marquardt from a grid of starts; non-negative least squares for the mixture).
/// `model`: "pitted" (albedo, aperture, coverage), "pitted-mixture" (albedo, coverage, one
/// orifice-area weight per grid aperture), "oren-nayar" (sigma, albedo; `qualitative=True` for
/// the qualitative model) or "lambert" (albedo). Returns the native result that
/// `pitted.FitResult` wraps. Angles in degrees unless `degrees=False` (`mixture_apertures` too,
/// default 5°, 10°, ..., 90°). `max_iterations` (per start) and `starts` (Levenberg–Marquardt
/// starts from the best grid candidates) default to the library's settings; `use_weights=False`
/// weighs every measurement equally.
#[pyfunction]
#[pyo3(signature = (data, model="pitted", *, use_weights=true, max_iterations=None, starts=None,
    mixture_apertures=None, qualitative=false, degrees=true))]
#[allow(clippy::too_many_arguments)]
fn fit_native(
    py: Python<'_>,
    data: &PyMeasurements,
    model: &str,
    use_weights: bool,
    max_iterations: Option<usize>,
    starts: Option<usize>,
    mixture_apertures: Option<Vec<f64>>,
    qualitative: bool,
    degrees: bool,
) -> PyResult<NativeFit> {
    let kind = model_kind(model)?;
    let options = fit_options(
        use_weights,
        max_iterations,
        starts,
        mixture_apertures,
        qualitative,
        degrees,
    );
    let fit = py
        .detach(|| fitting::fit(&data.data, kind, &options))
        .map_err(value_error)?;
    Ok(NativeFit { fit })
}

/// Fits every model in `models` to every data set, in parallel: a list (per data set) of lists
/// (per model) of native results or `ValueError`s. Options as `fit`.
#[pyfunction]
#[pyo3(signature = (datasets, models, *, use_weights=true, max_iterations=None, starts=None,
    mixture_apertures=None, qualitative=false, degrees=true))]
#[allow(clippy::too_many_arguments)]
fn fit_many_native(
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
    let options = fit_options(
        use_weights,
        max_iterations,
        starts,
        mixture_apertures,
        qualitative,
        degrees,
    );
    let sets: Vec<Vec<Measurement>> = datasets.iter().map(|d| d.data.clone()).collect();
    let results = py.detach(|| fitting::fit_many(&sets, &kinds, &options));
    results
        .into_iter()
        .map(|row| {
            row.into_iter()
                .map(|r| match r {
                    Ok(fit) => Ok(Py::new(py, NativeFit { fit })?.into_any()),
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
fn best_fit_index(fits: Vec<PyRef<'_, NativeFit>>, tolerance: f64) -> Option<usize> {
    let list: Vec<FitResult> = fits.iter().map(|f| f.fit.clone()).collect();
    let best = fitting::best_fit(&list, tolerance)?;
    list.iter().position(|f| std::ptr::eq(f, best))
}

// ---------------------------------------------------------------------------------------------
// Imaging: textons, histograms, layouts, textures

/// The albedo of an image: a float (grey), three floats (linear sRGB) or, with `spectrum`, a
/// reflectance spectrum `[(nm, albedo), ...]` (rendered under D65, shown in linear sRGB).
fn image_albedo(albedo: &Bound<'_, PyAny>, spectrum: Option<Vec<(f64, f64)>>) -> PyResult<Albedo> {
    let a = if let Some(points) = spectrum {
        Albedo::Spectral(SpectralAlbedo::new(points).map_err(value_error)?)
    } else if let Ok(v) = albedo.extract::<f64>() {
        Albedo::Grey(v)
    } else if let Ok(v) = albedo.extract::<Vec<f64>>() {
        match v.as_slice() {
            [r, g, b] => Albedo::Rgb([*r, *g, *b]),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "albedo must be one value or three (R, G, B), got {} values",
                    v.len()
                )))
            }
        }
    } else {
        return Err(PyValueError::new_err(
            "albedo must be a number or a sequence of three (R, G, B)",
        ));
    };
    a.validate().map_err(value_error)?;
    Ok(a)
}

fn projection(name: &str) -> PyResult<Projection> {
    match name {
        "view" => Ok(Projection::View),
        "plane" => Ok(Projection::Plane),
        _ => Err(PyValueError::new_err(format!(
            "projection must be 'view' or 'plane', got '{name}'"
        ))),
    }
}

#[allow(clippy::too_many_arguments)]
fn image_scene(
    theta_i: f64,
    phi_i: f64,
    theta_o: f64,
    phi_o: f64,
    albedo: &Bound<'_, PyAny>,
    spectrum: Option<Vec<(f64, f64)>>,
    degrees: bool,
) -> PyResult<Scene> {
    let i = Direction::named(
        angle(theta_i, degrees),
        angle(phi_i, degrees),
        "theta_i",
        "phi_i",
    )
    .map_err(value_error)?;
    let e = Direction::named(
        angle(theta_o, degrees),
        angle(phi_o, degrees),
        "theta_o",
        "phi_o",
    )
    .map_err(value_error)?;
    Ok(Scene::new(i, e, image_albedo(albedo, spectrum)?))
}

/// An image as a float32 array `(height, width)` or `(height, width, channels)`.
fn image_array(
    py: Python<'_>,
    h: usize,
    w: usize,
    nc: usize,
    data: Vec<f32>,
) -> PyResult<Py<PyAny>> {
    let shape: Vec<usize> = if nc == 1 { vec![h, w] } else { vec![h, w, nc] };
    let arr = ArrayD::from_shape_vec(IxDyn(&shape), data)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(arr.into_pyarray(py).into_any().unbind())
}

fn histogram_dict<'py>(py: Python<'py>, hist: &RadianceHistogram) -> PyResult<Bound<'py, PyDict>> {
    let n = hist.bins();
    let d = PyDict::new(py);
    let mut edges: Vec<f64> = (0..n).map(|k| hist.bin_edges(k).0).collect();
    edges.push(hist.range().1);
    let mut counts = Vec::with_capacity(3 * n);
    for k in 0..n {
        counts.extend_from_slice(&hist.counts(k));
    }
    let counts = ArrayD::from_shape_vec(IxDyn(&[n, 3]), counts)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let (below, above) = hist.out_of_range();
    d.set_item("edges", to_numpy(py, &[n + 1], edges)?)?;
    d.set_item("counts", counts.into_pyarray(py))?;
    d.set_item("below", below.to_vec())?;
    d.set_item("above", above.to_vec())?;
    d.set_item("excluded_plane_samples", hist.excluded_plane_samples())?;
    d.set_item("include_plane", hist.includes_plane())?;
    d.set_item("range", hist.range())?;
    Ok(d)
}

fn histogram_spec(bins: usize, range: Option<(f64, f64)>, include_plane: bool) -> HistogramSpec {
    HistogramSpec {
        bins,
        range,
        include_plane,
    }
}

/// A validated texton set-up (the Python `pitted.texton` / `pitted.texton_histogram` use it).
#[pyclass(name = "TextonRenderer", module = "pitted._pitted", frozen)]
struct PyTextonRenderer {
    renderer: TextonRenderer,
}

#[pymethods]
impl PyTextonRenderer {
    /// Renders the image: a dict of numpy arrays and statistics.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = py.detach(|| self.renderer.render());
        let (w, h, nc) = (t.width(), t.height(), t.channels());
        let d = PyDict::new(py);
        d.set_item(
            "radiance",
            image_array(py, h, w, nc, t.radiance().to_vec())?,
        )?;
        d.set_item("single", image_array(py, h, w, nc, t.single().to_vec())?)?;
        d.set_item("multiple", image_array(py, h, w, nc, t.multiple())?)?;
        let mut classes = Vec::with_capacity(w * h * 3);
        for y in 0..h {
            for x in 0..w {
                classes.extend_from_slice(&t.class_fractions(x, y));
            }
        }
        d.set_item(
            "classes",
            image_array(py, h, w, 3, classes.iter().map(|&c| c as f32).collect())?,
        )?;
        d.set_item("samples_per_pixel", t.samples_per_pixel())?;
        d.set_item("pixel_size", t.pixel_size())?;
        d.set_item("plane_radiance", t.plane_radiance())?;
        d.set_item("mean_radiance", t.mean_radiance())?;
        d.set_item("orifice_mean_radiance", t.orifice_mean_radiance())?;
        d.set_item("orifice_mean_parts", t.orifice_mean_parts())?;
        d.set_item("orifice_fraction", t.orifice_fraction())?;
        d.set_item("sampled_orifice_fraction", t.sampled_orifice_fraction())?;
        d.set_item("class_samples", t.class_samples().to_vec())?;
        d.set_item("max_pixel", t.max_pixel())?;
        Ok(d)
    }

    /// The area-weighted radiance histogram (luminance for colour) as a dict.
    #[pyo3(signature = (bins=64, range=None, include_plane=true))]
    fn histogram<'py>(
        &self,
        py: Python<'py>,
        bins: usize,
        range: Option<(f64, f64)>,
        include_plane: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let spec = histogram_spec(bins, range, include_plane);
        let hist = py
            .detach(|| self.renderer.histogram(&spec))
            .map_err(value_error)?;
        histogram_dict(py, &hist)
    }
}

/// Validates a texton set-up: the image of one pit of unit sphere radius with `margin` orifice
/// radii of plane around it, orthographic, `samples_per_pixel` (a perfect square) stratified samples
/// per pixel at the strata centres or jittered by `jitter_seed`. Angles in degrees unless
/// `degrees=False`.
#[pyfunction]
#[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, aperture=90.0, albedo=None, spectrum=None,
    width=256, height=256, samples_per_pixel=16, margin=0.25, projection="view", jitter_seed=None,
    degrees=true))]
#[allow(clippy::too_many_arguments)]
fn texton_renderer(
    py: Python<'_>,
    theta_i: f64,
    phi_i: f64,
    theta_o: f64,
    phi_o: f64,
    aperture: f64,
    albedo: Option<Bound<'_, PyAny>>,
    spectrum: Option<Vec<(f64, f64)>>,
    width: usize,
    height: usize,
    samples_per_pixel: u32,
    margin: f64,
    projection: &str,
    jitter_seed: Option<u64>,
    degrees: bool,
) -> PyResult<PyTextonRenderer> {
    let albedo = albedo.unwrap_or_else(|| 1.0f64.into_pyobject(py).expect("float").into_any());
    let scene = image_scene(theta_i, phi_i, theta_o, phi_o, &albedo, spectrum, degrees)?;
    let settings = TextonSettings {
        width,
        height,
        samples_per_pixel,
        margin,
        projection: self::projection(projection)?,
        jitter_seed,
    };
    let renderer =
        TextonRenderer::new(angle(aperture, degrees), &scene, &settings).map_err(value_error)?;
    Ok(PyTextonRenderer { renderer })
}

/// Pits on a periodic patch `[0, width) × [0, height)` (plane units, e.g. pixels): orifice centres
/// `x`, `y`, orifice diameters and apertures (degrees). `Layout(width, height, x, y, diameter,
/// aperture=90.0, *, degrees=True)` takes explicit pits (validated: inside the patch, not
/// overlapping); `pitted.layout(...)` generates one.
#[pyclass(name = "Layout", module = "pitted", frozen)]
struct PyLayout {
    layout: Layout,
}

#[pymethods]
impl PyLayout {
    #[new]
    #[pyo3(signature = (width, height, x, y, diameter, aperture=None, *, degrees=true))]
    #[allow(clippy::too_many_arguments)]
    fn new<'py>(
        py: Python<'py>,
        width: f64,
        height: f64,
        x: ArrayArg<'py>,
        y: ArrayArg<'py>,
        diameter: ArrayArg<'py>,
        aperture: Option<ArrayArg<'py>>,
        degrees: bool,
    ) -> PyResult<Self> {
        let aperture = match aperture {
            Some(a) => a,
            None => angle_default(90.0, degrees)
                .into_pyobject(py)?
                .as_any()
                .extract()?,
        };
        let views = vec![
            x.as_array(),
            y.as_array(),
            diameter.as_array(),
            aperture.as_array(),
        ];
        let (shape, ops) = broadcast(&views, &["x", "y", "diameter", "aperture"])?;
        let n: usize = shape.iter().product();
        let pits = (0..n)
            .map(|j| PlacedPit {
                x: ops[0].at(j),
                y: ops[1].at(j),
                diameter: ops[2].at(j),
                aperture: angle(ops[3].at(j), degrees),
            })
            .collect();
        let layout = Layout::from_pits(width, height, pits).map_err(value_error)?;
        Ok(PyLayout { layout })
    }
    /// Width of the patch.
    #[getter]
    fn width(&self) -> f64 {
        self.layout.width()
    }
    /// Height of the patch.
    #[getter]
    fn height(&self) -> f64 {
        self.layout.height()
    }
    /// Fraction of the patch covered by orifices.
    #[getter]
    fn coverage(&self) -> f64 {
        self.layout.coverage()
    }
    /// Orifice centres, x.
    #[getter]
    fn x(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |p| p.x)
    }
    /// Orifice centres, y.
    #[getter]
    fn y(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |p| p.y)
    }
    /// Orifice diameters.
    #[getter]
    fn diameter(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |p| p.diameter)
    }
    /// Apertures, degrees.
    #[getter]
    fn aperture(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |p| p.aperture.to_degrees())
    }
    /// `[(aperture in degrees, orifice-area weight)]` of the distinct apertures.
    fn aperture_weights(&self) -> Vec<(f64, f64)> {
        self.layout
            .aperture_weights()
            .into_iter()
            .map(|(a, w)| (a.to_degrees(), w))
            .collect()
    }
    fn __len__(&self) -> usize {
        self.layout.pits().len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Layout(width={}, height={}, pits={}, coverage={:.4})",
            self.layout.width(),
            self.layout.height(),
            self.layout.pits().len(),
            self.layout.coverage()
        )
    }
}

impl PyLayout {
    fn column(&self, py: Python<'_>, f: impl Fn(&PlacedPit) -> f64) -> PyResult<Py<PyAny>> {
        let v: Vec<f64> = self.layout.pits().iter().map(f).collect();
        to_numpy(py, &[v.len()], v)
    }
}

/// Lays out non-overlapping pits on a periodic `width × height` patch (plane units) covering the
/// fraction `coverage` (in [0, 1)): `kind` "rsa" (random sequential adsorption), "hex" (hexagonal)
/// or "poisson" (Poisson disk); orifice diameters fixed (`diameter`), uniform
/// (`diameter_range=(min, max)`) or log-normal (`diameter_lognormal=(median, sigma)`); apertures
/// `aperture` (degrees) or `apertures=[(aperture, weight), ...]` or `aperture_range=(min, max)`;
/// `seed` makes it reproducible.
#[pyfunction]
#[pyo3(signature = (width, height, *, coverage, diameter=None, diameter_range=None,
    diameter_lognormal=None, aperture=None, apertures=None, aperture_range=None, kind="rsa", seed=1,
    degrees=true))]
#[allow(clippy::too_many_arguments)]
fn layout(
    py: Python<'_>,
    width: f64,
    height: f64,
    coverage: f64,
    diameter: Option<f64>,
    diameter_range: Option<(f64, f64)>,
    diameter_lognormal: Option<(f64, f64)>,
    aperture: Option<f64>,
    apertures: Option<Vec<(f64, f64)>>,
    aperture_range: Option<(f64, f64)>,
    kind: &str,
    seed: u64,
    degrees: bool,
) -> PyResult<PyLayout> {
    let diameters = match (diameter, diameter_range, diameter_lognormal) {
        (Some(d), None, None) => DiameterDistribution::Fixed(d),
        (None, Some((min, max)), None) => DiameterDistribution::Uniform { min, max },
        (None, None, Some((median, sigma))) => DiameterDistribution::LogNormal { median, sigma },
        _ => {
            return Err(PyValueError::new_err(
                "give exactly one of diameter, diameter_range and diameter_lognormal",
            ))
        }
    };
    let given = [
        aperture.is_some(),
        apertures.is_some(),
        aperture_range.is_some(),
    ];
    if given.iter().filter(|&&g| g).count() > 1 {
        return Err(PyValueError::new_err(
            "give at most one of aperture, apertures and aperture_range",
        ));
    }
    let apertures = if let Some(list) = apertures {
        ApertureDistribution::Weighted(
            list.into_iter()
                .map(|(a, w)| (angle(a, degrees), w))
                .collect(),
        )
    } else if let Some((lo, hi)) = aperture_range {
        ApertureDistribution::Uniform {
            min: angle(lo, degrees),
            max: angle(hi, degrees),
            nodes: 24,
        }
    } else {
        ApertureDistribution::Single(angle(
            aperture.unwrap_or(angle_default(90.0, degrees)),
            degrees,
        ))
    };
    let kind = match kind {
        "rsa" => LayoutKind::RandomSequentialAdsorption,
        "hex" => LayoutKind::Hexagonal,
        "poisson" => LayoutKind::PoissonDisk,
        _ => {
            return Err(PyValueError::new_err(format!(
                "kind must be 'rsa', 'hex' or 'poisson', got '{kind}'"
            )))
        }
    };
    let spec = LayoutSpec {
        kind,
        width,
        height,
        coverage,
        diameters,
        apertures,
        seed,
    };
    let layout = py.detach(|| Layout::generate(&spec)).map_err(value_error)?;
    Ok(PyLayout { layout })
}

/// The periodic patch `(width, height)` in plane units that a `width × height` texture seen from
/// (theta_o, phi_o) shows exactly once (`height / cos θo` in the view projection): lay pits out on
/// it for a tileable texture whose mean radiance is exactly the model's.
#[pyfunction]
#[pyo3(signature = (width, height, theta_o, phi_o=0.0, *, projection="view", degrees=true))]
fn texture_domain(
    width: usize,
    height: usize,
    theta_o: f64,
    phi_o: f64,
    projection: &str,
    degrees: bool,
) -> PyResult<(f64, f64)> {
    let e = Direction::named(
        angle(theta_o, degrees),
        angle(phi_o, degrees),
        "theta_o",
        "phi_o",
    )
    .map_err(value_error)?;
    imaging::texture_domain(width, height, self::projection(projection)?, &e).map_err(value_error)
}

/// A validated texture set-up (the Python `pitted.texture` / `pitted.texture_histogram` use it).
#[pyclass(name = "TextureRenderer", module = "pitted._pitted", frozen)]
struct PyTextureRenderer {
    renderer: TextureRenderer,
}

fn stats_dict<'py>(
    py: Python<'py>,
    r: &TextureRenderer,
    stats: &imaging::RenderStats,
) -> PyResult<Bound<'py, PyDict>> {
    let nc = r.channels();
    let d = PyDict::new(py);
    d.set_item("mean_radiance", stats.mean_radiance(nc))?;
    d.set_item("model_radiance", r.model_radiance())?;
    d.set_item("plane_radiance", r.plane_radiance())?;
    d.set_item("coverage", r.coverage())?;
    d.set_item("cavity_fraction", stats.cavity_fraction())?;
    d.set_item("class_samples", stats.class_samples.to_vec())?;
    d.set_item("samples", stats.samples)?;
    d.set_item("max_channel", stats.max_channel)?;
    d.set_item("samples_per_pixel", r.samples_per_pixel())?;
    Ok(d)
}

fn rect(r: &TextureRenderer, window: Option<(usize, usize, usize, usize)>) -> PixelRect {
    match window {
        Some((x, y, w, h)) => PixelRect::new(x, y, w, h),
        None => PixelRect::new(0, 0, r.width(), r.height()),
    }
}

#[pymethods]
impl PyTextureRenderer {
    /// Renders `window = (x, y, width, height)` (the whole image by default): a dict with the
    /// float32 `radiance` array and the statistics.
    #[pyo3(signature = (window=None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        window: Option<(usize, usize, usize, usize)>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.renderer;
        let rect = rect(r, window);
        let band = py
            .detach(|| r.render_window(rect, None))
            .map_err(value_error)?;
        let d = stats_dict(py, r, &band.stats)?;
        d.set_item(
            "radiance",
            image_array(py, rect.height, rect.width, band.channels, band.radiance)?,
        )?;
        Ok(d)
    }

    /// The statistics of a window without keeping its pixels (any image size).
    #[pyo3(signature = (window=None))]
    fn scan<'py>(
        &self,
        py: Python<'py>,
        window: Option<(usize, usize, usize, usize)>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.renderer;
        let rect = rect(r, window);
        let (stats, _) = py
            .detach(|| r.scan(rect, None, &mut |_| {}))
            .map_err(value_error)?;
        stats_dict(py, r, &stats)
    }

    /// The area-weighted radiance histogram of a window (the whole image by default).
    #[pyo3(signature = (bins=64, range=None, include_plane=true, window=None))]
    fn histogram<'py>(
        &self,
        py: Python<'py>,
        bins: usize,
        range: Option<(f64, f64)>,
        include_plane: bool,
        window: Option<(usize, usize, usize, usize)>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.renderer;
        let rect = window.map(|(x, y, w, h)| PixelRect::new(x, y, w, h));
        let spec = histogram_spec(bins, range, include_plane);
        let hist = py
            .detach(|| r.histogram(rect, &spec))
            .map_err(value_error)?;
        histogram_dict(py, &hist)
    }
}

/// Validates a texture set-up: `layout` seen from (theta_o, phi_o) under a source at
/// (theta_i, phi_i), `width × height` pixels (one plane unit per pixel horizontally),
/// `samples_per_pixel` stratified samples, jittered by `jitter_seed` (None: strata centres).
#[pyfunction]
#[pyo3(signature = (layout, theta_i, phi_i, theta_o, phi_o, *, albedo=None, spectrum=None,
    width=512, height=512, samples_per_pixel=4, projection="view", jitter_seed=Some(1),
    degrees=true))]
#[allow(clippy::too_many_arguments)]
fn texture_renderer(
    py: Python<'_>,
    layout: &PyLayout,
    theta_i: f64,
    phi_i: f64,
    theta_o: f64,
    phi_o: f64,
    albedo: Option<Bound<'_, PyAny>>,
    spectrum: Option<Vec<(f64, f64)>>,
    width: usize,
    height: usize,
    samples_per_pixel: u32,
    projection: &str,
    jitter_seed: Option<u64>,
    degrees: bool,
) -> PyResult<PyTextureRenderer> {
    let albedo = albedo.unwrap_or_else(|| 1.0f64.into_pyobject(py).expect("float").into_any());
    let scene = image_scene(theta_i, phi_i, theta_o, phi_o, &albedo, spectrum, degrees)?;
    let settings = TextureSettings {
        width,
        height,
        samples_per_pixel,
        projection: self::projection(projection)?,
        jitter_seed,
    };
    let renderer = py
        .detach(|| TextureRenderer::new(&layout.layout, &scene, &settings))
        .map_err(value_error)?;
    Ok(PyTextureRenderer { renderer })
}

// ---------------------------------------------------------------------------------------------

/// Reflectance of thoroughly pitted surfaces (Koenderink, van Doorn, Dana & Nayar, IJCV 1999):
/// the native extension behind the `pitted` package.
#[pymodule]
fn _pitted(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(brdf, m)?)?;
    m.add_function(wrap_pyfunction!(brdf_parts, m)?)?;
    m.add_function(wrap_pyfunction!(brdf_local, m)?)?;
    m.add_function(wrap_pyfunction!(oren_nayar, m)?)?;
    m.add_function(wrap_pyfunction!(lambert, m)?)?;
    m.add_function(wrap_pyfunction!(albedo, m)?)?;
    m.add_class::<PyMeasurements>()?;
    m.add_class::<PyCuret>()?;
    m.add_class::<NativeFit>()?;
    m.add_function(wrap_pyfunction!(load_curet, m)?)?;
    m.add_function(wrap_pyfunction!(load_nist, m)?)?;
    m.add_function(wrap_pyfunction!(load_csv, m)?)?;
    m.add_function(wrap_pyfunction!(fit_native, m)?)?;
    m.add_function(wrap_pyfunction!(fit_many_native, m)?)?;
    m.add_function(wrap_pyfunction!(best_fit_index, m)?)?;
    m.add_class::<PyTextonRenderer>()?;
    m.add_class::<PyLayout>()?;
    m.add_class::<PyTextureRenderer>()?;
    m.add_function(wrap_pyfunction!(texton_renderer, m)?)?;
    m.add_function(wrap_pyfunction!(layout, m)?)?;
    m.add_function(wrap_pyfunction!(texture_domain, m)?)?;
    m.add_function(wrap_pyfunction!(texture_renderer, m)?)?;
    mitsuba_tables::register(m)?;
    Ok(())
}

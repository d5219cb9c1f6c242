//! The pitted models: `brdf`, `brdf_parts` and `brdf_local`, with the per-thread model cache.

use numpy::ndarray::{ArrayD, ArrayViewD, IxDyn};
use pitted::brdf::glossy::GlossySurface;
use pitted::brdf::{Method, ModelOptions};
use pitted::{ApertureDistribution, Brdf, Direction, Effects, Surface};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::f64::consts::PI;

use crate::array::*;

/// The methods `brdf` and `brdf_parts` accept (the references have their own functions).
const PITTED_METHODS: [Method; 4] = [
    Method::Exact,
    Method::Closed,
    Method::MonteCarlo,
    Method::PathTrace,
];

/// A method of the pitted models by name (the core's parser; the references are refused).
fn parse_method(name: &str) -> PyResult<Method> {
    match name.parse::<Method>() {
        Ok(m) if PITTED_METHODS.contains(&m) => Ok(m),
        _ => {
            let names: Vec<String> = PITTED_METHODS.iter().map(|m| format!("'{m}'")).collect();
            Err(PyValueError::new_err(format!(
                "method must be one of {}, got '{name}'",
                names.join(", ")
            )))
        }
    }
}

/// How the apertures are given (radians).
#[derive(Clone, Debug)]
pub(crate) enum Apertures {
    /// One aperture per element (the `aperture` operand).
    Single,
    /// `apertures=[(aperture, weight), ...]`.
    Weighted(Vec<(f64, f64)>),
    /// `aperture_range=(min, max)`, 24-point Gauss–Legendre like the CLI.
    Range(f64, f64),
}

impl Apertures {
    /// The choice among `aperture`, `apertures` and `aperture_range` (at most one given), angles
    /// converted to radians.
    pub(crate) fn from_args(
        aperture_given: bool,
        apertures: Option<Vec<(f64, f64)>>,
        aperture_range: Option<(f64, f64)>,
        degrees: bool,
    ) -> PyResult<Apertures> {
        let given = [
            aperture_given,
            apertures.is_some(),
            aperture_range.is_some(),
        ];
        if given.iter().filter(|&&g| g).count() > 1 {
            return Err(PyValueError::new_err(
                "give at most one of aperture, apertures and aperture_range",
            ));
        }
        Ok(if let Some(list) = apertures {
            Apertures::Weighted(
                list.into_iter()
                    .map(|(a, w)| (angle(a, degrees), w))
                    .collect(),
            )
        } else if let Some((lo, hi)) = aperture_range {
            Apertures::Range(angle(lo, degrees), angle(hi, degrees))
        } else {
            Apertures::Single
        })
    }

    /// The distribution, with `aperture` (radians) for [`Apertures::Single`].
    pub(crate) fn distribution(&self, aperture: f64) -> ApertureDistribution {
        match self {
            Apertures::Single => ApertureDistribution::Single(aperture),
            Apertures::Weighted(list) => ApertureDistribution::Weighted(list.clone()),
            Apertures::Range(min, max) => ApertureDistribution::uniform(*min, *max),
        }
    }
}

/// Everything but the per-element operands.
#[derive(Clone, Debug)]
pub(crate) struct ModelSpec {
    pub(crate) apertures: Apertures,
    pub(crate) method: Method,
    pub(crate) effects: Effects,
    pub(crate) samples: u64,
    pub(crate) seed: u64,
    /// Glossy walls `(specular, roughness, ior)` (MATH.md §8), `None` for matte ones (s = 0).
    pub(crate) wall: Option<(f64, f64, f64)>,
}

impl ModelSpec {
    /// The model for one element, validated in the CLI's order (surface, then model).
    fn model(
        &self,
        aperture: f64,
        albedo: f64,
        coverage: f64,
    ) -> Result<Box<dyn Brdf>, pitted::Error> {
        let surface = Surface::new(albedo, coverage, self.apertures.distribution(aperture))?;
        let options = ModelOptions {
            effects: self.effects,
            samples: self.samples,
            seed: self.seed,
            sigma: 0.0,
        };
        match self.wall {
            Some((specular, roughness, ior)) => self.method.build_glossy(
                GlossySurface::new(surface, specular, roughness, ior)?,
                &options,
            ),
            None => self.method.build(surface, &options),
        }
    }
}

/// The last model built by a work item, reused while the parameters repeat.
pub(crate) struct ModelCache {
    pub(crate) key: [u64; 3],
    pub(crate) model: Option<Box<dyn Brdf>>,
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
pub(crate) fn spec_from_args(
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
    wall: (f64, f64, f64),
) -> PyResult<ModelSpec> {
    let apertures = Apertures::from_args(aperture.is_some(), apertures, aperture_range, degrees)?;
    let method = parse_method(method)?;
    let effects = Effects {
        interreflection,
        cast_shadow,
        interposition,
    };
    method.check_effects(effects).map_err(value_error)?;
    let (specular, roughness, ior) = wall;
    // the wall's ranges and the glossy method rule, checked once before any element (the body
    // albedo is each element's; 0.5 stands in for it here)
    pitted::brdf::glossy::Wall::new(0.5, specular, roughness, ior).map_err(value_error)?;
    let wall = (specular > 0.0).then_some(wall);
    let spec = ModelSpec {
        apertures,
        method,
        effects,
        samples,
        seed,
        wall,
    };
    if let Some((specular, roughness, ior)) = wall {
        let probe = Surface::single(0.5, 1.0).map_err(value_error)?;
        let glossy = GlossySurface::new(probe, specular, roughness, ior).map_err(value_error)?;
        let options = ModelOptions {
            effects,
            samples,
            seed,
            sigma: 0.0,
        };
        method.build_glossy(glossy, &options).map_err(value_error)?;
    }
    Ok(spec)
}

/// Shared body of `brdf` and `brdf_parts`: `k = 1` gives the total, `k = 2` (single, multiple).
#[allow(clippy::too_many_arguments)]
pub(crate) fn brdf_impl(
    py: Python<'_>,
    k: usize,
    angles: [&ArrayArg<'_>; 4],
    aperture: Option<ArrayArg<'_>>,
    albedo: ArrayArg<'_>,
    coverage: ArrayArg<'_>,
    spec: ModelSpec,
    degrees: bool,
) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let aperture = or_scalar(py, aperture, if degrees { 90.0 } else { PI / 2.0 })?;
    let extra = [
        ("albedo", albedo.as_array()),
        ("coverage", coverage.as_array()),
        ("aperture", aperture.as_array()),
    ];
    broadcast_directions(angles, &extra, |shape, ops| {
        let n: usize = shape.iter().product();
        let [.., rho, cov, ap] = ops else {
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
        let out = interruptible(py, units(n, !spec.method.is_stochastic()), |cancel| {
            evaluate(
                n,
                k,
                cancel,
                ModelCache::new,
                |cache: &mut ModelCache, j: usize, slot: &mut [f64]| {
                    let model: &dyn Brdf = match &shared {
                        Some(m) => m.as_ref(),
                        None => cache.get(&spec, angle(ap.at(j), degrees), rho.at(j), cov.at(j))?,
                    };
                    let (i, e) = directions(ops, j, degrees)?;
                    let v = model.checked_eval(&i, &e)?;
                    if k == 1 {
                        slot[0] = v.total;
                    } else {
                        slot[0] = v.single;
                        slot[1] = v.multiple;
                    }
                    Ok(())
                },
            )
        })?;
        Ok((shape.to_vec(), out.map_err(value_error)?))
    })
}

/// `brdf` and `brdf_parts` share every argument: one declaration, two functions that differ in
/// the number of outputs `$k` and how they are returned.
macro_rules! brdf_function {
    ($(#[$doc:meta])* $name:ident, $k:literal, $ret:ty, |$py:ident, $shape:ident, $out:ident| $finish:expr) => {
        directions_function! {
            $(#[$doc])*
            #[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, aperture=None, albedo=None,
                coverage=None, method="exact", degrees=true, apertures=None, aperture_range=None,
                interreflection=true, cast_shadow=true, interposition=true, samples=100_000, seed=1,
                specular=0.0, roughness=0.2, ior=1.5),
                text_signature = "(theta_i, phi_i, theta_o, phi_o, *, aperture=90.0, albedo=1.0, coverage=1.0, \
                method='exact', degrees=True, apertures=None, aperture_range=None, interreflection=True, \
                cast_shadow=True, interposition=True, samples=100000, seed=1, specular=0.0, roughness=0.2, \
                ior=1.5)")]
            fn $name($py, angles;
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
                specular: f64,
                roughness: f64,
                ior: f64,
            ) -> $ret {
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
                    (specular, roughness, ior),
                )?;
                let (albedo, coverage) = (or_one($py, albedo)?, or_one($py, coverage)?);
                let ($shape, $out) =
                    brdf_impl($py, $k, angles, aperture, albedo, coverage, spec, degrees)?;
                $finish
            }
        }
    };
}

brdf_function!(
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
/// - `specular` s in [0, 1], `roughness` α in [0, 1], `ior` η in (1, 3]: glossy walls
///   `f_wall = (1 − s) ρ/π + s F(η) GGX(α)` (MATH.md §8), like the CLI's `--specular`,
///   `--roughness`, `--ior`; s > 0 needs method `"exact"` or `"pathtrace"` and all effects on.
///
/// Invalid arguments raise `ValueError` with the library's message (the CLI's text after
/// `error: `).
    brdf,
    1,
    Py<PyAny>,
    |py, shape, out| to_numpy(py, &shape, out)
);

brdf_function!(
/// The BRDF split into its singly and multiply scattered parts: returns `(single, multiple)`,
/// float64, with `single + multiple == brdf(...)`. For a partly covered surface `single` includes
/// the flat plane. Arguments as `brdf`.
    brdf_parts,
    2,
    (Py<PyAny>, Py<PyAny>),
    |py, shape, out| {
        let mut parts = split(py, &shape, 2, out)?;
        let multiple = parts.pop().expect("two parts");
        let single = parts.pop().expect("two parts");
        Ok((single, multiple))
    }
);

/// The exact BRDF for unit vectors in the local frame (normal +z), sr⁻¹: the kernel of the Mitsuba
/// plugin. `wi` (towards the source) and `wo` (towards the viewer) have shape `(..., 3)` and need
/// not be normalised; their leading shapes broadcast with `aperture` (radians), `albedo` and
/// `coverage`. Returns 0 where either vector is at or below the horizon (z ≤ 0) or not finite,
/// instead of raising.
#[pyfunction]
#[pyo3(signature = (wi, wo, *, aperture=None, albedo=None, coverage=None),
    text_signature = "(wi, wo, *, aperture=1.5707963267948966, albedo=1.0, coverage=1.0)")]
pub(crate) fn brdf_local<'py>(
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
        wall: None,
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
    let out = interruptible(py, units(n, !spec.method.is_stochastic()), |cancel| {
        evaluate(
            n,
            1,
            cancel,
            ModelCache::new,
            |cache: &mut ModelCache, j, slot| {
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
                slot[0] = model.checked_eval(&i, &e)?.total;
                Ok(())
            },
        )
    })?;
    to_numpy(py, &shape, out.map_err(value_error)?)
}

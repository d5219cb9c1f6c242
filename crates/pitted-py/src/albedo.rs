//! The directional albedo, closed form or by quadrature of the exact BRDF.

use numpy::ndarray::{ArrayD, IxDyn};
use pitted::brdf::directional_albedo_within;
use pitted::brdf::glossy::Glossy;
use pitted::brdf::glossy::GlossySurface;
use pitted::{Direction, Exact, Surface};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::array::*;
use crate::brdf::spec_from_args;

/// The directional albedo `∫ f(i, e) cos θo dω_e` of a pitted surface: the closed form
/// `coverage · Σ w ρ cos²(Ψ/2)/(1 − ρ sin²(Ψ/2)) + (1 − coverage) ρ` (independent of theta_i), or
/// with `integrate=True` the exact BRDF integrated by adaptive quadrature to relative `tolerance`
/// (as `pitted albedo` prints; default 1e-9, 1e-5 with glossy walls, whose model is itself within
/// ~1e-3 of path tracing; at most 2·10⁷ evaluations of the matte or mirror model or 2·10⁵ of the
/// glossy one, else a ValueError naming the tolerance). Arrays `theta_i`, `aperture`, `albedo`, `coverage`
/// broadcast; angles in degrees unless `degrees=False`. Glossy walls (`specular` > 0, with
/// `roughness` and `ior` as for `brdf`) have no closed form: they need `integrate=True`; the flat
/// plane's lobe is integrated over its half vectors (exact for sharp lobes and mirrors).
#[pyfunction]
#[pyo3(signature = (theta_i=None, *, aperture=None, albedo=None, coverage=None, apertures=None,
    aperture_range=None, integrate=false, tolerance=None, degrees=true, specular=0.0, roughness=0.2,
    ior=1.5),
    text_signature = "(theta_i=0.0, *, aperture=90.0, albedo=1.0, coverage=1.0, apertures=None, \
    aperture_range=None, integrate=False, tolerance=None, degrees=True, specular=0.0, \
    roughness=0.2, ior=1.5)")]
#[allow(clippy::too_many_arguments)]
pub(crate) fn albedo<'py>(
    py: Python<'py>,
    theta_i: Option<ArrayArg<'py>>,
    aperture: Option<ArrayArg<'py>>,
    albedo: Option<ArrayArg<'py>>,
    coverage: Option<ArrayArg<'py>>,
    apertures: Option<Vec<(f64, f64)>>,
    aperture_range: Option<(f64, f64)>,
    integrate: bool,
    tolerance: Option<f64>,
    degrees: bool,
    specular: f64,
    roughness: f64,
    ior: f64,
) -> PyResult<Py<PyAny>> {
    let glossy = specular > 0.0;
    let tolerance = tolerance.unwrap_or(if glossy {
        pitted::brdf::glossy::GLOSSY_ALBEDO_TOLERANCE
    } else {
        1e-9
    });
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
        (specular, roughness, ior),
    )?;
    if spec.wall.is_some() && !integrate {
        return Err(PyValueError::new_err(
            "integrate must be True with specular > 0 (glossy walls have no closed-form albedo)",
        ));
    }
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
    map_elements(py, &shape, false, |j| {
        let dist = spec.apertures.distribution(angle(ops[1].at(j), degrees));
        let surface = Surface::new(ops[2].at(j), ops[3].at(j), dist)?;
        let closed = surface.directional_albedo();
        // the front ends' budget of evaluations (an aperture distribution's evaluation costs one
        // per aperture), so that no tolerance keeps a call busy for hours
        let nodes = surface.aperture_nodes().len().max(1) as u64;
        let budget = |n: u64| (n / nodes).max(1);
        let i = Direction::named(angle(ops[0].at(j), degrees), 0.0, "theta_i", "phi_i")?;
        Ok(if let Some((specular, roughness, ior)) = spec.wall {
            let glossy = GlossySurface::new(surface, specular, roughness, ior)?;
            // the lobe's cubature a decade tighter than the quadrature, as the CLI does
            // the patterned closure, as the CLI integrates (the two-lobe word's cubature
            // costs ~8 ms per evaluation)
            let model = Glossy::new(glossy)
                .with_tolerance(tolerance * 0.1)
                .with_closure(pitted::brdf::glossy::Closure::Patterned);
            model.directional_albedo(&i, tolerance, budget(model.albedo_evaluations()))?
        } else if integrate {
            directional_albedo_within(
                &Exact::new(surface),
                &i,
                tolerance,
                budget(pitted::brdf::ALBEDO_EVALUATIONS),
            )?
        } else {
            closed
        })
    })
}

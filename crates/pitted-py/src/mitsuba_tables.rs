//! The Rust core's glossy-wall pit (MATH.md §8) for the Mitsuba plugin's tables and its peer tests:
//! the lobe's exact single scattering on arrays of directions, the lobe factors of the hybrid
//! closure of the interreflection and the patterned closure's one-body-bounce correction of it,
//! and single evaluations of the full model and of the glossy path tracer. Angles in radians; the plugin (`pitted/mitsuba.py`) converts.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pitted::brdf::glossy::{Glossy, GlossyPathTrace, GlossySurface, LandingTable, LobeAlbedo};
use pitted::{ApertureDistribution, Brdf, Direction, Surface};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;
use std::sync::atomic::Ordering;

use crate::array::{interruptible, value_error};

/// The glossy surface of one aperture (radians) with the wall `(specular, roughness, ior)`.
fn glossy_surface(
    aperture: f64,
    albedo: f64,
    coverage: f64,
    (specular, roughness, ior): (f64, f64, f64),
) -> PyResult<GlossySurface> {
    let surface = Surface::new(albedo, coverage, ApertureDistribution::Single(aperture))
        .map_err(value_error)?;
    GlossySurface::new(surface, specular, roughness, ior).map_err(value_error)
}

/// `f_lobe(θi, θo, Δφ)`: the single scattering of one pit whose walls are the GGX lobe alone
/// (s = 1: `F D G1 G1 / (4 cos cos)`, MATH.md §8), sr⁻¹, by the core's adaptive cubature to relative
/// tolerance `tol`, or with `tol = None` by the fixed Gauss–Legendre rule of the fits (about 3e-4
/// relative, MATH.md §8, and tens of times faster); 1-D arrays of equal length in radians,
/// evaluated in parallel.
#[pyfunction]
#[pyo3(signature = (theta_i, theta_o, dphi, *, aperture, roughness, ior, tol = None))]
#[allow(clippy::too_many_arguments)]
fn glossy_lobe_single<'py>(
    py: Python<'py>,
    theta_i: PyReadonlyArray1<'py, f64>,
    theta_o: PyReadonlyArray1<'py, f64>,
    dphi: PyReadonlyArray1<'py, f64>,
    aperture: f64,
    roughness: f64,
    ior: f64,
    tol: Option<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let surface = glossy_surface(aperture, 0.5, 1.0, (1.0, roughness, ior))?;
    // with s = 1 the model's single-scattering part is the lobe's alone
    let fixed = Glossy::new(surface.clone()).with_fixed_rule();
    let pairs = direction_pairs(theta_i.as_slice()?, theta_o.as_slice()?, dphi.as_slice()?)?;
    // (a table's fill takes up to a minute: Ctrl-C stops it between entries)
    let out: Vec<f64> = interruptible(py, pairs.len(), |cancel| {
        pairs
            .par_iter()
            .map(|(i, e)| match tol {
                _ if cancel.load(Ordering::Relaxed) => f64::NAN,
                Some(tol) => surface.single_scattering(i, e, tol),
                None => fixed
                    .checked_eval(i, e)
                    .map(|v| v.single)
                    .unwrap_or(f64::NAN),
            })
            .collect()
    })?;
    Ok(out.into_pyarray(py))
}

/// The lobe factors of the core's interreflection closure (the hybrid closure, MATH.md §8,
/// `brdf/glossy/{landing,multiple}.rs`): `(a(θ) for each θ, ā, l(θ) for each θ, Ā)` with
/// `a(θ) = T(θ) / sin²(Ψ/2)`, T the fraction of the lobe's first reflection that lands on the wall
/// for light entering at θ (by reciprocity the same function serves the view), `ā = τ̄ / sin²(Ψ/2)`,
/// τ̄ the lobe's landing fraction under uniform wall radiance, `l(θ) = ⟨A⟩_lit(θ)` the lobe's
/// first reflection in all per unit entering power, and Ā the lobe's hemispherical albedo. In these
/// terms the core's interreflection is, with b = (1 − s)ρ and h = sin²(Ψ/2),
/// `sin²Ψ/(4π) · [(b + s a(θi)) (b + s a(θo)) / (1 − (b + s ā) h) − s² a(θi) a(θo) / (1 − s ā h)
/// + s² l(θi) l(θo) / (1 − s Ā h)]`, the form the plugin evaluates (the landing closure for every
/// path with a body bounce, the effective-albedo form for the pure-lobe chains).
#[pyfunction]
#[pyo3(signature = (theta, *, aperture, roughness, ior))]
#[allow(clippy::type_complexity)]
fn glossy_lobe_albedos<'py>(
    py: Python<'py>,
    theta: PyReadonlyArray1<'py, f64>,
    aperture: f64,
    roughness: f64,
    ior: f64,
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    f64,
    Bound<'py, PyArray1<f64>>,
    f64,
)> {
    // validates the parameters with the core's messages
    glossy_surface(aperture, 0.5, 1.0, (1.0, roughness, ior))?;
    let h = (0.5 * aperture).sin().powi(2);
    let thetas = theta.as_slice()?.to_vec();
    if let Some(bad) = thetas
        .iter()
        .find(|t| !(t.is_finite() && (0.0..=std::f64::consts::FRAC_PI_2).contains(*t)))
    {
        return Err(value_error(pitted::Error::out_of_range(
            "theta",
            *bad,
            "[0, π/2] (radians)",
        )));
    }
    let (landed, intermediate, reflected, hemispherical) = py.detach(|| {
        let lobe = LobeAlbedo::new(roughness, ior);
        let table = LandingTable::new(aperture, roughness, ior, &lobe);
        let landed: Vec<f64> = thetas.par_iter().map(|&t| table.landing(t) / h).collect();
        let reflected: Vec<f64> = thetas.par_iter().map(|&t| table.reflected(t)).collect();
        (
            landed,
            table.intermediate() / h,
            reflected,
            lobe.hemispherical(),
        )
    });
    Ok((
        landed.into_pyarray(py),
        intermediate,
        reflected.into_pyarray(py),
        hemispherical,
    ))
}

/// The patterned closure's correction of the hybrid closure per unit of `b·s` (b = (1 − s)ρ the
/// body's albedo, s the specular weight), sr⁻¹, at arrays of `(θi, θo, Δφ)` (radians, equal
/// lengths; the incident azimuth 0): the exact one-body-bounce words L→B→e and B→L→e less what the
/// landing closure puts in them (MATH.md §8, `LandingTable::one_body_bounce_correction`), from the
/// same landing table the core's model builds for this `(aperture, roughness, ior)`. A pit's
/// patterned interreflection is the hybrid one plus `b·s` times this: linear in ρ, so the plugin
/// keeps ρ exact and tabulates only this geometric factor. Symmetric in the two directions;
/// evaluated in parallel.
#[pyfunction]
#[pyo3(signature = (theta_i, theta_o, dphi, *, aperture, roughness, ior))]
fn glossy_one_body_correction<'py>(
    py: Python<'py>,
    theta_i: PyReadonlyArray1<'py, f64>,
    theta_o: PyReadonlyArray1<'py, f64>,
    dphi: PyReadonlyArray1<'py, f64>,
    aperture: f64,
    roughness: f64,
    ior: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    // validates the parameters with the core's messages
    glossy_surface(aperture, 0.5, 1.0, (1.0, roughness, ior))?;
    let pairs = direction_pairs(theta_i.as_slice()?, theta_o.as_slice()?, dphi.as_slice()?)?;
    let out: Vec<f64> = interruptible(py, pairs.len(), |cancel| {
        let lobe = LobeAlbedo::new(roughness, ior);
        let table = LandingTable::new(aperture, roughness, ior, &lobe);
        pairs
            .par_iter()
            .map(|(i, e)| {
                if cancel.load(Ordering::Relaxed) {
                    f64::NAN
                } else {
                    table.one_body_bounce_correction(i, e)
                }
            })
            .collect()
    })?;
    Ok(out.into_pyarray(py))
}

/// The pairs `(Direction(θi, 0), Direction(θo, Δφ))` of three arrays of equal length (radians),
/// validated with the core's messages.
fn direction_pairs(ti: &[f64], to: &[f64], dp: &[f64]) -> PyResult<Vec<(Direction, Direction)>> {
    if ti.len() != to.len() || ti.len() != dp.len() {
        return Err(PyValueError::new_err(
            "theta_i, theta_o and dphi must have the same length",
        ));
    }
    ti.iter()
        .zip(to)
        .zip(dp)
        .map(|((&a, &b), &c)| {
            Ok((
                Direction::named(a, 0.0, "theta_i", "phi_i")?,
                Direction::named(b, c, "theta_o", "dphi")?,
            ))
        })
        .collect::<Result<_, pitted::Error>>()
        .map_err(value_error)
}

/// The core's glossy model at one pair of directions (radians), sr⁻¹:
/// `(total, single, multiple, stderr)`. Without `samples`, the exact single scattering and the
/// interreflection of the core's default closure, the patterned one (stderr 0), the model the
/// plugin evaluates; with `samples`, the core's glossy path tracer (every order), `samples` paths
/// from `seed`, and the standard error of its total.
#[pyfunction]
#[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, aperture, albedo, coverage, specular,
                    roughness, ior, samples = None, seed = 0))]
#[allow(clippy::too_many_arguments)]
fn glossy_brdf(
    py: Python<'_>,
    theta_i: f64,
    phi_i: f64,
    theta_o: f64,
    phi_o: f64,
    aperture: f64,
    albedo: f64,
    coverage: f64,
    specular: f64,
    roughness: f64,
    ior: f64,
    samples: Option<u64>,
    seed: u64,
) -> PyResult<(f64, f64, f64, f64)> {
    let surface = glossy_surface(aperture, albedo, coverage, (specular, roughness, ior))?;
    let i = Direction::new(theta_i, phi_i).map_err(value_error)?;
    let e = Direction::new(theta_o, phi_o).map_err(value_error)?;
    match samples {
        None => {
            // the patterned closure, which the plugin evaluates (the core's default adds the
            // exact two-lobe word, ~8 ms per evaluation, and the three-bounce words, L→L→L among
            // them, which the plugin's tables do not carry)
            let v = Glossy::new(surface)
                .with_closure(pitted::brdf::glossy::Closure::Patterned)
                .checked_eval(&i, &e)
                .map_err(value_error)?;
            Ok((v.total, v.single, v.multiple, 0.0))
        }
        Some(samples) => {
            let tracer = GlossyPathTrace::new(surface, samples, seed).map_err(value_error)?;
            let est = py.detach(|| tracer.estimate(&i, &e));
            let total = est.single + est.multiple;
            Ok((total, est.single, est.multiple, est.total_stderr))
        }
    }
}

/// Registers this module's functions on the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(glossy_lobe_single, m)?)?;
    m.add_function(wrap_pyfunction!(glossy_lobe_albedos, m)?)?;
    m.add_function(wrap_pyfunction!(glossy_one_body_correction, m)?)?;
    m.add_function(wrap_pyfunction!(glossy_brdf, m)?)?;
    Ok(())
}

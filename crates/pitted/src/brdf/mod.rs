//! Reflectance models behind one interface, in the spirit of pbrt's BxDF: every model answers
//! `eval` (the BRDF with its single- and multiple-scattering parts), `sample` and `pdf`.
//!
//! Models: [`Exact`] (deterministic closed form for every aperture and direction, MATH.md §3),
//! [`Closed`] (the paper's eqs. 26–29, hemispherical pits in the plane of incidence),
//! [`MonteCarlo`] (the paper's §4.1), [`PathTrace`] (brute-force Lambertian bounces), and the
//! references [`Lambert`] and [`OrenNayar`].

mod closed;
mod exact;
pub mod glossy;
mod lambert;
mod method;
mod montecarlo;
mod oren_nayar;
mod pathtrace;
mod rings;

pub use closed::Closed;
pub use exact::{pit_brdf, single_scattering_factor, Exact};
pub use glossy::{GlossyPathTrace, GlossySurface, Wall};
pub use lambert::Lambert;
pub use method::{Method, ModelOptions};
pub use montecarlo::MonteCarlo;
pub use oren_nayar::{OrenNayar, OrenNayarVariant};
pub use pathtrace::PathTrace;

use crate::error::Error;
use crate::geometry::Direction;
use std::f64::consts::PI;

/// A BRDF value in sr⁻¹ with its parts. For stochastic evaluators `stderr` is the standard error of
/// `total` (one standard deviation of the estimate).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BrdfValue {
    /// The BRDF, sr⁻¹ (`single + multiple`).
    pub total: f64,
    /// Singly scattered part (for a partly covered surface this includes the flat plane).
    pub single: f64,
    /// Multiply scattered part (interreflection).
    pub multiple: f64,
    /// Standard error of `total` for stochastic evaluators; `None` for deterministic ones.
    pub stderr: Option<f64>,
}

impl BrdfValue {
    /// A deterministic value from its parts.
    pub fn from_parts(single: f64, multiple: f64) -> Self {
        BrdfValue {
            total: single + multiple,
            single,
            multiple,
            stderr: None,
        }
    }

    /// The value where the BRDF diverges (MATH.md §9): `+∞` in every part.
    pub fn diverging() -> Self {
        BrdfValue::from_parts(f64::INFINITY, f64::INFINITY)
    }

    /// The value outside a model's domain: NaN in every part (no value exists there).
    pub fn undefined() -> Self {
        BrdfValue::from_parts(f64::NAN, f64::NAN)
    }
}

/// The one behaviour of every evaluator where the pitted BRDF has no finite value (MATH.md §9):
/// an [`Error::Diverges`]. With all effects modelled that is both directions exactly at the horizon
/// (θ = 90°) with Δφ < 180°: the lit and the visible crescents of the cap of normals then overlap
/// along a width ∝ cos θ while the BRDF divides by cos θi cos θo, so it grows like
/// 1/max(cos θi, cos θo) (fastest in retro-reflection). Without the cast shadow it diverges at
/// θi = 90° (the attached-shadow walls stay lit as the plane's irradiance vanishes), without
/// interposition at θo = 90°. A surface without pits (coverage 0) never diverges.
pub(crate) fn check_divergence(
    surface: &crate::Surface,
    incident: &Direction,
    exitant: &Direction,
    effects: Effects,
) -> Result<(), Error> {
    use std::f64::consts::FRAC_PI_2;
    if surface.coverage() == 0.0 {
        return Ok(());
    }
    let hi = incident.theta() >= FRAC_PI_2;
    let ho = exitant.theta() >= FRAC_PI_2;
    if !hi && !ho {
        return Ok(()); // the common case, without the azimuth
    }
    let forward = crate::geometry::relative_azimuth(incident, exitant) >= PI;
    let reason = if hi && ho && !forward && effects.cast_shadow && effects.interposition {
        "both directions at the horizon (θi = θo = 90°) with Δφ < 180°, e.g. in retro-reflection \
         (it grows like 1/cos θ)"
    } else if hi && !effects.cast_shadow && !(ho && effects.interposition && forward) {
        "the source at the horizon (θi = 90°) with the cast shadow switched off (it grows like \
         1/cos θi)"
    } else if ho
        && !effects.interposition
        && (effects.interreflection || !(hi && effects.cast_shadow && forward))
    {
        "the viewer at the horizon (θo = 90°) with interposition switched off (it grows like \
         1/cos θo)"
    } else {
        return Ok(());
    };
    Err(Error::Diverges {
        reason: reason.to_string(),
    })
}

/// Which of the pit's effects are modelled (the paper's question of relative contributions).
/// All on is the full model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Effects {
    /// Interreflection (multiple scattering). Off: the Bennett / van Diggelen single-scattering
    /// approximation.
    pub interreflection: bool,
    /// Cast shadow. Off: only attached shadow (`m·i < 0`) darkens the cavity.
    pub cast_shadow: bool,
    /// Interposition (masking). Off: every cavity element facing the viewer is seen.
    pub interposition: bool,
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            interreflection: true,
            cast_shadow: true,
            interposition: true,
        }
    }
}

/// A direction sampled by [`Brdf::sample`] with its density (per unit solid angle).
#[derive(Clone, Copy, Debug)]
pub struct BrdfSample {
    /// The sampled incident direction.
    pub incident: Direction,
    /// Its probability density, sr⁻¹.
    pub pdf: f64,
}

/// A reflectance model: every model in the crate answers the same questions.
///
/// Everything a model needs is validated when it is built (its constructor returns `Result`), so
/// [`Brdf::eval`] cannot fail. Where the BRDF has no finite value `eval` says so in the value
/// itself: `+∞` where it diverges (MATH.md §9), NaN where a model does not cover the geometry (the
/// paper's closed forms hold in the plane of incidence only). [`Brdf::checked_eval`] is the one
/// place that turns those into an [`Error`] naming the reason; the CLI, Python and wasm report
/// values through it.
///
/// ```
/// use pitted::{Brdf, Direction, Exact, Surface};
/// let model = Exact::new(Surface::single(0.8, 90f64.to_radians())?);
/// let i = Direction::from_degrees(30.0, 0.0)?;
/// let e = Direction::from_degrees(45.0, 180.0)?;
/// let f = model.eval(&i, &e);
/// assert!(f.total > 0.0 && (f.total - (f.single + f.multiple)).abs() < 1e-15);
/// // reciprocity
/// assert!((model.eval(&e, &i).total - f.total).abs() < 1e-12 * f.total);
/// // both directions at the horizon in retro-reflection: the BRDF diverges
/// let h = Direction::from_degrees(90.0, 0.0)?;
/// assert_eq!(model.eval(&h, &h).total, f64::INFINITY);
/// assert!(model.checked_eval(&h, &h).is_err());
/// # Ok::<(), pitted::Error>(())
/// ```
pub trait Brdf: Send + Sync {
    /// A short name, e.g. `"exact"`.
    fn name(&self) -> &'static str;

    /// The BRDF f(i, e) in sr⁻¹, for light arriving from `incident` and leaving towards `exitant`:
    /// `+∞` in every part where it diverges, NaN outside the model's domain (see
    /// [`Brdf::domain`]).
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue;

    /// `Ok` where [`Brdf::eval`] has a finite value; otherwise the error that names why not
    /// ([`Error::Diverges`], or the parameter outside the model's domain).
    fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), Error> {
        let _ = (incident, exitant);
        Ok(())
    }

    /// [`Brdf::eval`] where [`Brdf::domain`] admits the directions, its error otherwise: the one
    /// function the front ends use to report a value.
    fn checked_eval(&self, incident: &Direction, exitant: &Direction) -> Result<BrdfValue, Error> {
        self.domain(incident, exitant)?;
        Ok(self.eval(incident, exitant))
    }

    /// Samples an incident direction for a given exitant one from `u ∈ [0,1)²`. The default is
    /// cosine-weighted hemisphere sampling, adequate for all these diffuse-like models; its density
    /// is [`Brdf::pdf`].
    fn sample(&self, exitant: &Direction, u: [f64; 2]) -> Option<BrdfSample> {
        let _ = exitant;
        let r = u[0].sqrt();
        let theta = r.min(1.0).asin();
        let phi = 2.0 * PI * u[1];
        let incident = Direction::new(theta, phi).ok()?;
        Some(BrdfSample {
            pdf: theta.cos() / PI,
            incident,
        })
    }

    /// Density of [`Brdf::sample`] for `incident` given `exitant`, sr⁻¹ (the arguments in
    /// [`Brdf::eval`]'s order).
    fn pdf(&self, incident: &Direction, exitant: &Direction) -> f64 {
        let _ = exitant;
        incident.cos_theta() / PI
    }
}

/// The tightest relative tolerance [`directional_albedo_quadrature`] accepts: below it the
/// quadrature's own rounding dominates.
pub const MIN_ALBEDO_TOLERANCE: f64 = 1e-12;

/// Checks a relative quadrature tolerance: finite and in `[1e-12, 1)` ([`MIN_ALBEDO_TOLERANCE`]);
/// the one rule for the CLI, Python and [`directional_albedo_quadrature`].
pub fn check_albedo_tolerance(tol: f64) -> Result<(), Error> {
    if tol.is_finite() && (MIN_ALBEDO_TOLERANCE..1.0).contains(&tol) {
        Ok(())
    } else {
        Err(Error::out_of_range(
            "tolerance",
            tol,
            "[1e-12, 1) (double precision reaches no further)",
        ))
    }
}

/// Directional albedo `∫ f(i, e) cos θo dω_e` of any model, by nested adaptive Gauss–Kronrod
/// quadrature in (sin²θo, Δφ) to relative tolerance `tol`. For the pitted models the closed form
/// [`crate::Surface::directional_albedo`] is exact; this is its independent check and the tool for
/// models without one.
pub fn directional_albedo_quadrature<B: Brdf + ?Sized>(
    model: &B,
    incident: &Direction,
    tol: f64,
) -> Result<f64, Error> {
    use crate::quadrature::adaptive;
    check_albedo_tolerance(tol)?;
    let mut failure: Option<Error> = None;
    // s = sin²θo ∈ [0, 1]: cos θo dω = ½ ds dφ; the models are mirror symmetric in Δφ.
    let value = adaptive(
        &mut |s: f64| {
            let theta = s.clamp(0.0, 1.0).sqrt().asin();
            adaptive(
                &mut |dphi: f64| match Direction::new(theta, incident.phi() + dphi)
                    .and_then(|e| model.checked_eval(incident, &e))
                {
                    Ok(v) => v.total,
                    Err(e) => {
                        failure.get_or_insert(e);
                        0.0
                    }
                },
                0.0,
                PI,
                tol * 0.1,
            )
        },
        0.0,
        1.0,
        tol,
    );
    match failure {
        Some(e) => Err(e),
        None => Ok(value),
    }
}

/// The BRDF's total (sr⁻¹) along a signed meridian: light from `incident`, the viewer in the plane
/// through the normal at absolute azimuth `azimuth` (radians), at signed co-elevation `beta`
/// (radians, |β| ≤ π/2): β ≥ 0 on the `azimuth` side, β < 0 on the opposite one. With `azimuth`
/// = φi that is the plane of incidence, β > 0 backward and β < 0 forward (the paper's fig. 4).
/// NaN where [`Brdf::checked_eval`] has no value (the divergence, outside a model's domain): the one
/// curve of the report's figures and the explorer's plane view.
pub fn meridian<B: Brdf + ?Sized>(model: &B, incident: &Direction, azimuth: f64, beta: f64) -> f64 {
    let (theta, phi) = if beta >= 0.0 {
        (beta, azimuth)
    } else {
        (-beta, azimuth + PI)
    };
    Direction::new(theta, phi)
        .and_then(|e| model.checked_eval(incident, &e))
        .map_or(f64::NAN, |v| v.total)
}

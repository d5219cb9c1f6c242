//! Reflectance models behind one interface, in the spirit of pbrt's BxDF: every model answers
//! `eval` (the BRDF with its single- and multiple-scattering parts), `sample` and `pdf`.
//!
//! Models: [`Exact`] (deterministic closed form for every aperture and direction, MATH.md §3),
//! [`Closed`] (the paper's eqs. 26–29, hemispherical pits in the plane of incidence),
//! [`MonteCarlo`] (the paper's §4.1), [`PathTrace`] (brute-force Lambertian bounces), and the
//! references [`Lambert`] and [`OrenNayar`].

// The models and their interface are public at the crate root (`pitted::Exact`, `pitted::Brdf`,
// one path per item); this module's own public items are the method names, the per-pit BRDF and
// the helpers below; the glossy models live in `glossy`.
pub(crate) mod closed;
pub(crate) mod exact;
pub mod glossy;
pub(crate) mod lambert;
mod method;
pub(crate) mod model;
pub(crate) mod montecarlo;
pub(crate) mod oren_nayar;
pub(crate) mod pathtrace;
mod rings;

pub(crate) use closed::Closed;
pub(crate) use exact::Exact;
pub use exact::{pit_brdf, single_scattering_factor};
pub(crate) use lambert::Lambert;
pub use method::{Method, ModelOptions};
pub(crate) use model::{Brdf, BrdfValue, Effects};
pub(crate) use montecarlo::MonteCarlo;
pub use montecarlo::MAX_SAMPLES;
pub(crate) use oren_nayar::{OrenNayar, OrenNayarVariant};
pub(crate) use pathtrace::PathTrace;

use crate::error::Error;
use crate::geometry::Direction;
use std::f64::consts::PI;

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

/// The evaluations of the matte exact model one albedo quadrature of the front ends may spend
/// (some 20 s; an aperture distribution's evaluation counts once per aperture): near-grazing
/// light on shallow pits makes a tight tolerance cost an hour otherwise (the defaults use 10⁵ to
/// 10⁷).
pub const ALBEDO_EVALUATIONS: u64 = 20_000_000;

/// [`directional_albedo_quadrature`] with at most `max_evaluations` evaluations of `model`: once
/// they are spent every further evaluation fails at once, which ends the nested quadrature
/// quickly, and the error names the tolerance that was not reached.
pub fn directional_albedo_within<B: Brdf + ?Sized>(
    model: &B,
    incident: &Direction,
    tol: f64,
    max_evaluations: u64,
) -> Result<f64, Error> {
    use std::sync::atomic::{AtomicU64, Ordering};
    /// The model with a budget of evaluations (one thread evaluates: relaxed atomics suffice).
    struct Budgeted<'a, B: ?Sized> {
        model: &'a B,
        left: AtomicU64,
    }
    impl<B: Brdf + ?Sized> Brdf for Budgeted<'_, B> {
        fn name(&self) -> &'static str {
            self.model.name()
        }
        fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
            self.model.eval(incident, exitant)
        }
        fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), Error> {
            self.model.domain(incident, exitant)
        }
        fn checked_eval(
            &self,
            incident: &Direction,
            exitant: &Direction,
        ) -> Result<BrdfValue, Error> {
            let left = self.left.load(Ordering::Relaxed);
            if left == 0 {
                return Err(Error::invalid("tolerance", "evaluation budget spent"));
            }
            self.left.store(left - 1, Ordering::Relaxed);
            self.model.checked_eval(incident, exitant)
        }
    }
    let budgeted = Budgeted {
        model,
        left: AtomicU64::new(max_evaluations),
    };
    let value = directional_albedo_quadrature(&budgeted, incident, tol);
    if budgeted.left.load(Ordering::Relaxed) == 0 {
        return Err(Error::invalid(
            "tolerance",
            format!(
                "{} was not reached within {max_evaluations} BRDF evaluations (grazing light on \
                 shallow pits and sharp lobes converge slowly); give a larger tolerance",
                crate::error::format_number(tol)
            ),
        ));
    }
    value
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

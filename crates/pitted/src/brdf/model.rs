//! The interface every reflectance model answers (pbrt's BxDF): [`Brdf`], with its value
//! ([`BrdfValue`]), its sample ([`BrdfSample`]) and the effect switches of the pitted models
//! ([`Effects`]).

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
    /// function the front ends use to report a value. A value that is not finite where the domain
    /// admits it is a defect of the model, reported as an error rather than printed.
    fn checked_eval(&self, incident: &Direction, exitant: &Direction) -> Result<BrdfValue, Error> {
        self.domain(incident, exitant)?;
        let value = self.eval(incident, exitant);
        if value.total.is_finite() {
            Ok(value)
        } else {
            Err(Error::invalid(
                "BRDF",
                format!(
                    "the {} model evaluated to {} inside its domain, a defect: please report \
                     the parameters and directions",
                    self.name(),
                    value.total
                ),
            ))
        }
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

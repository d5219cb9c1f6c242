//! The paper's closed forms for hemispherical pits in the plane of incidence (its eqs. 26–29,
//! restated in MATH.md §4 as A, B, C, D).

use super::{Brdf, BrdfValue};
use crate::error::Error;
use crate::geometry::{relative_azimuth, Direction};
use crate::surface::Surface;
use std::f64::consts::{FRAC_PI_2, PI};

/// Closed-form evaluator. Requires a surface of hemispherical pits (any coverage) and directions in
/// the plane of incidence (Δφ = 0° or 180°, or either direction along the normal).
#[derive(Clone, Debug)]
pub struct Closed {
    surface: Surface,
}

impl Closed {
    /// Fails unless every pit of `surface` is hemispherical.
    pub fn new(surface: Surface) -> Result<Closed, Error> {
        if !surface.is_hemispherical() {
            return Err(Error::invalid(
                "aperture",
                "must be 90° for the closed forms (hemispherical pits only); use method exact",
            ));
        }
        Ok(Closed { surface })
    }
}

/// `(π − 2x + sin 2x) / cos x`, finite as x → π/2 (its limit is 4).
fn g(x: f64) -> f64 {
    let y = FRAC_PI_2 - x; // (2y + sin 2y) / sin y
    let ratio = if y.abs() < 1e-8 {
        2.0
    } else {
        2.0 * y / y.sin()
    };
    ratio + 2.0 * y.cos()
}

/// The pit's single-scattering BRDF in the plane of incidence: `alpha` = θi, `beta` = |θo|,
/// `backward` when the viewer is on the source's side.
pub fn hemisphere_single(rho: f64, alpha: f64, beta: f64, backward: bool) -> f64 {
    let k = 2.0 * rho / (3.0 * PI * PI);
    if backward {
        if beta <= alpha {
            // A = k cos(α − β) (π − 2α + sin 2α) / (cos α cos β)
            k * (alpha - beta).cos() * g(alpha) / beta.cos()
        } else {
            // B
            k * (alpha - beta).cos() * g(beta) / alpha.cos()
        }
    } else if alpha + beta < FRAC_PI_2 {
        // C = k cos(α + β)(π − 2α − 2β + sin 2α + sin 2β)/(cos α cos β)
        let num = PI - 2.0 * alpha - 2.0 * beta + (2.0 * alpha).sin() + (2.0 * beta).sin();
        k * (alpha + beta).cos() * num / (alpha.cos() * beta.cos())
    } else {
        0.0
    }
}

/// Whether the closed forms cover the pair: both directions in the plane of incidence (Δφ = 0° or
/// 180°), or either along the normal.
fn in_plane(incident: &Direction, exitant: &Direction) -> bool {
    let dphi = relative_azimuth(incident, exitant);
    incident.theta() == 0.0 || exitant.theta() == 0.0 || dphi < 1e-9 || (PI - dphi) < 1e-9
}

impl Brdf for Closed {
    fn name(&self) -> &'static str {
        "closed"
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        if super::check_divergence(&self.surface, incident, exitant, super::Effects::default())
            .is_err()
        {
            return BrdfValue::diverging();
        }
        if !in_plane(incident, exitant) {
            return BrdfValue::undefined();
        }
        let dphi = relative_azimuth(incident, exitant);
        let (ti, to) = (incident.theta(), exitant.theta());
        let rho = self.surface.albedo();
        let cov = self.surface.coverage();
        let backward = dphi < FRAC_PI_2;
        let single = hemisphere_single(rho, ti, to, backward);
        let multiple = rho * rho / (2.0 * PI * (2.0 - rho));
        BrdfValue::from_parts(cov * single + (1.0 - cov) * rho / PI, cov * multiple)
    }
    fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), Error> {
        super::check_divergence(&self.surface, incident, exitant, super::Effects::default())?;
        if !in_plane(incident, exitant) {
            let dphi = relative_azimuth(incident, exitant);
            return Err(Error::invalid(
                "phi_o",
                format!(
                    "must put both directions in the plane of incidence for the closed forms \
                     (Δφ = 0° or 180°), got Δφ = {}°; use method exact",
                    dphi.to_degrees()
                ),
            ));
        }
        Ok(())
    }
}

//! The Oren–Nayar model of V-groove rough surfaces (MATH.md §6): the full model with its
//! interreflection term, and the qualitative model.

use super::{Brdf, BrdfValue};
use crate::error::{check_angle, check_unit_range, Error};
use crate::geometry::{relative_azimuth, Direction};
use std::f64::consts::{FRAC_PI_2, PI};

/// Which form of the Oren–Nayar model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OrenNayarVariant {
    /// The full model: C1, C2, C3 terms plus the interreflection term f2.
    Full,
    /// The qualitative model `ρ/π (A + B max(0, cos Δφ) sin α tan β)`.
    Qualitative,
}

/// Oren–Nayar with albedo ρ ∈ [0, 1] and facet-slope standard deviation σ ∈ [0, π/2] (radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrenNayar {
    albedo: f64,
    sigma: f64,
    variant: OrenNayarVariant,
}

impl OrenNayar {
    /// A validated model.
    pub fn new(albedo: f64, sigma: f64, variant: OrenNayarVariant) -> Result<OrenNayar, Error> {
        check_unit_range("albedo", albedo, 0.0, 1.0)?;
        check_angle("sigma", sigma, 0.0, FRAC_PI_2, true, "[0°, 90°]")?;
        Ok(OrenNayar {
            albedo,
            sigma: sigma.min(FRAC_PI_2),
            variant,
        })
    }
    /// The full model.
    pub fn full(albedo: f64, sigma: f64) -> Result<OrenNayar, Error> {
        OrenNayar::new(albedo, sigma, OrenNayarVariant::Full)
    }
    /// Albedo ρ.
    pub fn albedo(&self) -> f64 {
        self.albedo
    }
    /// Roughness σ, radians.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
    /// The variant.
    pub fn variant(&self) -> OrenNayarVariant {
        self.variant
    }

    /// The BRDF from (θi, θo, Δφ), radians. Grazing angles give the finite limit of tan β at
    /// β → 90° only when the coefficient vanishes; otherwise tan β is large but finite below 90°.
    pub fn value(&self, theta_i: f64, theta_o: f64, dphi: f64) -> BrdfValue {
        let s2 = self.sigma * self.sigma;
        let rho = self.albedo;
        let alpha = theta_i.max(theta_o);
        let beta = theta_i.min(theta_o);
        let cos_dphi = dphi.cos();
        // tan β with β ≤ α ≤ π/2; at β = π/2 exactly use a large finite value (the model's limit
        // is unbounded there; grazing on both sides is outside its domain).
        let tan_beta = if beta >= FRAC_PI_2 {
            1.0 / f64::EPSILON
        } else {
            beta.tan()
        };
        match self.variant {
            OrenNayarVariant::Qualitative => {
                let a = 1.0 - 0.5 * s2 / (s2 + 0.33);
                let b = 0.45 * s2 / (s2 + 0.09);
                let f = rho / PI * (a + b * cos_dphi.max(0.0) * alpha.sin() * tan_beta);
                BrdfValue::from_parts(f, 0.0)
            }
            OrenNayarVariant::Full => {
                let c1 = 1.0 - 0.5 * s2 / (s2 + 0.33);
                let k = 0.45 * s2 / (s2 + 0.09);
                let two_beta_pi = 2.0 * beta / PI;
                let c2 = if cos_dphi >= 0.0 {
                    k * alpha.sin()
                } else {
                    k * (alpha.sin() - two_beta_pi.powi(3))
                };
                let c3 = 0.125 * s2 / (s2 + 0.09) * (4.0 * alpha * beta / (PI * PI)).powi(2);
                let f1 = rho / PI
                    * (c1
                        + cos_dphi * c2 * tan_beta
                        + (1.0 - cos_dphi.abs()) * c3 * (0.5 * (alpha + beta)).tan());
                let f2 = 0.17 * rho * rho / PI * s2 / (s2 + 0.13)
                    * (1.0 - cos_dphi * two_beta_pi * two_beta_pi);
                BrdfValue::from_parts(f1, f2)
            }
        }
    }
}

impl Brdf for OrenNayar {
    fn name(&self) -> &'static str {
        match self.variant {
            OrenNayarVariant::Full => "oren-nayar",
            OrenNayarVariant::Qualitative => "oren-nayar-qualitative",
        }
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        self.value(
            incident.theta(),
            exitant.theta(),
            relative_azimuth(incident, exitant),
        )
    }
}

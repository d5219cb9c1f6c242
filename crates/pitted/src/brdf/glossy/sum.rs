//! The diffuse + specular sums that renderers and fitting papers use (MATH.md §8's table):
//! `f = Oren–Nayar(σ, ρ) + w · F(i·h; η) D(h) G1(i) G1(e) / (4 cos θi cos θo)` on the flat mega-scale
//! plane. Bounded physically (w = s ≤ 1, η ≤ 3) it is the fair opponent of the glossy pit; with w
//! free (w ≫ 1) it is what practitioners fit.

use super::single::frame;
use super::wall::{fresnel_dielectric, ggx_distribution, smith_g1};
use crate::brdf::{Brdf, BrdfValue, OrenNayar, OrenNayarVariant};
use crate::error::Error;
use crate::geometry::{Direction, Vec3};

/// The GGX lobe of a flat interface without its weight, sr⁻¹:
/// `F(i·h; η) D(h) G1(i) G1(e) / (4 cos θi cos θo)`, zero at and below the horizon; `alpha` > 0.
pub fn flat_lobe(alpha: f64, ior: f64, incident: &Direction, exitant: &Direction) -> f64 {
    let (i, e) = frame(incident, exitant);
    flat_lobe_vectors(alpha, ior, i, e)
}

pub(crate) fn flat_lobe_vectors(alpha: f64, ior: f64, i: Vec3, e: Vec3) -> f64 {
    if i.z <= 0.0 || e.z <= 0.0 {
        return 0.0;
    }
    let h = (i + e).normalized();
    fresnel_dielectric(i.dot(h), ior)
        * ggx_distribution(h.z, alpha)
        * smith_g1(i.z, alpha)
        * smith_g1(e.z, alpha)
        / (4.0 * i.z * e.z)
}

/// Oren–Nayar (full model, MATH.md §6) plus a weighted GGX lobe with exact dielectric Fresnel.
#[derive(Clone, Debug)]
pub struct OrenNayarLobe {
    diffuse: OrenNayar,
    weight: f64,
    roughness: f64,
    ior: f64,
}

impl OrenNayarLobe {
    /// `albedo` ρ ∈ [0, 1], `sigma` σ ∈ [0, π/2] (radians), lobe `weight` ≥ 0 (finite; ≤ 1 for a
    /// physical interface), `roughness` α ∈ (0, 1], `ior` η ∈ (1, 3].
    pub fn new(
        albedo: f64,
        sigma: f64,
        weight: f64,
        roughness: f64,
        ior: f64,
    ) -> Result<OrenNayarLobe, Error> {
        let diffuse = OrenNayar::new(albedo, sigma, OrenNayarVariant::Full)?;
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(Error::out_of_range("weight", weight, "[0, ∞)"));
        }
        if !(roughness.is_finite() && roughness > 0.0 && roughness <= 1.0) {
            return Err(Error::out_of_range("roughness", roughness, "(0, 1]"));
        }
        if !(ior.is_finite() && ior > 1.0 && ior <= 3.0) {
            return Err(Error::out_of_range("ior", ior, "(1, 3]"));
        }
        Ok(OrenNayarLobe {
            diffuse,
            weight,
            roughness,
            ior,
        })
    }
}

impl Brdf for OrenNayarLobe {
    fn name(&self) -> &'static str {
        "oren-nayar-glossy"
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        let d = self.diffuse.eval(incident, exitant);
        let lobe = self.weight * flat_lobe(self.roughness, self.ior, incident, exitant);
        BrdfValue::from_parts(d.single + lobe, d.multiple)
    }
}

//! One spherical pit: its parameters and its radiometry (MATH.md §2; paper §3, eqs. 11–13).
//!
//! The pit is a sphere of radius R = 1 whose centre is at `(0, 0, cos Ψ)`; the cavity is the part of the
//! sphere below the mega-scale plane z = 0, the orifice the disc of radius `sin Ψ` in that plane.
//! A cavity point `p` has inward (air-side) normal `m = c − p`, a point of the cap of normals
//! `K = {m : m·n ≥ cos Ψ}`. Irradiances are per unit normal irradiance `H⊥ = 1`.

use crate::error::{check_angle, check_unit_range, Error};
use crate::geometry::Vec3;
use std::f64::consts::{FRAC_PI_2, PI};

/// A spherical pit: micro-scale Lambertian albedo ρ ∈ [0, 1] and aperture Ψ ∈ (0, π/2] (radians;
/// π/2 is the hemispherical pit).
///
/// Argument order, here and in every constructor of the crate: the albedo first, then the geometry
/// (`Pit::new(albedo, aperture)`, as [`Surface::new`](crate::Surface::new)`(albedo, coverage,
/// apertures)` and [`Surface::single`](crate::Surface::single)`(albedo, aperture)`).
///
/// ```
/// use pitted::Pit;
/// let pit = Pit::new(0.8, 30f64.to_radians())?;
/// assert_eq!((pit.albedo(), pit.aperture()), (0.8, 30f64.to_radians()));
/// # Ok::<(), pitted::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pit {
    aperture: f64,
    albedo: f64,
}

impl Pit {
    /// A validated pit: `albedo` in [0, 1], then `aperture` in radians, (0, π/2].
    pub fn new(albedo: f64, aperture: f64) -> Result<Pit, Error> {
        check_unit_range("albedo", albedo, 0.0, 1.0)?;
        check_angle("aperture", aperture, 0.0, FRAC_PI_2, false, "(0°, 90°]")?;
        Ok(Pit {
            aperture: aperture.min(FRAC_PI_2),
            albedo,
        })
    }
    /// The hemispherical pit (Ψ = 90°) with the given albedo.
    pub fn hemispherical(albedo: f64) -> Result<Pit, Error> {
        Pit::new(albedo, FRAC_PI_2)
    }
    /// Aperture Ψ, radians.
    #[inline]
    pub fn aperture(&self) -> f64 {
        self.aperture
    }
    /// Micro-scale albedo ρ.
    #[inline]
    pub fn albedo(&self) -> f64 {
        self.albedo
    }
    /// The same aperture with another albedo (validated).
    pub fn with_albedo(&self, albedo: f64) -> Result<Pit, Error> {
        Pit::new(albedo, self.aperture)
    }
    /// Orifice radius `sin Ψ` for a sphere of unit radius.
    #[inline]
    pub fn orifice_radius(&self) -> f64 {
        self.aperture.sin()
    }
    /// Depth of the pit `1 − cos Ψ` for a sphere of unit radius.
    #[inline]
    pub fn depth(&self) -> f64 {
        2.0 * (0.5 * self.aperture).sin().powi(2)
    }
    /// Centre of the unit sphere, `(0, 0, cos Ψ)`.
    #[inline]
    pub fn sphere_center(&self) -> Vec3 {
        Vec3::new(0.0, 0.0, self.aperture.cos())
    }

    /// Whether a cavity point with normal `m` is lit by a source in direction `incident`
    /// (unit, z > 0): the ray towards the source leaves through the orifice (MATH.md §2:
    /// `m·u_i ≥ −cos Ψ` with `u_i = 2 (n·i) i − n`, and `m·i ≥ 0`).
    #[inline]
    pub fn is_lit(&self, m: Vec3, incident: Vec3) -> bool {
        visible_from(m, incident, self.aperture)
    }
    /// Whether a cavity point with normal `m` is seen from direction `exitant` (interposition:
    /// the same test as the cast shadow, with the view direction).
    #[inline]
    pub fn is_visible(&self, m: Vec3, exitant: Vec3) -> bool {
        visible_from(m, exitant, self.aperture)
    }

    /// Primary (direct) irradiance at a cavity point with normal `m`, per unit normal irradiance:
    /// `max(0, m·i)` if lit, else 0.
    #[inline]
    pub fn primary_irradiance(&self, m: Vec3, incident: Vec3) -> f64 {
        if self.is_lit(m, incident) {
            m.dot(incident).max(0.0)
        } else {
            0.0
        }
    }

    /// The diffuse (interreflected) irradiance, the same at every cavity point (paper eq. 11):
    /// `ρ sin²Ψ / (4 (1 − ρ sin²(Ψ/2))) · cos θi` per unit normal irradiance.
    #[inline]
    pub fn diffuse_irradiance(&self, cos_theta_i: f64) -> f64 {
        let s = self.aperture.sin();
        let h = (0.5 * self.aperture).sin();
        self.albedo * s * s / (4.0 * (1.0 - self.albedo * h * h)) * cos_theta_i
    }

    /// Radiance of a cavity point with normal `m` (paper eq. 12), per unit normal irradiance:
    /// `(ρ/π) (primary + diffuse)`.
    #[inline]
    pub fn radiance(&self, m: Vec3, incident: Vec3) -> f64 {
        self.albedo / PI
            * (self.primary_irradiance(m, incident) + self.diffuse_irradiance(incident.z.max(0.0)))
    }

    /// Radiance split into its singly scattered part `(ρ/π) primary` and multiply scattered part
    /// `(ρ/π) diffuse`.
    #[inline]
    pub fn radiance_parts(&self, m: Vec3, incident: Vec3) -> (f64, f64) {
        let k = self.albedo / PI;
        (
            k * self.primary_irradiance(m, incident),
            k * self.diffuse_irradiance(incident.z.max(0.0)),
        )
    }

    /// The multiply scattered BRDF, independent of the directions (MATH.md §2), sr⁻¹:
    /// `ρ² sin²Ψ / (4π (1 − ρ sin²(Ψ/2)))`.
    #[inline]
    pub fn multiple_scattering_brdf(&self) -> f64 {
        self.albedo * self.diffuse_irradiance(1.0) / PI
    }

    /// The contribution of exactly `order`-fold scattering (order ≥ 2) to the BRDF, sr⁻¹
    /// (paper eq. 13): `sin²Ψ/(4π) ρ^k sin^{2(k−2)}(Ψ/2)`. Their sum over k ≥ 2 is
    /// [`Pit::multiple_scattering_brdf`]. Order 1 is the single-scattering BRDF, which depends on
    /// the directions: use the BRDF evaluators. Returns an error for `order < 2`.
    pub fn scattering_order_brdf(&self, order: u32) -> Result<f64, Error> {
        if order < 2 {
            return Err(Error::invalid(
                "order",
                format!("must be at least 2 (order 1 depends on the directions), got {order}"),
            ));
        }
        let s = self.aperture.sin();
        let h2 = (0.5 * self.aperture).sin().powi(2);
        Ok(s * s / (4.0 * PI) * self.albedo.powi(order as i32) * h2.powi(order as i32 - 2))
    }

    /// Directional albedo of the pit, the same for every direction of incidence (MATH.md §4):
    /// `ρ cos²(Ψ/2) / (1 − ρ sin²(Ψ/2))`.
    #[inline]
    pub fn directional_albedo(&self) -> f64 {
        let h2 = (0.5 * self.aperture).sin().powi(2);
        self.albedo * (1.0 - h2) / (1.0 - self.albedo * h2)
    }

    /// The cavity point (sphere of unit radius) for a normal `m` of the cap K: `p = c − m`.
    #[inline]
    pub fn point_of_normal(&self, m: Vec3) -> Vec3 {
        self.sphere_center() - m
    }

    /// Where a ray entering the orifice at `(x, y, 0)` going in direction `-exitant` (into the
    /// cavity) hits the cavity wall; returns the normal `m` there. `None` when `(x, y)` lies outside
    /// the orifice.
    pub fn cavity_hit(&self, x: f64, y: f64, exitant: Vec3) -> Option<Vec3> {
        let s = self.aperture.sin();
        if x * x + y * y > s * s {
            return None;
        }
        let c = self.sphere_center();
        let o = Vec3::new(x, y, 0.0) - c;
        let d = -exitant;
        let b = o.dot(d);
        let cc = o.dot(o) - 1.0;
        // far root of |o + t d|² = 1 (the start lies inside the ball)
        let disc = (b * b - cc).max(0.0);
        let t = -b + disc.sqrt();
        let p = o + d * t;
        Some(-p)
    }
}

/// Shared cast-shadow / interposition test: the ray from the cavity point with normal `m` towards `dir`
/// escapes through the orifice of a pit of aperture `aperture`.
#[inline]
pub(crate) fn visible_from(m: Vec3, dir: Vec3, aperture: f64) -> bool {
    if m.dot(dir) < 0.0 {
        return false;
    }
    let u = dir * (2.0 * dir.z) - Vec3::Z;
    m.dot(u) >= -aperture.cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation() {
        assert!(Pit::new(0.5, 0.0).is_err());
        assert!(Pit::new(0.5, -0.1).is_err());
        assert!(Pit::new(0.5, 1.6).is_err());
        assert!(Pit::new(0.5, f64::NAN).is_err());
        assert!(Pit::new(1.01, 1.0).is_err());
        assert!(Pit::new(f64::INFINITY, 1.0).is_err());
        let e = Pit::new(0.5, 2.0).unwrap_err().to_string();
        assert!(e.contains("aperture") && e.contains("(0°, 90°]"), "{e}");
        let e = Pit::new(-0.5, 1.0).unwrap_err().to_string();
        assert!(e.contains("albedo") && e.contains("[0, 1]"), "{e}");
        assert!(Pit::new(1.0, 90f64.to_radians()).is_ok());
    }

    #[test]
    fn scattering_orders_sum_to_multiple_term() {
        for (psi, rho) in [(0.3, 0.9), (1.0, 1.0), (FRAC_PI_2, 0.7)] {
            let pit = Pit::new(rho, psi).unwrap();
            let sum: f64 = (2..400)
                .map(|k| pit.scattering_order_brdf(k).unwrap())
                .sum();
            let d = pit.multiple_scattering_brdf();
            assert!((sum - d).abs() < 1e-12 * d, "{sum} vs {d}");
        }
        // hemisphere: D = ρ²/(2π(2 − ρ))
        let pit = Pit::hemispherical(0.8).unwrap();
        let d = 0.64 / (2.0 * PI * 1.2);
        assert!((pit.multiple_scattering_brdf() - d).abs() < 1e-15);
        assert!(pit.scattering_order_brdf(1).is_err());
    }

    #[test]
    fn shadow_test_matches_ray_through_orifice() {
        // independent check: march the ray from the cavity point towards the source and see whether
        // it crosses z = 0 inside the orifice before leaving the ball.
        let pit = Pit::new(0.5, 1.1).unwrap();
        let c = pit.sphere_center();
        let s = pit.orifice_radius();
        let mut agree = 0;
        for k in 0..2000 {
            let t = k as f64 * 0.6180339887;
            let th = (t * 7.3).fract() * pit.aperture();
            let ph = (t * 3.1).fract() * 2.0 * PI;
            let m = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
            let ti = (t * 5.7).fract() * 1.5;
            let i = Vec3::new(ti.sin(), 0.0, ti.cos());
            let p = c - m;
            let lit = if m.dot(i) < 0.0 {
                false
            } else {
                let s0 = -p.z / i.z;
                let q = p + i * s0;
                q.x * q.x + q.y * q.y <= s * s
            };
            if lit == pit.is_lit(m, i) {
                agree += 1;
            }
        }
        assert!(agree >= 1998, "{agree}");
    }
}

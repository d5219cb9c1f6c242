//! The glossy wall of MATH.md §8: `f_wall = (1 − s) ρ/π + s · F(i·h; η) D(h) G1(i) G1(o) / (4 (m·i)(m·o))`,
//! a Lambertian body blended with a GGX microfacet interface (separable Smith shadowing, exact
//! unpolarised dielectric Fresnel). This is exactly Mitsuba 3's `blendbsdf` (weight s) of `diffuse`
//! (reflectance ρ) and `roughconductor` (`ggx`, `alpha` α, `eta` η, `k` 0).

use crate::error::{check_unit_range, Error};
use crate::geometry::Vec3;
use std::f64::consts::PI;

/// Exact unpolarised Fresnel reflectance of a dielectric of relative index `eta` > 1 seen from
/// the air side, for the cosine `cos` ∈ [0, 1] of the angle of incidence (Born & Wolf; with
/// `g = √(η² − 1 + c²)`: `F = ½ ((g − c)/(g + c))² (1 + ((c (g + c) − 1)/(c (g − c) + 1))²)`).
pub fn fresnel_dielectric(cos: f64, eta: f64) -> f64 {
    let c = cos.clamp(0.0, 1.0);
    let g = (eta * eta - 1.0 + c * c).sqrt();
    let a = (g - c) / (g + c);
    let b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    0.5 * a * a * (1.0 + b * b)
}

/// The GGX (Trowbridge–Reitz) distribution of microfacet normals, sr⁻¹, for the cosine of the angle
/// between the half vector and the wall normal and roughness `alpha` > 0:
/// `D = α² / (π (sin²θ_h + α² cos²θ_h)²)` (MATH.md §8's form in tan θ_h, without its 1/cos⁴
/// cancellation), with `sin²θ_h = (1 − cos θ_h)(1 + cos θ_h)`: the textbook `(m·h)² (α² − 1) + 1`
/// rounds to 0 at the peak once α² is below the machine epsilon (α ≲ 1e-8), and D to ∞.
/// Zero for `cos_h ≤ 0`.
pub fn ggx_distribution(cos_h: f64, alpha: f64) -> f64 {
    if cos_h <= 0.0 {
        return 0.0;
    }
    ggx_from_sine(cos_h, (1.0 - cos_h) * (1.0 + cos_h), alpha)
}

/// [`ggx_distribution`] from the cosine and the squared sine of θ_h (the sine from a cross
/// product keeps its relative precision where θ_h ~ α is below ~1e-8 rad).
fn ggx_from_sine(cos_h: f64, sin2_h: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    let t = sin2_h + a2 * cos_h * cos_h;
    a2 / (PI * t * t)
}

/// [`ggx_distribution`] at the half vector `h` of a wall of unit normal `m` (both unit vectors),
/// with the sine from `m × h`: exact to rounding however sharp the lobe (the cosine alone loses
/// θ_h below ~1e-8 rad). Zero for `m·h ≤ 0`.
#[inline]
pub(crate) fn ggx_between(m: Vec3, h: Vec3, alpha: f64) -> f64 {
    let cos_h = m.dot(h);
    if cos_h <= 0.0 {
        return 0.0;
    }
    let sin = m.cross(h);
    ggx_from_sine(cos_h, sin.dot(sin), alpha)
}

/// The smallest positive GGX roughness a [`Wall`] takes (α = 0 is the mirror): below it the lobe
/// is narrower than the cubatures resolve from unit vectors in double precision (their differences
/// carry ~1e-16 absolute; the two-lobe word drifts by 3e-4 at α = 1e-14), and it reflects like the
/// mirror to rounding everywhere but within 1e-10 rad of the mirror direction.
pub const MIN_ROUGHNESS: f64 = 1e-10;

/// The separable Smith shadowing term of GGX for a direction at cosine `cos` ∈ [0, 1] to the wall
/// normal: `G1 = 2 / (1 + √(1 + α² tan²θ))`, written as `2c / (c + √(c² + α² (1 − c²)))` so that it
/// is smooth down to `c = 0` (where it vanishes). Zero for `cos ≤ 0`.
pub fn smith_g1(cos: f64, alpha: f64) -> f64 {
    if cos <= 0.0 {
        return 0.0;
    }
    let c = cos.min(1.0);
    2.0 * c / (c + (c * c + alpha * alpha * (1.0 - c) * (1.0 + c)).sqrt())
}

/// `G1(a) G1(b)` ([`smith_g1`] of two cosines) with one division (the lobe's cubature evaluates
/// this product at every node).
#[inline]
pub(crate) fn smith_g1_pair(a: f64, b: f64, alpha: f64) -> f64 {
    if a <= 0.0 || b <= 0.0 {
        return 0.0;
    }
    let (a, b) = (a.min(1.0), b.min(1.0));
    let a2 = alpha * alpha;
    let ra = a + (a * a + a2 * (1.0 - a) * (1.0 + a)).sqrt();
    let rb = b + (b * b + a2 * (1.0 - b) * (1.0 + b)).sqrt();
    4.0 * a * b / (ra * rb)
}

/// The material of the pit walls (and of the flat plane between the pits): albedo ρ of the body,
/// specular weight s, GGX roughness α and index of refraction η (MATH.md §8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    albedo: f64,
    specular: f64,
    roughness: f64,
    ior: f64,
}

impl Wall {
    /// A validated wall: `albedo` ρ ∈ [0, 1], `specular` s ∈ [0, 1], `roughness` α = 0 (a mirror)
    /// or α ∈ [[`MIN_ROUGHNESS`], 1], `ior` η ∈ (1, 3].
    pub fn new(albedo: f64, specular: f64, roughness: f64, ior: f64) -> Result<Wall, Error> {
        check_unit_range("albedo", albedo, 0.0, 1.0)?;
        check_unit_range("specular", specular, 0.0, 1.0)?;
        check_unit_range("roughness", roughness, 0.0, 1.0)?;
        if roughness > 0.0 && roughness < MIN_ROUGHNESS {
            return Err(Error::out_of_range(
                "roughness",
                roughness,
                "{0} ∪ [1e-10, 1] (0 is a mirror; sharper lobes are not resolved in double \
                 precision)",
            ));
        }
        if !(ior.is_finite() && ior > 1.0 && ior <= 3.0) {
            return Err(Error::out_of_range("ior", ior, "(1, 3]"));
        }
        Ok(Wall {
            albedo,
            specular,
            roughness,
            ior,
        })
    }
    /// The matte (Lambertian) wall of the paper: s = 0.
    pub fn matte(albedo: f64) -> Result<Wall, Error> {
        Wall::new(albedo, 0.0, 0.5, 1.5)
    }
    /// Albedo ρ of the Lambertian body.
    pub fn albedo(&self) -> f64 {
        self.albedo
    }
    /// Specular weight s.
    pub fn specular(&self) -> f64 {
        self.specular
    }
    /// GGX roughness α (0: mirror).
    pub fn roughness(&self) -> f64 {
        self.roughness
    }
    /// Index of refraction η.
    pub fn ior(&self) -> f64 {
        self.ior
    }
    /// The same wall with another body albedo (validated).
    pub fn with_albedo(&self, albedo: f64) -> Result<Wall, Error> {
        Wall::new(albedo, self.specular, self.roughness, self.ior)
    }
    /// Whether the specular part is a mirror (α = 0, a Dirac lobe that [`Wall::eval`] omits).
    pub fn is_mirror(&self) -> bool {
        self.roughness == 0.0
    }

    /// The specular lobe without its weight s: `F(i·h) D(h) G1(i) G1(o) / (4 (m·i)(m·o))`, sr⁻¹, for
    /// unit wall normal `m` and unit directions `i`, `o` pointing away from the wall. Zero below the
    /// wall's horizon and, for the mirror (α = 0), everywhere (its lobe is a Dirac distribution).
    pub fn lobe(&self, m: Vec3, i: Vec3, o: Vec3) -> f64 {
        let (ci, co) = (m.dot(i), m.dot(o));
        if ci <= 0.0 || co <= 0.0 || self.roughness == 0.0 {
            return 0.0;
        }
        let h = (i + o).normalized();
        let a = self.roughness;
        fresnel_dielectric(i.dot(h), self.ior)
            * ggx_between(m, h, a)
            * smith_g1(ci, a)
            * smith_g1(co, a)
            / (4.0 * ci * co)
    }

    /// The wall BRDF `f_wall(i, o; m)` of MATH.md §8, sr⁻¹ (the Dirac part of a mirror excluded).
    pub fn eval(&self, m: Vec3, i: Vec3, o: Vec3) -> f64 {
        if m.dot(i) <= 0.0 || m.dot(o) <= 0.0 {
            return 0.0;
        }
        (1.0 - self.specular) * self.albedo / PI + self.specular * self.lobe(m, i, o)
    }
}

/// A GGX normal sampled from the distribution of normals visible from `o` (Heitz 2018,
/// "Sampling the GGX distribution of visible normals"), in the frame where the wall normal is +z;
/// `o.z > 0`, `u ∈ [0, 1)²`. Its density is `G1(o) max(0, o·h) D(h) / (o·z)`.
pub fn sample_visible_normal(o: Vec3, alpha: f64, u: [f64; 2]) -> Vec3 {
    let r = u[0].sqrt();
    let phi = 2.0 * PI * u[1];
    let p1 = r * phi.cos();
    VisibleNormals::new(o, alpha).at(p1, (1.0 - p1 * p1).max(0.0).sqrt(), r, phi.sin())
}

/// [`sample_visible_normal`] for one view direction and many sample points: what depends on the
/// view only (the stretched direction and its frame) computed once (the landing table's rule
/// samples 256 normals per entry point).
#[derive(Clone, Copy, Debug)]
pub(crate) struct VisibleNormals {
    alpha: f64,
    vh: Vec3,
    t1: Vec3,
    t2: Vec3,
    s: f64,
}

impl VisibleNormals {
    /// The sampler of the normals visible from `o` (wall frame, `o.z > 0`) at roughness `alpha`.
    pub(crate) fn new(o: Vec3, alpha: f64) -> VisibleNormals {
        // stretch the view direction to the unit-roughness configuration
        let vh = Vec3::new(alpha * o.x, alpha * o.y, o.z).normalized();
        let lensq = vh.x * vh.x + vh.y * vh.y;
        let t1 = if lensq > 0.0 {
            Vec3::new(-vh.y, vh.x, 0.0) * (1.0 / lensq.sqrt())
        } else {
            Vec3::new(1.0, 0.0, 0.0)
        };
        let t2 = vh.cross(t1);
        VisibleNormals {
            alpha,
            vh,
            t1,
            t2,
            s: 0.5 * (1.0 + vh.z),
        }
    }

    /// The stretched view's frame `(t1, t2, vh)` and the warp `s = (1 + vh.z)/2` (what
    /// [`VisibleNormals::at`] combines, for the landing table's batched rays).
    #[inline]
    pub(crate) fn frame(&self) -> (Vec3, Vec3, Vec3, f64) {
        (self.t1, self.t2, self.vh, self.s)
    }

    /// The normal for the sample point `(r cos φ, r sin φ)` of the unit disc, given as
    /// `p1 = r cos φ`, `q1 = √max(0, 1 − p1²)`, r and `sin φ` (r = √u₀, φ = 2π u₁).
    #[inline]
    pub(crate) fn at(&self, p1: f64, q1: f64, r: f64, sin_phi: f64) -> Vec3 {
        let s = self.s;
        let p2 = (1.0 - s) * q1 + s * r * sin_phi;
        let nh = self.t1 * p1 + self.t2 * p2 + self.vh * (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
        Vec3::new(self.alpha * nh.x, self.alpha * nh.y, nh.z.max(0.0)).normalized()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresnel_limits() {
        // normal incidence ((η − 1)/(η + 1))², grazing 1
        assert!((fresnel_dielectric(1.0, 1.5) - 0.04).abs() < 1e-15);
        assert!((fresnel_dielectric(0.0, 1.5) - 1.0).abs() < 1e-15);
        // Brewster angle: the p-polarised part vanishes, F = R_s / 2
        let tb = 1.5f64.atan();
        let (c, s) = (tb.cos(), tb.sin());
        let ct = (1.0 - s * s / 2.25).sqrt();
        let rs = ((c - 1.5 * ct) / (c + 1.5 * ct)).powi(2);
        assert!((fresnel_dielectric(c, 1.5) - rs / 2.0).abs() < 1e-15);
    }

    #[test]
    fn ggx_projected_area_is_one() {
        // ∫ D(h) cos θh dω = 1, by midpoint rule in cos θh
        for alpha in [0.05, 0.3, 1.0] {
            let n = 200_000;
            let sum: f64 = (0..n)
                .map(|k| {
                    let c = (k as f64 + 0.5) / n as f64;
                    ggx_distribution(c, alpha) * c * 2.0 * PI / n as f64
                })
                .sum();
            assert!((sum - 1.0).abs() < 1e-5, "{alpha}: {sum}");
        }
    }
}

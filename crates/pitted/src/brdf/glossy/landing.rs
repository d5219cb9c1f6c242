//! Where the lobe's first reflection goes: the fraction of the light a glossy pit's walls reflect
//! by their lobe at the first bounce that lands on the wall again rather than leaving through the
//! orifice (MATH.md §8, "landing closure").
//!
//! For light entering from a direction at polar angle θ the lobe's reflected power, per unit of
//! the power entering the orifice, is `⟨A⟩_lit(θ) = ⟨F(d·h) G1(o)⟩` over the entry points (uniform
//! on the orifice disc, so that the first hit x is distributed as the irradiance m·d on the lit
//! cavity) and over the lobe (GGX visible normals h, o = reflect(d, h)); the part of it that lands
//! on the wall is `T(θ) = ⟨F(d·h) G1(o) [o meets the cavity]⟩`. By the lobe's reciprocity the same
//! `T(θ)` is the lobe's response, towards e at θ = θo, to light coming uniformly from every wall
//! direction (MATH.md §8). Both are computed by a fixed product rule (Gauss–Legendre in the radius²
//! and azimuth of the entry point and in the first visible-normal coordinate, midpoint in its
//! periodic second coordinate) at Chebyshev nodes in θ and interpolated between them
//! (barycentric); the landing test is a linear ramp of half-width [`RIM`] in the height of the
//! point where the reflected ray meets the sphere, so that the table is continuous in Ψ and α
//! (finite differences in fits stay clean).

use super::multiple::LobeAlbedo;
use super::wall::{fresnel_dielectric, sample_visible_normal, smith_g1};
use crate::geometry::{sphere_exit, Vec3};
use crate::quadrature::gauss_legendre;
use std::f64::consts::PI;

/// Chebyshev nodes in θ ∈ [0, π/2].
const THETA_NODES: usize = 10;
/// Entry points: Gauss–Legendre nodes in r²/sin²Ψ and in the azimuth over [0, π] (the plane of
/// incidence is a plane of symmetry).
const RADIUS_NODES: usize = 6;
const AZIMUTH_NODES: usize = 8;
/// Visible-normal coordinates: Gauss–Legendre in u₀, midpoint in the periodic u₁.
const U0_NODES: usize = 6;
const U1_NODES: usize = 8;
/// Half-width of the landing ramp, in units of the sphere's radius, on the height of the reflected
/// ray's next sphere point (0 is the orifice plane): light counts as landing with weight
/// `clamp(1/2 − z/(2 RIM), 0, 1)`. Symmetric, so its bias is second order in RIM.
pub(crate) const RIM: f64 = 0.01;

/// `T(θ)` and `⟨A⟩_lit(θ)` of one pit (aperture Ψ, roughness α, index η) at Chebyshev nodes in θ,
/// with the intermediate-bounce landing factor τ̄ (module docs).
#[derive(Clone, Debug)]
pub struct LandingTable {
    thetas: Vec<f64>,
    landing: Vec<f64>,
    lit: Vec<f64>,
    intermediate: f64,
}

impl LandingTable {
    /// The table for aperture `aperture` ∈ (0, π/2] (radians) and the lobe whose directional albedo
    /// is `lobe` (its roughness `alpha` ∈ [0, 1], 0: the mirror, and index `ior` > 1).
    pub fn new(aperture: f64, alpha: f64, ior: f64, lobe: &LobeAlbedo) -> LandingTable {
        let n = THETA_NODES;
        let thetas: Vec<f64> = (0..n)
            .map(|k| FRAC_PI_4 * (1.0 - (PI * (k as f64 + 0.5) / n as f64).cos()))
            .collect();
        let mut landing = Vec::with_capacity(n);
        let mut lit = Vec::with_capacity(n);
        let rules = Rules::new();
        for &t in &thetas {
            let (l, a) = first_bounce(aperture, alpha, ior, t, &rules, lobe);
            landing.push(l);
            lit.push(a);
        }
        let mut table = LandingTable {
            thetas,
            landing,
            lit,
            intermediate: 0.0,
        };
        table.intermediate = table.intermediate_factor(aperture, lobe.hemispherical());
        table
    }

    /// `T(θ)`: the fraction of the power entering at polar angle θ (radians) that the lobe's first
    /// reflection lands on the wall (without the weight s).
    pub fn landing(&self, theta: f64) -> f64 {
        // the interpolant can dip a little below 0 where T is ~1e-4 (shallow pits, sharp lobes)
        barycentric(&self.thetas, &self.landing, theta).max(0.0)
    }

    /// `⟨A⟩_lit(θ)`: the lobe's first reflection in all, per unit entering power (without s).
    pub fn reflected(&self, theta: f64) -> f64 {
        barycentric(&self.thetas, &self.lit, theta)
    }

    /// τ̄: the fraction of uniform wall irradiance (arriving from every wall direction alike) that
    /// the lobe lands on the wall again (without s).
    pub fn intermediate(&self) -> f64 {
        self.intermediate
    }

    /// τ̄ = Q / (4π² h²) with h = sin²(Ψ/2) and
    /// `Q = 4π² h Ā − 2π² sin²Ψ ∫₀¹ μ (⟨A⟩_lit + T) dμ` (MATH.md §8): the lobe's landing power under
    /// uniform wall radiance, i.e. all light minus what comes from or leaves through the orifice.
    fn intermediate_factor(&self, aperture: f64, hemispherical: f64) -> f64 {
        let h = (0.5 * aperture).sin().powi(2);
        let sin2 = aperture.sin().powi(2);
        // ∫₀¹ μ g(μ) dμ = ∫₀^{π/2} cos θ sin θ g(θ) dθ by Gauss–Legendre on the interpolant
        let integral: f64 = gauss_legendre(24)
            .into_iter()
            .map(|(x, w)| {
                let t = FRAC_PI_4 * (x + 1.0);
                let g = self.reflected(t) + self.landing(t);
                FRAC_PI_4 * w * t.cos() * t.sin() * g
            })
            .sum();
        let q = 4.0 * PI * PI * h * hemispherical - 2.0 * PI * PI * sin2 * integral;
        (q / (4.0 * PI * PI * h * h)).max(0.0)
    }
}

const FRAC_PI_4: f64 = PI / 4.0;

/// The fixed nodes of the first-bounce rule.
struct Rules {
    radius: Vec<(f64, f64)>,
    azimuth: Vec<(f64, f64)>,
    u0: Vec<(f64, f64)>,
}

impl Rules {
    fn new() -> Rules {
        let unit = |n: usize| -> Vec<(f64, f64)> {
            gauss_legendre(n)
                .into_iter()
                .map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w))
                .collect()
        };
        Rules {
            radius: unit(RADIUS_NODES),
            azimuth: unit(AZIMUTH_NODES),
            u0: unit(U0_NODES),
        }
    }
}

/// `(T(θ), ⟨A⟩_lit(θ))` by the fixed rule (module docs). At each entry point the rule gives the
/// landing *fraction* of the lobe's reflection, which multiplies the lobe's directional albedo
/// `A(m·d)` from `lobe` (a finer quadrature): the fixed rule's error on the lobe's kink at the
/// wall's horizon (G1 → 0 linearly) largely cancels in the fraction.
fn first_bounce(
    aperture: f64,
    alpha: f64,
    ior: f64,
    theta: f64,
    rules: &Rules,
    lobe: &LobeAlbedo,
) -> (f64, f64) {
    let (st, ct) = theta.sin_cos();
    let d = Vec3::new(st, 0.0, ct.max(1e-9)).normalized();
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    let radius = aperture.sin();
    let (mut land, mut all) = (0.0, 0.0);
    for &(t, wt) in &rules.radius {
        let r = radius * t.sqrt();
        for &(a, wa) in &rules.azimuth {
            let phi = PI * a;
            let p = Vec3::new(r * phi.cos(), r * phi.sin(), 0.0);
            let x = sphere_exit(p, -d, center);
            let m = (center - x).normalized();
            let cos_in = m.dot(d);
            if cos_in <= 0.0 {
                continue;
            }
            let (b, c) = m.orthonormal_pair();
            let local = Vec3::new(d.dot(b), d.dot(c), cos_in);
            let w = wt * wa;
            let (mut l, mut s) = (0.0, 0.0);
            if alpha == 0.0 {
                let o = m * (2.0 * cos_in) - d;
                let f = fresnel_dielectric(cos_in, ior);
                s = f;
                l = f * lands(x, o, center);
            } else {
                for &(u0, w0) in &rules.u0 {
                    for k in 0..U1_NODES {
                        let u1 = (k as f64 + 0.5) / U1_NODES as f64;
                        let hl = sample_visible_normal(local, alpha, [u0, u1]);
                        let h = b * hl.x + c * hl.y + m * hl.z;
                        let dh = d.dot(h);
                        let o = h * (2.0 * dh) - d;
                        let co = m.dot(o);
                        if co <= 0.0 || dh <= 0.0 {
                            continue;
                        }
                        let g = w0 * fresnel_dielectric(dh, ior) * smith_g1(co, alpha)
                            / U1_NODES as f64;
                        s += g;
                        l += g * lands(x, o, center);
                    }
                }
            }
            if s > 0.0 {
                let a = lobe.directional(cos_in);
                land += w * a * l / s;
                all += w * a;
            }
        }
    }
    (land, all)
}

/// The landing weight of the ray from the cavity point `x` along `o`: 1 if it meets the cavity
/// (below the orifice plane z = 0), 0 if it leaves through the orifice, a linear ramp in the height
/// of its next sphere point within [`RIM`] of the plane.
fn lands(x: Vec3, o: Vec3, center: Vec3) -> f64 {
    let z = sphere_exit(x, o, center).z;
    (0.5 - z / (2.0 * RIM)).clamp(0.0, 1.0)
}

/// Barycentric interpolation (second kind) at Chebyshev nodes of the first kind.
fn barycentric(nodes: &[f64], values: &[f64], x: f64) -> f64 {
    let n = nodes.len();
    let (mut num, mut den) = (0.0, 0.0);
    for k in 0..n {
        let dx = x - nodes[k];
        if dx == 0.0 {
            return values[k];
        }
        let ang = PI * (k as f64 + 0.5) / n as f64;
        let w = if k % 2 == 0 { 1.0 } else { -1.0 } * ang.sin() / dx;
        num += w * values[k];
        den += w;
    }
    num / den
}

#[cfg(test)]
mod tests {
    use super::super::single::omega_caps;
    use super::*;
    use crate::brdf::glossy::LobeAlbedo;

    /// The rule's `⟨A⟩_lit` against the lobe albedo table's region average (a different quadrature
    /// over the lit region: arcs in closed form instead of entry points on the orifice), to the
    /// entry-point rule's measured accuracy (within 1.6 % of A, `examples/glossy_landing.rs`).
    #[test]
    fn reflected_power_matches_the_albedo_table() {
        for &(psi, alpha) in &[(90f64, 0.2), (60.0, 0.5), (30.0, 0.05)] {
            let lobe = LobeAlbedo::new(alpha, 1.5);
            let table = LandingTable::new(psi.to_radians(), alpha, 1.5, &lobe);
            for theta in [0.1f64, 0.5, 0.9, 1.2] {
                let d = Vec3::new(theta.sin(), 0.0, theta.cos());
                let caps = omega_caps(psi.to_radians(), d, d);
                let want = lobe.region_average(&[caps[0], caps[1]], d);
                let got = table.reflected(theta);
                assert!(
                    (got - want).abs() < 2e-2 * want,
                    "{psi} {alpha} {theta}: {got} vs {want}"
                );
                let l = table.landing(theta);
                assert!(l >= 0.0 && l <= got + 1e-12, "{l} {got}");
            }
        }
    }
}

//! The directional albedo of a glossy surface (MATH.md §8): the flat plane's share exactly, over
//! the lobe's half vectors, and the pits' by quadrature over the exit directions.
//!
//! A quadrature of the whole BRDF over exit directions cannot find the flat plane's lobe once it
//! is much narrower than its panels (its peak of width α at the mirror direction; a Dirac for the
//! mirror, α = 0, which no BRDF value carries), so the plane's share is integrated in the lobe's
//! own variables: with `tan θ_h = α tan q` the GGX density is uniform in (q, φ), whatever α. The
//! pits spread even a mirror's light over a cone (their normals vary), so their share stays a
//! quadrature of the model's values.

use super::wall::{fresnel_dielectric, smith_g1};
use super::{Glossy, MIN_ROUGHNESS};
use crate::error::Error;
use crate::geometry::{Direction, Vec3};
use crate::quadrature::adaptive;
use std::f64::consts::{FRAC_PI_2, PI};

/// The evaluations of the glossy model one albedo quadrature of the front ends may spend (the
/// patterned closure's adaptive model takes 0.3–0.6 ms per evaluation: one to two minutes where a
/// tolerance cannot be reached; an aperture distribution's evaluation counts once per aperture).
pub const GLOSSY_ALBEDO_EVALUATIONS: u64 = 200_000;

/// The albedo quadrature's default relative tolerance with glossy walls: the glossy model's
/// multiple scattering is itself within ~1e-3 of path tracing, and 1e-5 costs ~6·10³ evaluations
/// (1.4 s) where 1e-6 costs ~10⁵ (35 s) (a hemisphere, α = 0.2, θi = 30°).
pub const GLOSSY_ALBEDO_TOLERANCE: f64 = 1e-5;

/// The tightest relative tolerance of [`Glossy::directional_albedo`]: the model's single
/// scattering is a cubature to ~1e-10 (the albedo asks it for a tenth of its own tolerance), and a
/// tighter request only multiplies the cost of every evaluation (at 1e-12 the budget of
/// evaluations took 7 minutes to spend).
pub const MIN_GLOSSY_ALBEDO_TOLERANCE: f64 = 1e-8;

/// The directional albedo `A(μ) = ∫ F D G1 G1 / (4 μ cos θo) cos θo dω_o` of the specular lobe
/// of a flat wall (without its weight s) at incidence cosine `mu` ∈ (0, 1], GGX roughness `alpha`
/// (0: the mirror, A = F(μ)) and index `ior`, by nested adaptive quadrature over the half vector
/// (`tan θ_h = α tan q`, `D dω_h = sin q · norm / π dq dφ` with `norm² = cos²q + α² sin²q`) to
/// relative tolerance `tol`. Light reflected below the horizon is lost, as on the wall.
pub fn lobe_directional_albedo(mu: f64, alpha: f64, ior: f64, tol: f64) -> f64 {
    if mu <= 0.0 {
        return 0.0;
    }
    let mu = mu.min(1.0);
    if alpha == 0.0 {
        return fresnel_dielectric(mu, ior);
    }
    let alpha = alpha.max(MIN_ROUGHNESS);
    let a2 = alpha * alpha;
    let i = Vec3::new(((1.0 - mu) * (1.0 + mu)).sqrt(), 0.0, mu);
    // G1(μ)/μ without the 0/0 at grazing
    let g1_over_mu = 2.0 / (mu + (mu * mu + a2 * (1.0 - mu) * (1.0 + mu)).sqrt());
    let mut over_q = |q: f64| {
        let (sq, cq) = q.sin_cos();
        let norm = (cq * cq + a2 * sq * sq).sqrt();
        let (ct, st) = (cq / norm, alpha * sq / norm);
        // i in the xz-plane: the integrand is even in φ, so twice the half circle
        let mut over_phi = |phi: f64| {
            let (sp, cp) = phi.sin_cos();
            let h = Vec3::new(st * cp, st * sp, ct);
            let ih = i.dot(h);
            let oz = 2.0 * ih * h.z - i.z;
            if ih <= 0.0 || oz <= 0.0 {
                return 0.0;
            }
            2.0 * fresnel_dielectric(ih, ior) * smith_g1(oz, alpha) * ih
        };
        sq * norm / PI * adaptive(&mut over_phi, 0.0, PI, 0.1 * tol)
    };
    g1_over_mu * adaptive(&mut over_q, 0.0, FRAC_PI_2, tol)
}

impl Glossy {
    /// The evaluations the front ends let one albedo quadrature of this model spend (per aperture
    /// node): [`GLOSSY_ALBEDO_EVALUATIONS`] for rough walls; for mirror walls, whose chains cost
    /// ~2 µs per evaluation but whose chain families start and end along curves of exit
    /// directions (~2500 evaluations per ring at tolerance 1e-5), the matte model's
    /// [`crate::brdf::ALBEDO_EVALUATIONS`].
    pub fn albedo_evaluations(&self) -> u64 {
        if self.surface.wall.is_mirror() {
            crate::brdf::ALBEDO_EVALUATIONS
        } else {
            GLOSSY_ALBEDO_EVALUATIONS
        }
    }

    /// The directional albedo `∫ f(i, e) cos θo dω_e` of the model (its closure and cubature), to
    /// relative tolerance `tol` (in [[`MIN_GLOSSY_ALBEDO_TOLERANCE`], 1)):
    /// `coverage · A_pits + (1 − coverage) A_plane`, the plane's `(1 − s)ρ + s A(cos θi)`
    /// ([`lobe_directional_albedo`]) and the pits' by nested adaptive quadrature of the model at coverage 1, split where a pit's mirror-like light ends
    /// (module docs), with at most `max_evaluations` evaluations (then the error names the
    /// tolerance; [`Glossy::albedo_evaluations`] is the front ends' budget).
    pub fn directional_albedo(
        &self,
        incident: &Direction,
        tol: f64,
        max_evaluations: u64,
    ) -> Result<f64, Error> {
        crate::brdf::check_albedo_tolerance(tol)?;
        if tol < MIN_GLOSSY_ALBEDO_TOLERANCE {
            return Err(Error::out_of_range(
                "tolerance",
                tol,
                "[1e-8, 1) with glossy walls (the model's cubature is good to ~1e-10)",
            ));
        }
        let wall = self.surface.wall;
        let coverage = self.surface.surface.coverage();
        let s = wall.specular();
        let plane = if coverage < 1.0 {
            let lobe = if s > 0.0 {
                lobe_directional_albedo(incident.cos_theta(), wall.roughness(), wall.ior(), tol)
            } else {
                0.0
            };
            (1.0 - s) * wall.albedo() + s * lobe
        } else {
            0.0
        };
        let pits = if coverage > 0.0 {
            // the same model (its tables depend on the apertures only) with the pits everywhere
            let mut pits = self.clone();
            pits.surface.surface = self.surface.surface.with_coverage(1.0)?;
            // the cones of the shallowest and the deepest aperture: a distribution's other nodes
            // each add a step of their weight only (24 nodes' break points made the default
            // tolerance cost ~3·10⁵ evaluations of 24 apertures each)
            let nodes = self.surface.surface.aperture_nodes().iter();
            let positive = nodes.filter(|n| n.1 > 0.0).map(|n| n.0);
            let (lo, hi) = positive.fold((f64::INFINITY, 0.0f64), |(lo, hi), a| {
                (lo.min(a), hi.max(a))
            });
            let apertures: &[f64] = if lo < hi { &[lo, hi] } else { &[hi] };
            pits_albedo(&pits, apertures, incident, tol, max_evaluations)?
        } else {
            0.0
        };
        Ok(coverage * pits + (1.0 - coverage) * plane)
    }
}

/// The pits' share of [`Glossy::directional_albedo`]: nested adaptive quadrature in
/// (sin²θo, Δφ), as [`crate::brdf::directional_albedo_quadrature`], with break points where the
/// mirror-like light of each pit ends: the walls' normals are within Ψ of the mega-scale normal,
/// so their mirror reflections lie within 2Ψ of the mirror direction of i, a cone whose edge
/// (blurred by the lobe) a quadrature that does not know it can step over: a mirror pit of
/// Ψ = 5° returned its body's albedo plus a fraction of its lobe's at tolerance 1e-5.
fn pits_albedo(
    model: &Glossy,
    apertures: &[f64],
    incident: &Direction,
    tol: f64,
    max_evaluations: u64,
) -> Result<f64, Error> {
    use crate::brdf::Brdf;
    use crate::quadrature::adaptive_intervals;
    let ti = incident.theta();
    let (sin_i, cos_i) = ti.sin_cos();
    // the cone of half-angle 2Ψ about the mirror direction (θi, φi + π), in sin²θo
    // and θo = θi, where (with Δφ = 0, an end of the inner range) a mirror's chains focus on the
    // retro-reflection caustic: integrable, but resolved only from a panel's corner
    let mut outer_breaks = vec![0.0, 1.0, sin_i * sin_i];
    for &psi in apertures {
        let r = 2.0 * psi;
        for t in [ti - r, ti + r] {
            if t > 0.0 && t < FRAC_PI_2 {
                outer_breaks.push(t.sin().powi(2));
            }
        }
    }
    outer_breaks.sort_by(f64::total_cmp);
    outer_breaks.dedup();
    let mut left = max_evaluations;
    let mut failure: Option<Error> = None;
    let mut over_s = |s: f64| {
        let theta = s.clamp(0.0, 1.0).sqrt().asin();
        let (sin_o, cos_o) = theta.sin_cos();
        // Δφ where the cone's edge crosses this ring: cos d = cos θo cos θi − sin θo sin θi cos Δφ
        let mut inner_breaks = vec![0.0, PI];
        let left = &mut left;
        for &psi in apertures {
            let den = sin_o * sin_i;
            if den > 0.0 {
                let k = (cos_o * cos_i - (2.0 * psi).cos()) / den;
                if k > -1.0 && k < 1.0 {
                    inner_breaks.push(k.acos());
                }
            }
        }
        inner_breaks.sort_by(f64::total_cmp);
        inner_breaks.dedup();
        let mut over_phi = |dphi: f64| {
            if *left == 0 {
                failure.get_or_insert(Error::invalid("tolerance", "evaluation budget spent"));
                return 0.0;
            }
            *left -= 1;
            match Direction::new(theta, incident.phi() + dphi)
                .and_then(|e| model.checked_eval(incident, &e))
            {
                Ok(v) => v.total,
                Err(e) => {
                    failure.get_or_insert(e);
                    0.0
                }
            }
        };
        adaptive_intervals(&mut over_phi, &inner_breaks, tol * 0.1, 0.0, 2000)
    };
    // s = sin²θo: cos θo dω = ½ ds dφ; the model is mirror symmetric in Δφ (twice the half)
    let value = adaptive_intervals(&mut over_s, &outer_breaks, tol, 0.0, 2000);
    match failure {
        None => Ok(value),
        Some(_) if left == 0 => Err(Error::invalid(
            "tolerance",
            format!(
                "{} was not reached within {max_evaluations} BRDF evaluations (grazing light on \
                 shallow pits and sharp lobes converge slowly); give a larger tolerance",
                crate::error::format_number(tol)
            ),
        )),
        Some(e) => Err(e),
    }
}

//! The exact BRDF of pitted surfaces for every aperture and pair of directions (MATH.md §2–3).
//!
//! `f_single = ρ / (π² sin²Ψ cos θi cos θo) · ∫_Ω (m·i)(m·e) dω` over the lit and visible cap of
//! normals `Ω = K ∖ (S_i ∪ S_e)`, done by inclusion–exclusion over intersections of caps, each in
//! closed form ([`crate::spherical_caps`]). `f_multiple` is the direction-free interreflection term.
//! No Monte Carlo, no fixed-grid quadrature.

use super::{rings, Brdf, BrdfValue, Effects};
use crate::error::Error;
use crate::geometry::{relative_azimuth, Direction, Vec3};
use crate::pit::Pit;
use crate::spherical_caps::{full_cap_moments, intersection_moments, Cap};
use crate::surface::Surface;
use std::f64::consts::{FRAC_PI_2, PI};

/// The exact evaluator for a [`Surface`] (any coverage and aperture distribution), with optional
/// effect switches.
///
/// ```
/// use pitted::{Brdf, Closed, Direction, Exact, Surface};
/// // hemispherical pits in the plane of incidence: the paper's closed forms (eqs. 26–29)
/// let s = Surface::single(0.8, 90f64.to_radians())?;
/// let (i, e) = (Direction::from_degrees(30.0, 0.0)?, Direction::from_degrees(50.0, 180.0)?);
/// let exact = Exact::new(s.clone()).eval(&i, &e).total;
/// let closed = Closed::new(s)?.eval(&i, &e).total;
/// assert!((exact - closed).abs() < 1e-12 * closed);
/// # Ok::<(), pitted::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Exact {
    surface: Surface,
    effects: Effects,
}

impl Exact {
    /// The full model (all effects on).
    pub fn new(surface: Surface) -> Exact {
        Exact {
            surface,
            effects: Effects::default(),
        }
    }
    /// The same model with some effects switched off.
    pub fn with_effects(mut self, effects: Effects) -> Exact {
        self.effects = effects;
        self
    }
    /// The surface evaluated.
    pub fn surface(&self) -> &Surface {
        &self.surface
    }
    /// The effects modelled.
    pub fn effects(&self) -> Effects {
        self.effects
    }
}

impl Brdf for Exact {
    fn name(&self) -> &'static str {
        "exact"
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        if self.domain(incident, exitant).is_err() {
            return BrdfValue::diverging();
        }
        surface_brdf(&self.surface, incident, exitant, self.effects)
    }
    fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), Error> {
        super::check_divergence(&self.surface, incident, exitant, self.effects)
    }
}

/// Exact BRDF of a surface: `coverage · Σ w_k f_pit(Ψ_k) + (1 − coverage) ρ/π`.
pub(crate) fn surface_brdf(
    surface: &Surface,
    incident: &Direction,
    exitant: &Direction,
    effects: Effects,
) -> BrdfValue {
    let rho = surface.albedo();
    let cov = surface.coverage();
    let (mut single, mut multiple) = (0.0, 0.0);
    if cov > 0.0 {
        let geometry = Geometry::new(incident, exitant);
        for &(aperture, weight) in surface.aperture_nodes() {
            if weight == 0.0 {
                continue;
            }
            let (s, m) = pit_parts(aperture, rho, &geometry, effects);
            single += weight * s;
            multiple += weight * m;
        }
    }
    BrdfValue::from_parts(cov * single + (1.0 - cov) * rho / PI, cov * multiple)
}

/// Exact BRDF of a single pit (its orifice is the mega-scale element), sr⁻¹.
pub fn pit_brdf(
    pit: &Pit,
    incident: &Direction,
    exitant: &Direction,
    effects: Effects,
) -> BrdfValue {
    let geometry = Geometry::new(incident, exitant);
    let (s, m) = pit_parts(pit.aperture(), pit.albedo(), &geometry, effects);
    BrdfValue::from_parts(s, m)
}

/// The single-scattering BRDF of one pit divided by its albedo, sr⁻¹: `f_single / ρ`, which
/// depends only on the aperture (radians) and the directions. With [`crate::Pit::multiple_scattering_brdf`]
/// it gives the pit BRDF for any albedo without re-evaluating the geometry (useful for fitting:
/// `f_pit = ρ · single_scattering_factor + ρ² sin²Ψ / (4π (1 − ρ sin²(Ψ/2)))`).
pub fn single_scattering_factor(
    aperture: f64,
    incident: &Direction,
    exitant: &Direction,
    effects: Effects,
) -> f64 {
    let geometry = Geometry::new(incident, exitant);
    pit_parts(
        aperture,
        1.0,
        &geometry,
        Effects {
            interreflection: false,
            ..effects
        },
    )
    .0
}

/// The directions reduced to (θi, θo, Δφ), the model being isotropic, as sines and cosines.
struct Geometry {
    /// Δφ ∈ [0, π] and θo, radians.
    dphi: f64,
    theta_o: f64,
    cos_i: f64,
    sin_i: f64,
    cos_o: f64,
    sin_o: f64,
    cos_dphi: f64,
    sin_dphi: f64,
}

impl Geometry {
    fn new(incident: &Direction, exitant: &Direction) -> Geometry {
        let dphi = relative_azimuth(incident, exitant);
        let (sin_dphi, cos_dphi) = dphi.sin_cos();
        let (sin_i, cos_i) = incident.theta().sin_cos();
        let (sin_o, cos_o) = exitant.theta().sin_cos();
        Geometry {
            dphi,
            theta_o: exitant.theta(),
            cos_i: cos_i.max(0.0),
            sin_i,
            cos_o: cos_o.max(0.0),
            sin_o,
            cos_dphi,
            sin_dphi,
        }
    }
    fn exitant(&self, cos_o: f64, sin_o: f64) -> Vec3 {
        Vec3::new(sin_o * self.cos_dphi, sin_o * self.sin_dphi, cos_o)
    }
}

/// An aperture with the trigonometric values every evaluation needs.
#[derive(Clone, Copy)]
struct ApertureTrig {
    aperture: f64,
    sin: f64,
    /// cos Ψ, exactly 0 for the hemisphere.
    cos: f64,
    /// sin²(Ψ/2), accurate for small Ψ.
    half_sin2: f64,
}

impl ApertureTrig {
    fn new(aperture: f64) -> ApertureTrig {
        let (sin, cos) = aperture.sin_cos();
        let cos = if aperture == FRAC_PI_2 { 0.0 } else { cos };
        ApertureTrig {
            aperture,
            sin,
            cos,
            half_sin2: (0.5 * aperture).sin().powi(2),
        }
    }
}

fn pit_parts(aperture: f64, rho: f64, g: &Geometry, effects: Effects) -> (f64, f64) {
    let trig = ApertureTrig::new(aperture);
    let multiple = if effects.interreflection {
        let h2 = trig.half_sin2;
        // ρ² sin²Ψ / (4π (1 − ρ sin²(Ψ/2))), the sin²Ψ kept apart so that nothing underflows
        let d_over_s2 = rho * rho / (4.0 * PI * (1.0 - rho * h2));
        if effects.interposition {
            d_over_s2 * trig.sin * trig.sin
        } else if FRAC_PI_2 - g.theta_o >= aperture {
            // the whole cavity faces the viewer: its projected area is the orifice's
            d_over_s2 * trig.sin * trig.sin
        } else {
            // Without interposition every front-facing cavity element is seen: scale by its projected
            // area over the orifice's.
            let co = g.cos_o;
            let e = g.exitant(co, g.sin_o);
            let k = Cap::new(Vec3::Z, aperture);
            let he = Cap::new(e, FRAC_PI_2);
            let proj = intersection_moments(&[k, he]).linear(e);
            d_over_s2 * proj / (PI * co)
        }
    } else {
        0.0
    };
    // The interreflections in the reduced units of the single part: the closed form's residue
    // there only matters against single + multiple (each part is accurate relative to the total).
    let floor = if rho > 0.0 {
        multiple * (PI * PI) / rho
    } else {
        f64::INFINITY
    };
    let single = rho * reduced_single(&trig, g, effects, floor) / (PI * PI);
    (single, multiple)
}

/// Below this cosine of either direction (whose shadow circle cuts K) the lit or visible part of
/// the cap of normals is a crescent along the rim, and inclusion–exclusion would subtract O(1)
/// numbers to get an O(cos θ) one: the ring evaluation takes over (MATH.md §9).
const GRAZING_COS: f64 = 1e-2;
/// Below this product cos θi cos θo (both shadow circles cutting K) the ring evaluation takes over.
const GRAZING_PRODUCT: f64 = 2e-3;
/// Below this aperture (radians) the ring evaluation in scaled variables takes over (the general
/// routine's areas lose `ε/Ψ²` relative precision).
const SMALL_APERTURE: f64 = 2e-3;
/// Within this distance in cos θ of a tangency of a shadow circle with ∂K (γ = 2Ψ, cos θ = sin Ψ)
/// or with the pole (γ = Ψ, cos θ = sin(Ψ/2)), the ring evaluation takes over.
const TANGENCY: f64 = 1e-5;
/// Below this value of (the reduced integral + the interreflections in its units) × cos θi cos θo
/// (Ω a nearly empty tip and nothing else to measure it against), the ring evaluation takes over
/// from the closed form, whose residue is ~1e-16 in these units.
const NEAR_EMPTY: f64 = 1e-5;

/// `∫_Ω (m·i)(m·e) dω / (sin²Ψ cos θi cos θo)`: by the closed form where it is well conditioned,
/// by rings of colatitude near the edges of the domain (MATH.md §9). Finite for every geometry
/// with cos θ > 0 (θ = 90° as a double has cos θ = 6.1e-17). `floor` is the rest of the BRDF (the
/// interreflections) in the same units, against which the closed form's residue is measured.
fn reduced_single(aperture: &ApertureTrig, g: &Geometry, effects: Effects, floor: f64) -> f64 {
    let (ci, co) = (g.cos_i, g.cos_o);
    let psi = aperture.aperture;
    // In cos θ = sin(γ/2): the shadow circle reaches K iff cos θ < sin Ψ, it is tangent to ∂K at
    // cos θ = sin Ψ and passes through the pole at cos θ = sin(Ψ/2). No inverse trigonometric
    // function here: ordinary geometries must not pay for the edges.
    let (sin_psi, sin_half) = (aperture.sin, aperture.half_sin2.sqrt());
    let edge = |c: f64| {
        c < sin_psi + TANGENCY
            && (c < GRAZING_COS
                || (c - sin_psi).abs() < TANGENCY
                || (c - sin_half).abs() < TANGENCY)
    };
    // Both shadows reaching K near grazing: in forward scattering Ω is the small overlap of the
    // two crescents' tips, and the closed form's error relative to it grows like (cos θi cos θo)^-3.
    let both_grazing = ci * co < GRAZING_PRODUCT && ci < sin_psi && co < sin_psi;
    let rings = psi < SMALL_APERTURE || edge(ci) || edge(co) || both_grazing;
    if rings {
        return rings_single(aperture, g, effects);
    }
    let i = Vec3::new(g.sin_i, 0.0, ci);
    let e = g.exitant(co, g.sin_o);
    let s = aperture.sin;
    // Where Ω is empty (e.g. forward scattering past α + β = 90° in the hemisphere) the closed
    // form's inclusion–exclusion leaves a rounding residue of either sign, below 1e-16 of the
    // total; it is the value 0, not an approximation of a negative one.
    let v = single_integral(aperture, i, e, effects) / (s * s * ci * co);
    // Where Ω is a nearly empty tip the inclusion–exclusion's residue (~1e-16 of its O(1) terms,
    // i.e. ~1e-16/(cos θi cos θo) here) is no longer small against the value: the rings, which
    // integrate the tip itself, take over (MATH.md §9).
    if v > 0.0 && (v + floor) * ci * co < NEAR_EMPTY {
        return rings_single(aperture, g, effects);
    }
    v.max(0.0)
}

/// The reduced single-scattering integral of [`reduced_single`] by rings of colatitude (MATH.md §9).
fn rings_single(aperture: &ApertureTrig, g: &Geometry, effects: Effects) -> f64 {
    let ap = rings::Aperture {
        psi: aperture.aperture,
        sin: aperture.sin,
        cos: aperture.cos,
        half_sin2: aperture.half_sin2,
    };
    let i = rings::Side {
        cos: g.cos_i,
        sin: g.sin_i,
        azimuth: 0.0,
        shadow: effects.cast_shadow,
    };
    let e = rings::Side {
        cos: g.cos_o,
        sin: g.sin_o,
        azimuth: g.dphi,
        shadow: effects.interposition,
    };
    rings::reduced_single(&ap, i, e)
}

/// The shadow cap for direction `d`: centre `−u_d = n − 2 (n·d) d`, radius Ψ (MATH.md §2).
fn shadow_cap(d: Vec3, aperture: f64) -> Cap {
    Cap::new(Vec3::Z - d * (2.0 * d.z), aperture)
}

/// `∫_Ω (m·i)(m·e) dω` over the lit, visible part of the cap of normals.
fn single_integral(aperture: &ApertureTrig, i: Vec3, e: Vec3, effects: Effects) -> f64 {
    let full = effects.cast_shadow && effects.interposition;
    if full && aperture.aperture >= crate::equal_caps::MIN_APERTURE {
        return crate::equal_caps::lit_visible_integral_with(
            aperture.sin,
            aperture.cos,
            aperture.half_sin2,
            i,
            e,
        );
    }
    general_single_integral(aperture.aperture, i, e, effects)
}

/// [`single_integral`] by the general cap-intersection routine (every aperture and effect switch).
pub fn general_single_integral(aperture: f64, i: Vec3, e: Vec3, effects: Effects) -> f64 {
    let k = Cap::new(Vec3::Z, aperture);
    let mut included = vec![k];
    let mut excluded = Vec::with_capacity(2);
    if effects.cast_shadow {
        excluded.push(shadow_cap(i, aperture));
    } else {
        included.push(Cap::new(i, FRAC_PI_2));
    }
    if effects.interposition {
        excluded.push(shadow_cap(e, aperture));
    } else {
        included.push(Cap::new(e, FRAC_PI_2));
    }
    let mut total = 0.0;
    let subsets = 1usize << excluded.len();
    for mask in 0..subsets {
        let mut caps = included.clone();
        for (b, cap) in excluded.iter().enumerate() {
            if mask & (1 << b) != 0 {
                caps.push(*cap);
            }
        }
        let sign = if mask.count_ones() % 2 == 0 {
            1.0
        } else {
            -1.0
        };
        let m = if caps.len() == 1 {
            full_cap_moments(&caps[0])
        } else {
            intersection_moments(&caps)
        };
        total += sign * m.bilinear(i, e);
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(rho: f64, psi_deg: f64, ti: f64, to: f64, dphi: f64) -> BrdfValue {
        let pit = Pit::new(rho, psi_deg.to_radians()).unwrap();
        let i = Direction::new(ti.to_radians(), 0.0).unwrap();
        let e = Direction::new(to.to_radians(), dphi.to_radians()).unwrap();
        pit_brdf(&pit, &i, &e, Effects::default())
    }

    #[test]
    fn math_md_table() {
        let table = [
            (0.8, 90.0, 0.0, 0.0, 0.0, 0.16976527, 0.08488264, 0.25464791),
            (
                0.8, 90.0, 30.0, 20.0, 0.0, 0.19359199, 0.08488264, 0.27847463,
            ),
            (
                0.8, 90.0, 30.0, 20.0, 180.0, 0.12399597, 0.08488264, 0.20887861,
            ),
            (
                0.8, 90.0, 60.0, 70.0, 0.0, 0.41728367, 0.08488264, 0.50216631,
            ),
            (
                0.9, 60.0, 45.0, 30.0, 90.0, 0.22177753, 0.06237847, 0.28415600,
            ),
            (
                1.0, 30.0, 50.0, 50.0, 30.0, 0.32435199, 0.02132272, 0.34567471,
            ),
        ];
        for (rho, psi, ti, to, dp, s, m, t) in table {
            let v = value(rho, psi, ti, to, dp);
            assert!(
                (v.single - s).abs() < 1.01e-8,
                "{rho} {psi} {ti} {to} {dp}: {} vs {s}",
                v.single
            );
            assert!((v.multiple - m).abs() < 1.01e-8);
            assert!((v.total - t).abs() < 1.01e-8);
        }
    }
}

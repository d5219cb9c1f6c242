//! Multiple scattering in a glossy pit (MATH.md §8): the patterned closure the model uses (the
//! hybrid closure with its one-body-bounce words exact, [`one_body_bounce_correction`]), the hybrid
//! closure ([`multiple_hybrid`]: the landing closure's terms with a body bounce, [`multiple_from_landing`]
//! with [`super::landing`]'s T(θ) and τ̄, and the pure-lobe term of the effective-albedo form below)
//! and, kept for comparison, the pure landing closure ([`super::Closure::Landing`]) and the earlier
//! effective-albedo bounce decomposition described below ([`super::Closure::EffectiveAlbedo`]).
//!
//! For matte walls every scattering after the first irradiates the cavity uniformly, and the
//! interreflection term is `ρ · ρ · sin²Ψ / (4π (1 − ρ sin²(Ψ/2)))`: one ρ for the first scattering
//! (of the direct light), one for the last (towards the viewer), and the geometric series of the
//! intermediate ones, each keeping the fraction sin²(Ψ/2) inside. With glossy walls the body keeps
//! this structure exactly; the lobe's energy does not distribute uniformly. This module treats the
//! energy the lobe reflects as if it joined the uniform field, with the lobe's *directional* albedo
//! `A(μ) = ∫ lobe(i, o) cos θo dω_o` (μ = cos of incidence on the wall) averaged where it acts:
//!
//! - first scattering: `ρ₁(i) = (1 − s)ρ + s ⟨A(m·i)⟩_lit`, averaged over the lit cavity weighted by
//!   the irradiance `m·i` (exactly the distribution of the direct light);
//! - last scattering: `ρ_e(e) = (1 − s)ρ + s ⟨A(m·e)⟩_visible` (by reciprocity, the same with e);
//! - intermediate scatterings: `ρ̄ = (1 − s)ρ + s Ā`, with Ā the lobe's albedo under uniform
//!   (cosine-weighted) incidence;
//!
//! `f_multiple ≈ ρ₁(i) ρ_e(e) sin²Ψ / (4π (1 − ρ̄ sin²(Ψ/2)))`. It is exact for s = 0, reciprocal, and
//! conserves energy (every factor is an albedo ≤ 1). It neglects where the lobe sends its light
//! (towards the orifice or the walls); its error against path tracing is measured by
//! `examples/glossy_accuracy.rs` and reported in the README. For mirror walls (α = 0) its pure-lobe
//! terms are replaced by the exact chord sum of [`super::chords`] (MATH.md §8).

use super::landing::{LandingGrid, LandingTable};
use super::single::{fixed_nodes, omega_caps, CapsAbout, Half};
use super::wall::{fresnel_dielectric, smith_g1, Wall};
use crate::geometry::Vec3;
use std::f64::consts::PI;

/// Nodes in μ = cos θ for the lobe's directional albedo and the region averages.
const MU_NODES: usize = 32;
/// Nodes of the half-vector quadrature of the directional albedo (q and φ).
const Q_NODES: usize = 24;
const PHI_NODES: usize = 48;

/// The directional albedo `A(μ)` of the lobe `F D G1 G1 / (4 cos cos)` (without the weight s) at fixed
/// Gauss–Legendre nodes in μ ∈ [0, 1], for one roughness and index.
#[derive(Clone, Debug)]
pub struct LobeAlbedo {
    nodes: Vec<(f64, f64)>,
    values: Vec<f64>,
    hemispherical: f64,
}

impl LobeAlbedo {
    /// The table for GGX roughness `alpha` ∈ [0, 1] and index `ior` > 1 (α = 0: the mirror, A = F).
    pub fn new(alpha: f64, ior: f64) -> LobeAlbedo {
        let nodes: Vec<(f64, f64)> = fixed_nodes(MU_NODES)
            .iter()
            .map(|&(x, w)| (0.5 * (x + 1.0), 0.5 * w))
            .collect();
        // the q nodes with (sin q, the GGX factor, cos θ, sin θ) and the ring's (cos φ, sin φ),
        // the same for every μ
        let qn: Vec<(f64, f64, f64, f64, f64)> = fixed_nodes(Q_NODES)
            .iter()
            .map(|&(x, w)| {
                let (q, wq) = (FRAC_PI_4 * (x + 1.0), FRAC_PI_4 * w);
                let (sq, cq) = q.sin_cos();
                let norm = (cq * cq + alpha * alpha * sq * sq).sqrt();
                (wq, sq, norm, cq / norm, alpha * sq / norm)
            })
            .collect();
        let ring: Vec<(f64, f64)> = (0..PHI_NODES / 2)
            .map(|k| {
                let phi = 2.0 * PI * (k as f64 + 0.5) / PHI_NODES as f64;
                (phi.cos(), phi.sin())
            })
            .collect();
        let values: Vec<f64> = nodes
            .iter()
            .map(|&(mu, _)| {
                if alpha == 0.0 {
                    return fresnel_dielectric(mu, ior);
                }
                let i = Vec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu);
                // G1(μ)/μ without the 0/0 at grazing
                let g1_over_mu =
                    2.0 / (mu + (mu * mu + alpha * alpha * (1.0 - mu) * (1.0 + mu)).sqrt());
                let mut sum = 0.0;
                for &(wq, sq, norm, ct, st) in &qn {
                    let mut sum_ring = 0.0;
                    // i lies in the xz-plane: the ring is symmetric in φ ↔ 2π − φ, so half of the
                    // (symmetric) midpoint nodes, counted twice
                    for &(cos_phi, sin_phi) in &ring {
                        let h = Vec3::new(st * cos_phi, st * sin_phi, ct);
                        let ih = i.dot(h);
                        if ih <= 0.0 {
                            continue;
                        }
                        let oz = 2.0 * ih * h.z - i.z;
                        if oz <= 0.0 {
                            continue;
                        }
                        sum_ring += 2.0 * fresnel_dielectric(ih, ior) * smith_g1(oz, alpha) * ih;
                    }
                    // D dω_h = sin q · norm / π dq dφ; dω_o = 4 (i·h) dω_h cancels the 1/4
                    sum += wq * sq * norm / PI * sum_ring * (2.0 * PI / PHI_NODES as f64);
                }
                sum * g1_over_mu
            })
            .collect();
        let hemispherical = nodes
            .iter()
            .zip(&values)
            .map(|(&(mu, w), a)| 2.0 * w * mu * a)
            .sum();
        LobeAlbedo {
            nodes,
            values,
            hemispherical,
        }
    }

    /// The directional albedo `A(μ)` at any μ ∈ [0, 1] (without the weight s): the polynomial
    /// through the table's Gauss–Legendre nodes (barycentric form; weights ∝ (−1)ᵏ √((1 − xₖ²) λₖ)).
    pub fn directional(&self, mu: f64) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for (k, (&(x, w), &a)) in self.nodes.iter().zip(&self.values).enumerate() {
            let dx = mu - x;
            if dx == 0.0 {
                return a;
            }
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let b = sign * (x * (1.0 - x) * w).sqrt() / dx;
            num += b * a;
            den += b;
        }
        num / den
    }

    /// The largest directional albedo at the table's nodes (without the weight s): a bound on the
    /// fraction of its power that light keeps at each lobe bounce.
    pub(crate) fn max_directional(&self) -> f64 {
        self.values.iter().fold(0.0, |m: f64, &a| m.max(a))
    }

    /// The lobe's albedo under uniform cosine-weighted incidence, `2 ∫ A(μ) μ dμ`.
    pub fn hemispherical(&self) -> f64 {
        self.hemispherical
    }

    /// `⟨A(m·d)⟩` over the part of the sphere of normals inside every cap of `caps`, weighted by
    /// `m·d` (d unit): `∫ A(μ) μ ℓ(μ) dμ / ∫ μ ℓ(μ) dμ` with ℓ(μ) the angular length of the region's
    /// arcs on the circle m·d = μ. 0 for an empty region.
    pub(crate) fn region_average(&self, caps: &[Half], d: Vec3) -> f64 {
        let (b, c) = d.orthonormal_pair();
        let about = CapsAbout::new(caps, d, b, c);
        let mut arcs = Vec::with_capacity(12);
        let (mut num, mut den) = (0.0, 0.0);
        for (&(mu, w), a) in self.nodes.iter().zip(&self.values) {
            let st = ((1.0 - mu) * (1.0 + mu)).sqrt();
            about.arcs(mu, st, &mut arcs);
            let len: f64 = arcs.iter().map(|(p0, p1)| p1 - p0).sum();
            num += w * mu * len * a;
            den += w * mu * len;
        }
        if den > 0.0 {
            num / den
        } else {
            0.0
        }
    }
}

const FRAC_PI_4: f64 = PI / 4.0;

/// The lobe's albedo averaged over the lit and over the visible cavity of a pit of aperture Ψ,
/// `(⟨A(m·i)⟩_lit, ⟨A(m·e)⟩_visible)` (module docs).
pub(crate) fn lobe_averages(aperture: f64, lobe: &LobeAlbedo, i: Vec3, e: Vec3) -> (f64, f64) {
    let caps = omega_caps(aperture, i, e);
    // caps[0] = K, caps[1] = lit, caps[2] = visible
    (
        lobe.region_average(&[caps[0], caps[1]], i),
        lobe.region_average(&[caps[0], caps[2]], e),
    )
}

/// `f_multiple ≈ ρ₁ ρ_e sin²Ψ / (4π (1 − ρ̄ sin²(Ψ/2)))` from the body albedo `(1 − s)ρ`, the weight
/// s and the lobe albedos `(lit, visible, hemispherical)` (module docs), sr⁻¹, with its pure-lobe
/// terms `(s lit)(s visible) sin²Ψ / (4π (1 − s Ā sin²(Ψ/2)))`: `(all, pure_lobe)`. With a mirror
/// lobe the pure-lobe chains are known exactly ([`super::chords`]) and replace those terms, leaving
/// the part carried by paths with at least one diffuse (body) bounce, `all − pure_lobe`.
pub(crate) fn multiple_from_albedos(
    aperture: f64,
    body: f64,
    s: f64,
    (lit, visible, hemispherical): (f64, f64, f64),
) -> (f64, f64) {
    let Some((h, sin2)) = orifice_factors(aperture) else {
        return (0.0, 0.0);
    };
    let (r1, re, rbar) = (body + s * lit, body + s * visible, body + s * hemispherical);
    let all = r1 * re * sin2 / (4.0 * PI * (1.0 - rbar * h));
    let pure_lobe = s * lit * s * visible * sin2 / (4.0 * PI * (1.0 - s * hemispherical * h));
    (all, pure_lobe)
}

/// The closures' pit factors `(h, sin²Ψ)` with h = sin²(Ψ/2), the fraction of a cavity point's
/// Lambertian emission that lands on the wall (MATH.md §8); `None` for a flat pit (h = 0), which
/// interreflects nothing.
fn orifice_factors(aperture: f64) -> Option<(f64, f64)> {
    let h = (0.5 * aperture).sin().powi(2);
    (h != 0.0).then(|| (h, aperture.sin().powi(2)))
}

/// The landing closure (MATH.md §8): `f_multiple ≈ P(i) P(e) sin²Ψ / (4π h² (1 − r))` with
/// h = sin²(Ψ/2), the first- and last-bounce landing powers `P(d) = b h + s T(θ_d)` (b = (1 − s)ρ the
/// body's albedo, T the lobe's landing fraction of [`super::landing`]) and the intermediate factor
/// `r = b h + s τ̄`; `landing = (T(θi), T(θo), τ̄)`, sr⁻¹. Exact at s = 0 (P = ρh, r = ρh gives
/// MATH.md §2's term) and for every path whose lobe bounces are only the first or the last one with
/// two body bounces between them and the other end (module docs of `landing`). Returned with its
/// pure-lobe words `(s T(θi))(s T(θo)) sin²Ψ / (4π h² (1 − s τ̄))`, which mirror walls replace by the
/// exact chord chains: `(all, pure_lobe)`.
pub(crate) fn multiple_from_landing(
    aperture: f64,
    body: f64,
    s: f64,
    (t_i, t_e, tau): (f64, f64, f64),
) -> (f64, f64) {
    // the effective-albedo form with the landed fractions per unit of the uniform share h as the
    // lobe's albedos: P = b h + s T = h (b + s T/h), r = h (b + s τ̄/h) (a flat pit, h = 0, gives 0)
    let h = orifice_factors(aperture).map_or(1.0, |(h, _)| h);
    multiple_from_albedos(aperture, body, s, (t_i / h, t_e / h, tau / h))
}

/// The part of a closure `(all, pure_lobe)` carried by paths with at least one body bounce.
fn with_a_body_bounce((all, pure_lobe): (f64, f64)) -> f64 {
    (all - pure_lobe).max(0.0)
}

/// The hybrid closure (MATH.md §8): the landing closure's terms with at least one body
/// bounce ([`multiple_from_landing`] less its pure-lobe words) plus the effective-albedo closure's pure-lobe term
/// `(s ⟨A⟩_lit(θi)) (s ⟨A⟩_lit(θo)) sin²Ψ / (4π (1 − s Ā sin²(Ψ/2)))`; `landing = (T(θi), T(θo), τ̄)`,
/// `lobe = (⟨A⟩_lit(θi), ⟨A⟩_lit(θo), Ā)`, sr⁻¹. The landing closure's own pure-lobe term divides
/// T(θi) T(θo) by sin⁴(Ψ/2) and re-emits lobe-landed light uniformly, which in shallow pits at
/// grazing backscatter overshoots the path-traced total 58-fold; the albedo form stays bounded by
/// the lobe's albedos there.
pub(crate) fn multiple_hybrid(
    aperture: f64,
    body: f64,
    s: f64,
    landing: (f64, f64, f64),
    (lit_i, lit_e, hemispherical): (f64, f64, f64),
) -> f64 {
    let Some((h, sin2)) = orifice_factors(aperture) else {
        return 0.0;
    };
    let pure = (s * lit_i) * (s * lit_e) * sin2 / (4.0 * PI * (1.0 - s * hemispherical * h));
    with_a_body_bounce(multiple_from_landing(aperture, body, s, landing)) + pure
}

/// The multiple-scattering BRDF of one glossy pit by the landing closure (`hybrid = false`,
/// [`multiple_from_landing`]) or the hybrid closure (`hybrid = true`, [`multiple_hybrid`]), sr⁻¹;
/// `i`, `e` unit vectors in the mega-scale frame, `landing` the table of the pit's aperture and the
/// wall's roughness and index (`None` for s = 0), `hemispherical` the lobe's Ā. Mirror walls take
/// the exact chord sum for the pure-lobe chains in either closure.
pub(crate) fn pit_multiple(
    aperture: f64,
    wall: &Wall,
    landing: Option<&LandingTable>,
    hemispherical: f64,
    hybrid: bool,
    i: Vec3,
    e: Vec3,
) -> f64 {
    let s = wall.specular();
    let body = (1.0 - s) * wall.albedo();
    let (ti, te) = (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
    let (terms, lit) = match landing {
        Some(t) if s > 0.0 => (
            (t.landing(ti), t.landing(te), t.intermediate()),
            (t.reflected(ti), t.reflected(te), hemispherical),
        ),
        _ => ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    };
    if wall.is_mirror() && s > 0.0 {
        // mirror walls: the pure-specular chains exactly, the closure for the rest
        return with_a_body_bounce(multiple_from_landing(aperture, body, s, terms))
            + super::chords::mirror_chains(aperture, s, wall.ior(), i, e, 2);
    }
    if hybrid {
        multiple_hybrid(aperture, body, s, terms, lit)
    } else {
        multiple_from_landing(aperture, body, s, terms).0
    }
}

/// The effective-albedo closure of one pit (module docs; [`super::Closure::EffectiveAlbedo`]), sr⁻¹.
pub(crate) fn pit_multiple_albedo(
    aperture: f64,
    wall: &Wall,
    lobe: &LobeAlbedo,
    i: Vec3,
    e: Vec3,
) -> f64 {
    let s = wall.specular();
    let body = (1.0 - s) * wall.albedo();
    let (lit, vis) = if s == 0.0 {
        (0.0, 0.0)
    } else {
        lobe_averages(aperture, lobe, i, e)
    };
    let albedos = (lit, vis, lobe.hemispherical());
    let closure = multiple_from_albedos(aperture, body, s, albedos);
    if wall.is_mirror() && s > 0.0 {
        return with_a_body_bounce(closure)
            + super::chords::mirror_chains(aperture, s, wall.ior(), i, e, 2);
    }
    closure.0
}

/// The hybrid closure split by bounce word (the classes of [`super::WORD_CLASSES`], light order),
/// sr⁻¹, for comparison with the path tracer's split: the landing closure gives a word of n letters
/// the product of its letters' factors (first `b h` or `s T(θi)`, last `b h` or `s T(θo)`, between
/// them `b h` or `s τ̄`) times `sin²Ψ / (4π h²)`; the pure-lobe words take the effective-albedo
/// factors (`s ⟨A⟩_lit(θi)`, `s ⟨A⟩_lit(θo)`, `s Ā h` between) times `sin²Ψ / (4π)`. The two
/// classes of longer words are the closure's sums less its words of two and three letters.
pub(crate) fn hybrid_words(
    aperture: f64,
    body: f64,
    s: f64,
    landing: (f64, f64, f64),
    lit: (f64, f64, f64),
) -> [f64; 14] {
    let mut out = [0.0; 14];
    let Some((h, sin2)) = orifice_factors(aperture) else {
        return out;
    };
    let (t_i, t_e, tau) = landing;
    let (a_i, a_e, a_bar) = lit;
    for (len, base) in [(2u32, 0usize), (3, 4)] {
        for k in 0..(1usize << len) {
            // class index k: the first letter is the most significant bit, 1 = lobe
            let letter = |j: u32| (k >> (len - 1 - j)) & 1 == 1;
            let pure = (0..len).all(letter);
            let mut v = if pure {
                sin2 / (4.0 * PI)
            } else {
                sin2 / (4.0 * PI * h * h)
            };
            for j in 0..len {
                let f = match (letter(j), pure, j) {
                    (false, _, _) => body * h,
                    (true, false, 0) => s * t_i,
                    (true, true, 0) => s * a_i,
                    (true, false, j) if j == len - 1 => s * t_e,
                    (true, true, j) if j == len - 1 => s * a_e,
                    (true, false, _) => s * tau,
                    (true, true, _) => s * a_bar * h,
                };
                v *= f;
            }
            out[base + k] = v;
        }
    }
    let with_body = with_a_body_bounce(multiple_from_landing(aperture, body, s, landing));
    let pure = (s * a_i) * (s * a_e) * sin2 / (4.0 * PI * (1.0 - s * a_bar * h));
    let short_body: f64 = (0..12).filter(|&k| k != 3 && k != 11).map(|k| out[k]).sum();
    out[12] = with_body - short_body;
    out[13] = pure - out[3] - out[11];
    out
}

/// The words of four and more bounces with a body bounce, sr⁻¹, by runs of consecutive lobe
/// reflections (MATH.md §8, "Runs of lobe reflections"): a word is `Lᵃ B (Lᵐ B)* Lᶜ`, and after a
/// body bounce the light irradiates the wall uniformly, so each run lands its own power: from an
/// end at θ, `Pₐ(θ)` (P₁ = T, P₂ = T₂ of the patterns, then the ratio q₃ per reflection), between
/// body bounces `τₘ` (τ₁ = τ̄, τ₂ = τ̄ ρ₂, then q₃). In units of `sin²Ψ / (4π h²)` the words with a
/// body bounce sum to `A_i A_e x / (1 − x g) − x`, with `x = b h`,
/// `A = 1 + s P₁ + s² P₂ / (1 − s q₃)` per end and `g = 1 + s τ₁ + s² τ₂ / (1 − s q₃)`; their
/// words of two and three letters are subtracted. `landing = (T(θi), T(θo), τ̄)`,
/// `twice = (T₂(θi), T₂(θo))`, `chains = (ρ₂, q₃)`. With `T₂ = T τ̄`, `ρ₂ = q₃ = τ̄` it is the
/// landing closure's (every reflection τ̄). Bounded: s q₃ ≤ s max A(μ) < 1.
pub(crate) fn longer_with_body(
    aperture: f64,
    body: f64,
    s: f64,
    (t_i, t_e, tau): (f64, f64, f64),
    (t2_i, t2_e): (f64, f64),
    (rho2, q3): (f64, f64),
) -> f64 {
    let Some((h, sin2)) = orifice_factors(aperture) else {
        return 0.0;
    };
    let x = body * h;
    let tail = 1.0 / (1.0 - s * q3);
    let (a1, c1) = (s * t_i, s * t_e);
    let (a2, c2) = (s * s * t2_i, s * s * t2_e);
    let (ends_i, ends_e) = (1.0 + a1 + a2 * tail, 1.0 + c1 + c2 * tail);
    let (y1, y2) = (s * tau, s * s * tau * rho2);
    let g = 1.0 + y1 + y2 * tail;
    let all = ends_i * ends_e * x / (1.0 - x * g) - x;
    // BB, BL, LB; BBB, BBL, BLB, BLL, LBB, LBL, LLB
    let short = x * x
        + x * c1
        + a1 * x
        + x * x * x
        + x * x * c1
        + x * y1 * x
        + x * c2
        + a1 * x * x
        + a1 * x * c1
        + a2 * x;
    ((all - short) * sin2 / (4.0 * PI * h * h)).max(0.0)
}

/// The hybrid closure ([`multiple_hybrid`], for `table`'s pit and a lobe of hemispherical albedo
/// `hemispherical`) in parts that are each computed on their own, so that the two-lobe closure can
/// replace some without subtracting them from the sum: the part with at least one body bounce and
/// the pure-lobe words `[L→L, L→L→L, four and more]`, `(ll, ll q, ll q²/(1 − q))` with
/// `q = s Ā sin²(Ψ/2)`, sr⁻¹; `i`, `e` unit, both above the horizon.
pub(crate) fn hybrid_parts(
    aperture: f64,
    body: f64,
    s: f64,
    table: &LandingTable,
    hemispherical: f64,
    i: Vec3,
    e: Vec3,
) -> (f64, [f64; 3]) {
    let Some((h, sin2)) = orifice_factors(aperture) else {
        return (0.0, [0.0; 3]);
    };
    let (ti, te) = (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
    let landing = (table.landing(ti), table.landing(te), table.intermediate());
    let with_body = with_a_body_bounce(multiple_from_landing(aperture, body, s, landing));
    let q = s * hemispherical * h;
    let ll = (s * table.reflected(ti)) * (s * table.reflected(te)) * sin2 / (4.0 * PI);
    (with_body, [ll, ll * q, ll * q * q / (1.0 - q)])
}

/// The exact one-body-bounce words `(L→B→e, B→L→e)` (MATH.md §8), sr⁻¹, for unit `i`, `e` in the
/// frame where the source's azimuth is 0 (both above the horizon). The lobe's first reflection
/// from i lands with the irradiance pattern E¹_i (the table's rays), and the body bounce shows the
/// viewer `b/(π² sin²Ψ cos θi cos θo) ∫ E¹_i V_e dA` with `V_e = (m·e)[visible from e]`, i.e.
/// `b s seen(θi, e) / (π cos θo)` per unit normal irradiance ([`LandingTable::seen`]). B→L→e is
/// L→B→e with i and e exchanged (reciprocity). Each word is at least 0: between the table's θ
/// nodes the patterns' interpolant can dip below 0 where little lands (sharp lobes in shallow
/// pits, α 0.02, Ψ ≤ 0.01 rad: −4e-5 to −1e-4 sr⁻¹, a negative multiple part; α 0.05, Ψ 30°:
/// −1.4e-4 of the BRDF), and a word is a non-negative integral.
pub(crate) fn one_body_bounce_words<const T: usize, const H: usize, const K: usize>(
    aperture: f64,
    body: f64,
    s: f64,
    table: &LandingGrid<T, H, K>,
    i: Vec3,
    e: Vec3,
) -> (f64, f64) {
    if orifice_factors(aperture).is_none() || body == 0.0 || s == 0.0 {
        return (0.0, 0.0);
    }
    let (ti, te) = (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
    // i seen from the frame where e has azimuth 0, at azimuth −Δφ (the pattern is symmetric
    // about its plane of incidence, so the sign does not matter)
    let e_perp = (e.x * e.x + e.y * e.y).sqrt();
    let i_from_e = if e_perp > 0.0 {
        let si = (1.0 - i.z * i.z).max(0.0).sqrt();
        Vec3::new(si * e.x / e_perp, si * e.y / e_perp, i.z)
    } else {
        i
    };
    (
        body * s / PI * table.seen(ti, e).max(0.0) / e.z,
        body * s / PI * table.seen(te, i_from_e).max(0.0) / i.z,
    )
}

/// The exact one-body-bounce words ([`one_body_bounce_words`]) less what the landing closure puts
/// in them, `b s T(θ) sin²Ψ / (4π h)` each (it spreads E¹ uniformly), sr⁻¹: symmetric in i, e and
/// zero with s (the matte model is untouched).
pub(crate) fn one_body_bounce_correction<const T: usize, const H: usize, const K: usize>(
    aperture: f64,
    body: f64,
    s: f64,
    table: &LandingGrid<T, H, K>,
    i: Vec3,
    e: Vec3,
) -> f64 {
    if orifice_factors(aperture).is_none() || body == 0.0 || s == 0.0 || i.z <= 0.0 || e.z <= 0.0 {
        return 0.0;
    }
    let (lb, bl) = one_body_bounce_words(aperture, body, s, table, i, e);
    lb + bl - one_body_bounce_closure(aperture, body, s, table, i, e)
}

/// What the landing closure puts in the one-body-bounce words, `b s (T(θi) + T(θo)) sin²Ψ / (4π h)`
/// ([`one_body_bounce_correction`]), sr⁻¹; 0 for a flat pit.
pub(crate) fn one_body_bounce_closure<const T: usize, const H: usize, const K: usize>(
    aperture: f64,
    body: f64,
    s: f64,
    table: &LandingGrid<T, H, K>,
    i: Vec3,
    e: Vec3,
) -> f64 {
    let Some((h, sin2)) = orifice_factors(aperture) else {
        return 0.0;
    };
    let (ti, te) = (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
    body * s * (table.landing(ti) + table.landing(te)) * sin2 / (4.0 * PI * h)
}

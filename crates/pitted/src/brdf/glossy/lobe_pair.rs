//! The pure-lobe two-bounce word L→L→e of a glossy pit (MATH.md §8, "The two-lobe word"), by a
//! deterministic cubature in which both lobes are resolved.
//!
//! Light from i is reflected by the lobe at p₁ (inward normal m₁) along the chord direction d,
//! lands at p₂ (normal m₂) and is reflected by the lobe there towards e. With R = 1, the chord
//! measure is `dA₁ dA₂ / 4 = dω(m₁) cos γ dω(d)` (γ the chord's angle to both normals) and the
//! word's BRDF is
//!
//! `f_LL = s² / (16 π sin²Ψ cos θi cos θo) ∫ dω(d) F(i·a) F(e·h₂) ∫ dω(m₁) D(m₁·a) D(m₂·h₂)
//!         G1(m₁·i) G1(cos γ)² G1(m₂·e) / cos γ`,
//!
//! over the chords from a lit cavity point to a cavity point that sees e, with `a = (i + d)/|i + d|`
//! and `h₂ = (e − d)/|e − d|`. Two facts of the sphere make it tractable:
//!
//! - `m₂ = R_d m₁`, the reflection of m₁ in the plane normal to d (the chord's ends are mirror
//!   images), an isometry. So `m₂·h₂ = m₁·b` with `b = R_d h₂ = (v + d)/|v + d|` and `m₂·e = m₁·v`,
//!   where `v = R_d e`, and the inner integral is the overlap of two GGX lobes about a and b on the
//!   sphere of m₁, over an intersection of five caps (lit from i; cavity; d leaving inwards; the
//!   landing point in the cavity; e visible from it), whose arcs are known in closed form.
//! - `v = R_d e` takes every direction twice (d and −d, `d = ±(e − v)/|e − v|`) with
//!   `dω(d) = dω(v) / (2 |e − v|)`, and the lobes meet (a = b) exactly where v = i: the mirror
//!   two-bounce chains are the chords parallel to i − e. So the outer integral is over v, by two
//!   polar rules balanced by multiple importance: about i with `tan(θ/2) = κ tan(q/2)`, κ = 2α,
//!   which spreads the lobes' overlap (width ~2.6α in θ) over the nodes whatever α, and about e,
//!   uniform in θ, where the Jacobian's 1/|e − v| sits. Each rule's frame is built from i and e
//!   (the cubature turns with them); the model averages the word and its reciprocal
//!   (i ↔ e), which makes it exactly reciprocal.
//!
//! The inner overlap `∫ D_a D_b g dω` is split between two warped rules (multiple importance, the
//! balance heuristic): with the GGX densities `p_a = D_a (m·a)`, `p_b = D_b (m·b)` (each integrates to
//! 1 in its own polar coordinates `tan θ = α tan q` about a or b, where `p dω = sin q cos q/π dq dφ`),
//! `∫ D_a D_b g = ∫ p_a r + ∫ p_b r` with the bounded `r = D_a D_b g / (p_a + p_b)`, so that a sharp
//! lobe is resolved wherever it sits.

use super::single::{cos_and_versine, fixed_nodes, CapsAbout, Half};
use super::wall::fresnel_dielectric;
use crate::geometry::Vec3;
use std::f64::consts::{FRAC_PI_2, PI};

/// Node counts of the two-lobe cubature: outer `(q, φ)` per polar rule over v, inner
/// `(q, φ per arc)` per half of the overlap over m₁.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PairRule {
    pub outer_q: usize,
    pub outer_phi: usize,
    pub inner_q: usize,
    pub inner_phi: usize,
}

/// The rule of the model: within 3.3e-3 of the word (median over 56 geometries; 90th percentile
/// 4.5e-2, where the word is a small part of the total) of a finer rule (48 × 64 outer and
/// 14 × 14 inner nodes).
pub(crate) const PAIR_RULE: PairRule = PairRule {
    outer_q: 16,
    outer_phi: 24,
    inner_q: 8,
    inner_phi: 8,
};

/// Outer nodes whose balance weight is below this are skipped (another rule carries that region).
const MIN_WEIGHT: f64 = 1e-3;

/// The reflection of `x` in the plane normal to the unit vector `d`.
#[inline]
fn reflect(x: Vec3, d: Vec3) -> Vec3 {
    x - d * (2.0 * x.dot(d))
}

/// A right-handed frame `(t₁, t₂)` normal to the unit `c` with t₁ towards `t` (else towards +z,
/// else any): built from the geometry alone, so that the cubature turns with the directions (a
/// rotation about the normal leaves its nodes where they were relative to i, e and the pit).
fn frame_towards(c: Vec3, t: Vec3) -> (Vec3, Vec3) {
    for t in [t, Vec3::Z] {
        // from the difference, which keeps the direction of a t within ~α of c (sharp lobes)
        let w = t - c;
        let p = w - c * w.dot(c);
        let n = p.norm();
        if n > 64.0 * f64::EPSILON {
            let t1 = p * (1.0 / n);
            return (t1, c.cross(t1));
        }
    }
    c.orthonormal_pair()
}

/// The word L→L→e of one pit of aperture Ψ (radians) per unit s², sr⁻¹ (module docs), for unit
/// `i`, `e` in the mega-scale frame (+z the normal; both above the horizon), GGX roughness
/// `alpha` > 0 and index `ior`, by `rule`.
pub(crate) fn lobe_lobe(
    aperture: f64,
    alpha: f64,
    ior: f64,
    i: Vec3,
    e: Vec3,
    rule: PairRule,
) -> f64 {
    let (ci, ce) = (i.z, e.z);
    if ci <= 0.0 || ce <= 0.0 || aperture <= 0.0 || alpha <= 0.0 {
        return 0.0;
    }
    let cv = cos_and_versine(aperture);
    let u = |w: Vec3| w * (2.0 * w.z) - Vec3::Z;
    let (u_i, u_e) = (u(i), u(e));
    let kappa = 2.0 * alpha;
    let a2 = alpha * alpha;
    let inv_a2 = 1.0 / a2;
    let inner_q: Vec<(f64, f64, f64, f64, f64)> = fixed_nodes(rule.inner_q)
        .iter()
        .map(|&(x, w)| {
            // q ∈ [0, π/2], tan θ = α tan q; the density's measure sin q cos q / π dq
            let q = FRAC_PI_2 * 0.5 * (x + 1.0);
            let (sq, cq) = q.sin_cos();
            let norm2 = cq * cq + a2 * sq * sq;
            let norm = norm2.sqrt();
            let (ct, st) = (cq / norm, alpha * sq / norm);
            // D(θ) = α² / (π (sin²θ + α² cos²θ)²) = norm⁴ / (π α²) in closed form: from cos θ
            // alone, 1 − cos²θ cancels to rounding once α² nears the machine epsilon
            (
                FRAC_PI_2 * 0.5 * w * sq * cq / PI,
                ct,
                st,
                norm2 * norm2 / (PI * a2),
                ct * norm2 * norm2,
            )
        })
        .collect();
    let inner_phi = fixed_nodes(rule.inner_phi);
    let mut arcs = Vec::with_capacity(12);
    // the chords of one v (both branches d = ±(e − v)/|e − v|), with dω(d) = dω(v) / (2|e − v|)
    let mut chords = |v: Vec3| -> f64 {
        let ev = e - v;
        let len = ev.norm();
        if len < 1e-300 {
            return 0.0;
        }
        let mut total = 0.0;
        for sign in [1.0, -1.0] {
            let d = ev * (sign / len);
            let (ad, bd) = (i + d, v + d);
            let (la, lb) = (ad.norm(), bd.norm());
            if la < 1e-12 || lb < 1e-12 {
                continue;
            }
            let (a, b) = (ad * (1.0 / la), bd * (1.0 / lb));
            let eh = ((1.0 - e.dot(d)) * 0.5).max(0.0).sqrt();
            let fres = fresnel_dielectric(i.dot(a), ior) * fresnel_dielectric(eh, ior);
            let caps = [
                Half::within(Vec3::Z, cv),
                Half::beyond(u_i, cv),
                Half::hemisphere(d),
                Half::within(reflect(Vec3::Z, d), cv),
                Half::beyond(reflect(u_e, d), cv),
            ];
            let mut inner = 0.0;
            // the two warped rules, about a (D_a the density's lobe) and about b
            for (centre, other) in [(a, b), (b, a)] {
                let (p1, p2) = frame_towards(centre, other);
                let about = CapsAbout::new(&caps, centre, p1, p2);
                for &(wq_in, ct_in, st_in, d_c, k1) in &inner_q {
                    about.arcs(ct_in, st_in, &mut arcs);
                    // r g with one division: with D_o = α² / (π α⁴ t²), t = sin²θ_o / α² + (m·o)²
                    // and sin θ_o = |m × o| (not from the cosine, which cancels for sharp
                    // lobes), r = D_c / (D_c (m·c) π α² t² + m·o) = D_c / (k1 t² + m·o), and
                    // G1(x) G1(y)² / y G1(z) = 16 x y z / ((x + √·)(y + √·)² (z + √·))
                    let at = |cf: f64, sf: f64| {
                        let m = centre * ct_in + (p1 * cf + p2 * sf) * st_in;
                        let (co, x, y, z) = (m.dot(other), m.dot(i), m.dot(d), m.dot(v));
                        if co <= 0.0 || x <= 0.0 || y <= 0.0 || z <= 0.0 {
                            return 0.0;
                        }
                        let (x, y, z) = (x.min(1.0), y.min(1.0), z.min(1.0));
                        let root = |c: f64| c + (c * c + a2 * (1.0 - c) * (1.0 + c)).sqrt();
                        let ry = root(y);
                        let mo = m.cross(other);
                        let sin2 = mo.dot(mo);
                        let t = sin2 * inv_a2 + co * co;
                        16.0 * d_c * x * y * z / ((k1 * t * t + co) * root(x) * ry * ry * root(z))
                    };
                    for &(f0, f1) in &arcs {
                        let (mid, halfw) = (0.5 * (f0 + f1), 0.5 * (f1 - f0));
                        let (sm, cm) = mid.sin_cos();
                        // the Gauss nodes in ± pairs about the arc's middle (addition theorem)
                        let n = inner_phi.len();
                        let mut sum = 0.0;
                        for (k, &(y, wy)) in inner_phi[n / 2..].iter().enumerate() {
                            if n % 2 == 1 && k == 0 {
                                sum += wy * at(cm, sm); // the middle node of an odd rule
                                continue;
                            }
                            let (sd, cd) = (halfw * y).sin_cos();
                            let (cc, ss, cs, sc) = (cm * cd, sm * sd, cm * sd, sm * cd);
                            sum += wy * (at(cc - ss, sc + cs) + at(cc + ss, sc - cs));
                        }
                        inner += wq_in * halfw * sum;
                    }
                }
            }
            total += fres * inner;
        }
        total / (2.0 * len)
    };
    // The outer integral over v by two polar rules, balanced (multiple importance): about i,
    // where the lobes meet, with `tan(θ/2) = κ tan(q/2)`, and about e uniform in θ (κ = 1; at v = e
    // every chord normal to e lands, with its 1/|e − v|). A rule about c with warp κ has the node
    // density `p_c(v) = κ / ((κ² cos²(θ/2) + sin²(θ/2)) 2π² sin θ)` per steradian. (Light grazing
    // a wall and scattered forwards, d ≈ −i or d ≈ e, makes two more spikes of width ~α; rules
    // about them doubled the cost and changed neither the median nor the 90th percentile of the
    // error over 56 test geometries, only words below ~1e-5 sr⁻¹ at grazing.)
    let centres = [(i, kappa), (e, 1.0)];
    let frames = [frame_towards(i, e), frame_towards(e, i)];
    let density = |v: Vec3| -> [f64; 2] {
        centres.map(|(c, k)| {
            let th = v.angle_to(c);
            let (sh, ch) = (0.5 * th).sin_cos();
            k / ((k * k * ch * ch + sh * sh) * 2.0 * PI * PI * th.sin())
        })
    };
    let outer_q = fixed_nodes(rule.outer_q);
    let dphi = 2.0 * PI / rule.outer_phi as f64;
    let mut total = 0.0;
    for (r, (&(c, k), &(t1, t2))) in centres.iter().zip(&frames).enumerate() {
        for &(x, wx) in outer_q.iter() {
            let q = 0.5 * PI * (x + 1.0);
            let (sh, ch) = (0.5 * q).sin_cos();
            let theta = 2.0 * (k * sh).atan2(ch);
            let dtheta = k / (ch * ch + k * k * sh * sh);
            let (st, ct) = theta.sin_cos();
            let w = 0.5 * PI * wx * dtheta * st * dphi;
            for n in 0..rule.outer_phi {
                let (sp, cp_) = (dphi * (n as f64 + 0.5)).sin_cos();
                let v = c * ct + (t1 * cp_ + t2 * sp) * st;
                let p = density(v);
                let sum: f64 = p.iter().sum();
                if p[r].is_finite() && sum.is_finite() && sum > 0.0 && p[r] > MIN_WEIGHT * sum {
                    total += w * chords(v) * p[r] / sum;
                }
            }
        }
    }
    let sp = aperture.sin();
    total / (16.0 * PI * sp * sp * ci * ce)
}

//! Exact single scattering of a glossy pit (MATH.md §8):
//! `f_single = 1 / (π sin²Ψ cos θi cos θo) · ∫_Ω f_wall(i, e; m) (m·i)(m·e) dω(m)`.
//!
//! The body part is `(1 − s)` times the matte pit's closed form ([`crate::brdf::single_scattering_factor`]).
//! In the lobe part the cosines cancel and `F(i·h)` is constant (h is fixed by i and e), leaving
//! `s F(i·h) / (4π sin²Ψ cos θi cos θo) · ∫_Ω D(m·h) G1(m·i) G1(m·e) dω(m)`.
//! That integral is done in polar coordinates (θ, φ) about h with the GGX change of variable
//! `tan θ = α tan q`, under which `D dω = sin q √(cos²q + α² sin²q) / π · 2 dq dφ / 2` is smooth and the
//! lobe's peak at m = h is spread evenly over q ∈ [0, π/2] whatever α. On each circle about h the
//! region Ω (an intersection of caps, MATH.md §2) is a union of arcs found in closed form; the
//! q-integral is split where a cap's circle becomes tangent to the circle about h (square-root
//! behaviour) and integrated by adaptive Gauss–Kronrod. α = 0 (mirror) is the limit in closed form:
//! the integral is 1 if h ∈ Ω and 0 otherwise.

use super::wall::{fresnel_dielectric, smith_g1, Wall};
use crate::brdf::{single_scattering_factor, Effects};
use crate::geometry::{relative_azimuth, Direction, Vec3};
use crate::quadrature::adaptive;
use std::f64::consts::{FRAC_PI_2, PI};

/// A constraint `m·a ≥ c` on unit normals m (a spherical cap; `a` unit).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Half {
    pub a: Vec3,
    pub c: f64,
}

/// The caps whose intersection is Ω(i, e) for aperture Ψ (MATH.md §2): the cap of normals K, the
/// lit cap `m·u_i ≥ −cos Ψ`, the visible cap `m·u_e ≥ −cos Ψ`, and the two attached-shadow
/// hemispheres `m·i ≥ 0`, `m·e ≥ 0` (implied by the others; kept so that the lobe's domain is explicit).
pub(crate) fn omega_caps(aperture: f64, i: Vec3, e: Vec3) -> [Half; 5] {
    let cp = if aperture == FRAC_PI_2 {
        0.0
    } else {
        aperture.cos()
    };
    let u = |d: Vec3| d * (2.0 * d.z) - Vec3::Z;
    [
        Half { a: Vec3::Z, c: cp },
        Half { a: u(i), c: -cp },
        Half { a: u(e), c: -cp },
        Half { a: i, c: 0.0 },
        Half { a: e, c: 0.0 },
    ]
}

/// The arcs (φ intervals, sorted, disjoint, within [0, 2π)) of the circle
/// `m(φ) = cos θ h + sin θ (cos φ b + sin φ c)` that lie in every cap of `caps`.
pub(crate) fn arcs_on_circle(
    caps: &[Half],
    h: Vec3,
    b: Vec3,
    c: Vec3,
    cos_t: f64,
    sin_t: f64,
    out: &mut Vec<(f64, f64)>,
) {
    out.clear();
    out.push((0.0, 2.0 * PI));
    let mut next: Vec<(f64, f64)> = Vec::with_capacity(4);
    for cap in caps {
        let (ab, ac) = (cap.a.dot(b), cap.a.dot(c));
        let amp = sin_t * ab.hypot(ac);
        let base = cos_t * cap.a.dot(h);
        // m·a = base + amp cos(φ − φa) ≥ c
        if amp <= 1e-300 {
            if base >= cap.c {
                continue; // the whole circle
            }
            out.clear();
            return;
        }
        let k = (cap.c - base) / amp;
        if k <= -1.0 {
            continue; // the whole circle
        }
        if k >= 1.0 {
            out.clear();
            return;
        }
        let w = k.acos();
        let center = ac.atan2(ab);
        let mut lo = (center - w).rem_euclid(2.0 * PI);
        let hi0 = lo + 2.0 * w;
        if lo >= 2.0 * PI {
            lo = 0.0;
        }
        // the arc as up to two pieces of [0, 2π)
        let pieces: [(f64, f64); 2] = if hi0 <= 2.0 * PI {
            [(lo, hi0), (0.0, 0.0)]
        } else {
            [(lo, 2.0 * PI), (0.0, hi0 - 2.0 * PI)]
        };
        next.clear();
        for &(x0, x1) in out.iter() {
            for &(p0, p1) in &pieces {
                let (l, r) = (x0.max(p0), x1.min(p1));
                if r > l {
                    next.push((l, r));
                }
            }
        }
        next.sort_by(|x, y| x.0.total_cmp(&y.0));
        std::mem::swap(out, &mut next);
        if out.is_empty() {
            return;
        }
    }
}

/// How the lobe's cubature is done.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Rule {
    /// Nested adaptive Gauss–Kronrod to this relative tolerance (the exact evaluator).
    Adaptive(f64),
    /// Fixed Gauss–Legendre rules, `(nodes per q segment, nodes per φ arc)`: smooth in the
    /// parameters (no adaptive decisions), for fitting by finite differences.
    Fixed(usize, usize),
}

/// `∫_Ω D(m·h) G1(m·i) G1(m·e) dω(m)` for unit `i`, `e` with `h = (i + e)/|i + e|`, roughness α, by
/// `rule`. For α = 0 the closed-form mirror limit `[h ∈ Ω]`.
pub(crate) fn lobe_integral(caps: &[Half], i: Vec3, e: Vec3, alpha: f64, rule: Rule) -> f64 {
    let h = (i + e).normalized();
    if alpha == 0.0 {
        return if caps.iter().all(|k| h.dot(k.a) >= k.c) {
            1.0
        } else {
            0.0
        };
    }
    let (b, c) = h.orthonormal_pair();
    // breakpoints: angles θ from h at which a cap's boundary circle touches the circle about h
    let mut breaks: Vec<f64> = vec![0.0, FRAC_PI_2];
    for k in caps {
        let d = h.angle_to(k.a);
        let r = k.c.clamp(-1.0, 1.0).acos();
        for t in [(d - r).abs(), d + r, 2.0 * PI - d - r] {
            if t > 0.0 && t < FRAC_PI_2 {
                // θ → q with tan θ = α tan q
                breaks.push((t.tan() / alpha).atan());
            }
        }
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|x, y| (*x - *y).abs() < 1e-15);
    let a2 = alpha * alpha;
    let mut arcs = Vec::with_capacity(4);
    let mut outer = |q: f64| -> f64 {
        let (sq, cq) = q.sin_cos();
        // θ from tan θ = α tan q, as (cos θ, sin θ) without the tangent's overflow near q = π/2
        let norm = (cq * cq + a2 * sq * sq).sqrt();
        let (cos_t, sin_t) = (cq / norm, alpha * sq / norm);
        arcs_on_circle(caps, h, b, c, cos_t, sin_t, &mut arcs);
        if arcs.is_empty() {
            return 0.0;
        }
        let mut inner_sum = 0.0;
        let mut g = |phi: f64| {
            let (sp, cp) = phi.sin_cos();
            let m = h * cos_t + (b * cp + c * sp) * sin_t;
            smith_g1(m.dot(i), alpha) * smith_g1(m.dot(e), alpha)
        };
        for &(p0, p1) in arcs.iter() {
            inner_sum += match rule {
                Rule::Adaptive(tol) => adaptive(&mut g, p0, p1, tol * 0.1),
                Rule::Fixed(_, n) => {
                    let (mid, half) = (0.5 * (p0 + p1), 0.5 * (p1 - p0));
                    fixed_nodes(n)
                        .iter()
                        .map(|&(x, w)| w * g(mid + half * x))
                        .sum::<f64>()
                        * half
                }
            };
        }
        // D dω = (2 sin q cos q / (2π cos θ)) dq dφ = sin q · norm / π dq dφ
        sq * norm / PI * inner_sum
    };
    let mut total = 0.0;
    for w in breaks.windows(2) {
        if w[1] > w[0] {
            total += match rule {
                Rule::Adaptive(tol) => adaptive(&mut outer, w[0], w[1], tol),
                Rule::Fixed(n, _) => {
                    // q = a + (b − a) u(t), u = t²(3 − 2t): smooths the square roots at both ends
                    let (a, len) = (w[0], w[1] - w[0]);
                    fixed_nodes(n)
                        .iter()
                        .map(|&(x, wt)| {
                            let t = 0.5 * (x + 1.0);
                            let u = t * t * (3.0 - 2.0 * t);
                            0.5 * wt * 6.0 * t * (1.0 - t) * outer(a + len * u)
                        })
                        .sum::<f64>()
                        * len
                }
            };
        }
    }
    total
}

/// Shared Gauss–Legendre nodes and weights.
type Nodes = std::sync::Arc<Vec<(f64, f64)>>;

/// Gauss–Legendre nodes on [−1, 1], cached per size.
fn fixed_nodes(n: usize) -> Nodes {
    use std::collections::HashMap;
    use std::sync::{Arc, Mutex, OnceLock};
    static CACHE: OnceLock<Mutex<HashMap<usize, Nodes>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    let mut map = cache.lock().unwrap_or_else(|p| p.into_inner());
    map.entry(n)
        .or_insert_with(|| Arc::new(crate::quadrature::gauss_legendre(n)))
        .clone()
}

/// The lobe part of one pit's single scattering without the weight s, sr⁻¹:
/// `F(i·h) / (4π sin²Ψ cos θi cos θo) · ∫_Ω D G1 G1 dω`. Vectors in any common frame (mega-scale
/// normal +z). Zero where a cosine vanishes (the lit and visible region then has measure zero).
pub(crate) fn pit_lobe_single(aperture: f64, wall: &Wall, i: Vec3, e: Vec3, rule: Rule) -> f64 {
    let (ci, co) = (i.z, e.z);
    if ci <= 0.0 || co <= 0.0 {
        return 0.0;
    }
    let caps = omega_caps(aperture, i, e);
    let h = (i + e).normalized();
    let f = fresnel_dielectric(i.dot(h), wall.ior());
    let s = aperture.sin();
    f * lobe_integral(&caps, i, e, wall.roughness(), rule) / (4.0 * PI * s * s * ci * co)
}

/// Exact single-scattering BRDF of one glossy pit (its orifice as the mega-scale element), sr⁻¹, for
/// aperture Ψ (radians), the wall, and the two directions; `tol` is the relative tolerance of the
/// lobe's cubature (1e-10 gives ~1e-10).
pub fn glossy_pit_single(
    aperture: f64,
    wall: &Wall,
    incident: &Direction,
    exitant: &Direction,
    tol: f64,
) -> f64 {
    glossy_pit_single_rule(aperture, wall, incident, exitant, Rule::Adaptive(tol))
}

/// [`glossy_pit_single`] with the lobe's cubature by `rule`.
pub(crate) fn glossy_pit_single_rule(
    aperture: f64,
    wall: &Wall,
    incident: &Direction,
    exitant: &Direction,
    rule: Rule,
) -> f64 {
    let s = wall.specular();
    let body = (1.0 - s)
        * wall.albedo()
        * single_scattering_factor(aperture, incident, exitant, Effects::default());
    if s == 0.0 {
        return body;
    }
    let (i, e) = frame(incident, exitant);
    body + s * pit_lobe_single(aperture, wall, i, e, rule)
}

/// The flat wall (the plane between pits, normal +z) as a BRDF, sr⁻¹.
pub fn flat_wall(wall: &Wall, incident: &Direction, exitant: &Direction) -> f64 {
    let (i, e) = frame(incident, exitant);
    if i.z <= 0.0 || e.z <= 0.0 {
        // the body keeps its value at the horizon, as the matte model does
        return (1.0 - wall.specular()) * wall.albedo() / PI;
    }
    wall.eval(Vec3::Z, i, e)
}

/// Below this cosine a direction is evaluated at it (the lit or visible region shrinks to nothing
/// at the horizon and its arcs become ill-conditioned): the value is continuous up to θ = 90° and
/// differs from the limit by O(1e-5) relative, as the matte [`crate::Exact`] does near grazing.
pub(crate) const GRAZING_COS: f64 = 1e-5;

/// Incident and exitant vectors in the frame with φi = 0, each raised to cos θ ≥ [`GRAZING_COS`].
pub(crate) fn frame(incident: &Direction, exitant: &Direction) -> (Vec3, Vec3) {
    let dphi = relative_azimuth(incident, exitant);
    let lift = |v: Vec3| {
        if v.z >= GRAZING_COS {
            return v;
        }
        let s = (1.0 - GRAZING_COS * GRAZING_COS).sqrt() / v.x.hypot(v.y);
        Vec3::new(v.x * s, v.y * s, GRAZING_COS)
    };
    (
        lift(incident.with_phi(0.0).vector()),
        lift(exitant.with_phi(dphi).vector()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixed rule used in fits against the adaptive cubature.
    #[test]
    fn fixed_rule_agrees_with_adaptive() {
        let mut worst: f64 = 0.0;
        for &alpha in &[0.02, 0.1, 0.4] {
            for &psi in &[30f64, 70.0, 90.0] {
                for &(ti, to, dp) in &[
                    (10f64, 20f64, 0f64),
                    (40.0, 35.0, 150.0),
                    (70.0, 60.0, 90.0),
                ] {
                    let (ti, to, dp) = (ti.to_radians(), to.to_radians(), dp.to_radians());
                    let i = Vec3::new(ti.sin(), 0.0, ti.cos());
                    let e = Vec3::new(to.sin() * dp.cos(), to.sin() * dp.sin(), to.cos());
                    let caps = omega_caps(psi.to_radians(), i, e);
                    let a = lobe_integral(&caps, i, e, alpha, Rule::Adaptive(1e-11));
                    let f = lobe_integral(&caps, i, e, alpha, Rule::Fixed(10, 12));
                    if a > 1e-12 {
                        worst = worst.max(((f - a) / a).abs());
                    }
                }
            }
        }
        assert!(worst < 1e-3, "worst relative difference {worst:.2e}");
        eprintln!("fixed rule: worst relative difference {worst:.2e}");
    }
}

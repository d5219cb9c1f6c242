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

use super::wall::{fresnel_dielectric, smith_g1_pair, Wall};
use crate::brdf::{single_scattering_factor, Effects};
use crate::geometry::{relative_azimuth, Direction, Vec3};
use crate::quadrature::adaptive_intervals;
use std::f64::consts::{FRAC_PI_2, PI};

/// A constraint `m·a ≥ c` on unit normals m (a spherical cap; `a` unit), with `w = 1 − |c|` given
/// to full relative precision: for a cap of angular radius r ≤ π/2 about `a` (c ≥ 0) the versine
/// `1 − cos r`, for one of radius π − r (c < 0, the complement of the cap of radius r about −a)
/// the same. The arcs and the containment tests work from `w`, not from `c`, whose `1 − c` a
/// shallow pit's Ψ² (cos Ψ) would lose to rounding.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Half {
    pub a: Vec3,
    pub c: f64,
    pub w: f64,
}

impl Half {
    /// `m·a ≥ 0`.
    pub(crate) fn hemisphere(a: Vec3) -> Half {
        Half { a, c: 0.0, w: 1.0 }
    }
    /// `m·a ≥ cos r` (within r of a), from `(cos r, 1 − cos r)` of [`cos_and_versine`].
    pub(crate) fn within(a: Vec3, (cos, vers): (f64, f64)) -> Half {
        Half { a, c: cos, w: vers }
    }
    /// `m·a ≥ −cos r` (farther than r from −a), from `(cos r, 1 − cos r)` of [`cos_and_versine`].
    pub(crate) fn beyond(a: Vec3, (cos, vers): (f64, f64)) -> Half {
        Half {
            a,
            c: -cos,
            w: vers,
        }
    }
    /// Whether unit `m` is in the cap, to a relative `1e-12` of the versine (with the rounding of
    /// `|m ∓ a|²` for caps of ~1e-6 rad): the versine of m's angle to a (or −a) is `|m ∓ a|²/2`,
    /// which keeps its precision where `1 − m·a` cancels.
    pub(crate) fn contains(&self, m: Vec3, slack: bool) -> bool {
        let tol = if slack {
            1e-12 * self.w + 1e-15 * self.w.sqrt()
        } else {
            0.0
        };
        if self.c >= 0.0 {
            let d = m - self.a;
            0.5 * d.dot(d) <= self.w + tol
        } else {
            let d = m + self.a;
            0.5 * d.dot(d) >= self.w - tol
        }
    }
}

/// `(cos r, 1 − cos r)` of an angle r ∈ [0, π/2], the versine as `2 sin²(r/2)` (exact 0 and 1 at
/// r = π/2).
pub(crate) fn cos_and_versine(r: f64) -> (f64, f64) {
    if r == FRAC_PI_2 {
        (0.0, 1.0)
    } else {
        let s = (0.5 * r).sin();
        (r.cos(), 2.0 * s * s)
    }
}

/// The caps whose intersection is Ω(i, e) for aperture Ψ (MATH.md §2): the cap of normals K, the
/// lit cap `m·u_i ≥ −cos Ψ`, the visible cap `m·u_e ≥ −cos Ψ`, and the two attached-shadow
/// hemispheres `m·i ≥ 0`, `m·e ≥ 0` (implied by the others; kept so that the lobe's domain is explicit).
pub(crate) fn omega_caps(aperture: f64, i: Vec3, e: Vec3) -> [Half; 5] {
    let cv = cos_and_versine(aperture);
    let u = |d: Vec3| d * (2.0 * d.z) - Vec3::Z;
    [
        Half::within(Vec3::Z, cv),
        Half::beyond(u(i), cv),
        Half::beyond(u(e), cv),
        Half::hemisphere(i),
        Half::hemisphere(e),
    ]
}

/// The most caps [`CapsAbout`] intersects.
const MAX_CAPS: usize = 5;

/// Caps seen from the frame (h, b, c), for the arcs (φ intervals, sorted, disjoint, within [0, 2π))
/// of the circles `m(φ) = cos θ h + sin θ (cos φ b + sin φ c)` that lie in every cap; what does not
/// depend on the circle's radius is computed once for all the circles about h.
pub(crate) struct CapsAbout {
    caps: [AboutCap; MAX_CAPS],
    len: usize,
}

/// One cap seen from h: the angle `d` from h to the centre of the small cap (a, or −a for a cap
/// with c < 0) by the sine and cosine of its half, its sine, the centre's azimuth about h, the
/// versine w, and whether the allowed set is the small cap (`inside`) or its complement.
#[derive(Clone, Copy, Default)]
struct AboutCap {
    /// `(sin(d/2), cos(d/2))`.
    half_d: (f64, f64),
    sin_d: f64,
    azimuth: f64,
    w: f64,
    inside: bool,
}

impl CapsAbout {
    pub(crate) fn new(caps: &[Half], h: Vec3, b: Vec3, c: Vec3) -> CapsAbout {
        let mut out = CapsAbout {
            caps: [AboutCap::default(); MAX_CAPS],
            len: caps.len().min(MAX_CAPS),
        };
        for (slot, cap) in out.caps.iter_mut().zip(caps) {
            let inside = cap.c >= 0.0;
            let a = if inside { cap.a } else { -cap.a };
            let (ab, ac) = (a.dot(b), a.dot(c));
            let sin_d = ab.hypot(ac);
            let d = sin_d.atan2(a.dot(h));
            *slot = AboutCap {
                half_d: (0.5 * d).sin_cos(),
                sin_d,
                azimuth: ac.atan2(ab),
                w: cap.w,
                inside,
            };
        }
        out
    }

    /// The arcs of the circle at angle θ from h (given by its cosine and sine) inside every cap.
    ///
    /// On that circle the versine of m's angle to a cap's centre is
    /// `2 sin²((θ − d)/2) + 2 sin θ sin d sin²(Δ/2)`, Δ the azimuth from the centre's (MATH.md §2's
    /// caps in versines), so the small cap holds `sin²(Δ/2) ≤ (w/2 − sin²((θ − d)/2)) / (sin θ
    /// sin d)`: no difference of cosines near 1, which lost a shallow pit's arcs (relative error
    /// ~1e-16/Ψ²) when this was `acos((c − cos θ cos d) / (sin θ sin d))`.
    pub(crate) fn arcs(&self, cos_t: f64, sin_t: f64, out: &mut Vec<(f64, f64)>) {
        out.clear();
        out.push((0.0, 2.0 * PI));
        // sin(θ/2) and cos(θ/2) from sin θ and cos θ, each from the half-angle formula where it
        // does not cancel, for sin((θ − d)/2) by the addition theorem
        let (sh_t, ch) = if cos_t >= 0.0 {
            let ch = (0.5 * (1.0 + cos_t)).sqrt();
            (0.5 * sin_t / ch, ch)
        } else {
            let sh = (0.5 * (1.0 - cos_t)).sqrt();
            (sh, 0.5 * sin_t / sh)
        };
        // n arcs of one circle intersect in at most n pieces, one more where [0, 2π) cuts one
        let mut next = [(0.0, 0.0); 2 * MAX_CAPS + 2];
        for cap in &self.caps[..self.len] {
            let amp = sin_t * cap.sin_d;
            let sh = sh_t * cap.half_d.1 - ch * cap.half_d.0;
            let room = 0.5 * cap.w - sh * sh;
            // the small cap's arc: none, all, or the half-width `half` about its azimuth
            let small = if amp <= 1e-300 {
                if room >= 0.0 {
                    Arc::All
                } else {
                    Arc::None
                }
            } else {
                let k = room / amp;
                if k <= 0.0 {
                    Arc::None
                } else if k >= 1.0 {
                    Arc::All
                } else if k >= 0.25 {
                    // cos w = 1 − 2k without cancellation here (|cos w| ≤ 1/2)
                    Arc::Half((1.0 - 2.0 * k).acos())
                } else {
                    Arc::Half(2.0 * k.sqrt().asin())
                }
            };
            let (center, w) = match (small, cap.inside) {
                (Arc::All, true) | (Arc::None, false) => continue, // the whole circle
                (Arc::None, true) | (Arc::All, false) => {
                    out.clear();
                    return;
                }
                (Arc::Half(w), true) => (cap.azimuth, w),
                (Arc::Half(w), false) => (cap.azimuth + PI, PI - w),
            };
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
            let mut n = 0;
            for &(x0, x1) in out.iter() {
                for &(p0, p1) in &pieces {
                    let (l, r) = (x0.max(p0), x1.min(p1));
                    if r > l && n < next.len() {
                        next[n] = (l, r);
                        n += 1;
                    }
                }
            }
            next[..n].sort_by(|x, y| x.0.total_cmp(&y.0));
            out.clear();
            out.extend_from_slice(&next[..n]);
            if out.is_empty() {
                return;
            }
        }
    }
}

/// A circle's part in a small cap.
#[derive(Clone, Copy)]
enum Arc {
    None,
    All,
    /// An arc of this half-width about the cap centre's azimuth.
    Half(f64),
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
        return if caps.iter().all(|k| k.contains(h, false)) {
            1.0
        } else {
            0.0
        };
    }
    let (b, c) = h.orthonormal_pair();
    // breakpoints: angles θ from h at which a cap's boundary circle touches the circle about h at a
    // point of ∂Ω (square-root behaviour of the arc length; tangencies outside the other caps
    // change nothing), and where the circle about h passes a corner of Ω (two cap circles crossing
    // inside every other cap: the arc's end point moves from one circle to the other, a kink)
    let mut breaks: Vec<f64> = vec![0.0, FRAC_PI_2];
    let mut push = |t: f64| {
        if t > 0.0 && t < FRAC_PI_2 {
            // θ → q with tan θ = α tan q
            breaks.push((t.tan() / alpha).atan());
        }
    };
    for (k, cap) in caps.iter().enumerate() {
        // the small cap's centre and radius (the boundary circle is the same)
        let a = if cap.c >= 0.0 { cap.a } else { -cap.a };
        let d = h.angle_to(a);
        let r = 2.0 * (0.5 * cap.w).sqrt().min(1.0).asin();
        let towards = a - h * a.dot(h);
        let len = towards.norm();
        if len < 1e-12 {
            push((d - r).abs()); // concentric: the whole circle enters or leaves at once
            continue;
        }
        let u = towards * (1.0 / len);
        for sigma in [d - r, d + r] {
            let m = h * sigma.cos() + u * sigma.sin();
            if inside_others(caps, m, k, k) {
                push(h.angle_to(m));
            }
        }
    }
    for (x, y) in corner_points(caps) {
        push(h.angle_to(x));
        push(h.angle_to(y));
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|x, y| (*x - *y).abs() < 1e-15);
    let a2 = alpha * alpha;
    // Absolute floors for the adaptive rule, from the fixed rule's estimate S of the integral
    // (~1e-4): an arc's inner integral need not be known better than 1e-2 tol S, nor a q segment
    // better than 1e-1 tol S. Without them a circle that barely enters Ω (an arc of 1e-10 rad
    // whose end points the arccosine knows to rounding only) drove the inner rule to its 2000
    // bisections at every outer node: minutes for one evaluation near the plane of incidence.
    let (inner_floor, outer_floor) = match rule {
        Rule::Adaptive(tol) => {
            let scale = lobe_integral(caps, i, e, alpha, crate::fitting::FIT_RULE);
            (1e-2 * tol * scale, 1e-1 * tol * scale)
        }
        Rule::Fixed(..) => (0.0, 0.0),
    };
    let mut arcs = Vec::with_capacity(2 * MAX_CAPS + 2);
    // the fixed rule's nodes, fetched once (the cache takes a lock)
    let (q_nodes, phi_nodes) = match rule {
        Rule::Fixed(n, m) => (fixed_nodes(n), fixed_nodes(m)),
        Rule::Adaptive(_) => (Nodes::Borrowed(&[]), Nodes::Borrowed(&[])),
    };
    let about = CapsAbout::new(caps, h, b, c);
    let (proj_i, proj_e) = (
        [h.dot(i), b.dot(i), c.dot(i)],
        [h.dot(e), b.dot(e), c.dot(e)],
    );
    let mut outer = |q: f64| -> f64 {
        let (sq, cq) = q.sin_cos();
        // θ from tan θ = α tan q, as (cos θ, sin θ) without the tangent's overflow near q = π/2
        let norm = (cq * cq + a2 * sq * sq).sqrt();
        let (cos_t, sin_t) = (cq / norm, alpha * sq / norm);
        about.arcs(cos_t, sin_t, &mut arcs);
        if arcs.is_empty() {
            return 0.0;
        }
        let mut inner_sum = 0.0;
        let (hi, he) = (cos_t * proj_i[0], cos_t * proj_e[0]);
        // G1(m·i) G1(m·e) at the azimuth φ given by (sin φ, cos φ)
        let g_at = |sp: f64, cp: f64| {
            // m = cos θ h + sin θ (cos φ b + sin φ c), dotted with i and e
            let (x, y) = (sin_t * cp, sin_t * sp);
            smith_g1_pair(
                hi + x * proj_i[1] + y * proj_i[2],
                he + x * proj_e[1] + y * proj_e[2],
                alpha,
            )
        };
        let mut g = |phi: f64| {
            let (sp, cp) = phi.sin_cos();
            g_at(sp, cp)
        };
        for &(p0, p1) in arcs.iter() {
            inner_sum += match rule {
                Rule::Adaptive(tol) => {
                    adaptive_intervals(&mut g, &[p0, p1], tol * 0.1, inner_floor, 2000)
                }
                Rule::Fixed(..) => {
                    // the nodes come in pairs ±x about the arc's middle: the sines and cosines
                    // of mid ± half·x by the addition theorem from those of mid and half·x
                    let (mid, half) = (0.5 * (p0 + p1), 0.5 * (p1 - p0));
                    let (sm, cm) = mid.sin_cos();
                    let n = phi_nodes.len();
                    let mut sum = 0.0;
                    for k in 0..n / 2 {
                        let (x, w_plus) = phi_nodes[n - 1 - k];
                        let w_minus = phi_nodes[k].1;
                        let (sd, cd) = (half * x).sin_cos();
                        let (a, b) = (sm * cd, cm * sd);
                        let (c, d) = (cm * cd, sm * sd);
                        sum += w_plus * g_at(a + b, c - d) + w_minus * g_at(a - b, c + d);
                    }
                    if n % 2 == 1 {
                        sum += phi_nodes[n / 2].1 * g_at(sm, cm);
                    }
                    sum * half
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
                Rule::Adaptive(tol) => {
                    adaptive_intervals(&mut outer, &[w[0], w[1]], tol, outer_floor, 2000)
                }
                Rule::Fixed(..) => {
                    // q = a + (b − a) u(t), u = t²(3 − 2t): smooths the square roots at both ends
                    let (a, len) = (w[0], w[1] - w[0]);
                    q_nodes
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

/// Whether `m` lies in every cap of `caps` other than those numbered `p` and `q` (with
/// [`Half::contains`]'s slack).
fn inside_others(caps: &[Half], m: Vec3, p: usize, q: usize) -> bool {
    caps.iter()
        .enumerate()
        .all(|(k, cap)| k == p || k == q || cap.contains(m, true))
}

/// The crossing points of the boundary circles of every pair of `caps` that lie in all the other
/// caps (the corners of their intersection), in pairs (a point repeated when only one is a corner).
fn corner_points(caps: &[Half]) -> Vec<(Vec3, Vec3)> {
    let mut out = Vec::new();
    for p in 0..caps.len() {
        for q in p + 1..caps.len() {
            let (a1, a2) = (caps[p].a, caps[q].a);
            let (c1, c2) = (caps[p].c, caps[q].c);
            let g = a1.dot(a2);
            let n = a1.cross(a2);
            let n2 = n.dot(n);
            if n2 < 1e-24 {
                continue; // the same or opposite poles: circles nested or apart, no crossing
            }
            // m = x a1 + y a2 + z n with m·a1 = c1, m·a2 = c2, |m| = 1
            let x = (c1 - c2 * g) / n2;
            let y = (c2 - c1 * g) / n2;
            let base = a1 * x + a2 * y;
            let z2 = (1.0 - base.dot(base)) / n2;
            if z2 < 0.0 {
                continue;
            }
            let z = z2.sqrt();
            let (m1, m2) = (base + n * z, base - n * z);
            match (inside_others(caps, m1, p, q), inside_others(caps, m2, p, q)) {
                (true, true) => out.push((m1, m2)),
                (true, false) => out.push((m1, m1)),
                (false, true) => out.push((m2, m2)),
                (false, false) => {}
            }
        }
    }
    out
}

/// Shared Gauss–Legendre nodes and weights.
pub(crate) type Nodes = std::borrow::Cow<'static, [(f64, f64)]>;

/// The most nodes per segment [`fixed_nodes`] caches.
const MAX_FIXED_NODES: usize = 64;

/// Gauss–Legendre nodes on [−1, 1] (ascending, so node k and node n − 1 − k are a ± pair),
/// computed once per size up to [`MAX_FIXED_NODES`] (no lock on the evaluation path).
pub(crate) fn fixed_nodes(n: usize) -> Nodes {
    use std::borrow::Cow;
    use std::sync::OnceLock;
    static CACHE: [OnceLock<Vec<(f64, f64)>>; MAX_FIXED_NODES + 1] =
        [const { OnceLock::new() }; MAX_FIXED_NODES + 1];
    match CACHE.get(n) {
        Some(cell) => Cow::Borrowed(cell.get_or_init(|| crate::quadrature::gauss_legendre(n))),
        None => Cow::Owned(crate::quadrature::gauss_legendre(n)),
    }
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
    // the attached-shadow hemispheres (caps 3, 4) are implied by the others
    f * lobe_integral(&caps[..3], i, e, wall.roughness(), rule) / (4.0 * PI * s * s * ci * co)
}

/// Exact single-scattering BRDF of one glossy pit (its orifice as the mega-scale element), sr⁻¹, for
/// aperture Ψ (radians; at least [`super::MIN_GLOSSY_APERTURE`] where the wall is glossy, below
/// which the rounding of the cubature's nodes, ~1e-16/Ψ of the value, passes 1e-10), the wall, and
/// the two directions; `tol` is the relative tolerance of the lobe's cubature (1e-10 gives ~1e-10).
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
                    let f = lobe_integral(&caps[..3], i, e, alpha, crate::fitting::FIT_RULE);
                    if a > 1e-12 {
                        worst = worst.max(((f - a) / a).abs());
                    }
                }
            }
        }
        assert!(worst < 3e-4, "worst relative difference {worst:.2e}");
        eprintln!("fixed rule: worst relative difference {worst:.2e}");
    }
}

#[cfg(test)]
mod scan {
    use super::*;

    /// The fixed rules against the adaptive cubature on 3000 geometries (5 roughnesses × 5 apertures
    /// × 120 direction pairs); errors relative to max(integral, 0.01), since the lobe integral is at
    /// most ~1 and tiny values are a negligible part of any BRDF. Release only (about 20 s):
    /// `PITTED_RULE_SCAN=1 cargo test --release -p pitted --lib rule_scan -- --nocapture`
    /// (`RULES="10,12 8,8"` picks the rules).
    #[test]
    fn rule_scan() {
        if std::env::var_os("PITTED_RULE_SCAN").is_none() {
            return;
        }
        let mut cases = Vec::new();
        for &alpha in &[0.01, 0.03, 0.1, 0.3, 0.8] {
            for &psi in &[10f64, 30.0, 50.0, 70.0, 90.0] {
                for a in 0..6 {
                    for b in 0..6 {
                        for c in 0..4 {
                            let (ti, to, dp) = (
                                (3.0 + 15.0 * a as f64).to_radians(),
                                (5.0 + 15.0 * b as f64).to_radians(),
                                (10.0 + 50.0 * c as f64).to_radians(),
                            );
                            let i = Vec3::new(ti.sin(), 0.0, ti.cos());
                            let e = Vec3::new(to.sin() * dp.cos(), to.sin() * dp.sin(), to.cos());
                            let caps = omega_caps(psi.to_radians(), i, e);
                            let ad = lobe_integral(&caps, i, e, alpha, Rule::Adaptive(1e-11));
                            cases.push((alpha, psi, a, b, c, i, e, caps, ad));
                        }
                    }
                }
            }
        }
        let rules: Vec<(usize, usize)> = std::env::var("RULES")
            .unwrap_or("10,12 8,8 6,6".into())
            .split(' ')
            .map(|x| {
                let v: Vec<usize> = x.split(',').map(|y| y.parse().unwrap()).collect();
                (v[0], v[1])
            })
            .collect();
        for &(n, m) in &rules {
            let mut worst: f64 = 0.0;
            let mut at = String::new();
            let mut errs = Vec::new();
            let t0 = std::time::Instant::now();
            for (alpha, psi, a, b, c, i, e, caps, ad) in &cases {
                let f = lobe_integral(&caps[..3], *i, *e, *alpha, Rule::Fixed(n, m));
                let r = ((f - ad) / ad.max(0.01)).abs();
                errs.push(r);
                if r > worst {
                    worst = r;
                    at = format!("a{alpha} psi{psi} {a} {b} {c}: {ad:.3e} {f:.3e}");
                }
            }
            let dt = t0.elapsed().as_secs_f64() / cases.len() as f64;
            errs.sort_by(f64::total_cmp);
            if (n, m) == (8, 8) {
                assert!(worst < 3e-4, "{worst}");
            }
            eprintln!(
                "({n},{m}): worst {worst:.2e} at {at}; p99 {:.1e} median {:.1e}; {:.2} us/eval",
                errs[errs.len() * 99 / 100],
                errs[errs.len() / 2],
                dt * 1e6
            );
        }
    }
}

//! The single-scattering integral by rings of colatitude, in scaled variables (MATH.md §9): the
//! evaluation that stays exact where the cap-intersection closed form cancels — near the horizon
//! (the lit or visible part of the cap of normals is a crescent of width ~cos θ along the rim),
//! near tangencies of the shadow circles, and for tiny apertures (everything carries sin²Ψ).
//!
//! With `m = (sin α cos β, sin α sin β, cos α)` and the distance from the rim measured in units of
//! the aperture, `u = 1 − α/Ψ ∈ [0, 1]`, every condition on a ring (lit, seen, or facing a direction
//! when the cast shadow or interposition is switched off) is an arc of azimuth centred on the
//! direction's azimuth, `|β − φ_d| < A_d(u)`, with `cos A_d = Y_d(u)` computed without cancellation:
//!
//! ```text
//! shadow:  Y = [sr(1 − u/2) sr(u/2) − κ² cos α] / (κ sin θ sr(1 − u)),   κ = cos θ / sin Ψ
//! facing:  Y = −κ cos α / (sin θ sr(1 − u)),                            sr(t) = sin(tΨ)/sin Ψ
//! ```
//!
//! The azimuthal integral of `(m·i)(m·e)/(cos θi cos θo) = (cos α + sr(1−u) tan θi cos β / …)(…)`
//! over the arcs is a trigonometric polynomial done in closed form; the integral over u is adaptive
//! Gauss–Kronrod, split where a ring becomes tangent to a boundary circle (square-root behaviour,
//! removed by a cosine change of variable) and where two boundary circles cross (a kink).
//! The result is `∫_Ω (m·i)(m·e) dω / (sin²Ψ cos θi cos θo)` directly: no difference of large
//! numbers, no underflow of sin²Ψ.

use crate::quadrature::adaptive_intervals;
use crate::Vec3;
use std::f64::consts::PI;

/// Relative tolerance of the u-integral (the result is then accurate to a few 1e-14).
const TOLERANCE: f64 = 1e-13;

/// Absolute error, in units of sin²Ψ, below which the u-integral is not refined. The total BRDF is
/// at least the interreflection term `ρ² sin²Ψ / (4π (1 − ρ sin²(Ψ/2)))`, i.e. `π sin²Ψ ρ / 4` in
/// the units of the reduced integral, so this floor is ~1e-17 of the total (for ρ ≳ 1e-4; below,
/// the single part dominates and the relative tolerance governs). It matters only where the
/// reduced integral is itself tiny (forward scattering with both directions near grazing, a
/// sliver where the lit and the visible crescents' tips overlap).
const ABSOLUTE_FLOOR: f64 = 1e-17;
/// Most bisections of the u-panels (a typical edge evaluation needs 5 to 40).
const MAX_SPLITS: usize = 300;

/// Below this aperture (radians) `sin(tΨ)/sin Ψ` is evaluated by its series (it is then exact to
/// rounding and immune to underflow).
const SERIES_APERTURE: f64 = 1e-4;

/// The aperture with the values every ring needs.
#[derive(Clone, Copy)]
pub(crate) struct Aperture {
    pub psi: f64,
    pub sin: f64,
    pub cos: f64,
    /// sin²(Ψ/2).
    pub half_sin2: f64,
}

impl Aperture {
    /// `sin(tΨ) / sin Ψ` for t ∈ [0, 1].
    #[inline]
    fn sr(&self, t: f64) -> f64 {
        if self.psi < SERIES_APERTURE {
            let p2 = self.psi * self.psi;
            t * (1.0 + (1.0 - t * t) * p2 / 6.0 * (1.0 + (7.0 - 3.0 * t * t) * p2 / 60.0))
        } else {
            (t * self.psi).sin() / self.sin
        }
    }
}

/// One direction as the rings see it.
#[derive(Clone, Copy)]
pub(crate) struct Side {
    /// cos θ and sin θ.
    pub cos: f64,
    pub sin: f64,
    /// Azimuth of the direction relative to the source, radians (0 for the source).
    pub azimuth: f64,
    /// Whether its shadow (cast shadow or interposition) is modelled; otherwise only the attached
    /// condition `m·d ≥ 0`.
    pub shadow: bool,
}

/// A condition that cuts some ring of K.
#[derive(Clone, Copy)]
struct Condition {
    side: Side,
    /// κ = cos θ / sin Ψ.
    kappa: f64,
    /// u at which a ring is tangent to the boundary circle.
    tangent_u: f64,
    /// Pole and cosine of the radius of the boundary circle on the unit sphere.
    pole: Vec3,
    cos_radius: f64,
}

impl Condition {
    /// The condition of one side, or `None` when it holds on all of K (the boundary circle misses
    /// K: the shadow centre is at colatitude γ = π − 2θ ≥ 2Ψ).
    fn new(side: Side, ap: &Aperture) -> Option<Condition> {
        // γ/2 = 90° − θ, from the cosine and sine (accurate at grazing)
        let half_gamma = side.cos.atan2(side.sin);
        if half_gamma >= ap.psi {
            return None;
        }
        let g = 2.0 * half_gamma / ap.psi;
        let (sp, cp) = side.azimuth.sin_cos();
        let (tangent_u, pole, cos_radius) = if side.shadow {
            let (sg, cg) = (2.0 * half_gamma).sin_cos();
            (
                if g <= 1.0 { g } else { 2.0 - g },
                Vec3::new(-sg * cp, -sg * sp, cg),
                ap.cos,
            )
        } else {
            (
                1.0 - 0.5 * g,
                Vec3::new(side.sin * cp, side.sin * sp, side.cos),
                0.0,
            )
        };
        Some(Condition {
            side,
            kappa: side.cos / ap.sin,
            tangent_u,
            pole,
            cos_radius,
        })
    }

    /// Half-width of the allowed arc of azimuth on ring u, in [0, π].
    #[inline]
    fn half_width(&self, ring: &Ring) -> f64 {
        let (k, s) = (self.kappa, self.side.sin);
        let y = if self.side.shadow {
            (ring.sr_mid * ring.sr_half - k * k * ring.cos_alpha) / (k * s * ring.sr_alpha)
        } else {
            -k * ring.cos_alpha / (s * ring.sr_alpha)
        };
        if y >= 1.0 {
            0.0
        } else if y <= -1.0 {
            PI
        } else if y.is_nan() {
            // 0/0 only at a point where the boundary circle meets the pole: measure zero
            0.5 * PI
        } else {
            y.acos()
        }
    }
}

/// The values of one ring.
struct Ring {
    cos_alpha: f64,
    /// sr(1 − u) = sin α / sin Ψ, sr(1 − u/2), sr(u/2).
    sr_alpha: f64,
    sr_mid: f64,
    sr_half: f64,
}

/// `∫ (P + Q cos β)(P + Q' cos(β − Δφ)) dβ` over `[b0, b1]`, without cancellation even where both
/// factors vanish at the ends (the overlap of two crescents' tips, where the value is ~d³ times
/// terms ~d): with β = mid + x, `L(β) = L_m − c_L (1 − cos x) − s_L sin x` (likewise M), so
/// `∫_{−h}^{h} L M dx = 2h L_m M_m − (L_m c_M + M_m c_L) I₁ + c_L c_M I₂ + s_L s_M I₃` with
/// `I₁ = ∫(1 − cos x)`, `I₂ = ∫(1 − cos x)²`, `I₃ = ∫ sin²x`, each by its series where small.
#[inline]
fn piece(b0: f64, b1: f64, p: f64, q: f64, q2: f64, dphi: (f64, f64)) -> f64 {
    let (dphi, _) = dphi;
    let d = b1 - b0;
    if d <= 0.0 {
        return 0.0;
    }
    let h = 0.5 * d;
    let mid = 0.5 * (b0 + b1);
    let (sm, cm) = mid.sin_cos();
    let (sm2, cm2) = (mid - dphi).sin_cos();
    let (cl, sl) = (q * cm, q * sm);
    let (cmm, smm) = (q2 * cm2, q2 * sm2);
    let (lm, mm) = (p + cl, p + cmm);
    let i1 = 2.0 * x_minus_sin(h);
    let i3 = 0.5 * x_minus_sin(d);
    let i2 = one_minus_cos_squared(h);
    2.0 * h * lm * mm - (lm * cmm + mm * cl) * i1 + cl * cmm * i2 + sl * smm * i3
}

/// Taylor coefficients of `(x − sin x)/x³` in x²: `(−1)^k/(2k+3)!`.
const X_MINUS_SIN: [f64; 10] = [
    0.16666666666666666,
    -0.008333333333333333,
    0.0001984126984126984,
    -2.7557319223985893e-06,
    2.505210838544172e-08,
    -1.6059043836821613e-10,
    7.647163731819816e-13,
    -2.8114572543455206e-15,
    8.22063524662433e-18,
    -1.9572941063391263e-20,
];
/// Taylor coefficients of `(3h − 4 sin h + sin(2h)/2)/h⁵` in h²: `(−1)^k (4^{k+2} − 4)/(2k+5)!`.
const ONE_MINUS_COS_SQUARED: [f64; 11] = [
    0.1,
    -0.011904761904761904,
    0.0006944444444444445,
    -2.5553150553150554e-05,
    6.571360738027404e-07,
    -1.252605419272086e-08,
    1.8424041679177067e-10,
    -2.154957323550102e-12,
    2.05236379567223e-14,
    -1.6224266146676277e-16,
    1.081618516745786e-18,
];

/// A polynomial in `y` by Horner's rule.
#[inline]
fn horner(c: &[f64], y: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * y + k)
}

/// `x − sin x`, by its series below |x| = 1 (no cancellation; the series' truncation is below
/// 1e-19 relative there, and above it the difference loses at most a factor 6/x²).
#[inline]
fn x_minus_sin(x: f64) -> f64 {
    if x.abs() >= 1.0 {
        return x - x.sin();
    }
    let x2 = x * x;
    x * x2 * horner(&X_MINUS_SIN, x2)
}

/// `∫_{−h}^{h} (1 − cos x)² dx = 3h − 4 sin h + sin(2h)/2 = Σ_{n≥2} (−1)ⁿ (4ⁿ − 4) h^{2n+1}/(2n+1)!`,
/// by the series below h = 1.
#[inline]
fn one_minus_cos_squared(h: f64) -> f64 {
    if h >= 1.0 {
        return 3.0 * h - 4.0 * h.sin() + 0.5 * (2.0 * h).sin();
    }
    let h2 = h * h;
    h * h2 * h2 * horner(&ONE_MINUS_COS_SQUARED, h2)
}

/// Points where the boundary circles of two conditions cross, as values of u inside (0, 1).
///
/// The crossing points on the sphere locate them only to ~1e-16/Ψ in u, which is the whole width
/// of a crescent at cos θ ~ 1e-16 (or of its tip): each is then refined by bisection on the
/// arc-end equation `φa + sa·Aa(u) ≡ φb + sb·Ab(u) (mod 2π)`, whose half-widths are computed from u
/// without cancellation (the signs sa, sb say which ends meet there).
fn crossings(a: &Condition, b: &Condition, ap: &Aperture, out: &mut Vec<f64>) {
    let c12 = a.pole.dot(b.pole);
    let n = a.pole.cross(b.pole);
    let n2 = n.dot(n);
    if n2 < 1e-300 {
        return; // identical or opposite circles: no isolated crossing
    }
    let (t1, t2) = (a.cos_radius, b.cos_radius);
    let x = (t1 - t2 * c12) / n2;
    let y = (t2 - t1 * c12) / n2;
    let base = a.pole * x + b.pole * y;
    let l2 = (1.0 - base.dot(base)) / n2;
    if l2 < 0.0 {
        return;
    }
    let l = l2.sqrt();
    for m in [base + n * l, base - n * l] {
        let alpha = m.x.hypot(m.y).atan2(m.z);
        let u = 1.0 - alpha / ap.psi;
        let slack = 1e-6;
        if u > -slack && u < 1.0 + slack {
            let beta = m.y.atan2(m.x);
            let side = |c: &Condition| {
                if wrap(beta - c.side.azimuth) >= 0.0 {
                    1.0
                } else {
                    -1.0
                }
            };
            let (sa, sb) = (side(a), side(b));
            let h = |u: f64| {
                let r = ring(ap, u);
                wrap(
                    a.side.azimuth + sa * a.half_width(&r) - b.side.azimuth - sb * b.half_width(&r),
                )
            };
            let u = refine(&h, u.clamp(0.0, 1.0), ap.psi);
            if u > 0.0 && u < 1.0 {
                out.push(u);
            }
        }
    }
}

/// Crossings that hug an end of a panel, closer than a quadrature node would come: where two
/// thin crescents (or a crescent's tip and a boundary) overlap in a sliver of width ~κi·κo in u,
/// the crossing points on the sphere are lost to rounding. The arc-end equations are scanned at
/// geometrically spaced points towards both ends of every panel and each sign change bisected.
fn thin_crossings(a: &Condition, b: &Condition, ap: &Aperture, breaks: &mut Vec<f64>) {
    let panels: Vec<(f64, f64)> = breaks.windows(2).map(|w| (w[0], w[1])).collect();
    let widths = |u: f64| {
        let r = ring(ap, u);
        (a.half_width(&r), b.half_width(&r))
    };
    let ends = |sa: f64, sb: f64, (wa, wb): (f64, f64)| {
        wrap(a.side.azimuth + sa * wa - b.side.azimuth - sb * wb)
    };
    for (lo, hi) in panels {
        let w = hi - lo;
        if w <= 0.0 {
            continue;
        }
        let mut scan: Vec<f64> = Vec::with_capacity(40);
        for k in 1..=18 {
            let d = w * 10f64.powi(-k);
            scan.push(lo + d);
            scan.push(hi - d);
        }
        scan.push(lo + 0.5 * w);
        scan.retain(|u| *u > lo && *u < hi);
        scan.sort_by(f64::total_cmp);
        let values: Vec<(f64, f64)> = scan.iter().map(|&u| widths(u)).collect();
        for (sa, sb) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            for k in 1..scan.len() {
                let (h0, h1) = (ends(sa, sb, values[k - 1]), ends(sa, sb, values[k]));
                if h0.signum() == h1.signum() || (h0 - h1).abs() > 1.0 || h0 == 0.0 {
                    continue;
                }
                let (mut l, mut r) = (scan[k - 1], scan[k]);
                for _ in 0..200 {
                    let mid = 0.5 * (l + r);
                    if mid <= l || mid >= r {
                        break;
                    }
                    if ends(sa, sb, widths(mid)).signum() == h0.signum() {
                        l = mid;
                    } else {
                        r = mid;
                    }
                }
                breaks.push(0.5 * (l + r));
            }
        }
    }
}

/// An angle wrapped to (−π, π].
#[inline]
fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y == -PI {
        PI
    } else {
        y
    }
}

/// A zero of `h` near `u0` (within [0, 1]): a bracket grown geometrically from the precision of
/// `u0`, then bisection to the last bit; `u0` itself when no sign change is found within 1e-2.
fn refine(h: &dyn Fn(f64) -> f64, u0: f64, psi: f64) -> f64 {
    let h0 = h(u0);
    if h0 == 0.0 {
        return u0;
    }
    let mut delta = 1e-15 * (1.0 / psi).max(1.0);
    while delta < 1e-2 {
        for other in [u0 - delta, u0 + delta] {
            let other = other.clamp(0.0, 1.0);
            let ho = h(other);
            if ho.signum() != h0.signum() && ho.abs() < 1.0 {
                // ends of arcs meet, not a jump of the wrapped difference across ±π
                let (mut lo, mut hi) = if other < u0 { (other, u0) } else { (u0, other) };
                let s_lo = h(lo).signum();
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if h(mid).signum() == s_lo {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return 0.5 * (lo + hi);
            }
        }
        delta *= 4.0;
    }
    u0
}

/// The ring at distance `u` (in units of Ψ) from the rim.
#[inline]
fn ring(ap: &Aperture, u: f64) -> Ring {
    Ring {
        cos_alpha: (ap.psi * (1.0 - u)).cos(),
        sr_alpha: ap.sr(1.0 - u),
        sr_mid: ap.sr(1.0 - 0.5 * u),
        sr_half: ap.sr(0.5 * u),
    }
}

/// `∫_Ω (m·i)(m·e) dω / (sin²Ψ cos θi cos θo)` over the lit (or facing) and seen (or facing) part
/// of the cap of normals. `i` has azimuth 0, `e` azimuth Δφ ∈ [0, π].
pub(crate) fn reduced_single(ap: &Aperture, i: Side, e: Side) -> f64 {
    let (ci, si) = (i.cos, i.sin);
    let (co, so) = (e.cos, e.sin);
    let dphi = e.azimuth;
    let cos_dphi = dphi.cos();
    let conditions: Vec<Condition> = [Condition::new(i, ap), Condition::new(e, ap)]
        .into_iter()
        .flatten()
        .collect();
    if conditions.is_empty() {
        return full_cap(ap, ci, si, co, so, cos_dphi);
    }
    // A direction at the horizon (to rounding): its crescent is a line along the rim (MATH.md §9,
    // "The horizon limit").
    if let Some(v) = horizon_limit(ap, i, e).or_else(|| horizon_limit(ap, e, i)) {
        return v;
    }
    let (ki, ko) = (ci / ap.sin, co / ap.sin);
    let cond_i = Condition::new(i, ap);
    let cond_e = Condition::new(e, ap);
    let mut breaks = vec![0.0, 1.0];
    for c in &conditions {
        if c.tangent_u > 0.0 && c.tangent_u < 1.0 {
            breaks.push(c.tangent_u);
        }
    }
    if let (Some(a), Some(b)) = (&cond_i, &cond_e) {
        crossings(a, b, ap, &mut breaks);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        thin_crossings(a, b, ap, &mut breaks);
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let inner = |u: f64| -> f64 {
        let ring = ring(ap, u);
        if ring.sr_alpha == 0.0 {
            return 0.0; // the pole: a ring of no length (and 0/0 in Y for a circle through it)
        }
        let ai = cond_i.as_ref().map_or(PI, |c| c.half_width(&ring));
        let ae = cond_e.as_ref().map_or(PI, |c| c.half_width(&ring));
        if ai == 0.0 || ae == 0.0 {
            return 0.0;
        }
        let p = ring.cos_alpha;
        let q = ring.sr_alpha * si / ki;
        let q2 = ring.sr_alpha * so / ko;
        let d = (dphi, cos_dphi);
        let f = if ai >= PI && ae >= PI {
            2.0 * PI * p * p + PI * q * q2 * cos_dphi
        } else if ai >= PI {
            piece(dphi - ae, dphi + ae, p, q, q2, d)
        } else if ae >= PI {
            piece(-ai, ai, p, q, q2, d)
        } else {
            piece((-ai).max(dphi - ae), ai.min(dphi + ae), p, q, q2, d)
                + piece(
                    (-ai).max(dphi - 2.0 * PI - ae),
                    ai.min(dphi - 2.0 * PI + ae),
                    p,
                    q,
                    q2,
                    d,
                )
        };
        // (m·i)(m·e) ≥ 0 on lit, seen points (MATH.md §2): a negative arc integral is the
        // rounding residue of an empty or vanishing overlap (~1e-65 in forward scattering)
        ring.sr_alpha * f.max(0.0)
    };
    // Interval k of the breaks is mapped from x ∈ [k, k + 1] by u = u0 + (u1 − u0) sin²(πs/2):
    // square-root behaviour at either end becomes analytic.
    let n = breaks.len() - 1;
    let mut integrand = |x: f64| -> f64 {
        let k = (x.floor() as usize).min(n - 1);
        let s = x - k as f64;
        let (u0, u1) = (breaks[k], breaks[k + 1]);
        let width = u1 - u0;
        let (sh, ch) = (0.5 * PI * s).sin_cos();
        let u = if s <= 0.5 {
            u0 + width * sh * sh
        } else {
            u1 - width * ch * ch
        };
        inner(u) * width * PI * sh * ch
    };
    let xs: Vec<f64> = (0..=n).map(|k| k as f64).collect();
    let integral = adaptive_intervals(
        &mut integrand,
        &xs,
        TOLERANCE,
        ABSOLUTE_FLOOR * ap.sin * ap.sin,
        MAX_SPLITS,
    );
    ap.psi / ap.sin * integral
}

/// The whole cap K in closed form (no condition cuts it): with `Z = ∫_K m_z² dω` and
/// `X = ∫_K m_x² dω`, `∫_K (m·i)(m·e) dω = cos θi cos θo Z + sin θi sin θo cos Δφ X`, and
/// `Z / sin²Ψ = 2π (1 + c + c²) / (3 (1 + c))`, `X / sin²Ψ = 2π sin²(Ψ/2) (2 + c) / (3 (1 + c))`.
fn full_cap(ap: &Aperture, ci: f64, si: f64, co: f64, so: f64, cos_dphi: f64) -> f64 {
    let c = ap.cos;
    let z = 2.0 * PI * (1.0 + c + c * c) / (3.0 * (1.0 + c));
    let x = 2.0 * PI * ap.half_sin2 * (2.0 + c) / (3.0 * (1.0 + c));
    z + x * (si / ci) * (so / co) * cos_dphi
}

/// Below this κ = cos θ / sin Ψ of a shadowed direction its lit (or visible) crescent is
/// treated as its limit, a line along the rim: the neglected terms are of relative order κ.
const HORIZON_KAPPA: f64 = 1e-13;
/// … provided the other direction's cosine is larger by this factor (the visible arc across the
/// crescent moves by O(cos θh / cos θo), and enters to second order, since m·e vanishes at its ends).
const HORIZON_RATIO: f64 = 1e-12;

/// The reduced integral in the limit where direction `h` (shadow modelled) reaches the horizon,
/// `cos θh → 0`, the other direction `o` fixed (MATH.md §9, "The horizon limit"):
///
/// ```text
/// 2 ∫ cos²(β − φh) (cos Ψ cos θo + sin Ψ sin θo cos(β − φo)) / cos θo dβ
/// ```
///
/// over the rim azimuths with `cos(β − φh) > 0` that `o` sees (`m·o ≥ 0` on the rim). `None` when
/// `h` is not that close to the horizon.
fn horizon_limit(ap: &Aperture, h: Side, o: Side) -> Option<f64> {
    if !h.shadow || h.cos > HORIZON_KAPPA * ap.sin || h.cos >= HORIZON_RATIO * o.cos {
        return None;
    }
    let delta = (o.azimuth - h.azimuth).abs();
    // relative azimuth of o in [0, π]
    let delta = if delta > PI { 2.0 * PI - delta } else { delta };
    let (co, so) = (o.cos, o.sin);
    // on the rim, m·o = sin Ψ sin θo cos(β − φo) + cos Ψ cos θo ≥ 0: |β − φo| ≤ A
    let y = -(ap.cos * co) / (ap.sin * so);
    let (p, q) = (ap.cos, ap.sin * so / co);
    let lit = 0.5 * PI;
    let sum = if y <= -1.0 {
        // the whole rim faces o: ∫_{−π/2}^{π/2} cos²β (p + q cos(β − Δ)) dβ
        0.5 * PI * p + 4.0 / 3.0 * q * delta.cos()
    } else if y >= 1.0 {
        0.0
    } else {
        let a = y.acos();
        horizon_piece((-lit).max(delta - a), lit.min(delta + a), p, q, delta)
            + horizon_piece(
                (-lit).max(delta - 2.0 * PI - a),
                lit.min(delta - 2.0 * PI + a),
                p,
                q,
                delta,
            )
    };
    Some(2.0 * sum.max(0.0))
}

/// `∫ cos²β (p + q cos(β − Δ)) dβ` over `[b0, b1]`, written with half-widths and mid-points:
/// `cos²β cos(β − Δ) = ½ cos(β − Δ) + ¼ (cos(3β − Δ) + cos(β + Δ))`.
fn horizon_piece(b0: f64, b1: f64, p: f64, q: f64, delta: f64) -> f64 {
    let d = b1 - b0;
    if d <= 0.0 {
        return 0.0;
    }
    let mid = 0.5 * (b0 + b1);
    let sh = (0.5 * d).sin();
    let square = 0.5 * d + 0.5 * (2.0 * mid).cos() * d.sin();
    let cubic = sh * (mid - delta).cos()
        + 0.5 * (3.0 * mid - delta).cos() * (1.5 * d).sin() / 3.0
        + 0.5 * (mid + delta).cos() * sh;
    p * square + q * cubic
}

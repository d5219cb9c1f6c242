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

/// Absolute error below which the u-integral is not refined: the reduced integral is π for the
/// flat plane and O(1) wherever it matters against the total BRDF; where it is itself tiny
/// (forward scattering with both directions near grazing, a sliver where the lit and the visible
/// crescents' tips overlap) its integrand is a rounding-level cancellation.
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

/// `∫ (P + Q cos β)(P' + Q' cos(β − Δφ)) dβ` over `[b0, b1]`, written without differences of
/// nearly equal sines.
#[inline]
fn piece(b0: f64, b1: f64, p: f64, q: f64, q2: f64, dphi: (f64, f64)) -> f64 {
    let (dphi, cos_dphi) = dphi;
    let d = b1 - b0;
    if d <= 0.0 {
        return 0.0;
    }
    let mid = 0.5 * (b0 + b1);
    let sh = (0.5 * d).sin();
    p * p * d
        + 2.0 * sh * p * (q2 * (mid - dphi).cos() + q * mid.cos())
        + q * q2 * 0.5 * (cos_dphi * d + (2.0 * mid - dphi).cos() * d.sin())
}

/// Points where the boundary circles of two conditions cross, as values of u inside (0, 1).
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
        if u > 0.0 && u < 1.0 {
            out.push(u);
        }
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
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let inner = |u: f64| -> f64 {
        let ring = Ring {
            cos_alpha: (ap.psi * (1.0 - u)).cos(),
            sr_alpha: ap.sr(1.0 - u),
            sr_mid: ap.sr(1.0 - 0.5 * u),
            sr_half: ap.sr(0.5 * u),
        };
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
        ring.sr_alpha * f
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
    let integral = adaptive_intervals(&mut integrand, &xs, TOLERANCE, ABSOLUTE_FLOOR, MAX_SPLITS);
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

//! Fast closed form of `∫_Ω (m·i)(m·e) dω` for `Ω = K ∖ (S_i ∪ S_e)`, the lit and visible cap of
//! normals of a pit (MATH.md §2–3), exploiting that the three caps K, S_i, S_e have the same angular
//! radius Ψ.
//!
//! It is the same mathematics as [`crate::spherical_caps`] (divergence theorem for the second moment,
//! Gauss–Bonnet for the area, inclusion–exclusion `Ω = K − K∩S_i − K∩S_e + K∩S_i∩S_e`), organised so
//! that each pair of circles is solved once and each arc is handled without a coordinate frame:
//! for equal radii the half-width h of the window of one circle inside the other cap satisfies
//! `cos h = cot Ψ tan(δ/2)` and the corner turning angle `τ = 2 asin(sin(δ/2) / sin Ψ)`, where δ is
//! the angle between the centres. About nine inverse trigonometric functions per evaluation.
//!
//! For small apertures the Gauss–Bonnet area loses `ε / Ψ²` relative precision; the callers use the
//! general routine (which switches to a triangle-fan area) below [`MIN_APERTURE`].

use crate::geometry::Vec3;
use std::f64::consts::{FRAC_PI_2, PI};

/// Apertures below this (radians) go to the general routine.
pub const MIN_APERTURE: f64 = 0.1;

/// Arcs shorter than this (radians of arc parameter) are rounding artefacts of tangencies and
/// triple points and are dropped; their contribution is below their length.
const NEGLIGIBLE: f64 = 1e-12;

#[derive(Clone, Copy)]
struct Circle {
    a: Vec3,
    ai: f64,
    ae: f64,
    /// `i × a` and `e × a`: `(a × w)·i = w·(i × a)` saves a cross product per arc end.
    ia: Vec3,
    ea: Vec3,
}

/// Solution of one pair of equal circles.
#[derive(Clone, Copy)]
enum PairSolution {
    Disjoint,
    Identical,
    Crossing(Crossing),
}

#[derive(Clone, Copy)]
struct Crossing {
    /// Half-width of the window (same on both circles for equal radii), radians, with its sine
    /// and cosine.
    h: f64,
    sh: f64,
    ch: f64,
    /// Turning angle of the boundary at either corner.
    tau: f64,
    /// Window centre directions (unit, in each circle's plane): on the first circle towards the
    /// second centre, and vice versa.
    v_first: Vec3,
    v_second: Vec3,
    /// `a × v` (unit) on each circle: the direction of increasing arc parameter at the window centre.
    u_first: Vec3,
    u_second: Vec3,
}

impl Crossing {
    /// Window centre and its counter-clockwise tangent on the circle `first` (true) or `second`.
    #[inline]
    fn frame(&self, first: bool) -> (Vec3, Vec3) {
        if first {
            (self.v_first, self.u_first)
        } else {
            (self.v_second, self.u_second)
        }
    }
}

fn solve_pair(k: &Circle, j: &Circle, sr: f64, cr: f64) -> PairSolution {
    let d = j.a - k.a;
    let sum = j.a + k.a;
    // sin(δ/2) from the chord and cos(δ/2) from the sum: each accurate where the other is not
    // (nearly identical and nearly antipodal centres: grazing and normal directions).
    let half = 0.5 * d.norm();
    let cos_half = 0.5 * sum.norm();
    if half == 0.0 {
        return PairSolution::Identical;
    }
    // disjoint iff δ/2 ≥ Ψ, compared in the better-conditioned function
    let disjoint = if half < cos_half {
        half >= sr
    } else {
        cos_half <= cr
    };
    if disjoint {
        return PairSolution::Disjoint;
    }
    let sin_d = 2.0 * half * cos_half;
    // tangent directions at each centre towards the other: (a_j − cos δ a_k) / sin δ, written
    // without cancellation on either side of δ = π/2
    let (v_first, v_second) = if half < cos_half {
        let one_minus_cos_d = 2.0 * half * half;
        (
            (d + k.a * one_minus_cos_d) * (1.0 / sin_d),
            (-d + j.a * one_minus_cos_d) * (1.0 / sin_d),
        )
    } else {
        let one_plus_cos_d = 2.0 * cos_half * cos_half;
        (
            (sum - k.a * one_plus_cos_d) * (1.0 / sin_d),
            (sum - j.a * one_plus_cos_d) * (1.0 / sin_d),
        )
    };
    let q = cr * half / cos_half; // cos r tan(δ/2)
    let s = ((sr - q) * (sr + q)).max(0.0).sqrt();
    // great circles cross at right angles to the line of centres: h = 90° exactly
    let h = if cr == 0.0 { FRAC_PI_2 } else { s.atan2(q) };
    let tau = 2.0 * (half / sr).min(1.0).asin();
    PairSolution::Crossing(Crossing {
        h,
        sh: s / sr,
        ch: q / sr,
        tau,
        v_first,
        v_second,
        u_first: k.a.cross(v_first),
        u_second: j.a.cross(v_second),
    })
}

/// One boundary arc: circle index, start and end unit vectors in the circle's plane, parameter
/// length, and the corner point at its end / start (for chaining).
#[derive(Clone, Copy)]
struct Arc {
    circle: usize,
    w0: Vec3,
    w1: Vec3,
    dt: f64,
}

struct Integrator {
    sr: f64,
    cr: f64,
    i: Vec3,
    e: Vec3,
    ie: f64,
}

impl Integrator {
    /// `∮ (m·i)(ν·e) ds` along one arc (ν outward conormal of the cap).
    #[inline]
    fn line(&self, c: &Circle, w0: Vec3, w1: Vec3, dt: f64) -> f64 {
        let (sr, cr) = (self.sr, self.cr);
        let (ai, ae) = (c.ai, c.ae);
        // ∫ w dt = a × (w0 − w1), dotted with i and e
        let dw = w0 - w1;
        let (big_wi, big_we) = (dw.dot(c.ia), dw.dot(c.ea));
        if cr == 0.0 {
            // hemispherical caps: only the −sin³r (W·i)(a·e) term survives
            return -sr * sr * sr * big_wi * ae;
        }
        let (i, e) = (self.i, self.e);
        let bracket = (w1.dot(i) * w1.dot(c.ea) + w1.dot(c.ia) * w1.dot(e))
            - (w0.dot(i) * w0.dot(c.ea) + w0.dot(c.ia) * w0.dot(e));
        let ww = 0.5 * dt * (self.ie - ai * ae) - 0.25 * bracket; // ∫ (w·i)(w·e) dt
        sr * (-cr * sr * dt * ai * ae + cr * cr * ai * big_we - sr * sr * big_wi * ae
            + sr * cr * ww)
    }

    /// `∫ (m·i)(m·e) dω` of the region with these boundary arcs (one boundary loop), Gauss–Bonnet
    /// corner turning from the pair solutions.
    fn region(&self, circles: &[Circle; 3], arcs: &[Arc], taus: &[[f64; 3]; 3]) -> f64 {
        // A region whose whole boundary is this short has area below perimeter²/4π: nothing. Its
        // corner angles would be noise (three circles through one point).
        let perimeter: f64 = arcs.iter().map(|a| a.dt).sum::<f64>() * self.sr;
        if perimeter < 1e-9 {
            return 0.0;
        }
        let mut line = 0.0;
        let mut turning = 0.0;
        for arc in arcs {
            line += self.line(&circles[arc.circle], arc.w0, arc.w1, arc.dt);
            turning += self.cr * arc.dt;
        }
        // Corners: the next arc starts where this one ends (for two arcs, the other one).
        if arcs.len() == 2 {
            if arcs[0].circle != arcs[1].circle {
                turning += 2.0 * taus[arcs[0].circle][arcs[1].circle];
            }
        } else {
            let point = |circle: usize, w: Vec3| circles[circle].a * self.cr + w * self.sr;
            let mut starts = [Vec3::Z; 3];
            for (n, arc) in arcs.iter().enumerate() {
                starts[n] = point(arc.circle, arc.w0);
            }
            for (n, arc) in arcs.iter().enumerate() {
                let end = point(arc.circle, arc.w1);
                let mut best = (f64::INFINITY, arc.circle);
                for (m, other) in arcs.iter().enumerate() {
                    if m != n {
                        let d = starts[m] - end;
                        let dist2 = d.dot(d);
                        if dist2 < best.0 {
                            best = (dist2, other.circle);
                        }
                    }
                }
                if best.1 != arc.circle {
                    turning += taus[arc.circle][best.1];
                }
            }
        }
        let area = (2.0 * PI - turning).max(0.0);
        (area * self.ie - line) / 3.0
    }
}

/// `∫ (m·i)(m·e) dω` over `K ∖ (S_i ∪ S_e)` for a pit of aperture `aperture` (radians, at least
/// [`MIN_APERTURE`]) and unit directions `i`, `e` with positive z.
pub fn lit_visible_integral(aperture: f64, i: Vec3, e: Vec3) -> f64 {
    let (sr, cr) = aperture.sin_cos();
    let cr = if aperture == PI / 2.0 { 0.0 } else { cr };
    lit_visible_integral_with(sr, cr, (0.5 * aperture).sin().powi(2), i, e)
}

/// [`lit_visible_integral`] from `sin Ψ`, `cos Ψ` (exactly 0 for Ψ = 90°) and `sin²(Ψ/2)`, for
/// callers that have them already.
pub fn lit_visible_integral_with(sr: f64, cr: f64, half_sin2: f64, i: Vec3, e: Vec3) -> f64 {
    let ie = i.dot(e);
    let integ = Integrator { sr, cr, i, e, ie };
    let mk = |a: Vec3| Circle {
        a,
        ai: a.dot(i),
        ae: a.dot(e),
        ia: i.cross(a),
        ea: e.cross(a),
    };
    let circles = [
        mk(Vec3::Z),
        mk((Vec3::Z - i * (2.0 * i.z)).normalized()),
        mk((Vec3::Z - e * (2.0 * e.z)).normalized()),
    ];
    // Whole cap K: |K| = 4π sin²(Ψ/2); ∮ over its circle: π sin²Ψ cos Ψ (i·e − 3 ci ce).
    let area_k = 4.0 * PI * half_sin2;
    let j_k = (area_k * ie - PI * sr * sr * cr * (ie - 3.0 * i.z * e.z)) / 3.0;

    let p01 = solve_pair(&circles[0], &circles[1], sr, cr);
    let p02 = solve_pair(&circles[0], &circles[2], sr, cr);
    let p12 = solve_pair(&circles[1], &circles[2], sr, cr);
    let mut taus = [[0.0; 3]; 3];
    for (a, b, p) in [(0, 1, &p01), (0, 2, &p02), (1, 2, &p12)] {
        if let PairSolution::Crossing(c) = p {
            taus[a][b] = c.tau;
            taus[b][a] = c.tau;
        }
    }

    let lens = |k: usize, j: usize, p: &PairSolution| -> f64 {
        match p {
            PairSolution::Disjoint => 0.0,
            PairSolution::Identical => j_k, // only K = S (θ = 90°), handled by the caller's limit
            PairSolution::Crossing(c) => {
                let (v0, u0) = c.frame(true);
                let (v1, u1) = c.frame(false);
                let (sh, ch) = (c.sh, c.ch);
                let arcs = [
                    Arc {
                        circle: k,
                        w0: v0 * ch - u0 * sh,
                        w1: v0 * ch + u0 * sh,
                        dt: 2.0 * c.h,
                    },
                    Arc {
                        circle: j,
                        w0: v1 * ch - u1 * sh,
                        w1: v1 * ch + u1 * sh,
                        dt: 2.0 * c.h,
                    },
                ];
                if c.h * 2.0 <= NEGLIGIBLE {
                    return 0.0;
                }
                integ.region(&circles, &arcs, &taus)
            }
        }
    };
    let j_ki = lens(0, 1, &p01);
    let j_ke = lens(0, 2, &p02);
    let j_kie = triple(&integ, &circles, &taus, [&p01, &p02, &p12], j_ki, j_ke);
    j_k - j_ki - j_ke + j_kie
}

/// `∫ (m·i)(m·e)` over K ∩ S_i ∩ S_e.
fn triple(
    integ: &Integrator,
    circles: &[Circle; 3],
    taus: &[[f64; 3]; 3],
    pairs: [&PairSolution; 3],
    j_ki: f64,
    j_ke: f64,
) -> f64 {
    use PairSolution::*;
    let [p01, p02, p12] = pairs;
    if matches!(p01, Disjoint) || matches!(p02, Disjoint) || matches!(p12, Disjoint) {
        return 0.0;
    }
    // identical caps count once
    if matches!(p12, Identical) {
        return j_ki;
    }
    if matches!(p01, Identical) {
        return j_ke;
    }
    if matches!(p02, Identical) {
        return j_ki;
    }
    let c = |p: &PairSolution| match p {
        Crossing(c) => *c,
        _ => unreachable!("handled above"),
    };
    let (c01, c02, c12) = (c(p01), c(p02), c(p12));
    // For circle k: the windows of the other two caps as (crossing, is-first-circle).
    let windows: [[(self::Crossing, bool); 2]; 3] = [
        [(c01, true), (c02, true)],
        [(c01, false), (c12, true)],
        [(c02, false), (c12, false)],
    ];
    let mut arcs = [Arc {
        circle: 0,
        w0: Vec3::Z,
        w1: Vec3::Z,
        dt: 0.0,
    }; 3];
    let mut count = 0;
    for (k, w) in windows.iter().enumerate() {
        let (ca, fa) = w[0];
        let (cb, fb) = w[1];
        let (va, ua) = ca.frame(fa);
        let (vb, ub) = cb.frame(fb);
        // angle of window b's centre from window a's centre, counter-clockwise about a_k
        let phi = ua.dot(vb).atan2(va.dot(vb));
        let (lo_a, hi_a) = (-ca.h, ca.h);
        let (lo_b, hi_b) = (phi - cb.h, phi + cb.h);
        // windows are at most π long, so their intersection is one interval (no wrap needed)
        let (lo, w0) = if lo_a >= lo_b {
            (lo_a, va * ca.ch - ua * ca.sh)
        } else {
            (lo_b, vb * cb.ch - ub * cb.sh)
        };
        let (hi, w1) = if hi_a <= hi_b {
            (hi_a, va * ca.ch + ua * ca.sh)
        } else {
            (hi_b, vb * cb.ch + ub * cb.sh)
        };
        if hi - lo > NEGLIGIBLE {
            arcs[count] = Arc {
                circle: k,
                w0,
                w1,
                dt: hi - lo,
            };
            count += 1;
        }
    }
    if count == 0 {
        return 0.0;
    }
    integ.region(circles, &arcs[..count], taus)
}

//! Exact moments of intersections of spherical caps (MATH.md §3).
//!
//! For a region Ω on the unit sphere that is the intersection of caps `{m : m·a_k ≥ cos r_k}` with
//! `0 < r_k ≤ π/2` (hence spherically convex), this module computes in closed form
//!
//! * the area |Ω| (Gauss–Bonnet, or for small caps a fan of spherical triangles plus circular
//!   segments, which avoids the `1 − cos r` cancellation of Gauss–Bonnet for tiny apertures),
//! * the first moment `∫_Ω m dω = −½ ∮ ν ds`,
//! * the second moment `∫_Ω m mᵀ dω = (|Ω| I − ∮ m νᵀ ds) / 3`,
//!
//! where ν is the outward conormal of the boundary. The boundary consists of arcs of the caps'
//! circles; on each arc the integrands are trigonometric polynomials of degree 2 in the arc parameter,
//! integrated exactly. Degenerate configurations (identical, nested, disjoint, tangent, complementary
//! caps) are decided by exact comparisons of angles, so results are continuous through them.

use crate::geometry::Vec3;
use std::f64::consts::PI;

/// A spherical cap `{m ∈ S² : m·center ≥ cos radius}` with angular radius in (0, π/2].
#[derive(Clone, Copy, Debug)]
pub struct Cap {
    center: Vec3,
    radius: f64,
    cos_r: f64,
    sin_r: f64,
    b: Vec3,
    c: Vec3,
}

impl Cap {
    /// A cap about the unit vector `center` with angular radius `radius` ∈ (0, π/2] (not checked:
    /// the callers construct caps from validated model parameters).
    pub fn new(center: Vec3, radius: f64) -> Cap {
        let center = center.normalized();
        let (b, c) = center.orthonormal_pair();
        let (sin_r, cos_r) = radius.sin_cos();
        // cos(π/2) is 6e-17, not 0; keep hemispheres exact.
        let cos_r = if radius == PI / 2.0 { 0.0 } else { cos_r };
        Cap {
            center,
            radius,
            cos_r,
            sin_r,
            b,
            c,
        }
    }
    /// The cap's centre (unit vector).
    pub fn center(&self) -> Vec3 {
        self.center
    }
    /// The cap's angular radius, radians.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// Whether `m` (unit) lies in the closed cap.
    pub fn contains(&self, m: Vec3) -> bool {
        m.dot(self.center) >= self.cos_r
    }
    #[inline]
    fn point(&self, cos_t: f64, sin_t: f64) -> Vec3 {
        self.center * self.cos_r + (self.b * cos_t + self.c * sin_t) * self.sin_r
    }
}

/// A symmetric 3×3 matrix stored as rows.
pub type Mat3 = [[f64; 3]; 3];

/// Area, first and second moments of a region of the unit sphere.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    /// Solid angle |Ω|, sr.
    pub area: f64,
    /// `∫_Ω m dω`.
    pub first: Vec3,
    /// `∫_Ω m mᵀ dω` (symmetric).
    pub second: Mat3,
}

impl Moments {
    /// `∫_Ω (m·x)(m·y) dω`.
    #[inline]
    pub fn bilinear(&self, x: Vec3, y: Vec3) -> f64 {
        let s = &self.second;
        let my = [
            s[0][0] * y.x + s[0][1] * y.y + s[0][2] * y.z,
            s[1][0] * y.x + s[1][1] * y.y + s[1][2] * y.z,
            s[2][0] * y.x + s[2][1] * y.y + s[2][2] * y.z,
        ];
        x.x * my[0] + x.y * my[1] + x.z * my[2]
    }
    /// `∫_Ω (m·x) dω`.
    #[inline]
    pub fn linear(&self, x: Vec3) -> f64 {
        self.first.dot(x)
    }
    /// `self + sign · other`, for inclusion–exclusion.
    pub fn add_scaled(&mut self, other: &Moments, sign: f64) {
        self.area += sign * other.area;
        self.first = self.first + other.first * sign;
        for r in 0..3 {
            for c in 0..3 {
                self.second[r][c] += sign * other.second[r][c];
            }
        }
    }
}

/// Caps with radius above this use Gauss–Bonnet for the area; at or below it, the fan of triangles
/// plus segments (accurate for small regions; needs chords shorter than π).
const SMALL_CAP: f64 = 1.0;

/// Signed area of the spherical triangle (a, b, c) (positive when counter-clockwise seen from
/// outside), by Van Oosterom & Strackee's formula, accurate for tiny triangles.
#[inline]
fn triangle_area(a: Vec3, b: Vec3, c: Vec3) -> f64 {
    let num = a.dot(b.cross(c));
    let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    2.0 * num.atan2(den)
}

/// Relation between two caps on their circles: the arc of circle `k` inside cap `j` is
/// `t ∈ [t_center − half_width, t_center + half_width]` in circle k's parametrisation.
#[derive(Clone, Copy)]
struct ArcWindow {
    t_center: f64,
    half_width: f64,
}

/// Pairwise relation of two caps after the containment/disjointness tests.
enum Pair {
    Disjoint,
    /// The first cap contains the second (so the first is redundant in an intersection).
    FirstContainsSecond,
    SecondContainsFirst,
    /// Circles cross (or touch): windows of each circle inside the other cap.
    Crossing {
        on_first: ArcWindow,
        on_second: ArcWindow,
    },
}

fn relate(k: &Cap, j: &Cap) -> Pair {
    let cross = k.center.cross(j.center);
    let sin_d = cross.norm();
    let delta = sin_d.atan2(k.center.dot(j.center));
    if delta >= k.radius + j.radius {
        return Pair::Disjoint;
    }
    if delta + j.radius <= k.radius {
        return Pair::FirstContainsSecond;
    }
    if delta + k.radius <= j.radius {
        return Pair::SecondContainsFirst;
    }
    // sin²(δ/2) from the chord, accurate for small δ.
    let half_chord = (j.center - k.center).norm() * 0.5;
    let one_minus_cos_d = 2.0 * half_chord * half_chord;
    // cos r_j − cos r_k without cancellation.
    let dcos = -2.0 * (0.5 * (j.radius + k.radius)).sin() * (0.5 * (j.radius - k.radius)).sin();
    // q: offset of the common chord from circle k's centre, towards j (see module docs).
    let q_k = (dcos + k.cos_r * one_minus_cos_d) / sin_d;
    let q_j = (-dcos + j.cos_r * one_minus_cos_d) / sin_d;
    // Distance of the two crossing points from the plane of the centres: one number for both circles,
    // so both agree on whether they cross.
    let s2 = (k.sin_r - q_k) * (k.sin_r + q_k);
    let s = s2.max(0.0).sqrt();
    let on_first = ArcWindow {
        t_center: j.center.dot(k.c).atan2(j.center.dot(k.b)),
        half_width: s.atan2(q_k),
    };
    // On circle j the crossing points are at the same distance s from the plane of the centres;
    // its in-plane offset is q_j, and its radius sin r_j, so s must be consistent: s² = sin²r_j − q_j².
    let s_j = {
        let s2j = (j.sin_r - q_j) * (j.sin_r + q_j);
        // use the mean of the two (they agree to rounding) but keep the crossing decision common
        if s2 <= 0.0 {
            0.0
        } else {
            s2j.max(0.0).sqrt()
        }
    };
    let on_second = ArcWindow {
        t_center: k.center.dot(j.c).atan2(k.center.dot(j.b)),
        half_width: s_j.atan2(q_j),
    };
    Pair::Crossing {
        on_first,
        on_second,
    }
}

const MAX_CAPS: usize = 4;

/// Moments of the intersection of the given caps (at most 4). An empty slice is not allowed.
pub fn intersection_moments(caps: &[Cap]) -> Moments {
    assert!(!caps.is_empty() && caps.len() <= MAX_CAPS);
    let n = caps.len();
    let mut active = [false; MAX_CAPS];
    active[..n].fill(true);
    // windows[k][j]: arc of circle k inside cap j (None: circle k entirely inside cap j or j inactive)
    let mut windows: [[Option<ArcWindow>; MAX_CAPS]; MAX_CAPS] = [[None; MAX_CAPS]; MAX_CAPS];
    for k in 0..n {
        for j in (k + 1)..n {
            if !active[k] || !active[j] {
                continue;
            }
            match relate(&caps[k], &caps[j]) {
                Pair::Disjoint => return Moments::default(),
                Pair::FirstContainsSecond => active[k] = false,
                Pair::SecondContainsFirst => active[j] = false,
                Pair::Crossing {
                    on_first,
                    on_second,
                } => {
                    windows[k][j] = Some(on_first);
                    windows[j][k] = Some(on_second);
                }
            }
        }
    }
    // A cap deactivated after its windows were set must not constrain others.
    let live: Vec<usize> = (0..n).filter(|&k| active[k]).collect();
    if live.len() == 1 {
        return full_cap_moments(&caps[live[0]]);
    }
    let small = live.iter().all(|&k| caps[k].radius <= SMALL_CAP);
    let origin = caps[live[0]].center;

    // Boundary arcs (cap index, t0, t1).
    let mut arcs: Vec<(usize, f64, f64)> = Vec::with_capacity(6);
    for &k in &live {
        // Interval set on circle k: start full, intersect with each window.
        let mut pieces = [(0.0f64, 0.0f64); 4];
        let mut count = 0usize;
        let mut full = true;
        for &j in &live {
            if j == k {
                continue;
            }
            let w = match windows[k][j] {
                Some(w) => w,
                None => continue,
            };
            if w.half_width >= PI {
                continue; // circle k entirely inside cap j
            }
            let (wlo, whi) = (w.t_center - w.half_width, w.t_center + w.half_width);
            if full {
                full = false;
                pieces[0] = (wlo, whi);
                count = 1;
                continue;
            }
            let mut next = [(0.0f64, 0.0f64); 4];
            let mut next_count = 0;
            for p in &pieces[..count] {
                for shift in [-2.0 * PI, 0.0, 2.0 * PI] {
                    let lo = p.0.max(wlo + shift);
                    let hi = p.1.min(whi + shift);
                    if hi > lo && next_count < 4 {
                        next[next_count] = (lo, hi);
                        next_count += 1;
                    }
                }
            }
            pieces = next;
            count = next_count;
            if count == 0 {
                break;
            }
        }
        if full {
            // Circle k lies inside every other cap: a whole-circle boundary loop.
            arcs.push((k, 0.0, 2.0 * PI));
            continue;
        }
        for p in &pieces[..count] {
            // Arcs shorter than this are rounding artefacts of tangencies and triple points
            // (e.g. three great circles through one pair of points); dropping them changes the
            // moments by less than their length.
            if (p.1 - p.0) * caps[k].sin_r > NEGLIGIBLE_ARC {
                arcs.push((k, p.0, p.1));
            }
        }
    }
    // A region whose whole boundary is shorter than this has area below perimeter²/4π, i.e.
    // nothing; its corner angles, though, would be noise (three circles through one point).
    let perimeter: f64 = arcs
        .iter()
        .map(|&(k, t0, t1)| (t1 - t0) * caps[k].sin_r)
        .sum();
    if arcs.is_empty() || perimeter < TINY_PERIMETER {
        return Moments::default();
    }
    let mut acc = Accumulator::default();
    let ends: Vec<(Vec3, Vec3)> = arcs
        .iter()
        .map(|&(k, t0, t1)| {
            let (s0, c0) = t0.sin_cos();
            let (s1, c1) = t1.sin_cos();
            (caps[k].point(c0, s0), caps[k].point(c1, s1))
        })
        .collect();
    for (idx, &(k, t0, t1)) in arcs.iter().enumerate() {
        let (start, end) = ends[idx];
        // The next arc along the boundary starts where this one ends.
        let next_cap = if t1 - t0 >= 2.0 * PI {
            None
        } else {
            let mut best = (f64::INFINITY, k);
            for (j, &(kj, _, _)) in arcs.iter().enumerate() {
                if j != idx {
                    let d = (ends[j].0 - end).norm();
                    if d < best.0 {
                        best = (d, kj);
                    }
                }
            }
            Some(&caps[best.1])
        };
        acc.arc(&caps[k], t0, t1, start, end, next_cap, small, origin);
    }
    acc.finish(small)
}

/// Arcs shorter than this (radians of great-circle length) are dropped.
const NEGLIGIBLE_ARC: f64 = 1e-12;
/// Regions with a shorter boundary (radians) are empty to rounding.
const TINY_PERIMETER: f64 = 1e-9;

/// Closed-form moments of a whole cap.
pub fn full_cap_moments(cap: &Cap) -> Moments {
    let mut acc = Accumulator::default();
    let p = cap.point(1.0, 0.0);
    acc.arc(
        cap,
        0.0,
        2.0 * PI,
        p,
        p,
        None,
        cap.radius <= SMALL_CAP,
        cap.center,
    );
    acc.finish(cap.radius <= SMALL_CAP)
}

#[derive(Default)]
struct Accumulator {
    /// Σ over arcs of ∫ ν ds.
    nu: Vec3,
    /// Σ over arcs of ∮ m νᵀ ds (row index: m component, column index: ν component).
    m_nu: Mat3,
    /// Gauss–Bonnet: Σ cos r Δt + Σ turning angles.
    turning: f64,
    /// Segment method: Σ sectors + polygon fan − centre triangles.
    small_area: f64,
    loops_gb: f64,
}

impl Accumulator {
    #[allow(clippy::too_many_arguments)]
    fn arc(
        &mut self,
        cap: &Cap,
        t0: f64,
        t1: f64,
        start: Vec3,
        end: Vec3,
        end_cap: Option<&Cap>,
        small: bool,
        origin: Vec3,
    ) {
        let dt = t1 - t0;
        let tm = 0.5 * (t0 + t1);
        let (s_h, _) = (0.5 * dt).sin_cos();
        let (s_m, c_m) = tm.sin_cos();
        let (s_dt, _) = dt.sin_cos();
        let (s_2m, c_2m) = (2.0 * tm).sin_cos();
        let whole = dt >= 2.0 * PI;
        // ∫ cos t dt, ∫ sin t dt, ∫ cos² t dt, ∫ sin² t dt, ∫ sin t cos t dt (exact zeros for a
        // whole circle, where sin 2π would leave rounding residue)
        let (ic, is, icc, iss, ics) = if whole {
            (0.0, 0.0, PI, PI, 0.0)
        } else {
            (
                2.0 * c_m * s_h,
                2.0 * s_m * s_h,
                0.5 * dt + 0.5 * c_2m * s_dt,
                0.5 * dt - 0.5 * c_2m * s_dt,
                0.5 * s_2m * s_dt,
            )
        };
        let (a, b, c) = (cap.center, cap.b, cap.c);
        let (cr, sr) = (cap.cos_r, cap.sin_r);
        let w = b * ic + c * is;
        // ∫ ν ds, ν = −sin r a + cos r w(t), ds = sin r dt
        self.nu = self.nu + (a * (-sr * dt) + w * cr) * sr;
        // ∫ m νᵀ ds = sr ∫ (cr a + sr w)(−sr a + cr w)ᵀ dt
        let av = [a.x, a.y, a.z];
        let wv = [w.x, w.y, w.z];
        let bv = [b.x, b.y, b.z];
        let cv = [c.x, c.y, c.z];
        for r in 0..3 {
            for col in 0..3 {
                let ww = icc * bv[r] * bv[col]
                    + ics * (bv[r] * cv[col] + cv[r] * bv[col])
                    + iss * cv[r] * cv[col];
                self.m_nu[r][col] += sr
                    * (-cr * sr * dt * av[r] * av[col] + cr * cr * av[r] * wv[col]
                        - sr * sr * wv[r] * av[col]
                        + sr * cr * ww);
            }
        }
        if small {
            let half = (0.5 * cap.radius).sin();
            let sector = 2.0 * half * half * dt;
            if whole {
                self.small_area += sector;
            } else {
                self.small_area +=
                    sector - triangle_area(a, start, end) + triangle_area(origin, start, end);
            }
        } else {
            self.turning += cr * dt;
            if let Some(j) = end_cap {
                let nu_k = (end * cr - a) * (1.0 / sr);
                let nu_j = (end * j.cos_r - j.center) * (1.0 / j.sin_r);
                self.turning += nu_k.cross(nu_j).norm().atan2(nu_k.dot(nu_j));
            }
        }
        if end_cap.is_none() {
            self.loops_gb += 1.0;
        }
    }

    fn finish(self, small: bool) -> Moments {
        let area = if small {
            self.small_area
        } else {
            // One boundary loop for a convex region (whole circles are counted as loops themselves).
            let loops = if self.loops_gb > 0.0 {
                self.loops_gb
            } else {
                1.0
            };
            2.0 * PI * loops - self.turning
        };
        let area = area.max(0.0);
        let first = self.nu * -0.5;
        // 3 ∫ m_r m_c = |Ω| δ_rc − ∮ m_c ν_r ds; symmetrise the rounding.
        let second: Mat3 = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                let delta = if r == c { area } else { 0.0 };
                (delta - 0.5 * (self.m_nu[c][r] + self.m_nu[r][c])) / 3.0
            })
        });
        Moments {
            area,
            first,
            second,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force moments by a fine midpoint rule in spherical coordinates about the z axis.
    fn brute(caps: &[Cap], n: usize) -> (f64, Vec3, f64) {
        let (mut area, mut first, mut zz) = (0.0, Vec3::default(), 0.0);
        let dth = PI / n as f64;
        let dph = 2.0 * PI / (2 * n) as f64;
        for it in 0..n {
            let th = (it as f64 + 0.5) * dth;
            for ip in 0..2 * n {
                let ph = (ip as f64 + 0.5) * dph;
                let m = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                if caps.iter().all(|c| c.contains(m)) {
                    let w = th.sin() * dth * dph;
                    area += w;
                    first = first + m * w;
                    zz += m.x * m.y * w;
                }
            }
        }
        (area, first, zz)
    }

    #[test]
    fn full_cap_closed_forms() {
        for r in [1e-4, 0.3, 1.0, 1.2, PI / 2.0] {
            let cap = Cap::new(Vec3::new(0.2, -0.3, 0.9).normalized(), r);
            let m = full_cap_moments(&cap);
            let area = 4.0 * PI * (0.5 * r).sin().powi(2);
            assert!(
                (m.area - area).abs() <= 1e-14 * area,
                "r={r}: {} vs {area}",
                m.area
            );
            let tr = m.second[0][0] + m.second[1][1] + m.second[2][2];
            assert!((tr - m.area).abs() <= 1e-13 * area);
            let f = cap.center() * (PI * r.sin() * r.sin());
            assert!((m.first - f).norm() <= 1e-13 * f.norm());
        }
    }

    #[test]
    fn two_and_three_caps_against_brute_force() {
        let cases = [
            vec![
                Cap::new(Vec3::Z, 1.2),
                Cap::new(Vec3::new(0.5, 0.0, 0.8).normalized(), 0.9),
            ],
            vec![
                Cap::new(Vec3::Z, 0.8),
                Cap::new(Vec3::new(0.5, 0.1, 0.8).normalized(), 0.8),
            ],
            vec![
                Cap::new(Vec3::Z, 1.3),
                Cap::new(Vec3::new(0.6, 0.1, 0.8).normalized(), 1.3),
                Cap::new(Vec3::new(-0.3, 0.5, 0.8).normalized(), 1.3),
            ],
            vec![
                Cap::new(Vec3::Z, 0.7),
                Cap::new(Vec3::new(0.6, 0.1, 0.8).normalized(), 0.7),
                Cap::new(Vec3::new(0.3, -0.5, 0.8).normalized(), 0.7),
            ],
            vec![
                Cap::new(Vec3::Z, PI / 2.0),
                Cap::new(Vec3::new(0.3, 0.0, -0.95).normalized(), PI / 2.0),
            ],
        ];
        for caps in cases {
            let m = intersection_moments(&caps);
            let (a, f, xy) = brute(&caps, 1500);
            assert!(
                (m.area - a).abs() < 2e-3 * a.max(1e-3),
                "area {} vs {a}",
                m.area
            );
            assert!((m.first - f).norm() < 2e-3 * f.norm().max(1e-3));
            assert!(
                (m.second[0][1] - xy).abs() < 2e-3 * a.max(1e-3),
                "{} {xy}",
                m.second[0][1]
            );
        }
    }

    #[test]
    fn degenerate_relations() {
        let k = Cap::new(Vec3::Z, PI / 2.0);
        // complementary hemispheres: empty
        let s = Cap::new(-Vec3::Z, PI / 2.0);
        assert_eq!(intersection_moments(&[k, s]).area, 0.0);
        // identical caps count once
        let a = Cap::new(Vec3::new(0.1, 0.2, 0.9).normalized(), 0.5);
        let m1 = intersection_moments(&[a, a, a]);
        let m0 = full_cap_moments(&a);
        assert!((m1.area - m0.area).abs() < 1e-15);
        // nested
        let inner = Cap::new(Vec3::new(0.1, 0.2, 0.9).normalized(), 0.2);
        let m2 = intersection_moments(&[a, inner]);
        assert!((m2.area - full_cap_moments(&inner).area).abs() < 1e-15);
    }
}

//! Brute-force reference for glossy pits: follows every bounce of the view path inside the cavity
//! (analytic ray–sphere intersections), with next-event estimation towards the source at each wall
//! hit and one-sample mixture sampling of the wall (cosine-weighted body, GGX visible normals for the
//! lobe), Russian roulette after three bounces. Shares nothing with the exact single-scattering
//! cubature or with the closed-form interreflection of the matte model. A second estimator splits
//! the multiple scattering by bounce word (which wall hits were body and which lobe bounces,
//! MATH.md §8), to find where a closure errs.

use super::wall::{ggx_between, sample_visible_normal, smith_g1, Wall};
use super::GlossySurface;
use crate::brdf::montecarlo::{check_samples, disc_point, frame_vectors, pick, MAX_SAMPLES};
use crate::brdf::{Brdf, BrdfValue};
use crate::error::{format_number, Error};
use crate::geometry::{sphere_exit, Direction, Vec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::{FRAC_PI_2, PI};

/// A path-traced estimate of a glossy surface's BRDF with the standard errors of its parts, sr⁻¹.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlossyEstimate {
    /// Single scattering (one wall hit; the flat plane between pits included, exactly).
    pub single: f64,
    /// Multiple scattering (two or more wall hits).
    pub multiple: f64,
    /// Standard error of `single`.
    pub single_stderr: f64,
    /// Standard error of `single + multiple`.
    pub total_stderr: f64,
}

/// Path-tracing evaluator of a [`GlossySurface`] with `samples` paths per evaluation and a fixed
/// `seed` (every evaluation restarts the generator from it).
#[derive(Clone, Debug)]
pub struct GlossyPathTrace {
    surface: GlossySurface,
    samples: u64,
    seed: u64,
    max_bounces: u32,
}

impl GlossyPathTrace {
    /// `samples` ≥ 2. With a lobe (s > 0) the roughness must be positive, since a mirror's lobe is
    /// a Dirac distribution that a point source cannot be connected to (use the exact model's mirror
    /// limit), and `samples` at least [`GlossyPathTrace::min_samples`] of it.
    pub fn new(surface: GlossySurface, samples: u64, seed: u64) -> Result<GlossyPathTrace, Error> {
        check_samples(samples)?;
        let wall = surface.wall();
        if wall.specular() > 0.0 && wall.is_mirror() {
            return Err(Error::out_of_range(
                "roughness",
                0.0,
                "(0, 1] for path tracing (a mirror lobe cannot meet a point source)",
            ));
        }
        if wall.specular() > 0.0 {
            let a2 = wall.roughness() * wall.roughness();
            if (MAX_SAMPLES as f64) * a2 < SHARP_LOBE_PATHS {
                return Err(Error::out_of_range(
                    "roughness",
                    wall.roughness(),
                    format!(
                        "[{}, 1] for path tracing (10⁹ paths at most resolve lobes of α ≥ \
                         √(10/10⁹); the exact method has no such limit)",
                        format_number(Self::min_roughness()),
                    ),
                ));
            }
            if (samples as f64) * a2 < SHARP_LOBE_PATHS {
                return Err(Error::out_of_range(
                    "samples",
                    samples as f64,
                    format!(
                        "[{}, {MAX_SAMPLES}] for path tracing at roughness {} (10/α²: fewer paths rarely meet \
                         the lobe's peak, and their standard error does not show it; the exact \
                         method has no such limit)",
                        format_number(Self::min_samples(wall.roughness())),
                        format_number(wall.roughness()),
                    ),
                ));
            }
        }
        Ok(GlossyPathTrace {
            surface,
            samples,
            seed,
            max_bounces: u32::MAX,
        })
    }
    /// The fewest paths that resolve a lobe of GGX roughness `roughness` > 0: `10/α²`. A wall's lobe
    /// peaks over normals within ~α of the half vector, which a path's connection to the source
    /// meets with a probability ~α²; with fewer than ~1/α² paths the estimate misses most of the
    /// peak while its sample standard error stays small (at α = 1e-6 and 10⁵ paths: 5 % low,
    /// 17 standard errors). At 10/α² the errors of 16 seeds spread as a normal's (measured at
    /// α = 0.01 and 10⁵ paths); at 0.3/α² one was −7.2 standard errors.
    pub fn min_samples(roughness: f64) -> f64 {
        SHARP_LOBE_PATHS / (roughness * roughness)
    }

    /// The sharpest lobe the tracer resolves within [`MAX_SAMPLES`] paths: `√(10/MAX_SAMPLES)` =
    /// 1e-4 (see [`GlossyPathTrace::min_samples`]).
    pub fn min_roughness() -> f64 {
        (SHARP_LOBE_PATHS / MAX_SAMPLES as f64).sqrt()
    }

    /// Only paths with at most `bounces` wall hits (1: single scattering only).
    pub fn with_max_bounces(mut self, bounces: u32) -> GlossyPathTrace {
        self.max_bounces = bounces.max(1);
        self
    }

    /// What every path of one estimate shares.
    fn view(&self, incident: &Direction, exitant: &Direction) -> View {
        let (i, e) = frame_vectors(incident, exitant);
        View {
            wall: *self.surface.wall(),
            i,
            e,
            max_bounces: self.max_bounces,
        }
    }

    /// The estimate with its parts and standard errors.
    pub fn estimate(&self, incident: &Direction, exitant: &Direction) -> GlossyEstimate {
        // A source exactly at the horizon lights no wall point a path can reach (cos θi = 6e-17:
        // the estimate was 0 ± 0 where the exact model gives 820 sr⁻¹ at θi 90°, θo 89.99°);
        // by reciprocity the view then runs from it instead, as the matte tracer's always does.
        let (incident, exitant) = if incident.theta() >= FRAC_PI_2 && exitant.theta() < FRAC_PI_2 {
            (exitant, incident)
        } else {
            (incident, exitant)
        };
        let view = self.view(incident, exitant);
        let (cov, i, e) = (self.surface.surface().coverage(), view.i, view.e);
        let flat = super::single::flat_wall(&view.wall, incident, exitant);
        let nodes = self.surface.surface().aperture_nodes();
        let mut rng = Pcg64Mcg::seed_from_u64(self.seed);
        let (mut s1, mut s2, mut t1, mut t2) = (0.0, 0.0, 0.0, 0.0);
        let ci = i.z;
        for _ in 0..self.samples {
            let aperture = nodes[pick(nodes, rng.random::<f64>())].0;
            let (s, m) = if ci > 0.0 && e.z > 0.0 {
                let (s, m) = trace(&mut rng, aperture, &view);
                (s / ci, m / ci)
            } else {
                (0.0, 0.0)
            };
            s1 += s;
            s2 += s * s;
            t1 += s + m;
            t2 += (s + m) * (s + m);
        }
        let n = self.samples as f64;
        let var = |a: f64, b: f64| ((b / n - (a / n) * (a / n)) * n / (n - 1.0)).max(0.0);
        let (ms, mt) = (s1 / n, t1 / n);
        GlossyEstimate {
            single: cov * ms + (1.0 - cov) * flat,
            multiple: cov * (mt - ms),
            single_stderr: cov * (var(s1, s2) / n).sqrt(),
            total_stderr: cov * (var(t1, t2) / n).sqrt(),
        }
    }
}

/// The wall, the source and view directions (unit vectors in the frame of the mega-scale normal)
/// and the most wall hits a path may have: what the paths of one estimate share.
#[derive(Clone, Copy)]
struct View {
    wall: Wall,
    i: Vec3,
    e: Vec3,
    max_bounces: u32,
}

/// One view path's (single, multiple) radiance per unit normal irradiance, for source direction
/// `i` and view direction `e` in the frame of the mega-scale normal.
fn trace(rng: &mut Pcg64Mcg, aperture: f64, view: &View) -> (f64, f64) {
    let View {
        wall,
        i,
        e,
        max_bounces,
    } = *view;
    let (center, mut p) = first_hit(rng, aperture, e);
    let mut wo = e;
    let mut beta = 1.0;
    let (mut single, mut multiple) = (0.0, 0.0);
    let (s, alpha) = (wall.specular(), wall.roughness());
    let p_lobe = lobe_probability(s, (1.0 - s) * wall.albedo());
    let mut depth = 0u32;
    loop {
        let m = (center - p).normalized();
        let cos_i = m.dot(i);
        if cos_i > 0.0 && sphere_exit(p, i, center).z > 0.0 {
            let direct = beta * wall.eval(m, i, wo) * cos_i;
            if depth == 0 {
                single += direct;
            } else {
                multiple += direct;
            }
        }
        depth += 1;
        if depth >= max_bounces || depth > 100_000 {
            break;
        }
        // sample the next direction from the mixture of the body and the lobe
        let lobe = rng.random::<f64>() < p_lobe;
        if lobe && m.dot(wo) <= 0.0 {
            break;
        }
        let wi = sample_direction(rng, m, wo, alpha, lobe);
        let (cwi, cwo) = (m.dot(wi), m.dot(wo));
        if cwi <= 0.0 || cwo <= 0.0 {
            break;
        }
        let pdf = mixture_pdf(m, wi, wo, alpha, p_lobe);
        if pdf <= 0.0 {
            break;
        }
        let Some(survived) = roulette(rng, depth, beta * (wall.eval(m, wi, wo) * cwi / pdf)) else {
            break;
        };
        beta = survived;
        let next = sphere_exit(p, wi, center);
        if next.z > 0.0 {
            break; // escaped through the orifice
        }
        p = next;
        wo = -wi;
    }
    (single, multiple)
}

/// `α² · samples` below which [`GlossyPathTrace::new`] refuses a lobe.
const SHARP_LOBE_PATHS: f64 = 10.0;

/// The density, per steradian, of [`sample_direction`]'s mixture at `wi` (the lobe chosen with
/// probability `p_lobe`) for the wall normal `m` and `wo`, both above the wall. The lobe's part is
/// the visible-normal density over the reflection's Jacobian, `G1(wo) D(h) / (4 m·wo)`, with D
/// from `m × h` so that a sharp lobe's weight `f/pdf` stays bounded (from the cosine alone, D at
/// α = 1e-10 was ~1e8 too small at the peak and weights reached 1e42).
fn mixture_pdf(m: Vec3, wi: Vec3, wo: Vec3, alpha: f64, p_lobe: f64) -> f64 {
    let (cwi, cwo) = (m.dot(wi), m.dot(wo));
    let mut pdf = (1.0 - p_lobe) * cwi / PI;
    if p_lobe > 0.0 {
        let h = (wi + wo).normalized();
        pdf += p_lobe * smith_g1(cwo, alpha) * ggx_between(m, h, alpha) / (4.0 * cwo);
    }
    pdf
}

/// The probability of sampling the lobe at a wall hit: the lobe's weight `s` against the body's
/// albedo `body`, kept within [0.05, 0.95] where both are present so that neither starves.
fn lobe_probability(s: f64, body: f64) -> f64 {
    if s == 0.0 {
        0.0
    } else if body == 0.0 {
        1.0
    } else {
        (s / (s + body)).clamp(0.05, 0.95)
    }
}

/// The start of a view path towards `e` in the pit of `aperture`: `(sphere centre, first wall
/// point)`, the point seen through a uniform point of the orifice disc.
fn first_hit(rng: &mut Pcg64Mcg, aperture: f64, e: Vec3) -> (Vec3, Vec3) {
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    let (x, y) = disc_point(rng, aperture.sin());
    (center, sphere_exit(Vec3::new(x, y, 0.0), -e, center))
}

/// A direction from the wall point with normal `m` towards which the light arriving along `wo`'s
/// reverse is followed: `wo` reflected about a GGX visible normal of roughness `alpha` (`lobe`,
/// Heitz 2018), or cosine-weighted about `m`.
fn sample_direction(rng: &mut Pcg64Mcg, m: Vec3, wo: Vec3, alpha: f64, lobe: bool) -> Vec3 {
    let (b, c) = m.orthonormal_pair();
    if lobe {
        let lo = Vec3::new(wo.dot(b), wo.dot(c), wo.dot(m));
        let hl = sample_visible_normal(lo, alpha, [rng.random(), rng.random()]);
        let h = b * hl.x + c * hl.y + m * hl.z;
        h * (2.0 * wo.dot(h)) - wo
    } else {
        let r = rng.random::<f64>().sqrt();
        let phi = 2.0 * PI * rng.random::<f64>();
        b * (r * phi.cos()) + c * (r * phi.sin()) + m * (1.0 - r * r).max(0.0).sqrt()
    }
}

/// Russian roulette on the throughput `beta` after three bounces (`depth` ≥ 3): the surviving
/// throughput, reweighted, or `None` when the path ends.
fn roulette(rng: &mut Pcg64Mcg, depth: u32, beta: f64) -> Option<f64> {
    if depth < 3 {
        return Some(beta);
    }
    let q = beta.min(1.0);
    (rng.random::<f64>() < q).then(|| beta / q)
}

impl Brdf for GlossyPathTrace {
    fn name(&self) -> &'static str {
        "glossy-pathtrace"
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        let est = self.estimate(incident, exitant);
        let mut v = BrdfValue::from_parts(est.single, est.multiple);
        v.stderr = Some(est.total_stderr);
        v
    }
    fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), Error> {
        // the exact model's divergence at the horizon (the tracer divided by cos θi = 6e-17)
        crate::brdf::check_divergence(
            self.surface.surface(),
            incident,
            exitant,
            crate::brdf::Effects::default(),
        )?;
        crate::brdf::pathtrace::check_one_above_horizon(self.surface.surface(), incident, exitant)
    }
}

/// The bounce-word classes of [`GlossyPathTrace::estimate_by_word`], in light order (the first
/// letter is the first wall hit after the source, the last the one the viewer sees; B a body
/// bounce, L a lobe bounce): every word of two and three letters, then the longer words with and
/// without a body bounce.
pub const WORD_CLASSES: [&str; 14] = [
    "BB",
    "BL",
    "LB",
    "LL",
    "BBB",
    "BBL",
    "BLB",
    "BLL",
    "LBB",
    "LBL",
    "LLB",
    "LLL",
    "4+ with B",
    "4+ pure L",
];

/// The class (index into [`WORD_CLASSES`]) of a word of `len` letters whose bit k (light order)
/// is 1 for a lobe bounce; `None` for fewer than two letters (single scattering is no word class).
pub fn word_class(bits: u64, len: u32) -> Option<usize> {
    Some(match len {
        0 | 1 => return None,
        // two letters: BB, BL, LB, LL read as binary with the first letter most significant
        2 => (((bits & 1) << 1) | ((bits >> 1) & 1)) as usize,
        3 => 4 + (((bits & 1) << 2) | (bits & 2) | ((bits >> 2) & 1)) as usize,
        _ => {
            let all_lobe = len >= 64 || bits == (1u64 << len) - 1;
            if all_lobe {
                13
            } else {
                12
            }
        }
    })
}

/// A path-traced estimate of the multiple scattering split by bounce word (MATH.md §8), sr⁻¹:
/// `classes[k]` is the contribution of the words of class [`WORD_CLASSES`]`[k]`, with its standard
/// error; `multiple` their sum.
#[derive(Clone, Debug, PartialEq)]
pub struct WordEstimate {
    /// `(mean, standard error)` per class of [`WORD_CLASSES`].
    pub classes: Vec<(f64, f64)>,
    /// The multiple scattering in all (the sum of the classes).
    pub multiple: f64,
    /// Standard error of `multiple`.
    pub multiple_stderr: f64,
}

impl GlossyPathTrace {
    /// The multiple scattering split by bounce word: at every vertex one component (body or
    /// lobe) is picked with a fixed probability and sampled alone (weight `f_c cos / (p_c pdf_c)`),
    /// and the next-event estimate towards the source is split into its body and lobe parts, so
    /// every class is estimated without bias, with its own standard error (MATH.md §8). The same
    /// seed as [`GlossyPathTrace::estimate`], but a different estimator: the two agree within
    /// their standard errors, not sample by sample.
    pub fn estimate_by_word(&self, incident: &Direction, exitant: &Direction) -> WordEstimate {
        let view = self.view(incident, exitant);
        let (cov, i, e) = (self.surface.surface().coverage(), view.i, view.e);
        let nodes = self.surface.surface().aperture_nodes();
        let mut rng = Pcg64Mcg::seed_from_u64(self.seed);
        let n_classes = WORD_CLASSES.len();
        let mut sums = vec![(0.0, 0.0); n_classes];
        let (mut t1, mut t2) = (0.0, 0.0);
        let mut path = vec![0.0; n_classes];
        for _ in 0..self.samples {
            path.iter_mut().for_each(|v| *v = 0.0);
            let aperture = nodes[pick(nodes, rng.random::<f64>())].0;
            if i.z > 0.0 && e.z > 0.0 {
                trace_words(&mut rng, aperture, &view, &mut path);
            }
            let mut total = 0.0;
            for (s, &v) in sums.iter_mut().zip(&path) {
                let v = v / i.z;
                s.0 += v;
                s.1 += v * v;
                total += v;
            }
            t1 += total;
            t2 += total * total;
        }
        let n = self.samples as f64;
        let stat = |a: f64, b: f64| {
            let var = ((b / n - (a / n) * (a / n)) * n / (n - 1.0)).max(0.0);
            (cov * a / n, cov * (var / n).sqrt())
        };
        let (multiple, multiple_stderr) = stat(t1, t2);
        WordEstimate {
            classes: sums.iter().map(|&(a, b)| stat(a, b)).collect(),
            multiple,
            multiple_stderr,
        }
    }
}

/// One view path's multiple-scattering radiance per unit normal irradiance, added per word class
/// into `out` (component-wise sampling; [`GlossyPathTrace::estimate_by_word`]).
fn trace_words(rng: &mut Pcg64Mcg, aperture: f64, view: &View, out: &mut [f64]) {
    let (wall, i, e) = (view.wall, view.i, view.e);
    let (s, alpha) = (wall.specular(), wall.roughness());
    let body = (1.0 - s) * wall.albedo();
    let p_lobe = lobe_probability(s, body);
    let (center, mut p) = first_hit(rng, aperture, e);
    let (mut wo, mut beta) = (e, 1.0);
    // the eye-order components of the vertices so far: bit k set for a lobe bounce at vertex k
    let mut eye_bits = 0u64;
    let mut depth = 0u32;
    loop {
        let m = (center - p).normalized();
        let cos_i = m.dot(i);
        if depth >= 1 && cos_i > 0.0 && sphere_exit(p, i, center).z > 0.0 && m.dot(wo) > 0.0 {
            // the vertex that sees the source is the first in light order: reverse the word
            let len = depth + 1;
            for (lobe, f) in [(false, body / PI), (true, s * wall.lobe(m, i, wo))] {
                if f > 0.0 {
                    let eye = eye_bits | (u64::from(lobe) << depth.min(63));
                    let bits = if len <= 64 {
                        eye.reverse_bits() >> (64 - len)
                    } else {
                        eye
                    };
                    if let Some(class) = word_class(bits, len) {
                        out[class] += beta * f * cos_i;
                    }
                }
            }
        }
        depth += 1;
        if depth >= view.max_bounces || depth > 100_000 {
            break;
        }
        let cwo = m.dot(wo);
        if cwo <= 0.0 {
            break;
        }
        let lobe = rng.random::<f64>() < p_lobe;
        let wi = sample_direction(rng, m, wo, alpha, lobe);
        let cwi = m.dot(wi);
        if cwi <= 0.0 {
            break;
        }
        if lobe {
            let pdf = mixture_pdf(m, wi, wo, alpha, 1.0);
            if pdf <= 0.0 {
                break;
            }
            beta *= s * wall.lobe(m, wi, wo) * cwi / (p_lobe * pdf);
            if depth <= 64 {
                eye_bits |= 1u64 << (depth - 1);
            }
        } else {
            beta *= body / (1.0 - p_lobe);
        }
        let Some(survived) = roulette(rng, depth, beta) else {
            break;
        };
        beta = survived;
        let next = sphere_exit(p, wi, center);
        if next.z > 0.0 {
            break;
        }
        p = next;
        wo = -wi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regression_the_mixture_density_of_a_sharp_lobe_keeps_its_peak() {
        // wall normal z, half vector tilted by t in closed form; wi is wo reflected about it. The
        // density is G1(wo) D(t) / (4 m·wo) with D = α²/(π(sin²t + α²cos²t)²) from sin t itself;
        // D from the cosine of t was ~1e8 too small at α = 1e-10
        let m = Vec3::new(0.0, 0.0, 1.0);
        let wo = Vec3::new(0.6, 0.0, 0.8);
        for &alpha in &[1e-10, 1e-9, 1e-7, 1e-3] {
            for &k in &[0.0, 0.5, 3.0] {
                let t: f64 = k * alpha;
                let h = Vec3::new(0.6 * t.sin(), 0.8 * t.sin(), t.cos());
                let wi = h * (2.0 * wo.dot(h)) - wo;
                let (s2, c2) = (t.sin().powi(2), t.cos().powi(2));
                let d = alpha * alpha / (PI * (s2 + alpha * alpha * c2).powi(2));
                let want = smith_g1(0.8, alpha) * d / (4.0 * 0.8);
                let got = mixture_pdf(m, wi, wo, alpha, 1.0);
                assert!(
                    (got - want).abs() <= 1e-5 * want,
                    "α {alpha}, θh {k}α: density {got:e}, closed form {want:e}"
                );
            }
        }
    }
}

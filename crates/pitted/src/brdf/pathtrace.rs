//! Brute-force reference: follows Lambertian bounces inside the cavity explicitly (cosine-weighted
//! sampling, Russian roulette on the albedo), with explicit ray–sphere tests for shadows and escape.
//! It uses none of the closed-form interreflection results.

use super::montecarlo::{check_samples, disc_point, frame_vectors, pick};
use super::{Brdf, BrdfValue};
use crate::error::Error;
use crate::geometry::{sphere_exit, Direction, Vec3};
use crate::surface::Surface;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::PI;

/// Path-tracing evaluator with `samples` paths per evaluation and a fixed `seed`.
#[derive(Clone, Debug)]
pub struct PathTrace {
    surface: Surface,
    samples: u64,
    seed: u64,
}

impl PathTrace {
    /// `samples` must be at least 2.
    pub fn new(surface: Surface, samples: u64, seed: u64) -> Result<PathTrace, Error> {
        check_samples(samples)?;
        Ok(PathTrace {
            surface,
            samples,
            seed,
        })
    }
}

/// One path's (single, multiple) radiance contributions per unit normal irradiance.
fn trace(rng: &mut Pcg64Mcg, aperture: f64, rho: f64, i: Vec3, e: Vec3) -> (f64, f64) {
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    let (x, y) = disc_point(rng, aperture.sin());
    // the view ray enters the cavity at the orifice point
    let mut p = sphere_exit(Vec3::new(x, y, 0.0), -e, center);
    let (mut single, mut multiple) = (0.0, 0.0);
    let mut depth = 0;
    loop {
        let m = (center - p).normalized();
        // direct light: lit iff the ray towards the source leaves the ball above the plane
        let cos_i = m.dot(i);
        if cos_i > 0.0 {
            let q = sphere_exit(p, i, center);
            if q.z > 0.0 {
                let direct = rho / PI * cos_i;
                if depth == 0 {
                    single += direct;
                } else {
                    multiple += direct;
                }
            }
        }
        // Russian roulette with survival probability ρ keeps the throughput at one.
        if depth >= 100_000 || rng.random::<f64>() >= rho {
            break;
        }
        // cosine-weighted bounce about m
        let (b, c) = m.orthonormal_pair();
        let r = rng.random::<f64>().sqrt();
        let phi = 2.0 * PI * rng.random::<f64>();
        let d = b * (r * phi.cos()) + c * (r * phi.sin()) + m * (1.0 - r * r).max(0.0).sqrt();
        let q = sphere_exit(p, d, center);
        if q.z > 0.0 {
            break; // escaped through the orifice
        }
        p = q;
        depth += 1;
    }
    (single, multiple)
}

impl Brdf for PathTrace {
    fn name(&self) -> &'static str {
        "pathtrace"
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        if self.domain(incident, exitant).is_err() {
            return BrdfValue::diverging();
        }
        let rho = self.surface.albedo();
        let cov = self.surface.coverage();
        // Reciprocity: sample along the more grazing direction (see MonteCarlo::eval).
        let (incident, exitant) = if incident.cos_theta() < exitant.cos_theta() {
            (exitant, incident)
        } else {
            (incident, exitant)
        };
        let (i, e) = frame_vectors(incident, exitant);
        let ci = i.z;
        let nodes = self.surface.aperture_nodes();
        let mut rng = Pcg64Mcg::seed_from_u64(self.seed);
        let (mut s1, mut s2, mut m1, mut t2) = (0.0, 0.0, 0.0, 0.0);
        for _ in 0..self.samples {
            let aperture = nodes[pick(nodes, rng.random::<f64>())].0;
            let (s, m) = trace(&mut rng, aperture, rho, i, e);
            let (s, m) = if ci > 0.0 {
                (s / ci, m / ci)
            } else {
                (0.0, 0.0)
            };
            s1 += s;
            m1 += m;
            s2 += s * s;
            t2 += (s + m) * (s + m);
        }
        let n = self.samples as f64;
        let (ms, mm) = (s1 / n, m1 / n);
        let mt = ms + mm;
        let var = ((t2 / n - mt * mt) * n / (n - 1.0)).max(0.0);
        let _ = s2;
        let mut v = BrdfValue::from_parts(cov * ms + (1.0 - cov) * rho / PI, cov * mm);
        v.stderr = Some(cov * (var / n).sqrt());
        v
    }
    fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), Error> {
        super::check_divergence(&self.surface, incident, exitant, super::Effects::default())?;
        check_one_above_horizon(&self.surface, incident, exitant)
    }
}

/// The path tracers' limit at the horizon: with both directions at θ = 90° (and Δφ = 180°, where
/// the value is finite) no path reaches a wall point both lit and seen, and the tracers printed
/// 0 ± 0 sr⁻¹ where the exact model's limit is 0.159 (matte, ρ 1). A surface without pits is
/// the plane's value, which the tracers give exactly.
pub(crate) fn check_one_above_horizon(
    surface: &Surface,
    incident: &Direction,
    exitant: &Direction,
) -> Result<(), Error> {
    use std::f64::consts::FRAC_PI_2;
    if surface.coverage() > 0.0 && incident.theta() >= FRAC_PI_2 && exitant.theta() >= FRAC_PI_2 {
        return Err(Error::invalid(
            "directions",
            "must have one above the horizon (θ < 90°) for path tracing: with both at 90° no \
             path reaches a wall point (the exact method gives the limit)",
        ));
    }
    Ok(())
}

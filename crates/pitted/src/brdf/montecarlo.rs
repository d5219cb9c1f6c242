//! The paper's Monte Carlo method (§4.1): sample the orifice as projected towards the viewer, follow
//! the view ray to the cavity wall, test the cast shadow exactly, add the analytic diffuse term.

use super::{Brdf, BrdfValue, Effects};
use crate::error::Error;
use crate::geometry::{relative_azimuth, Direction, Vec3};
use crate::pit::Pit;
use crate::surface::Surface;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::PI;

/// Monte Carlo evaluator with `samples` orifice samples per evaluation and a fixed `seed` (every
/// evaluation restarts the generator from it, so results are reproducible).
#[derive(Clone, Debug)]
pub struct MonteCarlo {
    surface: Surface,
    /// One pit per aperture node of `surface`, built (and validated) once.
    pits: Vec<Pit>,
    samples: u64,
    seed: u64,
    effects: Effects,
}

impl MonteCarlo {
    /// `samples` must be at least 2 (for a standard error).
    pub fn new(surface: Surface, samples: u64, seed: u64) -> Result<MonteCarlo, Error> {
        check_samples(samples)?;
        let rho = surface.albedo();
        let pits = surface
            .aperture_nodes()
            .iter()
            .map(|&(a, _)| Pit::new(rho, a))
            .collect::<Result<_, _>>()?;
        Ok(MonteCarlo {
            surface,
            pits,
            samples,
            seed,
            effects: Effects::default(),
        })
    }
    /// Switch effects off. Interposition cannot be switched off here (the method traces the view
    /// ray): that is an error naming `interposition`.
    pub fn with_effects(mut self, effects: Effects) -> Result<MonteCarlo, Error> {
        if !effects.interposition {
            return Err(Error::invalid(
                "interposition",
                "cannot be switched off for method montecarlo (it traces the view ray); use exact",
            ));
        }
        self.effects = effects;
        Ok(self)
    }
}

/// Picks the index of a weight table entry from a uniform variate.
pub(crate) fn pick(nodes: &[(f64, f64)], u: f64) -> usize {
    let mut acc = 0.0;
    for (k, n) in nodes.iter().enumerate() {
        acc += n.1;
        if u < acc {
            return k;
        }
    }
    nodes.len() - 1
}

/// The most samples per evaluation the Monte Carlo evaluators and path tracers take: a bound on
/// the work of one evaluation (10⁹ path-traced samples take minutes on two cores).
pub const MAX_SAMPLES: u64 = 1_000_000_000;

/// The path tracers' and Monte Carlo evaluators' sample count: at least 2, for a standard error,
/// and at most [`MAX_SAMPLES`].
pub(crate) fn check_samples(samples: u64) -> Result<(), Error> {
    if !(2..=MAX_SAMPLES).contains(&samples) {
        return Err(Error::out_of_range(
            "samples",
            samples as f64,
            format!("[2, {MAX_SAMPLES}] (the work of one evaluation grows with it)"),
        ));
    }
    Ok(())
}

/// A uniform point of the disc of radius `r`.
pub(crate) fn disc_point(rng: &mut Pcg64Mcg, r: f64) -> (f64, f64) {
    let rad = r * rng.random::<f64>().sqrt();
    let phi = 2.0 * PI * rng.random::<f64>();
    (rad * phi.cos(), rad * phi.sin())
}

/// Incident and exitant vectors in the frame with φi = 0.
pub(crate) fn frame_vectors(incident: &Direction, exitant: &Direction) -> (Vec3, Vec3) {
    let dphi = relative_azimuth(incident, exitant);
    (
        incident.with_phi(0.0).vector(),
        exitant.with_phi(dphi).vector(),
    )
}

impl Brdf for MonteCarlo {
    fn name(&self) -> &'static str {
        "montecarlo"
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        if self.domain(incident, exitant).is_err() {
            return BrdfValue::diverging();
        }
        let rho = self.surface.albedo();
        let cov = self.surface.coverage();
        // By reciprocity (MATH.md §4) the more grazing direction is made the sampled (view) one:
        // every sample then lands in its thin visible crescent instead of missing a thin lit one.
        let (incident, exitant) =
            if self.effects.cast_shadow && incident.cos_theta() < exitant.cos_theta() {
                (exitant, incident)
            } else {
                (incident, exitant)
            };
        let (i, e) = frame_vectors(incident, exitant);
        let nodes = self.surface.aperture_nodes();
        let pits = &self.pits;
        let ci = i.z;
        let mut rng = Pcg64Mcg::seed_from_u64(self.seed);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..self.samples {
            let pit = &pits[pick(nodes, rng.random::<f64>())];
            let (x, y) = disc_point(&mut rng, pit.orifice_radius());
            let m = pit.cavity_hit(x, y, e).expect("point inside the orifice");
            let lit = if self.effects.cast_shadow {
                pit.is_lit(m, i)
            } else {
                m.dot(i) >= 0.0
            };
            let v = if lit && ci > 0.0 {
                rho / PI * m.dot(i).max(0.0) / ci
            } else {
                0.0
            };
            sum += v;
            sum2 += v * v;
        }
        let n = self.samples as f64;
        let mean = sum / n;
        let var = ((sum2 / n - mean * mean) * n / (n - 1.0)).max(0.0);
        let multiple: f64 = if self.effects.interreflection {
            nodes
                .iter()
                .zip(pits)
                .map(|(nd, p)| nd.1 * p.multiple_scattering_brdf())
                .sum()
        } else {
            0.0
        };
        let single = cov * mean + (1.0 - cov) * rho / PI;
        let mut v = BrdfValue::from_parts(single, cov * multiple);
        v.stderr = Some(cov * (var / n).sqrt());
        v
    }
    fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), Error> {
        super::check_divergence(&self.surface, incident, exitant, self.effects)
    }
}

//! Images of pits with glossy walls (MATH.md §8's wall, §5's images): the radiance of a cavity point
//! is the wall's response to the source at that point (exact, shadowed) plus its response to the
//! light interreflected inside the cavity.
//!
//! # The interreflected light
//!
//! With matte walls every interreflection irradiates the cavity uniformly (the sphere property,
//! MATH.md §2), so the interreflected radiance is one number per pit. A glossy lobe breaks this:
//! what a wall point receives from the others depends on where the lobes of the other points send
//! their light, and the lobe at the point itself picks a direction out of that field (a shadowed
//! wall shows the glossy reflection of the lit one). No per-point closed form exists, and the core's
//! BRDF closure averages over the cavity, so it cannot say how the field varies from point to point.
//! Here the interreflected radiance of every sample is **path traced**: from the cavity point, in the
//! pit's unit sphere, directions are drawn from the one-sample mixture of the body (cosine) and the
//! lobe (GGX visible normals, Heitz 2018), chords are followed analytically to the next wall point,
//! the source is connected at every wall point (next-event estimation, exact shadow test), and
//! Russian roulette ends paths after three bounces. It is unbiased for every order.
//!
//! - Seeds are fixed: every sample's generator starts from a hash of the seed, the pixel and the
//!   sample, so images do not depend on threads, tiles or band sizes.
//! - Noise: `paths` paths per sample (default 1); the statistics report the standard error of the
//!   mean interreflected radiance over the orifice or the image, from the spread of the samples
//!   (conservative: that spread also holds the field's variation across the cavity).
//! - With s = 0 nothing is traced: the matte renderer runs unchanged (the uniform field of eq. 11).
//! - Colour: s and η are grey, ρ per albedo sample; one path carries a throughput per albedo sample.
//! - A mirror (α = 0) is refused: under a point source its highlight has no area, so no sample of
//!   an image can show it.

use super::colour::AlbedoChannels;
use super::Scene;
use crate::brdf::glossy::{
    ggx_distribution, sample_visible_normal, smith_g1, Glossy, GlossySurface, Wall,
};
use crate::brdf::Brdf;
use crate::error::Error;
use crate::geometry::Vec3;
use crate::surface::Surface;
use std::f64::consts::PI;

/// The largest number of interreflection paths per sample.
pub const MAX_GLOSSY_PATHS: u32 = 4096;

/// Glossy walls of the pits and of the plane between them, for images: the wall of MATH.md §8 with
/// specular weight s, GGX roughness α and index η (the body's albedo is the scene's), and the path
/// tracing of the interreflected light (module documentation of `imaging::glossy`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlossyWalls {
    specular: f64,
    roughness: f64,
    ior: f64,
    paths: u32,
    seed: u64,
}

impl GlossyWalls {
    /// Validated walls: `specular` s ∈ [0, 1], `roughness` α ∈ (0, 1] (α = 0, a mirror, is refused
    /// for s > 0: its highlight under a point source has no area), `ior` η ∈ (1, 3]; one path per
    /// sample, seed 1.
    pub fn new(specular: f64, roughness: f64, ior: f64) -> Result<GlossyWalls, Error> {
        Wall::new(0.5, specular, roughness, ior)?;
        if specular > 0.0 && roughness == 0.0 {
            return Err(Error::out_of_range(
                "roughness",
                roughness,
                "(0, 1] for images (a mirror's highlight under a point source has no area)",
            ));
        }
        Ok(GlossyWalls {
            specular,
            roughness,
            ior,
            paths: 1,
            seed: 1,
        })
    }
    /// The same walls with `paths` ∈ [1, 4096] interreflection paths per sample.
    pub fn with_paths(mut self, paths: u32) -> Result<GlossyWalls, Error> {
        if paths == 0 || paths > MAX_GLOSSY_PATHS {
            return Err(Error::out_of_range(
                "glossy paths",
                paths as f64,
                format!("[1, {MAX_GLOSSY_PATHS}]"),
            ));
        }
        self.paths = paths;
        Ok(self)
    }
    /// The same walls with another seed of the interreflection paths.
    pub fn with_seed(mut self, seed: u64) -> GlossyWalls {
        self.seed = seed;
        self
    }
    /// Specular weight s.
    pub fn specular(&self) -> f64 {
        self.specular
    }
    /// GGX roughness α.
    pub fn roughness(&self) -> f64 {
        self.roughness
    }
    /// Index of refraction η.
    pub fn ior(&self) -> f64 {
        self.ior
    }
    /// Interreflection paths per sample.
    pub fn paths(&self) -> u32 {
        self.paths
    }
    /// Seed of the interreflection paths.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// The wall of MATH.md §8 with body albedo `albedo`.
    pub fn wall(&self, albedo: f64) -> Result<Wall, Error> {
        Wall::new(albedo, self.specular, self.roughness, self.ior)
    }
}

/// The core's glossy BRDF of `surface` with `walls` for the scene's directions, sr⁻¹ (the model
/// a glossy image's mean is compared with).
pub(crate) fn model_brdf(
    surface: Surface,
    walls: &GlossyWalls,
    scene: &Scene,
) -> Result<f64, Error> {
    let g = GlossySurface::new(surface, walls.specular, walls.roughness, walls.ior)?;
    Ok(Glossy::new(g).eval(&scene.incident, &scene.exitant)?.total)
}

/// Albedo samples one path can carry (the spectral table's length).
const MAX_ALBEDO_SAMPLES: usize = super::colour::TABLE_LEN;

/// The glossy part of a shader: the wall's constants and the albedo samples.
#[derive(Clone, Debug)]
pub(crate) struct GlossyShade {
    s: f64,
    /// The wall with albedo 0: its `lobe` is the specular lobe without the weight.
    wall: Wall,
    /// `(1 − s) ρ_k / π` per albedo sample.
    body: Vec<f64>,
    /// Channel weights per albedo sample.
    weights: Vec<[f64; 3]>,
    /// `Σ_k w_ck`: the channel value of an albedo-independent quantity.
    pub(crate) white: [f64; 3],
    /// Probability of sampling the lobe rather than the body.
    p_lobe: f64,
    paths: u32,
    key: u64,
}

impl GlossyShade {
    pub(crate) fn new(
        walls: &GlossyWalls,
        channels: &AlbedoChannels,
    ) -> Result<GlossyShade, Error> {
        let samples = channels.samples();
        if samples.len() > MAX_ALBEDO_SAMPLES {
            return Err(Error::invalid(
                "albedo",
                format!("at most {MAX_ALBEDO_SAMPLES} albedo samples for glossy walls"),
            ));
        }
        let s = walls.specular;
        let rho_max = samples.iter().fold(0.0f64, |m, &(r, _)| m.max(r));
        let body_max = (1.0 - s) * rho_max;
        let p_lobe = if body_max == 0.0 {
            1.0
        } else {
            (s / (s + body_max)).clamp(0.05, 0.95)
        };
        Ok(GlossyShade {
            s,
            wall: walls.wall(0.0)?,
            body: samples.iter().map(|&(r, _)| (1.0 - s) * r / PI).collect(),
            weights: samples.iter().map(|&(_, w)| w).collect(),
            white: channels.combine(|_| 1.0),
            p_lobe,
            paths: walls.paths,
            key: super::mix64(walls.seed ^ 0x6a09_e667_f3bc_c908),
        })
    }

    /// `s · lobe(m; i, o)`, sr⁻¹.
    #[inline]
    pub(crate) fn weighted_lobe(&self, m: Vec3, i: Vec3, o: Vec3) -> f64 {
        if self.s == 0.0 {
            0.0
        } else {
            self.s * self.wall.lobe(m, i, o)
        }
    }

    /// The interreflected radiance per channel towards `e` of the cavity point with inward normal
    /// `m` of a pit with `cos Ψ = cos_psi`, source `i` and shadow axis `u_i` (lit iff `m·i ≥ 0`
    /// and `m·u_i ≥ −cos Ψ`), averaged over `paths` paths seeded by `(pixel, sample)`.
    pub(crate) fn interreflected(
        &self,
        cos_psi: f64,
        i: Vec3,
        shadow_axis: Vec3,
        m: Vec3,
        e: Vec3,
        pixel: u64,
        sample: u32,
    ) -> [f64; 3] {
        let n = self.body.len();
        let mut acc = [0.0f64; MAX_ALBEDO_SAMPLES];
        let mut rng = SplitMix(super::mix64(
            self.key ^ pixel.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ ((sample as u64) << 40),
        ));
        for _ in 0..self.paths {
            self.trace(&mut rng, cos_psi, i, shadow_axis, m, e, &mut acc[..n]);
        }
        let inv = 1.0 / self.paths as f64;
        let mut out = [0.0; 3];
        for (a, w) in acc[..n].iter().zip(&self.weights) {
            for c in 0..3 {
                out[c] += w[c] * a * inv;
            }
        }
        out
    }

    /// One path from the wall point `−m` (relative to the sphere's centre, unit radius) leaving
    /// towards `e`: adds, per albedo sample, the source's contributions at the second and later
    /// wall points to `acc`.
    #[allow(clippy::too_many_arguments)]
    fn trace(
        &self,
        rng: &mut SplitMix,
        cos_psi: f64,
        i: Vec3,
        shadow_axis: Vec3,
        m0: Vec3,
        e: Vec3,
        acc: &mut [f64],
    ) {
        let n = acc.len();
        let mut beta = [1.0f64; MAX_ALBEDO_SAMPLES];
        let alpha = self.wall.roughness();
        let (mut m, mut wo) = (m0, e);
        let mut depth = 1u32;
        loop {
            // the next direction from the mixture of the body and the lobe, in the wall's frame
            let (b, c) = m.orthonormal_pair();
            let wi = if self.s > 0.0 && rng.next() < self.p_lobe {
                let lo = Vec3::new(wo.dot(b), wo.dot(c), wo.dot(m));
                if lo.z <= 0.0 {
                    return;
                }
                let hl = sample_visible_normal(lo, alpha, [rng.next(), rng.next()]);
                let h = b * hl.x + c * hl.y + m * hl.z;
                h * (2.0 * wo.dot(h)) - wo
            } else {
                let r = rng.next().sqrt();
                let phi = 2.0 * PI * rng.next();
                b * (r * phi.cos()) + c * (r * phi.sin()) + m * (1.0 - r * r).max(0.0).sqrt()
            };
            let (cwi, cwo) = (m.dot(wi), m.dot(wo));
            if cwi <= 0.0 || cwo <= 0.0 {
                return;
            }
            let mut pdf = (1.0 - self.p_lobe) * cwi / PI;
            if self.s > 0.0 {
                let h = (wi + wo).normalized();
                pdf += self.p_lobe * smith_g1(cwo, alpha) * ggx_distribution(m.dot(h), alpha)
                    / (4.0 * cwo);
            }
            if pdf <= 0.0 {
                return;
            }
            let lobe = self.weighted_lobe(m, wi, wo);
            let mut largest = 0.0f64;
            for k in 0..n {
                beta[k] *= (self.body[k] + lobe) * cwi / pdf;
                largest = largest.max(beta[k]);
            }
            // the chord from the wall point −m along wi ends at −m + 2 (m·wi) wi
            let next = wi * (2.0 * cwi) - m;
            if next.z > -cos_psi {
                return; // it crossed the orifice plane: the path left the pit
            }
            m = -next;
            wo = -wi;
            depth += 1;
            // the source at the new wall point
            let mi = m.dot(i);
            if mi >= 0.0 && m.dot(shadow_axis) >= -cos_psi {
                let lobe = self.weighted_lobe(m, i, wo);
                for k in 0..n {
                    acc[k] += beta[k] * (self.body[k] + lobe) * mi;
                }
            }
            if depth >= 3 {
                let q = largest.min(1.0);
                if q <= 0.0 || rng.next() >= q {
                    return;
                }
                for b in beta[..n].iter_mut() {
                    *b /= q;
                }
            }
            if depth > 100_000 {
                return;
            }
        }
    }
}

/// SplitMix64 as a generator of uniform numbers in [0, 1).
struct SplitMix(u64);

impl SplitMix {
    #[inline]
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        (super::mix64(self.0) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

//! Images of pits with glossy walls (MATH.md §8's wall, §5's images): the radiance of a cavity point
//! is the wall's response to the source at that point, `((1 − s) ρ/π + s·lobe(m; i, e)) (m·i)` where
//! lit (exact, with the shadow test of §2), plus its response to the light interreflected inside
//! the cavity. The plane between the pits is the same wall with normal n.
//!
//! # The interreflected light
//!
//! With matte walls every interreflection irradiates the cavity uniformly (the sphere property,
//! MATH.md §2), so the interreflected radiance is one number per pit. With glossy walls the
//! **body's share keeps that property exactly**: light that the Lambertian body scatters, from
//! wherever it came, irradiates every cavity point equally (étendue `da₁ da₂ / 4R²`). So the field
//! of body-scattered light is one irradiance per pit,
//!
//! `E_B = (1 − s)ρ / (4π) · (Φ_dir + 4π sin²(Ψ/2) E_B + Φ_S)`,
//!
//! with `Φ_dir = π sin²Ψ cos θi` the flux entering the orifice and `Φ_S` the flux that the lobes
//! send onto the walls (R = 1). Only `Φ_S` needs simulation: 2¹⁵ light particles per aperture
//! (fixed seed; its standard error is carried into the statistics). At s = 0 `E_B` is eq. 11.
//!
//! What the lobes do is not uniform (a shadowed wall shows the glossy reflection of the lit one),
//! and no per-point closed form exists, so the rest is **path traced per sample**: the body's
//! response to lobe-scattered light, and the lobe's response to all interreflected light. From
//! the cavity point, directions are drawn from the body (cosine) or the lobe (GGX visible
//! normals, Heitz 2018), chords are followed analytically in the pit's unit sphere, and at every
//! later wall point the source (exact shadow test), the lobe towards the source and the uniform
//! field are added exactly; only light that a lobe scattered is followed further. Russian
//! roulette ends paths after three bounces. The estimator is unbiased for every order, and its
//! noise scales with the lobe's share (`s·F`), not with the whole interreflection.
//!
//! - Seeds are fixed: every sample's generator starts from a hash of the seed, the pixel and the
//!   sample, so images do not depend on threads, tiles or band sizes.
//! - Noise: `paths` paths per sample (default 1); the statistics report the standard error of the
//!   mean interreflected radiance over the orifice or the image (the traced part from the spread
//!   of its samples, conservative since that includes the field's variation over the cavity; the
//!   body field's from its particles).
//! - With s = 0 nothing is traced: the matte renderer runs unchanged (the uniform field of eq. 11).
//! - Colour: s and η are grey, ρ per albedo sample; one path carries a throughput per albedo sample.
//! - A mirror (α = 0) is refused: under a point source its highlight has no area, so no sample of
//!   an image can show it.
//!
//! Why not the core's BRDF closure for the lobe's share: it is an average over the cavity, so it
//! says nothing about how the field varies from point to point, and its accuracy is what the
//! glossy BRDF work is still improving; the path tracer is exact in expectation, and the images'
//! means then test the core's glossy BRDF rather than reproduce it.

use super::colour::AlbedoChannels;
use super::Scene;
use crate::brdf::glossy::{
    fresnel_dielectric, sample_visible_normal, smith_g1, Glossy, GlossyPathTrace, GlossySurface,
    Wall,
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
    /// The wall with body albedo 0: an image's body albedo is the scene's, per albedo sample.
    wall: Wall,
    paths: u32,
    seed: u64,
}

impl GlossyWalls {
    /// Validated walls: `specular` s ∈ [0, 1], `roughness` α ∈ (0, 1] (α = 0, a mirror, is refused
    /// for s > 0: its highlight under a point source has no area), `ior` η ∈ (1, 3]; one path per
    /// sample, seed 1.
    pub fn new(specular: f64, roughness: f64, ior: f64) -> Result<GlossyWalls, Error> {
        let wall = Wall::new(0.0, specular, roughness, ior)?;
        if specular > 0.0 && roughness == 0.0 {
            return Err(Error::out_of_range(
                "roughness",
                roughness,
                "(0, 1] for images (a mirror's highlight under a point source has no area)",
            ));
        }
        Ok(GlossyWalls {
            wall,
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
    /// The wall material (specular weight s, GGX roughness α, index η) with body albedo 0: an
    /// image's body albedo is the scene's (`wall().with_albedo(ρ)` for the whole wall).
    pub fn wall(&self) -> &Wall {
        &self.wall
    }
    /// Interreflection paths per sample.
    pub fn paths(&self) -> u32 {
        self.paths
    }
    /// Seed of the interreflection paths.
    pub fn seed(&self) -> u64 {
        self.seed
    }
}

/// The core's glossy BRDF of `surface` with `walls` for the scene's directions, sr⁻¹ (the model
/// a glossy image's mean is compared with).
pub(crate) fn model_brdf(
    surface: Surface,
    walls: &GlossyWalls,
    scene: &Scene,
) -> Result<f64, Error> {
    let w = walls.wall;
    let g = GlossySurface::new(surface, w.specular(), w.roughness(), w.ior())?;
    Ok(Glossy::new(g)
        .checked_eval(&scene.incident, &scene.exitant)?
        .total)
}

/// Albedo samples one path can carry (the spectral table's length).
const MAX_ALBEDO_SAMPLES: usize = super::colour::TABLE_LEN;

/// Light particles traced per aperture for the flux that the lobes send onto the walls (the only
/// stochastic input of the uniform body field).
const FIELD_PARTICLES: u32 = 1 << 15;

/// The uniform irradiance of one aperture from the light the body scatters (module docs).
#[derive(Clone, Debug)]
pub(crate) struct BodyField {
    /// `(1 − s) ρ_k/π · E_B,k`: the interreflected radiance the body sends towards any direction
    /// from the uniform field, per albedo sample.
    radiance: Vec<f64>,
    /// Its standard error per channel (from the particles).
    pub(crate) stderr: [f64; 3],
}

/// The glossy part of a shader: the wall's constants and the albedo samples.
#[derive(Clone, Debug)]
pub(crate) struct GlossyShade {
    s: f64,
    ior: f64,
    /// The wall with albedo 0: its `lobe` is the specular lobe without the weight.
    wall: Wall,
    /// `(1 − s) ρ_k` per albedo sample.
    body_albedo: Vec<f64>,
    /// Channel weights per albedo sample.
    weights: Vec<[f64; 3]>,
    /// `Σ_k w_ck`: the channel value of an albedo-independent quantity.
    pub(crate) white: [f64; 3],
    /// Probability of following the body rather than the lobe.
    p_body: f64,
    paths: u32,
    key: u64,
    /// Per aperture (the shader's order).
    pub(crate) fields: Vec<BodyField>,
}

impl GlossyShade {
    /// The glossy constants for the albedo samples of `channels`, and the uniform body field of
    /// every aperture (radians, validated) under the source `i`.
    pub(crate) fn new(
        walls: &GlossyWalls,
        channels: &AlbedoChannels,
        apertures: &[f64],
        i: Vec3,
    ) -> Result<GlossyShade, Error> {
        let samples = channels.samples();
        if samples.len() > MAX_ALBEDO_SAMPLES {
            return Err(Error::invalid(
                "albedo",
                format!("at most {MAX_ALBEDO_SAMPLES} albedo samples for glossy walls"),
            ));
        }
        let s = walls.wall.specular();
        let body_max = samples
            .iter()
            .fold(0.0f64, |m, &(r, _)| m.max((1.0 - s) * r));
        let p_body = if body_max == 0.0 {
            0.0
        } else {
            (body_max / (body_max + s)).clamp(0.05, 0.95)
        };
        let mut g = GlossyShade {
            s,
            ior: walls.wall.ior(),
            wall: walls.wall,
            body_albedo: samples.iter().map(|&(r, _)| (1.0 - s) * r).collect(),
            weights: samples.iter().map(|&(_, w)| w).collect(),
            white: channels.combine(|_| 1.0),
            p_body,
            paths: walls.paths,
            key: super::mix64(walls.seed ^ 0x6a09_e667_f3bc_c908),
            fields: Vec::new(),
        };
        g.fields = apertures
            .iter()
            .enumerate()
            .map(|(a, &psi)| g.body_field(a as u64, psi, i))
            .collect();
        Ok(g)
    }

    /// Whether the interreflection paths of `cavity_samples` samples (times the paths per sample)
    /// number at least [`GlossyPathTrace::min_samples`] of the lobe's roughness: the rule of the
    /// BRDF's path tracer, whose connections to the source meet the lobe's peak as these do.
    pub(crate) fn traces_enough(&self, cavity_samples: u64) -> bool {
        self.s == 0.0
            || cavity_samples as f64 * self.paths as f64
                >= GlossyPathTrace::min_samples(self.wall.roughness())
    }

    /// `s · lobe(m; i, o)`, sr⁻¹.
    #[inline]
    pub(crate) fn weighted_lobe(&self, m: Vec3, i: Vec3, o: Vec3) -> f64 {
        self.s * self.wall.lobe(m, i, o)
    }

    /// A direction from the lobe at a wall point with inward normal `m` for the outgoing `wo`
    /// (GGX visible normals) and the weight `s · lobe · cos / pdf = s F(wo·h) G1(wi)`; `None`
    /// below the wall's horizon.
    #[inline]
    fn sample_lobe(&self, rng: &mut SplitMix, m: Vec3, wo: Vec3) -> Option<(Vec3, f64)> {
        let (b, c) = m.orthonormal_pair();
        let lo = Vec3::new(wo.dot(b), wo.dot(c), wo.dot(m));
        if lo.z <= 0.0 {
            return None;
        }
        let alpha = self.wall.roughness();
        let hl = sample_visible_normal(lo, alpha, [rng.next(), rng.next()]);
        let h = b * hl.x + c * hl.y + m * hl.z;
        let oh = wo.dot(h);
        let wi = h * (2.0 * oh) - wo;
        let cwi = m.dot(wi);
        if cwi <= 0.0 {
            return None;
        }
        Some((
            wi,
            self.s * fresnel_dielectric(oh, self.ior) * smith_g1(cwi, alpha),
        ))
    }

    /// A cosine-distributed direction about `m`.
    #[inline]
    fn sample_cosine(rng: &mut SplitMix, m: Vec3) -> Vec3 {
        let (b, c) = m.orthonormal_pair();
        let r = rng.next().sqrt();
        let phi = 2.0 * PI * rng.next();
        b * (r * phi.cos()) + c * (r * phi.sin()) + m * (1.0 - r * r).max(0.0).sqrt()
    }

    /// The uniform body field of a pit of aperture `psi` (module docs): `E_B = (1 − s)ρ/(4π)
    /// (Φ_dir + 4π sin²(Ψ/2) E_B + Φ_S)`, with Φ_dir = π sin²Ψ cos θi the flux entering the
    /// orifice and Φ_S the flux the lobes send onto the walls, estimated by light particles.
    fn body_field(&self, aperture: u64, psi: f64, i: Vec3) -> BodyField {
        let n = self.body_albedo.len();
        let cos_psi = psi.cos();
        let sin2 = psi.sin().powi(2);
        let h2 = (0.5 * psi).sin().powi(2);
        let phi_dir = PI * sin2 * i.z.max(0.0);
        let (mut sum, mut sq) = ([0.0f64; MAX_ALBEDO_SAMPLES], [0.0f64; MAX_ALBEDO_SAMPLES]);
        if self.s > 0.0 && i.z > 0.0 {
            let mut rng = SplitMix(super::mix64(self.key ^ 0xbb67_ae85_84ca_a73b ^ aperture));
            let r = sin2.sqrt();
            for _ in 0..FIELD_PARTICLES {
                let mut landed = [0.0f64; MAX_ALBEDO_SAMPLES];
                self.particle(&mut rng, r, cos_psi, i, &mut landed[..n]);
                for k in 0..n {
                    sum[k] += landed[k];
                    sq[k] += landed[k] * landed[k];
                }
            }
        }
        let np = FIELD_PARTICLES as f64;
        let mut radiance = Vec::with_capacity(n);
        let mut stderr = [0.0; 3];
        for k in 0..n {
            let b = self.body_albedo[k];
            // Φ_S in units of Φ_dir: the mean landed weight per particle
            let mean = sum[k] / np;
            let var = ((sq[k] / np - mean * mean) * np / (np - 1.0)).max(0.0);
            let scale = b / (4.0 * PI * (1.0 - b * h2)) * phi_dir;
            let e_b = scale * (1.0 + mean);
            radiance.push(b / PI * e_b);
            let se = b / PI * scale * (var / np).sqrt();
            for (out, w) in stderr.iter_mut().zip(self.weights[k]) {
                *out += w * se;
            }
        }
        BodyField { radiance, stderr }
    }

    /// One light particle entering the orifice (radius `r`) along −i: adds to `landed`, per albedo
    /// sample, its weight each time it lands on the wall right after a lobe scattering.
    fn particle(&self, rng: &mut SplitMix, r: f64, cos_psi: f64, i: Vec3, landed: &mut [f64]) {
        let n = landed.len();
        let rad = r * rng.next().sqrt();
        let phi = 2.0 * PI * rng.next();
        // relative to the sphere's centre the orifice plane is z = −cos Ψ
        let p0 = Vec3::new(rad * phi.cos(), rad * phi.sin(), -cos_psi);
        let d = -i;
        let b = p0.dot(d);
        let t = -b + (b * b - (p0.dot(p0) - 1.0)).max(0.0).sqrt();
        let mut m = -(p0 + d * t);
        let mut u = i; // towards where the light came from
        let mut w = [1.0f64; MAX_ALBEDO_SAMPLES];
        let mut depth = 0u32;
        loop {
            let (o, by_lobe) = if rng.next() < self.p_body {
                let o = Self::sample_cosine(rng, m);
                for (x, b) in w[..n].iter_mut().zip(&self.body_albedo) {
                    *x *= b / self.p_body;
                }
                (o, false)
            } else {
                // the lobe is reciprocal: sample it as seen from u
                let Some((o, weight)) = self.sample_lobe(rng, m, u) else {
                    return;
                };
                for x in w[..n].iter_mut() {
                    *x *= weight / (1.0 - self.p_body);
                }
                (o, true)
            };
            let next = o * (2.0 * m.dot(o)) - m;
            if next.z > -cos_psi {
                return; // out through the orifice
            }
            if by_lobe {
                for k in 0..n {
                    landed[k] += w[k];
                }
            }
            m = -next;
            u = -o;
            depth += 1;
            if !self.roulette(rng, depth, &mut w[..n]) {
                return;
            }
        }
    }

    /// Russian roulette after three bounces on the largest weight; false ends the path.
    #[inline]
    fn roulette(&self, rng: &mut SplitMix, depth: u32, w: &mut [f64]) -> bool {
        if depth > 100_000 {
            return false;
        }
        if depth < 3 {
            return true;
        }
        let q = w.iter().fold(0.0f64, |a, &b| a.max(b)).min(1.0);
        if q <= 0.0 || rng.next() >= q {
            return false;
        }
        for x in w.iter_mut() {
            *x /= q;
        }
        true
    }

    /// The interreflected radiance per channel towards `e` of the cavity point with inward normal
    /// `m` of aperture `aperture` (`cos Ψ = cos_psi`), source `i` and shadow axis `u_i`: the uniform
    /// body field plus the path-traced rest, averaged over `paths` paths seeded by
    /// `(pixel, sample)`. Returns (total, its traced part).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn interreflected(
        &self,
        aperture: usize,
        cos_psi: f64,
        i: Vec3,
        shadow_axis: Vec3,
        m: Vec3,
        e: Vec3,
        pixel: u64,
        sample: u32,
    ) -> ([f64; 3], [f64; 3]) {
        let n = self.body_albedo.len();
        let field = &self.fields[aperture];
        let mut acc = [0.0f64; MAX_ALBEDO_SAMPLES];
        let mut rng = SplitMix(super::mix64(
            self.key ^ pixel.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ ((sample as u64) << 40),
        ));
        for _ in 0..self.paths {
            self.trace(
                &mut rng,
                field,
                cos_psi,
                i,
                shadow_axis,
                m,
                e,
                &mut acc[..n],
            );
        }
        let inv = 1.0 / self.paths as f64;
        let (mut total, mut traced) = ([0.0; 3], [0.0; 3]);
        for ((a, w), f) in acc[..n].iter().zip(&self.weights).zip(&field.radiance) {
            for c in 0..3 {
                traced[c] += w[c] * a * inv;
                total[c] += w[c] * (a * inv + f);
            }
        }
        (total, traced)
    }

    /// One path estimating, at the wall point `−m` seen from `e`, what the uniform body field
    /// leaves out: the body's response to the light the lobes send there, and the lobe's response
    /// to all interreflected light. At later wall points the source, the lobe towards the source
    /// and the uniform field are added exactly; only light that a lobe scattered is followed.
    #[allow(clippy::too_many_arguments)]
    fn trace(
        &self,
        rng: &mut SplitMix,
        field: &BodyField,
        cos_psi: f64,
        i: Vec3,
        shadow_axis: Vec3,
        m0: Vec3,
        e: Vec3,
        acc: &mut [f64],
    ) {
        let n = acc.len();
        let mut beta = [1.0f64; MAX_ALBEDO_SAMPLES];
        let (mut m, mut wo) = (m0, e);
        // `full`: the radiance leaving the point is wanted whole; else only what its lobe
        // scatters (the body's part of it is in the uniform field already)
        let mut full = true;
        let mut depth = 0u32;
        loop {
            let (wi, towards_lobe_light) = if full && rng.next() < self.p_body {
                // the body's response to lobe-scattered light: (1 − s)ρ/π ∫ L_S cos dω, cosine
                // sampled; at the next point only its lobe-scattered radiance counts
                let wi = Self::sample_cosine(rng, m);
                for (x, b) in beta[..n].iter_mut().zip(&self.body_albedo) {
                    *x *= b / self.p_body;
                }
                (wi, true)
            } else {
                let Some((wi, weight)) = self.sample_lobe(rng, m, wo) else {
                    return;
                };
                let p = if full { 1.0 - self.p_body } else { 1.0 };
                for b in beta[..n].iter_mut() {
                    *b *= weight / p;
                }
                (wi, false)
            };
            let next = wi * (2.0 * m.dot(wi)) - m;
            if next.z > -cos_psi {
                return; // the ray leaves through the orifice: nothing comes from there
            }
            m = -next;
            wo = -wi;
            full = !towards_lobe_light;
            let mi = m.dot(i);
            let lit = mi >= 0.0 && m.dot(shadow_axis) >= -cos_psi;
            let lobe_direct = if lit {
                self.weighted_lobe(m, i, wo) * mi
            } else {
                0.0
            };
            for k in 0..n {
                let mut add = lobe_direct;
                if full {
                    let direct = if lit {
                        self.body_albedo[k] / PI * mi
                    } else {
                        0.0
                    };
                    add += direct + field.radiance[k];
                }
                acc[k] += beta[k] * add;
            }
            depth += 1;
            if !self.roulette(rng, depth, &mut beta[..n]) {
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

//! The per-sample radiometry shared by textons and textures: the view frame, per-aperture constants,
//! and the cavity hit (MATH.md §2 and §5). Kept free of threads so that it runs anywhere.

use super::colour::AlbedoChannels;
use super::glossy::GlossyShade;
use super::histogram::RadianceHistogram;
use super::{PixelClass, Projection, Scene, Strata};
use crate::error::Error;
use crate::geometry::Vec3;
use crate::pit::Pit;
use std::f64::consts::PI;

/// Largest view co-elevation for [`Projection::View`]: beyond it the foreshortening `1/cos θo`
/// stretches one image row over more than ~570 pixels' worth of plane.
pub(crate) const MAX_VIEW_THETA_DEG: f64 = 89.9;

/// The directions in the image-aligned plane frame `(h, −a, n)` (module documentation of
/// [`crate::imaging`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ViewFrame {
    /// Unit vector towards the source.
    pub(crate) incident: Vec3,
    /// Unit vector towards the viewer, `(0, −sin θo, cos θo)`.
    pub(crate) exitant: Vec3,
    /// `u_i = 2 (n·i) i − n`, the axis of the cast-shadow test `m·u_i ≥ −cos Ψ`.
    pub(crate) shadow_axis: Vec3,
    /// Plane units per image unit along the vertical image axis (`1/cos θo` for the view projection).
    pub(crate) vertical_scale: f64,
}

impl ViewFrame {
    pub(crate) fn new(scene: &Scene, projection: Projection) -> Result<ViewFrame, Error> {
        let (ti, to) = (scene.incident.theta(), scene.exitant.theta());
        let dphi = scene.incident.phi() - scene.exitant.phi();
        let (st, ct) = ti.sin_cos();
        let incident = Vec3::new(st * dphi.sin(), -st * dphi.cos(), ct.max(0.0));
        let (so, co) = to.sin_cos();
        let exitant = Vec3::new(0.0, -so, co.max(0.0));
        let vertical_scale = match projection {
            Projection::Plane => 1.0,
            Projection::View => {
                if to.to_degrees() > MAX_VIEW_THETA_DEG {
                    return Err(Error::OutOfRange {
                        name: "theta_o".into(),
                        value: to.to_degrees(),
                        range: format!(
                            "[0°, {MAX_VIEW_THETA_DEG}°] for the view projection (use the plane \
                             projection for grazing views)"
                        ),
                        unit: "°",
                    });
                }
                1.0 / co
            }
        };
        Ok(ViewFrame {
            incident,
            exitant,
            shadow_axis: incident * (2.0 * incident.z) - Vec3::Z,
            vertical_scale,
        })
    }
    /// cos θi.
    #[inline]
    pub(crate) fn cos_theta_i(&self) -> f64 {
        self.incident.z
    }
}

/// Constants of one aperture.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ApertureShade {
    /// cos Ψ (the sphere's centre is at height cos Ψ for unit radius).
    pub(crate) cos_psi: f64,
    /// sin²Ψ, the squared orifice radius for unit sphere radius.
    pub(crate) orifice_r2: f64,
    /// Multiply scattered radiance per channel, `Σ_k w_ck (ρ_k/π) H_diff(ρ_k, Ψ)` (paper eq. 11).
    diffuse: [f64; 3],
}

/// Radiometry of a scene for a set of apertures.
#[derive(Clone, Debug)]
pub(crate) struct Shader {
    pub(crate) frame: ViewFrame,
    pub(crate) channels: AlbedoChannels,
    /// Per channel `Σ_k w_ck ρ_k/π`: single-scattered radiance per unit primary irradiance.
    single_factor: [f64; 3],
    /// Per channel plane radiance `Σ_k w_ck ρ_k/π · cos θi`.
    pub(crate) plane: [f64; 3],
    pub(crate) apertures: Vec<ApertureShade>,
    /// Glossy walls (s > 0): the direct lobe and the path-traced interreflection
    /// (`imaging::glossy`); `None` for matte walls, which keep the uniform field of eq. 11.
    pub(crate) gloss: Option<GlossyShade>,
}

impl Shader {
    /// `apertures` in radians, each in (0, π/2].
    pub(crate) fn new(
        scene: &Scene,
        projection: Projection,
        apertures: &[f64],
    ) -> Result<Shader, Error> {
        let frame = ViewFrame::new(scene, projection)?;
        let channels = scene.albedo.channels()?;
        for &psi in apertures {
            Pit::new(0.5, psi)?;
        }
        let ci = frame.cos_theta_i();
        let single_factor = channels.combine(|rho| rho / PI);
        let gloss = match &scene.walls {
            Some(w) if w.wall().specular() > 0.0 => {
                Some(GlossyShade::new(w, &channels, apertures, frame.incident)?)
            }
            _ => None,
        };
        let plane = match &gloss {
            None => single_factor.map(|a| a * ci),
            // the plane between the pits is the same glossy wall (MATH.md §8), normal n = z
            Some(g) => {
                let s = scene.walls.as_ref().map_or(0.0, |w| w.wall().specular());
                let lobe = g.weighted_lobe(Vec3::Z, frame.incident, frame.exitant);
                std::array::from_fn(|c| ((1.0 - s) * single_factor[c] + lobe * g.white[c]) * ci)
            }
        };
        let single_factor = match &scene.walls {
            Some(w) if gloss.is_some() => single_factor.map(|a| (1.0 - w.wall().specular()) * a),
            _ => single_factor,
        };
        let apertures = apertures
            .iter()
            .map(|&psi| {
                Pit::new(0.5, psi)?;
                let diffuse = channels
                    .try_combine(|rho| Ok(rho / PI * Pit::new(rho, psi)?.diffuse_irradiance(ci)))?;
                Ok(ApertureShade {
                    cos_psi: psi.cos(),
                    orifice_r2: psi.sin().powi(2),
                    diffuse,
                })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(Shader {
            frame,
            channels,
            single_factor,
            plane,
            apertures,
            gloss,
        })
    }

    /// The largest standard error (luminance) of the apertures' uniform body fields (glossy
    /// walls; 0 for matte walls, whose field is exact).
    pub(crate) fn field_stderr(&self) -> f64 {
        self.gloss.as_ref().map_or(0.0, |g| {
            g.fields
                .iter()
                .map(|f| self.channels.luminance(&f.stderr))
                .fold(0.0, f64::max)
        })
    }

    /// Whether `cavity_samples` samples inside the orifices trace enough interreflection paths to
    /// resolve the walls' lobe ([`crate::brdf::glossy::GlossyPathTrace::min_samples`], 10/α²:
    /// with fewer the traced mean misses most of the lobe's peak and its standard error does not
    /// show it); always for matte walls, which trace nothing.
    pub(crate) fn traces_enough(&self, cavity_samples: u64) -> bool {
        self.gloss
            .as_ref()
            .is_none_or(|g| g.traces_enough(cavity_samples))
    }

    /// Number of channels.
    #[inline]
    pub(crate) fn channel_count(&self) -> usize {
        self.channels.channel_count()
    }

    /// The cavity hit for the view ray entering the orifice of a unit-radius pit with aperture
    /// constants `shade` at local orifice coordinates `(lx, ly)` (inside the orifice): whether the hit
    /// point is lit and its primary irradiance `m·i` (0 when not lit). Same computation as
    /// [`Pit::cavity_hit`] and [`Pit::is_lit`], with the aperture's trigonometry precomputed.
    #[inline]
    pub(crate) fn cavity(&self, shade: &ApertureShade, lx: f64, ly: f64) -> (bool, f64) {
        let (lit, mi, _) = self.cavity_normal(shade, lx, ly);
        (lit, mi)
    }

    /// [`Shader::cavity`] with the inward wall normal `m` of the hit (the hit point is `−m`
    /// relative to the sphere's centre).
    #[inline]
    pub(crate) fn cavity_normal(
        &self,
        shade: &ApertureShade,
        lx: f64,
        ly: f64,
    ) -> (bool, f64, Vec3) {
        let e = self.frame.exitant;
        // ray start relative to the centre (0, 0, cos Ψ), direction d = −e; far root of |o + t d| = 1
        let oz = -shade.cos_psi;
        let b = -(ly * e.y + oz * e.z);
        let cc = lx * lx + ly * ly - shade.orifice_r2;
        let t = -b + (b * b - cc).max(0.0).sqrt();
        let m = Vec3::new(-lx, -(ly - t * e.y), -(oz - t * e.z));
        let mi = m.dot(self.frame.incident);
        // cast shadow (MATH.md §2): lit iff m·i ≥ 0 and m·u_i ≥ −cos Ψ
        let lit = mi >= 0.0 && m.dot(self.frame.shadow_axis) >= -shade.cos_psi;
        (lit, if lit { mi } else { 0.0 }, m)
    }

    /// Radiance and its singly scattered part per channel, and the class, of a cavity sample of
    /// aperture index `aperture` (see [`Shader::cavity`]).
    #[inline]
    pub(crate) fn cavity_radiance(
        &self,
        aperture: usize,
        lit: bool,
        primary: f64,
    ) -> ([f64; 3], [f64; 3], PixelClass) {
        let d = &self.apertures[aperture].diffuse;
        let single = self.single_factor.map(|a| a * primary);
        let total = [single[0] + d[0], single[1] + d[1], single[2] + d[2]];
        let class = if lit {
            PixelClass::LitCavity
        } else {
            PixelClass::ShadowedCavity
        };
        (total, single, class)
    }
}

impl Shader {
    /// A cavity sample of glossy walls: `(total, traced, single, class)` per channel. The single
    /// part is the wall's exact response to the source, `((1 − s) ρ/π + s·lobe(m; i, e)) (m·i)`
    /// where lit; the interreflected part is the uniform body field plus a path-traced rest
    /// (`traced`, `imaging::glossy`).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn glossy_cavity_radiance(
        &self,
        g: &GlossyShade,
        aperture: usize,
        lx: f64,
        ly: f64,
        pixel: u64,
        sample: u32,
    ) -> ([f64; 3], [f64; 3], [f64; 3], PixelClass) {
        let shade = &self.apertures[aperture];
        let f = &self.frame;
        let (lit, primary, m) = self.cavity_normal(shade, lx, ly);
        let lobe = if lit {
            g.weighted_lobe(m, f.incident, f.exitant)
        } else {
            0.0
        };
        let single: [f64; 3] =
            std::array::from_fn(|c| (self.single_factor[c] + lobe * g.white[c]) * primary);
        let (interreflected, traced) = g.interreflected(
            aperture,
            shade.cos_psi,
            f.incident,
            f.shadow_axis,
            m,
            f.exitant,
            pixel,
            sample,
        );
        let total = std::array::from_fn(|c| single[c] + interreflected[c]);
        let class = if lit {
            PixelClass::LitCavity
        } else {
            PixelClass::ShadowedCavity
        };
        (total, traced, single, class)
    }
}

/// Finds the pit under a plane point: the aperture index and the point in that pit's unit-radius
/// orifice coordinates.
pub(crate) trait Locate {
    fn locate(&self, x: f64, y: f64) -> Option<(usize, f64, f64)>;
}

/// Maps pixels to plane points: `x = x0 + (col + u) sx`, `y = y0 − (row + v) sy`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ImageMapping {
    pub(crate) x0: f64,
    pub(crate) y0: f64,
    pub(crate) sx: f64,
    pub(crate) sy: f64,
    /// Image width in pixels (numbers pixels for the jitter hash).
    pub(crate) width: usize,
}

/// The sums over one pixel's samples. Plane samples are only counted: their radiance (and single
/// part) is the shader's plane radiance.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PixelSums {
    /// Σ radiance over the cavity samples, per channel.
    pub(crate) cavity_radiance: [f64; 3],
    /// Σ singly scattered radiance over the cavity samples, per channel.
    pub(crate) cavity_single: [f64; 3],
    /// Samples per class (plane, lit, shadowed).
    pub(crate) classes: [u32; 3],
    /// Largest luminance of a cavity sample (0 when none).
    pub(crate) max_cavity_luminance: f64,
    /// Σ and Σ² of the luminance of the path-traced interreflected radiance over the cavity
    /// samples (glossy walls only), for its standard error.
    pub(crate) traced: f64,
    pub(crate) traced_sq: f64,
}

impl PixelSums {
    /// The pixel's mean radiance per channel.
    #[inline]
    pub(crate) fn mean(&self, shader: &Shader, samples: u32) -> [f64; 3] {
        let n_plane = self.classes[0] as f64;
        let inv = 1.0 / samples as f64;
        std::array::from_fn(|c| (self.cavity_radiance[c] + n_plane * shader.plane[c]) * inv)
    }
    /// The pixel's mean singly scattered radiance per channel.
    #[inline]
    pub(crate) fn mean_single(&self, shader: &Shader, samples: u32) -> [f64; 3] {
        let n_plane = self.classes[0] as f64;
        let inv = 1.0 / samples as f64;
        std::array::from_fn(|c| (self.cavity_single[c] + n_plane * shader.plane[c]) * inv)
    }
}

/// Renders the samples of pixel `(col, row)`, optionally counting them into `histogram`.
#[inline]
pub(crate) fn shade_pixel<L: Locate>(
    shader: &Shader,
    locate: &L,
    mapping: &ImageMapping,
    strata: &Strata,
    col: usize,
    row: usize,
    mut histogram: Option<&mut RadianceHistogram>,
) -> PixelSums {
    let mut sums = PixelSums::default();
    let pixel = (row as u64) * (mapping.width as u64) + col as u64;
    let plane_luminance = shader.channels.luminance(&shader.plane);
    let k = strata.per_axis();
    let mut state = strata.pixel_state(pixel);
    for sy in 0..k {
        for sx in 0..k {
            let (u, v) = strata.offset(&mut state, sx, sy);
            let x = mapping.x0 + (col as f64 + u) * mapping.sx;
            let y = mapping.y0 - (row as f64 + v) * mapping.sy;
            match locate.locate(x, y) {
                None => {
                    sums.classes[0] += 1;
                    if let Some(h) = histogram.as_deref_mut() {
                        h.add(plane_luminance, PixelClass::Plane);
                    }
                }
                Some((aperture, lx, ly)) => {
                    let (total, single, class) = match &shader.gloss {
                        None => {
                            let (lit, primary) = shader.cavity(&shader.apertures[aperture], lx, ly);
                            shader.cavity_radiance(aperture, lit, primary)
                        }
                        Some(g) => {
                            let r = shader.glossy_cavity_radiance(
                                g,
                                aperture,
                                lx,
                                ly,
                                pixel,
                                sy * k + sx,
                            );
                            let lum = shader.channels.luminance(&r.1);
                            sums.traced += lum;
                            sums.traced_sq += lum * lum;
                            (r.0, r.2, r.3)
                        }
                    };
                    for c in 0..3 {
                        sums.cavity_radiance[c] += total[c];
                        sums.cavity_single[c] += single[c];
                    }
                    sums.classes[class.index()] += 1;
                    let lum = shader.channels.luminance(&total);
                    if lum > sums.max_cavity_luminance {
                        sums.max_cavity_luminance = lum;
                    }
                    if let Some(h) = histogram.as_deref_mut() {
                        h.add(lum, class);
                    }
                }
            }
        }
    }
    sums
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Direction;
    use crate::imaging::Albedo;

    /// The precomputed kernel agrees with `Pit::cavity_hit`, `Pit::is_lit` and `Pit::radiance_parts`.
    #[test]
    fn kernel_matches_pit() {
        let mut state = 12345u64;
        let mut next = || {
            state = crate::imaging::mix64(state);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut disagreements = 0;
        for _ in 0..300 {
            let psi = 0.05 + next() * (std::f64::consts::FRAC_PI_2 - 0.05);
            let rho = next();
            let ti = next() * 1.5;
            let to = next() * 1.5;
            let pi = next() * std::f64::consts::TAU;
            let po = next() * std::f64::consts::TAU;
            let scene = Scene::new(
                Direction::new(ti, pi).unwrap(),
                Direction::new(to, po).unwrap(),
                Albedo::Grey(rho),
            );
            let shader = Shader::new(&scene, Projection::View, &[psi]).unwrap();
            let pit = Pit::new(rho, psi).unwrap();
            let f = shader.frame;
            for _ in 0..50 {
                let r = psi.sin() * next().sqrt();
                let a = next() * std::f64::consts::TAU;
                let (lx, ly) = (r * a.cos(), r * a.sin());
                let (lit, primary) = shader.cavity(&shader.apertures[0], lx, ly);
                let m = pit.cavity_hit(lx, ly, f.exitant).unwrap();
                if lit != pit.is_lit(m, f.incident) {
                    disagreements += 1;
                    continue;
                }
                let (single, multiple) = pit.radiance_parts(m, f.incident);
                let (total, s, _) = shader.cavity_radiance(0, lit, primary);
                assert!((s[0] - single).abs() < 1e-12, "{} vs {single}", s[0]);
                assert!((total[0] - single - multiple).abs() < 1e-12);
            }
        }
        // only rounding at the shadow edge may differ
        assert!(disagreements <= 2, "{disagreements}");
    }

    #[test]
    fn frame_directions() {
        let scene = Scene::new(
            Direction::new(0.5, 0.3).unwrap(),
            Direction::new(0.7, 0.3 + std::f64::consts::PI).unwrap(),
            Albedo::Grey(0.5),
        );
        let f = ViewFrame::new(&scene, Projection::View).unwrap();
        // forward scatter: the source is on the far side (+y of the frame), the viewer at −y
        assert!(f.incident.y > 0.0 && f.incident.x.abs() < 1e-12);
        assert!(f.exitant.y < 0.0);
        assert!(
            (f.incident.dot(f.exitant) - {
                let (i, e) = (scene.incident.vector(), scene.exitant.vector());
                i.dot(e)
            })
            .abs()
                < 1e-12
        );
        assert!((f.vertical_scale - 1.0 / 0.7f64.cos()).abs() < 1e-12);
    }
}

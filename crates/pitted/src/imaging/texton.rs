//! Textons: the image of one pit with a margin of the plane around it (paper §4.2, fig. 13;
//! MATH.md §5). Sequential and free of threads and clocks (the web explorer calls it).
//!
//! The pit has unit sphere radius (orifice radius `sin Ψ`); the image is centred on the orifice and
//! its width spans the orifice diameter plus `margin` orifice radii of plane on each side. Pixels are
//! square in the image plane, so in the view projection the orifice is an ellipse of height
//! `2 sin Ψ cos θo`. The mean radiance over the orifice is the pit's BRDF times `cos θi`
//! (MATH.md §5): that is the check of this module against [`crate::brdf::pit_brdf`].

use super::histogram::{HistogramSpec, RadianceHistogram};
use super::shading::{shade_pixel, ImageMapping, Locate, PixelSums, Shader};
use super::{PixelClass, Projection, Scene, Strata};
use crate::error::Error;
use crate::pit::Pit;
use std::sync::atomic::{AtomicBool, Ordering};

/// The largest texton side, pixels.
pub const MAX_TEXTON_SIDE: usize = 8192;
/// The largest texton pixel count (4096²): textons are kept in memory; use textures for more.
pub const MAX_TEXTON_PIXELS: usize = 4096 * 4096;

/// Rows of the paper's fig. 13 panel (α = θi = 0°, 30°, 60°).
pub const PAPER_FIG13_ROWS: usize = 3;
/// Columns of the paper's fig. 13 panel: β = 0°; β = 30°, 60° backward (ε = 0°); β = 30°, 60°
/// forward (ε = 180°).
pub const PAPER_FIG13_COLUMNS: usize = 5;

/// The geometry `(α, β, ε)` in degrees (α = θi with φi = 0, β = θo, ε = φo) of panel `(row, column)` of
/// the paper's fig. 13 (and fig. 14), or `None` for the two empty places of its top row, where ε is
/// irrelevant at normal incidence. Rows: α = 0°, 30°, 60°; columns: (β, ε) = (0°, 0°), (30°, 0°),
/// (60°, 0°), (30°, 180°), (60°, 180°).
pub fn paper_fig13_geometry(row: usize, column: usize) -> Option<(f64, f64, f64)> {
    const ALPHA: [f64; PAPER_FIG13_ROWS] = [0.0, 30.0, 60.0];
    const VIEW: [(f64, f64); PAPER_FIG13_COLUMNS] = [
        (0.0, 0.0),
        (30.0, 0.0),
        (60.0, 0.0),
        (30.0, 180.0),
        (60.0, 180.0),
    ];
    if row >= PAPER_FIG13_ROWS || column >= PAPER_FIG13_COLUMNS || (row == 0 && column >= 3) {
        return None;
    }
    let (beta, eps) = VIEW[column];
    Some((ALPHA[row], beta, eps))
}

/// Resolution and sampling of a texton.
#[derive(Clone, Debug, PartialEq)]
pub struct TextonSettings {
    /// Image width, pixels (1 to 8192).
    pub width: usize,
    /// Image height, pixels (1 to 8192; width·height at most 4096²).
    pub height: usize,
    /// Samples per pixel, a perfect square in [1, 1024] (stratified `k × k`).
    pub samples_per_pixel: u32,
    /// Plane shown on each side of the orifice, in orifice radii (finite, in [0, 100]).
    pub margin: f64,
    /// View or rectified plane projection.
    pub projection: Projection,
    /// `None`: samples at the strata centres (exactly mirror symmetric); `Some(seed)`: jittered
    /// within the strata by a hash of the seed.
    pub jitter_seed: Option<u64>,
}

impl Default for TextonSettings {
    /// 256 × 256 pixels, 16 samples per pixel at the strata centres, margin 0.25, view projection.
    fn default() -> Self {
        TextonSettings {
            width: 256,
            height: 256,
            samples_per_pixel: 16,
            margin: 0.25,
            projection: Projection::View,
            jitter_seed: None,
        }
    }
}

/// The single pit at the origin (unit sphere radius).
struct SinglePit {
    orifice_r2: f64,
}

impl Locate for SinglePit {
    #[inline]
    fn locate(&self, x: f64, y: f64) -> Option<(usize, f64, f64)> {
        (x * x + y * y <= self.orifice_r2).then_some((0, x, y))
    }
}

/// A validated texton set-up: renders the image and its histograms.
pub struct TextonRenderer {
    pit: Pit,
    settings: TextonSettings,
    shader: Shader,
    strata: Strata,
    mapping: ImageMapping,
}

impl TextonRenderer {
    /// Validates the aperture (radians, (0, π/2]), the scene and the settings.
    pub fn new(
        aperture: f64,
        scene: &Scene,
        settings: &TextonSettings,
    ) -> Result<TextonRenderer, Error> {
        let pit = Pit::new(0.5, aperture)?;
        check_side("texton width", settings.width)?;
        check_side("texton height", settings.height)?;
        if settings.width * settings.height > MAX_TEXTON_PIXELS {
            return Err(Error::invalid(
                "texton size",
                format!(
                    "must be at most {MAX_TEXTON_PIXELS} pixels (4096 × 4096), got {} × {}; \
                     render large images as textures",
                    settings.width, settings.height
                ),
            ));
        }
        if !(settings.margin.is_finite() && (0.0..=100.0).contains(&settings.margin)) {
            return Err(Error::out_of_range("margin", settings.margin, "[0, 100]"));
        }
        let strata = Strata::new(settings.samples_per_pixel, settings.jitter_seed)?;
        let shader = Shader::new(scene, settings.projection, &[aperture])?;
        let r = pit.orifice_radius();
        let pixel = 2.0 * r * (1.0 + settings.margin) / settings.width as f64;
        let vs = shader.frame.vertical_scale;
        let mapping = ImageMapping {
            x0: -0.5 * settings.width as f64 * pixel,
            y0: 0.5 * settings.height as f64 * pixel * vs,
            sx: pixel,
            sy: pixel * vs,
            width: settings.width,
        };
        Ok(TextonRenderer {
            pit,
            settings: settings.clone(),
            shader,
            strata,
            mapping,
        })
    }

    fn locator(&self) -> SinglePit {
        SinglePit {
            orifice_r2: self.shader.apertures[0].orifice_r2,
        }
    }

    /// Shades every pixel in raster order and hands each one's sums to `each` with its
    /// (column, row); `histogram`, when given, collects the sample radiances on the way. Stops
    /// once `cancel` is set (checked before every row); returns whether it ran to the end.
    fn for_each_pixel(
        &self,
        cancel: &AtomicBool,
        mut histogram: Option<&mut RadianceHistogram>,
        each: &mut impl FnMut(usize, usize, PixelSums),
    ) -> bool {
        let locate = self.locator();
        for row in 0..self.settings.height {
            if cancel.load(Ordering::Relaxed) {
                return false;
            }
            for col in 0..self.settings.width {
                let p = shade_pixel(
                    &self.shader,
                    &locate,
                    &self.mapping,
                    &self.strata,
                    col,
                    row,
                    histogram.as_deref_mut(),
                );
                each(col, row, p);
            }
        }
        true
    }

    /// Renders the image.
    pub fn render(&self) -> Texton {
        self.render_unless(&AtomicBool::new(false))
            .expect("a render that cannot be cancelled ends")
    }

    /// Renders the image, or returns `None` once `cancel` is set (checked before every row): for
    /// front ends that stop on a signal (Python's Ctrl-C).
    pub fn render_unless(&self, cancel: &AtomicBool) -> Option<Texton> {
        let (w, h) = (self.settings.width, self.settings.height);
        let nc = self.shader.channel_count();
        let spp = self.strata.count();
        let mut radiance = vec![0f32; w * h * nc];
        let mut single = vec![0f32; w * h * nc];
        let mut class_counts = vec![[0u16; 3]; w * h];
        let mut stats = TextonStats::default();
        let finished = self.for_each_pixel(cancel, None, &mut |col, row, p| {
            let k = row * w + col;
            let mean = p.mean(&self.shader, spp);
            let mean_single = p.mean_single(&self.shader, spp);
            for c in 0..nc {
                radiance[k * nc + c] = mean[c] as f32;
                single[k * nc + c] = mean_single[c] as f32;
            }
            class_counts[k] = p.classes.map(|n| n as u16);
            for c in 0..3 {
                stats.cavity_sum[c] += p.cavity_radiance[c];
                stats.cavity_single[c] += p.cavity_single[c];
            }
            stats.traced += p.traced;
            stats.traced_sq += p.traced_sq;
            for (total, n) in stats.classes.iter_mut().zip(p.classes) {
                *total += n as u64;
            }
            stats.max_cavity_sample = stats.max_cavity_sample.max(p.max_cavity_luminance);
            let lum = self.shader.channels.luminance(&mean);
            stats.max_pixel_luminance = stats.max_pixel_luminance.max(lum);
        });
        if !finished {
            return None;
        }
        let stats_cavity = stats.classes[1] + stats.classes[2];
        Some(Texton {
            width: w,
            height: h,
            channels: nc,
            samples_per_pixel: spp,
            radiance,
            single,
            class_counts,
            stats,
            plane: self.shader.plane,
            pixel_size: self.mapping.sx,
            vertical_scale: self.shader.frame.vertical_scale,
            orifice_radius: self.pit.orifice_radius(),
            field_stderr: self.shader.field_stderr(),
            resolves_lobe: self.shader.traces_enough(stats_cavity),
        })
    }

    /// The area-weighted histogram of the sample radiances (luminance for colour). With an automatic
    /// range this renders twice (once for the largest sample).
    pub fn histogram(&self, spec: &HistogramSpec) -> Result<RadianceHistogram, Error> {
        Ok(self
            .histogram_unless(spec, &AtomicBool::new(false))?
            .expect("a histogram that cannot be cancelled ends"))
    }

    /// [`TextonRenderer::histogram`], or `Ok(None)` once `cancel` is set (checked before every row
    /// of each rendering).
    pub fn histogram_unless(
        &self,
        spec: &HistogramSpec,
        cancel: &AtomicBool,
    ) -> Result<Option<RadianceHistogram>, Error> {
        spec.validate()?;
        let largest = match spec.range {
            Some(_) => 0.0,
            None => match self.largest_sample(spec.include_plane, cancel) {
                Some(m) => m,
                None => return Ok(None),
            },
        };
        let mut hist = spec.empty(largest)?;
        let finished = self.for_each_pixel(cancel, Some(&mut hist), &mut |_, _, _| {});
        Ok(finished.then_some(hist))
    }

    /// The largest sample radiance (luminance) over the cavity, and over the plane too when
    /// `include_plane` and the image shows some plane; `None` once `cancel` is set.
    fn largest_sample(&self, include_plane: bool, cancel: &AtomicBool) -> Option<f64> {
        let mut max = 0.0f64;
        let mut plane_seen = false;
        let finished = self.for_each_pixel(cancel, None, &mut |_, _, p| {
            max = max.max(p.max_cavity_luminance);
            plane_seen |= p.classes[0] > 0;
        });
        if include_plane && plane_seen {
            max = max.max(self.shader.channels.luminance(&self.shader.plane));
        }
        finished.then_some(max)
    }
}

fn check_side(name: &'static str, n: usize) -> Result<(), Error> {
    if n == 0 || n > MAX_TEXTON_SIDE {
        Err(Error::out_of_range(
            name,
            n as f64,
            format!("[1, {MAX_TEXTON_SIDE}] pixels"),
        ))
    } else {
        Ok(())
    }
}

/// Renders the texton of a pit of aperture `aperture` (radians, (0, π/2]).
pub fn render_texton(
    aperture: f64,
    scene: &Scene,
    settings: &TextonSettings,
) -> Result<Texton, Error> {
    Ok(TextonRenderer::new(aperture, scene, settings)?.render())
}

/// The radiance histogram of the texton of a pit of aperture `aperture` (radians).
pub fn texton_histogram(
    aperture: f64,
    scene: &Scene,
    settings: &TextonSettings,
    spec: &HistogramSpec,
) -> Result<RadianceHistogram, Error> {
    TextonRenderer::new(aperture, scene, settings)?.histogram(spec)
}

/// Sums over all samples of a texton.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct TextonStats {
    /// Σ radiance over the samples inside the orifice, per channel.
    cavity_sum: [f64; 3],
    /// Σ singly scattered radiance inside the orifice, per channel.
    cavity_single: [f64; 3],
    /// Samples per class (plane, lit, shadowed).
    classes: [u64; 3],
    /// Largest sample luminance inside the orifice.
    max_cavity_sample: f64,
    /// Largest pixel luminance.
    max_pixel_luminance: f64,
    /// Σ and Σ² of the traced interreflected luminance over the orifice samples (glossy walls).
    traced: f64,
    traced_sq: f64,
}

/// A rendered texton: linear radiance (per unit normal irradiance) per pixel and channel, its singly
/// scattered part, and per pixel how many samples showed the plane, the lit cavity and the shadowed
/// cavity. Row 0 is the top of the image (the far side from the viewer).
#[derive(Clone, Debug, PartialEq)]
pub struct Texton {
    width: usize,
    height: usize,
    channels: usize,
    samples_per_pixel: u32,
    radiance: Vec<f32>,
    single: Vec<f32>,
    class_counts: Vec<[u16; 3]>,
    stats: TextonStats,
    plane: [f64; 3],
    pixel_size: f64,
    vertical_scale: f64,
    orifice_radius: f64,
    /// Standard error of the uniform body field (glossy walls).
    field_stderr: f64,
    /// Whether the orifice's samples traced enough paths to resolve the walls' lobe.
    resolves_lobe: bool,
}

impl Texton {
    /// Width, pixels.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height, pixels.
    pub fn height(&self) -> usize {
        self.height
    }
    /// Channels per pixel: 1 (grey) or 3 (linear sRGB).
    pub fn channels(&self) -> usize {
        self.channels
    }
    /// Samples per pixel.
    pub fn samples_per_pixel(&self) -> u32 {
        self.samples_per_pixel
    }
    /// Pixel side in units of the pit's sphere radius (image plane).
    pub fn pixel_size(&self) -> f64 {
        self.pixel_size
    }
    /// Radiance, row-major, `channels` values per pixel.
    pub fn radiance(&self) -> &[f32] {
        &self.radiance
    }
    /// Singly scattered radiance (the plane counts as single scattering), laid out as `radiance`.
    pub fn single(&self) -> &[f32] {
        &self.single
    }
    /// Multiply scattered radiance (radiance − single), laid out as `radiance`.
    pub fn multiple(&self) -> Vec<f32> {
        self.radiance
            .iter()
            .zip(&self.single)
            .map(|(t, s)| t - s)
            .collect()
    }
    /// The radiance values of pixel `(x, y)` (`channels` values).
    pub fn pixel(&self, x: usize, y: usize) -> &[f32] {
        let k = (y * self.width + x) * self.channels;
        &self.radiance[k..k + self.channels]
    }
    /// Fractions of pixel `(x, y)` showing the plane, the lit cavity and the shadowed cavity.
    pub fn class_fractions(&self, x: usize, y: usize) -> [f64; 3] {
        let n = self.samples_per_pixel as f64;
        self.class_counts[y * self.width + x].map(|c| c as f64 / n)
    }
    /// What most of pixel `(x, y)` shows (ties go to the lower class index).
    pub fn pixel_class(&self, x: usize, y: usize) -> PixelClass {
        let c = self.class_counts[y * self.width + x];
        let mut best = 0;
        for k in 1..3 {
            if c[k] > c[best] {
                best = k;
            }
        }
        PixelClass::ALL[best]
    }
    /// The plane radiance `ρ/π cos θi` per channel.
    pub fn plane_radiance(&self) -> Vec<f64> {
        self.plane[..self.channels].to_vec()
    }
    /// Mean radiance over the whole image, per channel.
    pub fn mean_radiance(&self) -> Vec<f64> {
        let n = self.total_samples() as f64;
        let plane = self.stats.classes[0] as f64;
        (0..self.channels)
            .map(|c| (self.stats.cavity_sum[c] + plane * self.plane[c]) / n)
            .collect()
    }
    /// Mean radiance over the samples inside the orifice, per channel; equals the pit BRDF times
    /// cos θi (MATH.md §5). `None` if no sample fell inside the orifice.
    pub fn orifice_mean_radiance(&self) -> Option<Vec<f64>> {
        let n = self.cavity_samples();
        (n > 0).then(|| {
            (0..self.channels)
                .map(|c| self.stats.cavity_sum[c] / n as f64)
                .collect()
        })
    }
    /// Mean singly and multiply scattered radiance over the orifice, per channel (they add up to
    /// [`Texton::orifice_mean_radiance`]; compare with `f_single cos θi` and `f_multiple cos θi`).
    pub fn orifice_mean_parts(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        let total = self.orifice_mean_radiance()?;
        let n = self.cavity_samples() as f64;
        let single: Vec<f64> = (0..self.channels)
            .map(|c| self.stats.cavity_single[c] / n)
            .collect();
        let multiple = total.iter().zip(&single).map(|(t, s)| t - s).collect();
        Some((single, multiple))
    }
    /// Standard error of the mean interreflected radiance (luminance) over the orifice: 0 for
    /// matte walls (exact); for glossy walls the path-traced part's, from the spread of its
    /// samples (conservative: the spread includes the field's variation over the cavity), and
    /// the uniform body field's, in quadrature. `None` where the orifice's samples traced fewer
    /// than 10/α² paths ([`crate::brdf::glossy::GlossyPathTrace::min_samples`]): their mean then
    /// misses most of the lobe's peak while their spread stays small (a 96² texton with 16 samples
    /// per pixel at α = 1e-4 was 49 of these standard errors below the model).
    pub fn orifice_multiple_stderr(&self) -> Option<f64> {
        if !self.resolves_lobe {
            return None;
        }
        let n = self.cavity_samples() as f64;
        if n < 2.0 {
            return Some(self.field_stderr);
        }
        let mean = self.stats.traced / n;
        let var = ((self.stats.traced_sq / n - mean * mean) * n / (n - 1.0)).max(0.0);
        Some((var / n).sqrt().hypot(self.field_stderr))
    }
    /// Fraction of the samples inside the orifice (the realised pit coverage of the image).
    pub fn sampled_orifice_fraction(&self) -> f64 {
        self.cavity_samples() as f64 / self.total_samples() as f64
    }
    /// The exact fraction of the image area inside the orifice, `π sin²Ψ cos θo / (W H s²)` in the
    /// view projection (`cos θo` → 1 in the plane projection), when the orifice lies inside the image.
    pub fn orifice_fraction(&self) -> f64 {
        let r = self.orifice_radius;
        let (w, h) = (
            self.width as f64 * self.pixel_size,
            self.height as f64 * self.pixel_size,
        );
        if 2.0 * r <= w * (1.0 + 1e-12) && 2.0 * r / self.vertical_scale <= h * (1.0 + 1e-12) {
            // as a product of ratios: r² and w·h underflow for tiny apertures (Ψ = 1e-170 rad)
            std::f64::consts::PI * (r / w) * (r / h) / self.vertical_scale
        } else {
            self.sampled_orifice_fraction()
        }
    }
    /// Samples per class over the image (plane, lit, shadowed).
    pub fn class_samples(&self) -> [u64; 3] {
        self.stats.classes
    }
    /// The largest sample radiance (luminance) inside the orifice.
    pub fn max_cavity_sample(&self) -> f64 {
        self.stats.max_cavity_sample
    }
    /// The largest pixel radiance (luminance for colour): the "maximum = white" exposure.
    pub fn max_pixel(&self) -> f64 {
        self.stats.max_pixel_luminance
    }
    /// The largest value of any channel of any pixel.
    pub fn max_channel_value(&self) -> f64 {
        self.radiance.iter().fold(0.0f64, |m, &v| m.max(v as f64))
    }
    fn total_samples(&self) -> u64 {
        self.stats.classes.iter().sum()
    }
    fn cavity_samples(&self) -> u64 {
        self.stats.classes[1] + self.stats.classes[2]
    }
}

//! Textures: images of a [`Layout`] of many pits (MATH.md §5; paper §4.2: "by repeating such textons
//! according to the distribution of pits we find the texture of the pitted surface").
//!
//! The image shows the plane region `[0, W] × [0, H · s]` of the image-aligned plane frame (pixel =
//! one plane unit horizontally; `s = 1/cos θo` in the view projection, 1 in the plane projection);
//! plane coordinates wrap modulo the layout's periodic patch, so a layout made for
//! [`texture_domain`] fills the image exactly once and the texture tiles. A uniform grid over the
//! patch gives the pit under a sample in constant time. Rendering goes by rectangles of rows
//! ([`TextureRenderer::render_window`]), in parallel over rows with rayon when the `parallel`
//! feature is on, so memory stays bounded by the band for any image size; results do not depend on
//! the band size or the number of threads.

use super::histogram::{HistogramSpec, RadianceHistogram};
use super::layout::{wrap_delta, Layout};
use super::shading::{shade_pixel, ImageMapping, Locate, Shader};
use super::{PixelClass, PixelRect, Projection, Scene, Strata};
use crate::brdf::{Brdf, Exact};
use crate::error::Error;
use crate::geometry::Direction;
use std::sync::atomic::{AtomicBool, Ordering};

/// The largest texture side, pixels.
pub const MAX_TEXTURE_SIDE: usize = 1 << 17;

/// Size and sampling of a texture image.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureSettings {
    /// Image width, pixels (1 to 131072).
    pub width: usize,
    /// Image height, pixels (1 to 131072).
    pub height: usize,
    /// Samples per pixel, a perfect square in [1, 1024] (stratified `k × k`).
    pub samples_per_pixel: u32,
    /// View or rectified plane projection.
    pub projection: Projection,
    /// `None`: samples at the strata centres; `Some(seed)`: jittered within the strata.
    pub jitter_seed: Option<u64>,
}

impl Default for TextureSettings {
    /// 512 × 512 pixels, 4 jittered samples per pixel (seed 1), view projection.
    fn default() -> Self {
        TextureSettings {
            width: 512,
            height: 512,
            samples_per_pixel: 4,
            projection: Projection::View,
            jitter_seed: Some(1),
        }
    }
}

impl TextureSettings {
    fn validate(&self) -> Result<(), Error> {
        for (name, v) in [
            ("texture width", self.width),
            ("texture height", self.height),
        ] {
            if v == 0 || v > MAX_TEXTURE_SIDE {
                return Err(Error::out_of_range(
                    name,
                    v as f64,
                    format!("[1, {MAX_TEXTURE_SIDE}] pixels"),
                ));
            }
        }
        Ok(())
    }
}

/// The periodic patch (plane units, pixel = 1) that a `width × height` texture seen from `exitant`
/// shows exactly once: `(width, height / cos θo)` in the view projection, `(width, height)` in the
/// plane projection. Lay pits out on it for a tileable texture whose mean is exactly the model's.
pub fn texture_domain(
    width: usize,
    height: usize,
    projection: Projection,
    exitant: &Direction,
) -> Result<(f64, f64), Error> {
    let scene = Scene::new(Direction::NORMAL, *exitant, super::Albedo::Grey(0.5));
    let frame = super::shading::ViewFrame::new(&scene, projection)?;
    Ok((width as f64, height as f64 * frame.vertical_scale))
}

/// A pit as the renderer stores it.
#[derive(Clone, Copy, Debug)]
struct GridPit {
    x: f64,
    y: f64,
    /// Squared orifice radius, plane units².
    r2: f64,
    /// 1 / sphere radius: plane units → unit-sphere units (`2 sin Ψ / d`).
    inv_radius: f64,
    /// Index into the shader's apertures.
    aperture: u32,
}

/// A uniform grid over the periodic patch; cell `c` lists the pits whose bounding boxes touch it.
struct PitGrid {
    width: f64,
    height: f64,
    nx: usize,
    ny: usize,
    inv_cw: f64,
    inv_ch: f64,
    starts: Vec<u32>,
    entries: Vec<u32>,
    pits: Vec<GridPit>,
}

impl PitGrid {
    fn new(layout: &Layout, apertures: &[f64]) -> PitGrid {
        let (w, h) = (layout.width(), layout.height());
        let n = layout.pits().len();
        // cells of half the largest diameter, at most ~4 per pit and 2²⁶ in all
        let mut cell = 0.5 * layout.max_diameter();
        let limit = (4 * n).clamp(1, 1 << 26) as f64;
        cell = cell.max((w * h / limit).sqrt());
        if cell.is_nan() || cell <= 0.0 {
            cell = w.max(h);
        }
        let nx = ((w / cell).floor() as usize).max(1);
        let ny = ((h / cell).floor() as usize).max(1);
        let (cw, ch) = (w / nx as f64, h / ny as f64);
        // pits in row-major cell order of their centres, for memory locality along image rows
        let mut order: Vec<(usize, usize)> = layout
            .pits()
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let i = ((p.x / cw) as usize).min(nx - 1);
                let j = ((p.y / ch) as usize).min(ny - 1);
                (j * nx + i, k)
            })
            .collect();
        order.sort_unstable();
        let pits: Vec<GridPit> = order
            .iter()
            .map(|&(_, k)| &layout.pits()[k])
            .map(|p| {
                let a = apertures.partition_point(|&x| x < p.aperture) as u32;
                let r = 0.5 * p.diameter;
                GridPit {
                    x: p.x,
                    y: p.y,
                    r2: r * r,
                    inv_radius: p.aperture.sin() / r,
                    aperture: a,
                }
            })
            .collect();
        let cells_of = |p: &GridPit| {
            let r = p.r2.sqrt();
            let span = |lo: f64, hi: f64, inv: f64, n: usize| {
                let (a, b) = ((lo * inv).floor() as i64, (hi * inv).floor() as i64);
                let count = ((b - a + 1) as usize).min(n);
                (a.rem_euclid(n as i64) as usize, count)
            };
            let (i0, ci) = span(p.x - r, p.x + r, 1.0 / cw, nx);
            let (j0, cj) = span(p.y - r, p.y + r, 1.0 / ch, ny);
            (0..cj)
                .flat_map(move |dj| (0..ci).map(move |di| ((j0 + dj) % ny) * nx + (i0 + di) % nx))
        };
        let mut counts = vec![0u32; nx * ny + 1];
        for p in &pits {
            for c in cells_of(p) {
                counts[c + 1] += 1;
            }
        }
        for k in 1..counts.len() {
            counts[k] += counts[k - 1];
        }
        let starts = counts;
        let mut fill = starts.clone();
        let mut entries = vec![0u32; starts[nx * ny] as usize];
        for (k, p) in pits.iter().enumerate() {
            for c in cells_of(p) {
                entries[fill[c] as usize] = k as u32;
                fill[c] += 1;
            }
        }
        PitGrid {
            width: w,
            height: h,
            nx,
            ny,
            inv_cw: 1.0 / cw,
            inv_ch: 1.0 / ch,
            starts,
            entries,
            pits,
        }
    }
}

impl Locate for PitGrid {
    #[inline]
    fn locate(&self, x: f64, y: f64) -> Option<(usize, f64, f64)> {
        let x = wrap_coordinate(x, self.width);
        let y = wrap_coordinate(y, self.height);
        let i = ((x * self.inv_cw) as usize).min(self.nx - 1);
        let j = ((y * self.inv_ch) as usize).min(self.ny - 1);
        let c = j * self.nx + i;
        let (a, b) = (self.starts[c] as usize, self.starts[c + 1] as usize);
        for &k in &self.entries[a..b] {
            let p = &self.pits[k as usize];
            let dx = wrap_delta(x - p.x, self.width);
            let dy = wrap_delta(y - p.y, self.height);
            if dx * dx + dy * dy <= p.r2 {
                return Some((p.aperture as usize, dx * p.inv_radius, dy * p.inv_radius));
            }
        }
        None
    }
}

/// `v` reduced into `[0, period)`; cheap for the usual `v ∈ [0, period]`.
#[inline]
fn wrap_coordinate(v: f64, period: f64) -> f64 {
    if v >= 0.0 && v < period {
        v
    } else {
        let r = v.rem_euclid(period);
        if r >= period {
            0.0
        } else {
            r
        }
    }
}

/// Sums over the samples of a rendered region.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Samples rendered.
    pub samples: u64,
    /// Samples per class (plane, lit cavity, shadowed cavity).
    pub class_samples: [u64; 3],
    /// Σ sample radiance per channel (unused channels 0).
    pub radiance_sum: [f64; 3],
    /// Largest value of any channel of any pixel (the "maximum = white" exposure).
    pub max_channel: f64,
    /// Largest luminance of a cavity sample (0 when none).
    pub max_cavity_sample: f64,
    /// Σ of the luminance of the path-traced interreflected radiance over the cavity samples
    /// (glossy walls; 0 for matte walls, whose interreflection is exact).
    pub traced_sum: f64,
    /// Σ of its square.
    pub traced_sq: f64,
}

impl RenderStats {
    /// Adds another region's sums.
    pub fn merge(&mut self, other: &RenderStats) {
        self.samples += other.samples;
        for c in 0..3 {
            self.class_samples[c] += other.class_samples[c];
            self.radiance_sum[c] += other.radiance_sum[c];
        }
        self.max_channel = self.max_channel.max(other.max_channel);
        self.max_cavity_sample = self.max_cavity_sample.max(other.max_cavity_sample);
        self.traced_sum += other.traced_sum;
        self.traced_sq += other.traced_sq;
    }
    /// Standard error of the image's mean radiance (luminance) due to the path-traced
    /// interreflection (glossy walls; 0 for matte walls): from the spread of the cavity samples'
    /// traced values, conservative since the spread includes the field's variation.
    pub fn traced_stderr(&self) -> f64 {
        let n = (self.class_samples[1] + self.class_samples[2]) as f64;
        if n < 2.0 || self.samples == 0 {
            return 0.0;
        }
        let mean = self.traced_sum / n;
        let var = ((self.traced_sq / n - mean * mean) * n / (n - 1.0)).max(0.0);
        (n * var).sqrt() / self.samples as f64
    }
    /// Mean sample radiance for each of `channels` channels.
    pub fn mean_radiance(&self, channels: usize) -> Vec<f64> {
        let n = self.samples.max(1) as f64;
        self.radiance_sum[..channels]
            .iter()
            .map(|s| s / n)
            .collect()
    }
    /// Fraction of the samples that fell inside an orifice.
    pub fn cavity_fraction(&self) -> f64 {
        (self.class_samples[1] + self.class_samples[2]) as f64 / self.samples.max(1) as f64
    }
    /// Fraction of the samples showing `class`.
    pub fn class_fraction(&self, class: PixelClass) -> f64 {
        self.class_samples[class.index()] as f64 / self.samples.max(1) as f64
    }
}

/// A rendered rectangle of a texture: linear radiance (per unit normal irradiance), row-major,
/// `channels` values per pixel, with its sums and optionally its histogram.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// The pixels rendered.
    pub rect: PixelRect,
    /// Channels per pixel (1 or 3).
    pub channels: usize,
    /// Radiance values, `rect.width · rect.height · channels`.
    pub radiance: Vec<f32>,
    /// Sums over the samples.
    pub stats: RenderStats,
    /// The samples' histogram, when one was asked for.
    pub histogram: Option<RadianceHistogram>,
}

/// A validated texture set-up: a layout, a scene and the image settings.
pub struct TextureRenderer {
    settings: TextureSettings,
    shader: Shader,
    strata: Strata,
    grid: PitGrid,
    mapping: ImageMapping,
    model: [f64; 3],
    coverage: f64,
}

impl TextureRenderer {
    /// Validates everything and builds the pit grid. The scene's directions and albedo apply to every
    /// pit.
    pub fn new(
        layout: &Layout,
        scene: &Scene,
        settings: &TextureSettings,
    ) -> Result<TextureRenderer, Error> {
        settings.validate()?;
        let strata = Strata::new(settings.samples_per_pixel, settings.jitter_seed)?;
        let apertures: Vec<f64> = layout.aperture_weights().iter().map(|a| a.0).collect();
        let shader = Shader::new(scene, settings.projection, &apertures)?;
        let cos_i = shader.frame.cos_theta_i();
        let model = shader.channels.try_combine(|rho| {
            let surface = layout.surface(rho)?;
            let f = match (&scene.walls, &shader.gloss) {
                (Some(w), Some(_)) => super::glossy::model_brdf(surface, w, scene)?,
                _ => {
                    Exact::new(surface)
                        .checked_eval(&scene.incident, &scene.exitant)?
                        .total
                }
            };
            Ok(f * cos_i)
        })?;
        let vs = shader.frame.vertical_scale;
        let mapping = ImageMapping {
            x0: 0.0,
            y0: settings.height as f64 * vs,
            sx: 1.0,
            sy: vs,
            width: settings.width,
        };
        Ok(TextureRenderer {
            settings: settings.clone(),
            grid: PitGrid::new(layout, &apertures),
            shader,
            strata,
            mapping,
            model,
            coverage: layout.coverage(),
        })
    }

    /// Image width, pixels.
    pub fn width(&self) -> usize {
        self.settings.width
    }
    /// Image height, pixels.
    pub fn height(&self) -> usize {
        self.settings.height
    }
    /// Channels per pixel (1 grey, 3 linear sRGB).
    pub fn channels(&self) -> usize {
        self.shader.channel_count()
    }
    /// Samples per pixel.
    pub fn samples_per_pixel(&self) -> u32 {
        self.strata.count()
    }
    /// Samples in the whole image.
    pub fn total_samples(&self) -> u64 {
        self.settings.width as u64 * self.settings.height as u64 * self.strata.count() as u64
    }
    /// The layout's realised coverage.
    pub fn coverage(&self) -> f64 {
        self.coverage
    }
    /// The model's mean radiance per channel: the realised surface's exact BRDF times cos θi
    /// (MATH.md §4–5), which the mean of a texture showing the patch once must equal. For glossy
    /// walls it is the core's glossy model ([`crate::brdf::glossy::Glossy`]: exact single
    /// scattering, its own approximation of the interreflection), which the path-traced image
    /// checks rather than reproduces.
    pub fn model_radiance(&self) -> Vec<f64> {
        self.model[..self.channels()].to_vec()
    }
    /// Standard error (luminance) of the mean radiance of a region with `stats` due to the
    /// interreflection of glossy walls: the traced part's ([`RenderStats::traced_stderr`]) and,
    /// in quadrature, the largest uniform body field's times the cavity fraction. 0 for matte
    /// walls (exact). `None` where the region's cavity samples traced fewer than 10/α² paths
    /// ([`crate::brdf::glossy::GlossyPathTrace::min_samples`]), which miss most of the lobe's
    /// peak while their spread stays small.
    pub fn interreflection_stderr(&self, stats: &RenderStats) -> Option<f64> {
        let cavity = stats.class_samples[1] + stats.class_samples[2];
        self.shader.traces_enough(cavity).then(|| {
            stats
                .traced_stderr()
                .hypot(self.shader.field_stderr() * stats.cavity_fraction())
        })
    }
    /// The plane radiance `ρ/π cos θi` per channel.
    pub fn plane_radiance(&self) -> Vec<f64> {
        self.shader.plane[..self.channels()].to_vec()
    }
    /// Luminance of a channel vector (the value itself for grey).
    pub fn luminance(&self, values: &[f64]) -> f64 {
        let mut v = [0.0; 3];
        v[..values.len().min(3)].copy_from_slice(&values[..values.len().min(3)]);
        self.shader.channels.luminance(&v)
    }
    /// The largest sample luminance a region with `stats` showed, over the cavity and (when
    /// `include_plane` and the region shows some plane) the plane: the automatic histogram range.
    pub fn largest_sample(&self, stats: &RenderStats, include_plane: bool) -> f64 {
        let mut m = stats.max_cavity_sample;
        if include_plane && stats.class_samples[0] > 0 {
            m = m.max(self.shader.channels.luminance(&self.shader.plane));
        }
        m
    }

    /// Renders a rectangle of the image, counting its samples into a copy of `histogram` when given
    /// (an empty histogram fixing bins and range).
    pub fn render_window(
        &self,
        rect: PixelRect,
        histogram: Option<&RadianceHistogram>,
    ) -> Result<Band, Error> {
        rect.check_inside(self.settings.width, self.settings.height)?;
        let nc = self.channels();
        let mut radiance = vec![0f32; rect.area() * nc];
        let row_len = rect.width * nc;
        let render =
            |(r, out): (usize, &mut [f32])| self.render_row(rect, rect.y + r, out, histogram);
        #[cfg(feature = "parallel")]
        let rows: Vec<RowResult> = {
            use rayon::prelude::*;
            radiance
                .par_chunks_mut(row_len)
                .enumerate()
                .map(render)
                .collect()
        };
        #[cfg(not(feature = "parallel"))]
        let rows: Vec<RowResult> = radiance
            .chunks_mut(row_len)
            .enumerate()
            .map(render)
            .collect();
        let mut stats = RenderStats::default();
        let mut hist = histogram.cloned();
        for row in &rows {
            stats.merge(&row.stats);
            if let (Some(h), Some(rh)) = (hist.as_mut(), row.histogram.as_ref()) {
                h.merge(rh)?;
            }
        }
        Ok(Band {
            rect,
            channels: nc,
            radiance,
            stats,
            histogram: hist,
        })
    }

    /// Renders rows `y0 .. y0 + rows` over the full width.
    pub fn render_band(
        &self,
        y0: usize,
        rows: usize,
        histogram: Option<&RadianceHistogram>,
    ) -> Result<Band, Error> {
        self.render_window(PixelRect::new(0, y0, self.settings.width, rows), histogram)
    }

    /// Renders the whole image in memory (small images; stream large ones with
    /// [`TextureRenderer::render_band`]).
    pub fn render(&self) -> Result<Band, Error> {
        self.render_band(0, self.settings.height, None)
    }

    /// Renders a rectangle band by band without keeping the pixels: its sums and, when `histogram`
    /// is given, its histogram. `progress` is called with the rows done so far.
    pub fn scan(
        &self,
        rect: PixelRect,
        histogram: Option<&RadianceHistogram>,
        progress: &mut dyn FnMut(usize),
    ) -> Result<(RenderStats, Option<RadianceHistogram>), Error> {
        Ok(self
            .scan_unless(rect, histogram, progress, &AtomicBool::new(false))?
            .expect("a scan that cannot be cancelled ends"))
    }

    /// [`TextureRenderer::scan`], or `Ok(None)` once `cancel` is set (checked before every band).
    fn scan_unless(
        &self,
        rect: PixelRect,
        histogram: Option<&RadianceHistogram>,
        progress: &mut dyn FnMut(usize),
        cancel: &AtomicBool,
    ) -> Result<Option<(RenderStats, Option<RadianceHistogram>)>, Error> {
        rect.check_inside(self.settings.width, self.settings.height)?;
        let band_rows = (1 << 20) / rect.width.max(1);
        let band_rows = band_rows.clamp(1, 256);
        let mut stats = RenderStats::default();
        let mut hist = histogram.cloned();
        let mut y = rect.y;
        while y < rect.y + rect.height {
            if cancel.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let rows = band_rows.min(rect.y + rect.height - y);
            let band =
                self.render_window(PixelRect::new(rect.x, y, rect.width, rows), histogram)?;
            stats.merge(&band.stats);
            if let (Some(h), Some(bh)) = (hist.as_mut(), band.histogram.as_ref()) {
                h.merge(bh)?;
            }
            y += rows;
            progress(y - rect.y);
        }
        Ok(Some((stats, hist)))
    }

    /// The area-weighted radiance histogram of a rectangle (the whole image when `None`); with an
    /// automatic range the region is rendered twice.
    pub fn histogram(
        &self,
        rect: Option<PixelRect>,
        spec: &HistogramSpec,
    ) -> Result<RadianceHistogram, Error> {
        Ok(self
            .histogram_unless(rect, spec, &AtomicBool::new(false))?
            .expect("a histogram that cannot be cancelled ends"))
    }

    /// [`TextureRenderer::histogram`], or `Ok(None)` once `cancel` is set (checked before every
    /// band of each scan): for front ends that stop on a signal (Python's Ctrl-C).
    pub fn histogram_unless(
        &self,
        rect: Option<PixelRect>,
        spec: &HistogramSpec,
        cancel: &AtomicBool,
    ) -> Result<Option<RadianceHistogram>, Error> {
        spec.validate()?;
        let rect =
            rect.unwrap_or_else(|| PixelRect::new(0, 0, self.settings.width, self.settings.height));
        let largest = match spec.range {
            Some(_) => 0.0,
            None => match self.scan_unless(rect, None, &mut |_| {}, cancel)? {
                Some((stats, _)) => self.largest_sample(&stats, spec.include_plane),
                None => return Ok(None),
            },
        };
        let empty = spec.empty(largest)?;
        Ok(self
            .scan_unless(rect, Some(&empty), &mut |_| {}, cancel)?
            .map(|(_, hist)| hist.unwrap_or(empty)))
    }

    fn render_row(
        &self,
        rect: PixelRect,
        row: usize,
        out: &mut [f32],
        histogram: Option<&RadianceHistogram>,
    ) -> RowResult {
        let nc = self.channels();
        let spp = self.strata.count();
        let mut stats = RenderStats::default();
        let mut hist = histogram.cloned();
        for (k, col) in (rect.x..rect.x + rect.width).enumerate() {
            let p = shade_pixel(
                &self.shader,
                &self.grid,
                &self.mapping,
                &self.strata,
                col,
                row,
                hist.as_mut(),
            );
            let mean = p.mean(&self.shader, spp);
            for c in 0..nc {
                out[k * nc + c] = mean[c] as f32;
                stats.radiance_sum[c] += mean[c] * spp as f64;
                stats.max_channel = stats.max_channel.max(mean[c]);
            }
            for (total, n) in stats.class_samples.iter_mut().zip(p.classes) {
                *total += n as u64;
            }
            stats.max_cavity_sample = stats.max_cavity_sample.max(p.max_cavity_luminance);
            stats.traced_sum += p.traced;
            stats.traced_sq += p.traced_sq;
        }
        stats.samples = rect.width as u64 * spp as u64;
        RowResult {
            stats,
            histogram: hist,
        }
    }
}

struct RowResult {
    stats: RenderStats,
    histogram: Option<RadianceHistogram>,
}

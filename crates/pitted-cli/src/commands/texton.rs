//! `pitted texton`: the image of one pit and the plane around it (paper fig. 13), as PNG or OpenEXR,
//! with optional statistics as JSON.

use super::imaging_args::{parse_size, HistogramArgs, ImageOutputArgs, LookArgs, SamplingArg};
use crate::images::{
    encode_exr, encode_png, histogram_json, radiance_channel_names, BitDepth, Canvas, Exposure,
    ImageFormat, ImageRef, ImageShape,
};
use crate::output::{Transaction, WriteSeek};
use anyhow::{bail, Result};
use pitted::brdf::glossy::{Glossy, GlossySurface};
use pitted::imaging::{AlbedoChannels, PixelClass, Scene, Texton, TextonRenderer, TextonSettings};
use pitted::{Brdf, Exact, Surface};
use std::path::PathBuf;

/// Arguments of `pitted texton`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Pit aperture Ψ in degrees, in (0, 90]; 90 is the hemispherical pit.
    #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
    pub aperture: f64,
    #[command(flatten)]
    pub look: LookArgs,
    /// Image size in pixels: N (square) or WxH; the width spans the orifice and the margins.
    #[arg(long, default_value = "256")]
    pub size: String,
    /// Plane shown on each side of the orifice, in orifice radii.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub margin: f64,
    /// Seed of the jittered sampling.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub image: ImageOutputArgs,
    #[command(flatten)]
    pub histogram: HistogramArgs,
    /// Also write what each pixel shows as a PNG: plane grey, lit cavity orange, shadowed cavity
    /// blue (blended by the fraction of the pixel's samples).
    #[arg(long, value_name = "FILE.png")]
    pub class_map: Option<PathBuf>,
}

impl Args {
    /// The renderer the options describe.
    pub fn renderer(&self) -> Result<TextonRenderer> {
        let (width, height) = parse_size(&self.size)?;
        let settings = TextonSettings {
            width,
            height,
            samples_per_pixel: self.look.spp_or(16),
            margin: self.margin,
            projection: self.look.projection.into(),
            jitter_seed: self.look.jitter(SamplingArg::Centred, self.seed),
        };
        Ok(TextonRenderer::new(
            self.aperture.to_radians(),
            &self.look.scene(self.seed)?,
            &settings,
        )?)
    }
}

/// Runs `pitted texton`.
pub fn run(args: Args) -> Result<()> {
    let format = args.image.format()?;
    let exposure = Exposure::parse(&args.image.exposure)?;
    let hist_spec = args.histogram.spec(false)?;
    if let Some(p) = &args.class_map {
        if ImageFormat::of(p)? != ImageFormat::Png {
            bail!("--class-map must name a .png file");
        }
    }
    // every output location is checked first; the files are replaced together at the end, only
    // when the image, the class map and the statistics all succeeded
    let mut outputs = Transaction::new();
    let image_slot = args
        .image
        .output
        .as_deref()
        .map(|p| outputs.add(p))
        .transpose()?;
    let map_slot = args
        .class_map
        .as_deref()
        .map(|p| outputs.add(p))
        .transpose()?;
    let renderer = args.renderer()?;
    let texton = renderer.render();
    let stats = if args.image.stats {
        let scene = args.look.scene(args.seed)?;
        let hist = renderer.histogram(&hist_spec)?;
        let mut obj = texton_stats(&texton, args.aperture.to_radians(), &scene)?;
        obj["histogram"] = histogram_json(&hist);
        Some(obj)
    } else {
        None
    };
    if let (Some(slot), Some(format)) = (image_slot, format) {
        outputs.write_with(slot, |w| {
            encode_texton(w, format, &texton, exposure, args.image.bit_depth)
        })?;
    }
    if let Some(slot) = map_slot {
        outputs.write_with(slot, |w| class_map(&texton).encode_png(w, BitDepth::Eight))?;
    }
    outputs.commit()?;
    if let Some(obj) = stats {
        crate::output::print_line(&obj.to_string())?;
    }
    Ok(())
}

/// Encodes a texton: PNG (radiance) or OpenEXR (radiance, its single and multiple parts, and the
/// per-pixel fractions `plane`, `lit`, `shadowed`).
pub fn encode_texton(
    w: &mut dyn WriteSeek,
    format: ImageFormat,
    texton: &Texton,
    exposure: Exposure,
    depth: BitDepth,
) -> Result<()> {
    let out = w;
    let (w, h, nc) = (texton.width(), texton.height(), texton.channels());
    match format {
        ImageFormat::Png => encode_png(
            out,
            ImageRef::new(ImageShape::new(w, h, nc), texton.radiance())?,
            exposure.white(texton.max_channel_value()),
            depth,
        ),
        ImageFormat::Exr => {
            let base = radiance_channel_names(nc);
            let mut names: Vec<String> = base.iter().map(|s| s.to_string()).collect();
            names.extend(base.iter().map(|s| format!("single.{s}")));
            names.extend(base.iter().map(|s| format!("multiple.{s}")));
            names.extend(PixelClass::ALL.iter().map(|c| c.name().to_string()));
            let per = names.len();
            let multiple = texton.multiple();
            let mut data = Vec::with_capacity(w * h * per);
            for y in 0..h {
                for x in 0..w {
                    let k = (y * w + x) * nc;
                    data.extend_from_slice(&texton.radiance()[k..k + nc]);
                    data.extend_from_slice(&texton.single()[k..k + nc]);
                    data.extend_from_slice(&multiple[k..k + nc]);
                    data.extend(texton.class_fractions(x, y).iter().map(|&f| f as f32));
                }
            }
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            encode_exr(
                out,
                ImageRef::new(ImageShape::new(w, h, per), &data)?,
                &refs,
            )
        }
    }
}

/// The class map: plane grey, lit orange, shadowed blue, blended by sample fractions.
fn class_map(texton: &Texton) -> Canvas {
    const COLOURS: [[f32; 3]; 3] = [[0.45, 0.45, 0.45], [0.9, 0.45, 0.05], [0.03, 0.1, 0.6]];
    let mut canvas = Canvas::new(texton.width(), texton.height(), [0.0; 3]);
    for y in 0..texton.height() {
        for x in 0..texton.width() {
            let f = texton.class_fractions(x, y);
            let k = (y * texton.width() + x) * 3;
            for (c, out) in canvas.rgb[k..k + 3].iter_mut().enumerate() {
                *out = f
                    .iter()
                    .zip(&COLOURS)
                    .map(|(w, col)| *w as f32 * col[c])
                    .sum();
            }
        }
    }
    canvas
}

/// One channel vector as JSON: a number for grey, an array for colour.
fn channel_value(values: &[f64], channels: &AlbedoChannels) -> f64 {
    let mut v = [0.0; 3];
    v[..values.len()].copy_from_slice(values);
    channels.luminance(&v)
}

/// The surface model of a texton image: the image is a surface whose coverage is the orifice's
/// share of the image; its mean is `f_surface cos θi` per channel. Returns (image, pit, pit single
/// scattering), each `f cos θi`; glossy walls use the core's glossy model (exact single
/// scattering, its own interreflection approximation).
fn texton_models(
    aperture: f64,
    coverage: f64,
    scene: &Scene,
    channels: &AlbedoChannels,
) -> Result<([f64; 3], [f64; 3], [f64; 3])> {
    let cos_i = scene.incident.cos_theta();
    let eval = |rho: f64, cov: f64| -> Result<(f64, f64), pitted::Error> {
        let s = Surface::new(rho, cov, pitted::ApertureDistribution::Single(aperture))?;
        let f = match &scene.walls {
            Some(w) if w.wall().specular() > 0.0 => {
                let w = w.wall();
                let g = GlossySurface::new(s, w.specular(), w.roughness(), w.ior())?;
                Glossy::new(g).checked_eval(&scene.incident, &scene.exitant)?
            }
            _ => Exact::new(s).checked_eval(&scene.incident, &scene.exitant)?,
        };
        Ok((f.total * cos_i, f.single * cos_i))
    };
    let image = channels.try_combine(|rho| Ok(eval(rho, coverage)?.0))?;
    let (mut pit, mut pit_single) = ([0.0; 3], [0.0; 3]);
    for &(rho, w) in channels.samples() {
        let (t, s1) = eval(rho, 1.0)?;
        for c in 0..channels.channel_count() {
            pit[c] += w[c] * t;
            pit_single[c] += w[c] * s1;
        }
    }
    Ok((image, pit, pit_single))
}

/// The statistics object of a texton (without the histogram).
pub fn texton_stats(texton: &Texton, aperture: f64, scene: &Scene) -> Result<serde_json::Value> {
    let channels = scene.albedo.channels()?;
    let nc = texton.channels();
    let coverage = texton.orifice_fraction();
    let (image_model, pit_model, pit_single) = texton_models(aperture, coverage, scene, &channels)?;
    let mean = texton.mean_radiance();
    let orifice = texton
        .orifice_mean_radiance()
        .unwrap_or_else(|| vec![0.0; nc]);
    let (single, multiple) = texton
        .orifice_mean_parts()
        .unwrap_or_else(|| (vec![0.0; nc], vec![0.0; nc]));
    let lum = |v: &[f64]| channel_value(v, &channels);
    let mut obj = serde_json::json!({
        "mean_radiance": lum(&mean),
        "model_radiance": lum(&image_model[..nc]),
        "coverage": coverage,
        "sampled_coverage": texton.sampled_orifice_fraction(),
        "orifice_mean_radiance": lum(&orifice),
        "pit_model_radiance": lum(&pit_model[..nc]),
        "orifice_single_radiance": lum(&single),
        "orifice_multiple_radiance": lum(&multiple),
        "orifice_multiple_stderr": texton.orifice_multiple_stderr(),
        "pit_single_model_radiance": lum(&pit_single[..nc]),
        "plane_radiance": lum(&texton.plane_radiance()),
        "max_radiance": texton.max_pixel(),
        "width": texton.width(),
        "height": texton.height(),
        "samples_per_pixel": texton.samples_per_pixel(),
        "channels": nc,
    });
    if nc == 3 {
        obj["mean_radiance_rgb"] = serde_json::json!(mean);
        obj["model_radiance_rgb"] = serde_json::json!(&image_model[..3]);
        obj["orifice_mean_radiance_rgb"] = serde_json::json!(orifice);
        obj["pit_model_radiance_rgb"] = serde_json::json!(&pit_model[..3]);
    }
    Ok(obj)
}

//! `pitted histogram`: the area-weighted radiance histogram (paper fig. 14) of a texton or of a
//! texture region, as CSV (and optionally a bar chart PNG).

use super::imaging_args::{parse_region, HistogramArgs, LayoutArgs, LookArgs, SamplingArg};
use crate::images::{write_histogram_csv, Canvas};
use crate::output::{or_stdout, Transaction};
use anyhow::{bail, Result};
use pitted::imaging::{PixelRect, TextonRenderer, TextonSettings};
use std::path::PathBuf;

/// Of what the histogram is taken.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// One pit with a margin of plane (as `pitted texton`).
    Texton,
    /// A laid-out texture (as `pitted texture`).
    Texture,
}

/// Arguments of `pitted histogram`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Histogram of a texton or of a texture.
    #[arg(long = "of", value_enum, default_value_t = Source::Texton)]
    pub source: Source,
    #[command(flatten)]
    pub look: LookArgs,
    /// Pits (--layout, --coverage, --diameter, --apertures, --aperture-range, --seed apply to
    /// textures; a texton uses --aperture).
    #[command(flatten)]
    pub layout: LayoutArgs,
    /// Image size in pixels: N or WxH [default: 256 for textons, 512x512 for textures].
    #[arg(long)]
    pub size: Option<String>,
    /// Texton only: plane shown on each side of the orifice, in orifice radii.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub margin: f64,
    /// Texture only: the region "WxH+X+Y" in pixels (default: the whole image).
    #[arg(long)]
    pub region: Option<String>,
    #[command(flatten)]
    pub histogram: HistogramArgs,
    /// Output CSV file (default: stdout). Written completely or not at all.
    #[arg(long, short = 'o', value_name = "FILE.csv")]
    pub output: Option<PathBuf>,
    /// Also draw the histogram as a bar chart PNG (shadowed dark, lit blue-grey, plane tan; red
    /// ticks at the plane radiance).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

/// Runs `pitted histogram`.
pub fn run(args: Args) -> Result<()> {
    // both outputs are checked before the rendering and replaced together after it
    let mut outputs = Transaction::new();
    let csv_slot = outputs.add(or_stdout(args.output.as_deref()))?;
    let plot_slot = args.plot.as_deref().map(|p| outputs.add(p)).transpose()?;
    let (hist, plane) = match args.source {
        Source::Texton => {
            if args.region.is_some() {
                bail!("--region applies to --of texture");
            }
            if args.layout.apertures.is_some() || args.layout.aperture_range.is_some() {
                bail!("a texton has one pit: use --aperture (--apertures and --aperture-range apply to --of texture)");
            }
            let spec = args.histogram.spec(false)?;
            let (width, height) =
                super::imaging_args::parse_size(args.size.as_deref().unwrap_or("256"))?;
            let scene = args.look.scene(args.layout.seed)?;
            let settings = TextonSettings {
                width,
                height,
                samples_per_pixel: args.look.spp_or(16),
                margin: args.margin,
                projection: args.look.projection.into(),
                jitter_seed: args.look.jitter(SamplingArg::Centred, args.layout.seed),
            };
            let renderer =
                TextonRenderer::new(args.layout.aperture.to_radians(), &scene, &settings)?;
            let plane = scene.albedo.channels()?;
            let plane = plane.luminance(
                &plane.combine(|rho| rho / std::f64::consts::PI * scene.incident.cos_theta()),
            );
            (renderer.histogram(&spec)?, plane)
        }
        Source::Texture => {
            let spec = args.histogram.spec(true)?;
            let size = args.size.as_deref().unwrap_or("512x512");
            let (renderer, _) =
                super::imaging_args::texture_renderer(&args.look, &args.layout, size)?;
            let region: Option<PixelRect> = args.region.as_deref().map(parse_region).transpose()?;
            let plane = renderer.luminance(&renderer.plane_radiance());
            (renderer.histogram(region, &spec)?, plane)
        }
    };
    outputs.write_with(csv_slot, |w| write_histogram_csv(w, &hist))?;
    if let Some(slot) = plot_slot {
        let mut canvas = Canvas::new(480, 240, [1.0; 3]);
        canvas.draw_histogram(0, 0, 480, 240, &hist, Some(plane));
        outputs.write_with(slot, |w| {
            canvas.encode_png(w, crate::images::BitDepth::Eight)
        })?;
    }
    outputs.commit()
}

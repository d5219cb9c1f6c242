//! `pitted texture`: a surface of many pits laid out up to a coverage, rendered in bands of rows
//! streamed to the PNG or OpenEXR encoder (memory stays bounded for any size), with a progress bar
//! and optional statistics as JSON.

use super::imaging_args::{
    texture_renderer, HistogramArgs, ImageOutputArgs, LayoutArg, LayoutArgs, LookArgs,
};
use crate::images::{
    histogram_json, radiance_channel_names, write_exr_streamed, write_png_streamed, Exposure,
    ImageFormat, ImageShape, EXR_BLOCK_ROWS,
};
use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressStyle};
use pitted::imaging::{LayoutKind, PixelRect, RadianceHistogram, RenderStats};

/// Arguments of `pitted texture`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub layout: LayoutArgs,
    #[command(flatten)]
    pub look: LookArgs,
    /// Image size in pixels, WxH (or N for square).
    #[arg(long, default_value = "512x512")]
    pub size: String,
    #[command(flatten)]
    pub image: ImageOutputArgs,
    #[command(flatten)]
    pub histogram: HistogramArgs,
    /// Rows rendered per band (tile row) streamed to the encoder; memory grows with it.
    #[arg(long, default_value_t = 64)]
    pub tile_rows: usize,
}

/// A progress bar on stderr (hidden when stderr is not a terminal).
fn progress_bar(total: u64) -> ProgressBar {
    let bar = ProgressBar::new(total);
    if let Ok(style) = ProgressStyle::with_template(
        "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} rows ({eta} left)",
    ) {
        bar.set_style(style);
    }
    bar
}

/// Runs `pitted texture`.
pub fn run(args: Args) -> Result<()> {
    let format = args.image.format()?;
    let exposure = Exposure::parse(&args.image.exposure)?;
    let spec = args.histogram.spec(true)?;
    if args.tile_rows == 0 || args.tile_rows > 4096 {
        bail!("--tile-rows must be in [1, 4096], got {}", args.tile_rows);
    }
    if let Some(path) = &args.image.output {
        // before the layout and the rendering, which may take long
        crate::output::Destination::check(path)?;
    }
    let (renderer, layout) = texture_renderer(&args.look, &args.layout, &args.size)?;
    let (w, h) = (renderer.width(), renderer.height());
    let nc = renderer.channels();
    let want_hist = args.image.stats;
    // the exposure matters for PNG only (OpenEXR keeps linear radiance)
    let prepass = (format == Some(ImageFormat::Png) && exposure.needs_maximum())
        || (want_hist && spec.range.is_none());
    let passes = if format.is_some() { 1 } else { 0 } + if prepass { 1 } else { 0 };
    let passes = passes.max(1);
    let bar = progress_bar((passes * h) as u64);
    let full = PixelRect::new(0, 0, w, h);

    // Pass 1: the maximum (exposure) and the largest sample (histogram range).
    let mut first: Option<RenderStats> = None;
    if prepass {
        bar.set_message("scanning");
        let (stats, _) = renderer.scan(full, None, &mut |rows| bar.set_position(rows as u64))?;
        first = Some(stats);
    }
    let empty_hist: Option<RadianceHistogram> = if want_hist {
        let largest = first
            .as_ref()
            .map(|s| renderer.largest_sample(s, spec.include_plane))
            .unwrap_or(0.0);
        Some(spec.empty(largest)?)
    } else {
        None
    };

    // Pass 2: render and encode band by band (or only scan when there is no image to write).
    let offset = if prepass { h as u64 } else { 0 };
    let mut stats = RenderStats::default();
    let mut hist = empty_hist.clone();
    match (&args.image.output, format) {
        (Some(path), Some(format)) => {
            bar.set_message("rendering");
            let mut produce = |y0: usize, rows: usize| -> Result<Vec<f32>> {
                let band = renderer.render_band(y0, rows, empty_hist.as_ref())?;
                stats.merge(&band.stats);
                if let (Some(total), Some(part)) = (hist.as_mut(), band.histogram.as_ref()) {
                    total.merge(part)?;
                }
                bar.set_position(offset + (y0 + rows) as u64);
                Ok(band.radiance)
            };
            match format {
                ImageFormat::Png => {
                    let white = exposure.white(first.map(|s| s.max_channel).unwrap_or(0.0));
                    write_png_streamed(
                        path,
                        ImageShape::new(w, h, nc),
                        args.image.bit_depth,
                        white,
                        args.tile_rows,
                        &mut produce,
                    )?
                }
                ImageFormat::Exr => write_exr_streamed(
                    path,
                    w,
                    h,
                    radiance_channel_names(nc),
                    args.tile_rows.div_ceil(EXR_BLOCK_ROWS) * EXR_BLOCK_ROWS,
                    &mut produce,
                )?,
            }
        }
        _ => {
            bar.set_message("rendering");
            let (s, hh) = renderer.scan(full, empty_hist.as_ref(), &mut |rows| {
                bar.set_position(offset + rows as u64)
            })?;
            stats = s;
            hist = hh;
        }
    }
    bar.finish_and_clear();

    if args.image.stats {
        let mean = stats.mean_radiance(nc);
        let model = renderer.model_radiance();
        let mean_l = renderer.luminance(&mean);
        let model_l = renderer.luminance(&model);
        let mut obj = serde_json::json!({
            "mean_radiance": mean_l,
            "model_radiance": model_l,
            "relative_difference": if model_l != 0.0 { (mean_l - model_l) / model_l } else { 0.0 },
            "interreflection_stderr": renderer.interreflection_stderr(&stats),
            "coverage": layout.coverage(),
            "sampled_coverage": stats.cavity_fraction(),
            "requested_coverage": args.layout.coverage,
            "pits": layout.pits().len(),
            "layout": renderer_layout_name(args.layout.layout),
            "seed": args.layout.seed,
            "plane_radiance": renderer.luminance(&renderer.plane_radiance()),
            "max_radiance": stats.max_channel,
            "width": w,
            "height": h,
            "samples_per_pixel": renderer.samples_per_pixel(),
            "samples": stats.samples,
            "channels": nc,
        });
        if nc == 3 {
            obj["mean_radiance_rgb"] = serde_json::json!(mean);
            obj["model_radiance_rgb"] = serde_json::json!(model);
        }
        if let Some(h) = &hist {
            obj["histogram"] = histogram_json(h);
        }
        crate::output::print_line(&obj.to_string())?;
    }
    Ok(())
}

fn renderer_layout_name(l: LayoutArg) -> &'static str {
    LayoutKind::from(l).name()
}

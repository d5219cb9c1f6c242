//! `pitted texton-grid --grid paper` (alias `textons`): the paper's fig. 13 panel of textons of the hemispherical pit in its
//! 3 × 5 layout of (α, β, ε), each picture with its maximum as white, and the matching fig. 14 panel
//! of radiance histograms (and optionally their CSV).

use super::imaging_args::{paper_directions, parse_albedo, HistogramArgs};
use crate::images::{BitDepth, Canvas, Exposure, ImageRef, ImageShape};
use crate::output::Transaction;
use anyhow::{bail, Result};
use pitted::imaging::{
    paper_fig13_geometry, Albedo, HistogramSpec, RadianceHistogram, Scene, Texton, TextonRenderer,
    TextonSettings, PAPER_FIG13_COLUMNS, PAPER_FIG13_ROWS,
};
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Which grid of geometries.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grid {
    /// The paper's figs. 13–14: rows α = 0°, 30°, 60°; columns (β, ε) = (0°, –), (30°, 0°),
    /// (60°, 0°), (30°, 180°), (60°, 180°); the top row has only its first three.
    Paper,
}

/// Arguments of `pitted texton-grid`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The grid of geometries.
    #[arg(long, value_enum, default_value_t = Grid::Paper)]
    pub grid: Grid,
    /// Pit aperture Ψ in degrees, in (0, 90] (the paper's figures use 90).
    #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
    pub aperture: f64,
    /// Micro-scale albedo: ρ or linear-sRGB "R,G,B".
    #[arg(long, default_value = "1")]
    pub albedo: String,
    /// Side of each texton, pixels (1 to 1024).
    #[arg(long, default_value_t = 160)]
    pub size: usize,
    /// Samples per pixel (perfect square).
    #[arg(long, default_value_t = 16)]
    pub spp: u32,
    /// Plane shown on each side of the orifice, in orifice radii.
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    pub margin: f64,
    /// Gap between pictures, pixels.
    #[arg(long, default_value_t = 6)]
    pub gap: usize,
    /// Exposure of each picture: "max" (its maximum is white, as in the paper) or a radiance.
    #[arg(long, default_value = "max")]
    pub exposure: String,
    /// The textons panel (fig. 13), PNG. Written completely or not at all.
    #[arg(long, short = 'o', value_name = "FILE.png")]
    pub output: PathBuf,
    /// The histogram panel (fig. 14), PNG [default: FILE-histograms.png beside -o].
    #[arg(long, value_name = "FILE.png")]
    pub histograms: Option<PathBuf>,
    /// Also write all histograms as one CSV (columns row,column,alpha,beta,epsilon, then those of
    /// `pitted histogram`).
    #[arg(long, value_name = "FILE.csv")]
    pub histograms_csv: Option<PathBuf>,
    #[command(flatten)]
    pub histogram: HistogramArgs,
    #[command(flatten)]
    pub walls: super::wall_args::ImageWallArgs,
    /// Seed of the paths tracing the interreflection of glossy walls.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// PNG bits per sample.
    #[arg(long, value_enum, default_value_t = BitDepth::Eight)]
    pub bit_depth: BitDepth,
}

/// One picture of the grid, rendered, before its histogram.
struct Rendered {
    row: usize,
    column: usize,
    geometry: (f64, f64, f64),
    renderer: TextonRenderer,
    texton: Texton,
    plane: f64,
}

/// One picture of the grid.
struct Cell {
    row: usize,
    column: usize,
    geometry: (f64, f64, f64),
    texton: Texton,
    histogram: RadianceHistogram,
    plane: f64,
}

/// The default histogram panel path: `stem-histograms.png` beside `output`.
fn histogram_path(output: &Path) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "textons".into());
    output.with_file_name(format!("{stem}-histograms.png"))
}

fn check_png(path: &Path, what: &str) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => Ok(()),
        _ => bail!("{what} must name a .png file, got '{}'", path.display()),
    }
}

/// Runs `pitted texton-grid`.
pub fn run(args: Args) -> Result<()> {
    check_png(&args.output, "-o")?;
    let hist_path = args
        .histograms
        .clone()
        .unwrap_or_else(|| histogram_path(&args.output));
    check_png(&hist_path, "--histograms")?;
    // every output location is checked before anything is rendered; all are replaced together
    let mut outputs = Transaction::new();
    let pictures_slot = outputs.add(&args.output)?;
    let charts_slot = outputs.add(&hist_path)?;
    let csv_slot = args
        .histograms_csv
        .as_deref()
        .map(|p| outputs.add(p))
        .transpose()?;
    if args.size == 0 || args.size > 1024 {
        bail!(
            "--size must be in [1, 1024] pixels per picture, got {}",
            args.size
        );
    }
    if args.gap > 1024 {
        bail!("--gap must be at most 1024 pixels, got {}", args.gap);
    }
    let exposure = Exposure::parse(&args.exposure)?;
    let albedo: Albedo = parse_albedo(&args.albedo)?;
    let spec = args.histogram.spec(false)?;
    let settings = TextonSettings {
        width: args.size,
        height: args.size,
        samples_per_pixel: args.spp,
        margin: args.margin,
        ..TextonSettings::default()
    };
    let places: Vec<(usize, usize, (f64, f64, f64))> = (0..PAPER_FIG13_ROWS)
        .flat_map(|r| (0..PAPER_FIG13_COLUMNS).map(move |c| (r, c)))
        .filter_map(|(r, c)| paper_fig13_geometry(r, c).map(|g| (r, c, g)))
        .collect();
    let aperture = args.aperture.to_radians();
    let walls = args.walls.walls(args.seed)?;
    // up to 13 × 1024² pixels × 1024 samples: show the textons done and the time left
    let bar = indicatif::ProgressBar::new(places.len() as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "[{elapsed_precise}] {wide_bar} {pos}/{len} textons ({eta} left)",
    ) {
        bar.set_style(style);
    }
    let rendered: Vec<Rendered> = places
        .par_iter()
        .map(|&(row, column, (alpha, beta, eps))| {
            let (i, e) = paper_directions(alpha, beta, eps)?;
            let mut scene = Scene::new(i, e, albedo.clone());
            if let Some(w) = walls {
                scene = scene.with_walls(w);
            }
            let renderer = TextonRenderer::new(aperture, &scene, &settings)?;
            let channels = albedo.channels()?;
            let texton = renderer.render();
            // the plane's radiance (glossy walls: with the plane's own lobe)
            let mut p = [0.0; 3];
            for (c, v) in texton.plane_radiance().iter().enumerate() {
                p[c] = *v;
            }
            let plane = channels.luminance(&p);
            bar.inc(1);
            Ok(Rendered {
                row,
                column,
                geometry: (alpha, beta, eps),
                renderer,
                texton,
                plane,
            })
        })
        .collect::<Result<_>>()?;
    bar.finish_and_clear();
    // one radiance axis for all histograms, so that their modes can be compared
    let spec = if spec.range.is_none() {
        let largest = rendered
            .iter()
            .map(|r| {
                let cavity = r.texton.max_cavity_sample();
                if spec.include_plane {
                    cavity.max(r.plane)
                } else {
                    cavity
                }
            })
            .fold(0.0, f64::max);
        HistogramSpec {
            range: Some(spec.resolved_range(largest * (1.0 + 1e-9))),
            ..spec
        }
    } else {
        spec
    };
    let cells: Vec<Cell> = rendered
        .into_par_iter()
        .map(|r| {
            Ok(Cell {
                row: r.row,
                column: r.column,
                geometry: r.geometry,
                histogram: r.renderer.histogram(&spec)?,
                texton: r.texton,
                plane: r.plane,
            })
        })
        .collect::<Result<_>>()?;

    let (n, g) = (args.size, args.gap);
    let width = PAPER_FIG13_COLUMNS * n + (PAPER_FIG13_COLUMNS + 1) * g;
    let height = PAPER_FIG13_ROWS * n + (PAPER_FIG13_ROWS + 1) * g;
    let origin = |row: usize, column: usize| (g + column * (n + g), g + row * (n + g));

    let mut pictures = Canvas::new(width, height, [0.02; 3]);
    for cell in &cells {
        let (x, y) = origin(cell.row, cell.column);
        let t = &cell.texton;
        let white = exposure.white(t.max_channel_value());
        let image = ImageRef::new(ImageShape::new(n, n, t.channels()), t.radiance())?;
        pictures.blit(x, y, image, (1.0 / white) as f32);
    }
    outputs.write_with(pictures_slot, |w| pictures.encode_png(w, args.bit_depth))?;

    let mut charts = Canvas::new(width, height, [0.8; 3]);
    for cell in &cells {
        let (x, y) = origin(cell.row, cell.column);
        charts.draw_histogram(x, y, n, n, &cell.histogram, Some(cell.plane));
    }
    outputs.write_with(charts_slot, |w| charts.encode_png(w, args.bit_depth))?;

    if let Some(slot) = csv_slot {
        outputs.write_with(slot, |w| write_cells_csv(w, &cells))?;
    }
    outputs.commit()
}

fn write_cells_csv(w: &mut dyn Write, cells: &[Cell]) -> Result<()> {
    writeln!(
        w,
        "row,column,alpha,beta,epsilon,radiance_lo,radiance_hi,fraction,density,plane,lit,shadowed"
    )?;
    for cell in cells {
        let h = &cell.histogram;
        let (a, b, e) = cell.geometry;
        for k in 0..h.bins() {
            let (lo, hi) = h.bin_edges(k);
            let c = h.class_fractions(k);
            writeln!(
                w,
                "{},{},{a},{b},{e},{lo},{hi},{},{},{},{},{}",
                cell.row,
                cell.column,
                h.fraction(k),
                h.density(k),
                c[0],
                c[1],
                c[2]
            )?;
        }
    }
    Ok(())
}

//! `pitted report`: every figure of the paper regenerated from the model, the validation of the
//! evaluators against one another, and the measured-data comparison, in one self-contained HTML
//! folder (SVG and PNG figures, no scripts, no external fonts).

mod brdf_figures;
mod html;
mod imaging_figures;
mod measured_figures;
pub mod plot;

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `pitted report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder (created if needed); `index.html` and every figure go there.
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// Lower resolutions and sample counts (for tests; under 10 s).
    #[arg(long)]
    pub quick: bool,
    /// CUReT BRDF folder (abrdf.dat, table.txt); default: $PITTED_CURET_DIR, else
    /// ../shared/data/curet-brdf. When missing, the measured-data section says so.
    #[arg(long)]
    pub curet_dir: Option<PathBuf>,
}

/// Resolution and sample settings.
#[derive(Clone, Copy, Debug)]
pub struct Quality {
    /// Step of the view co-elevation in line plots, degrees.
    pub angle_step: f64,
    /// Cells per side of hemisphere maps.
    pub map_cells: usize,
    /// Samples per stochastic estimate in the validation table.
    pub samples: u64,
    /// Texton size in pixels and samples per pixel.
    pub texton_px: usize,
    pub texton_spp: u32,
    /// Texture size for the measured-data predictions.
    pub texture_px: usize,
    pub quick: bool,
}

impl Quality {
    fn new(quick: bool) -> Quality {
        if quick {
            Quality {
                angle_step: 3.0,
                map_cells: 24,
                samples: 4_000,
                texton_px: 40,
                texton_spp: 4,
                texture_px: 64,
                quick,
            }
        } else {
            Quality {
                angle_step: 0.5,
                map_cells: 90,
                samples: 200_000,
                texton_px: 128,
                texton_spp: 16,
                texture_px: 192,
                quick,
            }
        }
    }
}

/// One report entry: a figure (files `stem.svg`, `stem.png`) or an HTML fragment (a table, a note).
pub enum Item {
    Figure {
        stem: String,
        title: String,
        caption: String,
    },
    Html {
        title: String,
        body: String,
    },
}

/// A section of the report.
pub struct Section {
    pub title: String,
    pub intro: String,
    pub items: Vec<Item>,
}

/// Runs `pitted report`.
pub fn run(args: Args) -> Result<()> {
    let start = Instant::now();
    let quality = Quality::new(args.quick);
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let curet_dir = args
        .curet_dir
        .clone()
        .or_else(|| std::env::var_os("PITTED_CURET_DIR").map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("../shared/data/curet-brdf"));

    type Job<'a> = Box<dyn Fn(&Path, &Quality) -> Result<Section> + 'a>;
    let jobs: Vec<(&str, Job)> = vec![
        (
            "plane of incidence",
            Box::new(brdf_figures::plane_of_incidence),
        ),
        (
            "albedo and Oren–Nayar",
            Box::new(brdf_figures::albedo_and_oren_nayar),
        ),
        ("off the plane", Box::new(brdf_figures::off_plane)),
        ("apertures", Box::new(brdf_figures::apertures)),
        ("textons", Box::new(imaging_figures::textons)),
        (
            "measured data",
            Box::new(|out: &Path, q: &Quality| measured_figures::curet(out, q, &curet_dir)),
        ),
        ("validation", Box::new(brdf_figures::validation)),
        (
            "scattering orders",
            Box::new(brdf_figures::orders_and_effects),
        ),
        (
            "directional albedo",
            Box::new(brdf_figures::directional_albedo),
        ),
        ("colour", Box::new(imaging_figures::colour)),
    ];
    let progress = indicatif::ProgressBar::new(jobs.len() as u64);
    progress.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut sections = Vec::new();
    for (name, job) in &jobs {
        progress.set_message(name.to_string());
        sections
            .push(job(&args.out, &quality).with_context(|| format!("report section '{name}'"))?);
        progress.inc(1);
    }
    progress.finish_and_clear();
    let html = html::page(&sections, &quality, start.elapsed().as_secs_f64());
    crate::output::write_atomic(&args.out.join("index.html"), html.as_bytes())?;
    println!(
        "report written to {}",
        args.out.join("index.html").display()
    );
    Ok(())
}

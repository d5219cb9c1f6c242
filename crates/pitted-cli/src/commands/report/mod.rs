//! `pitted report`: every figure of the paper regenerated from the model, the validation of the
//! evaluators against one another, and the measured-data comparison, in one self-contained HTML
//! folder (SVG and PNG figures, no scripts, no external fonts).

mod brdf_figures;
mod claims;
mod glossy_figures;
mod html;
mod imaging_figures;
mod measured_figures;
pub mod plot;
mod schematics;

use anyhow::{bail, Context, Result};
use plot::{OutFile, Rendered};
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
                map_cells: 25,
                samples: 4_000,
                texton_px: 40,
                texton_spp: 4,
                texture_px: 64,
                quick,
            }
        } else {
            Quality {
                angle_step: 0.5,
                map_cells: 91,
                samples: 200_000,
                texton_px: 128,
                texton_spp: 16,
                texture_px: 192,
                quick,
            }
        }
    }
}

/// One report entry: a figure (`stem.png`, and `stem.svg` for charts, with the CSV files of its
/// data) or an HTML fragment (a table, a note).
pub enum Item {
    Figure {
        stem: String,
        vector: bool,
        size: (u32, u32),
        title: String,
        caption: String,
        /// CSV files (relative names) with the numbers plotted.
        data: Vec<String>,
    },
    Html {
        title: String,
        body: String,
    },
}

/// A section of the report with every file it renders (in memory until the end of [`run`]).
pub struct Section {
    pub title: String,
    pub intro: String,
    pub items: Vec<Item>,
    pub files: Vec<OutFile>,
}

impl Section {
    pub fn new(title: impl Into<String>, intro: impl Into<String>) -> Section {
        Section {
            title: title.into(),
            intro: intro.into(),
            items: Vec::new(),
            files: Vec::new(),
        }
    }
    /// Adds a rendered figure, its caption and the CSV files of its data.
    pub fn figure(
        &mut self,
        rendered: Rendered,
        title: impl Into<String>,
        caption: impl Into<String>,
        data: Vec<OutFile>,
    ) {
        self.items.push(Item::Figure {
            stem: rendered.stem,
            vector: rendered.vector,
            size: rendered.size,
            title: title.into(),
            caption: caption.into(),
            data: data.iter().map(|f| f.name.clone()).collect(),
        });
        self.files.extend(rendered.files);
        self.files.extend(data);
    }
    pub fn html(&mut self, title: impl Into<String>, body: impl Into<String>) {
        self.items.push(Item::Html {
            title: title.into(),
            body: body.into(),
        });
    }
}

/// A number for a CSV cell: the shortest representation that reads back exactly; empty when
/// undefined (NaN or infinite).
pub fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// A CSV file `data/NAME` with a header row.
pub fn csv_file(name: &str, header: &[&str], rows: &[Vec<String>]) -> Result<OutFile> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.write_record(r)?;
    }
    Ok(OutFile {
        name: format!("data/{name}"),
        bytes: w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    })
}

/// A CSV file of numbers.
pub fn csv_numbers(name: &str, header: &[&str], rows: &[Vec<f64>]) -> Result<OutFile> {
    let rows: Vec<Vec<String>> = rows
        .iter()
        .map(|r| r.iter().map(|&v| num(v)).collect())
        .collect();
    csv_file(name, header, &rows)
}

/// Fails unless `path` is absent or a directory.
fn check_dir(path: &Path) -> Result<()> {
    match std::fs::metadata(path) {
        Ok(m) if !m.is_dir() => bail!("{} exists and is not a directory", path.display()),
        _ => Ok(()),
    }
}

/// Fails unless `path` is absent or a regular file (so that it can be replaced).
fn check_file(path: &Path) -> Result<()> {
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => bail!("{} exists and is not a regular file", path.display()),
        _ => Ok(()),
    }
}

/// Writes every file of the report, after checking every location (so that a blocked one fails
/// before anything is written). The one place where the report touches the output folder.
pub fn write_report(out: &Path, files: &[OutFile]) -> Result<()> {
    check_dir(out)?;
    let mut dirs: Vec<PathBuf> = vec![out.to_path_buf()];
    for f in files {
        let path = out.join(&f.name);
        check_file(&path)?;
        let mut parent = path.parent();
        while let Some(p) = parent {
            if p == out {
                break;
            }
            check_dir(p)?;
            if !dirs.iter().any(|d| d == p) {
                dirs.push(p.to_path_buf());
            }
            parent = p.parent();
        }
    }
    for d in &dirs {
        std::fs::create_dir_all(d).with_context(|| format!("cannot create {}", d.display()))?;
    }
    // All or nothing: every file is rendered to a temporary beside its destination, and the
    // destinations are replaced only once every one of them was rendered.
    let mut outputs = crate::output::Transaction::new();
    for f in files {
        outputs.stage(&out.join(&f.name), &f.bytes)?;
    }
    outputs.commit()
}

/// Runs `pitted report`.
pub fn run(args: Args) -> Result<()> {
    let start = Instant::now();
    let quality = Quality::new(args.quick);
    // the fixed locations are checked before any rendering; every other one before writing
    check_dir(&args.out)?;
    check_file(&args.out.join("index.html"))?;
    check_dir(&args.out.join("data"))?;
    let curet_dir = args
        .curet_dir
        .clone()
        .unwrap_or_else(pitted::measured::curet::default_dir);

    type Job<'a> = Box<dyn Fn(&Quality) -> Result<Section> + 'a>;
    let jobs: Vec<(&str, Job)> = vec![
        ("schematics", Box::new(schematics::schematics)),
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
            Box::new(|q: &Quality| measured_figures::curet(q, &curet_dir)),
        ),
        ("claims", Box::new(claims::claims)),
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
        ("glossy walls", Box::new(glossy_figures::glossy)),
    ];
    let progress = indicatif::ProgressBar::new(jobs.len() as u64);
    progress.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut sections = Vec::new();
    for (name, job) in &jobs {
        progress.set_message(name.to_string());
        sections.push(job(&quality).with_context(|| format!("report section '{name}'"))?);
        progress.inc(1);
    }
    progress.finish_and_clear();
    let html = html::page(&sections, &quality, start.elapsed().as_secs_f64());
    let mut files: Vec<OutFile> = sections
        .iter_mut()
        .flat_map(|s| std::mem::take(&mut s.files))
        .collect();
    files.push(OutFile {
        name: "index.html".into(),
        bytes: html.into_bytes(),
    });
    write_report(&args.out, &files)?;
    println!(
        "report written to {}",
        args.out.join("index.html").display()
    );
    Ok(())
}

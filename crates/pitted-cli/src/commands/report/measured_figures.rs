//! CUReT sample 11 (rough plaster, paper figs. 15–17) and the 61-sample comparison of the pitted
//! model with Oren–Nayar and Lambert.

use super::plot::{
    render, Figure, Legend, LineChart, OutFile, Panel, Picture, Rendered, Series, Stroke, PALETTE,
};
use super::{csv_file, csv_numbers, num, Quality, Section};
use anyhow::Result;
use pitted::brdf::meridian;
use pitted::fitting::{best_fit, fit, fit_many, FitOptions, FitResult, ModelKind};
use pitted::imaging::linear_to_srgb;
use pitted::imaging::{texture_domain, TextureRenderer, TextureSettings};
use pitted::imaging::{Albedo, Projection, Scene};
use pitted::imaging::{DiameterDistribution, Layout, LayoutKind, LayoutSpec};
use pitted::measured::curet;
use pitted::measured::{specular_angle, without_specular, Measurement};
use pitted::relative_azimuth;
use pitted::{ApertureDistribution, Brdf, Direction};
use rayon::prelude::*;
use std::path::Path;

/// The matte models of the all-samples table, one column each, among which ties are decided.
const TABLE_MODELS: [ModelKind; 4] = ModelKind::ALL;

/// The diffuse + specular sums (MATH.md §8), columns beside the matte models: the physically
/// bounded one and the unbounded one practitioners fit. The glossy pit takes seconds per sample
/// (some 15 min for all 61 on 2 cores, `pitted fit --all --model all`), so the report fits it to
/// sample 11 only.
const SUM_MODELS: [ModelKind; 2] = [ModelKind::OrenNayarGlossy, ModelKind::OrenNayarGgx];

/// Fits whose rel_rms agree within this relative tolerance are a tie.
const TIE: f64 = 1e-9;

/// The cone about the mirror direction left out in the last table column, degrees.
const SPECULAR_CONE: f64 = 20.0;

/// A sample is called glossy when its mean BRDF within [`SPECULAR_CONE`] of the mirror
/// direction exceeds this multiple of its mean BRDF elsewhere.
const GLOSSY_RATIO: f64 = 3.0;

const SOURCES: [f64; 4] = [11.25, 33.75, 56.25, 78.75];
const VIEWS: [f64; 8] = [-78.75, -56.25, -33.75, -11.25, 11.25, 33.75, 56.25, 78.75];

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::new(theta_deg.abs().min(90.0).to_radians(), phi_deg.to_radians())
        .expect("valid direction")
}

/// (source co-elevation, signed view co-elevation, brdf) of the measurements in the plane of
/// incidence.
fn plane_points(data: &[Measurement]) -> Vec<(f64, f64, f64)> {
    data.iter()
        .filter_map(|m| {
            let dphi = relative_azimuth(&m.incident, &m.exitant);
            let (ti, to) = (
                m.incident.theta().to_degrees(),
                m.exitant.theta().to_degrees(),
            );
            let in_plane = dphi.sin().abs() < 1e-3 || ti < 0.05 || to < 0.05;
            if !in_plane {
                return None;
            }
            let source = SOURCES.iter().copied().find(|s| (s - ti).abs() < 0.2)?;
            let signed = if dphi.cos() >= 0.0 { to } else { -to };
            Some((source, signed, m.brdf))
        })
        .collect()
}

fn param_text(f: &FitResult) -> String {
    f.params
        .iter()
        .zip(&f.stderr)
        .filter(|((n, _), _)| !n.starts_with("weight_"))
        .map(|((n, v), (_, s))| {
            if pitted::fitting::is_angle_parameter(n) {
                format!("{n} = {:.1}° ± {:.1}°", v.to_degrees(), s.to_degrees())
            } else {
                format!("{n} = {v:.3} ± {s:.3}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The measured-data section: sample 11's fits, figs. 15–17, and the table and scatter plot of
/// all samples.
pub fn curet(q: &Quality, dir_path: &Path) -> Result<Section> {
    let title = "Measured data: CUReT sample 11 (rough plaster, figs. 15–17) and all 61 samples"
        .to_string();
    let db = match curet::load(dir_path) {
        Ok(db) => db,
        Err(e) => {
            return Ok(Section::new(
                title,
                format!(
                    "The CUReT BRDF data was not found ({e}). This section needs abrdf.dat and table.txt \
                     from the CUReT database (Dana, van Ginneken, Nayar & Koenderink, ACM TOG 1999; \
                     Columbia University) in --curet-dir or $PITTED_CURET_DIR. The rest of the report \
                     does not depend on it."
                ),
            ))
        }
    };
    let options = FitOptions::default();
    let data = db.sample(11)?;
    let fits = fit_sample(q, &data, &options)?;
    let get = |k: ModelKind| fits.iter().find(|f| f.model == k).expect("fitted");
    let (pitted_fit, on_fit) = (get(ModelKind::Pitted), get(ModelKind::OrenNayar));
    let (fig15, fig15_rows) = fig15(&data, pitted_fit, on_fit)?;
    let textures = Textures::render(q, pitted_fit)?;
    let fig16 = fig16(&textures)?;
    let (fig17, fig17_rows) = fig17(q, &textures)?;
    let table = AllSamples::fit(&db, &options)?;
    let scatter = table.scatter()?;

    let mut sec = Section::new(title, table.intro(data.len()));
    sec.html("Fits to sample 11", fit_table(&fits));
    sec.figure(
        fig15,
        "Fig. 15: sample 11 in the plane of incidence",
        format!(
            "BRDF (sr⁻¹) against the signed view co-elevation β (°, forward negative) for the four \
             source co-elevations of the database; one scale for all panels. Points: CUReT \
             measurements with view and source in one plane; solid: the pitted model fitted to all \
             conditions ({}); dashed: Oren–Nayar fitted the same way ({}). CSV: kind 0 = measured, \
             1 = pitted fit, 2 = Oren–Nayar fit.",
            param_text(pitted_fit),
            param_text(on_fit)
        ),
        vec![csv_numbers(
            "fig15.csv",
            &["kind", "theta_i", "beta", "brdf"],
            &fig15_rows,
        )?],
    );
    sec.figure(
        fig16,
        "Fig. 16: predicted textures for sample 11",
        format!(
            "PREDICTIONS of the fitted pitted model (the CUReT images are not part of the data): \
             albedo {:.3}, aperture {:.1}°, {}, fixed orifice diameter; columns: \
             source 11.25°–78.75°; rows: view −78.75° (forward) to +78.75° (backward), in the plane \
             of incidence; one exposure for all panels (sRGB). {px}×{px} pixels, 4 samples per pixel.",
            textures.albedo,
            textures.aperture.to_degrees(),
            textures.layout_note,
            px = textures.px,
        ),
        vec![],
    );
    sec.figure(
        fig17,
        "Fig. 17: predicted histograms for sample 11",
        "Pixel-radiance histograms of the textures of fig. 16 (same layout; plane and pits): \
         probability density per unit radiance against the pixel radiance per unit normal \
         irradiance H⊥ (sr⁻¹, one axis for all panels; one density scale per row); dashed red: \
         the model's mean radiance BRDF·cos θi for the realised coverage.",
        vec![csv_numbers(
            "fig17.csv",
            &[
                "theta_i",
                "beta",
                "radiance_lo",
                "radiance_hi",
                "density",
                "model_mean",
            ],
            &fig17_rows,
        )?],
    );
    sec.figure(
        scatter,
        "Pitted against Oren–Nayar on all samples",
        "Each point is one CUReT sample: rel_rms (dimensionless) of the fitted Oren–Nayar model (x) \
         and of the fitted single-aperture pitted model (y); below the diagonal the pitted model \
         fits better. The Lambert-level ties lie on the diagonal.",
        vec![csv_numbers(
            "curet_scatter.csv",
            &["sample", "oren_nayar_rel_rms", "pitted_rel_rms"],
            &table.scatter_rows(),
        )?],
    );
    let table_csv = table.csv()?;
    sec.html(
        "All samples: rel_rms per model",
        table.html(&table_csv.name),
    );
    sec.files.push(table_csv);
    Ok(sec)
}

/// Sample 11 fitted with every model; the glossy pit (seconds) only in the full report.
fn fit_sample(q: &Quality, data: &[Measurement], options: &FitOptions) -> Result<Vec<FitResult>> {
    let sample_models: Vec<ModelKind> = ModelKind::EVERY
        .into_iter()
        .filter(|&m| !(q.quick && m == ModelKind::PittedGlossy))
        .collect();
    Ok(sample_models
        .par_iter()
        .map(|&m| fit(data, m, options))
        .collect::<Result<_, _>>()?)
}

/// The HTML table of the fits to sample 11.
fn fit_table(fits: &[FitResult]) -> String {
    let fit_rows: String = fits
        .iter()
        .map(|f| {
            format!(
                "<tr><td>{}</td><td>{}</td><td>{:.5}</td><td>{:.4}</td><td>{}</td></tr>",
                f.model.name(),
                param_text(f),
                f.rms,
                f.rel_rms,
                f.n
            )
        })
        .collect();
    format!("<table><thead><tr><th>model</th><th>parameters ± s.e.</th><th>rms (sr⁻¹)</th><th>rel_rms</th><th>n</th></tr></thead><tbody>{fit_rows}</tbody></table>")
}

/// Fig. 15: the plane of incidence, one panel per source co-elevation: the measurements and the
/// fitted pitted and Oren–Nayar models; with the rows of its CSV (kind, θi, β, BRDF).
fn fig15(
    data: &[Measurement],
    pitted_fit: &FitResult,
    on_fit: &FitResult,
) -> Result<(Rendered, Vec<Vec<f64>>)> {
    let pitted_model = pitted_fit.model()?;
    let on_model = on_fit.model()?;
    let points = plane_points(data);
    let curve = |model: &dyn Brdf, ti: f64| -> Vec<(f64, f64)> {
        (-89..=89)
            .map(|b| {
                let b = b as f64;
                (b, meridian(model, &dir(ti, 0.0), 0.0, b.to_radians()))
            })
            .collect()
    };
    type Curve = Vec<(f64, f64)>;
    let models: Vec<(Curve, Curve)> = SOURCES
        .iter()
        .map(|&ti| {
            (
                curve(pitted_model.as_ref(), ti),
                curve(on_model.as_ref(), ti),
            )
        })
        .collect();
    // one scale for the four panels, large enough for the data and for both models' curves
    let ymax = models
        .iter()
        .flat_map(|(a, b)| a.iter().chain(b).map(|p| p.1))
        .chain(points.iter().map(|p| p.2))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        * 1.06;
    let panels: Vec<Panel> = SOURCES
        .iter()
        .zip(&models)
        .enumerate()
        .map(|(k, (&ti, (pc, oc)))| {
            let measured: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.0 == ti)
                .map(|p| (p.1, p.2))
                .collect();
            Panel::Line(
                LineChart::new(
                    format!("source at θi = {ti}°"),
                    "view co-elevation β (°), forward < 0 < backward",
                    "BRDF (sr⁻¹)",
                    (-90.0, 90.0),
                    (0.0, ymax),
                    vec![
                        Series::new("measured", measured, Stroke::Points, PALETTE[k]),
                        Series::new("pitted fit", pc.clone(), Stroke::Solid, PALETTE[k]),
                        Series::new("Oren–Nayar fit", oc.clone(), Stroke::Dashed, PALETTE[7]),
                    ],
                )
                .legend(if ti > 60.0 {
                    Legend::UpperLeft
                } else {
                    Legend::UpperRight
                })
                .ticks(7, 6),
            )
        })
        .collect();
    let mut rows: Vec<Vec<f64>> = points.iter().map(|p| vec![0.0, p.0, p.1, p.2]).collect();
    for (&ti, (pc, oc)) in SOURCES.iter().zip(&models) {
        rows.extend(pc.iter().map(|&(b, f)| vec![1.0, ti, b, f]));
        rows.extend(oc.iter().map(|&(b, f)| vec![2.0, ti, b, f]));
    }
    let figure = render(
        &Figure {
            rows: 2,
            cols: 2,
            panel_size: (560, 400),
            panels,
        },
        "fig15",
    )?;
    Ok((figure, rows))
}

/// The fitted pitted model's predicted textures of figs. 16–17, one per (view, source) cell.
struct Textures {
    albedo: f64,
    aperture: f64,
    layout_note: String,
    /// Width and height of each texture, pixels.
    px: usize,
    /// (row = view, column = source) of each texture, row-major.
    cells: Vec<(usize, usize)>,
    /// Each cell's pixel radiances and the model's mean radiance.
    images: Vec<(Vec<f32>, f64)>,
    /// The largest pixel radiance of all textures (one exposure for all panels).
    global_max: f64,
}

impl Textures {
    fn render(q: &Quality, pitted_fit: &FitResult) -> Result<Textures> {
        let albedo = pitted_fit.param("albedo").unwrap_or(0.5);
        let aperture = pitted_fit.param("aperture").unwrap_or(1.0);
        let fitted_cov = pitted_fit.param("coverage").unwrap_or(0.5);
        let (layout_kind, coverage, layout_note) = if fitted_cov <= 0.5 {
            (
                LayoutKind::RandomSequentialAdsorption,
                fitted_cov,
                "random sequential adsorption".to_string(),
            )
        } else {
            let c = fitted_cov.min(0.88);
            (
                LayoutKind::Hexagonal,
                c,
                format!("hexagonal packing, coverage {c:.2}"),
            )
        };
        let px = q.texture_px;
        let cells: Vec<(usize, usize)> = (0..VIEWS.len())
            .flat_map(|r| (0..SOURCES.len()).map(move |c| (r, c)))
            .collect();
        let renders: Vec<Result<(Vec<f32>, f64)>> = cells
            .par_iter()
            .map(|&(r, c)| -> Result<(Vec<f32>, f64)> {
                let (ti, b) = (SOURCES[c], VIEWS[r]);
                let exitant = if b >= 0.0 {
                    dir(b, 0.0)
                } else {
                    dir(-b, 180.0)
                };
                let scene = Scene::new(dir(ti, 0.0), exitant, Albedo::Grey(albedo));
                let (w, h) = texture_domain(px, px, Projection::View, &exitant)?;
                let layout = Layout::generate(&LayoutSpec {
                    kind: layout_kind,
                    width: w,
                    height: h,
                    coverage,
                    diameters: DiameterDistribution::Fixed(px as f64 / 7.0),
                    apertures: ApertureDistribution::Single(aperture),
                    seed: 11,
                })?;
                let settings = TextureSettings {
                    width: px,
                    height: px,
                    samples_per_pixel: 4,
                    projection: Projection::View,
                    jitter_seed: Some(1),
                };
                let renderer = TextureRenderer::new(&layout, &scene, &settings)?;
                let band = renderer.render()?;
                Ok((band.radiance, renderer.model_radiance()[0]))
            })
            .collect();
        let images: Vec<(Vec<f32>, f64)> = renders.into_iter().collect::<Result<_>>()?;
        let global_max = images
            .iter()
            .flat_map(|i| i.0.iter().copied())
            .fold(0f32, f32::max)
            .max(1e-12) as f64;
        Ok(Textures {
            albedo,
            aperture,
            layout_note,
            px,
            cells,
            images,
            global_max,
        })
    }

    /// The title of the panel of cell (r, c).
    fn label(r: usize, c: usize) -> String {
        format!("θi {}°, θo {}°", SOURCES[c], super::plot::tick(VIEWS[r]))
    }
}

/// Fig. 16: the predicted textures, one exposure for all panels.
fn fig16(t: &Textures) -> Result<Rendered> {
    let pictures: Vec<Panel> = t
        .cells
        .iter()
        .zip(&t.images)
        .map(|(&(r, c), (img, _))| {
            Panel::Picture(Picture {
                title: Textures::label(r, c),
                width: t.px,
                height: t.px,
                rgb: img
                    .iter()
                    .map(|&v| {
                        let g = linear_to_srgb(v as f64 / t.global_max);
                        [g, g, g]
                    })
                    .collect(),
            })
        })
        .collect();
    render(
        &Figure {
            rows: VIEWS.len(),
            cols: SOURCES.len(),
            panel_size: (170, 180),
            panels: pictures,
        },
        "fig16",
    )
}

/// Fig. 17: the textures' pixel-radiance histograms, one density scale per row of views; with
/// the rows of its CSV (θi, β, radiance bin, density, model mean).
fn fig17(q: &Quality, t: &Textures) -> Result<(Rendered, Vec<Vec<f64>>)> {
    let (global_max, bins) = (t.global_max, if q.quick { 20 } else { 40 });
    let mut rows = Vec::new();
    let hists: Vec<(Panel, f64)> = t
        .cells
        .iter()
        .zip(&t.images)
        .map(|(&(r, c), (img, model))| {
            let mut counts = vec![0usize; bins];
            for &v in img {
                let k = ((v as f64 / global_max) * bins as f64).floor() as usize;
                counts[k.min(bins - 1)] += 1;
            }
            let total = img.len() as f64;
            let width = global_max / bins as f64;
            let mut pts = Vec::new();
            for (k, &n) in counts.iter().enumerate() {
                let d = n as f64 / total / width;
                rows.push(vec![
                    SOURCES[c],
                    VIEWS[r],
                    k as f64 * width,
                    (k + 1) as f64 * width,
                    d,
                    *model,
                ]);
                pts.push((k as f64 * width, d));
                pts.push(((k + 1) as f64 * width, d));
            }
            let top = pts.iter().map(|p| p.1).fold(0.0, f64::max);
            (
                Panel::Line(
                    LineChart::new(
                        Textures::label(r, c),
                        if r + 1 == VIEWS.len() {
                            "pixel radiance / H⊥ (sr⁻¹)"
                        } else {
                            ""
                        },
                        if c == 0 { "density" } else { "" },
                        (0.0, global_max),
                        (0.0, 1.0),
                        vec![
                            Series::new("", pts, Stroke::Solid, PALETTE[0]).width(1.5),
                            Series::new(
                                "",
                                vec![(*model, 0.0), (*model, 1e9)],
                                Stroke::Dashed,
                                PALETTE[3],
                            )
                            .width(1.5),
                        ],
                    )
                    .legend(Legend::None)
                    .ticks(4, 3),
                ),
                top,
            )
        })
        .collect();
    // one density scale per row of views, so that rows compare
    let hists: Vec<Panel> = hists
        .iter()
        .enumerate()
        .map(|(k, (p, _))| {
            let row = k / SOURCES.len();
            let top = hists[row * SOURCES.len()..(row + 1) * SOURCES.len()]
                .iter()
                .map(|h| h.1)
                .fold(0.0, f64::max)
                * 1.1;
            match p {
                Panel::Line(c) => {
                    let mut c = c.clone();
                    c.y_range = (0.0, top.max(1e-9));
                    for s in &mut c.series {
                        for pt in &mut s.points {
                            pt.1 = pt.1.min(top.max(1e-9));
                        }
                    }
                    Panel::Line(c)
                }
                other => other.clone(),
            }
        })
        .collect();
    let figure = render(
        &Figure {
            rows: VIEWS.len(),
            cols: SOURCES.len(),
            panel_size: (250, 165),
            panels: hists,
        },
        "fig17",
    )?;
    Ok((figure, rows))
}

/// All samples fitted with every model, with all data and without the specular cone: the
/// table's rows, the scatter plot's points and the counts the section's introduction gives.
struct AllSamples {
    numbers: Vec<u32>,
    /// The table's HTML rows.
    rows: String,
    csv_rows: Vec<Vec<String>>,
    /// (Oren–Nayar rel_rms, pitted rel_rms) per sample.
    scatter: Vec<(f64, f64)>,
    ties: Vec<u32>,
    wins: [usize; TABLE_MODELS.len()],
    glossy: Vec<String>,
    /// Samples on which the bounded diffuse + specular sum beats every matte model.
    sum_wins: usize,
}

impl AllSamples {
    fn fit(db: &curet::CuretDatabase, options: &FitOptions) -> Result<AllSamples> {
        let numbers = db.sample_numbers();
        let datasets: Vec<Vec<Measurement>> = numbers
            .iter()
            .map(|&n| db.sample(n))
            .collect::<Result<_, _>>()?;
        let cone = SPECULAR_CONE.to_radians();
        let diffuse_sets: Vec<Vec<Measurement>> =
            datasets.iter().map(|d| without_specular(d, cone)).collect();
        let all = fit_many(&datasets, &TABLE_MODELS, options);
        let all_sums = fit_many(&datasets, &SUM_MODELS, options);
        let all_diffuse = fit_many(&diffuse_sets, &[ModelKind::Pitted], options);
        let mut t = AllSamples {
            numbers: numbers.clone(),
            rows: String::new(),
            csv_rows: Vec::new(),
            scatter: Vec::new(),
            ties: Vec::new(),
            wins: [0usize; TABLE_MODELS.len()],
            glossy: Vec::new(),
            sum_wins: 0,
        };
        for (k, (n, res)) in numbers.iter().zip(&all).enumerate() {
            let ok: Vec<FitResult> = res
                .iter()
                .filter_map(|r| r.as_ref().ok().cloned())
                .collect();
            let rel = |m: ModelKind| {
                ok.iter()
                    .find(|f| f.model == m)
                    .map(|f| f.rel_rms)
                    .unwrap_or(f64::NAN)
            };
            let values: Vec<f64> = TABLE_MODELS.iter().map(|&m| rel(m)).collect();
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(0.0, f64::max);
            let tie = values.iter().all(|v| v.is_finite()) && hi - lo <= TIE * lo.abs();
            let best = if tie {
                t.ties.push(*n);
                "Lambert-level (tie)".to_string()
            } else {
                match best_fit(&ok, 0.0) {
                    Some(b) => {
                        t.wins[TABLE_MODELS.iter().position(|m| *m == b.model).unwrap_or(0)] += 1;
                        b.model.name().to_string()
                    }
                    None => "—".into(),
                }
            };
            let gloss = specular_ratio(&datasets[k], cone);
            let is_glossy = gloss > GLOSSY_RATIO;
            if is_glossy {
                t.glossy.push(curet::sample_label(*n));
            }
            let diffuse_rel = all_diffuse[k]
                .first()
                .and_then(|r| r.as_ref().ok())
                .map(|f| f.rel_rms)
                .unwrap_or(f64::NAN);
            t.scatter
                .push((rel(ModelKind::OrenNayar), rel(ModelKind::Pitted)));
            let sums: Vec<f64> = all_sums[k]
                .iter()
                .map(|r| r.as_ref().map(|f| f.rel_rms).unwrap_or(f64::NAN))
                .collect();
            if sums[0] < lo {
                t.sum_wins += 1;
            }
            let cells: String = values
                .iter()
                .chain(&sums)
                .map(|v| format!("<td>{v:.4}</td>"))
                .collect();
            t.rows.push_str(&format!(
                "<tr><td style=\"text-align:left\">{}</td>{cells}<td>{best}</td><td>{gloss:.2}{}</td><td>{diffuse_rel:.4}</td></tr>",
                curet::sample_label(*n),
                if is_glossy { " glossy" } else { "" }
            ));
            let mut r = vec![n.to_string(), curet::sample_label(*n)];
            r.extend(values.iter().chain(&sums).map(|&v| num(v)));
            r.push(best.clone());
            r.push(num(gloss));
            r.push(is_glossy.to_string());
            r.push(num(diffuse_rel));
            t.csv_rows.push(r);
        }
        Ok(t)
    }

    /// The section's introduction, with the counts of the table (`n11`: sample 11's valid
    /// measurements).
    fn intro(&self, n11: usize) -> String {
        let numbers = &self.numbers;
        let wins_text = TABLE_MODELS
            .iter()
            .zip(self.wins)
            .map(|(m, w)| format!("{}: {w}", m.name()))
            .collect::<Vec<_>>()
            .join(", ");
        format!(
            "The paper compares the model with sample 11 by eye; here every model is fitted by bounded \
             Levenberg–Marquardt (multi-start) to all {} valid measurements of the sample (205 conditions, \
             negative values treated as missing), and the same for all {} samples. rel_rms = rms / mean \
             measured BRDF. On {} samples every model collapses to Lambert and all rel_rms agree within \
             {TIE:e} relative: these are ties (“Lambert-level”), not wins. Lowest rel_rms among the other \
             {} samples — {wins_text}. Glossy samples (mean BRDF within {SPECULAR_CONE}° of the mirror \
             direction more than {GLOSSY_RATIO} times the mean elsewhere; the database's files name only \
             sample 11), which no diffuse model describes: {}; most of them are Lambert-level ties. The \
             last column refits the pitted model without the measurements within {SPECULAR_CONE}° of \
             the mirror direction (as `pitted fit --exclude-specular {SPECULAR_CONE}`). The columns \
             oren-nayar-glossy (Oren–Nayar + s·F(η)·GGX with s ≤ 1, η ≤ 3: the physically bounded \
             diffuse + specular sum) and oren-nayar-ggx (ks·F(1.5)·GGX with ks free: the unbounded sum \
             practitioners fit) are outside the tie rule; the bounded sum fits better than every matte \
             model on {} of the {} samples. The glossy pit (pitted-glossy) is fitted to \
             sample 11 above; for all samples run `pitted fit --all --model all` (README, “Glossy pits”).",
            n11,
            numbers.len(),
            self.ties.len(),
            numbers.len() - self.ties.len(),
            if self.glossy.is_empty() {
                "none".to_string()
            } else {
                self.glossy.join(", ")
            },
            self.sum_wins,
            numbers.len()
        )
    }

    /// The scatter plot of pitted against Oren–Nayar rel_rms.
    fn scatter(&self) -> Result<Rendered> {
        let smax = self
            .scatter
            .iter()
            .flat_map(|p| [p.0, p.1])
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max)
            * 1.05;
        let fig = Figure::chart(
            (560, 520),
            LineChart::new(
                "rel_rms per CUReT sample",
                "Oren–Nayar rel_rms",
                "pitted rel_rms",
                (0.0, smax),
                (0.0, smax),
                vec![
                    Series::new("samples", self.scatter.clone(), Stroke::Points, PALETTE[0]),
                    Series::new(
                        "equal",
                        vec![(0.0, 0.0), (smax, smax)],
                        Stroke::Dashed,
                        PALETTE[7],
                    ),
                ],
            )
            .ticks(6, 6),
        );
        render(&fig, "curet_scatter")
    }

    /// The scatter plot's CSV rows (sample, Oren–Nayar rel_rms, pitted rel_rms).
    fn scatter_rows(&self) -> Vec<Vec<f64>> {
        self.numbers
            .iter()
            .zip(&self.scatter)
            .map(|(&n, p)| vec![n as f64, p.0, p.1])
            .collect()
    }

    /// The table as `curet_fits.csv`.
    fn csv(&self) -> Result<OutFile> {
        let mut header: Vec<String> = vec!["sample".into(), "label".into()];
        header.extend(
            TABLE_MODELS
                .iter()
                .chain(&SUM_MODELS)
                .map(|m| m.name().to_string()),
        );
        header.extend(
            [
                "best",
                "specular_ratio",
                "glossy",
                "pitted_exclude_specular_20",
            ]
            .map(String::from),
        );
        let header_refs: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
        csv_file("curet_fits.csv", &header_refs, &self.csv_rows)
    }

    /// The table as HTML, linking its CSV file `csv_name`.
    fn html(&self, csv_name: &str) -> String {
        let heads: String = TABLE_MODELS
            .iter()
            .chain(&SUM_MODELS)
            .map(|m| format!("<th>{}</th>", m.name()))
            .collect();
        format!(
            "<p>Data: <a href=\"{csv_name}\">curet_fits.csv</a>.</p><table><thead><tr><th>sample</th>{heads}<th>best</th>\
             <th>specular ratio</th><th>pitted, --exclude-specular {SPECULAR_CONE}</th></tr></thead><tbody>{}</tbody></table>",
            self.rows
        )
    }
}

/// The mean measured BRDF within `cone` (radians) of the mirror direction over the mean outside
/// it (how glossy a sample is).
fn specular_ratio(data: &[Measurement], cone: f64) -> f64 {
    let (mut si, mut ni, mut so, mut no) = (0.0, 0usize, 0.0, 0usize);
    for m in data {
        if specular_angle(m) < cone {
            si += m.brdf;
            ni += 1;
        } else {
            so += m.brdf;
            no += 1;
        }
    }
    (si / ni.max(1) as f64) / (so / no.max(1) as f64)
}

//! CUReT sample 11 (rough plaster, paper figs. 15–17) and the 61-sample comparison of the pitted
//! model with Oren–Nayar and Lambert.

use super::plot::{render, Figure, LineChart, Panel, Picture, Series, Stroke, PALETTE};
use super::{Item, Quality, Section};
use anyhow::Result;
use pitted::fitting::{best_fit, fit, fit_many, FitOptions, FitResult, ModelKind};
use pitted::geometry::relative_azimuth;
use pitted::imaging::colour::linear_to_srgb;
use pitted::imaging::layout::{DiameterDistribution, Layout, LayoutKind, LayoutSpec};
use pitted::imaging::texture::{texture_domain, TextureRenderer, TextureSettings};
use pitted::imaging::{Albedo, Projection, Scene};
use pitted::measured::curet;
use pitted::measured::Measurement;
use pitted::{ApertureDistribution, Brdf, Direction};
use rayon::prelude::*;
use std::path::Path;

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

/// The measured-data section.
pub fn curet(out: &Path, q: &Quality, dir_path: &Path) -> Result<Section> {
    let title = "Measured data: CUReT sample 11 (rough plaster, figs. 15–17) and all 61 samples"
        .to_string();
    let db = match curet::load(dir_path) {
        Ok(db) => db,
        Err(e) => {
            return Ok(Section {
                title,
                intro: format!(
                    "The CUReT BRDF data was not found ({e}). This section needs abrdf.dat and table.txt \
                     from the CUReT database (Dana, van Ginneken, Nayar & Koenderink, ACM TOG 1999; \
                     Columbia University) in --curet-dir or $PITTED_CURET_DIR. The rest of the report \
                     does not depend on it."
                ),
                items: vec![],
            })
        }
    };
    let options = FitOptions::default();
    let data = db.sample(11)?;
    let fits: Vec<FitResult> = ModelKind::ALL
        .par_iter()
        .map(|&m| fit(&data, m, &options))
        .collect::<Result<_, _>>()?;
    let get = |k: ModelKind| fits.iter().find(|f| f.model == k).expect("fitted");
    let pitted_fit = get(ModelKind::Pitted);
    let on_fit = get(ModelKind::OrenNayar);
    let pitted_model = pitted_fit.model()?;
    let on_model = on_fit.model()?;

    // Fig. 15: plane of incidence, one panel per source co-elevation
    let points = plane_points(&data);
    let ymax = points.iter().map(|p| p.2).fold(0.0, f64::max) * 1.3;
    let curve = |model: &dyn Brdf, ti: f64| -> Vec<(f64, f64)> {
        (-89..=89)
            .map(|b| {
                let b = b as f64;
                let e = if b >= 0.0 {
                    dir(b, 0.0)
                } else {
                    dir(-b, 180.0)
                };
                (
                    b,
                    model
                        .eval(&dir(ti, 0.0), &e)
                        .map(|v| v.total)
                        .unwrap_or(f64::NAN),
                )
            })
            .collect()
    };
    let panels: Vec<Panel> = SOURCES
        .iter()
        .enumerate()
        .map(|(k, &ti)| {
            let measured: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.0 == ti)
                .map(|p| (p.1, p.2))
                .collect();
            Panel::Line(LineChart {
                title: format!("source at {ti}°"),
                x_label: "view co-elevation (°), forward < 0".into(),
                y_label: "BRDF (sr⁻¹)".into(),
                x_range: (-90.0, 90.0),
                y_range: (0.0, ymax),
                series: vec![
                    Series::new("measured", measured, Stroke::Points, PALETTE[k]),
                    Series::new(
                        "pitted fit",
                        curve(pitted_model.as_ref(), ti),
                        Stroke::Solid,
                        PALETTE[k],
                    ),
                    Series::new(
                        "Oren–Nayar fit",
                        curve(on_model.as_ref(), ti),
                        Stroke::Dashed,
                        PALETTE[7],
                    ),
                ],
            })
        })
        .collect();
    render(
        &Figure {
            rows: 2,
            cols: 2,
            panel_size: (560, 400),
            panels,
        },
        &out.join("fig15"),
    )?;

    // Figs. 16–17: the fitted pitted model's predicted textures and histograms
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
    let pictures: Vec<Panel> = cells
        .iter()
        .zip(&images)
        .map(|(&(r, c), (img, _))| {
            Panel::Picture(Picture {
                title: format!("θi {} / θo {:+}", SOURCES[c], VIEWS[r]),
                width: px,
                height: px,
                rgb: img
                    .iter()
                    .map(|&v| {
                        let g = linear_to_srgb(v as f64 / global_max);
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
        &out.join("fig16"),
    )?;
    let bins = if q.quick { 20 } else { 48 };
    let hists: Vec<Panel> = cells
        .iter()
        .zip(&images)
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
                pts.push((k as f64 * width, d));
                pts.push(((k + 1) as f64 * width, d));
            }
            let top = pts.iter().map(|p| p.1).fold(0.0, f64::max) * 1.1;
            Panel::Line(LineChart {
                title: format!("θi {} / θo {:+}", SOURCES[c], VIEWS[r]),
                x_label: String::new(),
                y_label: String::new(),
                x_range: (0.0, global_max),
                y_range: (0.0, top.max(1e-9)),
                series: vec![
                    Series::new("", pts, Stroke::Solid, PALETTE[0]),
                    Series::new(
                        "",
                        vec![(*model, 0.0), (*model, top)],
                        Stroke::Dashed,
                        PALETTE[3],
                    ),
                ],
            })
        })
        .collect();
    render(
        &Figure {
            rows: VIEWS.len(),
            cols: SOURCES.len(),
            panel_size: (200, 150),
            panels: hists,
        },
        &out.join("fig17"),
    )?;

    // All samples, all models
    let numbers = db.sample_numbers();
    let datasets: Vec<Vec<Measurement>> = numbers
        .iter()
        .map(|&n| db.sample(n))
        .collect::<Result<_, _>>()?;
    let all = fit_many(&datasets, &ModelKind::ALL, &options);
    let mut rows = String::new();
    let mut scatter = Vec::new();
    let mut wins = [0usize; 4];
    for (n, res) in numbers.iter().zip(&all) {
        let ok: Vec<FitResult> = res
            .iter()
            .filter_map(|r| r.as_ref().ok().cloned())
            .collect();
        let rel = |k: ModelKind| {
            ok.iter()
                .find(|f| f.model == k)
                .map(|f| f.rel_rms)
                .unwrap_or(f64::NAN)
        };
        let best = best_fit(&ok, 0.0).map(|f| f.model);
        if let Some(b) = best {
            wins[ModelKind::ALL.iter().position(|m| *m == b).unwrap_or(0)] += 1;
        }
        scatter.push((rel(ModelKind::OrenNayar), rel(ModelKind::Pitted)));
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{:.4}</td><td>{:.4}</td><td>{:.4}</td><td>{:.4}</td><td>{}</td></tr>",
            curet::sample_label(*n),
            rel(ModelKind::Pitted),
            rel(ModelKind::PittedMixture),
            rel(ModelKind::OrenNayar),
            rel(ModelKind::Lambert),
            best.map(|b| b.name()).unwrap_or("—")
        ));
    }
    let smax = scatter
        .iter()
        .flat_map(|p| [p.0, p.1])
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        * 1.05;
    let fig = Figure {
        rows: 1,
        cols: 1,
        panel_size: (560, 520),
        panels: vec![Panel::Line(LineChart {
            title: "rel_rms per CUReT sample".into(),
            x_label: "Oren–Nayar rel_rms".into(),
            y_label: "pitted rel_rms".into(),
            x_range: (0.0, smax),
            y_range: (0.0, smax),
            series: vec![
                Series::new("samples", scatter, Stroke::Points, PALETTE[0]),
                Series::new(
                    "equal",
                    vec![(0.0, 0.0), (smax, smax)],
                    Stroke::Dashed,
                    PALETTE[7],
                ),
            ],
        })],
    };
    render(&fig, &out.join("curet_scatter"))?;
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
    let wins_text = ModelKind::ALL
        .iter()
        .zip(wins)
        .map(|(m, w)| format!("{}: {w}", m.name()))
        .collect::<Vec<_>>()
        .join(", ");
    Ok(Section {
        title,
        intro: format!(
            "The paper compares the model with sample 11 by eye; here every model is fitted by bounded \
             Levenberg–Marquardt (multi-start) to all {} valid measurements of the sample (205 conditions, \
             negative values treated as missing), and the same for all {} samples. rel_rms = rms / mean \
             measured BRDF. Lowest rel_rms per sample — {wins_text}.",
            data.len(),
            numbers.len()
        ),
        items: vec![
            Item::Html {
                title: "Fits to sample 11".into(),
                body: format!("<table><thead><tr><th>model</th><th>parameters ± s.e.</th><th>rms (sr⁻¹)</th><th>rel_rms</th><th>n</th></tr></thead><tbody>{fit_rows}</tbody></table>"),
            },
            Item::Figure {
                stem: "fig15".into(),
                title: "Fig. 15: sample 11 in the plane of incidence".into(),
                caption: format!(
                    "Points: CUReT measurements with view and source in one plane; solid: the pitted model \
                     fitted to all conditions ({}); dashed: Oren–Nayar fitted the same way ({}).",
                    param_text(pitted_fit),
                    param_text(on_fit)
                ),
            },
            Item::Figure {
                stem: "fig16".into(),
                title: "Fig. 16: predicted textures for sample 11".into(),
                caption: format!(
                    "PREDICTIONS of the fitted pitted model (the CUReT images are not part of the data): \
                     albedo {albedo:.3}, aperture {:.1}°, {layout_note}, fixed orifice diameter; columns: \
                     source 11.25°–78.75°; rows: view −78.75° (forward) to +78.75° (backward); one exposure \
                     for all panels. {px}×{px} pixels, 4 samples per pixel.",
                    aperture.to_degrees()
                ),
            },
            Item::Figure {
                stem: "fig17".into(),
                title: "Fig. 17: predicted histograms for sample 11".into(),
                caption: "Pixel-radiance histograms of the textures of fig. 16 (same layout); dashed: the \
                          model's mean radiance BRDF·cos θi for the realised coverage."
                    .into(),
            },
            Item::Figure {
                stem: "curet_scatter".into(),
                title: "Pitted against Oren–Nayar on all samples".into(),
                caption: "Each point is one CUReT sample: rel_rms of the fitted Oren–Nayar model (x) and \
                          of the fitted single-aperture pitted model (y); below the diagonal the pitted \
                          model fits better."
                    .into(),
            },
            Item::Html {
                title: "All samples: rel_rms per model".into(),
                body: format!("<table><thead><tr><th>sample</th><th>pitted</th><th>pitted-mixture</th><th>oren-nayar</th><th>lambert</th><th>best</th></tr></thead><tbody>{rows}</tbody></table>"),
            },
        ],
    })
}

//! Textons and radiance histograms (paper figs. 13 and 14) and the colour shift of pits.

use super::plot::{render, Figure, Legend, LineChart, Panel, Picture, Series, Stroke, PALETTE};
use super::{csv_numbers, Quality, Section};
use anyhow::Result;
use pitted::imaging::linear_to_srgb;
use pitted::imaging::normal_histogram::NormalIncidenceHistogram;
use pitted::imaging::HistogramSpec;
use pitted::imaging::{
    paper_fig13_geometry, render_texton, texton_histogram, TextonSettings, PAPER_FIG13_COLUMNS,
    PAPER_FIG13_ROWS,
};
use pitted::imaging::{Albedo, Scene};
use pitted::{Brdf, Direction, Exact, Pit, Surface};
use rayon::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::new(theta_deg.to_radians(), phi_deg.to_radians()).expect("valid direction")
}

/// A white material, as the paper's figs. 13 and 14 (tied to its white-surface figs. 4 and 5).
const TEXTON_ALBEDO: f64 = 1.0;

/// Figures 13 and 14.
pub fn textons(q: &Quality) -> Result<Section> {
    let settings = TextonSettings {
        width: q.texton_px,
        height: q.texton_px,
        samples_per_pixel: q.texton_spp,
        ..TextonSettings::default()
    };
    let cells: Vec<(usize, usize)> = (0..PAPER_FIG13_ROWS)
        .flat_map(|r| (0..PAPER_FIG13_COLUMNS).map(move |c| (r, c)))
        .collect();
    // first the textons, then the histograms on one radiance axis for the whole panel (as the
    // paper's fig. 14)
    type Entry = Option<(String, Scene, pitted::imaging::Texton)>;
    let textons: Vec<Entry> = cells
        .par_iter()
        .map(|&(r, c)| -> Result<Entry> {
            let Some((alpha, beta, eps)) = paper_fig13_geometry(r, c) else {
                return Ok(None);
            };
            let scene = Scene::new(dir(alpha, 0.0), dir(beta, eps), Albedo::Grey(TEXTON_ALBEDO));
            let texton = render_texton(FRAC_PI_2, &scene, &settings)?;
            Ok(Some((
                format!("({alpha:.0}°, {beta:.0}°, {eps:.0}°)"),
                scene,
                texton,
            )))
        })
        .collect::<Result<_>>()?;
    let top_radiance = textons
        .iter()
        .flatten()
        .map(|t| t.2.max_cavity_sample())
        .fold(0.0, f64::max)
        * 1.05;
    type Cell = (Panel, Panel, Vec<Vec<f64>>);
    let analytic = NormalIncidenceHistogram::new(Pit::hemispherical(TEXTON_ALBEDO)?)?;
    let rendered: Vec<Result<Cell>> = textons
        .par_iter()
        .map(|entry| -> Result<Cell> {
            let Some((title, scene, texton)) = entry else {
                return Ok((Panel::Empty, Panel::Empty, vec![]));
            };
            // "maximum radiance = paper white in each picture", as the paper's fig. 13
            let values = texton.radiance();
            let max = values.iter().copied().fold(0f32, f32::max).max(1e-12) as f64;
            let rgb = values
                .iter()
                .map(|&v| {
                    let g = linear_to_srgb(v as f64 / max);
                    [g, g, g]
                })
                .collect();
            let picture = Panel::Picture(Picture {
                title: title.clone(),
                width: texton.width(),
                height: texton.height(),
                rgb,
            });
            let spec = HistogramSpec {
                bins: if q.quick { 24 } else { 60 },
                range: Some((0.0, top_radiance)),
                include_plane: false,
            };
            let hist = texton_histogram(FRAC_PI_2, scene, &settings, &spec)?;
            let mut pts = Vec::with_capacity(hist.bins() * 2 + 2);
            let mut top = 0.0f64;
            for k in 0..hist.bins() {
                let (a, b) = hist.bin_edges(k);
                let d = hist.density(k);
                top = top.max(d);
                pts.push((a, d));
                pts.push((b, d));
            }
            let (a, b, e) = (
                scene.incident.theta().to_degrees(),
                scene.exitant.theta().to_degrees(),
                scene.exitant.phi().to_degrees(),
            );
            let rows: Vec<Vec<f64>> = (0..hist.bins())
                .map(|k| {
                    let (lo, hi) = hist.bin_edges(k);
                    vec![a, b, e, lo, hi, hist.density(k)]
                })
                .collect();
            let mut series = vec![Series::new(
                if a == 0.0 && b == 0.0 { "rendered" } else { "" },
                pts,
                Stroke::Solid,
                PALETTE[0],
            )];
            if a == 0.0 && b == 0.0 {
                // the paper's analytic histogram at normal incidence and view
                let (lo, hi) = analytic.range();
                let mut curve = vec![(lo, 0.0)];
                curve.extend((0..=100).map(|k| {
                    let l = lo + (hi - lo) * k as f64 / 100.0;
                    (l, analytic.density(l.min(hi)))
                }));
                curve.push((hi, 0.0));
                top = top.max(analytic.density(hi));
                series.push(Series::new(
                    "closed form",
                    curve,
                    Stroke::Dashed,
                    PALETTE[3],
                ));
            }
            let chart = Panel::Line(
                LineChart::new(
                    title.clone(),
                    "radiance per unit H⊥ (sr⁻¹)",
                    "density (1/radiance)",
                    (0.0, top_radiance),
                    (0.0, top * 1.12),
                    series,
                )
                .legend(Legend::UpperLeft)
                .ticks(5, 4),
            );
            Ok((picture, chart, rows))
        })
        .collect();
    let mut pictures = Vec::new();
    let mut charts = Vec::new();
    let mut rows = Vec::new();
    for r in rendered {
        let (p, c, d) = r?;
        pictures.push(p);
        charts.push(c);
        rows.extend(d);
    }
    let mut sec = Section::new(
        "Textons and radiance histograms (figs. 13 and 14)",
        "Because the model is geometrically realisable it predicts what the surface looks like. \
         A texton is the orthographic image of one pit with a margin of the plane; its histogram \
         counts cavity area by radiance. At normal incidence: a light centre with a dark rim and a \
         histogram skewed to the high end, starting at the diffuse radiance; oblique incidence \
         adds the cast shadow, a narrow mode at the diffuse radiance; in forward view the texton \
         becomes a light–dark dipole and then a grey blob.",
    );
    sec.figure(
        render(
            &Figure {
                rows: PAPER_FIG13_ROWS,
                cols: PAPER_FIG13_COLUMNS,
                panel_size: (220, 230),
                panels: pictures,
            },
            "fig13",
        )?,
        "Fig. 13: textons of the hemispherical pit",
        format!(
            "Orthographic images of one hemispherical pit (Ψ = 90°) of a white material (ρ = \
             {TEXTON_ALBEDO}, as the paper) with a margin of the plane; panels labelled (α, β, ε) = \
             (θi, θo, φo) with φi = 0; rows α = 0°, 30°, 60°; columns β = 0°, 30°, 60° backward (ε = 0°) \
             and 30°, 60° forward (ε = 180°). {0}×{0} pixels, {1} stratified samples per pixel; each \
             picture's maximum radiance is white (sRGB), as in the paper.",
            q.texton_px, q.texton_spp
        ),
        vec![],
    );
    sec.figure(
        render(
            &Figure {
                rows: PAPER_FIG13_ROWS,
                cols: PAPER_FIG13_COLUMNS,
                panel_size: (270, 210),
                panels: charts,
            },
            "fig14",
        )?,
        "Fig. 14: radiance histograms of the textons",
        format!(
            "Area-weighted histograms of the cavity's radiance (plane excluded) of the textons of fig. \
             13, same layout: probability density (per unit radiance) against radiance per unit normal \
             irradiance H⊥ (sr⁻¹), one radiance axis for all panels; Ψ = 90°, ρ = {TEXTON_ALBEDO}. \
             Dashed red in the (0°, 0°) panel: the closed-form histogram at normal incidence and view, \
             p(L) = 2π u/(ρ sin²Ψ) with u = πL/ρ − H_d on [ρ H_d/π, ρ(1 + H_d)/π] (H_d the diffuse \
             irradiance, paper eq. 11): linear, its mode at the brightest radiance."
        ),
        vec![csv_numbers(
            "fig14.csv",
            &["alpha", "beta", "epsilon", "radiance_lo", "radiance_hi", "density"],
            &rows,
        )?],
    );
    Ok(sec)
}

/// The colour shift of a coloured material in pits.
pub fn colour(_q: &Quality) -> Result<Section> {
    // A yellowish material, linear sRGB albedo.
    let rgb = [0.85, 0.6, 0.25];
    let (i, e) = (dir(0.0, 0.0), dir(0.0, 0.0));
    let forward = (dir(60.0, 0.0), dir(60.0, 180.0));
    let mut rows = String::new();
    let mut swatches = Vec::new();
    let norm = |c: [f64; 3]| {
        let m = c.iter().copied().fold(0.0, f64::max).max(1e-12);
        [c[0] / m, c[1] / m, c[2] / m]
    };
    let mut entries: Vec<(String, [f64; 3])> =
        vec![("plane (Lambert ρ/π)".into(), rgb.map(|r| r / PI))];
    let pit_normal = rgb.map(|r| {
        Exact::new(Surface::single(r, FRAC_PI_2).expect("s"))
            .checked_eval(&i, &e)
            .map(|v| v.total)
            .unwrap_or(f64::NAN)
    });
    entries.push(("pits, normal incidence and view".into(), pit_normal));
    let pit_forward = rgb.map(|r| {
        Exact::new(Surface::single(r, FRAC_PI_2).expect("s"))
            .checked_eval(&forward.0, &forward.1)
            .map(|v| v.total)
            .unwrap_or(f64::NAN)
    });
    entries.push((
        "pits, forward 60°/60° (interreflection only)".into(),
        pit_forward,
    ));
    let csv_rows: Vec<Vec<f64>> = entries
        .iter()
        .enumerate()
        .map(|(k, (_, c))| vec![k as f64, c[0], c[1], c[2]])
        .collect();
    for (name, c) in &entries {
        let n = norm(*c);
        let chroma = |c: [f64; 3]| {
            let s = c[0] + c[1] + c[2];
            (c[0] / s, c[1] / s)
        };
        let (r, g) = chroma(*c);
        rows.push_str(&format!(
            "<tr><td>{name}</td><td>{:.4}</td><td>{:.4}</td><td>{:.4}</td><td>{r:.3}</td><td>{g:.3}</td></tr>",
            c[0], c[1], c[2]
        ));
        swatches.push(Panel::Picture(Picture {
            title: name.clone(),
            width: 1,
            height: 1,
            rgb: vec![n.map(linear_to_srgb)],
        }));
    }
    let mut sec = Section::new(
        "Colour shift",
        "Interreflection multiplies the albedo with itself (ρ², ρ³, …), so pits boost high \
         albedos: a yellowish material looks more saturated (more orange) in the pits than on the \
         plane, most of all where only interreflected light is seen (the paper's remark on the \
         painters' reddish navel).",
    );
    sec.figure(
        render(
            &Figure {
                rows: 1,
                cols: swatches.len(),
                panel_size: (260, 200),
                panels: swatches,
            },
            "colour",
        )?,
        "The colour of the plane and of the pits",
        format!(
            "Linear-sRGB albedo ({}, {}, {}); hemispherical pits, coverage 1; each swatch scaled so \
             that its largest channel is white, so only the chromaticity differs.",
            rgb[0], rgb[1], rgb[2]
        ),
        vec![csv_numbers("colour.csv", &["case", "r", "g", "b"], &csv_rows)?],
    );
    sec.html(
        "BRDF per channel (sr⁻¹) and chromaticity",
        format!(
            "<table><thead><tr><th></th><th>R</th><th>G</th><th>B</th><th>r = R/(R+G+B)</th><th>g</th></tr></thead><tbody>{rows}</tbody></table>"
        ),
    );
    Ok(sec)
}

//! The paper's BRDF figures (4, 5, 7, 8, 9, 10, 12) and the report's own: validation of the
//! evaluators, scattering orders and effects, directional albedo.

use super::plot::{
    render, Figure, HemisphereMap, Legend, LineChart, Panel, PolarChart, Series, Stroke, PALETTE,
};
use super::{csv_numbers, Quality, Section};
use anyhow::Result;
use pitted::brdf::directional_albedo_quadrature;
use pitted::{
    ApertureDistribution, Brdf, Closed, Direction, Effects, Exact, MonteCarlo, OrenNayar,
    PathTrace, Pit, Surface,
};
use rayon::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::new(theta_deg.abs().min(90.0).to_radians(), phi_deg.to_radians())
        .expect("valid direction")
}

/// BRDF along a meridian: signed view co-elevation β (positive towards azimuth `phi`, negative
/// opposite), source at (θi, 0).
pub fn meridian(
    model: &dyn Brdf,
    theta_i: f64,
    phi: f64,
    step: f64,
    limit: f64,
) -> Vec<(f64, f64)> {
    // a symmetric grid from −limit to +limit with steps of at most `step`
    let n = (2.0 * limit / step - 1e-9).ceil().max(1.0) as i64;
    let h = 2.0 * limit / n as f64;
    let i = dir(theta_i, 0.0);
    (0..=n)
        .into_par_iter()
        .map(|k| {
            let beta = -limit + k as f64 * h;
            let v = pitted::brdf::meridian(model, &i, phi.to_radians(), beta.to_radians());
            (beta, v)
        })
        .collect()
}

fn hemisphere(albedo: f64) -> Surface {
    Surface::single(albedo, FRAC_PI_2).expect("valid surface")
}

fn max_of(series: &[Series]) -> f64 {
    series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
}

const SOURCES: [f64; 6] = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0];

fn plane_series(model: &dyn Brdf, q: &Quality) -> Vec<Series> {
    SOURCES
        .iter()
        .enumerate()
        .map(|(k, &ti)| {
            Series::new(
                format!("θi = {ti}°"),
                meridian(model, ti, 0.0, q.angle_step, 89.5),
                Stroke::Solid,
                PALETTE[k],
            )
        })
        .collect()
}

/// Rows `(theta_i, beta, value)` of a set of plane-of-incidence series.
fn plane_rows(sources: &[f64], series: &[Series]) -> Vec<Vec<f64>> {
    sources
        .iter()
        .zip(series)
        .flat_map(|(&ti, s)| s.points.iter().map(move |&(b, f)| vec![ti, b, f]))
        .collect()
}

const BETA_LABEL: &str = "view co-elevation β (°), forward < 0 < backward";

/// A chart of the BRDF (sr⁻¹, from 0 to `ymax`) against a signed co-elevation from −90° to 90°.
fn brdf_chart(
    title: impl Into<String>,
    x_label: &str,
    ymax: f64,
    series: Vec<Series>,
) -> LineChart {
    LineChart::new(
        title,
        x_label,
        "BRDF (sr⁻¹)",
        (-90.0, 90.0),
        (0.0, ymax),
        series,
    )
}

/// Figures 4 and 5.
pub fn plane_of_incidence(q: &Quality) -> Result<Section> {
    let rho = 1.0;
    let model = Exact::new(hemisphere(rho));
    let curves = plane_series(&model, q);
    let mut series = curves.clone();
    let ymax = 1.6;
    series.push(Series::new(
        "Lambert ρ/π",
        vec![(-90.0, rho / PI), (90.0, rho / PI)],
        Stroke::Dashed,
        PALETTE[7],
    ));
    let bound: Vec<(f64, f64)> = (0..=178)
        .map(|k| k as f64 * 0.5)
        .map(|b| (b, rho / (PI * b.to_radians().cos())))
        .collect();
    series.push(Series::new(
        "attitude bound ρ/(π cos β)",
        bound,
        Stroke::Dashed,
        RGB_BLACK,
    ));
    let fig4 = Figure::chart(
        (900, 560),
        brdf_chart(
            "Fig. 4 — hemispherical pits, ρ = 1, plane of incidence",
            BETA_LABEL,
            ymax,
            series,
        )
        .ticks(13, 9),
    );
    let mut sec = Section::new(
        "The hemispherical pit in the plane of incidence (paper figs. 4 and 5)",
        "A surface fully covered with hemispherical pits of a white material (ρ = 1), evaluated \
         with the exact method. The pitted surface is lighter than Lambert except in the oblique \
         forward region, and much lighter in backscatter, close to the attitude-effect bound; in \
         extreme forward scattering only the multiply scattered light is seen, half the \
         Lambertian value (the claims are computed in the section “The paper's claims, computed”).",
    );
    let rows = plane_rows(&SOURCES, &curves);
    sec.figure(
        render(&fig4, "fig04")?,
        "Fig. 4: BRDF in the plane of incidence",
        "BRDF f (sr⁻¹) against the signed view co-elevation β (degrees; forward negative) for \
         hemispherical pits (Ψ = 90°), ρ = 1, coverage 1, sources at co-elevation θi = 0°–75° in \
         15° steps, exact evaluator. Dashed grey: Lambert ρ/π; dashed black: the attitude-effect \
         bound ρ/(π cos β) of the saw-tooth surface (fig. 6).",
        vec![csv_numbers(
            "fig04.csv",
            &["theta_i", "beta", "brdf"],
            &rows,
        )?],
    );

    // Fig. 5: the remitted radiance per unit irradiance of the mean plane, N / (H⊥ cos θi) = f.
    // This is the paper's normalisation: its Lambert circle (ρ/π) is the same for every
    // incidence, the forward radiance (only multiply scattered light, ρ²/(2π(2−ρ))) is the same
    // for every incidence, and the backscatter peak grows with obliquity.
    let radius = curves
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(rho / PI, f64::max)
        * 1.03;
    let panels: Vec<Panel> = SOURCES
        .iter()
        .enumerate()
        .map(|(k, &ti)| {
            let lambert: Vec<(f64, f64)> = (-90..=90).map(|b| (b as f64, rho / PI)).collect();
            Panel::Polar(PolarChart {
                title: format!("θi = {ti}°"),
                radius,
                unit: "sr⁻¹".into(),
                series: vec![
                    Series::new("", lambert, Stroke::Dashed, PALETTE[7]),
                    Series::new("", curves[k].points.clone(), Stroke::Solid, PALETTE[k]),
                ],
            })
        })
        .collect();
    sec.figure(
        render(
            &Figure {
                rows: 2,
                cols: 3,
                panel_size: (400, 250),
                panels,
            },
            "fig05",
        )?,
        "Fig. 5: polar plots of the remitted radiance",
        "Radiance per unit irradiance of the mean plane, N/(H⊥ cos θi) (sr⁻¹; this equals the BRDF, \
         and is the paper's normalisation: the Lambertian surface of the same albedo is the same \
         dashed circle of radius ρ/π in every panel), against the view direction in the plane of \
         incidence (up = the normal, backscatter to the right, the source's direction is θi to the \
         right). Ψ = 90°, ρ = 1, coverage 1; one radial scale for all six panels.",
        vec![csv_numbers(
            "fig05.csv",
            &["theta_i", "beta", "radiance"],
            &rows,
        )?],
    );
    Ok(sec)
}

const RGB_BLACK: plotters::style::RGBColor = plotters::style::RGBColor(0, 0, 0);

/// Figures 7 and 8.
pub fn albedo_and_oren_nayar(q: &Quality) -> Result<Section> {
    // Fig. 7: forward (multiply scattered) BRDF against albedo; points from the exact model in a
    // geometry where the singly scattered part vanishes (α + β > 90°, forward).
    let n = 100;
    let d: Vec<(f64, f64)> = (0..=n)
        .map(|k| k as f64 / n as f64)
        .map(|r| (r, r * r / (2.0 * PI * (2.0 - r))))
        .collect();
    let lambert: Vec<(f64, f64)> = vec![(0.0, 0.0), (1.0, 1.0 / PI)];
    let half: Vec<(f64, f64)> = vec![(0.0, 0.0), (1.0, 0.5 / PI)];
    let exact_pts: Vec<(f64, f64)> = (0..=10)
        .map(|k| k as f64 / 10.0)
        .map(|r| {
            let v = Exact::new(hemisphere(r)).eval(&dir(60.0, 0.0), &dir(60.0, 180.0));
            (r, v.total)
        })
        .collect();
    let fig7 = Figure::chart(
        (760, 500),
        LineChart::new(
            "Fig. 7 — forward (diffuse) BRDF of hemispherical pits against albedo",
            "micro-scale albedo ρ",
            "BRDF (sr⁻¹)",
            (0.0, 1.0),
            (0.0, 0.33),
            vec![
                Series::new("pit: ρ²/(2π(2 − ρ))", d.clone(), Stroke::Solid, PALETTE[0]),
                Series::new(
                    "exact, θi = θo = 60°, forward",
                    exact_pts.clone(),
                    Stroke::Points,
                    PALETTE[3],
                ),
                Series::new("Lambert ρ/π", lambert, Stroke::Dashed, PALETTE[7]),
                Series::new("Lambert of albedo ρ/2", half, Stroke::Dashed, PALETTE[2]),
            ],
        ),
    );
    let mut sec = Section::new(
        "Colour of interreflection and the comparison with Oren–Nayar (figs. 7 and 8)",
        "In the forward region only multiply scattered light is seen; its BRDF ρ²/(2π(2 − ρ)) is \
         strongly non-linear in the albedo, which boosts high albedos (a colour shift). The V-groove \
         model of Oren and Nayar and a partly pitted surface give similar BRDFs from dissimilar \
         geometries.",
    );
    let rows: Vec<Vec<f64>> = exact_pts
        .iter()
        .map(|&(r, v)| vec![r, r * r / (2.0 * PI * (2.0 - r)), v, r / PI])
        .collect();
    sec.figure(
        render(&fig7, "fig07")?,
        "Fig. 7: the forward BRDF against albedo",
        "Forward BRDF (sr⁻¹) against the micro-scale albedo ρ for hemispherical pits, coverage 1. \
         Line: the closed form ρ²/(2π(2 − ρ)) (paper eq. 30); points: the exact evaluator at \
         θi = θo = 60°, Δφ = 180° (where no singly scattered light is seen); dashed: Lambert ρ/π and \
         the Lambertian surface of albedo ρ/2.",
        vec![csv_numbers(
            "fig07.csv",
            &["rho", "closed_form", "exact_60_60_forward", "lambert"],
            &rows,
        )?],
    );

    // Fig. 8: Oren–Nayar ρ = 1, σ = 40° beside 40 % hemispherical pits, ρ = 1
    let on = OrenNayar::full(1.0, 40f64.to_radians())?;
    let pits = Exact::new(Surface::new(
        1.0,
        0.4,
        ApertureDistribution::Single(FRAC_PI_2),
    )?);
    let s_on = plane_series(&on, q);
    let s_pits = plane_series(&pits, q);
    let ymax = (max_of(&s_on).max(max_of(&s_pits)) * 1.05).min(1.2);
    let mk = |title: &str, series: Vec<Series>| {
        Panel::Line(brdf_chart(title, BETA_LABEL, ymax, series).ticks(7, 8))
    };
    let fig8 = Figure::row(
        (620, 460),
        vec![
            mk("Oren–Nayar, ρ = 1, σ = 40°", s_on.clone()),
            mk("40 % hemispherical pits, ρ = 1", s_pits.clone()),
        ],
    );
    let mut rows: Vec<Vec<f64>> = plane_rows(&SOURCES, &s_on)
        .into_iter()
        .map(|mut r| {
            r.insert(0, 0.0);
            r
        })
        .collect();
    rows.extend(plane_rows(&SOURCES, &s_pits).into_iter().map(|mut r| {
        r.insert(0, 1.0);
        r
    }));
    sec.figure(
        render(&fig8, "fig08")?,
        "Fig. 8: Oren–Nayar beside a partly pitted surface",
        "BRDF (sr⁻¹) in the plane of incidence against β (°), sources θi = 0°–75° in 15° steps. Left: \
         Oren–Nayar full model (with its interreflection term), ρ = 1, σ = 40°. Right: 40 % of the \
         area covered by hemispherical pits, ρ = 1 (exact). In the CSV, model 0 is Oren–Nayar, 1 the \
         pitted surface.",
        vec![csv_numbers(
            "fig08.csv",
            &["model", "theta_i", "beta", "brdf"],
            &rows,
        )?],
    );
    Ok(sec)
}

/// The BRDF map of fig. 10 for one source: values at cell centres, on the disc's rim for the
/// cells that straddle it (so that every visible cell has its own value), and the CSV rows.
fn hemisphere_map(model: &dyn Brdf, ti: f64, n: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let i = dir(ti, 0.0);
    let cell = 180.0 / n as f64;
    let rows: Vec<Vec<(f64, Option<[f64; 4]>)>> = (0..n)
        .into_par_iter()
        .map(|row| {
            (0..n)
                .map(|col| {
                    let x = -90.0 + (col as f64 + 0.5) * cell;
                    let y = 90.0 - (row as f64 + 0.5) * cell;
                    // nearest point of the cell to the centre of the disc
                    let nx = x.abs() - 0.5 * cell;
                    let ny = y.abs() - 0.5 * cell;
                    let near = nx.max(0.0).hypot(ny.max(0.0));
                    if near >= 90.0 {
                        return (f64::NAN, None);
                    }
                    let r = x.hypot(y).min(89.9);
                    let az = y.atan2(x).to_degrees();
                    let v = model
                        .checked_eval(&i, &dir(r, az))
                        .map(|v| v.total)
                        .unwrap_or(f64::NAN);
                    (v, Some([ti, r, az, v]))
                })
                .collect()
        })
        .collect();
    let values = rows
        .iter()
        .map(|r| r.iter().map(|c| c.0).collect())
        .collect();
    let csv = rows
        .iter()
        .flatten()
        .filter_map(|c| c.1.map(|a| a.to_vec()))
        .collect();
    (values, csv)
}

/// Figures 9 and 10.
pub fn off_plane(q: &Quality) -> Result<Section> {
    let model = Exact::new(hemisphere(1.0));
    let azimuths = [0.0, 30.0, 60.0, 90.0];
    let mut series: Vec<Series> = azimuths
        .iter()
        .enumerate()
        .map(|(k, &phi)| {
            Series::new(
                format!("meridian at azimuth {phi}°"),
                meridian(&model, 60.0, phi, q.angle_step, 89.5),
                Stroke::Solid,
                PALETTE[k],
            )
        })
        .collect();
    let rows: Vec<Vec<f64>> = azimuths
        .iter()
        .zip(&series)
        .flat_map(|(&a, s)| s.points.iter().map(move |&(b, f)| vec![a, b, f]))
        .collect();
    let ymax = (max_of(&series) * 1.05).min(1.6);
    series.push(Series::new(
        "Lambert ρ/π",
        vec![(-90.0, 1.0 / PI), (90.0, 1.0 / PI)],
        Stroke::Dashed,
        PALETTE[7],
    ));
    let fig9 = Figure::chart(
        (860, 520),
        brdf_chart(
            "Fig. 9 — meridional sections, source at 60°, hemispherical pits, ρ = 1",
            "view co-elevation along the meridian (°), negative on the far side",
            ymax,
            series,
        )
        .ticks(13, 8),
    );
    let mut sec = Section::new(
        "Off the plane of incidence (figs. 9 and 10)",
        "The exact method evaluates every pair of directions; these figures need no Monte Carlo. \
         Away from the plane of incidence the attitude boost, the cast shadow and the \
         interreflection all become less conspicuous; at right angles to it the BRDF nearly \
         coincides with Lambert.",
    );
    sec.figure(
        render(&fig9, "fig09")?,
        "Fig. 9: meridional sections",
        "BRDF (sr⁻¹) of hemispherical pits, ρ = 1, coverage 1, source at co-elevation 60° (azimuth \
         0°), along meridional planes at azimuth 0° (the plane of incidence) to 90° (orthogonal to \
         it), against the view co-elevation in that plane (°; positive on the side of the given \
         azimuth, negative on the opposite side). Dashed: Lambert ρ/π.",
        vec![csv_numbers("fig09.csv", &["azimuth", "beta", "brdf"], &rows)?],
    );

    let n = q.map_cells;
    let sources = [0.0, 30.0, 60.0];
    type Grid = Vec<Vec<f64>>;
    let computed: Vec<(Grid, Grid)> = sources
        .iter()
        .map(|&ti| hemisphere_map(&model, ti, n))
        .collect();
    let vmax = computed
        .iter()
        .flat_map(|m| m.0.iter().flatten().copied())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let vmax =
        super::plot::nice_step(vmax / 5.0) * (vmax / super::plot::nice_step(vmax / 5.0)).ceil();
    let mut csv_rows = Vec::new();
    let mut panels = Vec::new();
    for (&ti, (values, rows)) in sources.iter().zip(computed) {
        panels.push(Panel::Map(HemisphereMap {
            title: format!("θi = {ti}°"),
            values,
            max: vmax,
            unit: "N/(H⊥ cos θi) = BRDF (sr⁻¹)".into(),
        }));
        csv_rows.extend(rows);
    }
    sec.figure(
        render(
            &Figure::row((470, 440), panels),
            "fig10",
        )?,
        "Fig. 10: radiance over the exit hemisphere",
        format!(
            "Radiance per unit irradiance of the mean plane (= BRDF, sr⁻¹; the paper's normalisation, \
             as fig. 5) of hemispherical pits, ρ = 1, coverage 1, for sources at θi = 0°, 30°, 60° \
             (azimuth 0°), on an azimuthal-equidistant map of the exit hemisphere (radius = θo; \
             {n}×{n} cells, each evaluated at its centre, or on the rim for cells that straddle it): \
             plane of incidence horizontal (dotted), backscatter to the right; one colour scale for \
             all three. The map is a picture (a PNG inside the SVG); axes and colour bar are vector. \
             CSV: one row per cell, Δφ in (−180°, 180°]."
        ),
        vec![csv_numbers(
            "fig10.csv",
            &["theta_i", "theta_o", "delta_phi", "brdf"],
            &csv_rows,
        )?],
    );
    Ok(sec)
}

/// The best linear combination c·f_hemisphere + (1 − c)·ρ/π of a shallow pit's plane-of-incidence
/// BRDFs (least squares over all given curves) and its relative rms residual: the paper's
/// "not linear combinations" made quantitative.
pub fn best_linear_combination(
    shallow: &[Vec<(f64, f64)>],
    hemi: &[Vec<(f64, f64)>],
) -> (f64, f64) {
    let lambert = 1.0 / PI;
    let (mut num, mut den) = (0.0, 0.0);
    for (s, h) in shallow.iter().zip(hemi) {
        for (a, b) in s.iter().zip(h) {
            if a.1.is_finite() && b.1.is_finite() {
                num += (a.1 - lambert) * (b.1 - lambert);
                den += (b.1 - lambert).powi(2);
            }
        }
    }
    let c = num / den;
    let (mut ss, mut sv, mut n) = (0.0, 0.0, 0usize);
    for (s, h) in shallow.iter().zip(hemi) {
        for (a, b) in s.iter().zip(h) {
            if a.1.is_finite() && b.1.is_finite() {
                let fit = c * b.1 + (1.0 - c) * lambert;
                ss += (a.1 - fit).powi(2);
                sv += a.1 * a.1;
                n += 1;
            }
        }
    }
    let _ = n;
    (c, (ss / sv).sqrt())
}

pub const FIG12_APERTURES: [f64; 6] = [15.0, 30.0, 45.0, 60.0, 75.0, 90.0];

/// The plane-of-incidence BRDF of white pits of each aperture of fig. 12, for one source.
pub fn aperture_curves(theta_i: f64, step: f64) -> Vec<Vec<(f64, f64)>> {
    FIG12_APERTURES
        .iter()
        .map(|&psi| {
            let model = Exact::new(Surface::single(1.0, psi.to_radians()).expect("surface"));
            meridian(&model, theta_i, 0.0, step, 89.5)
        })
        .collect()
}

/// Figure 12 and its non-linearity.
pub fn apertures(q: &Quality) -> Result<Section> {
    let incidences = [0.0, 60.0];
    let curves: Vec<Vec<Vec<(f64, f64)>>> = incidences
        .iter()
        .map(|&ti| aperture_curves(ti, q.angle_step))
        .collect();
    let ymax = 1.25;
    let panels: Vec<Panel> = incidences
        .iter()
        .zip(&curves)
        .map(|(&ti, cs)| {
            let mut series: Vec<Series> = vec![Series::new(
                "Lambert ρ/π",
                vec![(-90.0, 1.0 / PI), (90.0, 1.0 / PI)],
                Stroke::Dashed,
                RGB_BLACK,
            )];
            series.extend(
                FIG12_APERTURES
                    .iter()
                    .zip(cs)
                    .enumerate()
                    .map(|(k, (&psi, c))| {
                        Series::new(format!("Ψ = {psi}°"), c.clone(), Stroke::Solid, PALETTE[k])
                    }),
            );
            Panel::Line(
                brdf_chart(format!("θi = {ti}°"), BETA_LABEL, ymax, series)
                    .legend(Legend::UpperLeft)
                    .ticks(7, 12),
            )
        })
        .collect();
    let mut sec = Section::new(
        "Shallow pits (fig. 12)",
        "The paper needed Monte Carlo for apertures below 90°; the exact method covers them all. \
         Shallow pits lie between the hemispherical pit and Lambert, but are not linear \
         combinations of the two: the second figure fits each shallow pit by the best combination \
         c·(hemispherical pits) + (1 − c)·Lambert (one c for both incidences, least squares) and \
         shows what is left.",
    );
    let mut rows = Vec::new();
    for (&ti, cs) in incidences.iter().zip(&curves) {
        for (&psi, c) in FIG12_APERTURES.iter().zip(cs) {
            rows.extend(c.iter().map(|&(b, f)| vec![psi, ti, b, f]));
        }
    }
    sec.figure(
        render(
            &Figure::row((620, 470), panels),
            "fig12",
        )?,
        "Fig. 12: the effect of the aperture",
        "BRDF (sr⁻¹) in the plane of incidence against β (°) for white pits (ρ = 1, coverage 1) of \
         aperture Ψ = 15°–90° in 15° steps; left normal incidence, right θi = 60°; dashed black: \
         Lambert ρ/π.",
        vec![csv_numbers(
            "fig12.csv",
            &["psi", "theta_i", "beta", "brdf"],
            &rows,
        )?],
    );

    // the non-linearity: best linear combinations for Ψ = 30°, 45°, 60°
    let hemi: Vec<Vec<(f64, f64)>> = curves.iter().map(|cs| cs[5].clone()).collect();
    let chosen = [1usize, 2, 3];
    let fits: Vec<(f64, f64)> = chosen
        .iter()
        .map(|&k| {
            let shallow: Vec<Vec<(f64, f64)>> = curves.iter().map(|cs| cs[k].clone()).collect();
            best_linear_combination(&shallow, &hemi)
        })
        .collect();
    let mut lin_rows = Vec::new();
    let panels: Vec<Panel> = incidences
        .iter()
        .enumerate()
        .map(|(j, &ti)| {
            let mut series = Vec::new();
            for (n, (&k, &(c, _))) in chosen.iter().zip(&fits).enumerate() {
                let psi = FIG12_APERTURES[k];
                let color = PALETTE[k];
                let comb: Vec<(f64, f64)> = hemi[j]
                    .iter()
                    .map(|&(b, f)| (b, c * f + (1.0 - c) / PI))
                    .collect();
                for (a, b) in curves[j][k].iter().zip(&comb) {
                    lin_rows.push(vec![psi, ti, a.0, a.1, c, b.1]);
                }
                series.push(Series::new(
                    format!("Ψ = {psi}°"),
                    curves[j][k].clone(),
                    Stroke::Solid,
                    color,
                ));
                series.push(Series::new(
                    if n == 0 {
                        "best c·hemisphere + (1 − c)·Lambert (dotted)".to_string()
                    } else {
                        String::new()
                    },
                    comb,
                    Stroke::Dotted,
                    color,
                ));
            }
            Panel::Line(
                brdf_chart(
                    format!("θi = {ti}°"),
                    BETA_LABEL,
                    if ti == 0.0 { 0.5 } else { 1.0 },
                    series,
                )
                .legend(Legend::UpperLeft)
                .ticks(7, 6),
            )
        })
        .collect();
    let text: Vec<String> = chosen
        .iter()
        .zip(&fits)
        .map(|(&k, &(c, r))| {
            format!(
                "Ψ = {}°: c = {c:.3}, relative rms residual {:.1} %",
                FIG12_APERTURES[k],
                100.0 * r
            )
        })
        .collect();
    sec.figure(
        render(
            &Figure::row((620, 470), panels),
            "fig12_linear",
        )?,
        "Fig. 12, overlay: shallow pits are not linear combinations",
        format!(
            "BRDF (sr⁻¹) against β (°), ρ = 1: solid, white pits of aperture Ψ; dotted (same colour), \
             the best linear combination c·f(Ψ = 90°) + (1 − c)·ρ/π, one c per aperture fitted to \
             both incidences: {}.",
            text.join("; ")
        ),
        vec![csv_numbers(
            "fig12_linear.csv",
            &["psi", "theta_i", "beta", "brdf", "c", "combination"],
            &lin_rows,
        )?],
    );
    Ok(sec)
}

/// The validation table: exact against the closed forms, Monte Carlo and path tracing.
pub fn validation(q: &Quality) -> Result<Section> {
    let cases: [(f64, f64, f64, f64, f64); 10] = [
        (90.0, 0.8, 0.0, 0.0, 0.0),
        (90.0, 0.8, 30.0, 20.0, 0.0),
        (90.0, 0.8, 30.0, 20.0, 180.0),
        (90.0, 1.0, 60.0, 70.0, 0.0),
        (90.0, 0.5, 45.0, 60.0, 90.0),
        (60.0, 0.9, 45.0, 30.0, 90.0),
        (30.0, 1.0, 50.0, 50.0, 30.0),
        (15.0, 0.7, 70.0, 40.0, 180.0),
        (75.0, 0.3, 80.0, 10.0, 45.0),
        (45.0, 0.95, 20.0, 85.0, 135.0),
    ];
    let rows: Vec<String> = cases
        .par_iter()
        .enumerate()
        .map(|(k, &(psi, rho, ti, to, dphi))| -> Result<String> {
            let surface = Surface::single(rho, psi.to_radians())?;
            let (i, e) = (dir(ti, 0.0), dir(to, dphi));
            let exact = Exact::new(surface.clone()).checked_eval(&i, &e)?;
            let closed = if psi == 90.0 && (dphi == 0.0 || dphi == 180.0 || ti == 0.0 || to == 0.0) {
                let c = Closed::new(surface.clone())?.checked_eval(&i, &e)?.total;
                format!("{c:.10}")
            } else {
                "—".into()
            };
            let mc = MonteCarlo::new(surface.clone(), q.samples, 1000 + k as u64)?.checked_eval(&i, &e)?;
            let pt = PathTrace::new(surface, q.samples, 2000 + k as u64)?.checked_eval(&i, &e)?;
            let z = |v: &pitted::BrdfValue| (v.total - exact.total) / v.stderr.unwrap_or(f64::NAN);
            Ok(format!(
                "<tr><td>{psi}</td><td>{rho}</td><td>{ti}</td><td>{to}</td><td>{dphi}</td><td>{:.10}</td><td>{closed}</td>\
                 <td>{:.6} ± {:.6}</td><td>{:+.2}</td><td>{:.6} ± {:.6}</td><td>{:+.2}</td></tr>",
                exact.total,
                mc.total,
                mc.stderr.unwrap_or(f64::NAN),
                z(&mc),
                pt.total,
                pt.stderr.unwrap_or(f64::NAN),
                z(&pt)
            ))
        })
        .collect::<Result<_>>()?;
    let table = format!(
        "<table><thead><tr><th>Ψ (°)</th><th>ρ</th><th>θi (°)</th><th>θo (°)</th><th>Δφ (°)</th>\
         <th>exact (sr⁻¹)</th><th>closed form</th><th>Monte Carlo ± s.e.</th><th>z</th>\
         <th>path tracing ± s.e.</th><th>z</th></tr></thead><tbody>{}</tbody></table>",
        rows.join("")
    );
    let mut sec = Section::new(
        "Validation: four evaluators",
        format!(
            "The exact method against the paper's closed forms (hemisphere, plane of incidence), the \
             paper's Monte Carlo method (§4.1: sampled orifice, exact shadow test, analytic diffuse term) \
             and a brute-force path tracer that follows every Lambertian bounce in the cavity. {} samples \
             per stochastic estimate; z = (estimate − exact) / standard error should look like standard \
             normal draws. The test suite checks the same on 20 random geometries (|z| < 4) and the exact \
             method against an independent quadrature on 240 geometries (≤ 1e-10 relative).",
            q.samples
        ),
    );
    sec.html("Exact, closed form, Monte Carlo and path tracing", table);
    Ok(sec)
}

/// Scattering orders and the effect switches.
pub fn orders_and_effects(q: &Quality) -> Result<Section> {
    let (psi, rho, ti) = (FRAC_PI_2, 0.9, 45.0);
    let pit = Pit::new(rho, psi)?;
    let exact = Exact::new(Surface::single(rho, psi)?);
    let single: Vec<(f64, f64)> = meridian(
        &exact.clone().with_effects(Effects {
            interreflection: false,
            ..Effects::default()
        }),
        ti,
        0.0,
        q.angle_step,
        89.5,
    );
    let o2 = pit.scattering_order_brdf(2)?;
    let o3 = pit.scattering_order_brdf(3)?;
    let total_mult = pit.multiple_scattering_brdf();
    let add = |c: f64| single.iter().map(|&(b, f)| (b, f + c)).collect::<Vec<_>>();
    let orders = vec![
        Series::new("single (k = 1)", single.clone(), Stroke::Solid, PALETTE[0]),
        Series::new("+ double (k = 2)", add(o2), Stroke::Solid, PALETTE[1]),
        Series::new("+ triple (k = 3)", add(o2 + o3), Stroke::Solid, PALETTE[2]),
        Series::new("all orders", add(total_mult), Stroke::Solid, PALETTE[3]),
    ];
    let ymax = (max_of(&orders) * 1.05).min(1.6);
    let effects = [
        ("full model", Effects::default(), Stroke::Solid),
        (
            "no interreflection",
            Effects {
                interreflection: false,
                ..Effects::default()
            },
            Stroke::Dashed,
        ),
        (
            "no cast shadow",
            Effects {
                cast_shadow: false,
                ..Effects::default()
            },
            Stroke::Solid,
        ),
        (
            "no interposition",
            Effects {
                interposition: false,
                ..Effects::default()
            },
            Stroke::Dashed,
        ),
    ];
    let eff_series: Vec<Series> = effects
        .iter()
        .enumerate()
        .map(|(k, (name, eff, stroke))| {
            Series::new(
                *name,
                meridian(
                    &exact.clone().with_effects(*eff),
                    ti,
                    0.0,
                    q.angle_step,
                    85.0,
                ),
                *stroke,
                PALETTE[k],
            )
        })
        .collect();
    let ymax2 = (max_of(&eff_series) * 1.05).min(2.0);
    let mut rows = Vec::new();
    for (k, s) in orders.iter().enumerate() {
        rows.extend(s.points.iter().map(|&(b, f)| vec![0.0, k as f64, b, f]));
    }
    for (k, s) in eff_series.iter().enumerate() {
        rows.extend(s.points.iter().map(|&(b, f)| vec![1.0, k as f64, b, f]));
    }
    let fig = Figure::row(
        (620, 460),
        vec![
            Panel::Line(
                brdf_chart("Scattering orders (paper eq. 13)", BETA_LABEL, ymax, orders)
                    .ticks(7, 8),
            ),
            Panel::Line(
                brdf_chart("Effects switched off", BETA_LABEL, ymax2, eff_series).ticks(7, 8),
            ),
        ],
    );
    let table: String = (1..=6)
        .map(|k| {
            let v = if k == 1 {
                "direction dependent".to_string()
            } else {
                format!("{:.6}", pit.scattering_order_brdf(k).unwrap_or(f64::NAN))
            };
            format!("<tr><td>{k}</td><td>{v}</td></tr>")
        })
        .collect();
    let mut sec = Section::new(
        "Scattering orders and the relative contributions of the effects",
        format!(
            "Hemispherical pits, ρ = {rho}, source at {ti}°, plane of incidence. The k-fold scattered light \
             is sin²Ψ/(4π) ρ^k sin^(2(k−2))(Ψ/2) for k ≥ 2, the same for every pair of directions; \
             all orders together: {total_mult:.6} sr⁻¹. Switching off interreflection gives the Bennett / van \
             Diggelen single-scattering approximation; without cast shadows only attached shadow darkens the \
             cavity; without interposition every front-facing element is seen (both unphysical, they diverge \
             towards grazing)."
        ),
    );
    sec.figure(
        render(&fig, "orders")?,
        "Orders of scattering and effect switches",
        format!(
            "BRDF (sr⁻¹) against β (°) in the plane of incidence; Ψ = 90°, ρ = {rho}, coverage 1, \
             θi = {ti}°; exact evaluator. Left: the singly scattered part plus the orders of multiple \
             scattering; right: the model with one effect switched off. CSV: panel 0 = orders \
             (series 0–3 as in the legend), panel 1 = effects."
        ),
        vec![csv_numbers(
            "orders.csv",
            &["panel", "series", "beta", "brdf"],
            &rows,
        )?],
    );
    sec.html(
        "BRDF of k-fold scattering (sr⁻¹)",
        format!(
            "<table><thead><tr><th>k</th><th>f_k</th></tr></thead><tbody>{table}</tbody></table>"
        ),
    );
    Ok(sec)
}

/// The directional albedo against aperture and albedo.
pub fn directional_albedo(q: &Quality) -> Result<Section> {
    let rhos = [0.2, 0.5, 0.8, 0.95, 1.0];
    let mut series = Vec::new();
    let mut rows = Vec::new();
    for (k, &rho) in rhos.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (1..=90)
            .map(|a| {
                let psi = a as f64;
                (
                    psi,
                    Pit::new(rho, psi.to_radians())
                        .map(|p| p.directional_albedo())
                        .unwrap_or(f64::NAN),
                )
            })
            .collect();
        rows.extend(
            pts.iter()
                .map(|&(psi, a)| vec![rho, psi, f64::NAN, a, f64::NAN]),
        );
        series.push(Series::new(
            format!("ρ = {rho}"),
            pts,
            Stroke::Solid,
            PALETTE[k],
        ));
    }
    // numerical integration of the exact BRDF over the exit hemisphere (independent of the
    // closed form) at several apertures and incidences: the albedo does not depend on θi
    let incidences = [0.0, 35.0, 70.0];
    let cases: Vec<(f64, f64)> = incidences
        .iter()
        .flat_map(|&ti| [15.0, 45.0, 75.0, 90.0].map(|psi| (ti, psi)))
        .collect();
    let tol = if q.quick { 1e-5 } else { 1e-8 };
    let check: Vec<(f64, f64, f64, f64)> = cases
        .par_iter()
        .map(|&(ti, psi)| {
            let model = Exact::new(Surface::single(0.8, f64::to_radians(psi)).expect("surface"));
            let v = directional_albedo_quadrature(&model, &dir(ti, 0.0), tol).unwrap_or(f64::NAN);
            let c = Pit::new(0.8, f64::to_radians(psi))
                .map(|p| p.directional_albedo())
                .unwrap_or(f64::NAN);
            (ti, psi, v, c)
        })
        .collect();
    let markers = [Stroke::Points, Stroke::Squares, Stroke::Points];
    let colours = [RGB_BLACK, RGB_BLACK, PALETTE[6]];
    for (k, &ti) in incidences.iter().enumerate() {
        series.push(Series::new(
            format!("∫ f cos θo dω, exact BRDF, ρ = 0.8, θi = {ti}°"),
            check
                .iter()
                .filter(|c| c.0 == ti)
                .map(|c| (c.1 + (k as f64 - 1.0) * 1.2, c.2))
                .collect(),
            markers[k],
            colours[k],
        ));
    }
    rows.extend(
        check
            .iter()
            .map(|&(ti, psi, v, c)| vec![0.8, psi, ti, c, v]),
    );
    let fig = Figure::chart(
        (760, 560),
        LineChart::new(
            "Directional albedo of a pit",
            "aperture Ψ (°)",
            "directional albedo (reflected / incident flux)",
            (0.0, 92.0),
            (0.0, 1.75),
            series,
        )
        .ticks(10, 8),
    );
    let table_rows: String = check
        .iter()
        .map(|(ti, psi, v, c)| {
            format!(
                "<tr><td>{ti}</td><td>{psi}</td><td>{v:.10}</td><td>{c:.10}</td><td>{:.1e}</td></tr>",
                (v - c).abs()
            )
        })
        .collect();
    let mut sec = Section::new(
        "Directional albedo",
        "The pit's directional albedo ρ cos²(Ψ/2)/(1 − ρ sin²(Ψ/2)) is the same for every direction of \
         incidence; a white pit returns all light. Points: the exact BRDF integrated over the exit \
         hemisphere by adaptive quadrature, for three directions of incidence.",
    );
    sec.figure(
        render(&fig, "albedo")?,
        "Directional albedo against aperture and albedo",
        "Directional albedo (dimensionless) of one pit against its aperture Ψ (°), coverage 1. Lines: \
         the closed form for ρ = 0.2–1; markers: ∫ f cos θo dω of the exact BRDF by adaptive \
         quadrature, ρ = 0.8, at θi = 0° (dots, drawn 1.2° left), 35° (squares) and 70° (pink dots, \
         1.2° right) — the same value for every incidence. CSV: theta_i and quadrature empty for \
         the closed-form rows.",
        vec![csv_numbers(
            "albedo.csv",
            &["rho", "psi", "theta_i", "closed_form", "quadrature"],
            &rows,
        )?],
    );
    sec.html(
        "Energy check",
        format!(
            "<table><thead><tr><th>θi (°)</th><th>Ψ (°)</th><th>integrated</th><th>closed form</th><th>|difference|</th></tr></thead><tbody>{table_rows}</tbody></table>"
        ),
    );
    Ok(sec)
}

//! The paper's BRDF figures (4, 5, 7, 8, 9, 10, 12) and the report's own: validation of the
//! evaluators, scattering orders and effects, directional albedo.

use super::plot::{
    render, Figure, HemisphereMap, LineChart, Panel, PolarChart, Series, Stroke, PALETTE,
};
use super::{Item, Quality, Section};
use anyhow::Result;
use pitted::brdf::directional_albedo_quadrature;
use pitted::{
    ApertureDistribution, Brdf, Closed, Direction, Effects, Exact, MonteCarlo, OrenNayar,
    PathTrace, Pit, Surface,
};
use rayon::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::new(theta_deg.abs().min(90.0).to_radians(), phi_deg.to_radians())
        .expect("valid direction")
}

/// BRDF along a meridian: signed view co-elevation β (positive towards azimuth `phi`, negative
/// opposite), source at (θi, 0).
fn meridian(model: &dyn Brdf, theta_i: f64, phi: f64, step: f64, limit: f64) -> Vec<(f64, f64)> {
    let n = (2.0 * limit / step).round() as i64;
    let i = dir(theta_i, 0.0);
    (0..=n)
        .into_par_iter()
        .map(|k| {
            let beta = -limit + k as f64 * step;
            let e = if beta >= 0.0 {
                dir(beta, phi)
            } else {
                dir(-beta, phi + 180.0)
            };
            (
                beta,
                model.eval(&i, &e).map(|v| v.total).unwrap_or(f64::NAN),
            )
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

/// Figures 4 and 5.
pub fn plane_of_incidence(out: &Path, q: &Quality) -> Result<Section> {
    let rho = 1.0;
    let model = Exact::new(hemisphere(rho));
    let mut series = plane_series(&model, q);
    let ymax = (max_of(&series) * 1.05).min(1.6);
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
    let fig4 = Figure {
        rows: 1,
        cols: 1,
        panel_size: (900, 560),
        panels: vec![Panel::Line(LineChart {
            title: "Fig. 4 — hemispherical pits, ρ = 1, plane of incidence".into(),
            x_label: "view co-elevation β (°), forward < 0 < backward".into(),
            y_label: "BRDF (sr⁻¹)".into(),
            x_range: (-90.0, 90.0),
            y_range: (0.0, ymax),
            series: series.clone(),
        })],
    };
    render(&fig4, &out.join("fig04"))?;

    // Fig. 5: radiance N = f cos θi (unit normal irradiance) against the view direction
    let panels: Vec<Panel> = SOURCES
        .iter()
        .enumerate()
        .map(|(k, &ti)| {
            let c = ti.to_radians().cos();
            let pts: Vec<(f64, f64)> = series[k].points.iter().map(|&(b, f)| (b, f * c)).collect();
            let lambert: Vec<(f64, f64)> = (-90..=90).map(|b| (b as f64, rho / PI * c)).collect();
            let r = pts
                .iter()
                .map(|p| p.1)
                .fold(0.0, f64::max)
                .max(rho / PI * c)
                * 1.05;
            Panel::Polar(PolarChart {
                title: format!("θi = {ti}°"),
                radius: r,
                series: vec![
                    Series::new("", pts, Stroke::Solid, PALETTE[k]),
                    Series::new("", lambert, Stroke::Dashed, PALETTE[7]),
                ],
            })
        })
        .collect();
    render(
        &Figure {
            rows: 2,
            cols: 3,
            panel_size: (380, 230),
            panels,
        },
        &out.join("fig05"),
    )?;
    Ok(Section {
        title: "The hemispherical pit in the plane of incidence (paper figs. 4 and 5)".into(),
        intro: "A surface fully covered with hemispherical pits of a white material (ρ = 1), \
                evaluated with the exact method. The pitted surface is lighter than Lambert \
                except in the oblique forward region, and much lighter in backscatter, close to \
                the attitude-effect bound; in extreme forward scattering only the multiply \
                scattered light is seen, half the Lambertian value."
            .into(),
        items: vec![
            Item::Figure {
                stem: "fig04".into(),
                title: "Fig. 4: BRDF in the plane of incidence".into(),
                caption: "Ψ = 90°, ρ = 1, coverage 1; sources at co-elevation 0°–75° in 15° steps; \
                          signed view co-elevation (forward negative). Dashed grey: Lambert ρ/π; \
                          dashed black: the attitude-effect bound ρ/(π cos β)."
                    .into(),
            },
            Item::Figure {
                stem: "fig05".into(),
                title: "Fig. 5: polar plots of the remitted radiance".into(),
                caption: "Radiance N = f·cos θi per unit normal irradiance against the view direction \
                          in the plane of incidence (up = normal, backscatter to the right); dashed: \
                          the Lambertian surface of the same albedo. Ψ = 90°, ρ = 1."
                    .into(),
            },
        ],
    })
}

const RGB_BLACK: plotters::style::RGBColor = plotters::style::RGBColor(0, 0, 0);

/// Figures 7 and 8.
pub fn albedo_and_oren_nayar(out: &Path, q: &Quality) -> Result<Section> {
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
            let v = Exact::new(hemisphere(r))
                .eval(&dir(60.0, 0.0), &dir(60.0, 180.0))
                .expect("eval");
            (r, v.total)
        })
        .collect();
    let fig7 = Figure {
        rows: 1,
        cols: 1,
        panel_size: (760, 500),
        panels: vec![Panel::Line(LineChart {
            title: "Fig. 7 — forward (diffuse) BRDF of hemispherical pits against albedo".into(),
            x_label: "albedo ρ".into(),
            y_label: "BRDF (sr⁻¹)".into(),
            x_range: (0.0, 1.0),
            y_range: (0.0, 0.33),
            series: vec![
                Series::new("pit: ρ²/(2π(2 − ρ))", d, Stroke::Solid, PALETTE[0]),
                Series::new(
                    "exact, θi = θo = 60°, forward",
                    exact_pts,
                    Stroke::Points,
                    PALETTE[3],
                ),
                Series::new("Lambert ρ/π", lambert, Stroke::Dashed, PALETTE[7]),
                Series::new("Lambert of albedo ρ/2", half, Stroke::Dashed, PALETTE[2]),
            ],
        })],
    };
    render(&fig7, &out.join("fig07"))?;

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
        Panel::Line(LineChart {
            title: title.into(),
            x_label: "view co-elevation β (°), forward < 0".into(),
            y_label: "BRDF (sr⁻¹)".into(),
            x_range: (-90.0, 90.0),
            y_range: (0.0, ymax),
            series,
        })
    };
    let fig8 = Figure {
        rows: 1,
        cols: 2,
        panel_size: (620, 460),
        panels: vec![
            mk("Oren–Nayar, ρ = 1, σ = 40°", s_on),
            mk("40 % hemispherical pits, ρ = 1", s_pits),
        ],
    };
    render(&fig8, &out.join("fig08"))?;
    Ok(Section {
        title: "Colour of interreflection and the comparison with Oren–Nayar (figs. 7 and 8)".into(),
        intro: "In the forward region only multiply scattered light is seen; its BRDF ρ²/(2π(2 − ρ)) is \
                strongly non-linear in the albedo, which boosts high albedos (a colour shift). The V-groove \
                model of Oren and Nayar and a partly pitted surface give similar BRDFs from dissimilar \
                geometries."
            .into(),
        items: vec![
            Item::Figure {
                stem: "fig07".into(),
                title: "Fig. 7: the forward BRDF against albedo".into(),
                caption: "Hemispherical pits, coverage 1. Line: the closed form ρ²/(2π(2 − ρ)); points: the \
                          exact evaluator at θi = θo = 60°, Δφ = 180° (where no singly scattered light is \
                          seen); dashed: Lambert ρ/π and the Lambertian surface of albedo ρ/2."
                    .into(),
            },
            Item::Figure {
                stem: "fig08".into(),
                title: "Fig. 8: Oren–Nayar beside a partly pitted surface".into(),
                caption: "Left: Oren–Nayar full model (with its interreflection term), ρ = 1, σ = 40°. \
                          Right: 40 % of the area covered by hemispherical pits, ρ = 1 (exact). Plane of \
                          incidence, sources 0°–75°."
                    .into(),
            },
        ],
    })
}

/// Figures 9 and 10.
pub fn off_plane(out: &Path, q: &Quality) -> Result<Section> {
    let model = Exact::new(hemisphere(1.0));
    let series: Vec<Series> = [0.0, 30.0, 60.0, 90.0]
        .iter()
        .enumerate()
        .map(|(k, &phi)| {
            Series::new(
                format!("azimuth {phi}°"),
                meridian(&model, 60.0, phi, q.angle_step, 89.5),
                Stroke::Solid,
                PALETTE[k],
            )
        })
        .collect();
    let ymax = (max_of(&series) * 1.05).min(1.6);
    let fig9 = Figure {
        rows: 1,
        cols: 1,
        panel_size: (860, 520),
        panels: vec![Panel::Line(LineChart {
            title: "Fig. 9 — meridional sections, source at 60°, hemispherical pits, ρ = 1".into(),
            x_label: "view co-elevation along the meridian (°), negative on the far side".into(),
            y_label: "BRDF (sr⁻¹)".into(),
            x_range: (-90.0, 90.0),
            y_range: (0.0, ymax),
            series,
        })],
    };
    render(&fig9, &out.join("fig09"))?;

    let n = q.map_cells;
    let maps: Vec<HemisphereMap> = [0.0, 30.0, 60.0]
        .iter()
        .map(|&ti| {
            let i = dir(ti, 0.0);
            let c = ti.to_radians().cos();
            let values: Vec<Vec<f64>> = (0..n)
                .into_par_iter()
                .map(|row| {
                    (0..n)
                        .map(|col| {
                            let x = -90.0 + (col as f64 + 0.5) * 180.0 / n as f64;
                            let y = 90.0 - (row as f64 + 0.5) * 180.0 / n as f64;
                            let r = x.hypot(y);
                            if r > 90.0 {
                                return f64::NAN;
                            }
                            let e = dir(r, y.atan2(x).to_degrees());
                            model.eval(&i, &e).map(|v| v.total * c).unwrap_or(f64::NAN)
                        })
                        .collect()
                })
                .collect();
            (ti, values)
        })
        .map(|(ti, values)| HemisphereMap {
            title: format!("θi = {ti}°"),
            values,
            max: 0.0,
            unit: "radiance".into(),
        })
        .collect();
    let vmax = maps
        .iter()
        .flat_map(|m| m.values.iter().flatten().copied())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let panels = maps
        .into_iter()
        .map(|m| Panel::Map(HemisphereMap { max: vmax, ..m }))
        .collect();
    render(
        &Figure {
            rows: 1,
            cols: 3,
            panel_size: (470, 420),
            panels,
        },
        &out.join("fig10"),
    )?;
    Ok(Section {
        title: "Off the plane of incidence (figs. 9 and 10)".into(),
        intro: "The exact method evaluates every pair of directions; these figures need no Monte Carlo.".into(),
        items: vec![
            Item::Figure {
                stem: "fig09".into(),
                title: "Fig. 9: meridional sections".into(),
                caption: "Hemispherical pits, ρ = 1, source at co-elevation 60°. Each curve is a meridional \
                          plane at the given azimuth from the plane of incidence (0°) to the orthogonal \
                          plane (90°); positive co-elevations lie on the side of that azimuth."
                    .into(),
            },
            Item::Figure {
                stem: "fig10".into(),
                title: "Fig. 10: radiance over the exit hemisphere".into(),
                caption: format!(
                    "Radiance f·cos θi (unit normal irradiance) for sources at 0°, 30°, 60°, hemispherical \
                     pits, ρ = 1, on an azimuthal-equidistant map of the exit hemisphere ({n}×{n} cells): \
                     plane of incidence horizontal, backscatter to the right; one colour scale for all three."
                ),
            },
        ],
    })
}

/// Figure 12.
pub fn apertures(out: &Path, q: &Quality) -> Result<Section> {
    let panels: Vec<Panel> = [0.0, 60.0]
        .iter()
        .map(|&ti| {
            let mut series: Vec<Series> = [15.0, 30.0, 45.0, 60.0, 75.0, 90.0]
                .iter()
                .enumerate()
                .map(|(k, &psi)| {
                    let model =
                        Exact::new(Surface::single(1.0, f64::to_radians(psi)).expect("surface"));
                    Series::new(
                        format!("Ψ = {psi}°"),
                        meridian(&model, ti, 0.0, q.angle_step, 89.5),
                        Stroke::Solid,
                        PALETTE[k],
                    )
                })
                .collect();
            let ymax = (max_of(&series) * 1.05).min(1.6);
            series.push(Series::new(
                "Lambert",
                vec![(-90.0, 1.0 / PI), (90.0, 1.0 / PI)],
                Stroke::Dashed,
                PALETTE[7],
            ));
            Panel::Line(LineChart {
                title: format!("θi = {ti}°"),
                x_label: "view co-elevation β (°), forward < 0".into(),
                y_label: "BRDF (sr⁻¹)".into(),
                x_range: (-90.0, 90.0),
                y_range: (0.0, ymax),
                series,
            })
        })
        .collect();
    render(
        &Figure {
            rows: 1,
            cols: 2,
            panel_size: (620, 460),
            panels,
        },
        &out.join("fig12"),
    )?;
    Ok(Section {
        title: "Shallow pits (fig. 12)".into(),
        intro: "The paper needed Monte Carlo for apertures below 90°; the exact method covers them all. \
                Shallow pits lie between the hemispherical pit and Lambert, but are not linear \
                combinations of the two."
            .into(),
        items: vec![Item::Figure {
            stem: "fig12".into(),
            title: "Fig. 12: the effect of the aperture".into(),
            caption: "Apertures 15°–90° in 15° steps, ρ = 1, coverage 1, plane of incidence; left normal \
                      incidence, right 60° incidence. Dashed: Lambert."
                .into(),
        }],
    })
}

/// The validation table: exact against the closed forms, Monte Carlo and path tracing.
pub fn validation(_out: &Path, q: &Quality) -> Result<Section> {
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
            let exact = Exact::new(surface.clone()).eval(&i, &e)?;
            let closed = if psi == 90.0 && (dphi == 0.0 || dphi == 180.0 || ti == 0.0 || to == 0.0) {
                let c = Closed::new(surface.clone())?.eval(&i, &e)?.total;
                format!("{c:.10}")
            } else {
                "—".into()
            };
            let mc = MonteCarlo::new(surface.clone(), q.samples, 1000 + k as u64)?.eval(&i, &e)?;
            let pt = PathTrace::new(surface, q.samples, 2000 + k as u64)?.eval(&i, &e)?;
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
    Ok(Section {
        title: "Validation: four evaluators".into(),
        intro: format!(
            "The exact method against the paper's closed forms (hemisphere, plane of incidence), the \
             paper's Monte Carlo method (§4.1: sampled orifice, exact shadow test, analytic diffuse term) \
             and a brute-force path tracer that follows every Lambertian bounce in the cavity. {} samples \
             per stochastic estimate; z = (estimate − exact) / standard error should look like standard \
             normal draws. The test suite checks the same on 20 random geometries (|z| < 4) and the exact \
             method against an independent quadrature on 240 geometries (≤ 1e-10 relative).",
            q.samples
        ),
        items: vec![Item::Html { title: "Exact, closed form, Monte Carlo and path tracing".into(), body: table }],
    })
}

/// Scattering orders and the effect switches.
pub fn orders_and_effects(out: &Path, q: &Quality) -> Result<Section> {
    let (psi, rho, ti) = (FRAC_PI_2, 0.9, 45.0);
    let pit = Pit::new(psi, rho)?;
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
    let fig = Figure {
        rows: 1,
        cols: 2,
        panel_size: (620, 460),
        panels: vec![
            Panel::Line(LineChart {
                title: "Scattering orders (paper eq. 13)".into(),
                x_label: "view co-elevation β (°), forward < 0".into(),
                y_label: "BRDF (sr⁻¹)".into(),
                x_range: (-90.0, 90.0),
                y_range: (0.0, ymax),
                series: orders,
            }),
            Panel::Line(LineChart {
                title: "Effects switched off".into(),
                x_label: "view co-elevation β (°), forward < 0".into(),
                y_label: "BRDF (sr⁻¹)".into(),
                x_range: (-90.0, 90.0),
                y_range: (0.0, ymax2),
                series: eff_series,
            }),
        ],
    };
    render(&fig, &out.join("orders"))?;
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
    Ok(Section {
        title: "Scattering orders and the relative contributions of the effects".into(),
        intro: format!(
            "Hemispherical pits, ρ = {rho}, source at {ti}°, plane of incidence. The k-fold scattered light \
             is sin²Ψ/(4π) ρ^k sin^(2(k−2))(Ψ/2) for k ≥ 2, the same for every pair of directions; \
             all orders together: {total_mult:.6} sr⁻¹. Switching off interreflection gives the Bennett / van \
             Diggelen single-scattering approximation; without cast shadows only attached shadow darkens the \
             cavity; without interposition every front-facing element is seen (both unphysical, they diverge \
             towards grazing)."
        ),
        items: vec![
            Item::Figure {
                stem: "orders".into(),
                title: "Orders of scattering and effect switches".into(),
                caption: format!("Ψ = 90°, ρ = {rho}, θi = {ti}°, plane of incidence; exact evaluator."),
            },
            Item::Html {
                title: "BRDF of k-fold scattering (sr⁻¹)".into(),
                body: format!("<table><thead><tr><th>k</th><th>f_k</th></tr></thead><tbody>{table}</tbody></table>"),
            },
        ],
    })
}

/// The directional albedo against aperture and albedo.
pub fn directional_albedo(out: &Path, q: &Quality) -> Result<Section> {
    let rhos = [0.2, 0.5, 0.8, 0.95, 1.0];
    let mut series = Vec::new();
    for (k, &rho) in rhos.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (1..=90)
            .map(|a| {
                let psi = a as f64;
                (
                    psi,
                    Pit::new(psi.to_radians(), rho)
                        .map(|p| p.directional_albedo())
                        .unwrap_or(f64::NAN),
                )
            })
            .collect();
        series.push(Series::new(
            format!("ρ = {rho}"),
            pts,
            Stroke::Solid,
            PALETTE[k],
        ));
    }
    // numerical integration of the exact BRDF at a few apertures (independent of the closed form)
    let check: Vec<(f64, f64, f64)> = [15.0, 45.0, 75.0, 90.0]
        .par_iter()
        .map(|&psi| {
            let model = Exact::new(Surface::single(0.8, f64::to_radians(psi)).expect("surface"));
            let tol = if q.quick { 1e-5 } else { 1e-8 };
            let v = directional_albedo_quadrature(&model, &dir(35.0, 0.0), tol).unwrap_or(f64::NAN);
            (
                psi,
                v,
                Pit::new(f64::to_radians(psi), 0.8)
                    .map(|p| p.directional_albedo())
                    .unwrap_or(f64::NAN),
            )
        })
        .collect();
    series.push(Series::new(
        "∫ f cos θo dω (exact BRDF, ρ = 0.8, θi = 35°)",
        check.iter().map(|c| (c.0, c.1)).collect(),
        Stroke::Points,
        RGB_BLACK,
    ));
    let fig = Figure {
        rows: 1,
        cols: 1,
        panel_size: (760, 480),
        panels: vec![Panel::Line(LineChart {
            title: "Directional albedo of a pit".into(),
            x_label: "aperture Ψ (°)".into(),
            y_label: "directional albedo".into(),
            x_range: (0.0, 90.0),
            y_range: (0.0, 1.05),
            series,
        })],
    };
    render(&fig, &out.join("albedo"))?;
    let rows: String = check
        .iter()
        .map(|(psi, v, c)| {
            format!(
                "<tr><td>{psi}</td><td>{v:.10}</td><td>{c:.10}</td><td>{:.1e}</td></tr>",
                (v - c).abs()
            )
        })
        .collect();
    Ok(Section {
        title: "Directional albedo".into(),
        intro: "The pit's directional albedo ρ cos²(Ψ/2)/(1 − ρ sin²(Ψ/2)) is the same for every direction of \
                incidence; a white pit returns all light. Points: the exact BRDF integrated over the exit \
                hemisphere by adaptive quadrature."
            .into(),
        items: vec![
            Item::Figure {
                stem: "albedo".into(),
                title: "Directional albedo against aperture and albedo".into(),
                caption: "Closed form (lines) and numerical integration of the exact BRDF (points).".into(),
            },
            Item::Html {
                title: "Energy check".into(),
                body: format!(
                    "<table><thead><tr><th>Ψ (°)</th><th>integrated</th><th>closed form</th><th>|difference|</th></tr></thead><tbody>{rows}</tbody></table>"
                ),
            },
        ],
    })
}

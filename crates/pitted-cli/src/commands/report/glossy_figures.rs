//! Glossy walls (MATH.md §8): the linear-combination test of Pont & Koenderink along the plane of
//! incidence, and glossy textons and textures beside matte ones.

use super::plot::{render, Figure, Legend, LineChart, Panel, Picture, Series, Stroke, PALETTE};
use super::{csv_numbers, Quality, Section};
use anyhow::{Context, Result};
use pitted::brdf::glossy::{GlossyPathTrace, GlossySurface};
use pitted::imaging::linear_to_srgb;
use pitted::imaging::{render_texton, TextonSettings};
use pitted::imaging::{
    texture_domain, Albedo, DiameterDistribution, GlossyWalls, Layout, LayoutKind, LayoutSpec,
    Projection, Scene, TextureRenderer, TextureSettings,
};
use pitted::{ApertureDistribution, Brdf, Direction, Exact, Surface};
use rayon::prelude::*;

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::new(theta_deg.to_radians(), phi_deg.to_radians()).expect("valid direction")
}

/// The wall of this section's figures: ρ, GGX roughness α and index η.
const RHO: f64 = 0.8;
const ALPHA: f64 = 0.2;
const IOR: f64 = 1.5;
/// Incidence of the linear-combination test, degrees.
const THETA_I: f64 = 30.0;
/// Specular weights compared.
const WEIGHTS: [f64; 3] = [0.25, 0.5, 0.75];

/// The glossy section: the linear-combination figure and the glossy pictures.
pub fn glossy(q: &Quality) -> Result<Section> {
    let mut sec = Section::new(
        "Glossy walls: the linear-combination test and highlights in the pits",
        "Pits whose walls are a blend of a Lambertian body and a GGX interface (MATH.md §8: \
         f_wall = (1 − s) ρ/π + s·F(η) GGX(α), Mitsuba's blendbsdf). Pont & Koenderink argue that \
         such a surface is not a linear combination of a matte and a specular pitted surface, \
         because the interreflections inside the pits mix body and interface. Single scattering \
         is linear in the wall, so the two agree there exactly; the interreflections are where \
         they may differ.",
    );
    linear_combination(q, &mut sec)?;
    pictures(q, &mut sec)?;
    Ok(sec)
}

/// Signed view angle along the plane of incidence (negative: forward, the source's opposite side).
fn view(theta: f64) -> Direction {
    if theta < 0.0 {
        dir(-theta, 180.0)
    } else {
        dir(theta, 0.0)
    }
}

fn linear_combination(q: &Quality, sec: &mut Section) -> Result<()> {
    let (step, samples) = if q.quick {
        (15.0, 3_000u64)
    } else {
        (5.0, 40_000u64)
    };
    let n = (170.0 / step) as i64;
    let thetas: Vec<f64> = (0..=n).map(|k| -85.0 + k as f64 * step).collect();
    let surface = Surface::single(RHO, std::f64::consts::FRAC_PI_2)?;
    let i = dir(THETA_I, 0.0);
    let specular_pit = GlossySurface::new(surface.clone(), 1.0, ALPHA, IOR)?;
    // per view: matte (single, multiple) exact; the s = 1 pit's single exact and multiple path
    // traced; per weight the glossy pit's single exact and multiple path traced
    type Row = (f64, (f64, f64), (f64, f64, f64), Vec<(f64, f64, f64)>);
    let rows: Vec<Row> = thetas
        .par_iter()
        .enumerate()
        .map(|(k, &t)| -> Result<Row> {
            let e = view(t);
            let matte = Exact::new(surface.clone()).checked_eval(&i, &e)?;
            let pt = |g: &GlossySurface, seed: u64| -> Result<(f64, f64)> {
                let est = GlossyPathTrace::new(g.clone(), samples, seed)?.estimate(&i, &e);
                Ok((est.multiple, est.total_stderr))
            };
            let (spec_m, spec_se) = pt(&specular_pit, 1000 + k as u64)?;
            let spec = (
                specular_pit.single_scattering(&i, &e, 1e-8),
                spec_m,
                spec_se,
            );
            let per = WEIGHTS
                .iter()
                .enumerate()
                .map(|(w, &s)| -> Result<(f64, f64, f64)> {
                    let g = GlossySurface::new(surface.clone(), s, ALPHA, IOR)?;
                    let (m, se) = pt(&g, 7 + 100 * w as u64 + 1000 * k as u64)?;
                    Ok((g.single_scattering(&i, &e, 1e-8), m, se))
                })
                .collect::<Result<Vec<_>>>()?;
            Ok((t, (matte.single, matte.multiple), spec, per))
        })
        .collect::<Result<_>>()?;
    let mut panels_single = Vec::new();
    let mut panels_multiple = Vec::new();
    let mut data = Vec::new();
    let top_single = rows
        .iter()
        .flat_map(|r| r.3.iter().map(|p| p.0))
        .fold(0.0, f64::max)
        * 1.1;
    let top_multiple = rows
        .iter()
        .flat_map(|r| r.3.iter().map(|p| p.1 + 2.0 * p.2))
        .chain(rows.iter().map(|r| r.1 .1))
        .fold(0.0, f64::max)
        * 1.15;
    for (w, &s) in WEIGHTS.iter().enumerate() {
        let mut gs = Vec::new();
        let mut cs = Vec::new();
        let mut gm = Vec::new();
        let mut cm = Vec::new();
        let mut band_hi = Vec::new();
        let mut band_lo = Vec::new();
        for (t, matte, spec, per) in &rows {
            let (single, multiple, se) = per[w];
            let comb_single = (1.0 - s) * matte.0 + s * spec.0;
            let comb_multiple = (1.0 - s) * matte.1 + s * spec.1;
            let comb_se = s * spec.2;
            let z = (multiple - comb_multiple) / se.hypot(comb_se);
            gs.push((*t, single));
            cs.push((*t, comb_single));
            gm.push((*t, multiple));
            cm.push((*t, comb_multiple));
            band_hi.push((*t, multiple + 2.0 * se));
            band_lo.push((*t, multiple - 2.0 * se));
            data.push(vec![
                s,
                *t,
                single,
                comb_single,
                multiple,
                se,
                comb_multiple,
                comb_se,
                z,
            ]);
        }
        panels_single.push(Panel::Line(
            LineChart::new(
                format!("single scattering, s = {s}"),
                "view θo along the plane of incidence (°; < 0 forward)",
                "BRDF (sr⁻¹)",
                (-90.0, 90.0),
                (0.0, top_single),
                vec![
                    Series::new("glossy pit", gs, Stroke::Solid, PALETTE[0]),
                    Series::new("(1 − s) matte + s specular", cs, Stroke::Dashed, PALETTE[1]),
                ],
            )
            .legend(Legend::UpperLeft)
            .ticks(7, 4),
        ));
        panels_multiple.push(Panel::Line(
            LineChart::new(
                format!("interreflection, s = {s}"),
                "view θo along the plane of incidence (°; < 0 forward)",
                "BRDF (sr⁻¹)",
                (-90.0, 90.0),
                (0.0, top_multiple),
                vec![
                    Series::new("glossy pit", gm, Stroke::Solid, PALETTE[0]),
                    Series::new("± 2 s.e.", band_hi, Stroke::Dotted, PALETTE[7]).width(1.0),
                    Series::new("", band_lo, Stroke::Dotted, PALETTE[7]).width(1.0),
                    Series::new("(1 − s) matte + s specular", cm, Stroke::Dashed, PALETTE[1]),
                ],
            )
            .legend(Legend::UpperLeft)
            .ticks(7, 4),
        ));
    }
    let mut panels = panels_single;
    panels.extend(panels_multiple);
    sec.figure(
        render(
            &Figure {
                rows: 2,
                cols: WEIGHTS.len(),
                panel_size: (330, 250),
                panels,
            },
            "glossy_linear",
        )?,
        "The linear-combination test (MATH.md §8)",
        format!(
            "Hemispherical pits (Ψ = 90°, coverage 1), ρ = {RHO}, α = {ALPHA}, η = {IOR}, θi = \
             {THETA_I}°, views along the plane of incidence. Solid: the glossy pit of weight s; \
             dashed: (1 − s)·matte pit + s·(pit with s = 1). Top: single scattering, exact \
             cubature over Ω for both (they coincide: single scattering is linear in the wall). \
             Bottom: the interreflections, matte part exact, glossy parts path traced ({samples} \
             paths per point, dotted ± 2 standard errors); the CSV has z = difference / combined \
             s.e. per point. Where the curves part, interreflection mixes body and interface."
        ),
        vec![csv_numbers(
            "glossy_linear.csv",
            &[
                "specular",
                "theta_o_signed",
                "single_glossy",
                "single_combination",
                "multiple_glossy",
                "multiple_glossy_stderr",
                "multiple_combination",
                "multiple_combination_stderr",
                "z",
            ],
            &data,
        )?],
    );
    Ok(())
}

/// A grey radiance image tone mapped with `white` as white (sRGB).
fn picture(title: String, width: usize, height: usize, values: &[f32], white: f64) -> Panel {
    Panel::Picture(Picture {
        title,
        width,
        height,
        rgb: values
            .iter()
            .map(|&v| {
                let g = linear_to_srgb((v as f64 / white).clamp(0.0, 1.0));
                [g, g, g]
            })
            .collect(),
    })
}

/// The glossy walls of the pictures.
const PICTURE_S: f64 = 0.5;
const PICTURE_ALPHA: f64 = 0.15;
/// Interreflection paths per sample of the pictures.
const PICTURE_PATHS: u32 = 4;

fn pictures(q: &Quality, sec: &mut Section) -> Result<()> {
    let walls = GlossyWalls::new(PICTURE_S, PICTURE_ALPHA, IOR)?.with_paths(PICTURE_PATHS)?;
    let settings = TextonSettings {
        width: q.texton_px,
        height: q.texton_px,
        samples_per_pixel: q.texton_spp,
        ..TextonSettings::default()
    };
    // (θi, θo, φo) with φi = 0
    const VIEWS: [(f64, f64, f64); 4] = [
        (0.0, 0.0, 0.0),
        (30.0, 30.0, 0.0),
        (30.0, 20.0, 180.0),
        (60.0, 45.0, 180.0),
    ];
    let cells: Vec<(usize, bool)> = (0..2)
        .flat_map(|row| (0..VIEWS.len()).map(move |c| (c, row == 1)))
        .collect();
    let textons = cells
        .par_iter()
        .map(|&(c, glossy)| -> Result<Panel> {
            let (ti, to, po) = VIEWS[c];
            let mut scene = Scene::new(dir(ti, 0.0), dir(to, po), Albedo::Grey(RHO));
            if glossy {
                scene = scene.with_walls(walls);
            }
            let t = render_texton(std::f64::consts::FRAC_PI_2, &scene, &settings)?;
            let kind = if glossy { "glossy" } else { "matte" };
            Ok(picture(
                format!("{kind} ({ti:.0}°, {to:.0}°, {po:.0}°)"),
                t.width(),
                t.height(),
                t.radiance(),
                t.max_channel_value().max(1e-12),
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    sec.figure(
        render(
            &Figure {
                rows: 2,
                cols: VIEWS.len(),
                panel_size: (220, 230),
                panels: textons,
            },
            "glossy_textons",
        )?,
        "Textons of matte and glossy hemispherical pits",
        format!(
            "Top: matte walls (ρ = {RHO}); bottom: the same body with a glossy interface, s = \
             {PICTURE_S}, α = {PICTURE_ALPHA}, η = {IOR}. Panels (θi, θo, φo), φi = 0; {0}×{0} \
             pixels, {1} samples per pixel; each picture's maximum is white. The highlight sits \
             where the wall's normal bisects the source and view directions; the rest of the \
             cavity shows the body and the glossy reflection of the lit wall. The interreflection is \
             the body's exact uniform field plus the lobes' share, path traced per sample \
             ({PICTURE_PATHS} paths, fixed seeds); the isolated bright specks are caustics, the \
             source reflected by one wall's lobe onto the body of another.",
            q.texton_px, q.texton_spp
        ),
        vec![],
    );

    // textures: one layout, matte and glossy, one exposure
    let side = q.texture_px;
    let (i, e) = (dir(45.0, 0.0), dir(30.0, 180.0));
    let (dw, dh) = texture_domain(side, side, Projection::View, &e)?;
    let layout = Layout::generate(&LayoutSpec {
        kind: LayoutKind::RandomSequentialAdsorption,
        width: dw,
        height: dh,
        coverage: 0.5,
        diameters: DiameterDistribution::Fixed(side as f64 / 8.0),
        apertures: ApertureDistribution::Single(75f64.to_radians()),
        seed: 3,
    })?;
    let settings = TextureSettings {
        width: side,
        height: side,
        samples_per_pixel: 4,
        projection: Projection::View,
        jitter_seed: Some(1),
    };
    let bands = [false, true]
        .par_iter()
        .map(|&glossy| -> Result<_> {
            let mut scene = Scene::new(i, e, Albedo::Grey(RHO));
            if glossy {
                scene = scene.with_walls(walls);
            }
            let r = TextureRenderer::new(&layout, &scene, &settings)?;
            let band = r.render()?;
            let mean = band.stats.mean_radiance(1)[0];
            let se = r
                .interreflection_stderr(&band.stats)
                .context("the glossy texture traced too few paths for its lobe")?;
            Ok((band, mean, r.model_radiance()[0], se))
        })
        .collect::<Result<Vec<_>>>()?;
    let white = bands
        .iter()
        .map(|b| b.0.stats.max_channel)
        .fold(1e-12, f64::max);
    let panels = bands
        .iter()
        .zip(["matte", "glossy"])
        .map(|((band, _, _, _), kind)| {
            picture(format!("{kind} walls"), side, side, &band.radiance, white)
        })
        .collect();
    let (gm, gmodel, gse) = (bands[1].1, bands[1].2, bands[1].3);
    sec.figure(
        render(
            &Figure {
                rows: 1,
                cols: 2,
                panel_size: (300, 320),
                panels,
            },
            "glossy_texture",
        )?,
        "A glossy texture beside a matte one",
        format!(
            "{side}×{side} pixels, 4 samples per pixel, random sequential adsorption to coverage \
             0.5, Ψ = 75°, ρ = {RHO}; right: s = {PICTURE_S}, α = {PICTURE_ALPHA}, η = {IOR} on the \
             walls and on the plane between the pits. Source θi = 45°, view θo = 30° forward; one \
             exposure for both. Mean radiance of the glossy texture {gm:.5} ± {gse:.1e} (path \
             tracing) against the core's glossy BRDF model {gmodel:.5} (exact single scattering, \
             its own interreflection method); matte: {:.5} against the exact {:.5}.",
            bands[0].1, bands[0].2
        ),
        vec![],
    );
    Ok(())
}

//! The paper's schematic figures (figs. 2, 3, 6, 11) drawn from the model's geometry: every
//! boundary is computed (lit/shadowed and visible/interposed parts of a cavity, the caps of the
//! normal-space picture, the saw-tooth surface), none is sketched.

use super::brdf_figures::meridian;
use super::plot::{
    render, Diagram, Figure, Label, Legend, LineChart, Panel, Series, Stroke, PALETTE,
};
use super::{csv_numbers, Quality, Section};
use anyhow::Result;
use pitted::Vec3;
use pitted::{Exact, Pit, Surface};
use plotters::style::RGBColor;
use std::f64::consts::{FRAC_PI_2, PI};

const BLACK: RGBColor = RGBColor(0, 0, 0);
const MATERIAL: RGBColor = RGBColor(190, 190, 190);
const LIT: RGBColor = RGBColor(240, 170, 20);
const SHADOW: RGBColor = RGBColor(40, 70, 160);
const HIDDEN: RGBColor = RGBColor(200, 40, 40);

/// A unit vector in the x–z plane at angle `deg` from the normal, towards +x.
fn in_plane(deg: f64) -> Vec3 {
    let t = deg.to_radians();
    Vec3::new(t.sin(), 0.0, t.cos())
}

/// An arrow from `from` to `to` (line and two barbs).
fn arrow(from: (f64, f64), to: (f64, f64), color: RGBColor, stroke: Stroke) -> Vec<Series> {
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let l = dx.hypot(dy).max(1e-12);
    let (ux, uy) = (dx / l, dy / l);
    let h = 0.09;
    let barb = |s: f64| {
        (
            to.0 - h * (ux * 0.94 - s * uy * 0.34),
            to.1 - h * (uy * 0.94 + s * ux * 0.34),
        )
    };
    vec![
        Series::new("", vec![from, to], stroke, color).width(1.5),
        Series::new("", vec![barb(1.0), to, barb(-1.0)], Stroke::Solid, color).width(1.5),
    ]
}

/// The cross-section of a pit in the plane of incidence (paper figs. 2, 3 and 11): the cavity arc
/// split into lit/shadowed and visible/interposed parts by the model's tests (MATH.md §2), and the
/// rays through the orifice's rim that bound the cast shadow and the interposed part.
/// `alpha` is the source co-elevation (source towards +x), `beta` the signed view co-elevation
/// (positive on the source's side).
fn cross_section(psi_deg: f64, alpha: f64, beta: f64) -> Result<(Diagram, Vec<Vec<f64>>)> {
    let psi = psi_deg.to_radians();
    let pit = Pit::new(1.0, psi)?;
    let (r, c) = (psi.sin(), psi.cos());
    let i = in_plane(alpha);
    let e = in_plane(beta);
    // cavity points p = (sin t, −(cos t − cos Ψ)) for t ∈ [−Ψ, Ψ] (centre (0, cos Ψ), radius 1);
    // normal into the air m = centre − p
    let n = 721;
    let point = |t: f64| (t.sin(), c - t.cos());
    let mut classes = Vec::with_capacity(n);
    let mut rows = Vec::new();
    for k in 0..n {
        let t = -psi + 2.0 * psi * k as f64 / (n - 1) as f64;
        let p = point(t);
        let m = Vec3::new(-p.0, 0.0, c - p.1);
        let lit = pit.is_lit(m, i) && m.dot(i) > 0.0;
        let seen = pit.is_visible(m, e) && m.dot(e) > 0.0;
        classes.push((p, lit, seen));
        rows.push(vec![
            psi_deg,
            alpha,
            beta,
            p.0,
            p.1,
            lit as u8 as f64,
            seen as u8 as f64,
        ]);
    }
    let mut series = Vec::new();
    // runs of equal class, drawn thick: colour = lit/shadowed, dashed = interposed (not seen)
    let mut start = 0;
    for k in 1..=n {
        if k == n || classes[k].1 != classes[start].1 || classes[k].2 != classes[start].2 {
            let pts: Vec<(f64, f64)> = classes[start..k.min(n)]
                .iter()
                .map(|c| c.0)
                .chain(classes.get(k).map(|c| c.0))
                .collect();
            let (lit, seen) = (classes[start].1, classes[start].2);
            series.push(
                Series::new(
                    "",
                    pts,
                    if seen { Stroke::Solid } else { Stroke::Dotted },
                    if lit { LIT } else { SHADOW },
                )
                .width(5.0),
            );
            start = k;
        }
    }
    // the material below the plane and the cavity
    let w = 1.45;
    let mut body: Vec<(f64, f64)> = vec![(-w, -1.15), (-w, 0.0), (-r, 0.0)];
    body.extend((0..=200).map(|k| point(-psi + 2.0 * psi * k as f64 / 200.0)));
    body.extend([(r, 0.0), (w, 0.0), (w, -1.15)]);
    let mut fills = vec![(body, MATERIAL, 0.6)];
    // the shadow boundary: the ray towards the source through the rim on the source's side
    // (+x) enters the cavity at the rim and meets the far wall where the cast shadow begins
    let wall = |origin: (f64, f64), d: (f64, f64)| -> (f64, f64) {
        // first intersection with the sphere (centre (0, cos Ψ), radius 1) going along d
        let (ox, oy) = (origin.0, origin.1 - c);
        let b = ox * d.0 + oy * d.1;
        let cc = ox * ox + oy * oy - 1.0;
        let disc = (b * b - cc).max(0.0).sqrt();
        let t = -b + disc;
        (origin.0 + t * d.0, origin.1 + t * d.1)
    };
    let hit_i = wall((r, 0.0), (-i.x, -i.z));
    // the view ray that grazes the rim on the viewer's side bounds the interposed part
    let view_rim = r * beta.signum();
    let hit_e = wall((view_rim, 0.0), (-e.x, -e.z));
    let len = 1.05;
    // a ray's length above the plane, kept inside the drawing
    let above = |x0: f64, d: Vec3| {
        let room = if d.x.abs() > 1e-9 {
            ((w - 0.08) * d.x.signum() - x0) / d.x
        } else {
            len
        };
        len.min(room).min(1.1 / d.z)
    };
    for k in 0..4 {
        let x0 = r - 2.0 * r * k as f64 / 3.0;
        let end = wall((x0, 0.0), (-i.x, -i.z));
        let l = above(x0, i);
        series.extend(arrow(
            (x0 + l * i.x, l * i.z),
            end,
            LIT,
            if k == 0 {
                Stroke::Solid
            } else {
                Stroke::Dashed
            },
        ));
    }
    let le = above(view_rim, e);
    series.extend(arrow(
        hit_e,
        (view_rim + le * e.x, le * e.z),
        BLACK,
        Stroke::Solid,
    ));
    series.push(Series::new("", vec![(r, 0.0), hit_i], Stroke::Solid, LIT).width(1.5));
    // the orifice
    series.push(Series::new("", vec![(-r, 0.0), (r, 0.0)], Stroke::Dotted, BLACK).width(1.0));
    // legend entries
    series.push(Series::new("lit, visible", vec![], Stroke::Solid, LIT).width(5.0));
    series.push(Series::new("shadowed, visible", vec![], Stroke::Solid, SHADOW).width(5.0));
    series.push(Series::new("interposed (not seen)", vec![], Stroke::Dotted, BLACK).width(3.0));
    fills.push((vec![(-r, 0.0), (r, 0.0), (r, 0.0)], BLACK, 0.0));
    // the source's label above the tail of the third ray
    let src_x = r - 4.0 * r / 3.0;
    let labels = vec![
        Label {
            at: (
                (src_x + above(src_x, i) * i.x).clamp(-w + 0.4, w - 0.4),
                above(src_x, i) * i.z + 0.08,
            ),
            text: format!("source, θi = {alpha}°"),
            color: BLACK,
            size: 12.0,
        },
        Label {
            at: (
                (view_rim + le * e.x).clamp(-w + 0.4, w - 0.4),
                le * e.z + 0.08,
            ),
            text: format!("viewer, β = {}°", super::plot::tick(beta)),
            color: BLACK,
            size: 12.0,
        },
        Label {
            at: (0.0, -1.08),
            text: format!("Ψ = {psi_deg}°"),
            color: BLACK,
            size: 12.0,
        },
    ];
    Ok((
        Diagram {
            title: format!(
                "Pit cross-section, Ψ = {psi_deg}°, source {alpha}°, view {} {}°",
                if beta < 0.0 { "forward" } else { "backward" },
                beta.abs()
            ),
            x_range: (-w, w),
            y_range: (-1.2, 1.3),
            fills,
            series,
            labels,
            legend: Legend::LowerLeft,
        },
        rows,
    ))
}

/// Azimuthal-equidistant coordinates (degrees) of a unit vector: radius = angle from the normal.
fn project(m: Vec3) -> (f64, f64) {
    let t = m.z.clamp(-1.0, 1.0).acos().to_degrees();
    let phi = m.y.atan2(m.x);
    (t * phi.cos(), t * phi.sin())
}

/// The inverse of [`project`].
fn unproject(p: (f64, f64)) -> Vec3 {
    let t = p.0.hypot(p.1).to_radians();
    let phi = p.1.atan2(p.0);
    Vec3::new(t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos())
}

/// The small circle of angular radius `radius` about the unit vector `pole`.
fn circle(pole: Vec3, radius: f64) -> Vec<(f64, f64)> {
    let a = if pole.x.abs() < 0.9 {
        Vec3::new(1.0, 0.0, 0.0)
    } else {
        Vec3::new(0.0, 1.0, 0.0)
    };
    let b = pole.cross(a).normalized();
    let cvec = pole.cross(b);
    (0..=720)
        .map(|k| {
            let t = k as f64 / 720.0 * 2.0 * PI;
            let m = pole * radius.cos() + (b * t.cos() + cvec * t.sin()) * radius.sin();
            project(m)
        })
        .collect()
}

/// The outline (projected) of a spherically convex region given by a membership test: for rays
/// from an interior point, the exit found by stepping and bisection.
fn outline(inside: impl Fn(Vec3) -> bool, seed_grid: f64) -> Option<Vec<(f64, f64)>> {
    let mut sx = 0.0;
    let mut sy = 0.0;
    let mut n = 0.0;
    let steps = (180.0 / seed_grid) as i32;
    for a in -steps..=steps {
        for b in -steps..=steps {
            let p = (a as f64 * seed_grid, b as f64 * seed_grid);
            if p.0.hypot(p.1) <= 179.0 && inside(unproject(p)) {
                sx += p.0;
                sy += p.1;
                n += 1.0;
            }
        }
    }
    if n == 0.0 {
        return None;
    }
    let c = (sx / n, sy / n);
    if !inside(unproject(c)) {
        return None;
    }
    Some(
        (0..=360)
            .map(|k| {
                let t = (k as f64).to_radians();
                let d = (t.cos(), t.sin());
                let at = |s: f64| unproject((c.0 + s * d.0, c.1 + s * d.1));
                let mut s = 0.0;
                while s < 180.0 && inside(at(s + 0.5)) {
                    s += 0.5;
                }
                let (mut lo, mut hi) = (s, s + 0.5);
                for _ in 0..30 {
                    let mid = 0.5 * (lo + hi);
                    if inside(at(mid)) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                (c.0 + lo * d.0, c.1 + lo * d.1)
            })
            .collect(),
    )
}

/// The normal-space picture (MATH.md §2): the cap of normals K, the shadow cap S_i about −u_i,
/// the masking cap S_e about −u_e, and Ω = K − S_i − S_e (lit and visible normals), in an
/// azimuthal-equidistant map of the sphere of normals centred on n.
fn normal_space(psi_deg: f64, ti: f64, to: f64, dphi: f64) -> Diagram {
    let psi = psi_deg.to_radians();
    let dirv = |t: f64, p: f64| {
        let (t, p) = (t.to_radians(), p.to_radians());
        Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
    };
    let i = dirv(ti, 0.0);
    let e = dirv(to, dphi);
    let n = Vec3::new(0.0, 0.0, 1.0);
    let u = |v: Vec3| v * (2.0 * v.z) - n;
    let (ui, ue) = (u(i), u(e));
    let cos_psi = psi.cos();
    let in_k = move |m: Vec3| m.z >= cos_psi;
    let shadowed = move |m: Vec3| m.dot(ui) < -cos_psi;
    let masked = move |m: Vec3| m.dot(ue) < -cos_psi;
    let mut fills = Vec::new();
    fills.push((circle(n, psi), LIT, 0.75));
    if let Some(o) = outline(|m| in_k(m) && shadowed(m), 2.0) {
        fills.push((o, SHADOW, 0.8));
    }
    if let Some(o) = outline(|m| in_k(m) && masked(m), 2.0) {
        fills.push((o, HIDDEN, 0.55));
    }
    let mut series = vec![
        Series::new(
            "∂K: cap of normals (radius Ψ about n)",
            circle(n, psi),
            Stroke::Solid,
            BLACK,
        ),
        Series::new(
            "shadow cap S_i: radius Ψ about −u_i",
            circle(ui * -1.0, psi),
            Stroke::Dashed,
            SHADOW,
        ),
        Series::new(
            "masking cap S_e: radius Ψ about −u_e",
            circle(ue * -1.0, psi),
            Stroke::Dashed,
            HIDDEN,
        ),
        Series::new("", circle(n, FRAC_PI_2), Stroke::Dotted, PALETTE[7]).width(1.0),
    ];
    // where to write "Ω": the centroid of the lit, visible normals
    let (mut ox, mut oy, mut on) = (0.0, 0.0, 0.0);
    for a in -45..=45 {
        for b in -45..=45 {
            let p = (a as f64 * 2.0, b as f64 * 2.0);
            let m = unproject(p);
            if p.0.hypot(p.1) <= 90.0 && in_k(m) && !shadowed(m) && !masked(m) {
                ox += p.0;
                oy += p.1;
                on += 1.0;
            }
        }
    }
    let omega_at = if on > 0.0 {
        (ox / on, oy / on + 8.0)
    } else {
        (0.0, 0.0)
    };
    series.push(Series::new(
        "i (source)",
        vec![project(i)],
        Stroke::Points,
        LIT,
    ));
    series.push(Series::new(
        "e (viewer)",
        vec![project(e)],
        Stroke::Squares,
        BLACK,
    ));
    Diagram {
        title: format!("Normal space: Ψ = {psi_deg}°, θi = {ti}°, θo = {to}°, Δφ = {dphi}°"),
        x_range: (-185.0, 185.0),
        y_range: (-285.0, 185.0),
        fills,
        series,
        labels: vec![
            Label {
                at: omega_at,
                text: "Ω".into(),
                color: BLACK,
                size: 16.0,
            },
            Label {
                at: (0.0, -97.0),
                text: "θ = 90°".into(),
                color: PALETTE[7],
                size: 11.0,
            },
        ],
        legend: Legend::LowerLeft,
    }
}

/// The saw-tooth surface of fig. 6, tuned to backscatter at `theta` degrees: facets facing the
/// beam (normal = i) and facets along it, with the beam and the view along i.
fn saw_tooth(theta: f64) -> Diagram {
    let t = theta.to_radians();
    // facet A: normal i = (sin t, cos t), direction (cos t, −sin t); facet B along the beam
    let (la, lb) = (0.5, 0.5 * t.tan());
    let mut profile = vec![(0.0, 0.0)];
    let mut p = (0.0, 0.0);
    let mut lit = Vec::new();
    for _ in 0..4 {
        let a = (p.0 + la * t.cos(), p.1 - la * t.sin());
        lit.push(vec![p, a]);
        let b = (a.0 + lb * t.sin(), a.1 + lb * t.cos());
        profile.push(a);
        profile.push(b);
        p = b;
    }
    let span = p.0;
    let mut body = profile.clone();
    body.extend([(span, -0.75), (0.0, -0.75)]);
    let mut series: Vec<Series> = vec![Series::new("", profile, Stroke::Solid, BLACK).width(1.5)];
    for (k, seg) in lit.into_iter().enumerate() {
        series.push(
            Series::new(
                if k == 0 {
                    "facets facing the beam: normal irradiance"
                } else {
                    ""
                },
                seg,
                Stroke::Solid,
                LIT,
            )
            .width(5.0),
        );
    }
    for k in 0..4 {
        let x = 0.2 + k as f64 * span / 4.0;
        let to = (x + 0.5 * t.cos() * 0.5 - 0.2, -0.5 * t.sin() * 0.5);
        let from = (to.0 + 0.8 * t.sin(), to.1 + 0.8 * t.cos());
        series.extend(arrow(from, to, LIT, Stroke::Solid));
    }
    let mean = -0.5 * la * t.sin();
    series.push(
        Series::new(
            "",
            vec![(0.0, mean), (span, mean)],
            Stroke::Dotted,
            PALETTE[7],
        )
        .width(1.0),
    );
    series.push(Series::new(
        "mean plane",
        vec![],
        Stroke::Dotted,
        PALETTE[7],
    ));
    Diagram {
        title: format!("Saw-tooth surface tuned to backscatter at {theta}° (fig. 6)"),
        x_range: (-0.1, span + 0.5),
        y_range: (-0.8, 1.0),
        fills: vec![(body, MATERIAL, 0.6)],
        series,
        labels: vec![Label {
            at: (span * 0.5, -0.68),
            text: format!("source and viewer at {theta}°: f = ρ/(π cos θ)"),
            color: BLACK,
            size: 12.0,
        }],
        legend: Legend::UpperRight,
    }
}

/// The schematic figures.
pub fn schematics(q: &Quality) -> Result<Section> {
    let mut sec = Section::new(
        "The geometry of the model (schematic figs. 2, 3, 6 and 11, computed)",
        "The paper's schematic figures, drawn from the model's own tests and boundaries rather than \
         sketched: a cavity's cross-section with its lit, shadowed, visible and interposed parts \
         (figs. 2, 3, 11), the same in normal space (MATH.md §2: the cap of normals K, the shadow and \
         masking caps and the region Ω of lit, visible normals over which the single-scattering \
         integral runs), and the saw-tooth surface of the attitude effect (fig. 6). The paper's fig. 1 \
         (the surface at its three scales) is a drawing without computed content and is not \
         reproduced.",
    );
    let (a, rows_a) = cross_section(90.0, 50.0, -35.0)?;
    let (b, rows_b) = cross_section(50.0, 60.0, 30.0)?;
    let mut rows = rows_a;
    rows.extend(rows_b);
    sec.figure(
        render(
            &Figure {
                rows: 1,
                cols: 2,
                panel_size: (560, 470),
                panels: vec![Panel::Diagram(a), Panel::Diagram(b)],
            },
            "schematic_section",
        )?,
        "Figs. 2, 3 and 11: a pit in the plane of incidence",
        "Cross-section through the pit's axis in the plane of incidence (unit sphere radius; grey: \
         the material). The cavity wall is coloured by the model's tests (MATH.md §2): orange lit, \
         blue in cast shadow; dotted where it is interposed, hidden from the viewer by the rim. \
         Orange arrows: the beam, the solid one through the rim bounds the cast shadow; black: the \
         view through the opposite rim. Left: hemispherical pit, source 50°, view 35° forward (the \
         viewer sees lit and shadowed wall); right: shallow pit Ψ = 50° (fig. 11), source 60°, view \
         30° backward. CSV: wall points x, z with lit/visible flags.",
        vec![csv_numbers(
            "schematic_section.csv",
            &["psi", "theta_i", "beta", "x", "z", "lit", "visible"],
            &rows,
        )?],
    );
    let maps = [
        normal_space(70.0, 45.0, 40.0, 150.0),
        normal_space(90.0, 60.0, 30.0, 0.0),
    ];
    // the three boundary circles of each panel, projected (degrees)
    let mut circle_rows = Vec::new();
    for (k, d) in maps.iter().enumerate() {
        for (c, s) in d.series.iter().take(3).enumerate() {
            circle_rows.extend(s.points.iter().map(|p| vec![k as f64, c as f64, p.0, p.1]));
        }
    }
    sec.figure(
        render(
            &Figure {
                rows: 1,
                cols: 2,
                panel_size: (520, 540),
                panels: maps.into_iter().map(Panel::Diagram).collect(),
            },
            "schematic_normals",
        )?,
        "The cap of normals, the shadow and masking caps, and Ω",
        "Azimuthal-equidistant map of the sphere of wall normals m (radius = angle from the mega-scale \
         normal n, degrees; the source's azimuth to the right). Orange disc: the cap of normals K \
         (m·n ≥ cos Ψ, one normal per cavity point); blue: the normals in cast shadow, the cap of \
         radius Ψ about −u_i (u_i = 2(n·i)i − n); red: those interposed, the cap about −u_e; what \
         stays orange is Ω, the lit and visible normals (MATH.md §2). Left: Ψ = 70°, θi = 45°, \
         θo = 40°, Δφ = 150°; right: hemispherical pit, backscatter-side view θi = 60°, θo = 30°. \
         CSV: the boundary circles (curve 0 = ∂K, 1 = shadow cap, 2 = masking cap) in map degrees.",
        vec![csv_numbers(
            "schematic_normals.csv",
            &["panel", "curve", "x_deg", "y_deg"],
            &circle_rows,
        )?],
    );
    // the attitude bound against the pitted surface's backscatter
    let white = Exact::new(Surface::single(1.0, FRAC_PI_2)?);
    let step = if q.quick { 3.0 } else { 1.0 };
    let back: Vec<(f64, f64)> = (0..=(87.0 / step) as usize)
        .map(|k| {
            let t = k as f64 * step;
            let f = meridian(&white, t, 0.0, 90.0, t.max(1e-9))
                .last()
                .map(|p| p.1)
                .unwrap_or(f64::NAN);
            (t, f)
        })
        .collect();
    let bound: Vec<(f64, f64)> = back
        .iter()
        .map(|&(t, _)| (t, 1.0 / (PI * t.to_radians().cos())))
        .collect();
    let rows: Vec<Vec<f64>> = back
        .iter()
        .zip(&bound)
        .map(|(a, b)| vec![a.0, a.1, b.1])
        .collect();
    let chart = LineChart::new(
        "Backscatter f(θ, θ) against the attitude bound",
        "source and view co-elevation θ (°), backscatter",
        "BRDF (sr⁻¹)",
        (0.0, 90.0),
        (0.0, 4.0),
        vec![
            Series::new("attitude bound ρ/(π cos θ)", bound, Stroke::Dashed, BLACK),
            Series::new("hemispherical pits, ρ = 1", back, Stroke::Solid, PALETTE[0]),
            Series::new(
                "Lambert ρ/π",
                vec![(0.0, 1.0 / PI), (90.0, 1.0 / PI)],
                Stroke::Dashed,
                PALETTE[7],
            ),
        ],
    )
    .ticks(10, 8);
    sec.figure(
        render(
            &Figure {
                rows: 1,
                cols: 2,
                panel_size: (560, 420),
                panels: vec![Panel::Diagram(saw_tooth(60.0)), Panel::Line(chart)],
            },
            "schematic_sawtooth",
        )?,
        "Fig. 6: the saw-tooth surface and the attitude bound",
        "Left: a one-dimensional saw-tooth surface tuned to 60°: facets facing the beam receive \
         normal irradiance, facets along the beam none, and seen from the source's direction only \
         the former are visible, so the surface looks like a normally lit Lambertian surface: \
         f = ρ/(π cos θ), the attitude bound. Right: the backscatter BRDF (sr⁻¹) of white \
         hemispherical pits at θo = θi against that bound; above it near normal incidence \
         (interreflection), just below it at grazing angles.",
        vec![csv_numbers(
            "schematic_sawtooth.csv",
            &["theta", "pitted_backscatter", "attitude_bound"],
            &rows,
        )?],
    );
    Ok(sec)
}

//! Figures as data (line charts, polar plots, hemisphere maps, images), drawn with plotters to both
//! SVG and PNG from the same description.

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stroke {
    Solid,
    Dashed,
    Points,
}

/// One curve or point set.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub stroke: Stroke,
    pub color: RGBColor,
}

impl Series {
    pub fn new(
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        stroke: Stroke,
        color: RGBColor,
    ) -> Self {
        Series {
            name: name.into(),
            points,
            stroke,
            color,
        }
    }
}

/// A cartesian chart.
#[derive(Clone, Debug)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub series: Vec<Series>,
}

/// A polar plot of radiance against the signed view co-elevation in one plane (0° up).
#[derive(Clone, Debug)]
pub struct PolarChart {
    pub title: String,
    pub radius: f64,
    /// (signed angle in degrees, radius) curves
    pub series: Vec<Series>,
}

/// A map of a function over the exit hemisphere, azimuthal equidistant projection
/// (centre = normal; x axis = plane of incidence, backscatter to the right).
#[derive(Clone, Debug)]
pub struct HemisphereMap {
    pub title: String,
    /// values[row][col] on an n × n grid covering [-90°, 90°]²; NaN outside the hemisphere
    pub values: Vec<Vec<f64>>,
    pub max: f64,
    pub unit: String,
}

/// An RGB image with values in [0, 1] (already tone mapped), row-major.
#[derive(Clone, Debug)]
pub struct Picture {
    pub title: String,
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<[f64; 3]>,
}

#[derive(Clone, Debug)]
pub enum Panel {
    Line(LineChart),
    Polar(PolarChart),
    Map(HemisphereMap),
    Picture(Picture),
}

/// A figure: panels on a grid.
#[derive(Clone, Debug)]
pub struct Figure {
    pub rows: usize,
    pub cols: usize,
    pub panel_size: (u32, u32),
    pub panels: Vec<Panel>,
}

pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Writes `stem.svg` and `stem.png`. Figures with pictures (textons, textures) get an SVG that
/// embeds their PNG rendering, since thousands of vector pixels would make it enormous.
pub fn render(figure: &Figure, stem: &Path) -> Result<()> {
    let size = (
        figure.panel_size.0 * figure.cols as u32,
        figure.panel_size.1 * figure.rows as u32,
    );
    let svg_path = stem.with_extension("svg");
    let png_path = stem.with_extension("png");
    let mut buffer = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, size).into_drawing_area();
        draw(&root, figure)?;
        root.present().map_err(err)?;
    }
    let png = encode_png_rgb8(size.0, size.1, &buffer)?;
    crate::output::write_atomic(&png_path, &png)?;
    let has_pictures = figure.panels.iter().any(|p| matches!(p, Panel::Picture(_)));
    let svg = if has_pictures {
        use base64::Engine;
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\
             <image width=\"{w}\" height=\"{h}\" href=\"data:image/png;base64,{}\"/></svg>\n",
            base64::engine::general_purpose::STANDARD.encode(&png),
            w = size.0,
            h = size.1
        )
    } else {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            draw(&root, figure)?;
            root.present().map_err(err)?;
        }
        svg
    };
    crate::output::write_atomic(&svg_path, svg.as_bytes())
}

/// Encodes an 8-bit RGB buffer as PNG.
pub fn encode_png_rgb8(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header()?;
        w.write_image_data(rgb)?;
    }
    Ok(bytes)
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &Figure) -> Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let areas = root.split_evenly((figure.rows, figure.cols));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        match panel {
            Panel::Line(c) => draw_line(area, c)?,
            Panel::Polar(c) => draw_polar(area, c)?,
            Panel::Map(m) => draw_map(area, m)?,
            Panel::Picture(p) => draw_picture(area, p)?,
        }
    }
    Ok(())
}

fn style(color: RGBColor) -> ShapeStyle {
    ShapeStyle {
        color: color.to_rgba(),
        filled: false,
        stroke_width: 2,
    }
}

fn draw_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    series: &[Series],
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Result<bool> {
    let mut labelled = false;
    for s in series {
        let st = style(s.color);
        // Curves that leave the plotting area (to infinity) are cut there, not clamped.
        let inside = |p: &(f64, f64)| {
            p.0.is_finite()
                && p.1.is_finite()
                && p.1 >= y_range.0
                && p.1 <= y_range.1
                && p.0 >= x_range.0
                && p.0 <= x_range.1
        };
        let mut segments: Vec<Vec<(f64, f64)>> = vec![vec![]];
        for p in &s.points {
            if inside(p) {
                segments.last_mut().expect("non-empty").push(*p);
            } else if !segments.last().expect("non-empty").is_empty() {
                segments.push(vec![]);
            }
        }
        segments.retain(|seg| !seg.is_empty());
        if segments.is_empty() {
            continue;
        }
        // every segment but the first is drawn plain; the first carries the legend entry
        let first = segments.remove(0);
        for seg in segments {
            match s.stroke {
                Stroke::Solid => chart.draw_series(LineSeries::new(seg, st)).map_err(err)?,
                Stroke::Dashed => chart
                    .draw_series(DashedLineSeries::new(seg, 7, 5, st))
                    .map_err(err)?,
                Stroke::Points => chart
                    .draw_series(seg.into_iter().map(|p| Circle::new(p, 3, st.filled())))
                    .map_err(err)?,
            };
        }
        let anno = match s.stroke {
            Stroke::Solid => chart.draw_series(LineSeries::new(first, st)).map_err(err)?,
            Stroke::Dashed => chart
                .draw_series(DashedLineSeries::new(first, 7, 5, st))
                .map_err(err)?,
            Stroke::Points => chart
                .draw_series(first.into_iter().map(|p| Circle::new(p, 3, st.filled())))
                .map_err(err)?,
        };
        if !s.name.is_empty() {
            labelled = true;
            let stroke = s.stroke;
            anno.label(s.name.clone())
                .legend(move |(x, y)| match stroke {
                    Stroke::Points => Circle::new((x + 10, y), 3, st.filled()).into_dyn(),
                    _ => PathElement::new(vec![(x, y), (x + 20, y)], st).into_dyn(),
                });
        }
    }
    Ok(labelled)
}

fn draw_line<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, c: &LineChart) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .caption(&c.title, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(38)
        .y_label_area_size(58)
        .build_cartesian_2d(c.x_range.0..c.x_range.1, c.y_range.0..c.y_range.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .label_style(("sans-serif", 13))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    if draw_series(&mut chart, &c.series, c.x_range, c.y_range)? {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font(("sans-serif", 12))
            .border_style(BLACK.mix(0.4))
            .background_style(WHITE.mix(0.85))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

fn draw_polar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, c: &PolarChart) -> Result<()> {
    let r = c.radius;
    let mut chart = ChartBuilder::on(area)
        .caption(&c.title, ("sans-serif", 15))
        .margin(8)
        .build_cartesian_2d(-1.08 * r..1.08 * r, -0.05 * r..1.08 * r)
        .map_err(err)?;
    let grey = ShapeStyle {
        color: BLACK.mix(0.25),
        filled: false,
        stroke_width: 1,
    };
    // grid: half circles and radial lines every 30°
    for k in 1..=4 {
        let rr = r * k as f64 / 4.0;
        let arc: Vec<(f64, f64)> = (0..=90)
            .map(|a| {
                let t = (a as f64 * 2.0 - 90.0).to_radians();
                (rr * t.sin(), rr * t.cos())
            })
            .collect();
        chart.draw_series(LineSeries::new(arc, grey)).map_err(err)?;
    }
    for a in (-90..=90).step_by(30) {
        let t = (a as f64).to_radians();
        chart
            .draw_series(LineSeries::new(
                vec![(0.0, 0.0), (r * t.sin(), r * t.cos())],
                grey,
            ))
            .map_err(err)?;
    }
    let series: Vec<Series> = c
        .series
        .iter()
        .map(|s| Series {
            points: s
                .points
                .iter()
                .map(|&(a, rad)| {
                    let t = a.to_radians();
                    (rad * t.sin(), rad * t.cos())
                })
                .collect(),
            ..s.clone()
        })
        .collect();
    draw_series(
        &mut chart,
        &series,
        (-1.08 * r, 1.08 * r),
        (-0.05 * r, 1.08 * r),
    )?;
    chart
        .draw_series(std::iter::once(Text::new(
            format!("r = {r:.3}"),
            (0.55 * r, 1.0 * r),
            ("sans-serif", 11),
        )))
        .map_err(err)?;
    Ok(())
}

/// Viridis-like colour map on [0, 1].
pub fn colormap(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let stops = [
        (0.0, (68.0, 1.0, 84.0)),
        (0.25, (59.0, 82.0, 139.0)),
        (0.5, (33.0, 145.0, 140.0)),
        (0.75, (94.0, 201.0, 98.0)),
        (1.0, (253.0, 231.0, 37.0)),
    ];
    for w in stops.windows(2) {
        let ((t0, c0), (t1, c1)) = (w[0], w[1]);
        if t <= t1 {
            let f = (t - t0) / (t1 - t0);
            let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
            return RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2));
        }
    }
    RGBColor(253, 231, 37)
}

fn draw_map<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, m: &HemisphereMap) -> Result<()> {
    let (main, bar) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 70);
    let mut chart = ChartBuilder::on(&main)
        .caption(&m.title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(-90.0..90.0, -90.0..90.0)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("θo·cos Δφ (°), backscatter →")
        .y_desc("θo·sin Δφ (°)")
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(err)?;
    let n = m.values.len();
    let cell = 180.0 / n as f64;
    let mut rects = Vec::with_capacity(n * n);
    for (row, line) in m.values.iter().enumerate() {
        for (col, &v) in line.iter().enumerate() {
            if v.is_finite() {
                let x0 = -90.0 + col as f64 * cell;
                let y0 = 90.0 - (row + 1) as f64 * cell;
                rects.push(Rectangle::new(
                    [(x0, y0), (x0 + cell, y0 + cell)],
                    colormap(v / m.max).filled(),
                ));
            }
        }
    }
    chart.draw_series(rects).map_err(err)?;
    let ring: Vec<(f64, f64)> = (0..=360)
        .map(|a| {
            let t = (a as f64).to_radians();
            (90.0 * t.cos(), 90.0 * t.sin())
        })
        .collect();
    chart
        .draw_series(LineSeries::new(ring, BLACK.stroke_width(1)))
        .map_err(err)?;
    // colour bar
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(40)
        .margin_bottom(40)
        .margin_right(8)
        .y_label_area_size(42)
        .build_cartesian_2d(0.0..1.0, 0.0..m.max)
        .map_err(err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&m.unit)
        .label_style(("sans-serif", 10))
        .draw()
        .map_err(err)?;
    let steps = 64;
    cb.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        Rectangle::new(
            [(0.0, a * m.max), (1.0, b * m.max)],
            colormap(0.5 * (a + b)).filled(),
        )
    }))
    .map_err(err)?;
    Ok(())
}

fn draw_picture<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Picture) -> Result<()> {
    let titled = area.titled(&p.title, ("sans-serif", 12)).map_err(err)?;
    let (w, h) = titled.dim_in_pixel();
    let scale = (w as f64 / p.width as f64).min(h as f64 / p.height as f64);
    let ox = ((w as f64 - scale * p.width as f64) / 2.0) as i32;
    let oy = ((h as f64 - scale * p.height as f64) / 2.0) as i32;
    let mut rects = Vec::with_capacity(p.width * p.height);
    for y in 0..p.height {
        for x in 0..p.width {
            let c = p.rgb[y * p.width + x];
            let to8 = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
            let x0 = ox + (x as f64 * scale) as i32;
            let y0 = oy + (y as f64 * scale) as i32;
            let x1 = ox + ((x + 1) as f64 * scale) as i32;
            let y1 = oy + ((y + 1) as f64 * scale) as i32;
            rects.push(Rectangle::new(
                [(x0, y0), (x1.max(x0 + 1), y1.max(y0 + 1))],
                RGBColor(to8(c[0]), to8(c[1]), to8(c[2])).filled(),
            ));
        }
    }
    for r in rects {
        titled.draw(&r).map_err(err)?;
    }
    Ok(())
}

//! Figures as data (line charts, polar plots, hemisphere maps, diagrams, images), rendered in
//! memory to an anti-aliased PNG at twice the nominal size and, for charts, to a vector SVG.
//!
//! plotters draws the frame (axes, ticks, titles, legends) in both formats. Its backends take
//! whole-pixel coordinates, which stair-steps curves, and its bitmap backend does not anti-alias,
//! so: the curves, markers and filled shapes of the SVG are written here as `<path>` elements with
//! sub-pixel coordinates (and real `stroke-dasharray` dashes), and the PNG is drawn at four times
//! the nominal size and box-filtered down to twice it. Pictures (textons, textures, the map of a
//! hemisphere) are raster data: figures made only of pictures are PNG only; a hemisphere map in a
//! chart is embedded in the SVG as a PNG image under vector axes and a vector colour bar.

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::cell::RefCell;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stroke {
    Solid,
    Dashed,
    /// Short dashes (dotted look), for a third line style.
    Dotted,
    Points,
    /// Open squares, a second marker.
    Squares,
}

/// One curve or point set.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub stroke: Stroke,
    pub color: RGBColor,
    /// Line width in nominal pixels.
    pub width: f64,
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
            width: 2.0,
        }
    }
    /// The same series with another line width (nominal pixels).
    pub fn width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
}

/// Where a chart's legend goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Legend {
    UpperLeft,
    UpperRight,
    LowerLeft,
    None,
}

/// A filled region: outline (data coordinates), colour and opacity.
pub type Fill = (Vec<(f64, f64)>, RGBColor, f64);

/// A cartesian chart.
#[derive(Clone, Debug)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub series: Vec<Series>,
    pub legend: Legend,
    /// Approximate numbers of tick labels on x and y.
    pub ticks: (usize, usize),
    /// Filled regions drawn under the series: (outline, colour, opacity).
    pub fills: Vec<Fill>,
}

impl LineChart {
    /// A chart with the legend upper left and about ten ticks per axis.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x_range: (f64, f64),
        y_range: (f64, f64),
        series: Vec<Series>,
    ) -> LineChart {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_range,
            y_range,
            series,
            legend: Legend::UpperLeft,
            ticks: (10, 8),
            fills: Vec::new(),
        }
    }
    pub fn legend(mut self, legend: Legend) -> Self {
        self.legend = legend;
        self
    }
    pub fn ticks(mut self, x: usize, y: usize) -> Self {
        self.ticks = (x, y);
        self
    }
}

/// A polar plot of a quantity against the signed view co-elevation in one plane (0° up,
/// positive to the right).
#[derive(Clone, Debug)]
pub struct PolarChart {
    pub title: String,
    pub radius: f64,
    /// Unit of the radius, printed with the ring labels.
    pub unit: String,
    /// (signed angle in degrees, radius) curves
    pub series: Vec<Series>,
}

/// A map of a function over the exit hemisphere, azimuthal equidistant projection
/// (centre = normal; x axis = plane of incidence, backscatter to the right).
#[derive(Clone, Debug)]
pub struct HemisphereMap {
    pub title: String,
    /// values[row][col] on an n × n grid covering [-90°, 90°]² (row 0 at the top); every cell
    /// that meets the disc holds a finite value.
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

/// A text label in data coordinates.
#[derive(Clone, Debug)]
pub struct Label {
    pub at: (f64, f64),
    pub text: String,
    pub color: RGBColor,
    pub size: f64,
}

/// A geometric diagram on equal axes without ticks: filled regions, curves and labels.
#[derive(Clone, Debug)]
pub struct Diagram {
    pub title: String,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub fills: Vec<Fill>,
    pub series: Vec<Series>,
    pub labels: Vec<Label>,
    pub legend: Legend,
}

#[derive(Clone, Debug)]
pub enum Panel {
    Line(LineChart),
    Polar(PolarChart),
    Map(HemisphereMap),
    Picture(Picture),
    Diagram(Diagram),
    /// An empty cell of the grid.
    Empty,
}

/// A figure: panels on a grid, each `panel_size` nominal pixels.
#[derive(Clone, Debug)]
pub struct Figure {
    pub rows: usize,
    pub cols: usize,
    pub panel_size: (u32, u32),
    pub panels: Vec<Panel>,
}

impl Figure {
    /// A figure of panels side by side in one row, each `panel_size` nominal pixels.
    pub fn row(panel_size: (u32, u32), panels: Vec<Panel>) -> Figure {
        Figure {
            rows: 1,
            cols: panels.len(),
            panel_size,
            panels,
        }
    }
    /// A figure of one line chart, `panel_size` nominal pixels.
    pub fn chart(panel_size: (u32, u32), chart: LineChart) -> Figure {
        Figure {
            rows: 1,
            cols: 1,
            panel_size,
            panels: vec![Panel::Line(chart)],
        }
    }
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

/// One file of the report, rendered in memory; `name` is relative to the output folder.
#[derive(Clone, Debug)]
pub struct OutFile {
    pub name: String,
    pub bytes: Vec<u8>,
}

/// A rendered figure: its files and what the page needs to show it.
#[derive(Clone, Debug)]
pub struct Rendered {
    pub stem: String,
    /// Whether `stem.svg` exists (charts); pictures are PNG only.
    pub vector: bool,
    /// Nominal size in CSS pixels (the PNG has twice as many).
    pub size: (u32, u32),
    pub files: Vec<OutFile>,
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Supersampling of the raster drawing relative to the nominal size; the PNG is half of it.
const RASTER_SCALE: u32 = 4;

/// Renders a figure: `stem.png` (2×, anti-aliased) always, `stem.svg` unless it is made of
/// pictures only.
pub fn render(figure: &Figure, stem: &str) -> Result<Rendered> {
    let size = (
        figure.panel_size.0 * figure.cols as u32,
        figure.panel_size.1 * figure.rows as u32,
    );
    let big = (size.0 * RASTER_SCALE, size.1 * RASTER_SCALE);
    let mut buffer = vec![0u8; big.0 as usize * big.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, big).into_drawing_area();
        draw(&root, figure, &Sink::raster(RASTER_SCALE as f64))?;
        root.present().map_err(err)?;
    }
    let half = RASTER_SCALE / 2;
    let small = downsample(&buffer, big, half);
    let png = encode_png(size.0 * 2, size.1 * 2, &small, png::ColorType::Rgb)?;
    let mut files = vec![OutFile {
        name: format!("{stem}.png"),
        bytes: png,
    }];
    let pictures_only = figure
        .panels
        .iter()
        .all(|p| matches!(p, Panel::Picture(_) | Panel::Empty));
    if !pictures_only {
        let mut svg = String::new();
        let sink = Sink::vector();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            draw(&root, figure, &sink)?;
            root.present().map_err(err)?;
        }
        let extra = sink.svg.into_inner();
        let svg = match svg.rfind("</svg>") {
            Some(end) => format!("{}{}{}", &svg[..end], extra, &svg[end..]),
            None => return Err(anyhow!("the SVG backend wrote no closing tag")),
        };
        files.push(OutFile {
            name: format!("{stem}.svg"),
            bytes: svg.into_bytes(),
        });
    }
    Ok(Rendered {
        stem: stem.to_string(),
        vector: !pictures_only,
        size,
        files,
    })
}

/// Box filter by an integer factor (RGB8).
fn downsample(rgb: &[u8], (w, h): (u32, u32), f: u32) -> Vec<u8> {
    let (w, h, f) = (w as usize, h as usize, f as usize);
    let (sw, sh) = (w / f, h / f);
    let mut out = vec![0u8; sw * sh * 3];
    let n = (f * f) as u32;
    for y in 0..sh {
        for x in 0..sw {
            for c in 0..3 {
                let mut s = 0u32;
                for dy in 0..f {
                    let row = (y * f + dy) * w;
                    for dx in 0..f {
                        s += rgb[(row + x * f + dx) * 3 + c] as u32;
                    }
                }
                out[(y * sw + x) * 3 + c] = ((s + n / 2) / n) as u8;
            }
        }
    }
    out
}

/// Encodes an 8-bit buffer (RGB or RGBA) as PNG.
pub fn encode_png(width: u32, height: u32, data: &[u8], color: png::ColorType) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, width, height);
        enc.set_color(color);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header()?;
        w.write_image_data(data)?;
    }
    Ok(bytes)
}

/// Where the curves go: the plotters backend (raster, at `scale` times the nominal size) or SVG
/// elements collected here (vector, nominal size).
struct Sink {
    scale: f64,
    svg: RefCell<String>,
    vector: bool,
    clips: RefCell<usize>,
}

impl Sink {
    fn raster(scale: f64) -> Sink {
        Sink {
            scale,
            svg: RefCell::new(String::new()),
            vector: false,
            clips: RefCell::new(0),
        }
    }
    fn vector() -> Sink {
        Sink {
            scale: 1.0,
            svg: RefCell::new(String::new()),
            vector: true,
            clips: RefCell::new(0),
        }
    }
    /// A length in backend pixels.
    fn px(&self, nominal: f64) -> u32 {
        (nominal * self.scale).round().max(1.0) as u32
    }
    fn font(&self, nominal: f64) -> (&'static str, f64) {
        ("sans-serif", nominal * self.scale)
    }
}

/// Tick label: integers without decimals, at most three decimals otherwise, a real minus sign.
pub fn tick(v: f64) -> String {
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    let s = if (v - v.round()).abs() < 1e-9 {
        format!("{}", v.round() as i64)
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    s.replace('-', "−")
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    sink: &Sink,
) -> Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let areas = root.split_evenly((figure.rows, figure.cols));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        match panel {
            Panel::Line(c) => draw_line(area, c, sink)?,
            Panel::Polar(c) => draw_polar(area, c, sink)?,
            Panel::Map(m) => draw_map(area, m, sink)?,
            Panel::Picture(p) => draw_picture(area, p, sink)?,
            Panel::Diagram(d) => draw_diagram(area, d, sink)?,
            Panel::Empty => {}
        }
    }
    Ok(())
}

/// Maps data coordinates to backend pixels (f64) for one plotting area.
#[derive(Clone, Copy)]
struct Map2 {
    x: (f64, f64),
    y: (f64, f64),
    px: (f64, f64),
    py: (f64, f64),
}

impl Map2 {
    fn new<DB: DrawingBackend, X, Y>(
        area: &DrawingArea<DB, Cartesian2d<X, Y>>,
        x: (f64, f64),
        y: (f64, f64),
    ) -> Map2
    where
        X: plotters::coord::ranged1d::Ranged,
        Y: plotters::coord::ranged1d::Ranged,
    {
        let (rx, ry) = area.get_pixel_range();
        Map2 {
            x,
            y,
            px: (rx.start as f64, rx.end as f64),
            py: (ry.start as f64, ry.end as f64),
        }
    }
    fn at(&self, p: (f64, f64)) -> (f64, f64) {
        let tx = (p.0 - self.x.0) / (self.x.1 - self.x.0);
        let ty = (p.1 - self.y.0) / (self.y.1 - self.y.0);
        (
            self.px.0 + tx * (self.px.1 - self.px.0),
            self.py.1 - ty * (self.py.1 - self.py.0),
        )
    }
}

fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

fn dash(stroke: Stroke) -> Option<(f64, f64)> {
    match stroke {
        Stroke::Dashed => Some((7.0, 5.0)),
        Stroke::Dotted => Some((2.0, 3.0)),
        _ => None,
    }
}

/// SVG path data with two decimals.
fn path_data(map: &Map2, pts: &[(f64, f64)], close: bool) -> String {
    let mut d = String::with_capacity(pts.len() * 16);
    for (k, p) in pts.iter().enumerate() {
        let (x, y) = map.at(*p);
        d.push_str(&format!("{}{x:.2} {y:.2}", if k == 0 { "M" } else { " L" }));
    }
    if close {
        d.push_str(" Z");
    }
    d
}

/// Splits a series where it leaves `inside` (curves that go to infinity are cut, not clamped).
fn segments(points: &[(f64, f64)], inside: impl Fn(&(f64, f64)) -> bool) -> Vec<Vec<(f64, f64)>> {
    let mut segs: Vec<Vec<(f64, f64)>> = vec![vec![]];
    for p in points {
        if p.0.is_finite() && p.1.is_finite() && inside(p) {
            segs.last_mut().expect("non-empty").push(*p);
        } else if !segs.last().expect("non-empty").is_empty() {
            segs.push(vec![]);
        }
    }
    segs.retain(|s| !s.is_empty());
    segs
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws fills and series into a chart (both backends) and registers legend entries.
fn draw_content<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    sink: &Sink,
    fills: &[Fill],
    series: &[Series],
    x_range: (f64, f64),
    y_range: (f64, f64),
    clip_margin: f64,
) -> Result<bool> {
    let map = Map2::new(chart.plotting_area(), x_range, y_range);
    let (xm, ym) = (
        clip_margin * (x_range.1 - x_range.0),
        clip_margin * (y_range.1 - y_range.0),
    );
    let inside = |p: &(f64, f64)| {
        p.0 >= x_range.0 - xm
            && p.0 <= x_range.1 + xm
            && p.1 >= y_range.0 - ym
            && p.1 <= y_range.1 + ym
    };
    let mut svg = String::new();
    for (outline, color, alpha) in fills {
        if sink.vector {
            svg.push_str(&format!(
                "<path d=\"{}\" fill=\"{}\" fill-opacity=\"{alpha:.3}\" stroke=\"none\"/>\n",
                path_data(&map, outline, true),
                hex(*color)
            ));
        } else {
            chart
                .draw_series(std::iter::once(Polygon::new(
                    outline.clone(),
                    color.mix(*alpha).filled(),
                )))
                .map_err(err)?;
        }
    }
    let mut labelled = false;
    for s in series {
        let width = sink.px(s.width);
        let st = ShapeStyle {
            color: s.color.to_rgba(),
            filled: false,
            stroke_width: width,
        };
        let segs = segments(&s.points, inside);
        for seg in &segs {
            if sink.vector {
                match s.stroke {
                    Stroke::Points | Stroke::Squares => {
                        for p in seg {
                            let (x, y) = map.at(*p);
                            svg.push_str(&if s.stroke == Stroke::Points {
                                format!(
                                    "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"3\" fill=\"{}\"/>\n",
                                    hex(s.color)
                                )
                            } else {
                                format!(
                                    "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"7\" height=\"7\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n",
                                    x - 3.5,
                                    y - 3.5,
                                    hex(s.color)
                                )
                            });
                        }
                    }
                    stroke => {
                        let dashes = dash(stroke)
                            .map(|(a, b)| format!(" stroke-dasharray=\"{a} {b}\""))
                            .unwrap_or_default();
                        svg.push_str(&format!(
                            "<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{dashes}/>\n",
                            path_data(&map, seg, false),
                            hex(s.color),
                            s.width
                        ));
                    }
                }
            } else {
                match s.stroke {
                    Stroke::Solid => chart
                        .draw_series(LineSeries::new(seg.clone(), st))
                        .map_err(err)?,
                    Stroke::Dashed | Stroke::Dotted => {
                        let (a, b) = dash(s.stroke).expect("dashed");
                        chart
                            .draw_series(DashedLineSeries::new(
                                seg.clone(),
                                sink.px(a),
                                sink.px(b),
                                st,
                            ))
                            .map_err(err)?
                    }
                    Stroke::Points => chart
                        .draw_series(
                            seg.iter()
                                .map(|p| Circle::new(*p, sink.px(3.0), st.filled())),
                        )
                        .map_err(err)?,
                    Stroke::Squares => {
                        let r = sink.px(3.5) as i32;
                        let sq = ShapeStyle {
                            stroke_width: sink.px(1.5),
                            ..st
                        };
                        chart
                            .draw_series(seg.iter().map(|p| {
                                EmptyElement::at(*p) + Rectangle::new([(-r, -r), (r, r)], sq)
                            }))
                            .map_err(err)?
                    }
                };
            }
        }
        if !s.name.is_empty() {
            labelled = true;
            let stroke = s.stroke;
            let k = sink.scale;
            let len = (22.0 * k) as i32;
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())
                .map_err(err)?
                .label(s.name.clone())
                .legend(move |(x, y)| {
                    match stroke {
                        Stroke::Points => {
                            Circle::new((x + len / 2, y), (3.0 * k) as i32, st.filled()).into_dyn()
                        }
                        Stroke::Squares => {
                            let r = (3.5 * k) as i32;
                            let sq = ShapeStyle {
                                stroke_width: ((1.5 * k) as u32).max(1),
                                ..st
                            };
                            Rectangle::new([(x + len / 2 - r, y - r), (x + len / 2 + r, y + r)], sq)
                                .into_dyn()
                        }
                        Stroke::Solid => {
                            PathElement::new(vec![(x, y), (x + len, y)], st).into_dyn()
                        }
                        Stroke::Dashed | Stroke::Dotted => {
                            // a dashed swatch for a dashed line
                            let (a, b) = dash(stroke).expect("dashed");
                            plotters::element::DashedPathElement::new(
                                vec![(x, y), (x + len, y)],
                                (a * k) as i32,
                                (b * k) as i32,
                                st,
                            )
                            .into_dyn()
                        }
                    }
                });
        }
    }
    if sink.vector && !svg.is_empty() {
        let id = {
            let mut c = sink.clips.borrow_mut();
            *c += 1;
            *c
        };
        let (x0, x1) = (map.px.0.min(map.px.1), map.px.0.max(map.px.1));
        let (y0, y1) = (map.py.0.min(map.py.1), map.py.0.max(map.py.1));
        let m = clip_margin.max(0.0) * (x1 - x0).max(y1 - y0) + 2.0;
        sink.svg.borrow_mut().push_str(&format!(
            "<clipPath id=\"clip{id}\"><rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\"/></clipPath>\
             <g clip-path=\"url(#clip{id})\">\n{svg}</g>\n",
            x0 - m,
            y0 - m,
            x1 - x0 + 2.0 * m,
            y1 - y0 + 2.0 * m
        ));
    }
    Ok(labelled)
}

fn legend_position(l: Legend) -> Option<SeriesLabelPosition> {
    Some(match l {
        Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        Legend::UpperRight => SeriesLabelPosition::UpperRight,
        Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
        Legend::None => return None,
    })
}

fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    sink: &Sink,
    legend: Legend,
) -> Result<()> {
    if let Some(pos) = legend_position(legend) {
        chart
            .configure_series_labels()
            .position(pos)
            .margin(sink.px(8.0))
            .legend_area_size(sink.px(30.0))
            .label_font(sink.font(12.0))
            .border_style(BLACK.mix(0.4))
            .background_style(WHITE.mix(0.9))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

fn draw_line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &LineChart,
    sink: &Sink,
) -> Result<()> {
    let small = area.dim_in_pixel().1 < sink.px(200.0);
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(sink.px(if small { 6.0 } else { 10.0 }))
        .margin_right(sink.px(if small { 10.0 } else { 16.0 }))
        .x_label_area_size(sink.px(if c.x_label.is_empty() { 22.0 } else { 40.0 }))
        .y_label_area_size(sink.px(if c.y_label.is_empty() { 40.0 } else { 62.0 }));
    if !c.title.is_empty() {
        builder.caption(&c.title, sink.font(if small { 13.0 } else { 16.0 }));
    }
    let mut chart = builder
        .build_cartesian_2d(c.x_range.0..c.x_range.1, c.y_range.0..c.y_range.1)
        .map_err(err)?;
    let fmt = |v: &f64| tick(*v);
    chart
        .configure_mesh()
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .x_labels(c.ticks.0)
        .y_labels(c.ticks.1)
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .label_style(sink.font(12.0))
        .axis_desc_style(sink.font(13.0))
        .axis_style(ShapeStyle {
            color: BLACK.to_rgba(),
            filled: false,
            stroke_width: sink.px(1.0),
        })
        .bold_line_style(ShapeStyle {
            color: BLACK.mix(0.08),
            filled: false,
            stroke_width: sink.px(1.0),
        })
        .light_line_style(WHITE.mix(0.0))
        .set_all_tick_mark_size(sink.px(4.0))
        .draw()
        .map_err(err)?;
    if draw_content(
        &mut chart, sink, &c.fills, &c.series, c.x_range, c.y_range, 0.0,
    )? {
        draw_legend(&mut chart, sink, c.legend)?;
    }
    Ok(())
}

fn draw_diagram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &Diagram,
    sink: &Sink,
) -> Result<()> {
    let titled = if d.title.is_empty() {
        area.clone()
    } else {
        area.titled(&d.title, sink.font(14.0)).map_err(err)?
    };
    // equal scales: shrink the area to the diagram's aspect ratio
    let (w, h) = titled.dim_in_pixel();
    let (dx, dy) = (d.x_range.1 - d.x_range.0, d.y_range.1 - d.y_range.0);
    let s = (w as f64 / dx).min(h as f64 / dy);
    let (pw, ph) = ((s * dx) as i32, (s * dy) as i32);
    let (ox, oy) = ((w as i32 - pw) / 2, (h as i32 - ph) / 2);
    let inner = titled.margin(oy.max(0), oy.max(0), ox.max(0), ox.max(0));
    let mut chart = ChartBuilder::on(&inner)
        .build_cartesian_2d(d.x_range.0..d.x_range.1, d.y_range.0..d.y_range.1)
        .map_err(err)?;
    let labelled = draw_content(
        &mut chart, sink, &d.fills, &d.series, d.x_range, d.y_range, 0.02,
    )?;
    let map = Map2::new(chart.plotting_area(), d.x_range, d.y_range);
    for l in &d.labels {
        let (x, y) = map.at(l.at);
        let rel = inner.get_base_pixel();
        let style = TextStyle::from(sink.font(l.size).into_font())
            .color(&l.color)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ));
        inner
            .draw(&Text::new(
                l.text.clone(),
                (x as i32 - rel.0, y as i32 - rel.1),
                style,
            ))
            .map_err(err)?;
    }
    if labelled {
        draw_legend(&mut chart, sink, d.legend)?;
    }
    Ok(())
}

fn draw_polar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &PolarChart,
    sink: &Sink,
) -> Result<()> {
    let r = c.radius;
    let (xr, yr) = ((-1.1 * r, 1.1 * r), (-0.13 * r, 1.06 * r));
    let titled = area.titled(&c.title, sink.font(15.0)).map_err(err)?;
    let (w, h) = titled.dim_in_pixel();
    let s = (w as f64 / (xr.1 - xr.0)).min(h as f64 / (yr.1 - yr.0));
    let (pw, ph) = ((s * (xr.1 - xr.0)) as i32, (s * (yr.1 - yr.0)) as i32);
    let (ox, oy) = ((w as i32 - pw) / 2, (h as i32 - ph) / 2);
    let inner = titled.margin(oy.max(0), oy.max(0), ox.max(0), ox.max(0));
    let mut chart = ChartBuilder::on(&inner)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(err)?;
    let grey = |a: u8| RGBColor(255 - a, 255 - a, 255 - a);
    let step = nice_step(r / 4.0);
    let mut grid = Vec::new();
    let mut k = 1;
    while step * k as f64 <= r * 1.0001 {
        let rr = step * k as f64;
        grid.push(
            Series::new(
                "",
                (0..=180)
                    .map(|a| {
                        let t = (a as f64 - 90.0).to_radians();
                        (rr * t.sin(), rr * t.cos())
                    })
                    .collect(),
                Stroke::Solid,
                grey(60),
            )
            .width(1.0),
        );
        k += 1;
    }
    for a in (-90..=90).step_by(30) {
        let t = (a as f64).to_radians();
        grid.push(
            Series::new(
                "",
                vec![(0.0, 0.0), (r * t.sin(), r * t.cos())],
                Stroke::Solid,
                grey(60),
            )
            .width(1.0),
        );
    }
    let mut series = grid;
    series.extend(c.series.iter().map(|s| {
        Series {
            points: s
                .points
                .iter()
                .map(|&(a, rad)| {
                    let t = a.to_radians();
                    (rad * t.sin(), rad * t.cos())
                })
                .collect(),
            ..s.clone()
        }
    }));
    let labelled = draw_content(&mut chart, sink, &[], &series, xr, yr, 0.0)?;
    // ring labels along the baseline, angle labels at the rim
    let map = Map2::new(chart.plotting_area(), xr, yr);
    let base = inner.get_base_pixel();
    let text = |s: String, p: (f64, f64), size: f64| -> Result<()> {
        let (x, y) = map.at(p);
        let style = TextStyle::from(sink.font(size).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            ),
        );
        inner
            .draw(&Text::new(s, (x as i32 - base.0, y as i32 - base.1), style))
            .map_err(err)
    };
    let mut k = 1;
    while step * k as f64 <= r * 1.0001 {
        let rr = step * k as f64;
        text(tick(rr), (rr, -0.01 * r), 10.0)?;
        k += 1;
    }
    text(
        format!("radius in {}", c.unit),
        (-0.55 * r, -0.01 * r),
        10.0,
    )?;
    for a in [-60, -30, 0, 30, 60] {
        let t = (a as f64).to_radians();
        let s = tick(a as f64) + "°";
        let (x, y) = map.at((1.04 * r * t.sin(), 1.04 * r * t.cos()));
        let style = TextStyle::from(sink.font(10.0).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Bottom,
            ),
        );
        inner
            .draw(&Text::new(s, (x as i32 - base.0, y as i32 - base.1), style))
            .map_err(err)?;
    }
    if labelled {
        draw_legend(&mut chart, sink, Legend::UpperLeft)?;
    }
    Ok(())
}

/// A round step (1, 2, 2.5 or 5 × 10^k) near `raw`.
pub fn nice_step(raw: f64) -> f64 {
    let e = 10f64.powf(raw.log10().floor());
    let m = raw / e;
    let n = if m < 1.5 {
        1.0
    } else if m < 2.25 {
        2.0
    } else if m < 3.5 {
        2.5
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    n * e
}

/// The core's viridis colour map on [0, 1] as a plotters colour.
pub fn colormap(t: f64) -> RGBColor {
    let [r, g, b] = pitted::imaging::viridis(t);
    RGBColor(r, g, b)
}

/// The colour of the map at a point (degrees) of the azimuthal-equidistant disc, `None` outside.
fn map_colour(m: &HemisphereMap, x: f64, y: f64) -> Option<RGBColor> {
    if x.hypot(y) > 90.0 {
        return None;
    }
    let n = m.values.len();
    let cell = 180.0 / n as f64;
    let col = (((x + 90.0) / cell).floor() as usize).min(n - 1);
    let row = (((90.0 - y) / cell).floor() as usize).min(n - 1);
    let v = m.values[row][col];
    v.is_finite().then(|| colormap(v / m.max))
}

fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &HemisphereMap,
    sink: &Sink,
) -> Result<()> {
    let (main, bar) = area.split_horizontally(area.dim_in_pixel().0 as i32 - sink.px(92.0) as i32);
    let titled = main.titled(&m.title, sink.font(15.0)).map_err(err)?;
    let (w, h) = titled.dim_in_pixel();
    let side = (w.min(h) as i32 - sink.px(52.0) as i32).max(10);
    let left = (w as i32 - side) / 2 + sink.px(14.0) as i32;
    let top = sink.px(10.0) as i32;
    let inner = titled.margin(
        top,
        h as i32 - side - sink.px(44.0) as i32 - top,
        left,
        w as i32 - side - left,
    );
    let mut chart = ChartBuilder::on(&inner)
        .x_label_area_size(sink.px(40.0))
        .y_label_area_size(0)
        .build_cartesian_2d(-90.0..90.0, -90.0..90.0)
        .map_err(err)?;
    let fmt = |v: &f64| tick(*v);
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_y_axis()
        .x_labels(7)
        .x_label_formatter(&fmt)
        .x_desc("θo in the plane of incidence (°), backscatter →")
        .label_style(sink.font(11.0))
        .axis_desc_style(sink.font(12.0))
        .set_all_tick_mark_size(sink.px(4.0))
        .draw()
        .map_err(err)?;
    let map = Map2::new(chart.plotting_area(), (-90.0, 90.0), (-90.0, 90.0));
    let (x0, x1) = (map.px.0, map.px.1);
    let (y0, y1) = (map.py.0, map.py.1);
    if sink.vector {
        // the map itself as an embedded RGBA image at twice the nominal resolution
        let (iw, ih) = (((x1 - x0) * 2.0) as usize, ((y1 - y0) * 2.0) as usize);
        let mut rgba = vec![0u8; iw * ih * 4];
        for py in 0..ih {
            for px in 0..iw {
                let x = -90.0 + (px as f64 + 0.5) / iw as f64 * 180.0;
                let y = 90.0 - (py as f64 + 0.5) / ih as f64 * 180.0;
                if let Some(c) = map_colour(m, x, y) {
                    let k = (py * iw + px) * 4;
                    rgba[k..k + 4].copy_from_slice(&[c.0, c.1, c.2, 255]);
                }
            }
        }
        use base64::Engine;
        let png = encode_png(iw as u32, ih as u32, &rgba, png::ColorType::Rgba)?;
        sink.svg.borrow_mut().push_str(&format!(
            "<image x=\"{x0:.2}\" y=\"{y0:.2}\" width=\"{:.2}\" height=\"{:.2}\" preserveAspectRatio=\"none\" href=\"data:image/png;base64,{}\"/>\n",
            x1 - x0,
            y1 - y0,
            base64::engine::general_purpose::STANDARD.encode(&png)
        ));
    } else {
        let plot = chart.plotting_area();
        let base = plot.get_base_pixel();
        let (w, h) = plot.dim_in_pixel();
        let strip = plot.strip_coord_spec();
        for py in 0..h as i32 {
            for px in 0..w as i32 {
                let x = -90.0 + (px as f64 + 0.5) / w as f64 * 180.0;
                let y = 90.0 - (py as f64 + 0.5) / h as f64 * 180.0;
                if let Some(c) = map_colour(m, x, y) {
                    strip.draw_pixel((px, py), &c).map_err(err)?;
                }
            }
        }
        let _ = base;
    }
    let ring: Vec<(f64, f64)> = (0..=360)
        .map(|a| {
            let t = (a as f64).to_radians();
            (90.0 * t.cos(), 90.0 * t.sin())
        })
        .collect();
    let cross = vec![
        Series::new("", ring, Stroke::Solid, RGBColor(0, 0, 0)).width(1.0),
        Series::new(
            "",
            vec![(-90.0, 0.0), (90.0, 0.0)],
            Stroke::Dotted,
            RGBColor(255, 255, 255),
        )
        .width(1.0),
    ];
    draw_content(
        &mut chart,
        sink,
        &[],
        &cross,
        (-90.0, 90.0),
        (-90.0, 90.0),
        0.02,
    )?;
    // colour bar: vector rectangles and round labels
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(sink.px(44.0))
        .margin_bottom(sink.px(60.0))
        .margin_right(sink.px(4.0))
        .margin_left(sink.px(4.0))
        .y_label_area_size(sink.px(58.0))
        .build_cartesian_2d(0.0..1.0, 0.0..m.max)
        .map_err(err)?;
    let fmt = |v: &f64| tick(*v);
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        .y_label_formatter(&fmt)
        .y_desc(&m.unit)
        .label_style(sink.font(11.0))
        .axis_desc_style(sink.font(12.0))
        .draw()
        .map_err(err)?;
    let steps = 64;
    let bars: Vec<Fill> = (0..steps)
        .map(|k| {
            let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            let (a, b) = (a * m.max, (b * m.max * 1.002).min(m.max));
            (
                vec![(0.0, a), (1.0, a), (1.0, b), (0.0, b)],
                colormap(0.5 * (a + b) / m.max),
                1.0,
            )
        })
        .collect();
    draw_content(&mut cb, sink, &bars, &[], (0.0, 1.0), (0.0, m.max), 0.0)?;
    Ok(())
}

fn draw_picture<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Picture,
    sink: &Sink,
) -> Result<()> {
    let titled = if p.title.is_empty() {
        area.clone()
    } else {
        area.titled(&p.title, sink.font(12.0)).map_err(err)?
    };
    let (w, h) = titled.dim_in_pixel();
    let margin = sink.px(4.0) as f64;
    let scale = ((w as f64 - margin) / p.width as f64).min((h as f64 - margin) / p.height as f64);
    let ox = ((w as f64 - scale * p.width as f64) / 2.0) as i32;
    let oy = ((h as f64 - scale * p.height as f64) / 2.0) as i32;
    for y in 0..p.height {
        for x in 0..p.width {
            let c = p.rgb[y * p.width + x];
            let to8 = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
            let x0 = ox + (x as f64 * scale) as i32;
            let y0 = oy + (y as f64 * scale) as i32;
            let x1 = ox + ((x + 1) as f64 * scale) as i32;
            let y1 = oy + ((y + 1) as f64 * scale) as i32;
            titled
                .draw(&Rectangle::new(
                    [(x0, y0), (x1.max(x0 + 1), y1.max(y0 + 1))],
                    RGBColor(to8(c[0]), to8(c[1]), to8(c[2])).filled(),
                ))
                .map_err(err)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_plain() {
        assert_eq!(tick(-80.0), "−80");
        assert_eq!(tick(8.0), "8");
        assert_eq!(tick(0.35), "0.35");
        assert_eq!(tick(-0.0), "0");
        assert_eq!(tick(0.125), "0.125");
    }

    #[test]
    fn svg_curves_have_sub_pixel_coordinates_and_real_dashes() {
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|k| (k as f64 * 0.0137, (k as f64).sin()))
            .collect();
        let fig = Figure {
            rows: 1,
            cols: 1,
            panel_size: (300, 200),
            panels: vec![Panel::Line(LineChart::new(
                "t",
                "x",
                "y",
                (0.0, 1.0),
                (-1.0, 1.0),
                vec![Series::new("dashed", pts, Stroke::Dashed, PALETTE[0])],
            ))],
        };
        let r = render(&fig, "t").unwrap();
        let svg = String::from_utf8(r.files[1].bytes.clone()).unwrap();
        assert!(svg.contains("stroke-dasharray"));
        let d = &svg[svg.find("<path d=\"M").unwrap()..];
        let rest = &d[10..];
        let first = rest[..rest.find(' ').unwrap()].to_string();
        assert!(first.contains('.'), "{first}");
        // the PNG is twice the nominal size and has intermediate (anti-aliased) grey levels
        let png = &r.files[0].bytes;
        assert_eq!(&png[1..4], b"PNG");
        let w = u32::from_be_bytes([png[16], png[17], png[18], png[19]]);
        assert_eq!(w, 600);
        let mut reader = png::Decoder::new(std::io::Cursor::new(png.clone()))
            .read_info()
            .unwrap();
        let mut buf = vec![0u8; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        // pixels that mix the curve's colour with the white background: edge coverage
        let c = PALETTE[0];
        let mixed = buf
            .chunks(3)
            .filter(|p| {
                let t = (p[0] as f64 - c.0 as f64) / (255.0 - c.0 as f64);
                let g = c.1 as f64 + t * (255.0 - c.1 as f64);
                let b = c.2 as f64 + t * (255.0 - c.2 as f64);
                t > 0.2 && t < 0.8 && (p[1] as f64 - g).abs() < 4.0 && (p[2] as f64 - b).abs() < 4.0
            })
            .count();
        assert!(mixed > 50, "only {mixed} anti-aliased edge pixels");
    }
}

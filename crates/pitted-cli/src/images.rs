//! Image and histogram files, written completely or not at all: PNG (8- or 16-bit sRGB, streamed
//! row by row with the `png` crate), OpenEXR (linear `f32` radiance, streamed in 16-row ZIP blocks
//! with the `exr` crate), histogram CSV and JSON, and a small canvas to compose panels of textons and
//! histogram bar charts.
//!
//! Pixel data is linear radiance per unit normal irradiance, row-major, 1 (grey) or 3 (linear sRGB)
//! values per pixel. An exposure maps a radiance `white` to the display's white; PNG values are then
//! clamped to [0, 1] and sRGB encoded.

use crate::output::{write_seekable, write_with, WriteSeek};
use anyhow::{bail, Context, Result};
use pitted::imaging::linear_to_srgb;
use pitted::imaging::{PixelClass, RadianceHistogram};
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

/// The size of an image: `width × height` pixels of `channels` values (1 grey, 3 linear RGB).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ImageShape {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// Values per pixel.
    pub channels: usize,
}

impl ImageShape {
    /// A shape from its parts.
    pub fn new(width: usize, height: usize, channels: usize) -> ImageShape {
        ImageShape {
            width,
            height,
            channels,
        }
    }
    /// Values in a row.
    pub fn row_len(&self) -> usize {
        self.width * self.channels
    }
    /// Values in the image.
    pub fn len(&self) -> usize {
        self.row_len() * self.height
    }
}

/// An in-memory image of linear values, row-major.
#[derive(Clone, Copy, Debug)]
pub struct ImageRef<'a> {
    /// Its size.
    pub shape: ImageShape,
    /// `shape.len()` values.
    pub data: &'a [f32],
}

impl<'a> ImageRef<'a> {
    /// Checks that `data` has `shape.len()` values.
    pub fn new(shape: ImageShape, data: &'a [f32]) -> Result<ImageRef<'a>> {
        if data.len() != shape.len() {
            bail!(
                "image data has {} values, expected {}·{}·{}",
                data.len(),
                shape.width,
                shape.height,
                shape.channels
            );
        }
        Ok(ImageRef { shape, data })
    }
}

/// How radiance maps to the display's white.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Exposure {
    /// The largest value in the image is white (the paper's fig. 13).
    Maximum,
    /// This radiance (per unit normal irradiance) is white.
    White(f64),
}

impl Exposure {
    /// Parses `max` or a positive radiance.
    pub fn parse(text: &str) -> Result<Exposure> {
        let t = text.trim();
        if t.eq_ignore_ascii_case("max") || t.eq_ignore_ascii_case("maximum") {
            return Ok(Exposure::Maximum);
        }
        let v: f64 = t.parse().with_context(|| {
            format!("--exposure must be 'max' or a positive radiance, got '{text}'")
        })?;
        if !(v.is_finite() && v > 0.0) {
            bail!("--exposure must be 'max' or a positive radiance, got {v}");
        }
        Ok(Exposure::White(v))
    }
    /// Whether the image's maximum must be known before encoding.
    pub fn needs_maximum(&self) -> bool {
        matches!(self, Exposure::Maximum)
    }
    /// The radiance shown as white, given the image's largest value.
    pub fn white(&self, maximum: f64) -> f64 {
        match *self {
            Exposure::Maximum if maximum > 0.0 && maximum.is_finite() => maximum,
            Exposure::Maximum => 1.0,
            Exposure::White(w) => w,
        }
    }
}

/// PNG sample depth.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum BitDepth {
    /// 8 bits per sample.
    #[value(name = "8")]
    Eight,
    /// 16 bits per sample.
    #[value(name = "16")]
    Sixteen,
}

/// The image file formats, chosen by the output file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// `.png`: sRGB, 8 or 16 bits.
    Png,
    /// `.exr`: linear 32-bit float radiance.
    Exr,
}

impl ImageFormat {
    /// The format of `path` from its extension (`.png` or `.exr`, any case).
    pub fn of(path: &Path) -> Result<ImageFormat> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("png") => Ok(ImageFormat::Png),
            Some("exr") => Ok(ImageFormat::Exr),
            _ => bail!("-o must name a .png or .exr file, got '{}'", path.display()),
        }
    }
}

/// Linear → sRGB-encoded lookup over `[0, 1]` in 2²⁰ steps (error below one 16-bit level).
struct SrgbTable {
    table: Vec<u16>,
    max: f32,
}

const SRGB_TABLE_BITS: u32 = 20;

impl SrgbTable {
    fn new(depth: BitDepth) -> SrgbTable {
        let n = 1usize << SRGB_TABLE_BITS;
        let max = match depth {
            BitDepth::Eight => 255.0,
            BitDepth::Sixteen => 65535.0,
        };
        let table = (0..=n)
            .into_par_iter()
            .map(|k| (linear_to_srgb(k as f64 / n as f64) * max).round() as u16)
            .collect();
        SrgbTable {
            table,
            max: n as f32,
        }
    }
    #[inline]
    fn encode(&self, linear: f32) -> u16 {
        // NaN maps to 0 through the saturating cast
        let k = (linear.clamp(0.0, 1.0) * self.max + 0.5) as usize;
        self.table[k]
    }
}

/// Converts rows of linear values to PNG sample bytes (big-endian for 16 bits), scaled by 1/white.
fn encode_png_rows(data: &[f32], white: f64, depth: BitDepth, table: &SrgbTable) -> Vec<u8> {
    let scale = (1.0 / white) as f32;
    let bytes = match depth {
        BitDepth::Eight => 1,
        BitDepth::Sixteen => 2,
    };
    let mut out = vec![0u8; data.len() * bytes];
    out.par_chunks_mut(bytes * 4096)
        .zip(data.par_chunks(4096))
        .for_each(|(o, d)| match depth {
            BitDepth::Eight => {
                for (b, &v) in o.iter_mut().zip(d) {
                    *b = table.encode(v * scale) as u8;
                }
            }
            BitDepth::Sixteen => {
                for (b, &v) in o.chunks_exact_mut(2).zip(d) {
                    b.copy_from_slice(&table.encode(v * scale).to_be_bytes());
                }
            }
        });
    out
}

fn check_image(shape: ImageShape) -> Result<()> {
    let ImageShape {
        width,
        height,
        channels,
    } = shape;
    if width == 0 || height == 0 || width > u32::MAX as usize || height > u32::MAX as usize {
        bail!("image size {width}x{height} is out of range");
    }
    if channels != 1 && channels != 3 {
        bail!("images have 1 or 3 channels, got {channels}");
    }
    Ok(())
}

/// Writes a PNG of `shape` (1 grey or 3 RGB linear values per pixel), pulling `band_rows` rows at
/// a time from `produce(y0, rows)` so that the whole image never sits in memory. Radiance `white`
/// is white.
pub fn write_png_streamed(
    path: &Path,
    shape: ImageShape,
    depth: BitDepth,
    white: f64,
    band_rows: usize,
    produce: impl FnMut(usize, usize) -> Result<Vec<f32>>,
) -> Result<()> {
    check_image(shape)?;
    write_with(path, |w| {
        encode_png_streamed(w, shape, depth, white, band_rows, produce)
            .with_context(|| format!("cannot write {}", path.display()))
    })
}

/// Encodes a PNG into `w` as [`write_png_streamed`] writes it into a file.
pub fn encode_png_streamed(
    w: &mut dyn Write,
    shape: ImageShape,
    depth: BitDepth,
    white: f64,
    band_rows: usize,
    mut produce: impl FnMut(usize, usize) -> Result<Vec<f32>>,
) -> Result<()> {
    check_image(shape)?;
    let (width, height) = (shape.width, shape.height);
    let table = SrgbTable::new(depth);
    let band_rows = band_rows.max(1);
    {
        let mut encoder = png::Encoder::new(w, width as u32, height as u32);
        encoder.set_color(if shape.channels == 1 {
            png::ColorType::Grayscale
        } else {
            png::ColorType::Rgb
        });
        encoder.set_depth(match depth {
            BitDepth::Eight => png::BitDepth::Eight,
            BitDepth::Sixteen => png::BitDepth::Sixteen,
        });
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        encoder.set_compression(png::Compression::Fast);
        let mut writer = encoder.write_header().context("PNG encoding")?;
        let mut stream = writer
            .stream_writer_with_size(1 << 20)
            .context("PNG encoding")?;
        let mut y = 0;
        while y < height {
            let rows = band_rows.min(height - y);
            let data = produce(y, rows)?;
            if data.len() != rows * shape.row_len() {
                bail!(
                    "internal error: band of {} values for {rows} rows",
                    data.len()
                );
            }
            stream
                .write_all(&encode_png_rows(&data, white, depth, &table))
                .context("PNG encoding")?;
            y += rows;
        }
        stream.finish().context("PNG encoding")?;
        writer.finish().context("PNG encoding")?;
        Ok(())
    }
}

/// Encodes an in-memory image as PNG into `w` (radiance `white` is white).
pub fn encode_png(
    w: &mut dyn Write,
    image: ImageRef<'_>,
    white: f64,
    depth: BitDepth,
) -> Result<()> {
    let row = image.shape.row_len();
    encode_png_streamed(w, image.shape, depth, white, 256, |y, rows| {
        Ok(image.data[y * row..(y + rows) * row].to_vec())
    })
}

/// Rows per OpenEXR block with ZIP16 compression.
pub const EXR_BLOCK_ROWS: usize = 16;

/// Writes an OpenEXR file of `width × height` pixels with the named `f32` channels (e.g. `["Y"]`,
/// `["R", "G", "B"]`, `["R", "G", "B", "single.R", …]`), pulling `band_rows` rows at a time (rounded
/// up to a multiple of 16) from `produce(y0, rows)`, which returns the channels interleaved per pixel
/// in the order given. ZIP compression in 16-row blocks, blocks compressed in parallel.
pub fn write_exr_streamed(
    path: &Path,
    width: usize,
    height: usize,
    channel_names: &[&str],
    band_rows: usize,
    produce: impl FnMut(usize, usize) -> Result<Vec<f32>>,
) -> Result<()> {
    check_exr(width, height, channel_names)?;
    write_seekable(path, |w| {
        encode_exr_streamed(w, width, height, channel_names, band_rows, produce)
            .with_context(|| format!("cannot write {}", path.display()))
    })
}

fn check_exr(width: usize, height: usize, channel_names: &[&str]) -> Result<()> {
    if width == 0 || height == 0 || width > i32::MAX as usize || height > i32::MAX as usize {
        bail!("image size {width}x{height} is out of range");
    }
    if channel_names.is_empty() {
        bail!("an OpenEXR image needs at least one channel");
    }
    Ok(())
}

/// Encodes an OpenEXR image into `w` as [`write_exr_streamed`] writes it into a file.
pub fn encode_exr_streamed(
    w: &mut dyn WriteSeek,
    width: usize,
    height: usize,
    channel_names: &[&str],
    band_rows: usize,
    mut produce: impl FnMut(usize, usize) -> Result<Vec<f32>>,
) -> Result<()> {
    use exr::block::chunk::Chunk;
    use exr::block::writer::ChunksWriter;
    use exr::block::{BlockIndex, UncompressedBlock};
    use exr::meta::attribute::{ChannelDescription, LineOrder, SampleType};
    use exr::meta::header::Header;
    use exr::meta::BlockDescription;
    use exr::prelude::{Compression, Vec2};

    check_exr(width, height, channel_names)?;
    let nc = channel_names.len();
    // OpenEXR stores channels sorted by name
    let mut order: Vec<usize> = (0..nc).collect();
    order.sort_by(|&a, &b| channel_names[a].cmp(channel_names[b]));
    let channels = order
        .iter()
        .map(|&k| ChannelDescription::new(channel_names[k], SampleType::F32, true))
        .collect();
    let header = Header::new("radiance".into(), (width, height), channels).with_encoding(
        Compression::ZIP16,
        BlockDescription::ScanLines,
        LineOrder::Increasing,
    );
    let band_rows = band_rows.max(1).div_ceil(EXR_BLOCK_ROWS) * EXR_BLOCK_ROWS;
    let mut failure: Option<anyhow::Error> = None;
    {
        let result = exr::block::write(w, smallvec_of(header), true, |meta, writer| {
            let headers = &meta.headers;
            let mut block_index = 0usize;
            let mut y = 0;
            while y < height {
                let rows = band_rows.min(height - y);
                let data = match produce(y, rows) {
                    Ok(d) if d.len() == rows * width * nc => d,
                    Ok(d) => {
                        failure = Some(anyhow::anyhow!(
                            "internal error: band of {} values for {rows} rows",
                            d.len()
                        ));
                        return Err(exr::error::Error::Aborted);
                    }
                    Err(e) => {
                        failure = Some(e);
                        return Err(exr::error::Error::Aborted);
                    }
                };
                let blocks: Vec<(usize, usize)> = (0..rows)
                    .step_by(EXR_BLOCK_ROWS)
                    .map(|r| (r, EXR_BLOCK_ROWS.min(rows - r)))
                    .collect();
                let chunks: Vec<exr::error::Result<Chunk>> = blocks
                    .par_iter()
                    .map(|&(r0, lines)| {
                        // per line, per channel (sorted), the row's samples, native endian
                        let mut bytes = Vec::with_capacity(lines * width * nc * 4);
                        for line in r0..r0 + lines {
                            let row = &data[line * width * nc..(line + 1) * width * nc];
                            for &ch in &order {
                                for x in 0..width {
                                    bytes.extend_from_slice(&row[x * nc + ch].to_ne_bytes());
                                }
                            }
                        }
                        UncompressedBlock {
                            index: BlockIndex {
                                layer: 0,
                                pixel_position: Vec2(0, y + r0),
                                pixel_size: Vec2(width, lines),
                                level: Vec2(0, 0),
                            },
                            data: bytes,
                        }
                        .compress_to_chunk(headers)
                    })
                    .collect();
                for chunk in chunks {
                    writer.write_chunk(block_index, chunk?)?;
                    block_index += 1;
                }
                y += rows;
            }
            Ok(())
        });
        match (result, failure.take()) {
            (_, Some(e)) => Err(e),
            (Err(e), None) => Err(anyhow::anyhow!("OpenEXR encoding: {e}")),
            (Ok(()), None) => Ok(()),
        }
    }
}

fn smallvec_of(header: exr::meta::header::Header) -> exr::meta::Headers {
    let mut headers = exr::meta::Headers::new();
    headers.push(header);
    headers
}

/// Encodes an in-memory image as OpenEXR into `w`; `image.shape.channels`
/// must equal the number of names.
pub fn encode_exr(
    w: &mut dyn WriteSeek,
    image: ImageRef<'_>,
    channel_names: &[&str],
) -> Result<()> {
    if image.shape.channels != channel_names.len() {
        bail!(
            "{} channel names for {} channels",
            channel_names.len(),
            image.shape.channels
        );
    }
    let row = image.shape.row_len();
    encode_exr_streamed(
        w,
        image.shape.width,
        image.shape.height,
        channel_names,
        256,
        |y, rows| Ok(image.data[y * row..(y + rows) * row].to_vec()),
    )
}

/// The channel names of a radiance image: `Y` for grey, `R`, `G`, `B` for colour.
pub fn radiance_channel_names(channels: usize) -> &'static [&'static str] {
    if channels == 1 {
        &["Y"]
    } else {
        &["R", "G", "B"]
    }
}

/// Writes a histogram as CSV: one row per bin, `radiance_lo,radiance_hi,fraction,density,plane,lit,
/// shadowed` (fractions of the counted area; density per radiance unit).
pub fn write_histogram_csv(w: &mut dyn Write, hist: &RadianceHistogram) -> Result<()> {
    writeln!(
        w,
        "radiance_lo,radiance_hi,fraction,density,plane,lit,shadowed"
    )?;
    for k in 0..hist.bins() {
        let (lo, hi) = hist.bin_edges(k);
        let c = hist.class_fractions(k);
        writeln!(
            w,
            "{},{},{},{},{},{},{}",
            lo,
            hi,
            hist.fraction(k),
            hist.density(k),
            c[0],
            c[1],
            c[2]
        )?;
    }
    Ok(())
}

/// A histogram as JSON: `range`, `bins`, `include_plane`, `edges` (bins + 1), `fraction` (of the
/// counted area per bin), per-class fractions `plane`, `lit`, `shadowed`, and the fractions `below`
/// and `above` the range.
pub fn histogram_json(hist: &RadianceHistogram) -> serde_json::Value {
    let n = hist.bins();
    let class = |c: PixelClass| -> Vec<f64> {
        (0..n).map(|k| hist.class_fractions(k)[c.index()]).collect()
    };
    let (below, above) = hist.out_of_range();
    let total = hist.total().max(1) as f64;
    let mut edges: Vec<f64> = (0..n).map(|k| hist.bin_edges(k).0).collect();
    edges.push(hist.range().1);
    serde_json::json!({
        "bins": n,
        "range": [hist.range().0, hist.range().1],
        "include_plane": hist.includes_plane(),
        "edges": edges,
        "fraction": hist.fractions(),
        "plane": class(PixelClass::Plane),
        "lit": class(PixelClass::LitCavity),
        "shadowed": class(PixelClass::ShadowedCavity),
        "below": below.iter().sum::<u64>() as f64 / total,
        "above": above.iter().sum::<u64>() as f64 / total,
    })
}

/// A linear-RGB drawing surface for panels (values in [0, 1], written with white = 1).
#[derive(Clone, Debug)]
pub struct Canvas {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// Linear RGB, row-major.
    pub rgb: Vec<f32>,
}

impl Canvas {
    /// A canvas filled with a linear RGB colour.
    pub fn new(width: usize, height: usize, background: [f32; 3]) -> Canvas {
        let mut rgb = Vec::with_capacity(width * height * 3);
        for _ in 0..width * height {
            rgb.extend_from_slice(&background);
        }
        Canvas { width, height, rgb }
    }
    /// Fills the rectangle `[x, x + w) × [y, y + h)` (clipped).
    pub fn fill_rect(&mut self, x: usize, y: usize, w: usize, h: usize, colour: [f32; 3]) {
        for yy in y..(y + h).min(self.height) {
            for xx in x..(x + w).min(self.width) {
                let k = (yy * self.width + xx) * 3;
                self.rgb[k..k + 3].copy_from_slice(&colour);
            }
        }
    }
    /// Copies an image at `(x, y)`, multiplied by `scale` (grey is replicated to RGB; clipped to
    /// the canvas).
    pub fn blit(&mut self, x: usize, y: usize, image: ImageRef<'_>, scale: f32) {
        let ImageShape {
            width,
            height,
            channels,
        } = image.shape;
        for yy in 0..height.min(self.height.saturating_sub(y)) {
            for xx in 0..width.min(self.width.saturating_sub(x)) {
                let s = (yy * width + xx) * channels;
                let d = ((y + yy) * self.width + x + xx) * 3;
                for c in 0..3 {
                    let v = image.data[s + if channels == 1 { 0 } else { c }];
                    self.rgb[d + c] = v * scale;
                }
            }
        }
    }
    /// Draws a histogram as a bar chart in the box `[x, x + w) × [y, y + h)`: white background,
    /// black axes, bars stacked by class (shadowed cavity near black, lit cavity blue-grey, plane tan).
    /// Heights are relative to the tallest bin of the lit cavity (the broad single-scattering mode),
    /// or of all classes when nothing is lit; taller bars (the narrow shadowed and plane spikes) are
    /// clipped and capped in red. A thin red line marks `marker` (e.g. the plane radiance) when it lies
    /// in the range.
    pub fn draw_histogram(
        &mut self,
        x: usize,
        y: usize,
        w: usize,
        h: usize,
        hist: &RadianceHistogram,
        marker: Option<f64>,
    ) {
        const SHADOWED: [f32; 3] = [0.02, 0.02, 0.03];
        const LIT: [f32; 3] = [0.35, 0.45, 0.65];
        const PLANE: [f32; 3] = [0.75, 0.55, 0.3];
        const AXIS: [f32; 3] = [0.0, 0.0, 0.0];
        const MARK: [f32; 3] = [0.9, 0.35, 0.35];
        const CLIP: [f32; 3] = [0.8, 0.0, 0.0];
        if w < 12 || h < 12 {
            return;
        }
        self.fill_rect(x, y, w, h, [1.0; 3]);
        let (left, top, bottom) = (x + 3, y + 4, y + h - 3);
        let plot_w = w - 6;
        let plot_h = bottom - top;
        let n = hist.bins();
        let (lo, hi) = hist.range();
        if let Some(m) = marker {
            if m >= lo && m <= hi {
                let mx = left + 1 + (((m - lo) / (hi - lo)) * (plot_w - 2) as f64) as usize;
                self.fill_rect(mx, top, 1, plot_h, MARK);
            }
        }
        let lit_tallest = (0..n)
            .map(|k| hist.class_fractions(k)[1])
            .fold(0.0, f64::max);
        let tallest = if lit_tallest > 0.0 {
            lit_tallest
        } else {
            (0..n).map(|k| hist.fraction(k)).fold(0.0, f64::max)
        };
        if tallest > 0.0 {
            for k in 0..n {
                let x0 = left + 1 + k * (plot_w - 1) / n;
                let x1 = (left + 1 + (k + 1) * (plot_w - 1) / n).max(x0 + 1);
                let c = hist.class_fractions(k);
                // stacked from the bottom: shadowed, lit, plane
                let mut bar_top = bottom;
                let mut clipped = false;
                for (share, colour) in [(c[2], SHADOWED), (c[1], LIT), (c[0], PLANE)] {
                    let want = ((share / tallest) * plot_h as f64).round() as usize;
                    let bar = want.min(bar_top - top);
                    clipped |= bar < want;
                    if bar > 0 {
                        self.fill_rect(x0, bar_top - bar, x1 - x0, bar, colour);
                        bar_top -= bar;
                    }
                }
                if clipped {
                    self.fill_rect(x0, top - 3, x1 - x0, 3, CLIP);
                }
            }
        }
        // axes
        self.fill_rect(left, bottom, plot_w, 1, AXIS);
        self.fill_rect(left, top, 1, bottom - top, AXIS);
    }
    /// Encodes the canvas as PNG into `w` with white = 1.
    pub fn encode_png(&self, w: &mut dyn Write, depth: BitDepth) -> Result<()> {
        let shape = ImageShape::new(self.width, self.height, 3);
        encode_png(w, ImageRef::new(shape, &self.rgb)?, 1.0, depth)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_table_matches_transfer_function() {
        let t8 = SrgbTable::new(BitDepth::Eight);
        let t16 = SrgbTable::new(BitDepth::Sixteen);
        for k in 0..=1000 {
            let v = k as f64 / 1000.0;
            let e = linear_to_srgb(v);
            assert!((t8.encode(v as f32) as f64 - e * 255.0).abs() <= 0.51);
            assert!((t16.encode(v as f32) as f64 - e * 65535.0).abs() <= 1.5);
        }
        assert_eq!(t8.encode(-1.0), 0);
        assert_eq!(t8.encode(2.0), 255);
        assert_eq!(t8.encode(f32::NAN), 0);
    }

    #[test]
    fn exposure_parsing() {
        assert_eq!(Exposure::parse("max").unwrap(), Exposure::Maximum);
        assert_eq!(Exposure::parse("0.5").unwrap(), Exposure::White(0.5));
        assert!(Exposure::parse("-1").is_err());
        assert!(Exposure::parse("bright").is_err());
        assert_eq!(Exposure::Maximum.white(0.0), 1.0);
    }
}

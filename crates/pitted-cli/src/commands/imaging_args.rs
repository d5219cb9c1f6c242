//! The options the imaging commands share (`texton`, `texton-grid`, `histogram`, `texture`):
//! the look (albedo, directions, sampling, projection), the image output, the pit layout and the
//! histogram, with their parsers. The commands import from here, never from one another.

use super::common::{parse_weighted, DirectionArgs};
use crate::images::{BitDepth, ImageFormat};
use anyhow::{bail, Context, Result};
use pitted::imaging::{
    texture_domain, Albedo, DiameterDistribution, HistogramSpec, Layout, LayoutKind, LayoutSpec,
    PixelRect, Projection, Scene, SpectralAlbedo, TextureRenderer, TextureSettings,
};
use pitted::{ApertureDistribution, Direction};
use std::path::PathBuf;

/// How image coordinates map onto the surface.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProjectionArg {
    /// As the viewer sees it: the plane foreshortened by cos θo, pits as ellipses.
    View,
    /// Rectified: image coordinates are surface coordinates (a texture map).
    Plane,
}

impl From<ProjectionArg> for Projection {
    fn from(p: ProjectionArg) -> Projection {
        match p {
            ProjectionArg::View => Projection::View,
            ProjectionArg::Plane => Projection::Plane,
        }
    }
}

/// Where the samples of a pixel lie within its strata.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SamplingArg {
    /// At the strata centres (deterministic, mirror symmetric).
    Centred,
    /// Jittered within the strata, seeded by --seed (less aliasing).
    Jittered,
}

/// The look shared by the imaging commands: albedo, directions, sampling and projection.
#[derive(clap::Args, Clone, Debug)]
pub struct LookArgs {
    /// Micro-scale albedo: one value ρ in [0, 1] (grey image), or linear-sRGB "R,G,B" (colour).
    #[arg(long, default_value = "1")]
    pub albedo: String,
    /// Albedo spectrum instead of --albedo: "NM:ALBEDO,..." (e.g. "450:0.2,550:0.5,650:0.9") or a
    /// CSV file of wavelength_nm,albedo rows; rendered spectrally under D65, shown in linear sRGB.
    #[arg(long, value_name = "SPECTRUM")]
    pub albedo_spectrum: Option<String>,
    #[command(flatten)]
    pub directions: DirectionArgs,
    /// Projection: view (as seen from the viewer) or plane (rectified texture map).
    #[arg(long, value_enum, default_value_t = ProjectionArg::View)]
    pub projection: ProjectionArg,
    /// Samples per pixel, a perfect square (1, 4, 9, 16, …, 1024) [default: 16 for textons, 4 for
    /// textures].
    #[arg(long)]
    pub spp: Option<u32>,
    /// Sample placement within each pixel's strata [default: centred for textons, jittered for
    /// textures].
    #[arg(long, value_enum)]
    pub sampling: Option<SamplingArg>,
    #[command(flatten)]
    pub walls: super::wall_args::ImageWallArgs,
}

impl LookArgs {
    /// The albedo from --albedo or --albedo-spectrum.
    pub fn albedo(&self) -> Result<Albedo> {
        if let Some(spec) = &self.albedo_spectrum {
            return Ok(Albedo::Spectral(parse_spectrum(spec)?));
        }
        parse_albedo(&self.albedo)
    }
    /// The scene (directions default to the normal, 0°), with glossy walls whose interreflection
    /// paths are seeded by `seed` when --specular is positive.
    pub fn scene(&self, seed: u64) -> Result<Scene> {
        let (i, e) = self.directions.directions(Some(0.0))?;
        let scene = Scene::new(i, e, self.albedo()?);
        Ok(match self.walls.walls(seed)? {
            Some(w) => scene.with_walls(w),
            None => scene,
        })
    }
    /// Samples per pixel, or the command's default.
    pub fn spp_or(&self, default: u32) -> u32 {
        self.spp.unwrap_or(default)
    }
    /// The jitter seed: `None` for centred samples.
    pub fn jitter(&self, default: SamplingArg, seed: u64) -> Option<u64> {
        match self.sampling.unwrap_or(default) {
            SamplingArg::Centred => None,
            SamplingArg::Jittered => Some(seed),
        }
    }
}

/// Parses "ρ" or "R,G,B".
pub fn parse_albedo(text: &str) -> Result<Albedo> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let value = |s: &str| -> Result<f64> {
        s.parse::<f64>()
            .with_context(|| format!("--albedo must be a number or R,G,B, got '{text}'"))
    };
    let albedo = match parts.as_slice() {
        [a] => Albedo::Grey(value(a)?),
        [r, g, b] => Albedo::Rgb([value(r)?, value(g)?, value(b)?]),
        _ => bail!("--albedo must be one value or three (R,G,B), got '{text}'"),
    };
    albedo.validate()?;
    Ok(albedo)
}

/// Parses "NM:ALBEDO,..." or reads a CSV file of `wavelength_nm,albedo` rows (a header row and
/// lines starting with # are skipped).
pub fn parse_spectrum(text: &str) -> Result<SpectralAlbedo> {
    let owned;
    let (body, separator, source) = if text.contains(':') {
        (text, ',', "--albedo-spectrum")
    } else {
        owned = std::fs::read_to_string(text)
            .with_context(|| format!("--albedo-spectrum: cannot read '{text}'"))?;
        (owned.as_str(), '\n', text)
    };
    let mut points = Vec::new();
    for item in body.split(separator) {
        let item = item.trim();
        if item.is_empty() || item.starts_with('#') {
            continue;
        }
        let (w, a) = item
            .split_once(if separator == ',' { ':' } else { ',' })
            .with_context(|| format!("{source}: '{item}' is not WAVELENGTH:ALBEDO"))?;
        let (w, a) = (w.trim(), a.trim());
        match (w.parse::<f64>(), a.parse::<f64>()) {
            (Ok(w), Ok(a)) => points.push((w, a)),
            // a CSV header
            _ if separator == '\n' && points.is_empty() => continue,
            _ => bail!("{source}: '{item}' is not a pair of numbers"),
        }
    }
    Ok(SpectralAlbedo::new(points)?)
}

/// Parses "N" (square) or "WxH".
pub fn parse_size(text: &str) -> Result<(usize, usize)> {
    let t = text.trim().to_ascii_lowercase();
    let parse = |s: &str| -> Result<usize> {
        s.trim()
            .parse::<usize>()
            .with_context(|| format!("--size must be N or WxH in pixels, got '{text}'"))
    };
    let (w, h) = match t.split_once('x') {
        Some((w, h)) => (parse(w)?, parse(h)?),
        None => {
            let n = parse(&t)?;
            (n, n)
        }
    };
    if w == 0 || h == 0 {
        bail!("--size must be at least 1x1 pixel, got '{text}'");
    }
    Ok((w, h))
}

/// Output image options shared by `texton` and `texture`.
#[derive(clap::Args, Clone, Debug)]
pub struct ImageOutputArgs {
    /// Output image: FILE.png (sRGB, 8 or 16 bits) or FILE.exr (linear float radiance).
    /// Written completely or not at all.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Exposure: "max" (the largest pixel value is white, as in the paper's fig. 13) or the
    /// radiance shown as white (per unit normal irradiance).
    #[arg(long, default_value = "max")]
    pub exposure: String,
    /// PNG bits per sample.
    #[arg(long, value_enum, default_value_t = BitDepth::Eight)]
    pub bit_depth: BitDepth,
    /// Print statistics as one JSON object on stdout (mean_radiance, model_radiance, coverage,
    /// histogram, …).
    #[arg(long)]
    pub stats: bool,
}

impl ImageOutputArgs {
    /// The format of -o, checked before any work.
    pub fn format(&self) -> Result<Option<ImageFormat>> {
        match &self.output {
            None if !self.stats => bail!("nothing to do: give -o FILE.png|FILE.exr or --stats"),
            None => Ok(None),
            Some(p) => Ok(Some(ImageFormat::of(p)?)),
        }
    }
}

/// The incident and exitant directions of a paper geometry `(α, β, ε)` in degrees.
pub fn paper_directions(alpha: f64, beta: f64, epsilon: f64) -> Result<(Direction, Direction)> {
    Ok((
        super::common::incident(alpha, 0.0)?,
        super::common::exitant(beta, epsilon)?,
    ))
}

/// How pits are laid out.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayoutArg {
    /// Random sequential adsorption (jams near coverage 0.547 for equal pits).
    Rsa,
    /// Hexagonal packing (up to coverage 0.9069 for equal pits).
    Hex,
    /// Poisson-disk blue noise.
    Poisson,
}

impl From<LayoutArg> for LayoutKind {
    fn from(l: LayoutArg) -> LayoutKind {
        match l {
            LayoutArg::Rsa => LayoutKind::RandomSequentialAdsorption,
            LayoutArg::Hex => LayoutKind::Hexagonal,
            LayoutArg::Poisson => LayoutKind::PoissonDisk,
        }
    }
}

/// The pits: layout, coverage, diameters and apertures.
#[derive(clap::Args, Clone, Debug)]
pub struct LayoutArgs {
    /// Pit aperture Ψ in degrees, in (0, 90]; 90 is the hemispherical pit.
    #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
    pub aperture: f64,
    /// A weighted list of apertures instead of one: "APERTURE:WEIGHT,..." in degrees, drawn per
    /// pit with these probabilities (so weighted by orifice area), e.g. "30:1,60:2,90:1".
    #[arg(long, conflicts_with = "aperture_range")]
    pub apertures: Option<String>,
    /// Apertures drawn uniformly from "MIN:MAX" degrees (256 levels).
    #[arg(long, value_name = "MIN:MAX")]
    pub aperture_range: Option<String>,
    /// How pits are laid out.
    #[arg(long, value_enum, default_value_t = LayoutArg::Rsa)]
    pub layout: LayoutArg,
    /// Fraction of the surface covered by pit orifices, in [0, 1).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub coverage: f64,
    /// Orifice diameter in pixels: "D", uniform "MIN:MAX", or log-normal "lognormal:MEDIAN:SIGMA"
    /// (σ of ln d, truncated at ±3σ).
    #[arg(long, default_value = "16")]
    pub diameter: String,
    /// Random seed of the layout (and of the jittered sampling).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl LayoutArgs {
    /// The aperture distribution (radians).
    pub fn apertures(&self) -> Result<ApertureDistribution> {
        Ok(if let Some(list) = &self.apertures {
            ApertureDistribution::Weighted(parse_weighted(list)?)
        } else if let Some(range) = &self.aperture_range {
            let (lo, hi) = parse_pair(range, "--aperture-range")?;
            ApertureDistribution::uniform(lo.to_radians(), hi.to_radians())
        } else {
            ApertureDistribution::Single(self.aperture.to_radians())
        })
    }
    /// The diameter distribution.
    pub fn diameters(&self) -> Result<DiameterDistribution> {
        let t = self.diameter.trim();
        let number = |s: &str| -> Result<f64> {
            s.trim().parse::<f64>().with_context(|| {
                format!("--diameter must be D, MIN:MAX or lognormal:MEDIAN:SIGMA, got '{t}'")
            })
        };
        let parts: Vec<&str> = t.split(':').collect();
        let d = match parts.as_slice() {
            [d] => DiameterDistribution::Fixed(number(d)?),
            [lo, hi] => DiameterDistribution::Uniform {
                min: number(lo)?,
                max: number(hi)?,
            },
            [kind, m, s] if kind.eq_ignore_ascii_case("lognormal") => {
                DiameterDistribution::LogNormal {
                    median: number(m)?,
                    sigma: number(s)?,
                }
            }
            _ => bail!("--diameter must be D, MIN:MAX or lognormal:MEDIAN:SIGMA, got '{t}'"),
        };
        d.validate()?;
        Ok(d)
    }
}

fn parse_pair(text: &str, name: &str) -> Result<(f64, f64)> {
    let (a, b) = text
        .split_once(':')
        .with_context(|| format!("{name} must be MIN:MAX, got '{text}'"))?;
    let a: f64 = a
        .trim()
        .parse()
        .with_context(|| format!("{name}: '{a}' is not a number"))?;
    let b: f64 = b
        .trim()
        .parse()
        .with_context(|| format!("{name}: '{b}' is not a number"))?;
    Ok((a, b))
}

/// Parses a region "WxH+X+Y" (pixels).
pub fn parse_region(text: &str) -> Result<PixelRect> {
    let bad = || format!("--region must be WxH+X+Y in pixels, got '{text}'");
    let (size, offset) = text.split_once('+').with_context(bad)?;
    let (x, y) = offset.split_once('+').with_context(bad)?;
    let (w, h) = parse_size(size).with_context(bad)?;
    let x: usize = x.trim().parse().with_context(bad)?;
    let y: usize = y.trim().parse().with_context(bad)?;
    Ok(PixelRect::new(x, y, w, h))
}

/// Whether the plane between the pits is counted.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneArg {
    /// Count plane samples (a spike at ρ/π cos θi).
    Include,
    /// Count the cavity only (the paper's fig. 14).
    Exclude,
}

/// Histogram options shared by the imaging commands.
#[derive(clap::Args, Clone, Debug)]
pub struct HistogramArgs {
    /// Number of histogram bins.
    #[arg(long, default_value_t = 64)]
    pub bins: usize,
    /// Histogram radiance range "LO:HI" (per unit normal irradiance) [default: 0 to the largest
    /// sample].
    #[arg(long, value_name = "LO:HI")]
    pub range: Option<String>,
    /// Count the plane between the pits [default: exclude for textons, include for textures].
    #[arg(long, value_enum)]
    pub plane: Option<PlaneArg>,
}

impl HistogramArgs {
    /// The validated spec; `include_plane_default` applies when --plane is absent.
    pub fn spec(&self, include_plane_default: bool) -> Result<HistogramSpec> {
        let range = match &self.range {
            None => None,
            Some(text) => {
                let (lo, hi) = text
                    .split_once(':')
                    .with_context(|| format!("--range must be LO:HI, got '{text}'"))?;
                let lo: f64 = lo
                    .trim()
                    .parse()
                    .with_context(|| format!("--range: '{lo}' is not a number"))?;
                let hi: f64 = hi
                    .trim()
                    .parse()
                    .with_context(|| format!("--range: '{hi}' is not a number"))?;
                Some((lo, hi))
            }
        };
        let spec = HistogramSpec {
            bins: self.bins,
            range,
            include_plane: match self.plane {
                None => include_plane_default,
                Some(p) => p == PlaneArg::Include,
            },
        };
        spec.validate()?;
        Ok(spec)
    }
}

/// The layout and renderer of `pitted texture` (and of `histogram --texture`) for a look, layout options and size "WxH": the layout fills the
/// texture's periodic patch ([`texture_domain`]), so the texture tiles.
pub fn texture_renderer(
    look: &LookArgs,
    layout: &LayoutArgs,
    size: &str,
) -> Result<(TextureRenderer, Layout)> {
    let (width, height) = parse_size(size)?;
    let scene = look.scene(layout.seed)?;
    let projection = look.projection.into();
    let settings = TextureSettings {
        width,
        height,
        samples_per_pixel: look.spp_or(4),
        projection,
        jitter_seed: look.jitter(SamplingArg::Jittered, layout.seed),
    };
    let (dw, dh) = texture_domain(width, height, projection, &scene.exitant)?;
    let spec = LayoutSpec {
        kind: layout.layout.into(),
        width: dw,
        height: dh,
        coverage: layout.coverage,
        diameters: layout.diameters()?,
        apertures: layout.apertures()?,
        seed: layout.seed,
    };
    let pits = Layout::generate(&spec)?;
    let renderer = TextureRenderer::new(&pits, &scene, &settings)?;
    Ok((renderer, pits))
}

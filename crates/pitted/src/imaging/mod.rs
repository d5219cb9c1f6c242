//! What a pitted surface looks like (MATH.md §5; paper §4.2, figs. 13–14): textons (the image of one
//! pit), area-weighted radiance histograms, layouts of many pits, and textures rendered from them.
//!
//! # Image geometry
//!
//! Images are orthographic. The camera looks along `−e`; its horizontal image axis is the horizontal
//! direction `h = (−sin φo, cos φo, 0)` and its vertical image axis points away from the viewer, so
//! the viewer's side of the surface is at the bottom of the image. The mega-scale plane is described
//! in the *image-aligned plane frame* `(h, −a, n)` with `a = (cos φo, sin φo, 0)`: a plane point
//! `(x, y)` of that frame is at `x h − y a`. In this frame the viewer is at
//! `e = (0, −sin θo, cos θo)` and the source at `i = (sin θi sin(φi − φo), −sin θi cos(φi − φo), cos θi)`;
//! only `Δφ = φo − φi` matters (MATH.md §1). Two projections map image points to the plane:
//!
//! - [`Projection::View`]: what the viewer sees. An image point at height `t` shows the plane point
//!   where its viewing ray crosses z = 0, `y = t / cos θo` (the plane is foreshortened vertically and
//!   the pits appear as ellipses). Needs θo < 90°.
//! - [`Projection::Plane`]: rectified. Image coordinates are plane coordinates (a texture map); each
//!   plane point still shows what the viewing ray that enters the surface there hits.
//!
//! Per sample: find the orifice that contains the plane point (pits never overlap, and a cavity lies
//! inside the cylinder above its orifice, so no other pit can intervene); outside every orifice the
//! radiance is `ρ/π · cos θi`; inside, the ray hits the cavity wall at normal `m` and the radiance is
//! `(ρ/π) ((m·i) [lit] + H_diff)` (MATH.md §2, paper eqs. 11–12). Radiances are per unit normal
//! irradiance (`H⊥ = 1`), in W·m⁻²·sr⁻¹ per W·m⁻².
//!
//! Pixels are supersampled on a stratified `k × k` grid (optionally jittered, by a seeded hash of the
//! pixel and stratum, so results do not depend on threads or tiling). Every sample of an image covers
//! the same image area, so histograms of samples are area-weighted.

// One path per public item: the submodules are private and everything public in them is here,
// `pitted::imaging::X` (normal_histogram, whose one type is not re-exported, stays a public module).
mod colour;
mod glossy;
mod histogram;
mod layout;
pub mod normal_histogram;
pub(crate) mod shading;
mod texton;
mod texture;

pub use colour::{
    cie_1931_xyz, d65, d65_white_xyz, linear_to_srgb, srgb8, srgb_to_linear, table_wavelength,
    viridis, xyz_to_linear_srgb, Albedo, AlbedoChannels, SpectralAlbedo, LUMINANCE_WEIGHTS,
    TABLE_LEN, TABLE_START_NM, TABLE_STEP_NM,
};
pub use glossy::{GlossyWalls, MAX_GLOSSY_PATHS};
pub use histogram::{HistogramSpec, RadianceHistogram, MAX_BINS};
pub use layout::{
    DiameterDistribution, Layout, LayoutKind, LayoutSpec, PlacedPit, LOG_NORMAL_TRUNCATION,
    MAX_PITS, RSA_TRIES_PER_PIT, UNIFORM_APERTURE_LEVELS,
};
pub use texton::{
    paper_fig13_geometry, render_texton, texton_histogram, Texton, TextonRenderer, TextonSettings,
    MAX_TEXTON_PIXELS, MAX_TEXTON_SIDE, PAPER_FIG13_COLUMNS, PAPER_FIG13_ROWS,
};
pub use texture::{
    texture_domain, Band, RenderStats, TextureRenderer, TextureSettings, MAX_TEXTURE_SIDE,
};

use crate::error::Error;
use crate::geometry::Direction;

/// The largest number of samples per pixel (32 × 32 strata).
pub const MAX_SAMPLES_PER_PIXEL: u32 = 1024;

/// How image coordinates map onto the mega-scale plane (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Projection {
    /// Orthographic view from the viewing direction: the plane is foreshortened by cos θo vertically.
    #[default]
    View,
    /// Rectified: image coordinates are plane coordinates.
    Plane,
}

/// What a sample of an image shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PixelClass {
    /// The flat plane between the pits (radiance `ρ/π cos θi`).
    Plane = 0,
    /// A directly lit cavity point (single plus multiple scattering).
    LitCavity = 1,
    /// A cavity point in cast or attached shadow (multiple scattering only: the diffuse radiance).
    ShadowedCavity = 2,
}

impl PixelClass {
    /// All classes, in index order.
    pub const ALL: [PixelClass; 3] = [
        PixelClass::Plane,
        PixelClass::LitCavity,
        PixelClass::ShadowedCavity,
    ];
    /// Index 0, 1, 2 in [`PixelClass::ALL`].
    #[inline]
    pub fn index(self) -> usize {
        self as usize
    }
    /// A short lower-case name (`plane`, `lit`, `shadowed`).
    pub fn name(self) -> &'static str {
        match self {
            PixelClass::Plane => "plane",
            PixelClass::LitCavity => "lit",
            PixelClass::ShadowedCavity => "shadowed",
        }
    }
}

/// A rectangle of pixels: columns `x .. x + width`, rows `y .. y + height` (row 0 at the top).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// First column.
    pub x: usize,
    /// First row.
    pub y: usize,
    /// Number of columns.
    pub width: usize,
    /// Number of rows.
    pub height: usize,
}

impl PixelRect {
    /// The rectangle `(x, y, width, height)`.
    pub fn new(x: usize, y: usize, width: usize, height: usize) -> PixelRect {
        PixelRect {
            x,
            y,
            width,
            height,
        }
    }
    /// Number of pixels.
    pub fn area(&self) -> usize {
        self.width * self.height
    }
    /// Checks that the rectangle is non-empty and inside a `width × height` image.
    pub fn check_inside(&self, width: usize, height: usize) -> Result<(), Error> {
        if self.width == 0 || self.height == 0 {
            return Err(Error::invalid(
                "region",
                "must be at least one pixel wide and high",
            ));
        }
        let fits = |start: usize, len: usize, limit: usize| {
            start.checked_add(len).is_some_and(|end| end <= limit)
        };
        if !fits(self.x, self.width, width) || !fits(self.y, self.height, height) {
            return Err(Error::invalid(
                "region",
                format!(
                    "{}x{}+{}+{} must lie inside the {width}x{height} image",
                    self.width, self.height, self.x, self.y
                ),
            ));
        }
        Ok(())
    }
}

/// The light and view directions and the albedo of what is rendered.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Direction towards the source.
    pub incident: Direction,
    /// Direction towards the viewer.
    pub exitant: Direction,
    /// Micro-scale albedo (grey, RGB or spectral).
    pub albedo: Albedo,
    /// Glossy walls (MATH.md §8; `None` or s = 0: the paper's matte walls).
    pub walls: Option<GlossyWalls>,
}

impl Scene {
    /// A scene from its parts (validated when rendered).
    pub fn new(incident: Direction, exitant: Direction, albedo: Albedo) -> Scene {
        Scene {
            incident,
            exitant,
            albedo,
            walls: None,
        }
    }
    /// The same scene with glossy walls (and plane between the pits).
    pub fn with_walls(mut self, walls: GlossyWalls) -> Scene {
        self.walls = Some(walls);
        self
    }
}

/// Stratified supersampling of a pixel: `per_axis × per_axis` strata, at their centres or jittered.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Strata {
    per_axis: u32,
    inv: f64,
    /// `mix64(seed)` when jittered.
    jitter_key: Option<u64>,
}

impl Strata {
    /// Validates `samples_per_pixel` (a perfect square in [1, 1024]).
    pub(crate) fn new(samples_per_pixel: u32, jitter_seed: Option<u64>) -> Result<Strata, Error> {
        let k = (samples_per_pixel as f64).sqrt().round() as u32;
        if samples_per_pixel == 0
            || samples_per_pixel > MAX_SAMPLES_PER_PIXEL
            || k * k != samples_per_pixel
        {
            return Err(Error::invalid(
                "samples per pixel",
                format!(
                    "must be a perfect square in [1, {MAX_SAMPLES_PER_PIXEL}] (1, 4, 9, 16, …) for \
                     stratified sampling, got {samples_per_pixel}"
                ),
            ));
        }
        Ok(Strata {
            per_axis: k,
            inv: 1.0 / k as f64,
            jitter_key: jitter_seed.map(mix64),
        })
    }
    /// Samples per pixel.
    #[inline]
    pub(crate) fn count(&self) -> u32 {
        self.per_axis * self.per_axis
    }
    /// Strata per axis.
    #[inline]
    pub(crate) fn per_axis(&self) -> u32 {
        self.per_axis
    }
    /// The jitter state of pixel number `pixel` (a hash of the seed and the pixel, so that results
    /// do not depend on the order pixels are rendered in).
    #[inline]
    pub(crate) fn pixel_state(&self, pixel: u64) -> u64 {
        match self.jitter_key {
            None => 0,
            Some(key) => mix64(key ^ pixel),
        }
    }
    /// Offset `(u, v) ∈ [0, 1)²` within the pixel of the next sample, in stratum `(sx, sy)`,
    /// advancing the pixel's jitter `state` (two steps of a 64-bit LCG, high bits).
    #[inline]
    pub(crate) fn offset(&self, state: &mut u64, sx: u32, sy: u32) -> (f64, f64) {
        let (jx, jy) = match self.jitter_key {
            None => (0.5, 0.5),
            Some(_) => {
                const A: u64 = 6_364_136_223_846_793_005;
                const C: u64 = 1_442_695_040_888_963_407;
                const SCALE: f64 = 1.0 / (1u64 << 32) as f64;
                *state = state.wrapping_mul(A).wrapping_add(C);
                let jx = ((*state >> 32) as u32 as i64) as f64 * SCALE;
                *state = state.wrapping_mul(A).wrapping_add(C);
                (jx, ((*state >> 32) as u32 as i64) as f64 * SCALE)
            }
        };
        ((sx as f64 + jx) * self.inv, (sy as f64 + jy) * self.inv)
    }
}

/// SplitMix64 finaliser: a well-mixed 64-bit hash.
#[inline]
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

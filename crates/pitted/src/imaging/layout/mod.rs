//! Layouts of non-overlapping pits on a periodic patch of the mega-scale plane.
//!
//! Three ways to lay out orifice discs (diameters from a distribution, apertures from another, drawn
//! independently per pit, so that the orifice-area-weighted aperture distribution of MATH.md §4 is
//! the drawn one in expectation), up to a requested coverage (the fraction of the patch covered by
//! orifices), seeded and reproducible:
//!
//! - [`LayoutKind::RandomSequentialAdsorption`]: pits are placed one after another at uniformly
//!   random positions, a position being redrawn until the pit overlaps no earlier one. Equal discs jam
//!   near coverage 0.547.
//! - [`LayoutKind::Hexagonal`]: a hexagonal lattice fitted to the periodic patch, spaced for the
//!   requested coverage (up to π/(2√3) ≈ 0.9069 for equal discs), a few random sites left empty to
//!   meet the coverage exactly.
//! - [`LayoutKind::PoissonDisk`]: blue noise: Bridson's maximal Poisson-disk sampling of the centres
//!   with a minimum spacing chosen for the coverage (at least the largest diameter), thinned at
//!   random to the coverage.
//!
//! The patch `[0, width) × [0, height)` is periodic (a torus): a pit near an edge continues across
//! it, so the coverage is exact and textures tile. Coverage stops within half the area of one pit of
//! the requested value; a layout that cannot reach the coverage is an error that states the coverage
//! it reached. Overlap means centre distance below the mean of the two diameters (touching is fine).

// One file per algorithm (rsa, hexagonal, poisson_disk) over the shared overlap grid (grid);
// this file holds the types, the validation and the thinning to the coverage they share.
mod grid;
mod hexagonal;
mod poisson_disk;
mod rsa;

use grid::OverlapGrid;

use crate::error::Error;
use crate::surface::{ApertureDistribution, Surface};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::PI;

/// The largest number of pits in a layout.
pub const MAX_PITS: usize = 50_000_000;
/// Number of equal strata of `[min, max]` whose midpoints are the apertures drawn from a
/// [`ApertureDistribution::Uniform`] (so that a layout has at most this many distinct apertures).
pub const UNIFORM_APERTURE_LEVELS: usize = 256;
/// Random positions tried for one pit before random sequential adsorption gives up.
pub const RSA_TRIES_PER_PIT: usize = 100_000;
/// Log-normal diameters are truncated to `median · e^{±3σ}`.
pub const LOG_NORMAL_TRUNCATION: f64 = 3.0;

/// How pits are laid out (module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayoutKind {
    /// Random sequential adsorption of non-overlapping discs.
    RandomSequentialAdsorption,
    /// Hexagonal packing.
    Hexagonal,
    /// Poisson-disk (blue-noise) layout.
    PoissonDisk,
}

impl LayoutKind {
    /// Short name: `rsa`, `hex`, `poisson`.
    pub fn name(self) -> &'static str {
        match self {
            LayoutKind::RandomSequentialAdsorption => "rsa",
            LayoutKind::Hexagonal => "hex",
            LayoutKind::PoissonDisk => "poisson",
        }
    }
}

/// Distribution of orifice diameters (plane units, e.g. pixels).
#[derive(Clone, Debug, PartialEq)]
pub enum DiameterDistribution {
    /// Every orifice has this diameter.
    Fixed(f64),
    /// Uniform in `[min, max]`.
    Uniform {
        /// Smallest diameter.
        min: f64,
        /// Largest diameter.
        max: f64,
    },
    /// Log-normal: `ln d` normal with median `median` and standard deviation `sigma` (in [0, 2]),
    /// truncated to `median · e^{±3σ}`.
    LogNormal {
        /// Median diameter.
        median: f64,
        /// Standard deviation of `ln d`.
        sigma: f64,
    },
}

impl DiameterDistribution {
    /// Checks the parameters (positive finite diameters, `min ≤ max`, σ in [0, 2]).
    pub fn validate(&self) -> Result<(), Error> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::out_of_range(name, v, "(0, ∞)"))
            }
        };
        match *self {
            DiameterDistribution::Fixed(d) => positive("diameter", d),
            DiameterDistribution::Uniform { min, max } => {
                positive("diameter min", min)?;
                positive("diameter max", max)?;
                if min > max {
                    return Err(Error::invalid(
                        "diameter range",
                        format!("must have min ≤ max, got {min} > {max}"),
                    ));
                }
                Ok(())
            }
            DiameterDistribution::LogNormal { median, sigma } => {
                positive("diameter median", median)?;
                if !(sigma.is_finite() && (0.0..=2.0).contains(&sigma)) {
                    return Err(Error::out_of_range("diameter sigma", sigma, "[0, 2]"));
                }
                Ok(())
            }
        }
    }
    /// Smallest and largest possible diameter.
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            DiameterDistribution::Fixed(d) => (d, d),
            DiameterDistribution::Uniform { min, max } => (min, max),
            DiameterDistribution::LogNormal { median, sigma } => (
                median * (-LOG_NORMAL_TRUNCATION * sigma).exp(),
                median * (LOG_NORMAL_TRUNCATION * sigma).exp(),
            ),
        }
    }
    /// Expected orifice area `E[π d²/4]`.
    pub fn mean_area(&self) -> f64 {
        let mean_d2 = match *self {
            DiameterDistribution::Fixed(d) => d * d,
            DiameterDistribution::Uniform { min, max } => {
                if max > min {
                    (max.powi(3) - min.powi(3)) / (3.0 * (max - min))
                } else {
                    min * min
                }
            }
            DiameterDistribution::LogNormal { median, sigma } => {
                // E[e^{2σZ}] for Z standard normal truncated to [−3, 3], Simpson's rule in z
                let n = 600;
                let h = 2.0 * LOG_NORMAL_TRUNCATION / n as f64;
                let (mut num, mut den) = (0.0, 0.0);
                for k in 0..=n {
                    let z = -LOG_NORMAL_TRUNCATION + k as f64 * h;
                    let w = if k == 0 || k == n {
                        1.0
                    } else if k % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    let g = (-0.5 * z * z).exp();
                    num += w * g * (2.0 * sigma * z).exp();
                    den += w * g;
                }
                median * median * num / den
            }
        };
        PI / 4.0 * mean_d2
    }
    fn sample(&self, rng: &mut Pcg64Mcg) -> f64 {
        match *self {
            DiameterDistribution::Fixed(d) => d,
            DiameterDistribution::Uniform { min, max } => min + (max - min) * rng.random::<f64>(),
            DiameterDistribution::LogNormal { median, sigma } => loop {
                // Box–Muller
                let u1: f64 = 1.0 - rng.random::<f64>();
                let u2: f64 = rng.random::<f64>();
                let z = (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos();
                if z.abs() <= LOG_NORMAL_TRUNCATION {
                    break median * (sigma * z).exp();
                }
            },
        }
    }
}

/// Draws apertures from an [`ApertureDistribution`].
#[derive(Clone, Debug)]
enum ApertureSampler {
    Fixed(f64),
    Weighted {
        values: Vec<f64>,
        cumulative: Vec<f64>,
    },
    Uniform {
        min: f64,
        max: f64,
    },
}

impl ApertureSampler {
    fn new(dist: &ApertureDistribution) -> Result<ApertureSampler, Error> {
        // Validation (aperture ranges, weights) is the surface's.
        let surface = Surface::new(0.5, 0.5, dist.clone())?;
        Ok(match dist {
            ApertureDistribution::Single(_) => {
                ApertureSampler::Fixed(surface.aperture_nodes()[0].0)
            }
            ApertureDistribution::Weighted(_) => {
                let mut acc = 0.0;
                let (values, cumulative) = surface
                    .aperture_nodes()
                    .iter()
                    .map(|&(a, w)| {
                        acc += w;
                        (a, acc)
                    })
                    .unzip();
                ApertureSampler::Weighted { values, cumulative }
            }
            ApertureDistribution::Uniform { min, max, .. } => ApertureSampler::Uniform {
                min: *min,
                max: max.min(std::f64::consts::FRAC_PI_2),
            },
        })
    }
    fn sample(&self, rng: &mut Pcg64Mcg) -> f64 {
        match self {
            ApertureSampler::Fixed(a) => *a,
            ApertureSampler::Weighted { values, cumulative } => {
                let u = rng.random::<f64>() * cumulative[cumulative.len() - 1];
                let k = cumulative
                    .partition_point(|&c| c <= u)
                    .min(values.len() - 1);
                values[k]
            }
            ApertureSampler::Uniform { min, max } => {
                let k = (rng.random::<f64>() * UNIFORM_APERTURE_LEVELS as f64) as usize;
                let k = k.min(UNIFORM_APERTURE_LEVELS - 1);
                min + (k as f64 + 0.5) * (max - min) / UNIFORM_APERTURE_LEVELS as f64
            }
        }
    }
}

/// What a layout should be.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutSpec {
    /// How to lay the pits out.
    pub kind: LayoutKind,
    /// Width of the periodic patch (plane units, e.g. pixels).
    pub width: f64,
    /// Height of the periodic patch.
    pub height: f64,
    /// Requested fraction of the patch covered by orifices, in [0, 1).
    pub coverage: f64,
    /// Orifice diameters (the largest at most half the patch's smaller side).
    pub diameters: DiameterDistribution,
    /// Apertures (radians), drawn per pit.
    pub apertures: ApertureDistribution,
    /// Random seed: the same seed gives the same layout.
    pub seed: u64,
}

/// One pit of a layout: orifice centre, orifice diameter (plane units) and aperture Ψ (radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedPit {
    /// Centre x, in `[0, width)`.
    pub x: f64,
    /// Centre y, in `[0, height)`.
    pub y: f64,
    /// Orifice diameter `2 R sin Ψ`.
    pub diameter: f64,
    /// Aperture Ψ, radians, in (0, π/2].
    pub aperture: f64,
}

impl PlacedPit {
    /// Orifice area `π d²/4`.
    pub fn area(&self) -> f64 {
        PI / 4.0 * self.diameter * self.diameter
    }
}

/// Non-overlapping pits on the periodic patch `[0, width) × [0, height)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    width: f64,
    height: f64,
    pits: Vec<PlacedPit>,
}

impl Layout {
    /// Lays out pits as `spec` asks; an error names the parameter at fault, and for an unreachable
    /// coverage states the coverage reached.
    pub fn generate(spec: &LayoutSpec) -> Result<Layout, Error> {
        check_patch(spec.width, spec.height)?;
        if !(spec.coverage.is_finite() && (0.0..1.0).contains(&spec.coverage)) {
            return Err(Error::out_of_range("coverage", spec.coverage, "[0, 1)"));
        }
        spec.diameters.validate()?;
        let (_, d_max) = spec.diameters.bounds();
        check_diameter(d_max, spec.width, spec.height)?;
        let apertures = ApertureSampler::new(&spec.apertures)?;
        let area = spec.width * spec.height;
        let expected = spec.coverage * area / spec.diameters.mean_area();
        if expected > MAX_PITS as f64 {
            return Err(Error::invalid(
                "diameter",
                format!(
                    "is too small for this size and coverage: the layout would hold about {expected:.3e} \
                     pits, more than {MAX_PITS}"
                ),
            ));
        }
        let mut rng = Pcg64Mcg::seed_from_u64(spec.seed);
        let mut g = Generator {
            spec,
            apertures,
            rng: &mut rng,
            target_area: spec.coverage * area,
        };
        let pits = match spec.kind {
            LayoutKind::RandomSequentialAdsorption => g.rsa()?,
            LayoutKind::Hexagonal => g.hexagonal()?,
            LayoutKind::PoissonDisk => g.poisson_disk()?,
        };
        Ok(Layout {
            width: spec.width,
            height: spec.height,
            pits,
        })
    }

    /// A layout from given pits (centres are wrapped into the patch). Fails if pits overlap, or a
    /// diameter or aperture is out of range.
    pub fn from_pits(width: f64, height: f64, pits: Vec<PlacedPit>) -> Result<Layout, Error> {
        check_patch(width, height)?;
        let mut d_max: f64 = 0.0;
        let mut out = Vec::with_capacity(pits.len());
        for p in pits {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(Error::invalid("pit centre", "must be finite"));
            }
            if !(p.diameter.is_finite() && p.diameter > 0.0) {
                return Err(Error::out_of_range("pit diameter", p.diameter, "(0, ∞)"));
            }
            crate::pit::Pit::new(0.5, p.aperture)?;
            d_max = d_max.max(p.diameter);
            out.push(PlacedPit {
                x: p.x.rem_euclid(width).min(width * (1.0 - f64::EPSILON)),
                y: p.y.rem_euclid(height).min(height * (1.0 - f64::EPSILON)),
                ..p
            });
        }
        if out.len() > MAX_PITS {
            return Err(Error::invalid(
                "layout",
                format!("must have at most {MAX_PITS} pits"),
            ));
        }
        if !out.is_empty() {
            check_diameter(d_max, width, height)?;
            let mut grid = OverlapGrid::new(width, height, d_max, 1.0);
            for (k, p) in out.iter().enumerate() {
                if let Some(j) = grid.overlapping(&out, p.x, p.y, p.diameter) {
                    return Err(Error::invalid(
                        "layout",
                        format!("pits {j} and {k} overlap"),
                    ));
                }
                grid.insert(k, p.x, p.y);
            }
        }
        Ok(Layout {
            width,
            height,
            pits: out,
        })
    }

    /// Width of the periodic patch.
    pub fn width(&self) -> f64 {
        self.width
    }
    /// Height of the periodic patch.
    pub fn height(&self) -> f64 {
        self.height
    }
    /// The pits.
    pub fn pits(&self) -> &[PlacedPit] {
        &self.pits
    }
    /// The realised coverage: total orifice area over the patch area.
    pub fn coverage(&self) -> f64 {
        self.pits.iter().map(PlacedPit::area).sum::<f64>() / (self.width * self.height)
    }
    /// The largest orifice diameter (0 for no pits).
    pub fn max_diameter(&self) -> f64 {
        self.pits.iter().fold(0.0, |m, p| m.max(p.diameter))
    }
    /// The distinct apertures (radians, increasing) with their orifice-area weights (normalised).
    pub fn aperture_weights(&self) -> Vec<(f64, f64)> {
        let mut list: Vec<(f64, f64)> = self.pits.iter().map(|p| (p.aperture, p.area())).collect();
        list.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out: Vec<(f64, f64)> = Vec::new();
        for (a, w) in list {
            match out.last_mut() {
                Some(last) if last.0 == a => last.1 += w,
                _ => out.push((a, w)),
            }
        }
        let total: f64 = out.iter().map(|x| x.1).sum();
        for x in &mut out {
            x.1 /= total;
        }
        out
    }
    /// The surface this layout realises for a micro-scale albedo: its coverage and its orifice-area
    /// weighted apertures. Its BRDF times cos θi is the mean radiance of the texture (MATH.md §4–5).
    pub fn surface(&self, albedo: f64) -> Result<Surface, Error> {
        if self.pits.is_empty() {
            return Surface::new(
                albedo,
                0.0,
                ApertureDistribution::Single(std::f64::consts::FRAC_PI_2),
            );
        }
        Surface::new(
            albedo,
            self.coverage().min(1.0),
            ApertureDistribution::Weighted(self.aperture_weights()),
        )
    }
    /// The mirror image `x → width − x` (pits and patch).
    pub fn mirrored(&self) -> Layout {
        Layout {
            width: self.width,
            height: self.height,
            pits: self
                .pits
                .iter()
                .map(|p| PlacedPit {
                    x: (self.width - p.x).rem_euclid(self.width),
                    ..*p
                })
                .collect(),
        }
    }
}

fn check_patch(width: f64, height: f64) -> Result<(), Error> {
    for (name, v) in [("layout width", width), ("layout height", height)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::out_of_range(name, v, "(0, ∞)"));
        }
    }
    Ok(())
}

fn check_diameter(d_max: f64, width: f64, height: f64) -> Result<(), Error> {
    let limit = 0.5 * width.min(height);
    if d_max > limit {
        return Err(Error::invalid(
            "diameter",
            format!(
                "must be at most half the patch's smaller side ({limit}), got a largest diameter of {d_max}"
            ),
        ));
    }
    Ok(())
}

/// The difference `d` of two coordinates in `[0, period)`, reduced to the nearest periodic image.
#[inline]
pub(crate) fn wrap_delta(d: f64, period: f64) -> f64 {
    if d > 0.5 * period {
        d - period
    } else if d < -0.5 * period {
        d + period
    } else {
        d
    }
}

struct Generator<'a> {
    spec: &'a LayoutSpec,
    apertures: ApertureSampler,
    rng: &'a mut Pcg64Mcg,
    target_area: f64,
}

impl Generator<'_> {
    fn unreachable(&self, reached: f64, why: &str) -> Error {
        Error::invalid(
            "coverage",
            format!(
                "{} cannot be reached by the {} layout: it reached {reached:.4} ({why})",
                self.spec.coverage,
                self.spec.kind.name(),
            ),
        )
    }

    /// Keeps a random subset of `sites` (each gets a diameter and an aperture) whose area meets the
    /// coverage, in site order.
    fn thin(&mut self, sites: &[(f64, f64)], why: &str) -> Result<Vec<PlacedPit>, Error> {
        let pits: Vec<PlacedPit> = sites
            .iter()
            .map(|&(x, y)| PlacedPit {
                x,
                y,
                diameter: self.spec.diameters.sample(self.rng),
                aperture: self.apertures.sample(self.rng),
            })
            .collect();
        let capacity: f64 = pits.iter().map(PlacedPit::area).sum();
        let (_, d_max) = self.spec.diameters.bounds();
        if capacity < self.target_area - 0.5 * PI / 4.0 * d_max * d_max {
            return Err(self.unreachable(capacity / (self.spec.width * self.spec.height), why));
        }
        Ok(self.keep_random_subset(pits))
    }

    /// Keeps a random subset of `pits` whose area meets the coverage, in their order.
    fn keep_random_subset(&mut self, mut pits: Vec<PlacedPit>) -> Vec<PlacedPit> {
        let mut order: Vec<usize> = (0..pits.len()).collect();
        for k in (1..order.len()).rev() {
            let j = self.rng.random_range(0..=k);
            order.swap(k, j);
        }
        let mut keep = vec![false; pits.len()];
        let mut placed = 0.0;
        for &k in &order {
            if placed >= self.target_area || !closer_with(placed, pits[k].area(), self.target_area)
            {
                break;
            }
            keep[k] = true;
            placed += pits[k].area();
        }
        let mut k = 0;
        pits.retain(|_| {
            k += 1;
            keep[k - 1]
        });
        pits
    }
}

/// Whether adding `area` to `placed` lands closer to `target` than stopping at `placed`.
#[inline]
fn closer_with(placed: f64, area: f64, target: f64) -> bool {
    placed + area - target <= target - placed
}

//! Options shared by the subcommands: the surface (aperture, albedo, coverage), the directions,
//! and the choice of reflectance model. Degrees on the command line, radians in the library.

use anyhow::{bail, Context, Result};
use pitted::brdf::ModelOptions;
use pitted::{ApertureDistribution, Brdf, Direction, Effects, Surface};

/// A usage error found after parsing (a required option missing, options that do not go
/// together): the program exits with status 2, as for the errors clap finds.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// A [`UsageError`] as an `anyhow::Error`.
pub fn usage(message: impl Into<String>) -> anyhow::Error {
    UsageError(message.into()).into()
}

/// The pitted surface: micro-scale albedo, coverage and the aperture distribution.
#[derive(clap::Args, Clone, Debug)]
pub struct SurfaceArgs {
    /// Pit aperture Ψ in degrees, in (0, 90]; 90 is the hemispherical pit.
    #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
    pub aperture: f64,
    /// Micro-scale (Lambertian) albedo ρ, in [0, 1].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub albedo: f64,
    /// Fraction of the surface covered by pit orifices, in [0, 1].
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub coverage: f64,
    /// A weighted list of apertures instead of one: "APERTURE:WEIGHT,..." in degrees, weights by
    /// orifice area (normalised), e.g. "30:1,60:2,90:1".
    #[arg(long, conflicts_with = "aperture_range")]
    pub apertures: Option<String>,
    /// Apertures uniformly distributed (by orifice area) over "MIN:MAX" degrees, integrated by
    /// 24-point Gauss–Legendre quadrature.
    #[arg(long)]
    pub aperture_range: Option<String>,
}

impl SurfaceArgs {
    /// The validated surface.
    pub fn surface(&self) -> Result<Surface> {
        self.surface_with(self.aperture, self.albedo, self.coverage)
    }

    /// The surface with aperture (degrees), albedo and coverage overridden (batch rows).
    pub fn surface_with(&self, aperture: f64, albedo: f64, coverage: f64) -> Result<Surface> {
        let dist = if let Some(list) = &self.apertures {
            ApertureDistribution::Weighted(parse_weighted(list)?)
        } else if let Some(range) = &self.aperture_range {
            let (lo, hi) = parse_pair(range, "aperture-range")?;
            ApertureDistribution::uniform(lo.to_radians(), hi.to_radians())
        } else {
            ApertureDistribution::Single(aperture.to_radians())
        };
        Ok(Surface::new(albedo, coverage, dist)?)
    }
}

fn parse_pair(text: &str, name: &str) -> Result<(f64, f64)> {
    let (a, b) = text
        .split_once(':')
        .with_context(|| format!("--{name} must be MIN:MAX in degrees, got '{text}'"))?;
    let a: f64 = a
        .trim()
        .parse()
        .with_context(|| format!("--{name}: '{a}' is not a number"))?;
    let b: f64 = b
        .trim()
        .parse()
        .with_context(|| format!("--{name}: '{b}' is not a number"))?;
    Ok((a, b))
}

/// Parses "APERTURE:WEIGHT,..." (degrees) into radians and weights.
pub fn parse_weighted(text: &str) -> Result<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    for item in text.split(',').filter(|s| !s.trim().is_empty()) {
        let (a, w) = item.split_once(':').with_context(|| {
            format!("--apertures must be APERTURE:WEIGHT,... in degrees, got '{item}'")
        })?;
        let number = |t: &str| {
            t.trim()
                .parse::<f64>()
                .with_context(|| format!("--apertures: '{t}' is not a number"))
        };
        let (a, w) = (number(a)?, number(w)?);
        out.push((a.to_radians(), w));
    }
    if out.is_empty() {
        bail!("--apertures must list at least one APERTURE:WEIGHT pair");
    }
    Ok(out)
}

/// Source and viewer directions in degrees.
#[derive(clap::Args, Clone, Debug)]
pub struct DirectionArgs {
    /// Source co-elevation θi from the normal, degrees, in [0, 90].
    #[arg(long, allow_negative_numbers = true)]
    pub theta_i: Option<f64>,
    /// Source azimuth φi, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub phi_i: f64,
    /// Viewer co-elevation θo from the normal, degrees, in [0, 90].
    #[arg(long, allow_negative_numbers = true)]
    pub theta_o: Option<f64>,
    /// Viewer azimuth φo, degrees (φo = φi: backscatter side; φo = φi + 180: forward).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub phi_o: f64,
}

impl DirectionArgs {
    /// The incident and exitant directions; θ values missing on the command line default to
    /// `default_theta` (degrees) when given, else are an error.
    pub fn directions(&self, default_theta: Option<f64>) -> Result<(Direction, Direction)> {
        let ti = self
            .theta_i
            .or(default_theta)
            .ok_or_else(|| usage("--theta-i is required"))?;
        let to = self
            .theta_o
            .or(default_theta)
            .ok_or_else(|| usage("--theta-o is required"))?;
        Ok((incident(ti, self.phi_i)?, exitant(to, self.phi_o)?))
    }
}

/// The incident direction from degrees.
pub fn incident(theta_deg: f64, phi_deg: f64) -> Result<Direction> {
    Ok(Direction::named(
        theta_deg.to_radians(),
        phi_deg.to_radians(),
        "theta_i",
        "phi_i",
    )?)
}

/// The exitant direction from degrees.
pub fn exitant(theta_deg: f64, phi_deg: f64) -> Result<Direction> {
    Ok(Direction::named(
        theta_deg.to_radians(),
        phi_deg.to_radians(),
        "theta_o",
        "phi_o",
    )?)
}

/// The reflectance models the CLI can evaluate.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Exact deterministic closed form, any aperture and directions.
    Exact,
    /// The paper's closed forms (hemispherical pits, plane of incidence).
    Closed,
    /// The paper's Monte Carlo method (seeded; reports a standard error).
    Montecarlo,
    /// Brute-force path tracing inside the cavity (seeded; reports a standard error).
    Pathtrace,
    /// Oren–Nayar full model (uses --sigma).
    OrenNayar,
    /// Oren–Nayar qualitative model (uses --sigma).
    OrenNayarQualitative,
    /// Lambert ρ/π.
    Lambert,
}

impl Method {
    /// The core's method of this name (where models are built and the effect-switch rule lives).
    pub fn core(self) -> pitted::brdf::Method {
        use pitted::brdf::Method as M;
        match self {
            Method::Exact => M::Exact,
            Method::Closed => M::Closed,
            Method::Montecarlo => M::MonteCarlo,
            Method::Pathtrace => M::PathTrace,
            Method::OrenNayar => M::OrenNayar,
            Method::OrenNayarQualitative => M::OrenNayarQualitative,
            Method::Lambert => M::Lambert,
        }
    }

    /// Whether the method reports a standard error.
    pub fn is_stochastic(self) -> bool {
        self.core().is_stochastic()
    }
}

/// The most samples per stochastic evaluation: a bound on the work of one evaluation.
pub use pitted::brdf::MAX_SAMPLES;

/// Model choice and its settings.
#[derive(clap::Args, Clone, Debug)]
pub struct ModelArgs {
    /// Evaluation method.
    #[arg(long, value_enum, default_value_t = Method::Exact)]
    pub method: Method,
    /// Oren–Nayar roughness σ, degrees, in [0, 90].
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub sigma: f64,
    /// Samples per evaluation for montecarlo and pathtrace, in [2, 10⁹] (10⁹ path-traced samples
    /// take minutes).
    #[arg(long, default_value_t = 100_000)]
    pub samples: u64,
    /// Random seed for montecarlo and pathtrace.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Switch off interreflection (the Bennett / van Diggelen single-scattering approximation).
    #[arg(long)]
    pub no_interreflection: bool,
    /// Switch off cast shadows (attached shadow only).
    #[arg(long)]
    pub no_cast_shadow: bool,
    /// Switch off interposition (every front-facing cavity element is seen).
    #[arg(long)]
    pub no_interposition: bool,
}

impl ModelArgs {
    /// The effect switches.
    pub fn effects(&self) -> Effects {
        Effects {
            interreflection: !self.no_interreflection,
            cast_shadow: !self.no_cast_shadow,
            interposition: !self.no_interposition,
        }
    }

    /// `--samples` at most [`MAX_SAMPLES`] for the stochastic methods, with the option's name (the
    /// core checks the whole range [2, MAX_SAMPLES] too, in the words Python shares).
    pub fn check_samples(&self) -> Result<()> {
        if self.method.is_stochastic() && self.samples > MAX_SAMPLES {
            bail!(
                "--samples must be in [2, {MAX_SAMPLES}] (the work grows with it), got {}",
                self.samples
            );
        }
        Ok(())
    }

    /// The model for `surface`.
    pub fn model(&self, surface: Surface) -> Result<Box<dyn Brdf>> {
        self.check_samples()?;
        let options = ModelOptions {
            effects: self.effects(),
            samples: self.samples,
            seed: self.seed,
            sigma: self.sigma.to_radians(),
        };
        Ok(self.method.core().build(surface, &options)?)
    }
}

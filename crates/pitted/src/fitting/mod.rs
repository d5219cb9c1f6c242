//! Fitting reflectance models to measured BRDFs ([`crate::measured`]).
//!
//! Models ([`ModelKind`]):
//! - `pitted`: one aperture, parameters albedo ρ ∈ [0, 1], aperture Ψ ∈ [1°, 90°] (radians) and
//!   coverage c ∈ [0, 1]: `f = c (ρ S(Ψ) + D(ρ, Ψ)) + (1 − c) ρ/π` (MATH.md §2, §4), evaluated
//!   exactly (MATH.md §3);
//! - `pitted-mixture`: albedo and non-negative orifice-area fractions on a grid of apertures
//!   summing to the coverage ≤ 1 ([`mixture`]);
//! - `oren-nayar`: the full Oren–Nayar model (MATH.md §6), σ ∈ [0°, 90°] (radians) and ρ;
//! - `lambert`: ρ/π;
//! - `pitted-glossy`, `oren-nayar-glossy`, `oren-nayar-ggx`: the glossy pit and the two diffuse +
//!   specular sums of MATH.md §8 (`glossy_models`); [`ModelKind::EVERY`] lists them with the others.
//!
//! The parametric models are fitted by bounded Levenberg–Marquardt from a deterministic grid of
//! starts ([`least_squares`]); residuals are `√w (f_model − f_measured)` with the measurements'
//! weights. Reported: parameters with standard errors from `s² (JᵀJ)⁻¹`, the weighted RMS
//! residual `rms = √(Σ w r² / Σ w)` (sr⁻¹), `rel_rms = rms / (Σ w f / Σ w)` (the RMS relative to
//! the mean measured value), and the residuals.
//!
//! ```no_run
//! use pitted::fitting::{fit, FitOptions, ModelKind};
//! let db = pitted::measured::curet::load("../shared/data/curet-brdf").unwrap();
//! let data = db.sample(11).unwrap();
//! let result = fit(&data, ModelKind::Pitted, &FitOptions::default()).unwrap();
//! println!("{} rel_rms {:.3}", result.model, result.rel_rms);
//! ```

mod glossy_models;
pub(crate) use glossy_models::FIT_RULE;
pub mod least_squares;
mod linalg;
pub mod mixture;
mod models;

use crate::brdf::{Brdf, Exact, Lambert, OrenNayar, OrenNayarVariant};
use crate::error::Error;
use crate::geometry::Direction;
use crate::measured::Measurement;
use crate::surface::{ApertureDistribution, Surface};
use least_squares::{covariance, multistart, LmOptions};
use models::{LambertModel, ModelProblem, OrenNayarModel, ParametricModel, PittedModel};
use std::f64::consts::FRAC_PI_2;
use std::fmt;
use std::str::FromStr;

/// The models that can be fitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// Pitted surface with one aperture: albedo, aperture (rad), coverage.
    Pitted,
    /// Pitted surface with a non-negative mixture of apertures on a grid: albedo, coverage and
    /// one orifice-area fraction per grid aperture.
    PittedMixture,
    /// Oren–Nayar (full model by default): sigma (rad), albedo.
    OrenNayar,
    /// Lambert: albedo.
    Lambert,
    /// Glossy pitted surface (MATH.md §8): albedo, aperture (rad), coverage, specular s, roughness α
    /// (η = 1.5).
    PittedGlossy,
    /// The physically bounded sum Oren–Nayar + s·F(η)·GGX(α): sigma (rad), albedo, specular ≤ 1,
    /// roughness, ior ≤ 3.
    OrenNayarGlossy,
    /// The unbounded sum Oren–Nayar + ks·F(1.5)·GGX(α): sigma (rad), albedo, ks ≤ 100, roughness.
    OrenNayarGgx,
}

impl ModelKind {
    /// Every model, in the order of tables: pitted, pitted-mixture, oren-nayar, lambert.
    pub const ALL: [ModelKind; 4] = [
        ModelKind::Pitted,
        ModelKind::PittedMixture,
        ModelKind::OrenNayar,
        ModelKind::Lambert,
    ];

    /// Every model including the glossy ones (issue 15), as `pitted fit --model all` fits them.
    pub const EVERY: [ModelKind; 7] = [
        ModelKind::Pitted,
        ModelKind::PittedMixture,
        ModelKind::OrenNayar,
        ModelKind::Lambert,
        ModelKind::PittedGlossy,
        ModelKind::OrenNayarGlossy,
        ModelKind::OrenNayarGgx,
    ];

    /// The model's name as on the command line: `pitted`, `pitted-mixture`, `oren-nayar`,
    /// `lambert`.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Pitted => "pitted",
            ModelKind::PittedMixture => "pitted-mixture",
            ModelKind::OrenNayar => "oren-nayar",
            ModelKind::Lambert => "lambert",
            ModelKind::PittedGlossy => "pitted-glossy",
            ModelKind::OrenNayarGlossy => "oren-nayar-glossy",
            ModelKind::OrenNayarGgx => "oren-nayar-ggx",
        }
    }
}

impl ModelKind {
    /// Rank by number of parameters (Lambert 1, Oren–Nayar 2, pitted 3, mixture more), used by
    /// [`best_fit`] to prefer the simpler of two models that fit equally well.
    pub fn complexity(self) -> usize {
        match self {
            ModelKind::Lambert => 0,
            ModelKind::OrenNayar => 1,
            ModelKind::Pitted => 2,
            ModelKind::PittedMixture => 3,
            ModelKind::OrenNayarGgx => 4,
            ModelKind::OrenNayarGlossy => 5,
            ModelKind::PittedGlossy => 6,
        }
    }
}

/// The best of several fits to the same data: models are taken from simple to complex
/// ([`ModelKind::complexity`]) and a more complex one replaces the current best only when its
/// `rel_rms` is lower by more than the fraction `tolerance` (e.g. 0.01: one per cent of the
/// value). With `tolerance = 0` this is simply the lowest `rel_rms`. `None` for no fits.
pub fn best_fit(fits: &[FitResult], tolerance: f64) -> Option<&FitResult> {
    let mut order: Vec<&FitResult> = fits.iter().collect();
    order.sort_by_key(|f| f.model.complexity());
    let mut best: Option<&FitResult> = None;
    for f in order {
        best = match best {
            Some(b) if f.rel_rms.is_nan() || f.rel_rms >= b.rel_rms * (1.0 - tolerance) => Some(b),
            _ => Some(f),
        };
    }
    best
}

impl ModelKind {
    /// The number of parameters the model fits with `options`: Lambert 1, Oren–Nayar 2, pitted
    /// 3, the mixture 2 + one weight per grid aperture, the unbounded sum 4 (σ, ρ, ks, α), the
    /// bounded sum 5 (σ, ρ, s, α, η), the glossy pit 5 (ρ, Ψ, coverage, s, α). A fit needs more
    /// measurements (of positive weight) than this.
    pub fn parameter_count(self, options: &FitOptions) -> usize {
        match self {
            ModelKind::Lambert => 1,
            ModelKind::OrenNayar => 2,
            ModelKind::Pitted => 3,
            ModelKind::PittedMixture => 2 + options.mixture_apertures.len(),
            ModelKind::OrenNayarGgx => 4,
            ModelKind::OrenNayarGlossy | ModelKind::PittedGlossy => 5,
        }
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ModelKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        ModelKind::EVERY
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                Error::invalid(
                    "model",
                    format!("'{s}' is not one of pitted, pitted-mixture, oren-nayar, lambert, pitted-glossy, oren-nayar-glossy, oren-nayar-ggx"),
                )
            })
    }
}

/// Whether a parameter name is an angle (reported in radians by the library): `aperture` and
/// `sigma`.
pub fn is_angle_parameter(name: &str) -> bool {
    name == "aperture" || name == "sigma"
}

/// Settings of a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// Use the measurements' weights (true) or weigh every measurement equally (false; a
    /// measurement with weight 0 then counts too).
    pub use_weights: bool,
    /// Levenberg–Marquardt iterations per start.
    pub max_iterations: usize,
    /// How many of the best distinct grid candidates Levenberg–Marquardt starts from (≥ 1).
    /// With 6 every CUReT sample (with and without its specular cone) reaches the optimum that
    /// 60 starts find.
    pub starts: usize,
    /// The aperture grid of the mixture model, radians, each in (0, π/2], strictly increasing.
    pub mixture_apertures: Vec<f64>,
    /// Which Oren–Nayar variant the `oren-nayar` model is.
    pub oren_nayar_variant: OrenNayarVariant,
}

impl Default for FitOptions {
    /// Weights used, 200 iterations, 6 starts, mixture apertures 5°, 10°, …, 90°, full
    /// Oren–Nayar.
    fn default() -> Self {
        FitOptions {
            use_weights: true,
            max_iterations: 200,
            starts: 6,
            mixture_apertures: (1..=18).map(|k| (5.0 * k as f64).to_radians()).collect(),
            oren_nayar_variant: OrenNayarVariant::Full,
        }
    }
}

impl FitOptions {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), Error> {
        if self.max_iterations == 0 {
            return Err(Error::invalid("max_iterations", "must be at least 1"));
        }
        if self.starts == 0 {
            return Err(Error::invalid("starts", "must be at least 1"));
        }
        if self.mixture_apertures.is_empty() {
            return Err(Error::invalid(
                "mixture apertures",
                "must list at least one aperture",
            ));
        }
        for (k, &a) in self.mixture_apertures.iter().enumerate() {
            if !(a > 0.0 && a <= FRAC_PI_2 * (1.0 + 4.0 * f64::EPSILON)) {
                return Err(Error::OutOfRange {
                    name: "mixture aperture".into(),
                    value: a.to_degrees(),
                    range: "(0°, 90°]".into(),
                    unit: "°",
                });
            }
            if k > 0 && a <= self.mixture_apertures[k - 1] {
                return Err(Error::invalid(
                    "mixture apertures",
                    "must be strictly increasing",
                ));
            }
        }
        Ok(())
    }
}

/// The fitted model in a form that can be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum FittedBrdf {
    Pitted {
        albedo: f64,
        aperture: f64,
        coverage: f64,
    },
    Mixture {
        albedo: f64,
        coverage: f64,
        nodes: Vec<(f64, f64)>,
    },
    OrenNayar {
        sigma: f64,
        albedo: f64,
        variant: OrenNayarVariant,
    },
    Lambert {
        albedo: f64,
    },
    PittedGlossy {
        albedo: f64,
        aperture: f64,
        coverage: f64,
        specular: f64,
        roughness: f64,
    },
    OrenNayarLobe {
        sigma: f64,
        albedo: f64,
        weight: f64,
        roughness: f64,
        ior: f64,
    },
}

/// The outcome of a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitResult {
    /// The model fitted.
    pub model: ModelKind,
    /// Parameter names and values, in the model's order (angles in radians, see
    /// [`is_angle_parameter`]). Pitted: albedo, aperture, coverage. Mixture: albedo, coverage,
    /// then `weight_<degrees>` per grid aperture (orifice-area fraction of the plane). Oren–Nayar:
    /// sigma, albedo. Lambert: albedo.
    pub params: Vec<(String, f64)>,
    /// Standard errors by the same names and units: `+∞` for a parameter the data cannot
    /// determine (its Jacobian column depends on others, or a linearised error beyond ten times
    /// the parameter's allowed range), and, for the mixture only, NaN for a parameter fixed by
    /// its constraints (a zero weight; the coverage when it is 1). (A fit needs more
    /// measurements than the model has parameters, [`ModelKind::parameter_count`].)
    pub stderr: Vec<(String, f64)>,
    /// The parameters that ended on a bound of their range.
    pub at_bound: Vec<String>,
    /// Weighted RMS of the residuals, sr⁻¹: `√(Σ w r² / Σ w)`.
    pub rms: f64,
    /// `rms` divided by the weighted mean of the measured values used.
    pub rel_rms: f64,
    /// The number of measurements used (positive weight).
    pub n: usize,
    /// The number of free parameters (the mixture's: albedo plus the positive weights, less one
    /// when the weights sum to 1).
    pub free_parameters: usize,
    /// Schwarz's criterion `n ln(Σ w r² / Σ w) + k ln n` with k = `free_parameters`: lower is
    /// better; it charges the models for their parameters (a difference above ~6 is strong).
    pub bic: f64,
    /// Residuals `f_model − f_measured`, sr⁻¹, for every input measurement in input order
    /// (including any with weight 0).
    pub residuals: Vec<f64>,
    /// Whether the best Levenberg–Marquardt run converged (always true for the mixture).
    pub converged: bool,
    fitted: FittedBrdf,
}

impl FitResult {
    /// The value of parameter `name` (radians for angles).
    pub fn param(&self, name: &str) -> Option<f64> {
        self.params.iter().find(|(n, _)| n == name).map(|p| p.1)
    }
    /// The standard error of parameter `name`.
    pub fn stderr_of(&self, name: &str) -> Option<f64> {
        self.stderr.iter().find(|(n, _)| n == name).map(|p| p.1)
    }

    /// The fitted model as a BRDF: [`Exact`] for the pitted models, [`OrenNayar`], [`Lambert`].
    pub fn model(&self) -> Result<Box<dyn Brdf>, Error> {
        Ok(match &self.fitted {
            FittedBrdf::Pitted {
                albedo,
                aperture,
                coverage,
            } => Box::new(Exact::new(Surface::new(
                *albedo,
                *coverage,
                ApertureDistribution::Single(*aperture),
            )?)),
            FittedBrdf::Mixture {
                albedo,
                coverage,
                nodes,
            } => {
                let positive: Vec<(f64, f64)> =
                    nodes.iter().copied().filter(|n| n.1 > 0.0).collect();
                let surface = if positive.is_empty() || *coverage <= 0.0 {
                    Surface::new(*albedo, 0.0, ApertureDistribution::Single(FRAC_PI_2))?
                } else {
                    Surface::new(
                        *albedo,
                        coverage.min(1.0),
                        ApertureDistribution::Weighted(positive),
                    )?
                };
                Box::new(Exact::new(surface))
            }
            FittedBrdf::OrenNayar {
                sigma,
                albedo,
                variant,
            } => Box::new(OrenNayar::new(*albedo, *sigma, *variant)?),
            FittedBrdf::Lambert { albedo } => Box::new(Lambert::new(*albedo)?),
            FittedBrdf::PittedGlossy {
                albedo,
                aperture,
                coverage,
                specular,
                roughness,
            } => Box::new(
                crate::brdf::glossy::Glossy::new(crate::brdf::glossy::GlossySurface::new(
                    Surface::new(*albedo, *coverage, ApertureDistribution::Single(*aperture))?,
                    *specular,
                    *roughness,
                    glossy_models::PIT_IOR,
                )?)
                // the model the fit evaluated (its residuals are of this one)
                .with_fixed_rule(),
            ),
            FittedBrdf::OrenNayarLobe {
                sigma,
                albedo,
                weight,
                roughness,
                ior,
            } => Box::new(crate::brdf::glossy::OrenNayarLobe::new(
                *albedo, *sigma, *weight, *roughness, *ior,
            )?),
        })
    }

    /// The fitted model's BRDF (sr⁻¹) at the geometries of `data`.
    pub fn predict(&self, data: &[Measurement]) -> Result<Vec<f64>, Error> {
        let model = self.model()?;
        data.iter()
            .map(|m| model.checked_eval(&m.incident, &m.exitant).map(|v| v.total))
            .collect()
    }
}

/// The measurements prepared for the fitters.
pub(crate) struct FitData {
    pub geometries: Vec<(Direction, Direction)>,
    pub measured: Vec<f64>,
    pub weight: Vec<f64>,
    pub sqrt_weight: Vec<f64>,
    /// Measurements with positive weight.
    pub used: usize,
}

impl FitData {
    fn new(data: &[Measurement], use_weights: bool) -> Result<FitData, Error> {
        for (k, m) in data.iter().enumerate() {
            // a BRDF is non-negative: a negative value is a mistake (or noise the caller must
            // deal with), and it would make rel_rms meaningless
            if !(m.brdf.is_finite() && m.brdf >= 0.0 && m.weight.is_finite() && m.weight >= 0.0) {
                return Err(Error::invalid(
                    "measurement",
                    format!(
                        "{} needs a finite BRDF ≥ 0 and a finite weight ≥ 0, got {} and {}",
                        k + 1,
                        m.brdf,
                        m.weight
                    ),
                ));
            }
        }
        let weight: Vec<f64> = data
            .iter()
            .map(|m| if use_weights { m.weight } else { 1.0 })
            .collect();
        let used = weight.iter().filter(|&&w| w > 0.0).count();
        if used == 0 {
            return Err(Error::invalid(
                "measurements",
                "must include at least one with positive weight",
            ));
        }
        if data
            .iter()
            .zip(&weight)
            .all(|(m, &w)| w == 0.0 || m.brdf == 0.0)
        {
            return Err(Error::invalid(
                "measurements",
                "are all 0 (a black surface): there is nothing to fit and rel_rms is undefined",
            ));
        }
        Ok(FitData {
            geometries: data.iter().map(|m| (m.incident, m.exitant)).collect(),
            measured: data.iter().map(|m| m.brdf).collect(),
            sqrt_weight: weight.iter().map(|w| w.sqrt()).collect(),
            weight,
            used,
        })
    }

    /// `(rms, rel_rms, weighted residual sum of squares / Σw)` of predictions.
    fn summary(&self, predicted: &[f64]) -> (f64, f64, f64) {
        let (mut sw, mut swr2, mut swy) = (0.0, 0.0, 0.0);
        for ((&f, &y), &w) in predicted.iter().zip(&self.measured).zip(&self.weight) {
            if w > 0.0 {
                let r = f - y;
                sw += w;
                swr2 += w * r * r;
                swy += w * y;
            }
        }
        let ms = swr2 / sw;
        let rms = ms.sqrt();
        (rms, rms / (swy / sw), ms)
    }
}

fn bic(n: usize, mean_square: f64, k: usize) -> f64 {
    let n = n as f64;
    n * mean_square.max(f64::MIN_POSITIVE).ln() + k as f64 * n.ln()
}

/// A standard error above this many times the parameter's range is reported as `+∞`.
const UNDETERMINED_RANGES: f64 = 10.0;

fn fit_parametric<M: ParametricModel>(
    kind: ModelKind,
    model: &M,
    data: &FitData,
    options: &FitOptions,
) -> Result<FitResult, Error> {
    let problem = ModelProblem {
        model,
        measured: &data.measured,
        sqrt_weight: &data.sqrt_weight,
    };
    let lm = LmOptions {
        max_iterations: options.max_iterations,
        ..LmOptions::default()
    };
    let solution = multistart(&problem, &model.candidates(), options.starts, &lm)?;
    let best = &solution.best;
    let mut cov = covariance(&problem, best)?;
    // Degrees of freedom count the measurements used, not zero-weight rows.
    let p = best.params.len();
    let rss: f64 = best.residuals.iter().map(|r| r * r).sum();
    if data.used != data.measured.len() {
        let dof = data.used.saturating_sub(p);
        let s2 = if dof > 0 { rss / dof as f64 } else { f64::NAN };
        let factor = s2 / cov.residual_variance;
        for (k, se) in cov.stderr.iter_mut().enumerate() {
            if cov.identifiable[k] {
                *se *= factor.sqrt();
            }
        }
    }
    // A linearised uncertainty beyond ten times the parameter's whole range means the data do
    // not determine it (e.g. σ at 0, where ∂f/∂σ vanishes, or any aperture at coverage 0).
    let (lo, hi) = model.bounds();
    for (k, se) in cov.stderr.iter_mut().enumerate() {
        if *se > UNDETERMINED_RANGES * (hi[k] - lo[k]) {
            *se = f64::INFINITY;
        }
    }
    let mut predicted = vec![0.0; data.measured.len()];
    model.predict(&best.params, &mut predicted)?;
    let (rms, rel_rms, ms) = data.summary(&predicted);
    let names = model.names();
    let at_bound = names
        .iter()
        .enumerate()
        .filter(|&(k, _)| best.params[k] <= lo[k] || best.params[k] >= hi[k])
        .map(|(_, n)| n.clone())
        .collect();
    Ok(FitResult {
        model: kind,
        params: names
            .iter()
            .cloned()
            .zip(best.params.iter().copied())
            .collect(),
        stderr: names
            .iter()
            .cloned()
            .zip(cov.stderr.iter().copied())
            .collect(),
        at_bound,
        rms,
        rel_rms,
        n: data.used,
        free_parameters: p,
        bic: bic(data.used, ms, p),
        residuals: predicted
            .iter()
            .zip(&data.measured)
            .map(|(f, y)| f - y)
            .collect(),
        converged: best.termination.converged(),
        fitted: model.fitted(&best.params),
    })
}

/// Fits `model` to `data`.
///
/// Errors for invalid options; for data with a negative or non-finite BRDF, without a
/// measurement of positive weight, or all 0; for no more measurements of positive weight than
/// the model has parameters ([`ModelKind::parameter_count`]); or (never expected) for a
/// numerical failure of the model.
pub fn fit(
    data: &[Measurement],
    model: ModelKind,
    options: &FitOptions,
) -> Result<FitResult, Error> {
    options.validate()?;
    let prepared = FitData::new(data, options.use_weights)?;
    let p = model.parameter_count(options);
    if prepared.used <= p {
        return Err(Error::invalid(
            "measurements",
            format!(
                "{} with positive weight are too few for {model}, which has {p} parameters: \
                 it needs at least {}",
                prepared.used,
                p + 1
            ),
        ));
    }
    match model {
        ModelKind::Pitted => {
            let m = PittedModel::new(&prepared.geometries);
            fit_parametric(model, &m, &prepared, options)
        }
        ModelKind::OrenNayar => {
            let m = OrenNayarModel::new(&prepared.geometries, options.oren_nayar_variant);
            fit_parametric(model, &m, &prepared, options)
        }
        ModelKind::Lambert => {
            let m = LambertModel::new(prepared.geometries.len());
            fit_parametric(model, &m, &prepared, options)
        }
        ModelKind::PittedGlossy => {
            let m = glossy_models::PittedGlossyModel::new(&prepared.geometries);
            fit_parametric(model, &m, &prepared, options)
        }
        ModelKind::OrenNayarGlossy | ModelKind::OrenNayarGgx => {
            let bounded = model == ModelKind::OrenNayarGlossy;
            let m = glossy_models::OrenNayarLobeModel::new(&prepared.geometries, bounded);
            fit_parametric(model, &m, &prepared, options)
        }
        ModelKind::PittedMixture => {
            let fit = mixture::fit_mixture(&prepared, &options.mixture_apertures)?;
            let (rms, rel_rms, ms) = prepared.summary(&fit.predicted);
            Ok(FitResult {
                model,
                params: fit.names.iter().cloned().zip(fit.values).collect(),
                stderr: fit.names.into_iter().zip(fit.stderr).collect(),
                at_bound: fit.at_bound,
                rms,
                rel_rms,
                n: prepared.used,
                free_parameters: fit.free_parameters,
                bic: bic(prepared.used, ms, fit.free_parameters),
                residuals: fit
                    .predicted
                    .iter()
                    .zip(&prepared.measured)
                    .map(|(f, y)| f - y)
                    .collect(),
                converged: true,
                fitted: fit.fitted,
            })
        }
    }
}

/// Fits every model of `models` to every data set of `datasets`: `result[d][m]` is the fit of
/// `models[m]` to `datasets[d]`. Runs in parallel with the `parallel` feature (rayon),
/// sequentially without; the results are the same either way.
pub fn fit_many(
    datasets: &[Vec<Measurement>],
    models: &[ModelKind],
    options: &FitOptions,
) -> Vec<Vec<Result<FitResult, Error>>> {
    let jobs: Vec<(usize, usize)> = (0..datasets.len())
        .flat_map(|d| (0..models.len()).map(move |m| (d, m)))
        .collect();
    let run = |&(d, m): &(usize, usize)| fit(&datasets[d], models[m], options);
    #[cfg(feature = "parallel")]
    let flat: Vec<Result<FitResult, Error>> = {
        use rayon::prelude::*;
        jobs.par_iter().map(run).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let flat: Vec<Result<FitResult, Error>> = jobs.iter().map(run).collect();
    let mut out: Vec<Vec<Result<FitResult, Error>>> = (0..datasets.len())
        .map(|_| Vec::with_capacity(models.len()))
        .collect();
    for ((d, _), r) in jobs.iter().zip(flat) {
        out[*d].push(r);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lambertian_data() -> Vec<Measurement> {
        let mut data = Vec::new();
        for k in 0..40 {
            let i = Direction::new(0.03 * k as f64, 0.0).unwrap();
            let e = Direction::new(0.035 * k as f64, 0.4 * k as f64).unwrap();
            // a Lambertian surface with a small deterministic ripple as "noise"
            let f = 0.5 / std::f64::consts::PI + 1e-3 * (1.7 * k as f64).sin();
            data.push(Measurement::new(i, e, f, 1.0).unwrap());
        }
        data
    }

    #[test]
    fn best_fit_prefers_the_simpler_of_equal_fits() {
        let data = lambertian_data();
        let fits: Vec<FitResult> = ModelKind::ALL
            .iter()
            .map(|&k| fit(&data, k, &FitOptions::default()).unwrap())
            .collect();
        // the richer models can only shave off a sliver of the ripple
        let lambert = fits.iter().find(|f| f.model == ModelKind::Lambert).unwrap();
        assert!(fits
            .iter()
            .all(|f| f.rel_rms <= lambert.rel_rms * (1.0 + 1e-9)));
        assert_eq!(best_fit(&fits, 0.5).unwrap().model, ModelKind::Lambert);
        let lowest = fits
            .iter()
            .min_by(|a, b| a.rel_rms.total_cmp(&b.rel_rms))
            .unwrap();
        assert_eq!(best_fit(&fits, 0.0).unwrap().rel_rms, lowest.rel_rms);
        assert!(best_fit(&[], 0.01).is_none());
    }

    #[test]
    fn undetermined_parameters_get_infinite_standard_errors() {
        // A flat surface: Oren–Nayar's σ ends at 0, where ∂f/∂σ vanishes; the pitted fit ends
        // at coverage 0, where the aperture has no effect at all, and the coverage is only
        // known to lie somewhere in its range (an error larger than the range).
        let data = lambertian_data();
        let r = fit(&data, ModelKind::OrenNayar, &FitOptions::default()).unwrap();
        assert_eq!(r.param("sigma"), Some(0.0));
        assert_eq!(r.at_bound, vec!["sigma".to_string()]);
        assert!(r.stderr_of("sigma").unwrap().is_infinite());
        assert!(r.stderr_of("albedo").unwrap() < 1e-3);
        let r = fit(&data, ModelKind::Pitted, &FitOptions::default()).unwrap();
        assert_eq!(r.param("coverage"), Some(0.0));
        assert!(r.stderr_of("aperture").unwrap().is_infinite());
        assert!(r.stderr_of("coverage").unwrap() > 1.0);
        assert!((r.param("albedo").unwrap() - 0.5).abs() < 3.0 * r.stderr_of("albedo").unwrap());
    }
}

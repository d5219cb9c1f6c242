//! Choosing a reflectance model by name: the one place where a method name becomes a model and
//! where the rule that effect switches need `exact` or `montecarlo` lives (used by the CLI,
//! Python and the explorer).

use super::glossy::{Glossy, GlossyPathTrace, GlossySurface};
use super::{
    Brdf, Closed, Effects, Exact, Lambert, MonteCarlo, OrenNayar, OrenNayarVariant, PathTrace,
};
use crate::error::Error;
use crate::surface::Surface;
use std::fmt;
use std::str::FromStr;

/// A way of evaluating the BRDF of a [`Surface`], named as on the CLI (`--method`) and in Python
/// (`method=`).
///
/// ```
/// use pitted::brdf::{Method, ModelOptions};
/// use pitted::{Direction, Surface};
/// let method: Method = "exact".parse()?;
/// let model = method.build(Surface::single(0.8, 1.2)?, &ModelOptions::default())?;
/// let i = Direction::from_degrees(30.0, 0.0)?;
/// assert!(model.eval(&i, &i).total > 0.8 / std::f64::consts::PI);
/// assert!("bogus".parse::<Method>().is_err());
/// # Ok::<(), pitted::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// [`Exact`]: deterministic, any aperture and directions.
    Exact,
    /// [`Closed`]: the paper's closed forms (hemispherical pits, plane of incidence).
    Closed,
    /// [`MonteCarlo`]: the paper's Monte Carlo method (seeded; reports a standard error).
    MonteCarlo,
    /// [`PathTrace`]: brute-force path tracing inside the cavity (seeded; reports a standard error).
    PathTrace,
    /// [`OrenNayar`], the full model (uses [`ModelOptions::sigma`]).
    OrenNayar,
    /// [`OrenNayar`], the qualitative model (uses [`ModelOptions::sigma`]).
    OrenNayarQualitative,
    /// [`Lambert`]: ρ/π.
    Lambert,
}

impl Method {
    /// Every method, in the order the CLI lists them.
    pub const ALL: [Method; 7] = [
        Method::Exact,
        Method::Closed,
        Method::MonteCarlo,
        Method::PathTrace,
        Method::OrenNayar,
        Method::OrenNayarQualitative,
        Method::Lambert,
    ];

    /// The method's name: `exact`, `closed`, `montecarlo`, `pathtrace`, `oren-nayar`,
    /// `oren-nayar-qualitative` or `lambert`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::Closed => "closed",
            Method::MonteCarlo => "montecarlo",
            Method::PathTrace => "pathtrace",
            Method::OrenNayar => "oren-nayar",
            Method::OrenNayarQualitative => "oren-nayar-qualitative",
            Method::Lambert => "lambert",
        }
    }

    /// Whether the method is stochastic (reports a standard error and uses samples and seed).
    pub fn is_stochastic(self) -> bool {
        matches!(self, Method::MonteCarlo | Method::PathTrace)
    }

    /// Whether the method models the pit's effects separately, so that [`Effects`] other than all
    /// on are allowed: `exact` and `montecarlo` only.
    pub fn supports_effects(self) -> bool {
        matches!(self, Method::Exact | Method::MonteCarlo)
    }

    /// The effect-switch rule: effects other than all on need a method that
    /// [supports them](Method::supports_effects); the error names `effects`.
    pub fn check_effects(self, effects: Effects) -> Result<(), Error> {
        if effects == Effects::default() || self.supports_effects() {
            return Ok(());
        }
        Err(Error::invalid(
            "effects",
            format!(
                "other than all on (interreflection, cast shadow, interposition) need method \
                 exact or montecarlo, got method {self}"
            ),
        ))
    }

    /// The model of `surface` evaluated this way. Fails, naming the parameter, where the options do
    /// not suit the method (effects switched off for a method without them, too few samples,
    /// σ out of range) or the surface does not (`closed` needs hemispherical pits).
    pub fn build(self, surface: Surface, options: &ModelOptions) -> Result<Box<dyn Brdf>, Error> {
        self.check_effects(options.effects)?;
        let rho = surface.albedo();
        let (samples, seed) = (options.samples, options.seed);
        Ok(match self {
            Method::Exact => Box::new(Exact::new(surface).with_effects(options.effects)),
            Method::Closed => Box::new(Closed::new(surface)?),
            Method::MonteCarlo => {
                Box::new(MonteCarlo::new(surface, samples, seed)?.with_effects(options.effects)?)
            }
            Method::PathTrace => Box::new(PathTrace::new(surface, samples, seed)?),
            Method::OrenNayar => {
                Box::new(OrenNayar::new(rho, options.sigma, OrenNayarVariant::Full)?)
            }
            Method::OrenNayarQualitative => Box::new(OrenNayar::new(
                rho,
                options.sigma,
                OrenNayarVariant::Qualitative,
            )?),
            Method::Lambert => Box::new(Lambert::new(rho)?),
        })
    }
}

impl Method {
    /// The model of a surface with glossy walls (MATH.md §8) evaluated this way: `exact` (exact
    /// single scattering, the two-lobe closure's interreflection, [`Glossy`]) or `pathtrace`; the pit's effects
    /// cannot be switched off with glossy walls.
    pub fn build_glossy(
        self,
        surface: GlossySurface,
        options: &ModelOptions,
    ) -> Result<Box<dyn Brdf>, Error> {
        if options.effects != Effects::default() {
            return Err(Error::invalid(
                "effects",
                "cannot be switched off with glossy walls (specular > 0)",
            ));
        }
        Ok(match self {
            Method::Exact => Box::new(Glossy::new(surface)),
            Method::PathTrace => Box::new(GlossyPathTrace::new(
                surface,
                options.samples,
                options.seed,
            )?),
            _ => {
                return Err(Error::invalid(
                    "method",
                    format!(
                        "must be exact or pathtrace for glossy walls (specular > 0), got {self}"
                    ),
                ))
            }
        })
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;

    /// Parses a method name, ignoring case and reading `_` as `-`; `monte-carlo` and `path-trace`
    /// are accepted too.
    fn from_str(name: &str) -> Result<Method, Error> {
        let key = name.to_ascii_lowercase().replace('_', "-");
        let key = match key.as_str() {
            "monte-carlo" => "montecarlo",
            "path-trace" => "pathtrace",
            k => k,
        };
        Method::ALL
            .into_iter()
            .find(|m| m.name() == key)
            .ok_or_else(|| {
                let names: Vec<String> = Method::ALL.iter().map(|m| format!("'{m}'")).collect();
                Error::invalid(
                    "method",
                    format!("must be one of {}, got '{name}'", names.join(", ")),
                )
            })
    }
}

/// The settings a [`Method`] builds a model with; each method reads only those it uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelOptions {
    /// Which effects are modelled (all on by default; others need `exact` or `montecarlo`).
    pub effects: Effects,
    /// Samples per evaluation of the stochastic methods, at least 2 (default 100 000).
    pub samples: u64,
    /// Seed of the stochastic methods (default 1).
    pub seed: u64,
    /// Oren–Nayar roughness σ, radians in [0, π/2] (default 0).
    pub sigma: f64,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            effects: Effects::default(),
            samples: 100_000,
            seed: 1,
            sigma: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_aliases_parse() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>().unwrap(), m);
            assert_eq!(m.name().to_uppercase().parse::<Method>().unwrap(), m);
        }
        assert_eq!("monte_carlo".parse::<Method>().unwrap(), Method::MonteCarlo);
        assert_eq!("Path-Trace".parse::<Method>().unwrap(), Method::PathTrace);
        let err = "exactly".parse::<Method>().unwrap_err().to_string();
        assert!(err.starts_with("method must be one of 'exact'"), "{err}");
    }

    #[test]
    fn effect_switches_need_exact_or_montecarlo() {
        let surface = Surface::single(0.5, std::f64::consts::FRAC_PI_2).unwrap();
        let off = ModelOptions {
            effects: Effects {
                cast_shadow: false,
                ..Effects::default()
            },
            samples: 16,
            ..ModelOptions::default()
        };
        for m in Method::ALL {
            let built = m.build(surface.clone(), &off);
            assert_eq!(built.is_ok(), m.supports_effects(), "{m}");
            if let Err(e) = built {
                assert!(e.to_string().starts_with("effects "), "{e}");
            }
        }
        // montecarlo traces the view ray: interposition stays on
        let no_interposition = ModelOptions {
            effects: Effects {
                interposition: false,
                ..Effects::default()
            },
            ..off
        };
        let e = Method::MonteCarlo
            .build(surface, &no_interposition)
            .err()
            .unwrap();
        assert!(e.to_string().starts_with("interposition "), "{e}");
    }
}

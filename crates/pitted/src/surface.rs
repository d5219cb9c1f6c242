//! Thoroughly pitted surfaces: a Lambertian plane of albedo ρ with a fraction `coverage` of its area
//! taken by pit orifices, whose apertures follow a distribution weighted by orifice area (MATH.md §4).

use crate::error::{check_angle, check_unit_range, Error};
use crate::quadrature::gauss_legendre;
use std::f64::consts::FRAC_PI_2;

/// How the apertures of the pits are distributed, by orifice area.
#[derive(Clone, Debug, PartialEq)]
pub enum ApertureDistribution {
    /// Every pit has this aperture (radians).
    Single(f64),
    /// A weighted list of `(aperture, weight)`; weights are non-negative orifice-area fractions
    /// (normalised to sum 1).
    Weighted(Vec<(f64, f64)>),
    /// Apertures uniformly distributed (by orifice area) over `[min, max]` radians, integrated by
    /// Gauss–Legendre quadrature with `nodes` points.
    Uniform {
        /// Smallest aperture, radians.
        min: f64,
        /// Largest aperture, radians.
        max: f64,
        /// Number of quadrature nodes (1 to 256).
        nodes: usize,
    },
}

impl ApertureDistribution {
    /// The Gauss–Legendre points [`ApertureDistribution::uniform`] integrates a range with: the one
    /// integration rule of the CLI's, Python's and the explorer's aperture ranges (the BRDF is
    /// smooth in the aperture, MATH.md §4).
    pub const UNIFORM_NODES: usize = 24;

    /// Apertures uniform over `[min, max]` radians, integrated with
    /// [`ApertureDistribution::UNIFORM_NODES`] points (validated when a [`Surface`] is built).
    pub fn uniform(min: f64, max: f64) -> ApertureDistribution {
        ApertureDistribution::Uniform {
            min,
            max,
            nodes: Self::UNIFORM_NODES,
        }
    }
}

/// A pitted surface: micro-scale albedo, coverage fraction of the mega-scale area by orifices, and
/// the aperture distribution. Pits never occlude one another, so the surface BRDF is
/// `coverage · Σ w_k f_pit(Ψ_k) + (1 − coverage) ρ/π`.
///
/// Argument order, as for [`Pit::new`](crate::Pit::new)`(albedo, aperture)`: the albedo first, then
/// the geometry (`coverage`, then the apertures).
///
/// ```
/// use pitted::{ApertureDistribution, Surface};
/// use std::f64::consts::FRAC_PI_2;
/// // hemispherical pits everywhere: albedo ρ cos²(Ψ/2) / (1 − ρ sin²(Ψ/2)) = 0.4 / 0.6
/// let s = Surface::single(0.8, FRAC_PI_2)?;
/// assert!((s.directional_albedo() - 2.0 / 3.0).abs() < 1e-15);
/// // no pits: the Lambertian plane
/// let flat = Surface::new(0.8, 0.0, ApertureDistribution::Single(FRAC_PI_2))?;
/// assert_eq!(flat.directional_albedo(), 0.8);
/// assert!(Surface::single(1.5, FRAC_PI_2).is_err()); // albedo outside [0, 1]
/// # Ok::<(), pitted::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    albedo: f64,
    coverage: f64,
    /// Normalised `(aperture, weight)` nodes.
    nodes: Vec<(f64, f64)>,
    distribution: ApertureDistribution,
}

impl Surface {
    /// A validated surface. `albedo` ∈ [0, 1], `coverage` ∈ [0, 1], apertures in (0, π/2].
    pub fn new(
        albedo: f64,
        coverage: f64,
        apertures: ApertureDistribution,
    ) -> Result<Surface, Error> {
        check_unit_range("albedo", albedo, 0.0, 1.0)?;
        check_unit_range("coverage", coverage, 0.0, 1.0)?;
        let nodes = match &apertures {
            ApertureDistribution::Single(a) => {
                check_aperture("aperture", *a)?;
                vec![(a.min(FRAC_PI_2), 1.0)]
            }
            ApertureDistribution::Weighted(list) => {
                if list.is_empty() {
                    return Err(Error::invalid(
                        "apertures",
                        "must list at least one aperture",
                    ));
                }
                let mut total = 0.0;
                for &(a, w) in list {
                    check_aperture("aperture", a)?;
                    if !(w.is_finite() && w >= 0.0) {
                        return Err(Error::out_of_range("aperture weight", w, "[0, ∞) (finite)"));
                    }
                    total += w;
                }
                if total <= 0.0 {
                    return Err(Error::invalid("aperture weights", "must not all be zero"));
                }
                list.iter()
                    .map(|&(a, w)| (a.min(FRAC_PI_2), w / total))
                    .collect()
            }
            ApertureDistribution::Uniform { min, max, nodes } => {
                check_aperture("aperture_min", *min)?;
                check_aperture("aperture_max", *max)?;
                if min > max {
                    return Err(Error::invalid(
                        "aperture range",
                        format!(
                            "must have aperture_min ≤ aperture_max, got {}° > {}°",
                            crate::error::format_number(min.to_degrees()),
                            crate::error::format_number(max.to_degrees())
                        ),
                    ));
                }
                if *nodes == 0 || *nodes > 256 {
                    return Err(Error::out_of_range(
                        "quadrature nodes",
                        *nodes as f64,
                        "[1, 256]",
                    ));
                }
                if min == max {
                    vec![(*min, 1.0)]
                } else {
                    gauss_legendre(*nodes)
                        .into_iter()
                        .map(|(x, w)| {
                            let a = 0.5 * (min + max) + 0.5 * (max - min) * x;
                            (a.min(FRAC_PI_2), 0.5 * w)
                        })
                        .collect()
                }
            }
        };
        Ok(Surface {
            albedo,
            coverage,
            nodes,
            distribution: apertures,
        })
    }

    /// A surface fully covered (coverage 1) with pits of one aperture.
    pub fn single(albedo: f64, aperture: f64) -> Result<Surface, Error> {
        Surface::new(albedo, 1.0, ApertureDistribution::Single(aperture))
    }

    /// Micro-scale albedo ρ.
    pub fn albedo(&self) -> f64 {
        self.albedo
    }
    /// Fraction of the mega-scale area covered by orifices.
    pub fn coverage(&self) -> f64 {
        self.coverage
    }
    /// The aperture distribution as given.
    pub fn distribution(&self) -> &ApertureDistribution {
        &self.distribution
    }
    /// The normalised `(aperture, orifice-area weight)` nodes used for evaluation.
    pub fn aperture_nodes(&self) -> &[(f64, f64)] {
        &self.nodes
    }
    /// The same surface with another albedo (validated).
    pub fn with_albedo(&self, albedo: f64) -> Result<Surface, Error> {
        check_unit_range("albedo", albedo, 0.0, 1.0)?;
        Ok(Surface {
            albedo,
            ..self.clone()
        })
    }
    /// The same surface with another coverage (validated).
    pub fn with_coverage(&self, coverage: f64) -> Result<Surface, Error> {
        check_unit_range("coverage", coverage, 0.0, 1.0)?;
        Ok(Surface {
            coverage,
            ..self.clone()
        })
    }
    /// Whether every pit is hemispherical (Ψ = 90°), as the paper's closed forms require.
    pub fn is_hemispherical(&self) -> bool {
        self.nodes
            .iter()
            .all(|&(a, w)| w == 0.0 || (a - FRAC_PI_2).abs() < 1e-12)
    }

    /// Directional albedo of the surface (independent of the incidence direction):
    /// `coverage · Σ w_k ρ cos²(Ψ_k/2)/(1 − ρ sin²(Ψ_k/2)) + (1 − coverage) ρ`.
    pub fn directional_albedo(&self) -> f64 {
        let rho = self.albedo;
        let pits: f64 = self
            .nodes
            .iter()
            .map(|&(a, w)| {
                let h2 = (0.5 * a).sin().powi(2);
                w * rho * (1.0 - h2) / (1.0 - rho * h2)
            })
            .sum();
        self.coverage * pits + (1.0 - self.coverage) * rho
    }
}

fn check_aperture(name: &'static str, a: f64) -> Result<(), Error> {
    check_angle(name, a, 0.0, FRAC_PI_2, false, "(0°, 90°]")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_messages() {
        assert!(Surface::new(0.5, 1.5, ApertureDistribution::Single(1.0))
            .unwrap_err()
            .to_string()
            .contains("coverage"));
        assert!(Surface::new(0.5, 1.0, ApertureDistribution::Weighted(vec![])).is_err());
        assert!(Surface::new(0.5, 1.0, ApertureDistribution::Weighted(vec![(1.0, -1.0)])).is_err());
        assert!(Surface::new(0.5, 1.0, ApertureDistribution::Weighted(vec![(1.0, 0.0)])).is_err());
        assert!(Surface::new(0.5, 1.0, ApertureDistribution::Weighted(vec![(2.0, 1.0)])).is_err());
        assert!(Surface::new(
            0.5,
            1.0,
            ApertureDistribution::Uniform {
                min: 1.0,
                max: 0.5,
                nodes: 8
            }
        )
        .is_err());
        assert!(Surface::new(f64::NAN, 1.0, ApertureDistribution::Single(1.0)).is_err());
    }

    #[test]
    fn uniform_nodes_cover_range() {
        let s = Surface::new(
            0.5,
            1.0,
            ApertureDistribution::Uniform {
                min: 0.2,
                max: 1.2,
                nodes: 12,
            },
        )
        .unwrap();
        let w: f64 = s.aperture_nodes().iter().map(|n| n.1).sum();
        assert!((w - 1.0).abs() < 1e-14);
        let mean: f64 = s.aperture_nodes().iter().map(|n| n.0 * n.1).sum();
        assert!((mean - 0.7).abs() < 1e-14);
    }
}

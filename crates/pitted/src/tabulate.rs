//! Tabulating a surface's BRDF for several albedos at once (colour tables, measured-BRDF exports,
//! renderer look-up tables).
//!
//! The single-scattering part is ρ times a purely geometric factor and the multiple part is a
//! closed form in ρ (MATH.md §2), and the flat part is ρ/π (MATH.md §4):
//! `f(ρ) = ρ · G(i, e) + coverage · Σ_k w_k ρ² sin²Ψ_k / (4π (1 − ρ sin²(Ψ_k/2)))`, with
//! `G = coverage · Σ_k w_k f_single,k/ρ + (1 − coverage)/π`. One evaluation of the geometry then
//! serves every channel, exactly.

use crate::brdf::{single_scattering_factor, Effects};
use crate::error::{check_unit_range, Error};
use crate::geometry::Direction;
use crate::surface::Surface;
use std::f64::consts::PI;

/// A surface's BRDF split into its geometric factor and its albedo dependence (the full model, all
/// effects on). The surface's own albedo is not used: every albedo is passed explicitly.
#[derive(Clone, Debug)]
pub struct AlbedoSeparable {
    coverage: f64,
    /// `(aperture radians, orifice-area weight)`, weights normalised.
    nodes: Vec<(f64, f64)>,
}

impl AlbedoSeparable {
    /// The separation for `surface`'s coverage and aperture distribution.
    pub fn new(surface: &Surface) -> AlbedoSeparable {
        AlbedoSeparable {
            coverage: surface.coverage(),
            nodes: surface
                .aperture_nodes()
                .iter()
                .copied()
                .filter(|&(_, w)| w > 0.0)
                .collect(),
        }
    }

    /// The geometric factor `G = f_single / ρ` of the surface (pits and flat part), sr⁻¹.
    pub fn single_factor(&self, incident: &Direction, exitant: &Direction) -> f64 {
        let mut pits = 0.0;
        if self.coverage > 0.0 {
            for &(aperture, weight) in &self.nodes {
                pits += weight
                    * single_scattering_factor(aperture, incident, exitant, Effects::default());
            }
        }
        self.coverage * pits + (1.0 - self.coverage) / PI
    }

    /// The multiply scattered part for albedo `rho` ∈ [0, 1], sr⁻¹ (direction-free).
    pub fn multiple(&self, rho: f64) -> Result<f64, Error> {
        check_unit_range("albedo", rho, 0.0, 1.0)?;
        let pits: f64 = self
            .nodes
            .iter()
            .map(|&(aperture, weight)| {
                let s2 = aperture.sin().powi(2);
                let h2 = (0.5 * aperture).sin().powi(2);
                weight * rho * rho * s2 / (4.0 * PI * (1.0 - rho * h2))
            })
            .sum();
        Ok(self.coverage * pits)
    }

    /// The BRDF for albedo `rho` from a geometric factor `single_factor` ([`Self::single_factor`]),
    /// sr⁻¹.
    pub fn brdf(&self, single_factor: f64, rho: f64) -> Result<f64, Error> {
        Ok(rho * single_factor + self.multiple(rho)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ApertureDistribution, Brdf, Exact};
    use rand::{Rng, SeedableRng};

    /// Against the exact evaluator, which evaluates each albedo separately.
    #[test]
    fn matches_exact_for_every_albedo() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(13);
        let dist = ApertureDistribution::Weighted(vec![
            (0.4, 1.0),
            (1.2, 2.0),
            (std::f64::consts::FRAC_PI_2, 1.0),
        ]);
        for _ in 0..200 {
            let coverage: f64 = rng.random();
            let i = Direction::new(rng.random::<f64>() * 1.55, rng.random::<f64>() * 6.0).unwrap();
            let e = Direction::new(rng.random::<f64>() * 1.55, rng.random::<f64>() * 6.0).unwrap();
            let surface = Surface::new(0.5, coverage, dist.clone()).unwrap();
            let sep = AlbedoSeparable::new(&surface);
            let g = sep.single_factor(&i, &e);
            for rho in [0.0, 0.1, 0.5, 0.93, 1.0] {
                let exact = Exact::new(surface.with_albedo(rho).unwrap())
                    .eval(&i, &e)
                    .total;
                let got = sep.brdf(g, rho).unwrap();
                assert!(
                    (got - exact).abs() <= 1e-13 * exact.abs().max(1e-300),
                    "{got} vs {exact}"
                );
            }
        }
        let sep = AlbedoSeparable::new(&Surface::single(1.0, 1.0).unwrap());
        assert!(sep.multiple(f64::NAN).is_err());
        assert!(sep
            .brdf(0.1, 1.5)
            .unwrap_err()
            .to_string()
            .contains("albedo"));
    }
}

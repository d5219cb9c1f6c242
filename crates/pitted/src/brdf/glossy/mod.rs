//! Pits with glossy walls (MATH.md §8): the wall model, its exact single scattering, a path tracer,
//! and the full model used for fitting.

mod pathtrace;
mod single;
mod wall;

pub use pathtrace::{GlossyEstimate, GlossyPathTrace};
pub use single::{flat_wall, glossy_pit_single};
pub use wall::{fresnel_dielectric, ggx_distribution, sample_visible_normal, smith_g1, Wall};

use crate::error::Error;
use crate::geometry::Direction;
use crate::surface::Surface;

/// A pitted surface whose walls (and the flat plane between the pits) are glossy: the matte
/// [`Surface`] (albedo ρ, coverage, apertures) with a specular weight s, GGX roughness α and index
/// of refraction η (MATH.md §8). s = 0 is the matte model.
#[derive(Clone, Debug, PartialEq)]
pub struct GlossySurface {
    surface: Surface,
    wall: Wall,
}

impl GlossySurface {
    /// A validated glossy surface: `specular` s ∈ [0, 1], `roughness` α ∈ [0, 1] (0: mirror),
    /// `ior` η ∈ (1, 3]; the wall's body albedo is the surface's.
    pub fn new(
        surface: Surface,
        specular: f64,
        roughness: f64,
        ior: f64,
    ) -> Result<GlossySurface, Error> {
        let wall = Wall::new(surface.albedo(), specular, roughness, ior)?;
        Ok(GlossySurface { surface, wall })
    }
    /// The matte surface underneath (albedo, coverage, apertures).
    pub fn surface(&self) -> &Surface {
        &self.surface
    }
    /// The wall material.
    pub fn wall(&self) -> &Wall {
        &self.wall
    }

    /// Exact single-scattering BRDF of the surface, sr⁻¹: `coverage · Σ w_k f_single(Ψ_k) +
    /// (1 − coverage) f_wall(n)` (the flat plane between pits is the same glossy wall), with the
    /// lobe's cubature to relative tolerance `tol`.
    pub fn single_scattering(&self, incident: &Direction, exitant: &Direction, tol: f64) -> f64 {
        let cov = self.surface.coverage();
        let mut pits = 0.0;
        if cov > 0.0 {
            for &(aperture, w) in self.surface.aperture_nodes() {
                if w > 0.0 {
                    pits += w * glossy_pit_single(aperture, &self.wall, incident, exitant, tol);
                }
            }
        }
        cov * pits + (1.0 - cov) * flat_wall(&self.wall, incident, exitant)
    }
}

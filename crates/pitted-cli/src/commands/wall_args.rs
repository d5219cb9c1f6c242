//! `--specular/--roughness/--ior`: the glossy wall of MATH.md §8, shared by the commands that
//! evaluate a pitted surface.

use super::common::ModelArgs;
use anyhow::{bail, Result};
use pitted::brdf::glossy::GlossySurface;
use pitted::imaging::GlossyWalls;
use pitted::{Brdf, Surface};

/// The wall material: `f_wall = (1 − s) ρ/π + s · F(η) GGX(α)` (MATH.md §8); s = 0 is matte.
#[derive(clap::Args, Clone, Debug)]
pub struct WallArgs {
    /// Specular weight s of the walls and of the plane between the pits, in [0, 1] (0: matte).
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "S",
        allow_negative_numbers = true
    )]
    pub specular: f64,
    /// GGX roughness α of the specular part: 0 (a mirror) or in [1e-10, 1].
    #[arg(
        long,
        default_value_t = 0.2,
        value_name = "A",
        allow_negative_numbers = true
    )]
    pub roughness: f64,
    /// Index of refraction η of the specular part (exact dielectric Fresnel), in (1, 3].
    #[arg(
        long,
        default_value_t = 1.5,
        value_name = "N",
        allow_negative_numbers = true
    )]
    pub ior: f64,
}

impl WallArgs {
    /// Checks the three values (one-line errors naming the flag).
    pub fn validate(&self) -> Result<()> {
        if !(self.specular.is_finite() && (0.0..=1.0).contains(&self.specular)) {
            bail!("--specular must be in [0, 1], got {}", self.specular);
        }
        let min = pitted::brdf::glossy::MIN_ROUGHNESS;
        if !(self.roughness.is_finite()
            && (self.roughness == 0.0 || (min..=1.0).contains(&self.roughness)))
        {
            bail!(
                "--roughness must be 0 (a mirror) or in [1e-10, 1] (sharper lobes are not \
                 resolved in double precision), got {}",
                self.roughness
            );
        }
        if !(self.ior.is_finite() && self.ior > 1.0 && self.ior <= 3.0) {
            bail!("--ior must be in (1, 3], got {}", self.ior);
        }
        Ok(())
    }

    /// Whether the walls are glossy (s > 0).
    pub fn is_glossy(&self) -> Result<bool> {
        self.validate()?;
        Ok(self.specular > 0.0)
    }

    /// The glossy surface of these walls on `surface`.
    pub fn glossy_surface(&self, surface: Surface) -> Result<GlossySurface> {
        self.validate()?;
        Ok(GlossySurface::new(
            surface,
            self.specular,
            self.roughness,
            self.ior,
        )?)
    }

    /// The glossy model for `--method exact` (exact single scattering + effective-albedo
    /// interreflection) or `--method pathtrace`; `None` for matte walls.
    pub fn model(&self, surface: &Surface, model: &ModelArgs) -> Result<Option<Box<dyn Brdf>>> {
        if !self.is_glossy()? {
            return Ok(None);
        }
        model.check_samples()?;
        let glossy = self.glossy_surface(surface.clone())?;
        let options = pitted::brdf::ModelOptions {
            effects: model.effects(),
            samples: model.samples,
            seed: model.seed,
            sigma: model.sigma.to_radians(),
        };
        Ok(Some(model.method.core().build_glossy(glossy, &options)?))
    }
}

/// The glossy walls of the imaging commands: the wall of [`WallArgs`] and the path tracing of the
/// light interreflected inside the pits (`pitted::imaging::glossy`).
#[derive(clap::Args, Clone, Debug)]
pub struct ImageWallArgs {
    #[command(flatten)]
    pub wall: WallArgs,
    /// Paths per sample tracing the light interreflected by glossy walls, in [1, 4096] (more: less
    /// noise; the statistics report its standard error). Unused for matte walls (exact).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub glossy_paths: u32,
}

impl ImageWallArgs {
    /// The walls for an image with the path seed `seed`; `None` for matte walls (s = 0).
    pub fn walls(&self, seed: u64) -> Result<Option<GlossyWalls>> {
        if !self.wall.is_glossy()? {
            return Ok(None);
        }
        if self.wall.roughness == 0.0 {
            bail!("--roughness must be in (0, 1] for images with --specular (a mirror's highlight under a point source has no area), got 0");
        }
        if self.glossy_paths == 0 || self.glossy_paths > pitted::imaging::MAX_GLOSSY_PATHS {
            bail!(
                "--glossy-paths must be in [1, 4096], got {}",
                self.glossy_paths
            );
        }
        Ok(Some(
            GlossyWalls::new(self.wall.specular, self.wall.roughness, self.wall.ior)?
                .with_paths(self.glossy_paths)?
                .with_seed(seed),
        ))
    }
}

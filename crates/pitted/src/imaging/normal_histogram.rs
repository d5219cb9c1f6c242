//! The radiance histogram of a pit seen and lit along the normal, in closed form (paper §4.2:
//! "in this case it is not hard to find an analytical expression for the histogram").
//!
//! At normal incidence nothing in the cavity is in cast shadow (the shadow cap about −n has
//! radius Ψ ≤ 90° and does not meet the cap of normals K, MATH.md §2), so a cavity point with
//! normal at angle θ from n has radiance `L = (ρ/π)(cos θ + H_d)` per unit normal irradiance,
//! with the uniform diffuse irradiance `H_d` of paper eq. 11. Seen along the normal, the image
//! area of the normals in `[θ, θ + dθ]` is `2π sin θ cos θ dθ` (area `dω` times the
//! foreshortening `cos θ`), out of the orifice's `π sin²Ψ`. With `u = cos θ = πL/ρ − H_d`, the
//! density per unit radiance is `p(L) = 2π u / (ρ sin²Ψ)` on `[ρ(cos Ψ + H_d)/π, ρ(1 + H_d)/π]`:
//! it rises linearly to its mode at the brightest radiance, the centre of the pit.

use crate::error::Error;
use crate::pit::Pit;
use std::f64::consts::PI;

/// The closed-form radiance histogram of one pit under normal incidence and normal view (cavity
/// only, area-weighted as in the image).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalIncidenceHistogram {
    pit: Pit,
}

impl NormalIncidenceHistogram {
    /// The histogram of `pit` (any aperture and albedo > 0).
    pub fn new(pit: Pit) -> Result<NormalIncidenceHistogram, Error> {
        if pit.albedo() <= 0.0 {
            return Err(Error::invalid(
                "albedo",
                "must be in (0, 1] for a radiance histogram (a black pit has one radiance, 0)",
            ));
        }
        Ok(NormalIncidenceHistogram { pit })
    }
    /// The range of radiances `(lowest, highest)` per unit normal irradiance: the rim
    /// `ρ(cos Ψ + H_d)/π` and the centre `ρ(1 + H_d)/π`.
    pub fn range(&self) -> (f64, f64) {
        let (rho, hd) = (self.pit.albedo(), self.pit.diffuse_irradiance(1.0));
        (
            rho / PI * (self.pit.aperture().cos() + hd),
            rho / PI * (1.0 + hd),
        )
    }
    /// Probability density per unit radiance at radiance `l` (0 outside [`Self::range`]).
    pub fn density(&self, l: f64) -> f64 {
        let (lo, hi) = self.range();
        if !(lo..=hi).contains(&l) {
            return 0.0;
        }
        let rho = self.pit.albedo();
        let u = PI * l / rho - self.pit.diffuse_irradiance(1.0);
        2.0 * PI * u / (rho * self.pit.aperture().sin().powi(2))
    }
    /// The fraction of the cavity's image area with radiance in `[a, b]` (the integral of the
    /// density, in closed form: `(u_b² − u_a²)/sin²Ψ` with the clamped `u`).
    pub fn fraction(&self, a: f64, b: f64) -> f64 {
        let (lo, hi) = self.range();
        let rho = self.pit.albedo();
        let hd = self.pit.diffuse_irradiance(1.0);
        let u = |l: f64| PI * l.clamp(lo, hi) / rho - hd;
        let (ua, ub) = (u(a.min(b)), u(a.max(b)));
        (ub * ub - ua * ua) / self.pit.aperture().sin().powi(2)
    }
    /// The mode: the highest radiance, where the density is largest (`2π/(ρ sin²Ψ)`).
    pub fn mode(&self) -> f64 {
        self.range().1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::imaging::histogram::HistogramSpec;
    use crate::imaging::texton::{texton_histogram, TextonSettings};
    use crate::imaging::{Albedo, Scene};
    use crate::Direction;

    #[test]
    fn integrates_to_one_and_matches_its_fraction() {
        for (psi, rho) in [(90f64, 1.0), (45.0, 0.5), (20.0, 0.9)] {
            let h =
                NormalIncidenceHistogram::new(Pit::new(rho, psi.to_radians()).unwrap()).unwrap();
            let (lo, hi) = h.range();
            assert!((h.fraction(lo, hi) - 1.0).abs() < 1e-12);
            // midpoint rule on the density, independent of the closed-form fraction
            let n = 20_000;
            let dl = (hi - lo) / n as f64;
            let s: f64 = (0..n)
                .map(|k| h.density(lo + (k as f64 + 0.5) * dl) * dl)
                .sum();
            assert!((s - 1.0).abs() < 1e-8, "{s}");
        }
    }

    #[test]
    fn agrees_with_a_rendered_texton() {
        // the texton renderer traces rays into the cavity: an independent route to the same areas
        let pit = Pit::new(0.8, 70f64.to_radians()).unwrap();
        let h = NormalIncidenceHistogram::new(pit).unwrap();
        let (lo, hi) = h.range();
        let spec = HistogramSpec {
            bins: 8,
            range: Some((lo, hi)),
            include_plane: false,
        };
        let n = Direction::new(0.0, 0.0).unwrap();
        let scene = Scene::new(n, n, Albedo::Grey(0.8));
        let settings = TextonSettings {
            width: 200,
            height: 200,
            samples_per_pixel: 4,
            ..TextonSettings::default()
        };
        let hist = texton_histogram(pit.aperture(), &scene, &settings, &spec).unwrap();
        for k in 0..hist.bins() {
            let (a, b) = hist.bin_edges(k);
            let expected = h.fraction(a, b);
            assert!(
                (hist.fraction(k) - expected).abs() < 0.01,
                "bin {k}: {} vs {expected}",
                hist.fraction(k)
            );
        }
    }
}

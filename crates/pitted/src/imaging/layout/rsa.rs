//! Random sequential adsorption: pits at uniformly random positions, each redrawn until it
//! overlaps no earlier pit (equal discs jam near coverage 0.547).

use super::OverlapGrid;
use super::{closer_with, Generator, PlacedPit, RSA_TRIES_PER_PIT};
use crate::error::Error;
use rand::Rng;
use std::f64::consts::PI;

impl Generator<'_> {
    /// Draws pits (diameter, aperture) until their area meets the coverage.
    fn draw_pits(&mut self) -> Vec<(f64, f64)> {
        let mut drawn = Vec::new();
        let mut total = 0.0;
        while total < self.target_area {
            let diameter = self.spec.diameters.sample(self.rng);
            let aperture = self.apertures.sample(self.rng);
            let area = PI / 4.0 * diameter * diameter;
            if !closer_with(total, area, self.target_area) {
                break;
            }
            drawn.push((diameter, aperture));
            total += area;
        }
        drawn
    }

    /// Random sequential adsorption: the pits are drawn first and placed largest first, each at
    /// uniformly random positions until it overlaps no earlier pit (so the realised diameters are
    /// exactly the drawn ones, and large pits are not left without room at the end).
    pub(super) fn rsa(&mut self) -> Result<Vec<PlacedPit>, Error> {
        let (w, h) = (self.spec.width, self.spec.height);
        let (_, d_max) = self.spec.diameters.bounds();
        let mut drawn = self.draw_pits();
        drawn.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut grid = OverlapGrid::new(w, h, d_max, 1.0);
        let mut pits: Vec<PlacedPit> = Vec::with_capacity(drawn.len());
        let mut placed = 0.0;
        for (diameter, aperture) in drawn {
            let mut tries = 0;
            loop {
                let x = self.rng.random::<f64>() * w;
                let y = self.rng.random::<f64>() * h;
                if grid.overlapping(&pits, x, y, diameter).is_none() {
                    grid.insert(pits.len(), x, y);
                    pits.push(PlacedPit {
                        x,
                        y,
                        diameter,
                        aperture,
                    });
                    placed += PI / 4.0 * diameter * diameter;
                    break;
                }
                tries += 1;
                if tries >= RSA_TRIES_PER_PIT {
                    return Err(self.unreachable(
                        placed / (w * h),
                        &format!(
                            "no free place for a pit in {RSA_TRIES_PER_PIT} tries; random sequential \
                             adsorption of equal discs jams near 0.547: use a lower coverage or the \
                             hex layout"
                        ),
                    ));
                }
            }
        }
        Ok(pits)
    }
}

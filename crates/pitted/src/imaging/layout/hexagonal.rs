//! The hexagonal layout: a hexagonal lattice fitted to the periodic patch, spaced for the
//! coverage (up to π/(2√3) ≈ 0.9069 for equal discs), thinned at random to meet it exactly.

use super::{DiameterDistribution, Generator, PlacedPit};
use crate::error::Error;

impl Generator<'_> {
    /// A hexagonal lattice fitted to the periodic patch.
    pub(super) fn hexagonal(&mut self) -> Result<Vec<PlacedPit>, Error> {
        let (w, h) = (self.spec.width, self.spec.height);
        let (_, d_max) = self.spec.diameters.bounds();
        let fixed = matches!(self.spec.diameters, DiameterDistribution::Fixed(_));
        let margin = if fixed { 1.0 } else { 1.02 };
        let needed = (self.target_area * margin / self.spec.diameters.mean_area()).ceil();
        let mut best: Option<(f64, usize, usize)> = None;
        let mut densest = 0usize;
        let nx_max = (w / d_max).floor() as usize;
        for nx in 1..=nx_max {
            let ax = w / nx as f64;
            // row spacing: two rows apart (same x) and the diagonal neighbour must be ≥ d_max away
            let ay_min = (0.5 * d_max).max((d_max * d_max - 0.25 * ax * ax).max(0.0).sqrt());
            let ny_max = 2 * ((h / ay_min * (1.0 + 1e-12)).floor() as usize / 2);
            if ny_max < 2 {
                continue;
            }
            densest = densest.max(nx * ny_max);
            let ny = (2 * ((needed / nx as f64 / 2.0).ceil() as usize)).max(2);
            if ny > ny_max {
                continue;
            }
            let ay = h / ny as f64;
            let regularity = ((ay / ax) / (0.75f64).sqrt()).ln().abs();
            let excess = (nx * ny) as f64 / needed.max(1.0) - 1.0;
            let score = regularity + 2.0 * excess;
            match best {
                Some((s, _, _)) if s <= score => {}
                _ => best = Some((score, nx, ny)),
            }
        }
        let Some((_, nx, ny)) = best else {
            let reached = densest as f64 * self.spec.diameters.mean_area() / (w * h);
            return Err(self.unreachable(
                reached.min(self.spec.coverage),
                &format!(
                    "the densest hexagonal lattice that fits the patch with diameters up to {d_max} \
                     covers {reached:.4}"
                ),
            ));
        };
        let (ax, ay) = (w / nx as f64, h / ny as f64);
        let mut sites = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let x = (i as f64 + 0.5 + 0.5 * (j % 2) as f64) * ax;
                sites.push((x.rem_euclid(w), (j as f64 + 0.5) * ay));
            }
        }
        self.thin(&sites, "the hexagonal lattice has too few sites")
    }
}

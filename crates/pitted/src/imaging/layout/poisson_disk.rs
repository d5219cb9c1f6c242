//! Blue noise: Bridson's maximal Poisson-disk sampling of the centres on the periodic patch, with a
//! minimum spacing calibrated for the coverage, thinned at random to meet it.

use super::OverlapGrid;
use super::{Generator, PlacedPit};
use crate::error::Error;
use rand::Rng;
use std::f64::consts::PI;

impl Generator<'_> {
    /// Poisson-disk sampling with a spacing factor calibrated for the coverage, then thinned.
    pub(super) fn poisson_disk(&mut self) -> Result<Vec<PlacedPit>, Error> {
        let (w, h) = (self.spec.width, self.spec.height);
        let (_, d_max) = self.spec.diameters.bounds();
        if self.target_area == 0.0 {
            return Ok(Vec::new());
        }
        let target = self.spec.coverage;
        // The maximal sets' coverage scales as 1/s²: calibrate on a small periodic patch.
        let d_mean = (4.0 / PI * self.spec.diameters.mean_area()).sqrt();
        let mut s: f64 = 1.2;
        let patch = (30.0 * d_mean).max(4.0 * d_max) * s;
        let calibration = self.poisson_pits(patch, patch, s);
        let covered = calibration.iter().map(PlacedPit::area).sum::<f64>() / (patch * patch);
        s = (s * (covered / (target * 1.03)).sqrt()).max(1.0);
        let mut reached = 0.0;
        for _ in 0..8 {
            let pits = self.poisson_pits(w, h, s);
            let area: f64 = pits.iter().map(PlacedPit::area).sum();
            reached = area / (w * h);
            if area >= self.target_area * 1.005 {
                return Ok(self.keep_random_subset(pits));
            }
            if s == 1.0 {
                break;
            }
            s = (s * (area / (self.target_area * 1.03)).sqrt().min(0.99)).max(1.0);
        }
        Err(self.unreachable(
            reached.min(target),
            "even touching Poisson-disk pits cover no more; use the hex layout",
        ))
    }

    /// Bridson's maximal Poisson-disk sampling on the periodic patch `[0, w) × [0, h)`, for discs of
    /// random diameters: centres at least `s (d₁ + d₂)/2` apart (`s ≥ 1`). Each drawn pit is tried at
    /// 30 random places in the annulus `[r, 2r]`, `r = s (d_active + d)/2`, around random active pits
    /// until it fits; a pit that does not fit around an active pit retires that pit and is tried
    /// around the next, so the realised diameters are the drawn ones in order.
    fn poisson_pits(&mut self, w: f64, h: f64, s: f64) -> Vec<PlacedPit> {
        const CANDIDATES: usize = 30;
        let (_, d_max) = self.spec.diameters.bounds();
        let mut grid = OverlapGrid::new(w, h, s * d_max, s);
        let draw = |g: &mut Self| PlacedPit {
            x: 0.0,
            y: 0.0,
            diameter: g.spec.diameters.sample(g.rng),
            aperture: g.apertures.sample(g.rng),
        };
        let mut pending = draw(self);
        let first = PlacedPit {
            x: self.rng.random::<f64>() * w,
            y: self.rng.random::<f64>() * h,
            ..pending
        };
        let mut pits = vec![first];
        grid.insert(0, first.x, first.y);
        let mut active: Vec<u32> = vec![0];
        pending = draw(self);
        while !active.is_empty() {
            let a = self.rng.random_range(0..active.len());
            let around = pits[active[a] as usize];
            let r0 = 0.5 * s * (around.diameter + pending.diameter);
            let mut found = false;
            for _ in 0..CANDIDATES {
                let r = r0 * (1.0 + 3.0 * self.rng.random::<f64>()).sqrt();
                let t = 2.0 * PI * self.rng.random::<f64>();
                let x = (around.x + r * t.cos())
                    .rem_euclid(w)
                    .min(w * (1.0 - f64::EPSILON));
                let y = (around.y + r * t.sin())
                    .rem_euclid(h)
                    .min(h * (1.0 - f64::EPSILON));
                if grid.overlapping(&pits, x, y, pending.diameter).is_none() {
                    grid.insert(pits.len(), x, y);
                    active.push(pits.len() as u32);
                    pits.push(PlacedPit { x, y, ..pending });
                    pending = draw(self);
                    found = true;
                    break;
                }
            }
            if !found {
                active.swap_remove(a);
            }
        }
        pits
    }
}

#[cfg(test)]
mod tests {
    use super::super::{wrap_delta, ApertureSampler, DiameterDistribution, LayoutKind, LayoutSpec};
    use super::*;
    use crate::surface::ApertureDistribution;
    use rand::SeedableRng;
    use rand_pcg::Pcg64Mcg;

    #[test]
    fn poisson_pits_keep_their_spacing() {
        let spec = LayoutSpec {
            kind: LayoutKind::PoissonDisk,
            width: 60.0,
            height: 40.0,
            coverage: 0.3,
            diameters: DiameterDistribution::Uniform { min: 1.0, max: 3.0 },
            apertures: ApertureDistribution::Single(1.0),
            seed: 3,
        };
        let mut rng = Pcg64Mcg::seed_from_u64(3);
        let mut g = Generator {
            spec: &spec,
            apertures: ApertureSampler::new(&spec.apertures).unwrap(),
            rng: &mut rng,
            target_area: 0.3 * 2400.0,
        };
        let s = 1.4;
        let p = g.poisson_pits(60.0, 40.0, s);
        for a in 0..p.len() {
            for b in 0..a {
                let dx = wrap_delta(p[a].x - p[b].x, 60.0);
                let dy = wrap_delta(p[a].y - p[b].y, 40.0);
                let min = 0.5 * s * (p[a].diameter + p[b].diameter);
                assert!(dx * dx + dy * dy >= min * min * (1.0 - 1e-9));
            }
        }
        // equal pits: maximal, hardly any room left for another
        let fixed = LayoutSpec {
            diameters: DiameterDistribution::Fixed(2.0),
            ..spec.clone()
        };
        let mut rng = Pcg64Mcg::seed_from_u64(4);
        let mut g = Generator {
            spec: &fixed,
            apertures: ApertureSampler::new(&spec.apertures).unwrap(),
            rng: &mut rng,
            target_area: 0.3 * 2400.0,
        };
        let p = g.poisson_pits(60.0, 40.0, s);
        let mut free = 0;
        for k in 0..2000 {
            let (x, y) = ((k % 50) as f64 * 1.2, (k / 50) as f64 * 1.0);
            let fits = p.iter().all(|q| {
                let dx = wrap_delta(x - q.x, 60.0);
                let dy = wrap_delta(y - q.y, 40.0);
                (dx * dx + dy * dy).sqrt() >= s * 2.0
            });
            free += fits as usize;
        }
        assert!(free < 20, "{free}");
    }
}

//! The glossy accuracy sweep, shared by the release-only examples that measure the glossy model
//! against path tracing (`examples/glossy_accuracy.rs`, `examples/glossy_words.rs`, included
//! there by path), so that their tables in the README and MATH.md §8 are over the same 72 cases.

use pitted::brdf::glossy::GlossySurface;
use pitted::{ApertureDistribution, Surface};

/// The examples' command line `[paths] [part/parts]`: the number of paths (`default_paths` when
/// absent or malformed) and part k of n (every n-th wall, so that several processes share the
/// sweep; `(0, 1)` by default).
pub fn arguments(default_paths: u64) -> (u64, usize, usize) {
    let args: Vec<String> = std::env::args().collect();
    let paths: u64 = args
        .get(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(default_paths);
    let (part, parts) = args
        .get(2)
        .and_then(|a| {
            let (k, n) = a.split_once('/')?;
            Some((k.parse::<usize>().ok()?, n.parse::<usize>().ok()?))
        })
        .unwrap_or((0, 1));
    (paths, part, parts)
}

/// A wall of the sweep: (ρ, Ψ in degrees, s, α).
pub type Wall = (f64, f64, f64, f64);

/// The 12 walls (ρ, Ψ in degrees, s, α): every s of issue 15's brief with each α and Ψ, ρ varied.
pub fn walls() -> Vec<Wall> {
    let mut walls = Vec::new();
    for (k, &s) in [0.2, 0.5, 0.8, 1.0].iter().enumerate() {
        for (a, &alpha) in [0.05, 0.2, 0.5].iter().enumerate() {
            let psi = [30.0, 60.0, 90.0][(a + k) % 3];
            let rho = [0.9, 0.5, 0.8, 0.3][(a + 2 * k) % 4];
            walls.push((rho, psi, s, alpha));
        }
    }
    walls
}

/// The walls of part `part` of `parts` (every `parts`-th from the `part`-th), with their index in
/// [`walls`] (the examples seed their tracers with it), each as its glossy surface (coverage 1,
/// η = 1.5) and its `(ρ, Ψ°, s, α)`.
pub fn walls_of_part(part: usize, parts: usize) -> Vec<(usize, GlossySurface, Wall)> {
    walls()
        .into_iter()
        .enumerate()
        .filter(|(k, _)| k % parts == part)
        .map(|(k, (rho, psi, s, alpha))| {
            let surface =
                Surface::new(rho, 1.0, ApertureDistribution::Single(psi.to_radians())).unwrap();
            let glossy = GlossySurface::new(surface, s, alpha, 1.5).unwrap();
            (k, glossy, (rho, psi, s, alpha))
        })
        .collect()
}

/// The 6 geometries (θi, φi, θo, φo) in degrees: normal, the plane of incidence, off-plane, near
/// the mirror direction, grazing; the first is a retro-reflection (skipped where the mirror model
/// diverges).
pub const SWEEP_GEOMETRIES: [(f64, f64, f64, f64); 6] = [
    (0.0, 0.0, 0.0, 0.0),
    (30.0, 0.0, 30.0, 180.0),
    (45.0, 0.0, 30.0, 90.0),
    (60.0, 0.0, 60.0, 0.0),
    (75.0, 0.0, 70.0, 180.0),
    (80.0, 0.0, 80.0, 150.0),
];

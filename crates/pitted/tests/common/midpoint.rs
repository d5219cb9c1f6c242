//! The midpoint rule on a polar cap, shared by the glossy tests' quadratures and the release-only
//! `examples/mirror_bruteforce.rs` (included by path): independent of the library's quadrature.

use std::f64::consts::PI;

/// The midpoint rule on θ ∈ [0, `theta_max`], φ ∈ [0, 2π) with `n_theta` × `n_phi` cells: the
/// cell's dθ dφ and the cells' midpoints (θ, φ), θ-major. The integrand carries the sin θ of the
/// solid angle itself.
pub fn polar_midpoint(
    theta_max: f64,
    n_theta: usize,
    n_phi: usize,
) -> (f64, impl Iterator<Item = (f64, f64)>) {
    let cell = (theta_max / n_theta as f64) * (2.0 * PI / n_phi as f64);
    let nodes = (0..n_theta).flat_map(move |a| {
        let theta = theta_max * (a as f64 + 0.5) / n_theta as f64;
        (0..n_phi).map(move |b| (theta, 2.0 * PI * (b as f64 + 0.5) / n_phi as f64))
    });
    (cell, nodes)
}

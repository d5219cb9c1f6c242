//! What the core's test binaries share (each has `mod common;`): the independent quadrature
//! nodes of the reference integrals, the measured data ([`data`]) and the fuzz inputs
//! ([`fuzz`]); the CLI's tests include those two modules by path.
#![allow(dead_code)] // each test binary uses its own part

pub mod data;
pub mod fuzz;

use std::f64::consts::PI;

/// Gauss–Legendre nodes and weights on [-1, 1], `n` of them, by Newton's method on the
/// three-term recurrence (independent of the library's quadrature).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let mut x = (PI * (k as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..80 {
                let (mut p0, mut p1) = (1.0, x);
                for m in 2..=n {
                    let p2 = ((2 * m - 1) as f64 * x * p1 - (m - 1) as f64 * p0) / m as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

//! The landing table's independent reference, shared by `tests/glossy_landing.rs` and the
//! release-only `examples/glossy_landing.rs` (included there by path): a Monte Carlo estimate of
//! the lobe's first-bounce landing fraction T(θ) and reflected power ⟨A⟩_lit(θ) that samples GGX
//! normals by the distribution of normals (not the visible normals the table's rule uses) with a
//! hard landing test.

use pitted::brdf::glossy::{fresnel_dielectric, smith_g1};
use pitted::Vec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::PI;

/// Where the ray `p + t d` meets the unit sphere about `center` (p inside or on it).
pub fn next_point(p: Vec3, d: Vec3, center: Vec3) -> Vec3 {
    let o = p - center;
    let b = o.dot(d);
    let c = o.dot(o) - 1.0;
    p + d * (-b + (b * b - c).max(0.0).sqrt())
}

/// Monte Carlo `(T, ⟨A⟩_lit)` with standard errors.
pub fn monte_carlo(psi: f64, alpha: f64, theta: f64, n: usize, seed: u64) -> [(f64, f64); 2] {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let d = Vec3::new(theta.sin(), 0.0, theta.cos());
    let center = Vec3::new(0.0, 0.0, psi.cos());
    let mut sums = [(0.0, 0.0); 2];
    for _ in 0..n {
        let r = psi.sin() * rng.random::<f64>().sqrt();
        let phi = 2.0 * PI * rng.random::<f64>();
        let x = next_point(Vec3::new(r * phi.cos(), r * phi.sin(), 0.0), -d, center);
        let m = (center - x).normalized();
        let ci = m.dot(d);
        // GGX normal from D(h)(h·m): tan²θ = α² u / (1 − u)
        let u: f64 = rng.random();
        let t2 = alpha * alpha * u / (1.0 - u);
        let ct = 1.0 / (1.0 + t2).sqrt();
        let st = (1.0 - ct * ct).max(0.0).sqrt();
        let ph = 2.0 * PI * rng.random::<f64>();
        let (b, c) = m.orthonormal_pair();
        let h = b * (st * ph.cos()) + c * (st * ph.sin()) + m * ct;
        let dh = d.dot(h);
        let o = h * (2.0 * dh) - d;
        let co = m.dot(o);
        let mut w = 0.0;
        if ci > 0.0 && co > 0.0 && dh > 0.0 {
            w = fresnel_dielectric(dh, 1.5) * smith_g1(ci, alpha) * smith_g1(co, alpha) * dh
                / (ci * ct);
        }
        let lands = if next_point(x, o, center).z < 0.0 {
            w
        } else {
            0.0
        };
        for (s, v) in sums.iter_mut().zip([lands, w]) {
            s.0 += v;
            s.1 += v * v;
        }
    }
    let nf = n as f64;
    sums.map(|(a, b)| {
        let mean = a / nf;
        (mean, ((b / nf - mean * mean) / (nf - 1.0)).max(0.0).sqrt())
    })
}

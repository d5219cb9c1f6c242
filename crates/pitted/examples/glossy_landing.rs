//! The landing table's own accuracy and cost (release only): `T(θ)` and `⟨A⟩_lit(θ)` of
//! `LandingTable` against a Monte Carlo estimate with 4·10⁶ samples per point (GGX normals sampled
//! by D(h)(h·m), hard landing test), and the time to build one table.
//! `cargo run --release -p pitted --example glossy_landing [samples]`

use pitted::brdf::glossy::{fresnel_dielectric, smith_g1, LandingTable, LobeAlbedo};
use pitted::Vec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::PI;

fn next_point(p: Vec3, d: Vec3, center: Vec3) -> Vec3 {
    let o = p - center;
    let b = o.dot(d);
    let c = o.dot(o) - 1.0;
    p + d * (-b + (b * b - c).max(0.0).sqrt())
}

fn monte_carlo(psi: f64, alpha: f64, theta: f64, n: usize, seed: u64) -> [(f64, f64); 2] {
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

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(4_000_000);
    let (mut worst_t, mut worst_a): (f64, f64) = (0.0, 0.0);
    println!("psi alpha theta | T table mc se | A table mc se (errors relative to A)");
    for &psi in &[30f64, 60.0, 90.0] {
        for &alpha in &[0.05, 0.2, 0.5] {
            let lobe = LobeAlbedo::new(alpha, 1.5);
            let t0 = std::time::Instant::now();
            let table = LandingTable::new(psi.to_radians(), alpha, 1.5, &lobe);
            let dt = t0.elapsed().as_secs_f64();
            for &theta in &[0f64, 30.0, 60.0, 80.0] {
                let th = theta.to_radians();
                let [(t, ts), (a, as_)] = monte_carlo(psi.to_radians(), alpha, th, n, 3);
                let (tt, ta) = (table.landing(th), table.reflected(th));
                worst_t = worst_t.max(((tt - t).abs() - 3.0 * ts).max(0.0) / a);
                worst_a = worst_a.max(((ta - a).abs() - 3.0 * as_).max(0.0) / a);
                println!(
                    "{psi} {alpha} {theta} | {tt:.5} {t:.5} {ts:.1e} | {ta:.5} {a:.5} {as_:.1e} | dT/A {:+.1e} dA/A {:+.1e} | build {:.2} ms",
                    (tt - t) / a,
                    (ta - a) / a,
                    dt * 1e3
                );
            }
        }
    }
    println!("worst excess over 3 s.e., relative to A: T {worst_t:.1e}, A {worst_a:.1e}");
}

//! The landing table's own accuracy and cost (release only): `T(θ)` and `⟨A⟩_lit(θ)` of
//! `LandingTable` against a Monte Carlo estimate with 4·10⁶ samples per point (GGX normals sampled
//! by D(h)(h·m), hard landing test), and the time to build one table.
//! `cargo run --release -p pitted --example glossy_landing [samples]`

#[path = "../tests/common/landing_mc.rs"]
mod landing_mc;

use landing_mc::monte_carlo;
use pitted::brdf::glossy::{LandingTable, LobeAlbedo};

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

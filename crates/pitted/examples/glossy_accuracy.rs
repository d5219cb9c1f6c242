//! Accuracy of the glossy model's multiple scattering against path tracing (release only; prints a
//! table). `cargo run --release -p pitted --example glossy_accuracy [paths]`.

use pitted::brdf::glossy::{Glossy, GlossyPathTrace, GlossySurface};
use pitted::{Brdf, Direction, Surface};

fn main() {
    let paths: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(400_000);
    let walls = [
        (0.8, 90.0, 0.5, 0.2),
        (0.9, 60.0, 1.0, 0.3),
        (0.5, 90.0, 1.0, 0.05),
        (0.95, 80.0, 0.3, 0.5),
        (0.3, 45.0, 0.8, 0.1),
    ];
    let geometries = [
        (0.0, 0.0, 0.0, 0.0),
        (30.0, 0.0, 30.0, 180.0),
        (45.0, 0.0, 30.0, 90.0),
        (60.0, 0.0, 60.0, 0.0),
        (75.0, 0.0, 70.0, 180.0),
        (80.0, 0.0, 80.0, 150.0),
    ];
    println!("rho psi s alpha | ti phi_i to phi_o | model pt stderr | (model-pt)/total z");
    let mut worst: f64 = 0.0;
    for (k, &(rho, psi, s, alpha)) in walls.iter().enumerate() {
        let surface = Surface::single(rho, f64::to_radians(psi)).unwrap();
        let g = GlossySurface::new(surface, s, alpha, 1.5).unwrap();
        let model = Glossy::new(g.clone()).with_tolerance(1e-8);
        let pt = GlossyPathTrace::new(g, paths, 1000 + k as u64).unwrap();
        for &(ti, pi, to, po) in &geometries {
            let i = Direction::new(f64::to_radians(ti), f64::to_radians(pi)).unwrap();
            let e = Direction::new(f64::to_radians(to), f64::to_radians(po)).unwrap();
            let v = model.eval(&i, &e);
            let est = pt.estimate(&i, &e);
            let t = est.single + est.multiple;
            let rel = (v.total - t) / t;
            worst = worst.max(rel.abs());
            println!(
                "{rho} {psi} {s} {alpha} | {ti} {pi} {to} {po} | {:.6} {:.6} {:.1e} | {:+.2e} z {:+.1} (mult model {:.5} pt {:.5})",
                v.total,
                t,
                est.total_stderr,
                rel,
                (v.total - t) / est.total_stderr,
                v.multiple,
                est.multiple
            );
        }
    }
    println!("worst |relative difference| {worst:.2e}");
}

//! The mirror pit's interreflections by the chord geometry against path tracing at small roughness
//! (release only; prints a table). `cargo run --release -p pitted --example glossy_mirror [paths]`.

use pitted::brdf::glossy::{mirror_pit_chains, GlossyPathTrace, GlossySurface};
use pitted::{Direction, Surface};

fn main() {
    let paths: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000);
    let geometries = [
        (0.0, 0.0, 10.0, 0.0),
        (10.0, 0.0, 20.0, 30.0),
        (30.0, 0.0, 30.0, 180.0),
        (45.0, 0.0, 30.0, 90.0),
        (60.0, 0.0, 50.0, 0.0),
        (75.0, 0.0, 70.0, 180.0),
        (80.0, 0.0, 60.0, 150.0),
    ];
    println!("psi alpha | ti phi_i to phi_o | chords(k>=2) pt_multiple stderr | z");
    for &psi in &[90.0f64, 60.0, 30.0] {
        for &alpha in &[0.01f64, 0.02, 0.05, 0.1, 0.2] {
            let surface = Surface::single(0.0, psi.to_radians()).unwrap();
            let g = GlossySurface::new(surface, 1.0, alpha, 1.5).unwrap();
            let pt = GlossyPathTrace::new(g.clone(), paths, 7).unwrap();
            for &(ti, pi, to, po) in &geometries {
                let i = Direction::from_degrees(ti, pi).unwrap();
                let e = Direction::from_degrees(to, po).unwrap();
                let c = mirror_pit_chains(psi.to_radians(), g.wall(), &i, &e, 2);
                let est = pt.estimate(&i, &e);
                let se = est.total_stderr.hypot(est.single_stderr);
                println!(
                    "{psi} {alpha} | {ti} {pi} {to} {po} | {c:.6} {:.6} {se:.1e} | {:+.1}",
                    est.multiple,
                    (c - est.multiple) / se
                );
            }
        }
    }
}

//! The mirror pit's interreflections by the chord geometry against path tracing at small roughness
//! (release only; prints a table). `cargo run --release -p pitted --example glossy_mirror [paths]`
//! compares the pure-specular chains (s = 1, black body) for α = 0.01…0.2; `[paths] full` compares
//! the whole mirror model (s < 1 included) with path tracing at α = 0.01.

#[path = "../tests/common/geometries.rs"]
mod geometries;

use geometries::GEOMETRIES;
use pitted::brdf::glossy::{mirror_pit_chains, Glossy, GlossyPathTrace, GlossySurface};
use pitted::{Brdf, Direction, Surface};

fn main() {
    let paths: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000);
    if std::env::args().nth(2).as_deref() == Some("full") {
        full(paths, &GEOMETRIES);
        return;
    }
    println!("psi alpha | ti phi_i to phi_o | chords(k>=2) pt_multiple stderr | z");
    for &psi in &[90.0f64, 60.0, 30.0] {
        for &alpha in &[0.01f64, 0.02, 0.05, 0.1, 0.2] {
            let surface = Surface::single(0.0, psi.to_radians()).unwrap();
            let g = GlossySurface::new(surface, 1.0, alpha, 1.5).unwrap();
            // at least the tracer's 10/α² paths
            let paths = paths.max(GlossyPathTrace::min_samples(alpha).ceil() as u64);
            let pt = GlossyPathTrace::new(g.clone(), paths, 7).unwrap();
            for &(ti, pi, to, po) in &GEOMETRIES {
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

/// The whole mirror model (α = 0: exact single scattering, exact pure-specular chains, the closure for
/// the paths with a diffuse bounce) against path tracing at α = 0.01.
fn full(paths: u64, geometries: &[(f64, f64, f64, f64)]) {
    println!("rho psi s | ti phi_i to phi_o | mirror model  pt(α=0.01) stderr | rel z");
    for &(rho, psi, s) in &[
        (0.8, 90.0f64, 0.5),
        (0.5, 90.0, 1.0),
        (0.9, 60.0, 0.9),
        (0.3, 60.0, 0.3),
    ] {
        let surface = Surface::single(rho, psi.to_radians()).unwrap();
        let model = Glossy::new(GlossySurface::new(surface.clone(), s, 0.0, 1.5).unwrap());
        let paths = paths.max(GlossyPathTrace::min_samples(0.01).ceil() as u64);
        let pt = GlossyPathTrace::new(GlossySurface::new(surface, s, 0.01, 1.5).unwrap(), paths, 3)
            .unwrap();
        for &(ti, pi, to, po) in geometries {
            let i = Direction::from_degrees(ti, pi).unwrap();
            let e = Direction::from_degrees(to, po).unwrap();
            let v = model.eval(&i, &e).total;
            let est = pt.estimate(&i, &e);
            let t = est.single + est.multiple;
            println!(
                "{rho} {psi} {s} | {ti} {pi} {to} {po} | {v:.6} {t:.6} {:.1e} | {:+.2e} {:+.1}",
                est.total_stderr,
                (v - t) / t,
                (v - t) / est.total_stderr
            );
        }
    }
}

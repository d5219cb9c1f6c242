//! Speed of the glossy pit's evaluators against the matte exact evaluator and Oren–Nayar (the
//! baselines, same run; `brdf/oren_nayar`'s model and geometries' kind).

use criterion::{criterion_group, criterion_main, Criterion};
use pitted::brdf::glossy::{Glossy, GlossySurface};
use pitted::{Brdf, Direction, Exact, OrenNayar, Surface};
use std::hint::black_box;
use std::time::Duration;

fn geometries() -> Vec<(Direction, Direction)> {
    let mut g = Vec::new();
    for a in 0..4 {
        for b in 0..4 {
            let i = Direction::new((10.0 + 20.0 * a as f64).to_radians(), 0.0).unwrap();
            let e = Direction::new(
                (5.0 + 22.0 * b as f64).to_radians(),
                (47.0 * (a + b) as f64).to_radians(),
            )
            .unwrap();
            g.push((i, e));
        }
    }
    g
}

fn bench(c: &mut Criterion) {
    let g = geometries();
    let surface = Surface::single(0.7, 70f64.to_radians()).unwrap();
    let exact = Exact::new(surface.clone());
    let glossy = GlossySurface::new(surface, 0.5, 0.15, 1.5).unwrap();
    let adaptive = Glossy::new(glossy.clone());
    let fixed = Glossy::new(glossy.clone()).with_fixed_rule();
    let mirror = Glossy::new(GlossySurface::new(glossy.surface().clone(), 0.5, 0.0, 1.5).unwrap());
    let on = OrenNayar::full(0.8, 30f64.to_radians()).unwrap();
    let mut group = c.benchmark_group("glossy (16 geometries)");
    group
        .measurement_time(Duration::from_secs(3))
        .sample_size(20);
    group.bench_function("oren_nayar (baseline)", |b| {
        b.iter(|| black_box(g.iter().map(|(i, e)| on.eval(i, e).total).sum::<f64>()))
    });
    group.bench_function("mirror walls (chords)", |b| {
        b.iter(|| black_box(g.iter().map(|(i, e)| mirror.eval(i, e).total).sum::<f64>()))
    });
    group.bench_function("matte exact (baseline)", |b| {
        b.iter(|| g.iter().map(|(i, e)| exact.eval(i, e).total).sum::<f64>())
    });
    group.bench_function("glossy fixed rule (fits)", |b| {
        b.iter(|| g.iter().map(|(i, e)| fixed.eval(i, e).total).sum::<f64>())
    });
    group.bench_function("glossy adaptive 1e-10", |b| {
        b.iter(|| {
            black_box(
                g.iter()
                    .map(|(i, e)| adaptive.eval(i, e).total)
                    .sum::<f64>(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

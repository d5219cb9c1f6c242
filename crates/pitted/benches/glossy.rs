//! Speed of the glossy pit's evaluators against the matte exact evaluator and Oren–Nayar (the
//! baselines, same run; `brdf/oren_nayar`'s model and geometries' kind).

use criterion::{criterion_group, criterion_main, Criterion};
use pitted::brdf::glossy::{Closure, Glossy, GlossySurface};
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
    group.bench_function("glossy fixed rule (fits), patterned closure", |b| {
        b.iter(|| g.iter().map(|(i, e)| fixed.eval(i, e).total).sum::<f64>())
    });
    let fixed_hybrid = fixed
        .clone()
        .with_closure(pitted::brdf::glossy::Closure::Hybrid);
    group.bench_function("glossy fixed rule, hybrid closure", |b| {
        b.iter(|| {
            g.iter()
                .map(|(i, e)| fixed_hybrid.eval(i, e).total)
                .sum::<f64>()
        })
    });
    let fixed_landing = fixed
        .clone()
        .with_closure(pitted::brdf::glossy::Closure::Landing);
    group.bench_function("glossy fixed rule, landing closure", |b| {
        b.iter(|| {
            g.iter()
                .map(|(i, e)| fixed_landing.eval(i, e).total)
                .sum::<f64>()
        })
    });
    let fixed_old = fixed
        .clone()
        .with_closure(pitted::brdf::glossy::Closure::EffectiveAlbedo);
    group.bench_function(
        "glossy fixed rule, effective-albedo closure (before)",
        |b| {
            b.iter(|| {
                g.iter()
                    .map(|(i, e)| fixed_old.eval(i, e).total)
                    .sum::<f64>()
            })
        },
    );
    let adaptive_patterned = adaptive
        .clone()
        .with_closure(pitted::brdf::glossy::Closure::Patterned);
    group.bench_function("glossy adaptive 1e-10, patterned closure", |b| {
        b.iter(|| {
            black_box(
                g.iter()
                    .map(|(i, e)| adaptive_patterned.eval(i, e).total)
                    .sum::<f64>(),
            )
        })
    });
    group.bench_function(
        "glossy adaptive 1e-10, two-lobe closure (the default)",
        |b| {
            b.iter(|| {
                black_box(
                    g.iter()
                        .map(|(i, e)| adaptive.eval(i, e).total)
                        .sum::<f64>(),
                )
            })
        },
    );
    group.finish();
    // what a fit pays for every new (Ψ, α): the lobe's albedo table and the landing table (which
    // builds its θ nodes on rayon's global pool: RAYON_NUM_THREADS=1 times one core)
    let mut tables = c.benchmark_group("glossy tables (per parameter set)");
    tables
        .measurement_time(Duration::from_secs(3))
        .sample_size(10);
    tables.bench_function("LobeAlbedo + LandingTable (Ψ 70°, α 0.15)", |b| {
        b.iter(|| {
            let lobe = pitted::brdf::glossy::LobeAlbedo::new(black_box(0.15), 1.5);
            black_box(pitted::brdf::glossy::LandingTable::new(
                70f64.to_radians(),
                0.15,
                1.5,
                &lobe,
            ))
        })
    });
    // a new model's first evaluation: the two-lobe closure builds its three-bounce patterns then
    // (on rayon's global pool), the patterned closure only the tables above
    let (i0, e0) = g[3];
    for (name, closure) in [
        (
            "new model + first eval, two-lobe (three-bounce patterns)",
            Closure::TwoLobe,
        ),
        ("new model + first eval, patterned", Closure::Patterned),
    ] {
        tables.bench_function(name, |b| {
            b.iter(|| {
                let model = Glossy::new(glossy.clone()).with_closure(closure);
                black_box(model.eval(&i0, &e0).total)
            })
        });
    }
    // the patterned closure's inner product (two per evaluation, 2 × 205 per new (Ψ, α) in a fit)
    let lobe = pitted::brdf::glossy::LobeAlbedo::new(0.15, 1.5);
    let table = pitted::brdf::glossy::LandingTable::new(70f64.to_radians(), 0.15, 1.5, &lobe);
    let seen: Vec<(f64, pitted::Vec3)> = g
        .iter()
        .map(|(i, e)| {
            let o = Direction::new(e.theta(), e.phi() - i.phi()).unwrap();
            (i.theta(), o.vector())
        })
        .collect();
    tables.bench_function("LandingTable::seen (16 geometries)", |b| {
        b.iter(|| black_box(seen.iter().map(|&(t, o)| table.seen(t, o)).sum::<f64>()))
    });
    tables.finish();
}

/// 205 conditions spread like CUReT's (θi, θo ≤ 80°, every relative azimuth).
fn curet_like() -> Vec<(Direction, Direction)> {
    (0..205)
        .map(|k| {
            let u = k as f64 / 205.0;
            let ti = (80.0 * ((k * 37) % 205) as f64 / 204.0).to_radians();
            let to = (80.0 * ((k * 61) % 205) as f64 / 204.0).to_radians();
            let dphi = (360.0 * u).to_radians();
            (
                Direction::new(ti, 0.0).unwrap(),
                Direction::new(to, dphi).unwrap(),
            )
        })
        .collect()
}

/// Issue 15's speed target: the model `pitted-glossy` fits, on a rayon pool of exactly 2 threads,
/// over 205 CUReT-like conditions × 4 parameter sets (820 evaluations per iteration), against
/// Oren–Nayar on the same batch and pool. "per eval" uses models built once; "with tables" builds
/// the model (its lobe-albedo and landing tables) for every parameter set inside the timed loop,
/// as a fit does for every new (Ψ, α).
fn bench_batch(c: &mut Criterion) {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let g = curet_like();
    let params = [
        (0.9, 60.0, 0.8, 0.3, 0.1),
        (0.6, 90.0, 1.0, 0.6, 0.3),
        (1.0, 40.0, 0.5, 0.1, 0.05),
        (0.8, 75.0, 0.9, 0.9, 0.5),
    ];
    let build = |&(rho, psi, cov, s, alpha): &(f64, f64, f64, f64, f64)| {
        let surface = pitted::Surface::new(
            rho,
            cov,
            pitted::ApertureDistribution::Single(f64::to_radians(psi)),
        )
        .unwrap();
        Glossy::new(GlossySurface::new(surface, s, alpha, 1.5).unwrap()).with_fixed_rule()
    };
    let models: Vec<Glossy> = params.iter().map(build).collect();
    let on: Vec<OrenNayar> = params
        .iter()
        .map(|&(rho, psi, ..)| OrenNayar::full(rho, f64::to_radians(psi) / 3.0).unwrap())
        .collect();
    let jobs: Vec<(usize, usize)> = (0..params.len())
        .flat_map(|p| (0..g.len()).map(move |k| (p, k)))
        .collect();
    let mut group =
        c.benchmark_group("glossy fit batch (205 conditions x 4 parameter sets, 2 threads)");
    group
        .measurement_time(Duration::from_secs(5))
        .sample_size(10)
        .throughput(criterion::Throughput::Elements(jobs.len() as u64));
    group.bench_function("oren_nayar (baseline)", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(
                    jobs.par_iter()
                        .map(|&(p, k)| on[p].eval(&g[k].0, &g[k].1).total)
                        .sum::<f64>(),
                )
            })
        })
    });
    group.bench_function("pitted-glossy per eval", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(
                    jobs.par_iter()
                        .map(|&(p, k)| models[p].eval(&g[k].0, &g[k].1).total)
                        .sum::<f64>(),
                )
            })
        })
    });
    group.bench_function("pitted-glossy with tables", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(
                    params
                        .par_iter()
                        .map(|p| {
                            let m = build(p);
                            g.par_iter().map(|(i, e)| m.eval(i, e).total).sum::<f64>()
                        })
                        .sum::<f64>(),
                )
            })
        })
    });
    group.finish();
}

criterion_group!(benches, bench, bench_batch);
criterion_main!(benches);

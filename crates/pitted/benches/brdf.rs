//! BRDF evaluation benchmarks. Ratios between ids measured in the same run are what matter
//! (`brdf/exact` against `brdf/oren_nayar`), since the machines are noisy.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use pitted::{Brdf, Closed, Direction, Exact, MonteCarlo, OrenNayar, Surface};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

const N: usize = 1024;

fn random_directions(seed: u64) -> Vec<(Direction, Direction, f64)> {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    (0..N)
        .map(|_| {
            let ti = rng.random::<f64>() * 89f64.to_radians();
            let to = rng.random::<f64>() * 89f64.to_radians();
            let pi = rng.random::<f64>() * std::f64::consts::TAU;
            let po = rng.random::<f64>() * std::f64::consts::TAU;
            let aperture = (1.0 + 89.0 * rng.random::<f64>()).to_radians();
            (
                Direction::new(ti, pi).unwrap(),
                Direction::new(to, po).unwrap(),
                aperture,
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let dirs = random_directions(7);
    let mut g = c.benchmark_group("brdf");
    g.throughput(Throughput::Elements(N as u64));

    // random directions and random apertures, one model per aperture built outside the loop
    let models: Vec<Exact> = dirs
        .iter()
        .map(|d| Exact::new(Surface::single(0.8, d.2).unwrap()))
        .collect();
    g.bench_function("exact", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for (m, (i, e, _)) in models.iter().zip(&dirs) {
                s += m.eval(i, e).total;
            }
            black_box(s)
        })
    });

    // closed forms: hemisphere, plane of incidence (φo ∈ {0, π})
    let plane: Vec<(Direction, Direction)> = dirs
        .iter()
        .enumerate()
        .map(|(k, (i, e, _))| {
            let phi_o = if k % 2 == 0 {
                0.0
            } else {
                std::f64::consts::PI
            };
            (i.with_phi(0.0), e.with_phi(phi_o))
        })
        .collect();
    let closed = Closed::new(Surface::single(0.8, std::f64::consts::FRAC_PI_2).unwrap()).unwrap();
    g.bench_function("closed", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for (i, e) in &plane {
                s += closed.eval(i, e).total;
            }
            black_box(s)
        })
    });

    let on = OrenNayar::full(0.8, 30f64.to_radians()).unwrap();
    g.bench_function("oren_nayar", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for (i, e, _) in &dirs {
                s += on.eval(i, e).total;
            }
            black_box(s)
        })
    });

    // near-grazing geometries the ring evaluation takes (MATH.md §9): cos θi from 1e-6 to 1e-2,
    // the viewer as grazing or anywhere (neither exactly at the horizon), random apertures
    let mut rng = Pcg64Mcg::seed_from_u64(8);
    let grazing: Vec<(Exact, Direction, Direction)> = (0..64)
        .map(|_| {
            let ci = 10f64.powf(rng.random_range(-6.0..-2.0));
            let to = if rng.random_bool(0.5) {
                10f64.powf(rng.random_range(-6.0..-2.0)).acos()
            } else {
                rng.random::<f64>() * 89f64.to_radians()
            };
            let aperture = (1.0 + 89.0 * rng.random::<f64>()).to_radians();
            (
                Exact::new(Surface::single(0.8, aperture).unwrap()),
                Direction::new(ci.acos(), 0.0).unwrap(),
                Direction::new(to, rng.random::<f64>() * std::f64::consts::TAU).unwrap(),
            )
        })
        .collect();
    g.throughput(Throughput::Elements(grazing.len() as u64));
    g.bench_function("exact_grazing", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for (m, i, e) in &grazing {
                s += m.eval(i, e).total;
            }
            black_box(s)
        })
    });
    g.finish();

    // One Monte Carlo estimate with 1e-3 relative standard error (sample count found first).
    let surface = Surface::single(0.8, 60f64.to_radians()).unwrap();
    let i = Direction::new(40f64.to_radians(), 0.0).unwrap();
    let e = Direction::new(30f64.to_radians(), 2.0).unwrap();
    let probe = MonteCarlo::new(surface.clone(), 10_000, 1)
        .unwrap()
        .eval(&i, &e);
    let rel = probe.stderr.unwrap() / probe.total;
    let samples = ((rel / 1e-3).powi(2) * 10_000.0).ceil() as u64;
    let mc = MonteCarlo::new(surface, samples, 1).unwrap();
    let mut g = c.benchmark_group("brdf");
    g.sample_size(10);
    g.bench_function("montecarlo_1e-3", |b| {
        b.iter(|| black_box(mc.eval(&i, &e).total))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

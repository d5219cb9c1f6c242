//! `fit/curet_all`: every CUReT sample (61) fitted with every model (4), in parallel with the
//! `parallel` feature. Target: under 10 s per iteration on 2 cores.
//!
//! The data are read from `$PITTED_CURET_DIR`, else `../shared/data/curet-brdf` relative to the
//! workspace.

use criterion::{criterion_group, criterion_main, Criterion};
use pitted::fitting::{fit_many, FitOptions, ModelKind};
use pitted::measured::{curet, Measurement};
use std::path::PathBuf;
use std::time::Duration;

fn curet_all(c: &mut Criterion) {
    let dir = std::env::var_os(curet::DIR_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../../shared/data/curet-brdf"
            ))
        });
    let db = curet::load(&dir).expect("CUReT data (set PITTED_CURET_DIR)");
    let datasets: Vec<Vec<Measurement>> = db
        .sample_numbers()
        .iter()
        .map(|&n| db.sample(n).expect("sample"))
        .collect();
    let options = FitOptions::default();
    let mut group = c.benchmark_group("fit");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("curet_all", |b| {
        b.iter(|| {
            let fits = fit_many(&datasets, &ModelKind::ALL, &options);
            assert!(fits.iter().flatten().all(|f| f.is_ok()));
            fits
        })
    });
    group.finish();
}

criterion_group!(benches, curet_all);
criterion_main!(benches);

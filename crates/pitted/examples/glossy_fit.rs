//! Fits the glossy models and the matte pitted model to CUReT samples and prints rel-RMS and time.
//! `cargo run --release -p pitted --example glossy_fit -- [CURET_DIR] [SAMPLE...]`.

use pitted::fitting::{fit, FitOptions, ModelKind};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = args
        .next()
        .unwrap_or_else(|| "../shared/data/curet-brdf".into());
    let samples: Vec<u32> = args.filter_map(|a| a.parse().ok()).collect();
    let db = pitted::measured::curet::load(&dir).expect("CUReT directory");
    let models = [
        ModelKind::Pitted,
        ModelKind::PittedGlossy,
        ModelKind::OrenNayarGlossy,
        ModelKind::OrenNayarGgx,
    ];
    for s in samples {
        let data = db.sample(s).expect("sample");
        for m in models {
            let t = Instant::now();
            let r = fit(&data, m, &FitOptions::default()).expect("fit");
            let params: Vec<String> = r
                .params
                .iter()
                .map(|(n, v)| format!("{n}={v:.4}"))
                .collect();
            println!(
                "sample {s} {m}: rel_rms {:.4} ({:.2} s) {}",
                r.rel_rms,
                t.elapsed().as_secs_f64(),
                params.join(" ")
            );
        }
    }
}

//! The fits' closure against the model's (release only): `pitted-glossy` fits with the patterned
//! closure and the fixed cubature (`Glossy::with_fixed_rule`, MATH.md §8), while the default model
//! adds the exact two-lobe word L→L→e. This re-evaluates every fitted `pitted-glossy` row of a
//! `pitted fit --all --model all -o fits.csv` file with both models on its CUReT sample and prints
//! the rel-RMS of each, and whether the verdict against the physically bounded sum
//! (`oren-nayar-glossy`) changes.
//! `cargo run --release -p pitted --example glossy_fit_closure -- fits.csv [curet-dir]`

use pitted::brdf::glossy::{Glossy, GlossySurface};
use pitted::measured::{curet, Measurement};
use pitted::{ApertureDistribution, Brdf, Surface};
use rayon::prelude::*;
use std::collections::HashMap;

/// rel-RMS as the fits define it: `√(Σ w r² / Σ w) / (Σ w f / Σ w)`.
fn rel_rms(model: &(dyn Brdf + Sync), data: &[Measurement]) -> f64 {
    let sums: (f64, f64, f64) = data
        .par_iter()
        .map(|m| {
            let r = model.eval(&m.incident, &m.exitant).total - m.brdf;
            (m.weight * r * r, m.weight, m.weight * m.brdf)
        })
        .reduce(|| (0.0, 0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1, a.2 + b.2));
    (sums.0 / sums.1).sqrt() / (sums.2 / sums.1)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(csv) = args.get(1) else {
        eprintln!("usage: glossy_fit_closure FITS.csv [CURET_DIR]");
        std::process::exit(2);
    };
    let dir = args
        .get(2)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(curet::default_dir);
    let db = curet::load(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let text = std::fs::read_to_string(csv).unwrap_or_else(|e| panic!("{csv}: {e}"));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| header.iter().position(|&h| h == name).expect(name);
    let (c_sample, c_model, c_rel) = (col("sample"), col("model"), col("rel_rms"));
    let (c_rho, c_psi, c_cov) = (col("albedo"), col("aperture_deg"), col("coverage"));
    let (c_s, c_alpha) = (col("specular"), col("roughness"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let bounded: HashMap<&str, f64> = rows
        .iter()
        .filter(|r| r[c_model] == "oren-nayar-glossy")
        .map(|r| (r[c_sample], r[c_rel].parse().unwrap()))
        .collect();
    println!("sample | csv rel_rms | patterned (fit's model) | two-lobe (default) | change | bounded sum | verdict");
    let (mut changes, mut flips) = (Vec::new(), 0);
    for r in rows.iter().filter(|r| r[c_model] == "pitted-glossy") {
        let number: u32 = r[c_sample].parse().unwrap();
        let p = |c: usize| r[c].parse::<f64>().unwrap();
        let surface = Surface::new(
            p(c_rho),
            p(c_cov),
            ApertureDistribution::Single(p(c_psi).to_radians()),
        )
        .unwrap();
        let g = GlossySurface::new(surface, p(c_s), p(c_alpha), 1.5).unwrap();
        let data = db.sample(number).unwrap();
        let fitted = rel_rms(&Glossy::new(g.clone()).with_fixed_rule(), &data);
        let two = rel_rms(&Glossy::new(g), &data);
        let sum = bounded[r[c_sample]];
        let flip = (fitted < sum) != (two < sum);
        flips += usize::from(flip);
        changes.push((two - fitted) / fitted);
        println!(
            "{number} | {} | {fitted:.6} | {two:.6} | {:+.2e} | {sum:.6} | {}",
            r[c_rel],
            (two - fitted) / fitted,
            if flip { "changes" } else { "same" }
        );
    }
    changes.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    println!(
        "{} samples: |relative change of rel_rms| median {:.1e}, max {:.1e}; verdicts against the bounded sum changed: {flips}",
        changes.len(),
        changes[changes.len() / 2].abs(),
        changes[changes.len() - 1].abs()
    );
}

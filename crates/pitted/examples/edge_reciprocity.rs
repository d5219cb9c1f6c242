//! One-off release sweep (issue 10): reciprocity `f(i, e) = f(e, i)` and positivity of both parts
//! over N edge-biased geometries (tangency ± {0, 1e-12, 1e-9, 1e-6}°, the pole crossing, cos θ from
//! 1e-12 to 1e-3, θ = 90°, apertures down to 1e-9°, i ≈ e, Δφ ∈ {0, 180°, 1e-9°}, all at once).
//!
//! `cargo run --release -p pitted --example edge_reciprocity -- 10000000 [threads]`

use pitted::brdf::pit_brdf;
use pitted::{Direction, Effects, Pit};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::{FRAC_PI_2, PI};

fn geometry(rng: &mut Pcg64Mcg) -> (f64, f64, f64, f64) {
    let psi = match rng.random_range(0..6) {
        0 => FRAC_PI_2,
        1 => 10f64.powf(rng.random_range(-9.0..-1.0)).to_radians(),
        2 => 0.1 * (1.0 + [-1e-9, 0.0, 1e-9][rng.random_range(0..3)]),
        _ => rng.random_range(1.0..90.0f64).to_radians(),
    };
    let offsets: [f64; 7] = [0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6];
    let theta = |rng: &mut Pcg64Mcg| -> f64 {
        let t = match rng.random_range(0..6) {
            0 => FRAC_PI_2 - psi + offsets[rng.random_range(0..offsets.len())].to_radians(),
            1 => FRAC_PI_2 - 0.5 * psi + offsets[rng.random_range(0..offsets.len())].to_radians(),
            2 | 3 => 10f64.powf(rng.random_range(-12.0..-3.0)).acos(),
            4 => FRAC_PI_2,
            _ => rng.random_range(0.0..90.0f64).to_radians(),
        };
        t.clamp(0.0, FRAC_PI_2)
    };
    let ti = theta(rng);
    let to = match rng.random_range(0..4) {
        0 => (ti + [0.0f64, 1e-12, 1e-9][rng.random_range(0..3)].to_radians()).min(FRAC_PI_2),
        _ => theta(rng),
    };
    let dphi = match rng.random_range(0..5) {
        0 => 0.0,
        1 => PI,
        2 => 1e-9f64.to_radians(),
        _ => rng.random_range(0.0..PI),
    };
    (psi, ti, to, dphi)
}

struct Stats {
    n: u64,
    worst: f64,
    worst_case: (f64, f64, f64, f64),
    above: u64,
    negative: u64,
    /// The geometries above 1e-10 (at most 20 kept per thread), with their gap.
    failures: Vec<(f64, (f64, f64, f64, f64))>,
    /// Counts above 1e-10 per class: [Ψ class][min cos θ decade 0..=12][Δφ class].
    classes: std::collections::BTreeMap<String, u64>,
}

/// A short name of the geometry's class, for the histogram of failures.
fn class(psi: f64, ti: f64, to: f64, dphi: f64) -> String {
    let c = ti.cos().max(to.cos());
    let decade = if c <= 0.0 {
        17
    } else {
        (-c.log10()).floor() as i32
    };
    let psi_class = if psi == FRAC_PI_2 {
        "psi=90".to_string()
    } else if psi < 1e-3 {
        "psi<1e-3".to_string()
    } else if (psi - 0.1).abs() < 1e-6 {
        "psi=0.1".to_string()
    } else {
        "psi ordinary".to_string()
    };
    let d = if dphi == 0.0 {
        "dphi=0"
    } else if dphi == PI {
        "dphi=180"
    } else if dphi < 1e-6 {
        "dphi~0"
    } else {
        "dphi random"
    };
    format!("{psi_class}, larger cos θ ~1e-{decade}, {d}")
}

fn run(seed: u64, n: u64) -> Stats {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut s = Stats {
        n: 0,
        worst: 0.0,
        worst_case: (0.0, 0.0, 0.0, 0.0),
        above: 0,
        negative: 0,
        failures: Vec::new(),
        classes: Default::default(),
    };
    while s.n < n {
        let (psi, ti, to, dphi) = geometry(&mut rng);
        if ti >= FRAC_PI_2 && to >= FRAC_PI_2 && dphi < PI {
            continue; // the divergence: an error, tested elsewhere
        }
        s.n += 1;
        let pit = Pit::new(rng.random::<f64>(), psi).expect("valid pit");
        let i = Direction::new(ti, 0.0).expect("valid");
        let e = Direction::new(to, dphi).expect("valid");
        let f = pit_brdf(&pit, &i, &e, Effects::default());
        let g = pit_brdf(
            &pit,
            &e.with_phi(0.0),
            &i.with_phi(dphi),
            Effects::default(),
        );
        if f.single < 0.0 || f.multiple < 0.0 || !f.total.is_finite() {
            s.negative += 1;
            if s.negative <= 3 && std::env::var("SHOW").is_ok() {
                eprintln!("negative: {f:?} at Ψ={psi:e} θi={ti} θo={to} Δφ={dphi}");
            }
        }
        let rel = (f.total - g.total).abs() / f.total.max(1e-300);
        if rel > 1e-10 {
            s.above += 1;
            *s.classes.entry(class(psi, ti, to, dphi)).or_insert(0) += 1;
            if s.failures.len() < 20 {
                s.failures.push((rel, (psi, ti, to, dphi)));
            }
        }
        if rel > s.worst {
            s.worst = rel;
            s.worst_case = (psi, ti, to, dphi);
        }
    }
    s
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args
        .get(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10_000_000);
    let threads: u64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(2);
    let start = std::time::Instant::now();
    let handles: Vec<_> = (0..threads)
        .map(|t| std::thread::spawn(move || run(1000 + t, n / threads)))
        .collect();
    let all: Vec<Stats> = handles
        .into_iter()
        .map(|h| h.join().expect("worker"))
        .collect();
    let total: u64 = all.iter().map(|s| s.n).sum();
    let above: u64 = all.iter().map(|s| s.above).sum();
    let negative: u64 = all.iter().map(|s| s.negative).sum();
    let w = all
        .iter()
        .max_by(|a, b| a.worst.total_cmp(&b.worst))
        .expect("threads");
    let (psi, ti, to, dphi) = w.worst_case;
    let mut classes = std::collections::BTreeMap::new();
    let mut failures: Vec<_> = all
        .iter()
        .flat_map(|s| s.failures.iter().copied())
        .collect();
    for s in &all {
        for (k, v) in &s.classes {
            *classes.entry(k.clone()).or_insert(0) += v;
        }
    }
    failures.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (rel, (psi, ti, to, dphi)) in failures.iter().take(20) {
        println!("  {rel:.3e}: Ψ = {psi:e}, θi = {ti:e}, θo = {to:e}, Δφ = {dphi:e}");
    }
    for (k, v) in &classes {
        println!("  {v:8} {k}");
    }
    println!(
        "{total} edge geometries in {:.1} s: worst reciprocity |f(i,e) − f(e,i)|/f = {:e} \
         (Ψ = {psi:e} rad, θi = {ti}, θo = {to}, Δφ = {dphi}); {above} above 1e-10; \
         {negative} with a negative or non-finite part",
        start.elapsed().as_secs_f64(),
        w.worst
    );
}

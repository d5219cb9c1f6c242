//! Accuracy of the glossy model's multiple scattering against path tracing (release only; prints a
//! table and a summary): the two-lobe closure (the model), the patterned closure (the fits'), the
//! hybrid closure, the pure landing closure and the earlier effective-albedo closure, each as a fraction of the path-traced total,
//! with the tracer's standard error.
//! `cargo run --release -p pitted --example glossy_accuracy [paths] [part/parts]`
//! (part k of n runs every n-th wall, so that several processes share the sweep; 0 paths: only
//! the step at α = 0).

#[path = "../tests/common/sweep.rs"]
mod sweep;

use pitted::brdf::glossy::{Closure, Glossy, GlossyPathTrace, GlossySurface};
use pitted::{ApertureDistribution, Brdf, Direction, Surface};

fn main() {
    let (paths, part, parts) = sweep::arguments(400_000);
    let geometries = sweep::SWEEP_GEOMETRIES;
    println!("rho psi s alpha | ti phi_i to phi_o | pt total stderr | (two-lobe patterned hybrid landing old − pt)/total (se/total) | mult: two-lobe patterned hybrid landing old pt");
    // per closure: (s, |error|/total, the tracer's s.e./total) of every case
    let mut errors: [Vec<(f64, f64, f64)>; 5] = Default::default();
    let (mut worst_hyb, mut worst_new, mut worst_old): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let walls = if paths == 0 {
        Vec::new()
    } else {
        sweep::walls_of_part(part, parts)
    };
    for (k, g, (rho, psi, s, alpha)) in walls {
        let two = Glossy::new(g.clone()).with_tolerance(1e-8);
        let patterned = two.clone().with_closure(Closure::Patterned);
        let hybrid = patterned.clone().with_closure(Closure::Hybrid);
        let model = hybrid.clone().with_closure(Closure::Landing);
        let old = hybrid.clone().with_closure(Closure::EffectiveAlbedo);
        let pt = GlossyPathTrace::new(g, paths, 1000 + k as u64).unwrap();
        for &(ti, pi, to, po) in &geometries {
            let i = Direction::new(f64::to_radians(ti), f64::to_radians(pi)).unwrap();
            let e = Direction::new(f64::to_radians(to), f64::to_radians(po)).unwrap();
            let x = two.eval(&i, &e);
            let z = patterned.eval(&i, &e);
            let y = hybrid.eval(&i, &e);
            let v = model.eval(&i, &e);
            let o = old.eval(&i, &e);
            let est = pt.estimate(&i, &e);
            let t = est.single + est.multiple;
            let rt = (x.total - t) / t;
            let rp = (z.total - t) / t;
            let (rh, rn, ro) = ((y.total - t) / t, (v.total - t) / t, (o.total - t) / t);
            for (list, r) in errors.iter_mut().zip([rt, rp, rh, rn, ro]) {
                list.push((s, r.abs(), est.total_stderr / t));
            }
            worst_hyb = worst_hyb.max(rh.abs());
            worst_new = worst_new.max(rn.abs());
            worst_old = worst_old.max(ro.abs());
            println!(
                "{rho} {psi} {s} {alpha} | {ti} {pi} {to} {po} | {t:.6} {:.1e} | {rt:+.2e} {rp:+.2e} {rh:+.2e} {rn:+.2e} {ro:+.2e} (se {:.1e}) | {:.5} {:.5} {:.5} {:.5} {:.5} {:.5}",
                est.total_stderr,
                est.total_stderr / t,
                x.multiple,
                z.multiple,
                y.multiple,
                v.multiple,
                o.multiple,
                est.multiple
            );
        }
    }
    println!(
        "worst |relative difference|: hybrid {worst_hyb:.2e}, landing {worst_new:.2e}, effective albedo {worst_old:.2e}"
    );
    println!("closure | median p90 max | within 1e-3, 1e-2 | within 1e-3 + 2 s.e. | median by s (0.2 0.5 0.8 1)");
    for (name, list) in [
        "two-lobe",
        "patterned",
        "hybrid",
        "landing",
        "effective albedo",
    ]
    .iter()
    .zip(&errors)
    {
        let sorted = |v: &mut Vec<f64>| v.sort_by(f64::total_cmp);
        let mut all: Vec<f64> = list.iter().map(|x| x.1).collect();
        sorted(&mut all);
        if all.is_empty() {
            continue;
        }
        let q = |v: &[f64], p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        let by_s: Vec<String> = [0.2, 0.5, 0.8, 1.0]
            .iter()
            .map(|&s| {
                let mut v: Vec<f64> = list.iter().filter(|x| x.0 == s).map(|x| x.1).collect();
                sorted(&mut v);
                if v.is_empty() {
                    "-".into()
                } else {
                    format!("{:.1e}", q(&v, 0.5))
                }
            })
            .collect();
        // within the target or the tracer's own noise
        let within_noise = list.iter().filter(|x| x.1 <= 1e-3 + 2.0 * x.2).count();
        println!(
            "{name} | {:.2e} {:.2e} {:.2e} | {}/{n} {}/{n} | {within_noise}/{n} | {}",
            q(&all, 0.5),
            q(&all, 0.9),
            all[all.len() - 1],
            all.iter().filter(|&&x| x <= 1e-3).count(),
            all.iter().filter(|&&x| x <= 1e-2).count(),
            by_s.join(" "),
            n = all.len()
        );
    }
    if part != 0 {
        return;
    }
    // the step at α = 0, where the exact mirror chains replace the closure's pure-lobe words
    println!("jump at alpha = 0: rho psi s | geometry | total(alpha=1e-4) total(0) relative step (two-lobe, patterned, landing, old)");
    for &(rho, psi, s) in &[(0.5, 90.0, 1.0), (0.8, 60.0, 0.5), (0.9, 30.0, 0.2)] {
        let surface =
            Surface::new(rho, 1.0, ApertureDistribution::Single(f64::to_radians(psi))).unwrap();
        let at = |alpha: f64| {
            Glossy::new(GlossySurface::new(surface.clone(), s, alpha, 1.5).unwrap())
                .with_tolerance(1e-8)
        };
        let (near, mirror) = (at(1e-4), at(0.0));
        let near_patterned = near.clone().with_closure(Closure::Patterned);
        let near_landing = near.clone().with_closure(Closure::Landing);
        let near_old = near.clone().with_closure(Closure::EffectiveAlbedo);
        for &(ti, pi, to, po) in &geometries[1..] {
            let i = Direction::new(f64::to_radians(ti), f64::to_radians(pi)).unwrap();
            let e = Direction::new(f64::to_radians(to), f64::to_radians(po)).unwrap();
            let (a, b, p, l, c) = (
                near.eval(&i, &e).total,
                mirror.eval(&i, &e).total,
                near_patterned.eval(&i, &e).total,
                near_landing.eval(&i, &e).total,
                near_old.eval(&i, &e).total,
            );
            println!(
                "{rho} {psi} {s} | {ti} {pi} {to} {po} | {a:.6} {b:.6} | {:+.2e} {:+.2e} {:+.2e} {:+.2e}",
                (a - b) / b,
                (p - b) / b,
                (l - b) / b,
                (c - b) / b
            );
        }
    }
}

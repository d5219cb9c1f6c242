//! Which bounce words carry the glossy closure's error (release only; prints tables): the path
//! tracer's per-word split of the multiple scattering (`GlossyPathTrace::estimate_by_word`) against
//! the model's own split (`Glossy::multiple_by_word`), over the walls and geometries of
//! `examples/glossy_accuracy.rs`, each class's error as a fraction of the path-traced total.
//! `cargo run --release -p pitted --example glossy_words [paths] [part/parts]`

#[path = "../tests/common/sweep.rs"]
mod sweep;

use pitted::brdf::glossy::{Glossy, GlossyPathTrace, WORD_CLASSES};
use pitted::{Brdf, Direction};

fn main() {
    let (paths, part, parts) = sweep::arguments(200_000);
    let geometries = sweep::SWEEP_GEOMETRIES;
    let nc = WORD_CLASSES.len();
    // per class: the errors (model − path tracing)/total over the cases, and their s.e./total
    let mut errors: Vec<Vec<f64>> = vec![Vec::new(); nc];
    let mut noise: Vec<Vec<f64>> = vec![Vec::new(); nc];
    let mut shares: Vec<Vec<f64>> = vec![Vec::new(); nc];
    // the whole multiple scattering: (model − tracer)/total and the tracer's s.e./total
    let mut multiple: Vec<(f64, f64)> = Vec::new();
    println!(
        "rho psi s alpha | ti phi_i to phi_o | total | class: (model − pt)/total (se/total) ..."
    );
    for (k, g, (rho, psi, s, alpha)) in sweep::walls_of_part(part, parts) {
        let model = Glossy::new(g.clone()).with_tolerance(1e-8);
        let pt = GlossyPathTrace::new(g, paths, 2000 + k as u64).unwrap();
        for &(ti, pi, to, po) in &geometries {
            let i = Direction::new(f64::to_radians(ti), f64::to_radians(pi)).unwrap();
            let e = Direction::new(f64::to_radians(to), f64::to_radians(po)).unwrap();
            let est = pt.estimate_by_word(&i, &e);
            let value = model.eval(&i, &e);
            let total = value.single + est.multiple;
            let words = model.multiple_by_word(&i, &e);
            multiple.push((
                (value.multiple - est.multiple) / total,
                est.multiple_stderr / total,
            ));
            let mut line = format!(
                "{rho} {psi} {s} {alpha} | {ti} {pi} {to} {po} | {total:.5} (mult err {:+.1e} se {:.1e}) |",
                (value.multiple - est.multiple) / total,
                est.multiple_stderr / total
            );
            for c in 0..nc {
                let (mean, se) = est.classes[c];
                let err = (words[c] - mean) / total;
                errors[c].push(err);
                noise[c].push(se / total);
                shares[c].push(mean / total);
                line += &format!(" {}:{err:+.1e}({:.0e})", WORD_CLASSES[c], se / total);
            }
            println!("{line}");
        }
    }
    let median = |v: &[f64]| {
        let mut v: Vec<f64> = v.iter().map(|x| x.abs()).collect();
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            0.0
        } else {
            v[v.len() / 2]
        }
    };
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    println!("class | share of total (median) | |error|/total: median, max | median se/total | cases with |error| > 3 se and > 1e-3");
    for c in 0..nc {
        let flagged = errors[c]
            .iter()
            .zip(&noise[c])
            .filter(|(e, n)| e.abs() > 3.0 * **n && e.abs() > 1e-3)
            .count();
        println!(
            "{:9} | {:.1e} | {:.1e} {:.1e} | {:.1e} | {flagged}/{}",
            WORD_CLASSES[c],
            median(&shares[c]),
            median(&errors[c]),
            max(&errors[c]),
            median(&noise[c]),
            errors[c].len()
        );
    }
    // The single scattering is exact (the model's adaptive cubature), so the error of the total is
    // the error of the multiple part; against the tracer's multiple part alone its noise is far
    // smaller than that of the path-traced total at grazing, where the single lobe dominates it.
    let mut errs: Vec<f64> = multiple.iter().map(|m| m.0.abs()).collect();
    errs.sort_by(f64::total_cmp);
    if let Some(&worst) = errs.last() {
        let q = |p: f64| errs[((errs.len() - 1) as f64 * p).round() as usize];
        let n = errs.len();
        let within = |t: f64| errs.iter().filter(|&&x| x <= t).count();
        let within_noise = multiple
            .iter()
            .filter(|m| m.0.abs() <= 1e-3 + 2.0 * m.1)
            .count();
        println!(
            "multiple scattering against the tracer's, per total (single exact): median {:.2e}, 90th percentile {:.2e}, max {worst:.2e}; within 1e-3 {}/{n}, within 1e-3 + 2 s.e. {within_noise}/{n}, within 1e-2 {}/{n}",
            q(0.5),
            q(0.9),
            within(1e-3),
            within(1e-2)
        );
    }
}

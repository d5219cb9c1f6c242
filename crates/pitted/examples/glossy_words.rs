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
}

//! The glossy model's sharp lobes (α 0.001–0.05, below the accuracy sweep's 0.05) against the path
//! tracer's per-word split (release only; prints one line per case): the multiple part's error and
//! the pure-lobe words' (L→L, L→L→L, four and more) and "4+ with B"'s, each as a fraction of the
//! traced total with the tracer's standard error, and beside them the mirror's exact chains
//! (α = 0, `mirror_pit_chains`) against the tracer: where the model's words blend into the
//! closure's, the mirror's chains are the α → 0 limit a successor can build on (README, "Sharp
//! lobes, accuracy").
//! `cargo run --release -p pitted --example glossy_sharp_lobes [paths]`

#[path = "../tests/common/sweep.rs"]
#[allow(dead_code)]
mod sweep;

use pitted::brdf::glossy::{
    mirror_pit_chains, Glossy, GlossyPathTrace, GlossySurface, WORD_CLASSES,
};
use pitted::{Brdf, Direction, Surface};

fn main() {
    let (paths, _, _) = sweep::arguments(2_000_000);
    // the sweep's geometries and one off the plane where the mirror's three-bounce chain is strong
    let mut geoms = sweep::SWEEP_GEOMETRIES.to_vec();
    geoms.push((30.0, 0.0, 40.0, 150.0));
    let show = ["LL", "LLL", "4+ pure L", "4+ with B"];
    for &(rho, psi, s) in &[(0.7, 70.0, 0.5), (0.9, 90.0, 0.8), (0.8, 30.0, 1.0)] {
        for &alpha in &[0.001, 0.003, 0.01, 0.02, 0.035, 0.05] {
            let surf = Surface::single(rho, f64::to_radians(psi)).unwrap();
            let g = GlossySurface::new(surf, s, alpha, 1.5).unwrap();
            let m = Glossy::new(g.clone());
            // at least the tracer's 10/α² paths (10⁷ at α = 0.001)
            let paths = paths.max(GlossyPathTrace::min_samples(alpha).ceil() as u64);
            let pt = GlossyPathTrace::new(g.clone(), paths, 7).unwrap();
            for &(ti, pi, to, po) in &geoms {
                let i = Direction::new(f64::to_radians(ti), f64::to_radians(pi)).unwrap();
                let e = Direction::new(f64::to_radians(to), f64::to_radians(po)).unwrap();
                if alpha == 0.0 && ti == to && pi == po {
                    continue;
                }
                let est = pt.estimate_by_word(&i, &e);
                let v = m.eval(&i, &e);
                let total = v.single + est.multiple;
                let words = m.multiple_by_word(&i, &e);
                let mut line = format!("{rho} {psi} {s} {alpha} | {ti} {pi} {to} {po} | tot {total:.4e} mult err {:+.2e} se {:.1e} |", (v.multiple - est.multiple) / total, est.multiple_stderr / total);
                for name in show {
                    let c = WORD_CLASSES.iter().position(|&x| x == name).unwrap();
                    let (mean, se) = est.classes[c];
                    line += &format!(
                        " {name}: {:+.2e}({:.0e})",
                        (words[c] - mean) / total,
                        se / total
                    );
                }
                let w = g.wall();
                let a = f64::to_radians(psi);
                let k2 = mirror_pit_chains(a, w, &i, &e, 2) - mirror_pit_chains(a, w, &i, &e, 3);
                let k3 = mirror_pit_chains(a, w, &i, &e, 3) - mirror_pit_chains(a, w, &i, &e, 4);
                let k4 = mirror_pit_chains(a, w, &i, &e, 4);
                let c = |n: &str| WORD_CLASSES.iter().position(|&x| x == n).unwrap();
                line += &format!(
                    " | mirror-pt LL {:+.2e} LLL {:+.2e} 4+ {:+.2e}",
                    (k2 - est.classes[c("LL")].0) / total,
                    (k3 - est.classes[c("LLL")].0) / total,
                    (k4 - est.classes[c("4+ pure L")].0) / total
                );
                println!("{line}");
            }
        }
    }
}

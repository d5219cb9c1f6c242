//! The glossy pit's multiple scattering split by bounce word (MATH.md §8): the per-word path
//! tracer against the ordinary one, the words the closures make exact (BB, BBB) against it, and
//! the patterned closure's exact one-body-bounce words (L→B→e, B→L→e) against it, in units of the
//! tracer's standard errors (fixed seeds, sample counts small enough for debug builds); the
//! patterned closure's continuity in α and Ψ (the fits take finite differences).

use pitted::brdf::glossy::{
    word_class, Closure, Glossy, GlossyPathTrace, GlossySurface, WORD_CLASSES,
};
use pitted::{ApertureDistribution, Brdf, Direction, Surface};

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::new(theta_deg.to_radians(), phi_deg.to_radians()).unwrap()
}

fn glossy(rho: f64, psi_deg: f64, s: f64, alpha: f64) -> GlossySurface {
    let surface =
        Surface::new(rho, 1.0, ApertureDistribution::Single(psi_deg.to_radians())).unwrap();
    GlossySurface::new(surface, s, alpha, 1.5).unwrap()
}

fn class(name: &str) -> usize {
    WORD_CLASSES.iter().position(|&c| c == name).unwrap()
}

#[test]
fn word_classes_read_words_in_light_order() {
    // bit k = 1: a lobe bounce at the k-th wall hit after the source
    assert_eq!(word_class(0b1, 1), None);
    assert_eq!(WORD_CLASSES[word_class(0b00, 2).unwrap()], "BB");
    assert_eq!(WORD_CLASSES[word_class(0b01, 2).unwrap()], "LB");
    assert_eq!(WORD_CLASSES[word_class(0b10, 2).unwrap()], "BL");
    assert_eq!(WORD_CLASSES[word_class(0b011, 3).unwrap()], "LLB");
    assert_eq!(WORD_CLASSES[word_class(0b100, 3).unwrap()], "BBL");
    assert_eq!(WORD_CLASSES[word_class(0b010, 3).unwrap()], "BLB");
    assert_eq!(WORD_CLASSES[word_class(0b1111, 4).unwrap()], "4+ pure L");
    assert_eq!(WORD_CLASSES[word_class(0b1011, 4).unwrap()], "4+ with B");
}

#[test]
fn the_words_sum_to_the_path_tracers_multiple_scattering() {
    for &(rho, psi, s, alpha, ti, to, po) in &[
        (0.8, 60.0, 0.5, 0.2, 30.0, 40.0, 180.0),
        (0.5, 90.0, 0.8, 0.05, 60.0, 50.0, 90.0),
        (0.9, 30.0, 0.2, 0.5, 0.0, 70.0, 0.0),
    ] {
        let pt = GlossyPathTrace::new(glossy(rho, psi, s, alpha), 40_000, 5).unwrap();
        let other = GlossyPathTrace::new(glossy(rho, psi, s, alpha), 40_000, 6).unwrap();
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let words = pt.estimate_by_word(&i, &e);
        let sum: f64 = words.classes.iter().map(|c| c.0).sum();
        assert!((sum - words.multiple).abs() <= 1e-12 * words.multiple);
        let plain = other.estimate(&i, &e);
        // total_stderr bounds the multiple part's (the single part is the same in both)
        let se = words.multiple_stderr.hypot(plain.total_stderr);
        assert!(
            (words.multiple - plain.multiple).abs() < 4.0 * se,
            "{psi} {s} {alpha}: by word {} vs {} ± {se}",
            words.multiple,
            plain.multiple
        );
    }
}

#[test]
fn exact_words_and_the_one_body_bounce_words_match_the_path_tracer() {
    // BB and BBB: b² sin²Ψ/(4π) and b³ h sin²Ψ/(4π) whatever the lobe (uniform irradiance after a
    // body bounce), exact in every closure. LB, BL: the landing-pattern terms, exact but for the
    // tables' fixed rules (the default model's finer table within 1 % of these words on the sweep
    // of examples/glossy_words.rs, the fits' within 3 %, where the hybrid closure is 20–40 % off),
    // 4 s.e. on top.
    for &(rho, psi, s, alpha, ti, to, po) in &[
        (0.9, 30.0, 0.5, 0.5, 60.0, 60.0, 0.0),
        (0.8, 60.0, 0.5, 0.2, 30.0, 40.0, 180.0),
        (0.5, 90.0, 0.5, 0.05, 45.0, 30.0, 90.0),
    ] {
        let g = glossy(rho, psi, s, alpha);
        let model = Glossy::new(g.clone());
        let pt = GlossyPathTrace::new(g, 60_000, 11).unwrap();
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let words = pt.estimate_by_word(&i, &e);
        let closure = model.multiple_by_word(&i, &e);
        for (name, allowance) in [("BB", 0.0), ("BBB", 0.0), ("LB", 0.03), ("BL", 0.03)] {
            let (mean, se) = words.classes[class(name)];
            let want = closure[class(name)];
            assert!(
                (want - mean).abs() < allowance * mean + 4.0 * se,
                "{psi} {s} {alpha} {name}: model {want} vs path tracing {mean} ± {se}"
            );
        }
    }
}

/// A deep pit's one-body-bounce words at grazing, where the fits' landing table is coarse: a
/// sharp lobe (α 0.05) lands in a thin sheet that its 24 tents, 6 × 8 entry points and 10 θ nodes
/// resolve 5 % low at 80° → 80°, 150°, and a broader one (α 0.2) near the wall's horizon, where
/// its 16 × 16 visible normals put it 3 % high. The default model takes these words from the finer
/// table built with its three-bounce patterns (within 0.7 % of a brute-force Monte Carlo of the
/// landing pattern at θ ≤ 80°). Against the tracer's B→L→e at 10⁶ paths (s.e. 0.3 %, 0.4 %) the
/// model is −0.3 % and +0.4 % off, the fits' words −5.1 % and +3.1 %; those are checked to be
/// off, so that the comparison can fail. (L→B→e is the same word read backwards, the same here
/// by symmetry; the tracer's estimate of it is 5 % noisy at this count.)
#[test]
fn regression_one_body_bounce_words_resolve_sharp_lobes_in_deep_pits() {
    let bl = class("BL");
    for &(rho, s, alpha, seed) in &[(0.9, 0.8, 0.05, 21), (0.3, 0.5, 0.2, 22)] {
        let g = glossy(rho, 90.0, s, alpha);
        let (i, e) = (dir(80.0, 0.0), dir(80.0, 150.0));
        let model = Glossy::new(g.clone()).multiple_by_word(&i, &e)[bl];
        let fits = Glossy::new(g.clone())
            .with_closure(Closure::Patterned)
            .multiple_by_word(&i, &e)[bl];
        let (mean, se) = GlossyPathTrace::new(g, 1_000_000, seed)
            .unwrap()
            .estimate_by_word(&i, &e)
            .classes[bl];
        assert!(
            (model - mean).abs() < 1.5e-2 * mean + 4.0 * se,
            "α {alpha}: the model's {model:.5e} against path tracing {mean:.5e} ± {se:.1e}"
        );
        assert!(
            (fits - mean).abs() > 2e-2 * mean + 2.0 * se,
            "α {alpha}: the coarse table's {fits:.5e} is as close"
        );
    }
}

#[test]
fn the_patterned_closure_improves_the_one_body_bounce_words() {
    // The shallow pit at backscatter, where the lobe's first reflection lands where the viewer
    // sees it: the hybrid closure's uniform spread is ~40 % low on LB and BL.
    let g = glossy(0.9, 30.0, 0.5, 0.5);
    let patterned = Glossy::new(g.clone());
    let hybrid = patterned.clone().with_closure(Closure::Hybrid);
    let pt = GlossyPathTrace::new(g, 60_000, 13).unwrap();
    let (i, e) = (dir(60.0, 0.0), dir(60.0, 0.0));
    let words = pt.estimate_by_word(&i, &e);
    let (p, h) = (
        patterned.multiple_by_word(&i, &e),
        hybrid.multiple_by_word(&i, &e),
    );
    for name in ["LB", "BL"] {
        let (mean, se) = words.classes[class(name)];
        let k = class(name);
        assert!(
            (p[k] - mean).abs() + 4.0 * se < (h[k] - mean).abs(),
            "{name}: patterned {} hybrid {} path tracing {mean} ± {se}",
            p[k],
            h[k]
        );
    }
}

#[test]
fn the_patterned_closure_is_continuous_in_roughness_and_aperture() {
    // The fits take finite differences in α and Ψ: a step of 1e-8 changes the value by no more
    // than the slope over a step of 1e-4 allows (×10). A jump from the landing pattern's deposits
    // or the visible arcs' ends would be one ray's weight, ~1e-5 of the value, 100× the bound. (The
    // slope itself is only piecewise smooth: the landing ramp is linear in each ray's height.)
    let (i, e) = (dir(50.0, 0.0), dir(35.0, 150.0));
    let at = |psi: f64, alpha: f64| {
        Glossy::new(glossy(0.7, psi, 0.6, alpha))
            .eval(&i, &e)
            .multiple
    };
    let base = at(55.0, 0.3);
    for (name, f) in [
        (
            "alpha",
            &(|d: f64| at(55.0, 0.3 + d)) as &dyn Fn(f64) -> f64,
        ),
        ("aperture", &|d: f64| at(55.0 + d.to_degrees(), 0.3)),
    ] {
        let slope = (f(1e-4) - base) / 1e-4;
        let step = f(1e-8) - base;
        assert!(
            step.abs() <= 10.0 * slope.abs() * 1e-8 + 1e-14 * base,
            "{name}: a step of 1e-8 changes {base} by {step} (slope {slope})"
        );
    }
}

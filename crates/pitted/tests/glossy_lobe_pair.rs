//! The two-lobe closure's word L→L→e (MATH.md §8, "The two-lobe word"): the cubature against a
//! brute-force Monte Carlo over pairs of wall points written here, against the path tracer's
//! word split, against the mirror chains' closed form as α → 0, and its symmetries.

use pitted::brdf::glossy::{
    mirror_pit_chains, Closure, Glossy, GlossyPathTrace, GlossySurface, Wall, WORD_CLASSES,
};
use pitted::{ApertureDistribution, Brdf, Direction, Surface, Vec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::PI;

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::from_degrees(theta_deg, phi_deg).unwrap()
}

/// A pit of aperture `psi` degrees (coverage 1) whose walls are all lobe (s = 1).
fn lobe_pit(psi: f64, alpha: f64) -> GlossySurface {
    let surface = Surface::new(0.5, 1.0, ApertureDistribution::Single(psi.to_radians())).unwrap();
    GlossySurface::new(surface, 1.0, alpha, 1.5).unwrap()
}

/// The model's L→L→e word, sr⁻¹.
fn model_word(g: &GlossySurface, i: &Direction, e: &Direction) -> f64 {
    let ll = WORD_CLASSES.iter().position(|&c| c == "LL").unwrap();
    Glossy::new(g.clone()).multiple_by_word(i, e)[ll]
}

/// The word by brute force: pairs of points drawn uniformly on the cavity (unit sphere, centre at
/// height cos Ψ above the orifice plane), the first lit from i, the second seen from e, with the
/// étendue `cos γ₁ cos γ₂ / r²` of their chord and the lobe at both ends; `(mean, standard error)`.
fn brute_force(
    psi: f64,
    alpha: f64,
    i: &Direction,
    e: &Direction,
    n: usize,
    seed: u64,
) -> (f64, f64) {
    let wall = Wall::new(0.5, 1.0, alpha, 1.5).unwrap();
    let psi = psi.to_radians();
    let cp = psi.cos();
    let centre = Vec3::new(0.0, 0.0, cp);
    let (i, e) = (i.vector(), e.vector());
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    // the inward normal of a cavity point, uniform over the cap m_z ≥ cos Ψ
    let mut normal = || {
        let z = 1.0 - rng.random::<f64>() * (1.0 - cp);
        let ph = 2.0 * PI * rng.random::<f64>();
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * ph.cos(), r * ph.sin(), z)
    };
    // the ray from p along w leaves the sphere at p + 2 (m·w) w: it escapes if that is above the
    // orifice plane
    let escapes = |p: Vec3, m: Vec3, w: Vec3| m.dot(w) > 0.0 && (p + w * (2.0 * m.dot(w))).z > 0.0;
    let (mut s1, mut s2) = (0.0, 0.0);
    for _ in 0..n {
        let (m1, m2) = (normal(), normal());
        let (p1, p2) = (centre - m1, centre - m2);
        let mut x = 0.0;
        if escapes(p1, m1, i) && escapes(p2, m2, e) {
            let chord = p2 - p1;
            let r = chord.norm();
            let d = chord * (1.0 / r);
            let (g1, g2) = (m1.dot(d), -m2.dot(d));
            if g1 > 0.0 && g2 > 0.0 {
                x = wall.eval(m1, i, d) * m1.dot(i) * wall.eval(m2, -d, e) * m2.dot(e) * g1 * g2
                    / (r * r);
            }
        }
        s1 += x;
        s2 += x * x;
    }
    let mean = s1 / n as f64;
    let se = ((s2 / n as f64 - mean * mean) / n as f64).sqrt();
    // cavity area 2π(1 − cos Ψ) per point; the orifice π sin²Ψ and the two cosines normalise
    let k = (2.0 * PI * (1.0 - cp)).powi(2) / (PI * psi.sin().powi(2) * i.z * e.z);
    (k * mean, k * se)
}

#[test]
fn two_lobe_word_matches_brute_force_pairs_of_wall_points() {
    // broad lobes, where uniform pairs converge; the cubature's own error is ~1e-3 of the word
    for (k, &(psi, alpha, ti, to, po)) in [
        (60.0, 0.5, 45.0, 30.0, 90.0),
        (90.0, 0.5, 30.0, 30.0, 180.0),
        (30.0, 0.3, 45.0, 30.0, 90.0),
        (80.0, 0.4, 0.0, 50.0, 0.0),
    ]
    .iter()
    .enumerate()
    {
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let x = model_word(&lobe_pit(psi, alpha), &i, &e);
        let (m, se) = brute_force(psi, alpha, &i, &e, 300_000, 11 + k as u64);
        assert!(
            (x - m).abs() < 4.0 * se + 3e-3 * m,
            "Ψ {psi} α {alpha} {ti}→{to},{po}: cubature {x:e}, brute force {m:e} ± {se:e}"
        );
        assert!(se < 0.02 * m, "the test's noise: {se:e} of {m:e}");
    }
}

#[test]
fn two_lobe_word_matches_the_path_tracers_word() {
    let ll = WORD_CLASSES.iter().position(|&c| c == "LL").unwrap();
    for (k, &(psi, alpha, ti, to, po)) in
        [(90.0, 0.3, 30.0, 40.0, 120.0), (60.0, 0.2, 0.0, 0.0, 0.0)]
            .iter()
            .enumerate()
    {
        let g = lobe_pit(psi, alpha);
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let x = model_word(&g, &i, &e);
        let est = GlossyPathTrace::new(g, 60_000, 40 + k as u64)
            .unwrap()
            .estimate_by_word(&i, &e);
        let (m, se) = est.classes[ll];
        assert!(
            (x - m).abs() < 4.0 * se,
            "Ψ {psi} α {alpha}: {x:e} vs {m:e} ± {se:e}"
        );
    }
}

#[test]
fn two_lobe_word_tends_to_the_mirror_chain_as_the_lobe_sharpens() {
    // the mirror's two-bounce chords in closed form (mirror_pit_chains from 2 less from 3); the
    // glossy word approaches it linearly in α
    for &(ti, to, po) in &[(45.0, 30.0, 90.0), (75.0, 70.0, 180.0)] {
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let mirror = Wall::new(0.5, 1.0, 0.0, 1.5).unwrap();
        let chain = mirror_pit_chains(90f64.to_radians(), &mirror, &i, &e, 2)
            - mirror_pit_chains(90f64.to_radians(), &mirror, &i, &e, 3);
        let err = |alpha: f64| (model_word(&lobe_pit(90.0, alpha), &i, &e) - chain) / chain;
        let (coarse, fine) = (err(0.02), err(0.005));
        assert!(fine.abs() < 1e-2, "{ti}→{to}: {fine:e} at α 0.005");
        assert!(
            fine.abs() < 0.5 * coarse.abs(),
            "{ti}→{to}: {coarse:e} → {fine:e}"
        );
    }
}

#[test]
fn two_lobe_closure_is_reciprocal_and_mirror_symmetric() {
    let g = lobe_pit(70.0, 0.15);
    let model = Glossy::new(g.clone());
    for &(ti, to, po) in &[(20.0, 50.0, 30.0), (65.0, 40.0, 160.0), (80.0, 75.0, 95.0)] {
        let a = model.eval(&dir(ti, 0.0), &dir(to, po)).total;
        let b = model.eval(&dir(to, po), &dir(ti, 0.0)).total;
        let c = model.eval(&dir(ti, 0.0), &dir(to, -po)).total;
        assert!((a - b).abs() <= 1e-12 * a, "{ti}→{to},{po}: {a} vs {b}");
        assert!((a - c).abs() <= 1e-9 * a, "{ti}→{to},±{po}: {a} vs {c}");
    }
    // of the lobe's words only L→L→e, L→L→L, the three-bounce words and the longer ones
    // (tests/glossy_three_bounce.rs) differ from the patterned closure's
    let patterned = model.clone().with_closure(Closure::Patterned);
    let (i, e) = (dir(40.0, 0.0), dir(25.0, 135.0));
    let (w2, wp) = (
        model.multiple_by_word(&i, &e),
        patterned.multiple_by_word(&i, &e),
    );
    let at = |name: &str| WORD_CLASSES.iter().position(|&c| c == name).unwrap();
    let exact = [
        at("LL"),
        at("LLL"),
        at("4+ pure L"),
        at("4+ with B"),
        at("BLB"),
        at("BLL"),
        at("LBL"),
        at("LLB"),
    ];
    for (k, (x, y)) in w2.iter().zip(&wp).enumerate() {
        if !exact.contains(&k) {
            assert_eq!(x, y, "{}", WORD_CLASSES[k]);
        }
    }
    let (m2, mp) = (model.eval(&i, &e).multiple, patterned.eval(&i, &e).multiple);
    let changed: f64 = exact.iter().map(|&k| w2[k] - wp[k]).sum();
    assert!(((m2 - mp) - changed).abs() < 1e-12 * m2, "{m2} {mp}");
    // the fits' fixed rule keeps the patterned closure's word
    let fixed = model.clone().with_fixed_rule();
    assert_eq!(fixed.multiple_by_word(&i, &e)[exact[0]], wp[exact[0]]);
}

/// Issue 15, sharp lobes: the two-lobe word's GGX factors were evaluated from cosines, whose
/// `1 − cos²` cancels once α² nears the machine epsilon: the word drifted by 1 % at α = 1e-7 and
/// was NaN from α ≈ 3e-9 (and the BRDF with it, printed as NaN by `pitted brdf`). Now the word
/// keeps its α → 0 limits down to the smallest roughness a wall takes: off the caustic the mirror's
/// two-bounce chords in closed form (an independent computation), on the retro-reflection caustic
/// growth exactly as 1/α (the overlap of two lobes of width α).
#[test]
fn regression_the_two_lobe_word_of_sharp_lobes_is_finite_and_tends_to_its_limits() {
    use pitted::brdf::glossy::MIN_ROUGHNESS;
    let (i, e) = (dir(30.0, 0.0), dir(40.0, 150.0));
    let mirror = Wall::new(0.5, 1.0, 0.0, 1.5).unwrap();
    for psi in [70.0, 90.0] {
        let chain = mirror_pit_chains(f64::to_radians(psi), &mirror, &i, &e, 2)
            - mirror_pit_chains(f64::to_radians(psi), &mirror, &i, &e, 3);
        let word = |alpha: f64| model_word(&lobe_pit(psi, alpha), &i, &e);
        let reference = word(1e-6);
        // the cubature's own error against the closed form (its rule, ~1e-3 of the word)
        assert!(
            ((reference - chain) / chain).abs() < 2e-3,
            "Ψ {psi}: {reference:e} against the chords' {chain:e}"
        );
        for alpha in [1e-8, 1e-9, MIN_ROUGHNESS] {
            let w = word(alpha);
            assert!(
                ((w - reference) / reference).abs() < 1e-6,
                "Ψ {psi}, α {alpha:e}: {w:e} against {reference:e} at α 1e-6"
            );
        }
    }
    // the caustic: i = e, where the mirror's chains focus
    for (ti, psi) in [(0.0, 90.0), (30.0, 70.0)] {
        let i = dir(ti, 0.0);
        let scaled = |alpha: f64| alpha * model_word(&lobe_pit(psi, alpha), &i, &i);
        let reference = scaled(1e-6);
        assert!(reference.is_finite() && reference > 0.0);
        for alpha in [1e-8, MIN_ROUGHNESS] {
            let v = scaled(alpha);
            assert!(
                ((v - reference) / reference).abs() < 1e-5,
                "θ {ti}, Ψ {psi}, α {alpha:e}: α·word {v:e} against {reference:e} at α 1e-6"
            );
        }
    }
}

//! The two-lobe closure's three-bounce words (MATH.md §8, "The three-bounce words"): B→L→B,
//! B→L→L, L→B→L, L→L→B and the pure-lobe L→L→L against a brute-force Monte Carlo over triples
//! of wall points written here, against the path tracer's word split, and the model's
//! reciprocity with them.

use pitted::brdf::glossy::{Closure, Glossy, GlossyPathTrace, GlossySurface, Wall, WORD_CLASSES};
use pitted::{ApertureDistribution, Brdf, Direction, Surface, Vec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::PI;

/// The words this file checks, in the order of [`WORD_CLASSES`] (first letter = first bounce).
const WORDS: [&str; 5] = ["BLB", "BLL", "LBL", "LLB", "LLL"];

/// The tolerance of each word of [`WORDS`] against an independent estimate (besides its noise),
/// `(of the word, of the total)`: the rules' own error, measured up to 1.5 % of each word with a
/// body bounce, and for L→L→L up to 4.3 % where the lobes are broad (α 0.4–0.5) and 27 % near grazing
/// (70° → 60° forward, α = 0.2, where the word is 7e-4 of the total: 1.5e-4 of it).
fn tolerance(word: &str) -> (f64, f64) {
    if word == "LLL" {
        (5e-2, 2e-4)
    } else {
        (2.5e-2, 0.0)
    }
}

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::from_degrees(theta_deg, phi_deg).unwrap()
}

/// A pit of aperture `psi` degrees (coverage 1) with the blend wall (ρ, s, α, η = 1.5).
fn pit(rho: f64, psi: f64, s: f64, alpha: f64) -> GlossySurface {
    let surface = Surface::new(rho, 1.0, ApertureDistribution::Single(psi.to_radians())).unwrap();
    GlossySurface::new(surface, s, alpha, 1.5).unwrap()
}

/// The model's words [`WORDS`], sr⁻¹.
fn model_words(g: &GlossySurface, i: &Direction, e: &Direction) -> [f64; 5] {
    let words = Glossy::new(g.clone()).multiple_by_word(i, e);
    WORDS.map(|w| words[WORD_CLASSES.iter().position(|&c| c == w).unwrap()])
}

/// The words [`WORDS`] by brute force, `(mean, standard error)` each: triples of wall points,
/// the first where a ray entering the orifice uniformly from i first meets the wall (so that it
/// is distributed as the irradiance `m·i` on the lit cavity), the last likewise from e, the
/// middle one uniform on the cavity (unit sphere, centre at height cos Ψ above the orifice
/// plane); each bounce the wall's body `(1 − s)ρ/π` or lobe `s f_lobe` as the word says, and
/// the étendue `cos γ₁ cos γ₂ / r²` of each chord spelled out.
fn brute_force(
    (rho, psi, s, alpha): (f64, f64, f64, f64),
    i: &Direction,
    e: &Direction,
    n: usize,
    seed: u64,
) -> [(f64, f64); 5] {
    let wall = Wall::new(rho, 1.0, alpha, 1.5).unwrap();
    let body = (1.0 - s) * rho / PI;
    let psi = psi.to_radians();
    let (sp, cp) = psi.sin_cos();
    let centre = Vec3::new(0.0, 0.0, cp);
    let (i, e) = (i.vector(), e.vector());
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    // the far intersection of the ray p − t w (t > 0) with the unit sphere about the centre
    let first_hit = |w: Vec3, rng: &mut Pcg64Mcg| {
        let (r, ph) = (
            sp * rng.random::<f64>().sqrt(),
            2.0 * PI * rng.random::<f64>(),
        );
        let p = Vec3::new(r * ph.cos(), r * ph.sin(), 0.0);
        let q = p - centre;
        let b = q.dot(w);
        let t = b + (b * b - q.dot(q) + 1.0).sqrt();
        let x = p - w * t;
        (x, centre - x)
    };
    let (mut s1, mut s2) = ([0.0; 5], [0.0; 5]);
    for _ in 0..n {
        let (p1, m1) = first_hit(i, &mut rng);
        let (p3, m3) = first_hit(e, &mut rng);
        let z = 1.0 - rng.random::<f64>() * (1.0 - cp);
        let ph = 2.0 * PI * rng.random::<f64>();
        let rz = (1.0 - z * z).max(0.0).sqrt();
        let m2 = Vec3::new(rz * ph.cos(), rz * ph.sin(), z);
        let p2 = centre - m2;
        let etendue = |p: Vec3, mp: Vec3, q: Vec3, mq: Vec3| {
            let chord = q - p;
            let r2 = chord.dot(chord);
            let d = chord * (1.0 / r2.sqrt());
            (d, (mp.dot(d) * -mq.dot(d)).max(0.0) / r2)
        };
        let (d12, g12) = etendue(p1, m1, p2, m2);
        let (d23, g23) = etendue(p2, m2, p3, m3);
        let first = [body, s * wall.lobe(m1, i, d12)];
        let middle = [body, s * wall.lobe(m2, -d12, d23)];
        let last = [body, s * wall.lobe(m3, -d23, e)];
        for (k, w) in WORDS.iter().enumerate() {
            let lobe = |j: usize| usize::from(w.as_bytes()[j] == b'L');
            let x = first[lobe(0)] * middle[lobe(1)] * last[lobe(2)] * g12 * g23;
            s1[k] += x;
            s2[k] += x * x;
        }
    }
    // the densities: (m·i)/(π sin²Ψ cos θi) of the first point, likewise of the last, and
    // 1/(2π (1 − cos Ψ)) of the middle; the orifice π sin²Ψ and cos θi cos θo normalise
    let k = PI * sp * sp * 2.0 * PI * (1.0 - cp);
    std::array::from_fn(|w| {
        let mean = s1[w] / n as f64;
        let se = ((s2[w] / n as f64 - mean * mean) / n as f64).sqrt();
        (k * mean, k * se)
    })
}

#[test]
fn three_bounce_words_match_brute_force_triples_of_wall_points() {
    // broad lobes, where uniform triples converge; the rules' own error is up to 1.5 % of a word
    for (k, &(wall, ti, to, po)) in [
        ((0.8, 70.0, 0.5, 0.4), 40.0, 30.0, 120.0),
        ((0.9, 90.0, 0.5, 0.5), 0.0, 50.0, 0.0),
    ]
    .iter()
    .enumerate()
    {
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let g = pit(wall.0, wall.1, wall.2, wall.3);
        let got = model_words(&g, &i, &e);
        let total = Glossy::new(g).eval(&i, &e).total;
        let want = brute_force(wall, &i, &e, 6_000_000, 21 + k as u64);
        for (w, (x, (m, se))) in WORDS.iter().zip(got.iter().zip(want)) {
            let (of_word, of_total) = tolerance(w);
            assert!(
                (x - m).abs() < 4.0 * se + of_word * m + of_total * total,
                "{wall:?} {ti}→{to},{po} {w}: model {x:e}, brute force {m:e} ± {se:e}"
            );
            assert!(se < 0.02 * m, "the test's noise in {w}: {se:e} of {m:e}");
        }
    }
}

#[test]
fn three_bounce_words_match_the_path_tracers_words() {
    // sharper lobes than brute force can reach, off the plane of incidence and near grazing
    for (k, &(wall, ti, to, po)) in [
        ((0.9, 60.0, 0.5, 0.1), 50.0, 40.0, 100.0),
        ((0.7, 90.0, 0.8, 0.2), 70.0, 60.0, 180.0),
    ]
    .iter()
    .enumerate()
    {
        let g = pit(wall.0, wall.1, wall.2, wall.3);
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let got = model_words(&g, &i, &e);
        let total = Glossy::new(g.clone()).eval(&i, &e).total;
        let est = GlossyPathTrace::new(g, 200_000, 60 + k as u64)
            .unwrap()
            .estimate_by_word(&i, &e);
        for (w, x) in WORDS.iter().zip(got) {
            let (m, se) = est.classes[WORD_CLASSES.iter().position(|c| c == w).unwrap()];
            let (of_word, of_total) = tolerance(w);
            assert!(
                (x - m).abs() < 4.0 * se + of_word * m + of_total * total,
                "{wall:?} {ti}→{to},{po} {w}: model {x:e}, path tracer {m:e} ± {se:e}, total {total:e}"
            );
        }
    }
}

#[test]
fn three_bounce_words_keep_the_model_reciprocal() {
    let model = Glossy::new(pit(0.8, 75.0, 0.6, 0.15));
    for &(ti, to, po) in &[(20.0, 50.0, 30.0), (65.0, 40.0, 160.0), (80.0, 75.0, 95.0)] {
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let a = model.eval(&i, &e).total;
        let b = model.eval(&dir(to, po), &dir(ti, 0.0)).total;
        assert!((a - b).abs() <= 1e-12 * a, "{ti}→{to},{po}: {a} vs {b}");
        // B→L→L is L→L→B reversed; B→L→B and L→B→L are their own reverses
        let (w, r) = (
            model.multiple_by_word(&i, &e),
            model.multiple_by_word(&e, &i),
        );
        let at = |name: &str| WORD_CLASSES.iter().position(|&c| c == name).unwrap();
        for (x, y) in [
            ("BLL", "LLB"),
            ("BLB", "BLB"),
            ("LBL", "LBL"),
            ("LLL", "LLL"),
        ] {
            let (u, v) = (w[at(x)], r[at(y)]);
            assert!(u > 0.0 && (u - v).abs() <= 1e-12 * u, "{x}: {u} vs {v}");
        }
    }
    // the words differ from the patterned closure's, which spreads landed light uniformly, but
    // B→L→B: its lobe reflects the uniform irradiance a body bounce leaves, which the closure's
    // τ̄ (a landed fraction of that irradiance, computed on its own) lands as the patterns do
    // (measured 2.0e-4 apart); and the fits' fixed rule keeps the patterned closure
    let (i, e) = (dir(40.0, 0.0), dir(25.0, 135.0));
    let patterned = model.clone().with_closure(Closure::Patterned);
    let (w2, wp) = (
        model.multiple_by_word(&i, &e),
        patterned.multiple_by_word(&i, &e),
    );
    for name in WORDS {
        let c = WORD_CLASSES.iter().position(|&x| x == name).unwrap();
        let apart = (w2[c] - wp[c]).abs();
        if name == "BLB" {
            assert!(apart < 2e-3 * wp[c], "{name}: {} {}", w2[c], wp[c]);
        } else {
            assert!(apart > 1e-3 * wp[c], "{name}: {} {}", w2[c], wp[c]);
        }
    }
    let fixed = model.clone().with_fixed_rule().multiple_by_word(&i, &e);
    let fixed_patterned = patterned.with_fixed_rule().multiple_by_word(&i, &e);
    assert_eq!(fixed, fixed_patterned);
}

/// Regression: the mirror wall (α = 0) kept the closure for every word with a body bounce when
/// rough walls got the exact three-bounce words, so the model jumped by 1.9e-2 of the total at
/// α = 0 (s = 0.5, Ψ 60°, 75° → 70° forward). Both now take them from the same patterns (one ray
/// per mirror reflection), and the step is ≤ 2.4e-4 off the retro-reflection direction.
#[test]
fn regression_three_bounce_words_are_continuous_at_the_mirror() {
    let at = |alpha: f64| Glossy::new(pit(0.8, 60.0, 0.5, alpha));
    let (near, mirror) = (at(1e-4), at(0.0));
    for &(ti, to, po) in &[(30.0, 30.0, 180.0), (45.0, 30.0, 90.0), (75.0, 70.0, 180.0)] {
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let (a, b) = (near.eval(&i, &e).total, mirror.eval(&i, &e).total);
        assert!(
            (a - b).abs() < 1e-3 * b,
            "{ti}→{to},{po}: {a} at α 1e-4, {b} at 0"
        );
    }
}

/// Regression: L→L→L's first rule of rays sampled each lobe reflection by visible normals, which
/// at i = e put the word 2.5 times the tracer's (θ 60°, Ψ 60°, α 0.2; 11 times at Ψ 30°): a path
/// that returns on itself meets the third lobe where the first was sampled, an integrand ∝ D²
/// that a rule in which D is not smooth cannot integrate. The rule about the wall normal (D
/// uniform in its warped polar angle) has no such spike: within 30 % of the tracer there, where
/// the word is 8e-4 of the total, and within 3 % a few degrees away.
#[test]
fn regression_lobe_lobe_lobe_has_no_spike_at_retro_reflection() {
    let g = pit(0.3, 60.0, 1.0, 0.2);
    let c = WORD_CLASSES.iter().position(|&w| w == "LLL").unwrap();
    for (k, &(ti, to, po, tol)) in [(60.0, 60.0, 0.0, 0.3), (30.0, 30.0, 180.0, 3e-2)]
        .iter()
        .enumerate()
    {
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let got = Glossy::new(g.clone()).multiple_by_word(&i, &e)[c];
        let (m, se) = GlossyPathTrace::new(g.clone(), 400_000, 80 + k as u64)
            .unwrap()
            .estimate_by_word(&i, &e)
            .classes[c];
        assert!(
            (got - m).abs() < 4.0 * se + tol * m,
            "{ti}→{to},{po}: model {got:e}, path tracer {m:e} ± {se:e}"
        );
    }
}

/// Below α = 0.02 no fixed rule of rays meets three sharp lobes, and L→L→L is the closure's
/// (the patterned closure's word); from 0.05 up it is the rays'; between, a smooth blend, so
/// the model stays continuous in α.
#[test]
fn lobe_lobe_lobe_passes_to_the_closure_for_sharp_lobes() {
    let c = WORD_CLASSES.iter().position(|&w| w == "LLL").unwrap();
    let (i, e) = (dir(35.0, 0.0), dir(50.0, 150.0));
    let word = |alpha: f64, closure: Closure| {
        Glossy::new(pit(0.7, 80.0, 0.9, alpha))
            .with_closure(closure)
            .multiple_by_word(&i, &e)[c]
    };
    for alpha in [1e-4, 0.01, 0.02] {
        assert_eq!(
            word(alpha, Closure::TwoLobe),
            word(alpha, Closure::Patterned)
        );
    }
    // the rays' word differs from the closure's (by far, for these lobes)
    let (rays, closure) = (word(0.05, Closure::TwoLobe), word(0.05, Closure::Patterned));
    assert!((rays - closure).abs() > 0.5 * closure, "{rays} {closure}");
    // continuous across both ends of the blend: steps of 1e-6 in α move it by ≪ 1e-3
    for alpha in [0.02, 0.035, 0.05] {
        let (a, b) = (
            word(alpha - 1e-6, Closure::TwoLobe),
            word(alpha + 1e-6, Closure::TwoLobe),
        );
        assert!((a - b).abs() < 1e-3 * a.max(b), "α {alpha}: {a} vs {b}");
    }
}

/// Regression: for sharp lobes in shallow pits almost nothing lands, and between the landing
/// table's θ nodes its patterns' interpolant dipped below 0, so the one-body-bounce words L→B
/// and B→L were −4e-5 to −1e-4 sr⁻¹ and the multiple part negative (α 0.02, Ψ ≤ 0.01 rad; found
/// by an edge probe). Every closure's words are at least 0, the fits' patterned closure's too
/// (flooring its raw words moved its values by up to 2.5e-3 of the BRDF, on a mirror wall at
/// 75° → 70°, 180°).
#[test]
fn regression_one_body_bounce_words_are_never_negative() {
    let at = |name: &str| WORD_CLASSES.iter().position(|&c| c == name).unwrap();
    for psi in [1e-4f64, 1e-2] {
        let surface = Surface::new(1.0, 1.0, ApertureDistribution::Single(psi)).unwrap();
        let model = Glossy::new(GlossySurface::new(surface, 0.5, 0.02, 1.5).unwrap());
        for &(ti, to, po) in &[(0.0, 0.0, 0.0), (30.0, 30.0, 180.0), (60.0, 45.0, 90.0)] {
            let (i, e) = (dir(ti, 0.0), dir(to, po));
            let words = model.multiple_by_word(&i, &e);
            let value = model.eval(&i, &e);
            assert!(
                words[at("LB")] >= 0.0 && words[at("BL")] >= 0.0 && value.multiple >= 0.0,
                "Ψ {psi} {ti}→{to},{po}: {words:?}, multiple {}",
                value.multiple
            );
        }
    }
    // the fits' model (the patterned closure by the fixed rule): its raw L→B was −2.9e-5 sr⁻¹
    // at the first geometry (a wall of tests/glossy_frozen.rs)
    for &(rho, psi, cov, s, alpha, ti, to, po) in &[
        (0.9, 30.0, 1.0, 0.2, 0.05, 89.9, 10.0, 90.0),
        (1.0, 0.01f64.to_degrees(), 1.0, 0.5, 0.02, 30.0, 30.0, 180.0),
    ] {
        let surface =
            Surface::new(rho, cov, ApertureDistribution::Single(f64::to_radians(psi))).unwrap();
        let wall = GlossySurface::new(surface, s, alpha, 1.5).unwrap();
        let fits = Glossy::new(wall).with_fixed_rule();
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let words = fits.multiple_by_word(&i, &e);
        assert!(
            words.iter().all(|&w| w >= 0.0),
            "fits' model, Ψ {psi} α {alpha} {ti}→{to},{po}: {words:?}"
        );
    }
}

/// In a pit too shallow for the closure's arithmetic (Ψ = 1e-9 rad: cos Ψ is 1 in floating point)
/// the closure's sum with a body bounce lost its one-body words to rounding while its words split
/// out kept them, so taking the one-body words from the finer table (and subtracting the coarse
/// table's) left the multiple part negative: −3.6e-4 sr⁻¹ at 80° → 80°, 150° (α 0.05) and
/// −1.07e-3 on a mirror wall at 75° → 70°, 180° (η 3; found by an edge probe of 6480
/// evaluations). The words with a body bounce sum to at least 0, and the mirror's multiple part.
/// (Glossy pits that shallow are refused since: their single scattering lost the lobe to the same
/// rounding until the caps went to versines; the flattest accepted pit, Ψ = 1e-5 rad, is checked.)
#[test]
fn regression_multiple_part_of_the_flattest_pits_is_not_negative() {
    use pitted::brdf::glossy::MIN_GLOSSY_APERTURE;
    let flattest = Surface::new(1.0, 1.0, ApertureDistribution::Single(1e-9)).unwrap();
    assert!(GlossySurface::new(flattest, 0.5, 0.05, 3.0).is_err());
    for &(alpha, ior) in &[(0.0, 3.0), (0.0, 1.0001), (0.02, 1.0001), (0.05, 3.0)] {
        let surface =
            Surface::new(1.0, 1.0, ApertureDistribution::Single(MIN_GLOSSY_APERTURE)).unwrap();
        let model = Glossy::new(GlossySurface::new(surface, 0.5, alpha, ior).unwrap());
        for &(ti, to, po) in &[
            (75.0, 70.0, 180.0),
            (80.0, 80.0, 150.0),
            (45.0, 45.0, 180.0),
        ] {
            let value = model.eval(&dir(ti, 0.0), &dir(to, po));
            assert!(
                value.multiple >= 0.0,
                "α {alpha} η {ior} {ti}→{to},{po}: multiple {:e}",
                value.multiple
            );
        }
    }
}

/// The pure-lobe words of four and more bounces against the path tracer's, where lobe chains
/// focus (a hemisphere at normal incidence, sharp lobes): the closure's geometric tail spreads
/// each further bounce as the lobe's albedo and was 1/100–1/300 of the tracer's word; the tail
/// of the exact words (ratio L→L→L / L→L→e) is within a factor of about 2 (measured −48 %, −54 %
/// at 10⁶ paths). The closure's word is checked too, so that the comparison can fail.
#[test]
fn longer_pure_lobe_words_follow_the_focusing_chains() {
    let at = WORD_CLASSES.iter().position(|&c| c == "4+ pure L").unwrap();
    for (k, &(s, alpha, to)) in [(0.8, 0.05, 0.0), (1.0, 0.1, 10.0)].iter().enumerate() {
        let g = pit(0.9, 90.0, s, alpha);
        let (i, e) = (dir(0.0, 0.0), dir(to, 0.0));
        let model = Glossy::new(g.clone()).multiple_by_word(&i, &e)[at];
        let closure = Glossy::new(g.clone())
            .with_closure(Closure::Patterned)
            .multiple_by_word(&i, &e)[at];
        let (m, se) = GlossyPathTrace::new(g, 1_000_000, 90 + k as u64)
            .unwrap()
            .estimate_by_word(&i, &e)
            .classes[at];
        assert!(
            (model - m).abs() < 4.0 * se + 0.6 * m,
            "s {s} α {alpha}: the model's {model:.3e} against the tracer's {m:.3e} ± {se:.1e}"
        );
        assert!(
            closure < 0.1 * m,
            "the closure's {closure:.3e}, the tracer's {m:.3e}"
        );
    }
}

/// The words of four and more bounces with a body bounce against the path tracer's where runs of
/// lobe reflections focus (a hemisphere, α = 0.05, s = 0.8): by runs (two reflections from
/// either end as the patterns land them, consecutive reflections of uniform irradiance as
/// measured) the word is 39 % and 8 % below the tracer's at normal incidence and at 30° → 30°
/// (10⁶ paths, s.e. 12 % and 13 %), the closure's 67 % and 35 % below.
#[test]
fn longer_words_with_a_body_bounce_follow_runs_of_lobe_reflections() {
    let at = WORD_CLASSES.iter().position(|&c| c == "4+ with B").unwrap();
    let g = pit(0.9, 90.0, 0.8, 0.05);
    for (k, &(t, po)) in [(0.0, 0.0), (30.0, 180.0)].iter().enumerate() {
        let (i, e) = (dir(t, 0.0), dir(t, po));
        let model = Glossy::new(g.clone()).multiple_by_word(&i, &e)[at];
        let closure = Glossy::new(g.clone())
            .with_closure(Closure::Patterned)
            .multiple_by_word(&i, &e)[at];
        let (m, se) = GlossyPathTrace::new(g.clone(), 1_000_000, 95 + k as u64)
            .unwrap()
            .estimate_by_word(&i, &e)
            .classes[at];
        assert!(
            (model - m).abs() < 4.0 * se + 0.3 * m,
            "{t}°: the model's {model:.3e} against the tracer's {m:.3e} ± {se:.1e}"
        );
        assert!((closure - m).abs() > (model - m).abs(), "{closure:.3e}");
    }
}

//! The landing closure's ingredients (MATH.md §8) against references written here: the lobe's
//! first-bounce landing fraction T(θ) and reflected power ⟨A⟩_lit(θ) against a Monte Carlo
//! estimate that samples GGX normals by the distribution of normals (not the visible normals the
//! table's rule uses) with a hard landing test, in units of its standard error; the closure's
//! exactness at s = 0; and its bounce structure against a path tracer restricted to two bounces.

#[path = "common/landing_mc.rs"]
mod landing_mc;

use landing_mc::monte_carlo;
use pitted::brdf::glossy::{LandingTable, LobeAlbedo};

#[test]
fn landing_fraction_matches_monte_carlo() {
    for (k, &(psi, alpha, theta)) in [
        (90f64, 0.2, 10f64),
        (90.0, 0.5, 50.0),
        (60.0, 0.1, 30.0),
        (30.0, 0.3, 70.0),
    ]
    .iter()
    .enumerate()
    {
        let (psi, theta) = (psi.to_radians(), theta.to_radians());
        let lobe = LobeAlbedo::new(alpha, 1.5);
        let table = LandingTable::new(psi, alpha, 1.5, &lobe);
        let [(t, t_se), (a, a_se)] = monte_carlo(psi, alpha, theta, 100_000, 7 + k as u64);
        // the table's fixed rule is good to 1.4 % of A in ⟨A⟩ and 1.7 % of A in T (16 × 16
        // visible normals; 4.5 % with the earlier 6 × 8; `examples/glossy_landing.rs`, 36 points):
        // 2 % of A plus 4 standard errors
        let (zt, za) = (
            ((table.landing(theta) - t).abs() - 0.02 * a) / t_se,
            ((table.reflected(theta) - a).abs() - 0.02 * a) / a_se,
        );
        assert!(
            zt < 4.0 && za < 4.0,
            "Ψ {psi} α {alpha} θ {theta}: T {} vs {t} ± {t_se} (z {zt:.1}); A {} vs {a} ± {a_se} (z {za:.1})",
            table.landing(theta),
            table.reflected(theta)
        );
        // the landing light is part of the reflected light
        assert!(table.landing(theta) <= table.reflected(theta));
    }
}

#[test]
fn intermediate_factor_lies_between_zero_and_the_lobe_albedo() {
    // τ̄ must lie in [0, Ā]: a lobe lands at most what it reflects
    for &(psi, alpha) in &[(90f64, 0.3), (40.0, 0.1), (75.0, 0.8)] {
        let lobe = LobeAlbedo::new(alpha, 1.5);
        let table = LandingTable::new(psi.to_radians(), alpha, 1.5, &lobe);
        let tau = table.intermediate();
        assert!(
            tau >= 0.0 && tau <= lobe.hemispherical(),
            "{psi} {alpha}: {tau}"
        );
    }
}

/// A shallow pit lands almost nothing: the landing ramp was 0.01 sphere radii wide, wider than the
/// pit (depth 1 − cos Ψ = 5e-5 at Ψ 0.01 rad), so rays leaving within a few degrees of the orifice
/// plane counted as half landed and T(80°) stayed 6.7e-3 (α 0.05) however flat the pit; and τ̄ as
/// `Q/(4π² h²)` was 1.6 there, the difference of two quadratures of Ā over h². The multiple part
/// was then 70× the path tracer's at 80° → 80°, 150° (+4.2e-3 of the BRDF, default model and
/// fits' model alike; now +2.7e-5 and +5.2e-5). Against the tracer at 10⁶ paths, in units of the
/// BRDF; the landing fraction and τ̄ vanish with the depth.
#[test]
fn regression_shallow_pits_land_almost_nothing() {
    use pitted::brdf::glossy::{Glossy, GlossyPathTrace, GlossySurface};
    use pitted::{ApertureDistribution, Brdf, Direction, Surface};
    let (psi, alpha, ior) = (0.01, 0.05, 3.0);
    let lobe = LobeAlbedo::new(alpha, ior);
    for flatter in [psi, 1e-6] {
        let table = LandingTable::new(flatter, alpha, ior, &lobe);
        let (t, tau) = (table.landing(80f64.to_radians()), table.intermediate());
        let bound = if flatter == psi { 2e-4 } else { 1e-12 };
        assert!(
            t < bound && tau < bound,
            "Ψ {flatter}: T(80°) {t:e}, τ̄ {tau:e}"
        );
    }
    let surface = Surface::new(1.0, 1.0, ApertureDistribution::Single(psi)).unwrap();
    let g = GlossySurface::new(surface, 0.5, alpha, ior).unwrap();
    let (i, e) = (
        Direction::from_degrees(80.0, 0.0).unwrap(),
        Direction::from_degrees(80.0, 150.0).unwrap(),
    );
    let words = GlossyPathTrace::new(g.clone(), 1_000_000, 31)
        .unwrap()
        .estimate_by_word(&i, &e);
    for model in [Glossy::new(g.clone()), Glossy::new(g).with_fixed_rule()] {
        let value = model.eval(&i, &e);
        assert!(
            (value.multiple - words.multiple).abs()
                < 1e-4 * value.total + 4.0 * words.multiple_stderr,
            "{:e} against path tracing {:e} ± {:e} (total {:e})",
            value.multiple,
            words.multiple,
            words.multiple_stderr,
            value.total
        );
    }
}

#[test]
fn full_model_at_zero_specular_is_exact_and_the_closure_is_reciprocal() {
    use pitted::brdf::glossy::{Closure, Glossy, GlossySurface};
    use pitted::{ApertureDistribution, Brdf, Direction, Exact, Surface};
    let dir = |t: f64, p: f64| Direction::new(t.to_radians(), p.to_radians()).unwrap();
    let pairs = [
        (dir(0.0, 0.0), dir(0.0, 0.0)),
        (dir(30.0, 0.0), dir(25.0, 180.0)),
        (dir(60.0, 10.0), dir(58.0, 185.0)),
        (dir(80.0, 0.0), dir(40.0, 120.0)),
    ];
    for psi in [20f64, 60.0, 90.0] {
        let surface =
            Surface::new(0.7, 0.6, ApertureDistribution::Single(psi.to_radians())).unwrap();
        let matte = Exact::new(surface.clone());
        // every closure: the default patterned one, the hybrid, the pure landing one, the
        // effective-albedo one
        for closure in [
            Closure::Patterned,
            Closure::Hybrid,
            Closure::Landing,
            Closure::EffectiveAlbedo,
        ] {
            let zero = Glossy::new(GlossySurface::new(surface.clone(), 0.0, 0.3, 1.5).unwrap())
                .with_closure(closure);
            let glossy = Glossy::new(GlossySurface::new(surface.clone(), 0.6, 0.2, 1.5).unwrap())
                .with_closure(closure);
            for (i, e) in &pairs {
                let (a, b) = (zero.eval(i, e), matte.eval(i, e));
                assert!(
                    (a.total - b.total).abs() <= 1e-12 * b.total,
                    "{psi} {closure:?}: {a:?} {b:?}"
                );
                assert!((a.multiple - b.multiple).abs() <= 1e-12 * b.multiple);
                // each closure is symmetric in θi and θo: reciprocal to rounding
                let (f, g) = (glossy.eval(i, e).multiple, glossy.eval(e, i).multiple);
                assert!((f - g).abs() <= 1e-14 * f, "{psi} {closure:?}: {f} vs {g}");
            }
        }
    }
}

/// The public per-unit correction is what separates the patterned closure from the hybrid one:
/// `Patterned − Hybrid = coverage · (1 − s)ρ · s · correction` for a single aperture, at several
/// walls and geometries (off the plane of incidence and at grazing too), and it is symmetric in
/// the two directions (the one-body-bounce words are each other's reciprocal).
#[test]
fn one_body_bounce_correction_separates_the_closures() {
    use pitted::brdf::glossy::{Closure, Glossy, GlossySurface};
    use pitted::{ApertureDistribution, Brdf, Direction, Surface};
    let mut largest: f64 = 0.0;
    for &(psi, rho, cov, s, alpha) in &[
        (70f64, 0.8, 0.6, 0.4, 0.15),
        (30.0, 0.5, 1.0, 0.8, 0.05),
        (90.0, 0.9, 0.3, 0.2, 0.5),
    ] {
        let psi = psi.to_radians();
        let surface = Surface::new(rho, cov, ApertureDistribution::Single(psi)).unwrap();
        let glossy = GlossySurface::new(surface, s, alpha, 1.5).unwrap();
        let patterned = Glossy::new(glossy.clone()).with_fixed_rule();
        let hybrid = Glossy::new(glossy)
            .with_fixed_rule()
            .with_closure(Closure::Hybrid);
        let lobe = LobeAlbedo::new(alpha, 1.5);
        let table = LandingTable::new(psi, alpha, 1.5, &lobe);
        for &(ti, to, dphi) in &[
            (0f64, 30f64, 0f64),
            (40.0, 60.0, 90.0),
            (75.0, 70.0, 180.0),
            (85.0, 10.0, 30.0),
        ] {
            let i = Direction::from_degrees(ti, 0.0).unwrap();
            let e = Direction::from_degrees(to, dphi).unwrap();
            let c = table.one_body_bounce_correction(&i, &e);
            let swapped = table.one_body_bounce_correction(&e, &i);
            largest = largest.max(c.abs());
            assert!(
                (c - swapped).abs() <= 1e-12 * c.abs().max(1e-3),
                "correction not symmetric: {c} vs {swapped}"
            );
            let total = patterned.eval(&i, &e).total;
            let diff = total - hybrid.eval(&i, &e).total;
            let expected = cov * (1.0 - s) * rho * s * c;
            // the difference of two totals: rounding of the totals, not of the difference
            assert!(
                (diff - expected).abs() <= 1e-12 * total,
                "Ψ {psi} s {s} α {alpha} ({ti}, {to}, {dphi}): {diff} vs {expected}"
            );
        }
    }
    // the words matter: the closures differ (else the identity above says nothing)
    assert!(largest > 1e-3, "largest correction {largest}");
}

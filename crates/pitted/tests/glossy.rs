//! Glossy pits (MATH.md §8) against references that share none of the code under test: the matte
//! closed form (s = 0), brute-force path tracing in units of its standard error (fixed seeds),
//! identities (reciprocity, energy, the mirror limit), and a midpoint-rule quadrature written here.

#[path = "common/geometries.rs"]
mod geometries;
#[path = "common/midpoint.rs"]
mod midpoint;

use geometries::GEOMETRIES;
use midpoint::polar_midpoint;
use pitted::brdf::glossy::{fresnel_dielectric, Glossy, GlossyPathTrace, GlossySurface, Wall};
use pitted::{Brdf, Direction, Exact, Surface};
use std::f64::consts::PI;

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::new(theta_deg.to_radians(), phi_deg.to_radians()).unwrap()
}

fn glossy(rho: f64, psi_deg: f64, cov: f64, s: f64, alpha: f64) -> GlossySurface {
    let surface = Surface::single(rho, psi_deg.to_radians())
        .unwrap()
        .with_coverage(cov)
        .unwrap();
    GlossySurface::new(surface, s, alpha, 1.5).unwrap()
}

#[test]
fn matte_wall_reproduces_exact_to_1e12() {
    for psi in [20.0, 60.0, 90.0] {
        let g = glossy(0.7, psi, 0.6, 0.0, 0.3);
        let exact = Exact::new(g.surface().clone());
        for &(ti, pi, to, po) in &GEOMETRIES {
            let (i, e) = (dir(ti, pi), dir(to, po));
            let single = g.single_scattering(&i, &e, 1e-10);
            let want = exact.eval(&i, &e).single;
            assert!(
                (single - want).abs() <= 1e-12 * want.abs(),
                "{psi} {ti} {to}: {single} vs {want}"
            );
        }
    }
}

#[test]
fn wall_parameters_are_validated() {
    assert!(Wall::new(0.5, 1.1, 0.2, 1.5).is_err());
    assert!(Wall::new(0.5, f64::NAN, 0.2, 1.5).is_err());
    assert!(Wall::new(0.5, 0.5, -0.1, 1.5).is_err());
    assert!(Wall::new(0.5, 0.5, 0.2, 1.0).is_err());
    assert!(Wall::new(0.5, 0.5, 0.2, 3.5).is_err());
    let msg = Wall::new(0.5, 0.5, 0.2, f64::INFINITY)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("ior"), "{msg}");
    // between the mirror and the sharpest lobe the cubatures resolve
    for alpha in [1e-300, 1e-12, 9.9e-11] {
        let msg = Wall::new(0.5, 0.5, alpha, 1.5).unwrap_err().to_string();
        assert!(msg.contains("roughness") && msg.contains("1e-10"), "{msg}");
    }
    assert!(Wall::new(0.5, 0.5, 0.0, 1.5).is_ok());
    assert!(Wall::new(0.5, 0.5, pitted::brdf::glossy::MIN_ROUGHNESS, 1.5).is_ok());
}

/// Issue 15, shallow glossy pits: the single scattering's caps were cosines, whose `1 − cos Ψ`
/// lost Ψ² to rounding (2e-8 off at Ψ = 1e-4 rad, 1e-4 at 1e-6, and below ~1e-8 rad the lobe was
/// gone: the body's 0.159 for the flat limit's 0.214); they were refused below 1e-4 rad, then the
/// caps went to versines. Against the flat wall's expansion `f_flat (1 + C Ψ² + D Ψ⁴)`, C and D
/// from Ψ = 1e-3 and 3e-3 rad and the flat wall by its own formula, the lobe's single scattering
/// holds 1e-10 down to the flattest accepted pit, 1e-5 rad (the cosines: 5e-9 at 1e-4 rad).
#[test]
fn regression_shallow_glossy_pits_keep_their_lobe_to_1e10() {
    use pitted::brdf::glossy::{flat_wall, glossy_pit_single, MIN_GLOSSY_APERTURE};
    for psi in [3e-6, 1e-9] {
        let surface = Surface::single(0.8, psi).unwrap();
        let msg = GlossySurface::new(surface.clone(), 0.5, 0.2, 1.5)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("aperture") && msg.contains("[0.00057296°, 90°]"),
            "{msg}"
        );
        assert!(GlossySurface::new(surface, 0.0, 0.2, 1.5).is_ok());
    }
    let shallow = Surface::single(0.8, MIN_GLOSSY_APERTURE).unwrap();
    assert!(GlossySurface::new(shallow, 0.5, 0.2, 1.5).is_ok());
    for (ti, to, po, alpha) in [
        (30.0, 30.0, 180.0, 0.2),
        (30.0, 40.0, 150.0, 0.2),
        (60.0, 20.0, 90.0, 0.5),
        (0.0, 0.0, 0.0, 0.05),
        (70.0, 70.0, 180.0, 0.05),
        (20.0, 60.0, 180.0, 0.01),
    ] {
        let (i, e) = (dir(ti, 0.0), dir(to, po));
        let wall = Wall::new(0.0, 1.0, alpha, 1.5).unwrap();
        let flat = flat_wall(&wall, &i, &e);
        let g =
            |psi: f64| (glossy_pit_single(psi, &wall, &i, &e, 1e-13) - flat) / (flat * psi * psi);
        let (a, b) = (1e-3, 3e-3);
        let (ga, gb) = (g(a), g(b));
        let d = (gb - ga) / (b * b - a * a);
        let c = ga - d * a * a;
        for psi in [1e-4, 3e-5, MIN_GLOSSY_APERTURE] {
            let expected = flat * (1.0 + (c + d * psi * psi) * psi * psi);
            let v = glossy_pit_single(psi, &wall, &i, &e, 1e-13);
            assert!(
                ((v - expected) / expected).abs() < 1e-10,
                "Ψ {psi}, {ti} → {to}, {po}: {v:e} against {expected:e}"
            );
        }
    }
}

/// Issue 15, sharp lobes: GGX's `(m·h)² (α² − 1) + 1` rounds to 0 at its peak once α² is below the
/// machine epsilon, so D was ∞ there and the flat plane's share `(1 − coverage) · ∞` NaN even at
/// coverage 1: `pitted brdf --roughness 1e-10` printed NaN at normal incidence and in the mirror
/// direction. The peak is `1/(π α²)` exactly (D's closed form at θ_h = 0).
#[test]
fn regression_the_sharpest_lobe_has_a_finite_peak() {
    use pitted::brdf::glossy::{ggx_distribution, MIN_ROUGHNESS};
    for alpha in [1e-4, 1e-8, MIN_ROUGHNESS] {
        let peak = ggx_distribution(1.0, alpha);
        assert!(
            ((peak * PI * alpha * alpha) - 1.0).abs() < 1e-12,
            "α {alpha:e}: {peak:e}"
        );
        for (ti, to, po) in [(0.0, 0.0, 0.0), (30.0, 30.0, 180.0)] {
            for cov in [1.0, 0.5] {
                let g = glossy(0.8, 70.0, cov, 0.5, alpha);
                let v = Glossy::new(g.clone())
                    .checked_eval(&dir(ti, 0.0), &dir(to, po))
                    .unwrap();
                assert!(v.total.is_finite(), "α {alpha:e}, coverage {cov}: {v:?}");
                // the pits' part equals the mirror's (the sharp lobe's single scattering differs
                // from the mirror's by O(α²) there; the flat plane's peak is a point)
                if cov == 1.0 && alpha <= 1e-8 {
                    let m = Glossy::new(glossy(0.8, 70.0, 1.0, 0.5, 0.0))
                        .checked_eval(&dir(ti, 0.0), &dir(to, po))
                        .map(|m| m.single);
                    if let Ok(m) = m {
                        assert!(((v.single - m) / m).abs() < 1e-9, "{} vs {m}", v.single);
                    }
                }
            }
        }
    }
}

#[test]
fn regression_path_tracing_refuses_a_lobe_too_sharp_for_its_paths() {
    // with fewer than ~1/α² paths the tracer missed most of the lobe's peak while its standard
    // error stayed small: α = 1e-6, 10⁵ paths gave 0.0928 ± 0.0003 for the exact 0.0978
    let (i, e) = (dir(30.0, 0.0), dir(30.0, 180.0));
    let refusal = |alpha: f64, samples: u64| {
        GlossyPathTrace::new(glossy(0.7, 90.0, 1.0, 0.5, alpha), samples, 1)
            .unwrap_err()
            .to_string()
    };
    let err = refusal(1e-3, 100_000);
    assert!(
        err.starts_with(
            "samples must be in [10000000, 1000000000] for path tracing at roughness 0.001 (10/α²"
        ),
        "{err}"
    );
    // below 1e-4 no admissible sample count suffices
    let err = refusal(1e-6, 1_000_000_000);
    assert!(
        err.starts_with("roughness must be in [0.0001, 1] for path tracing"),
        "{err}"
    );
    assert!(GlossyPathTrace::new(glossy(0.7, 90.0, 1.0, 0.5, 1e-4), 1_000_000_000, 1).is_ok());
    assert!(refusal(0.01, 1_000_000_001).starts_with("samples must be in [2, 1000000000]"));
    assert!(GlossyPathTrace::new(glossy(0.7, 90.0, 1.0, 0.5, 0.01), 99_999, 1).is_err());
    // a matte wall has no lobe and no such limit
    assert!(GlossyPathTrace::new(glossy(0.7, 90.0, 1.0, 0.0, 1e-6), 100, 1).is_ok());
    // at the fewest paths it takes (10/α²) the errors are a normal's: every seed within 4 s.e. of
    // the exact model (the single scattering exact, the rest within 1e-3 here)
    let g = glossy(0.7, 90.0, 1.0, 0.5, 0.01);
    let want = Glossy::new(g.clone()).eval(&i, &e).total;
    for seed in 1..=6 {
        let est = GlossyPathTrace::new(g.clone(), 100_000, seed)
            .unwrap()
            .estimate(&i, &e);
        let z = (est.single + est.multiple - want) / est.total_stderr;
        assert!(z.abs() < 4.0, "seed {seed}: {est:?} vs {want} (z {z:.1})");
    }
}

/// Issue 15, the horizon: with both directions at θ = 90° and Δφ < 180° the matte pit diverges
/// (MATH.md §9) and its models say so, but the glossy model, whose cubatures lift a direction to
/// cos θ = 1e-5, printed 2.2e15 sr⁻¹ (4.4e15 at s = 1e-12, where the matte model reports the
/// divergence). The path tracers gave 0 ± 0 with both directions at the horizon (the exact limit
/// is finite at Δφ = 180°) and the glossy one 0 ± 0 with the source alone there (820 sr⁻¹).
#[test]
fn regression_the_glossy_model_diverges_where_the_matte_one_does() {
    use pitted::Error;
    let horizon = |phi: f64| (dir(90.0, 0.0), dir(90.0, phi));
    for (s, alpha) in [(1e-12, 0.2), (0.5, 0.2), (1.0, 0.0), (0.5, 0.02)] {
        let model = Glossy::new(glossy(0.7, 60.0, 1.0, s, alpha));
        for phi in [0.0, 90.0, 179.9] {
            let (i, e) = horizon(phi);
            assert!(
                matches!(model.checked_eval(&i, &e), Err(Error::Diverges { .. })),
                "s {s} α {alpha} Δφ {phi}"
            );
        }
        // forward along the horizon the value is finite, and near it it follows the matte one
        let (i, e) = horizon(180.0);
        assert!(model.checked_eval(&i, &e).unwrap().total.is_finite());
    }
    let (i, e) = (dir(90.0, 0.0), dir(89.99, 0.0));
    let matte = Exact::new(glossy(0.7, 60.0, 1.0, 0.0, 0.2).surface().clone()).eval(&i, &e);
    let nearly = Glossy::new(glossy(0.7, 60.0, 1.0, 1e-12, 0.2)).eval(&i, &e);
    assert!((nearly.total - matte.total).abs() <= 1e-9 * matte.total);
    // the tracers: the source alone at the horizon traced from the view by reciprocity; both
    // there refused
    let g = glossy(0.7, 90.0, 1.0, 0.5, 0.2);
    let want = Glossy::new(g.clone()).eval(&i, &e).total;
    let pt = GlossyPathTrace::new(g.clone(), 100_000, 3).unwrap();
    let est = pt.estimate(&i, &e);
    let z = (est.single + est.multiple - want) / est.total_stderr;
    assert!(z.abs() < 4.0, "{est:?} vs {want} (z {z:.1})");
    let (i, e) = horizon(180.0);
    for tracer in [
        Box::new(pt) as Box<dyn Brdf>,
        Box::new(pitted::PathTrace::new(g.surface().clone(), 1000, 1).unwrap()),
    ] {
        let err = tracer.checked_eval(&i, &e).unwrap_err().to_string();
        assert!(
            err.contains("directions must have one above the horizon"),
            "{err}"
        );
    }
}

#[test]
fn single_scattering_is_reciprocal() {
    let g = glossy(0.6, 70.0, 1.0, 0.7, 0.25);
    for &(ti, pi, to, po) in &GEOMETRIES {
        let a = g.single_scattering(&dir(ti, pi), &dir(to, po), 1e-11);
        let b = g.single_scattering(&dir(to, po), &dir(ti, pi), 1e-11);
        assert!((a - b).abs() <= 1e-9 * a, "{ti} {to}: {a} vs {b}");
    }
}

#[test]
fn exact_single_scattering_matches_one_bounce_path_tracing() {
    // in units of the path tracer's standard error, fixed seed, several walls and apertures
    let cases = [
        (0.5, 90.0, 0.8, 0.3),
        (0.8, 50.0, 0.5, 0.1),
        (0.3, 75.0, 1.0, 0.6),
    ];
    for (k, &(rho, psi, s, alpha)) in cases.iter().enumerate() {
        let g = glossy(rho, psi, 1.0, s, alpha);
        let pt = GlossyPathTrace::new(g.clone(), 60_000, 17 + k as u64)
            .unwrap()
            .with_max_bounces(1);
        for &(ti, pi, to, po) in &GEOMETRIES {
            let (i, e) = (dir(ti, pi), dir(to, po));
            let exact = g.single_scattering(&i, &e, 1e-9);
            let est = pt.estimate(&i, &e);
            let z = (exact - est.single) / est.single_stderr.max(1e-300);
            assert!(
                z.abs() < 4.5,
                "ρ{rho} Ψ{psi} s{s} α{alpha} ({ti},{pi})→({to},{po}): exact {exact} pt {} ± {} (z {z})",
                est.single,
                est.single_stderr
            );
            assert_eq!(est.multiple, 0.0);
        }
    }
}

#[test]
fn path_tracer_with_matte_walls_matches_exact() {
    let g = glossy(0.8, 90.0, 1.0, 0.0, 0.5);
    let exact = Exact::new(g.surface().clone());
    let pt = GlossyPathTrace::new(g, 40_000, 5).unwrap();
    for &(ti, pi, to, po) in &GEOMETRIES {
        let (i, e) = (dir(ti, pi), dir(to, po));
        let want = exact.eval(&i, &e).total;
        let est = pt.estimate(&i, &e);
        let z = (est.single + est.multiple - want) / est.total_stderr;
        assert!(z.abs() < 4.5, "({ti},{to}): {want} vs {est:?}");
    }
}

#[test]
fn mirror_limit_is_continuous() {
    // α → 0: the lobe's single scattering tends to the closed-form mirror limit
    let mirror = glossy(0.5, 80.0, 1.0, 1.0, 0.0);
    let nearly = glossy(0.5, 80.0, 1.0, 1.0, 1e-4);
    for &(ti, pi, to, po) in &GEOMETRIES {
        let (i, e) = (dir(ti, pi), dir(to, po));
        let a = mirror.single_scattering(&i, &e, 1e-9);
        let b = nearly.single_scattering(&i, &e, 1e-9);
        assert!(
            (a - b).abs() <= 2e-3 * a.max(1e-3),
            "({ti},{to}): {a} vs {b}"
        );
    }
    // normal incidence and view on a hemisphere: h = n ∈ Ω, F = 0.04, mirror single = F/(4π)
    let h = glossy(0.5, 90.0, 1.0, 1.0, 0.0);
    let v = h.single_scattering(&dir(0.0, 0.0), &dir(0.0, 0.0), 1e-9);
    let want = fresnel_dielectric(1.0, 1.5) / (4.0 * PI);
    assert!((v - want).abs() < 1e-15, "{v} vs {want}");
}

#[test]
fn lobe_single_scattering_against_midpoint_quadrature() {
    // An independent quadrature of MATH.md §8's integral over the cap of normals in polar
    // coordinates about the mega-scale normal, with the GGX written in its tangent form and the
    // lit/visible tests done by ray–sphere intersection here; a coarse check (the indicator's edge
    // limits a midpoint rule to ~1e-3).
    let (rho, psi, s, alpha, eta) = (0.4, 70f64.to_radians(), 1.0, 0.4, 1.5);
    let g = glossy(rho, psi.to_degrees(), 1.0, s, alpha);
    let (i, e) = (dir(40.0, 0.0), dir(35.0, 150.0));
    let (iv, ev) = (i.vector(), e.with_phi(150f64.to_radians()).vector());
    let center = [0.0, 0.0, psi.cos()];
    let leaves_above = |p: [f64; 3], d: [f64; 3]| {
        let o = [p[0] - center[0], p[1] - center[1], p[2] - center[2]];
        let b = o[0] * d[0] + o[1] * d[1] + o[2] * d[2];
        let c = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - 1.0;
        let t = -b + (b * b - c).max(0.0).sqrt();
        p[2] + t * d[2] > 0.0
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (ia, ea) = ([iv.x, iv.y, iv.z], [ev.x, ev.y, ev.z]);
    let hn = {
        let h = [ia[0] + ea[0], ia[1] + ea[1], ia[2] + ea[2]];
        let n = dot(h, h).sqrt();
        [h[0] / n, h[1] / n, h[2] / n]
    };
    let g1 = |c: f64| 2.0 / (1.0 + (1.0 + alpha * alpha * (1.0 - c * c) / (c * c)).sqrt());
    let (area, nodes) = polar_midpoint(psi, 1200, 2400);
    let mut sum = 0.0;
    for (t, p) in nodes {
        let m = [t.sin() * p.cos(), t.sin() * p.sin(), t.cos()];
        let (mi, me) = (dot(m, ia), dot(m, ea));
        if mi <= 0.0 || me <= 0.0 {
            continue;
        }
        let x = [-m[0], -m[1], center[2] - m[2]]; // the cavity point of normal m
        if !leaves_above(x, ia) || !leaves_above(x, ea) {
            continue;
        }
        let ch = dot(m, hn);
        let tan2 = (1.0 - ch * ch) / (ch * ch);
        let d = alpha * alpha / (PI * ch.powi(4) * (alpha * alpha + tan2).powi(2));
        let f = fresnel_dielectric(dot(ia, hn), eta) * d * g1(mi) * g1(me) / (4.0 * mi * me);
        sum += f * mi * me * t.sin();
    }
    let want = sum * area / (PI * psi.sin().powi(2) * iv.z * ev.z);
    let got = g.single_scattering(&i, &e, 1e-10);
    assert!((got - want).abs() < 3e-3 * want, "{got} vs {want}");
}

#[test]
fn linear_combination_holds_for_single_scattering_only() {
    use pitted::brdf::glossy::linear_combination;
    let g = glossy(0.8, 90.0, 1.0, 0.5, 0.2);
    let lc = linear_combination(&g, &dir(30.0, 0.0), &dir(30.0, 180.0), 40_000, 3).unwrap();
    // single scattering is linear in the wall BRDF: equal within noise (the exact values agree)
    let exact = g.single_scattering(&dir(30.0, 0.0), &dir(30.0, 180.0), 1e-9);
    assert!((lc.single.1 - exact).abs() < 5e-3 * exact, "{lc:?} {exact}");
    assert!(lc.glossy > 0.0 && lc.combination > 0.0 && lc.stderr > 0.0);
}

#[test]
fn glossy_fit_recovers_synthetic_parameters() {
    use pitted::brdf::glossy::Glossy;
    use pitted::fitting::{fit, FitOptions, ModelKind};
    use pitted::measured::Measurement;
    let truth = Glossy::new(
        GlossySurface::new(
            Surface::single(0.7, 60f64.to_radians())
                .unwrap()
                .with_coverage(0.8)
                .unwrap(),
            0.4,
            0.15,
            1.5,
        )
        .unwrap(),
    );
    let mut data = Vec::new();
    for a in 0..5 {
        for b in 0..5 {
            let i = dir(10.0 + 12.0 * a as f64, 0.0);
            let e = dir(5.0 + 13.0 * b as f64, 30.0 * (a + b) as f64);
            let f = truth.eval(&i, &e).total;
            data.push(Measurement::new(i, e, f, 1.0).unwrap());
        }
    }
    let options = FitOptions {
        starts: 2,
        ..FitOptions::default()
    };
    let r = fit(&data, ModelKind::PittedGlossy, &options).unwrap();
    // the fit's fixed-rule cubature against the data's adaptive one: ~1e-4
    assert!(r.rel_rms < 2e-3, "{r:?}");
    let predicted = r.predict(&data).unwrap();
    for (j, m) in data.iter().enumerate() {
        assert!((predicted[j] - (m.brdf + r.residuals[j])).abs() < 1e-3 * m.brdf);
    }
    assert!((r.param("specular").unwrap() - 0.4).abs() < 0.05, "{r:?}");
}

#[test]
fn full_model_is_reciprocal_and_conserves_energy() {
    use pitted::brdf::directional_albedo_quadrature;
    use pitted::brdf::glossy::Glossy;
    // white body: s = 0 returns all light (MATH.md §4), a lobe loses some, never gains
    let white = |s: f64| Glossy::new(glossy(1.0, 70.0, 1.0, s, 0.3)).with_fixed_rule();
    let i = dir(35.0, 0.0);
    let a0 = directional_albedo_quadrature(&white(0.0), &i, 1e-6).unwrap();
    assert!((a0 - 1.0).abs() < 1e-5, "{a0}");
    let a1 = directional_albedo_quadrature(&white(0.5), &i, 1e-4).unwrap();
    assert!(a1 < 1.0 && a1 > 0.4, "{a1}");
    // reciprocal to the cubature's tolerance (the cubature runs about h = (i + e)/|i + e|)
    let m = Glossy::new(glossy(1.0, 70.0, 1.0, 0.7, 0.3)).with_tolerance(1e-11);
    for &(ti, pi, to, po) in &GEOMETRIES {
        let a = m.eval(&dir(ti, pi), &dir(to, po)).total;
        let b = m.eval(&dir(to, po), &dir(ti, pi)).total;
        assert!((a - b).abs() <= 1e-9 * a, "{ti} {to}: {a} vs {b}");
    }
}

#[test]
fn path_tracer_is_reciprocal_and_loses_energy() {
    let g = glossy(1.0, 80.0, 1.0, 0.6, 0.25);
    let pt = GlossyPathTrace::new(g, 30_000, 9).unwrap();
    let (i, e) = (dir(50.0, 0.0), dir(30.0, 140.0));
    let a = pt.estimate(&i, &e);
    let b = pt.estimate(&e, &i);
    let z = (a.single + a.multiple - b.single - b.multiple) / a.total_stderr.hypot(b.total_stderr);
    assert!(z.abs() < 4.5, "{a:?} {b:?}");
    // directional albedo ≤ 1: cosine-weighted exitant directions (π · mean f), white body
    let pt = GlossyPathTrace::new(glossy(1.0, 80.0, 1.0, 0.6, 0.25), 3_000, 11).unwrap();
    let mut sum = 0.0;
    let n = 100;
    for k in 0..n {
        let u = (k as f64 + 0.5) / n as f64;
        let theta = u.sqrt().asin();
        let phi = 2.0 * PI * ((k as f64 * 0.618_033_988_75) % 1.0);
        let v = pt.estimate(&i, &Direction::new(theta, phi).unwrap());
        sum += v.single + v.multiple;
    }
    let albedo = PI * sum / n as f64;
    assert!(albedo < 1.0 && albedo > 0.3, "{albedo}");
}

#[test]
fn multiple_scattering_closure_holds_its_stated_accuracy_where_the_body_dominates() {
    // The patterned closure (the default, α > 0) is not exact: against path tracing with 2·10⁶
    // paths it is within 0.29–0.67 % of the total for ρ = 0.8, Ψ = 60°, s = 0.5, α = 0.05 at these
    // geometries (the hybrid closure before it 0.27–0.99 %), where the effective-albedo closure is
    // 2.7–2.8 % low (README). Guard that level in units of the path tracer's standard error on top
    // of 1.2 %, and that the model is the closer one.
    use pitted::brdf::glossy::{Closure, Glossy};
    let g = glossy(0.8, 60.0, 1.0, 0.5, 0.05);
    let model = Glossy::new(g.clone()).with_fixed_rule();
    let old = model.clone().with_closure(Closure::EffectiveAlbedo);
    let pt = GlossyPathTrace::new(g, 150_000, 31).unwrap();
    let (mut d_new, mut d_old) = (0.0, 0.0);
    for &(ti, pi, to, po) in &[
        (0.0, 0.0, 0.0, 0.0),
        (30.0, 0.0, 30.0, 180.0),
        (45.0, 0.0, 30.0, 90.0),
    ] {
        let (i, e) = (dir(ti, pi), dir(to, po));
        let v = model.eval(&i, &e).total;
        let est = pt.estimate(&i, &e);
        let t = est.single + est.multiple;
        assert!(
            (v - t).abs() < 0.012 * t + 4.0 * est.total_stderr,
            "({ti},{pi})→({to},{po}): model {v} path tracing {t} ± {}",
            est.total_stderr
        );
        d_new += ((v - t) / t).powi(2);
        d_old += ((old.eval(&i, &e).total - t) / t).powi(2);
    }
    assert!(
        d_new < d_old,
        "hybrid {d_new:.2e} vs effective albedo {d_old:.2e}"
    );
}

#[test]
fn hybrid_closure_has_no_outlier_at_shallow_grazing_backscatter() {
    // s = 1, α = 0.05, Ψ = 30°, 60° → 60° backscatter: the path-traced total is ~1e-4 sr⁻¹, almost
    // all of it single scattering. The pure landing closure re-emits the lobe light that a shallow
    // pit's grazing lobe lands on the wall uniformly and gives 59× the total there; the hybrid
    // closure's pure-lobe term (the effective-albedo form) gives 2.8× (2·10⁶ paths, README). Guard
    // the hybrid within a factor 4 of path tracing (its measured 2.8× with a margin for the 200 000
    // paths' noise, ~9 % of the total) on top of 4 s.e., and that the landing closure fails the same
    // bound, so that the test tells the two apart.
    use pitted::brdf::glossy::{Closure, Glossy};
    use pitted::ApertureDistribution;
    let surface = Surface::new(0.8, 1.0, ApertureDistribution::Single(30f64.to_radians())).unwrap();
    let g = GlossySurface::new(surface, 1.0, 0.05, 1.5).unwrap();
    let hybrid = Glossy::new(g.clone()).with_fixed_rule();
    let landing = hybrid.clone().with_closure(Closure::Landing);
    let (i, e) = (dir(60.0, 0.0), dir(60.0, 0.0));
    let est = GlossyPathTrace::new(g, 200_000, 59)
        .unwrap()
        .estimate(&i, &e);
    let t = est.single + est.multiple;
    let bound = 4.0 * (t + 4.0 * est.total_stderr);
    let (h, l) = (hybrid.eval(&i, &e).total, landing.eval(&i, &e).total);
    assert!(
        h < bound && h > t / 4.0 - 4.0 * est.total_stderr,
        "hybrid {h} vs path tracing {t} ± {}",
        est.total_stderr
    );
    assert!(l > bound, "landing {l} vs bound {bound}");
}

#[test]
fn regression_adaptive_lobe_cubature_near_the_plane_of_incidence() {
    // CUReT sample 4's fitted wall at one of its 205 conditions (θi 78.75°, θo 11.25°, Δφ a hair
    // off 180°): a circle about h barely enters Ω (an arc of ~3e-10 rad whose ends the arccosine
    // knows only to rounding), and the adaptive rule used to bisect each such arc 2000 times at
    // every outer node (3 minutes at tolerance 1e-10; now ~1 ms). The value against a looser
    // tolerance and the fixed rule.
    let surface = Surface::single(0.7531382053407153, 22.390988583454018f64.to_radians())
        .unwrap()
        .with_coverage(0.9701025582617216)
        .unwrap();
    let g = GlossySurface::new(surface, 0.42492696014494735, 0.11296944932415265, 1.5).unwrap();
    let (i, e) = (dir(78.750012, 0.0), dir(11.249969, 180.00002));
    let tight = g.single_scattering(&i, &e, 1e-10);
    let loose = g.single_scattering(&i, &e, 1e-7);
    assert!((tight - loose).abs() < 1e-8 * tight, "{tight} vs {loose}");
    assert!((tight - 0.1302907518427379).abs() < 1e-12, "{tight}");
}

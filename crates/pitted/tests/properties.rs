//! Property tests of the exact BRDF over arbitrary inputs (proptest): reciprocity, positivity,
//! isotropy, mirror symmetry and the plane mixture, plus the validation of arbitrary bad inputs.

use pitted::brdf::pit_brdf;
use pitted::{ApertureDistribution, Brdf, Direction, Effects, Exact, Pit, Surface};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn dirs() -> impl Strategy<Value = (f64, f64, f64, f64)> {
    (0.0..1.55f64, -10.0..10.0f64, 0.0..1.55f64, -10.0..10.0f64)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn reciprocal_positive_isotropic(
        aperture in 0.01..FRAC_PI_2,
        albedo in 0.0..=1.0f64,
        (ti, pi, to, po) in dirs(),
        rotation in -7.0..7.0f64,
    ) {
        let pit = Pit::new(albedo, aperture).unwrap();
        let i = Direction::new(ti, pi).unwrap();
        let e = Direction::new(to, po).unwrap();
        let f = pit_brdf(&pit, &i, &e, Effects::default());
        prop_assert!(f.total.is_finite() && f.single >= -1e-12 && f.multiple >= 0.0);
        let g = pit_brdf(&pit, &e, &i, Effects::default());
        let tol = 1e-12 * f.total + 5e-16 * albedo / (aperture.sin().powi(2) * ti.cos() * to.cos());
        prop_assert!((f.total - g.total).abs() <= tol, "{} vs {}", f.total, g.total);
        // rotating both azimuths changes nothing; mirroring Δφ changes nothing
        let r = pit_brdf(&pit, &i.with_phi(pi + rotation), &e.with_phi(po + rotation), Effects::default());
        prop_assert!((r.total - f.total).abs() <= 1e-9 * f.total + tol);
        let m = pit_brdf(&pit, &i.with_phi(-pi), &e.with_phi(-po), Effects::default());
        prop_assert!((m.total - f.total).abs() <= 1e-9 * f.total + tol);
    }

    #[test]
    fn coverage_mixes_linearly(
        aperture in 0.05..FRAC_PI_2,
        albedo in 0.0..=1.0f64,
        coverage in 0.0..=1.0f64,
        (ti, pi, to, po) in dirs(),
    ) {
        let i = Direction::new(ti, pi).unwrap();
        let e = Direction::new(to, po).unwrap();
        let full = Exact::new(Surface::single(albedo, aperture).unwrap()).eval(&i, &e).total;
        let part = Exact::new(Surface::new(albedo, coverage, ApertureDistribution::Single(aperture)).unwrap())
            .eval(&i, &e)
            .total;
        let want = coverage * full + (1.0 - coverage) * albedo / PI;
        prop_assert!((part - want).abs() <= 1e-13 * want.max(1e-300) + 1e-16);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics(x in proptest::num::f64::ANY) {
        // angles may exceed 90° by rounding of a degree conversion (4 ulp), no more
        let top = FRAC_PI_2 * (1.0 + 4.0 * f64::EPSILON);
        let ok_aperture = x > 0.0 && x <= top;
        prop_assert_eq!(Pit::new(0.5, x).is_ok(), ok_aperture);
        prop_assert_eq!(Pit::new(x, 1.0).is_ok(), (0.0..=1.0).contains(&x));
        prop_assert_eq!(Direction::new(x, 0.0).is_ok(), (0.0..=top).contains(&x));
        prop_assert_eq!(Direction::new(0.5, x).is_ok(), x.is_finite());
        prop_assert_eq!(
            Surface::new(0.5, x, ApertureDistribution::Single(1.0)).is_ok(),
            (0.0..=1.0).contains(&x)
        );
    }
}

/// Edge classes of issue 10: tangency (θ = 90° − Ψ), the pole crossing (θ = 90° − Ψ/2), the
/// horizon (cos θ down to 1e-12 and θ = 90°), tiny apertures, i ≈ e.
fn edge_theta(aperture: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        (-1e-6..1e-6f64)
            .prop_map(move |d| (FRAC_PI_2 - aperture + d.to_radians()).clamp(0.0, FRAC_PI_2)),
        (-1e-6..1e-6f64)
            .prop_map(move |d| (FRAC_PI_2 - 0.5 * aperture + d.to_radians()).clamp(0.0, FRAC_PI_2)),
        (-12.0..-3.0f64).prop_map(|k| 10f64.powf(k).acos()),
        Just(FRAC_PI_2),
        0.0..FRAC_PI_2,
    ]
}

fn edge_case() -> impl Strategy<Value = (f64, f64, f64, f64, f64)> {
    prop_oneof![
        (-11.0..-1.0f64).prop_map(|k| 10f64.powf(k)),
        0.01..FRAC_PI_2,
        Just(FRAC_PI_2),
    ]
    .prop_flat_map(|a| {
        (
            Just(a),
            edge_theta(a),
            edge_theta(a),
            prop_oneof![Just(0.0), Just(PI), Just(1e-9f64.to_radians()), 0.0..PI],
            prop_oneof![Just(0.0), Just(1e-12), 0.0..1e-6f64],
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn edges_reciprocal_positive_continuous((aperture, ti, to, dphi, near) in edge_case(), albedo in 0.0..=1.0f64) {
        let to = if near > 0.0 { (ti + near).min(FRAC_PI_2) } else { to };
        prop_assume!(!(ti >= FRAC_PI_2 && to >= FRAC_PI_2 && dphi < PI));
        let pit = Pit::new(albedo, aperture).unwrap();
        let i = Direction::new(ti, 0.0).unwrap();
        let e = Direction::new(to, dphi).unwrap();
        let f = pit_brdf(&pit, &i, &e, Effects::default());
        prop_assert!(f.total.is_finite() && f.single >= 0.0 && f.multiple >= 0.0, "{f:?}");
        let g = pit_brdf(&pit, &e.with_phi(0.0), &i.with_phi(dphi), Effects::default());
        prop_assert!((f.total - g.total).abs() <= 1e-10 * f.total, "{} vs {}", f.total, g.total);
        // no jump: a step in θi small against every scale on which the BRDF varies smoothly:
        // cos θi and the tangency, and cos θo (regression: θi = 1.2e-8, cos θo = 1.1e-7, Ψ = 90°:
        // on the thin visible crescent m·i ~ sin θi, so the single part doubles over
        // θi ~ cos θo; a step of 1e-9 rad changed it by 0.8 %, as the independent quadrature of
        // tests/edges.rs confirms, which is a slope, not a jump)
        let t2 = (ti - 1e-9 * ti.cos().min(to.cos()).max(1e-16)).max(0.0);
        let h = pit_brdf(&pit, &Direction::new(t2, 0.0).unwrap(), &e, Effects::default());
        // A slope is allowed, a jump is not: f_single = ρ J/π² with |∂J/∂θi| of order
        // 1/(cos θi cos θo), which matters where the total is small (ρ → 0: at the kink where Ω
        // empties, e.g. Ψ = 90°, θi = θo = 45° forward, f_single grows linearly from 0, confirmed
        // by the independent quadrature of tests/edges.rs).
        let slope = 10.0 * albedo * (ti - t2) / (ti.cos() * to.cos()).max(1e-300);
        prop_assert!((h.total - f.total).abs() <= 1e-7 * f.total + slope, "{} vs {}", f.total, h.total);
    }
}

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
        let pit = Pit::new(aperture, albedo).unwrap();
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
        let full = Exact::new(Surface::single(albedo, aperture).unwrap()).eval(&i, &e).unwrap().total;
        let part = Exact::new(Surface::new(albedo, coverage, ApertureDistribution::Single(aperture)).unwrap())
            .eval(&i, &e)
            .unwrap()
            .total;
        let want = coverage * full + (1.0 - coverage) * albedo / PI;
        prop_assert!((part - want).abs() <= 1e-13 * want.max(1e-300) + 1e-16);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics(x in proptest::num::f64::ANY) {
        // angles may exceed 90° by rounding of a degree conversion (4 ulp), no more
        let top = FRAC_PI_2 * (1.0 + 4.0 * f64::EPSILON);
        let ok_aperture = x > 0.0 && x <= top;
        prop_assert_eq!(Pit::new(x, 0.5).is_ok(), ok_aperture);
        prop_assert_eq!(Pit::new(1.0, x).is_ok(), (0.0..=1.0).contains(&x));
        prop_assert_eq!(Direction::new(x, 0.0).is_ok(), (0.0..=top).contains(&x));
        prop_assert_eq!(Direction::new(0.5, x).is_ok(), x.is_finite());
        prop_assert_eq!(
            Surface::new(0.5, x, ApertureDistribution::Single(1.0)).is_ok(),
            (0.0..=1.0).contains(&x)
        );
    }
}

//! The glossy wall on the command line (issue 15): validation of --specular/--roughness/--ior, s = 0
//! reproducing the matte value, and the glossy models in `pitted fit`.

mod common;
use common::{check_errors, json, stdout, with, words};

/// The matte pit of MATH.md's table, to which the wall options are added.
const BASE: &str = "brdf --albedo 0.8 --aperture 90 --theta-i 30 --theta-o 20";

#[test]
fn wall_flags_are_validated_with_one_line_errors() {
    check_errors(
        &[],
        &[
            // (the table once passed `--specular 0.5 --specular 1.5`: clap's "cannot be used
            // multiple times", not the range check)
            (
                "brdf --specular 1.5 --theta-i 30 --theta-o 20",
                1,
                "--specular must be in [0, 1], got 1.5",
            ),
            (
                "brdf --specular nan --theta-i 30 --theta-o 20",
                1,
                "--specular must be in [0, 1], got NaN",
            ),
            (
                "brdf --specular 0.5 --roughness -0.1 --theta-i 30 --theta-o 20",
                1,
                "--roughness must be 0 (a mirror) or in [1e-10, 1]",
            ),
            (
                "brdf --specular 0.5 --ior 1 --theta-i 30 --theta-o 20",
                1,
                "--ior must be in (1, 3], got 1",
            ),
            (
                "brdf --specular 0.5 --ior inf --theta-i 30 --theta-o 20",
                1,
                "--ior must be in (1, 3], got inf",
            ),
            // between the mirror and the sharpest lobe the cubatures resolve
            (
                "brdf --specular 0.5 --roughness 1e-11 --theta-i 30 --theta-o 20",
                1,
                "--roughness must be 0 (a mirror) or in [1e-10, 1]",
            ),
            // a glossy pit shallower than its cubature resolves (its lobe was lost to rounding)
            (
                "brdf --specular 0.5 --aperture 0.0001 --theta-i 30 --theta-o 20",
                1,
                "aperture must be in [0.00057296°, 90°] with glossy walls",
            ),
            // a glossy albedo asks no more of the quadrature than its model's cubature holds
            (
                "albedo --specular 0.5 --tolerance 1e-9",
                1,
                "tolerance must be in [1e-8, 1) with glossy walls",
            ),
            // a method without glossy walls is refused
            (
                "brdf --specular 0.5 --method lambert --theta-i 30 --theta-o 20",
                1,
                "method must be exact or pathtrace for glossy walls (specular > 0), got lambert",
            ),
            // the glossy model names parse (the CUReT fits themselves are checked in the
            // library's tests and measured in release by the README's run)
            (
                "fit --data /nonexistent.csv --model pitted-glossy",
                1,
                "cannot be read",
            ),
            (
                "fit --data /nonexistent.csv --model glossy-nonsense",
                2,
                "invalid value 'glossy-nonsense'",
            ),
        ],
    );
}

#[test]
fn zero_specular_is_the_matte_value_and_glossy_differs() {
    let base = words(BASE);
    let matte = stdout(&base);
    assert_eq!(
        matte,
        stdout(&with(&base, &words("--specular 0 --roughness 0.3")))
    );
    let v = json(&with(&base, &words("--specular 0.5 --roughness 0.2")));
    assert_eq!(v["method"], "glossy");
    let total = common::num(&v, "brdf");
    // half the body's albedo goes to a lobe reflecting ~5 %: much darker than the matte pit
    let m: f64 = matte.trim().parse().unwrap();
    assert!(total > 0.05 && total < 0.2 && total < m, "{total}");
}

/// Issue 15, sharp lobes: `pitted brdf --roughness 1e-10` printed NaN (GGX's peak rounded to ∞,
/// times the flat plane's share 0) with exit status 0; it prints the mirror's pits' value now,
/// and a non-finite value would be an error rather than output.
#[test]
fn regression_the_sharpest_lobe_prints_a_finite_brdf() {
    for geometry in [
        "--theta-i 0 --theta-o 0",
        "--theta-i 30 --theta-o 30 --phi-o 180",
    ] {
        let line = format!("brdf --albedo 0.8 --aperture 70 --specular 0.5 {geometry}");
        let sharp = json(&with(&words(&line), &words("--roughness 1e-10")));
        let total = sharp["brdf"].as_f64().expect("a number, not null");
        assert!(total.is_finite() && total > 0.0, "{sharp}");
    }
}

/// Issue 15, path tracing sharp lobes: `brdf --method pathtrace --specular 0.5 --roughness 1e-6`
/// printed 0.0928 ± 0.0003 for the exact 0.0978 (17 standard errors: its 10⁵ paths missed the
/// lobe's peak and its standard error did not show it), α = 1e-10 printed 1.8e42 ± 1.8e42, and
/// with glossy walls `--samples` had no bound (10¹¹ ran for hours). Now the tracer takes a lobe
/// only with at least 10/α² paths, which 10⁹ allow down to α = 1e-4.
#[test]
fn regression_path_tracing_refuses_a_lobe_sharper_than_its_paths_resolve() {
    const TRACE: &str = "brdf --method pathtrace --specular 0.5 --theta-i 30 --theta-o 30";
    check_errors(
        &[],
        &[
            (
                &format!("{TRACE} --roughness 1e-6"),
                1,
                "roughness must be in [0.0001, 1] for path tracing",
            ),
            (
                &format!("{TRACE} --roughness 1e-10 --samples 1000000000"),
                1,
                "roughness must be in [0.0001, 1] for path tracing",
            ),
            (
                &format!("{TRACE} --roughness 0.001"),
                1,
                "samples must be in [10000000, 1000000000] for path tracing at roughness 0.001",
            ),
            (
                &format!("{TRACE} --samples 100000000000"),
                1,
                "--samples must be in [2, 1000000000]",
            ),
        ],
    );
    // at the fewest paths it takes, within 4 standard errors of the exact model
    let traced = json(&words(&format!(
        "{TRACE} --phi-o 180 --roughness 0.01 --samples 100000"
    )));
    let exact = json(&words(
        "brdf --specular 0.5 --theta-i 30 --theta-o 30 --phi-o 180 --roughness 0.01",
    ));
    let (t, se, x) = (
        traced["brdf"].as_f64().unwrap(),
        traced["stderr"].as_f64().unwrap(),
        exact["brdf"].as_f64().unwrap(),
    );
    assert!((t - x).abs() < 4.0 * se, "{traced} vs {exact}");
}

/// Issue 15, glossy albedo: the default command ran for minutes (tolerance 1e-9 of a model
/// evaluated in ~0.3 ms), a mirror wall's plane reflection was missing (a Dirac no BRDF value
/// carries) and α = 1e-12 never returned. The default tolerance with glossy walls is 1e-5, the
/// plane's lobe is integrated over its half vectors: with coverage 0 the plane alone,
/// `(1 − s)ρ + s F(θi)` for a mirror (the Fresnel closed form written here).
#[test]
fn regression_the_glossy_albedo_finishes_and_keeps_the_planes_reflection() {
    let v = json(&words("albedo --specular 0.5 --theta-i 30"));
    let a = v["integrated"].as_f64().unwrap();
    assert!(a > 0.3 && a < 0.5, "{v}");
    let fresnel = |c: f64, eta: f64| {
        let g = (eta * eta - 1.0 + c * c).sqrt();
        let (x, y) = ((g - c) / (g + c), (c * (g + c) - 1.0) / (c * (g - c) + 1.0));
        0.5 * x * x * (1.0 + y * y)
    };
    for roughness in ["0", "1e-10"] {
        let v = json(&words(&format!(
            "albedo --specular 0.5 --albedo 0.6 --coverage 0 --theta-i 45 --roughness {roughness}"
        )));
        let expected = 0.5 * 0.6 + 0.5 * fresnel(45f64.to_radians().cos(), 1.5);
        let a = v["integrated"].as_f64().unwrap();
        assert!(
            ((a - expected) / expected).abs() < 1e-9,
            "α {roughness}: {a} against {expected}"
        );
    }
}

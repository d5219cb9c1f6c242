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
                "--roughness must be in [0, 1]",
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

//! The glossy wall on the command line (issue 15): validation of --specular/--roughness/--ior, s = 0
//! reproducing the matte value, and the glossy models in `pitted fit`.

mod common;
use common::pitted;

fn brdf(extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "brdf",
        "--albedo",
        "0.8",
        "--aperture",
        "90",
        "--theta-i",
        "30",
        "--theta-o",
        "20",
    ];
    args.extend_from_slice(extra);
    pitted().args(&args).output().unwrap()
}

#[test]
fn wall_flags_are_validated_with_one_line_errors() {
    for (flag, value) in [
        ("--specular", "1.5"),
        ("--specular", "nan"),
        ("--roughness", "-0.1"),
        ("--ior", "1"),
        ("--ior", "inf"),
    ] {
        let out = brdf(&["--specular", "0.5", flag, value]);
        assert!(!out.status.success(), "{flag} {value}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(flag), "{err}");
    }
}

#[test]
fn zero_specular_is_the_matte_value_and_glossy_differs() {
    let matte = String::from_utf8(brdf(&[]).stdout).unwrap();
    let zero = String::from_utf8(brdf(&["--specular", "0", "--roughness", "0.3"]).stdout).unwrap();
    assert_eq!(matte, zero);
    let m: f64 = matte.trim().parse().unwrap();
    assert!((m - 0.27847463).abs() < 1e-8, "{m}");
    let g = brdf(&["--specular", "0.5", "--roughness", "0.2", "--json"]);
    assert!(g.status.success());
    let v: serde_json::Value = serde_json::from_slice(&g.stdout).unwrap();
    assert_eq!(v["method"], "glossy");
    let total = v["brdf"].as_f64().unwrap();
    // half the body's albedo goes to a lobe reflecting ~5 %: much darker than the matte pit
    assert!(total > 0.05 && total < 0.2, "{total}");
    // a method without glossy walls is refused
    let out = brdf(&["--specular", "0.5", "--method", "lambert"]);
    assert!(!out.status.success());
}

#[test]
fn glossy_models_are_known_to_fit() {
    // the model names parse (the CUReT fits themselves are checked in the library's tests and
    // measured in release by the README's run)
    let out = pitted()
        .args([
            "fit",
            "--data",
            "/nonexistent.csv",
            "--model",
            "pitted-glossy",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!out.status.success());
    assert!(!err.contains("invalid value"), "{err}");
    let out = pitted()
        .args([
            "fit",
            "--data",
            "/nonexistent.csv",
            "--model",
            "glossy-nonsense",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

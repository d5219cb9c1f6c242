//! The CLI at the edges of the domain (issue 10): tiny apertures in every front end give the flat
//! limit, the divergence at the horizon is one error (exit 1, one line), and a batch row there
//! gets `inf` in its value columns.

mod common;
use common::{check_errors, json, output_of, pitted, words};
use std::f64::consts::PI;

#[test]
fn tiny_apertures_give_the_flat_limit() {
    let flat = 0.6 / PI;
    for extra in [
        vec!["--aperture", "1e-170"],
        vec!["--aperture", "1e-160"],
        vec!["--apertures", "1e-300:1"],
        vec!["--aperture-range", "1e-300:1e-200"],
    ] {
        let mut args = vec![
            "brdf",
            "--albedo",
            "0.6",
            "--theta-i",
            "30",
            "--theta-o",
            "50",
        ];
        args.extend(extra.iter().copied());
        let v = json(&args);
        let f = v["brdf"].as_f64().unwrap_or(f64::NAN);
        assert!((f - flat).abs() <= 1e-12 * flat, "{extra:?}: {v}");
    }
}

#[test]
fn divergence_is_an_error_and_a_batch_row_of_inf() {
    check_errors(
        &[],
        &[
            (
                "brdf --aperture 40 --theta-i 90 --theta-o 90",
                1,
                "the BRDF diverges",
            ),
            (
                "brdf --theta-i 90 --theta-o 90 --method closed",
                1,
                "diverges",
            ),
            (
                "brdf --theta-i 90 --theta-o 90 --method montecarlo",
                1,
                "diverges",
            ),
            (
                "brdf --theta-i 90 --theta-o 90 --method pathtrace",
                1,
                "diverges",
            ),
            // issue 15: the glossy model printed 2.2e15 there (its cubatures lift the directions)
            (
                "brdf --theta-i 90 --theta-o 90 --specular 0.5",
                1,
                "the BRDF diverges",
            ),
            (
                "brdf --theta-i 90 --theta-o 90 --phi-o 179 --specular 1e-12",
                1,
                "the BRDF diverges",
            ),
            // forward along the horizon the tracers reached no wall point: 0 ± 0
            (
                "brdf --theta-i 90 --theta-o 90 --phi-o 180 --method pathtrace",
                1,
                "directions must have one above the horizon (θ < 90°) for path tracing",
            ),
            (
                "brdf --theta-i 90 --theta-o 90 --phi-o 180 --method pathtrace --specular 0.5",
                1,
                "directions must have one above the horizon (θ < 90°) for path tracing",
            ),
        ],
    );
    let dir = std::env::temp_dir().join(format!("pitted-edges-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("rows.csv");
    std::fs::write(
        &input,
        "theta_i,phi_i,theta_o,phi_o,aperture\n90,0,90,0,40\n90,0,60,0,1e-170\n",
    )
    .unwrap();
    let text = output_of(pitted().args(["brdf", "--input", input.to_str().unwrap()]));
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows[1].ends_with(",inf,inf,inf"), "{text}");
    let last: f64 = rows[2].split(',').nth(5).unwrap().parse().unwrap();
    assert!((last - 1.0 / PI).abs() <= 1e-12, "{text}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Regression: `texton --stats` with Ψ = 1e-170 rad reported the coverage as NaN (the orifice's
/// area r² and the image's w·h underflowed to 0/0); the image mean must be the flat plane's
/// ρ cos θi / π, the flat limit, computed here.
#[test]
fn tiny_aperture_textons_and_textures_have_the_flat_mean() {
    let dir = tempfile::tempdir().unwrap();
    let flat = 0.8 * 30f64.to_radians().cos() / PI;
    for (command, extra) in [
        ("texton", vec!["--size", "64"]),
        (
            "texture",
            vec!["--size", "96", "--diameter", "16", "--coverage", "0.4"],
        ),
    ] {
        for aperture in ["1e-170", "1e-20"] {
            let out = dir.path().join(format!("{command}-{aperture}.png"));
            let stdout = pitted()
                .args([command, "--aperture", aperture, "--albedo", "0.8"])
                .args(words("--theta-i 30 --theta-o 20 --stats -o"))
                .arg(&out)
                .args(&extra)
                .assert()
                .success()
                .get_output()
                .stdout
                .clone();
            let v: serde_json::Value = serde_json::from_slice(&stdout).unwrap();
            let coverage = v["coverage"].as_f64().unwrap();
            assert!(
                coverage.is_finite() && coverage > 0.0,
                "{command} {aperture}: {v}"
            );
            let mean = v["mean_radiance"].as_f64().unwrap();
            assert!(
                (mean - flat).abs() < 1e-9 * flat,
                "{command} {aperture}: mean {mean} against {flat}"
            );
        }
    }
}

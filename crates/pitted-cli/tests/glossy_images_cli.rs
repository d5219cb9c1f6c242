//! Glossy walls in the imaging commands and the batch (issue 15): texton statistics against
//! `pitted brdf` (exact single scattering, path-traced interreflection in units of the s.e.),
//! s = 0 images byte-identical to the matte ones, the texture mean against the model, per-row
//! wall columns in `brdf --input`, and one-line errors.

mod common;
use common::{check_errors, fails_with, pitted};
use serde_json::Value;

fn run_json(args: &[&str]) -> Value {
    let out = pitted().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

const GEOMETRY: [&str; 8] = [
    "--theta-i",
    "35",
    "--theta-o",
    "25",
    "--phi-o",
    "180",
    "--albedo",
    "0.8",
];
const WALL: [&str; 6] = ["--specular", "0.6", "--roughness", "0.25", "--ior", "1.6"];

#[test]
fn glossy_texton_statistics_match_the_brdf_command() {
    let mut args = vec!["texton", "--aperture", "80", "--size", "96", "--stats"];
    args.extend(GEOMETRY);
    args.extend(WALL);
    args.extend(["--sampling", "jittered", "--glossy-paths", "2"]);
    let t = run_json(&args);
    let ci = 35f64.to_radians().cos();
    let single = t["orifice_single_radiance"].as_f64().unwrap();
    let exact_single = t["pit_single_model_radiance"].as_f64().unwrap();
    assert!(
        (single - exact_single).abs() < 1e-3 * exact_single,
        "{single} vs {exact_single}"
    );
    // the interreflection against the BRDF's own path tracer
    let mut b = vec![
        "brdf",
        "--aperture",
        "80",
        "--json",
        "--method",
        "pathtrace",
    ];
    b.extend(GEOMETRY);
    b.extend(WALL);
    b.extend(["--samples", "200000", "--seed", "3"]);
    let pt = run_json(&b);
    let pt_multiple = pt["multiple"].as_f64().unwrap() * ci;
    let se = t["orifice_multiple_stderr"]
        .as_f64()
        .unwrap()
        .hypot(pt["stderr"].as_f64().unwrap() * ci);
    let multiple = t["orifice_multiple_radiance"].as_f64().unwrap();
    assert!(
        (multiple - pt_multiple).abs() < 4.0 * se,
        "{multiple} vs {pt_multiple} ± {se}"
    );
    // and the plane between the pits is the same glossy wall: f_wall(n) cos θi
    let mut flat = vec!["brdf", "--coverage", "0", "--json"];
    flat.extend(GEOMETRY);
    flat.extend(WALL);
    let f = run_json(&flat)["brdf"].as_f64().unwrap() * ci;
    let plane = t["plane_radiance"].as_f64().unwrap();
    assert!((plane - f).abs() < 1e-12 * f, "{plane} vs {f}");
}

#[test]
fn zero_specular_images_are_the_matte_images() {
    let dir = tempfile::tempdir().unwrap();
    for (cmd, ext) in [("texton", "exr"), ("texture", "png")] {
        let a = dir.path().join(format!("a.{ext}"));
        let b = dir.path().join(format!("b.{ext}"));
        for (path, extra) in [
            (&a, vec![]),
            (&b, vec!["--specular", "0", "--roughness", "0.4"]),
        ] {
            let mut args = vec![cmd, "--size", "48"];
            args.extend(GEOMETRY);
            args.extend(extra);
            args.extend(["-o", path.to_str().unwrap()]);
            pitted().args(&args).assert().success();
        }
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(&b).unwrap(),
            "{cmd}"
        );
    }
}

#[test]
fn glossy_texture_mean_is_near_the_model_and_reports_its_noise() {
    let mut args = vec![
        "texture",
        "--size",
        "128",
        "--coverage",
        "0.5",
        "--aperture",
        "70",
        "--stats",
    ];
    args.extend(GEOMETRY);
    args.extend(WALL);
    let t = run_json(&args);
    let rel = t["relative_difference"].as_f64().unwrap();
    let se = t["interreflection_stderr"].as_f64().unwrap();
    assert!(se > 0.0, "{t}");
    // the model's interreflection is the core's closure (a few % of the interreflection)
    assert!(rel.abs() < 0.03, "{t}");
    // matte texture: nothing is traced
    let mut args = vec!["texture", "--size", "64", "--stats"];
    args.extend(GEOMETRY);
    assert_eq!(
        run_json(&args)["interreflection_stderr"].as_f64(),
        Some(0.0)
    );
}

/// Issue 15, images of sharp lobes: `texton --roughness 1e-4 --stats` reported the
/// interreflection 49 of its standard errors below the model (its 6·10⁴ traced paths missed the
/// lobe's peak, its spread stayed small). Below 10/α² traced paths the standard error is `null`.
#[test]
fn regression_image_statistics_withhold_a_standard_error_their_paths_cannot_give() {
    for (command, key) in [
        ("texton", "orifice_multiple_stderr"),
        ("texture", "interreflection_stderr"),
    ] {
        let mut args = vec![command, "--size", "64", "--aperture", "70", "--stats"];
        args.extend(GEOMETRY);
        args.extend(["--specular", "0.5", "--roughness", "1e-4"]);
        let t = run_json(&args);
        assert!(t[key].is_null(), "{command}: {t}");
        assert!(t["mean_radiance"].as_f64().unwrap() > 0.0, "{t}");
    }
}

#[test]
fn histogram_and_texton_grid_take_the_wall_options() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["histogram", "--size", "48", "--bins", "16"];
    args.extend(GEOMETRY);
    let matte = pitted().args(&args).output().unwrap();
    args.extend(WALL);
    let glossy = pitted().args(&args).output().unwrap();
    assert!(matte.status.success() && glossy.status.success());
    assert_ne!(matte.stdout, glossy.stdout);
    let out = dir.path().join("grid.png");
    let mut grid = vec!["texton-grid", "--size", "24", "--spp", "1"];
    grid.extend(WALL);
    grid.extend(["-o", out.to_str().unwrap()]);
    pitted().args(&grid).assert().success();
    assert!(std::fs::metadata(&out).unwrap().len() > 1000);
}

#[test]
fn batch_takes_the_wall_options_and_per_row_columns() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("rows.csv");
    std::fs::write(
        &input,
        "theta_i,phi_i,theta_o,phi_o,specular,roughness,ior\n\
         35,0,25,180,0.6,0.25,1.6\n\
         35,0,25,180,0,0.25,1.6\n\
         50,0,45,180,1,0.1,2.5\n",
    )
    .unwrap();
    let out = pitted()
        .args([
            "brdf",
            "--albedo",
            "0.8",
            "--input",
            input.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    for row in &rows {
        let one = pitted()
            .args([
                "brdf",
                "--albedo",
                "0.8",
                "--theta-i",
                &row[0],
                "--phi-i",
                &row[1],
                "--theta-o",
                &row[2],
                "--phi-o",
                &row[3],
                "--specular",
                &row[4],
                "--roughness",
                &row[5],
                "--ior",
                &row[6],
            ])
            .output()
            .unwrap();
        let v: f64 = String::from_utf8(one.stdout)
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        let b: f64 = row[7].parse().unwrap();
        assert!((v - b).abs() <= 1e-15 * v, "{row:?}: {v}");
    }
    // the options apply to every row of a batch without wall columns
    let plain = dir.path().join("plain.csv");
    std::fs::write(&plain, "theta_i,phi_i,theta_o,phi_o\n35,0,25,180\n").unwrap();
    let mut args = vec![
        "brdf",
        "--albedo",
        "0.8",
        "--input",
        plain.to_str().unwrap(),
    ];
    args.extend(WALL);
    let out = pitted().args(&args).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let b: f64 = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(4)
        .unwrap()
        .parse()
        .unwrap();
    let b0: f64 = rows[0][7].parse().unwrap();
    assert_eq!(b, b0);
    // a bad wall column: one line naming the column and its range, nothing written
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "theta_i,phi_i,theta_o,phi_o,ior\n35,0,25,180,1\n").unwrap();
    let msg = fails_with(
        &[
            "brdf",
            "--specular",
            "0.5",
            "--input",
            bad.to_str().unwrap(),
        ],
        "column ior",
    );
    assert!(msg.contains("(1, 3]"), "{msg}");
}

#[test]
fn glossy_image_options_are_validated() {
    check_errors(
        &[],
        &[
            (
                "texton --stats --specular 0.5 --roughness 0",
                1,
                "--roughness",
            ),
            (
                "texton --stats --specular 0.5 --glossy-paths 0",
                1,
                "--glossy-paths",
            ),
            ("texton --stats --specular 0.5 --ior 4", 1, "--ior"),
            ("texture --stats --specular 2", 1, "--specular"),
        ],
    );
}

//! `pitted brdf` and `pitted albedo` end to end: every option, the batch mode, and the errors.

mod common;
use common::{fails_with, pitted};
use predicates::prelude::*;
use std::f64::consts::PI;

fn json(args: &[&str]) -> serde_json::Value {
    let out = pitted()
        .args(args)
        .arg("--json")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    serde_json::from_slice(&out).unwrap()
}

#[test]
fn one_evaluation_prints_math_md_value() {
    let out = pitted()
        .args([
            "brdf",
            "--aperture",
            "90",
            "--albedo",
            "0.8",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: f64 = String::from_utf8(out).unwrap().trim().parse().unwrap();
    assert!((v - 0.27847463).abs() < 1.01e-8, "{v}");
}

#[test]
fn json_keys_and_parts() {
    let v = json(&[
        "brdf",
        "--aperture",
        "60",
        "--albedo",
        "0.9",
        "--theta-i",
        "45",
        "--theta-o",
        "30",
        "--phi-o",
        "90",
    ]);
    assert!((v["brdf"].as_f64().unwrap() - 0.28415600).abs() < 1.01e-8);
    assert!((v["single"].as_f64().unwrap() - 0.22177753).abs() < 1.01e-8);
    assert!((v["multiple"].as_f64().unwrap() - 0.06237847).abs() < 1.01e-8);
    assert!(v.get("stderr").is_none());
    // azimuths only matter through their difference
    let w = json(&[
        "brdf",
        "--aperture",
        "60",
        "--albedo",
        "0.9",
        "--theta-i",
        "45",
        "--phi-i",
        "30",
        "--theta-o",
        "30",
        "--phi-o",
        "120",
    ]);
    assert!((w["brdf"].as_f64().unwrap() - v["brdf"].as_f64().unwrap()).abs() < 1e-14);
}

#[test]
fn coverage_mixes_with_the_plane() {
    let full = json(&[
        "brdf",
        "--albedo",
        "0.5",
        "--theta-i",
        "30",
        "--theta-o",
        "10",
    ]);
    let part = json(&[
        "brdf",
        "--albedo",
        "0.5",
        "--coverage",
        "0.25",
        "--theta-i",
        "30",
        "--theta-o",
        "10",
    ]);
    let want = 0.25 * full["brdf"].as_f64().unwrap() + 0.75 * 0.5 / PI;
    assert!((part["brdf"].as_f64().unwrap() - want).abs() < 1e-14);
}

#[test]
fn every_method_runs_and_agrees_where_it_should() {
    let base = [
        "brdf",
        "--aperture",
        "90",
        "--albedo",
        "0.7",
        "--theta-i",
        "40",
        "--theta-o",
        "25",
        "--phi-o",
        "180",
    ];
    let exact = json(&base)["brdf"].as_f64().unwrap();
    let closed = json(&[&base[..], &["--method", "closed"]].concat())["brdf"]
        .as_f64()
        .unwrap();
    assert!((exact - closed).abs() < 1e-12 * exact);
    for method in ["montecarlo", "pathtrace"] {
        let v = json(
            &[
                &base[..],
                &["--method", method, "--samples", "20000", "--seed", "4"],
            ]
            .concat(),
        );
        let se = v["stderr"].as_f64().unwrap();
        assert!(
            ((v["brdf"].as_f64().unwrap() - exact) / se).abs() < 4.0,
            "{method}: {v}"
        );
    }
    let lambert = json(&[&base[..], &["--method", "lambert"]].concat())["brdf"]
        .as_f64()
        .unwrap();
    assert!((lambert - 0.7 / PI).abs() < 1e-15);
    let on0 = json(&[&base[..], &["--method", "oren-nayar", "--sigma", "0"]].concat())["brdf"]
        .as_f64()
        .unwrap();
    assert!((on0 - 0.7 / PI).abs() < 1e-15);
    let on = json(&[&base[..], &["--method", "oren-nayar", "--sigma", "30"]].concat())["brdf"]
        .as_f64()
        .unwrap();
    let onq = json(
        &[
            &base[..],
            &["--method", "oren-nayar-qualitative", "--sigma", "30"],
        ]
        .concat(),
    )["brdf"]
        .as_f64()
        .unwrap();
    assert!(on != on0 && onq != on0);
}

#[test]
fn seeds_make_stochastic_methods_reproducible() {
    let args = [
        "brdf",
        "--theta-i",
        "30",
        "--theta-o",
        "20",
        "--method",
        "montecarlo",
        "--samples",
        "500",
    ];
    let a = json(&[&args[..], &["--seed", "3"]].concat());
    let b = json(&[&args[..], &["--seed", "3"]].concat());
    let c = json(&[&args[..], &["--seed", "4"]].concat());
    assert_eq!(a, b);
    assert_ne!(a["brdf"], c["brdf"]);
}

#[test]
fn effect_switches_and_aperture_distributions() {
    let base = [
        "brdf",
        "--aperture",
        "70",
        "--albedo",
        "0.8",
        "--theta-i",
        "50",
        "--theta-o",
        "30",
    ];
    let full = json(&base);
    let no_ir = json(&[&base[..], &["--no-interreflection"]].concat());
    assert_eq!(no_ir["multiple"].as_f64().unwrap(), 0.0);
    assert_eq!(no_ir["single"], full["single"]);
    let no_shadow = json(&[&base[..], &["--no-cast-shadow"]].concat());
    assert!(no_shadow["single"].as_f64().unwrap() > full["single"].as_f64().unwrap());
    let no_mask = json(&[&base[..], &["--no-interposition"]].concat());
    assert!(no_mask["brdf"].as_f64().unwrap() != full["brdf"].as_f64().unwrap());
    let a = json(&[
        "brdf",
        "--albedo",
        "0.8",
        "--theta-i",
        "50",
        "--theta-o",
        "30",
        "--aperture",
        "30",
    ]);
    let b = json(&[
        "brdf",
        "--albedo",
        "0.8",
        "--theta-i",
        "50",
        "--theta-o",
        "30",
        "--aperture",
        "90",
    ]);
    let mix = json(&[
        "brdf",
        "--albedo",
        "0.8",
        "--theta-i",
        "50",
        "--theta-o",
        "30",
        "--apertures",
        "30:1,90:3",
    ]);
    let want = 0.25 * a["brdf"].as_f64().unwrap() + 0.75 * b["brdf"].as_f64().unwrap();
    assert!((mix["brdf"].as_f64().unwrap() - want).abs() < 1e-14);
    let range = json(&[
        "brdf",
        "--albedo",
        "0.8",
        "--theta-i",
        "50",
        "--theta-o",
        "30",
        "--aperture-range",
        "30:90",
    ]);
    let r = range["brdf"].as_f64().unwrap();
    let (lo, hi) = (a["brdf"].as_f64().unwrap(), b["brdf"].as_f64().unwrap());
    assert!(r > lo.min(hi) && r < lo.max(hi));
    fails_with(
        &[&base[..], &["--no-cast-shadow", "--method", "closed"]].concat(),
        "need method exact or montecarlo, got method closed",
    );
}

#[test]
fn batch_csv_with_overrides_and_pass_through() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    std::fs::write(
        &input,
        "id,theta_i,phi_i,theta_o,phi_o,albedo,note\n1,30,0,20,0,0.8,a\n2,45,0,30,90,0.9,\"b, quoted\"\n",
    )
    .unwrap();
    pitted()
        .args(["brdf", "--aperture", "90", "--input"])
        .arg(&input)
        .arg("--output")
        .arg(&output)
        .assert()
        .success();
    let mut rdr = csv::Reader::from_path(&output).unwrap();
    let headers = rdr.headers().unwrap().clone();
    assert_eq!(
        headers.iter().collect::<Vec<_>>(),
        [
            "id", "theta_i", "phi_i", "theta_o", "phi_o", "albedo", "note", "brdf", "single",
            "multiple"
        ]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    assert_eq!(&rows[1][6], "b, quoted");
    let v: f64 = rows[0][7].parse().unwrap();
    assert!((v - 0.27847463).abs() < 1.01e-8);
    // row 2 overrides the albedo; compare with a single evaluation
    let one = json(&[
        "brdf",
        "--aperture",
        "90",
        "--albedo",
        "0.9",
        "--theta-i",
        "45",
        "--theta-o",
        "30",
        "--phi-o",
        "90",
    ]);
    assert_eq!(
        rows[1][7].parse::<f64>().unwrap(),
        one["brdf"].as_f64().unwrap()
    );
    // aperture and coverage columns too, and stdout output
    std::fs::write(
        &input,
        "theta_i,phi_i,theta_o,phi_o,aperture,coverage\n30,0,20,0,60,0.5\n",
    )
    .unwrap();
    let out = pitted()
        .args(["brdf", "--albedo", "0.8", "--input"])
        .arg(&input)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    let last = text.lines().nth(1).unwrap();
    let got: f64 = last.split(',').nth(6).unwrap().parse().unwrap();
    let want = json(&[
        "brdf",
        "--albedo",
        "0.8",
        "--aperture",
        "60",
        "--coverage",
        "0.5",
        "--theta-i",
        "30",
        "--theta-o",
        "20",
    ]);
    assert_eq!(got, want["brdf"].as_f64().unwrap());
}

#[test]
fn batch_with_stochastic_method_adds_stderr_column() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n").unwrap();
    let out = pitted()
        .args([
            "brdf",
            "--method",
            "montecarlo",
            "--samples",
            "1000",
            "--input",
        ])
        .arg(&input)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    assert!(text
        .lines()
        .next()
        .unwrap()
        .ends_with("brdf,single,multiple,stderr"));
}

#[test]
fn batch_errors_name_the_line_and_leave_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("bad.csv");
    let output = dir.path().join("out.csv");
    std::fs::write(
        &input,
        "theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n30,0,abc,0\n",
    )
    .unwrap();
    let mut cmd = pitted();
    cmd.args(["brdf", "--input"])
        .arg(&input)
        .arg("--output")
        .arg(&output);
    let err = String::from_utf8(cmd.assert().failure().get_output().stderr.clone()).unwrap();
    assert!(err.contains("line 3") && err.contains("theta_o"), "{err}");
    assert_eq!(err.trim().lines().count(), 1);
    assert!(
        !output.exists(),
        "a failed batch must not leave a partial file"
    );
    // out-of-range value on a row
    std::fs::write(&input, "theta_i,phi_i,theta_o,phi_o\n95,0,20,0\n").unwrap();
    fails_with(&["brdf", "--input", input.to_str().unwrap()], "line 2");
    // ragged row
    std::fs::write(&input, "theta_i,phi_i,theta_o,phi_o\n30,0,20\n").unwrap();
    fails_with(&["brdf", "--input", input.to_str().unwrap()], "line 2");
    // missing column
    std::fs::write(&input, "theta_i,phi_i,theta_o\n30,0,20\n").unwrap();
    fails_with(&["brdf", "--input", input.to_str().unwrap()], "phi_o");
    // missing file
    fails_with(
        &[
            "brdf",
            "--input",
            dir.path().join("none.csv").to_str().unwrap(),
        ],
        "cannot open",
    );
}

#[test]
fn bad_arguments_exit_nonzero_with_one_line() {
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--method",
            "foo",
        ],
        "foo",
    );
    fails_with(
        &[
            "brdf",
            "--aperture",
            "100",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
        ],
        "aperture must be in (0°, 90°]",
    );
    fails_with(
        &[
            "brdf",
            "--aperture",
            "0",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
        ],
        "aperture",
    );
    fails_with(
        &[
            "brdf",
            "--albedo",
            "1.5",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
        ],
        "albedo must be in [0, 1]",
    );
    fails_with(
        &[
            "brdf",
            "--albedo",
            "NaN",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
        ],
        "albedo",
    );
    fails_with(
        &[
            "brdf",
            "--coverage",
            "-0.1",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
        ],
        "coverage",
    );
    fails_with(
        &["brdf", "--theta-i", "91", "--theta-o", "20"],
        "theta_i must be in [0°, 90°]",
    );
    fails_with(&["brdf", "--theta-i", "30", "--theta-o", "-1"], "theta_o");
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--phi-o",
            "inf",
        ],
        "phi_o",
    );
    fails_with(&["brdf", "--theta-o", "20"], "--theta-i is required");
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--sigma",
            "95",
            "--method",
            "oren-nayar",
        ],
        "sigma",
    );
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--method",
            "montecarlo",
            "--samples",
            "1",
        ],
        "samples",
    );
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--apertures",
            "30:-1",
        ],
        "weight",
    );
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--apertures",
            "30",
        ],
        "APERTURE:WEIGHT",
    );
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--aperture-range",
            "80:20",
        ],
        "aperture",
    );
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--phi-o",
            "45",
            "--method",
            "closed",
        ],
        "plane of incidence",
    );
    fails_with(
        &[
            "brdf",
            "--theta-i",
            "30",
            "--theta-o",
            "20",
            "--aperture",
            "60",
            "--method",
            "closed",
        ],
        "90°",
    );
    fails_with(&["brdf", "--bogus"], "--bogus");
}

#[test]
fn albedo_command_matches_closed_form() {
    let v = json(&[
        "albedo",
        "--aperture",
        "60",
        "--albedo",
        "0.9",
        "--theta-i",
        "40",
    ]);
    let closed = v["closed_form"].as_f64().unwrap();
    let h2 = (30f64.to_radians()).sin().powi(2);
    assert!((closed - 0.9 * (1.0 - h2) / (1.0 - 0.9 * h2)).abs() < 1e-15);
    assert!((v["integrated"].as_f64().unwrap() - closed).abs() < 1e-6 * closed);
    pitted()
        .args([
            "albedo",
            "--aperture",
            "90",
            "--albedo",
            "1",
            "--theta-i",
            "0",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("closed form"));
    fails_with(&["albedo", "--theta-i", "120"], "theta_i");
    fails_with(&["albedo", "--tolerance", "0"], "tolerance");
}

#[test]
fn help_and_version() {
    pitted()
        .arg("--help")
        .assert()
        .success()
        .stdout(predicate::str::contains("brdf"));
    pitted().arg("--version").assert().success();
    pitted()
        .args(["brdf", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("--aperture"));
}

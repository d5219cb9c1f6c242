//! `pitted fit` end to end: one CUReT sample (JSON keys, text), a user's CSV, the NIST file, the
//! whole database (`--all`: CSV columns and Markdown), and the error exits.
//!
//! The data are read from `../shared/data/` relative to the workspace, or from
//! `$PITTED_CURET_DIR` / `$PITTED_NIST_FILE`.

use assert_cmd::Command;
mod common;
use common::{check_errors, curet_dir, json, nist_file, output_of, pitted, stdout, with, words};

/// `pitted fit --curet-dir CURET` followed by the words of `rest`.
fn fit_curet<'a>(curet: &'a str, rest: &'a str) -> Vec<&'a str> {
    with(&["fit", "--curet-dir", curet], &words(rest))
}

#[test]
fn one_sample_json_has_the_documented_keys() {
    let Some(curet) = curet_dir() else { return };
    let dir = curet.clone();
    let v = json(&fit_curet(&dir, "--sample 11 --model pitted"));
    for key in ["model", "params", "stderr", "rms", "rel_rms", "n"] {
        assert!(v.get(key).is_some(), "missing key {key} in {v}");
    }
    assert_eq!(v["model"], "pitted");
    assert_eq!(v["n"], 205);
    let params = v["params"].as_object().unwrap();
    let names: Vec<&str> = params.keys().map(|k| k.as_str()).collect();
    assert_eq!(names, vec!["albedo", "aperture_deg", "coverage"]);
    for name in &names {
        assert!(v["stderr"][name].as_f64().unwrap() > 0.0);
    }
    // degrees on the command line: the aperture lies well inside (0°, 90°)
    let psi = v["params"]["aperture_deg"].as_f64().unwrap();
    assert!(psi > 20.0 && psi < 89.0, "{psi}");
    let rel = v["rel_rms"].as_f64().unwrap();
    let rms = v["rms"].as_f64().unwrap();
    assert!(rel > 0.0 && rel < 0.1 && rms > 0.0);
    assert!(v.get("residuals").is_none());

    // --model all: an array of four fits, in the documented order; residuals on request
    let all = json(&fit_curet(&dir, "--sample 11 --residuals"));
    let fits = all.as_array().unwrap();
    let models: Vec<&str> = fits.iter().map(|f| f["model"].as_str().unwrap()).collect();
    assert_eq!(
        models,
        vec!["pitted", "pitted-mixture", "oren-nayar", "lambert"]
    );
    assert_eq!(fits[0]["residuals"].as_array().unwrap().len(), 205);
    assert!(fits[2]["params"]["sigma_deg"].as_f64().is_some());
    // pitted beats Lambert on rough plaster
    assert!(fits[0]["rel_rms"].as_f64().unwrap() < fits[3]["rel_rms"].as_f64().unwrap());
}

#[test]
fn curet_dir_comes_from_the_environment() {
    let Some(curet) = curet_dir() else { return };
    let text = output_of(
        Command::cargo_bin("pitted")
            .unwrap()
            .env("PITTED_CURET_DIR", curet.clone())
            .args(words("fit --sample 11 --model lambert")),
    );
    assert!(
        text.contains("rough plaster") && text.contains("lambert"),
        "{text}"
    );
}

#[test]
fn text_report_names_the_sample_and_the_best_model() {
    let Some(curet) = curet_dir() else { return };
    let text = stdout(&fit_curet(&curet, "--sample 61"));
    assert!(
        text.starts_with("CUReT sample 61: 165 measurements (40 missing values skipped)"),
        "{text}"
    );
    for m in ["pitted", "pitted-mixture", "oren-nayar", "lambert", "best:"] {
        assert!(text.contains(m), "{text}");
    }
}

#[test]
fn user_csv_and_nist_files_are_fitted() {
    let Some(nist) = nist_file() else { return };
    let dir = tempfile::tempdir().unwrap();
    // A Lambertian ρ = 0.5 measured without noise: every model returns albedo 0.5.
    let mut csv = String::from("theta_i,phi_i,theta_o,phi_o,brdf\n");
    for ti in [0, 20, 40, 60] {
        for to in [10, 30, 50, 70] {
            for dp in [0, 90, 180] {
                csv += &format!("{ti},0,{to},{dp},{}\n", 0.5 / std::f64::consts::PI);
            }
        }
    }
    let path = dir.path().join("lambertian.csv");
    std::fs::write(&path, csv).unwrap();
    let v = json(&[
        "fit",
        "--data",
        path.to_str().unwrap(),
        "--model",
        "lambert",
    ]);
    assert!((v["params"]["albedo"].as_f64().unwrap() - 0.5).abs() < 1e-10);
    assert_eq!(v["n"], 48);
    let v = json(&["fit", "--data", path.to_str().unwrap(), "--model", "pitted"]);
    assert!((v["params"]["albedo"].as_f64().unwrap() - 0.5).abs() < 1e-6);
    assert!(v["rms"].as_f64().unwrap() < 1e-8);

    // NIST PTFE, one wavelength: near-Lambertian, Oren–Nayar finds σ ≈ 0
    let v = json(&[
        "fit",
        "--nist",
        &nist,
        "--wavelength",
        "0.532",
        "--model",
        "oren-nayar",
    ]);
    assert_eq!(v["n"], 1824);
    assert!(v["params"]["sigma_deg"].as_f64().unwrap() < 5.0);
}

#[test]
fn all_samples_write_csv_and_markdown() {
    let Some(curet) = curet_dir() else { return };
    let dir = tempfile::tempdir().unwrap();
    let csv_path = dir.path().join("table.csv");
    let md_path = dir.path().join("table.md");
    let out = pitted()
        .args(["fit", "--curet-dir", &curet, "--all", "-o"])
        .arg(&csv_path)
        .arg("--markdown")
        .arg(&md_path)
        .assert()
        .success()
        .get_output()
        .clone();
    assert!(out.stdout.is_empty(), "Markdown went to the file");

    let mut reader = csv::Reader::from_path(&csv_path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(&header[..5], &["sample", "model", "rms", "rel_rms", "n"]);
    for c in [
        "albedo",
        "albedo_stderr",
        "aperture_deg",
        "coverage",
        "sigma_deg",
        "weight_5",
        "weight_90",
        "bic",
    ] {
        assert!(header.iter().any(|h| h == c), "no column {c} in {header:?}");
    }
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 61 * 4);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let models: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.get(1).unwrap()).collect();
    assert_eq!(models.len(), 4);
    for r in &rows {
        let rel: f64 = r[col("rel_rms")].parse().unwrap();
        let rms: f64 = r[col("rms")].parse().unwrap();
        assert!(rel.is_finite() && rel > 0.0 && rms > 0.0);
        let albedo: f64 = r[col("albedo")].parse().unwrap();
        assert!((0.0..=1.0).contains(&albedo));
        // Oren–Nayar rows have sigma and no aperture; pitted rows the reverse
        match &r[1] {
            "oren-nayar" => {
                assert!(!r[col("sigma_deg")].is_empty() && r[col("aperture_deg")].is_empty())
            }
            "pitted" => {
                assert!(r[col("sigma_deg")].is_empty() && !r[col("aperture_deg")].is_empty())
            }
            _ => {}
        }
    }
    // sample 11 row of the pitted model agrees with a single fit
    let single = json(&fit_curet(&curet, "--sample 11 --model pitted"));
    let row = rows
        .iter()
        .find(|r| &r[0] == "11" && &r[1] == "pitted")
        .unwrap();
    let rel: f64 = row[col("rel_rms")].parse().unwrap();
    assert_eq!(rel, single["rel_rms"].as_f64().unwrap());

    let md = std::fs::read_to_string(&md_path).unwrap();
    let lines: Vec<&str> = md.lines().collect();
    assert_eq!(
        lines[0],
        "| sample | pitted | pitted-mixture | oren-nayar | lambert | best |"
    );
    assert_eq!(md.lines().filter(|l| l.starts_with("| ")).count(), 62);
    let plaster = lines
        .iter()
        .find(|l| l.starts_with("| 11 (rough plaster) |"))
        .unwrap();
    assert!(plaster.ends_with("| pitted |"), "{plaster}");
    assert!(md.contains("Best model"), "{md}");
}

#[test]
fn markdown_goes_to_stdout_by_default() {
    let Some(curet) = curet_dir() else { return };
    let text = stdout(&fit_curet(&curet, "--all --starts 1"));
    assert!(text.starts_with("| sample |"), "{text}");
}

#[test]
fn errors_with_the_measured_data_exit_with_one_line() {
    let Some(curet) = curet_dir() else { return };
    let Some(nist) = nist_file() else { return };
    check_errors(
        &[("curet", &curet), ("nist", &nist)],
        &[
            (
                "fit --curet-dir {curet} --sample 99",
                1,
                "99 is not in the database",
            ),
            ("fit --curet-dir {curet}", 2, "required"),
            (
                "fit --curet-dir {curet} --all --json",
                2,
                "cannot be used with",
            ),
            (
                "fit --curet-dir {curet} --sample 11 --model gauss",
                2,
                "gauss",
            ),
            (
                "fit --curet-dir {curet} --sample 11 --mixture-step 0",
                1,
                "--mixture-step",
            ),
            (
                "fit --curet-dir {curet} --sample 11 --starts 0",
                1,
                "starts",
            ),
            (
                "fit --curet-dir {curet} --sample 11 --exclude-specular -1",
                1,
                "--exclude-specular",
            ),
            (
                "fit --nist {nist} --wavelength 0.7 --model lambert",
                1,
                "0.7 µm is not in the data",
            ),
        ],
    );
}

#[test]
fn specular_cone_is_left_out() {
    let Some(curet) = curet_dir() else { return };
    let dir = curet.clone();
    let db = pitted::measured::curet::load(&dir).unwrap();
    let kept = pitted::measured::without_specular(&db.sample(11).unwrap(), 20f64.to_radians());
    let args = fit_curet(&dir, "--sample 11 --model lambert --exclude-specular 20");
    let v = json(&args);
    assert_eq!(v["n"].as_u64().unwrap() as usize, kept.len());
    assert!(kept.len() < 205);
    let text = stdout(&args);
    assert!(
        text.contains("of the specular direction left out"),
        "{text}"
    );
}

// ---------- hostile input (issue 11) ----------

fn csv_file(dir: &tempfile::TempDir, name: &str, bytes: &[u8]) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, bytes).unwrap();
    p.to_str().unwrap().to_string()
}

/// Rows `theta_i,phi_i,theta_o,phi_o,brdf` of a Lambertian surface with a ripple, `n` of them.
fn lambertian_rows(n: usize) -> String {
    (0..n)
        .map(|k| {
            let f = 0.2 + 0.01 * (1.3 * k as f64).sin();
            format!("{},{},{},{},{f}\n", 5 * (k % 15), 17 * k, 4 * (k % 20), 0)
        })
        .collect()
}

#[test]
fn errors_exit_with_one_line() {
    // usage, a missing database and hostile user files: no measured data needed
    let dir = tempfile::tempdir().unwrap();
    let mut huge = b"10,0,20,0,0.3\n10,0,20,0,0.".to_vec();
    huge.extend_from_slice(&vec![b'1'; 3 << 20]);
    let files = [
        // a malformed value: line and column
        (
            "bad",
            b"theta_i,phi_i,theta_o,phi_o,brdf\n10,0,20,0,0.1\n10,0,20,0,abc\n".to_vec(),
        ),
        ("neg", b"10,0,20,0,0.3\n10,0,30,0,-5.11\n".to_vec()),
        ("inf", b"10,0,20,0,0.3\n10,0,30,0,inf\n".to_vec()),
        ("zeros", "10,0,20,0,0\n".repeat(30).into_bytes()),
        ("one", b"10,0,20,0,0.3\n".to_vec()),
        ("three", lambertian_rows(3).into_bytes()),
        (
            "open",
            b"theta_i,phi_i,theta_o,phi_o,brdf,note\n10,0,20,0,0.3,\"open\n10,0,30,0,0.3,x\n"
                .to_vec(),
        ),
        ("huge", huge),
    ];
    let paths: Vec<(&str, String)> = files
        .iter()
        .map(|(name, bytes)| (*name, csv_file(&dir, &format!("{name}.csv"), bytes)))
        .collect();
    let mut vars: Vec<(&str, &str)> = paths.iter().map(|(n, p)| (*n, p.as_str())).collect();
    vars.push(("folder", dir.path().to_str().unwrap()));
    let out = dir.path().join("t.csv");
    vars.push(("out", out.to_str().unwrap()));
    check_errors(
        &vars,
        &[
            (
                "fit --curet-dir /nonexistent/curet --sample 11",
                1,
                "cannot be read",
            ),
            ("fit --sample 11 --data x.csv", 2, "cannot be used with"),
            // a failed --all leaves no partial CSV behind
            (
                "fit --curet-dir /nonexistent/curet --all -o {out}",
                1,
                "cannot be read",
            ),
            ("fit --data {bad}", 1, "line 3, column 11"),
            // measurements that are not a BRDF
            (
                "fit --data {neg}",
                1,
                "neg.csv line 2, column 11: brdf must be ≥ 0",
            ),
            (
                "fit --data {inf}",
                1,
                "line 2, column 11: brdf must be a finite",
            ),
            ("fit --data {zeros}", 1, "every measured BRDF is 0"),
            // too few measurements for the models they cannot determine
            ("fit --data {one}", 1, "too few for any model"),
            (
                "fit --data {one} --model pitted-mixture",
                1,
                "pitted-mixture has 20 parameters and needs at least 21",
            ),
            (
                "fit --data {three} --model pitted",
                1,
                "pitted has 3 parameters",
            ),
            // readers refuse open quotes and huge lines
            (
                "fit --data {open}",
                1,
                "open.csv line 2, column 15: unterminated quote",
            ),
            (
                "fit --data {huge}",
                1,
                "huge.csv line 2: is longer than 1048576 bytes",
            ),
            // a folder is not a data file
            ("fit --data {folder}", 1, "cannot be read"),
        ],
    );
    assert!(!out.exists());
}

#[test]
fn too_few_measurements_leave_the_models_they_cannot_determine_unfitted() {
    let dir = tempfile::tempdir().unwrap();
    let three = csv_file(&dir, "three.csv", lambertian_rows(3).as_bytes());
    let text = stdout(&["fit", "--data", &three]);
    assert!(
        text.contains("pitted          not fitted: pitted has 3 parameters"),
        "{text}"
    );
    assert!(text.contains("pitted-mixture  not fitted"), "{text}");
    let best = text
        .lines()
        .find(|l| l.starts_with("best: "))
        .expect("best");
    assert!(
        best.starts_with("best: lambert") || best.starts_with("best: oren-nayar"),
        "{best}"
    );
    assert!(!text.contains("0.0000 ") && !text.contains("NaN"), "{text}");
    let v = json(&["fit", "--data", &three]);
    let fitted: Vec<(String, bool)> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            (
                o["model"].as_str().unwrap().to_string(),
                o["fitted"].as_bool().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        fitted,
        [
            ("pitted".to_string(), false),
            ("pitted-mixture".to_string(), false),
            ("oren-nayar".to_string(), true),
            ("lambert".to_string(), true)
        ]
    );
    assert!(v[0].get("bic").is_none() && v[3]["bic"].is_f64());
}

#[test]
fn a_rank_deficient_jacobian_gives_undetermined_errors() {
    // every measurement at the same geometry: each Jacobian row is the same, rank 1, so none
    // of the pitted model's three parameters is determined (only one combination is)
    let dir = tempfile::tempdir().unwrap();
    let rows: String = (0..40)
        .map(|k| format!("30,0,20,0,{}\n", 0.2 + 0.01 * (k as f64).sin()))
        .collect();
    let same = csv_file(&dir, "same.csv", rows.as_bytes());
    let v = json(&["fit", "--data", &same, "--model", "pitted"]);
    let undetermined: Vec<&str> = v["undetermined"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(undetermined, ["albedo", "aperture_deg", "coverage"], "{v}");
    for (_, se) in v["stderr"].as_object().unwrap() {
        assert!(se.is_null(), "{v}");
    }
    let text = stdout(&["fit", "--data", &same, "--model", "pitted"]);
    assert_eq!(text.matches("(undetermined)").count(), 3, "{text}");
    assert!(!text.contains('±'), "{text}");
    // Lambert's single parameter is determined by the same data: the mean, with the error of
    // a mean, σ/√n (computed here independently)
    let v = json(&["fit", "--data", &same, "--model", "lambert"]);
    let f: Vec<f64> = (0..40).map(|k| 0.2 + 0.01 * (k as f64).sin()).collect();
    let mean = f.iter().sum::<f64>() / 40.0;
    let s2 = f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 39.0;
    let want = std::f64::consts::PI * (s2 / 40.0).sqrt();
    let got = v["stderr"]["albedo"].as_f64().unwrap();
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
    assert!(v["undetermined"].as_array().unwrap().is_empty());
}

#[test]
fn readers_accept_a_bom() {
    let dir = tempfile::tempdir().unwrap();
    let mut bom = b"\xEF\xBB\xBFtheta_i,phi_i,theta_o,phi_o,brdf,note\n".to_vec();
    bom.extend_from_slice(b"10,0,20,0,0.3,\"a, quoted note\"\n");
    bom.extend_from_slice(lambertian_rows(5).replace('\n', ",x\n").as_bytes());
    let p = csv_file(&dir, "bom.csv", &bom);
    let text = stdout(&["fit", "--data", &p, "--model", "lambert"]);
    assert!(text.contains("6 measurements"), "{text}");
}

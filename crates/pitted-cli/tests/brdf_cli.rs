//! `pitted brdf` and `pitted albedo` end to end: every option, the batch mode, and the errors.

mod common;
use common::{check_errors, json, library, num, output_of, pitted, stdout, with, words};
use predicates::prelude::*;
use std::f64::consts::PI;

#[test]
fn one_evaluation_prints_the_library_value() {
    let out = stdout(&words(
        "brdf --aperture 90 --albedo 0.8 --theta-i 30 --theta-o 20",
    ));
    let v: f64 = out.trim().parse().unwrap();
    let want = library(90.0, 0.8, 30.0, 20.0, 0.0).total;
    assert!((v - want).abs() < 1e-9 * want, "{v} vs {want}");
}

#[test]
fn json_keys_and_parts() {
    let v = json(&words(
        "brdf --aperture 60 --albedo 0.9 --theta-i 45 --theta-o 30 --phi-o 90",
    ));
    let want = library(60.0, 0.9, 45.0, 30.0, 90.0);
    for (key, want) in [
        ("brdf", want.total),
        ("single", want.single),
        ("multiple", want.multiple),
    ] {
        assert!((num(&v, key) - want).abs() < 1e-9 * want, "{key}: {v}");
    }
    assert!(v.get("stderr").is_none());
    // azimuths only matter through their difference
    let w = json(&words(
        "brdf --aperture 60 --albedo 0.9 --theta-i 45 --phi-i 30 --theta-o 30 --phi-o 120",
    ));
    assert!((num(&w, "brdf") - num(&v, "brdf")).abs() < 1e-14);
}

#[test]
fn coverage_mixes_with_the_plane() {
    let full = num(
        &json(&words("brdf --albedo 0.5 --theta-i 30 --theta-o 10")),
        "brdf",
    );
    let part = json(&words(
        "brdf --albedo 0.5 --coverage 0.25 --theta-i 30 --theta-o 10",
    ));
    let want = 0.25 * full + 0.75 * 0.5 / PI;
    assert!((num(&part, "brdf") - want).abs() < 1e-14);
}

#[test]
fn every_method_runs_and_agrees_where_it_should() {
    let base = words("brdf --aperture 90 --albedo 0.7 --theta-i 40 --theta-o 25 --phi-o 180");
    let brdf = |extra: &str| num(&json(&with(&base, &words(extra))), "brdf");
    let exact = brdf("");
    assert!((exact - brdf("--method closed")).abs() < 1e-12 * exact);
    for method in ["montecarlo", "pathtrace"] {
        let v = json(&with(
            &base,
            &["--method", method, "--samples", "20000", "--seed", "4"],
        ));
        let se = num(&v, "stderr");
        assert!(
            ((num(&v, "brdf") - exact) / se).abs() < 4.0,
            "{method}: {v}"
        );
    }
    assert!((brdf("--method lambert") - 0.7 / PI).abs() < 1e-15);
    let on0 = brdf("--method oren-nayar --sigma 0");
    assert!((on0 - 0.7 / PI).abs() < 1e-15);
    assert!(brdf("--method oren-nayar --sigma 30") != on0);
    assert!(brdf("--method oren-nayar-qualitative --sigma 30") != on0);
}

#[test]
fn seeds_make_stochastic_methods_reproducible() {
    let args = words("brdf --theta-i 30 --theta-o 20 --method montecarlo --samples 500");
    let a = json(&with(&args, &["--seed", "3"]));
    let b = json(&with(&args, &["--seed", "3"]));
    let c = json(&with(&args, &["--seed", "4"]));
    assert_eq!(a, b);
    assert_ne!(a["brdf"], c["brdf"]);
}

#[test]
fn effect_switches_and_aperture_distributions() {
    let base = words("brdf --aperture 70 --albedo 0.8 --theta-i 50 --theta-o 30");
    let full = json(&base);
    let no_ir = json(&with(&base, &["--no-interreflection"]));
    assert_eq!(num(&no_ir, "multiple"), 0.0);
    assert_eq!(no_ir["single"], full["single"]);
    let no_shadow = json(&with(&base, &["--no-cast-shadow"]));
    assert!(num(&no_shadow, "single") > num(&full, "single"));
    let no_mask = json(&with(&base, &["--no-interposition"]));
    assert!(num(&no_mask, "brdf") != num(&full, "brdf"));
    let plane = words("brdf --albedo 0.8 --theta-i 50 --theta-o 30");
    let brdf = |extra: &str| num(&json(&with(&plane, &words(extra))), "brdf");
    let (a, b) = (brdf("--aperture 30"), brdf("--aperture 90"));
    let want = 0.25 * a + 0.75 * b;
    assert!((brdf("--apertures 30:1,90:3") - want).abs() < 1e-14);
    let r = brdf("--aperture-range 30:90");
    assert!(r > a.min(b) && r < a.max(b));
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
        .args(words("brdf --aperture 90 --input"))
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
    // each row as a single evaluation; row 2 overrides the albedo
    for (row, line) in [
        (
            0,
            "brdf --aperture 90 --albedo 0.8 --theta-i 30 --theta-o 20",
        ),
        (
            1,
            "brdf --aperture 90 --albedo 0.9 --theta-i 45 --theta-o 30 --phi-o 90",
        ),
    ] {
        let got: f64 = rows[row][7].parse().unwrap();
        assert_eq!(got, num(&json(&words(line)), "brdf"), "row {row}");
    }
    // aperture and coverage columns too, and stdout output
    std::fs::write(
        &input,
        "theta_i,phi_i,theta_o,phi_o,aperture,coverage\n30,0,20,0,60,0.5\n",
    )
    .unwrap();
    let text = output_of(
        pitted()
            .args(words("brdf --albedo 0.8 --input"))
            .arg(&input),
    );
    let last = text.lines().nth(1).unwrap();
    let got: f64 = last.split(',').nth(6).unwrap().parse().unwrap();
    let want = json(&words(
        "brdf --albedo 0.8 --aperture 60 --coverage 0.5 --theta-i 30 --theta-o 20",
    ));
    assert_eq!(got, num(&want, "brdf"));
}

#[test]
fn batch_with_stochastic_method_adds_stderr_column() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n").unwrap();
    let text = output_of(
        pitted()
            .args(words("brdf --method montecarlo --samples 1000 --input"))
            .arg(&input),
    );
    assert!(text
        .lines()
        .next()
        .unwrap()
        .ends_with("brdf,single,multiple,stderr"));
}

#[test]
fn batch_errors_name_the_line_and_leave_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let bad = file(
        "bad.csv",
        "theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n30,0,abc,0\n",
    );
    let range = file("range.csv", "theta_i,phi_i,theta_o,phi_o\n95,0,20,0\n");
    let ragged = file("ragged.csv", "theta_i,phi_i,theta_o,phi_o\n30,0,20\n");
    let column = file("column.csv", "theta_i,phi_i,theta_o\n30,0,20\n");
    let none = dir.path().join("none.csv").to_str().unwrap().to_string();
    let output = dir.path().join("out.csv");
    let out = output.to_str().unwrap();
    check_errors(
        &[
            ("bad", &bad),
            ("range", &range),
            ("ragged", &ragged),
            ("column", &column),
            ("none", &none),
            ("out", out),
        ],
        &[
            (
                "brdf --input {bad} --output {out}",
                1,
                "line 3: column theta_o",
            ),
            ("brdf --input {range}", 1, "line 2"),
            ("brdf --input {ragged}", 1, "line 2"),
            ("brdf --input {column}", 1, "phi_o"),
            ("brdf --input {none}", 1, "cannot open"),
        ],
    );
    assert!(
        !output.exists(),
        "a failed batch must not leave a partial file"
    );
}

#[test]
fn bad_arguments_exit_nonzero_with_one_line() {
    let cases: &[(&str, i32, &str)] = &[
        ("brdf --theta-i 30 --theta-o 20 --method foo", 2, "foo"),
        ("brdf --aperture 100 --theta-i 30 --theta-o 20", 1, "aperture must be in (0°, 90°]"),
        ("brdf --aperture 0 --theta-i 30 --theta-o 20", 1, "aperture"),
        ("brdf --albedo 1.5 --theta-i 30 --theta-o 20", 1, "albedo must be in [0, 1]"),
        ("brdf --albedo NaN --theta-i 30 --theta-o 20", 1, "albedo"),
        ("brdf --coverage -0.1 --theta-i 30 --theta-o 20", 1, "coverage"),
        ("brdf --theta-i 91 --theta-o 20", 1, "theta_i must be in [0°, 90°]"),
        ("brdf --theta-i 30 --theta-o -1", 1, "theta_o"),
        ("brdf --theta-i 30 --theta-o 20 --phi-o inf", 1, "phi_o"),
        ("brdf --theta-o 20", 2, "--theta-i is required"),
        ("brdf --theta-i 30 --theta-o 20 --sigma 95 --method oren-nayar", 1, "sigma"),
        ("brdf --theta-i 30 --theta-o 20 --method montecarlo --samples 1", 1, "samples"),
        ("brdf --theta-i 30 --theta-o 20 --apertures 30:-1", 1, "weight"),
        ("brdf --theta-i 30 --theta-o 20 --apertures 30", 1, "APERTURE:WEIGHT"),
        ("brdf --theta-i 30 --theta-o 20 --aperture-range 80:20", 1, "aperture"),
        ("brdf --theta-i 30 --theta-o 20 --phi-o 45 --method closed", 1, "plane of incidence"),
        ("brdf --theta-i 30 --theta-o 20 --aperture 60 --method closed", 1, "90°"),
        (
            "brdf --aperture 70 --albedo 0.8 --theta-i 50 --theta-o 30 --no-cast-shadow --method closed",
            1,
            "need method exact or montecarlo, got method closed",
        ),
        ("brdf --bogus", 2, "--bogus"),
        ("albedo --theta-i 120", 1, "theta_i"),
        ("albedo --tolerance 0", 1, "tolerance"),
    ];
    check_errors(&[], cases);
}

#[test]
fn albedo_command_matches_closed_form() {
    let v = json(&words("albedo --aperture 60 --albedo 0.9 --theta-i 40"));
    let closed = num(&v, "closed_form");
    let h2 = (30f64.to_radians()).sin().powi(2);
    assert!((closed - 0.9 * (1.0 - h2) / (1.0 - 0.9 * h2)).abs() < 1e-15);
    assert!((num(&v, "integrated") - closed).abs() < 1e-6 * closed);
    let text = stdout(&words("albedo --aperture 90 --albedo 1 --theta-i 0"));
    assert!(text.contains("closed form"), "{text}");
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

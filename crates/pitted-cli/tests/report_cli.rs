//! `pitted report --quick`: every expected file is written and non-trivial, and the HTML refers
//! only to files that exist.

mod common;
use assert_cmd::Command;
use std::path::Path;

/// Charts: PNG and vector SVG.
const CHARTS: [&str; 18] = [
    "fig04",
    "fig05",
    "fig07",
    "fig08",
    "fig09",
    "fig10",
    "fig12",
    "fig12_linear",
    "fig14",
    "fig15",
    "fig17",
    "curet_scatter",
    "orders",
    "albedo",
    "schematic_section",
    "schematic_normals",
    "schematic_sawtooth",
    "glossy_linear",
];

/// Pictures: PNG only.
const PICTURES: [&str; 5] = [
    "fig13",
    "fig16",
    "colour",
    "glossy_textons",
    "glossy_texture",
];

/// Every `src="…"` and `href="…"` of the page that is a local file must exist.
fn check_references(dir: &Path, html: &str) {
    for attr in ["src=\"", "href=\""] {
        for part in html.split(attr).skip(1) {
            let target = &part[..part.find('"').unwrap()];
            if target.starts_with('#') || target.starts_with("data:") {
                continue;
            }
            assert!(!target.contains("://"), "external reference {target}");
            assert!(dir.join(target).is_file(), "missing {target}");
        }
    }
}

#[test]
fn quick_report_writes_every_figure() {
    let Some(curet) = common::curet_dir() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    Command::cargo_bin("pitted")
        .unwrap()
        .args(["report", "--quick", "--out"])
        .arg(&out)
        .args(["--curet-dir", &curet])
        .assert()
        .success();
    for stem in CHARTS.iter().chain(&PICTURES) {
        let png = std::fs::read(out.join(format!("{stem}.png")))
            .unwrap_or_else(|_| panic!("missing {stem}.png"));
        assert!(png.len() > 900, "{stem}.png is only {} bytes", png.len());
        assert_eq!(&png[1..4], b"PNG");
    }
    for stem in CHARTS {
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg")))
            .unwrap_or_else(|_| panic!("missing {stem}.svg"));
        assert!(svg.contains("<svg"), "{stem}.svg is not SVG");
        // curves are vector paths with sub-pixel coordinates, not a wrapped bitmap
        assert!(
            svg.contains("<path d=\"M"),
            "{stem}.svg has no vector curves"
        );
        assert!(svg.len() < 600_000, "{stem}.svg is {} bytes", svg.len());
    }
    for stem in PICTURES {
        assert!(
            !out.join(format!("{stem}.svg")).exists(),
            "{stem} is a picture: PNG only"
        );
    }
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    check_references(&out, &html);
    for needle in [
        "Fig. 4",
        "Fig. 17",
        "Validation",
        "rough plaster",
        "<table>",
        "The paper's claims, computed",
        "Lambert-level",
        "data/fig04.csv",
        "data/fig05.csv",
        "data/fig10.csv",
        "data/claims.csv",
    ] {
        assert!(html.contains(needle), "index.html lacks {needle}");
    }
    assert!(
        !html.contains("<script"),
        "the report must not need scripts"
    );
}

#[test]
fn report_without_measured_data_says_so_and_makes_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    Command::cargo_bin("pitted")
        .unwrap()
        .args(["report", "--quick", "--out"])
        .arg(&out)
        .args(["--curet-dir", dir.path().join("nowhere").to_str().unwrap()])
        .assert()
        .success();
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("was not found"));
    assert!(out.join("fig04.svg").is_file() && !out.join("fig15.svg").exists());
    check_references(&out, &html);
    // the same run serves the data checks (one report run less in the test suite)
    check_data_and_claims(&out);
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// Paper eqs. 26–29 (MATH.md §4), written here independently of the library: the BRDF of a surface
/// covered with hemispherical pits in the plane of incidence; α, β in degrees, β signed (forward
/// negative).
fn hemisphere_plane_of_incidence(rho: f64, alpha: f64, beta: f64) -> f64 {
    use std::f64::consts::PI;
    let a = alpha.to_radians();
    let b = beta.abs().to_radians();
    let pre = 2.0 * rho / (3.0 * PI * PI * a.cos() * b.cos());
    let diffuse = rho * rho / (2.0 * PI * (2.0 - rho));
    let single = if beta >= 0.0 {
        let g = if b < a { a } else { b };
        pre * (a - b).cos() * (PI - 2.0 * g + (2.0 * g).sin())
    } else if a + b < PI / 2.0 {
        pre * (a + b).cos() * (PI - 2.0 * a - 2.0 * b + (2.0 * a).sin() + (2.0 * b).sin())
    } else {
        0.0
    };
    single + diffuse
}

fn check_against_closed_form(path: &Path, value_column: &str) {
    let (header, rows) = read_csv(path);
    assert_eq!(
        header,
        ["theta_i", "beta", value_column],
        "{}",
        path.display()
    );
    assert!(
        rows.len() > 300,
        "{} has {} rows",
        path.display(),
        rows.len()
    );
    let mut sources = std::collections::BTreeSet::new();
    let mut forward = 0;
    for r in &rows {
        let v: Vec<f64> = r.iter().map(|x| x.parse().unwrap()).collect();
        let expected = hemisphere_plane_of_incidence(1.0, v[0], v[1]);
        assert!(
            ((v[2] - expected) / expected).abs() < 1e-10,
            "{}: θi {} β {}: {} vs closed form {expected}",
            path.display(),
            v[0],
            v[1],
            v[2]
        );
        sources.insert(v[0] as i64);
        forward += (v[1] < 0.0) as usize;
    }
    assert_eq!(
        sources.into_iter().collect::<Vec<_>>(),
        [0, 15, 30, 45, 60, 75]
    );
    assert!(forward > 100, "β is signed, forward negative");
}

/// The data behind figs. 4, 5 and 10 against the closed forms, and every claim computed.
fn check_data_and_claims(out: &Path) {
    // fig. 4: BRDF; fig. 5: radiance per unit irradiance of the mean plane, numerically the BRDF
    check_against_closed_form(&out.join("data/fig04.csv"), "brdf");
    check_against_closed_form(&out.join("data/fig05.csv"), "radiance");
    let (header, rows) = read_csv(&out.join("data/fig10.csv"));
    assert_eq!(header, ["theta_i", "theta_o", "delta_phi", "brdf"]);
    // in the plane of incidence fig. 10's cells follow the same closed forms
    let mut checked = 0;
    for r in &rows {
        let v: Vec<f64> = r.iter().map(|x| x.parse().unwrap()).collect();
        assert!(v[1] >= 0.0 && v[1] < 90.0 && v[2].abs() <= 180.0);
        if v[2].abs() < 1e-9 || (v[2].abs() - 180.0).abs() < 1e-9 {
            let beta = if v[2].abs() < 90.0 { v[1] } else { -v[1] };
            let expected = hemisphere_plane_of_incidence(1.0, v[0], beta);
            assert!(((v[3] - expected) / expected).abs() < 1e-10, "{r:?}");
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked} cells in the plane of incidence");
    let (header, claims) = read_csv(&out.join("data/claims.csv"));
    assert_eq!(header, ["id", "claim", "expected", "computed", "holds"]);
    assert!(claims.len() >= 10, "{} claims", claims.len());
    let mut ids = std::collections::BTreeSet::new();
    for c in &claims {
        assert!(ids.insert(c[0].clone()), "duplicate claim id {}", c[0]);
        assert!(c[1].len() > 20 && !c[2].is_empty(), "{c:?}");
        assert!(
            c[3].chars().any(|ch| ch.is_ascii_digit()),
            "claim {} has no computed value: {}",
            c[0],
            c[3]
        );
        assert!(c[4] == "true" || c[4] == "false", "{c:?}");
    }
    // the closed forms that the model reproduces exactly must hold
    for id in [
        "eq30_forward_brdf",
        "eqs26_29_plane_of_incidence",
        "eq13_orders",
        "pit_albedo",
    ] {
        let c = claims.iter().find(|c| c[0] == id).expect(id);
        assert_eq!(c[4], "true", "{c:?}");
    }
}

#[test]
fn a_blocked_output_location_fails_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    std::fs::create_dir_all(out.join("index.html")).unwrap();
    let assert = Command::cargo_bin("pitted")
        .unwrap()
        .args(["report", "--quick", "--out"])
        .arg(&out)
        .args(["--curet-dir", dir.path().join("none").to_str().unwrap()])
        .assert()
        .failure();
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
    assert!(stderr.contains("index.html"), "{stderr}");
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().collect();
    assert_eq!(left.len(), 1, "only the blocking folder remains");
    // a plain file where the data folder goes
    let out2 = dir.path().join("r2");
    std::fs::create_dir_all(&out2).unwrap();
    std::fs::write(out2.join("data"), b"x").unwrap();
    Command::cargo_bin("pitted")
        .unwrap()
        .args(["report", "--quick", "--out"])
        .arg(&out2)
        .assert()
        .failure();
    assert!(!out2.join("fig04.png").exists());
}

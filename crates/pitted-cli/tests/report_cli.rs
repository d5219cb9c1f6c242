//! `pitted report --quick`: every expected file is written and non-trivial, and the HTML refers
//! only to files that exist.

use assert_cmd::Command;
use std::path::Path;

const FIGURES: [&str; 16] = [
    "fig04",
    "fig05",
    "fig07",
    "fig08",
    "fig09",
    "fig10",
    "fig12",
    "fig13",
    "fig14",
    "fig15",
    "fig16",
    "fig17",
    "curet_scatter",
    "orders",
    "albedo",
    "colour",
];

fn curet_dir() -> String {
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/curet-brdf"
    )
    .to_string()
}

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
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    Command::cargo_bin("pitted")
        .unwrap()
        .args(["report", "--quick", "--out"])
        .arg(&out)
        .args(["--curet-dir", &curet_dir()])
        .assert()
        .success();
    for stem in FIGURES {
        for ext in ["svg", "png"] {
            let path = out.join(format!("{stem}.{ext}"));
            let size = std::fs::metadata(&path)
                .unwrap_or_else(|_| panic!("missing {}", path.display()))
                .len();
            assert!(size > 900, "{} is only {size} bytes", path.display());
        }
        let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{stem}.svg is not SVG");
    }
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    check_references(&out, &html);
    for needle in [
        "Fig. 4",
        "Fig. 17",
        "Validation",
        "rough plaster",
        "<table>",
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
}

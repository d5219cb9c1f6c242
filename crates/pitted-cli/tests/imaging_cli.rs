//! `pitted texton`, `texture`, `histogram` and `textons` end to end: the files they write (decoded
//! independently with the `image` and `exr` crates), their statistics against the exact BRDF,
//! determinism, streaming, and the one-line errors.

mod common;
use common::{check_errors, library, num, output_of, pitted, words};
use std::f64::consts::PI;
use std::path::Path;

fn run_json(args: &[&str]) -> serde_json::Value {
    let out = pitted()
        .args(args)
        .arg("--stats")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    serde_json::from_slice(&out).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON object ({e}): {}",
            String::from_utf8_lossy(&out)
        )
    })
}

fn srgb(linear: f64) -> f64 {
    let v = linear.clamp(0.0, 1.0);
    if v <= 0.0031308 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

fn grey8(path: &Path) -> image::GrayImage {
    match image::open(path).unwrap() {
        image::DynamicImage::ImageLuma8(i) => i,
        other => panic!("not 8-bit grey: {:?}", other.color()),
    }
}

#[test]
fn texton_png_shows_a_light_disc_with_a_dark_rim() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("t.png");
    pitted()
        .args(words("texton --size 100 -o"))
        .arg(&png)
        .assert()
        .success()
        .stdout("");
    let img = grey8(&png);
    assert_eq!(img.dimensions(), (100, 100));
    let centre = img.get_pixel(50, 50).0[0];
    let plane = img.get_pixel(2, 2).0[0];
    let rim = img.get_pixel(50 + 39, 50).0[0];
    assert_eq!(centre, 255, "maximum = white");
    assert!(centre > plane && plane > rim, "{centre} {plane} {rim}");
    // the plane: ρ/π over the maximum radiance (the centre's (1 + 1/2)/π for ρ = 1), sRGB encoded
    let expected = (srgb(1.0 / 1.5) * 255.0).round();
    assert!(
        (plane as f64 - expected).abs() <= 2.0,
        "{plane} vs {expected}"
    );
    // no temporary file is left beside it
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

#[test]
fn texton_stats_agree_with_the_exact_brdf() {
    for args in [
        ["--theta-i", "30", "--theta-o", "20", "--phi-o", "180"],
        ["--theta-i", "45", "--theta-o", "30", "--phi-o", "90"],
    ] {
        let mut all = vec!["texton", "--albedo", "0.8"];
        all.extend(args);
        let v = run_json(&all);
        for key in [
            "mean_radiance",
            "model_radiance",
            "coverage",
            "orifice_mean_radiance",
            "pit_model_radiance",
        ] {
            assert!(v[key].is_number(), "{key} missing in {v}");
        }
        let rel = |a: &str, b: &str| (num(&v, a) - num(&v, b)).abs() / num(&v, b);
        assert!(
            rel("orifice_mean_radiance", "pit_model_radiance") < 1e-3,
            "{v}"
        );
        assert!(rel("mean_radiance", "model_radiance") < 1e-3, "{v}");
        let h = &v["histogram"];
        assert_eq!(h["include_plane"], false);
        let total: f64 = h["fraction"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .sum();
        assert!((total - 1.0).abs() < 1e-9, "{total}");
        assert_eq!(h["edges"].as_array().unwrap().len(), 65);
    }
    // the model radiance is the library's BRDF times cos θi
    let v = run_json(&words(
        "texton --albedo 0.8 --theta-i 30 --theta-o 20 --phi-o 180",
    ));
    let expected = library(90.0, 0.8, 30.0, 20.0, 180.0).total * 30f64.to_radians().cos();
    assert!((num(&v, "pit_model_radiance") - expected).abs() < 1e-9 * expected);
}

#[test]
fn texton_exr_holds_radiance_parts_and_classes() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.exr");
    pitted()
        .args(words("texton --size 40x24 --theta-i 40 --theta-o 30 -o"))
        .arg(&path)
        .assert()
        .success();
    let image = exr::prelude::read_all_flat_layers_from_file(&path).unwrap();
    let layer = &image.layer_data[0];
    assert_eq!(layer.size, exr::prelude::Vec2(40, 24));
    let channel = |name: &str| -> Vec<f32> {
        let c = layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.eq(name))
            .unwrap_or_else(|| panic!("no channel {name}"));
        match &c.sample_data {
            exr::prelude::FlatSamples::F32(v) => v.clone(),
            _ => panic!("{name} is not f32"),
        }
    };
    let (y, single, multiple) = (channel("Y"), channel("single.Y"), channel("multiple.Y"));
    let (plane, lit, shadowed) = (channel("plane"), channel("lit"), channel("shadowed"));
    for k in 0..y.len() {
        assert!((y[k] - single[k] - multiple[k]).abs() < 1e-6);
        assert!((plane[k] + lit[k] + shadowed[k] - 1.0).abs() < 1e-6);
    }
    // a corner is plane (ρ/π cos θi), the centre is cavity
    assert_eq!(plane[0], 1.0);
    assert!((y[0] as f64 - 40f64.to_radians().cos() / PI).abs() < 1e-6);
    assert_eq!(plane[12 * 40 + 20], 0.0);
}

#[test]
fn fixed_exposure_and_16_bit_png() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t16.png");
    pitted()
        .args(words("texton --size 32 --exposure 0.5 --bit-depth 16 -o"))
        .arg(&path)
        .assert()
        .success();
    let img = match image::open(&path).unwrap() {
        image::DynamicImage::ImageLuma16(i) => i,
        other => panic!("not 16-bit grey: {:?}", other.color()),
    };
    // the plane's radiance 1/π shown against white = 0.5
    let expected = srgb(1.0 / PI / 0.5) * 65535.0;
    let v = img.get_pixel(0, 0).0[0] as f64;
    assert!((v - expected).abs() <= 2.0, "{v} vs {expected}");
}

#[test]
fn colour_albedos_give_rgb_images() {
    let dir = tempfile::tempdir().unwrap();
    let rgb = dir.path().join("rgb.png");
    pitted()
        .args(words("texton --size 48 --albedo 0.9,0.5,0.1 -o"))
        .arg(&rgb)
        .assert()
        .success();
    let img = image::open(&rgb).unwrap().to_rgb8();
    let p = img.get_pixel(24, 24).0;
    assert!(p[0] > p[1] && p[1] > p[2], "{p:?}");
    // a spectrum from a file, with a header line
    let spectrum = dir.path().join("s.csv");
    std::fs::write(
        &spectrum,
        "wavelength_nm,albedo\n450,0.1\n550,0.3\n650,0.9\n",
    )
    .unwrap();
    let v = run_json(&[
        "texture",
        "--size",
        "64x48",
        "--albedo-spectrum",
        spectrum.to_str().unwrap(),
        "--theta-i",
        "30",
        "--spp",
        "16",
    ]);
    assert_eq!(v["channels"], 3);
    let mean = v["mean_radiance_rgb"].as_array().unwrap();
    let model = v["model_radiance_rgb"].as_array().unwrap();
    for c in 0..3 {
        let (m, e) = (mean[c].as_f64().unwrap(), model[c].as_f64().unwrap());
        assert!((m - e).abs() < 1e-3 * e, "channel {c}: {m} vs {e}");
    }
    assert!(mean[0].as_f64().unwrap() > mean[2].as_f64().unwrap());
    // the same as an inline list
    let inline = run_json(&words(
        "texture --size 64x48 --albedo-spectrum 450:0.1,550:0.3,650:0.9 --theta-i 30 --spp 16",
    ));
    assert_eq!(inline["mean_radiance_rgb"], v["mean_radiance_rgb"]);
}

#[test]
fn texture_stats_match_the_model_for_each_layout() {
    for (layout, coverage) in [("rsa", "0.5"), ("hex", "0.8"), ("poisson", "0.4")] {
        let v = run_json(&[
            "texture",
            "--layout",
            layout,
            "--coverage",
            coverage,
            "--size",
            "160x128",
            "--diameter",
            "14",
            "--apertures",
            "45:1,90:1",
            "--spp",
            "9",
            "--theta-i",
            "50",
            "--theta-o",
            "30",
            "--phi-o",
            "160",
        ]);
        for key in ["mean_radiance", "model_radiance", "coverage", "histogram"] {
            assert!(!v[key].is_null(), "{key} missing in {v}");
        }
        let rel =
            (num(&v, "mean_radiance") - num(&v, "model_radiance")) / num(&v, "model_radiance");
        assert!(rel.abs() < 1e-3, "{layout}: {rel:.2e} {v}");
        let requested: f64 = coverage.parse().unwrap();
        let half_pit = 0.5 * PI * 49.0 / (160.0 * 128.0 / 30f64.to_radians().cos());
        assert!(
            (num(&v, "coverage") - requested).abs() <= half_pit,
            "{layout}: {v}"
        );
        // plane included by default: its share is about 1 − coverage
        let plane: f64 = v["histogram"]["plane"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .sum();
        assert!((plane - (1.0 - num(&v, "sampled_coverage"))).abs() < 1e-9);
    }
}

fn decoded(path: &Path) -> Vec<u8> {
    image::open(path).unwrap().into_bytes()
}

#[test]
fn textures_stream_in_bands_and_are_reproducible_by_seed() {
    let dir = tempfile::tempdir().unwrap();
    let make = |name: &str, extra: &[&str]| {
        let path = dir.path().join(name);
        pitted()
            .args(words("texture --size 120x90 --diameter 6:14 --theta-i 40"))
            .args(extra)
            .arg("-o")
            .arg(&path)
            .assert()
            .success();
        path
    };
    let fixed = ["--exposure", "0.4"];
    let a = make("a.png", &[&fixed[..], &["--tile-rows", "16"]].concat());
    let b = make("b.png", &[&fixed[..], &["--tile-rows", "1000"]].concat());
    let c = make("c.png", &[&fixed[..], &["--tile-rows", "7"]].concat());
    assert_eq!(decoded(&a), decoded(&b));
    assert_eq!(decoded(&a), decoded(&c));
    let again = make("again.png", &[&fixed[..], &["--tile-rows", "16"]].concat());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&again).unwrap());
    let other = make("other.png", &[&fixed[..], &["--seed", "2"]].concat());
    assert_ne!(decoded(&a), decoded(&other));
    // with "max" exposure the image is rendered twice (maximum first) and reaches white
    let max = make("max.png", &["--exposure", "max"]);
    assert_eq!(*decoded(&max).iter().max().unwrap(), 255);

    // OpenEXR, streamed in 16-row blocks (90 rows: the last block is short)
    let exr_path = make("t.exr", &["--tile-rows", "20"]);
    let image = exr::prelude::read_all_flat_layers_from_file(&exr_path).unwrap();
    let layer = &image.layer_data[0];
    assert_eq!(layer.size, exr::prelude::Vec2(120, 90));
    let y = match &layer.channel_data.list[0].sample_data {
        exr::prelude::FlatSamples::F32(v) => v.clone(),
        _ => panic!("not f32"),
    };
    let mean = y.iter().map(|&v| v as f64).sum::<f64>() / y.len() as f64;
    let v = run_json(&words("texture --size 120x90 --diameter 6:14 --theta-i 40"));
    assert!((mean - num(&v, "mean_radiance")).abs() < 1e-6, "{mean} {v}");
}

#[test]
fn paper_panels_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig13.png");
    let csv = dir.path().join("fig14.csv");
    pitted()
        .args(words("textons --grid paper --size 40 --gap 4 --bins 16"))
        .arg("-o")
        .arg(&out)
        .arg("--histograms-csv")
        .arg(&csv)
        .assert()
        .success();
    let (w, h) = (5 * 40 + 6 * 4, 3 * 40 + 4 * 4);
    let pictures = image::open(&out).unwrap().to_rgb8();
    assert_eq!(pictures.dimensions(), (w, h));
    let charts = image::open(dir.path().join("fig13-histograms.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(charts.dimensions(), (w, h));
    // each picture has its maximum as white; the two empty places of the top row are background
    let at = |row: u32, col: u32| (4 + col * 44, 4 + row * 44);
    for (row, col) in [(0, 0), (1, 3), (2, 4)] {
        let (x, y) = at(row, col);
        let brightest = (x..x + 40)
            .flat_map(|xx| (y..y + 40).map(move |yy| (xx, yy)))
            .map(|(xx, yy)| pictures.get_pixel(xx, yy).0[0])
            .max()
            .unwrap();
        assert_eq!(brightest, 255, "picture ({row}, {col})");
    }
    let (x, y) = at(0, 4);
    assert!(pictures.get_pixel(x + 20, y + 20).0[0] < 50);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 13 * 16);
    assert!(text.starts_with("row,column,alpha,beta,epsilon,radiance_lo"));
    // α = 60°, β = 60°, ε = 180°: only the narrow shadowed mode (one bin holds everything)
    let last: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .filter(|l| l.starts_with("2,4,"))
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(last.len(), 16);
    let full: Vec<&Vec<f64>> = last.iter().filter(|r| r[7] > 0.0).collect();
    assert_eq!(full.len(), 1);
    assert!((full[0][11] - 1.0).abs() < 1e-12, "{:?}", full[0]);
}

#[test]
fn histogram_csv_for_textons_and_texture_regions() {
    let text = output_of(
        pitted()
            .args(words("histogram --bins 20 --theta-i 30 --theta-o 30"))
            .args(["--phi-o", "180"]),
    );
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 20);
    let total: f64 = rows.iter().map(|r| r[2]).sum();
    assert!((total - 1.0).abs() < 1e-9);
    assert_eq!(
        rows.iter().map(|r| r[4]).sum::<f64>(),
        0.0,
        "plane excluded for textons"
    );
    // the shadowed mode is one bin
    assert_eq!(rows.iter().filter(|r| r[6] > 0.0).count(), 1);

    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("h.csv");
    let plot = dir.path().join("h.png");
    pitted()
        .args(words(
            "histogram --of texture --size 96x64 --region 48x32+10+20",
        ))
        .args(words("--range 0:0.5 --bins 10 -o"))
        .arg(&csv)
        .arg("--plot")
        .arg(&plot)
        .assert()
        .success()
        .stdout("");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 11);
    assert!(text.lines().nth(10).unwrap().starts_with("0.45"));
    assert_eq!(
        image::open(&plot).unwrap().to_rgb8().dimensions(),
        (480, 240)
    );
}

#[test]
fn bad_input_fails_with_one_line() {
    // an unwritable destination leaves nothing behind
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/dir/t.png");
    check_errors(
        &[("missing", missing.to_str().unwrap())],
        &[
            ("texton --aperture 0 --stats", 1, "aperture"),
            ("texton --spp 10 --stats", 1, "perfect square"),
            ("texton --albedo 1.2 --stats", 1, "albedo"),
            ("texton --albedo 0.5,0.5 --stats", 1, "--albedo"),
            ("texton --theta-o 95 --stats", 1, "theta_o"),
            ("texton --size 0x5 --stats", 1, "--size"),
            ("texton", 1, "nothing to do"),
            ("texton -o t.jpg", 1, ".png or .exr"),
            ("texton --exposure bright --stats", 1, "--exposure"),
            ("texton --margin -1 --stats", 1, "margin"),
            ("texture --coverage 0.62 --stats", 1, "reached"),
            ("texture --layout hex --coverage 0.95 --stats", 1, "reached"),
            ("texture --diameter lognormal:5 --stats", 1, "--diameter"),
            ("texture --diameter 400 --stats", 1, "diameter"),
            ("texture --bins 0 --stats", 1, "histogram bins"),
            ("texture --range 1:0 --stats", 1, "histogram range"),
            (
                "texture --albedo-spectrum 500:2 --stats",
                1,
                "albedo spectrum",
            ),
            ("textons -o x.exr", 1, ".png"),
            (
                "histogram --of texture --size 32x32 --region 40x8+0+0",
                1,
                "region",
            ),
            (
                "texture --size 32 --diameter 8 -o {missing}",
                1,
                "cannot create",
            ),
        ],
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

//! Textons, histograms, layouts and textures checked against independent references: the exact BRDF
//! of the core (`pit_brdf`, `Exact`), brute-force geometry, mirror symmetry, and seeds.

use pitted::brdf::pit_brdf;
use pitted::imaging::{
    render_texton, texton_histogram, texture_domain, Albedo, DiameterDistribution, HistogramSpec,
    Layout, LayoutKind, LayoutSpec, PixelClass, PixelRect, PlacedPit, Projection,
    RadianceHistogram, Scene, SpectralAlbedo, Texton, TextonSettings, TextureRenderer,
    TextureSettings,
};
use pitted::{ApertureDistribution, Brdf, Direction, Effects, Exact, Pit, Surface};
use std::f64::consts::{FRAC_PI_2, PI};

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn scene(ti: f64, pi: f64, to: f64, po: f64, albedo: Albedo) -> Scene {
    Scene::new(
        Direction::new(deg(ti), deg(pi)).unwrap(),
        Direction::new(deg(to), deg(po)).unwrap(),
        albedo,
    )
}

/// `(Ψ, ρ, θi, φi, θo, φo)` in degrees: the MATH.md §4 table, degenerate configurations (i = e,
/// normal incidence on the hemisphere, grazing view), and shallow pits.
const GEOMETRIES: [(f64, f64, f64, f64, f64, f64); 10] = [
    (90.0, 0.8, 0.0, 0.0, 0.0, 0.0),
    (90.0, 0.8, 30.0, 0.0, 20.0, 0.0),
    (90.0, 0.8, 30.0, 0.0, 20.0, 180.0),
    (90.0, 0.8, 60.0, 0.0, 70.0, 0.0),
    (60.0, 0.9, 45.0, 10.0, 30.0, 100.0),
    (30.0, 1.0, 50.0, 0.0, 50.0, 30.0),
    (70.0, 0.5, 40.0, 25.0, 40.0, 25.0),
    (90.0, 1.0, 0.0, 0.0, 60.0, 45.0),
    (45.0, 0.7, 75.0, 0.0, 80.0, 200.0),
    (10.0, 0.9, 20.0, 0.0, 35.0, 150.0),
];

fn texton(g: (f64, f64, f64, f64, f64, f64), settings: &TextonSettings) -> (Texton, f64, Pit) {
    let (psi, rho, ti, pi, to, po) = g;
    let s = scene(ti, pi, to, po, Albedo::Grey(rho));
    let pit = Pit::new(rho, deg(psi)).unwrap();
    let t = render_texton(deg(psi), &s, settings).unwrap();
    (t, s.incident.cos_theta(), pit)
}

fn pit_radiance(pit: &Pit, g: (f64, f64, f64, f64, f64, f64)) -> (f64, f64) {
    let (_, _, ti, pi, to, po) = g;
    let i = Direction::new(deg(ti), deg(pi)).unwrap();
    let e = Direction::new(deg(to), deg(po)).unwrap();
    let f = pit_brdf(pit, &i, &e, Effects::default());
    (f.single * i.cos_theta(), f.multiple * i.cos_theta())
}

#[test]
fn texton_orifice_mean_is_pit_brdf_times_cos_theta_i_at_default_resolution() {
    for g in GEOMETRIES {
        let (t, _, pit) = texton(g, &TextonSettings::default());
        let (single, multiple) = pit_radiance(&pit, g);
        let exact = single + multiple;
        let mean = t.orifice_mean_radiance().unwrap()[0];
        let rel = (mean - exact).abs() / exact;
        assert!(
            rel <= 1e-3,
            "{g:?}: texton {mean} vs exact {exact} (rel {rel:.2e})"
        );
        // the parts: the multiple part is the same constant on every cavity sample
        let (s, m) = t.orifice_mean_parts().unwrap();
        assert!(
            (m[0] - multiple).abs() <= 1e-12 * multiple.max(1e-300),
            "{g:?}"
        );
        assert!(
            (s[0] - single).abs() <= 1e-3 * exact,
            "{g:?}: {} vs {single}",
            s[0]
        );
    }
}

#[test]
fn texton_mean_converges_with_resolution() {
    let rms = |width: usize| {
        let settings = TextonSettings {
            width,
            height: width,
            samples_per_pixel: 4,
            ..TextonSettings::default()
        };
        let sum: f64 = GEOMETRIES
            .iter()
            .map(|&g| {
                let (t, _, pit) = texton(g, &settings);
                let (s, m) = pit_radiance(&pit, g);
                let rel = (t.orifice_mean_radiance().unwrap()[0] - (s + m)) / (s + m);
                rel * rel
            })
            .sum();
        (sum / GEOMETRIES.len() as f64).sqrt()
    };
    let errors: Vec<f64> = [32, 128, 512].iter().map(|&w| rms(w)).collect();
    assert!(errors[1] < errors[0] && errors[2] < errors[1], "{errors:?}");
    // at least first order in the pixel size: 16× the resolution, 16× smaller errors
    assert!(errors[2] < errors[0] / 16.0, "{errors:?}");
    assert!(errors[2] < 2e-4, "{errors:?}");
}

#[test]
fn jittered_texton_agrees_with_centred() {
    let g = GEOMETRIES[4];
    let centred = texton(g, &TextonSettings::default()).0;
    let jittered = texton(
        g,
        &TextonSettings {
            jitter_seed: Some(7),
            ..TextonSettings::default()
        },
    )
    .0;
    let (a, b) = (
        centred.orifice_mean_radiance().unwrap()[0],
        jittered.orifice_mean_radiance().unwrap()[0],
    );
    assert!((a - b).abs() < 5e-4 * a, "{a} vs {b}");
    assert_ne!(centred.radiance(), jittered.radiance());
}

#[test]
fn texton_image_mean_is_the_surface_model_for_its_coverage() {
    // the image is a surface whose coverage is the orifice's share of the image
    for g in [GEOMETRIES[2], GEOMETRIES[5], GEOMETRIES[8]] {
        let (psi, rho, ti, pi, to, po) = g;
        let (t, _, _) = texton(g, &TextonSettings::default());
        let surface = Surface::new(
            rho,
            t.orifice_fraction(),
            ApertureDistribution::Single(deg(psi)),
        )
        .unwrap();
        let i = Direction::new(deg(ti), deg(pi)).unwrap();
        let e = Direction::new(deg(to), deg(po)).unwrap();
        let model = Exact::new(surface).eval(&i, &e).total * i.cos_theta();
        let mean = t.mean_radiance()[0];
        assert!(
            (mean - model).abs() < 1e-3 * model,
            "{g:?}: {mean} vs {model}"
        );
        // the exact orifice fraction: π sin²Ψ cos θo over the image area
        let w = 2.0 * deg(psi).sin() * 1.25;
        let expected = PI * deg(psi).sin().powi(2) * deg(to).cos() / (w * w);
        assert!((t.orifice_fraction() - expected).abs() < 1e-12);
        assert!((t.sampled_orifice_fraction() - expected).abs() < 2e-3 * expected);
    }
}

#[test]
fn normal_incidence_texton_is_a_light_disc_with_a_dark_rim() {
    let (t, _, _) = texton((90.0, 1.0, 0.0, 0.0, 0.0, 0.0), &TextonSettings::default());
    let (w, h) = (t.width(), t.height());
    let plane = t.plane_radiance()[0];
    let centre = t.pixel(w / 2, h / 2)[0] as f64;
    // orifice radius is w/2.5 pixels: the pixel just inside the rim
    let rim = t.pixel(w / 2 + (w as f64 / 2.5) as usize - 2, h / 2)[0] as f64;
    assert!(
        centre > plane && plane > rim,
        "centre {centre} plane {plane} rim {rim}"
    );
    assert_eq!(t.pixel_class(w / 2, h / 2), PixelClass::LitCavity);
    assert_eq!(t.pixel_class(1, 1), PixelClass::Plane);
    // towards the rim the direct light fades to the interreflected ρ/π H_diff = 1/(2π) for ρ = 1
    let diffuse = 1.0 / (2.0 * PI);
    assert!(rim > diffuse && rim < diffuse + 0.1, "{rim}");
    let min = t.radiance().iter().fold(f32::MAX, |m, &v| m.min(v)) as f64;
    assert!(min >= diffuse * (1.0 - 1e-6), "{min}");
    assert_eq!(t.class_samples()[2], 0, "no shadow at normal incidence");
}

#[test]
fn oblique_incidence_gives_a_dipole_and_forward_grazing_a_grey_blob() {
    // α = β = 30°, forward: the shadowed far wall (top of the image) and the lit near wall
    let (t, _, pit) = texton(
        (90.0, 1.0, 30.0, 0.0, 30.0, 180.0),
        &TextonSettings::default(),
    );
    let (w, h) = (t.width(), t.height());
    let top = t.pixel(w / 2, h / 2 - h / 5)[0] as f64;
    let bottom = t.pixel(w / 2, h / 2 + h / 6)[0] as f64;
    assert_eq!(
        t.pixel_class(w / 2, h / 2 - h / 5),
        PixelClass::ShadowedCavity
    );
    assert_eq!(t.pixel_class(w / 2, h / 2 + h / 6), PixelClass::LitCavity);
    assert!(bottom > 2.0 * top, "{bottom} vs {top}");
    // the shadowed part shows exactly the diffuse radiance (ρ/π) H_diff
    let diffuse = 1.0 / PI * pit.diffuse_irradiance(deg(30.0).cos());
    assert!((top - diffuse).abs() < 1e-6, "{top} vs {diffuse}");

    // α = β = 60°, forward: nothing directly lit is visible, a uniform grey blob
    let (t, cos_i, pit) = texton(
        (90.0, 1.0, 60.0, 0.0, 60.0, 180.0),
        &TextonSettings::default(),
    );
    let c = t.class_samples();
    assert_eq!(c[1], 0, "lit samples seen: {c:?}");
    let diffuse = 1.0 / PI * pit.diffuse_irradiance(cos_i);
    let mean = t.orifice_mean_radiance().unwrap()[0];
    assert!((mean - diffuse).abs() < 1e-12 && diffuse < t.plane_radiance()[0]);
}

/// The horizontal mirror image of a texton's radiance.
fn mirrored(t: &Texton) -> Vec<f32> {
    let (w, h, nc) = (t.width(), t.height(), t.channels());
    let mut out = vec![0f32; w * h * nc];
    for y in 0..h {
        for x in 0..w {
            for c in 0..nc {
                out[(y * w + x) * nc + c] = t.radiance()[(y * w + (w - 1 - x)) * nc + c];
            }
        }
    }
    out
}

fn max_difference(a: &[f32], b: &[f32]) -> (f32, usize) {
    let mut worst = 0f32;
    let mut count = 0;
    for (x, y) in a.iter().zip(b) {
        let d = (x - y).abs();
        worst = worst.max(d);
        if d > 1e-5 {
            count += 1;
        }
    }
    (worst, count)
}

#[test]
fn mirror_geometries_give_mirrored_textons() {
    let settings = TextonSettings {
        width: 128,
        height: 96,
        ..TextonSettings::default()
    };
    for (ti, pi, to, po) in [(40.0, 35.0, 50.0, -70.0), (60.0, 100.0, 20.0, 10.0)] {
        let a = render_texton(
            deg(75.0),
            &scene(ti, pi, to, po, Albedo::Grey(0.7)),
            &settings,
        )
        .unwrap();
        let b = render_texton(
            deg(75.0),
            &scene(ti, -pi, to, -po, Albedo::Grey(0.7)),
            &settings,
        )
        .unwrap();
        let (worst, count) = max_difference(&mirrored(&a), b.radiance());
        // only samples on the shadow edge may fall either way by rounding
        assert!(count <= 2 && worst < 0.02, "{worst} at {count} pixels");
        // and the image is not itself symmetric (the test can fail)
        let (_, asym) = max_difference(&mirrored(&a), a.radiance());
        assert!(asym > 100, "{asym}");
    }
    // the plane of incidence is a mirror plane: such textons are symmetric themselves
    let t = render_texton(
        deg(90.0),
        &scene(30.0, 0.0, 30.0, 180.0, Albedo::Grey(1.0)),
        &settings,
    )
    .unwrap();
    let (_, count) = max_difference(&mirrored(&t), t.radiance());
    assert!(count <= 2, "{count}");
}

#[test]
fn colour_texton_channels_are_grey_textons_of_the_channel_albedos() {
    let settings = TextonSettings {
        width: 64,
        height: 64,
        ..TextonSettings::default()
    };
    let rgb = [0.9, 0.5, 0.1];
    let colour = render_texton(
        deg(80.0),
        &scene(35.0, 0.0, 25.0, 120.0, Albedo::Rgb(rgb)),
        &settings,
    )
    .unwrap();
    assert_eq!(colour.channels(), 3);
    for (c, &rho) in rgb.iter().enumerate() {
        let grey = render_texton(
            deg(80.0),
            &scene(35.0, 0.0, 25.0, 120.0, Albedo::Grey(rho)),
            &settings,
        )
        .unwrap();
        for (k, &v) in grey.radiance().iter().enumerate() {
            assert!((colour.radiance()[3 * k + c] - v).abs() < 1e-6);
        }
    }
    // a flat spectrum renders exactly as grey
    let flat = Albedo::Spectral(SpectralAlbedo::new(vec![(400.0, 0.6), (700.0, 0.6)]).unwrap());
    let spectral =
        render_texton(deg(80.0), &scene(35.0, 0.0, 25.0, 120.0, flat), &settings).unwrap();
    let grey = render_texton(
        deg(80.0),
        &scene(35.0, 0.0, 25.0, 120.0, Albedo::Grey(0.6)),
        &settings,
    )
    .unwrap();
    for (k, &v) in grey.radiance().iter().enumerate() {
        for c in 0..3 {
            assert!((spectral.radiance()[3 * k + c] - v).abs() < 2e-6, "{k} {c}");
        }
    }
}

#[test]
fn pits_boost_high_albedos() {
    // paper fig. 7 discussion: interreflection makes pits relatively brighter for high albedos, so a
    // pitted surface is more saturated than the flat material
    let rgb = [0.9, 0.5, 0.1];
    let t = render_texton(
        deg(90.0),
        &scene(30.0, 0.0, 20.0, 0.0, Albedo::Rgb(rgb)),
        &TextonSettings::default(),
    )
    .unwrap();
    let mean = t.orifice_mean_radiance().unwrap();
    let plane = t.plane_radiance();
    let ratio: Vec<f64> = (0..3).map(|c| mean[c] / plane[c]).collect();
    assert!(ratio[0] > ratio[1] && ratio[1] > ratio[2], "{ratio:?}");
    // a reddish spectrum comes out red in linear sRGB
    let red = SpectralAlbedo::new(vec![(450.0, 0.05), (550.0, 0.2), (650.0, 0.9)]).unwrap();
    let c = red.linear_srgb();
    assert!(c[0] > 2.0 * c[1] && c[1] > c[2], "{c:?}");
}

#[test]
fn texton_histogram_modes() {
    let settings = TextonSettings {
        width: 128,
        height: 128,
        ..TextonSettings::default()
    };
    // dipole: a narrow shadowed mode at the diffuse radiance, a broad lit mode above it
    let s = scene(30.0, 0.0, 30.0, 180.0, Albedo::Grey(1.0));
    let spec = HistogramSpec {
        bins: 50,
        range: None,
        include_plane: false,
    };
    let h = texton_histogram(FRAC_PI_2, &s, &settings, &spec).unwrap();
    let total: f64 = h.fractions().iter().sum();
    assert!((total - 1.0).abs() < 1e-12);
    assert!(h.excluded_plane_samples() > 0);
    let diffuse = Pit::hemispherical(1.0)
        .unwrap()
        .diffuse_irradiance(deg(30.0).cos())
        / PI;
    let shadow_bin = h.mode_bin(PixelClass::ShadowedCavity).unwrap();
    let (lo, hi) = h.bin_edges(shadow_bin);
    assert!(lo <= diffuse && diffuse <= hi);
    let shadowed_share = h.class_share(PixelClass::ShadowedCavity);
    assert!(
        (h.class_fractions(shadow_bin)[2] - shadowed_share).abs() < 1e-12,
        "one bin"
    );
    assert!(
        shadowed_share > 0.2 && shadowed_share < 0.8,
        "{shadowed_share}"
    );
    // lit samples all lie at or above the diffuse radiance, spread over many bins
    let lit_bins = (0..h.bins()).filter(|&k| h.counts(k)[1] > 0).count();
    assert!(lit_bins > 20, "{lit_bins}");
    for k in 0..shadow_bin {
        assert_eq!(h.counts(k)[1], 0);
    }
    // automatic range: [0, the largest cavity sample]
    assert_eq!(h.range().0, 0.0);
    assert!(h.out_of_range() == ([0; 3], [0; 3]));

    // with the plane: a spike at ρ/π cos θi holding the plane's share
    let with_plane = texton_histogram(
        FRAC_PI_2,
        &s,
        &settings,
        &HistogramSpec {
            include_plane: true,
            ..spec
        },
    )
    .unwrap();
    let plane = deg(30.0).cos() / PI;
    let k = with_plane.mode_bin(PixelClass::Plane).unwrap();
    let (lo, hi) = with_plane.bin_edges(k);
    assert!(lo <= plane && plane <= hi);
    let t = render_texton(FRAC_PI_2, &s, &settings).unwrap();
    let plane_share = with_plane.class_share(PixelClass::Plane);
    assert!((plane_share - (1.0 - t.sampled_orifice_fraction())).abs() < 1e-12);
}

#[test]
fn histogram_bins_and_validation() {
    let mut h = RadianceHistogram::new(4, 0.0, 1.0, true).unwrap();
    h.add(0.0, PixelClass::Plane);
    h.add(1.0, PixelClass::LitCavity); // the last bin is closed
    h.add(0.3, PixelClass::ShadowedCavity);
    h.add(1.5, PixelClass::LitCavity);
    h.add(-0.1, PixelClass::LitCavity);
    h.add(f64::NAN, PixelClass::LitCavity);
    assert_eq!(h.counts(0), [1, 0, 0]);
    assert_eq!(h.counts(1), [0, 0, 1]);
    assert_eq!(h.counts(3), [0, 1, 0]);
    assert_eq!(h.out_of_range(), ([0, 2, 0], [0, 1, 0]));
    assert_eq!(h.total(), 6);
    assert!((h.fraction(0) - 1.0 / 6.0).abs() < 1e-15);
    let mut other = RadianceHistogram::new(4, 0.0, 1.0, true).unwrap();
    other.add(0.6, PixelClass::LitCavity);
    h.merge(&other).unwrap();
    assert_eq!(h.counts(2), [0, 1, 0]);
    let mismatched = RadianceHistogram::new(5, 0.0, 1.0, true).unwrap();
    assert!(h.merge(&mismatched).is_err());
    let mut no_plane = RadianceHistogram::new(4, 0.0, 1.0, false).unwrap();
    no_plane.add(0.5, PixelClass::Plane);
    assert_eq!(
        (no_plane.total(), no_plane.excluded_plane_samples()),
        (0, 1)
    );
    for (bins, lo, hi) in [(0, 0.0, 1.0), (4, 1.0, 1.0), (4, 0.0, f64::NAN)] {
        let e = RadianceHistogram::new(bins, lo, hi, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("histogram"), "{e}");
    }
}

#[test]
fn parameters_are_validated_with_named_errors() {
    let s = scene(30.0, 0.0, 20.0, 0.0, Albedo::Grey(0.8));
    let check = |settings: TextonSettings, aperture: f64, scene: &Scene, needle: &str| {
        let e = render_texton(aperture, scene, &settings)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{e} lacks {needle}");
    };
    let d = TextonSettings::default;
    check(
        TextonSettings {
            samples_per_pixel: 10,
            ..d()
        },
        1.0,
        &s,
        "perfect square",
    );
    check(TextonSettings { width: 0, ..d() }, 1.0, &s, "texton width");
    check(
        TextonSettings {
            height: 9000,
            ..d()
        },
        1.0,
        &s,
        "texton height",
    );
    check(
        TextonSettings {
            margin: -1.0,
            ..d()
        },
        1.0,
        &s,
        "margin",
    );
    check(d(), 0.0, &s, "aperture");
    check(d(), 2.0, &s, "aperture");
    check(
        d(),
        1.0,
        &scene(30.0, 0.0, 90.0, 0.0, Albedo::Grey(0.5)),
        "theta_o",
    );
    check(
        d(),
        1.0,
        &scene(30.0, 0.0, 20.0, 0.0, Albedo::Grey(1.5)),
        "albedo",
    );
    check(
        d(),
        1.0,
        &scene(30.0, 0.0, 20.0, 0.0, Albedo::Rgb([0.5, -0.1, 0.5])),
        "albedo (green)",
    );
    // grazing views work in the plane projection
    let plane = TextonSettings {
        projection: Projection::Plane,
        width: 32,
        height: 32,
        ..d()
    };
    let t = render_texton(
        1.0,
        &scene(30.0, 0.0, 90.0, 180.0, Albedo::Grey(0.5)),
        &plane,
    )
    .unwrap();
    assert!(t.mean_radiance()[0].is_finite());
    assert!(SpectralAlbedo::new(vec![(500.0, 0.5), (400.0, 0.5)]).is_err());
    assert!(SpectralAlbedo::new(vec![]).is_err());
    assert!(SpectralAlbedo::new(vec![(500.0, 1.5)])
        .unwrap_err()
        .to_string()
        .contains("500"));
}

fn spec(kind: LayoutKind, coverage: f64, diameters: DiameterDistribution, seed: u64) -> LayoutSpec {
    LayoutSpec {
        kind,
        width: 400.0,
        height: 300.0,
        coverage,
        diameters,
        apertures: ApertureDistribution::Single(FRAC_PI_2),
        seed,
    }
}

/// Brute-force check that no two pits overlap on the torus; returns nearest-neighbour distances
/// (centre to centre, in units of the mean of the two diameters).
fn check_no_overlap(layout: &Layout) -> Vec<f64> {
    let p = layout.pits();
    let (w, h) = (layout.width(), layout.height());
    let mut nearest = vec![f64::INFINITY; p.len()];
    for a in 0..p.len() {
        assert!(p[a].x >= 0.0 && p[a].x < w && p[a].y >= 0.0 && p[a].y < h);
        for b in 0..a {
            let mut dx = (p[a].x - p[b].x).abs();
            let mut dy = (p[a].y - p[b].y).abs();
            dx = dx.min(w - dx);
            dy = dy.min(h - dy);
            let d = (dx * dx + dy * dy).sqrt() / (0.5 * (p[a].diameter + p[b].diameter));
            assert!(d >= 1.0 - 1e-9, "pits {a} and {b} overlap ({d})");
            nearest[a] = nearest[a].min(d);
            nearest[b] = nearest[b].min(d);
        }
    }
    nearest
}

fn coefficient_of_variation(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    var.sqrt() / mean
}

#[test]
fn every_layout_reaches_the_requested_coverage_without_overlap() {
    let distributions = [
        DiameterDistribution::Fixed(12.0),
        DiameterDistribution::Uniform {
            min: 6.0,
            max: 18.0,
        },
        DiameterDistribution::LogNormal {
            median: 10.0,
            sigma: 0.3,
        },
    ];
    // the largest coverage each layout is asked for with fixed, uniform and log-normal diameters:
    // a lattice must be spaced for the largest pit, Poisson-disk pits keep their distance
    let limits = [
        (LayoutKind::RandomSequentialAdsorption, [0.5, 0.5, 0.5]),
        (LayoutKind::Hexagonal, [0.8, 0.4, 0.15]),
        (LayoutKind::PoissonDisk, [0.45, 0.4, 0.35]),
    ];
    for (kind, max) in limits {
        for (d, &max) in distributions.iter().zip(&max) {
            for coverage in [0.1, 0.5 * max, max] {
                let layout = Layout::generate(&spec(kind, coverage, d.clone(), 5)).unwrap();
                let (lo, hi) = d.bounds();
                let half_pit = 0.5 * PI / 4.0 * hi * hi / (400.0 * 300.0);
                let reached = layout.coverage();
                assert!(
                    (reached - coverage).abs() <= half_pit + 1e-12,
                    "{kind:?} {d:?} {coverage}: reached {reached}"
                );
                check_no_overlap(&layout);
                assert!(layout
                    .pits()
                    .iter()
                    .all(|p| p.diameter >= lo - 1e-12 && p.diameter <= hi + 1e-12));
            }
        }
    }
    // hexagonal packing goes far beyond random sequential adsorption's jamming
    let hex = Layout::generate(&spec(
        LayoutKind::Hexagonal,
        0.85,
        DiameterDistribution::Fixed(12.0),
        1,
    ))
    .unwrap();
    assert!((hex.coverage() - 0.85).abs() < 0.002);
    check_no_overlap(&hex);
}

#[test]
fn layouts_differ_in_regularity() {
    let cv = |kind| {
        let l = Layout::generate(&spec(kind, 0.4, DiameterDistribution::Fixed(10.0), 3)).unwrap();
        coefficient_of_variation(&check_no_overlap(&l))
    };
    let (rsa, hex, poisson) = (
        cv(LayoutKind::RandomSequentialAdsorption),
        cv(LayoutKind::Hexagonal),
        cv(LayoutKind::PoissonDisk),
    );
    // the lattice has one nearest-neighbour distance (up to vacancies and the fit to the patch),
    // blue noise a narrow spread, RSA a broad one
    assert!(
        hex < 0.05 && hex < poisson && poisson < rsa,
        "{hex} {poisson} {rsa}"
    );
}

#[test]
fn unreachable_coverage_is_an_error_stating_the_coverage_reached() {
    for (kind, coverage) in [
        (LayoutKind::RandomSequentialAdsorption, 0.62),
        (LayoutKind::Hexagonal, 0.95),
        (LayoutKind::PoissonDisk, 0.8),
    ] {
        let s = LayoutSpec {
            width: 120.0,
            height: 120.0,
            ..spec(kind, coverage, DiameterDistribution::Fixed(10.0), 2)
        };
        let e = Layout::generate(&s).unwrap_err().to_string();
        assert!(e.contains("coverage") && e.contains("reached"), "{e}");
        let reached: f64 = e
            .split("it reached ")
            .nth(1)
            .and_then(|r| r.split([' ', ')']).next())
            .and_then(|r| r.parse().ok())
            .unwrap_or_else(|| panic!("no number in {e}"));
        assert!(reached < coverage && reached > 0.3, "{e}");
    }
    let bad = |s: LayoutSpec, needle: &str| {
        let e = Layout::generate(&s).unwrap_err().to_string();
        assert!(e.contains(needle), "{e} lacks {needle}");
    };
    let base = || {
        spec(
            LayoutKind::RandomSequentialAdsorption,
            0.3,
            DiameterDistribution::Fixed(10.0),
            1,
        )
    };
    bad(
        LayoutSpec {
            coverage: 1.0,
            ..base()
        },
        "coverage",
    );
    bad(
        LayoutSpec {
            coverage: -0.1,
            ..base()
        },
        "coverage",
    );
    bad(
        LayoutSpec {
            width: 0.0,
            ..base()
        },
        "layout width",
    );
    bad(
        LayoutSpec {
            diameters: DiameterDistribution::Fixed(-1.0),
            ..base()
        },
        "diameter",
    );
    bad(
        LayoutSpec {
            diameters: DiameterDistribution::Fixed(200.0),
            ..base()
        },
        "diameter",
    );
    bad(
        LayoutSpec {
            diameters: DiameterDistribution::Uniform { min: 5.0, max: 4.0 },
            ..base()
        },
        "diameter range",
    );
    bad(
        LayoutSpec {
            diameters: DiameterDistribution::LogNormal {
                median: 5.0,
                sigma: 3.0,
            },
            ..base()
        },
        "sigma",
    );
    bad(
        LayoutSpec {
            apertures: ApertureDistribution::Single(2.0),
            ..base()
        },
        "aperture",
    );
    bad(
        LayoutSpec {
            diameters: DiameterDistribution::Fixed(0.001),
            ..base()
        },
        "pits",
    );
}

#[test]
fn layouts_are_reproducible_by_seed() {
    for kind in [
        LayoutKind::RandomSequentialAdsorption,
        LayoutKind::Hexagonal,
        LayoutKind::PoissonDisk,
    ] {
        let mut s = spec(
            kind,
            0.4,
            DiameterDistribution::Uniform {
                min: 8.0,
                max: 14.0,
            },
            11,
        );
        s.apertures = ApertureDistribution::Uniform {
            min: deg(30.0),
            max: deg(90.0),
            nodes: 8,
        };
        let a = Layout::generate(&s).unwrap();
        let b = Layout::generate(&s).unwrap();
        assert_eq!(a, b);
        s.seed = 12;
        let c = Layout::generate(&s).unwrap();
        assert_ne!(a.pits(), c.pits());
    }
}

#[test]
fn apertures_are_drawn_by_the_distribution() {
    let mut s = spec(
        LayoutKind::RandomSequentialAdsorption,
        0.45,
        DiameterDistribution::Fixed(6.0),
        4,
    );
    s.apertures = ApertureDistribution::Weighted(vec![(deg(30.0), 1.0), (deg(90.0), 3.0)]);
    let l = Layout::generate(&s).unwrap();
    let w = l.aperture_weights();
    assert_eq!(w.len(), 2);
    assert!(
        (w[0].1 - 0.25).abs() < 0.05 && (w[1].1 - 0.75).abs() < 0.05,
        "{w:?}"
    );
    s.apertures = ApertureDistribution::Uniform {
        min: deg(20.0),
        max: deg(80.0),
        nodes: 4,
    };
    let l = Layout::generate(&s).unwrap();
    let w = l.aperture_weights();
    assert!(w.len() > 100 && w.len() <= 256, "{}", w.len());
    let mean: f64 = w.iter().map(|(a, p)| a * p).sum();
    assert!((mean - deg(50.0)).abs() < deg(2.0), "{}", mean.to_degrees());
    assert!(w.iter().all(|(a, _)| *a > deg(20.0) && *a < deg(80.0)));
}

#[test]
fn from_pits_validates_and_mirrors() {
    let pit = |x, y, d| PlacedPit {
        x,
        y,
        diameter: d,
        aperture: 1.0,
    };
    // overlap across the periodic edge
    let e = Layout::from_pits(
        100.0,
        100.0,
        vec![pit(2.0, 50.0, 10.0), pit(97.0, 50.0, 10.0)],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("overlap"), "{e}");
    let l = Layout::from_pits(
        100.0,
        100.0,
        vec![pit(5.0, 50.0, 10.0), pit(95.0, 50.0, 10.0)],
    )
    .unwrap();
    assert!((l.coverage() - 2.0 * PI * 25.0 / 1e4).abs() < 1e-15);
    let m = l.mirrored();
    assert!((m.pits()[0].x - 95.0).abs() < 1e-12 && (m.pits()[1].x - 5.0).abs() < 1e-12);
    assert!(Layout::from_pits(100.0, 100.0, vec![pit(5.0, 5.0, 0.0)]).is_err());
    // wrapped centres
    let l = Layout::from_pits(100.0, 100.0, vec![pit(-5.0, 250.0, 10.0)]).unwrap();
    assert_eq!((l.pits()[0].x, l.pits()[0].y), (95.0, 50.0));
}

fn textured(
    kind: LayoutKind,
    coverage: f64,
    diameters: DiameterDistribution,
    apertures: ApertureDistribution,
    scene: &Scene,
    settings: &TextureSettings,
    seed: u64,
) -> (Layout, TextureRenderer) {
    let (w, h) = texture_domain(
        settings.width,
        settings.height,
        settings.projection,
        &scene.exitant,
    )
    .unwrap();
    let layout = Layout::generate(&LayoutSpec {
        kind,
        width: w,
        height: h,
        coverage,
        diameters,
        apertures,
        seed,
    })
    .unwrap();
    let r = TextureRenderer::new(&layout, scene, settings).unwrap();
    (layout, r)
}

#[test]
fn texture_mean_is_the_surface_brdf_times_cos_theta_i() {
    let mix =
        ApertureDistribution::Weighted(vec![(deg(30.0), 1.0), (deg(60.0), 1.0), (deg(90.0), 2.0)]);
    let cases = [
        (
            LayoutKind::RandomSequentialAdsorption,
            0.5,
            (45.0, 0.0, 30.0, 180.0),
            Projection::View,
        ),
        (
            LayoutKind::Hexagonal,
            0.45,
            (30.0, 0.0, 50.0, 40.0),
            Projection::View,
        ),
        (
            LayoutKind::PoissonDisk,
            0.4,
            (60.0, 20.0, 10.0, 0.0),
            Projection::Plane,
        ),
    ];
    for (kind, coverage, (ti, pi, to, po), projection) in cases {
        let s = scene(ti, pi, to, po, Albedo::Grey(0.8));
        let settings = TextureSettings {
            width: 192,
            height: 160,
            samples_per_pixel: 16,
            projection,
            jitter_seed: Some(3),
        };
        let (layout, r) = textured(
            kind,
            coverage,
            DiameterDistribution::Uniform {
                min: 10.0,
                max: 20.0,
            },
            mix.clone(),
            &s,
            &settings,
            9,
        );
        let band = r.render().unwrap();
        let mean = band.stats.mean_radiance(1)[0];
        // the model, computed here independently from the realised pits
        let surface = layout.surface(0.8).unwrap();
        let model =
            Exact::new(surface).eval(&s.incident, &s.exitant).total * s.incident.cos_theta();
        assert!((model - r.model_radiance()[0]).abs() < 1e-14);
        let rel = (mean - model) / model;
        assert!(
            rel.abs() < 1e-3,
            "{kind:?}: mean {mean} vs model {model} ({rel:.2e})"
        );
        // the mean of the pixel values is the mean of the samples
        let pixels: f64 =
            band.radiance.iter().map(|&v| v as f64).sum::<f64>() / band.radiance.len() as f64;
        assert!((pixels - mean).abs() < 1e-6 * mean);
        // the image shows the coverage it was laid out with
        assert!((band.stats.cavity_fraction() - layout.coverage()).abs() < 2e-3);
    }
}

#[test]
fn colour_texture_mean_matches_the_model_per_channel() {
    let s = scene(40.0, 0.0, 20.0, 90.0, Albedo::Rgb([0.95, 0.6, 0.2]));
    let settings = TextureSettings {
        width: 128,
        height: 128,
        samples_per_pixel: 9,
        ..TextureSettings::default()
    };
    let (_, r) = textured(
        LayoutKind::RandomSequentialAdsorption,
        0.45,
        DiameterDistribution::Fixed(14.0),
        ApertureDistribution::Single(deg(80.0)),
        &s,
        &settings,
        2,
    );
    let band = r.render().unwrap();
    let mean = band.stats.mean_radiance(3);
    let model = r.model_radiance();
    for c in 0..3 {
        assert!(
            (mean[c] - model[c]).abs() < 1e-3 * model[c],
            "{c}: {mean:?} vs {model:?}"
        );
    }
    // pits boost the high albedo more than the low one
    let plane = r.plane_radiance();
    assert!(model[0] / plane[0] > model[2] / plane[2]);
}

#[test]
fn texture_does_not_depend_on_bands_windows_or_threads() {
    let s = scene(50.0, 0.0, 35.0, 150.0, Albedo::Grey(0.9));
    let settings = TextureSettings {
        width: 96,
        height: 80,
        ..TextureSettings::default()
    };
    let (_, r) = textured(
        LayoutKind::PoissonDisk,
        0.35,
        DiameterDistribution::LogNormal {
            median: 9.0,
            sigma: 0.25,
        },
        ApertureDistribution::Single(FRAC_PI_2),
        &s,
        &settings,
        1,
    );
    let full = r.render().unwrap();
    let mut banded = Vec::new();
    let mut y = 0;
    while y < 80 {
        let rows = 7.min(80 - y);
        banded.extend(r.render_band(y, rows, None).unwrap().radiance);
        y += rows;
    }
    assert_eq!(full.radiance, banded);
    let win = r
        .render_window(PixelRect::new(10, 20, 30, 17), None)
        .unwrap();
    for yy in 0..17 {
        for xx in 0..30 {
            assert_eq!(
                win.radiance[yy * 30 + xx],
                full.radiance[(20 + yy) * 96 + 10 + xx]
            );
        }
    }
    assert!(r.render_window(PixelRect::new(90, 0, 10, 1), None).is_err());
    // region histograms add up
    let spec = HistogramSpec {
        bins: 32,
        range: Some((0.0, 0.6)),
        include_plane: true,
    };
    let whole = r.histogram(None, &spec).unwrap();
    let mut top = r
        .histogram(Some(PixelRect::new(0, 0, 96, 40)), &spec)
        .unwrap();
    top.merge(
        &r.histogram(Some(PixelRect::new(0, 40, 96, 40)), &spec)
            .unwrap(),
    )
    .unwrap();
    assert_eq!(whole, top);
    assert_eq!(whole.total(), full.stats.samples);
    let plane_share = whole.class_share(PixelClass::Plane);
    assert!((plane_share - full.stats.class_fraction(PixelClass::Plane)).abs() < 1e-12);
}

#[test]
fn texture_pit_lookup_matches_brute_force() {
    // one centred sample per pixel: a pixel is the plane radiance exactly when its centre lies in
    // no orifice (checked against every pit on the torus)
    let s = scene(30.0, 0.0, 0.0, 0.0, Albedo::Grey(0.6));
    let settings = TextureSettings {
        width: 90,
        height: 70,
        samples_per_pixel: 1,
        projection: Projection::Plane,
        jitter_seed: None,
    };
    let (layout, r) = textured(
        LayoutKind::RandomSequentialAdsorption,
        0.5,
        DiameterDistribution::Uniform {
            min: 4.0,
            max: 16.0,
        },
        ApertureDistribution::Single(deg(60.0)),
        &s,
        &settings,
        8,
    );
    let band = r.render().unwrap();
    let plane = r.plane_radiance()[0] as f32;
    let mut inside_count = 0;
    for row in 0..70 {
        for col in 0..90 {
            let (x, y) = (col as f64 + 0.5, 70.0 - (row as f64 + 0.5));
            let inside = layout.pits().iter().any(|p| {
                let mut dx = (x - p.x).abs();
                let mut dy = (y - p.y).abs();
                dx = dx.min(90.0 - dx);
                dy = dy.min(70.0 - dy);
                dx * dx + dy * dy <= 0.25 * p.diameter * p.diameter
            });
            inside_count += inside as usize;
            let v = band.radiance[row * 90 + col];
            assert_eq!(v != plane, inside, "pixel ({col}, {row})");
        }
    }
    assert!(inside_count > 2000);
}

#[test]
fn mirrored_layout_and_geometry_give_the_mirrored_texture() {
    let s = scene(45.0, 30.0, 40.0, -60.0, Albedo::Grey(0.8));
    let m = scene(45.0, -30.0, 40.0, 60.0, Albedo::Grey(0.8));
    let settings = TextureSettings {
        width: 80,
        height: 64,
        samples_per_pixel: 4,
        projection: Projection::View,
        jitter_seed: None,
    };
    let (layout, r) = textured(
        LayoutKind::RandomSequentialAdsorption,
        0.4,
        DiameterDistribution::Fixed(12.0),
        ApertureDistribution::Single(deg(70.0)),
        &s,
        &settings,
        6,
    );
    let rm = TextureRenderer::new(&layout.mirrored(), &m, &settings).unwrap();
    let a = r.render().unwrap().radiance;
    let b = rm.render().unwrap().radiance;
    let mut differ = 0;
    let mut asym = 0;
    for y in 0..64 {
        for x in 0..80 {
            let (p, q) = (a[y * 80 + x], b[y * 80 + 79 - x]);
            differ += ((p - q).abs() > 1e-5) as usize;
            asym += ((p - a[y * 80 + 79 - x]).abs() > 1e-5) as usize;
        }
    }
    assert!(differ <= 3, "{differ} pixels differ");
    assert!(asym > 500, "{asym}");
}

#[test]
fn textures_are_reproducible_by_seed() {
    let s = scene(30.0, 0.0, 30.0, 0.0, Albedo::Grey(0.7));
    let settings = TextureSettings {
        width: 64,
        height: 48,
        ..TextureSettings::default()
    };
    let make = |seed| {
        let settings = TextureSettings {
            jitter_seed: Some(seed),
            ..settings.clone()
        };
        textured(
            LayoutKind::RandomSequentialAdsorption,
            0.4,
            DiameterDistribution::Fixed(8.0),
            ApertureDistribution::Single(FRAC_PI_2),
            &s,
            &settings,
            seed,
        )
        .1
        .render()
        .unwrap()
        .radiance
    };
    assert_eq!(make(4), make(4));
    assert_ne!(make(4), make(5));
}

#[test]
fn texture_settings_are_validated() {
    let s = scene(30.0, 0.0, 30.0, 0.0, Albedo::Grey(0.7));
    let layout = Layout::from_pits(10.0, 10.0, vec![]).unwrap();
    let bad = |settings: TextureSettings, needle: &str| {
        let e = TextureRenderer::new(&layout, &s, &settings)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains(needle), "{e}");
    };
    bad(
        TextureSettings {
            width: 0,
            ..TextureSettings::default()
        },
        "texture width",
    );
    bad(
        TextureSettings {
            samples_per_pixel: 2,
            ..TextureSettings::default()
        },
        "perfect square",
    );
    // an empty layout is the flat Lambertian plane
    let r = TextureRenderer::new(
        &layout,
        &s,
        &TextureSettings {
            width: 8,
            height: 8,
            ..TextureSettings::default()
        },
    )
    .unwrap();
    let mean = r.render().unwrap().stats.mean_radiance(1)[0];
    assert!((mean - 0.7 / PI * deg(30.0).cos()).abs() < 1e-12);
    assert!((r.model_radiance()[0] - mean).abs() < 1e-12);
}

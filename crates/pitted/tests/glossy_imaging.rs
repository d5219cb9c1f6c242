//! Textons and textures of pits with glossy walls, checked against references that share no code
//! with the image renderer: the exact single-scattering cubature of `GlossySurface`, the glossy
//! path tracer of the BRDF (`GlossyPathTrace`, in units of the combined standard error), the matte
//! renderer (s = 0), and the geometry of the highlight (the wall normal bisecting i and e).

use pitted::brdf::glossy::{GlossyPathTrace, GlossySurface};
use pitted::imaging::{
    render_texton, texture_domain, Albedo, GlossyWalls, Layout, LayoutKind, LayoutSpec, Projection,
    Scene, TextonSettings, TextureRenderer, TextureSettings,
};
use pitted::Vec3;
use pitted::{ApertureDistribution, Direction, Surface};

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::from_degrees(theta_deg, phi_deg).unwrap()
}

fn settings(side: usize, spp: u32) -> TextonSettings {
    TextonSettings {
        width: side,
        height: side,
        samples_per_pixel: spp,
        margin: 0.1,
        projection: Projection::View,
        jitter_seed: Some(3),
    }
}

/// `(Ψ°, ρ, s, α, θi, φi, θo, φo)`: backward, forward (near the mirror direction), off the plane of
/// incidence, a shallow pit, a dark wall, a sharp lobe.
/// `(Ψ°, ρ, s, α, θi, φi, θo, φo)`.
type Case = (f64, f64, f64, f64, f64, f64, f64, f64);
const CASES: [Case; 6] = [
    (90.0, 0.8, 0.5, 0.3, 30.0, 0.0, 20.0, 0.0),
    (90.0, 0.6, 0.8, 0.2, 40.0, 0.0, 35.0, 180.0),
    (60.0, 0.9, 0.3, 0.4, 45.0, 10.0, 30.0, 100.0),
    (30.0, 0.7, 0.6, 0.3, 50.0, 0.0, 40.0, 150.0),
    (90.0, 0.1, 1.0, 0.25, 20.0, 0.0, 10.0, 0.0),
    (75.0, 0.5, 0.4, 0.1, 0.0, 0.0, 30.0, 0.0),
];

#[test]
fn glossy_texton_orifice_mean_is_the_glossy_pit_brdf_times_cos_theta_i() {
    for (k, &(psi, rho, s, alpha, ti, pi, to, po)) in CASES.iter().enumerate() {
        let (i, e) = (dir(ti, pi), dir(to, po));
        let walls = GlossyWalls::new(s, alpha, 1.5).unwrap();
        let scene = Scene::new(i, e, Albedo::Grey(rho)).with_walls(walls);
        let t = render_texton(psi.to_radians(), &scene, &settings(96, 16)).unwrap();
        let (single, multiple) = t.orifice_mean_parts().unwrap();
        let surface =
            Surface::new(rho, 1.0, ApertureDistribution::Single(psi.to_radians())).unwrap();
        let g = GlossySurface::new(surface, s, alpha, 1.5).unwrap();
        let ci = i.cos_theta();
        // single scattering: deterministic, the pixel grid's discretisation only
        let exact = g.single_scattering(&i, &e, 1e-10) * ci;
        let rel = (single[0] - exact).abs() / exact;
        assert!(
            rel < 1e-3,
            "case {k}: single {} vs {exact} ({rel:e})",
            single[0]
        );
        // interreflection: two independent path tracers, in units of their combined s.e.
        let pt = GlossyPathTrace::new(g, 200_000, 11 + k as u64)
            .unwrap()
            .estimate(&i, &e);
        let pt_multiple = pt.multiple * ci;
        let pt_se = (pt.total_stderr * pt.total_stderr - pt.single_stderr * pt.single_stderr)
            .max(0.0)
            .sqrt()
            .max(pt.total_stderr * 0.5)
            * ci;
        let se = t.orifice_multiple_stderr().unwrap().hypot(pt_se);
        assert!(
            se > 0.0 && se < 0.05 * pt_multiple.max(1e-3),
            "case {k}: s.e. {se}"
        );
        let z = (multiple[0] - pt_multiple) / se;
        eprintln!(
            "case {k}: single rel {rel:.2e}; multiple {:.5} vs {pt_multiple:.5} ± {se:.1e} (image s.e. {:.1e}), z = {z:.2}",
            multiple[0],
            t.orifice_multiple_stderr().unwrap()
        );
        assert!(
            z.abs() < 4.0,
            "case {k}: multiple {} vs path traced {pt_multiple} ± {se} (z = {z:.2})",
            multiple[0]
        );
    }
}

#[test]
fn zero_specular_reproduces_the_matte_images() {
    for walls in [
        GlossyWalls::new(0.0, 0.3, 1.5).unwrap(),
        GlossyWalls::new(0.0, 0.0, 2.5).unwrap(),
    ] {
        for albedo in [Albedo::Grey(0.7), Albedo::Rgb([0.9, 0.5, 0.2])] {
            let (i, e) = (dir(35.0, 0.0), dir(50.0, 140.0));
            let matte = Scene::new(i, e, albedo.clone());
            let glossy = matte.clone().with_walls(walls);
            let a = render_texton(1.2, &matte, &settings(48, 4)).unwrap();
            let b = render_texton(1.2, &glossy, &settings(48, 4)).unwrap();
            for (x, y) in a.radiance().iter().zip(b.radiance()) {
                assert!((x - y).abs() as f64 <= 1e-12 * x.abs() as f64);
            }
            assert_eq!(b.orifice_multiple_stderr(), Some(0.0));
        }
    }
}

/// The image position (column, row, fractional) of the cavity point with inward normal `m` in a
/// texton of `side` pixels of a pit of aperture `psi` seen from `e = (0, −sin θo, cos θo)` in the
/// image-aligned frame (module docs of `pitted::imaging`), written here from the geometry.
fn image_position(m: Vec3, psi: f64, theta_o: f64, side: usize, margin: f64) -> (f64, f64) {
    let centre = Vec3::new(0.0, 0.0, psi.cos());
    let p = centre - m;
    let e = Vec3::new(0.0, -theta_o.sin(), theta_o.cos());
    // along the viewing ray back to the plane z = 0
    let t = -p.z / e.z;
    let (x, y) = (p.x + t * e.x, p.y + t * e.y);
    let pixel = 2.0 * psi.sin() * (1.0 + margin) / side as f64;
    let image_y = y * theta_o.cos();
    (
        x / pixel + 0.5 * side as f64,
        0.5 * side as f64 - image_y / pixel,
    )
}

#[test]
fn highlight_sits_where_the_wall_normal_bisects_i_and_e() {
    // (Ψ°, θi, φi, θo, φo): the half vector's wall point must be lit and visible
    for &(psi, ti, pi, to, po) in &[
        (90.0, 30.0, 0.0, 10.0, 180.0),
        (90.0, 20.0, 0.0, 40.0, 0.0),
        (80.0, 25.0, 60.0, 15.0, 250.0),
    ] {
        let (i, e) = (dir(ti, pi), dir(to, po));
        let side = 160;
        let margin = 0.1;
        let scene = Scene::new(i, e, Albedo::Grey(0.5))
            .with_walls(GlossyWalls::new(1.0, 0.08, 1.5).unwrap());
        let mut st = settings(side, 1);
        st.margin = margin;
        st.jitter_seed = None;
        let psi_r = f64::to_radians(psi);
        let t = render_texton(psi_r, &scene, &st).unwrap();
        let (mut best, mut at) = (0.0f32, (0, 0));
        for y in 0..side {
            for x in 0..side {
                let v = t.pixel(x, y)[0];
                if v > best {
                    best = v;
                    at = (x, y);
                }
            }
        }
        // the half vector in the image-aligned frame: φ measured from the view azimuth
        let dphi = (pi - po).to_radians();
        let (sti, cti) = ti.to_radians().sin_cos();
        let iv = Vec3::new(sti * dphi.sin(), -sti * dphi.cos(), cti);
        let ev = Vec3::new(0.0, -to.to_radians().sin(), to.to_radians().cos());
        let h = (iv + ev).normalized();
        let (px, py) = image_position(h, psi_r, to.to_radians(), side, margin);
        let (dx, dy) = (at.0 as f64 + 0.5 - px, at.1 as f64 + 0.5 - py);
        eprintln!("highlight at {at:?}, predicted ({px:.1}, {py:.1}), value {best}");
        assert!(
            dx.hypot(dy) < 3.0,
            "({psi}, {ti}, {pi}, {to}, {po}): brightest pixel {at:?}, expected ({px:.1}, {py:.1})"
        );
        // and it is a highlight: far above the orifice's mean
        let mean = t.orifice_mean_radiance().unwrap()[0];
        assert!(best as f64 > 10.0 * mean, "{best} vs mean {mean}");
    }
}

#[test]
fn glossy_texture_mean_matches_the_glossy_surface() {
    let (w, h) = (192, 160);
    let (rho, s, alpha, psi) = (0.7, 0.5, 0.35, 70f64.to_radians());
    let (i, e) = (dir(40.0, 0.0), dir(30.0, 160.0));
    let (dw, dh) = texture_domain(w, h, Projection::View, &e).unwrap();
    let layout = Layout::generate(&LayoutSpec {
        kind: LayoutKind::Hexagonal,
        width: dw,
        height: dh,
        coverage: 0.6,
        diameters: pitted::imaging::DiameterDistribution::Fixed(14.0),
        apertures: ApertureDistribution::Single(psi),
        seed: 5,
    })
    .unwrap();
    let scene = Scene::new(i, e, Albedo::Grey(rho))
        .with_walls(GlossyWalls::new(s, alpha, 1.5).unwrap().with_seed(9));
    let st = TextureSettings {
        width: w,
        height: h,
        samples_per_pixel: 4,
        projection: Projection::View,
        jitter_seed: Some(2),
    };
    let r = TextureRenderer::new(&layout, &scene, &st).unwrap();
    let band = r.render().unwrap();
    let mean = band.stats.mean_radiance(1)[0];
    let ci = i.cos_theta();
    let g = GlossySurface::new(layout.surface(rho).unwrap(), s, alpha, 1.5).unwrap();
    let single = g.single_scattering(&i, &e, 1e-10) * ci;
    let pt = GlossyPathTrace::new(g, 200_000, 4)
        .unwrap()
        .estimate(&i, &e);
    let reference = single + pt.multiple * ci;
    // the pixel grid's discretisation of the single part, and the two tracers' noise
    let se = r
        .interreflection_stderr(&band.stats)
        .unwrap()
        .hypot(pt.total_stderr * ci);
    let tol = 4.0 * se + 3e-3 * single;
    eprintln!(
        "texture mean {mean:.6} vs {reference:.6} (single {single:.6}, s.e. {se:.1e}); model {:.6}",
        r.model_radiance()[0]
    );
    assert!(
        (mean - reference).abs() < tol,
        "texture mean {mean} vs {reference} (single {single}, s.e. {se})"
    );
    // the core's model (exact single scattering + its interreflection closure) within a few %
    let model = r.model_radiance()[0];
    assert!(
        (mean - model).abs() < 0.05 * model,
        "{mean} vs model {model}"
    );
}

#[test]
fn glossy_images_do_not_depend_on_bands_and_follow_the_seed() {
    let (i, e) = (dir(30.0, 0.0), dir(20.0, 90.0));
    let (dw, dh) = texture_domain(64, 48, Projection::View, &e).unwrap();
    let layout = Layout::generate(&LayoutSpec {
        kind: LayoutKind::RandomSequentialAdsorption,
        width: dw,
        height: dh,
        coverage: 0.4,
        diameters: pitted::imaging::DiameterDistribution::Fixed(10.0),
        apertures: ApertureDistribution::Single(1.3),
        seed: 1,
    })
    .unwrap();
    let st = TextureSettings {
        width: 64,
        height: 48,
        ..TextureSettings::default()
    };
    let walls = GlossyWalls::new(0.6, 0.3, 1.5).unwrap();
    let render = |w: GlossyWalls| {
        let scene = Scene::new(i, e, Albedo::Rgb([0.8, 0.4, 0.2])).with_walls(w);
        TextureRenderer::new(&layout, &scene, &st).unwrap()
    };
    let r = render(walls);
    let whole = r.render().unwrap().radiance;
    let mut banded = Vec::new();
    for y0 in (0..48).step_by(7) {
        banded.extend(r.render_band(y0, 7.min(48 - y0), None).unwrap().radiance);
    }
    assert_eq!(whole, banded);
    let other = render(walls.with_seed(2)).render().unwrap().radiance;
    assert_ne!(whole, other);
}

#[test]
fn glossy_walls_are_validated() {
    let err = GlossyWalls::new(0.5, 0.0, 1.5).unwrap_err().to_string();
    assert!(err.contains("roughness"), "{err}");
    assert!(GlossyWalls::new(0.0, 0.0, 1.5).is_ok());
    for (s, a, n) in [
        (f64::NAN, 0.3, 1.5),
        (1.1, 0.3, 1.5),
        (0.5, 1.5, 1.5),
        (0.5, 0.3, 1.0),
        (0.5, 0.3, f64::INFINITY),
    ] {
        assert!(GlossyWalls::new(s, a, n).is_err(), "{s} {a} {n}");
    }
    let w = GlossyWalls::new(0.5, 0.3, 1.5).unwrap();
    assert!(w.with_paths(0).is_err() && w.with_paths(5000).is_err());
    assert_eq!(w.with_paths(8).unwrap().paths(), 8);
}

/// Issue 15, images of sharp lobes: a texton's interreflection is traced with connections to the
/// source that meet a lobe's peak with a probability ~α², so with fewer than ~1/α² paths over the
/// orifice its mean missed most of the peak while its spread stayed small: `pitted texton
/// --aperture 70 --specular 0.5 --roughness 1e-4 --theta-i 30 --theta-o 30 --phi-o 180 --size 96
/// --stats` reported the interreflection 0.02287 ± 0.00005 for the model's 0.02522 (49 standard
/// errors). The standard error is withheld (`None`) below 10/α² traced paths, the BRDF tracer's
/// rule; the image itself is what its samples show.
#[test]
fn regression_an_images_standard_error_is_withheld_when_its_paths_miss_the_lobe() {
    let (i, e) = (dir(30.0, 0.0), dir(30.0, 180.0));
    let texton = |alpha: f64, paths: u32| {
        let walls = GlossyWalls::new(0.5, alpha, 1.5)
            .unwrap()
            .with_paths(paths)
            .unwrap();
        let scene = Scene::new(i, e, Albedo::Grey(0.7)).with_walls(walls);
        render_texton(70f64.to_radians(), &scene, &settings(48, 4)).unwrap()
    };
    // a few thousand samples in the orifice: enough for α = 0.1 (10/α² = 1000), not for 0.01
    // (10⁵) unless each traces 32 paths
    let t = texton(0.1, 1);
    let cavity = (t.sampled_orifice_fraction() * (48 * 48 * 4) as f64).round();
    assert!(
        (3125.0..100_000.0).contains(&cavity),
        "{cavity} samples in the orifice"
    );
    assert!(t.orifice_multiple_stderr().unwrap() > 0.0);
    assert_eq!(texton(0.01, 1).orifice_multiple_stderr(), None);
    assert!(texton(0.01, 32).orifice_multiple_stderr().unwrap() > 0.0);
    assert_eq!(texton(1e-4, 1).orifice_multiple_stderr(), None);
    // a texture's likewise, over the cavity samples of the region
    let (dw, dh) = texture_domain(64, 64, Projection::View, &e).unwrap();
    let layout = Layout::generate(&LayoutSpec {
        kind: LayoutKind::Hexagonal,
        width: dw,
        height: dh,
        coverage: 0.6,
        diameters: pitted::imaging::DiameterDistribution::Fixed(14.0),
        apertures: ApertureDistribution::Single(70f64.to_radians()),
        seed: 5,
    })
    .unwrap();
    let st = TextureSettings {
        width: 64,
        height: 64,
        samples_per_pixel: 1,
        projection: Projection::View,
        jitter_seed: Some(2),
    };
    for (alpha, resolved) in [(0.2, true), (1e-3, false)] {
        let scene = Scene::new(i, e, Albedo::Grey(0.7))
            .with_walls(GlossyWalls::new(0.5, alpha, 1.5).unwrap());
        let r = TextureRenderer::new(&layout, &scene, &st).unwrap();
        let band = r.render().unwrap();
        assert_eq!(
            r.interreflection_stderr(&band.stats).is_some(),
            resolved,
            "α {alpha}"
        );
    }
}

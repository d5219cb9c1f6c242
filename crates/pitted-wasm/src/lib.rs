//! # pitted-wasm
//!
//! The `pitted` model for the browser explorer (`web/`), built for `wasm32-unknown-unknown` with
//! wasm-bindgen (`--target no-modules`, so that the page also works opened from disk). The
//! explorer's heavy loops (curves, the hemisphere map, the rendered spheres, the texton) run here
//! and hand back flat arrays or RGBA images; textons and their histograms come from the core's
//! `pitted::imaging`.
//!
//! Angles at this boundary are in **degrees**, as on the command line; BRDFs in sr⁻¹; radiances per
//! unit normal irradiance. The same functions run on the host (the tests in `views.rs`).

use pitted::brdf::glossy::{Glossy, GlossySurface};
use pitted::imaging::{
    Albedo, GlossyWalls, HistogramSpec, Projection, Scene, TextonRenderer, TextonSettings,
};
use pitted::{
    ApertureDistribution, Brdf, Direction, Exact, Lambert, OrenNayar, OrenNayarVariant, Pit,
    Surface,
};
use wasm_bindgen::prelude::*;

pub mod views;

fn js_err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn rad(deg: f64) -> f64 {
    deg.to_radians()
}

/// The source and viewer directions from angles in degrees, validated with the parameters' names.
fn directions(
    theta_i: f64,
    phi_i: f64,
    theta_o: f64,
    phi_o: f64,
) -> Result<(Direction, Direction), JsError> {
    let i = Direction::named(rad(theta_i), rad(phi_i), "theta_i", "phi_i").map_err(js_err)?;
    let e = Direction::named(rad(theta_o), rad(phi_o), "theta_o", "phi_o").map_err(js_err)?;
    Ok((i, e))
}

/// A reflectance model: the pitted surface (exact BRDF) or one of the references.
#[wasm_bindgen]
pub struct Model {
    inner: Box<dyn Brdf>,
    directional_albedo: f64,
    multiple: f64,
}

#[wasm_bindgen]
impl Model {
    /// A pitted surface: micro-scale albedo ρ ∈ [0, 1], aperture Ψ ∈ (0, 90] degrees, coverage
    /// ∈ [0, 1] (the exact BRDF, MATH.md §2–4).
    pub fn pitted(albedo: f64, aperture_deg: f64, coverage: f64) -> Result<Model, JsError> {
        let surface = Surface::new(
            albedo,
            coverage,
            ApertureDistribution::Single(rad(aperture_deg)),
        )
        .map_err(js_err)?;
        let directional_albedo = surface.directional_albedo();
        let pit = Pit::new(albedo, rad(aperture_deg)).map_err(js_err)?;
        let multiple = coverage * pit.multiple_scattering_brdf();
        Ok(Model {
            inner: Box::new(Exact::new(surface)),
            directional_albedo,
            multiple,
        })
    }

    /// A pitted surface with glossy walls (MATH.md §8): as [`Model::pitted`] plus the specular
    /// weight s ∈ [0, 1], GGX roughness α ∈ [0, 1] and index η ∈ (1, 3]. s = 0 is
    /// [`Model::pitted`]. `fast`: the fixed cubature the fits use (~3e-4 relative in the lobe's
    /// single scattering) and the patterned closure's word L→L→e, for the curves and maps; else
    /// the core's default (tolerance 1e-10 and the two-lobe closure, ~14 ms natively with its
    /// L→L→L from rays, whose first evaluation builds the three-bounce patterns, ~50 ms; the
    /// read-outs). The
    /// directional albedo and the multiple part are NaN (no closed form, the latter depends on
    /// the directions).
    pub fn pitted_glossy(
        albedo: f64,
        aperture_deg: f64,
        coverage: f64,
        specular: f64,
        roughness: f64,
        ior: f64,
        fast: bool,
    ) -> Result<Model, JsError> {
        let surface = Surface::new(
            albedo,
            coverage,
            ApertureDistribution::Single(rad(aperture_deg)),
        )
        .map_err(js_err)?;
        let glossy = GlossySurface::new(surface, specular, roughness, ior).map_err(js_err)?;
        if specular == 0.0 {
            return Model::pitted(albedo, aperture_deg, coverage);
        }
        let model = Glossy::new(glossy);
        Ok(Model {
            inner: if fast {
                Box::new(model.with_fixed_rule())
            } else {
                Box::new(model)
            },
            directional_albedo: f64::NAN,
            multiple: f64::NAN,
        })
    }

    /// The full Oren–Nayar model (MATH.md §6) with roughness σ in degrees.
    pub fn oren_nayar(albedo: f64, sigma_deg: f64) -> Result<Model, JsError> {
        let m = OrenNayar::new(albedo, rad(sigma_deg), OrenNayarVariant::Full).map_err(js_err)?;
        Ok(Model {
            inner: Box::new(m),
            directional_albedo: f64::NAN,
            multiple: f64::NAN,
        })
    }

    /// Lambert, ρ/π.
    pub fn lambert(albedo: f64) -> Result<Model, JsError> {
        let m = Lambert::new(albedo).map_err(js_err)?;
        Ok(Model {
            inner: Box::new(m),
            directional_albedo: albedo,
            multiple: 0.0,
        })
    }

    /// The model's name (`exact`, `oren-nayar`, `lambert`).
    pub fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// `[brdf, single, multiple]` in sr⁻¹ for source (θi, φi) and viewer (θo, φo), degrees.
    pub fn eval(
        &self,
        theta_i: f64,
        phi_i: f64,
        theta_o: f64,
        phi_o: f64,
    ) -> Result<Vec<f64>, JsError> {
        let (i, e) = directions(theta_i, phi_i, theta_o, phi_o)?;
        let v = self.inner.checked_eval(&i, &e).map_err(js_err)?;
        Ok(vec![v.total, v.single, v.multiple])
    }

    /// Directional albedo: the closed form `Surface::directional_albedo` for the pitted surface,
    /// ρ for Lambert, NaN for Oren–Nayar (no closed form).
    pub fn directional_albedo(&self) -> f64 {
        self.directional_albedo
    }

    /// The direction-free multiply scattered part of the BRDF (pitted surface), sr⁻¹.
    pub fn multiple(&self) -> f64 {
        self.multiple
    }

    /// The BRDF in the meridional plane at `azimuth` degrees from the plane of incidence, at `n`
    /// signed view co-elevations from −90° to 90° (positive on the `azimuth` side: backward in the
    /// plane of incidence). NaN where the model is not finite.
    pub fn plane(&self, theta_i: f64, phi_i: f64, azimuth: f64, n: usize) -> Vec<f64> {
        views::plane_curve(&*self.inner, rad(theta_i), rad(phi_i), rad(azimuth), n)
    }

    /// The BRDF on the polar grid `sin θo = j/(n_r − 1)`, `Δφ = 180° k/(n_phi − 1)`, row-major.
    pub fn hemisphere(&self, theta_i: f64, n_r: usize, n_phi: usize) -> Vec<f64> {
        views::hemisphere_grid(&*self.inner, rad(theta_i), n_r.max(2), n_phi.max(2))
    }

    /// A sphere of this material, `size × size` RGBA, viewed orthographically, lit from (θ, φ)
    /// degrees about the viewing direction (φ = 0: from the right); radiance × `scale`, sRGB.
    /// The BRDF is evaluated exactly on a `grid × grid` lattice and interpolated between.
    pub fn sphere(
        &self,
        size: usize,
        theta_l: f64,
        phi_l: f64,
        scale: f64,
        grid: usize,
    ) -> Vec<u8> {
        let l = views::dir(rad(theta_l), rad(phi_l)).vector();
        views::sphere_rgba(&*self.inner, size, l, scale, grid).0
    }
}

/// Colours a polar grid from [`Model::hemisphere`] into a `size × size` RGBA disc (backscatter on
/// the right), from `vmin` to `vmax`.
#[wasm_bindgen]
pub fn hemisphere_rgba(
    grid: &[f64],
    n_r: usize,
    n_phi: usize,
    size: usize,
    vmin: f64,
    vmax: f64,
) -> Result<Vec<u8>, JsError> {
    let grid = views::PolarGrid::new(grid, n_r, n_phi).map_err(JsError::new)?;
    Ok(views::hemisphere_rgba(&grid, size, vmin, vmax))
}

/// The colour of `t ∈ [0, 1]` on the hemisphere map's scale, `[r, g, b]`.
#[wasm_bindgen]
pub fn colormap(t: f64) -> Vec<u8> {
    views::colormap(t).to_vec()
}

/// The texton of one pit for a source and a viewer (MATH.md §5, paper fig. 13) with its
/// area-weighted radiance histogram (fig. 14), rendered by the core's `pitted::imaging` (view
/// projection: the viewer's side of the pit at the bottom of the image).
#[wasm_bindgen]
pub struct Texton {
    renderer: TextonRenderer,
    image: pitted::imaging::Texton,
}

/// Declares a constructor of [`Texton`] (in its own `#[wasm_bindgen] impl` block) with the
/// texton's arguments `(albedo, aperture_deg, theta_i, phi_i, theta_o, phi_o, size, samples,
/// margin)` and then `$arg`s, from which `$walls` makes the walls (`None`: matte): the one
/// declaration of the arguments `new` and `glossy` share, and their one body.
macro_rules! texton_constructor {
    ($(#[doc = $doc:literal])* $(#[wasm_bindgen($($bindgen:tt)*)])?
        fn $name:ident($($arg:ident: $ty:ty),*) walls $walls:expr) => {
        #[wasm_bindgen]
        impl Texton {
            $(#[doc = $doc])*
            $(#[wasm_bindgen($($bindgen)*)])?
            #[allow(clippy::too_many_arguments)]
            pub fn $name(
                albedo: f64,
                aperture_deg: f64,
                theta_i: f64,
                phi_i: f64,
                theta_o: f64,
                phi_o: f64,
                size: usize,
                samples: u32,
                margin: f64,
                $($arg: $ty),*
            ) -> Result<Texton, JsError> {
                let (i, e) = directions(theta_i, phi_i, theta_o, phi_o)?;
                let walls: Option<GlossyWalls> = $walls;
                let scene = Scene::new(i, e, Albedo::Grey(albedo));
                let scene = match walls {
                    Some(w) => scene.with_walls(w),
                    None => scene,
                };
                // the view projection, samples at the strata centres
                let settings = TextonSettings {
                    width: size,
                    height: size,
                    samples_per_pixel: samples,
                    margin,
                    projection: Projection::View,
                    jitter_seed: None,
                };
                let renderer =
                    TextonRenderer::new(rad(aperture_deg), &scene, &settings).map_err(js_err)?;
                let image = renderer.render();
                Ok(Texton { renderer, image })
            }
        }
    };
}

// The docs as `#[doc = "..."]`: a `///` comment reaches wasm-bindgen through the macro as a raw
// string, which it copies into the JavaScript with its `r"` quotes.
texton_constructor! {
    #[doc = " Renders a `size × size` texton of a pit of albedo ρ and aperture Ψ (degrees; albedo"]
    #[doc = " first, then geometry, as [`Model::pitted`] and the core's `Pit::new`), source"]
    #[doc = " (θi, φi), viewer (θo < 90°, φo), degrees, with `samples` per pixel (1, 4, 9, 16, …;"]
    #[doc = " stratified) and `margin` orifice radii of plane around the orifice."]
    #[wasm_bindgen(constructor)]
    fn new() walls None
}

texton_constructor! {
    #[doc = " As the constructor, with glossy walls (MATH.md §8): specular weight s ∈ [0, 1], GGX"]
    #[doc = " roughness α ∈ (0, 1] (0 only with s = 0) and index η ∈ (1, 3]; the interreflection of"]
    #[doc = " the lobes is path traced with `paths` paths per sample (fixed seeds;"]
    #[doc = " `pitted::imaging::glossy`)."]
    fn glossy(specular: f64, roughness: f64, ior: f64, paths: u32) walls Some(
        GlossyWalls::new(specular, roughness, ior)
            .and_then(|w| w.with_paths(paths))
            .map_err(js_err)?,
    )
}

#[wasm_bindgen]
impl Texton {
    /// Standard error of [`Texton::pit_mean`]'s interreflected part (0 for matte walls;
    /// `undefined` where the orifice's samples traced fewer than 10/α² paths, too few to resolve
    /// the walls' lobe).
    pub fn pit_mean_stderr(&self) -> Option<f64> {
        self.image.orifice_multiple_stderr()
    }
    /// Grey-level RGBA image, the brightest pixel white (as in the paper's fig. 13).
    pub fn rgba(&self) -> Vec<u8> {
        let max = self.image.max_pixel();
        let k = if max > 0.0 { 255.0 / max } else { 0.0 };
        let mut img = Vec::with_capacity(self.image.radiance().len() * 4);
        for &r in self.image.radiance() {
            let g = (r as f64 * k).round().clamp(0.0, 255.0) as u8;
            img.extend_from_slice(&[g, g, g, 255]);
        }
        img
    }
    /// Radiance per pixel (per unit normal irradiance), row-major from the top.
    pub fn radiance(&self) -> Vec<f32> {
        self.image.radiance().to_vec()
    }
    /// Area-weighted radiance histogram of the pit (plane excluded), `bins` bins over `[0, hi]`,
    /// as fractions of the orifice's projected area (samples above `hi` are counted in the total
    /// but in no bin).
    pub fn histogram(&self, bins: usize, hi: f64) -> Result<Vec<f64>, JsError> {
        let spec = HistogramSpec {
            bins,
            range: Some((0.0, hi)),
            include_plane: false,
        };
        Ok(self.renderer.histogram(&spec).map_err(js_err)?.fractions())
    }
    /// Largest pixel radiance.
    pub fn max_radiance(&self) -> f64 {
        self.image.max_pixel()
    }
    /// Largest sample radiance inside the orifice.
    pub fn max_cavity_radiance(&self) -> f64 {
        self.image.max_cavity_sample()
    }
    /// Radiance of the plane around the pit, ρ/π cos θi.
    pub fn plane_radiance(&self) -> f64 {
        self.image.plane_radiance()[0]
    }
    /// Mean radiance over the orifice: the pit's BRDF × cos θi (NaN if no sample fell inside).
    pub fn pit_mean(&self) -> f64 {
        self.image
            .orifice_mean_radiance()
            .map(|v| v[0])
            .unwrap_or(f64::NAN)
    }
}

/// The fitting's measurement CSV (`theta_i,phi_i,theta_o,phi_o,brdf[,weight]`, degrees and
/// sr⁻¹, header optional), parsed by the core's `pitted::measured::generic` so that the page and
/// `pitted fit --data` read the same files the same way. Returns five numbers per measurement,
/// flat: θi, φi, θo, φo (degrees) and the BRDF (sr⁻¹); the weight is not returned. A malformed
/// file is a JS error with the core's message, `NAME line L, column C: ...`.
#[wasm_bindgen]
pub fn parse_fitting_csv(text: &str, name: &str) -> Result<Vec<f64>, JsError> {
    fitting_csv(text, name).map_err(js_err)
}

/// [`parse_fitting_csv`] with the core's error (testable off wasm, where a `JsError` cannot be
/// built).
fn fitting_csv(text: &str, name: &str) -> Result<Vec<f64>, pitted::Error> {
    let data = pitted::measured::generic::from_reader(name, text.as_bytes())?;
    Ok(data
        .iter()
        .flat_map(|m| {
            let (i, e) = (m.incident, m.exitant);
            [
                i.theta().to_degrees(),
                i.phi().to_degrees(),
                e.theta().to_degrees(),
                e.phi().to_degrees(),
                m.brdf,
            ]
        })
        .collect())
}

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitting_csv_is_read_by_the_core_with_errors_naming_the_line() {
        // by name in any order (extra columns ignored), then headerless with a weight, comments
        let v = fitting_csv(
            "\u{feff}phi_o,theta_o,brdf,theta_i,phi_i,note\n180,40,0.25,30,0,x\n\n0,10,0.5,20,90,y\n",
            "a.csv",
        )
        .unwrap();
        let want = [30.0, 0.0, 40.0, 180.0, 0.25, 20.0, 90.0, 10.0, 0.0, 0.5];
        assert_eq!(v.len(), want.len());
        for (x, w) in v.iter().zip(want) {
            assert!((x - w).abs() <= 1e-13 * w.max(1.0), "{v:?}");
        }
        let v = fitting_csv("# a comment\n30,0,10,0,0.25,2\n30,0,40,180,0.1\n", "b.csv").unwrap();
        assert_eq!(v.len(), 10);
        assert_eq!((v[4], v[9]), (0.25, 0.1));
        let e = fitting_csv("# only a comment\n", "empty.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("empty.csv") && e.contains("no measurements"),
            "{e}"
        );
        // a malformed third line: its line and the column where the bad field starts
        let e = fitting_csv(
            "theta_i,phi_i,theta_o,phi_o,brdf\n30,0,10,0,0.25\n30,0,abc,0,0.1\n",
            "bad.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("bad.csv line 3, column 6:"), "{e}");
        assert!(e.contains("theta_o"), "{e}");
        let e = fitting_csv("30,0,10,0\n", "short.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("short.csv line 1, column 10:") && e.contains("found 4"),
            "{e}"
        );
    }

    #[test]
    fn texton_mean_is_the_pit_brdf_times_cos() {
        // MATH.md §5: the mean radiance over the orifice is f_pit cos θi
        for (psi, ti, to, po) in [
            (90.0, 30.0, 20.0, 0.0),
            (60.0, 45.0, 30.0, 90.0),
            (30.0, 0.0, 60.0, 180.0),
        ] {
            let t = Texton::new(0.9, psi, ti, 0.0, to, po, 200, 4, 0.3).unwrap();
            let pit = Pit::new(0.9, rad(psi)).unwrap();
            let i = Direction::new(rad(ti), 0.0).unwrap();
            let e = Direction::new(rad(to), rad(po)).unwrap();
            let want =
                pitted::brdf::pit_brdf(&pit, &i, &e, Default::default()).total * i.cos_theta();
            let mean = t.pit_mean();
            assert!(
                (mean - want).abs() < 0.01 * want,
                "Ψ {psi}: {mean} vs {want}"
            );
            let h = t.histogram(32, t.max_cavity_radiance() * 1.0001).unwrap();
            assert!((h.iter().sum::<f64>() - 1.0).abs() < 1e-9);
            assert_eq!(t.rgba().len(), 200 * 200 * 4);
            assert!(
                (t.plane_radiance() - 0.9 / std::f64::consts::PI * i.cos_theta()).abs() < 1e-12
            );
        }
    }

    #[test]
    fn glossy_texton_and_model_agree_and_zero_specular_is_matte() {
        // the orifice mean of a glossy texton: the glossy pit's exact single scattering plus an
        // interreflection that the core's model approximates within a few per cent
        let (psi, ti, to, po) = (80.0, 30.0, 20.0, 180.0);
        let t = Texton::glossy(0.8, psi, ti, 0.0, to, po, 96, 4, 0.2, 0.5, 0.3, 1.5, 1).unwrap();
        let exact = Model::pitted_glossy(0.8, psi, 1.0, 0.5, 0.3, 1.5, false).unwrap();
        let fast = Model::pitted_glossy(0.8, psi, 1.0, 0.5, 0.3, 1.5, true).unwrap();
        let v = exact.eval(ti, 0.0, to, po).unwrap();
        let w = fast.eval(ti, 0.0, to, po).unwrap();
        // the two models differ by the fixed cubature and by the word L→L→e (exact against the
        // patterned closure's, s² = 0.25 of it here)
        assert!((v[0] - w[0]).abs() < 3e-3 * v[0], "{v:?} vs {w:?}");
        let want = v[0] * rad(ti).cos();
        assert!(
            (t.pit_mean() - want).abs() < 0.03 * want,
            "{} vs {want}",
            t.pit_mean()
        );
        assert!(t.pit_mean_stderr().unwrap() > 0.0);
        assert!(exact.directional_albedo().is_nan());
        // s = 0: the matte model and texton
        let m0 = Model::pitted_glossy(0.8, psi, 1.0, 0.0, 0.3, 1.5, true).unwrap();
        let m = Model::pitted(0.8, psi, 1.0).unwrap();
        assert_eq!(
            m0.eval(ti, 0.0, to, po).unwrap(),
            m.eval(ti, 0.0, to, po).unwrap()
        );
        let t0 = Texton::glossy(0.8, psi, ti, 0.0, to, po, 32, 4, 0.2, 0.0, 0.0, 1.5, 1).unwrap();
        let tm = Texton::new(0.8, psi, ti, 0.0, to, po, 32, 4, 0.2).unwrap();
        assert_eq!(t0.radiance(), tm.radiance());
        // (the refusal of α = 0 with s > 0 is a JsError, which cannot be built off wasm; the core's
        // tests/glossy_imaging.rs checks it)
    }
}

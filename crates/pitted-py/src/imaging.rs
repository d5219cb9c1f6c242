//! Imaging: textons, histograms, layouts and textures.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::IntoPyArray;
use pitted::imaging::{
    self, Albedo, DiameterDistribution, HistogramSpec, Layout, LayoutKind, LayoutSpec, PixelRect,
    PlacedPit, Projection, RadianceHistogram, RenderStats, Scene, SpectralAlbedo, TextonRenderer,
    TextonSettings, TextureRenderer, TextureSettings,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::array::*;
use crate::brdf::Apertures;

/// The albedo of an image: a float (grey), three floats (linear sRGB) or, with `spectrum`, a
/// reflectance spectrum `[(nm, albedo), ...]` (rendered under D65, shown in linear sRGB).
pub(crate) fn image_albedo(
    albedo: &Bound<'_, PyAny>,
    spectrum: Option<Vec<(f64, f64)>>,
) -> PyResult<Albedo> {
    let a = if let Some(points) = spectrum {
        Albedo::Spectral(SpectralAlbedo::new(points).map_err(value_error)?)
    } else if let Ok(v) = albedo.extract::<f64>() {
        Albedo::Grey(v)
    } else if let Ok(v) = albedo.extract::<Vec<f64>>() {
        match v.as_slice() {
            [r, g, b] => Albedo::Rgb([*r, *g, *b]),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "albedo must be one value or three (R, G, B), got {} values",
                    v.len()
                )))
            }
        }
    } else {
        return Err(PyValueError::new_err(
            "albedo must be a number or a sequence of three (R, G, B)",
        ));
    };
    a.validate().map_err(value_error)?;
    Ok(a)
}

pub(crate) fn projection(name: &str) -> PyResult<Projection> {
    match name {
        "view" => Ok(Projection::View),
        "plane" => Ok(Projection::Plane),
        _ => Err(PyValueError::new_err(format!(
            "projection must be 'view' or 'plane', got '{name}'"
        ))),
    }
}

/// What textons and textures share, validated: the scene (directions, albedo) and the image's
/// size, sampling and projection. `image_setup` makes one; `texton_renderer` and
/// `texture_renderer` take it.
#[pyclass(name = "ImageSetup", module = "pitted._pitted", frozen)]
pub(crate) struct PyImageSetup {
    scene: Scene,
    width: usize,
    height: usize,
    samples_per_pixel: u32,
    projection: Projection,
    jitter_seed: Option<u64>,
    /// Whether the angles are in degrees (the texton's `aperture` too).
    degrees: bool,
}

/// Validates the scene of an image: a source at (theta_i, phi_i), a viewer at (theta_o, phi_o),
/// the albedo (`albedo` or `spectrum`), and `width × height` pixels of `samples_per_pixel`
/// stratified samples (jittered by `jitter_seed`; None: at the strata centres) in `projection`
/// "view" or "plane". Angles in degrees unless `degrees=False`.
#[pyfunction]
#[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, albedo=None, spectrum=None, width,
    height, samples_per_pixel, projection="view", jitter_seed, degrees=true))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn image_setup(
    py: Python<'_>,
    theta_i: f64,
    phi_i: f64,
    theta_o: f64,
    phi_o: f64,
    albedo: Option<Bound<'_, PyAny>>,
    spectrum: Option<Vec<(f64, f64)>>,
    width: usize,
    height: usize,
    samples_per_pixel: u32,
    projection: &str,
    jitter_seed: Option<u64>,
    degrees: bool,
) -> PyResult<PyImageSetup> {
    let albedo = albedo.unwrap_or_else(|| 1.0f64.into_pyobject(py).expect("float").into_any());
    let (i, e) = direction_pair(theta_i, phi_i, theta_o, phi_o, degrees).map_err(value_error)?;
    let scene = Scene::new(i, e, image_albedo(&albedo, spectrum)?);
    Ok(PyImageSetup {
        scene,
        width,
        height,
        samples_per_pixel,
        projection: self::projection(projection)?,
        jitter_seed,
        degrees,
    })
}

/// An image as a float32 array `(height, width)` or `(height, width, channels)`.
pub(crate) fn image_array(
    py: Python<'_>,
    h: usize,
    w: usize,
    nc: usize,
    data: Vec<f32>,
) -> PyResult<Py<PyAny>> {
    let shape: Vec<usize> = if nc == 1 { vec![h, w] } else { vec![h, w, nc] };
    let arr = ArrayD::from_shape_vec(IxDyn(&shape), data)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(arr.into_pyarray(py).into_any().unbind())
}

pub(crate) fn histogram_dict<'py>(
    py: Python<'py>,
    hist: &RadianceHistogram,
) -> PyResult<Bound<'py, PyDict>> {
    let n = hist.bins();
    let d = PyDict::new(py);
    let mut edges: Vec<f64> = (0..n).map(|k| hist.bin_edges(k).0).collect();
    edges.push(hist.range().1);
    let mut counts = Vec::with_capacity(3 * n);
    for k in 0..n {
        counts.extend_from_slice(&hist.counts(k));
    }
    let counts = ArrayD::from_shape_vec(IxDyn(&[n, 3]), counts)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let (below, above) = hist.out_of_range();
    d.set_item("edges", to_numpy(py, &[n + 1], edges)?)?;
    d.set_item("counts", counts.into_pyarray(py))?;
    d.set_item("below", below.to_vec())?;
    d.set_item("above", above.to_vec())?;
    d.set_item("excluded_plane_samples", hist.excluded_plane_samples())?;
    d.set_item("include_plane", hist.includes_plane())?;
    d.set_item("range", hist.range())?;
    Ok(d)
}

/// A texton or a texture renderer (the argument of `histogram`).
#[derive(FromPyObject)]
pub(crate) enum Renderer<'py> {
    Texton(Bound<'py, PyTextonRenderer>),
    Texture(Bound<'py, PyTextureRenderer>),
}

/// The area-weighted radiance histogram (luminance for colour) of a texton, or of a texture's
/// `window = (x, y, width, height)` (the whole image by default), as a dict: `bins` equal bins
/// over `range` (default `[0, largest sample]`), the plane around the pits included unless
/// `include_plane=False`.
#[pyfunction]
#[pyo3(signature = (renderer, bins=64, range=None, include_plane=true, window=None))]
pub(crate) fn histogram<'py>(
    py: Python<'py>,
    renderer: Renderer<'py>,
    bins: usize,
    range: Option<(f64, f64)>,
    include_plane: bool,
    window: Option<(usize, usize, usize, usize)>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = HistogramSpec {
        bins,
        range,
        include_plane,
    };
    let hist = match renderer {
        Renderer::Texton(t) => {
            if window.is_some() {
                return Err(PyValueError::new_err(
                    "window is for textures; a texton is one image",
                ));
            }
            let r = &t.get().renderer;
            interruptible(py, usize::MAX, |cancel| r.histogram_unless(&spec, cancel))?
        }
        Renderer::Texture(t) => {
            let r = &t.get().renderer;
            let rect = window.map(|(x, y, w, h)| PixelRect::new(x, y, w, h));
            interruptible(py, usize::MAX, |cancel| {
                r.histogram_unless(rect, &spec, cancel)
            })?
        }
    };
    let hist = hist
        .map_err(value_error)?
        .expect("a histogram is cancelled only by a signal, which returned above");
    histogram_dict(py, &hist)
}

/// A validated texton set-up (the Python `pitted.texton` / `pitted.texton_histogram` use it).
#[pyclass(name = "TextonRenderer", module = "pitted._pitted", frozen)]
pub(crate) struct PyTextonRenderer {
    pub(crate) renderer: TextonRenderer,
}

#[pymethods]
impl PyTextonRenderer {
    /// Renders the image: a dict of numpy arrays and statistics.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        // (one thread renders a texton row by row: Ctrl-C stops it between rows)
        let t = interruptible(py, usize::MAX, |cancel| self.renderer.render_unless(cancel))?
            .expect("a texton render is cancelled only by a signal, which returned above");
        let (w, h, nc) = (t.width(), t.height(), t.channels());
        let d = PyDict::new(py);
        d.set_item(
            "radiance",
            image_array(py, h, w, nc, t.radiance().to_vec())?,
        )?;
        d.set_item("single", image_array(py, h, w, nc, t.single().to_vec())?)?;
        d.set_item("multiple", image_array(py, h, w, nc, t.multiple())?)?;
        let mut classes = Vec::with_capacity(w * h * 3);
        for y in 0..h {
            for x in 0..w {
                classes.extend_from_slice(&t.class_fractions(x, y));
            }
        }
        d.set_item(
            "classes",
            image_array(py, h, w, 3, classes.iter().map(|&c| c as f32).collect())?,
        )?;
        d.set_item("samples_per_pixel", t.samples_per_pixel())?;
        d.set_item("pixel_size", t.pixel_size())?;
        d.set_item("plane_radiance", t.plane_radiance())?;
        d.set_item("mean_radiance", t.mean_radiance())?;
        d.set_item("orifice_mean_radiance", t.orifice_mean_radiance())?;
        d.set_item("orifice_mean_parts", t.orifice_mean_parts())?;
        d.set_item("orifice_fraction", t.orifice_fraction())?;
        d.set_item("sampled_orifice_fraction", t.sampled_orifice_fraction())?;
        d.set_item("class_samples", t.class_samples().to_vec())?;
        d.set_item("max_pixel", t.max_pixel())?;
        Ok(d)
    }
}

/// Validates a texton set-up: the image of one pit of unit sphere radius, aperture `aperture`
/// (in the set-up's angle unit), with `margin` orifice radii of plane around it, orthographic,
/// the set-up's `samples_per_pixel` (a perfect square) per pixel.
#[pyfunction]
#[pyo3(signature = (setup, *, aperture=90.0, margin=0.25))]
pub(crate) fn texton_renderer(
    setup: &PyImageSetup,
    aperture: f64,
    margin: f64,
) -> PyResult<PyTextonRenderer> {
    let settings = TextonSettings {
        width: setup.width,
        height: setup.height,
        samples_per_pixel: setup.samples_per_pixel,
        margin,
        projection: setup.projection,
        jitter_seed: setup.jitter_seed,
    };
    let renderer = TextonRenderer::new(angle(aperture, setup.degrees), &setup.scene, &settings)
        .map_err(value_error)?;
    Ok(PyTextonRenderer { renderer })
}

/// Pits on a periodic patch `[0, width) × [0, height)` (plane units, e.g. pixels): orifice centres
/// `x`, `y`, orifice diameters and apertures (degrees). `Layout(width, height, x, y, diameter,
/// aperture=90.0, *, degrees=True)` takes explicit pits (validated: inside the patch, not
/// overlapping); `pitted.layout(...)` generates one.
#[pyclass(name = "Layout", module = "pitted", frozen)]
pub(crate) struct PyLayout {
    pub(crate) layout: Layout,
}

#[pymethods]
impl PyLayout {
    #[new]
    #[pyo3(signature = (width, height, x, y, diameter, aperture=None, *, degrees=true))]
    #[allow(clippy::too_many_arguments)]
    fn new<'py>(
        py: Python<'py>,
        width: f64,
        height: f64,
        x: ArrayArg<'py>,
        y: ArrayArg<'py>,
        diameter: ArrayArg<'py>,
        aperture: Option<ArrayArg<'py>>,
        degrees: bool,
    ) -> PyResult<Self> {
        let aperture = match aperture {
            Some(a) => a,
            None => angle_default(90.0, degrees)
                .into_pyobject(py)?
                .as_any()
                .extract()?,
        };
        let views = vec![
            x.as_array(),
            y.as_array(),
            diameter.as_array(),
            aperture.as_array(),
        ];
        let (shape, ops) = broadcast(&views, &["x", "y", "diameter", "aperture"])?;
        let n: usize = shape.iter().product();
        let pits = (0..n)
            .map(|j| PlacedPit {
                x: ops[0].at(j),
                y: ops[1].at(j),
                diameter: ops[2].at(j),
                aperture: angle(ops[3].at(j), degrees),
            })
            .collect();
        let layout = Layout::from_pits(width, height, pits).map_err(value_error)?;
        Ok(PyLayout { layout })
    }
    /// Width of the patch.
    #[getter]
    fn width(&self) -> f64 {
        self.layout.width()
    }
    /// Height of the patch.
    #[getter]
    fn height(&self) -> f64 {
        self.layout.height()
    }
    /// Fraction of the patch covered by orifices.
    #[getter]
    fn coverage(&self) -> f64 {
        self.layout.coverage()
    }
    /// Orifice centres, x.
    #[getter]
    fn x(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |p| p.x)
    }
    /// Orifice centres, y.
    #[getter]
    fn y(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |p| p.y)
    }
    /// Orifice diameters.
    #[getter]
    fn diameter(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |p| p.diameter)
    }
    /// Apertures, degrees.
    #[getter]
    fn aperture(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.column(py, |p| p.aperture.to_degrees())
    }
    /// `[(aperture in degrees, orifice-area weight)]` of the distinct apertures.
    fn aperture_weights(&self) -> Vec<(f64, f64)> {
        self.layout
            .aperture_weights()
            .into_iter()
            .map(|(a, w)| (a.to_degrees(), w))
            .collect()
    }
    fn __len__(&self) -> usize {
        self.layout.pits().len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Layout(width={}, height={}, pits={}, coverage={:.4})",
            self.layout.width(),
            self.layout.height(),
            self.layout.pits().len(),
            self.layout.coverage()
        )
    }
}

impl PyLayout {
    fn column(&self, py: Python<'_>, f: impl Fn(&PlacedPit) -> f64) -> PyResult<Py<PyAny>> {
        let v: Vec<f64> = self.layout.pits().iter().map(f).collect();
        to_numpy(py, &[v.len()], v)
    }
}

/// Lays out non-overlapping pits on a periodic `width × height` patch (plane units) covering the
/// fraction `coverage` (in [0, 1)): `kind` "rsa" (random sequential adsorption), "hex" (hexagonal)
/// or "poisson" (Poisson disk); orifice diameters fixed (`diameter`), uniform
/// (`diameter_range=(min, max)`) or log-normal (`diameter_lognormal=(median, sigma)`); apertures
/// `aperture` (degrees) or `apertures=[(aperture, weight), ...]` or `aperture_range=(min, max)`;
/// `seed` makes it reproducible.
#[pyfunction]
#[pyo3(signature = (width, height, *, coverage, diameter=None, diameter_range=None,
    diameter_lognormal=None, aperture=None, apertures=None, aperture_range=None, kind="rsa", seed=1,
    degrees=true))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn layout(
    py: Python<'_>,
    width: f64,
    height: f64,
    coverage: f64,
    diameter: Option<f64>,
    diameter_range: Option<(f64, f64)>,
    diameter_lognormal: Option<(f64, f64)>,
    aperture: Option<f64>,
    apertures: Option<Vec<(f64, f64)>>,
    aperture_range: Option<(f64, f64)>,
    kind: &str,
    seed: u64,
    degrees: bool,
) -> PyResult<PyLayout> {
    let diameters = match (diameter, diameter_range, diameter_lognormal) {
        (Some(d), None, None) => DiameterDistribution::Fixed(d),
        (None, Some((min, max)), None) => DiameterDistribution::Uniform { min, max },
        (None, None, Some((median, sigma))) => DiameterDistribution::LogNormal { median, sigma },
        _ => {
            return Err(PyValueError::new_err(
                "give exactly one of diameter, diameter_range and diameter_lognormal",
            ))
        }
    };
    let apertures =
        Apertures::from_args(aperture.is_some(), apertures, aperture_range, degrees)?.distribution(
            angle(aperture.unwrap_or(angle_default(90.0, degrees)), degrees),
        );
    let kind = match kind {
        "rsa" => LayoutKind::RandomSequentialAdsorption,
        "hex" => LayoutKind::Hexagonal,
        "poisson" => LayoutKind::PoissonDisk,
        _ => {
            return Err(PyValueError::new_err(format!(
                "kind must be 'rsa', 'hex' or 'poisson', got '{kind}'"
            )))
        }
    };
    let spec = LayoutSpec {
        kind,
        width,
        height,
        coverage,
        diameters,
        apertures,
        seed,
    };
    let layout = py.detach(|| Layout::generate(&spec)).map_err(value_error)?;
    Ok(PyLayout { layout })
}

/// The periodic patch `(width, height)` in plane units that a `width × height` texture seen from
/// (theta_o, phi_o) shows exactly once (`height / cos θo` in the view projection): lay pits out on
/// it for a tileable texture whose mean radiance is exactly the model's.
#[pyfunction]
#[pyo3(signature = (width, height, theta_o, phi_o=0.0, *, projection="view", degrees=true))]
pub(crate) fn texture_domain(
    width: usize,
    height: usize,
    theta_o: f64,
    phi_o: f64,
    projection: &str,
    degrees: bool,
) -> PyResult<(f64, f64)> {
    let e = exitant(theta_o, phi_o, degrees).map_err(value_error)?;
    imaging::texture_domain(width, height, self::projection(projection)?, &e).map_err(value_error)
}

/// A validated texture set-up (the Python `pitted.texture` / `pitted.texture_histogram` use it).
#[pyclass(name = "TextureRenderer", module = "pitted._pitted", frozen)]
pub(crate) struct PyTextureRenderer {
    pub(crate) renderer: TextureRenderer,
}

pub(crate) fn stats_dict<'py>(
    py: Python<'py>,
    r: &TextureRenderer,
    stats: &imaging::RenderStats,
) -> PyResult<Bound<'py, PyDict>> {
    let nc = r.channels();
    let d = PyDict::new(py);
    d.set_item("mean_radiance", stats.mean_radiance(nc))?;
    d.set_item("model_radiance", r.model_radiance())?;
    d.set_item("plane_radiance", r.plane_radiance())?;
    d.set_item("coverage", r.coverage())?;
    d.set_item("cavity_fraction", stats.cavity_fraction())?;
    d.set_item("class_samples", stats.class_samples.to_vec())?;
    d.set_item("samples", stats.samples)?;
    d.set_item("max_channel", stats.max_channel)?;
    d.set_item("samples_per_pixel", r.samples_per_pixel())?;
    Ok(d)
}

pub(crate) fn rect(r: &TextureRenderer, window: Option<(usize, usize, usize, usize)>) -> PixelRect {
    match window {
        Some((x, y, w, h)) => PixelRect::new(x, y, w, h),
        None => PixelRect::new(0, 0, r.width(), r.height()),
    }
}

#[pymethods]
impl PyTextureRenderer {
    /// Renders `window = (x, y, width, height)` (the whole image by default): a dict with the
    /// statistics and, with `keep_pixels` (else the pixels are not kept: any image size, bounded
    /// memory), the float32 `radiance` array.
    #[pyo3(signature = (window=None, keep_pixels=true))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        window: Option<(usize, usize, usize, usize)>,
        keep_pixels: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.renderer;
        let rect = rect(r, window);
        // band by band, so that Ctrl-C stops it between bands (`interruptible`): ~2¹⁶ pixels, and
        // at least four rows per thread (the rows of a band are rendered in parallel)
        rect.check_inside(r.width(), r.height())
            .map_err(value_error)?;
        let band_rows = ((1usize << 16) / rect.width.max(1))
            .max(4 * rayon::current_num_threads())
            .clamp(1, rect.height.max(1));
        // (the bands run one after another, each on every thread: always worth a thread)
        let (stats, pixels) = interruptible(py, usize::MAX, |cancel| {
            let mut stats = RenderStats::default();
            let mut pixels = Vec::new();
            let (mut y, end) = (rect.y, rect.y + rect.height);
            loop {
                let rows = band_rows.min(end - y);
                let band = r.render_window(PixelRect::new(rect.x, y, rect.width, rows), None)?;
                stats.merge(&band.stats);
                if keep_pixels {
                    pixels.extend_from_slice(&band.radiance);
                }
                y += rows;
                if y >= end || cancel.load(std::sync::atomic::Ordering::Relaxed) {
                    break;
                }
            }
            Ok::<_, pitted::Error>((stats, pixels))
        })?
        .map_err(value_error)?;
        let d = stats_dict(py, r, &stats)?;
        if keep_pixels {
            d.set_item(
                "radiance",
                image_array(py, rect.height, rect.width, r.channels(), pixels)?,
            )?;
        }
        Ok(d)
    }
}

/// Validates a texture set-up: `layout` rendered with `setup` (one plane unit per pixel
/// horizontally).
#[pyfunction]
pub(crate) fn texture_renderer(
    py: Python<'_>,
    layout: &PyLayout,
    setup: &PyImageSetup,
) -> PyResult<PyTextureRenderer> {
    let settings = TextureSettings {
        width: setup.width,
        height: setup.height,
        samples_per_pixel: setup.samples_per_pixel,
        projection: setup.projection,
        jitter_seed: setup.jitter_seed,
    };
    let renderer = py
        .detach(|| TextureRenderer::new(&layout.layout, &setup.scene, &settings))
        .map_err(value_error)?;
    Ok(PyTextureRenderer { renderer })
}

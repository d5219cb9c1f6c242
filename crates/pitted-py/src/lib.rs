//! Python bindings of `pitted`: numpy in, numpy out.
//!
//! Every function broadcasts its array arguments against each other like a numpy ufunc (scalars,
//! lists and arrays of any numeric dtype are accepted and converted to float64), releases the GIL
//! while it computes, and evaluates large arrays in parallel (rayon). Rejected inputs raise
//! `ValueError` with the library's message, the text the `pitted` CLI prints after `error: `; for
//! arrays it is the message of the first offending element in C order.
//!
//! One module per section of the Python API: [`array`] (broadcasting, parallel evaluation,
//! conversions), [`brdf`] (the pitted models), [`reference`] (Oren–Nayar, Lambert), [`albedo`],
//! [`measured`] (data and readers), [`fitting`] and [`imaging`]. A new module is registered by one
//! line in the module init [`_pitted`] at the end of this file.

mod albedo;
mod array;
mod brdf;
mod fitting;
mod imaging;
mod measured;
mod mitsuba_tables;
mod reference;

use pyo3::prelude::*;

/// Reflectance of thoroughly pitted surfaces (Koenderink, van Doorn, Dana & Nayar, IJCV 1999):
/// the native extension behind the `pitted` package. The one module init: every function and
/// class of the modules above is registered here, one line each.
#[pymodule]
fn _pitted(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(brdf::brdf, m)?)?;
    m.add_function(wrap_pyfunction!(brdf::brdf_parts, m)?)?;
    m.add_function(wrap_pyfunction!(brdf::brdf_local, m)?)?;
    m.add_function(wrap_pyfunction!(reference::oren_nayar, m)?)?;
    m.add_function(wrap_pyfunction!(reference::lambert, m)?)?;
    m.add_function(wrap_pyfunction!(albedo::albedo, m)?)?;
    m.add_class::<measured::PyMeasurements>()?;
    m.add_class::<measured::PyCuret>()?;
    m.add_class::<fitting::NativeFit>()?;
    m.add_function(wrap_pyfunction!(measured::load_curet, m)?)?;
    m.add_function(wrap_pyfunction!(measured::load_nist, m)?)?;
    m.add_function(wrap_pyfunction!(measured::load_csv, m)?)?;
    m.add_function(wrap_pyfunction!(fitting::fit_many_native, m)?)?;
    m.add_function(wrap_pyfunction!(fitting::best_fit_index, m)?)?;
    m.add_class::<imaging::PyImageSetup>()?;
    m.add_class::<imaging::PyTextonRenderer>()?;
    m.add_class::<imaging::PyLayout>()?;
    m.add_class::<imaging::PyTextureRenderer>()?;
    m.add_function(wrap_pyfunction!(imaging::image_setup, m)?)?;
    m.add_function(wrap_pyfunction!(imaging::texton_renderer, m)?)?;
    m.add_function(wrap_pyfunction!(imaging::layout, m)?)?;
    m.add_function(wrap_pyfunction!(imaging::texture_domain, m)?)?;
    m.add_function(wrap_pyfunction!(imaging::texture_renderer, m)?)?;
    m.add_function(wrap_pyfunction!(imaging::histogram, m)?)?;
    mitsuba_tables::register(m)?;
    Ok(())
}

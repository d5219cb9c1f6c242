//! # pitted
//!
//! The reflectance of *thoroughly pitted surfaces*: a Lambertian material covered with spherical
//! concavities (Koenderink, van Doorn, Dana & Nayar, "Bidirectional Reflection Distribution Function
//! of Thoroughly Pitted Surfaces", IJCV 31(2/3), 1999).
//!
//! Conventions (MATH.md §1): mega-scale normal `(0, 0, 1)`; directions point away from the surface;
//! angles in radians; BRDFs in sr⁻¹; irradiances per unit normal irradiance.
//!
//! ```
//! use pitted::{Brdf, Direction, Exact, Surface};
//! let surface = Surface::single(0.8, 90f64.to_radians()).unwrap();
//! let model = Exact::new(surface);
//! let i = Direction::new(30f64.to_radians(), 0.0).unwrap();
//! let e = Direction::new(20f64.to_radians(), 0.0).unwrap();
//! let f = model.eval(&i, &e);
//! assert!((f.total - 0.27847463).abs() < 1e-8);
//! ```

#![warn(missing_docs)]

pub mod brdf;
// Private to the crate (issue 12); a few of their helpers are reached only by their own unit
// tests, and their bodies are being edited on another branch: prune those after that merge.
#[allow(dead_code)]
pub(crate) mod equal_caps;
mod error;
pub mod fitting;
mod geometry;
pub mod imaging;
pub mod measured;
mod pit;
pub(crate) mod quadrature;
#[allow(dead_code)]
pub(crate) mod spherical_caps;
mod surface;
pub mod tabulate;

// One path per public item: the main types at the root (their modules are private), everything
// else in its public module (`brdf`, `brdf::glossy`, `fitting`, `imaging`, `measured`, `tabulate`).
pub use brdf::closed::Closed;
pub use brdf::exact::Exact;
pub use brdf::lambert::Lambert;
pub use brdf::model::{Brdf, BrdfSample, BrdfValue, Effects};
pub use brdf::montecarlo::MonteCarlo;
pub use brdf::oren_nayar::{OrenNayar, OrenNayarVariant};
pub use brdf::pathtrace::PathTrace;
pub use error::{format_number, Error};
pub use geometry::{relative_azimuth, Direction, Vec3};
pub use pit::Pit;
pub use surface::{ApertureDistribution, Surface};

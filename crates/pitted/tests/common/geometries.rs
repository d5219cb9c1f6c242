//! The geometries at which the glossy-pit tests (`tests/glossy.rs`) and the release-only mirror
//! comparison (`examples/glossy_mirror.rs`, included there by path) evaluate the model, so that
//! what the example prints against path tracing (README) is what the tests check.

/// Geometries (θi, φi, θo, φo) in degrees: near-normal, the plane of incidence on both sides,
/// off-plane, the mirror direction, grazing. None is a retro-reflection (e = i), where the mirror
/// model diverges (`Error::Diverges`).
pub const GEOMETRIES: [(f64, f64, f64, f64); 7] = [
    (0.0, 0.0, 10.0, 0.0),
    (10.0, 0.0, 20.0, 30.0),
    (30.0, 0.0, 30.0, 180.0),
    (45.0, 0.0, 30.0, 90.0),
    (60.0, 0.0, 50.0, 0.0),
    (75.0, 0.0, 70.0, 180.0),
    (80.0, 0.0, 60.0, 150.0),
];

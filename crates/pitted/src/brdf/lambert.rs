//! The Lambertian reference: `f = ρ/π`.

use super::{Brdf, BrdfValue};
use crate::error::{check_unit_range, Error};
use crate::geometry::Direction;
use std::f64::consts::PI;

/// A Lambertian surface of albedo ρ ∈ [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lambert {
    albedo: f64,
}

impl Lambert {
    /// A validated Lambertian surface.
    pub fn new(albedo: f64) -> Result<Lambert, Error> {
        check_unit_range("albedo", albedo, 0.0, 1.0)?;
        Ok(Lambert { albedo })
    }
    /// The albedo ρ.
    pub fn albedo(&self) -> f64 {
        self.albedo
    }
}

impl Brdf for Lambert {
    fn name(&self) -> &'static str {
        "lambert"
    }
    fn eval(&self, _incident: &Direction, _exitant: &Direction) -> BrdfValue {
        BrdfValue::from_parts(self.albedo / PI, 0.0)
    }
}

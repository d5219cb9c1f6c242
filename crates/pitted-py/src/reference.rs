//! The reference models: Oren–Nayar and Lambert.

use pitted::{Brdf, Lambert, OrenNayar, OrenNayarVariant};
use pyo3::prelude::*;

use crate::array::*;

directions_function! {
    /// The Oren–Nayar BRDF (MATH.md §6), sr⁻¹: the full model with its interreflection term, or
    /// the qualitative model with `qualitative=True`. `albedo` ρ in [0, 1], roughness `sigma` in
    /// [0°, 90°] (radians with `degrees=False`); arrays broadcast like `brdf`.
    #[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, albedo=None, sigma=None,
        qualitative=false, degrees=true),
        text_signature = "(theta_i, phi_i, theta_o, phi_o, *, albedo=1.0, sigma=30.0, qualitative=False, degrees=True)")]
    fn oren_nayar(py, angles; albedo: Option<ArrayArg<'py>>, sigma: Option<ArrayArg<'py>>,
        qualitative: bool, degrees: bool) -> Py<PyAny> {
        let albedo = or_one(py, albedo)?;
        let sigma = or_scalar(py, sigma, angle_default(30.0, degrees))?;
        let variant = if qualitative {
            OrenNayarVariant::Qualitative
        } else {
            OrenNayarVariant::Full
        };
        let extra = [("albedo", albedo.as_array()), ("sigma", sigma.as_array())];
        broadcast_directions(angles, &extra, |shape, ops| {
            map_elements(py, shape, true, |j| {
                let model = OrenNayar::new(ops[4].at(j), angle(ops[5].at(j), degrees), variant)?;
                let (i, e) = directions(ops, j, degrees)?;
                Ok(model.checked_eval(&i, &e)?.total)
            })
        })
    }
}

directions_function! {
    /// The Lambertian BRDF ρ/π, sr⁻¹, broadcast over the directions (which are validated) and
    /// `albedo` in [0, 1].
    #[pyo3(signature = (theta_i, phi_i, theta_o, phi_o, *, albedo=None, degrees=true),
        text_signature = "(theta_i, phi_i, theta_o, phi_o, *, albedo=1.0, degrees=True)")]
    fn lambert(py, angles; albedo: Option<ArrayArg<'py>>, degrees: bool) -> Py<PyAny> {
        let albedo = or_one(py, albedo)?;
        let extra = [("albedo", albedo.as_array())];
        broadcast_directions(angles, &extra, |shape, ops| {
            map_elements(py, shape, true, |j| {
                let model = Lambert::new(ops[4].at(j))?;
                let (i, e) = directions(ops, j, degrees)?;
                Ok(model.checked_eval(&i, &e)?.total)
            })
        })
    }
}

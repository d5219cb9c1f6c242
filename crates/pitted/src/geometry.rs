//! Vectors and directions on the unit hemisphere above the mega-scale plane (MATH.md §1).
//!
//! The mega-scale normal is `n = (0, 0, 1)`. Directions point away from the surface.
//! Angles are in radians throughout the library.

use crate::error::{check_finite, Error};
use std::f64::consts::FRAC_PI_2;
use std::ops::{Add, Mul, Neg, Sub};

/// A 3-vector of `f64` (used for points on the unit sphere of normals and for directions).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Vec3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component (along the mega-scale normal).
    pub z: f64,
}

impl Vec3 {
    /// The mega-scale normal `(0, 0, 1)`.
    pub const Z: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 1.0,
    };

    /// A vector from its components.
    #[inline]
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 { x, y, z }
    }
    /// Dot product.
    #[inline]
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    #[inline]
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Euclidean length.
    #[inline]
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }
    /// This vector scaled to unit length.
    #[inline]
    pub fn normalized(self) -> Vec3 {
        self * (1.0 / self.norm())
    }
    /// Angle between two unit vectors, accurate for nearly parallel and nearly opposite vectors.
    #[inline]
    pub fn angle_to(self, o: Vec3) -> f64 {
        self.cross(o).norm().atan2(self.dot(o))
    }
    /// Two unit vectors `(b, c)` such that `(b, c, self)` is a right-handed orthonormal frame.
    /// `self` must be a unit vector.
    pub fn orthonormal_pair(self) -> (Vec3, Vec3) {
        // Duff et al. (2017), "Building an orthonormal basis, revisited": branch-free and continuous
        // except on the plane z = 0's sign change.
        let sign = 1.0f64.copysign(self.z);
        let a = -1.0 / (sign + self.z);
        let b = self.x * self.y * a;
        let t1 = Vec3::new(1.0 + sign * self.x * self.x * a, sign * b, -sign * self.x);
        let t2 = Vec3::new(b, sign + self.y * self.y * a, -self.y);
        (t1, t2)
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    #[inline]
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    #[inline]
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Mul<f64> for Vec3 {
    type Output = Vec3;
    #[inline]
    fn mul(self, s: f64) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    #[inline]
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

/// A direction in the upper hemisphere, given by co-elevation θ ∈ [0, π/2] from the normal and
/// azimuth φ (radians). Directions point away from the surface (towards the source or the viewer).
///
/// ```
/// use pitted::Direction;
/// let d = Direction::from_degrees(60.0, 90.0)?;
/// let v = d.vector(); // (sin θ cos φ, sin θ sin φ, cos θ)
/// assert!(v.x.abs() < 1e-15 && (v.y - 0.75f64.sqrt()).abs() < 1e-15 && (v.z - 0.5).abs() < 1e-15);
/// assert!(Direction::from_degrees(91.0, 0.0).is_err()); // below the horizon
/// # Ok::<(), pitted::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Direction {
    theta: f64,
    phi: f64,
}

impl Direction {
    /// A validated direction: θ must lie in [0, π/2] and φ must be finite (any value, taken mod 2π).
    /// `name` is used in the error (e.g. `"theta_i"`).
    pub fn new(theta: f64, phi: f64) -> Result<Self, Error> {
        Self::named(theta, phi, "theta", "phi")
    }

    /// As [`Direction::new`], naming the parameters in errors (`"theta_i"`, `"phi_i"`, ...).
    pub fn named(
        theta: f64,
        phi: f64,
        theta_name: &'static str,
        phi_name: &'static str,
    ) -> Result<Self, Error> {
        check_finite(phi_name, phi)?;
        crate::error::check_angle(theta_name, theta, 0.0, FRAC_PI_2, true, "[0°, 90°]")?;
        Ok(Direction {
            theta: theta.min(FRAC_PI_2),
            phi,
        })
    }

    /// A validated direction from degrees (θ ∈ [0°, 90°], φ finite), as the CLI and Python take
    /// them: `Direction::from_degrees(30.0, 180.0)`.
    pub fn from_degrees(theta_deg: f64, phi_deg: f64) -> Result<Self, Error> {
        Self::new(theta_deg.to_radians(), phi_deg.to_radians())
    }

    /// The normal direction θ = 0.
    pub const NORMAL: Direction = Direction {
        theta: 0.0,
        phi: 0.0,
    };

    /// A direction from a vector with non-negative z (normalised here). Fails for z < 0, zero or
    /// non-finite vectors.
    pub fn from_vector(v: Vec3) -> Result<Self, Error> {
        let n = v.norm();
        if !n.is_finite() || n == 0.0 {
            return Err(Error::invalid(
                "direction",
                "must be a finite non-zero vector",
            ));
        }
        let u = v * (1.0 / n);
        if u.z < 0.0 {
            return Err(Error::invalid(
                "direction",
                "must point into the upper hemisphere (z ≥ 0)",
            ));
        }
        let theta = (u.x.hypot(u.y)).atan2(u.z);
        let phi = u.y.atan2(u.x);
        Ok(Direction { theta, phi })
    }

    /// Co-elevation θ from the mega-scale normal, radians.
    #[inline]
    pub fn theta(&self) -> f64 {
        self.theta
    }
    /// Azimuth φ, radians.
    #[inline]
    pub fn phi(&self) -> f64 {
        self.phi
    }
    /// cos θ, clamped at zero.
    #[inline]
    pub fn cos_theta(&self) -> f64 {
        self.theta.cos().max(0.0)
    }
    /// The unit vector `(sin θ cos φ, sin θ sin φ, cos θ)`.
    #[inline]
    pub fn vector(&self) -> Vec3 {
        let (st, ct) = self.theta.sin_cos();
        let (sp, cp) = self.phi.sin_cos();
        Vec3::new(st * cp, st * sp, ct)
    }
    /// The same co-elevation with a different azimuth.
    #[inline]
    pub fn with_phi(&self, phi: f64) -> Direction {
        Direction {
            theta: self.theta,
            phi,
        }
    }
}

/// Where the ray `p + t d` (unit `d`, `p` inside or on the unit sphere about `center`) meets that
/// sphere again: the larger root t of |p + t d − center|² = 1; a rounding-negative discriminant
/// counts as a tangent ray.
pub(crate) fn sphere_exit(p: Vec3, d: Vec3, center: Vec3) -> Vec3 {
    let o = p - center;
    let b = o.dot(d);
    let c = o.dot(o) - 1.0;
    let t = -b + (b * b - c).max(0.0).sqrt();
    p + d * t
}

/// Azimuth difference Δφ = φo − φi reduced to [0, π] (the model is isotropic and mirror symmetric).
#[inline]
pub fn relative_azimuth(incident: &Direction, exitant: &Direction) -> f64 {
    let d = (exitant.phi - incident.phi).rem_euclid(2.0 * std::f64::consts::PI);
    if d > std::f64::consts::PI {
        2.0 * std::f64::consts::PI - d
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orthonormal_pair_is_orthonormal_and_right_handed() {
        for v in [
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(0.3, -0.4, 0.5).normalized(),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 0.3, -0.7).normalized(),
        ] {
            let (b, c) = v.orthonormal_pair();
            assert!((b.norm() - 1.0).abs() < 1e-15);
            assert!((c.norm() - 1.0).abs() < 1e-15);
            assert!(b.dot(c).abs() < 1e-15 && b.dot(v).abs() < 1e-15 && c.dot(v).abs() < 1e-15);
            assert!((b.cross(c) - v).norm() < 1e-15);
        }
    }

    #[test]
    fn direction_validation_names_parameter() {
        let err = Direction::named(2.0, 0.0, "theta_i", "phi_i").unwrap_err();
        assert!(err.to_string().contains("theta_i"), "{err}");
        assert!(Direction::named(f64::NAN, 0.0, "theta_o", "phi_o").is_err());
        assert!(Direction::named(0.3, f64::INFINITY, "theta_o", "phi_o").is_err());
        let d = Direction::from_vector(Vec3::new(1.0, 1.0, 1.0)).unwrap();
        assert!((d.theta() - (2f64.sqrt()).atan()).abs() < 1e-15);
    }

    #[test]
    fn relative_azimuth_reduces() {
        let a = Direction::new(0.1, 0.2).unwrap();
        let b = Direction::new(0.1, 0.2 + 1.5 * std::f64::consts::PI).unwrap();
        assert!((relative_azimuth(&a, &b) - 0.5 * std::f64::consts::PI).abs() < 1e-12);
    }
}

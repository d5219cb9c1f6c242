//! The mirror pit's pure-specular chains in closed form, by the chord geometry of a sphere
//! (MATH.md §8, "Mirror walls").
//!
//! A ray entering the sphere (unit radius, centre c) along −i at distance b from c stays in the plane
//! through c spanned by i and its offset w (w ⊥ i). Every chord makes the same angle γ = asin b with
//! the wall normal at both ends, and successive hit points advance by the central angle δ = π − 2γ, so
//! after k reflections the ray travels along `d_k = −sin(kδ) w − cos(kδ) i`. With the beam
//! parametrised by (b, χ) (polar about the axis through c, area b db dχ) and the exit direction in polar
//! coordinates about −i (dω = |sin kδ| · 2k/√(1 − b²) db dχ), the k-bounce BRDF of one pit (its orifice
//! of area π sin²Ψ as the mega-scale element) is the sum over the chords that leave towards e:
//!
//! `f_k(i, e) = Σ b cos γ (s F(cos γ; η))^k / (2k |sin kδ| π sin²Ψ cos θi cos θo)`.
//!
//! For a given e the plane is fixed (w = ∓ e⊥/|e⊥|, e⊥ the part of e normal to i) and kδ is Θ or 2π − Θ
//! with cos Θ = −e·i, sin Θ = |e⊥|; a chord counts if its entry point on the full sphere lies above
//! the orifice plane, its k hit points on the cavity (a contiguous arc of half-angle β_c of that plane's
//! great circle) and its next point above the plane again. Only finitely many k qualify except on the
//! single exit direction where kδ = 2β_c (the chords hugging the wall accumulate there), so the sum is
//! exact; k = 1 is the single scattering of the mirror limit (`s F(i·h) [h ∈ Ω] / (4π sin²Ψ cos θi cos θo)`).

use super::single::frame;
use super::wall::{fresnel_dielectric, Wall};
use crate::geometry::{Direction, Vec3};
use std::f64::consts::{FRAC_PI_2, PI};

/// The most reflections summed on one chord family (reached only within ~1e-5 rad of the direction
/// where the wall-hugging chords accumulate; there each further term is below 1e-10 of the sum).
const MAX_BOUNCES: usize = 100_000;

/// `Σ_{k ≥ min_bounces} f_k(i, e)` of a pit of aperture Ψ (radians) whose walls are mirrors of weight
/// `specular` s and index `ior` η (module docs), sr⁻¹; `i`, `e` unit vectors with the mega-scale normal
/// +z. Infinite where e = i and a chord family focuses there (the mirror's retro-reflection caustic);
/// 0 at or below the horizon.
pub(crate) fn mirror_chains(
    aperture: f64,
    specular: f64,
    ior: f64,
    i: Vec3,
    e: Vec3,
    min_bounces: usize,
) -> f64 {
    if i.z <= 0.0 || e.z <= 0.0 || specular == 0.0 {
        return 0.0;
    }
    let cp = if aperture == FRAC_PI_2 {
        0.0
    } else {
        aperture.cos()
    };
    let ei = e.dot(i);
    let perp = e - i * ei;
    let sin_t = perp.norm();
    let theta = sin_t.atan2(-ei);
    let norm = PI * aperture.sin().powi(2) * i.z * e.z;
    let mut total = 0.0;
    // the two chord families: offset w = −ê⊥ with kδ = Θ, and w = +ê⊥ with kδ = 2π − Θ
    for (sign, turn) in [(-1.0, theta), (1.0, 2.0 * PI - theta)] {
        if turn <= 0.0 {
            continue;
        }
        let wz = if sin_t > 0.0 {
            sign * perp.z / sin_t
        } else {
            // e = ±i: every plane through i; the caustic (handled below by |sin kδ| = 0)
            0.0
        };
        let rho_p = wz.hypot(i.z);
        if rho_p <= cp {
            continue; // the plane's great circle stays above the orifice plane
        }
        let beta = (cp / rho_p).acos();
        // angle (from i towards w) of the cavity arc's centre, the in-plane direction of −z
        let centre = (-wz).atan2(-i.z);
        let r = turn / (2.0 * beta);
        let k_hi = if (r - 1.0).abs() * (MAX_BOUNCES as f64) <= r {
            MAX_BOUNCES
        } else {
            ((r / (r - 1.0).abs()).floor() as usize + 1).min(MAX_BOUNCES)
        };
        let k_lo = min_bounces.max((turn / PI).floor() as usize + 1).max(1);
        for k in k_lo..=k_hi {
            let delta = turn / k as f64;
            if delta >= PI {
                continue;
            }
            // γ = (π − δ)/2; the first wall hit is at angle π − γ from i
            let cos_g = (0.5 * delta).sin();
            let b = (0.5 * delta).cos();
            let first = FRAC_PI_2 + 0.5 * delta;
            let psi1 = (first - centre + PI).rem_euclid(2.0 * PI) - PI;
            if psi1.abs() >= beta || psi1 - delta > -beta {
                continue; // the first hit is not on the cavity, or the ray did not enter by the orifice
            }
            let last = psi1 + (k - 1) as f64 * delta;
            if last >= beta || last + delta < beta {
                continue; // it leaves before k reflections, or stays for more
            }
            if sin_t == 0.0 {
                return f64::INFINITY;
            }
            let w = (specular * fresnel_dielectric(cos_g, ior)).powi(k as i32);
            total += b * cos_g * w / (2.0 * k as f64 * sin_t);
        }
    }
    total / norm
}

/// The mirror pit's pure-specular BRDF summed over the orders k ≥ `min_bounces` (1: with the single
/// scattering of the mirror limit, 2: its interreflections), sr⁻¹, for aperture Ψ (radians) and a
/// wall whose lobe is taken as a mirror of the wall's weight s and index η (its roughness is not
/// used); per pit, the orifice as the mega-scale element (module docs). Infinite on the
/// retro-reflection caustic e = i where a chord family focuses.
pub fn mirror_pit_chains(
    aperture: f64,
    wall: &Wall,
    incident: &Direction,
    exitant: &Direction,
    min_bounces: u32,
) -> f64 {
    let (i, e) = frame(incident, exitant);
    mirror_chains(
        aperture,
        wall.specular(),
        wall.ior(),
        i,
        e,
        min_bounces as usize,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::glossy::single::{lobe_integral, omega_caps, Rule};

    /// k = 1 against the single scattering of the mirror limit, `[h ∈ Ω] F(i·h)/(4π sin²Ψ cos θi cos θo)`
    /// (a different computation: the caps of Ω at the half vector).
    #[test]
    fn one_bounce_is_the_mirror_single_scattering() {
        let mut n = 0;
        for a in 0..12 {
            for b in 0..12 {
                for c in 0..8 {
                    let ti = 0.0213 + 1.5 * a as f64 / 12.0;
                    let to = 0.0371 + 1.47 * b as f64 / 12.0;
                    let dp = 0.013 + 3.1 * c as f64 / 7.0;
                    let psi = [0.4, 1.0, FRAC_PI_2][(a + b + c) % 3];
                    let i = Vec3::new(ti.sin(), 0.0, ti.cos());
                    let e = Vec3::new(to.sin() * dp.cos(), to.sin() * dp.sin(), to.cos());
                    let h = (i + e).normalized();
                    let caps = omega_caps(psi, i, e);
                    let inside = lobe_integral(&caps, i, e, 0.0, Rule::Fixed(2, 2));
                    let want = inside * fresnel_dielectric(i.dot(h), 1.5)
                        / (4.0 * PI * psi.sin().powi(2) * i.z * e.z);
                    let got = mirror_chains(psi, 1.0, 1.5, i, e, 1)
                        - mirror_chains(psi, 1.0, 1.5, i, e, 2);
                    assert!(
                        (got - want).abs() <= 1e-12 * want.max(1e-300),
                        "Ψ {psi} θi {ti} θo {to} Δφ {dp}: {got} vs {want}"
                    );
                    n += usize::from(want > 0.0);
                }
            }
        }
        assert!(n > 300, "{n}");
    }
}

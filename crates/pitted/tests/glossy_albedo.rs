//! The glossy surface's directional albedo (`Glossy::directional_albedo`) against references that
//! share none of its code: a midpoint rule over exit directions written here, the Fresnel
//! closed form of the mirror limit, the matte closed form, and a Monte Carlo of mirror chains in
//! the cavity (rays reflected at the sphere until they leave, in units of its standard error).

#[path = "common/midpoint.rs"]
mod midpoint;

use midpoint::polar_midpoint;
use pitted::brdf::glossy::{
    fresnel_dielectric, lobe_directional_albedo, Closure, Glossy, GlossySurface, Wall,
    MIN_ROUGHNESS,
};
use pitted::{Direction, Surface, Vec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::{FRAC_PI_2, PI};

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::from_degrees(theta_deg, phi_deg).unwrap()
}

/// The patterned closure's adaptive model (the one `pitted albedo` integrates).
fn model(rho: f64, psi_deg: f64, cov: f64, s: f64, alpha: f64) -> Glossy {
    let surface = Surface::single(rho, psi_deg.to_radians())
        .unwrap()
        .with_coverage(cov)
        .unwrap();
    Glossy::new(GlossySurface::new(surface, s, alpha, 1.5).unwrap())
        .with_tolerance(1e-7)
        .with_closure(Closure::Patterned)
}

#[test]
fn the_lobes_albedo_matches_a_midpoint_rule_over_exit_directions() {
    for alpha in [0.3, 0.15] {
        let wall = Wall::new(0.0, 1.0, alpha, 1.5).unwrap();
        for mu in [1.0, 0.6, 0.2f64] {
            let i = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
            let (cell, nodes) = polar_midpoint(FRAC_PI_2, 800, 800);
            let reference: f64 = nodes
                .map(|(t, p)| {
                    let o = Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
                    wall.lobe(Vec3::Z, i, o) * t.cos() * t.sin()
                })
                .sum::<f64>()
                * cell;
            let a = lobe_directional_albedo(mu, alpha, 1.5, 1e-10);
            assert!(
                ((a - reference) / reference).abs() < 2e-4,
                "α {alpha}, μ {mu}: {a} against the midpoint rule's {reference}"
            );
        }
    }
}

#[test]
fn the_lobes_albedo_tends_to_fresnel_as_the_lobe_sharpens() {
    // the mirror reflects F(μ) exactly; a lobe of width α differs by O(α²) off grazing
    for mu in [1.0, 0.7, 0.3] {
        let f = fresnel_dielectric(mu, 1.5);
        assert_eq!(lobe_directional_albedo(mu, 0.0, 1.5, 1e-10), f);
        for (alpha, tol) in [(1e-3, 1e-4), (1e-6, 1e-10), (MIN_ROUGHNESS, 1e-10)] {
            let a = lobe_directional_albedo(mu, alpha, 1.5, 1e-11);
            assert!(
                ((a - f) / f).abs() < tol,
                "μ {mu}, α {alpha:e}: {a} against F {f}"
            );
        }
    }
}

#[test]
fn a_matte_wall_gives_the_closed_form() {
    for (psi, cov, ti) in [(90.0, 1.0, 30.0), (40.0, 0.6, 60.0)] {
        let m = model(0.7, psi, cov, 0.0, 0.2);
        let a = m
            .directional_albedo(&dir(ti, 0.0), 1e-7, 1_000_000)
            .unwrap();
        let surface = Surface::single(0.7, f64::to_radians(psi))
            .unwrap()
            .with_coverage(cov)
            .unwrap();
        let closed = surface.directional_albedo();
        assert!(((a - closed) / closed).abs() < 1e-6, "{a} against {closed}");
    }
}

/// Issue 15, glossy albedo: the whole BRDF was integrated over exit directions, where the flat
/// plane's lobe is a peak of width α (a Dirac for α = 0, which no BRDF value carries): at α = 0
/// the plane's specular reflection was missing, at α = 1e-12 `pitted albedo` ran for over ten
/// minutes. Coverage 0 is the plane alone: `(1 − s)ρ + s A(μ)`, A → F(μ) for sharp lobes.
#[test]
fn regression_the_flat_planes_sharp_lobe_is_in_the_albedo() {
    let (rho, s) = (0.6, 0.5);
    for ti in [0.0, 45.0, 75.0] {
        let f = fresnel_dielectric(f64::to_radians(ti).cos(), 1.5);
        for alpha in [0.0, MIN_ROUGHNESS, 1e-6] {
            let a = model(rho, 60.0, 0.0, s, alpha)
                .directional_albedo(&dir(ti, 0.0), 1e-8, 1000)
                .unwrap();
            let expected = (1.0 - s) * rho + s * f;
            assert!(
                ((a - expected) / expected).abs() < 1e-9,
                "θ {ti}, α {alpha:e}: {a} against {expected}"
            );
        }
    }
}

/// The albedo of mirror pits (s = 1, α = 0) by a Monte Carlo of the chains: rays entering the
/// orifice uniformly along −i, reflected at the sphere with weight F(cos γ) until their chord
/// leaves through the orifice; `(mean, standard error)` of the escaping weight.
fn mirror_chains_albedo(psi: f64, ti: f64, rays: usize, seed: u64) -> (f64, f64) {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let i = Vec3::new(ti.sin(), 0.0, ti.cos());
    let centre = Vec3::new(0.0, 0.0, psi.cos());
    let (mut sum, mut sum2) = (0.0, 0.0);
    for _ in 0..rays {
        // a uniform point on the orifice disc (radius sin Ψ, in the plane z = 0)
        let (r, phi) = (
            psi.sin() * rng.random::<f64>().sqrt(),
            2.0 * PI * rng.random::<f64>(),
        );
        let mut p = Vec3::new(r * phi.cos(), r * phi.sin(), 0.0);
        let mut d = i * -1.0;
        let mut weight = 1.0;
        for _ in 0..1_000_000 {
            // the sphere's far intersection along d from p (inside or on the unit sphere)
            let w = p - centre;
            let b = w.dot(d);
            let t = -b + (b * b - w.dot(w) + 1.0).max(0.0).sqrt();
            let q = p + d * t;
            if q.z > 0.0 {
                break; // the chord leaves through the orifice plane
            }
            let n = (centre - q) * 1.0; // inward unit normal
            let c = -d.dot(n);
            weight *= fresnel_dielectric(c, 1.5);
            d = d + n * (2.0 * c);
            p = q;
        }
        sum += weight;
        sum2 += weight * weight;
    }
    let mean = sum / rays as f64;
    let var = (sum2 / rays as f64 - mean * mean).max(0.0);
    (mean, (var / rays as f64).sqrt())
}

/// Issue 15, glossy albedo: a shallow mirror pit reflects into a cone of half-angle 2Ψ about the
/// mirror direction, whose edge the quadrature stepped over: at Ψ = 5° it returned 0.42307 for
/// 0.42175 (tolerance 1e-5). The quadrature now splits at the cone's edge. Mirror walls' chains are
/// exact in the model, so its albedo is the chains' Monte Carlo's.
#[test]
fn regression_a_shallow_mirror_pits_albedo_keeps_its_cone() {
    for (psi, ti) in [(5.0, 30.0), (30.0, 10.0), (60.0, 45.0)] {
        let m = model(0.5, psi, 1.0, 1.0, 0.0);
        let a = m
            .directional_albedo(&dir(ti, 0.0), 1e-5, m.albedo_evaluations())
            .unwrap();
        let (mc, se) = mirror_chains_albedo(psi.to_radians(), ti.to_radians(), 400_000, 7);
        assert!(
            (a - mc).abs() < 4.0 * se + 1e-5,
            "Ψ {psi}, θ {ti}: {a} against the chains' {mc} ± {se}"
        );
    }
}

#[test]
fn the_budget_ends_the_quadrature_with_an_error_naming_the_tolerance() {
    let m = model(0.8, 90.0, 1.0, 0.5, 0.2);
    let msg = m
        .directional_albedo(&dir(30.0, 0.0), 1e-7, 500)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("tolerance 1e-7 was not reached within 500"),
        "{msg}"
    );
    let msg = m
        .directional_albedo(&dir(30.0, 0.0), 1e-9, 500)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("tolerance must be in [1e-8, 1)"), "{msg}");
}

/// An aperture distribution's albedo is the weighted sum of its apertures' (an identity of the
/// model, linear in the nodes): the distribution's quadrature splits at the cones of its shallowest
/// and deepest apertures only (with every node's cone, `pitted albedo --aperture-range 30:90
/// --specular 0.5` spent its budget at the default tolerance), each aperture's at its own.
#[test]
fn a_distributions_albedo_is_the_sum_of_its_apertures() {
    use pitted::ApertureDistribution;
    let dist = ApertureDistribution::Uniform {
        min: 2f64.to_radians(),
        max: 12f64.to_radians(),
        nodes: 4,
    };
    let surface = Surface::new(0.8, 1.0, dist).unwrap();
    let glossy = |s: Surface| {
        Glossy::new(GlossySurface::new(s, 0.5, 0.2, 1.5).unwrap())
            .with_tolerance(1e-7)
            .with_closure(Closure::Patterned)
    };
    let i = dir(30.0, 0.0);
    let whole = glossy(surface.clone())
        .directional_albedo(&i, 1e-5, 10_000_000)
        .unwrap();
    let sum: f64 = surface
        .aperture_nodes()
        .iter()
        .map(|&(a, w)| {
            let one = glossy(Surface::single(0.8, a).unwrap());
            w * one.directional_albedo(&i, 1e-5, 10_000_000).unwrap()
        })
        .sum();
    assert!(((whole - sum) / sum).abs() < 1e-5, "{whole} against {sum}");
}

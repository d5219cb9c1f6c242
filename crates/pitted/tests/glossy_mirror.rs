//! The mirror pit's interreflections by the chord geometry (MATH.md §8) against references that
//! share none of its code: brute-force 3-D mirror ray tracing written here (every order, energy into
//! a cone about the exitant direction), and the glossy path tracer at small roughness, in units of
//! its standard error (fixed seeds).

#[path = "common/mirror_beam.rs"]
mod mirror_beam;

#[path = "common/midpoint.rs"]
mod midpoint;

use midpoint::polar_midpoint;
use mirror_beam::mirror_beam;
use pitted::brdf::glossy::{mirror_pit_chains, Glossy, GlossyPathTrace, GlossySurface, Wall};
use pitted::{Brdf, Direction, Error, Surface, Vec3};

/// Energy per unit incident flux leaving a mirror pit (s = 1, η = 1.5) within `cone` rad of `e`
/// after at least two reflections, from an n × n stratified beam traced with 3-D reflections.
fn brute_force(psi: f64, i: Vec3, e: Vec3, n: usize, cone: f64) -> f64 {
    mirror_beam(psi, i, e, n, cone)[2..].iter().sum()
}

/// The chord formula's energy into the same cone: `∫_cone f cos θo dω / cos θi · cos θi` per unit
/// incident flux, by a polar midpoint rule about e.
fn chords_in_cone(psi: f64, inc: &Direction, e: Vec3, cone: f64) -> f64 {
    let wall = Wall::new(0.0, 1.0, 0.0, 1.5).unwrap();
    let (b1, b2) = e.orthonormal_pair();
    let (cell, nodes) = polar_midpoint(cone, 40, 80);
    let mut sum = 0.0;
    for (th, ph) in nodes {
        let d = e * th.cos() + (b1 * ph.cos() + b2 * ph.sin()) * th.sin();
        let f = mirror_pit_chains(psi, &wall, inc, &Direction::from_vector(d).unwrap(), 2);
        sum += f * d.z * th.sin();
    }
    sum * cell
}

#[test]
fn chords_carry_the_energy_that_brute_force_mirror_tracing_finds() {
    // (Ψ, θi, φi, θo, φo) in degrees: hemisphere at normal incidence (the two-bounce ring), an
    // oblique shallower pit in the plane and off it
    for &(psi, ti, pi, to, po) in &[
        (90.0f64, 0.0, 0.0, 12.0, 0.0),
        (60.0, 30.0, 0.0, 30.0, 180.0),
        (90.0, 45.0, 0.0, 30.0, 90.0),
    ] {
        let inc = Direction::from_degrees(ti, pi).unwrap();
        let e = Direction::from_degrees(to, po).unwrap().vector();
        let cone = 6f64.to_radians();
        let want = brute_force(psi.to_radians(), inc.vector(), e, 700, cone);
        let got = chords_in_cone(psi.to_radians(), &inc, e, cone);
        // the stratified beam's error is ~1/n of the energy in the cone
        assert!(
            (got - want).abs() < 0.02 * want && want > 1e-6,
            "Ψ {psi} ({ti},{pi})→({to},{po}): chords {got:.4e} brute force {want:.4e}"
        );
    }
}

#[test]
fn mirror_model_matches_path_tracing_at_small_roughness() {
    // s = 1 and a black body: the whole BRDF is pure-specular chains, which the mirror model has
    // exactly; the path tracer at α = 0.01 blurs them by ~1°, below its noise here (with the
    // fewest paths it takes at that roughness, 10/α²)
    let surface = Surface::single(0.0, 90f64.to_radians()).unwrap();
    let mirror = Glossy::new(GlossySurface::new(surface.clone(), 1.0, 0.0, 1.5).unwrap());
    let pt = GlossyPathTrace::new(
        GlossySurface::new(surface, 1.0, 0.01, 1.5).unwrap(),
        100_000,
        21,
    )
    .unwrap();
    for &(ti, to, po) in &[(0.0, 10.0, 0.0), (10.0, 20.0, 30.0), (75.0, 70.0, 180.0)] {
        let (i, e) = (
            Direction::from_degrees(ti, 0.0).unwrap(),
            Direction::from_degrees(to, po).unwrap(),
        );
        let v = mirror.eval(&i, &e);
        let est = pt.estimate(&i, &e);
        let z = (v.total - est.single - est.multiple) / est.total_stderr;
        assert!(
            z.abs() < 4.0,
            "({ti})→({to},{po}): {v:?} vs {est:?} (z {z:.1})"
        );
        assert!(v.multiple > 0.0, "({ti})→({to},{po}): no interreflection");
    }
}

#[test]
fn mirror_model_reduces_to_matte_and_diverges_only_on_the_caustic() {
    // s = 0 is the matte model whatever α
    let surface = Surface::single(0.7, 80f64.to_radians()).unwrap();
    let matte = pitted::Exact::new(surface.clone());
    let m0 = Glossy::new(GlossySurface::new(surface.clone(), 0.0, 0.0, 1.5).unwrap());
    let (i, e) = (
        Direction::from_degrees(30.0, 0.0).unwrap(),
        Direction::from_degrees(40.0, 120.0).unwrap(),
    );
    let (a, b) = (m0.eval(&i, &e).total, matte.eval(&i, &e).total);
    assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
    // a hemispherical mirror focuses its two-bounce ring on retro-reflection at normal incidence
    let hemi = Surface::single(0.5, 90f64.to_radians()).unwrap();
    let m = Glossy::new(GlossySurface::new(hemi, 1.0, 0.0, 1.5).unwrap());
    let n = Direction::from_degrees(0.0, 0.0).unwrap();
    assert!(matches!(
        m.checked_eval(&n, &n),
        Err(Error::Diverges { .. })
    ));
    assert!(m.eval(&n, &n).total.is_infinite());
    // next to it the value is finite and grows like 1/θo
    let f1 = m
        .eval(&n, &Direction::from_degrees(1.0, 0.0).unwrap())
        .multiple;
    let f2 = m
        .eval(&n, &Direction::from_degrees(0.5, 0.0).unwrap())
        .multiple;
    assert!(f1.is_finite() && (f2 / f1 - 2.0).abs() < 0.05, "{f1} {f2}");
    // reciprocal: the chord families of (i, e) and (e, i) are each other's reversal (geometries
    // with interreflected chords, checked to be non-zero)
    let wall = Wall::new(0.0, 1.0, 0.0, 1.5).unwrap();
    for &(psi, ti, pi, to, po) in &[
        (60.0f64, 10.0, 0.0, 20.0, 30.0),
        (90.0, 45.0, 0.0, 30.0, 90.0),
        (90.0, 0.0, 0.0, 10.0, 0.0),
        (60.0, 30.0, 0.0, 25.0, 170.0),
    ] {
        let (i, e) = (
            Direction::from_degrees(ti, pi).unwrap(),
            Direction::from_degrees(to, po).unwrap(),
        );
        let (a, b) = (
            mirror_pit_chains(psi.to_radians(), &wall, &i, &e, 2),
            mirror_pit_chains(psi.to_radians(), &wall, &e, &i, 2),
        );
        assert!(
            a > 0.0 && (a - b).abs() <= 1e-12 * a,
            "Ψ {psi} ({ti},{pi})→({to},{po}): {a} vs {b}"
        );
    }
}

//! Brute-force 3-D mirror ray tracing through one pit, shared by `tests/glossy_mirror.rs` and the
//! release-only `examples/mirror_bruteforce.rs` (included there by path): the independent
//! reference of the chord formula (MATH.md §8), sharing none of its code.

use pitted::brdf::glossy::fresnel_dielectric;
use pitted::Vec3;
use std::f64::consts::PI;

/// Energy per unit incident flux leaving a mirror pit of aperture `psi` rad (s = 1, η = 1.5)
/// within `cone` rad of the unit exitant vector `e`, for light from the unit vector `i`, by the
/// number of reflections k (slot `k.min(7)`, so slot 7 holds every k ≥ 7), from an n × n beam
/// stratified over the orifice disc and traced with 3-D reflections.
pub fn mirror_beam(psi: f64, i: Vec3, e: Vec3, n: usize, cone: f64) -> [f64; 8] {
    let c = Vec3::new(0.0, 0.0, psi.cos());
    let mut energy = [0.0f64; 8];
    for u in 0..n {
        for v in 0..n {
            let r = psi.sin() * ((u as f64 + 0.5) / n as f64).sqrt();
            let ph = 2.0 * PI * (v as f64 + 0.5) / n as f64;
            let (mut p, mut d, mut w, mut k) =
                (Vec3::new(r * ph.cos(), r * ph.sin(), 0.0), -i, 1.0, 0usize);
            loop {
                // the ray's next point on the unit sphere about c
                let o = p - c;
                let b = o.dot(d);
                let q = p + d * (-b + (b * b - o.dot(o) + 1.0).max(0.0).sqrt());
                if q.z > 0.0 || k > 10_000 {
                    break;
                }
                let m = (c - q).normalized();
                let cg = -d.dot(m);
                w *= fresnel_dielectric(cg, 1.5);
                d = d + m * (2.0 * cg);
                p = q;
                k += 1;
            }
            if d.dot(e) > cone.cos() {
                energy[k.min(7)] += w;
            }
        }
    }
    energy.map(|x| x / (n * n) as f64)
}

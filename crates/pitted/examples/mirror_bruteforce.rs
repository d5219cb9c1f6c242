//! Brute-force check of the mirror pit's chord formula (release only): traces a stratified beam of
//! rays through a mirror pit with 3-D reflections, and compares the energy leaving within a cone
//! about e after k reflections with the chord formula averaged over that cone.
//! `cargo run --release -p pitted --example mirror_bruteforce -- PSI TI PHI_I TO PHI_O [RAYS_SQRT] [CONE_DEG]`.

use pitted::brdf::glossy::{fresnel_dielectric, mirror_pit_chains, Wall};
use pitted::Direction;
use pitted::Vec3;
use std::f64::consts::PI;

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|x| x.parse().ok())
        .collect();
    let (psi, ti, pi, to, po) = (a[0].to_radians(), a[1], a[2], a[3], a[4]);
    let n = a.get(5).copied().unwrap_or(3000.0) as usize;
    let cone = a.get(6).copied().unwrap_or(3.0).to_radians();
    let inc = Direction::from_degrees(ti, pi).unwrap();
    let exi = Direction::from_degrees(to, po).unwrap();
    let (i, e) = (inc.vector(), exi.vector());
    let c = Vec3::new(0.0, 0.0, psi.cos());
    let r0 = psi.sin();
    let mut energy = [0.0f64; 8];
    for u in 0..n {
        for v in 0..n {
            // stratified points on the orifice disc
            let r = r0 * ((u as f64 + 0.5) / n as f64).sqrt();
            let ph = 2.0 * PI * (v as f64 + 0.5) / n as f64;
            let mut p = Vec3::new(r * ph.cos(), r * ph.sin(), 0.0);
            let mut d = -i;
            let mut w = 1.0;
            let mut k = 0usize;
            loop {
                let o = p - c;
                let b = o.dot(d);
                let t = -b + (b * b - (o.dot(o) - 1.0)).max(0.0).sqrt();
                let q = p + d * t;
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
            if k >= 1 && d.dot(e) > cone.cos() {
                energy[k.min(7)] += w;
            }
        }
    }
    // BRDF from the energy: (energy / rays) · cos θi · A / (Ω A cos θo cos θi)
    let omega = 2.0 * PI * (1.0 - cone.cos());
    let scale = 1.0 / ((n * n) as f64 * omega * e.z);
    // the chord formula averaged over the cone by a polar midpoint rule about e
    let wall = Wall::new(0.0, 1.0, 0.0, 1.5).unwrap();
    let (b1, b2) = e.orthonormal_pair();
    let (nr, na) = (60, 120);
    let mut avg = [0.0f64; 8];
    for a in 0..nr {
        let th = cone * (a as f64 + 0.5) / nr as f64;
        for b in 0..na {
            let ph = 2.0 * PI * (b as f64 + 0.5) / na as f64;
            let d = e * th.cos() + (b1 * ph.cos() + b2 * ph.sin()) * th.sin();
            if d.z <= 0.0 {
                continue;
            }
            let dd = Direction::from_vector(d).unwrap();
            let wgt = th.sin() * (cone / nr as f64) * (2.0 * PI / na as f64) * d.z / e.z / omega;
            for (k, slot) in avg.iter_mut().enumerate().take(7).skip(1) {
                let fk = mirror_pit_chains(psi, &wall, &inc, &dd, k as u32)
                    - mirror_pit_chains(psi, &wall, &inc, &dd, k as u32 + 1);
                *slot += fk * wgt;
            }
            avg[7] += mirror_pit_chains(psi, &wall, &inc, &dd, 7) * wgt;
        }
    }
    for k in 1..8 {
        println!(
            "k {k}{}: brute force {:.6e}  chords {:.6e}",
            if k == 7 { "+" } else { "" },
            energy[k] * scale,
            avg[k]
        );
    }
}

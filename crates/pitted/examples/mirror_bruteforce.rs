//! Brute-force check of the mirror pit's chord formula (release only): traces a stratified beam of
//! rays through a mirror pit with 3-D reflections, and compares the energy leaving within a cone
//! about e after k reflections with the chord formula averaged over that cone.
//! `cargo run --release -p pitted --example mirror_bruteforce -- PSI TI PHI_I TO PHI_O [RAYS_SQRT] [CONE_DEG]`.

#[path = "../tests/common/midpoint.rs"]
mod midpoint;
#[path = "../tests/common/mirror_beam.rs"]
mod mirror_beam;

use midpoint::polar_midpoint;
use mirror_beam::mirror_beam;
use pitted::brdf::glossy::{mirror_pit_chains, Wall};
use pitted::Direction;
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
    let energy = mirror_beam(psi, i, e, n, cone);
    // BRDF from the energy per unit flux: energy · cos θi · A / (Ω A cos θo cos θi)
    let omega = 2.0 * PI * (1.0 - cone.cos());
    let scale = 1.0 / (omega * e.z);
    // the chord formula averaged over the cone by a polar midpoint rule about e
    let wall = Wall::new(0.0, 1.0, 0.0, 1.5).unwrap();
    let (b1, b2) = e.orthonormal_pair();
    let (cell, nodes) = polar_midpoint(cone, 60, 120);
    let mut avg = [0.0f64; 8];
    for (th, ph) in nodes {
        let d = e * th.cos() + (b1 * ph.cos() + b2 * ph.sin()) * th.sin();
        if d.z <= 0.0 {
            continue;
        }
        let dd = Direction::from_vector(d).unwrap();
        let wgt = th.sin() * cell * d.z / e.z / omega;
        for (k, slot) in avg.iter_mut().enumerate().take(7).skip(1) {
            let fk = mirror_pit_chains(psi, &wall, &inc, &dd, k as u32)
                - mirror_pit_chains(psi, &wall, &inc, &dd, k as u32 + 1);
            *slot += fk * wgt;
        }
        avg[7] += mirror_pit_chains(psi, &wall, &inc, &dd, 7) * wgt;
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

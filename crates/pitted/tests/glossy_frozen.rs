//! The glossy model's values frozen before its speed work (issue 15): the fitting rule's `Glossy`
//! with the patterned and the hybrid closure, the adaptive cubature at a loose tolerance, and the
//! landing table's `landing`, `reflected`, `intermediate`, `seen` and
//! `one_body_bounce_correction`, at ~200 geometries × 7 walls, written by the code at main ada81f8
//! and rewritten twice since: when the patterned closure's one-body-bounce words were floored at 0
//! (34 of the 1400 `patterned` values moved, by at most 2.5e-3 of the total, on the mirror wall),
//! and when the landing ramp went to units of the pit's depth and τ̄ to a directly computed landed
//! fraction (the `patterned` values by at most 1.0e-3 relative on the mirror wall, 2.6e-4 on the
//! others; the hemisphere's landing fractions and patterns, and the wall with s = 1, unchanged),
//! and when the caps' arcs went to versines (shallow glossy pits: every value within 5.2e-12
//! relative, the rounding of arcs near tangency)
//! (`PITTED_WRITE_FROZEN=1 cargo test -p pitted --test glossy_frozen` rewrites
//! `tests/glossy_frozen.txt`). Faster code must give the same numbers to 1e-12 of the total.

use pitted::brdf::glossy::{Closure, Glossy, GlossySurface, LandingTable, LobeAlbedo};
use pitted::{ApertureDistribution, Brdf, Direction, Surface};
use std::f64::consts::PI;
use std::fmt::Write;

const FROZEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/glossy_frozen.txt");

/// The walls: (ρ, Ψ in degrees, coverage, s, α).
const WALLS: [(f64, f64, f64, f64, f64); 7] = [
    (0.8, 70.0, 0.9, 0.5, 0.15),
    (0.9, 30.0, 1.0, 0.2, 0.05),
    (0.6, 90.0, 1.0, 0.8, 0.5),
    (1.0, 12.0, 0.6, 0.3, 1.0),
    (0.5, 55.0, 1.0, 1.0, 0.3),
    (0.7, 45.0, 0.8, 0.4, 0.0),
    (0.95, 88.0, 1.0, 0.05, 0.01),
];

/// A fixed pseudo-random stream (64-bit LCG, top 53 bits).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// ~200 geometries: random up to 89°, every relative azimuth, and the edges (normal incidence,
/// the mirror and the retro-reflection directions, grazing, the horizon).
fn geometries() -> Vec<(Direction, Direction)> {
    let mut g = Vec::new();
    let d = |t: f64, p: f64| Direction::new(t.to_radians(), p.to_radians()).unwrap();
    for &(ti, to, dp) in &[
        (0.0, 0.0, 0.0),
        (0.0, 40.0, 30.0),
        (30.0, 30.0, 180.0),
        (30.0, 30.0, 0.0),
        (60.0, 60.0, 0.0),
        (75.0, 70.0, 180.0),
        (80.0, 80.0, 150.0),
        (89.9, 10.0, 90.0),
        (90.0, 45.0, 0.0),
        (45.0, 90.0, 120.0),
    ] {
        g.push((d(ti, 0.0), d(to, dp)));
    }
    let mut r = Lcg(15);
    while g.len() < 200 {
        let ti = 89.0 * r.next();
        let to = 89.0 * r.next();
        let pi = 360.0 * r.next();
        let dp = 360.0 * r.next();
        g.push((d(ti, pi), d(to, pi + dp)));
    }
    g
}

fn surface(&(rho, psi, cov, s, alpha): &(f64, f64, f64, f64, f64)) -> GlossySurface {
    let surface = Surface::new(rho, cov, ApertureDistribution::Single(psi.to_radians())).unwrap();
    GlossySurface::new(surface, s, alpha, 1.5).unwrap()
}

/// Every frozen value as `name value` lines.
fn values() -> Vec<(String, f64)> {
    let g = geometries();
    let mut out = Vec::new();
    for (w, wall) in WALLS.iter().enumerate() {
        let patterned = Glossy::new(surface(wall)).with_fixed_rule();
        let hybrid = patterned.clone().with_closure(Closure::Hybrid);
        for (k, (i, e)) in g.iter().enumerate() {
            out.push((format!("patterned.{w}.{k}"), patterned.eval(i, e).total));
            if k % 4 == 0 {
                out.push((format!("hybrid.{w}.{k}"), hybrid.eval(i, e).total));
            }
        }
        // pinned to the patterned closure (the default before the two-lobe word, which has its
        // own tests in tests/glossy_lobe_pair.rs)
        let adaptive = Glossy::new(surface(wall))
            .with_tolerance(1e-6)
            .with_closure(Closure::Patterned);
        for (k, (i, e)) in g.iter().enumerate().skip(10).step_by(40) {
            out.push((format!("adaptive.{w}.{k}"), adaptive.eval(i, e).total));
        }
        let (_, psi, _, _, alpha) = *wall;
        let lobe = LobeAlbedo::new(alpha, 1.5);
        let table = LandingTable::new(psi.to_radians(), alpha, 1.5, &lobe);
        out.push((format!("intermediate.{w}"), table.intermediate()));
        out.push((format!("hemispherical.{w}"), lobe.hemispherical()));
        for k in 0..24 {
            let theta = 0.5 * PI * k as f64 / 23.0;
            out.push((format!("landing.{w}.{k}"), table.landing(theta)));
            out.push((format!("reflected.{w}.{k}"), table.reflected(theta)));
            out.push((
                format!("directional.{w}.{k}"),
                lobe.directional(theta.cos()),
            ));
        }
        for (k, (i, e)) in g.iter().enumerate().step_by(5) {
            let o = Direction::new(e.theta(), e.phi() - i.phi())
                .unwrap()
                .vector();
            out.push((format!("seen.{w}.{k}"), table.seen(i.theta(), o)));
            out.push((
                format!("one_body.{w}.{k}"),
                table.one_body_bounce_correction(i, e),
            ));
        }
    }
    out
}

#[test]
fn glossy_values_are_the_frozen_ones() {
    let now = values();
    if std::env::var_os("PITTED_WRITE_FROZEN").is_some() {
        let mut text = String::new();
        for (name, v) in &now {
            writeln!(text, "{name} {v:e}").unwrap();
        }
        std::fs::write(FROZEN, text).unwrap();
        return;
    }
    let text = std::fs::read_to_string(FROZEN).unwrap();
    let frozen: Vec<(&str, f64)> = text
        .lines()
        .map(|l| {
            let (n, v) = l.split_once(' ').unwrap();
            (n, v.parse().unwrap())
        })
        .collect();
    assert_eq!(frozen.len(), now.len());
    // the scale of each wall's values: its largest total (a value is compared to 1e-12 of the
    // total it is part of; the table's entries to 1e-12 of the table's largest)
    let mut worst: f64 = 0.0;
    for ((name, old), (new_name, new)) in frozen.iter().zip(&now) {
        assert_eq!(*name, new_name);
        if !old.is_finite() {
            assert_eq!(old.to_bits(), new.to_bits(), "{name}: {old} vs {new}");
            continue;
        }
        let scale = if name.starts_with("patterned")
            || name.starts_with("hybrid")
            || name.starts_with("adaptive")
        {
            old.abs()
        } else {
            // table entries: of the order of the lobe's albedo (≤ 1), compared with its scale
            old.abs().max(1e-3)
        };
        let err = (new - old).abs() / scale.max(1e-300);
        worst = worst.max(if old == new { 0.0 } else { err });
        assert!(
            err <= 1e-12,
            "{name}: {new:e} vs frozen {old:e} ({err:.1e})"
        );
    }
    eprintln!(
        "worst relative change {worst:.2e} over {} values",
        now.len()
    );
}

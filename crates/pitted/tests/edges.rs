//! The exact BRDF at the edges of its domain (issue 10, MATH.md §9): tangent shadow circles, the
//! horizon (cos θ down to 1e-12 and θ = 90°), tiny apertures, i ≈ e, Δφ ∈ {0, 180°, 1e-9°} and
//! all of these at once, against an independent quadrature written here, against Monte Carlo in
//! units of its standard error, and by the identities (reciprocity, flat limit, continuity).
//! The divergence at the horizon is one error for every method.

mod common;
use pitted::brdf::pit_brdf;
use pitted::{
    ApertureDistribution, Brdf, Closed, Direction, Effects, Error, Exact, MonteCarlo, PathTrace,
    Pit, Surface,
};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::{FRAC_PI_2, PI};

// ---------------------------------------------------------------------------------------------
// Independent reference. On the ring of colatitude t = Ψ − w (w: distance from the rim, the
// variable in which the crescents along the rim are not thin relative to their own size), each
// condition is `cos(β − φ_d) ≥ K_d(w)` with K written without cancellation; the azimuthal
// integral is Gauss–Legendre on the exact arcs, the w-integral is adaptive Gauss–Legendre with
// a tolerance relative to the integral's size, on panels split where a ring is tangent to a
// boundary circle and where two boundary arcs cross (found by scanning and bisection here).
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy)]
struct Dir {
    c: f64,
    s: f64,
    phi: f64,
    /// shadow condition (true) or only facing, m·d ≥ 0 (false)
    shadow: bool,
}

impl Dir {
    /// Allowed half-width of azimuth about `phi` on the ring at distance w from the rim.
    fn half_width(&self, psi: f64, w: f64) -> f64 {
        let t = psi - w;
        let k = if self.shadow {
            // m·(2(n·d)d − n) ≥ −cos Ψ  ⇔  2cs sin t cos(β−φ) ≥ (cos t − cos Ψ) − 2c² cos t
            ((0.5 * (psi + t)).sin() * (0.5 * w).sin() - self.c * self.c * t.cos())
                / (self.c * self.s * t.sin())
        } else {
            -self.c * t.cos() / (self.s * t.sin())
        };
        if k.is_nan() || k <= -1.0 {
            PI
        } else if k >= 1.0 {
            0.0
        } else {
            k.acos()
        }
    }
    /// Whether the condition cuts K at all (its circle reaches into K).
    fn active(&self, psi: f64) -> bool {
        self.c.atan2(self.s) < psi
    }
    /// w at which a ring touches the boundary circle.
    fn tangent_w(&self, psi: f64) -> f64 {
        let half_gamma = self.c.atan2(self.s); // 90° − θ
        if self.shadow {
            // Ψ − |γ − Ψ|, without the cancellation that would misplace a thin crescent's tip
            let gamma = 2.0 * half_gamma;
            if gamma <= psi {
                gamma
            } else {
                2.0 * psi - gamma
            }
        } else {
            psi - half_gamma
        }
    }
}

struct Reference {
    psi: f64,
    i: Dir,
    e: Dir,
    nodes: Vec<(f64, f64)>,
}

impl Reference {
    /// `∫ (m·i)(m·e) / (cos θi cos θo)` over the allowed part of ring w, times sin t.
    fn ring(&self, w: f64) -> f64 {
        let t = self.psi - w;
        let (st, ct) = t.sin_cos();
        let wi = if self.i.active(self.psi) {
            self.i.half_width(self.psi, w)
        } else {
            PI
        };
        let we = if self.e.active(self.psi) {
            self.e.half_width(self.psi, w)
        } else {
            PI
        };
        if wi == 0.0 || we == 0.0 {
            return 0.0;
        }
        let (ti, te) = (self.i.s / self.i.c, self.e.s / self.e.c);
        let f = |b: f64| {
            (ct + st * ti * (b - self.i.phi).cos()) * (ct + st * te * (b - self.e.phi).cos())
        };
        // arcs as intervals on [−π, π) about φi = 0 and φe
        let inside = |b: f64, d: &Dir, half: f64| {
            let x = (b - d.phi + PI).rem_euclid(2.0 * PI) - PI;
            x.abs() <= half
        };
        let mut cuts = vec![-PI, PI];
        for (d, half) in [(&self.i, wi), (&self.e, we)] {
            if half < PI {
                for b in [d.phi - half, d.phi + half] {
                    cuts.push((b + PI).rem_euclid(2.0 * PI) - PI);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        let mut sum = 0.0;
        for c in cuts.windows(2) {
            let (a, b) = (c[0], c[1]);
            if b <= a {
                continue;
            }
            let mid = 0.5 * (a + b);
            if !(inside(mid, &self.i, wi) && inside(mid, &self.e, we)) {
                continue;
            }
            let pieces = ((b - a) / 0.5).ceil().max(1.0) as usize;
            let h = (b - a) / pieces as f64;
            for p in 0..pieces {
                let (lo, hi) = (a + p as f64 * h, a + (p + 1) as f64 * h);
                let (cm, hw) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                sum += hw
                    * self
                        .nodes
                        .iter()
                        .map(|&(x, wt)| wt * f(cm + hw * x))
                        .sum::<f64>();
            }
        }
        sum * st
    }

    fn panel(&self, a: f64, b: f64) -> f64 {
        // smoothstep: removes square-root behaviour at both ends
        let (c, h) = (0.5, 0.5);
        h * self
            .nodes
            .iter()
            .map(|&(x, wt)| {
                let s = c + h * x;
                let w = a + (b - a) * s * s * (3.0 - 2.0 * s);
                wt * self.ring(w) * (b - a) * 6.0 * s * (1.0 - s)
            })
            .sum::<f64>()
    }

    /// Global adaptive bisection of the panels (largest error first) to absolute `tol`, at most
    /// 3000 bisections.
    fn adaptive(&self, mut panels: Vec<(f64, f64, f64)>, tol: f64) -> f64 {
        let mut errs: Vec<f64> = vec![f64::INFINITY; panels.len()];
        for _ in 0..3000 {
            let (k, &e) = errs
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap();
            if e <= tol / panels.len() as f64 {
                break;
            }
            let (a, b, whole) = panels[k];
            let m = 0.5 * (a + b);
            if !(m > a && m < b) {
                errs[k] = 0.0;
                continue;
            }
            let (l, r) = (self.panel(a, m), self.panel(m, b));
            let err = (l + r - whole).abs();
            panels[k] = (a, m, l);
            errs[k] = err;
            panels.push((m, b, r));
            errs.push(err);
        }
        panels.iter().map(|p| p.2).sum()
    }

    /// w where two arc ends meet (a crossing of the boundary circles), by scan and bisection.
    fn crossings(&self, out: &mut Vec<f64>) {
        if !(self.i.active(self.psi) && self.e.active(self.psi)) {
            return;
        }
        let dphi = (self.e.phi - self.i.phi).abs();
        let eqs: [&dyn Fn(f64, f64) -> f64; 4] = [
            &|a, b| a + b - dphi,
            &|a, b| a - b - dphi,
            &|a, b| b - a - dphi,
            &|a, b| a + b - (2.0 * PI - dphi),
        ];
        for g in eqs {
            let h = |w: f64| {
                g(
                    self.i.half_width(self.psi, w),
                    self.e.half_width(self.psi, w),
                )
            };
            // a uniform scan, and a geometric one about the rim and the tangent rings, where
            // the arcs of a crescent thin as cos θ (down to 1e-17 of the aperture)
            let n = 400;
            let mut scan: Vec<f64> = (1..=n).map(|k| self.psi * k as f64 / n as f64).collect();
            let mut centres = vec![0.0];
            for d in [&self.i, &self.e] {
                centres.push(d.tangent_w(self.psi));
            }
            for c in centres {
                for k in 0..=72 {
                    let d = self.psi * 10f64.powf(-(k as f64) / 4.0);
                    scan.extend([c - d, c + d]);
                }
            }
            scan.retain(|w| *w > 0.0 && *w <= self.psi);
            scan.sort_by(f64::total_cmp);
            let mut prev = (0.0, h(0.0));
            for &w in &scan {
                let v = h(w);
                if prev.1.signum() != v.signum() {
                    let (mut lo, mut hi) = (prev.0, w);
                    for _ in 0..200 {
                        let mid = 0.5 * (lo + hi);
                        if mid <= lo || mid >= hi {
                            break;
                        }
                        if h(mid).signum() == prev.1.signum() {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    out.push(0.5 * (lo + hi));
                }
                prev = (w, v);
            }
        }
    }

    /// `∫_Ω (m·i)(m·e) dω / (sin²Ψ cos θi cos θo)`.
    fn reduced(&self) -> f64 {
        let mut cuts = vec![0.0, self.psi];
        for d in [&self.i, &self.e] {
            if d.active(self.psi) {
                cuts.push(d.tangent_w(self.psi));
            }
        }
        self.crossings(&mut cuts);
        // the thin crescents: also split at small multiples of the tangency scale
        cuts.retain(|w| *w >= 0.0 && *w <= self.psi);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let panels: Vec<(f64, f64, f64)> = cuts
            .windows(2)
            .filter(|c| c[1] > c[0])
            .map(|c| (c[0], c[1], self.panel(c[0], c[1])))
            .collect();
        let estimate: f64 = panels.iter().map(|p| p.2.abs()).sum();
        // relative to the integral, with a floor far below the interreflection term (whose
        // reduced size is π sin²Ψ ρ / 4): here the integral is the reduced one times sin²Ψ
        let s2 = self.psi.sin().powi(2);
        let tol = (1e-14 * estimate).max(1e-18 * s2 * s2);
        let total = self.adaptive(panels, tol);
        total / self.psi.sin().powi(2)
    }
}

fn reference_single(psi: f64, rho: f64, ti: f64, to: f64, dphi: f64, effects: Effects) -> f64 {
    let dir = |t: f64, phi: f64, shadow: bool| {
        let (s, c) = t.sin_cos();
        Dir { c, s, phi, shadow }
    };
    let r = Reference {
        psi,
        i: dir(ti, 0.0, effects.cast_shadow),
        e: dir(to, dphi, effects.interposition),
        nodes: common::gauss_legendre(32),
    };
    rho * r.reduced() / (PI * PI)
}

fn exact(psi: f64, rho: f64, ti: f64, to: f64, dphi: f64) -> pitted::BrdfValue {
    let pit = Pit::new(rho, psi).unwrap();
    let i = Direction::new(ti, 0.0).unwrap();
    let e = Direction::new(to, dphi).unwrap();
    pit_brdf(&pit, &i, &e, Effects::default())
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// An edge-biased geometry: (Ψ, θi, θo, Δφ), radians.
fn edge_geometry(rng: &mut Pcg64Mcg) -> (f64, f64, f64, f64) {
    let psi = match rng.random_range(0..6) {
        0 => FRAC_PI_2,
        1 => deg(10f64.powf(rng.random_range(-9.0..-1.0))),
        2 => 0.1 * (1.0 + [-1e-9, 0.0, 1e-9][rng.random_range(0..3)]),
        _ => deg(rng.random_range(1.0..90.0)),
    };
    let offsets = [0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6];
    let theta = |rng: &mut Pcg64Mcg| -> f64 {
        let t = match rng.random_range(0..5) {
            0 => FRAC_PI_2 - psi + deg(offsets[rng.random_range(0..offsets.len())]),
            1 => FRAC_PI_2 - 0.5 * psi + deg(offsets[rng.random_range(0..offsets.len())]),
            2 | 3 => (10f64.powf(rng.random_range(-12.0..-3.0))).acos(),
            _ => deg(rng.random_range(0.0..90.0)),
        };
        t.clamp(0.0, FRAC_PI_2)
    };
    let ti = theta(rng);
    let to = match rng.random_range(0..4) {
        0 => (ti + deg([0.0, 1e-12, 1e-9][rng.random_range(0..3)])).min(FRAC_PI_2),
        _ => theta(rng),
    };
    let dphi = match rng.random_range(0..5) {
        0 => 0.0,
        1 => PI,
        2 => deg(1e-9),
        _ => rng.random_range(0.0..PI),
    };
    (psi, ti, to, dphi)
}

fn diverges(ti: f64, to: f64, dphi: f64) -> bool {
    ti >= FRAC_PI_2 && to >= FRAC_PI_2 && dphi < PI
}

#[test]
fn edge_geometries_match_independent_quadrature() {
    let mut rng = Pcg64Mcg::seed_from_u64(10);
    let mut worst = (0.0f64, String::new());
    let mut n = 0;
    while n < 120 {
        let (psi, ti, to, dphi) = edge_geometry(&mut rng);
        if diverges(ti, to, dphi) {
            continue;
        }
        n += 1;
        let v = exact(psi, 1.0, ti, to, dphi);
        let reference = reference_single(psi, 1.0, ti, to, dphi, Effects::default());
        let err = (v.single - reference).abs() / v.total;
        let what = format!(
            "Ψ={:e}° θi=90°−{:e}° θo=90°−{:e}° Δφ={}°: exact {} reference {reference} (rel {err:e})",
            psi.to_degrees(),
            (FRAC_PI_2 - ti).to_degrees(),
            (FRAC_PI_2 - to).to_degrees(),
            dphi.to_degrees(),
            v.single
        );
        assert!(
            v.single >= 0.0 && v.multiple >= 0.0 && err <= 1e-10,
            "{what}"
        );
        if err > worst.0 {
            worst = (err, what);
        }
    }
    eprintln!("worst: {}", worst.1);
}

#[test]
fn issue_examples_are_right() {
    // tangency θi = 90° − Ψ with the viewer near grazing, both orders (issue 10, item 1)
    let psi = deg(5.842423955439649);
    let (a, b) = (deg(84.15757604456036), deg(89.999));
    let f = exact(psi, 1.0, a, b, deg(150.0)).total;
    let g = exact(psi, 1.0, b, a, deg(150.0)).total;
    let reference = reference_single(psi, 1.0, a, b, deg(150.0), Effects::default())
        + Pit::new(1.0, psi).unwrap().multiple_scattering_brdf();
    assert!(
        (f - reference).abs() <= 1e-10 * reference,
        "{f} vs {reference}"
    );
    assert!(
        (g - reference).abs() <= 1e-10 * reference,
        "{g} vs {reference}"
    );
    assert!((reference - 0.0847546).abs() < 1e-6);
    // near the horizon with a partly covered surface (item 3): the quadrature gives 5.66878
    let s = Surface::new(
        0.515009,
        0.877943,
        ApertureDistribution::Single(deg(39.006501)),
    )
    .unwrap();
    let i = Direction::new(deg(89.99971352110244), deg(241.106602)).unwrap();
    let e = Direction::new(deg(89.955191), deg(2.560212)).unwrap();
    let v = Exact::new(s.clone()).eval(&i, &e).total;
    assert!((v - 5.66878).abs() < 1e-4, "{v}");
    // continuity across the old interpolation boundary θ = 89.99942704° ± 1e-9°
    let t0 = deg(89.99942704);
    let below = Exact::new(s.clone())
        .eval(&Direction::new(t0 - deg(1e-9), 0.0).unwrap(), &e)
        .total;
    let above = Exact::new(s)
        .eval(&Direction::new(t0 + deg(1e-9), 0.0).unwrap(), &e)
        .total;
    assert!((below - above).abs() < 1e-6 * below, "{below} vs {above}");
    // Ψ = 0.1 rad, θi just past tangency, θo near grazing (item 1, general routine)
    let r = reference_single(
        0.1,
        1.0,
        FRAC_PI_2 - 0.1 + deg(1e-7),
        deg(89.999),
        deg(180.039),
        Effects::default(),
    );
    let x = exact(
        0.1,
        1.0,
        FRAC_PI_2 - 0.1 + deg(1e-7),
        deg(89.999),
        deg(180.039),
    );
    assert!(
        (x.single - r).abs() <= 1e-10 * x.total,
        "{} vs {r}",
        x.single
    );
}

#[test]
fn effect_switches_at_the_edges_match_quadrature() {
    let mut rng = Pcg64Mcg::seed_from_u64(11);
    let mut n = 0;
    while n < 40 {
        let (psi, ti, to, dphi) = edge_geometry(&mut rng);
        let effects = Effects {
            interreflection: true,
            cast_shadow: rng.random_bool(0.5),
            interposition: rng.random_bool(0.5),
        };
        if ti >= FRAC_PI_2 || to >= FRAC_PI_2 {
            continue;
        }
        n += 1;
        let pit = Pit::new(0.9, psi).unwrap();
        let v = pit_brdf(
            &pit,
            &Direction::new(ti, 0.0).unwrap(),
            &Direction::new(to, dphi).unwrap(),
            effects,
        );
        let reference = reference_single(psi, 0.9, ti, to, dphi, effects);
        let err = (v.single - reference).abs() / v.total;
        assert!(
            err <= 1e-10,
            "{effects:?} Ψ={psi} θi={ti} θo={to} Δφ={dphi}: {} vs {reference} ({err:e})",
            v.single
        );
    }
}

#[test]
fn reciprocal_and_continuous_at_the_edges() {
    let mut rng = Pcg64Mcg::seed_from_u64(12);
    for _ in 0..400 {
        let (psi, ti, to, dphi) = edge_geometry(&mut rng);
        if diverges(ti, to, dphi) {
            continue;
        }
        let f = exact(psi, 0.8, ti, to, dphi);
        let g = exact(psi, 0.8, to, ti, dphi);
        assert!(f.single >= 0.0 && f.multiple >= 0.0 && f.total.is_finite());
        assert!(
            (f.total - g.total).abs() <= 1e-10 * f.total,
            "Ψ={psi} θi={ti} θo={to} Δφ={dphi}: {} vs {}",
            f.total,
            g.total
        );
    }
    // across every switch of the implementation: the ring evaluation below cos θ = 1e-2, below
    // Ψ = 2e-3 rad and within 1e-5 of the tangencies; equal caps / general routine at Ψ = 0.1
    let step = |x: f64| x * 1e-13 + 1e-16;
    let cases: Vec<(f64, f64, f64, f64)> = vec![
        (0.7, (1e-2f64).acos(), 1.0, 2.0),
        (1.3, (1e-2f64).acos(), 1.4, 0.3),
        (2e-3, 1.0, 0.5, 1.0),
        (2e-3, 1.5, 1.4, 0.0),
        (0.1, 1.2, 1.45, 2.5),
        (0.1, FRAC_PI_2 - 0.1, 1.5, 3.0),
        (0.5, FRAC_PI_2 - 0.5 + 1e-5, 0.7, 2.9),
        (0.5, FRAC_PI_2 - 0.5 - 1e-5, 0.7, 2.9),
        (0.5, FRAC_PI_2 - 0.25 + 1e-5, 0.9, 1.0),
    ];
    for (psi, ti, to, dphi) in cases {
        for (p, t) in [(psi, ti), (psi * (1.0 + 1e-13), ti), (psi, ti + step(ti))] {
            let a = exact(p, 0.9, t, to, dphi).total;
            let b = exact(p * (1.0 - 1e-13), 0.9, t - step(t), to, dphi).total;
            assert!(
                (a - b).abs() <= 1e-10 * a,
                "jump at Ψ={p} θi={t}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn tiny_apertures_reach_the_flat_limit() {
    for psi in [1e-300, 1e-170, 1e-160, 1e-20] {
        for (ti, to, dphi) in [(0.3, 0.5, 1.0), (FRAC_PI_2, 0.5, 0.0), (1.2, FRAC_PI_2, PI)] {
            let v = exact(psi, 0.6, ti, to, dphi);
            let flat = 0.6 / PI;
            assert!(
                v.total.is_finite() && (v.total - flat).abs() <= 1e-10 * flat,
                "Ψ={psi}: {} vs {flat}",
                v.total
            );
        }
    }
    // shadows at cos θ ~ Ψ: the planar scaling limit, against the quadrature
    for psi in [deg(1e-9), 1e-7] {
        for k in [0.1, 0.7, 1.3] {
            let ti = (k * psi).acos();
            let v = exact(psi, 1.0, ti, ti, 0.4);
            let r = reference_single(psi, 1.0, ti, ti, 0.4, Effects::default());
            assert!(
                (v.single - r).abs() <= 1e-10 * v.total,
                "{} vs {r}",
                v.single
            );
        }
    }
    // surfaces: a weighted list and a uniform range containing tiny apertures
    let i = Direction::new(1.0, 0.0).unwrap();
    let e = Direction::new(0.4, 2.0).unwrap();
    for d in [
        ApertureDistribution::Weighted(vec![(1e-170, 1.0), (deg(30.0), 2.0)]),
        ApertureDistribution::Uniform {
            min: 1e-300,
            max: 1.0,
            nodes: 24,
        },
    ] {
        let s = Surface::new(0.7, 0.6, d).unwrap();
        let v = Exact::new(s.clone()).eval(&i, &e);
        let mut want = 0.0;
        for &(a, w) in s.aperture_nodes() {
            want += w * exact(a, 0.7, 1.0, 0.4, 2.0).total;
        }
        let want = 0.6 * want + 0.4 * 0.7 / PI;
        assert!(v.total.is_finite() && (v.total - want).abs() <= 1e-12 * want);
    }
}

#[test]
fn divergence_is_one_error_for_every_method() {
    let h = Surface::single(0.8, FRAC_PI_2).unwrap();
    let horizon = Direction::new(FRAC_PI_2, 0.0).unwrap();
    let models: Vec<Box<dyn Brdf>> = vec![
        Box::new(Exact::new(h.clone())),
        Box::new(Closed::new(h.clone()).unwrap()),
        Box::new(MonteCarlo::new(h.clone(), 1000, 1).unwrap()),
        Box::new(PathTrace::new(h.clone(), 1000, 1).unwrap()),
    ];
    for m in &models {
        let err = m.checked_eval(&horizon, &horizon).unwrap_err();
        assert!(matches!(err, Error::Diverges { .. }), "{}: {err}", m.name());
        assert!(err.to_string().starts_with("the BRDF diverges"), "{err}");
    }
    // with Δφ < 180° it diverges too (the crescents overlap), at Δφ = 180° it is finite
    let ex = Exact::new(Surface::single(0.8, deg(40.0)).unwrap());
    assert!(ex.checked_eval(&horizon, &horizon.with_phi(1.0)).is_err());
    let fwd = ex.eval(&horizon, &horizon.with_phi(PI));
    let d = Pit::new(0.8, deg(40.0)).unwrap().multiple_scattering_brdf();
    assert!((fwd.total - d).abs() <= 1e-12 * d, "{}", fwd.total);
    // the growth it stands for: f·cos θ tends to a constant in retro-reflection (cos θ of the
    // double θ, which near 90° is not the c it was made from)
    let at = |c: f64| {
        let d = Direction::new(c.acos(), 0.0).unwrap();
        ex.eval(&d, &d).single * d.theta().cos()
    };
    assert!((at(1e-10) - at(1e-12)).abs() < 1e-9 * at(1e-10));
    // without pits nothing diverges
    let flat = Exact::new(Surface::new(0.8, 0.0, ApertureDistribution::Single(1.0)).unwrap());
    assert!(flat.checked_eval(&horizon, &horizon).is_ok());
}

#[test]
fn stochastic_methods_at_grazing_agree_within_standard_errors() {
    let cases = [
        (deg(90.0), FRAC_PI_2, deg(60.0), 0.0),
        (deg(40.0), (1e-6f64).acos(), deg(70.0), 2.0),
        (deg(60.0), (1e-3f64).acos(), (2e-3f64).acos(), 0.3),
        (deg(30.0), FRAC_PI_2 - deg(30.0), deg(89.999), deg(150.0)),
    ];
    for (psi, ti, to, dphi) in cases {
        let s = Surface::single(0.9, psi).unwrap();
        let i = Direction::new(ti, 0.0).unwrap();
        let e = Direction::new(to, dphi).unwrap();
        let want = Exact::new(s.clone()).eval(&i, &e).total;
        for m in [
            Box::new(MonteCarlo::new(s.clone(), 20_000, 3).unwrap()) as Box<dyn Brdf>,
            Box::new(PathTrace::new(s.clone(), 20_000, 3).unwrap()),
        ] {
            let v = m.eval(&i, &e);
            let se = v.stderr.unwrap();
            assert!(v.total.is_finite() && se > 0.0, "{}: {v:?}", m.name());
            assert!(
                (v.total - want).abs() <= 4.0 * se,
                "{} at Ψ={psi} θi={ti} θo={to}: {} ± {se} vs {want}",
                m.name(),
                v.total
            );
        }
    }
    // the closed forms at grazing, hemisphere in the plane of incidence
    let h = Surface::single(0.7, FRAC_PI_2).unwrap();
    for (ti, to, dphi) in [
        (FRAC_PI_2, 0.4, 0.0),
        ((1e-9f64).acos(), (1e-12f64).acos(), 0.0),
        (FRAC_PI_2, FRAC_PI_2, PI),
    ] {
        let i = Direction::new(ti, 0.0).unwrap();
        let e = Direction::new(to, dphi).unwrap();
        let c = Closed::new(h.clone()).unwrap().eval(&i, &e).total;
        let x = Exact::new(h.clone()).eval(&i, &e).total;
        assert!(
            (c - x).abs() <= 1e-10 * x,
            "θi={ti} θo={to}: closed {c} exact {x}"
        );
    }
}

/// The classes the 10⁶-geometry reciprocity sweep found above 1e-10 (issue 10's residual gap): one
/// direction exactly at the horizon in forward scattering (the crossing of the two arcs in the
/// crescent of width 1e-16 was lost to rounding), both near grazing past the tangency at
/// Ψ ≈ 0.1 rad (the closed form, where Ω is the overlap of two crescents' tips), and tiny apertures
/// with the tips overlapping in a sliver of width ~κi·κo (a cancellation in the arc integral).
#[test]
fn sweep_failures_match_independent_quadrature_in_both_orders() {
    let cases: [(f64, f64, f64, f64); 11] = [
        (
            9.585256899111361e-1,
            1.091533481856782,
            FRAC_PI_2,
            3.0633994108998936,
        ),
        (
            7.190440302785518e-1,
            1.211274294202328,
            FRAC_PI_2,
            3.0599206321252495,
        ),
        (
            8.99745702443728e-1,
            FRAC_PI_2,
            1.120923475590486,
            2.395618422418519,
        ),
        (
            1e-1,
            1.5597597384614843,
            1.5597597384615018,
            2.972254340064457,
        ),
        (
            1e-1,
            1.55267554535268,
            1.5526755453701333,
            2.5471414681382814,
        ),
        (
            2.848073147067011e-1,
            1.5607439819882083,
            1.5607439819882258,
            PI,
        ),
        (2.3378116733037437e-8, 1.5707963267936917, FRAC_PI_2, PI),
        (7.607839623596331e-7, 1.5707963267442744, FRAC_PI_2, PI),
        (6.527383116937474e-5, 1.5707963256838497, FRAC_PI_2, PI),
        (1.1962799194419991e-4, 1.570796325326471, FRAC_PI_2, PI),
        (6.609805534985006e-4, 1.5707963092533794, FRAC_PI_2, PI),
    ];
    for (psi, ti, to, dphi) in cases {
        let f = exact(psi, 1.0, ti, to, dphi);
        let g = exact(psi, 1.0, to, ti, dphi);
        let r = reference_single(psi, 1.0, ti, to, dphi, Effects::default());
        for v in [f, g] {
            assert!(
                v.single >= 0.0 && (v.single - r).abs() <= 1e-10 * v.total,
                "Ψ={psi:e} θi={ti} θo={to} Δφ={dphi}: {} vs {r}",
                v.single
            );
        }
        assert!((f.total - g.total).abs() <= 1e-10 * f.total);
    }
}

/// Regression (the last failure of the 10⁷ sweep): an ordinary forward geometry of the
/// hemisphere where Ω is a nearly empty tip (f_single/ρ ≈ 6.5e-7 sr⁻¹). The closed form's
/// inclusion–exclusion leaves a residue of ~1e-15 of its O(1) terms, 1e-9 of this single part, which
/// is the whole BRDF when ρ is small enough that the interreflections (∝ ρ²) vanish.
#[test]
fn nearly_empty_region_is_exact_at_tiny_albedo() {
    let (psi, ti, to, dphi) = (
        FRAC_PI_2,
        1.370060011178624,
        1.1947781682134722,
        3.0791941485912395,
    );
    for albedo in [1.5e-5, 1.0] {
        let f = exact(psi, albedo, ti, to, dphi);
        let g = exact(psi, albedo, to, ti, dphi);
        let r = reference_single(psi, albedo, ti, to, dphi, Effects::default());
        for v in [f, g] {
            assert!(
                v.single >= 0.0 && (v.single - r).abs() <= 1e-10 * v.total,
                "ρ={albedo}: {} vs {r}",
                v.single
            );
        }
        assert!((f.total - g.total).abs() <= 1e-10 * f.total);
    }
}

/// Near grazing incidence with the viewer anywhere (moved here from tests/exact_brdf.rs, whose
/// quadrature is not accurate this close to the rim).
#[test]
fn near_grazing_incidence_matches_independent_quadrature() {
    for (psi, ti, to, dphi) in [
        (20.0, 89.9, 10.0, 45.0),
        (70.0, 89.999, 60.0, 120.0),
        (50.0, 89.9995, 40.0, 10.0),
    ] {
        let (psi, ti, to, dphi) = (deg(psi), deg(ti), deg(to), deg(dphi));
        let v = exact(psi, 0.7, ti, to, dphi);
        let r = reference_single(psi, 0.7, ti, to, dphi, Effects::default());
        assert!(
            (v.single - r).abs() <= 1e-10 * v.total,
            "Ψ={psi} θi={ti}: {} vs {r}",
            v.single
        );
    }
}

/// One direction exactly at θ = 90° (cos θ = 6.1e-17 as a double; the MERL export's cells below
/// the horizon), the other anywhere: the horizon limit (a line along the rim, MATH.md §9) where it
/// applies, the rings elsewhere.
#[test]
fn one_direction_at_the_horizon_matches_independent_quadrature() {
    let mut rng = Pcg64Mcg::seed_from_u64(14);
    for _ in 0..60 {
        let psi = match rng.random_range(0..3) {
            0 => FRAC_PI_2,
            1 => deg(rng.random_range(3.6..90.0)),
            _ => 10f64.powf(rng.random_range(-8.0..0.0)),
        };
        let other = match rng.random_range(0..3) {
            0 => 10f64.powf(rng.random_range(-9.0..-1.0)).acos(),
            _ => deg(rng.random_range(0.0..89.0)),
        };
        let dphi = match rng.random_range(0..3) {
            0 => PI,
            1 => 0.0,
            _ => rng.random_range(0.0..PI),
        };
        let (ti, to) = if rng.random_bool(0.5) {
            (FRAC_PI_2, other)
        } else {
            (other, FRAC_PI_2)
        };
        let f = exact(psi, 1.0, ti, to, dphi);
        let r = reference_single(psi, 1.0, ti, to, dphi, Effects::default());
        assert!(
            (f.single - r).abs() <= 1e-10 * f.total,
            "Ψ={psi:e} θi={ti} θo={to} Δφ={dphi}: {} vs {r}",
            f.single
        );
    }
}

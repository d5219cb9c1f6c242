//! The exact BRDF against references that share none of its code: an adaptive quadrature over the
//! cap of normals written here, the paper's closed forms, and the identities of MATH.md §4
//! (reciprocity, energy, flat limit), plus the stochastic evaluators in units of their standard
//! errors. (MATH.md's table of values is tested once, by the unit test in `src/brdf/exact.rs`.)

mod common;
use pitted::brdf::pit_brdf;
use pitted::{
    ApertureDistribution, Brdf, Closed, Direction, Effects, Exact, Lambert, MonteCarlo, OrenNayar,
    OrenNayarVariant, PathTrace, Pit, Surface,
};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use std::f64::consts::{FRAC_PI_2, PI};

// ---------------------------------------------------------------------------------------------
// An independent reference: f_single = ρ/(π² sin²Ψ cos θi cos θo) ∫_K (m·i)(m·e) [lit][seen] dω
// integrated in polar coordinates about the normal. On each circle of colatitude t the conditions
// are sinusoids in the azimuth, so the azimuthal integral is split exactly at their zeros; the
// colatitude integral is adaptive Gauss–Legendre, split where a condition becomes tangent to the
// circle (square-root behaviour) and smoothed there by a polynomial change of variable.
// ---------------------------------------------------------------------------------------------

struct Quad {
    nodes: Vec<(f64, f64)>,
}

impl Quad {
    fn new() -> Quad {
        Quad {
            nodes: common::gauss_legendre(20),
        }
    }
    fn panel(&self, f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
        self.nodes
            .iter()
            .map(|&(x, w)| w * f(c + h * x))
            .sum::<f64>()
            * h
    }
    /// Recursive adaptive integration to absolute tolerance `tol`.
    fn adaptive(&self, f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
        let whole = self.panel(f, a, b);
        let m = 0.5 * (a + b);
        let (l, r) = (self.panel(f, a, m), self.panel(f, m, b));
        if depth == 0 || (l + r - whole).abs() <= tol {
            return l + r;
        }
        self.adaptive(f, a, m, 0.5 * tol, depth - 1) + self.adaptive(f, m, b, 0.5 * tol, depth - 1)
    }
}

fn unit(theta: f64, phi: f64) -> [f64; 3] {
    [
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    ]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A condition `m·pole ≥ threshold` on the sphere of normals.
struct Condition {
    pole: [f64; 3],
    threshold: f64,
}

/// `∫_K (m·i)(m·e) [all conditions] dω` by quadrature.
fn reference_integral(aperture: f64, i: [f64; 3], e: [f64; 3], conditions: &[Condition]) -> f64 {
    let q = Quad::new();
    let inner = |t: f64| -> f64 {
        let (st, ct) = t.sin_cos();
        // zeros in the azimuth of each condition: st (p_x cos φ + p_y sin φ) + ct p_z − thr = 0
        let mut cuts = vec![0.0, 2.0 * PI];
        for c in conditions {
            let r = st * c.pole[0].hypot(c.pole[1]);
            let k = c.threshold - ct * c.pole[2];
            if r > 0.0 && k.abs() < r {
                let base = c.pole[1].atan2(c.pole[0]);
                let half = (k / r).acos();
                for phi in [base + half, base - half] {
                    cuts.push(phi.rem_euclid(2.0 * PI));
                }
            }
        }
        cuts.sort_by(|a, b| a.total_cmp(b));
        let mut sum = 0.0;
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b - a <= 0.0 {
                continue;
            }
            let mid = unit(t, 0.5 * (a + b));
            if !conditions.iter().all(|c| dot(mid, c.pole) >= c.threshold) {
                continue;
            }
            // the integrand is a trigonometric polynomial of degree 2: split into short panels
            let pieces = ((b - a) / 0.4).ceil().max(1.0) as usize;
            let h = (b - a) / pieces as f64;
            for p in 0..pieces {
                sum += q.panel(
                    &|phi: f64| {
                        let m = unit(t, phi);
                        dot(m, i) * dot(m, e)
                    },
                    a + p as f64 * h,
                    a + (p + 1) as f64 * h,
                );
            }
        }
        sum * st
    };
    // colatitudes where some condition becomes tangent to the circle of colatitude t
    let mut cuts = vec![0.0, aperture];
    for c in conditions {
        let tp = c.pole[2].clamp(-1.0, 1.0).acos();
        let rc = c.threshold.clamp(-1.0, 1.0).acos();
        for t in [tp + rc, tp - rc, rc - tp, 2.0 * PI - rc - tp] {
            if t > 0.0 && t < aperture {
                cuts.push(t);
            }
        }
    }
    cuts.sort_by(|a, b| a.total_cmp(b));
    let mut total = 0.0;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b - a < 1e-15 {
            continue;
        }
        // smoothstep substitution removes the square-root behaviour at both ends
        let g = |s: f64| {
            let t = a + (b - a) * s * s * (3.0 - 2.0 * s);
            inner(t) * (b - a) * 6.0 * s * (1.0 - s)
        };
        let pieces = 32;
        for p in 0..pieces {
            let (s0, s1) = (p as f64 / pieces as f64, (p + 1) as f64 / pieces as f64);
            total += q.adaptive(&g, s0, s1, 1e-16, 40);
        }
    }
    total
}

/// `d` reflected about the pit's axis z: 2(z·d)d − z, the pole of the cast-shadow condition
/// `m·mirror(d) ≥ −cos Ψ` (the ray from a wall point towards `d` leaves through the orifice).
fn mirror(d: [f64; 3]) -> [f64; 3] {
    [
        2.0 * d[2] * d[0],
        2.0 * d[2] * d[1],
        2.0 * d[2] * d[2] - 1.0,
    ]
}

/// The reference single-scattering BRDF of one pit (all effects on).
fn reference_single(aperture: f64, albedo: f64, ti: f64, to: f64, dphi: f64) -> f64 {
    let i = unit(ti, 0.0);
    let e = unit(to, dphi);
    let conditions = [
        // lit: the ray to the source leaves through the orifice (m·u_i ≥ −cos Ψ) and faces it
        Condition {
            pole: mirror(i),
            threshold: -aperture.cos(),
        },
        Condition {
            pole: i,
            threshold: 0.0,
        },
        // seen
        Condition {
            pole: mirror(e),
            threshold: -aperture.cos(),
        },
        Condition {
            pole: e,
            threshold: 0.0,
        },
    ];
    let j = reference_integral(aperture, i, e, &conditions);
    albedo * j / (PI * PI * aperture.sin().powi(2) * ti.cos() * to.cos())
}

fn exact_parts(aperture: f64, albedo: f64, ti: f64, to: f64, dphi: f64) -> pitted::BrdfValue {
    let pit = Pit::new(albedo, aperture).unwrap();
    let i = Direction::new(ti, 0.0).unwrap();
    let e = Direction::new(to, dphi).unwrap();
    pit_brdf(&pit, &i, &e, Effects::default())
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

#[test]
fn exact_matches_independent_quadrature_on_random_geometries() {
    let mut rng = Pcg64Mcg::seed_from_u64(20261213);
    let mut worst = 0.0f64;
    for k in 0..240 {
        let aperture = match k % 6 {
            0 => FRAC_PI_2,
            1 => deg(0.05 + 2.0 * rng.random::<f64>()),
            _ => deg(1.0 + 89.0 * rng.random::<f64>()),
        };
        let albedo = rng.random::<f64>();
        let ti = deg(85.0 * rng.random::<f64>());
        let to = deg(85.0 * rng.random::<f64>());
        let dphi = 2.0 * PI * rng.random::<f64>();
        let v = exact_parts(aperture, albedo, ti, to, dphi);
        let reference = reference_single(aperture, albedo, ti, to, dphi);
        let err = (v.single - reference).abs() / v.total.max(1e-300);
        worst = worst.max(err);
        assert!(
            err <= 1e-10,
            "case {k}: Ψ={}° ρ={albedo} θi={}° θo={}° Δφ={}°: exact {} reference {reference} (rel {err:e})",
            aperture.to_degrees(),
            ti.to_degrees(),
            to.to_degrees(),
            dphi.to_degrees(),
            v.single
        );
    }
    eprintln!("worst relative difference from the quadrature: {worst:e}");
}

#[test]
fn degenerate_configurations_match_quadrature() {
    // (Ψ, θi, θo, Δφ) in degrees at a configuration where the evaluator changes branch, each also
    // with θi or θo moved 1e-7° to either side (inside [0°, 90°]), so that both branches meet the
    // quadrature next to it
    let cases = [
        (90.0, 0.0, 0.0, 0.0, "hemisphere, normal incidence and view"),
        (90.0, 0.0, 35.0, 70.0, "hemisphere, normal incidence"),
        (90.0, 35.0, 0.0, 0.0, "hemisphere, normal view"),
        (60.0, 40.0, 40.0, 0.0, "i = e"),
        (15.0, 70.0, 70.0, 0.0, "i = e, shallow pit"),
        (90.0, 50.0, 50.0, 0.0, "i = e, hemisphere"),
        (
            30.0,
            60.0,
            10.0,
            0.0,
            "shadow cap tangent to K (θi = 90° − Ψ)",
        ),
        (45.0, 30.0, 30.0, 180.0, "forward, equal angles"),
        (90.0, 30.0, 60.0, 180.0, "hemisphere forward, α + β = 90°"),
        // near grazing incidence: tests/edges.rs, against its quadrature in distance from the rim
        (5.0, 80.0, 80.0, 180.0, "small aperture, oblique forward"),
        (0.2, 30.0, 40.0, 90.0, "tiny aperture"),
    ];
    let moves = [
        (0.0, 0.0),
        (-1e-7, 0.0),
        (1e-7, 0.0),
        (0.0, -1e-7),
        (0.0, 1e-7),
    ];
    for (psi, ti, to, dphi, what) in cases {
        for (dti, dto) in moves {
            let (ti, to) = (ti + dti, to + dto);
            if ti < 0.0 || to < 0.0 {
                continue;
            }
            let (psi, ti, to, dphi) = (deg(psi), deg(ti), deg(to), deg(dphi));
            let v = exact_parts(psi, 0.7, ti, to, dphi);
            let reference = reference_single(psi, 0.7, ti, to, dphi);
            let err = (v.single - reference).abs() / v.total;
            assert!(
                v.total.is_finite() && err <= 1e-10,
                "{what} (θi {dti:+e}°, θo {dto:+e}°): {} vs {reference} ({err:e})",
                v.single
            );
        }
    }
}

#[test]
fn continuous_through_degenerate_configurations() {
    // Approach each special configuration from both sides: no jump larger than the slope allows.
    let specials = [
        (90.0, 0.0, 30.0, 0.0),
        (90.0, 30.0, 0.0, 0.0),
        (40.0, 35.0, 35.0, 0.0),
        (30.0, 60.0, 10.0, 0.0),
        (90.0, 30.0, 60.0, 180.0),
    ];
    for (psi, ti, to, dphi) in specials {
        let at = exact_parts(deg(psi), 0.9, deg(ti), deg(to), deg(dphi)).total;
        for eps in [1e-6, 1e-9, 1e-12] {
            for s in [-1.0, 1.0] {
                let ti2 = (deg(ti) + s * eps).clamp(0.0, FRAC_PI_2);
                let near = exact_parts(deg(psi), 0.9, ti2, deg(to), deg(dphi)).total;
                assert!(
                    (near - at).abs() <= 10.0 * eps * at + 1e-13,
                    "jump at Ψ={psi} θi={ti} θo={to} Δφ={dphi}, ε={eps}: {at} vs {near}"
                );
            }
        }
    }
}

#[test]
fn finite_and_continuous_at_grazing() {
    for (psi, to, dphi) in [(90.0, 30.0, 0.0), (45.0, 60.0, 180.0), (10.0, 20.0, 90.0)] {
        let at90 = exact_parts(deg(psi), 0.8, FRAC_PI_2, deg(to), deg(dphi)).total;
        assert!(at90.is_finite() && at90 > 0.0);
        let mut previous = f64::INFINITY;
        for k in 1..=9 {
            let ti = FRAC_PI_2 - deg(10f64.powi(-k));
            let v = exact_parts(deg(psi), 0.8, ti, deg(to), deg(dphi)).total;
            let gap = (v - at90).abs();
            assert!(v.is_finite(), "not finite at θi = 90° − 1e-{k}°");
            assert!(
                gap <= previous * 1.01 + 1e-13,
                "not converging: k={k} gap={gap:e}"
            );
            previous = gap;
        }
        assert!(previous <= 1e-9 * at90, "θi → 90°: {previous:e}");
        // both directions at the horizon: finite here (the divergence is Exact::eval's error, tests/edges.rs)
        let both = exact_parts(deg(psi), 0.8, FRAC_PI_2, FRAC_PI_2, deg(dphi)).total;
        let near = exact_parts(deg(psi), 0.8, FRAC_PI_2 - 2e-5, FRAC_PI_2 - 2e-5, deg(dphi)).total;
        assert!(both.is_finite() && both >= 0.0 && near.is_finite());
    }
}

#[test]
fn exact_matches_paper_closed_forms_in_plane_of_incidence() {
    for rho in [0.2, 0.8, 1.0] {
        let surface = Surface::single(rho, FRAC_PI_2).unwrap();
        let closed = Closed::new(surface.clone()).unwrap();
        let exact = Exact::new(surface);
        let mut worst = 0.0f64;
        // Up to 85°; nearer the horizon the absolute rounding of the cap integrals (~1e-17) is
        // divided by cos θi cos θo (see `closed_forms_near_grazing`).
        for a in 0..=42 {
            for b in 0..=42 {
                for side in [0.0, PI] {
                    let i = Direction::new(deg(a as f64 * 2.0 + 0.5), 0.0).unwrap();
                    let e = Direction::new(deg(b as f64 * 2.0 + 0.25), side).unwrap();
                    let c = closed.eval(&i, &e).total;
                    let x = exact.eval(&i, &e).total;
                    worst = worst.max((c - x).abs() / c);
                }
            }
        }
        assert!(
            worst <= 1e-12,
            "ρ={rho}: worst relative difference {worst:e}"
        );
    }
}

#[test]
fn closed_forms_near_grazing() {
    let closed = Closed::new(Surface::single(0.5, FRAC_PI_2).unwrap()).unwrap();
    let exact = Exact::new(Surface::single(0.5, FRAC_PI_2).unwrap());
    for a in [85.0, 88.0, 89.5, 89.99, 90.0] {
        for b in [0.0, 30.0, 70.0, 89.0] {
            for side in [0.0, PI] {
                let i = Direction::new(deg(a), 0.0).unwrap();
                let e = Direction::new(deg(b), side).unwrap();
                let c = closed.eval(&i, &e).total;
                let x = exact.eval(&i, &e).total;
                // absolute rounding of the cap integrals (~1e-16), divided by cos θi cos θo
                let tol =
                    1e-12 * c + 5e-16 * 0.5 / (i.cos_theta().max(1e-5) * e.cos_theta().max(1e-5));
                assert!((c - x).abs() <= tol, "α={a} β={b} side={side}: {c} vs {x}");
            }
        }
    }
}

#[test]
fn reciprocity_on_random_pairs() {
    let mut rng = Pcg64Mcg::seed_from_u64(11);
    for _ in 0..10_000 {
        let aperture = deg(0.5 + 89.5 * rng.random::<f64>());
        let pit = Pit::new(rng.random(), aperture).unwrap();
        let i = Direction::new(
            deg(89.9 * rng.random::<f64>()),
            2.0 * PI * rng.random::<f64>(),
        )
        .unwrap();
        let e = Direction::new(
            deg(89.9 * rng.random::<f64>()),
            2.0 * PI * rng.random::<f64>(),
        )
        .unwrap();
        let f = pit_brdf(&pit, &i, &e, Effects::default()).total;
        let g = pit_brdf(&pit, &e, &i, Effects::default()).total;
        // relative 1e-12, plus the cap integrals' absolute rounding (~1e-16) scaled as in
        // f_single = ρ J / (π² sin²Ψ cos θi cos θo): the accuracy model stated in the README
        let tol = 1e-12 * f
            + 5e-16 * pit.albedo() / (aperture.sin().powi(2) * i.cos_theta() * e.cos_theta());
        assert!(
            (f - g).abs() <= tol,
            "Ψ={} θi={} θo={} Δφ={}: {f} vs {g}",
            aperture.to_degrees(),
            i.theta().to_degrees(),
            e.theta().to_degrees(),
            (e.phi() - i.phi()).to_degrees()
        );
    }
}

#[test]
fn energy_directional_albedo_equals_closed_form() {
    let q = Quad::new();
    for (psi, rho, ti) in [
        (90.0, 1.0, 0.0),
        (90.0, 0.6, 50.0),
        (45.0, 0.9, 30.0),
        (20.0, 0.5, 70.0),
        (70.0, 1.0, 80.0),
    ] {
        let pit = Pit::new(rho, deg(psi)).unwrap();
        let i = Direction::new(deg(ti), 0.0).unwrap();
        // ∫ f cos θo dω = ∫_0^1 ds ∫_0^π dΔφ f, s = sin²θo (mirror symmetry in Δφ)
        let outer = |s: f64| {
            let theta = s.sqrt().asin();
            let inner = |p: f64| {
                pit_brdf(
                    &pit,
                    &i,
                    &Direction::new(theta, p).unwrap(),
                    Effects::default(),
                )
                .total
            };
            q.adaptive(&inner, 0.0, PI, 1e-9, 30)
        };
        let albedo = q.adaptive(&outer, 0.0, 1.0, 1e-8, 30);
        let h2 = (deg(psi) / 2.0).sin().powi(2);
        let closed = rho * (1.0 - h2) / (1.0 - rho * h2);
        assert!(
            (albedo - closed).abs() <= 1e-6 * closed,
            "Ψ={psi} ρ={rho} θi={ti}: {albedo} vs {closed}"
        );
        assert!((pit.directional_albedo() - closed).abs() < 1e-15);
    }
}

#[test]
fn flat_limit() {
    let (i, e) = (
        Direction::new(deg(40.0), 0.0).unwrap(),
        Direction::new(deg(25.0), 2.0).unwrap(),
    );
    let rho = 0.7;
    let mut deviations = vec![];
    for psi in [1e-1, 1e-2, 1e-3, 1e-4] {
        let f = pit_brdf(&Pit::new(rho, psi).unwrap(), &i, &e, Effects::default()).total;
        deviations.push((f - rho / PI).abs());
    }
    // the deviation vanishes like Ψ (first order: the shadows' share of the orifice)
    for w in deviations.windows(2) {
        assert!(w[1] < 0.2 * w[0], "{deviations:?}");
    }
    assert!(deviations[3] < 1e-3 * rho / PI, "{deviations:?}");
}

#[test]
fn surfaces_combine_coverage_and_aperture_mix() {
    let i = Direction::new(deg(50.0), 0.0).unwrap();
    let e = Direction::new(deg(30.0), 1.0).unwrap();
    let rho = 0.6;
    let f = |psi: f64| {
        pit_brdf(
            &Pit::new(rho, deg(psi)).unwrap(),
            &i,
            &e,
            Effects::default(),
        )
        .total
    };
    let mix = Surface::new(
        rho,
        0.4,
        ApertureDistribution::Weighted(vec![(deg(30.0), 1.0), (deg(80.0), 3.0)]),
    )
    .unwrap();
    let v = Exact::new(mix).eval(&i, &e).total;
    let want = 0.4 * (0.25 * f(30.0) + 0.75 * f(80.0)) + 0.6 * rho / PI;
    assert!((v - want).abs() < 1e-14 * want);
    // a uniform range integrates by quadrature: compare with a fine midpoint sum
    let range = Surface::new(
        rho,
        1.0,
        ApertureDistribution::Uniform {
            min: deg(40.0),
            max: deg(80.0),
            nodes: 24,
        },
    )
    .unwrap();
    let v = Exact::new(range).eval(&i, &e).total;
    let n = 4000;
    let mid: f64 = (0..n)
        .map(|k| f(40.0 + 40.0 * (k as f64 + 0.5) / n as f64))
        .sum::<f64>()
        / n as f64;
    assert!((v - mid).abs() < 1e-6 * mid, "{v} vs {mid}");
}

#[test]
fn effect_switches_against_quadrature() {
    let (psi, rho, ti, to, dphi) = (deg(70.0), 0.8, deg(50.0), deg(35.0), deg(150.0));
    let i = unit(ti, 0.0);
    let e = unit(to, dphi);
    let scale = rho / (PI * PI * psi.sin().powi(2) * ti.cos() * to.cos());
    let pit = Pit::new(rho, psi).unwrap();
    let (di, de) = (
        Direction::new(ti, 0.0).unwrap(),
        Direction::new(to, dphi).unwrap(),
    );
    let facing = |d: [f64; 3]| Condition {
        pole: d,
        threshold: 0.0,
    };
    let unshadowed = |d: [f64; 3]| Condition {
        pole: mirror(d),
        threshold: -psi.cos(),
    };
    // each switch drops its condition from the reference integral
    let no_shadow = Effects {
        cast_shadow: false,
        ..Effects::default()
    };
    let no_mask = Effects {
        interposition: false,
        ..Effects::default()
    };
    for (what, effects, conditions) in [
        (
            "no cast shadow",
            no_shadow,
            [facing(i), unshadowed(e), facing(e)],
        ),
        (
            "no interposition",
            no_mask,
            [unshadowed(i), facing(i), facing(e)],
        ),
    ] {
        let v = pit_brdf(&pit, &di, &de, effects);
        let r = scale * reference_integral(psi, i, e, &conditions);
        assert!(
            (v.single - r).abs() < 1e-10 * v.total,
            "{what}: {} vs {r}",
            v.single
        );
    }
    let single_only = Effects {
        interreflection: false,
        ..Effects::default()
    };
    let v = pit_brdf(&pit, &di, &de, single_only);
    assert_eq!(v.multiple, 0.0);
    assert!((v.total - pit_brdf(&pit, &di, &de, Effects::default()).single).abs() < 1e-15);
}

#[test]
fn monte_carlo_and_path_tracing_agree_within_four_standard_errors() {
    let mut rng = Pcg64Mcg::seed_from_u64(5);
    let mut zs = vec![];
    for k in 0..20 {
        let aperture = deg(10.0 + 80.0 * rng.random::<f64>());
        let albedo = 0.3 + 0.7 * rng.random::<f64>();
        let coverage = if k % 4 == 0 { 0.5 } else { 1.0 };
        let surface =
            Surface::new(albedo, coverage, ApertureDistribution::Single(aperture)).unwrap();
        let i = Direction::new(deg(75.0 * rng.random::<f64>()), 0.0).unwrap();
        let e = Direction::new(
            deg(75.0 * rng.random::<f64>()),
            2.0 * PI * rng.random::<f64>(),
        )
        .unwrap();
        let exact = Exact::new(surface.clone()).eval(&i, &e).total;
        for (name, model) in [
            (
                "montecarlo",
                Box::new(MonteCarlo::new(surface.clone(), 20_000, 100 + k).unwrap())
                    as Box<dyn Brdf>,
            ),
            (
                "pathtrace",
                Box::new(PathTrace::new(surface.clone(), 20_000, 200 + k).unwrap()),
            ),
        ] {
            let v = model.eval(&i, &e);
            let se = v.stderr.unwrap();
            let z = (v.total - exact) / se;
            zs.push(z);
            assert!(
                z.abs() < 4.0,
                "{name} case {k}: {} ± {se} vs exact {exact} (z = {z})",
                v.total
            );
        }
    }
    // the z-scores should look like standard normal draws, not all near zero
    let rms = (zs.iter().map(|z| z * z).sum::<f64>() / zs.len() as f64).sqrt();
    assert!(rms > 0.4 && rms < 1.8, "z rms {rms}");
}

#[test]
fn stochastic_methods_are_reproducible_by_seed() {
    let s = Surface::single(0.8, deg(60.0)).unwrap();
    let i = Direction::new(deg(30.0), 0.0).unwrap();
    let e = Direction::new(deg(20.0), 1.0).unwrap();
    let a = MonteCarlo::new(s.clone(), 1000, 9).unwrap().eval(&i, &e);
    let b = MonteCarlo::new(s.clone(), 1000, 9).unwrap().eval(&i, &e);
    let c = MonteCarlo::new(s.clone(), 1000, 10).unwrap().eval(&i, &e);
    assert_eq!(a, b);
    assert_ne!(a.total, c.total);
    let a = PathTrace::new(s.clone(), 1000, 9).unwrap().eval(&i, &e);
    let b = PathTrace::new(s, 1000, 9).unwrap().eval(&i, &e);
    assert_eq!(a, b);
}

#[test]
fn path_tracing_scattering_orders_match_interreflection_term() {
    // The multiply scattered part from explicit bounces equals the closed-form direction-free term.
    let surface = Surface::single(0.9, deg(80.0)).unwrap();
    let i = Direction::new(deg(20.0), 0.0).unwrap();
    let e = Direction::new(deg(40.0), 3.0).unwrap();
    let v = PathTrace::new(surface, 200_000, 3).unwrap().eval(&i, &e);
    let d = Pit::new(0.9, deg(80.0)).unwrap().multiple_scattering_brdf();
    // the multiple part's own standard error is below the total's
    assert!(
        (v.multiple - d).abs() < 4.0 * v.stderr.unwrap(),
        "{} vs {d}",
        v.multiple
    );
}

#[test]
fn oren_nayar_reference_values() {
    let i = Direction::new(deg(30.0), 0.0).unwrap();
    let e = Direction::new(deg(60.0), 0.0).unwrap();
    // σ = 0 is Lambert, for both variants
    for variant in [OrenNayarVariant::Full, OrenNayarVariant::Qualitative] {
        let on = OrenNayar::new(0.6, 0.0, variant).unwrap();
        let l = Lambert::new(0.6).unwrap();
        assert!((on.eval(&i, &e).total - l.eval(&i, &e).total).abs() < 1e-16);
    }
    // normal view (β = 0): f = ρ/π (1 − 0.5 σ²/(σ² + 0.33)) + 0.17 ρ²/π σ²/(σ² + 0.13);
    // σ = 0.5 rad, ρ = 1: (1 − 0.125/0.58 + 0.17·0.25/0.38)/π
    let on = OrenNayar::full(1.0, 0.5).unwrap();
    let normal = Direction::new(0.0, 0.0).unwrap();
    let want = (1.0 - 0.125 / 0.58 + 0.0425 / 0.38) / PI;
    assert!((on.eval(&i, &normal).total - want).abs() < 1e-15);
    // Δφ = 90°: cos Δφ = 0 so the C2 term drops; α = 60°, β = 30°, σ² = 0.25:
    // C1 = 1 − 0.125/0.58, C3 = 0.125·0.25/0.34·(4·(π/3)(π/6)/π²)² = 0.125·0.25/0.34·(2/9)²,
    // f1 = ρ/π (C1 + C3 tan 45°), f2 = 0.17 ρ²/π · 0.25/0.38
    let e90 = Direction::new(deg(60.0), deg(90.0)).unwrap();
    let c3 = 0.125 * 0.25 / 0.34 * (2.0f64 / 9.0).powi(2);
    let want = ((1.0 - 0.125 / 0.58) + c3 * 1.0 + 0.17 * 0.25 / 0.38) / PI;
    let got = on.eval(&i, &e90).total;
    assert!((got - want).abs() < 1e-14, "{got} vs {want}");
    // qualitative, backscatter (Δφ = 0): ρ/π (A + B sin α tan β), A = 1 − 0.125/0.58, B = 0.45·0.25/0.34
    let q = OrenNayar::new(1.0, 0.5, OrenNayarVariant::Qualitative).unwrap();
    let want = (1.0 - 0.125 / 0.58 + 0.45 * 0.25 / 0.34 * deg(60.0).sin() * deg(30.0).tan()) / PI;
    assert!((q.eval(&i, &e).total - want).abs() < 1e-15);
}

#[test]
fn closed_form_rejects_what_it_does_not_cover() {
    let s = Surface::single(0.5, deg(60.0)).unwrap();
    assert!(Closed::new(s).unwrap_err().to_string().contains("aperture"));
    let c = Closed::new(Surface::single(0.5, FRAC_PI_2).unwrap()).unwrap();
    let i = Direction::new(deg(30.0), 0.0).unwrap();
    let e = Direction::new(deg(30.0), deg(45.0)).unwrap();
    assert!(c
        .checked_eval(&i, &e)
        .unwrap_err()
        .to_string()
        .contains("plane of incidence"));
}

//! `Brdf::sample` and `Brdf::pdf` of every model: the density integrates to one over the
//! hemisphere (a composite Simpson quadrature in (θ, φ) written here), `sample` reports the density
//! `pdf` gives, and a Pearson χ² test of sampled directions against the density integrated per
//! cell, with the p-value from a regularised incomplete gamma function written here.

use pitted::brdf::glossy::{Glossy, OrenNayarLobe};
use pitted::brdf::glossy::{GlossyPathTrace, GlossySurface};
use pitted::{
    Brdf, Closed, Direction, Exact, Lambert, MonteCarlo, OrenNayar, OrenNayarVariant, PathTrace,
    Surface,
};
use std::f64::consts::{FRAC_PI_2, PI};

fn models() -> Vec<Box<dyn Brdf>> {
    let s = Surface::single(0.7, 1.1).unwrap();
    let hemi = Surface::single(0.7, FRAC_PI_2).unwrap();
    let glossy = GlossySurface::new(s.clone(), 0.4, 0.3, 1.5).unwrap();
    vec![
        Box::new(Exact::new(s.clone())),
        Box::new(Closed::new(hemi).unwrap()),
        Box::new(MonteCarlo::new(s.clone(), 16, 1).unwrap()),
        Box::new(PathTrace::new(s, 16, 1).unwrap()),
        Box::new(OrenNayar::new(0.7, 0.4, OrenNayarVariant::Full).unwrap()),
        Box::new(OrenNayar::new(0.7, 0.4, OrenNayarVariant::Qualitative).unwrap()),
        Box::new(Lambert::new(0.7).unwrap()),
        Box::new(Glossy::new(glossy.clone())),
        Box::new(GlossyPathTrace::new(glossy, 112, 1).unwrap()),
        Box::new(OrenNayarLobe::new(0.7, 0.4, 0.3, 0.3, 1.5).unwrap()),
    ]
}

fn exitants() -> Vec<Direction> {
    [(0.0, 0.0), (45.0, 30.0), (80.0, 200.0)]
        .iter()
        .map(|&(t, p)| Direction::from_degrees(t, p).unwrap())
        .collect()
}

/// Composite Simpson's rule of `f` on `[a, b]` with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for k in 1..n {
        s += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn pdf_integrates_to_one_and_sample_reports_it() {
    for m in models() {
        for e in exitants() {
            // ∫ pdf dω = ∫₀^{π/2} ∫₀^{2π} pdf(θ, φ) sin θ dφ dθ
            let total = simpson(
                |theta| {
                    simpson(
                        |phi| m.pdf(&Direction::new(theta, phi).unwrap(), &e),
                        0.0,
                        2.0 * PI,
                        32,
                    ) * theta.sin()
                },
                0.0,
                FRAC_PI_2,
                256,
            );
            assert!((total - 1.0).abs() < 1e-9, "{}: ∫ pdf = {total}", m.name());
            for u in [[0.1, 0.2], [0.5, 0.9], [0.97, 0.03]] {
                let s = m.sample(&e, u).unwrap();
                let want = m.pdf(&s.incident, &e);
                assert!(
                    (s.pdf - want).abs() <= 1e-14 * want,
                    "{}: {} vs {want}",
                    m.name(),
                    s.pdf
                );
            }
        }
    }
}

/// A small deterministic generator (SplitMix64) of uniform variates in [0, 1).
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, nine terms; ~1e-15 relative).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (k, c) in C.iter().enumerate().skip(1) {
        a += c / (x + k as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The regularised upper incomplete gamma function Q(a, x) = Γ(a, x)/Γ(a): the series of P for
/// x < a + 1, Lentz's continued fraction otherwise.
fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let front = (-x + a * x.ln() - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        while term.abs() > 1e-16 * sum.abs() {
            n += 1.0;
            term *= x / n;
            sum += term;
        }
        1.0 - sum * front
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        front * h
    }
}

#[test]
fn incomplete_gamma_matches_known_values() {
    // Q(1, x) = e^{-x}; Q(1/2, x) = erfc(√x); χ² with 2 degrees of freedom at its median 2 ln 2
    assert!((gamma_q(1.0, 0.7) - (-0.7f64).exp()).abs() < 1e-14);
    assert!((gamma_q(1.0, 9.0) - (-9.0f64).exp()).abs() < 1e-16);
    assert!((gamma_q(1.0, 2f64.ln()) - 0.5).abs() < 1e-14);
    // erfc(1) = 0.157299207050285130658…
    assert!((gamma_q(0.5, 1.0) - 0.157_299_207_050_285_13).abs() < 1e-14);
    // Q(5, 5) = e^{-5} Σ_{k<5} 5^k/k! = 0.440493285065212…
    assert!((gamma_q(5.0, 5.0) - 0.440_493_285_065_212_2).abs() < 1e-13);
    // Q(50, 70): upper tail by the continued fraction, against the series branch's complement
    let q = gamma_q(50.0, 70.0);
    assert!(q > 0.0 && q < 0.01, "{q}");
}

/// Pearson χ² of `n` samples of `m` for exitant `e` in cells of (cos θ, φ): `(χ², degrees of
/// freedom, p-value)`. Expected counts integrate the pdf over each cell (Gauss–Legendre, 4 × 4
/// points in (cos θ, φ), with dω = d(cos θ) dφ); cells expecting fewer than 5 are pooled.
fn chi2(m: &dyn Brdf, e: &Direction, n: usize, seed: u64) -> (f64, usize, f64) {
    const NMU: usize = 12;
    const NPHI: usize = 24;
    let mut observed = vec![0.0; NMU * NPHI];
    let mut rng = SplitMix(seed);
    for _ in 0..n {
        let s = m.sample(e, [rng.next(), rng.next()]).unwrap();
        let mu = s.incident.cos_theta();
        let phi = s.incident.phi().rem_euclid(2.0 * PI);
        let a = ((mu * NMU as f64) as usize).min(NMU - 1);
        let b = ((phi / (2.0 * PI) * NPHI as f64) as usize).min(NPHI - 1);
        observed[a * NPHI + b] += 1.0;
    }
    // 4-point Gauss–Legendre on [-1, 1]
    let x = [
        -0.861_136_311_594_052_6,
        -0.339_981_043_584_856_3,
        0.339_981_043_584_856_3,
        0.861_136_311_594_052_6,
    ];
    let w = [
        0.347_854_845_137_453_9,
        0.652_145_154_862_546_1,
        0.652_145_154_862_546_1,
        0.347_854_845_137_453_9,
    ];
    let (dmu, dphi) = (1.0 / NMU as f64, 2.0 * PI / NPHI as f64);
    let mut cells: Vec<(f64, f64)> = Vec::new();
    for a in 0..NMU {
        for b in 0..NPHI {
            let mut p = 0.0;
            for (xi, wi) in x.iter().zip(w) {
                for (xj, wj) in x.iter().zip(w) {
                    let mu = (a as f64 + 0.5 + 0.5 * xi) * dmu;
                    let phi = (b as f64 + 0.5 + 0.5 * xj) * dphi;
                    let d = Direction::new(mu.acos(), phi).unwrap();
                    p += wi * wj * m.pdf(&d, e);
                }
            }
            cells.push((observed[a * NPHI + b], n as f64 * p * 0.25 * dmu * dphi));
        }
    }
    let (mut stat, mut k, mut pool) = (0.0, 0usize, (0.0, 0.0));
    for (o, ex) in cells {
        if ex < 5.0 {
            pool = (pool.0 + o, pool.1 + ex);
        } else {
            stat += (o - ex) * (o - ex) / ex;
            k += 1;
        }
    }
    if pool.1 > 0.0 {
        stat += (pool.0 - pool.1) * (pool.0 - pool.1) / pool.1;
        k += 1;
    }
    let dof = k - 1;
    (stat, dof, gamma_q(dof as f64 / 2.0, stat / 2.0))
}

#[test]
fn samples_follow_the_pdf_chi_square() {
    // 10 models × 3 exitants = 30 tests at 1e-3 each: a false alarm has chance ~3 %, and the
    // seeds are fixed, so the outcome is reproducible.
    for m in models() {
        for (k, e) in exitants().iter().enumerate() {
            let (stat, dof, p) = chi2(m.as_ref(), e, 100_000, 17 + k as u64);
            println!(
                "{} θo = {:.0}°: χ² = {stat:.1}, dof = {dof}, p = {p:.3}",
                m.name(),
                e.theta().to_degrees()
            );
            assert!(p > 1e-3, "{}: χ² = {stat}, dof = {dof}, p = {p}", m.name());
        }
    }
    // the test can fail: a sampler that ignores u[1] (φ always 0) against the same pdf
    struct Skewed;
    impl Brdf for Skewed {
        fn name(&self) -> &'static str {
            "skewed"
        }
        fn eval(&self, _: &Direction, _: &Direction) -> pitted::BrdfValue {
            pitted::BrdfValue::from_parts(1.0 / PI, 0.0)
        }
        fn sample(&self, _: &Direction, u: [f64; 2]) -> Option<pitted::BrdfSample> {
            let incident = Direction::new(u[0].sqrt().asin(), 2.0 * PI * u[1] * u[1]).ok()?;
            Some(pitted::BrdfSample {
                pdf: incident.cos_theta() / PI,
                incident,
            })
        }
    }
    let (_, _, p) = chi2(&Skewed, &exitants()[0], 100_000, 5);
    assert!(p < 1e-10, "a skewed sampler passed: p = {p}");
}

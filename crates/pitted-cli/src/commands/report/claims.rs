//! "The paper's claims, computed": every checkable quantitative statement of the paper, restated,
//! with what it says, what the model computes and whether that holds (`data/claims.csv`).

use super::brdf_figures::{aperture_curves, best_linear_combination, meridian};
use super::{csv_file, Quality, Section};
use anyhow::Result;
use pitted::brdf::directional_albedo_quadrature;
use pitted::imaging::HistogramSpec;
use pitted::imaging::{texton_histogram, TextonSettings};
use pitted::imaging::{Albedo, PixelClass, Scene};
use pitted::{Brdf, Direction, Exact, Pit, Surface};
use std::f64::consts::{FRAC_PI_2, PI};

/// One claim: a stable id, the statement in our words (with the paper's place), what it leads one
/// to expect, what was computed, and whether that holds.
pub struct Claim {
    pub id: &'static str,
    pub claim: String,
    pub expected: String,
    pub computed: String,
    pub holds: bool,
}

fn dir(theta_deg: f64, phi_deg: f64) -> Direction {
    Direction::new(theta_deg.abs().min(90.0).to_radians(), phi_deg.to_radians())
        .expect("valid direction")
}

/// BRDF in the plane of incidence at signed view co-elevation β (forward negative).
fn plane(model: &dyn Brdf, ti: f64, beta: f64) -> f64 {
    pitted::brdf::meridian(model, &dir(ti, 0.0), 0.0, beta.to_radians())
}

/// Paper eqs. 26–29 (MATH.md §4), hemispherical pits, plane of incidence; α, β in degrees.
fn closed_form(rho: f64, alpha: f64, beta: f64) -> f64 {
    let (a, b) = (alpha.to_radians(), beta.abs().to_radians());
    let k = 2.0 * rho / (3.0 * PI * PI * a.cos() * b.cos());
    let d = rho * rho / (2.0 * PI * (2.0 - rho));
    if beta >= 0.0 {
        if b < a {
            k * (a - b).cos() * (PI - 2.0 * a + (2.0 * a).sin()) + d
        } else {
            k * (a - b).cos() * (PI - 2.0 * b + (2.0 * b).sin()) + d
        }
    } else if a + b < FRAC_PI_2 {
        k * (a + b).cos() * (PI - 2.0 * a - 2.0 * b + (2.0 * a).sin() + (2.0 * b).sin()) + d
    } else {
        d
    }
}

fn list(v: &[(f64, f64)], digits: usize) -> String {
    v.iter()
        .map(|(a, x)| format!("{a}°: {x:.digits$}"))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Computes every claim.
pub fn compute(q: &Quality) -> Result<Vec<Claim>> {
    let mut out = Vec::new();
    let white = Exact::new(Surface::single(1.0, FRAC_PI_2)?);
    let lambert = 1.0 / PI;
    let sources = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0];

    // 1. eq. 30
    let mut worst: f64 = 0.0;
    for k in 1..=10 {
        let rho = k as f64 / 10.0;
        let m = Exact::new(Surface::single(rho, FRAC_PI_2)?);
        for (ti, to) in [(60.0, 60.0), (45.0, 80.0), (80.0, 30.0)] {
            let v = plane(&m, ti, -to);
            let d = rho * rho / (2.0 * PI * (2.0 - rho));
            worst = worst.max(((v - d) / d).abs());
        }
    }
    out.push(Claim {
        id: "eq30_forward_brdf",
        claim:
            "In the oblique forward region (α + |β| > 90°) only multiply scattered light is seen; \
                its BRDF is ρ²/(2π(2 − ρ)) (eq. 30)"
                .into(),
        expected:
            "exact evaluator = ρ²/(2π(2 − ρ)) to rounding, ρ = 0.1–1, three forward geometries"
                .into(),
        computed: format!("largest relative difference {worst:.1e}"),
        holds: worst < 1e-10,
    });

    // 2. eq. 31
    let series = |r: f64| {
        (r * r
            + r.powi(3) / 2.0
            + r.powi(4) / 4.0
            + r.powi(5) / 8.0
            + r.powi(6) / 16.0
            + r.powi(7) / 32.0)
            / (4.0 * PI)
    };
    let rel = |r: f64| {
        let d = r * r / (2.0 * PI * (2.0 - r));
        (d - series(r)) / d
    };
    out.push(Claim {
        id: "eq31_series",
        claim: "Eq. 31: ρ²/(2π(2 − ρ)) ≈ (1/4π)(ρ² + ρ³/2 + ρ⁴/4 + ρ⁵/8 + ρ⁶/16 + ρ⁷/32) + O(ρ⁸)"
            .into(),
        expected: "the truncated series falls short by exactly the factor (ρ/2)⁶: 1.6 % at ρ = 1, \
                   0.024 % at ρ = 0.5"
            .into(),
        computed: format!(
            "relative shortfall {:.4} % at ρ = 1, {:.4} % at ρ = 0.5; (ρ/2)⁶ = {:.4} %, {:.4} %",
            100.0 * rel(1.0),
            100.0 * rel(0.5),
            100.0 / 64.0,
            100.0 / 4096.0
        ),
        holds: (rel(1.0) - 1.0 / 64.0).abs() < 1e-12 && (rel(0.5) - 1.0 / 4096.0).abs() < 1e-12,
    });

    // 3. closed forms of the plane of incidence
    let mut worst: f64 = 0.0;
    for &ti in &sources {
        for k in 0..=35 {
            let b = -87.5 + 5.0 * k as f64;
            let c = closed_form(1.0, ti, b);
            worst = worst.max(((plane(&white, ti, b) - c) / c).abs());
        }
    }
    out.push(Claim {
        id: "eqs26_29_plane_of_incidence",
        claim: "Eqs. 26–29 give the BRDF of hemispherical pits in the plane of incidence (A + D, B + D, \
                C + D, D by region)"
            .into(),
        expected: "the exact evaluator (any direction, MATH.md §3) agrees to rounding".into(),
        computed: format!(
            "largest relative difference {worst:.1e} over θi = 0°–75°, β = −87.5°…87.5° (ρ = 1)"
        ),
        holds: worst < 1e-10,
    });

    // 4. half of Lambert in extreme forward scattering
    let f = plane(&white, 60.0, -60.0);
    out.push(Claim {
        id: "forward_half_lambert",
        claim: "For extreme forward scattering the BRDF of white hemispherical pits is half the \
                Lambertian one (§3.2.1)"
            .into(),
        expected: "f / (ρ/π) = 0.5 at ρ = 1".into(),
        computed: format!("f(60°, −60°) / (1/π) = {:.12}", f / lambert),
        holds: (f / lambert - 0.5).abs() < 1e-10,
    });

    // 5. lighter than Lambert except in the oblique forward region
    let step = if q.quick { 3.0 } else { 1.0 };
    let mut darker_back = 0usize;
    let mut darker = 0usize;
    let mut total = 0usize;
    let mut regions = Vec::new();
    for &ti in &sources {
        let curve = meridian(&white, ti, 0.0, step, 89.5);
        // the darker views as runs of consecutive grid points
        let mut runs: Vec<(f64, f64)> = Vec::new();
        let mut open = false;
        for &(b, f) in &curve {
            if f < lambert {
                if open {
                    runs.last_mut().expect("open run").1 = b;
                } else {
                    runs.push((b, b));
                    open = true;
                }
            } else {
                open = false;
            }
        }
        for &(b, f) in &curve {
            total += 1;
            if f < lambert {
                darker += 1;
                if b > 0.0 {
                    darker_back += 1;
                }
            }
        }
        let t = |v: f64| super::plot::tick((v * 10.0).round() / 10.0);
        regions.push(format!(
            "θi = {ti}°: {}",
            runs.iter()
                .map(|(a, b)| format!("β ∈ [{}°, {}°]", t(*a), t(*b)))
                .collect::<Vec<_>>()
                .join(" ∪ ")
        ));
    }
    out.push(Claim {
        id: "lighter_than_lambert",
        claim: "The pitted surface (white, hemispherical) is lighter than Lambert except for views in \
                the oblique forward region (§3.2.1)"
            .into(),
        expected: "every view darker than ρ/π lies forward (β < 0), at oblique angles".into(),
        computed: format!(
            "{darker} of {total} plane-of-incidence points (θi = 0°–75°) darker than Lambert, \
             {darker_back} of them backward (β > 0); darker for {} (grid step {step}°): also at grazing \
             backward views for θi ≤ 30° and, for θi ≥ 60°, a little past the normal",
            regions.join("; ")
        ),
        holds: darker_back == 0,
    });

    // 6. backscatter against the attitude bound
    let ratios: Vec<(f64, f64)> = sources
        .iter()
        .map(|&ti| {
            let f = plane(&white, ti, ti);
            (ti, f / (1.0 / (PI * ti.to_radians().cos())))
        })
        .collect();
    let lo = ratios.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    out.push(Claim {
        id: "attitude_bound",
        claim: "The backscatter boost is close to the attitude-effect maximum 1/cos θi of the saw-tooth \
                surface, and above it near normal incidence because of interreflection (§3.2.1)"
            .into(),
        expected: "f(θi, θi) / (ρ/(π cos θi)) near 1 for all θi, > 1 at small θi".into(),
        computed: format!("ratio at β = θi: {}", list(&ratios, 3)),
        holds: lo > 0.9 && ratios[0].1 > 1.0,
    });

    // 7. backscatter grows with obliquity (fig. 5)
    let peaks: Vec<(f64, f64)> = sources
        .iter()
        .map(|&ti| (ti, plane(&white, ti, ti)))
        .collect();
    let grows = peaks.windows(2).all(|w| w[1].1 > w[0].1);
    let per_beam: Vec<(f64, f64)> = peaks
        .iter()
        .map(|&(t, f)| (t, f * t.to_radians().cos()))
        .collect();
    out.push(Claim {
        id: "backscatter_grows",
        claim:
            "The backscattered radiance grows as the beam becomes more oblique (fig. 5 caption), \
                radiance per unit irradiance of the mean plane"
                .into(),
        expected: "f(θi, θi) increasing in θi".into(),
        computed: format!(
            "f(θi, θi) (sr⁻¹) {}; per unit beam irradiance (f cos θi) it would instead fall: {}",
            list(&peaks, 3),
            list(&per_beam, 3)
        ),
        holds: grows,
    });

    // 8. forward radiance roughly independent of incidence
    let fwd: Vec<(f64, f64)> = sources
        .iter()
        .map(|&ti| (ti, plane(&white, ti, -75.0)))
        .collect();
    let (mn, mx) = fwd
        .iter()
        .fold((f64::INFINITY, 0f64), |(a, b), r| (a.min(r.1), b.max(r.1)));
    out.push(Claim {
        id: "forward_independent_of_incidence",
        claim: "The forward radiance is roughly independent of the direction of incidence; the surface \
                behaves like a normally irradiated Lambertian surface of albedo ½ (§3.2.1)"
            .into(),
        expected: "f at β = −75° the same for every θi within one third; equal to 1/(2π) = 0.159 \
                   where α + |β| > 90°"
            .into(),
        computed: format!(
            "f(θi, −75°) (sr⁻¹): {}; max/min = {:.3}",
            list(&fwd, 4),
            mx / mn
        ),
        holds: mx / mn < 4.0 / 3.0,
    });

    // 9. shallow pits: forward factor below one half
    let shallow: Vec<(f64, f64)> = [15.0, 30.0, 45.0, 60.0, 75.0, 90.0]
        .iter()
        .map(|&psi: &f64| {
            let p = Pit::new(1.0, psi.to_radians()).expect("pit");
            (psi, p.multiple_scattering_brdf() / lambert)
        })
        .collect();
    out.push(Claim {
        id: "shallow_forward_factor",
        claim: "For shallower cavities the forward (diffuse) BRDF is less than half the Lambertian one \
                and tends to zero for flat cavities (§3.2.1)"
            .into(),
        expected: "f_multiple / (ρ/π) < ½ for Ψ < 90°, increasing in Ψ, → 0 as Ψ → 0 (ρ = 1)".into(),
        computed: format!("f_multiple / (1/π) = sin²(Ψ/2) at ρ = 1: {}", list(&shallow, 4)),
        holds: shallow.windows(2).all(|w| w[1].1 > w[0].1)
            && shallow[..5].iter().all(|s| s.1 < 0.5)
            && shallow[0].1 < 0.02,
    });

    // 10. shallow pits: weaker attitude effect
    let back: Vec<(f64, f64)> = [15.0, 30.0, 45.0, 60.0, 75.0, 90.0]
        .iter()
        .map(|&psi: &f64| {
            let m = Exact::new(Surface::single(1.0, psi.to_radians()).expect("surface"));
            (psi, plane(&m, 60.0, 60.0))
        })
        .collect();
    out.push(Claim {
        id: "shallow_attitude",
        claim:
            "For shallower cavities the attitude effect is less effective, the required surface \
                orientations are lacking (§3.2.1)"
                .into(),
        expected: "backscatter f(60°, 60°) increasing with the aperture Ψ (ρ = 1)".into(),
        computed: format!("f(60°, 60°) (sr⁻¹): {}", list(&back, 4)),
        holds: back.windows(2).all(|w| w[1].1 > w[0].1),
    });

    // 11. shallow pits lie between hemisphere and Lambert (fig. 12)
    let astep = if q.quick { 3.0 } else { 1.0 };
    let curves: Vec<Vec<Vec<(f64, f64)>>> = [0.0, 60.0]
        .iter()
        .map(|&ti| aperture_curves(ti, astep))
        .collect();
    let (mut inside, mut count) = (0usize, 0usize);
    let mut worst_out: f64 = 0.0;
    for cs in &curves {
        let hemi = &cs[5];
        for c in &cs[..5] {
            for (p, h) in c.iter().zip(hemi) {
                let (lo, hi) = (h.1.min(lambert), h.1.max(lambert));
                count += 1;
                if p.1 >= lo - 1e-12 && p.1 <= hi + 1e-12 {
                    inside += 1;
                } else {
                    worst_out = worst_out.max((p.1 - hi).max(lo - p.1) / lambert);
                }
            }
        }
    }
    out.push(Claim {
        id: "shallow_between",
        claim: "The BRDFs of shallow pits lie between those of the hemispherical pit and of the \
                Lambertian surface (fig. 12 caption)"
            .into(),
        expected: "min(f₉₀, ρ/π) ≤ f_Ψ ≤ max(f₉₀, ρ/π) at every β, θi = 0° and 60°, Ψ = 15°–75°"
            .into(),
        computed: format!(
            "{inside} of {count} points in between; the largest excursion is {:.3} × ρ/π",
            worst_out
        ),
        holds: inside == count,
    });

    // 12. not linear combinations (fig. 12)
    let hemi: Vec<Vec<(f64, f64)>> = curves.iter().map(|cs| cs[5].clone()).collect();
    let fits: Vec<(f64, f64, f64)> = [1usize, 2, 3]
        .iter()
        .map(|&k| {
            let s: Vec<Vec<(f64, f64)>> = curves.iter().map(|cs| cs[k].clone()).collect();
            let (c, r) = best_linear_combination(&s, &hemi);
            ([15.0, 30.0, 45.0, 60.0, 75.0, 90.0][k], c, r)
        })
        .collect();
    // control: a plane sparsely covered with hemispherical pits is a linear combination exactly
    let sparse = Exact::new(Surface::new(
        1.0,
        0.3,
        pitted::ApertureDistribution::Single(FRAC_PI_2),
    )?);
    let sparse_curves: Vec<Vec<(f64, f64)>> = [0.0, 60.0]
        .iter()
        .map(|&ti| meridian(&sparse, ti, 0.0, astep, 89.5))
        .collect();
    let (cc, rc) = best_linear_combination(&sparse_curves, &hemi);
    out.push(Claim {
        id: "shallow_not_linear",
        claim: "Shallow pits are not linear combinations of the hemispherical pit and the plane (unlike \
                a plane sparsely covered with hemispherical pits) (fig. 12 caption)"
            .into(),
        expected: "the best c·f₉₀ + (1 − c)·ρ/π leaves a residual of several per cent; for 30 % \
                   hemispherical pits it leaves none"
            .into(),
        computed: format!(
            "relative rms residual {}; control (coverage 0.3): c = {cc:.6}, residual {rc:.1e}",
            fits.iter()
                .map(|(p, c, r)| format!("Ψ = {p}°: {:.1} % (c = {c:.3})", 100.0 * r))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        holds: fits.iter().all(|f| f.2 > 0.01) && rc < 1e-9,
    });

    // 13. the pit's albedo
    let tol = if q.quick { 1e-6 } else { 1e-9 };
    let alb: Vec<(f64, f64)> = [0.0, 40.0, 80.0]
        .iter()
        .map(|&ti| {
            (
                ti,
                directional_albedo_quadrature(
                    &Exact::new(Surface::single(1.0, 60f64.to_radians()).expect("surface")),
                    &dir(ti, 0.0),
                    tol,
                )
                .unwrap_or(f64::NAN),
            )
        })
        .collect();
    let p = Pit::new(0.7, 60f64.to_radians())?;
    let grey = directional_albedo_quadrature(
        &Exact::new(Surface::single(0.7, 60f64.to_radians())?),
        &dir(30.0, 0.0),
        tol,
    )?;
    out.push(Claim {
        id: "pit_albedo",
        claim: "A pit returns the fraction ρ cos²(Ψ/2)/(1 − ρ sin²(Ψ/2)) of the incident flux whatever \
                the incidence; a white pit returns all of it (energy balance of eq. 11)"
            .into(),
        expected: "∫ f cos θo dω = 1 for ρ = 1 at every θi; = closed form for ρ = 0.7".into(),
        computed: format!(
            "Ψ = 60°, ρ = 1: {}; ρ = 0.7, θi = 30°: {grey:.9} (closed form {:.9})",
            list(&alb, 9),
            p.directional_albedo()
        ),
        holds: alb.iter().all(|a| (a.1 - 1.0).abs() < 100.0 * tol)
            && (grey - p.directional_albedo()).abs() < 100.0 * tol,
    });

    // 14. eq. 13: the orders of scattering sum to the multiple-scattering BRDF
    let p = Pit::new(0.9, 50f64.to_radians())?;
    let sum: f64 = (2..400)
        .map(|k| p.scattering_order_brdf(k).unwrap_or(0.0))
        .sum();
    out.push(Claim {
        id: "eq13_orders",
        claim: "The k-fold scattered light is sin²Ψ/(4π) ρ^k sin^(2(k−2))(Ψ/2) and these orders sum to \
                the diffuse BRDF (eq. 13)"
            .into(),
        expected: "Σ_{k≥2} f_k = ρ² sin²Ψ / (4π (1 − ρ sin²(Ψ/2)))".into(),
        computed: format!(
            "Ψ = 50°, ρ = 0.9: Σ = {sum:.15}, closed form {:.15}",
            p.multiple_scattering_brdf()
        ),
        holds: ((sum - p.multiple_scattering_brdf()) / sum).abs() < 1e-12,
    });

    // 15. perpendicular meridian close to Lambert (fig. 9)
    let perp = meridian(&white, 60.0, 90.0, if q.quick { 5.0 } else { 1.0 }, 80.0);
    let dev = perp
        .iter()
        .map(|p| ((p.1 - lambert) / lambert).abs())
        .fold(0.0, f64::max);
    out.push(Claim {
        id: "perpendicular_near_lambert",
        claim:
            "In the section at right angles to the plane of incidence the BRDF almost coincides \
                with Lambert (§3.2.2, fig. 9; source at 60°)"
                .into(),
        expected: "|f − ρ/π| small (within 10 %) along the 90° meridian, |θo| ≤ 80°".into(),
        computed: format!("largest |f − 1/π| / (1/π) = {:.1} %", 100.0 * dev),
        holds: dev < 0.10,
    });

    // 16–17. histograms at normal incidence (fig. 14, top left) and with a cast shadow
    let px = if q.quick { 60 } else { 160 };
    let settings = TextonSettings {
        width: px,
        height: px,
        samples_per_pixel: 4,
        ..TextonSettings::default()
    };
    let pit = Pit::hemispherical(1.0)?;
    let diffuse = pit.albedo() / PI * pit.diffuse_irradiance(1.0);
    let brightest = pit.albedo() / PI * (1.0 + pit.diffuse_irradiance(1.0));
    let bins = 40;
    let spec = HistogramSpec {
        bins,
        range: Some((0.0, brightest * 1.0001)),
        include_plane: false,
    };
    let n = dir(0.0, 0.0);
    let h = texton_histogram(
        FRAC_PI_2,
        &Scene::new(n, n, Albedo::Grey(1.0)),
        &settings,
        &spec,
    )?;
    let analytic = pitted::imaging::normal_histogram::NormalIncidenceHistogram::new(pit)?;
    let (lowest, _) = analytic.range();
    let worst_bin = (0..bins)
        .map(|k| {
            let (a, b) = h.bin_edges(k);
            (h.fraction(k) - analytic.fraction(a, b)).abs()
        })
        .fold(0.0, f64::max);
    let mode = (0..bins)
        .max_by(|&a, &b| h.fraction(a).total_cmp(&h.fraction(b)))
        .unwrap_or(0);
    let (m0, m1) = h.bin_edges(mode);
    out.push(Claim {
        id: "histogram_normal_incidence",
        claim: "At normal incidence and view the radiance histogram starts at the diffuse radiance (it \
                nowhere vanishes) and is strongly skewed to the high end; it has a closed form (§4.2, \
                fig. 14)"
            .into(),
        expected: format!(
            "lowest radiance = diffuse ρH_d/π = {diffuse:.4}; density linear in L, mode at the \
             brightest radiance ρ(1 + H_d)/π = {brightest:.4}; rendered texton = closed form"
        ),
        computed: format!(
            "closed form: lowest {lowest:.6}, density p(L) = 2πu/(ρ sin²Ψ) rising to its mode at \
             {:.4}; rendered texton ({px}² px, {bins} bins): mode bin [{m0:.4}, {m1:.4}], largest \
             difference of bin fractions from the closed form {worst_bin:.4}",
            analytic.mode()
        ),
        holds: (lowest - diffuse).abs() < 1e-12 && m1 >= brightest * 0.999 && worst_bin < 0.01,
    });
    let oblique = Scene::new(dir(30.0, 0.0), n, Albedo::Grey(1.0));
    let spec2 = HistogramSpec {
        bins,
        range: Some((0.0, brightest * 1.0001)),
        include_plane: false,
    };
    let h2 = texton_histogram(FRAC_PI_2, &oblique, &settings, &spec2)?;
    let shadow_share = h2.class_share(PixelClass::ShadowedCavity);
    let sb = h2.mode_bin(PixelClass::ShadowedCavity).unwrap_or(0);
    let (s0, s1) = h2.bin_edges(sb);
    let diffuse30 = diffuse * 30f64.to_radians().cos();
    let lit_lo = (0..bins)
        .find(|&k| h2.class_fractions(k)[PixelClass::LitCavity as usize] > 0.0)
        .map(|k| h2.bin_edges(k).0)
        .unwrap_or(f64::NAN);
    // the toe of the single-scattering mode: the least direct irradiance m·i over the lit normals
    // of the cap (a dense grid of normals, independent of the rendering)
    let pit30 = Pit::hemispherical(1.0)?;
    let iv = dir(30.0, 0.0).vector();
    let mut least = f64::INFINITY;
    let n_grid = 600;
    for a in 0..=n_grid {
        for b in 0..n_grid {
            let t = FRAC_PI_2 * a as f64 / n_grid as f64;
            let p = 2.0 * PI * b as f64 / n_grid as f64;
            let m = pitted::Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
            if pit30.is_lit(m, iv) {
                least = least.min(m.dot(iv).max(0.0));
            }
        }
    }
    let toe = 1.0 / PI * (least + pit30.diffuse_irradiance(30f64.to_radians().cos()));
    let in_mode =
        h2.class_fractions(sb)[PixelClass::ShadowedCavity as usize] / shadow_share.max(1e-300);
    out.push(Claim {
        id: "histogram_shadow_mode",
        claim: "With oblique incidence (α = 30°, normal view) the cast shadow adds a narrow mode at the \
                diffuse radiance, exactly at the toe of the single-scattering mode (§4.2)"
            .into(),
        expected: format!(
            "all shadowed area in the one bin containing ρH_d cos α/π = {diffuse30:.4}; the lit \
             radiances reach down to that value"
        ),
        computed: format!(
            "shadowed share {:.1} % of the cavity, {:.1} % of it in the bin [{s0:.4}, {s1:.4}]; least \
             lit radiance (normal grid) {toe:.4}; in the rendered texton the lit area starts at \
             {lit_lo:.4} (the lit radiances near the toe cover little area)",
            100.0 * shadow_share,
            100.0 * in_mode
        ),
        holds: s0 <= diffuse30 && diffuse30 <= s1 && (in_mode - 1.0).abs() < 1e-12 && toe - diffuse30 < 0.005,
    });
    Ok(out)
}

/// The section and `data/claims.csv`.
pub fn claims(q: &Quality) -> Result<Section> {
    let list = compute(q)?;
    let held = list.iter().filter(|c| c.holds).count();
    let mut sec = Section::new(
        "The paper's claims, computed",
        format!(
            "Every checkable quantitative statement of the paper, in our words, with what it leads one \
             to expect, what the model computes (exact evaluator, closed forms, rendered textons) and \
             whether that holds: {held} of {} hold. Where the paper says “roughly” or “almost”, the \
             threshold used is in the expected column.",
            list.len()
        ),
    );
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let rows: String = list
        .iter()
        .map(|c| {
            format!(
                "<tr><td style=\"text-align:left\">{}</td><td style=\"text-align:left\">{}</td>\
                 <td style=\"text-align:left\">{}</td><td style=\"text-align:left\">{}</td><td>{}</td></tr>",
                c.id,
                esc(&c.claim),
                esc(&c.expected),
                esc(&c.computed),
                if c.holds { "yes" } else { "<b>no</b>" }
            )
        })
        .collect();
    let csv_rows: Vec<Vec<String>> = list
        .iter()
        .map(|c| {
            vec![
                c.id.to_string(),
                c.claim.clone(),
                c.expected.clone(),
                c.computed.clone(),
                c.holds.to_string(),
            ]
        })
        .collect();
    let file = csv_file(
        "claims.csv",
        &["id", "claim", "expected", "computed", "holds"],
        &csv_rows,
    )?;
    sec.html(
        "Claims",
        format!(
            "<p>Data: <a href=\"{}\">claims.csv</a>.</p><table><thead><tr><th>id</th><th>claim</th>\
             <th>expected</th><th>computed</th><th>holds</th></tr></thead><tbody>{rows}</tbody></table>",
            file.name
        ),
    );
    sec.files.push(file);
    Ok(sec)
}

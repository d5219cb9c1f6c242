//! Gauss–Legendre quadrature nodes (for aperture distributions and albedo integrals).

use std::f64::consts::PI;

/// The `n` Gauss–Legendre nodes and weights on [−1, 1], by Newton iteration on Pₙ from the
/// Tricomi initial guesses. Exact for polynomials of degree ≤ 2n − 1.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    assert!(n >= 1);
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let mut x = (PI * (k as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(n, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre(n, x);
        if d != 0.0 {
            dp = d;
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out.reverse();
    out
}

/// Pₙ(x) and Pₙ'(x) by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn integrates_polynomials_exactly() {
        for n in [1, 2, 5, 16, 40] {
            let q = gauss_legendre(n);
            for deg in 0..(2 * n) {
                let s: f64 = q.iter().map(|&(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!((s - exact).abs() < 1e-13, "n={n} deg={deg}: {s} vs {exact}");
            }
        }
    }
}

/// Gauss–Kronrod (7, 15) nodes on [0, 1] (positive half; symmetric) and weights.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One G7/K15 panel: (Kronrod estimate, |Kronrod − Gauss|).
fn gk15(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let x = h * XGK[j];
        let s = f(c - x) + f(c + x);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// The index of the panel `(a, b, value, error)` with the largest error estimate (the last of
/// equal ones); `panels` is not empty.
fn worst_panel(panels: &[(f64, f64, f64, f64)]) -> usize {
    panels
        .iter()
        .enumerate()
        .max_by(|x, y| x.1 .3.total_cmp(&y.1 .3))
        .expect("non-empty")
        .0
}

/// Adaptive Gauss–Kronrod integration of `f` over [a, b] to relative tolerance `tol` of the
/// running estimate (error ≤ `tol · max(|total|, 1e-300)`, at most 2000 bisections), by recursive
/// bisection of the panel with the largest error. Handles kinks and integrable end-point behaviour.
pub fn adaptive(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    let mut panels: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(64);
    let (v, e) = gk15(f, a, b);
    panels.push((a, b, v, e));
    let (mut total, mut err) = (v, e);
    let mut iterations = 0;
    while err > tol * total.abs().max(1e-300) && iterations < 2000 {
        iterations += 1;
        // bisect the panel with the largest error
        let (pa, pb, pv, pe) = panels.swap_remove(worst_panel(&panels));
        let m = 0.5 * (pa + pb);
        let (v1, e1) = gk15(f, pa, m);
        let (v2, e2) = gk15(f, m, pb);
        total += v1 + v2 - pv;
        err += e1 + e2 - pe;
        panels.push((pa, m, v1, e1));
        panels.push((m, pb, v2, e2));
        if (pb - pa).abs() < 1e-15 * (b - a).abs() {
            break;
        }
    }
    // re-sum to shed the running-update rounding
    panels.iter().map(|p| p.2).sum()
}

/// Adaptive Gauss–Kronrod integration of `f` over consecutive intervals `[breaks[k], breaks[k+1]]`
/// with one global error budget: the panel with the largest error estimate anywhere is bisected
/// until the summed estimate is below `tol` times the magnitude of the total or below `floor`, or
/// after `max_splits` bisections (the error estimate of an integrand that is itself a rounding-level
/// cancellation cannot fall further). Put the break points where `f` has kinks or end-point
/// singularities; panels that contribute nothing cost one rule.
pub fn adaptive_intervals(
    f: &mut dyn FnMut(f64) -> f64,
    breaks: &[f64],
    tol: f64,
    floor: f64,
    max_splits: usize,
) -> f64 {
    let mut panels: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(64);
    let (mut total, mut err) = (0.0, 0.0);
    for w in breaks.windows(2) {
        if w[1] > w[0] {
            let (v, e) = gk15(f, w[0], w[1]);
            panels.push((w[0], w[1], v, e));
            total += v;
            err += e;
        }
    }
    let mut iterations = 0;
    while err > (tol * total.abs()).max(floor) && iterations < max_splits {
        iterations += 1;
        let idx = worst_panel(&panels);
        let (pa, pb, pv, pe) = panels[idx];
        let m = 0.5 * (pa + pb);
        if !(m > pa && m < pb) {
            break; // the panel cannot be split further in floating point
        }
        let (v1, e1) = gk15(f, pa, m);
        let (v2, e2) = gk15(f, m, pb);
        total += v1 + v2 - pv;
        err += e1 + e2 - pe;
        panels[idx] = (pa, m, v1, e1);
        panels.push((m, pb, v2, e2));
    }
    panels.iter().map(|p| p.2).sum()
}

#[cfg(test)]
mod adaptive_tests {
    use super::*;
    #[test]
    fn kinked_and_smooth_integrands() {
        let v = adaptive(&mut |x: f64| (x - 0.3).abs(), 0.0, 1.0, 1e-12);
        assert!((v - (0.045 + 0.245)).abs() < 1e-12, "{v}");
        let v = adaptive(&mut |x: f64| x.sin(), 0.0, PI, 1e-13);
        assert!((v - 2.0).abs() < 1e-13);
        let v = adaptive(&mut |x: f64| x.sqrt(), 0.0, 1.0, 1e-12);
        assert!((v - 2.0 / 3.0).abs() < 1e-11);
    }
}

//! Non-negative mixtures of apertures: the Lawson–Hanson active-set NNLS algorithm, its variant
//! with the weights summing to at most 1, and the mixture fit of a pitted surface.
//!
//! A surface whose pits have apertures `Ψ_k` covering area fractions `w_k ≥ 0` of the plane
//! (`Σ w_k ≤ 1`, the rest flat) has the BRDF (MATH.md §4, with coverage `Σ w_k`)
//!
//! `f = ρ/π + Σ_k w_k (ρ S_k + D_k(ρ) − ρ/π)`,
//!
//! with `S_k = f_single/ρ` of aperture `Ψ_k` and `D_k` its interreflection term. For fixed ρ this
//! is linear in w: a non-negative least-squares problem with one extra inequality. The albedo is
//! found by an outer one-dimensional search (a scan of 21 values, then golden-section refinement
//! around each of the three best local minima of the scan).

use super::least_squares::covariance_from_jacobian;
use super::linalg::householder_least_squares;
use super::models::{interreflection_term, single_factor_column};
use super::{FitData, FittedBrdf};
use crate::error::Error;
use std::f64::consts::PI;

/// A solution of a non-negative least-squares problem.
#[derive(Clone, Debug, PartialEq)]
pub struct NnlsSolution {
    /// The non-negative solution.
    pub x: Vec<f64>,
    /// `‖A x − b‖₂`.
    pub residual_norm: f64,
    /// Iterations of the outer (column-adding) loop.
    pub iterations: usize,
}

fn check_columns(columns: &[Vec<f64>], b: &[f64]) -> Result<(), Error> {
    if columns.is_empty() {
        return Err(Error::invalid("NNLS matrix", "has no columns"));
    }
    if b.is_empty() {
        return Err(Error::invalid("NNLS right-hand side", "is empty"));
    }
    if columns.iter().any(|c| c.len() != b.len()) {
        return Err(Error::invalid(
            "NNLS matrix",
            format!("columns must all have {} rows", b.len()),
        ));
    }
    if columns.iter().flatten().chain(b).any(|v| !v.is_finite()) {
        return Err(Error::invalid("NNLS input", "has non-finite entries"));
    }
    Ok(())
}

fn residual(columns: &[Vec<f64>], x: &[f64], b: &[f64]) -> Vec<f64> {
    let mut r = b.to_vec();
    for (c, &xk) in columns.iter().zip(x) {
        if xk != 0.0 {
            for (r, c) in r.iter_mut().zip(c) {
                *r -= xk * c;
            }
        }
    }
    r
}

/// `min ‖A x − b‖₂` subject to `x ≥ 0`, by the Lawson–Hanson active-set algorithm (Lawson &
/// Hanson, *Solving Least Squares Problems*, 1974, ch. 23, algorithm NNLS). `columns` are the
/// columns of A (each of length m = `b.len()`).
///
/// The passive set P grows by the column with the largest positive dual `a_jᵀ(b − Ax)`; the
/// unconstrained least-squares solution on P (Householder QR) replaces x when it is positive,
/// otherwise x moves towards it until a component reaches zero and leaves P. The loop ends when
/// no dual exceeds `10 ε · max(m, n) · ‖a_j‖ ‖b‖`, or after `3n` outer iterations.
pub fn nnls(columns: &[Vec<f64>], b: &[f64]) -> Result<NnlsSolution, Error> {
    check_columns(columns, b)?;
    let n = columns.len();
    let m = b.len();
    let b_norm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    let col_norm: Vec<f64> = columns
        .iter()
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    let tolerance = 10.0 * f64::EPSILON * m.max(n) as f64 * b_norm;
    let mut x = vec![0.0; n];
    let mut passive = vec![false; n];
    // Columns whose addition just failed (their LS coefficient came out ≤ 0); they are not
    // tried again until x changes, Lawson & Hanson's guard against cycling.
    let mut blocked = vec![false; n];
    let mut iterations = 0;
    loop {
        let r = residual(columns, &x, b);
        let dual: Vec<f64> = columns
            .iter()
            .map(|c| c.iter().zip(&r).map(|(c, r)| c * r).sum())
            .collect();
        let candidate = (0..n)
            .filter(|&j| {
                !passive[j] && !blocked[j] && dual[j] > tolerance * col_norm[j].max(1e-300)
            })
            .max_by(|&a, &c| (dual[a] / col_norm[a]).total_cmp(&(dual[c] / col_norm[c])));
        let Some(t) = candidate else { break };
        if iterations >= 3 * n {
            break;
        }
        iterations += 1;
        passive[t] = true;
        let mut first = true;
        loop {
            let set: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
            let sub: Vec<Vec<f64>> = set.iter().map(|&j| columns[j].clone()).collect();
            let z_sub = householder_least_squares(&sub, b);
            let mut z = vec![0.0; n];
            for (k, &j) in set.iter().enumerate() {
                z[j] = z_sub[k];
            }
            if first && z[t] <= 0.0 {
                // The new column does not help: undo and block it.
                passive[t] = false;
                blocked[t] = true;
                break;
            }
            first = false;
            if set.iter().all(|&j| z[j] > 0.0) {
                x = z;
                blocked.iter_mut().for_each(|b| *b = false);
                break;
            }
            // Step from x towards z until the first passive component reaches zero; that one
            // (and any other that rounding leaves at a negligible value) leaves P.
            let (leaving, alpha) = set
                .iter()
                .filter(|&&j| z[j] <= 0.0)
                .map(|&j| (j, x[j] / (x[j] - z[j])))
                .fold(
                    (usize::MAX, f64::INFINITY),
                    |a, b| if b.1 < a.1 { b } else { a },
                );
            for &j in &set {
                x[j] += alpha * (z[j] - x[j]);
            }
            let largest = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for &j in &set {
                if j == leaving || x[j] <= 1e-14 * largest {
                    x[j] = 0.0;
                    passive[j] = false;
                }
            }
            blocked.iter_mut().for_each(|b| *b = false);
        }
    }
    let r = residual(columns, &x, b);
    Ok(NnlsSolution {
        residual_norm: r.iter().map(|v| v * v).sum::<f64>().sqrt(),
        x,
        iterations,
    })
}

/// `min ‖A x − b‖₂` subject to `x ≥ 0` and `Σ x ≤ 1`.
///
/// First [`nnls`] without the sum; if its solution sums to at most 1 it is optimal. Otherwise the
/// sum constraint is active at the optimum (the problem is convex), and `Σ x = 1` is imposed by
/// weighting (Lawson & Hanson ch. 22): the row `M · 1ᵀ x = M` with `M = 10⁴ max ‖a_j‖` is added to
/// the system; the result is rescaled to sum exactly 1.
pub fn nnls_sum_at_most_one(columns: &[Vec<f64>], b: &[f64]) -> Result<NnlsSolution, Error> {
    let free = nnls(columns, b)?;
    if free.x.iter().sum::<f64>() <= 1.0 + 1e-12 {
        return Ok(free);
    }
    let big = 1e4
        * columns
            .iter()
            .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
            .fold(0.0, f64::max)
            .max(1e-300);
    let augmented: Vec<Vec<f64>> = columns
        .iter()
        .map(|c| {
            let mut v = Vec::with_capacity(c.len() + 1);
            v.push(big);
            v.extend_from_slice(c);
            v
        })
        .collect();
    let mut rhs = Vec::with_capacity(b.len() + 1);
    rhs.push(big);
    rhs.extend_from_slice(b);
    let mut sol = nnls(&augmented, &rhs)?;
    let sum: f64 = sol.x.iter().sum();
    if sum > 0.0 {
        sol.x.iter_mut().for_each(|v| *v /= sum);
    }
    let r = residual(columns, &sol.x, b);
    sol.residual_norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
    Ok(sol)
}

/// The mixture fit's result before it becomes a [`super::FitResult`].
pub(crate) struct MixtureFit {
    pub names: Vec<String>,
    pub values: Vec<f64>,
    pub stderr: Vec<f64>,
    pub at_bound: Vec<String>,
    pub predicted: Vec<f64>,
    pub free_parameters: usize,
    pub fitted: FittedBrdf,
}

/// The name of the weight of aperture `a` (radians): `weight_<degrees>`, e.g. `weight_45`.
pub fn weight_name(aperture: f64) -> String {
    let deg = (aperture.to_degrees() * 1e6).round() / 1e6;
    format!("weight_{deg}")
}

struct Tables<'a> {
    data: &'a FitData,
    apertures: &'a [f64],
    /// S_k at every geometry, per aperture.
    single: Vec<Vec<f64>>,
}

impl Tables<'_> {
    /// Weighted columns and right-hand side for albedo `rho`.
    fn system(&self, rho: f64) -> (Vec<Vec<f64>>, Vec<f64>) {
        let flat = rho / PI;
        let columns = self
            .apertures
            .iter()
            .zip(&self.single)
            .map(|(&a, s)| {
                let (d, _, _) = interreflection_term(rho, a);
                s.iter()
                    .zip(&self.data.sqrt_weight)
                    .map(|(s, w)| w * (rho * s + d - flat))
                    .collect()
            })
            .collect();
        let rhs = self
            .data
            .measured
            .iter()
            .zip(&self.data.sqrt_weight)
            .map(|(y, w)| w * (y - flat))
            .collect();
        (columns, rhs)
    }

    fn solve(&self, rho: f64) -> Result<NnlsSolution, Error> {
        let (columns, rhs) = self.system(rho);
        nnls_sum_at_most_one(&columns, &rhs)
    }

    /// The albedo of the least residual: a scan of 21 values, then golden-section refinement
    /// around each of the three best local minima of the scan (and the ends of their brackets,
    /// where the minimum may be a bound of ρ).
    fn best_albedo(&self) -> Result<f64, Error> {
        let cost = |rho: f64| -> Result<f64, Error> { Ok(self.solve(rho)?.residual_norm) };
        let scan: Vec<(f64, f64)> = (0..=20)
            .map(|k| {
                let rho = k as f64 / 20.0;
                cost(rho).map(|c| (rho, c))
            })
            .collect::<Result<_, _>>()?;
        let mut minima: Vec<usize> = (0..scan.len())
            .filter(|&k| {
                (k == 0 || scan[k].1 <= scan[k - 1].1)
                    && (k + 1 == scan.len() || scan[k].1 <= scan[k + 1].1)
            })
            .collect();
        minima.sort_by(|&a, &b| scan[a].1.total_cmp(&scan[b].1));
        minima.truncate(3);
        let mut best = (scan[minima[0]].0, scan[minima[0]].1);
        for &k in &minima {
            let lo = if k == 0 { 0.0 } else { scan[k - 1].0 };
            let hi = if k + 1 == scan.len() {
                1.0
            } else {
                scan[k + 1].0
            };
            let (rho, c) = golden_section(lo, hi, 1e-7, &cost)?;
            if c < best.1 {
                best = (rho, c);
            }
            for end in [lo, hi] {
                let ce = cost(end)?;
                if ce < best.1 {
                    best = (end, ce);
                }
            }
        }
        Ok(best.0)
    }

    /// The weights at albedo `rho`, with `Σ w ≤ 1` exact: the solver holds it to rounding (1 + 1
    /// ulp where it is active), and the coverage is a fraction.
    fn weights(&self, rho: f64) -> Result<Vec<f64>, Error> {
        let mut weights = self.solve(rho)?.x;
        let sum: f64 = weights.iter().sum();
        if sum > 1.0 {
            weights.iter_mut().for_each(|w| *w /= sum);
        }
        Ok(weights)
    }

    /// The predictions at (ρ, w) and the weighted Jacobian of the residuals in (ρ, the positive
    /// weights), for the standard errors.
    fn linearise(&self, rho: f64, weights: &[f64]) -> Linearisation {
        let n = self.data.measured.len();
        let flat = rho / PI;
        let mut predicted = vec![flat; n];
        let mut d_rho = vec![1.0 / PI; n];
        let mut basis: Vec<Vec<f64>> = Vec::new();
        for (k, &a) in self.apertures.iter().enumerate() {
            let (d, dd, _) = interreflection_term(rho, a);
            let s = &self.single[k];
            let column: Vec<f64> = s.iter().map(|s| rho * s + d - flat).collect();
            for j in 0..n {
                predicted[j] += weights[k] * column[j];
                d_rho[j] += weights[k] * (s[j] + dd - 1.0 / PI);
            }
            if weights[k] > 0.0 {
                basis.push(column);
            }
        }
        let p = 1 + basis.len();
        let mut jac = vec![0.0; n * p];
        for j in 0..n {
            let w = self.data.sqrt_weight[j];
            jac[j * p] = w * d_rho[j];
            for (k, col) in basis.iter().enumerate() {
                jac[j * p + 1 + k] = w * col[j];
            }
        }
        Linearisation { predicted, jac, p }
    }
}

/// The mixture's predictions and the weighted Jacobian (n × p, row-major) in (ρ, the positive
/// weights).
struct Linearisation {
    predicted: Vec<f64>,
    jac: Vec<f64>,
    /// 1 + the number of positive weights.
    p: usize,
}

/// The covariance of (ρ, the positive weights), conditioned on `Σ w = 1` where that constraint
/// is active.
struct MixtureCovariance {
    matrix: Vec<f64>,
    identifiable: Vec<bool>,
    p: usize,
}

impl MixtureCovariance {
    fn new(model: &Linearisation, data: &FitData, sum_active: bool) -> MixtureCovariance {
        let (n, p) = (data.measured.len(), model.p);
        let rss: f64 = (0..n)
            .map(|j| (data.sqrt_weight[j] * (model.predicted[j] - data.measured[j])).powi(2))
            .sum();
        let cov =
            covariance_from_jacobian(&model.jac, n, p, rss, data.used + usize::from(sum_active));
        let mut matrix = cov.matrix;
        if sum_active && cov.identifiable.iter().all(|&b| b) {
            // Condition on Σ w = 1: C ← C − (C a)(aᵀ C)/(aᵀ C a) with a = (0, 1, …, 1).
            let a: Vec<f64> = (0..p).map(|k| if k == 0 { 0.0 } else { 1.0 }).collect();
            let ca: Vec<f64> = (0..p)
                .map(|r| (0..p).map(|c| matrix[r * p + c] * a[c]).sum())
                .collect();
            let aca: f64 = (0..p).map(|k| a[k] * ca[k]).sum();
            if aca > 0.0 && aca.is_finite() {
                for r in 0..p {
                    for c in 0..p {
                        matrix[r * p + c] -= ca[r] * ca[c] / aca;
                    }
                }
            }
        }
        MixtureCovariance {
            matrix,
            identifiable: cov.identifiable,
            p,
        }
    }

    /// The standard error of parameter `k` (0: ρ, then the positive weights); `+∞` where the
    /// data cannot determine it.
    fn stderr(&self, k: usize) -> f64 {
        if self.identifiable[k] {
            self.matrix[k * self.p + k].max(0.0).sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// The standard error of the coverage `Σ w` over the positive weights (NaN where the
    /// coverage sits at a bound: all weights zero or `Σ w = 1`).
    fn coverage_stderr(&self, at_bound: bool) -> f64 {
        let p = self.p;
        if at_bound {
            f64::NAN
        } else if self.identifiable[1..].iter().all(|&b| b) {
            (1..p)
                .flat_map(|r| (1..p).map(move |c| (r, c)))
                .map(|(r, c)| self.matrix[r * p + c])
                .sum::<f64>()
                .max(0.0)
                .sqrt()
        } else {
            f64::INFINITY
        }
    }
}

/// Golden-section minimisation of `f` on `[a, b]` to an interval below `tol`.
fn golden_section(
    mut a: f64,
    mut b: f64,
    tol: f64,
    f: &dyn Fn(f64) -> Result<f64, Error>,
) -> Result<(f64, f64), Error> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while b - a > tol {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d)?;
        }
    }
    Ok(if fc <= fd { (c, fc) } else { (d, fd) })
}

/// Fits the mixture: albedo by the outer search, weights by [`nnls_sum_at_most_one`], standard
/// errors from the Jacobian in (ρ, the positive weights).
pub(crate) fn fit_mixture(data: &FitData, apertures: &[f64]) -> Result<MixtureFit, Error> {
    let tables = Tables {
        data,
        apertures,
        single: apertures
            .iter()
            .map(|&a| single_factor_column(a, &data.geometries))
            .collect(),
    };
    let rho = tables.best_albedo()?;
    let weights = tables.weights(rho)?;
    let coverage: f64 = weights.iter().sum::<f64>().min(1.0);
    let sum_active = coverage >= 1.0 - 1e-9;
    let model = tables.linearise(rho, &weights);
    let free_parameters = model.p - usize::from(sum_active);
    let cov = MixtureCovariance::new(&model, data, sum_active);
    let coverage_at_bound = sum_active || model.p == 1;

    let mut names = vec!["albedo".to_string(), "coverage".to_string()];
    let mut values = vec![rho, coverage];
    let mut stderr = vec![cov.stderr(0), cov.coverage_stderr(coverage_at_bound)];
    let mut at_bound = Vec::new();
    if rho <= 0.0 || rho >= 1.0 {
        at_bound.push("albedo".to_string());
    }
    if coverage_at_bound {
        at_bound.push("coverage".to_string());
    }
    let mut slot = 1;
    for (k, &a) in apertures.iter().enumerate() {
        let name = weight_name(a);
        values.push(weights[k]);
        if weights[k] > 0.0 {
            stderr.push(cov.stderr(slot));
            slot += 1;
        } else {
            stderr.push(f64::NAN);
            at_bound.push(name.clone());
        }
        names.push(name);
    }
    Ok(MixtureFit {
        names,
        values,
        stderr,
        at_bound,
        predicted: model.predicted,
        free_parameters,
        fitted: FittedBrdf::Mixture {
            albedo: rho,
            coverage,
            nodes: apertures.iter().copied().zip(weights).collect(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Brute force: the best least-squares solution over all supports with positive coefficients.
    fn brute_force(columns: &[Vec<f64>], b: &[f64]) -> f64 {
        let n = columns.len();
        let mut best = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        for mask in 1u32..(1 << n) {
            let set: Vec<usize> = (0..n).filter(|&j| mask & (1 << j) != 0).collect();
            let sub: Vec<Vec<f64>> = set.iter().map(|&j| columns[j].clone()).collect();
            let z = householder_least_squares(&sub, b);
            if z.iter().all(|&v| v >= 0.0) {
                let mut x = vec![0.0; n];
                for (k, &j) in set.iter().enumerate() {
                    x[j] = z[k];
                }
                let r = residual(columns, &x, b);
                best = best.min(r.iter().map(|v| v * v).sum::<f64>().sqrt());
            }
        }
        best
    }

    #[test]
    fn nnls_matches_brute_force_and_kkt() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        for _ in 0..50 {
            let (m, n) = (8, 5);
            let columns: Vec<Vec<f64>> = (0..n)
                .map(|_| (0..m).map(|_| rng.random::<f64>() - 0.3).collect())
                .collect();
            let b: Vec<f64> = (0..m).map(|_| rng.random::<f64>() - 0.5).collect();
            let s = nnls(&columns, &b).unwrap();
            assert!(s.x.iter().all(|&v| v >= 0.0));
            let bf = brute_force(&columns, &b);
            assert!(
                (s.residual_norm - bf).abs() < 1e-10,
                "{} vs {bf}",
                s.residual_norm
            );
            // KKT: dual ≤ 0 on the zero set, = 0 on the positive set
            let r = residual(&columns, &s.x, &b);
            for (j, c) in columns.iter().enumerate() {
                let dual: f64 = c.iter().zip(&r).map(|(c, r)| c * r).sum();
                if s.x[j] > 0.0 {
                    assert!(dual.abs() < 1e-10, "{dual}");
                } else {
                    assert!(dual < 1e-10, "{dual}");
                }
            }
        }
    }

    #[test]
    fn sum_constraint_is_respected_and_optimal() {
        // b = 2·a₀: unconstrained x₀ = 2; with Σx ≤ 1 the best is x₀ = 1 (other column useless).
        let columns = vec![vec![1.0, 0.0, 1.0], vec![0.0, 1.0, -1.0]];
        let b = [2.0, 0.0, 2.0];
        let s = nnls_sum_at_most_one(&columns, &b).unwrap();
        assert!(
            (s.x[0] - 1.0).abs() < 1e-9 && s.x[1].abs() < 1e-9,
            "{:?}",
            s.x
        );
        // Two useful columns that must share the unit budget: b = a₀ + a₁ with orthogonal columns,
        // the optimum on Σx = 1 is x = (½, ½).
        let columns = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let s = nnls_sum_at_most_one(&columns, &[1.0, 1.0]).unwrap();
        assert!(
            (s.x[0] - 0.5).abs() < 1e-8 && (s.x[1] - 0.5).abs() < 1e-8,
            "{:?}",
            s.x
        );
        // inactive constraint: the plain NNLS answer
        let s = nnls_sum_at_most_one(&columns, &[0.2, 0.3]).unwrap();
        assert!((s.x[0] - 0.2).abs() < 1e-14 && (s.x[1] - 0.3).abs() < 1e-14);
    }

    #[test]
    fn rejects_bad_input() {
        assert!(nnls(&[], &[1.0]).is_err());
        assert!(nnls(&[vec![1.0]], &[1.0, 2.0]).is_err());
        assert!(nnls(&[vec![f64::NAN]], &[1.0]).is_err());
    }

    #[test]
    fn golden_section_finds_parabola_minimum() {
        let (x, _) = golden_section(0.0, 1.0, 1e-9, &|x| Ok((x - 0.3).powi(2))).unwrap();
        assert!((x - 0.3).abs() < 1e-8);
    }
}

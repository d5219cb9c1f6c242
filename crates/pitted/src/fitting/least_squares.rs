//! Bounded non-linear least squares: a projected Levenberg–Marquardt method with deterministic
//! multistart, and standard errors from the Jacobian.
//!
//! Minimises `F(x) = ½ Σ r_j(x)²` over the box `lo ≤ x ≤ hi`.
//!
//! **Step.** At `x` with Jacobian `J` (n × p), gradient `g = Jᵀr` and normal matrix `A = JᵀJ`,
//! the step solves `(A + λ diag(A)) δ = −g` (Marquardt's scaling, so the damping does not depend
//! on the parameters' units) over the *free* parameters; a parameter sitting on a bound whose
//! gradient points outwards (`x = lo` with `g > 0`, or `x = hi` with `g < 0`) is held fixed for
//! that iteration. The trial point is projected on the box, `x⁺ = clamp(x + δ)`.
//!
//! **Damping.** The gain ratio `ϱ = (F(x) − F(x⁺)) / (L(0) − L(δ))` with the linear model's
//! predicted decrease `L(0) − L(δ) = −gᵀδ − ½ δᵀAδ` (δ the projected step) updates λ as in
//! Nielsen's rule (Madsen, Nielsen & Tingleff, *Methods for non-linear least squares problems*,
//! 2004, §3.2): accepted (ϱ > 0): `λ ← λ · max(1/3, 1 − (2ϱ − 1)³)`, `ν ← 2`; rejected:
//! `λ ← λ ν`, `ν ← 2ν`.
//!
//! **Stopping** (MINPACK-like, all relative): cost reduction `≤ ftol · F`, step `≤ xtol` of the
//! parameter scale (the bound range where finite), every free gradient component's cosine
//! `|g_k| / (‖J_k‖ ‖r‖) ≤ gtol`, or λ beyond 10²⁰ (no descent left at working precision).
//!
//! **Multistart.** [`multistart`] evaluates the cost at a deterministic set of candidate points
//! (a grid, or [`latin_hypercube`]), and runs the method from the best few candidates that are
//! mutually distinct (at least 20 % of a parameter's scale apart), keeping the best end point.
//!
//! **Standard errors.** [`covariance`]: `C = s² (JᵀJ)⁻¹` with `s² = 2F / (n − p)`, the
//! Gaussian approximation for residuals with equal variance (weights already folded into the
//! residuals). A parameter that the data cannot determine (a zero or dependent Jacobian column,
//! e.g. an aperture when the coverage is 0) gets an infinite standard error and the others are
//! conditional on it. Parameters on a bound keep the unconstrained curvature's value (as in
//! common practice); the Gaussian approximation is one-sided there.

use super::linalg::{inverse_identifiable, solve_symmetric};
use crate::error::Error;

/// A least-squares problem `min ½ Σ r_j(x)²` over a box.
pub trait LeastSquaresProblem {
    /// The number of parameters p.
    fn parameter_count(&self) -> usize;
    /// The number of residuals n.
    fn residual_count(&self) -> usize;
    /// Lower and upper bounds of the parameters (each of length p; ±∞ for none).
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// The residuals `r(x)` into `out` (length n).
    fn residuals(&self, params: &[f64], out: &mut [f64]) -> Result<(), Error>;
    /// The Jacobian `∂r_j/∂x_k` into `out`, row-major n × p, given the residuals at `params`.
    /// The default uses central differences (one-sided at a bound) with step
    /// `1e-6 · max(|x_k|, 1e-3 · scale_k)`.
    fn jacobian(&self, params: &[f64], residuals: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let (lo, hi) = self.bounds();
        let (n, p) = (self.residual_count(), self.parameter_count());
        let mut x = params.to_vec();
        let mut r_plus = vec![0.0; n];
        let mut r_minus = vec![0.0; n];
        for k in 0..p {
            let scale = parameter_scale(lo[k], hi[k], params[k]);
            let h = 1e-6 * params[k].abs().max(1e-3 * scale);
            let up = params[k] + h <= hi[k];
            let down = params[k] - h >= lo[k];
            match (up, down) {
                (true, true) => {
                    x[k] = params[k] + h;
                    self.residuals(&x, &mut r_plus)?;
                    x[k] = params[k] - h;
                    self.residuals(&x, &mut r_minus)?;
                    for j in 0..n {
                        out[j * p + k] = (r_plus[j] - r_minus[j]) / (2.0 * h);
                    }
                }
                (true, false) => {
                    x[k] = params[k] + h;
                    self.residuals(&x, &mut r_plus)?;
                    for j in 0..n {
                        out[j * p + k] = (r_plus[j] - residuals[j]) / h;
                    }
                }
                _ => {
                    x[k] = params[k] - h;
                    self.residuals(&x, &mut r_minus)?;
                    for j in 0..n {
                        out[j * p + k] = (residuals[j] - r_minus[j]) / h;
                    }
                }
            }
            x[k] = params[k];
        }
        Ok(())
    }
}

/// Settings of the Levenberg–Marquardt iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LmOptions {
    /// Most iterations (accepted or rejected steps) per start.
    pub max_iterations: usize,
    /// Relative cost reduction below which an accepted step ends the iteration.
    pub ftol: f64,
    /// Step, relative to the parameter scale, below which the iteration ends.
    pub xtol: f64,
    /// Gradient cosine below which the iteration ends.
    pub gtol: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 200,
            ftol: 1e-12,
            xtol: 1e-10,
            gtol: 1e-10,
        }
    }
}

/// Why the iteration stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination {
    /// The cost decreased by less than `ftol` relative.
    SmallCostReduction,
    /// The step was below `xtol` of the parameter scale.
    SmallStep,
    /// The projected gradient vanished (to `gtol`), or every parameter is held at a bound.
    SmallGradient,
    /// The damping grew without bound: no decrease is possible at working precision.
    NoDescent,
    /// `max_iterations` was reached.
    MaxIterations,
}

impl Termination {
    /// Whether the end point is a (local) minimum to the requested tolerances.
    pub fn converged(self) -> bool {
        !matches!(self, Termination::MaxIterations)
    }
}

/// The end point of a Levenberg–Marquardt run.
#[derive(Clone, Debug, PartialEq)]
pub struct LmSolution {
    /// The parameters.
    pub params: Vec<f64>,
    /// The residuals there.
    pub residuals: Vec<f64>,
    /// The cost `½ Σ r²` there.
    pub cost: f64,
    /// Iterations used (accepted plus rejected steps).
    pub iterations: usize,
    /// Why it stopped.
    pub termination: Termination,
}

/// The scale of a parameter for step sizes and distances: the bound range where finite and
/// positive, else `max(|x|, 1)`.
fn parameter_scale(lo: f64, hi: f64, x: f64) -> f64 {
    let range = hi - lo;
    if range.is_finite() && range > 0.0 {
        range
    } else {
        x.abs().max(1.0)
    }
}

fn check_problem<P: LeastSquaresProblem + ?Sized>(
    problem: &P,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let p = problem.parameter_count();
    let (lo, hi) = problem.bounds();
    if p == 0 {
        return Err(Error::invalid("least-squares problem", "has no parameters"));
    }
    if problem.residual_count() == 0 {
        return Err(Error::invalid("least-squares problem", "has no residuals"));
    }
    if lo.len() != p || hi.len() != p {
        return Err(Error::invalid(
            "least-squares bounds",
            format!("must have one entry per parameter ({p})"),
        ));
    }
    for k in 0..p {
        if lo[k].is_nan() || hi[k].is_nan() || lo[k] > hi[k] {
            return Err(Error::invalid(
                "least-squares bounds",
                format!(
                    "parameter {k}: need lower ≤ upper, got [{}, {}]",
                    lo[k], hi[k]
                ),
            ));
        }
    }
    Ok((lo, hi))
}

fn clamp_into(x: &mut [f64], lo: &[f64], hi: &[f64]) {
    for k in 0..x.len() {
        x[k] = x[k].clamp(lo[k], hi[k]);
    }
}

fn sum_squares(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Runs bounded Levenberg–Marquardt from `start` (projected onto the box first).
pub fn levenberg_marquardt<P: LeastSquaresProblem + ?Sized>(
    problem: &P,
    start: &[f64],
    options: &LmOptions,
) -> Result<LmSolution, Error> {
    let (lo, hi) = check_problem(problem)?;
    let (n, p) = (problem.residual_count(), problem.parameter_count());
    if start.len() != p || start.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "least-squares start",
            format!("must be {p} finite numbers"),
        ));
    }
    let scale: Vec<f64> = (0..p)
        .map(|k| parameter_scale(lo[k], hi[k], start[k]))
        .collect();
    let mut at = Iterate::start(problem, start, lo, hi)?;
    let mut damping = Damping::new();
    let mut trial = vec![0.0; p];
    let mut r_trial = vec![0.0; n];
    let mut iterations = 0;
    let termination = loop {
        if iterations >= options.max_iterations {
            break Termination::MaxIterations;
        }
        let free = at.free_parameters();
        if free.is_empty() || at.gradient_is_small(&free, options.gtol) || at.cost == 0.0 {
            break Termination::SmallGradient;
        }
        iterations += 1;
        let Some(step) = at.damped_step(&free, damping.lambda) else {
            if damping.reject() {
                break Termination::NoDescent;
            }
            continue;
        };
        let delta = at.projected_trial(&free, &step, &mut trial);
        let step_size = (0..p)
            .map(|k| delta[k].abs() / scale[k])
            .fold(0.0, f64::max);
        if step_size <= options.xtol {
            break Termination::SmallStep;
        }
        let predicted = at.predicted_decrease(&delta);
        problem.residuals(&trial, &mut r_trial)?;
        let cost_trial = 0.5 * sum_squares(&r_trial);
        let gain = if predicted > 0.0 && cost_trial.is_finite() {
            (at.cost - cost_trial) / predicted
        } else {
            -1.0
        };
        if gain > 0.0 && cost_trial < at.cost {
            let previous = at.cost;
            let reduction = previous - cost_trial;
            damping.accept(gain);
            at.accept(&mut trial, &mut r_trial, cost_trial)?;
            if reduction <= options.ftol * previous {
                break Termination::SmallCostReduction;
            }
        } else if damping.reject() {
            break Termination::NoDescent;
        }
    };
    Ok(LmSolution {
        params: at.x,
        residuals: at.r,
        cost: at.cost,
        iterations,
        termination,
    })
}

/// Marquardt's damping λ with Nielsen's update (module documentation, **Damping**).
struct Damping {
    lambda: f64,
    /// The factor of the next rejection.
    nu: f64,
}

impl Damping {
    fn new() -> Damping {
        Damping {
            lambda: 1e-3,
            nu: 2.0,
        }
    }
    /// An accepted step with gain ratio `gain` > 0: `λ ← λ · max(1/3, 1 − (2ϱ − 1)³)`, `ν ← 2`.
    fn accept(&mut self, gain: f64) {
        self.lambda *= (1.0f64 / 3.0).max(1.0 - (2.0 * gain - 1.0).powi(3));
        self.nu = 2.0;
    }
    /// A rejected (or unsolvable) step: `λ ← λ ν`, `ν ← 2ν`. True when λ passed 10²⁰: no
    /// descent is left at working precision.
    fn reject(&mut self) -> bool {
        self.lambda *= self.nu;
        self.nu *= 2.0;
        self.lambda > 1e20
    }
}

/// The current point of [`levenberg_marquardt`] with its residuals, cost and the linear model
/// there: Jacobian `J` (n × p, row-major), normal matrix `A = JᵀJ`, gradient `g = Jᵀr` and the
/// column norms `‖J_k‖`.
struct Iterate<'a, P: ?Sized> {
    problem: &'a P,
    lo: Vec<f64>,
    hi: Vec<f64>,
    x: Vec<f64>,
    r: Vec<f64>,
    cost: f64,
    jac: Vec<f64>,
    normal: Vec<f64>,
    grad: Vec<f64>,
    column_norm: Vec<f64>,
}

impl<'a, P: LeastSquaresProblem + ?Sized> Iterate<'a, P> {
    /// The start projected on the box, with a finite cost, linearised.
    fn start(
        problem: &'a P,
        start: &[f64],
        lo: Vec<f64>,
        hi: Vec<f64>,
    ) -> Result<Iterate<'a, P>, Error> {
        let (n, p) = (problem.residual_count(), problem.parameter_count());
        let mut x = start.to_vec();
        clamp_into(&mut x, &lo, &hi);
        let mut r = vec![0.0; n];
        problem.residuals(&x, &mut r)?;
        let cost = 0.5 * sum_squares(&r);
        if !cost.is_finite() {
            return Err(Error::invalid(
                "least-squares start",
                "gives a non-finite cost",
            ));
        }
        let mut at = Iterate {
            problem,
            lo,
            hi,
            x,
            r,
            cost,
            jac: vec![0.0; n * p],
            normal: vec![0.0; p * p],
            grad: vec![0.0; p],
            column_norm: vec![0.0; p],
        };
        at.linearise()?;
        Ok(at)
    }

    /// The Jacobian at `x` and from it `A`, `g` and the column norms.
    fn linearise(&mut self) -> Result<(), Error> {
        let p = self.x.len();
        self.problem.jacobian(&self.x, &self.r, &mut self.jac)?;
        let (normal, grad) = (&mut self.normal, &mut self.grad);
        normal.iter_mut().for_each(|v| *v = 0.0);
        grad.iter_mut().for_each(|v| *v = 0.0);
        for (j, row) in self.jac.chunks_exact(p).enumerate() {
            for a in 0..p {
                grad[a] += row[a] * self.r[j];
                for b in a..p {
                    normal[a * p + b] += row[a] * row[b];
                }
            }
        }
        for a in 0..p {
            for b in 0..a {
                normal[a * p + b] = normal[b * p + a];
            }
            self.column_norm[a] = normal[a * p + a].sqrt();
        }
        if normal.iter().chain(grad.iter()).any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                "least-squares Jacobian",
                "has non-finite entries",
            ));
        }
        Ok(())
    }

    /// The parameters not held at a bound by an outward gradient.
    fn free_parameters(&self) -> Vec<usize> {
        let (x, g) = (&self.x, &self.grad);
        (0..x.len())
            .filter(|&k| {
                !((x[k] <= self.lo[k] && g[k] > 0.0) || (x[k] >= self.hi[k] && g[k] < 0.0))
            })
            .collect()
    }

    /// Whether every free gradient component's cosine `|g_k| / (‖J_k‖ ‖r‖)` is at most `gtol`.
    fn gradient_is_small(&self, free: &[usize], gtol: f64) -> bool {
        let r_norm = (2.0 * self.cost).sqrt();
        free.iter().all(|&k| {
            self.grad[k] == 0.0 || self.grad[k].abs() <= gtol * self.column_norm[k] * r_norm
        })
    }

    /// The step δ on the free set solving `(A + λ diag A) δ = −g` (`None` where the system is
    /// singular).
    fn damped_step(&self, free: &[usize], lambda: f64) -> Option<Vec<f64>> {
        let (p, m) = (self.x.len(), free.len());
        let normal = &self.normal;
        let max_diag = free.iter().map(|&k| normal[k * p + k]).fold(0.0, f64::max);
        let mut system = vec![0.0; m * m];
        let mut rhs = vec![0.0; m];
        for (a, &ka) in free.iter().enumerate() {
            for (b, &kb) in free.iter().enumerate() {
                system[a * m + b] = normal[ka * p + kb];
            }
            let d = normal[ka * p + ka]
                .max(1e-12 * max_diag)
                .max(f64::MIN_POSITIVE);
            system[a * m + a] += lambda * d;
            rhs[a] = -self.grad[ka];
        }
        solve_symmetric(&system, m, &rhs)
    }

    /// The trial point `clamp(x + δ)` into `trial`; returns the projected step `trial − x`.
    fn projected_trial(&self, free: &[usize], step: &[f64], trial: &mut [f64]) -> Vec<f64> {
        trial.copy_from_slice(&self.x);
        for (a, &k) in free.iter().enumerate() {
            trial[k] += step[a];
        }
        clamp_into(trial, &self.lo, &self.hi);
        trial.iter().zip(&self.x).map(|(t, x)| t - x).collect()
    }

    /// The linear model's decrease for the projected step δ, `L(0) − L(δ) = −gᵀδ − ½ δᵀAδ`.
    fn predicted_decrease(&self, delta: &[f64]) -> f64 {
        let p = delta.len();
        let mut quad = 0.0;
        for a in 0..p {
            for b in 0..p {
                quad += delta[a] * self.normal[a * p + b] * delta[b];
            }
        }
        -(0..p).map(|k| self.grad[k] * delta[k]).sum::<f64>() - 0.5 * quad
    }

    /// Moves to the trial point (its residuals and cost), swapping the buffers, and linearises
    /// there.
    fn accept(
        &mut self,
        trial: &mut Vec<f64>,
        r_trial: &mut Vec<f64>,
        cost: f64,
    ) -> Result<(), Error> {
        std::mem::swap(&mut self.x, trial);
        std::mem::swap(&mut self.r, r_trial);
        self.cost = cost;
        self.linearise()
    }
}

/// The result of [`multistart`]: the best run and how the runs agreed.
#[derive(Clone, Debug, PartialEq)]
pub struct MultistartSolution {
    /// The run with the lowest cost.
    pub best: LmSolution,
    /// The start points used, in order of their initial cost.
    pub starts: Vec<Vec<f64>>,
    /// The end cost of each run, in the order of `starts`.
    pub costs: Vec<f64>,
}

impl MultistartSolution {
    /// How many runs ended within `relative` of the best cost (1 means only the best found it).
    pub fn runs_reaching_best(&self, relative: f64) -> usize {
        let best = self.best.cost;
        self.costs
            .iter()
            .filter(|&&c| c <= best + relative * best.max(f64::MIN_POSITIVE))
            .count()
    }
}

/// Multistart Levenberg–Marquardt: evaluates the cost at every candidate (projected on the
/// box), then runs [`levenberg_marquardt`] from the `runs` best candidates that are mutually
/// distinct (max-norm distance ≥ 0.2 in units of the parameter scales), returning the best end
/// point. Deterministic for deterministic candidates.
pub fn multistart<P: LeastSquaresProblem + ?Sized>(
    problem: &P,
    candidates: &[Vec<f64>],
    runs: usize,
    options: &LmOptions,
) -> Result<MultistartSolution, Error> {
    let (lo, hi) = check_problem(problem)?;
    let (n, p) = (problem.residual_count(), problem.parameter_count());
    if candidates.is_empty() || runs == 0 {
        return Err(Error::invalid(
            "multistart",
            "needs at least one candidate and one run",
        ));
    }
    let mut r = vec![0.0; n];
    let mut scored: Vec<(f64, Vec<f64>)> = Vec::with_capacity(candidates.len());
    for c in candidates {
        if c.len() != p || c.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                "multistart candidate",
                format!("must be {p} finite numbers"),
            ));
        }
        let mut x = c.clone();
        clamp_into(&mut x, &lo, &hi);
        problem.residuals(&x, &mut r)?;
        let cost = 0.5 * sum_squares(&r);
        scored.push((
            if cost.is_finite() {
                cost
            } else {
                f64::INFINITY
            },
            x,
        ));
    }
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    let scale: Vec<f64> = (0..p)
        .map(|k| parameter_scale(lo[k], hi[k], scored[0].1[k]))
        .collect();
    let mut starts: Vec<Vec<f64>> = Vec::new();
    for (_, x) in &scored {
        if starts.len() >= runs {
            break;
        }
        let distinct = starts.iter().all(|s| {
            (0..p)
                .map(|k| (s[k] - x[k]).abs() / scale[k])
                .fold(0.0, f64::max)
                >= 0.2
        });
        if distinct {
            starts.push(x.clone());
        }
    }
    let mut best: Option<LmSolution> = None;
    let mut costs = Vec::with_capacity(starts.len());
    for s in &starts {
        let sol = levenberg_marquardt(problem, s, options)?;
        costs.push(sol.cost);
        let better = match &best {
            Some(b) => sol.cost < b.cost,
            None => true,
        };
        if better {
            best = Some(sol);
        }
    }
    Ok(MultistartSolution {
        best: best.expect("at least one start"),
        starts,
        costs,
    })
}

/// `count` deterministic points of a Latin hypercube in the box `[lo, hi]` (finite bounds): each
/// parameter's range is cut into `count` equal strata and every stratum is used once, at its
/// centre; the strata are paired by a fixed pseudo-random permutation per parameter from `seed`.
pub fn latin_hypercube(lo: &[f64], hi: &[f64], count: usize, seed: u64) -> Vec<Vec<f64>> {
    use rand::seq::SliceRandom;
    use rand::SeedableRng;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let p = lo.len().min(hi.len());
    let columns: Vec<Vec<usize>> = (0..p)
        .map(|_| {
            let mut perm: Vec<usize> = (0..count).collect();
            perm.shuffle(&mut rng);
            perm
        })
        .collect();
    (0..count)
        .map(|i| {
            (0..p)
                .map(|k| lo[k] + (hi[k] - lo[k]) * (columns[k][i] as f64 + 0.5) / count as f64)
                .collect()
        })
        .collect()
}

/// Parameter covariance at a solution, `s² (JᵀJ)⁻¹` with `s² = Σ r² / (n − p)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Covariance {
    /// Row-major p × p covariance; unidentifiable parameters have `+∞` on the diagonal.
    pub matrix: Vec<f64>,
    /// Standard errors `√C_kk` (`+∞` for unidentifiable parameters, NaN when n ≤ p).
    pub stderr: Vec<f64>,
    /// Whether each parameter is identifiable from the data.
    pub identifiable: Vec<bool>,
    /// The residual variance estimate `s²`.
    pub residual_variance: f64,
}

/// The covariance of the parameters at `solution` (see the module documentation).
pub fn covariance<P: LeastSquaresProblem + ?Sized>(
    problem: &P,
    solution: &LmSolution,
) -> Result<Covariance, Error> {
    let (n, p) = (problem.residual_count(), problem.parameter_count());
    let mut jac = vec![0.0; n * p];
    problem.jacobian(&solution.params, &solution.residuals, &mut jac)?;
    Ok(covariance_from_jacobian(
        &jac,
        n,
        p,
        sum_squares(&solution.residuals),
        n,
    ))
}

/// The parameters flagged identifiable by the pivoted factorisation that take part in a null
/// vector of the normal matrix `a` (p × p, row-major): for every column `u` left out (a
/// dependent one, with a positive diagonal), the null vector is `(−C_ss⁻¹ c_su, 1)` in the
/// correlation scaling, and each kept parameter with a component above 10⁻⁶ trades off against
/// `u`, so the data do not determine it (its `e_k` is not in the range of `JᵀJ`).
fn in_null_space(a: &[f64], p: usize, identifiable: &[bool]) -> Vec<usize> {
    let d: Vec<f64> = (0..p).map(|k| a[k * p + k].max(0.0).sqrt()).collect();
    let kept: Vec<usize> = (0..p).filter(|&k| identifiable[k]).collect();
    let left_out: Vec<usize> = (0..p)
        .filter(|&k| !identifiable[k] && d[k] > 0.0 && d[k].is_finite())
        .collect();
    if kept.is_empty() || left_out.is_empty() {
        return Vec::new();
    }
    let m = kept.len();
    let corr = |i: usize, j: usize| a[i * p + j] / (d[i] * d[j]);
    let mut sub = vec![0.0; m * m];
    for (r, &i) in kept.iter().enumerate() {
        for (c, &j) in kept.iter().enumerate() {
            sub[r * m + c] = corr(i, j);
        }
    }
    let mut dependent = vec![false; m];
    for &u in &left_out {
        let b: Vec<f64> = kept.iter().map(|&i| corr(i, u)).collect();
        match solve_symmetric(&sub, m, &b) {
            Some(x) => {
                for (flag, v) in dependent.iter_mut().zip(&x) {
                    if v.is_nan() || v.abs() > 1e-6 {
                        *flag = true;
                    }
                }
            }
            None => dependent.iter_mut().for_each(|f| *f = true),
        }
    }
    kept.into_iter()
        .zip(dependent)
        .filter_map(|(k, dep)| dep.then_some(k))
        .collect()
}

/// The covariance from a Jacobian (row-major n × p), the residual sum of squares and the number
/// of independent observations `observations` (usually n): `s² = rss / (observations − p)`.
pub(crate) fn covariance_from_jacobian(
    jac: &[f64],
    n: usize,
    p: usize,
    rss: f64,
    observations: usize,
) -> Covariance {
    let mut normal = vec![0.0; p * p];
    for j in 0..n {
        let row = &jac[j * p..(j + 1) * p];
        for a in 0..p {
            for b in 0..p {
                normal[a * p + b] += row[a] * row[b];
            }
        }
    }
    let (mut inverse, mut identifiable) = inverse_identifiable(&normal, p, 1e-10);
    // The pivoting keeps one parameter of each dependent group; it is determined only if the
    // others were known, so it is not identifiable either.
    for k in in_null_space(&normal, p, &identifiable) {
        identifiable[k] = false;
        for j in 0..p {
            inverse[k * p + j] = 0.0;
            inverse[j * p + k] = 0.0;
        }
        inverse[k * p + k] = f64::INFINITY;
    }
    let dof = observations.saturating_sub(p);
    let s2 = if dof > 0 { rss / dof as f64 } else { f64::NAN };
    let matrix: Vec<f64> = inverse
        .iter()
        .map(|&v| if v.is_infinite() { v } else { v * s2 })
        .collect();
    let stderr = (0..p)
        .map(|k| {
            if !identifiable[k] {
                f64::INFINITY
            } else {
                matrix[k * p + k].max(0.0).sqrt()
            }
        })
        .collect();
    Covariance {
        matrix,
        stderr,
        identifiable,
        residual_variance: s2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dependent_columns_are_all_undetermined() {
        // J = [a, 2a, b] with b ⟂ a: parameters 0 and 1 trade off (only a + 2·p1 combination is
        // known), parameter 2 is determined with variance s²/|b|² (b orthogonal to the rest).
        let a = [1.0, 2.0, -1.0, 0.5, 3.0];
        let b = [2.0, -1.0, 1.0, 2.0, 0.0];
        assert_eq!(a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>(), 0.0);
        let n = a.len();
        let jac: Vec<f64> = (0..n).flat_map(|j| [a[j], 2.0 * a[j], b[j]]).collect();
        let rss = 0.8;
        let cov = covariance_from_jacobian(&jac, n, 3, rss, n);
        assert_eq!(cov.identifiable, vec![false, false, true]);
        assert!(cov.stderr[0].is_infinite() && cov.stderr[1].is_infinite());
        let b2: f64 = b.iter().map(|x| x * x).sum();
        let want = (rss / (n - 3) as f64 / b2).sqrt();
        assert!(
            (cov.stderr[2] - want).abs() < 1e-12 * want,
            "{:?}",
            cov.stderr
        );
        // a zero column alone leaves the others determined
        let jac: Vec<f64> = (0..n).flat_map(|j| [a[j], 0.0, b[j]]).collect();
        let cov = covariance_from_jacobian(&jac, n, 3, rss, n);
        assert_eq!(cov.identifiable, vec![true, false, true]);
    }

    /// Exponential decay `y = a exp(−b t)` with analytic Jacobian.
    struct Decay {
        t: Vec<f64>,
        y: Vec<f64>,
        lo: Vec<f64>,
        hi: Vec<f64>,
    }
    impl LeastSquaresProblem for Decay {
        fn parameter_count(&self) -> usize {
            2
        }
        fn residual_count(&self) -> usize {
            self.t.len()
        }
        fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (self.lo.clone(), self.hi.clone())
        }
        fn residuals(&self, x: &[f64], out: &mut [f64]) -> Result<(), Error> {
            for ((o, t), y) in out.iter_mut().zip(&self.t).zip(&self.y) {
                *o = x[0] * (-x[1] * t).exp() - y;
            }
            Ok(())
        }
    }

    fn decay(lo: Vec<f64>, hi: Vec<f64>) -> Decay {
        let t: Vec<f64> = (0..20).map(|k| k as f64 * 0.25).collect();
        let y = t.iter().map(|t| 2.0 * (-0.7 * t).exp()).collect();
        Decay { t, y, lo, hi }
    }

    #[test]
    fn recovers_exact_parameters_unbounded() {
        let p = decay(vec![f64::NEG_INFINITY; 2], vec![f64::INFINITY; 2]);
        let s = levenberg_marquardt(&p, &[0.5, 3.0], &LmOptions::default()).unwrap();
        assert!(s.termination.converged(), "{:?}", s.termination);
        assert!((s.params[0] - 2.0).abs() < 1e-8 && (s.params[1] - 0.7).abs() < 1e-8);
    }

    #[test]
    fn active_bound_gives_the_constrained_minimum() {
        // With b ≤ 0.5 the minimum lies on the bound; for fixed b the best a is linear LS.
        let p = decay(vec![0.0, 0.0], vec![10.0, 0.5]);
        let s = levenberg_marquardt(&p, &[1.0, 0.1], &LmOptions::default()).unwrap();
        assert_eq!(s.params[1], 0.5);
        let e: Vec<f64> = p.t.iter().map(|t| (-0.5 * t).exp()).collect();
        let a = e.iter().zip(&p.y).map(|(e, y)| e * y).sum::<f64>()
            / e.iter().map(|e| e * e).sum::<f64>();
        assert!((s.params[0] - a).abs() < 1e-8, "{} vs {a}", s.params[0]);
    }

    #[test]
    fn multistart_escapes_a_local_minimum() {
        // r = (x² − 1, (x + 1)/2): the global minimum is x = −1 (cost 0), a local one lies
        // near x = 0.85 (cost ≈ 0.47); a single run from x = 2 stops in the local one.
        struct W;
        impl LeastSquaresProblem for W {
            fn parameter_count(&self) -> usize {
                1
            }
            fn residual_count(&self) -> usize {
                2
            }
            fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
                (vec![-3.0], vec![3.0])
            }
            fn residuals(&self, x: &[f64], out: &mut [f64]) -> Result<(), Error> {
                out[0] = x[0] * x[0] - 1.0;
                out[1] = 0.5 * (x[0] + 1.0);
                Ok(())
            }
        }
        let single = levenberg_marquardt(&W, &[2.0], &LmOptions::default()).unwrap();
        assert!(single.params[0] > 0.0);
        let grid: Vec<Vec<f64>> = (0..13).map(|k| vec![-3.0 + 0.5 * k as f64]).collect();
        let m = multistart(&W, &grid, 3, &LmOptions::default()).unwrap();
        assert!((m.best.params[0] + 1.0).abs() < 1e-6, "{:?}", m.best.params);
        assert!(m.best.cost < single.cost);
    }

    #[test]
    fn standard_errors_match_linear_regression_formula() {
        // y = a + b t: LM with finite-difference Jacobian reproduces the textbook errors.
        struct Line {
            t: Vec<f64>,
            y: Vec<f64>,
        }
        impl LeastSquaresProblem for Line {
            fn parameter_count(&self) -> usize {
                2
            }
            fn residual_count(&self) -> usize {
                self.t.len()
            }
            fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
                (vec![f64::NEG_INFINITY; 2], vec![f64::INFINITY; 2])
            }
            fn residuals(&self, x: &[f64], out: &mut [f64]) -> Result<(), Error> {
                for ((o, t), y) in out.iter_mut().zip(&self.t).zip(&self.y) {
                    *o = x[0] + x[1] * t - y;
                }
                Ok(())
            }
        }
        let t: Vec<f64> = (0..10).map(|k| k as f64).collect();
        let noise = [0.1, -0.2, 0.05, 0.3, -0.1, 0.0, -0.25, 0.15, 0.1, -0.05];
        let y: Vec<f64> = t
            .iter()
            .zip(noise)
            .map(|(t, e)| 1.0 + 0.5 * t + e)
            .collect();
        let line = Line { t: t.clone(), y };
        let s = levenberg_marquardt(&line, &[0.0, 0.0], &LmOptions::default()).unwrap();
        let c = covariance(&line, &s).unwrap();
        let n = 10.0;
        let rss: f64 = s.residuals.iter().map(|r| r * r).sum();
        let s2 = rss / (n - 2.0);
        let mean = 4.5;
        let sxx: f64 = t.iter().map(|t| (t - mean).powi(2)).sum();
        let se_b = (s2 / sxx).sqrt();
        let se_a = (s2 * (1.0 / n + mean * mean / sxx)).sqrt();
        assert!((c.stderr[1] - se_b).abs() < 1e-6 * se_b);
        assert!((c.stderr[0] - se_a).abs() < 1e-6 * se_a);
    }

    #[test]
    fn latin_hypercube_uses_every_stratum_once() {
        let pts = latin_hypercube(&[0.0, 10.0], &[1.0, 20.0], 8, 3);
        assert_eq!(pts.len(), 8);
        for k in 0..2 {
            let mut strata: Vec<usize> = pts
                .iter()
                .map(|p| {
                    let (lo, hi) = if k == 0 { (0.0, 1.0) } else { (10.0, 20.0) };
                    ((p[k] - lo) / (hi - lo) * 8.0) as usize
                })
                .collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..8).collect::<Vec<_>>());
        }
        assert_eq!(pts, latin_hypercube(&[0.0, 10.0], &[1.0, 20.0], 8, 3));
    }

    #[test]
    fn rejects_bad_input() {
        let p = decay(vec![0.0, 1.0], vec![1.0, 0.0]);
        assert!(levenberg_marquardt(&p, &[0.5, 0.5], &LmOptions::default()).is_err());
        let p = decay(vec![0.0; 2], vec![1.0; 2]);
        assert!(levenberg_marquardt(&p, &[f64::NAN, 0.5], &LmOptions::default()).is_err());
        assert!(multistart(&p, &[], 1, &LmOptions::default()).is_err());
    }
}

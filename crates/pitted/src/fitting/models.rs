//! The parametric models fitted by Levenberg–Marquardt: the pitted surface (ρ, Ψ, coverage),
//! Oren–Nayar (σ, ρ) and Lambert (ρ), each with its predictions, derivatives, bounds and the
//! deterministic grid of candidate starts.

use super::least_squares::LeastSquaresProblem;
use super::FittedBrdf;
use crate::brdf::{single_scattering_factor, Brdf, Effects, OrenNayar, OrenNayarVariant};
use crate::error::Error;
use crate::geometry::Direction;
use std::cell::RefCell;
use std::f64::consts::{FRAC_PI_2, PI};

/// The smallest aperture the pitted fit considers, radians (1°): below it the pits are
/// indistinguishable from the flat plane and the aperture is not identifiable.
pub(crate) const MIN_APERTURE: f64 = 1.0 * PI / 180.0;

/// Step of the central difference for ∂S/∂Ψ, radians. S is exact to rounding (MATH.md §3), so
/// the truncation error (~h²) and the rounding error (~ε/h) are both below 1e-8 relative.
const APERTURE_STEP: f64 = 1e-4;

/// A model with p parameters predicting the BRDF at n fixed geometries.
pub(crate) trait ParametricModel {
    /// Parameter names, in order.
    fn names(&self) -> Vec<String>;
    /// Lower and upper bounds.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// The predicted BRDF (sr⁻¹) at every geometry.
    fn predict(&self, params: &[f64], out: &mut [f64]) -> Result<(), Error>;
    /// `∂f_j/∂p_k`, row-major n × p.
    fn derivatives(&self, params: &[f64], out: &mut [f64]) -> Result<(), Error>;
    /// Deterministic candidate starts for the multistart.
    fn candidates(&self) -> Vec<Vec<f64>>;
    /// The fitted model for these parameters.
    fn fitted(&self, params: &[f64]) -> FittedBrdf;
}

/// The weighted residual problem `r_j = √w_j (f_j(p) − y_j)` of a model.
pub(crate) struct ModelProblem<'a, M: ParametricModel> {
    pub model: &'a M,
    pub measured: &'a [f64],
    pub sqrt_weight: &'a [f64],
}

impl<M: ParametricModel> LeastSquaresProblem for ModelProblem<'_, M> {
    fn parameter_count(&self) -> usize {
        self.model.names().len()
    }
    fn residual_count(&self) -> usize {
        self.measured.len()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.model.bounds()
    }
    fn residuals(&self, params: &[f64], out: &mut [f64]) -> Result<(), Error> {
        self.model.predict(params, out)?;
        for ((r, y), w) in out.iter_mut().zip(self.measured).zip(self.sqrt_weight) {
            *r = w * (*r - y);
        }
        Ok(())
    }
    fn jacobian(&self, params: &[f64], _residuals: &[f64], out: &mut [f64]) -> Result<(), Error> {
        self.model.derivatives(params, out)?;
        let p = params.len();
        for (row, w) in out.chunks_mut(p).zip(self.sqrt_weight) {
            row.iter_mut().for_each(|v| *v *= w);
        }
        Ok(())
    }
}

/// The pit's interreflection term and its derivatives (MATH.md §2):
/// `D = ρ² sin²Ψ / (4π (1 − ρ sin²(Ψ/2)))`. Returns `(D, ∂D/∂ρ, ∂D/∂Ψ)`.
pub(crate) fn interreflection_term(albedo: f64, aperture: f64) -> (f64, f64, f64) {
    let s = aperture.sin();
    let h2 = (0.5 * aperture).sin().powi(2);
    let q = 1.0 - albedo * h2;
    let d = albedo * albedo * s * s / (4.0 * PI * q);
    let d_albedo = s * s * albedo * (2.0 - albedo * h2) / (4.0 * PI * q * q);
    // d(sin²Ψ)/dΨ = sin 2Ψ, d(sin²(Ψ/2))/dΨ = sin Ψ / 2
    let d_aperture = albedo * albedo / (4.0 * PI)
        * ((2.0 * aperture).sin() * q + s * s * albedo * 0.5 * s)
        / (q * q);
    (d, d_albedo, d_aperture)
}

/// `S(Ψ) = f_single/ρ` of one pit at every geometry (exact, [`single_scattering_factor`]).
pub(crate) fn single_factor_column(
    aperture: f64,
    geometries: &[(Direction, Direction)],
) -> Vec<f64> {
    geometries
        .iter()
        .map(|(i, e)| single_scattering_factor(aperture, i, e, Effects::default()))
        .collect()
}

/// The pitted surface with one aperture: `f = c (ρ S(Ψ) + D(ρ, Ψ)) + (1 − c) ρ/π`
/// (MATH.md §4), parameters `(albedo ρ, aperture Ψ [rad], coverage c)`.
pub(crate) struct PittedModel<'a> {
    geometries: &'a [(Direction, Direction)],
    /// Grid apertures with their S columns (the candidates use exactly these apertures).
    grid: Vec<(f64, Vec<f64>)>,
    /// The most recently computed S columns, keyed by the aperture's bits.
    recent: RefCell<Vec<(u64, std::rc::Rc<Vec<f64>>)>>,
}

impl<'a> PittedModel<'a> {
    /// The candidate grid of apertures, radians: 5°, 10°, …, 90°.
    pub fn grid_apertures() -> Vec<f64> {
        (1..=18).map(|k| (5.0 * k as f64).to_radians()).collect()
    }

    pub fn new(geometries: &'a [(Direction, Direction)]) -> Self {
        let grid = Self::grid_apertures()
            .into_iter()
            .map(|a| (a, single_factor_column(a, geometries)))
            .collect();
        PittedModel {
            geometries,
            grid,
            recent: RefCell::new(Vec::new()),
        }
    }

    /// S at every geometry for `aperture`, from the grid, the recent cache, or computed.
    fn column(&self, aperture: f64) -> std::rc::Rc<Vec<f64>> {
        let key = aperture.to_bits();
        if let Some((_, c)) = self.recent.borrow().iter().find(|(k, _)| *k == key) {
            return c.clone();
        }
        let column = match self.grid.iter().find(|(a, _)| a.to_bits() == key) {
            Some((_, c)) => std::rc::Rc::new(c.clone()),
            None => std::rc::Rc::new(single_factor_column(aperture, self.geometries)),
        };
        let mut recent = self.recent.borrow_mut();
        if recent.len() >= 4 {
            recent.remove(0);
        }
        recent.push((key, column.clone()));
        column
    }
}

impl ParametricModel for PittedModel<'_> {
    fn names(&self) -> Vec<String> {
        vec!["albedo".into(), "aperture".into(), "coverage".into()]
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0, MIN_APERTURE, 0.0], vec![1.0, FRAC_PI_2, 1.0])
    }
    fn predict(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let (rho, aperture, c) = (p[0], p[1], p[2]);
        let s = self.column(aperture);
        let (d, _, _) = interreflection_term(rho, aperture);
        let flat = rho / PI;
        for (o, s) in out.iter_mut().zip(s.iter()) {
            *o = c * (rho * s + d) + (1.0 - c) * flat;
        }
        Ok(())
    }
    fn derivatives(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let (rho, aperture, c) = (p[0], p[1], p[2]);
        let s = self.column(aperture);
        // ∂S/∂Ψ by central differences, second-order one-sided at the hemispherical bound.
        let ds: Vec<f64> = if aperture + APERTURE_STEP <= FRAC_PI_2 {
            let up = self.column(aperture + APERTURE_STEP);
            let down = self.column(aperture - APERTURE_STEP);
            up.iter()
                .zip(down.iter())
                .map(|(u, d)| (u - d) / (2.0 * APERTURE_STEP))
                .collect()
        } else {
            let d1 = self.column(aperture - APERTURE_STEP);
            let d2 = self.column(aperture - 2.0 * APERTURE_STEP);
            s.iter()
                .zip(d1.iter().zip(d2.iter()))
                .map(|(s0, (s1, s2))| (3.0 * s0 - 4.0 * s1 + s2) / (2.0 * APERTURE_STEP))
                .collect()
        };
        let (d, d_rho, d_psi) = interreflection_term(rho, aperture);
        for (j, row) in out.chunks_mut(3).enumerate() {
            row[0] = c * (s[j] + d_rho) + (1.0 - c) / PI;
            row[1] = c * (rho * ds[j] + d_psi);
            row[2] = rho * s[j] + d - rho / PI;
        }
        Ok(())
    }
    /// Albedo 0.1, …, 1.0 × the grid apertures × coverage 0.02, 0.05, 0.1, 0.2, …, 1.0: the
    /// small coverages matter, because a few deep pits on a nearly flat surface (a small
    /// coverage at a large aperture) and the flat surface itself (any aperture at zero coverage)
    /// are separate basins, and a start at coverage 0.1 can fall into the flat one.
    fn candidates(&self) -> Vec<Vec<f64>> {
        let coverages = [0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
        let mut out = Vec::new();
        for (a, _) in &self.grid {
            for r in 1..=10 {
                for &c in &coverages {
                    out.push(vec![0.1 * r as f64, *a, c]);
                }
            }
        }
        out
    }
    fn fitted(&self, p: &[f64]) -> FittedBrdf {
        FittedBrdf::Pitted {
            albedo: p[0],
            aperture: p[1],
            coverage: p[2],
        }
    }
}

/// Oren–Nayar (MATH.md §6), parameters `(sigma σ [rad], albedo ρ)`. With the model at ρ = 1
/// split into `f1` (∝ ρ) and `f2` (∝ ρ², the interreflection term), `f = ρ f1 + ρ² f2`.
pub(crate) struct OrenNayarModel<'a> {
    geometries: &'a [(Direction, Direction)],
    variant: OrenNayarVariant,
}

impl<'a> OrenNayarModel<'a> {
    pub fn new(geometries: &'a [(Direction, Direction)], variant: OrenNayarVariant) -> Self {
        OrenNayarModel {
            geometries,
            variant,
        }
    }

    /// `(f1, f2)` at ρ = 1 for every geometry.
    fn parts(&self, sigma: f64) -> Result<Vec<(f64, f64)>, Error> {
        let model = OrenNayar::new(1.0, sigma, self.variant)?;
        Ok(self
            .geometries
            .iter()
            .map(|(i, e)| {
                let v = model.eval(i, e);
                (v.single, v.multiple)
            })
            .collect())
    }
}

impl ParametricModel for OrenNayarModel<'_> {
    fn names(&self) -> Vec<String> {
        vec!["sigma".into(), "albedo".into()]
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0, 0.0], vec![FRAC_PI_2, 1.0])
    }
    fn predict(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let rho = p[1];
        for (o, (f1, f2)) in out.iter_mut().zip(self.parts(p[0])?) {
            *o = rho * f1 + rho * rho * f2;
        }
        Ok(())
    }
    fn derivatives(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let (sigma, rho) = (p[0], p[1]);
        let h = 1e-6;
        let here = self.parts(sigma)?;
        let (lo, hi) = ((sigma - h).max(0.0), (sigma + h).min(FRAC_PI_2));
        let (below, above) = (self.parts(lo)?, self.parts(hi)?);
        for (j, row) in out.chunks_mut(2).enumerate() {
            let f = |v: (f64, f64)| rho * v.0 + rho * rho * v.1;
            row[0] = (f(above[j]) - f(below[j])) / (hi - lo);
            row[1] = here[j].0 + 2.0 * rho * here[j].1;
        }
        Ok(())
    }
    fn candidates(&self) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        for s in 0..=18 {
            for r in 1..=10 {
                out.push(vec![(5.0 * s as f64).to_radians(), 0.1 * r as f64]);
            }
        }
        out
    }
    fn fitted(&self, p: &[f64]) -> FittedBrdf {
        FittedBrdf::OrenNayar {
            sigma: p[0],
            albedo: p[1],
            variant: self.variant,
        }
    }
}

/// Lambert `f = ρ/π`, parameter `(albedo ρ)`.
pub(crate) struct LambertModel {
    n: usize,
}

impl LambertModel {
    pub fn new(n: usize) -> Self {
        LambertModel { n }
    }
}

impl ParametricModel for LambertModel {
    fn names(&self) -> Vec<String> {
        vec!["albedo".into()]
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0], vec![1.0])
    }
    fn predict(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        out[..self.n].iter_mut().for_each(|o| *o = p[0] / PI);
        Ok(())
    }
    fn derivatives(&self, _p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        out[..self.n].iter_mut().for_each(|o| *o = 1.0 / PI);
        Ok(())
    }
    fn candidates(&self) -> Vec<Vec<f64>> {
        (1..=20).map(|r| vec![0.05 * r as f64]).collect()
    }
    fn fitted(&self, p: &[f64]) -> FittedBrdf {
        FittedBrdf::Lambert { albedo: p[0] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pit::Pit;

    fn geometries() -> Vec<(Direction, Direction)> {
        let mut g = Vec::new();
        for (ti, to, dp) in [
            (10.0, 20.0, 0.0),
            (40.0, 60.0, 180.0),
            (70.0, 30.0, 90.0),
            (0.0, 80.0, 0.0),
        ] {
            let i = Direction::new(f64::to_radians(ti), 0.3).unwrap();
            let e = Direction::new(f64::to_radians(to), 0.3 + f64::to_radians(dp)).unwrap();
            g.push((i, e));
        }
        g
    }

    /// Analytic and finite-difference derivatives of a model agree.
    fn check_derivatives<M: ParametricModel>(m: &M, p: &[f64], n: usize, tol: f64) {
        let k = p.len();
        let mut jac = vec![0.0; n * k];
        m.derivatives(p, &mut jac).unwrap();
        for a in 0..k {
            let h = 1e-6;
            let (mut up, mut down) = (p.to_vec(), p.to_vec());
            up[a] += h;
            down[a] -= h;
            let (mut fu, mut fd) = (vec![0.0; n], vec![0.0; n]);
            m.predict(&up, &mut fu).unwrap();
            m.predict(&down, &mut fd).unwrap();
            for j in 0..n {
                let fdiff = (fu[j] - fd[j]) / (2.0 * h);
                assert!(
                    (jac[j * k + a] - fdiff).abs() <= tol * (1.0 + fdiff.abs()),
                    "param {a}, row {j}: {} vs {fdiff}",
                    jac[j * k + a]
                );
            }
        }
    }

    #[test]
    fn interreflection_term_matches_pit() {
        for (rho, psi) in [(0.3, 0.2), (0.9, 1.2), (1.0, FRAC_PI_2)] {
            let (d, _, _) = interreflection_term(rho, psi);
            let pit = Pit::new(rho, psi).unwrap();
            assert!((d - pit.multiple_scattering_brdf()).abs() < 1e-15);
        }
    }

    #[test]
    fn pitted_prediction_matches_exact_surface() {
        let g = geometries();
        let m = PittedModel::new(&g);
        let p = [0.7, 0.9, 0.6];
        let mut f = vec![0.0; g.len()];
        m.predict(&p, &mut f).unwrap();
        let surface =
            crate::Surface::new(0.7, 0.6, crate::ApertureDistribution::Single(0.9)).unwrap();
        let exact = crate::Exact::new(surface);
        for (j, (i, e)) in g.iter().enumerate() {
            let v = exact.eval(i, e).total;
            assert!((f[j] - v).abs() < 1e-13, "{} vs {v}", f[j]);
        }
    }

    #[test]
    fn derivatives_agree_with_finite_differences() {
        let g = geometries();
        check_derivatives(&PittedModel::new(&g), &[0.7, 0.9, 0.6], g.len(), 1e-6);
        check_derivatives(&PittedModel::new(&g), &[0.4, 0.3, 0.9], g.len(), 1e-6);
        check_derivatives(
            &OrenNayarModel::new(&g, OrenNayarVariant::Full),
            &[0.4, 0.8],
            g.len(),
            1e-6,
        );
        check_derivatives(&LambertModel::new(g.len()), &[0.5], g.len(), 1e-9);
        // at the hemispherical bound the one-sided difference is used
        let m = PittedModel::new(&g);
        let mut jac = vec![0.0; g.len() * 3];
        m.derivatives(&[0.8, FRAC_PI_2, 1.0], &mut jac).unwrap();
        let (mut a, mut b) = (vec![0.0; g.len()], vec![0.0; g.len()]);
        m.predict(&[0.8, FRAC_PI_2, 1.0], &mut a).unwrap();
        m.predict(&[0.8, FRAC_PI_2 - 1e-6, 1.0], &mut b).unwrap();
        for j in 0..g.len() {
            let fd = (a[j] - b[j]) / 1e-6;
            assert!(
                (jac[j * 3 + 1] - fd).abs() < 1e-4 * (1.0 + fd.abs()),
                "{} vs {fd}",
                jac[j * 3 + 1]
            );
        }
    }
}

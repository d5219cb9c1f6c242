//! The glossy models fitted by Levenberg–Marquardt (issue 15, MATH.md §8):
//! - `pitted-glossy` (ρ, Ψ, coverage c, s, α; η fixed at 1.5): the glossy pitted surface, exact single
//!   scattering and the patterned closure of the multiple scattering of [`crate::brdf::glossy`];
//! - `oren-nayar-glossy` (σ, ρ, s, α, η): the physically bounded sum Oren–Nayar + s F(η) GGX(α),
//!   s ≤ 1, η ∈ [1.05, 3];
//! - `oren-nayar-ggx` (σ, ρ, ks, α): the unbounded sum, ks ∈ [0, 100], F exact at η = 1.5.
//!
//! η is fixed in the glossy pit because it is nearly degenerate with s away from grazing (F scales the
//! lobe like s does) and every lobe evaluation of the pit costs a cubature; 1.5 is the index of the
//! common dielectrics (plastics, glass, binders). In the sums η is fitted, as in MATH.md §8's table.

use super::models::{single_factor_column, ParametricModel, MIN_APERTURE};
use super::FittedBrdf;
use crate::brdf::glossy::{
    flat_lobe_vectors, frame, multiple_hybrid, one_body_bounce_correction, pit_lobe_single,
    LandingTable, LobeAlbedo, Rule, Wall,
};
use crate::brdf::{Brdf, OrenNayar, OrenNayarVariant};
use crate::error::Error;
use crate::geometry::{Direction, Vec3};
use std::cell::RefCell;
use std::f64::consts::{FRAC_PI_2, PI};
use std::rc::Rc;

/// The index of refraction of the glossy pit's walls in the fit.
pub(crate) const PIT_IOR: f64 = 1.5;
/// The smallest roughness fitted (a sharper lobe than the CUReT angular sampling can resolve).
const FIT_MIN_ROUGHNESS: f64 = 0.01;
/// The lobe's cubature during fits: fixed Gauss–Legendre rules, 8 nodes per q segment and 8 per φ
/// arc (continuous in Ψ and α: the segments' ends move continuously, so finite differences are
/// clean). Against the adaptive cubature on 3000 geometries (α 0.01–0.8, Ψ 10°–90°; the scan in
/// `brdf/glossy/single.rs`): worst 2.4e-4, 99th percentile 2.8e-5, median 5e-7 of max(integral, 0.01).
pub(crate) const FIT_RULE: Rule = Rule::Fixed(8, 8);

/// Forward/backward/central finite-difference step for parameter k of a model with bounds.
fn fd_columns<M: ParametricModel + Len>(
    model: &M,
    p: &[f64],
    k: usize,
    h: f64,
) -> Result<Vec<f64>, Error> {
    let (lo, hi) = model.bounds();
    let (a, b) = ((p[k] - h).max(lo[k]), (p[k] + h).min(hi[k]));
    let n = model.residual_len();
    let (mut up, mut down) = (p.to_vec(), p.to_vec());
    up[k] = b;
    down[k] = a;
    let (mut fu, mut fd) = (vec![0.0; n], vec![0.0; n]);
    model.predict(&up, &mut fu)?;
    model.predict(&down, &mut fd)?;
    Ok(fu.iter().zip(&fd).map(|(u, d)| (u - d) / (b - a)).collect())
}

/// `f` at every geometry's vectors, in parallel with the `parallel` feature (the same values
/// either way: each element is computed alone).
fn map_geometries<T, F>(vectors: &[(Vec3, Vec3)], f: F) -> Vec<T>
where
    T: Send,
    F: Fn(&(Vec3, Vec3)) -> T + Sync + Send,
{
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        vectors.par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        vectors.iter().map(f).collect()
    }
}

/// `(a(), b())`, the two at once with the `parallel` feature.
fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    #[cfg(feature = "parallel")]
    {
        rayon::join(a, b)
    }
    #[cfg(not(feature = "parallel"))]
    {
        (a(), b())
    }
}

/// Residual count of a model (the number of geometries).
trait Len {
    fn residual_len(&self) -> usize;
}

/// What one pit of aperture Ψ with lobe roughness α contributes at every geometry.
struct PitColumns {
    /// Matte single-scattering factor S(Ψ) = f_single/ρ.
    body: Vec<f64>,
    /// Lobe single scattering without s.
    lobe: Vec<f64>,
    /// The lobe's landing fractions T(θi), T(θo) and the intermediate factor τ̄ (the landing
    /// closure of MATH.md §8).
    landing_in: Vec<f64>,
    landing_out: Vec<f64>,
    intermediate: f64,
    /// The lobe's reflected power ⟨A⟩_lit(θi), ⟨A⟩_lit(θo) and its hemispherical albedo Ā (the
    /// pure-lobe term of the hybrid closure).
    lit_in: Vec<f64>,
    lit_out: Vec<f64>,
    hemispherical: f64,
    /// The patterned closure's exact one-body-bounce words less the landing closure's, per unit
    /// body albedo b and weight s (the correction is b s times it).
    one_body: Vec<f64>,
}

/// A cached column set keyed by the bits of (Ψ, α).
type ColumnEntry = ((u64, u64), Rc<PitColumns>);

/// The glossy pitted surface: `f = c (f_pit) + (1 − c) ((1 − s)ρ/π + s lobe_flat)`,
/// parameters `(albedo ρ, aperture Ψ [rad], coverage c, specular s, roughness α)`.
pub(crate) struct PittedGlossyModel<'a> {
    geometries: &'a [(Direction, Direction)],
    vectors: Vec<(Vec3, Vec3)>,
    recent: RefCell<Vec<ColumnEntry>>,
    flat: RefCell<Vec<(u64, Rc<Vec<f64>>)>>,
    /// The lobe's albedo tables by the bits of α (they do not depend on Ψ).
    albedos: RefCell<Vec<(u64, Rc<LobeAlbedo>)>>,
}

impl<'a> PittedGlossyModel<'a> {
    pub fn new(geometries: &'a [(Direction, Direction)]) -> Self {
        PittedGlossyModel {
            geometries,
            vectors: geometries.iter().map(|(i, e)| frame(i, e)).collect(),
            recent: RefCell::new(Vec::new()),
            flat: RefCell::new(Vec::new()),
            albedos: RefCell::new(Vec::new()),
        }
    }

    fn columns(&self, aperture: f64, alpha: f64) -> Result<Rc<PitColumns>, Error> {
        let key = (aperture.to_bits(), alpha.to_bits());
        if let Some((_, c)) = self.recent.borrow().iter().find(|(k, _)| *k == key) {
            return Ok(c.clone());
        }
        let wall = Wall::new(1.0, 1.0, alpha, PIT_IOR)?;
        let table = self.albedo_table(alpha);
        let lobe_albedo: &LobeAlbedo = &table;
        let (vectors, geometries) = (&self.vectors, self.geometries);
        // the landing table (its θ nodes in parallel) alongside the lobe's single scattering at
        // every geometry, which does not need it; then the table's terms at every geometry
        let ((landing, body), lobe) = join(
            || {
                (
                    LandingTable::new(aperture, alpha, PIT_IOR, lobe_albedo),
                    single_factor_column(aperture, geometries),
                )
            },
            || {
                map_geometries(vectors, |&(i, e)| {
                    pit_lobe_single(aperture, &wall, i, e, FIT_RULE)
                })
            },
        );
        let terms = map_geometries(vectors, |&(i, e)| {
            let (ti, te) = (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
            [
                landing.landing(ti),
                landing.landing(te),
                landing.reflected(ti),
                landing.reflected(te),
                one_body_bounce_correction(aperture, 1.0, 1.0, &landing, i, e),
            ]
        });
        let column = |k: usize| terms.iter().map(|t| t[k]).collect::<Vec<f64>>();
        let c = Rc::new(PitColumns {
            body,
            lobe,
            landing_in: column(0),
            landing_out: column(1),
            intermediate: landing.intermediate(),
            lit_in: column(2),
            lit_out: column(3),
            hemispherical: table.hemispherical(),
            one_body: column(4),
        });
        let mut recent = self.recent.borrow_mut();
        if recent.len() >= 12 {
            recent.remove(0);
        }
        recent.push((key, c.clone()));
        Ok(c)
    }

    fn albedo_table(&self, alpha: f64) -> Rc<LobeAlbedo> {
        let key = alpha.to_bits();
        if let Some((_, t)) = self.albedos.borrow().iter().find(|(k, _)| *k == key) {
            return t.clone();
        }
        let t = Rc::new(LobeAlbedo::new(alpha, PIT_IOR));
        let mut albedos = self.albedos.borrow_mut();
        if albedos.len() >= 12 {
            albedos.remove(0);
        }
        albedos.push((key, t.clone()));
        t
    }

    fn flat_lobe(&self, alpha: f64) -> Rc<Vec<f64>> {
        let key = alpha.to_bits();
        if let Some((_, c)) = self.flat.borrow().iter().find(|(k, _)| *k == key) {
            return c.clone();
        }
        let c = Rc::new(
            self.vectors
                .iter()
                .map(|&(i, e)| flat_lobe_vectors(alpha, PIT_IOR, i, e))
                .collect::<Vec<f64>>(),
        );
        let mut flat = self.flat.borrow_mut();
        if flat.len() >= 12 {
            flat.remove(0);
        }
        flat.push((key, c.clone()));
        c
    }
}

impl Len for PittedGlossyModel<'_> {
    fn residual_len(&self) -> usize {
        self.geometries.len()
    }
}

impl ParametricModel for PittedGlossyModel<'_> {
    fn names(&self) -> Vec<String> {
        ["albedo", "aperture", "coverage", "specular", "roughness"]
            .map(String::from)
            .to_vec()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (
            vec![0.0, MIN_APERTURE, 0.0, 0.0, FIT_MIN_ROUGHNESS],
            vec![1.0, FRAC_PI_2, 1.0, 1.0, 1.0],
        )
    }
    fn predict(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let (rho, aperture, c, s, alpha) = (p[0], p[1], p[2], p[3], p[4]);
        let col = self.columns(aperture, alpha)?;
        let flat = self.flat_lobe(alpha);
        let body = (1.0 - s) * rho;
        for (j, o) in out.iter_mut().enumerate() {
            let multiple = multiple_hybrid(
                aperture,
                body,
                s,
                (col.landing_in[j], col.landing_out[j], col.intermediate),
                (col.lit_in[j], col.lit_out[j], col.hemispherical),
            ) + body * s * col.one_body[j];
            let pit = body * col.body[j] + s * col.lobe[j] + multiple;
            *o = c * pit + (1.0 - c) * (body / PI + s * flat[j]);
        }
        Ok(())
    }
    fn derivatives(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let k = p.len();
        // ρ, c, s: central differences on cached columns; Ψ, α: one-sided (one new column each)
        let (lo, hi) = self.bounds();
        let n = self.geometries.len();
        let mut here = vec![0.0; n];
        self.predict(p, &mut here)?;
        for a in 0..k {
            let col = if a == 1 || a == 4 {
                let h = 1e-5;
                let mut q = p.to_vec();
                q[a] = if p[a] + h <= hi[a] {
                    p[a] + h
                } else {
                    p[a] - h
                };
                let mut f = vec![0.0; n];
                self.predict(&q, &mut f)?;
                let d = q[a] - p[a];
                f.iter().zip(&here).map(|(x, y)| (x - y) / d).collect()
            } else {
                let _ = lo[a];
                fd_columns(self, p, a, 1e-6)?
            };
            for (j, v) in col.into_iter().enumerate() {
                out[j * k + a] = v;
            }
        }
        Ok(())
    }
    /// Albedo 0.2, 0.5, 0.8, 1 × apertures 30°, 60°, 90° × coverage 0.3, 0.7, 1 × s 0, 0.3, 0.7, 1
    /// × α 0.05, 0.15, 0.4.
    fn candidates(&self) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        for &a in &[30f64, 60.0, 90.0] {
            for &alpha in &[0.05, 0.15, 0.4] {
                for &rho in &[0.2, 0.5, 0.8, 1.0] {
                    for &c in &[0.3, 0.7, 1.0] {
                        for &s in &[0.0, 0.3, 0.7, 1.0] {
                            out.push(vec![rho, a.to_radians(), c, s, alpha]);
                        }
                    }
                }
            }
        }
        out
    }
    fn fitted(&self, p: &[f64]) -> FittedBrdf {
        FittedBrdf::PittedGlossy {
            albedo: p[0],
            aperture: p[1],
            coverage: p[2],
            specular: p[3],
            roughness: p[4],
        }
    }
}

/// Oren–Nayar plus a GGX lobe: bounded (`(σ, ρ, s ≤ 1, α, η)`) or unbounded (`(σ, ρ, ks ≤ 100, α)`,
/// η = 1.5).
pub(crate) struct OrenNayarLobeModel<'a> {
    geometries: &'a [(Direction, Direction)],
    vectors: Vec<(Vec3, Vec3)>,
    bounded: bool,
}

impl<'a> OrenNayarLobeModel<'a> {
    pub fn new(geometries: &'a [(Direction, Direction)], bounded: bool) -> Self {
        OrenNayarLobeModel {
            geometries,
            vectors: geometries.iter().map(|(i, e)| frame(i, e)).collect(),
            bounded,
        }
    }
}

impl Len for OrenNayarLobeModel<'_> {
    fn residual_len(&self) -> usize {
        self.geometries.len()
    }
}

impl ParametricModel for OrenNayarLobeModel<'_> {
    fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = ["sigma", "albedo"].map(String::from).to_vec();
        if self.bounded {
            v.extend(["specular", "roughness", "ior"].map(String::from));
        } else {
            v.extend(["ks", "roughness"].map(String::from));
        }
        v
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        if self.bounded {
            (
                vec![0.0, 0.0, 0.0, FIT_MIN_ROUGHNESS, 1.05],
                vec![FRAC_PI_2, 1.0, 1.0, 1.0, 3.0],
            )
        } else {
            (
                vec![0.0, 0.0, 0.0, FIT_MIN_ROUGHNESS],
                vec![FRAC_PI_2, 1.0, 100.0, 1.0],
            )
        }
    }
    fn predict(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let diffuse = OrenNayar::new(p[1], p[0], OrenNayarVariant::Full)?;
        let ior = if self.bounded { p[4] } else { PIT_IOR };
        for (j, o) in out.iter_mut().enumerate() {
            let (i, e) = &self.geometries[j];
            let (iv, ev) = self.vectors[j];
            *o = diffuse.eval(i, e).total + p[2] * flat_lobe_vectors(p[3], ior, iv, ev);
        }
        Ok(())
    }
    fn derivatives(&self, p: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let k = p.len();
        for a in 0..k {
            let col = fd_columns(self, p, a, 1e-6)?;
            for (j, v) in col.into_iter().enumerate() {
                out[j * k + a] = v;
            }
        }
        Ok(())
    }
    fn candidates(&self) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        let weights: &[f64] = if self.bounded {
            &[0.1, 0.4, 1.0]
        } else {
            &[0.3, 3.0, 30.0]
        };
        let iors: &[f64] = if self.bounded {
            &[1.5, 2.5]
        } else {
            &[PIT_IOR]
        };
        for &sigma in &[0f64, 20.0, 40.0] {
            for &rho in &[0.2, 0.5, 0.8] {
                for &w in weights {
                    for &alpha in &[0.05, 0.15, 0.4] {
                        for &eta in iors {
                            let mut v = vec![sigma.to_radians(), rho, w, alpha];
                            if self.bounded {
                                v.push(eta);
                            }
                            out.push(v);
                        }
                    }
                }
            }
        }
        out
    }
    fn fitted(&self, p: &[f64]) -> FittedBrdf {
        FittedBrdf::OrenNayarLobe {
            sigma: p[0],
            albedo: p[1],
            weight: p[2],
            roughness: p[3],
            ior: if self.bounded { p[4] } else { PIT_IOR },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::glossy::{Glossy, GlossySurface};
    use crate::{ApertureDistribution, Surface};

    /// The fits' column-cached prediction is the model `Glossy` with the fitting rule (whose
    /// values `tests/glossy_frozen.rs` pins), to 1e-12 of the total, at geometries up to grazing
    /// and off the plane of incidence, for parameter sets the fits visit.
    #[test]
    fn prediction_is_the_glossy_model_with_the_fitting_rule() {
        let d = |t: f64, p: f64| Direction::new(t.to_radians(), p.to_radians()).unwrap();
        let geometries: Vec<(Direction, Direction)> = (0..60)
            .map(|k| {
                let k = k as f64;
                (
                    d((k * 37.0) % 85.0, (k * 53.0) % 360.0),
                    d((k * 61.0) % 88.0, (k * 29.0) % 360.0),
                )
            })
            .collect();
        let model = PittedGlossyModel::new(&geometries);
        for p in [
            [0.9, 60f64.to_radians(), 0.8, 0.3, 0.1],
            [0.6, 90f64.to_radians(), 1.0, 0.6, 0.3],
            [1.0, 12f64.to_radians(), 0.5, 1.0, 0.05],
            [0.3, 35f64.to_radians(), 0.9, 0.0, 0.4],
        ] {
            let mut out = vec![0.0; geometries.len()];
            model.predict(&p, &mut out).unwrap();
            let surface = Surface::new(p[0], p[2], ApertureDistribution::Single(p[1])).unwrap();
            let glossy = Glossy::new(GlossySurface::new(surface, p[3], p[4], PIT_IOR).unwrap())
                .with_fixed_rule();
            for ((i, e), f) in geometries.iter().zip(&out) {
                let want = glossy.eval(i, e).total;
                assert!(
                    (f - want).abs() <= 1e-12 * want.abs(),
                    "{p:?} at {i:?} {e:?}: {f} vs {want}"
                );
            }
        }
    }
}

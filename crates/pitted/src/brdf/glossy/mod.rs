//! Pits with glossy walls (MATH.md §8): the wall model, its exact single scattering, a path tracer,
//! and the full model used for fitting.

mod albedo;
mod chords;
mod landing;
mod lobe_pair;
mod multiple;
mod pathtrace;
mod single;
mod sum;
mod three_bounce;
mod wall;

pub use albedo::{
    lobe_directional_albedo, GLOSSY_ALBEDO_EVALUATIONS, GLOSSY_ALBEDO_TOLERANCE,
    MIN_GLOSSY_ALBEDO_TOLERANCE,
};
pub use chords::mirror_pit_chains;
pub use landing::{LandingGrid, LandingTable};

pub use multiple::LobeAlbedo;
pub(crate) use multiple::{multiple_hybrid, one_body_bounce_correction};
pub use pathtrace::{word_class, GlossyEstimate, GlossyPathTrace, WordEstimate, WORD_CLASSES};
pub use single::{flat_wall, glossy_pit_single};
pub(crate) use single::{frame, pit_lobe_single, Rule};
pub(crate) use sum::flat_lobe_vectors;
pub use sum::{flat_lobe, OrenNayarLobe};
pub use wall::{
    fresnel_dielectric, ggx_distribution, sample_visible_normal, smith_g1, Wall, MIN_ROUGHNESS,
};

use crate::brdf::{Brdf, BrdfValue};
use crate::error::Error;
use crate::geometry::Direction;
use crate::surface::Surface;

/// The smallest aperture of a glossy pit (s > 0), radians (0.00057°): the exact single
/// scattering's cubature in polar coordinates about the half vector places its nodes to ~1e-16 rad,
/// which is ~1e-16/Ψ of a pit's cap of normals. With the caps in versines its lobe part is within
/// 3.4e-11 of the expansion about the flat wall (`f_flat (1 + C Ψ²)`, C and the Ψ⁴ term from
/// Ψ = 1e-3 and 3e-3 rad) at 1e-5 rad, 3.4e-10 at 1e-6 rad; before them (cosines, whose `1 − cos`
/// lost Ψ²) 2e-8 at 1e-4 rad and the lobe's whole value below ~1e-8 rad. The matte model (s = 0)
/// takes any aperture.
pub const MIN_GLOSSY_APERTURE: f64 = 1e-5;

/// A pitted surface whose walls (and the flat plane between the pits) are glossy: the matte
/// [`Surface`] (albedo ρ, coverage, apertures) with a specular weight s, GGX roughness α and index
/// of refraction η (MATH.md §8). s = 0 is the matte model.
#[derive(Clone, Debug, PartialEq)]
pub struct GlossySurface {
    surface: Surface,
    wall: Wall,
}

impl GlossySurface {
    /// A validated glossy surface: `specular` s ∈ [0, 1], `roughness` α = 0 (a mirror) or in
    /// [[`MIN_ROUGHNESS`], 1], `ior` η ∈ (1, 3]; the wall's body albedo is the surface's. With
    /// s > 0 every aperture (of positive weight) is at least [`MIN_GLOSSY_APERTURE`].
    pub fn new(
        surface: Surface,
        specular: f64,
        roughness: f64,
        ior: f64,
    ) -> Result<GlossySurface, Error> {
        let wall = Wall::new(surface.albedo(), specular, roughness, ior)?;
        if specular > 0.0 {
            for &(aperture, w) in surface.aperture_nodes() {
                if w > 0.0 && aperture < MIN_GLOSSY_APERTURE {
                    return Err(Error::OutOfRange {
                        name: "aperture".into(),
                        value: aperture.to_degrees(),
                        range: "[0.00057296°, 90°] with glossy walls (specular > 0: the lobe's \
                                cubature over the pit's normals resolves no shallower pit)"
                            .into(),
                        unit: "°",
                    });
                }
            }
        }
        Ok(GlossySurface { surface, wall })
    }
    /// The matte surface underneath (albedo, coverage, apertures).
    pub fn surface(&self) -> &Surface {
        &self.surface
    }
    /// The wall material.
    pub fn wall(&self) -> &Wall {
        &self.wall
    }

    /// Exact single-scattering BRDF of the surface, sr⁻¹: `coverage · Σ w_k f_single(Ψ_k) +
    /// (1 − coverage) f_wall(n)` (the flat plane between pits is the same glossy wall), with the
    /// lobe's cubature to relative tolerance `tol`.
    pub fn single_scattering(&self, incident: &Direction, exitant: &Direction, tol: f64) -> f64 {
        self.single_scattering_rule(incident, exitant, Rule::Adaptive(tol))
    }

    pub(crate) fn single_scattering_rule(
        &self,
        incident: &Direction,
        exitant: &Direction,
        rule: Rule,
    ) -> f64 {
        let cov = self.surface.coverage();
        let mut pits = 0.0;
        if cov > 0.0 {
            for &(aperture, w) in self.surface.aperture_nodes() {
                if w > 0.0 {
                    pits += w * single::glossy_pit_single_rule(
                        aperture, &self.wall, incident, exitant, rule,
                    );
                }
            }
        }
        cov * pits + (1.0 - cov) * flat_wall(&self.wall, incident, exitant)
    }
}

/// The full model of a glossy pitted surface: exact single scattering (cubature to relative
/// tolerance 1e-10) plus the two-lobe closure of the multiple scattering ([`Closure::TwoLobe`]:
/// [`LandingTable`]'s landing fractions for every path with a body bounce, a finer table's landing
/// pattern for the one-body-bounce words L→B→e and B→L→e exactly, the pure-lobe two-bounce word L→L→e by a
/// cubature that resolves both lobes, the three-bounce words with a body bounce from landing
/// patterns of two reflections, the lobe's albedos for the longer pure-lobe chains); for
/// mirror walls (α = 0) the pure-specular chains of every order exactly by
/// the chord geometry ([`mirror_pit_chains`]), the closure only for paths with a diffuse bounce
/// (MATH.md §8). `eval`
/// returns [`Error::Diverges`] on a mirror pit's retro-reflection caustic.
#[derive(Clone, Debug)]
pub struct Glossy {
    surface: GlossySurface,
    /// The landing tables of the surface's aperture nodes (none for s = 0 or a node of weight 0).
    landing: Vec<Option<LandingTable>>,
    lobe: LobeAlbedo,
    tol: f64,
    fixed: bool,
    closure: Closure,
    /// The exact three-bounce words' landing patterns of the aperture nodes (the two-lobe
    /// closure's; built at its first evaluation, tens of milliseconds per pit).
    three_bounce: std::sync::OnceLock<Vec<Option<three_bounce::ThreeBounce>>>,
}

/// How [`Glossy`] closes the multiple scattering of rough glossy walls (MATH.md §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Closure {
    /// The two-lobe closure (the default): the patterned closure with the pure-lobe two-bounce
    /// word L→L→e exact, a 4-D cubature over the chords in which both lobes are resolved
    /// (MATH.md §8, "The two-lobe word"; ~1e-3 of the word, a few ms per evaluation), and the
    /// three-bounce words with a body bounce (B→L→B, B→L→L, L→B→L, L→L→B) from landing patterns
    /// of two reflections (MATH.md §8, "The three-bounce words"; fixed rules, within 5e-4 of the
    /// BRDF, built in tens of milliseconds at the first evaluation), L→B→e and B→L→e from a finer
    /// landing table built with them (MATH.md §8, "The one-body words from a finer table"; within
    /// 1 % of the words, ~85 ms per pit on one thread), and for α ≥ 0.05 the
    /// pure-lobe L→L→L from rays of two reflections met by the third lobe (MATH.md §8, "The
    /// pure-lobe word L L L"; ~4 ms per evaluation; blended into the closure's word below 0.05).
    TwoLobe,
    /// The patterned closure (the fits' closure): the hybrid closure with the one-body-bounce words
    /// L→B→e and B→L→e exact (the landing pattern of the lobe's first reflection seen through the
    /// body bounce, [`LandingTable::seen`], MATH.md §8).
    Patterned,
    /// The hybrid closure: the landing closure's terms for every path with at least
    /// one body bounce, the effective-albedo closure's term for the pure-lobe chains (MATH.md §8).
    Hybrid,
    /// The landing closure: the lobe's first and last bounces with the exact fraction of their
    /// light that lands on the wall ([`LandingTable`]), the body's uniform irradiance between them,
    /// for the pure-lobe chains too (up to 58× the total at grazing backscatter in shallow pits).
    Landing,
    /// The earlier effective-albedo closure (the lobe's energy joins the uniform field as if it
    /// were diffuse); kept to measure the improvement.
    EffectiveAlbedo,
}

impl Glossy {
    /// The model of `surface`.
    pub fn new(surface: GlossySurface) -> Glossy {
        let wall = surface.wall;
        let lobe = LobeAlbedo::new(wall.roughness(), wall.ior());
        let landing = if wall.specular() > 0.0 {
            surface
                .surface
                .aperture_nodes()
                .iter()
                .map(|&(aperture, w)| {
                    (w > 0.0)
                        .then(|| LandingTable::new(aperture, wall.roughness(), wall.ior(), &lobe))
                })
                .collect()
        } else {
            Vec::new()
        };
        Glossy {
            surface,
            lobe,
            landing,
            tol: 1e-10,
            fixed: false,
            closure: Closure::TwoLobe,
            three_bounce: std::sync::OnceLock::new(),
        }
    }
    /// The same model with the fixed Gauss–Legendre cubature the fits use (MATH.md §8: within
    /// 2.4e-4 of the adaptive cubature in the lobe's single scattering, and much faster); the
    /// two-lobe closure then keeps the patterned closure's word L→L→e ([`Closure::Patterned`]).
    pub fn with_fixed_rule(mut self) -> Glossy {
        self.fixed = true;
        self
    }
    /// The same model with another relative tolerance of the single-scattering cubature.
    pub fn with_tolerance(mut self, tol: f64) -> Glossy {
        self.tol = tol;
        self
    }
    /// The same model with another closure of the multiple scattering.
    pub fn with_closure(mut self, closure: Closure) -> Glossy {
        self.closure = closure;
        self
    }
    /// The surface modelled.
    pub fn surface(&self) -> &GlossySurface {
        &self.surface
    }
}

impl Brdf for Glossy {
    fn name(&self) -> &'static str {
        "glossy"
    }
    fn eval(&self, incident: &Direction, exitant: &Direction) -> BrdfValue {
        let single = if self.fixed {
            self.surface
                .single_scattering_rule(incident, exitant, crate::fitting::FIT_RULE)
        } else {
            self.surface.single_scattering(incident, exitant, self.tol)
        };
        let multiple = self.multiple(incident, exitant);
        BrdfValue::from_parts(single, multiple)
    }
    fn domain(&self, incident: &Direction, exitant: &Direction) -> Result<(), Error> {
        // Where the matte pit diverges (both directions at the horizon, Δφ < 180°, MATH.md §9)
        // so does the glossy one: the lit and visible region's width ∝ cos θ against the
        // 1/(cos θi cos θo), with a body or a lobe of bounded D G1 G1 on it. The cubatures, which
        // lift a direction to cos θ = 1e-5, gave 2.2e15 there (4.4e15 at s = 1e-12, where the
        // matte model reports the divergence).
        crate::brdf::check_divergence(
            &self.surface.surface,
            incident,
            exitant,
            crate::brdf::Effects::default(),
        )?;
        // Only a mirror wall focuses: its chord families meet on the retro-reflection caustic.
        let wall = &self.surface.wall;
        if wall.roughness() == 0.0
            && wall.specular() > 0.0
            && self.multiple(incident, exitant).is_infinite()
        {
            return Err(Error::Diverges {
                reason: "a mirror pit focuses its two-or-more-bounce chords on the \
                         retro-reflection direction (exitant = incident)"
                    .into(),
            });
        }
        Ok(())
    }
}

impl Glossy {
    /// The closure's multiple scattering split by bounce word (the classes of
    /// [`WORD_CLASSES`], light order), sr⁻¹, coverage and aperture weights included; for
    /// comparison with [`GlossyPathTrace::estimate_by_word`]. All zero for s = 0 (the matte
    /// model has no lobe words and its body words are not split) and for mirror walls.
    pub fn multiple_by_word(&self, incident: &Direction, exitant: &Direction) -> Vec<f64> {
        let mut out = vec![0.0; WORD_CLASSES.len()];
        let wall = &self.surface.wall;
        let (s, cov) = (wall.specular(), self.surface.surface.coverage());
        if s == 0.0 || wall.is_mirror() || cov == 0.0 {
            return out;
        }
        let (i, e) = single::frame(incident, exitant);
        let (ti, te) = (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
        let body = (1.0 - s) * wall.albedo();
        for (k, &(aperture, w)) in self.surface.surface.aperture_nodes().iter().enumerate() {
            if let Some(t) = self.landing.get(k).and_then(Option::as_ref) {
                let words = multiple::hybrid_words(
                    aperture,
                    body,
                    s,
                    (t.landing(ti), t.landing(te), t.intermediate()),
                    (t.reflected(ti), t.reflected(te), self.lobe.hemispherical()),
                );
                let mut words = words;
                let patterned = matches!(self.closure, Closure::Patterned | Closure::TwoLobe);
                if patterned && i.z > 0.0 && e.z > 0.0 {
                    // the exact one-body-bounce words (multiple::one_body_bounce_correction), from
                    // the finer table where the default model has it
                    let (lb, bl) = match self.fine_landing(k) {
                        Some(fine) => {
                            multiple::one_body_bounce_words(aperture, body, s, fine, i, e)
                        }
                        None => multiple::one_body_bounce_words(aperture, body, s, t, i, e),
                    };
                    words[WORD_CLASSES.iter().position(|&c| c == "LB").unwrap_or(2)] = lb;
                    words[WORD_CLASSES.iter().position(|&c| c == "BL").unwrap_or(1)] = bl;
                }
                if self.exact_pair() {
                    words[WORD_CLASSES.iter().position(|&c| c == "LL").unwrap_or(3)] =
                        s * s * self.lobe_pair(aperture, i, e);
                }
                if self.exact_three_bounce() {
                    if let Some(three) = self.three_bounce(k) {
                        if i.z > 0.0 && e.z > 0.0 {
                            let exact = three.words(t, body, s, i, e);
                            for (name, v) in ["BLB", "BLL", "LBL", "LLB"].iter().zip(exact) {
                                if let Some(c) = WORD_CLASSES.iter().position(|c| c == name) {
                                    words[c] = v;
                                }
                            }
                            let (ti, te) =
                                (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
                            let c = WORD_CLASSES.iter().position(|&c| c == "4+ with B");
                            words[c.unwrap_or(12)] +=
                                self.longer_with_body_correction(three, t, aperture, ti, te);
                            if self.exact_pair() {
                                let at = |name: &str| WORD_CLASSES.iter().position(|&c| c == name);
                                let (c, l) =
                                    (at("LLL").unwrap_or(11), at("4+ pure L").unwrap_or(13));
                                let ll = words[at("LL").unwrap_or(3)];
                                let (lll, longer) = self.pure_lobe_words(
                                    k,
                                    aperture,
                                    (ll, words[c], words[l]),
                                    i,
                                    e,
                                );
                                (words[c], words[l]) = (lll, longer);
                            }
                        }
                    }
                }
                for (o, v) in out.iter_mut().zip(words) {
                    *o += cov * w * v;
                }
            }
        }
        out
    }
}

impl Glossy {
    /// The pure-lobe two-bounce word L→L→e of one pit per unit s², sr⁻¹ ([`lobe_pair`]); 0 at or
    /// below the horizon and for mirror walls (their chains are exact in [`mirror_pit_chains`]).
    fn lobe_pair(&self, aperture: f64, i: crate::geometry::Vec3, e: crate::geometry::Vec3) -> f64 {
        let wall = &self.surface.wall;
        if wall.is_mirror() {
            return 0.0;
        }
        // the cubature's rules are placed about i and e asymmetrically: their mean is reciprocal
        let (alpha, ior, rule) = (wall.roughness(), wall.ior(), lobe_pair::PAIR_RULE);
        0.5 * (lobe_pair::lobe_lobe(aperture, alpha, ior, i, e, rule)
            + lobe_pair::lobe_lobe(aperture, alpha, ior, e, i, rule))
    }

    /// The finer landing table of aperture node `k` for the one-body-bounce words: the default
    /// model's (built with the three-bounce words' patterns), none for the fits' fixed rule and the
    /// other closures.
    fn fine_landing(&self, k: usize) -> Option<&landing::FineLanding> {
        if self.exact_three_bounce() {
            self.three_bounce(k).map(three_bounce::ThreeBounce::fine)
        } else {
            None
        }
    }

    /// The patterned closure's correction of the one-body-bounce words of aperture node `k`
    /// (`(Ψ, b, s)`, landing table `t`), sr⁻¹ ([`multiple::one_body_bounce_correction`]): the words
    /// from the finer table where the model has one, less the closure's from `t`.
    fn one_body_correction(
        &self,
        k: usize,
        (aperture, body, s): (f64, f64, f64),
        t: &LandingTable,
        i: crate::geometry::Vec3,
        e: crate::geometry::Vec3,
    ) -> f64 {
        match self.fine_landing(k) {
            Some(fine) if i.z > 0.0 && e.z > 0.0 => {
                let (lb, bl) = multiple::one_body_bounce_words(aperture, body, s, fine, i, e);
                lb + bl - multiple::one_body_bounce_closure(aperture, body, s, t, i, e)
            }
            _ => multiple::one_body_bounce_correction(aperture, body, s, t, i, e),
        }
    }

    /// The three-bounce words' patterns of aperture node `k` (none without a landing table).
    fn three_bounce(&self, k: usize) -> Option<&three_bounce::ThreeBounce> {
        let wall = &self.surface.wall;
        self.three_bounce
            .get_or_init(|| {
                self.landing
                    .iter()
                    .map(|t| {
                        t.as_ref().map(|t| {
                            three_bounce::ThreeBounce::new(
                                t,
                                wall.roughness(),
                                wall.ior(),
                                &self.lobe,
                            )
                        })
                    })
                    .collect()
            })
            .get(k)
            .and_then(Option::as_ref)
    }

    /// The three-bounce words with a body bounce (B→L→B, B→L→L, L→B→L, L→L→B) from where the
    /// light lands ([`three_bounce`]) less the closure's, for aperture node `k` with landing table `table`, sr⁻¹ (0 at or below the
    /// horizon, where the closure's words are kept).
    fn three_bounce_correction(
        &self,
        k: usize,
        table: &LandingTable,
        aperture: f64,
        i: crate::geometry::Vec3,
        e: crate::geometry::Vec3,
    ) -> f64 {
        let Some(three) = self.three_bounce(k) else {
            return 0.0;
        };
        if i.z <= 0.0 || e.z <= 0.0 {
            return 0.0;
        }
        let wall = &self.surface.wall;
        let (s, body) = (wall.specular(), (1.0 - wall.specular()) * wall.albedo());
        let (ti, te) = (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
        let closure = multiple::hybrid_words(
            aperture,
            body,
            s,
            (table.landing(ti), table.landing(te), table.intermediate()),
            (
                table.reflected(ti),
                table.reflected(te),
                self.lobe.hemispherical(),
            ),
        );
        let exact = three.words(table, body, s, i, e);
        // hybrid_words' indices of B→L→B, B→L→L, L→B→L, L→L→B (WORD_CLASSES)
        let three_letters: f64 = [6, 7, 9, 10]
            .iter()
            .zip(exact)
            .map(|(&c, v)| v - closure[c])
            .sum();
        three_letters + self.longer_with_body_correction(three, table, aperture, ti, te)
    }

    /// The words of four and more bounces with a body bounce by runs of lobe reflections
    /// ([`multiple::longer_with_body`]: two reflections from either end landed as the patterns
    /// land them, consecutive reflections of uniform irradiance as [`three_bounce`]'s chains)
    /// less the closure's, sr⁻¹; `ti`, `te` the polar angles (radians).
    fn longer_with_body_correction(
        &self,
        three: &three_bounce::ThreeBounce,
        table: &LandingTable,
        aperture: f64,
        ti: f64,
        te: f64,
    ) -> f64 {
        let wall = &self.surface.wall;
        let (s, body) = (wall.specular(), (1.0 - wall.specular()) * wall.albedo());
        let (t_i, t_e, tau) = (table.landing(ti), table.landing(te), table.intermediate());
        let landing = (t_i, t_e, tau);
        let twice = (three.twice_landed(table, ti), three.twice_landed(table, te));
        let ratio = three.chain_ratio();
        let runs = multiple::longer_with_body(aperture, body, s, landing, twice, (ratio, ratio));
        let closure = (t_i * tau, t_e * tau);
        runs - multiple::longer_with_body(aperture, body, s, landing, closure, (tau, tau))
    }

    /// The pure-lobe word L→L→L of aperture node `k` for rough walls, sr⁻¹: from the rays of
    /// two reflections ([`three_bounce`]) where the lobe is broad enough, the closure's word
    /// `closure` below α = 0.02, blended between ([`three_bounce::triple_weight`]).
    fn lobe_lobe_lobe(
        &self,
        k: usize,
        aperture: f64,
        closure: f64,
        i: crate::geometry::Vec3,
        e: crate::geometry::Vec3,
    ) -> f64 {
        let wall = &self.surface.wall;
        let w = three_bounce::triple_weight(wall.roughness());
        let Some(three) = self.three_bounce(k).filter(|_| w > 0.0) else {
            return closure;
        };
        let s = wall.specular();
        let triple = s * s * s * three.lobe_lobe_lobe(aperture, wall, &self.lobe, i, e);
        w * triple + (1.0 - w) * closure
    }

    /// The pure-lobe words `(L→L→L, four and more)` of aperture node `k` for rough walls, sr⁻¹,
    /// from the exact L→L→e `ll` and the closure's `lll`, `longer`: L→L→L as
    /// [`Glossy::lobe_lobe_lobe`], and the longer words as the geometric tail of the exact words,
    /// `L→L→L · r/(1 − r)` with `r = L→L→L / L→L→e` at most `s max A(μ)` (each lobe bounce keeps
    /// at most the lobe's largest directional albedo; MATH.md §8). The closure's tail
    /// (`q = s Ā sin²(Ψ/2)` per bounce) spreads the light as its albedo and misses the chains that
    /// focus: in a hemisphere at normal incidence with α = 0.05 it was 1/300 of the tracer's word.
    /// Blended into the closure's tail below α = 0.05 as L→L→L is; reciprocal as both words are.
    fn pure_lobe_words(
        &self,
        k: usize,
        aperture: f64,
        (ll, lll, longer): (f64, f64, f64),
        i: crate::geometry::Vec3,
        e: crate::geometry::Vec3,
    ) -> (f64, f64) {
        let exact = self.lobe_lobe_lobe(k, aperture, lll, i, e);
        if exact == lll {
            return (lll, longer);
        }
        let wall = &self.surface.wall;
        let w = three_bounce::triple_weight(wall.roughness());
        let r_max = wall.specular() * self.lobe.max_directional();
        let r = if ll > 0.0 {
            (exact / ll).min(r_max)
        } else {
            r_max
        };
        let tail = exact * r / (1.0 - r);
        (exact, w * tail + (1.0 - w) * longer)
    }

    /// Whether the three-bounce words with a body bounce come from where the light lands (not
    /// the closure's): the two-lobe closure, not the fits' fixed rule (mirror walls included).
    fn exact_three_bounce(&self) -> bool {
        self.closure == Closure::TwoLobe && !self.fixed
    }

    /// Whether L→L→e is the exact word: the two-lobe closure, rough walls, and not the fits'
    /// fixed rule (which keeps the patterned closure's word: the 4-D cubature costs milliseconds).
    fn exact_pair(&self) -> bool {
        self.closure == Closure::TwoLobe && !self.fixed && !self.surface.wall.is_mirror()
    }

    /// The multiple-scattering part of the surface, sr⁻¹ (coverage times the aperture average).
    fn multiple(&self, incident: &Direction, exitant: &Direction) -> f64 {
        let cov = self.surface.surface.coverage();
        let mut multiple = 0.0;
        if cov > 0.0 {
            let (i, e) = single::frame(incident, exitant);
            for (k, &(aperture, w)) in self.surface.surface.aperture_nodes().iter().enumerate() {
                if w > 0.0 {
                    let wall = &self.surface.wall;
                    multiple += w * match self.closure {
                        Closure::TwoLobe
                        | Closure::Patterned
                        | Closure::Hybrid
                        | Closure::Landing => {
                            let table = self.landing.get(k).and_then(Option::as_ref);
                            let base = multiple::pit_multiple(
                                aperture,
                                wall,
                                table,
                                self.lobe.hemispherical(),
                                self.closure != Closure::Landing,
                                i,
                                e,
                            );
                            match (self.closure, table) {
                                (Closure::Patterned | Closure::TwoLobe, Some(t)) => {
                                    let (s, body) =
                                        (wall.specular(), (1.0 - wall.specular()) * wall.albedo());
                                    let one_body =
                                        self.one_body_correction(k, (aperture, body, s), t, i, e);
                                    let patterned = base + one_body;
                                    if self.exact_pair() {
                                        // the closure's L→L→e, L→L→L and three-bounce words
                                        // with a body bounce replaced by the exact words; the
                                        // pure-lobe words summed term by term (a difference
                                        // of the closure's series and its first terms left
                                        // rounding, −1e-22, where the lobe is ~0 at grazing)
                                        let (with_body, [_, lll, longer]) = multiple::hybrid_parts(
                                            aperture,
                                            body,
                                            s,
                                            t,
                                            self.lobe.hemispherical(),
                                            i,
                                            e,
                                        );
                                        let ll = s * s * self.lobe_pair(aperture, i, e);
                                        let (lll_exact, longer) = self.pure_lobe_words(
                                            k,
                                            aperture,
                                            (ll, lll, longer),
                                            i,
                                            e,
                                        );
                                        // the words with a body bounce sum to at least 0: in
                                        // the flattest pits (Ψ ~ 1e-9 rad) the closure's sum
                                        // loses its one-body words to rounding that the
                                        // corrections subtract
                                        let three =
                                            self.three_bounce_correction(k, t, aperture, i, e);
                                        (with_body + one_body + three).max(0.0)
                                            + ll
                                            + lll_exact
                                            + longer
                                    } else if self.exact_three_bounce() {
                                        // mirror walls: their pure-lobe chains are exact already
                                        let three =
                                            self.three_bounce_correction(k, t, aperture, i, e);
                                        (patterned + three).max(0.0)
                                    } else {
                                        patterned
                                    }
                                }
                                _ => base,
                            }
                        }
                        Closure::EffectiveAlbedo => {
                            multiple::pit_multiple_albedo(aperture, wall, &self.lobe, i, e)
                        }
                    };
                }
            }
        }
        cov * multiple
    }
}

/// The linear-combination test of MATH.md §8 at one pair of directions, by path tracing (every
/// order, `samples` paths, fixed `seed`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearCombination {
    /// The glossy surface's BRDF `f_glossy(s)`, sr⁻¹.
    pub glossy: f64,
    /// `(1 − s) f_matte + s f_glossy(s = 1)`, sr⁻¹ (matte part exact, the s = 1 part path traced).
    pub combination: f64,
    /// Standard error of `glossy − combination`.
    pub stderr: f64,
    /// The same two quantities for single scattering only (they agree there, exactly in
    /// expectation): `(glossy, combination)`.
    pub single: (f64, f64),
}

/// Compares a glossy surface with the linear combination of its matte and fully specular versions
/// (Pont & Koenderink's claim: interreflections mix body and interface, so they differ).
pub fn linear_combination(
    surface: &GlossySurface,
    incident: &Direction,
    exitant: &Direction,
    samples: u64,
    seed: u64,
) -> Result<LinearCombination, Error> {
    let s = surface.wall.specular();
    let g = GlossyPathTrace::new(surface.clone(), samples, seed)?.estimate(incident, exitant);
    let spec = GlossySurface::new(
        surface.surface.clone(),
        1.0,
        surface.wall.roughness(),
        surface.wall.ior(),
    )?;
    let p = GlossyPathTrace::new(spec, samples, seed ^ 0x9e37_79b9_7f4a_7c15)?
        .estimate(incident, exitant);
    let matte = crate::brdf::Exact::new(surface.surface.clone()).checked_eval(incident, exitant)?;
    Ok(LinearCombination {
        glossy: g.single + g.multiple,
        combination: (1.0 - s) * matte.total + s * (p.single + p.multiple),
        stderr: g.total_stderr.hypot(s * p.total_stderr),
        single: (g.single, (1.0 - s) * matte.single + s * p.single),
    })
}

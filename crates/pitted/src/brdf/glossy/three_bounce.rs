//! The three-bounce words with a body bounce (MATH.md §8, "The three-bounce words"): L→B→L,
//! L→L→B, B→L→L and B→L→B, which the closures approximate by spreading landed light uniformly
//! over the wall, computed from where the light lands instead, by fixed rules (their error, against
//! rules with twice the nodes in every dimension: ≤ 5e-4 of the BRDF, a few % of a word that is
//! more than ~1e-4 of it, and more where a word is smaller; where the harmonics or the
//! interpolant between the θ nodes dip below 0, a word is 0).
//!
//! - **L→B→L** is a bilinear form of two first-reflection landing patterns. The body bounce
//!   between the lobes emits Lambertian light, so the viewer's lobe sees it through the landing
//!   pattern of its own (reversed) first reflection, by reciprocity:
//!   `f = b s² sin²Ψ ∫ ρ_i ρ_e dA` with ρ the patterns' densities on the unit sphere (their L²
//!   projections on the tents × cosine harmonics in which they are stored, through the Gram
//!   matrix of the tents). The two factors come from different rules (the [`LandingTable`]'s
//!   and a finer set of entry points here), averaged over both assignments: one rule on both
//!   sides would integrate its own clustering, which at i = e, where the first reflection
//!   focuses (on the pole of a hemisphere), put the word 15 % high.
//! - **L→L→B** (and B→L→L, its reciprocal) is `b s² ∫ V_e dμ_LL / (π cos θo)`: the landing
//!   pattern μ_LL of two lobe reflections, seen through the last body bounce as in
//!   [`LandingTable::seen`]. The rays of the first reflection are followed to where they land
//!   and reflected there by the lobe again.
//! - **B→L→B** is `b² s ∫ V_e dμ_BL / (π cos θo)` with μ_BL the landing pattern of a body bounce
//!   followed by a lobe reflection. The body's emission from any cavity point irradiates the
//!   whole sphere uniformly (MATH.md §2), so the lobe's points are uniform on the cavity,
//!   independent of where the light entered, with the light arriving from the lit point.
//!
//! Both new patterns are fixed product rules (entry points × wall points or rays × visible
//! normals) at the landing table's θ nodes, in its layout; deterministic, built once per pit.
//!
//! - **L→L→L** (the pure-lobe word, [`ThreeBounce::lobe_lobe_lobe`]) needs the directions of the
//!   twice-reflected light, not only where it lands, so it is computed at each evaluation: the
//!   rays of two reflections from each end met by the third lobe towards the other end, the
//!   mean of the two (MATH.md §8, "The pure-lobe word L L L"). Its rule of normals lies about
//!   the wall normal, where D is smooth, because a path that returns on itself meets the third
//!   lobe where the first was sampled (an integrand ∝ D²). A fixed rule of rays cannot meet
//!   three sharp lobes, so below α = 0.05 the model blends it into the closure's word
//!   ([`triple_weight`]).

use super::landing::{
    cos_multiples, rim, tent, FineLanding, LandingTable, PATTERN_N, PATTERN_T, THETA_NODES,
};
use super::multiple::LobeAlbedo;
use super::wall::{fresnel_dielectric, smith_g1, VisibleNormals, Wall};
use crate::geometry::{sphere_exit, Vec3};
use crate::quadrature::gauss_legendre;
use std::f64::consts::PI;

/// Entry points on the orifice: Gauss–Legendre in r²/sin²Ψ and in the azimuth over [0, π] (the
/// plane of incidence is a plane of symmetry).
const ENTRY_RADII: usize = 4;
const ENTRY_AZIMUTHS: usize = 6;
/// Visible normals per lobe reflection: Gauss–Legendre in u₀, midpoint in the periodic u₁.
const LOBE_U0: usize = 12;
const LOBE_U1: usize = 6;
/// Wall points of the body's uniform irradiance: Gauss–Legendre in cos t over [cos Ψ, 1],
/// midpoint in the azimuth over [0, 2π).
const WALL_COS: usize = 6;
const WALL_AZIMUTHS: usize = 12;
/// Entry points of L→B→L's own first-reflection pattern: its square is integrated, so the rings
/// that each entry radius lands must overlap even for sharp lobes (module docs).
const OVERLAP_RADII: usize = 24;
const OVERLAP_AZIMUTHS: usize = 12;
const OVERLAP_U: usize = 8;
/// L→L→L's rule: entry points (as above) and the normals of each lobe reflection about the wall
/// normal, Gauss–Legendre in the warped polar angle q (`tan θ = α tan q`, in which the GGX
/// density is uniform) × midpoints in the azimuth. About the normal, not about the visible
/// normals: the third lobe is evaluated where the first was sampled when a path returns on
/// itself (i = e), and only a rule in which D is smooth integrates D² there (the visible-normal
/// rule put L→L→L 2.5 to 11 times too high at i = e, θ = 60°, α = 0.2).
const TRIPLE_RADII: usize = 8;
/// The roughness range over which L→L→L passes from the closure's word (below) to the rays'
/// (above): a fixed rule of rays cannot meet three sharp lobes. At α = 0.05 the rays' word is
/// smooth in the directions (1° steps: second differences ~4 % of it), at 0.02 it wiggles by
/// ~10–20 %, and at 0.001 it collapses to ~1e-3 of itself between rare spikes.
const TRIPLE_SHARP: f64 = 0.02;
const TRIPLE_RESOLVED: f64 = 0.05;
const TRIPLE_AZIMUTHS: usize = 12;
const TRIPLE_Q: usize = 8;
const TRIPLE_PHI: usize = 6;
/// The rules of [`uniform_chains`]: wall points on a meridian, emitters `(cos, φ)` on the wall, and
/// visible normals `(u₀, u₁)` per reflection.
const CHAIN_POINTS: usize = 4;
const CHAIN_EMITTERS: (usize, usize) = (4, 8);
const CHAIN_NORMALS: (usize, usize) = (8, 6);

/// The landing patterns of one pit (module docs), per unit entering power and without the
/// weights s and b: rows by harmonic, PATTERN_N + 1 per θ node of the pit's [`LandingTable`]
/// (its layout, for [`LandingTable::seen_in`]). For L→B→L, the first reflection's pattern from
/// the finer entry points and the duals `M⁻¹ μ` (M the tents' Gram matrix on the sphere) of it
/// and of the table's own pattern. With them, the ratio of the uniform chains and the finer table
/// of the first reflection that the default model takes the one-body-bounce words from.
#[derive(Clone, Debug)]
pub(crate) struct ThreeBounce {
    lobe_lobe: Vec<[f64; PATTERN_T]>,
    body_lobe: Vec<[f64; PATTERN_T]>,
    single: Vec<[f64; PATTERN_T]>,
    /// `M⁻¹` of `single`.
    dual: Vec<[f64; PATTERN_T]>,
    /// `M⁻¹` of the table's pattern.
    table_dual: Vec<[f64; PATTERN_T]>,
    /// The normals of one lobe reflection for L→L→L ([`ThreeBounce::lobe_lobe_lobe`]).
    polar: PolarRule,
    /// `τ₂/τ₁`: the fraction of uniform wall irradiance that the second of two consecutive lobe
    /// reflections lands, per unit of what the first landed ([`uniform_chains`]).
    chains: f64,
    /// The first reflection's landing table at the finer resolution of the one-body-bounce words
    /// ([`FineLanding`]).
    fine: FineLanding,
}

/// One θ node's landing pattern, rows by harmonic.
type Patterns = Vec<[f64; PATTERN_T]>;

/// A lobe's rule of visible normals: `(p1, q1, r, sin φ, weight)` ([`VisibleNormals::at`]).
type LobeRule = Vec<(f64, f64, f64, f64, f64)>;

/// Gauss–Legendre on [0, 1]: `(x, weight)`.
fn unit_rule(n: usize) -> Vec<(f64, f64)> {
    gauss_legendre(n)
        .into_iter()
        .map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w))
        .collect()
}

/// The product rule of `n0` × `n1` visible normals (Gauss–Legendre in u₀, midpoint in u₁).
fn lobe_rule(n0: usize, n1: usize) -> LobeRule {
    let mut rule = Vec::with_capacity(n0 * n1);
    for (u0, w0) in unit_rule(n0) {
        for k in 0..n1 {
            let phi = 2.0 * PI * (k as f64 + 0.5) / n1 as f64;
            let (r, p1) = (u0.sqrt(), u0.sqrt() * phi.cos());
            let q1 = (1.0 - p1 * p1).max(0.0).sqrt();
            rule.push((p1, q1, r, phi.sin(), w0 / n1 as f64));
        }
    }
    rule
}

/// What one lobe reflection needs besides the point: the lobe, its albedo and its rule.
struct Lobe<'a> {
    alpha: f64,
    ior: f64,
    albedo: &'a LobeAlbedo,
    rule: &'a LobeRule,
    /// The pit's landing ramp ([`rim`]).
    rim: f64,
}

impl<'a> Lobe<'a> {
    /// The lobe `(α, η, its directional albedo)` by `rule` in a pit of aperture `aperture`.
    fn in_pit(
        aperture: f64,
        (alpha, ior, albedo): (f64, f64, &'a LobeAlbedo),
        rule: &'a LobeRule,
    ) -> Lobe<'a> {
        Lobe {
            alpha,
            ior,
            albedo,
            rule,
            rim: rim(aperture),
        }
    }

    /// The lobe's reflection at the cavity point `x` (inward unit normal m) of light arriving from
    /// the unit direction `d` (towards the source, m·d > 0): appends to `out` the rays that land on
    /// the wall, `(power, landing point, direction)`, the power per unit incident power (the
    /// rule's landed fraction of the reflection times the lobe's directional albedo `A(m·d)`, as
    /// in the landing table) times the landing ramp ([`rim`]).
    fn reflect(&self, x: Vec3, m: Vec3, d: Vec3, out: &mut Vec<(f64, Vec3, Vec3)>) {
        let cos_in = m.dot(d);
        if cos_in <= 0.0 {
            return;
        }
        if self.alpha == 0.0 {
            // the mirror: one ray, the lobe's albedo F
            let o = m * (2.0 * cos_in) - d;
            push_landed(
                out,
                (x, o, cos_in),
                self.albedo.directional(cos_in),
                self.rim,
            );
            return;
        }
        let (b, c) = m.orthonormal_pair();
        let normals = VisibleNormals::new(Vec3::new(d.dot(b), d.dot(c), cos_in), self.alpha);
        let start = out.len();
        let mut total = 0.0;
        for &(p1, q1, r, sin_phi, w) in self.rule {
            let hl = normals.at(p1, q1, r, sin_phi);
            let h = b * hl.x + c * hl.y + m * hl.z;
            let Some((dh, o, co)) = facet_reflection(h, m, d) else {
                continue;
            };
            let g = w * fresnel_dielectric(dh, self.ior) * smith_g1(co, self.alpha);
            total += g;
            push_landed(out, (x, o, co), g, self.rim);
        }
        scale_to_albedo(&mut out[start..], total, self.albedo, cos_in);
    }
}

/// The reflection of light from the unit `d` by the microfacet of normal `h` on the wall of
/// normal `m`: `(d·h, o, m·o)` with o the reflected direction, if the light reaches the facet
/// and o leaves above the wall.
#[inline]
fn facet_reflection(h: Vec3, m: Vec3, d: Vec3) -> Option<(f64, Vec3, f64)> {
    let dh = d.dot(h);
    if dh <= 0.0 {
        return None;
    }
    let o = h * (2.0 * dh) - d;
    let co = m.dot(o);
    (co > 0.0).then_some((dh, o, co))
}

/// Appends the ray of power `g` from `x` along `o` (`co` = m·o) if it lands on the wall, with
/// the landing ramp of half-width `rim` ([`rim`]): the chord from x (unit sphere, centre − x = m)
/// along o ends at x + 2 (m·o) o.
#[inline]
fn push_landed(out: &mut Vec<(f64, Vec3, Vec3)>, (x, o, co): (Vec3, Vec3, f64), g: f64, rim: f64) {
    let q = x + o * (2.0 * co);
    let landed = (0.5 - q.z / (2.0 * rim)).clamp(0.0, 1.0);
    if landed > 0.0 {
        out.push((g * landed, q, o));
    }
}

/// Scales one reflection's rays so that the rule's total reflected power `total` becomes the
/// lobe's directional albedo `A(cos_in)` (the rule gives where the light goes, the finer
/// albedo table how much). A's polynomial interpolant dips below 0 (by ~1e-16) where A itself is
/// ~1e-9 (η → 1), which made L→L→L −1e-22 at grazing: an albedo is ≥ 0.
fn scale_to_albedo(rays: &mut [(f64, Vec3, Vec3)], total: f64, albedo: &LobeAlbedo, cos_in: f64) {
    if total > 0.0 {
        let scale = albedo.directional(cos_in).max(0.0) / total;
        rays.iter_mut().for_each(|r| r.0 *= scale);
    }
}

/// Adds `weight` landed where the wall normal is `m` to one θ node's pattern (rows by harmonic).
fn deposit(rows: &mut [[f64; PATTERN_T]], per_step: f64, m: Vec3, weight: f64) {
    let (j, frac, cphi) = tent::<PATTERN_T>(per_step, m.x, m.z);
    for (row, c) in rows
        .iter_mut()
        .zip(cos_multiples::<{ PATTERN_N + 1 }>(cphi))
    {
        row[j] += weight * (1.0 - frac) * c;
        row[j + 1] += weight * frac * c;
    }
}

impl ThreeBounce {
    /// The patterns of the pit of `table` (its aperture and θ nodes) with a lobe of roughness
    /// `alpha` (0: the mirror, one ray per reflection) and index `ior`, whose directional albedo
    /// is `lobe`.
    pub(crate) fn new(
        table: &LandingTable,
        alpha: f64,
        ior: f64,
        lobe: &LobeAlbedo,
    ) -> ThreeBounce {
        let aperture = table.aperture();
        let rules = (lobe_rule(LOBE_U0, LOBE_U1), lobe_rule(OVERLAP_U, OVERLAP_U));
        let node = |&theta: &f64| patterns_at(aperture, theta, alpha, ior, lobe, &rules);
        // In parallel only from outside rayon's pool. The model builds these lazily, under a
        // `OnceLock`, at its first evaluation. A pool thread waiting for its own stolen jobs would
        // run other queued work meanwhile, and that work may be another evaluation of the same
        // model, which would re-enter the lock on this thread and deadlock. So a batch's pool
        // thread builds them alone.
        #[cfg(feature = "parallel")]
        let nested = rayon::current_thread_index().is_some();
        #[cfg(not(feature = "parallel"))]
        let nested = true;
        #[cfg(feature = "parallel")]
        let nodes: Vec<(Patterns, Patterns, Patterns)> = if nested {
            table.thetas().iter().map(node).collect()
        } else {
            use rayon::prelude::*;
            table.thetas().par_iter().map(node).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let nodes: Vec<(Patterns, Patterns, Patterns)> = table.thetas().iter().map(node).collect();
        let (mut lobe_lobe, mut body_lobe, mut single) = (Vec::new(), Vec::new(), Vec::new());
        for (ll, bl, l) in nodes {
            lobe_lobe.extend(ll);
            body_lobe.extend(bl);
            single.extend(l);
        }
        let gram = TentGram::new(aperture);
        let dual = single.iter().map(|row| gram.solve(row)).collect();
        let table_dual = table.pattern().iter().map(|row| gram.solve(row)).collect();
        let [t1, t2] = uniform_chains(aperture, alpha, ior, lobe);
        let chains = if t1 > 0.0 { t2 / t1 } else { 0.0 };
        ThreeBounce {
            lobe_lobe,
            body_lobe,
            single,
            dual,
            table_dual,
            polar: PolarRule::new(alpha, TRIPLE_Q, TRIPLE_PHI),
            chains,
            fine: FineLanding::new(aperture, alpha, ior, lobe, !nested),
        }
    }

    /// The finer landing table of the pit's first lobe reflection, for the one-body-bounce words.
    pub(crate) fn fine(&self) -> &FineLanding {
        &self.fine
    }

    /// T₂(θ): the power that lands after two lobe reflections (the mass of μ_LL) per unit power
    /// entering from θ, without s², interpolated between the θ nodes as the patterns are; at
    /// least 0. The closures put it at `T(θ) τ̄`.
    pub(crate) fn twice_landed(&self, table: &LandingTable, theta: f64) -> f64 {
        let weights = table.weights_at(theta);
        let mass: f64 = weights
            .iter()
            .enumerate()
            .filter(|&(_, &w)| w != 0.0)
            .map(|(k, &w)| w * self.lobe_lobe[k * (PATTERN_N + 1)].iter().sum::<f64>())
            .sum();
        mass.max(0.0)
    }

    /// `τ₂/τ₁` of [`uniform_chains`].
    pub(crate) fn chain_ratio(&self) -> f64 {
        self.chains
    }

    /// The pure-lobe word L→L→L of one pit of aperture Ψ (radians) per unit s³, sr⁻¹ (module
    /// docs), for a rough lobe (`wall`'s α > 0 and η, directional albedo `albedo`) and unit `i`,
    /// `e` in the frame where the source's azimuth is 0, both above the horizon: the rays of two
    /// lobe reflections from each end ([`forward_lobe_lobe_lobe`]) with the third lobe evaluated
    /// towards the other, the mean of the two (exactly reciprocal).
    pub(crate) fn lobe_lobe_lobe(
        &self,
        aperture: f64,
        wall: &Wall,
        albedo: &LobeAlbedo,
        i: Vec3,
        e: Vec3,
    ) -> f64 {
        if i.z <= 0.0 || e.z <= 0.0 || wall.is_mirror() {
            return 0.0;
        }
        let lobe = (wall, albedo, &self.polar);
        // e's own frame: e at azimuth 0, i at −Δφ
        let e_own = Vec3::new((1.0 - e.z * e.z).max(0.0).sqrt(), 0.0, e.z);
        let i_from_e = seen_from_exitant(i, e);
        0.5 * (forward_lobe_lobe_lobe(aperture, lobe, i, e)
            + forward_lobe_lobe_lobe(aperture, lobe, e_own, i_from_e))
    }

    /// The words `[B→L→B, B→L→L, L→B→L, L→L→B]` of one pit (the order of
    /// [`super::WORD_CLASSES`]), sr⁻¹, for the body's albedo `body` = (1 − s)ρ and the weight `s`,
    /// unit `i`, `e` in the frame where the source's azimuth is 0, both above the horizon.
    /// B→L→B is the mean of its two reciprocal forms (the rule is not symmetric in i and e).
    pub(crate) fn words(
        &self,
        table: &LandingTable,
        body: f64,
        s: f64,
        i: Vec3,
        e: Vec3,
    ) -> [f64; 4] {
        let (ti, te) = (i.z.clamp(-1.0, 1.0).acos(), e.z.clamp(-1.0, 1.0).acos());
        let i_from_e = seen_from_exitant(i, e);
        // each word at least 0: the patterns' interpolant between the θ nodes and their
        // harmonics can dip below 0 where almost nothing lands (sharp lobes in shallow pits:
        // L→L→B was −3.4e-6 sr⁻¹ at α 0.02, Ψ 1e-4, 30° → 30°, the multiple part negative)
        let seen = |pattern: &[[f64; PATTERN_T]]| {
            (
                (table.seen_in(pattern, ti, e) / (PI * e.z)).max(0.0),
                (table.seen_in(pattern, te, i_from_e) / (PI * i.z)).max(0.0),
            )
        };
        let (llb, bll) = seen(&self.lobe_lobe);
        let (blb, blb_reversed) = seen(&self.body_lobe);
        let sin2 = table.aperture().sin().powi(2);
        let lbl = (sin2 * self.overlap(table, ti, te, e)).max(0.0);
        [
            body * body * s * 0.5 * (blb + blb_reversed),
            body * s * s * bll,
            body * s * s * lbl,
            body * s * s * llb,
        ]
    }

    /// `∫ ρ_i ρ_e dA` of the first reflection's landing densities from θi and θo, the second
    /// turned to the exitant azimuth: `Σₙ cos(n φo)/Nₙ μ_i,n · M⁻¹ μ_e,n` (N₀ = 2π, Nₙ = π).
    fn overlap(&self, table: &LandingTable, ti: f64, te: f64, e: Vec3) -> f64 {
        let (wi, we) = (table.weights_at(ti), table.weights_at(te));
        let interpolate = |rows: &[[f64; PATTERN_T]], w: &[f64; THETA_NODES]| {
            let mut out = [[0.0; PATTERN_T]; PATTERN_N + 1];
            for (k, &wk) in w.iter().enumerate() {
                if wk == 0.0 {
                    continue;
                }
                let node = &rows[k * (PATTERN_N + 1)..(k + 1) * (PATTERN_N + 1)];
                for (o, r) in out.iter_mut().zip(node) {
                    o.iter_mut().zip(r).for_each(|(a, b)| *a += wk * b);
                }
            }
            out
        };
        let (mu_a, dual_b) = (
            interpolate(table.pattern(), &wi),
            interpolate(&self.dual, &we),
        );
        let (mu_b, dual_a) = (
            interpolate(&self.single, &wi),
            interpolate(&self.table_dual, &we),
        );
        let se = (e.x * e.x + e.y * e.y).sqrt();
        let cphi = if se > 0.0 { e.x / se } else { 1.0 };
        let harmonics = cos_multiples::<{ PATTERN_N + 1 }>(cphi);
        (0..=PATTERN_N)
            .map(|n| {
                let norm = if n == 0 { 2.0 * PI } else { PI };
                let ab: f64 = mu_a[n].iter().zip(&dual_b[n]).map(|(a, b)| a * b).sum();
                let ba: f64 = mu_b[n].iter().zip(&dual_a[n]).map(|(a, b)| a * b).sum();
                let dot = 0.5 * (ab + ba);
                harmonics[n] / norm * dot
            })
            .sum()
    }
}

/// The incident direction in the frame where the exitant's azimuth is 0 (at azimuth −Δφ: the
/// patterns are symmetric about their plane of incidence, so the sign does not matter).
fn seen_from_exitant(i: Vec3, e: Vec3) -> Vec3 {
    let e_perp = (e.x * e.x + e.y * e.y).sqrt();
    if e_perp > 0.0 {
        let si = (1.0 - i.z * i.z).max(0.0).sqrt();
        Vec3::new(si * e.x / e_perp, si * e.y / e_perp, i.z)
    } else {
        i
    }
}

/// The patterns `(μ_LL, μ_BL)` at one θ node (module docs), rows by harmonic.
fn patterns_at(
    aperture: f64,
    theta: f64,
    alpha: f64,
    ior: f64,
    albedo: &LobeAlbedo,
    (rule, fine): &(LobeRule, LobeRule),
) -> (Patterns, Patterns, Patterns) {
    let (st, ct) = theta.sin_cos();
    let d = Vec3::new(st, 0.0, ct.max(1e-9)).normalized();
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    let per_step = PATTERN_T as f64 / aperture;
    let lobe = Lobe {
        alpha,
        ior,
        albedo,
        rule,
        rim: rim(aperture),
    };
    let mut lobe_lobe = vec![[0.0; PATTERN_T]; PATTERN_N + 1];
    let mut body_lobe = vec![[0.0; PATTERN_T]; PATTERN_N + 1];
    // the body's wall points: uniform on the cavity
    let wall = wall_grid(aperture, WALL_COS, WALL_AZIMUTHS);
    let (mut first, mut second) = (Vec::new(), Vec::new());
    for (x, m, w_entry) in entry_points(aperture, d, ENTRY_RADII, ENTRY_AZIMUTHS) {
        // L→L: the first reflection's landed rays reflected again where they land
        first.clear();
        lobe.reflect(x, m, d, &mut first);
        for &(w1, q, o) in &first {
            second.clear();
            lobe.reflect(q, (center - q).normalized(), -o, &mut second);
            for &(w2, q2, _) in &second {
                deposit(&mut lobe_lobe, per_step, center - q2, w_entry * w1 * w2);
            }
        }
        // B→L: the body's emission from x (albedo 1) irradiates the sphere uniformly, with
        // 1/(4π) of the power per unit area; the lobe reflects it where it arrives
        for &(m2, area) in &wall {
            let p2 = center - m2;
            let towards = x - p2;
            let len = towards.norm();
            if len < 1e-12 {
                continue;
            }
            second.clear();
            lobe.reflect(p2, m2, towards * (1.0 / len), &mut second);
            let w = w_entry * area / (4.0 * PI);
            for &(w2, q2, _) in &second {
                deposit(&mut body_lobe, per_step, center - q2, w * w2);
            }
        }
    }
    // L→B→L: the first reflection alone, from a finer set of entry points and normals
    let lobe = Lobe { rule: fine, ..lobe };
    let mut single = vec![[0.0; PATTERN_T]; PATTERN_N + 1];
    for (x, m, w_entry) in entry_points(aperture, d, OVERLAP_RADII, OVERLAP_AZIMUTHS) {
        first.clear();
        lobe.reflect(x, m, d, &mut first);
        for &(w1, q, _) in &first {
            deposit(&mut single, per_step, center - q, w_entry * w1);
        }
    }
    (lobe_lobe, body_lobe, single)
}

/// Points of the cavity of a pit of aperture Ψ as inward normals m (the point is `centre − m`),
/// on a product rule of `nz` Gauss–Legendre nodes in m·z ∈ [cos Ψ, 1] (area is uniform in it)
/// × `nphi` midpoints in the azimuth, with area weights (total 4π sin²(Ψ/2)).
fn wall_grid(aperture: f64, nz: usize, nphi: usize) -> Vec<(Vec3, f64)> {
    let cp = aperture.cos();
    let mut out = Vec::with_capacity(nz * nphi);
    for (x, w) in unit_rule(nz) {
        let z = cp + (1.0 - cp) * x;
        let r = (1.0 - z * z).max(0.0).sqrt();
        for k in 0..nphi {
            let phi = 2.0 * PI * (k as f64 + 0.5) / nphi as f64;
            let m = Vec3::new(r * phi.cos(), r * phi.sin(), z);
            out.push((m, (1.0 - cp) * w * 2.0 * PI / nphi as f64));
        }
    }
    out
}

/// The rule of [`uniform_landing`]: receiving wall points on a meridian, emitters `(cos, φ)` on
/// the wall, visible normals `(u₀, u₁)`.
const LANDING_POINTS: usize = 6;
const LANDING_EMITTERS: (usize, usize) = (6, 12);
const LANDING_NORMALS: (usize, usize) = (12, 8);

/// τ̄, the fraction of uniform wall irradiance (the light after a body bounce, MATH.md §2) that
/// one lobe reflection lands on the wall again, computed as a landed fraction ([`uniform_chains`]'
/// τ₁ by a finer rule: receivers on a meridian × Lambertian emitters on the wall, each of which
/// irradiates the sphere uniformly, × visible normals), so that it goes to 0 as the pit flattens
/// ([`LandingTable::intermediate`]).
pub(crate) fn uniform_landing(aperture: f64, alpha: f64, ior: f64, albedo: &LobeAlbedo) -> f64 {
    let rule = lobe_rule(LANDING_NORMALS.0, LANDING_NORMALS.1);
    let lobe = Lobe::in_pit(aperture, (alpha, ior, albedo), &rule);
    let mut first = Vec::new();
    let mut landed = 0.0;
    let irradiance =
        uniform_irradiance(aperture, LANDING_POINTS, LANDING_EMITTERS, |p, m, d, w| {
            first.clear();
            lobe.reflect(p, m, d, &mut first);
            landed += w * first.iter().map(|r| r.0).sum::<f64>();
        });
    if irradiance > 0.0 {
        landed / irradiance
    } else {
        0.0
    }
}

/// Uniform wall irradiance of a pit of aperture Ψ, sampled: `visit(p, m, d, w)` for `points`
/// receiving wall points on one meridian (the pit is symmetric about its axis; p the point, m
/// its inward normal) × Lambertian emitters on the wall (a grid of `emitters`, cosine × azimuth),
/// the light arriving along the unit d (towards the emitter) with weight w; returns Σ w. A
/// Lambertian emitter irradiates the sphere uniformly, 1/(4π) of its power per unit area.
fn uniform_irradiance(
    aperture: f64,
    points: usize,
    emitters: (usize, usize),
    mut visit: impl FnMut(Vec3, Vec3, Vec3, f64),
) -> f64 {
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    let emitters = wall_grid(aperture, emitters.0, emitters.1);
    let mut irradiance = 0.0;
    for (m, w_point) in wall_grid(aperture, points, 1) {
        let p = center - m;
        for &(m_emitter, area) in &emitters {
            let towards = (center - m_emitter) - p;
            let len = towards.norm();
            if len < 1e-9 {
                continue;
            }
            let w = w_point * area / (4.0 * PI);
            irradiance += w;
            visit(p, m, towards * (1.0 / len), w);
        }
    }
    irradiance
}

/// Chains of consecutive lobe reflections of uniform wall irradiance (the light after a body
/// bounce, MATH.md §2) in a pit of aperture Ψ: `[τ₁, τ₂]`, τₘ the fraction of it that m
/// reflections land on the wall again (τ₁ is the closures' τ̄, [`LandingTable::intermediate`],
/// which they keep for every reflection: τₘ = τ̄ᵐ). The light that keeps landing creeps along the
/// wall at grazing incidence, where F is large: in a hemisphere with α = 0.05, τ₂ is 2.8 τ̄² (a
/// Monte Carlo: 2.8 τ̄², and τ₃ 10 τ̄³). By the pit's rotational symmetry the receiving wall
/// points lie on one meridian (area weights, CHAIN_POINTS in the cosine); the light arrives from
/// Lambertian emitters on the wall (CHAIN_EMITTERS), each of which irradiates the sphere
/// uniformly; each reflection by CHAIN_NORMALS visible normals.
fn uniform_chains(aperture: f64, alpha: f64, ior: f64, albedo: &LobeAlbedo) -> [f64; 2] {
    let rule = lobe_rule(CHAIN_NORMALS.0, CHAIN_NORMALS.1);
    let lobe = Lobe::in_pit(aperture, (alpha, ior, albedo), &rule);
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    let (mut first, mut second) = (Vec::new(), Vec::new());
    let mut landed = [0.0; 2];
    let irradiance = uniform_irradiance(aperture, CHAIN_POINTS, CHAIN_EMITTERS, |p, m, d, w| {
        first.clear();
        lobe.reflect(p, m, d, &mut first);
        for &(w1, q1, o1) in &first {
            landed[0] += w * w1;
            second.clear();
            lobe.reflect(q1, (center - q1).normalized(), -o1, &mut second);
            landed[1] += w * w1 * second.iter().map(|r| r.0).sum::<f64>();
        }
    });
    if irradiance > 0.0 {
        landed.map(|l| l / irradiance)
    } else {
        [0.0; 2]
    }
}

/// The weight of the rays' L→L→L against the closure's at roughness α: 0 up to TRIPLE_SHARP,
/// 1 from TRIPLE_RESOLVED, a cubic smoothstep between (continuous with its derivative in α).
pub(crate) fn triple_weight(alpha: f64) -> f64 {
    let t = ((alpha - TRIPLE_SHARP) / (TRIPLE_RESOLVED - TRIPLE_SHARP)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// L→L→L from the source's end (MATH.md §8, "The three-bounce words"), per unit s³, sr⁻¹: the
/// rays of two lobe reflections of the light entering from `i` (at azimuth 0; the entry points
/// over half the orifice, by the symmetry about the plane of incidence), each met at its landing
/// point q by the third lobe towards `e` and towards e's mirror image in that plane (averaged),
/// where q sees them: `Σ P f_lobe(m_q; −o, e) (m_q·e) [e visible from q] / cos θo` with P the
/// ray's power per unit entering power (the landed irradiance of a ray times the lobe's BRDF is
/// the radiance it reflects).
fn forward_lobe_lobe_lobe(
    aperture: f64,
    (wall, albedo, rule): (&Wall, &LobeAlbedo, &PolarRule),
    i: Vec3,
    e: Vec3,
) -> f64 {
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    // off the plane of incidence the half-orifice rule needs e's mirror image as well
    let views = [e, Vec3::new(e.x, -e.y, e.z)];
    let n_views = if e.y == 0.0 { 1 } else { 2 };
    let (mut first, mut second) = (Vec::new(), Vec::new());
    let mut total = 0.0;
    for (x, m, w_entry) in entry_points(aperture, i, TRIPLE_RADII, TRIPLE_AZIMUTHS) {
        first.clear();
        let lobe = (wall, albedo, rim(aperture));
        rule.reflect(lobe, x, m, i, &mut first);
        for &(w1, q, o) in &first {
            second.clear();
            rule.reflect(lobe, q, (center - q).normalized(), -o, &mut second);
            for &(w2, q2, o2) in &second {
                let m2 = (center - q2).normalized();
                for &v in &views[..n_views] {
                    let cv = m2.dot(v);
                    // e is seen from q2 if the chord along e leaves through the orifice
                    if cv > 0.0 && q2.z + 2.0 * cv * v.z >= 0.0 {
                        total += w_entry * w1 * w2 * wall.lobe(m2, -o2, v) * cv;
                    }
                }
            }
        }
    }
    total / (n_views as f64 * e.z)
}

/// A product rule of wall-frame microfacet normals about the wall normal for one roughness:
/// per node of the warped polar angle q (`tan θ = α tan q`, GGX's `D dω = sin q cos q / π dq dφ`)
/// `(cos θ, sin θ, weight)`, and the azimuths' `(cos φ, sin φ)` (midpoints, equal weights).
#[derive(Clone, Debug)]
struct PolarRule {
    alpha: f64,
    polar: Vec<(f64, f64, f64)>,
    azimuths: Vec<(f64, f64)>,
}

impl PolarRule {
    fn new(alpha: f64, nq: usize, nphi: usize) -> PolarRule {
        let polar = unit_rule(nq)
            .into_iter()
            .map(|(x, w)| {
                let q = 0.5 * PI * x;
                let (sq, cq) = q.sin_cos();
                let norm = (cq * cq + alpha * alpha * sq * sq).sqrt();
                // the density's measure sin q cos q / π dq, with the azimuths' 2π/n folded in
                let weight = 0.5 * PI * w * sq * cq / PI * 2.0 * PI / nphi as f64;
                (cq / norm, alpha * sq / norm, weight)
            })
            .collect();
        let azimuths = (0..nphi)
            .map(|k| {
                let phi = 2.0 * PI * (k as f64 + 0.5) / nphi as f64;
                (phi.cos(), phi.sin())
            })
            .collect();
        PolarRule {
            alpha,
            polar,
            azimuths,
        }
    }

    /// The lobe's reflection at `x` (inward unit normal m) of light arriving from the unit `d`
    /// (m·d > 0), as [`Lobe::reflect`] but by this rule: each normal h carries
    /// `F(d·h) G1(m·d) G1(m·o) (d·h)/(m·d)` of its weight (the reflected power per unit incident
    /// power), scaled so that the rule's total is the directional albedo `A(m·d)`; `rim` the pit's
    /// landing ramp ([`rim`]).
    fn reflect(
        &self,
        (wall, albedo, rim): (&Wall, &LobeAlbedo, f64),
        x: Vec3,
        m: Vec3,
        d: Vec3,
        out: &mut Vec<(f64, Vec3, Vec3)>,
    ) {
        let cos_in = m.dot(d);
        if cos_in <= 0.0 {
            return;
        }
        let (b, c) = m.orthonormal_pair();
        let (alpha, ior) = (self.alpha, wall.ior());
        let g_in = smith_g1(cos_in, alpha) / cos_in;
        let start = out.len();
        let mut total = 0.0;
        for &(ct, st, w) in &self.polar {
            for &(cphi, sphi) in &self.azimuths {
                let h = m * ct + (b * cphi + c * sphi) * st;
                let Some((dh, o, co)) = facet_reflection(h, m, d) else {
                    continue;
                };
                let g = w * fresnel_dielectric(dh, ior) * g_in * smith_g1(co, alpha) * dh;
                total += g;
                push_landed(out, (x, o, co), g, rim);
            }
        }
        scale_to_albedo(&mut out[start..], total, albedo, cos_in);
    }
}

/// The lit cavity points `(x, inward normal m, weight)` where light entering the orifice of a pit
/// of aperture Ψ from the unit direction `d` first meets the wall, from a product rule of
/// `radii` × `azimuths` entry points (Gauss–Legendre in r²/sin²Ψ and in the azimuth over
/// [0, π]); the weights sum to 1 (per unit entering power).
fn entry_points(aperture: f64, d: Vec3, radii: usize, azimuths: usize) -> Vec<(Vec3, Vec3, f64)> {
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    let mut points = Vec::with_capacity(radii * azimuths);
    for (t, wt) in unit_rule(radii) {
        let r = aperture.sin() * t.sqrt();
        for (a, wa) in unit_rule(azimuths) {
            let (sa, ca) = (PI * a).sin_cos();
            let x = sphere_exit(Vec3::new(r * ca, r * sa, 0.0), -d, center);
            let m = (center - x).normalized();
            if m.dot(d) > 0.0 {
                points.push((x, m, wt * wa));
            }
        }
    }
    points
}

/// The Gram matrix `M_jk = ∫ τ_j τ_k sin t dt` over t ∈ [0, Ψ] of the landing pattern's tents τ
/// in the colatitude (linear between the step midpoints, constant beyond the outer ones), which
/// is tridiagonal: its diagonal and its first off-diagonal.
struct TentGram {
    diagonal: [f64; PATTERN_T],
    off: [f64; PATTERN_T],
}

impl TentGram {
    fn new(aperture: f64) -> TentGram {
        let step = aperture / PATTERN_T as f64;
        let mid = |j: usize| (j as f64 + 0.5) * step;
        let rule = unit_rule(8);
        let integral = |a: f64, b: f64, f: &dyn Fn(f64) -> f64| -> f64 {
            rule.iter()
                .map(|&(x, w)| {
                    let t = a + (b - a) * x;
                    (b - a) * w * f(t) * t.sin()
                })
                .sum()
        };
        let (mut diagonal, mut off) = ([0.0; PATTERN_T], [0.0; PATTERN_T]);
        // the flat ends
        diagonal[0] += integral(0.0, mid(0), &|_| 1.0);
        diagonal[PATTERN_T - 1] += integral(mid(PATTERN_T - 1), aperture, &|_| 1.0);
        // between midpoints j and j + 1: τ_j = 1 − u, τ_{j+1} = u
        for j in 0..PATTERN_T - 1 {
            let (a, b) = (mid(j), mid(j + 1));
            let u = |t: f64| (t - a) / (b - a);
            diagonal[j] += integral(a, b, &|t| (1.0 - u(t)).powi(2));
            diagonal[j + 1] += integral(a, b, &|t| u(t).powi(2));
            off[j] += integral(a, b, &|t| u(t) * (1.0 - u(t)));
        }
        TentGram { diagonal, off }
    }

    /// `M⁻¹ y` (the Thomas algorithm; M is symmetric positive definite and diagonally dominant).
    fn solve(&self, y: &[f64; PATTERN_T]) -> [f64; PATTERN_T] {
        let n = PATTERN_T;
        let (mut c, mut x) = ([0.0; PATTERN_T], [0.0; PATTERN_T]);
        c[0] = self.off[0] / self.diagonal[0];
        x[0] = y[0] / self.diagonal[0];
        for j in 1..n {
            let den = self.diagonal[j] - self.off[j - 1] * c[j - 1];
            c[j] = self.off[j] / den;
            x[j] = (y[j] - self.off[j - 1] * x[j - 1]) / den;
        }
        for j in (0..n - 1).rev() {
            x[j] -= c[j] * x[j + 1];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::glossy::sample_visible_normal;
    use rand::{Rng, SeedableRng};
    use std::f64::consts::FRAC_PI_2;

    /// One lobe reflection (η 1.5) on the wall of inward normal `m` of light from the unit `from`,
    /// by a visible normal sampled from `rng`: `(weight F G1, reflected direction)`.
    fn sampled_reflection(
        m: Vec3,
        from: Vec3,
        alpha: f64,
        rng: &mut rand_pcg::Pcg64Mcg,
    ) -> (f64, Vec3) {
        let (b, c) = m.orthonormal_pair();
        let local = Vec3::new(from.dot(b), from.dot(c), from.dot(m));
        let hl = sample_visible_normal(local, alpha, [rng.random(), rng.random()]);
        let h = b * hl.x + c * hl.y + m * hl.z;
        let o = h * (2.0 * from.dot(h)) - from;
        let w = fresnel_dielectric(from.dot(h), 1.5) * smith_g1(m.dot(o), alpha);
        (w, o)
    }

    /// The patterns' total masses, the fractions of the entering power that two lobe reflections
    /// land (μ_LL) and that a body bounce (albedo 1) and then a lobe reflection land (μ_BL),
    /// against a Monte Carlo of those rays written here: uniform entry points, visible normals
    /// sampled with the weight F G1 (the reflected fraction's estimator), the body's
    /// cosine-weighted emission, the rim a sharp step (the rules' ramp of half-width RIM is a
    /// second-order difference). `(mean, standard error)` per pattern.
    fn monte_carlo(psi: f64, alpha: f64, theta: f64, n: usize) -> [(f64, f64); 2] {
        let (sp, cp) = psi.sin_cos();
        let center = Vec3::new(0.0, 0.0, cp);
        let d = Vec3::new(theta.sin(), 0.0, theta.cos());
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
        // the next sphere point along w from x on the unit sphere about the centre
        let chord = |x: Vec3, w: Vec3| x + w * (2.0 * (center - x).dot(w));
        let lobe = |x: Vec3, from: Vec3, rng: &mut rand_pcg::Pcg64Mcg| {
            sampled_reflection(center - x, from, alpha, rng)
        };
        let (mut sums, mut squares) = ([0.0; 2], [0.0; 2]);
        for _ in 0..n {
            let (r, ph) = (
                sp * rng.random::<f64>().sqrt(),
                2.0 * PI * rng.random::<f64>(),
            );
            let p = Vec3::new(r * ph.cos(), r * ph.sin(), 0.0);
            // the far intersection of p − t d with the sphere
            let q = p - center;
            let t = q.dot(d) + (q.dot(d).powi(2) - q.dot(q) + 1.0).sqrt();
            let x = p - d * t;
            // L→L
            let (w1, o1) = lobe(x, d, &mut rng);
            let x2 = chord(x, o1);
            let mut ll = 0.0;
            if w1 > 0.0 && x2.z < 0.0 {
                let (w2, o2) = lobe(x2, -o1, &mut rng);
                if w2 > 0.0 && chord(x2, o2).z < 0.0 {
                    ll = w1 * w2;
                }
            }
            // B→L: a cosine-weighted direction about the wall normal at x
            let m = center - x;
            let (b, c) = m.orthonormal_pair();
            let (u, v) = (rng.random::<f64>(), 2.0 * PI * rng.random::<f64>());
            let w = b * (u.sqrt() * v.cos()) + c * (u.sqrt() * v.sin()) + m * (1.0 - u).sqrt();
            let p2 = chord(x, w);
            let mut bl = 0.0;
            if p2.z < 0.0 {
                let (w2, o2) = lobe(p2, -w, &mut rng);
                if w2 > 0.0 && chord(p2, o2).z < 0.0 {
                    bl = w2;
                }
            }
            for (k, v) in [ll, bl].into_iter().enumerate() {
                sums[k] += v;
                squares[k] += v * v;
            }
        }
        std::array::from_fn(|k| {
            let mean = sums[k] / n as f64;
            (
                mean,
                ((squares[k] / n as f64 - mean * mean) / n as f64).sqrt(),
            )
        })
    }

    /// [`uniform_chains`]' `[τ₁, τ₂]` by a Monte Carlo written here: uniform points on the
    /// cavity, light arriving cosine-weighted from the wall (directions through the orifice
    /// count in neither the irradiance nor the landed light), visible normals sampled with the
    /// weight F G1, a sharp rim. `(mean, standard error)` each.
    fn chains_monte_carlo(psi: f64, alpha: f64, n: usize) -> [(f64, f64); 2] {
        let cp = psi.cos();
        let center = Vec3::new(0.0, 0.0, cp);
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
        let chord = |x: Vec3, w: Vec3| x + w * (2.0 * (center - x).dot(w));
        let (mut sums, mut squares, mut lit) = ([0.0; 2], [0.0; 2], 0usize);
        for _ in 0..n {
            // uniform on the cap: m·z uniform in [cos Ψ, 1]
            let z = cp + (1.0 - cp) * rng.random::<f64>();
            let ph = 2.0 * PI * rng.random::<f64>();
            let r = (1.0 - z * z).max(0.0).sqrt();
            let m = Vec3::new(r * ph.cos(), r * ph.sin(), z);
            let mut x = center - m;
            let (b, c) = m.orthonormal_pair();
            let (u, v) = (rng.random::<f64>(), 2.0 * PI * rng.random::<f64>());
            let (su, cu) = (u.sqrt(), (1.0 - u).sqrt());
            let mut from = b * (su * v.cos()) + c * (su * v.sin()) + m * cu;
            if chord(x, from).z >= 0.0 {
                continue; // the orifice: no wall irradiance from there
            }
            lit += 1;
            let mut w = 1.0;
            let mut landed = [0.0; 2];
            for slot in landed.iter_mut() {
                let m = center - x;
                let (g, o) = sampled_reflection(m, from, alpha, &mut rng);
                w *= g;
                let next = chord(x, o);
                if w <= 0.0 || m.dot(o) <= 0.0 || next.z >= 0.0 {
                    break;
                }
                *slot = w;
                (x, from) = (next, -o);
            }
            for (k, v) in landed.into_iter().enumerate() {
                sums[k] += v;
                squares[k] += v * v;
            }
        }
        let n = lit as f64;
        std::array::from_fn(|k| {
            let mean = sums[k] / n;
            (mean, ((squares[k] / n - mean * mean) / n).sqrt())
        })
    }

    /// The closed form `Q/(4π² h²)` of τ̄ in a pit deep enough for it (MATH.md §8: all the light
    /// of uniform wall radiance minus what comes from or leaves through the orifice, from the
    /// table's T and ⟨A⟩_lit and the lobe's Ā; its terms cancel in shallow pits).
    fn closed_form_tau(psi: f64, table: &LandingTable, lobe: &LobeAlbedo) -> f64 {
        let (h, sin2) = ((0.5 * psi).sin().powi(2), psi.sin().powi(2));
        let n = 400;
        let integral: f64 = (0..n)
            .map(|k| {
                let t = FRAC_PI_2 * (k as f64 + 0.5) / n as f64;
                let g = table.reflected(t) + table.landing(t);
                FRAC_PI_2 / n as f64 * t.cos() * t.sin() * g
            })
            .sum();
        let q = 4.0 * PI * PI * h * lobe.hemispherical() - 2.0 * PI * PI * sin2 * integral;
        q / (4.0 * PI * PI * h * h)
    }

    /// The chains' τ₁ and τ₂ against the Monte Carlo, and the table's τ̄ (a finer rule of the
    /// same landed fraction) and τ₁ against the closed form (MATH.md §8). Measured: τ₁ within
    /// 1–6 % of the Monte Carlo (1–4 % of the closed form), τ₂ within 2.6–4.3 % of it; the
    /// closures' τ̄² is 1.07×, 1.17× and 2.8× too low.
    #[test]
    fn uniform_chains_match_a_monte_carlo_and_the_closed_form() {
        for &(psi, alpha) in &[(90f64, 0.05), (60.0, 0.3), (30.0, 0.1)] {
            let psi = psi.to_radians();
            let lobe = LobeAlbedo::new(alpha, 1.5);
            let table = LandingTable::new(psi, alpha, 1.5, &lobe);
            let (tau, closed) = (table.intermediate(), closed_form_tau(psi, &table, &lobe));
            let [t1, t2] = uniform_chains(psi, alpha, 1.5, &lobe);
            let [(m1, se1), (m2, se2)] = chains_monte_carlo(psi, alpha, 400_000);
            for (name, v) in [("τ₁", t1), ("τ̄", tau)] {
                assert!(
                    (v - closed).abs() < 0.06 * closed,
                    "Ψ {psi}, α {alpha}: {name} {v} vs the closed form {closed}"
                );
            }
            assert!(
                (t1 - m1).abs() < 4.0 * se1 + 0.06 * m1,
                "τ₁ {t1} vs {m1} ± {se1}"
            );
            assert!(
                (t2 - m2).abs() < 4.0 * se2 + 0.06 * m2,
                "τ₂ {t2} vs {m2} ± {se2}"
            );
            // the sharp lobe in the hemisphere: the chains that creep along the wall
            let low = if alpha < 0.1 { 2.0 } else { 1.0 };
            assert!(
                m2 > low * tau * tau,
                "the closure's τ̄² {} vs {m2}",
                tau * tau
            );
        }
    }

    #[test]
    fn pattern_masses_match_a_monte_carlo_of_their_rays() {
        for &(psi, alpha) in &[(90f64, 0.4), (60.0, 0.15), (45.0, 0.6)] {
            let psi = psi.to_radians();
            let lobe = LobeAlbedo::new(alpha, 1.5);
            let table = LandingTable::new(psi, alpha, 1.5, &lobe);
            let three = ThreeBounce::new(&table, alpha, 1.5, &lobe);
            for k in [2, 7] {
                let theta = table.thetas()[k];
                let mass =
                    |rows: &[[f64; PATTERN_T]]| -> f64 { rows[k * (PATTERN_N + 1)].iter().sum() };
                let got = [mass(&three.lobe_lobe), mass(&three.body_lobe)];
                let want = monte_carlo(psi, alpha, theta, 1_000_000);
                // the rules' measured errors: μ_BL within 1.1 %, μ_LL within 7 % (at θ = 77°,
                // where the lit cap is a sliver and both reflections graze)
                for (name, tol, (g, (m, se))) in [("LL", 8e-2), ("BL", 2.5e-2)]
                    .iter()
                    .zip(got.iter().zip(want))
                    .map(|((n, t), v)| (n, t, v))
                {
                    assert!(se < 2e-2 * m, "{name}: the test's noise {se:e} of {m:e}");
                    assert!(
                        (g - m).abs() < 4.0 * se + tol * m,
                        "{name} Ψ {psi} α {alpha} θ {theta}: rules {g:e}, Monte Carlo {m:e} ± {se:e}"
                    );
                }
            }
        }
    }

    /// The Gram matrix against the sphere's area: the tents are a partition of unity, so
    /// `Σ_jk M_jk = ∫₀^Ψ sin t dt = 1 − cos Ψ`, and `M⁻¹ (M 1) = 1`.
    #[test]
    fn tent_gram_is_the_cap_area_and_inverts() {
        for psi in [0.3f64, 1.0, PI / 2.0] {
            let g = TentGram::new(psi);
            let total: f64 =
                g.diagonal.iter().sum::<f64>() + 2.0 * g.off[..PATTERN_T - 1].iter().sum::<f64>();
            assert!((total - (1.0 - psi.cos())).abs() < 1e-13, "{total}");
            let y: [f64; PATTERN_T] = std::array::from_fn(|j| {
                g.diagonal[j]
                    + if j > 0 { g.off[j - 1] } else { 0.0 }
                    + if j + 1 < PATTERN_T { g.off[j] } else { 0.0 }
            });
            let x = g.solve(&y);
            assert!(x.iter().all(|v| (v - 1.0).abs() < 1e-11), "{x:?}");
        }
    }
}

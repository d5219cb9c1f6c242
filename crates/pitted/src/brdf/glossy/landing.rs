//! Where the lobe's first reflection goes: the fraction of the light a glossy pit's walls reflect
//! by their lobe at the first bounce that lands on the wall again rather than leaving through the
//! orifice (MATH.md §8, "landing closure").
//!
//! For light entering from a direction at polar angle θ the lobe's reflected power, per unit of
//! the power entering the orifice, is `⟨A⟩_lit(θ) = ⟨F(d·h) G1(o)⟩` over the entry points (uniform
//! on the orifice disc, so that the first hit x is distributed as the irradiance m·d on the lit
//! cavity) and over the lobe (GGX visible normals h, o = reflect(d, h)); the part of it that lands
//! on the wall is `T(θ) = ⟨F(d·h) G1(o) [o meets the cavity]⟩`. By the lobe's reciprocity the same
//! `T(θ)` is the lobe's response, towards e at θ = θo, to light coming uniformly from every wall
//! direction (MATH.md §8). Both are computed by a fixed product rule (Gauss–Legendre in the radius²
//! and azimuth of the entry point and in the first visible-normal coordinate, midpoint in its
//! periodic second coordinate) at Chebyshev nodes in θ and interpolated between them
//! (barycentric); the landing test is a linear ramp of half-width [`rim`] in the height of the
//! point where the reflected ray meets the sphere, so that the table is continuous in Ψ and α
//! (finite differences in fits stay clean). The same rays deposit their landed weight in a
//! landing pattern (tents in the colatitude of the landing point's normal × cosine harmonics of its
//! azimuth), which [`LandingTable::seen`] meets with what a viewer sees of each wall point: the
//! one-body-bounce words of the patterned closure (MATH.md §8).

use super::multiple::LobeAlbedo;
use super::single::frame;
use super::wall::{fresnel_dielectric, VisibleNormals};
use crate::geometry::{sphere_exit, Vec3};
use crate::quadrature::gauss_legendre;
use crate::Direction;
use std::f64::consts::PI;

/// Chebyshev nodes in θ ∈ [0, π/2].
pub(super) const THETA_NODES: usize = 10;
/// Entry points: Gauss–Legendre nodes in r²/sin²Ψ and in the azimuth over [0, π] (the plane of
/// incidence is a plane of symmetry).
const RADIUS_NODES: usize = 6;
const AZIMUTH_NODES: usize = 8;
/// Visible-normal coordinates: Gauss–Legendre in u₀, midpoint in the periodic u₁.
const U0_NODES: usize = 16;
const U1_NODES: usize = 16;
/// Half-width of the landing ramp in units of the pit's depth `1 − cos Ψ` ([`rim`]), on the height
/// of the reflected ray's next sphere point (0 is the orifice plane): light counts as landing with
/// weight `clamp(1/2 − z/(2 rim), 0, 1)`. Symmetric, so its bias is second order in RIM.
pub(crate) const RIM: f64 = 0.01;

/// The landing ramp's half-width for a pit of aperture `aperture` (radians), in units of the
/// sphere's radius: [`RIM`] times the depth `1 − cos Ψ = 2 sin²(Ψ/2)`. A ramp of fixed width
/// counted rays that leave a shallow pit within a few degrees of the orifice plane as half landed
/// (Ψ 0.01 rad, α 0.05, 80° → 80°: the multiple part 70× the path tracer's, +4.2e-3 of the BRDF,
/// and the landing fraction not vanishing as Ψ → 0); in units of the depth the ramp is the same
/// fraction of every pit.
pub(crate) fn rim(aperture: f64) -> f64 {
    // at least the smallest normal number: where sin²(Ψ/2) underflows (Ψ < 1e-154) a zero width
    // would make the ramp 0/0 for a ray exactly in the plane
    (2.0 * RIM * (0.5 * aperture).sin().powi(2)).max(f64::MIN_POSITIVE)
}
/// The landing pattern's resolution: tent functions at midpoints of PATTERN_T equal steps of the
/// colatitude t ∈ [0, Ψ] of the landing point's normal, cosine harmonics 0..=PATTERN_N of its
/// azimuth about the plane of incidence.
pub(super) const PATTERN_T: usize = 24;
pub(super) const PATTERN_N: usize = 16;

/// `T(θ)` and `⟨A⟩_lit(θ)` of one pit (aperture Ψ, roughness α, index η) at Chebyshev nodes in θ,
/// with the intermediate-bounce landing factor τ̄ and the moments of where the landed light lies
/// ([`LandingTable::seen`]) (module docs): the fits' resolution, [`LandingGrid`] at PATTERN_T
/// tents, PATTERN_N + 1 harmonics and THETA_NODES nodes in θ, RADIUS_NODES × AZIMUTH_NODES entry
/// points.
pub type LandingTable = LandingGrid<PATTERN_T, { PATTERN_N + 1 }, THETA_NODES>;

/// The default model's finer table for the one-body-bounce words, where a sharp lobe's landing
/// pattern in a deep pit or a lobe near the wall's horizon needs it (Ψ 90°, 80° → 80°, 150°:
/// [`LandingTable::seen`] 5 % low at α 0.05, 3 % high at α 0.2; this one within 0.9 % at θ ≤ 80°,
/// MATH.md §8): 32 tents, 25 harmonics, 16 θ nodes, 12 × 16 entry points, 32 × 32 visible
/// normals (~85 ms per pit on one thread, ~40× the fits' table).
pub(super) type FineLanding = LandingGrid<32, 25, 16>;

/// A landing table ([`LandingTable`]) at the resolution of its landing pattern: `T` tents in the
/// colatitude of the landing point's normal, the cosine harmonics 0..`H` of its azimuth, `K`
/// Chebyshev nodes in θ.
#[derive(Clone, Debug)]
pub struct LandingGrid<const T: usize, const H: usize, const K: usize> {
    thetas: Vec<f64>,
    landing: Vec<f64>,
    lit: Vec<f64>,
    intermediate: f64,
    aperture: f64,
    /// Per θ node, the landing irradiance's moments `Σ w hat_j(t) cos(n φ)`, by harmonic: row n
    /// of node k is `pattern[k (PATTERN_N + 1) + n]`, over the tents j (the layout of
    /// [`visible_harmonics`], so that [`LandingTable::seen`]'s loops run along j).
    pattern: Vec<[f64; T]>,
    /// `(sin t_j, cos t_j)` of the pattern's step midpoints t_j (for [`visible_harmonics`]).
    circles: [(f64, f64); T],
    /// The barycentric weights `(−1)ᵏ sin((k + 1/2)π/n)` of the θ nodes.
    node_weights: [f64; K],
}

impl LandingTable {
    /// The table for aperture `aperture` ∈ (0, π/2] (radians) and the lobe whose directional albedo
    /// is `lobe` (its roughness `alpha` ∈ [0, 1], 0: the mirror, and index `ior` > 1).
    pub fn new(aperture: f64, alpha: f64, ior: f64, lobe: &LobeAlbedo) -> LandingTable {
        let rules = Rules::<NORMALS>::new(U0_NODES);
        let entries = EntryPoints::new((RADIUS_NODES, AZIMUTH_NODES));
        LandingGrid::with_rule(aperture, (alpha, ior, lobe), &rules, &entries, true)
    }
}

impl FineLanding {
    /// The finer table ([`FineLanding`]) for aperture `aperture` (radians) and the lobe of
    /// roughness `alpha`, index `ior` and directional albedo `lobe`, its θ nodes in parallel if
    /// `parallel` (not where a rayon pool thread builds it under a lock: see `ThreeBounce::new`).
    pub(super) fn new(
        aperture: f64,
        alpha: f64,
        ior: f64,
        lobe: &LobeAlbedo,
        parallel: bool,
    ) -> FineLanding {
        let rules = Rules::<1024>::new(32);
        let entries = EntryPoints::new((12, 16));
        LandingGrid::with_rule(aperture, (alpha, ior, lobe), &rules, &entries, parallel)
    }
}

impl<const T: usize, const H: usize, const K: usize> LandingGrid<T, H, K> {
    /// The table at this resolution by the rule of visible normals `rules` and entry points
    /// `points` for the lobe `(α, η, its directional albedo)`, its θ nodes in parallel if
    /// `parallel`.
    fn with_rule<const M: usize>(
        aperture: f64,
        (alpha, ior, lobe): (f64, f64, &LobeAlbedo),
        rules: &Rules<M>,
        points: &EntryPoints,
        parallel: bool,
    ) -> LandingGrid<T, H, K> {
        let n = K;
        let thetas: Vec<f64> = (0..n)
            .map(|k| FRAC_PI_4 * (1.0 - (PI * (k as f64 + 0.5) / n as f64).cos()))
            .collect();
        // the θ nodes are independent: in parallel where the fits build one table at a time
        let node = |&t: &f64| {
            let mut rows = vec![[0.0; H]; T];
            let (l, a) =
                first_bounce::<T, H, M>(aperture, alpha, ior, t, rules, points, lobe, &mut rows);
            (l, a, rows)
        };
        #[cfg(feature = "parallel")]
        let nodes: Vec<(f64, f64, Vec<[f64; H]>)> = if parallel {
            use rayon::prelude::*;
            thetas.par_iter().map(node).collect()
        } else {
            thetas.iter().map(node).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let nodes: Vec<(f64, f64, Vec<[f64; H]>)> = {
            let _ = parallel;
            thetas.iter().map(node).collect()
        };
        let mut landing = Vec::with_capacity(n);
        let mut lit = Vec::with_capacity(n);
        let mut pattern = Vec::with_capacity(n * H);
        for (l, a, rows) in nodes {
            landing.push(l);
            lit.push(a);
            pattern.extend((0..H).map(|h| std::array::from_fn(|j| rows[j][h])));
        }
        let mut circles = [(0.0, 0.0); T];
        for (j, c) in circles.iter_mut().enumerate() {
            *c = (aperture * (j as f64 + 0.5) / T as f64).sin_cos();
        }
        let mut node_weights = [0.0; K];
        for (k, w) in node_weights.iter_mut().enumerate() {
            let ang = PI * (k as f64 + 0.5) / n as f64;
            *w = if k % 2 == 0 { 1.0 } else { -1.0 } * ang.sin();
        }
        let mut table = LandingGrid {
            node_weights,
            thetas,
            landing,
            lit,
            intermediate: 0.0,
            aperture,
            pattern,
            circles,
        };
        table.intermediate = super::three_bounce::uniform_landing(aperture, alpha, ior, lobe);
        table
    }

    /// `T(θ)`: the fraction of the power entering at polar angle θ (radians) that the lobe's first
    /// reflection lands on the wall (without the weight s).
    pub fn landing(&self, theta: f64) -> f64 {
        // the interpolant can dip a little below 0 where T is ~1e-4 (shallow pits, sharp lobes)
        barycentric(&self.thetas, &self.node_weights, &self.landing, theta).max(0.0)
    }

    /// `⟨A⟩_lit(θ)`: the lobe's first reflection in all, per unit entering power (without s).
    pub fn reflected(&self, theta: f64) -> f64 {
        // as for T: at the horizon (θ = 90°, past the last node) the interpolant of a sharp
        // lobe's ⟨A⟩_lit can dip to −1e-16, which made the closure's pure-lobe words negative
        barycentric(&self.thetas, &self.node_weights, &self.lit, theta).max(0.0)
    }

    /// τ̄: the fraction of uniform wall irradiance (arriving from every wall direction alike) that
    /// the lobe lands on the wall again (without s), computed as a landed fraction of receivers ×
    /// wall emitters × visible normals (MATH.md §8; `Q/(4π² h²)` cancels to rounding in shallow pits).
    pub fn intermediate(&self) -> f64 {
        self.intermediate
    }

    /// `⟨F G1 [lands] V_o(p)⟩`: the lobe's first reflection of light entering at polar angle
    /// `theta` (radians, azimuth 0), landed at wall points p and weighted there by
    /// `V_o(p) = (m_p·o) [p visible from o]` for the unit direction `o` (in the frame where the
    /// source's azimuth is 0), per unit entering power and without the weight s. For uniform
    /// landing it would be `T(θ) sin²Ψ cos θo / (4 h)` (the visible cavity projects onto the
    /// orifice). The landing pattern's moments (tents in colatitude × cosine harmonics of the
    /// azimuth) meet the analytic harmonics of `V_o` on each circle of colatitude, where the
    /// visible part is the arc `m·u_o ≥ −cos Ψ`, `u_o = 2 (n·o) o − n` (MATH.md §2), and
    /// `m·o = cos t cos θo + sin t sin θo cos(φ − φo)` on it (MATH.md §8).
    pub fn seen(&self, theta: f64, o: Vec3) -> f64 {
        self.seen_in(&self.pattern, theta, o)
    }

    /// [`LandingTable::seen`] for another landing pattern with this table's θ nodes and layout
    /// (rows by harmonic, PATTERN_N + 1 per node): `∫ V_o dμ(θ)` with μ(θ) the pattern's
    /// interpolant at `theta` (radians) and `o` in the frame where the source's azimuth is 0.
    pub(super) fn seen_in(&self, pattern: &[[f64; T]], theta: f64, o: Vec3) -> f64 {
        let weights: [f64; K] = barycentric_weights(&self.thetas, &self.node_weights, theta);
        let v: [[f64; T]; H] = visible_harmonics(self.aperture, &self.circles, o);
        // the inner product with each node's pattern (linear in the pattern, so the interpolant's
        // is the same combination of them): dot products with eight partial sums, loads only
        let v = v.as_flattened();
        let mut total = 0.0;
        for (k, &wk) in weights.iter().enumerate() {
            if wk == 0.0 {
                continue;
            }
            let node = pattern[k * H..(k + 1) * H].as_flattened();
            let mut acc = [0.0; 8];
            let (nodes, views) = (node.chunks_exact(8), v.chunks_exact(8));
            let rest: f64 = nodes
                .remainder()
                .iter()
                .zip(views.remainder())
                .map(|(x, y)| x * y)
                .sum();
            for (a, b) in nodes.zip(views) {
                for ((s, x), y) in acc.iter_mut().zip(a).zip(b) {
                    *s += x * y;
                }
            }
            total += wk * (acc.iter().sum::<f64>() + rest);
        }
        total
    }

    /// The θ nodes (radians) at which the table is computed.
    pub(super) fn thetas(&self) -> &[f64] {
        &self.thetas
    }

    /// The weights of the table's interpolant at `theta` (radians): a tabulated quantity's value
    /// there is `Σ wₖ yₖ` over its values yₖ at the θ nodes.
    pub(super) fn weights_at(&self, theta: f64) -> [f64; K] {
        barycentric_weights(&self.thetas, &self.node_weights, theta)
    }

    /// The landing pattern of the lobe's first reflection: per θ node, its moments by harmonic
    /// (row n of node k is `[k (PATTERN_N + 1) + n]`, over the tents j), per unit entering power.
    pub(super) fn pattern(&self) -> &[[f64; T]] {
        &self.pattern
    }

    /// The pit's aperture Ψ, radians.
    pub(super) fn aperture(&self) -> f64 {
        self.aperture
    }

    /// The patterned closure's correction of the hybrid closure for one pit of this table's
    /// aperture, per unit of `b s` (b = (1 − s)ρ the body's albedo, s the specular weight), sr⁻¹:
    /// the exact one-body-bounce words L→B→e and B→L→e less what the landing closure puts in them
    /// (MATH.md §8). The pit's patterned interreflection is the hybrid one plus `b s` times this;
    /// symmetric in the two directions; 0 for a flat pit or a direction at or below the horizon.
    pub fn one_body_bounce_correction(&self, incident: &Direction, exitant: &Direction) -> f64 {
        let (i, e) = frame(incident, exitant);
        super::multiple::one_body_bounce_correction(self.aperture, 1.0, 1.0, self, i, e)
    }
}

const FRAC_PI_4: f64 = PI / 4.0;

/// The visible-normal sample points of the fits' rule per entry point.
const NORMALS: usize = U0_NODES * U1_NODES;

/// The fixed visible-normal nodes of the first-bounce rule, with what every table computes from
/// them alike.
struct Rules<const M: usize> {
    /// The visible-normal sample points (u₀ Gauss × u₁ midpoint, r = √u₀, φ = 2π u₁), as arrays
    /// over the points (so that the rays of one entry point vectorise): `p1 = r cos φ`,
    /// `q1 = √max(0, 1 − p1²)`, `r sin φ` ([`VisibleNormals::at`]) and the weight of u₀ over the
    /// count of u₁.
    p1: [f64; M],
    /// `1 − p1²`.
    below_p1: [f64; M],
    q1: [f64; M],
    r_sin: [f64; M],
    weight: [f64; M],
}

impl<const M: usize> Rules<M> {
    /// The rule of `u0_nodes` Gauss–Legendre nodes in u₀ × `M / u0_nodes` midpoints in u₁ (a few
    /// microseconds: every table builds its own).
    fn new(u0_nodes: usize) -> Box<Rules<M>> {
        const { assert!(M.is_multiple_of(LANES)) };
        let u1_nodes = M / u0_nodes;
        assert_eq!(
            u0_nodes * u1_nodes,
            M,
            "the normals' rule is a product rule"
        );
        let mut rules = Box::new(Rules {
            p1: [0.0; M],
            below_p1: [0.0; M],
            q1: [0.0; M],
            r_sin: [0.0; M],
            weight: [0.0; M],
        });
        for (a, (u0, w0)) in unit_nodes(u0_nodes).into_iter().enumerate() {
            for k in 0..u1_nodes {
                let u1 = (k as f64 + 0.5) / u1_nodes as f64;
                let r = u0.sqrt();
                let phi = 2.0 * PI * u1;
                let n = a * u1_nodes + k;
                rules.p1[n] = r * phi.cos();
                rules.below_p1[n] = 1.0 - rules.p1[n] * rules.p1[n];
                rules.q1[n] = rules.below_p1[n].max(0.0).sqrt();
                rules.r_sin[n] = r * phi.sin();
                rules.weight[n] = w0 / u1_nodes as f64;
            }
        }
        rules
    }
}

/// Entry points on the orifice: Gauss–Legendre nodes in r²/sin²Ψ and in the azimuth over [0, π].
struct EntryPoints {
    /// `(√t, weight)` of the nodes t in r²/sin²Ψ.
    radius: Vec<(f64, f64)>,
    /// `(cos φ, sin φ, weight)` of the azimuths φ = π a.
    azimuth: Vec<(f64, f64, f64)>,
}

impl EntryPoints {
    /// `(radius, azimuth)` nodes.
    fn new((radius, azimuth): (usize, usize)) -> EntryPoints {
        EntryPoints {
            radius: unit_nodes(radius)
                .into_iter()
                .map(|(t, w)| (t.sqrt(), w))
                .collect(),
            azimuth: unit_nodes(azimuth)
                .into_iter()
                .map(|(a, w)| {
                    let phi = PI * a;
                    (phi.cos(), phi.sin(), w)
                })
                .collect(),
        }
    }
}

/// Gauss–Legendre nodes and weights on [0, 1].
fn unit_nodes(n: usize) -> Vec<(f64, f64)> {
    gauss_legendre(n)
        .into_iter()
        .map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w))
        .collect()
}

/// `(T(θ), ⟨A⟩_lit(θ))` by the fixed rule (module docs). At each entry point the rule gives the
/// landing *fraction* of the lobe's reflection, which multiplies the lobe's directional albedo
/// `A(m·d)` from `lobe` (a finer quadrature): the fixed rule's error on the lobe's kink at the
/// wall's horizon (G1 → 0 linearly) largely cancels in the fraction.
#[allow(clippy::too_many_arguments)]
fn first_bounce<const T: usize, const H: usize, const M: usize>(
    aperture: f64,
    alpha: f64,
    ior: f64,
    theta: f64,
    rules: &Rules<M>,
    points: &EntryPoints,
    lobe: &LobeAlbedo,
    pattern: &mut [[f64; H]],
) -> (f64, f64) {
    let (st, ct) = theta.sin_cos();
    let d = Vec3::new(st, 0.0, ct.max(1e-9)).normalized();
    let center = Vec3::new(0.0, 0.0, aperture.cos());
    let radius = aperture.sin();
    let (mut land, mut all) = (0.0, 0.0);
    let per_step = T as f64 / aperture;
    let mut rays = Box::new(Rays::<M>::default());
    for &(t_sqrt, wt) in &points.radius {
        let r = radius * t_sqrt;
        for &(cos_phi, sin_phi, wa) in &points.azimuth {
            let p = Vec3::new(r * cos_phi, r * sin_phi, 0.0);
            let x = sphere_exit(p, -d, center);
            let m = (center - x).normalized();
            let cos_in = m.dot(d);
            if cos_in <= 0.0 {
                continue;
            }
            let (b, c) = m.orthonormal_pair();
            let local = Vec3::new(d.dot(b), d.dot(c), cos_in);
            let w = wt * wa;
            let (s, l) = if alpha == 0.0 {
                let o = m * (2.0 * cos_in) - d;
                let f = fresnel_dielectric(cos_in, ior);
                let (lw, q) = landing_point(x, o, center, rim(aperture));
                rays.one(center - q, f * lw);
                (f, f * lw)
            } else {
                let frame = EntryFrame {
                    normals: VisibleNormals::new(local, alpha),
                    alpha,
                    ior,
                    local,
                    b,
                    c,
                    m,
                    d,
                    center_z: center.z,
                    rim: rim(aperture),
                };
                frame.rays(rules, &mut *rays)
            };
            if s > 0.0 {
                let a = lobe.directional(cos_in);
                land += w * a * l / s;
                all += w * a;
                rays.deposit::<T, H>(pattern, per_step, w * a / s);
            }
        }
    }
    (land, all)
}

/// What the lobe's rays from one entry point share: the visible-normal sampler of the incident
/// direction in the wall frame `(b, c, m)` at the first hit, and the pit's geometry.
struct EntryFrame {
    normals: VisibleNormals,
    alpha: f64,
    ior: f64,
    /// The incident direction in the wall frame (`local.z = m·d`).
    local: Vec3,
    b: Vec3,
    c: Vec3,
    m: Vec3,
    d: Vec3,
    /// Height of the sphere's centre (cos Ψ).
    center_z: f64,
    /// The landing ramp's half-width ([`rim`]).
    rim: f64,
}

/// The lobe's rays from one entry point, per visible-normal sample point: the weight
/// `g = w F(d·h) G1(o)` (0 where d·h ≤ 0 or o is below the wall), its landed part `g ×` the
/// landing ramp, the landing point's normal `(x, z)`, and the list of the rays that land.
struct Rays<const M: usize> {
    landed: [f64; M],
    mx: [f64; M],
    mz: [f64; M],
    /// The indices of the rays with a landed weight > 0, `count` of them.
    hits: [usize; M],
    count: usize,
    /// Per hit: its lower tent j, the weights of tents j and j + 1, and cos φ ([`tent`]).
    tents: [(usize, f64, f64, f64); M],
}

impl<const M: usize> Default for Rays<M> {
    fn default() -> Rays<M> {
        Rays {
            landed: [0.0; M],
            mx: [0.0; M],
            mz: [0.0; M],
            hits: [0; M],
            count: 0,
            tents: [(0, 0.0, 0.0, 0.0); M],
        }
    }
}

impl<const M: usize> Rays<M> {
    /// One ray (the mirror's) landing where the wall normal is `m` with weight `landed`.
    fn one(&mut self, m: Vec3, landed: f64) {
        (self.landed[0], self.mx[0], self.mz[0]) = (landed, m.x, m.z);
        self.hits[0] = 0;
        self.count = usize::from(landed > 0.0);
    }

    /// Deposits the landed rays into the landing pattern (rows j, columns n) with weights
    /// `scale × landed`: tents in the colatitude ([`tent`]; `per_step` = PATTERN_T/Ψ) times
    /// `cos(n φ)` ([`cos_multiples`]). The list of hits keeps the loops free of the unpredictable
    /// branch on whether a ray lands; where each ray lands (its tent and azimuth, through an
    /// arccosine) is found for all of them first, so that those latencies overlap, then the
    /// moments are added.
    fn deposit<const T: usize, const H: usize>(
        &mut self,
        pattern: &mut [[f64; H]],
        per_step: f64,
        scale: f64,
    ) {
        let hits = &self.hits[..self.count];
        for (i, &k) in hits.iter().enumerate() {
            let (j, frac, cphi) = tent::<T>(per_step, self.mx[k], self.mz[k]);
            let w = scale * self.landed[k];
            self.tents[i] = (j, w * (1.0 - frac), w * frac, cphi);
        }
        for &(j, w0, w1, cphi) in &self.tents[..self.count] {
            let harmonics: [f64; H] = cos_multiples(cphi);
            let (lo, hi) = pattern.split_at_mut(j + 1);
            for ((a, b), c) in lo[j].iter_mut().zip(hi[0].iter_mut()).zip(&harmonics) {
                *a += w0 * c;
                *b += w1 * c;
            }
        }
    }
}

impl EntryFrame {
    /// Traces the rule's rays into `rays` and returns `(Σ g, Σ g × landing)`. Branch-free over
    /// the sample points, so that the loop vectorises: with `h` the visible normal (wall frame),
    /// `o = 2 (d·h) h − d` has `m·o = 2 (d·h) h_z − m·d`, and the chord from the hit x (on the
    /// unit sphere, centre − x = m) along o ends at `q = x + 2 (m·o) o`, whose normal is
    /// `m − 2 (m·o) o` (no square root); F and G1 share one division.
    fn rays<const M: usize>(&self, rules: &Rules<M>, rays: &mut Rays<M>) -> (f64, f64) {
        let (t1, t2, vh, s) = self.normals.frame();
        let (alpha, local, b, c, m, d) = (self.alpha, self.local, self.b, self.c, self.m, self.d);
        let f = F4::splat;
        let (zero, one) = (f(0.0), f(1.0));
        let (a2, eta2) = (f(alpha * alpha), f(self.ior * self.ior - 1.0));
        let ramp = 1.0 / (2.0 * self.rim);
        let (base, ramp) = (f(0.5 - self.center_z * ramp), f(ramp));
        let (mut sum_all, mut sum_landed) = (zero, zero);
        let mut count = 0;
        for k in (0..M).step_by(LANES) {
            // the visible normal (VisibleNormals::at), normalised by one reciprocal
            let p1 = F4::load(&rules.p1, k);
            let p2 = f(1.0 - s) * F4::load(&rules.q1, k) + f(s) * F4::load(&rules.r_sin, k);
            let up = (F4::load(&rules.below_p1, k) - p2 * p2).max(zero).sqrt();
            // the stretch by α folded into the frame; t1 is horizontal (t1.z = 0)
            let sx = f(alpha * t1.x) * p1 + f(alpha * t2.x) * p2 + f(alpha * vh.x) * up;
            let sy = f(alpha * t1.y) * p1 + f(alpha * t2.y) * p2 + f(alpha * vh.y) * up;
            let nz = (f(t2.z) * p2 + f(vh.z) * up).max(zero);
            let inv = one / (sx * sx + sy * sy + nz * nz).sqrt();
            let (hx, hy, hz) = (sx * inv, sy * inv, nz * inv);
            let dh = f(local.x) * hx + f(local.y) * hy + f(local.z) * hz;
            let two_dh = dh + dh;
            let co = two_dh * hz - f(local.z);
            // o and the landing point's normal in the pit's frame (x and z only)
            let ox = two_dh * (f(b.x) * hx + f(c.x) * hy + f(m.x) * hz) - f(d.x);
            let oz = two_dh * (f(b.z) * hx + f(c.z) * hy + f(m.z) * hz) - f(d.z);
            let two_co = co + co;
            let (mx, mz) = (f(m.x) - two_co * ox, f(m.z) - two_co * oz);
            // the landing ramp 1/2 − (center_z − m_q.z)/(2 rim) on the landing point's height
            let lw = (base + mz * ramp).max(zero).min(one);
            // F(d·h) (fresnel_dielectric) × G1(m·o) (smith_g1) with one division, up to a
            // constant factor (only ratios of the weights are used): with g = √(η² − 1 + c²),
            // (g − c)/(g + c) = (g − c)²/(η² − 1)
            let cf = dh.max(zero).min(one);
            let g = (eta2 + cf * cf).sqrt();
            let gm = g - cf;
            let (num, den) = (cf * (g + cf) - one, cf * gm + one);
            let cg = co.min(one);
            let sg = cg + (cg * cg + a2 * (one - cg) * (one + cg)).sqrt();
            let gm2 = gm * gm;
            let f_g1 = gm2 * gm2 * (den * den + num * num) * cg / (den * den * sg);
            let weight = (F4::load(&rules.weight, k) * f_g1).where_positive(co, dh);
            let landed = weight * lw;
            sum_all = sum_all + weight;
            sum_landed = sum_landed + landed;
            landed.store(&mut rays.landed, k);
            mx.store(&mut rays.mx, k);
            mz.store(&mut rays.mz, k);
            // the landed rays' indices, without a branch
            for (i, &v) in landed.0.iter().enumerate() {
                rays.hits[count] = k + i;
                count += usize::from(v > 0.0);
            }
        }
        rays.count = count;
        (sum_all.sum(), sum_landed.sum())
    }
}

/// Lanes of the rays' arithmetic: each operation on all lanes at once, which LLVM turns into
/// vector instructions (two SSE2 or one AVX2 operation per `F4` operation).
const LANES: usize = 4;

/// Four `f64` lanes ([`LANES`]), for [`EntryFrame::rays`].
#[derive(Clone, Copy)]
struct F4([f64; LANES]);

impl F4 {
    #[inline(always)]
    fn splat(v: f64) -> F4 {
        F4([v; LANES])
    }
    #[inline(always)]
    fn load<const M: usize>(a: &[f64; M], k: usize) -> F4 {
        F4(std::array::from_fn(|i| a[k + i]))
    }
    #[inline(always)]
    fn store<const M: usize>(self, a: &mut [f64; M], k: usize) {
        a[k..k + LANES].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn zip(self, o: F4, op: impl Fn(f64, f64) -> f64) -> F4 {
        F4(std::array::from_fn(|i| op(self.0[i], o.0[i])))
    }
    #[inline(always)]
    fn sqrt(self) -> F4 {
        F4(self.0.map(f64::sqrt))
    }
    /// Lane-wise `if a > b { a } else { b }` (the comparison a vector max makes).
    #[inline(always)]
    fn max(self, o: F4) -> F4 {
        self.zip(o, |a, b| if a > b { a } else { b })
    }
    /// Lane-wise `if a < b { a } else { b }`.
    #[inline(always)]
    fn min(self, o: F4) -> F4 {
        self.zip(o, |a, b| if a < b { a } else { b })
    }
    /// Lane-wise `self` where `a > 0` and `b > 0`, else 0.
    #[inline(always)]
    fn where_positive(self, a: F4, b: F4) -> F4 {
        F4(std::array::from_fn(|i| {
            if (a.0[i] > 0.0) & (b.0[i] > 0.0) {
                self.0[i]
            } else {
                0.0
            }
        }))
    }
    #[inline(always)]
    fn sum(self) -> f64 {
        self.0.iter().sum()
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl std::ops::$trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, o: F4) -> F4 {
                self.zip(o, |a, b| a $op b)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

/// The landing weight of the ray from the cavity point `x` along `o`: 1 if it meets the cavity
/// (below the orifice plane z = 0), 0 if it leaves through the orifice, a linear ramp in the height
/// of its next sphere point within `rim` ([`rim`]) of the plane.
pub(super) fn landing_point(x: Vec3, o: Vec3, center: Vec3, rim: f64) -> (f64, Vec3) {
    let q = sphere_exit(x, o, center);
    ((0.5 - q.z / (2.0 * rim)).clamp(0.0, 1.0), q)
}

/// Where a ray lands in a landing pattern of `T` tents, for the wall normal m there (its x and z;
/// `per_step` is T/Ψ, the steps per radian): `(j, frac, cos φ)`, its weight going to the
/// tents j and j + 1 in the colatitude t of m as `1 − frac` and `frac` (linear between the step
/// midpoints, constant beyond the outer ones, so the deposit is continuous in m), times
/// `cos(n φ)` of its azimuth.
#[inline]
pub(super) fn tent<const T: usize>(per_step: f64, mx: f64, mz: f64) -> (usize, f64, f64) {
    let z = mz.clamp(-1.0, 1.0);
    let t = z.acos();
    let st = (1.0 - z * z).sqrt();
    let cphi = if st > 0.0 {
        (mx / st).clamp(-1.0, 1.0)
    } else {
        1.0
    };
    let u = (t * per_step - 0.5).clamp(0.0, (T - 1) as f64);
    // u ≥ 0: truncation is the floor
    let j = (u as usize).min(T - 2);
    (j, u - j as f64, cphi)
}

/// `cos(n φ)` for n = 0..H (H ≥ 8) from `cos φ`: the Chebyshev recurrence in steps of four,
/// `cos((n + 4)φ) = 2 cos(4φ) cos(nφ) − cos((n − 4)φ)`, four independent chains (a quarter of the
/// one-step recurrence's dependent latency; it is on the landing table's hot path).
#[inline]
pub(super) fn cos_multiples<const H: usize>(c1: f64) -> [f64; H] {
    const { assert!(H >= 8) };
    let mut c = [0.0; H];
    let c2 = 2.0 * c1 * c1 - 1.0;
    let c3 = 2.0 * c1 * c2 - c1;
    let c4 = 2.0 * c2 * c2 - 1.0;
    c[..5].copy_from_slice(&[1.0, c1, c2, c3, c4]);
    let k = 2.0 * c4;
    c[5] = k * c1 - c3;
    c[6] = k * c2 - c2;
    c[7] = k * c3 - c1;
    for n in 8..H {
        c[n] = k * c[n - 4] - c[n - 8];
    }
    c
}

/// The harmonics `v_{j,n}` (returned as `v[n][j]`) of `V_o(t_j, φ) = (m·o) [m·u_o ≥ −cos Ψ]` on
/// the circles of colatitude t_j (the pattern's step midpoints), so that
/// `∫ V_o dμ = Σ v_{j,n} Σ w hat_j cos(n φ)` for a landing measure μ symmetric about the plane of
/// incidence: with ψ = φ − φo the visible arc is |ψ| ≤ w(t), and
/// `∫_{−w}^{w} (A + B cos ψ) cos(n ψ) dψ = A S(n) + B (S(n − 1) + S(n + 1)) / 2`, `S(k) = 2 sin(k w)/k`, `S(0) = 2w`; `v_0 = I_0/(2π)`, `v_n = cos(n φo) I_n / π`.
fn visible_harmonics<const T: usize, const H: usize>(
    aperture: f64,
    circles: &[(f64, f64); T],
    o: Vec3,
) -> [[f64; T]; H] {
    let mut v = [[0.0; T]; H];
    let cz = o.z.clamp(-1.0, 1.0);
    let so = (o.x * o.x + o.y * o.y).sqrt();
    let cphi = if so > 0.0 { o.x / so } else { 1.0 };
    let (c2, s2) = (2.0 * cz * cz - 1.0, 2.0 * cz * so);
    let cpsi = aperture.cos();
    // cos(n φo) by the Chebyshev recurrence
    let mut cos_n = [0.0; H];
    cos_n[0] = 1.0;
    if H >= 2 {
        cos_n[1] = cphi;
    }
    for n in 2..H {
        cos_n[n] = 2.0 * cphi * cos_n[n - 1] - cos_n[n - 2];
    }
    // per circle: the arc's half-width w and the coefficients of V_o = a + b cos ψ on it
    let (mut ws, mut a, mut b) = ([0.0; T], [0.0; T], [0.0; T]);
    let (mut s_cur, mut cw) = ([0.0; T], [0.0; T]);
    for (j, &(st, ct)) in circles.iter().enumerate() {
        let num = -cpsi - ct * c2;
        let den = st * s2;
        // w and its sine and cosine (w ∈ [0, π]: sin w = √(1 − cos² w))
        let (w, sw, c) = if den.abs() > 1e-300 {
            let k = (num / den).clamp(-1.0, 1.0);
            (k.acos(), (1.0 - k * k).sqrt(), k)
        } else if num <= 0.0 {
            (PI, 0.0, -1.0)
        } else {
            (0.0, 0.0, 1.0)
        };
        ws[j] = w;
        (a[j], b[j]) = (ct * cz, st * so);
        (s_cur[j], cw[j]) = (sw, c);
    }
    // S(k) = 2 sin(k w)/k for k = 0..=H with sin(k w) by recurrence, all circles at once (S(H)
    // apart: an array of H + 1 rows needs a generic length)
    let (mut sk, mut top) = ([[0.0; T]; H], [0.0; T]);
    for (s, w) in sk[0].iter_mut().zip(&ws) {
        *s = 2.0 * w;
    }
    let mut s_prev = [0.0; T];
    for (k, row) in sk
        .iter_mut()
        .skip(1)
        .chain(std::iter::once(&mut top))
        .enumerate()
    {
        let two_over_k = 2.0 / (k + 1) as f64;
        for j in 0..T {
            row[j] = two_over_k * s_cur[j];
            let next = 2.0 * cw[j] * s_cur[j] - s_prev[j];
            s_prev[j] = s_cur[j];
            s_cur[j] = next;
        }
    }
    // v_0 = I_0/(2π), v_n = cos(n φo) I_n / π
    let mut factor = [0.0; H];
    factor[0] = 0.5 / PI;
    for n in 1..H {
        factor[n] = cos_n[n] / PI;
    }
    // (all zero on a circle with w = 0, where every S(k) is 0), along the circles j
    let half_b = b.map(|b| 0.5 * b);
    for (n, row) in v.iter_mut().enumerate() {
        let below = if n == 0 { &sk[1] } else { &sk[n - 1] };
        let (here, above) = (&sk[n], sk.get(n + 1).unwrap_or(&top));
        for j in 0..T {
            let i_n = a[j] * here[j] + half_b[j] * (below[j] + above[j]);
            row[j] = factor[n] * i_n;
        }
    }
    v
}

/// The weights of barycentric interpolation (second kind) at Chebyshev nodes of the first kind:
/// the interpolant at x is `Σ wₖ yₖ`.
fn barycentric_weights<const K: usize>(nodes: &[f64], node_weights: &[f64], x: f64) -> [f64; K] {
    let n = nodes.len();
    let mut w = [0.0; K];
    let mut den = 0.0;
    for k in 0..n {
        let dx = x - nodes[k];
        if dx == 0.0 {
            let mut one = [0.0; K];
            one[k] = 1.0;
            return one;
        }
        w[k] = node_weights[k] / dx;
        den += w[k];
    }
    w.iter_mut().for_each(|v| *v /= den);
    w
}

/// Barycentric interpolation (second kind) at Chebyshev nodes of the first kind.
fn barycentric(nodes: &[f64], node_weights: &[f64], values: &[f64], x: f64) -> f64 {
    let n = nodes.len();
    let (mut num, mut den) = (0.0, 0.0);
    for k in 0..n {
        let dx = x - nodes[k];
        if dx == 0.0 {
            return values[k];
        }
        let w = node_weights[k] / dx;
        num += w * values[k];
        den += w;
    }
    num / den
}

#[cfg(test)]
mod tests {
    use super::super::single::omega_caps;
    use super::*;
    use crate::brdf::glossy::LobeAlbedo;

    /// The rule's `⟨A⟩_lit` against the lobe albedo table's region average (a different quadrature
    /// over the lit region: arcs in closed form instead of entry points on the orifice), to the
    /// entry-point rule's measured accuracy (within 1.6 % of A, `examples/glossy_landing.rs`).
    #[test]
    fn reflected_power_matches_the_albedo_table() {
        for &(psi, alpha) in &[(90f64, 0.2), (60.0, 0.5), (30.0, 0.05)] {
            let lobe = LobeAlbedo::new(alpha, 1.5);
            let table = LandingTable::new(psi.to_radians(), alpha, 1.5, &lobe);
            for theta in [0.1f64, 0.5, 0.9, 1.2] {
                let d = Vec3::new(theta.sin(), 0.0, theta.cos());
                let caps = omega_caps(psi.to_radians(), d, d);
                let want = lobe.region_average(&[caps[0], caps[1]], d);
                let got = table.reflected(theta);
                assert!(
                    (got - want).abs() < 2e-2 * want,
                    "{psi} {alpha} {theta}: {got} vs {want}"
                );
                let l = table.landing(theta);
                assert!(l >= 0.0 && l <= got + 1e-12, "{l} {got}");
            }
        }
    }
}

//! The computations behind the explorer's views, in plain Rust (tested on the host): curves in
//! meridional planes, the BRDF over the exit hemisphere and rendered spheres. (Textons and their
//! histograms come from the core's `pitted::imaging`.) Angles are in radians here; the wasm
//! boundary (`lib.rs`) takes degrees, as the CLI does.

use pitted::{Brdf, Direction, Vec3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Largest co-elevation used where a model needs a finite tangent (Oren–Nayar at grazing).
const MAX_THETA: f64 = FRAC_PI_2;

/// A direction from (θ, φ) radians, θ clamped into [0, π/2].
pub fn dir(theta: f64, phi: f64) -> Direction {
    let t = if theta.is_finite() {
        theta.clamp(0.0, MAX_THETA)
    } else {
        0.0
    };
    let p = if phi.is_finite() { phi } else { 0.0 };
    Direction::new(t, p).expect("clamped direction is valid")
}

/// The BRDF's total, or NaN where a model fails or is not finite.
pub fn total(model: &dyn Brdf, i: &Direction, e: &Direction) -> f64 {
    match model.checked_eval(i, e) {
        Ok(v) if v.total.is_finite() => v.total,
        _ => f64::NAN,
    }
}

/// The BRDF along a meridional plane through the normal at azimuth `phi_i + azimuth`, at `n`
/// signed view co-elevations from −90° to 90°: positive on the side at `azimuth` from the source's
/// azimuth, negative on the opposite side (in the plane of incidence, `azimuth = 0`: positive
/// backward, negative forward, as in the paper's fig. 4).
pub fn plane_curve(model: &dyn Brdf, theta_i: f64, phi_i: f64, azimuth: f64, n: usize) -> Vec<f64> {
    let i = dir(theta_i, phi_i);
    (0..n)
        .map(|k| {
            let v = pitted::brdf::meridian(model, &i, phi_i + azimuth, signed_angle(k, n));
            if v.is_finite() {
                v
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// The k-th of n signed co-elevations from −π/2 to π/2.
pub fn signed_angle(k: usize, n: usize) -> f64 {
    if n < 2 {
        return 0.0;
    }
    -FRAC_PI_2 + PI * k as f64 / (n - 1) as f64
}

/// The BRDF on a polar grid over the exit hemisphere: `n_r` radii `sin θo = j/(n_r − 1)` by `n_phi`
/// relative azimuths `Δφ = π k/(n_phi − 1)` (the models are mirror symmetric in Δφ), row-major in
/// the radius.
pub fn hemisphere_grid(model: &dyn Brdf, theta_i: f64, n_r: usize, n_phi: usize) -> Vec<f64> {
    let i = dir(theta_i, 0.0);
    let mut out = Vec::with_capacity(n_r * n_phi);
    for j in 0..n_r {
        let r = if n_r > 1 {
            j as f64 / (n_r - 1) as f64
        } else {
            0.0
        };
        let theta = r.min(1.0).asin();
        for k in 0..n_phi {
            let dphi = if n_phi > 1 {
                PI * k as f64 / (n_phi - 1) as f64
            } else {
                0.0
            };
            out.push(total(model, &i, &dir(theta, dphi)));
        }
    }
    out
}

/// Bilinear interpolation in a polar grid from [`hemisphere_grid`] at radius `r ∈ [0, 1]` and
/// relative azimuth `dphi ∈ [0, π]`.
pub fn polar_lookup(grid: &[f64], n_r: usize, n_phi: usize, r: f64, dphi: f64) -> f64 {
    let fr = (r.clamp(0.0, 1.0) * (n_r - 1) as f64).min((n_r - 1) as f64);
    let fp = (dphi.clamp(0.0, PI) / PI * (n_phi - 1) as f64).min((n_phi - 1) as f64);
    let (j, k) = (
        (fr.floor() as usize).min(n_r.saturating_sub(2)),
        (fp.floor() as usize).min(n_phi.saturating_sub(2)),
    );
    let (tr, tp) = (fr - j as f64, fp - k as f64);
    let at = |a: usize, b: usize| grid[a.min(n_r - 1) * n_phi + b.min(n_phi - 1)];
    let lo = at(j, k) * (1.0 - tp) + at(j, k + 1) * tp;
    let hi = at(j + 1, k) * (1.0 - tp) + at(j + 1, k + 1) * tp;
    lo * (1.0 - tr) + hi * tr
}

/// The colour map of the views: the core's viridis (the report's too), `t ∈ [0, 1]`.
pub fn colormap(t: f64) -> [u8; 3] {
    pitted::imaging::viridis(t)
}

/// A polar grid of values as [`hemisphere_grid`] returns it: `n_r` radii by `n_phi` azimuths,
/// row-major by radius.
#[derive(Clone, Copy)]
pub struct PolarGrid<'a> {
    values: &'a [f64],
    n_r: usize,
    n_phi: usize,
}

impl<'a> PolarGrid<'a> {
    /// Checks that `values` holds `n_r × n_phi` values with at least two of each (the bilinear
    /// lookup needs a cell).
    pub fn new(values: &'a [f64], n_r: usize, n_phi: usize) -> Result<Self, &'static str> {
        if n_r < 2 || n_phi < 2 || values.len() != n_r * n_phi {
            return Err("grid must hold n_r × n_phi values (n_r, n_phi ≥ 2)");
        }
        Ok(PolarGrid { values, n_r, n_phi })
    }
}

/// The hemisphere map as an RGBA image of `size × size` pixels (orthographic view from above:
/// radius `sin θo`, the source's azimuth towards the right so that backscatter is on the right
/// and the plane of incidence is the horizontal diameter, as in the paper's fig. 10). Colours run
/// from `vmin` to `vmax`; outside the disc the pixels are transparent.
pub fn hemisphere_rgba(grid: &PolarGrid<'_>, size: usize, vmin: f64, vmax: f64) -> Vec<u8> {
    let PolarGrid {
        values: grid,
        n_r,
        n_phi,
    } = *grid;
    let mut img = vec![0u8; size * size * 4];
    let span = if vmax > vmin { vmax - vmin } else { 1.0 };
    // 256 colours of the map, looked up per pixel
    let colours: Vec<[u8; 3]> = (0..256).map(|k| colormap(k as f64 / 255.0)).collect();
    with_polar_layout(size, n_r, n_phi, |layout| {
        for (p, &(cell, tr, tp)) in layout.iter().enumerate() {
            if cell == u32::MAX {
                continue;
            }
            let (j, k) = ((cell >> 16) as usize, (cell & 0xffff) as usize);
            let (tr, tp) = (tr as f64, tp as f64);
            let at = |a: usize, b: usize| grid[a * n_phi + b];
            let lo = at(j, k) * (1.0 - tp) + at(j, k + 1) * tp;
            let hi = at(j + 1, k) * (1.0 - tp) + at(j + 1, k + 1) * tp;
            let v = lo * (1.0 - tr) + hi * tr;
            let t = ((v - vmin) / span * 255.0 + 0.5).clamp(0.0, 255.0);
            let c = colours[if t.is_finite() { t as usize } else { 0 }];
            img[4 * p..4 * p + 3].copy_from_slice(&c);
            img[4 * p + 3] = 255;
        }
    });
    img
}

/// Per pixel of the hemisphere map: the polar grid cell `(j << 16) | k` (or `u32::MAX` outside
/// the disc) and the bilinear weights in radius and azimuth. Computed once per layout.
type PolarLayout = Vec<(u32, f32, f32)>;
/// The layout cached with its `(size, n_r, n_phi)`.
type CachedLayout = Option<((usize, usize, usize), PolarLayout)>;

fn with_polar_layout<R>(
    size: usize,
    n_r: usize,
    n_phi: usize,
    f: impl FnOnce(&PolarLayout) -> R,
) -> R {
    use std::cell::RefCell;
    thread_local! {
        static LAYOUT: RefCell<CachedLayout> = const { RefCell::new(None) };
    }
    LAYOUT.with(|cell| {
        let mut slot = cell.borrow_mut();
        let key = (size, n_r, n_phi);
        if slot.as_ref().map(|(k, _)| *k) != Some(key) {
            let mut layout = Vec::with_capacity(size * size);
            for (x, y) in pixel_centres(size) {
                let r = x.hypot(y);
                if r > 1.0 {
                    layout.push((u32::MAX, 0.0, 0.0));
                    continue;
                }
                let fr = r * (n_r - 1) as f64;
                let fp = y.abs().atan2(x) / PI * (n_phi - 1) as f64;
                let j = (fr.floor() as usize).min(n_r - 2);
                let k = (fp.floor() as usize).min(n_phi - 2);
                layout.push((
                    ((j as u32) << 16) | k as u32,
                    (fr - j as f64) as f32,
                    (fp - k as f64) as f32,
                ));
            }
            *slot = Some((key, layout));
        }
        f(&slot.as_ref().expect("layout set").1)
    })
}

/// sRGB encoding of a linear value in [0, 1] as 8 bits: the core's encoder.
pub fn srgb(v: f64) -> u8 {
    pitted::imaging::srgb8(v)
}

/// A sphere rendered in orthographic projection, seen along −z (the viewer at +z), lit by a
/// distant source of unit normal irradiance from `light` (unit vector in the camera frame: x to
/// the right, y up, z towards the viewer). Each pixel shows the radiance `f(i, e) cos θi` of its
/// local frame, times `scale`, sRGB-encoded.
///
/// The radiance is evaluated exactly on a `grid × grid` lattice over the disc and interpolated
/// bilinearly inside each cell: it is bounded and smooth there, unlike the BRDF, which grows
/// without bound where source and viewer both graze. Unlit lattice points carry the linear
/// continuation `f(θi = 90°) cos θi < 0` and points outside the disc the value on the limb, so the
/// interpolant stays accurate up to the terminator, which is cut per pixel (sharp). Cells whose
/// corners differ by more than `SPREAD` in radiance are evaluated exactly per pixel. Returns RGBA,
/// `size × size`, transparent outside the disc, and the number of exact per-pixel evaluations.
pub fn sphere_rgba(
    model: &dyn Brdf,
    size: usize,
    light: Vec3,
    scale: f64,
    grid: usize,
) -> (Vec<u8>, usize) {
    const SPREAD: f64 = 0.06;
    let grid = grid.max(2);
    let l = light.normalized();
    let lut = srgb_lut();
    // radiance at (x, y) of the unit disc (points outside are pulled to just inside the limb,
    // where the radiance has its limit), continued linearly past the terminator
    const RIM: f64 = 0.9999;
    let radiance_at = |x: f64, y: f64| -> f64 {
        let mut r2 = x * x + y * y;
        let (mut x, mut y) = (x, y);
        if r2 > RIM * RIM {
            let k = RIM / r2.sqrt();
            x *= k;
            y *= k;
            r2 = RIM * RIM;
        }
        let n = Vec3::new(x, y, (1.0 - r2).max(0.0).sqrt());
        let (theta_i, theta_o, dphi) = local_angles(n, l, Vec3::Z);
        total(model, &dir(theta_i, 0.0), &dir(theta_o, dphi)) * n.dot(l)
    };
    let cell = 2.0 / (grid - 1) as f64;
    let mut lattice = vec![f64::NAN; grid * grid];
    for gy in 0..grid {
        for gx in 0..grid {
            let x = -1.0 + gx as f64 * cell;
            let y = -1.0 + gy as f64 * cell;
            // needed if a pixel of one of the four cells around the node lies on the disc
            let dx = (x.abs() - cell).max(0.0);
            let dy = (y.abs() - cell).max(0.0);
            if dx * dx + dy * dy <= 1.0 {
                lattice[gy * grid + gx] = radiance_at(x, y);
            }
        }
    }
    let smooth: Vec<bool> = (0..(grid - 1) * (grid - 1))
        .map(|c| {
            let (gx, gy) = (c % (grid - 1), c / (grid - 1));
            let v = [
                lattice[gy * grid + gx],
                lattice[gy * grid + gx + 1],
                lattice[(gy + 1) * grid + gx],
                lattice[(gy + 1) * grid + gx + 1],
            ];
            let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            v.iter().all(|x| x.is_finite()) && hi - lo <= SPREAD
        })
        .collect();
    let mut img = vec![0u8; size * size * 4];
    let mut exact = 0;
    let bilinear = |v00: f64, v10: f64, v01: f64, v11: f64, tx: f64, ty: f64| {
        (v00 * (1.0 - tx) + v10 * tx) * (1.0 - ty) + (v01 * (1.0 - tx) + v11 * tx) * ty
    };
    for (p, x, y, n) in sphere_pixels(size) {
        let o = p * 4;
        img[o + 3] = 255;
        if n.dot(l) <= 0.0 {
            continue;
        }
        let gxf = ((x + 1.0) / cell).clamp(0.0, (grid - 1) as f64);
        let gyf = ((y + 1.0) / cell).clamp(0.0, (grid - 1) as f64);
        let gx = (gxf.floor() as usize).min(grid - 2);
        let gy = (gyf.floor() as usize).min(grid - 2);
        let c = gy * (grid - 1) + gx;
        let (tx, ty) = (gxf - gx as f64, gyf - gy as f64);
        let radiance = if smooth[c] {
            let at = |a: usize, b: usize| lattice[b * grid + a];
            bilinear(
                at(gx, gy),
                at(gx + 1, gy),
                at(gx, gy + 1),
                at(gx + 1, gy + 1),
                tx,
                ty,
            )
        } else {
            exact += 1;
            radiance_at(x, y)
        };
        let v = lut_srgb(lut, radiance * scale);
        img[o] = v;
        img[o + 1] = v;
        img[o + 2] = v;
    }
    (img, exact)
}

/// The sphere computed exactly at every pixel (the reference for [`sphere_rgba`]'s test).
pub fn sphere_radiance_exact(model: &dyn Brdf, size: usize, light: Vec3) -> Vec<f64> {
    let l = light.normalized();
    let mut out = vec![0.0; size * size];
    for (p, _, _, n) in sphere_pixels(size) {
        let c = n.dot(l);
        if c > 0.0 {
            let (ti, to, dphi) = local_angles(n, l, Vec3::Z);
            out[p] = total(model, &dir(ti, 0.0), &dir(to, dphi)) * c;
        }
    }
    out
}

/// The centres `(x, y)` of the pixels of a `size × size` image spanning the square [−1, 1]²
/// (y up), in C order: the pixel grid of every view.
fn pixel_centres(size: usize) -> impl Iterator<Item = (f64, f64)> {
    let half = size as f64 / 2.0;
    (0..size).flat_map(move |py| {
        let y = (half - (py as f64 + 0.5)) / half;
        (0..size).map(move |px| ((px as f64 + 0.5 - half) / half, y))
    })
}

/// The pixels on the unit disc of a `size × size` image: flat index, centre `(x, y)` and the
/// normal there of the unit sphere seen from above (orthographic).
fn sphere_pixels(size: usize) -> impl Iterator<Item = (usize, f64, f64, Vec3)> {
    pixel_centres(size).enumerate().filter_map(|(p, (x, y))| {
        let r2 = x * x + y * y;
        (r2 <= 1.0).then(|| (p, x, y, Vec3::new(x, y, (1.0 - r2).sqrt())))
    })
}

const LUT_N: usize = 4096;

/// sRGB codes of linear values k/(LUT_N − 1).
fn srgb_lut() -> &'static [u8; LUT_N] {
    static LUT: std::sync::OnceLock<[u8; LUT_N]> = std::sync::OnceLock::new();
    LUT.get_or_init(|| std::array::from_fn(|k| srgb(k as f64 / (LUT_N - 1) as f64)))
}

#[inline]
fn lut_srgb(lut: &[u8; LUT_N], v: f64) -> u8 {
    if v.is_nan() || v <= 0.0 {
        return 0;
    }
    lut[((v * (LUT_N - 1) as f64 + 0.5) as usize).min(LUT_N - 1)]
}

/// (θi, θo, Δφ) of light `l` and view `v` in the local frame of the unit normal `n`.
pub fn local_angles(n: Vec3, l: Vec3, v: Vec3) -> (f64, f64, f64) {
    let ci = n.dot(l).clamp(-1.0, 1.0);
    let co = n.dot(v).clamp(-1.0, 1.0);
    let ti = ci.max(0.0).acos();
    let to = co.max(0.0).acos();
    let lt = l - n * ci;
    let vt = v - n * co;
    let (a, b) = (lt.norm(), vt.norm());
    let dphi = if a < 1e-12 || b < 1e-12 {
        0.0
    } else {
        lt.angle_to(vt)
    };
    (ti, to, dphi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pitted::{Exact, Lambert, Surface};

    fn exact(rho: f64, psi_deg: f64) -> Exact {
        Exact::new(Surface::single(rho, psi_deg.to_radians()).unwrap())
    }

    #[test]
    fn plane_curve_is_the_exact_brdf_on_both_sides() {
        let m = exact(0.8, 90.0);
        let c = plane_curve(&m, 30f64.to_radians(), 0.0, 0.0, 181);
        // signed +20° (backward) and −20° (forward): MATH.md's table
        assert!((c[110] - 0.27847463).abs() < 1e-8, "{}", c[110]);
        assert!((c[70] - 0.20887861).abs() < 1e-8, "{}", c[70]);
        assert!(c.iter().all(|v| v.is_finite()));
        // a meridional plane at 90° is mirror symmetric
        let d = plane_curve(&m, 0.9, 0.4, FRAC_PI_2, 41);
        for k in 0..41 {
            assert!((d[k] - d[40 - k]).abs() < 1e-12);
        }
    }

    #[test]
    fn hemisphere_grid_and_lookup() {
        let m = exact(0.9, 60.0);
        let g = hemisphere_grid(&m, 45f64.to_radians(), 11, 13);
        let i = dir(45f64.to_radians(), 0.0);
        let want = m.eval(&i, &dir(0.5f64.asin(), PI / 2.0)).total;
        assert!((g[5 * 13 + 6] - want).abs() < 1e-14);
        assert!((polar_lookup(&g, 11, 13, 0.5, PI / 2.0) - want).abs() < 1e-14);
        let img = hemisphere_rgba(&PolarGrid::new(&g, 11, 13).unwrap(), 64, 0.0, 0.5);
        assert!(PolarGrid::new(&g, 11, 12).is_err());
        assert!(PolarGrid::new(&g[..13], 1, 13).is_err());
        assert_eq!(img.len(), 64 * 64 * 4);
        assert_eq!(img[3], 0); // corner outside the disc
        assert_eq!(img[(32 * 64 + 32) * 4 + 3], 255);
    }

    #[test]
    fn sphere_centre_pixel_is_the_brdf_at_normal_view() {
        let m = exact(0.8, 90.0);
        let light = Vec3::new(0.0, 0.0, 1.0);
        let (img, _) = sphere_rgba(&m, 65, light, 1.0, 17);
        let c = (32 * 65 + 32) * 4;
        // f(0, 0) = 0.25464791 for ρ = 0.8, Ψ = 90° (the pixel is not exactly at the centre)
        let want = srgb(0.25464791);
        assert!(
            (img[c] as i32 - want as i32).abs() <= 1,
            "{} vs {}",
            img[c],
            want
        );
        // Lambert: a plain cosine law
        let l = Lambert::new(1.0).unwrap();
        let (img, _) = sphere_rgba(&l, 33, Vec3::new(1.0, 0.0, 0.0), PI, 9);
        assert_eq!(img[(16 * 33 + 2) * 4], 0, "left limb is dark");
        assert!(img[(16 * 33 + 30) * 4] > 100, "right limb is lit");
    }

    #[test]
    fn interpolated_sphere_matches_the_exact_one() {
        let pit = exact(0.8, 90.0);
        let shallow = exact(0.9, 40.0);
        let on = pitted::OrenNayar::full(0.8, 30f64.to_radians()).unwrap();
        let models: [&dyn Brdf; 3] = [&pit, &shallow, &on];
        for m in models {
            for tl in [0.0f64, 30.0, 60.0, 85.0] {
                let l = Vec3::new(tl.to_radians().sin(), 0.0, tl.to_radians().cos());
                let (img, _) = sphere_rgba(m, 120, l, 2.0, 17);
                let want = sphere_radiance_exact(m, 120, l);
                let mut off = 0;
                for (k, w) in want.iter().enumerate() {
                    let d = (img[4 * k] as i32 - srgb(w * 2.0) as i32).abs();
                    assert!(d <= 40, "{} θl {tl}: pixel {k} off by {d}", m.name());
                    if d > 3 {
                        off += 1;
                    }
                }
                // a few pixels where the limb meets the terminator (both grazing)
                assert!(
                    off * 40 < want.len(),
                    "{} θl {tl}: {off} pixels off",
                    m.name()
                );
            }
        }
    }

    #[test]
    fn local_angles_of_the_frame() {
        let (ti, to, dp) =
            local_angles(Vec3::Z, Vec3::new(0.6, 0.0, 0.8), Vec3::new(0.0, 0.6, 0.8));
        assert!((ti - 0.8f64.acos()).abs() < 1e-12);
        assert!((to - 0.8f64.acos()).abs() < 1e-12);
        assert!((dp - FRAC_PI_2).abs() < 1e-12);
    }
}

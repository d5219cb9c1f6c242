//! `pitted export`: the BRDF tabulated for other tools — the MERL `.binary` format read by BRDF
//! Explorer and many renderers' measured materials, or a CSV grid in (θi, θo, Δφ).
//!
//! One evaluation of the geometry serves the three colour channels: the BRDF is linear in ρ apart
//! from the direction-free interreflection term (MATH.md §2, [`pitted::tabulate`]).

use super::common::SurfaceArgs;
use crate::output::{Slot, Transaction};
use anyhow::{bail, Context, Result};
use pitted::tabulate::AlbedoSeparable;
use pitted::{Direction, Vec3};
use rayon::prelude::*;
use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

/// Table formats.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// MERL binary: int32 (90, 90, 180), then float64 red, green, blue tables (BRDF / scale).
    Merl,
    /// CSV: a regular grid in θi, θo, Δφ (degrees), columns theta_i,phi_i,theta_o,phi_o then the
    /// BRDF (one column, or red,green,blue with --albedo-rgb).
    Csv,
}

/// Arguments of `pitted export`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    /// Per-channel micro-scale albedo "R,G,B", each in [0, 1] (instead of --albedo).
    #[arg(long, value_name = "R,G,B", conflicts_with = "albedo")]
    pub albedo_rgb: Option<String>,
    /// Table format.
    #[arg(long, value_enum)]
    pub format: Format,
    /// Output file, written completely or not at all.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: PathBuf,
    /// CSV: step of θi in degrees, in (0, 90]; the grid runs 0, step, … up to 90.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub theta_i_step: f64,
    /// CSV: step of θo in degrees, in (0, 90].
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub theta_o_step: f64,
    /// CSV: step of Δφ = φo − φi in degrees, in (0, 180]; the grid runs 0, step, … up to 180.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub dphi_step: f64,
}

/// MERL's table resolution: θ_half, θ_diff and φ_diff (over [0°, 180°), by reciprocity).
pub const MERL_THETA_H: usize = 90;
const MERL_THETA_D: usize = 90;
const MERL_PHI_D: usize = 180;
/// MERL's channel scales: stored value = BRDF / scale.
const MERL_SCALES: [f64; 3] = [1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0];
/// Most rows a CSV export writes (about 4 GB of text).
const MAX_CSV_ROWS: f64 = 5e7;

/// Runs `pitted export`.
pub fn run(args: Args) -> Result<()> {
    let albedos = albedos(&args)?;
    let surface =
        args.surface
            .surface_with(args.surface.aperture, albedos[0], args.surface.coverage)?;
    let separable = AlbedoSeparable::new(&surface);
    // The output location is checked before the table is computed (a directory, a missing
    // folder or a file that may not be written fail at once).
    let mut outputs = Transaction::new();
    let slot = outputs.add(&args.output)?;
    let table = Table::new(&args, &separable, albedos)?;
    match args.format {
        Format::Merl => table.write_merl(&mut outputs, slot)?,
        Format::Csv => table.write_csv(&mut outputs, slot)?,
    }
    outputs.commit()
}

/// What both formats tabulate: the BRDF of each colour channel, ρ_c·g(i, e) + multiple(ρ_c),
/// from the albedo-independent single-scattering factor g (MATH.md §4).
struct Table<'a> {
    args: &'a Args,
    separable: &'a AlbedoSeparable,
    albedos: [f64; 3],
    /// The multiply scattered part of each channel.
    multiple: [f64; 3],
}

impl<'a> Table<'a> {
    fn new(args: &'a Args, separable: &'a AlbedoSeparable, albedos: [f64; 3]) -> Result<Self> {
        let multiple = [
            separable.multiple(albedos[0])?,
            separable.multiple(albedos[1])?,
            separable.multiple(albedos[2])?,
        ];
        Ok(Table {
            args,
            separable,
            albedos,
            multiple,
        })
    }

    /// The BRDF of channel `c` where the single-scattering factor is `g`.
    fn brdf(&self, c: usize, g: f64) -> f64 {
        self.albedos[c] * g + self.multiple[c]
    }

    /// The MERL binary table.
    fn write_merl(&self, outputs: &mut Transaction, slot: Slot) -> Result<()> {
        let per_theta_h = MERL_THETA_D * MERL_PHI_D;
        let cells = MERL_THETA_H * per_theta_h;
        let bar = progress_bar(MERL_THETA_H as u64);
        bar.set_message("θ_half rows");
        // The geometric factor of every cell, θ_half rows in parallel.
        let mut factor = vec![0.0f64; cells];
        factor
            .par_chunks_mut(per_theta_h)
            .enumerate()
            .for_each(|(ih, row)| {
                let theta_h = (ih as f64 / MERL_THETA_H as f64).powi(2) * FRAC_PI_2;
                for (id, cells) in row.chunks_mut(MERL_PHI_D).enumerate() {
                    let theta_d = (id as f64).to_radians();
                    // φ_diff and 180° − φ_diff hold the same value: mirroring both directions in the
                    // plane y = 0 and swapping them (isotropy, mirror symmetry and reciprocity,
                    // MATH.md §4) maps one cell onto the other. Half of the row is evaluated.
                    for (ip, cell) in cells.iter_mut().enumerate().take(MERL_PHI_D / 2 + 1) {
                        let (i, e) = merl_directions(theta_h, theta_d, (ip as f64).to_radians());
                        *cell = self
                            .separable
                            .single_factor(&table_direction(i), &table_direction(e));
                    }
                    for ip in MERL_PHI_D / 2 + 1..MERL_PHI_D {
                        cells[ip] = cells[MERL_PHI_D - ip];
                    }
                }
                bar.inc(1);
            });
        bar.finish_and_clear();
        let result = outputs.write_with(slot, |w| {
            for n in [MERL_THETA_H, MERL_THETA_D, MERL_PHI_D] {
                w.write_all(&(n as i32).to_le_bytes())?;
            }
            let mut buf = Vec::with_capacity(per_theta_h * 8);
            for (c, scale) in MERL_SCALES.iter().enumerate() {
                for row in factor.chunks(per_theta_h) {
                    buf.clear();
                    for &g in row {
                        let f = self.brdf(c, g);
                        buf.extend_from_slice(&(f / scale).to_le_bytes());
                    }
                    w.write_all(&buf)?;
                }
            }
            Ok(())
        });
        result.with_context(|| format!("cannot write {}", self.args.output.display()))
    }

    /// The CSV grid: one BRDF column for a grey surface, red, green, blue for --albedo-rgb.
    fn write_csv(&self, outputs: &mut Transaction, slot: Slot) -> Result<()> {
        let thetas_i = grid(self.args.theta_i_step, 90.0, "theta-i-step")?;
        let thetas_o = grid(self.args.theta_o_step, 90.0, "theta-o-step")?;
        let dphis = grid(self.args.dphi_step, 180.0, "dphi-step")?;
        let rows = thetas_i.len() as f64 * thetas_o.len() as f64 * dphis.len() as f64;
        if rows > MAX_CSV_ROWS {
            bail!("the CSV grid would have {rows:.0} rows (at most {MAX_CSV_ROWS:.0}): use larger --theta-i-step, --theta-o-step or --dphi-step");
        }
        let grey = self.args.albedo_rgb.is_none();
        let channels = if grey { 1 } else { 3 };
        let bar = progress_bar(thetas_i.len() as u64);
        bar.set_message("θi rows");
        // One block of text per θi, in parallel.
        let blocks: Vec<Vec<u8>> = thetas_i
            .par_iter()
            .map(|&ti| {
                let mut buf = Vec::new();
                let mut numbers = ryu::Buffer::new();
                let i = Direction::new(ti.to_radians(), 0.0).unwrap_or(Direction::NORMAL);
                for &to in &thetas_o {
                    for &dp in &dphis {
                        let e = Direction::new(to.to_radians(), dp.to_radians())
                            .unwrap_or(Direction::NORMAL);
                        let g = self.separable.single_factor(&i, &e);
                        for x in [ti, 0.0, to, dp] {
                            buf.extend_from_slice(numbers.format(x).as_bytes());
                            buf.push(b',');
                        }
                        for c in 0..channels {
                            let f = self.brdf(c, g);
                            buf.extend_from_slice(numbers.format(f).as_bytes());
                            buf.push(if c + 1 == channels { b'\n' } else { b',' });
                        }
                    }
                }
                bar.inc(1);
                buf
            })
            .collect();
        bar.finish_and_clear();
        let header: &[u8] = if grey {
            b"theta_i,phi_i,theta_o,phi_o,brdf\n"
        } else {
            b"theta_i,phi_i,theta_o,phi_o,red,green,blue\n"
        };
        outputs
            .write_with(slot, |w| {
                w.write_all(header)?;
                for b in &blocks {
                    w.write_all(b)?;
                }
                Ok(())
            })
            .with_context(|| format!("cannot write {}", self.args.output.display()))
    }
}

/// The three channel albedos (equal for a grey surface).
fn albedos(args: &Args) -> Result<[f64; 3]> {
    let Some(text) = &args.albedo_rgb else {
        return Ok([args.surface.albedo; 3]);
    };
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 3 {
        bail!("--albedo-rgb must be R,G,B (three numbers in [0, 1]), got '{text}'");
    }
    let mut out = [0.0; 3];
    for (slot, part) in out.iter_mut().zip(parts) {
        let v: f64 = part
            .trim()
            .parse()
            .with_context(|| format!("--albedo-rgb: '{part}' is not a number"))?;
        if !(0.0..=1.0).contains(&v) {
            bail!("--albedo-rgb: each channel must be in [0, 1], got {v}");
        }
        *slot = v;
    }
    Ok(out)
}

/// The incident and exitant directions of MERL cell (θ_half, θ_diff, φ_diff) (radians), the
/// inverse of the reference reader's `std_coords_to_half_diff_coords` with φ_half = 0: the
/// difference vector rotated by θ_half about the binormal y; the exitant one is the incident one
/// mirrored through the half vector.
pub fn merl_directions(theta_h: f64, theta_d: f64, phi_d: f64) -> (Vec3, Vec3) {
    let (sd, cd) = theta_d.sin_cos();
    let (sp, cp) = phi_d.sin_cos();
    let rotate_y = |x: f64, y: f64, z: f64| {
        let (s, c) = theta_h.sin_cos();
        Vec3::new(x * c + z * s, y, z * c - x * s)
    };
    let incident = rotate_y(sd * cp, sd * sp, cd);
    let exitant = rotate_y(-sd * cp, -sd * sp, cd);
    (incident, exitant)
}

/// A direction of the table; one below the horizon is moved to the horizon along its azimuth
/// (θ = 90°), the continuous extension of the BRDF (see the README's MERL paragraph).
fn table_direction(v: Vec3) -> Direction {
    let theta = v.x.hypot(v.y).atan2(v.z).min(FRAC_PI_2);
    let phi = v.y.atan2(v.x);
    Direction::new(theta, phi).unwrap_or(Direction::NORMAL)
}

fn progress_bar(len: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg} {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// Grid nodes 0, step, 2·step, … ≤ `max` (degrees), after validating `step`.
fn grid(step: f64, max: f64, flag: &str) -> Result<Vec<f64>> {
    if !(step.is_finite() && step > 0.0 && step <= max) {
        bail!("--{flag} must be in (0, {max}] degrees, got {step}");
    }
    let n = (max / step + 1e-9).floor() as usize;
    Ok((0..=n).map(|k| (k as f64 * step).min(max)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reader's forward map (half vector, then the difference vector rotated back by −φ_half
    /// about z and −θ_half about y) recovers the cell angles.
    #[test]
    fn directions_invert_the_half_difference_map() {
        for &(th, td, pd) in &[(0.3, 0.2, 0.5), (1.2, 1.0, 2.9), (0.01, 1.5, 0.0)] {
            let (i, e) = merl_directions(th, td, pd);
            let h = (i + e).normalized();
            assert!((h.z.acos() - th).abs() < 1e-12);
            assert!(h.y.abs() < 1e-12 && h.x >= 0.0);
            let (s, c) = (-th).sin_cos();
            let d = Vec3::new(i.x * c + i.z * s, i.y, i.z * c - i.x * s);
            assert!((d.z.acos() - td).abs() < 1e-12);
            assert!((d.y.atan2(d.x) - pd).abs() < 1e-12);
        }
    }

    #[test]
    fn grid_validation() {
        assert!(grid(f64::NAN, 90.0, "theta-i-step").is_err());
        assert!(grid(0.0, 90.0, "theta-i-step").is_err());
        assert!(grid(100.0, 90.0, "theta-i-step").is_err());
        assert_eq!(grid(30.0, 90.0, "x").unwrap(), vec![0.0, 30.0, 60.0, 90.0]);
        assert_eq!(grid(40.0, 90.0, "x").unwrap(), vec![0.0, 40.0, 80.0]);
    }
}

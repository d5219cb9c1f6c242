//! Albedo per colour channel: grey, linear-sRGB triples, and reflectance spectra.
//!
//! The pit's radiance is not linear in the albedo: the interreflected irradiance
//! `H_diff = ρ sin²Ψ / (4 (1 − ρ sin²(Ψ/2))) cos θi` (MATH.md §2, paper eq. 11) grows faster than ρ,
//! so pits boost high albedos (the colour shift of the paper's fig. 7 discussion). Every albedo is
//! therefore represented as a small set of *albedo samples* `ρ_k` with per-channel weights `w_ck`:
//! any radiometric quantity `q(ρ)` of the surface has the channel value `Σ_k w_ck q(ρ_k)`. For grey
//! and RGB albedos the samples are the channel albedos themselves (weights 0/1). For a spectrum the
//! samples are the spectral albedos at 380, 390, …, 780 nm and the weights integrate them against the
//! CIE 1931 2° colour-matching functions under CIE illuminant D65, followed by the XYZ → linear-sRGB
//! matrix: the image is rendered spectrally, exactly, at the cost of three channels.

use crate::error::Error;

/// First wavelength of the tables, nm.
pub const TABLE_START_NM: f64 = 380.0;
/// Wavelength step of the tables, nm.
pub const TABLE_STEP_NM: f64 = 10.0;
/// Number of tabulated wavelengths (380 to 780 nm).
pub const TABLE_LEN: usize = 41;

/// CIE 1931 2° standard observer colour-matching functions `(x̄, ȳ, z̄)` at 380, 390, …, 780 nm.
const CIE_1931: [[f64; 3]; TABLE_LEN] = [
    [0.001368, 0.000039, 0.006450],
    [0.004243, 0.000120, 0.020050],
    [0.014310, 0.000396, 0.067850],
    [0.043510, 0.001210, 0.207400],
    [0.134380, 0.004000, 0.645600],
    [0.283900, 0.011600, 1.385600],
    [0.348280, 0.023000, 1.747060],
    [0.336200, 0.038000, 1.772110],
    [0.290800, 0.060000, 1.669200],
    [0.195360, 0.090980, 1.287640],
    [0.095640, 0.139020, 0.812950],
    [0.032010, 0.208020, 0.465180],
    [0.004900, 0.323000, 0.272000],
    [0.009300, 0.503000, 0.158200],
    [0.063270, 0.710000, 0.078250],
    [0.165500, 0.862000, 0.042160],
    [0.290400, 0.954000, 0.020300],
    [0.433450, 0.994950, 0.008750],
    [0.594500, 0.995000, 0.003900],
    [0.762100, 0.952000, 0.002100],
    [0.916300, 0.870000, 0.001650],
    [1.026300, 0.757000, 0.001100],
    [1.062200, 0.631000, 0.000800],
    [1.002600, 0.503000, 0.000340],
    [0.854450, 0.381000, 0.000190],
    [0.642400, 0.265000, 0.000050],
    [0.447900, 0.175000, 0.000020],
    [0.283500, 0.107000, 0.000000],
    [0.164900, 0.061000, 0.000000],
    [0.087400, 0.032000, 0.000000],
    [0.046770, 0.017000, 0.000000],
    [0.022700, 0.008210, 0.000000],
    [0.011359, 0.004102, 0.000000],
    [0.005790, 0.002091, 0.000000],
    [0.002899, 0.001047, 0.000000],
    [0.001440, 0.000520, 0.000000],
    [0.000690, 0.000249, 0.000000],
    [0.000332, 0.000120, 0.000000],
    [0.000166, 0.000060, 0.000000],
    [0.000083, 0.000030, 0.000000],
    [0.000042, 0.000015, 0.000000],
];

/// CIE standard illuminant D65, relative spectral power at 380, 390, …, 780 nm (100 at 560 nm).
const D65: [f64; TABLE_LEN] = [
    49.9755, 54.6482, 82.7549, 91.486, 93.4318, 86.6823, 104.865, 117.008, 117.812, 114.861,
    115.923, 108.811, 109.354, 107.802, 104.790, 107.689, 104.405, 104.046, 100.000, 96.3342,
    95.788, 88.6856, 90.0062, 89.5991, 87.6987, 83.2886, 83.6992, 80.0268, 80.2146, 82.2778,
    78.2842, 69.7213, 71.6091, 74.349, 61.604, 69.8856, 75.087, 63.5927, 46.4182, 66.8054, 63.3828,
];

/// XYZ → linear sRGB (IEC 61966-2-1 primaries, D65 white).
const XYZ_TO_LINEAR_SRGB: [[f64; 3]; 3] = [
    [3.2404542, -1.5371385, -0.4985314],
    [-0.9692660, 1.8760108, 0.0415560],
    [0.0556434, -0.2040259, 1.0572252],
];

/// Rec. 709 / sRGB luminance weights of linear R, G, B.
pub const LUMINANCE_WEIGHTS: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// The wavelength (nm) of table entry `k`.
#[inline]
pub fn table_wavelength(k: usize) -> f64 {
    TABLE_START_NM + TABLE_STEP_NM * k as f64
}

/// The tabulated CIE 1931 2° colour-matching functions `(x̄, ȳ, z̄)` at `wavelength_nm`, linearly
/// interpolated in the 10 nm table; zero outside 380–780 nm.
pub fn cie_1931_xyz(wavelength_nm: f64) -> [f64; 3] {
    interpolate_table(wavelength_nm, |k| CIE_1931[k], [0.0; 3])
}

/// CIE illuminant D65 relative spectral power (100 at 560 nm) at `wavelength_nm`, linearly
/// interpolated in the 10 nm table; zero outside 380–780 nm.
pub fn d65(wavelength_nm: f64) -> f64 {
    interpolate_table(wavelength_nm, |k| [D65[k], 0.0, 0.0], [0.0; 3])[0]
}

fn interpolate_table(w: f64, at: impl Fn(usize) -> [f64; 3], outside: [f64; 3]) -> [f64; 3] {
    let t = (w - TABLE_START_NM) / TABLE_STEP_NM;
    if !(t >= 0.0 && t <= (TABLE_LEN - 1) as f64) {
        return outside;
    }
    let k = (t.floor() as usize).min(TABLE_LEN - 2);
    let f = t - k as f64;
    let (a, b) = (at(k), at(k + 1));
    [
        a[0] + f * (b[0] - a[0]),
        a[1] + f * (b[1] - a[1]),
        a[2] + f * (b[2] - a[2]),
    ]
}

/// Converts CIE XYZ (Y = 1 for the reference white) to linear sRGB.
pub fn xyz_to_linear_srgb(xyz: [f64; 3]) -> [f64; 3] {
    let m = &XYZ_TO_LINEAR_SRGB;
    [
        m[0][0] * xyz[0] + m[0][1] * xyz[1] + m[0][2] * xyz[2],
        m[1][0] * xyz[0] + m[1][1] * xyz[1] + m[1][2] * xyz[2],
        m[2][0] * xyz[0] + m[2][1] * xyz[1] + m[2][2] * xyz[2],
    ]
}

/// The sRGB transfer function (IEC 61966-2-1): linear value in [0, 1] → encoded value in [0, 1].
/// Inputs outside [0, 1] are clamped.
#[inline]
pub fn linear_to_srgb(linear: f64) -> f64 {
    let v = linear.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// A linear value encoded as an 8-bit sRGB code value: [`linear_to_srgb`] rounded to 0–255
/// (inputs outside [0, 1] clamped, NaN → 0). The one 8-bit encoder of the report and the explorer.
#[inline]
pub fn srgb8(linear: f64) -> u8 {
    let v = if linear.is_nan() { 0.0 } else { linear };
    (linear_to_srgb(v) * 255.0 + 0.5) as u8
}

/// The viridis colour map (matplotlib's, perceptually uniform) on `t ∈ [0, 1]` as 8-bit sRGB:
/// linear interpolation between its values at t = 0, ¼, ½, ¾, 1 (`t` clamped, NaN → 0). The one
/// colour map of the report's figures and the explorer.
pub fn viridis(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    std::array::from_fn(|c| (STOPS[k][c] + (STOPS[k + 1][c] - STOPS[k][c]) * f).round() as u8)
}

/// The inverse sRGB transfer function: encoded value in [0, 1] → linear value in [0, 1].
#[inline]
pub fn srgb_to_linear(encoded: f64) -> f64 {
    let v = encoded.clamp(0.0, 1.0);
    if v <= 0.040_45 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// CIE XYZ of the tabulated D65 white (Y = 1), by the 10 nm sums.
pub fn d65_white_xyz() -> [f64; 3] {
    let mut xyz = [0.0; 3];
    let mut y = 0.0;
    for k in 0..TABLE_LEN {
        for (c, v) in xyz.iter_mut().enumerate() {
            *v += CIE_1931[k][c] * D65[k];
        }
        y += CIE_1931[k][1] * D65[k];
    }
    xyz.map(|v| v / y)
}

/// A reflectance spectrum: albedo as a function of wavelength, given by points
/// `(wavelength in nm, albedo in [0, 1])` with strictly increasing wavelengths, linearly interpolated
/// between them and held constant beyond the first and last.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralAlbedo {
    points: Vec<(f64, f64)>,
}

impl SpectralAlbedo {
    /// A validated spectrum. Wavelengths must be finite, positive and strictly increasing; albedos in
    /// [0, 1]; at least one point.
    pub fn new(points: Vec<(f64, f64)>) -> Result<SpectralAlbedo, Error> {
        if points.is_empty() {
            return Err(Error::invalid(
                "albedo spectrum",
                "must have at least one (wavelength, albedo) point",
            ));
        }
        let mut previous = 0.0;
        for &(w, a) in &points {
            if !(w.is_finite() && w > 0.0) {
                return Err(Error::out_of_range(
                    "albedo spectrum wavelength (nm)",
                    w,
                    "(0, ∞)",
                ));
            }
            if w <= previous {
                return Err(Error::invalid(
                    "albedo spectrum",
                    format!("wavelengths must increase strictly, got {w} nm after {previous} nm"),
                ));
            }
            previous = w;
            if !(a.is_finite() && (0.0..=1.0).contains(&a)) {
                return Err(Error::out_of_range(
                    format!("albedo spectrum value at {w} nm"),
                    a,
                    "[0, 1]",
                ));
            }
        }
        Ok(SpectralAlbedo { points })
    }
    /// The points `(wavelength nm, albedo)` as given.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }
    /// The albedo at `wavelength_nm` (linear interpolation, constant extrapolation).
    pub fn at(&self, wavelength_nm: f64) -> f64 {
        let p = &self.points;
        if wavelength_nm <= p[0].0 {
            return p[0].1;
        }
        if wavelength_nm >= p[p.len() - 1].0 {
            return p[p.len() - 1].1;
        }
        let k = p.partition_point(|q| q.0 <= wavelength_nm);
        let (w0, a0) = p[k - 1];
        let (w1, a1) = p[k];
        a0 + (a1 - a0) * (wavelength_nm - w0) / (w1 - w0)
    }
    /// The linear-sRGB albedo of a flat Lambertian surface with this spectrum under D65 (each channel
    /// normalised so that a constant spectrum ρ gives (ρ, ρ, ρ)).
    pub fn linear_srgb(&self) -> [f64; 3] {
        let weights = spectral_weights();
        let mut rgb = [0.0; 3];
        for (k, w) in weights.iter().enumerate() {
            let a = self.at(table_wavelength(k));
            for c in 0..3 {
                rgb[c] += w[c] * a;
            }
        }
        rgb
    }
}

/// The per-wavelength channel weights `w_ck` (linear sRGB under D65, white-balanced so that each
/// channel's weights sum to one): `w_ck ∝ (M · (x̄, ȳ, z̄)(λ_k))_c · D65(λ_k)`.
fn spectral_weights() -> [[f64; 3]; TABLE_LEN] {
    let mut w = [[0.0; 3]; TABLE_LEN];
    let mut sums = [0.0; 3];
    for k in 0..TABLE_LEN {
        let rgb = xyz_to_linear_srgb(CIE_1931[k]);
        for c in 0..3 {
            w[k][c] = rgb[c] * D65[k];
            sums[c] += w[k][c];
        }
    }
    // White balance: the tabulated D65 maps to (1, 1, 1) exactly (a correction below 1 %, from
    // the 10 nm sampling and the rounding of the matrix).
    for row in w.iter_mut() {
        for c in 0..3 {
            row[c] /= sums[c];
        }
    }
    w
}

/// Micro-scale albedo, per colour channel.
#[derive(Clone, Debug, PartialEq)]
pub enum Albedo {
    /// One channel, albedo ρ ∈ [0, 1].
    Grey(f64),
    /// Linear-sRGB channel albedos, each in [0, 1].
    Rgb([f64; 3]),
    /// A reflectance spectrum, rendered spectrally and converted to linear sRGB under D65.
    Spectral(SpectralAlbedo),
}

impl Albedo {
    /// Checks the albedo values (each in [0, 1]).
    pub fn validate(&self) -> Result<(), Error> {
        match self {
            Albedo::Grey(a) => check_albedo("albedo", *a),
            Albedo::Rgb(rgb) => {
                check_albedo("albedo (red)", rgb[0])?;
                check_albedo("albedo (green)", rgb[1])?;
                check_albedo("albedo (blue)", rgb[2])
            }
            Albedo::Spectral(_) => Ok(()),
        }
    }
    /// Number of image channels: 1 for grey, 3 (linear sRGB) otherwise.
    pub fn channel_count(&self) -> usize {
        match self {
            Albedo::Grey(_) => 1,
            _ => 3,
        }
    }
    /// The albedo samples and channel weights (see the module documentation).
    pub fn channels(&self) -> Result<AlbedoChannels, Error> {
        self.validate()?;
        Ok(match self {
            Albedo::Grey(a) => AlbedoChannels {
                channel_count: 1,
                samples: vec![(*a, [1.0, 0.0, 0.0])],
            },
            Albedo::Rgb(rgb) => AlbedoChannels {
                channel_count: 3,
                samples: vec![
                    (rgb[0], [1.0, 0.0, 0.0]),
                    (rgb[1], [0.0, 1.0, 0.0]),
                    (rgb[2], [0.0, 0.0, 1.0]),
                ],
            },
            Albedo::Spectral(s) => AlbedoChannels {
                channel_count: 3,
                samples: spectral_weights()
                    .iter()
                    .enumerate()
                    .map(|(k, w)| (s.at(table_wavelength(k)), *w))
                    .collect(),
            },
        })
    }
}

fn check_albedo(name: &'static str, a: f64) -> Result<(), Error> {
    if a.is_finite() && (0.0..=1.0).contains(&a) {
        Ok(())
    } else {
        Err(Error::out_of_range(name, a, "[0, 1]"))
    }
}

/// An albedo as albedo samples `ρ_k` with channel weights `w_ck`: a channel value of any quantity
/// `q(ρ)` is `Σ_k w_ck q(ρ_k)`.
#[derive(Clone, Debug, PartialEq)]
pub struct AlbedoChannels {
    channel_count: usize,
    /// `(ρ_k, [w_0k, w_1k, w_2k])`; unused channels have weight 0.
    samples: Vec<(f64, [f64; 3])>,
}

impl AlbedoChannels {
    /// Number of channels (1 or 3).
    pub fn channel_count(&self) -> usize {
        self.channel_count
    }
    /// The samples `(ρ_k, channel weights)`.
    pub fn samples(&self) -> &[(f64, [f64; 3])] {
        &self.samples
    }
    /// `Σ_k w_ck q(ρ_k)` for every channel (unused channels are 0).
    pub fn combine(&self, mut q: impl FnMut(f64) -> f64) -> [f64; 3] {
        let mut out = [0.0; 3];
        for &(rho, w) in &self.samples {
            let v = q(rho);
            for c in 0..self.channel_count {
                out[c] += w[c] * v;
            }
        }
        out
    }
    /// Like [`AlbedoChannels::combine`] for a fallible quantity.
    pub fn try_combine(
        &self,
        mut q: impl FnMut(f64) -> Result<f64, Error>,
    ) -> Result<[f64; 3], Error> {
        let mut out = [0.0; 3];
        for &(rho, w) in &self.samples {
            let v = q(rho)?;
            for c in 0..self.channel_count {
                out[c] += w[c] * v;
            }
        }
        Ok(out)
    }
    /// The luminance of a channel triple (the value itself for one channel; Rec. 709 weights on
    /// linear sRGB for three).
    #[inline]
    pub fn luminance(&self, values: &[f64; 3]) -> f64 {
        if self.channel_count == 1 {
            values[0]
        } else {
            LUMINANCE_WEIGHTS[0] * values[0]
                + LUMINANCE_WEIGHTS[1] * values[1]
                + LUMINANCE_WEIGHTS[2] * values[2]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_energy_white_is_neutral_in_the_table() {
        // ∫x̄ = ∫ȳ = ∫z̄ for the 1931 observer (illuminant E has chromaticity (1/3, 1/3)).
        let s: [f64; 3] = std::array::from_fn(|c| CIE_1931.iter().map(|row| row[c]).sum::<f64>());
        assert!((s[0] / s[1] - 1.0).abs() < 2e-3, "{s:?}");
        assert!((s[2] / s[1] - 1.0).abs() < 2e-3, "{s:?}");
        assert!((s[1] * 10.0 - 106.857).abs() < 0.05, "{s:?}");
    }

    #[test]
    fn d65_chromaticity() {
        let xyz = d65_white_xyz();
        let sum = xyz[0] + xyz[1] + xyz[2];
        assert!((xyz[0] / sum - 0.3127).abs() < 5e-4, "{xyz:?}");
        assert!((xyz[1] / sum - 0.3290).abs() < 5e-4, "{xyz:?}");
        // and the matrix maps it to nearly (1, 1, 1)
        let rgb = xyz_to_linear_srgb(xyz);
        for c in rgb {
            assert!((c - 1.0).abs() < 0.01, "{rgb:?}");
        }
    }

    #[test]
    fn viridis_ends_and_stops_and_srgb8() {
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(viridis(0.5), [33, 145, 140]);
        assert_eq!(viridis(1.0), [253, 231, 37]);
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        assert_eq!(viridis(7.0), viridis(1.0));
        // halfway between the first two stops
        assert_eq!(viridis(0.125), [64, 42, 112]);
        assert_eq!(srgb8(0.0), 0);
        assert_eq!(srgb8(1.0), 255);
        assert_eq!(srgb8(f64::NAN), 0);
        // 0.5 linear is 0.735357 encoded: 187.5 → 188
        assert_eq!(srgb8(0.5), 188);
    }

    #[test]
    fn srgb_transfer_round_trips() {
        for k in 0..=100 {
            let v = k as f64 / 100.0;
            assert!((srgb_to_linear(linear_to_srgb(v)) - v).abs() < 1e-12);
        }
        assert!((linear_to_srgb(0.5) - 0.735357).abs() < 1e-5);
    }
}

//! Area-weighted radiance histograms (paper §4.2, fig. 14).
//!
//! Every sample of an image covers the same image area, so counting samples is weighting by area.
//! Counts are kept per [`PixelClass`]: in the paper's terms the shadowed cavity is one narrow mode at
//! the diffuse radiance `(ρ/π) H_diff` (MATH.md §2) and the lit cavity a broad mode above it; the
//! plane is a spike at `ρ/π cos θi`. For colour images the histogrammed value is the luminance of
//! linear sRGB (Rec. 709 weights).

use super::PixelClass;
use crate::error::Error;

/// The largest number of bins.
pub const MAX_BINS: usize = 1 << 20;

/// How to bin radiances.
#[derive(Clone, Debug, PartialEq)]
pub struct HistogramSpec {
    /// Number of equal-width bins, 1 to [`MAX_BINS`].
    pub bins: usize,
    /// Radiance range `[lo, hi]` (per unit normal irradiance); `None`: `[0, largest sample]`.
    pub range: Option<(f64, f64)>,
    /// Whether samples of the plane between the pits are counted.
    pub include_plane: bool,
}

impl Default for HistogramSpec {
    /// 64 bins over `[0, largest sample]`, plane included.
    fn default() -> Self {
        HistogramSpec {
            bins: 64,
            range: None,
            include_plane: true,
        }
    }
}

impl HistogramSpec {
    /// Checks the bin count and the range (finite, `lo < hi`).
    pub fn validate(&self) -> Result<(), Error> {
        check_bins(self.bins)?;
        if let Some((lo, hi)) = self.range {
            check_range(lo, hi)?;
        }
        Ok(())
    }
    /// The range to use given the largest sample value (the automatic range is `[0, max]`, or
    /// `[0, 1]` when every sample is zero).
    pub fn resolved_range(&self, largest_sample: f64) -> (f64, f64) {
        match self.range {
            Some(r) => r,
            None if largest_sample > 0.0 && largest_sample.is_finite() => (0.0, largest_sample),
            None => (0.0, 1.0),
        }
    }
    /// An empty histogram with this binning over the range for `largest_sample`.
    pub fn empty(&self, largest_sample: f64) -> Result<RadianceHistogram, Error> {
        let (lo, hi) = self.resolved_range(largest_sample);
        RadianceHistogram::new(self.bins, lo, hi, self.include_plane)
    }
}

fn check_bins(bins: usize) -> Result<(), Error> {
    if bins == 0 || bins > MAX_BINS {
        Err(Error::out_of_range(
            "histogram bins",
            bins as f64,
            format!("[1, {MAX_BINS}]"),
        ))
    } else {
        Ok(())
    }
}

fn check_range(lo: f64, hi: f64) -> Result<(), Error> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(Error::invalid(
            "histogram range",
            format!("must be finite with lo < hi, got [{lo}, {hi}]"),
        ));
    }
    Ok(())
}

/// A histogram of sample radiances over `bins` equal bins of `[lo, hi]` (the last bin closed),
/// with counts per [`PixelClass`] and the samples outside the range kept apart.
#[derive(Clone, Debug, PartialEq)]
pub struct RadianceHistogram {
    lo: f64,
    hi: f64,
    scale: f64,
    include_plane: bool,
    counts: Vec<[u64; 3]>,
    below: [u64; 3],
    above: [u64; 3],
    excluded: u64,
    /// Every counted sample, in range or not, kept as samples are added so that per-bin fractions
    /// cost O(1) and a whole histogram O(samples + bins).
    counted: u64,
}

impl RadianceHistogram {
    /// An empty histogram; `bins` in [1, 2²⁰], `lo < hi` finite (radiance per unit normal
    /// irradiance).
    pub fn new(
        bins: usize,
        lo: f64,
        hi: f64,
        include_plane: bool,
    ) -> Result<RadianceHistogram, Error> {
        check_bins(bins)?;
        check_range(lo, hi)?;
        Ok(RadianceHistogram {
            lo,
            hi,
            scale: bins as f64 / (hi - lo),
            include_plane,
            counts: vec![[0; 3]; bins],
            below: [0; 3],
            above: [0; 3],
            excluded: 0,
            counted: 0,
        })
    }

    /// Counts one sample of radiance `value` showing `class`.
    #[inline]
    pub fn add(&mut self, value: f64, class: PixelClass) {
        let c = class.index();
        if class == PixelClass::Plane && !self.include_plane {
            self.excluded += 1;
            return;
        }
        self.counted += 1;
        if value.is_nan() || value < self.lo {
            self.below[c] += 1;
        } else if value > self.hi {
            self.above[c] += 1;
        } else {
            let k = (((value - self.lo) * self.scale) as usize).min(self.counts.len() - 1);
            self.counts[k][c] += 1;
        }
    }

    /// Adds the counts of `other`, which must have the same bins, range and plane setting.
    pub fn merge(&mut self, other: &RadianceHistogram) -> Result<(), Error> {
        if other.counts.len() != self.counts.len()
            || other.lo != self.lo
            || other.hi != self.hi
            || other.include_plane != self.include_plane
        {
            return Err(Error::invalid(
                "histogram",
                "can only be merged with one of the same bins, range and plane setting",
            ));
        }
        for (a, b) in self.counts.iter_mut().zip(&other.counts) {
            for c in 0..3 {
                a[c] += b[c];
            }
        }
        for c in 0..3 {
            self.below[c] += other.below[c];
            self.above[c] += other.above[c];
        }
        self.excluded += other.excluded;
        self.counted += other.counted;
        Ok(())
    }

    /// Number of bins.
    pub fn bins(&self) -> usize {
        self.counts.len()
    }
    /// The range `[lo, hi]`.
    pub fn range(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }
    /// Whether plane samples are counted.
    pub fn includes_plane(&self) -> bool {
        self.include_plane
    }
    /// Width of one bin (radiance units).
    pub fn bin_width(&self) -> f64 {
        (self.hi - self.lo) / self.counts.len() as f64
    }
    /// Edges `[lo, hi)` of bin `k`.
    pub fn bin_edges(&self, k: usize) -> (f64, f64) {
        let w = self.bin_width();
        (self.lo + k as f64 * w, self.lo + (k + 1) as f64 * w)
    }
    /// Centre of bin `k`.
    pub fn bin_centre(&self, k: usize) -> f64 {
        let (a, b) = self.bin_edges(k);
        0.5 * (a + b)
    }
    /// Sample counts of bin `k` per class (plane, lit, shadowed).
    pub fn counts(&self, k: usize) -> [u64; 3] {
        self.counts[k]
    }
    /// Counted samples below `lo` and above `hi`, per class.
    pub fn out_of_range(&self) -> ([u64; 3], [u64; 3]) {
        (self.below, self.above)
    }
    /// Plane samples left out (when the plane is excluded).
    pub fn excluded_plane_samples(&self) -> u64 {
        self.excluded
    }
    /// All counted samples, in range or not (the area the fractions are relative to).
    pub fn total(&self) -> u64 {
        self.counted
    }
    /// Fraction of the counted area in bin `k` (all classes); 0 for an empty histogram.
    pub fn fraction(&self, k: usize) -> f64 {
        let t = self.total();
        if t == 0 {
            return 0.0;
        }
        let c = self.counts[k];
        (c[0] + c[1] + c[2]) as f64 / t as f64
    }
    /// Fractions of the counted area in bin `k` per class (plane, lit, shadowed).
    pub fn class_fractions(&self, k: usize) -> [f64; 3] {
        let t = self.total().max(1) as f64;
        self.counts[k].map(|c| c as f64 / t)
    }
    /// All bin fractions.
    pub fn fractions(&self) -> Vec<f64> {
        (0..self.bins()).map(|k| self.fraction(k)).collect()
    }
    /// Probability density in bin `k`: fraction / bin width (per radiance unit).
    pub fn density(&self, k: usize) -> f64 {
        self.fraction(k) / self.bin_width()
    }
    /// Fraction of the counted area showing `class`.
    pub fn class_share(&self, class: PixelClass) -> f64 {
        let c = class.index();
        let n: u64 = self.counts.iter().map(|b| b[c]).sum::<u64>() + self.below[c] + self.above[c];
        n as f64 / self.total().max(1) as f64
    }
    /// The bin with the most samples of `class` (`None` when it has none in range).
    pub fn mode_bin(&self, class: PixelClass) -> Option<usize> {
        let c = class.index();
        let (k, n) = self
            .counts
            .iter()
            .enumerate()
            .max_by_key(|(k, b)| (b[c], std::cmp::Reverse(*k)))?;
        (n[c] > 0).then_some(k)
    }
    /// Mean radiance from the bin centres (in-range samples only).
    pub fn mean_of_bins(&self) -> f64 {
        let mut n = 0u64;
        let mut s = 0.0;
        for (k, c) in self.counts.iter().enumerate() {
            let m = c[0] + c[1] + c[2];
            n += m;
            s += m as f64 * self.bin_centre(k);
        }
        if n == 0 {
            0.0
        } else {
            s / n as f64
        }
    }
}

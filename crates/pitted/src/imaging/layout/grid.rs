//! The overlap test of the layouts: a uniform grid of linked lists over the periodic patch, so
//! that a new disc is compared with the discs of the neighbouring cells only.

use super::{wrap_delta, PlacedPit};

/// Up to three distinct cell indices `i − 1, i, i + 1` modulo `n`.
#[inline]
fn neighbours(i: usize, n: usize, reach: usize) -> impl Iterator<Item = usize> {
    let span = (2 * reach + 1).min(n);
    let start = (i + n * (reach / n + 1) - reach) % n;
    (0..span).map(move |k| (start + k) % n)
}

/// A uniform grid of linked lists over the periodic patch, cells at least `cell` wide; discs
/// "overlap" when their centres are closer than `spacing` times the mean of their diameters.
pub(super) struct OverlapGrid {
    spacing: f64,
    nx: usize,
    ny: usize,
    cw: f64,
    ch: f64,
    head: Vec<u32>,
    next: Vec<u32>,
    width: f64,
    height: f64,
}

const EMPTY: u32 = u32::MAX;

impl OverlapGrid {
    pub(super) fn new(width: f64, height: f64, cell: f64, spacing: f64) -> OverlapGrid {
        // at most 2²⁵ cells (128 MiB of list heads)
        let cell = cell.max((width * height / (1u64 << 25) as f64).sqrt());
        let nx = ((width / cell).floor() as usize).max(1);
        let ny = ((height / cell).floor() as usize).max(1);
        OverlapGrid {
            spacing,
            nx,
            ny,
            cw: width / nx as f64,
            ch: height / ny as f64,
            head: vec![EMPTY; nx * ny],
            next: Vec::new(),
            width,
            height,
        }
    }
    #[inline]
    fn cell(&self, x: f64, y: f64) -> (usize, usize) {
        (
            ((x / self.cw) as usize).min(self.nx - 1),
            ((y / self.ch) as usize).min(self.ny - 1),
        )
    }
    pub(super) fn insert(&mut self, index: usize, x: f64, y: f64) {
        let (i, j) = self.cell(x, y);
        if self.next.len() <= index {
            self.next.resize(index + 1, EMPTY);
        }
        self.next[index] = self.head[j * self.nx + i];
        self.head[j * self.nx + i] = index as u32;
    }
    /// An earlier pit that a disc of diameter `d` at `(x, y)` would overlap.
    pub(super) fn overlapping(&self, pits: &[PlacedPit], x: f64, y: f64, d: f64) -> Option<usize> {
        let (i, j) = self.cell(x, y);
        for jj in neighbours(j, self.ny, 1) {
            for ii in neighbours(i, self.nx, 1) {
                let mut k = self.head[jj * self.nx + ii];
                while k != EMPTY {
                    let p = &pits[k as usize];
                    let dx = wrap_delta(x - p.x, self.width);
                    let dy = wrap_delta(y - p.y, self.height);
                    let s = 0.5 * self.spacing * (d + p.diameter);
                    if dx * dx + dy * dy < s * s * (1.0 - 1e-12) {
                        return Some(k as usize);
                    }
                    k = self.next[k as usize];
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbour_cells_are_distinct() {
        let v: Vec<usize> = neighbours(0, 5, 1).collect();
        assert_eq!(v, vec![4, 0, 1]);
        let v: Vec<usize> = neighbours(1, 2, 1).collect();
        assert_eq!(v.len(), 2);
        let v: Vec<usize> = neighbours(0, 1, 2).collect();
        assert_eq!(v, vec![0]);
        let v: Vec<usize> = neighbours(6, 7, 2).collect();
        assert_eq!(v, vec![4, 5, 6, 0, 1]);
    }
}

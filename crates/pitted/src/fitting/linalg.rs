//! Small dense linear algebra for the fitters: Cholesky with a partially pivoted Gaussian
//! elimination fallback for the Levenberg–Marquardt steps, a pivoted-Cholesky inverse for the
//! covariance of possibly unidentifiable parameters, and Householder least squares for the
//! Lawson–Hanson subproblems. Matrices are row-major `Vec<f64>`; sizes are tens at most.

/// Lower-triangular Cholesky factor `L` of the symmetric positive definite `n × n` matrix `a`
/// (`a = L Lᵀ`), or `None` when a pivot is not positive (relative to the largest diagonal).
pub(crate) fn cholesky(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let scale = (0..n).map(|k| a[k * n + k].abs()).fold(0.0, f64::max);
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if d.is_nan() || d <= 1e-14 * scale || !d.is_finite() {
            return None;
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / d;
        }
    }
    Some(l)
}

/// Solves `L Lᵀ x = b` given the Cholesky factor.
pub(crate) fn cholesky_solve(l: &[f64], n: usize, b: &[f64]) -> Vec<f64> {
    let mut y = b.to_vec();
    for i in 0..n {
        for k in 0..i {
            y[i] -= l[i * n + k] * y[k];
        }
        y[i] /= l[i * n + i];
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            y[i] -= l[k * n + i] * y[k];
        }
        y[i] /= l[i * n + i];
    }
    y
}

/// Solves the square system `a x = b` by Gaussian elimination with partial pivoting; `None`
/// when it is singular to working precision.
pub(crate) fn solve_pivoted(a: &[f64], n: usize, b: &[f64]) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    let scale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for col in 0..n {
        let pivot =
            (col..n).max_by(|&i, &j| m[i * n + col].abs().total_cmp(&m[j * n + col].abs()))?;
        let magnitude = m[pivot * n + col].abs();
        if magnitude.is_nan() || magnitude <= 1e-14 * scale {
            return None;
        }
        if pivot != col {
            for k in 0..n {
                m.swap(pivot * n + k, col * n + k);
            }
            x.swap(pivot, col);
        }
        for row in col + 1..n {
            let f = m[row * n + col] / m[col * n + col];
            if f != 0.0 {
                for k in col..n {
                    m[row * n + k] -= f * m[col * n + k];
                }
                x[row] -= f * x[col];
            }
        }
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            x[i] -= m[i * n + k] * x[k];
        }
        x[i] /= m[i * n + i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Solves the symmetric positive (semi)definite system `a x = b`: Cholesky first, the pivoted
/// elimination when Cholesky meets a non-positive pivot.
pub(crate) fn solve_symmetric(a: &[f64], n: usize, b: &[f64]) -> Option<Vec<f64>> {
    match cholesky(a, n) {
        Some(l) => Some(cholesky_solve(&l, n, b)),
        None => solve_pivoted(a, n, b),
    }
}

/// The inverse of a symmetric positive semidefinite `n × n` matrix `a` (a normal matrix `JᵀJ`)
/// restricted to its identifiable parameters.
///
/// The matrix is first scaled to unit diagonal (a correlation matrix, so that the tolerance does
/// not depend on the parameters' units). A Cholesky factorisation with diagonal pivoting then picks
/// parameters in order of largest remaining variance and stops when the remaining diagonal falls
/// below `tolerance` (1e-10 means a variance inflation of 10¹⁰): the parameters not picked are
/// not identifiable from the data. Returns the inverse (row-major, entries of unidentifiable
/// parameters are 0 off the diagonal and `+∞` on it) and the identifiable flags.
pub(crate) fn inverse_identifiable(a: &[f64], n: usize, tolerance: f64) -> (Vec<f64>, Vec<bool>) {
    let d: Vec<f64> = (0..n).map(|k| a[k * n + k].max(0.0).sqrt()).collect();
    let mut identifiable: Vec<bool> = d.iter().map(|&v| v > 0.0 && v.is_finite()).collect();
    // Correlation-scaled copy.
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            if identifiable[i] && identifiable[j] {
                c[i * n + j] = a[i * n + j] / (d[i] * d[j]);
            }
        }
    }
    // Pivoted Cholesky on the identifiable candidates: the Schur complement's diagonal.
    let candidates: Vec<usize> = (0..n).filter(|&k| identifiable[k]).collect();
    let mut chosen: Vec<usize> = Vec::new();
    let mut residual = c.clone();
    let mut remaining = candidates.clone();
    while !remaining.is_empty() {
        let (pos, &best) = remaining
            .iter()
            .enumerate()
            .max_by(|x, y| residual[x.1 * n + x.1].total_cmp(&residual[y.1 * n + y.1]))
            .expect("non-empty");
        let pivot = residual[best * n + best];
        if pivot.is_nan() || pivot <= tolerance {
            break;
        }
        remaining.remove(pos);
        // Schur complement update of the remaining block.
        for &i in &remaining {
            for &j in &remaining {
                residual[i * n + j] -= residual[i * n + best] * residual[best * n + j] / pivot;
            }
        }
        chosen.push(best);
    }
    for k in remaining {
        identifiable[k] = false;
    }
    chosen.sort_unstable();
    let m = chosen.len();
    let mut sub = vec![0.0; m * m];
    for (a_, &i) in chosen.iter().enumerate() {
        for (b_, &j) in chosen.iter().enumerate() {
            sub[a_ * m + b_] = c[i * n + j];
        }
    }
    let mut inverse = vec![0.0; n * n];
    for k in 0..n {
        if !identifiable[k] {
            inverse[k * n + k] = f64::INFINITY;
        }
    }
    if m > 0 {
        let columns: Option<Vec<Vec<f64>>> = match cholesky(&sub, m) {
            Some(l) => Some(
                (0..m)
                    .map(|k| {
                        let mut e = vec![0.0; m];
                        e[k] = 1.0;
                        cholesky_solve(&l, m, &e)
                    })
                    .collect(),
            ),
            None => (0..m)
                .map(|k| {
                    let mut e = vec![0.0; m];
                    e[k] = 1.0;
                    solve_pivoted(&sub, m, &e)
                })
                .collect(),
        };
        match columns {
            Some(cols) => {
                for (b_, &j) in chosen.iter().enumerate() {
                    for (a_, &i) in chosen.iter().enumerate() {
                        inverse[i * n + j] = cols[b_][a_] / (d[i] * d[j]);
                    }
                }
            }
            None => {
                for &k in &chosen {
                    identifiable[k] = false;
                    inverse[k * n + k] = f64::INFINITY;
                }
            }
        }
    }
    (inverse, identifiable)
}

/// Least-squares solution of `A x ≈ b` by Householder QR, `A` given as `columns` (each of length
/// `m`). A column whose remaining norm is negligible (below `1e-13` of the largest column norm) is
/// treated as dependent and gets `x = 0`.
pub(crate) fn householder_least_squares(columns: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let k = columns.len();
    let m = b.len();
    let mut a: Vec<Vec<f64>> = columns.to_vec();
    let mut rhs = b.to_vec();
    let largest = a
        .iter()
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    // `pivot_row[j]`: the row of R holding column j's diagonal, `None` for a dependent column.
    let mut pivot_row: Vec<Option<usize>> = vec![None; k];
    let mut diag = vec![0.0; k];
    let mut row = 0;
    for j in 0..k {
        if row >= m {
            break;
        }
        let norm = a[j][row..].iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm.is_nan() || norm <= 1e-13 * largest {
            continue;
        }
        let alpha = if a[j][row] > 0.0 { -norm } else { norm };
        // Householder vector v = x − α e₁ reflects column j's tail onto α e₁.
        let mut v: Vec<f64> = a[j][row..].to_vec();
        v[0] -= alpha;
        let vnorm2: f64 = v.iter().map(|x| x * x).sum();
        if vnorm2 > 0.0 {
            let apply = |col: &mut [f64]| {
                let s: f64 = col.iter().zip(&v).map(|(c, v)| c * v).sum::<f64>() * 2.0 / vnorm2;
                for (c, v) in col.iter_mut().zip(&v) {
                    *c -= s * v;
                }
            };
            for col in a.iter_mut().skip(j + 1) {
                apply(&mut col[row..]);
            }
            apply(&mut rhs[row..]);
        }
        diag[j] = alpha;
        pivot_row[j] = Some(row);
        row += 1;
    }
    let mut x = vec![0.0; k];
    for j in (0..k).rev() {
        let Some(r) = pivot_row[j] else { continue };
        let mut s = rhs[r];
        for (i, col) in a.iter().enumerate().skip(j + 1) {
            if pivot_row[i].is_some() {
                s -= col[r] * x[i];
            }
        }
        x[j] = s / diag[j];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_spd_system() {
        let a = [4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0];
        let x_true = [1.0, -2.0, 0.5];
        let b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x_true[j]).sum())
            .collect();
        let x = solve_symmetric(&a, 3, &b).unwrap();
        for k in 0..3 {
            assert!((x[k] - x_true[k]).abs() < 1e-14);
        }
        // indefinite: Cholesky fails, pivoted elimination still solves it
        let a = [0.0, 1.0, 1.0, 0.0];
        assert!(cholesky(&a, 2).is_none());
        let x = solve_symmetric(&a, 2, &[2.0, 3.0]).unwrap();
        assert_eq!(x, vec![3.0, 2.0]);
        assert!(solve_pivoted(&[1.0, 2.0, 2.0, 4.0], 2, &[1.0, 1.0]).is_none());
    }

    #[test]
    fn identifiable_inverse_of_singular_normal_matrix() {
        // Parameters 0 and 1 enter only through their sum; parameter 2 is independent.
        let j = [[1.0, 1.0, 0.5], [2.0, 2.0, -1.0], [0.5, 0.5, 3.0]];
        let mut a = [0.0; 9];
        for r in &j {
            for p in 0..3 {
                for q in 0..3 {
                    a[p * 3 + q] += r[p] * r[q];
                }
            }
        }
        let (inv, ok) = inverse_identifiable(&a, 3, 1e-10);
        assert_eq!(ok.iter().filter(|&&b| b).count(), 2);
        assert!(ok[2]);
        let dropped = if ok[0] { 1 } else { 0 };
        assert!(inv[dropped * 3 + dropped].is_infinite());
        // the kept 2×2 block is the inverse of a's block
        let kept = 1 - dropped;
        let (p, q) = (kept, 2);
        let det = a[p * 3 + p] * a[q * 3 + q] - a[p * 3 + q] * a[q * 3 + p];
        assert!((inv[p * 3 + p] - a[q * 3 + q] / det).abs() < 1e-12 * inv[p * 3 + p].abs());
        assert!((inv[q * 3 + q] - a[p * 3 + p] / det).abs() < 1e-12 * inv[q * 3 + q].abs());
        // non-singular: the true inverse
        let a = [2.0, 1.0, 1.0, 3.0];
        let (inv, ok) = inverse_identifiable(&a, 2, 1e-10);
        assert!(ok.iter().all(|&b| b));
        let expect = [0.6, -0.2, -0.2, 0.4];
        for k in 0..4 {
            assert!((inv[k] - expect[k]).abs() < 1e-14);
        }
    }

    #[test]
    fn householder_matches_normal_equations() {
        let cols = vec![vec![1.0, 1.0, 1.0, 1.0], vec![0.0, 1.0, 2.0, 3.0]];
        let b = [1.0, 3.0, 4.0, 8.0];
        let x = householder_least_squares(&cols, &b);
        // straight-line fit by hand: slope = Sxy/Sxx about the means
        let (mx, my) = (1.5, 4.0);
        let sxy: f64 = (0..4).map(|i| (i as f64 - mx) * (b[i] - my)).sum();
        let sxx: f64 = (0..4).map(|i| (i as f64 - mx).powi(2)).sum();
        let slope = sxy / sxx;
        assert!((x[1] - slope).abs() < 1e-14);
        assert!((x[0] - (my - slope * mx)).abs() < 1e-14);
        // a duplicated column is dependent and gets zero
        let cols = vec![cols[0].clone(), cols[0].clone()];
        let x = householder_least_squares(&cols, &b);
        assert!((x[0] - 4.0).abs() < 1e-14 && x[1] == 0.0);
    }
}

//! Banded matrices: symmetric ones ([`SymBand`]) with assembly, the product A x and the
//! Cholesky factor A = L L^T; general ones ([`Band`]) with the product and the LU factor
//! without pivoting (the moving-frame static beam, `statics.rs`).
//!
//! Only the lower band is stored: row i holds A[i][i - k] for k = 0..=b (k = 0 the diagonal), so
//! an n x n matrix of half-bandwidth b takes n (b + 1) numbers. The Cholesky factor of a banded
//! SPD matrix has the same band (no fill-in outside it), which is why a Hermite beam with
//! b = 3 factors and solves in O(n) (Golub & Van Loan, Matrix Computations, 4th ed., sec. 4.3).

/// A pivot of the Cholesky factorisation that was not positive: the matrix is not SPD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotPositiveDefinite {
    /// Row at which the factorisation broke down.
    pub row: usize,
    /// The offending pivot L[row][row]^2.
    pub pivot: f64,
}

/// A symmetric n x n matrix with half-bandwidth `b`, lower band stored row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct SymBand {
    n: usize,
    b: usize,
    data: Vec<f64>,
}

impl SymBand {
    /// The zero matrix.
    pub fn zeros(n: usize, b: usize) -> SymBand {
        SymBand {
            n,
            b,
            data: vec![0.0; n * (b + 1)],
        }
    }

    #[inline]
    fn at(&self, i: usize, k: usize) -> f64 {
        self.data[i * (self.b + 1) + k]
    }

    #[inline]
    fn at_mut(&mut self, i: usize, k: usize) -> &mut f64 {
        &mut self.data[i * (self.b + 1) + k]
    }

    /// A[i][j] += value for i, j inside the band (either triangle; the symmetric entry is the
    /// same storage). Entries outside the band are a caller error and are ignored.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        let (hi, lo) = if i >= j { (i, j) } else { (j, i) };
        if hi - lo <= self.b && hi < self.n {
            *self.at_mut(hi, hi - lo) += value;
        }
    }

    /// Replaces row and column i by those of the identity: a clamped degree of freedom, whose
    /// equation becomes x_i = rhs_i.
    pub fn clamp(&mut self, i: usize) {
        self.clamp_to(i, 1.0);
    }

    /// Zeroes row and column i but for the diagonal entry, set to `diagonal` (0 for the
    /// damping of a clamped degree of freedom).
    pub fn clamp_to(&mut self, i: usize, diagonal: f64) {
        for k in 0..=self.b {
            *self.at_mut(i, k) = 0.0;
            if i + k < self.n {
                *self.at_mut(i + k, k) = 0.0;
            }
        }
        *self.at_mut(i, 0) = diagonal;
    }

    /// alpha A + beta B for matrices of the same shape.
    pub fn combine(alpha: f64, a: &SymBand, beta: f64, b: &SymBand) -> SymBand {
        debug_assert!(a.n == b.n && a.b == b.b);
        SymBand {
            n: a.n,
            b: a.b,
            data: a
                .data
                .iter()
                .zip(&b.data)
                .map(|(x, y)| alpha * x + beta * y)
                .collect(),
        }
    }

    /// y = A x, row by row: the lower band of row i, and its transpose scattered upward.
    pub fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        let w = self.b + 1;
        y[..self.n].iter_mut().for_each(|v| *v = 0.0);
        for (i, row) in self.data.chunks_exact(w).enumerate().take(self.n) {
            let mut s = row[0] * x[i];
            for k in 1..w.min(i + 1) {
                // A[i][i-k] acts in row i on x[i-k] and, by symmetry, in row i-k on x[i].
                s += row[k] * x[i - k];
                y[i - k] += row[k] * x[i];
            }
            y[i] += s;
        }
    }

    /// The Cholesky factor A = L L^T (band algorithm, Golub & Van Loan Alg. 4.3.5).
    pub fn cholesky(&self) -> Result<BandCholesky, NotPositiveDefinite> {
        let (n, b) = (self.n, self.b);
        let mut l = SymBand::zeros(n, b);
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            for j in j0..=i {
                // s = A[i][j] - sum_m L[i][m] L[j][m] over the columns both rows share.
                let mut s = self.at(i, i - j);
                let m0 = j0.max(j.saturating_sub(b));
                for m in m0..j {
                    s -= l.at(i, i - m) * l.at(j, j - m);
                }
                if i == j {
                    if !(s > 0.0 && s.is_finite()) {
                        return Err(NotPositiveDefinite { row: i, pivot: s });
                    }
                    *l.at_mut(i, 0) = s.sqrt();
                } else {
                    *l.at_mut(i, i - j) = s / l.at(j, 0);
                }
            }
        }
        let inv_diag = (0..n).map(|i| 1.0 / l.at(i, 0)).collect();
        Ok(BandCholesky { l, inv_diag })
    }
}

/// The Cholesky factor L of a banded SPD matrix (lower band, same layout as [`SymBand`]), with
/// the reciprocals of its diagonal.
#[derive(Debug, Clone, PartialEq)]
pub struct BandCholesky {
    l: SymBand,
    inv_diag: Vec<f64>,
}

impl BandCholesky {
    /// Solves A x = rhs in place: L y = rhs forward, then L^T x = y backward.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        self.solve_many([x]);
    }

    /// Solves A x_r = rhs_r in place for R right-hand sides at once. Each sweep is a chain of
    /// dependent multiply-adds, so one right-hand side is latency-bound; R independent chains
    /// interleaved in one pass overlap in the pipeline (three at once cost little more than
    /// one). Both sweeps read L row by row: the backward one is column-oriented (once x_i is
    /// final, its multiples L[i][i-k] x_i are removed from the rows above).
    pub fn solve_many<const R: usize>(&self, mut xs: [&mut [f64]; R]) {
        let (n, w) = (self.l.n, self.l.b + 1);
        let rows = self.l.data.chunks_exact(w);
        for (i, (row, inv)) in rows.clone().zip(&self.inv_diag).enumerate().take(n) {
            for x in xs.iter_mut() {
                let mut s = x[i];
                for k in 1..w.min(i + 1) {
                    s -= row[k] * x[i - k];
                }
                x[i] = s * inv;
            }
        }
        for (i, (row, inv)) in rows.zip(&self.inv_diag).enumerate().take(n).rev() {
            for x in xs.iter_mut() {
                let xi = x[i] * inv;
                x[i] = xi;
                for k in 1..w.min(i + 1) {
                    x[i - k] -= row[k] * xi;
                }
            }
        }
    }

    /// Solves A x_r = rhs_r in place for any number of right-hand sides, three at a time
    /// ([`BandCholesky::solve_many`]; each right-hand side's arithmetic does not depend on
    /// the grouping).
    pub fn solve_all(&self, xs: &mut [Vec<f64>]) {
        for chunk in xs.chunks_mut(3) {
            match chunk {
                [a, b, c] => self.solve_many([a, b, c]),
                [a, b] => self.solve_many([a, b]),
                [a] => self.solve_many([a]),
                _ => {}
            }
        }
    }
}

/// A general n x n matrix with lower and upper half-bandwidth `b`, stored row by row: row i
/// holds A[i][i - b ..= i + b] (entries outside the matrix are zero).
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    n: usize,
    b: usize,
    data: Vec<f64>,
}

impl Band {
    /// The zero matrix.
    pub fn zeros(n: usize, b: usize) -> Band {
        Band {
            n,
            b,
            data: vec![0.0; n * (2 * b + 1)],
        }
    }

    #[inline]
    fn index(&self, i: usize, j: usize) -> usize {
        i * (2 * self.b + 1) + self.b + j - i
    }

    /// A[i][j] += value for |i - j| <= b; entries outside the band are a caller error and are
    /// ignored.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        if i.abs_diff(j) <= self.b && i < self.n && j < self.n {
            let k = self.index(i, j);
            self.data[k] += value;
        }
    }

    /// Replaces row and column i by those of the identity (a clamped degree of freedom).
    pub fn clamp(&mut self, i: usize) {
        let (lo, hi) = (i.saturating_sub(self.b), (i + self.b).min(self.n - 1));
        for j in lo..=hi {
            let (row, col) = (self.index(i, j), self.index(j, i));
            self.data[row] = 0.0;
            self.data[col] = 0.0;
        }
        let k = self.index(i, i);
        self.data[k] = 1.0;
    }

    /// y = A x.
    pub fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        for i in 0..self.n {
            let (lo, hi) = (i.saturating_sub(self.b), (i + self.b).min(self.n - 1));
            y[i] = (lo..=hi).map(|j| self.data[self.index(i, j)] * x[j]).sum();
        }
    }

    /// The factor A = L U without pivoting (L unit lower, U upper, both in the band: band
    /// Gaussian elimination, Golub & Van Loan, Matrix Computations, 4th ed., sec. 4.3). It
    /// exists, with bounded growth, when the symmetric part (A + A^T) / 2 is positive definite
    /// (ibid., sec. 4.2, unsymmetric positive definite systems), and its pivots are then
    /// positive (each Schur complement keeps a positive definite symmetric part): a
    /// zero, negative or non-finite pivot is refused (the symmetric part is then not positive
    /// definite, or nearly not).
    pub fn lu(&self) -> Result<BandLu, NotPositiveDefinite> {
        let (n, b) = (self.n, self.b);
        let mut a = self.clone();
        for k in 0..n {
            let pivot = a.data[a.index(k, k)];
            if !(pivot > 0.0 && pivot.is_finite()) {
                return Err(NotPositiveDefinite { row: k, pivot });
            }
            let last = (k + b).min(n - 1);
            for i in k + 1..=last {
                let ik = a.index(i, k);
                let l = a.data[ik] / pivot;
                a.data[ik] = l;
                for j in k + 1..=last {
                    let (ij, kj) = (a.index(i, j), a.index(k, j));
                    a.data[ij] -= l * a.data[kj];
                }
            }
        }
        Ok(BandLu { lu: a })
    }
}

/// The factors L U of a [`Band`] matrix, stored in its layout (L's unit diagonal implied).
#[derive(Debug, Clone, PartialEq)]
pub struct BandLu {
    lu: Band,
}

impl BandLu {
    /// Solves A x = rhs in place: L y = rhs forward, then U x = y backward.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (a, n, b) = (&self.lu, self.lu.n, self.lu.b);
        for i in 0..n {
            for j in i.saturating_sub(b)..i {
                x[i] -= a.data[a.index(i, j)] * x[j];
            }
        }
        for i in (0..n).rev() {
            for j in i + 1..=(i + b).min(n - 1) {
                x[i] -= a.data[a.index(i, j)] * x[j];
            }
            x[i] /= a.data[a.index(i, i)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A diagonally dominant SPD test matrix with half-bandwidth 3 and its dense copy.
    fn sample(n: usize) -> (SymBand, Vec<Vec<f64>>) {
        let mut a = SymBand::zeros(n, 3);
        let mut dense = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in i.saturating_sub(3)..=i {
                let v = if i == j {
                    10.0 + i as f64
                } else {
                    1.0 / (1.0 + (i + 2 * j) as f64)
                };
                a.add(i, j, v);
                dense[i][j] = v;
                dense[j][i] = v;
            }
        }
        (a, dense)
    }

    #[test]
    fn product_matches_the_dense_matrix() {
        let (a, dense) = sample(9);
        let x: Vec<f64> = (0..9).map(|i| (i as f64).sin()).collect();
        let mut y = vec![0.0; 9];
        a.mul_into(&x, &mut y);
        for i in 0..9 {
            let want: f64 = (0..9).map(|j| dense[i][j] * x[j]).sum();
            // Nine terms of size ~20: a few ulps.
            assert!((y[i] - want).abs() < 1e-13, "{i}: {} vs {want}", y[i]);
        }
    }

    #[test]
    fn cholesky_solve_inverts_the_product() {
        let (a, _) = sample(12);
        let x: Vec<f64> = (0..12).map(|i| 1.0 + (i as f64).cos()).collect();
        let mut y = vec![0.0; 12];
        a.mul_into(&x, &mut y);
        let chol = a.cholesky().unwrap();
        let (mut y2, mut y3) = (y.clone(), y.iter().map(|v| 2.0 * v).collect::<Vec<_>>());
        chol.solve_in_place(&mut y);
        chol.solve_many([&mut y2, &mut y3]);
        for i in 0..12 {
            // Condition number about 2 (diagonal dominance): rounding only.
            assert!((y[i] - x[i]).abs() < 1e-14, "{i}");
            assert_eq!(y2[i], y[i]);
            assert!((y3[i] - 2.0 * x[i]).abs() < 2e-14, "{i}");
        }
    }

    #[test]
    fn clamp_decouples_the_row_and_indefinite_is_refused() {
        let (mut a, _) = sample(6);
        a.clamp(2);
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let mut y = [0.0; 6];
        a.mul_into(&x, &mut y);
        assert_eq!(y[2], 3.0);
        a.add(4, 4, -100.0);
        assert_eq!(a.cholesky().unwrap_err().row, 4);
    }

    #[test]
    fn solve_all_matches_one_at_a_time() {
        let (a, _) = sample(10);
        let chol = a.cholesky().unwrap();
        let rhs: Vec<Vec<f64>> = (0..5)
            .map(|r| (0..10).map(|i| ((r * 10 + i) as f64).sin()).collect())
            .collect();
        let mut all = rhs.clone();
        chol.solve_all(&mut all);
        for (x, mut y) in all.into_iter().zip(rhs) {
            chol.solve_in_place(&mut y);
            // Grouping does not change any right-hand side's arithmetic: bit for bit.
            assert_eq!(x, y);
        }
    }

    /// A nonsymmetric matrix with half-bandwidth 2 and a positive definite symmetric part, and
    /// its dense copy.
    fn general(n: usize) -> (Band, Vec<Vec<f64>>) {
        let mut a = Band::zeros(n, 2);
        let mut dense = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in i.saturating_sub(2)..(i + 3).min(n) {
                let v = if i == j {
                    8.0 + i as f64
                } else {
                    // A skew part of size 1 on top of a small symmetric one.
                    0.3 / (1.0 + (i + j) as f64) + (j as f64 - i as f64).signum()
                };
                a.add(i, j, v);
                dense[i][j] = v;
            }
        }
        (a, dense)
    }

    #[test]
    fn general_band_product_and_lu_solve_match_the_dense_matrix() {
        let n = 11;
        let (mut a, mut dense) = general(n);
        let x: Vec<f64> = (0..n).map(|i| 1.0 - 0.4 * (i as f64).cos()).collect();
        let mut y = vec![0.0; n];
        a.mul_into(&x, &mut y);
        for i in 0..n {
            let want: f64 = (0..n).map(|j| dense[i][j] * x[j]).sum();
            assert!((y[i] - want).abs() < 1e-13, "{i}: {} vs {want}", y[i]);
        }
        a.lu().unwrap().solve_in_place(&mut y);
        for i in 0..n {
            // Diagonally dominant (condition number about 3): rounding only.
            assert!((y[i] - x[i]).abs() < 1e-14, "{i}: {} vs {}", y[i], x[i]);
        }
        a.clamp(4);
        for k in 0..n {
            dense[4][k] = 0.0;
            dense[k][4] = 0.0;
        }
        dense[4][4] = 1.0;
        a.mul_into(&x, &mut y);
        assert_eq!(y[4], x[4]);
        let want3: f64 = (0..n).map(|j| dense[3][j] * x[j]).sum();
        assert!((y[3] - want3).abs() < 1e-13);
        a.add(6, 6, -100.0);
        assert_eq!(a.lu().unwrap_err().row, 6);
    }
}

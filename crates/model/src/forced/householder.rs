//! Householder triangularisation for the tall least-squares problems of the vector fit, on
//! nalgebra's column-major storage with the reflections applied column by column over
//! contiguous slices (vectorised by the compiler). nalgebra's own QR applies each reflection
//! through generic column views; on the fit's 300 x 50 blocks it took 36 % of the forced
//! model's start-up (perf, docs/performance.md), this takes a fraction of that.

use nalgebra::{DMatrix, DVector};

/// Triangularises the first `k` columns of `a` (rows >= k), applying every reflection to all
/// of `a`'s columns: afterwards the first k columns hold R above the diagonal and zeros below,
/// the others Q^T times their old values. False if a column is zero (rank deficient).
/// Compiled also for AVX2 and chosen at run time, as the forced model's other loops; the sums
/// run across lanes in a fixed order, so the bits do not depend on the processor.
#[multiversion::multiversion(targets("x86_64+avx2+avx"))]
pub fn triangularise(a: &mut DMatrix<f64>, k: usize) -> bool {
    let (m, cols) = a.shape();
    let data = a.as_mut_slice();
    let mut v = vec![0.0; m];
    for j in 0..k.min(m) {
        let (head, tail) = data.split_at_mut((j + 1) * m);
        let col = &mut head[j * m + j..];
        let norm = dot(col, col).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return false;
        }
        let alpha = if col[0] > 0.0 { -norm } else { norm };
        let len = m - j;
        v[..len].copy_from_slice(col);
        v[0] -= alpha;
        // v . v = 2 norm (norm + abs(x_0))
        let vv = 2.0 * norm * (norm + col[0].abs());
        col[0] = alpha;
        col[1..].iter_mut().for_each(|x| *x = 0.0);
        let v = &v[..len];
        for c in 0..cols - j - 1 {
            let other = &mut tail[c * m + j..c * m + m];
            let dot = dot(v, other);
            let f = 2.0 * dot / vv;
            other.iter_mut().zip(v).for_each(|(o, x)| *o -= f * x);
        }
    }
    true
}

/// x . y with eight partial sums (a single running sum cannot be vectorised: the compiler
/// keeps the order of the additions).
#[inline(always)]
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let (xc, yc) = (x.chunks_exact(8), y.chunks_exact(8));
    let tail: f64 = xc
        .remainder()
        .iter()
        .zip(yc.remainder())
        .map(|(a, b)| a * b)
        .sum();
    for (a, b) in xc.zip(yc) {
        for l in 0..8 {
            acc[l] += a[l] * b[l];
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// min ||a x - b|| with the columns scaled to unit norm first; None if a column is zero or
/// R is singular.
pub fn least_squares(a: DMatrix<f64>, b: DVector<f64>) -> Option<DVector<f64>> {
    let (m, n) = a.shape();
    if m < n {
        return None;
    }
    let norms: Vec<f64> = (0..n).map(|k| a.column(k).norm()).collect();
    if norms.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return None;
    }
    let mut ab = DMatrix::<f64>::zeros(m, n + 1);
    for k in 0..n {
        ab.column_mut(k).copy_from(&(a.column(k) / norms[k]));
    }
    ab.column_mut(n).copy_from(&b);
    if !triangularise(&mut ab, n) {
        return None;
    }
    let mut x = DVector::<f64>::zeros(n);
    for r in (0..n).rev() {
        let mut s = ab[(r, n)];
        for c in r + 1..n {
            s -= ab[(r, c)] * x[c];
        }
        let d = ab[(r, r)];
        if d == 0.0 || !d.is_finite() {
            return None;
        }
        x[r] = s / d;
    }
    for k in 0..n {
        x[k] /= norms[k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The solution of a consistent overdetermined system is its exact solution, and the normal
    /// equations hold for an inconsistent one (independent of how the QR was formed).
    #[test]
    fn least_squares_solves_and_satisfies_the_normal_equations() {
        let m = 40;
        let n = 7;
        let a = DMatrix::from_fn(m, n, |r, c| {
            ((r * 7 + c * 13) % 17) as f64 / 17.0 + 1.0 / (1.0 + (r + c) as f64)
        });
        let x0 = DVector::from_fn(n, |k, _| (k as f64 - 3.0) * 1.5);
        let b = &a * &x0;
        let x = least_squares(a.clone(), b.clone()).expect("solvable");
        assert!((&x - &x0).norm() < 1e-10 * x0.norm());
        let noisy = b + DVector::from_fn(m, |r, _| ((r * 31) % 11) as f64 - 5.0);
        let x = least_squares(a.clone(), noisy.clone()).expect("solvable");
        let normal = a.transpose() * (&a * &x - &noisy);
        assert!(
            normal.norm() < 1e-10 * noisy.norm() * a.norm(),
            "{}",
            normal.norm()
        );
    }

    /// Q^T applied to the other columns keeps their norms (Q is orthogonal) and R^T R = A^T A.
    #[test]
    fn triangularise_is_an_orthogonal_transformation() {
        let (m, n) = (25, 5);
        let a = DMatrix::from_fn(m, n + 2, |r, c| {
            ((r * 5 + c * 3) % 7) as f64 - 3.0 + 0.1 * c as f64
        });
        let mut t = a.clone();
        assert!(triangularise(&mut t, n));
        for c in n..n + 2 {
            assert!((t.column(c).norm() - a.column(c).norm()).abs() < 1e-12 * a.column(c).norm());
        }
        let r = t.view((0, 0), (n, n)).into_owned();
        let ata = a.columns(0, n).transpose() * a.columns(0, n);
        assert!((r.transpose() * &r - &ata).norm() < 1e-11 * ata.norm());
        // A^T b = R^T (Q^T b)[0..n]
        let atb = a.columns(0, n).transpose() * a.column(n);
        let rtqb = r.transpose() * t.view((0, n), (n, 1));
        assert!((atb - rtqb).norm() < 1e-11 * a.norm() * a.column(n).norm());
    }
}

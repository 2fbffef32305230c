//! The eigenproblem of the forced response's state matrix: balancing, the eigenvalues of the
//! Hessenberg form (Francis's double-shift QR) and right and left eigenvectors by inverse
//! iteration on it.

use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// An upper Hessenberg matrix stored by rows, row i from column i - 1 on.
pub(super) struct Hessenberg {
    n: usize,
    /// Row-major n x n.
    a: Vec<C64>,
    /// max |a_ij|.
    max_abs: f64,
}

impl Hessenberg {
    pub(super) fn new(n: usize, a: Vec<C64>) -> Hessenberg {
        let max_abs = a.iter().map(|x| x.norm_sqr()).fold(0.0, f64::max).sqrt();
        Hessenberg { n, a, max_abs }
    }
}

impl Hessenberg {
    /// The right and left eigenvectors of H for the eigenvalue mu by inverse iteration:
    /// (H - mu I) y_{k+1} = y_k and (H - mu I)^T z_{k+1} = z_k from one factorisation
    /// E (H - mu I) = U, E the product of the elimination steps (partial pivoting between
    /// neighbouring rows, O(n^2) per solve): y = U^{-1} E y_k and z = E^T U^{-T} z_k. A vanishing
    /// pivot is replaced by one at rounding level, as inverse iteration needs. Both normalised
    /// to largest component 1.
    pub(super) fn eigenvectors(&self, mu: C64, iterations: usize) -> Option<(Vec<C64>, Vec<C64>)> {
        let n = self.n;
        let mut m = self.a.clone();
        for i in 0..n {
            m[i * n + i] -= mu;
        }
        // Rounding level of the matrix: max |h_ij| + |mu| (norms squared where only compared).
        let scale = (self.max_abs + mu.norm()).max(1e-300);
        let tiny = C64::new(1e-16 * scale, 0.0);
        let tiny2 = tiny.re * tiny.re;
        // Factor once: swaps[k] and multipliers f[k] of each elimination step.
        let mut swaps = vec![false; n];
        let mut f = vec![C64::new(0.0, 0.0); n];
        for k in 0..n.saturating_sub(1) {
            if m[(k + 1) * n + k].norm_sqr() > m[k * n + k].norm_sqr() {
                for c in k..n {
                    m.swap(k * n + c, (k + 1) * n + c);
                }
                swaps[k] = true;
            }
            if m[k * n + k].norm_sqr() < tiny2 {
                m[k * n + k] = tiny;
            }
            let fk = m[(k + 1) * n + k] / m[k * n + k];
            f[k] = fk;
            if fk.norm_sqr() != 0.0 {
                let (upper, lower) = m.split_at_mut((k + 1) * n);
                let row_k = &upper[k * n..k * n + n];
                let row_k1 = &mut lower[..n];
                for c in k..n {
                    row_k1[c] -= fk * row_k[c];
                }
            }
        }
        if m[n * n - 1].norm_sqr() < tiny2 {
            m[n * n - 1] = tiny;
        }
        let normalise = |y: &mut Vec<C64>| {
            let norm = y.iter().map(|c| c.norm_sqr()).fold(0.0, f64::max).sqrt();
            if !(norm.is_finite() && norm > 0.0) {
                return false;
            }
            let inv = 1.0 / norm;
            for c in y.iter_mut() {
                *c *= inv;
            }
            true
        };
        let mut y = vec![C64::new(1.0, 0.0); n];
        let mut z = vec![C64::new(1.0, 0.0); n];
        for _ in 0..iterations {
            // y <- U^{-1} E y.
            for k in 0..n.saturating_sub(1) {
                if swaps[k] {
                    y.swap(k, k + 1);
                }
                let t = y[k];
                y[k + 1] -= f[k] * t;
            }
            for k in (0..n).rev() {
                let row = &m[k * n..k * n + n];
                let mut s = y[k];
                for c in k + 1..n {
                    s -= row[c] * y[c];
                }
                y[k] = s / row[k];
            }
            // z <- E^T U^{-T} z: forward substitution with U^T (by columns of U^T = rows of
            // U), then the steps' transposes in reverse order.
            for k in 0..n {
                let t = z[k] / m[k * n + k];
                z[k] = t;
                let row = &m[k * n..k * n + n];
                for c in k + 1..n {
                    z[c] -= row[c] * t;
                }
            }
            for k in (0..n.saturating_sub(1)).rev() {
                let t = z[k + 1];
                z[k] -= f[k] * t;
                if swaps[k] {
                    z.swap(k, k + 1);
                }
            }
            if !(normalise(&mut y) && normalise(&mut z)) {
                return None;
            }
        }
        Some((y, z))
    }
}

/// Diagonal similarity scaling (Parlett and Reinsch, Numer. Math. 13 (1969) 293-304): returns
/// D^{-1} A D and D, D a vector of powers of two that make each row and column of similar norm.
pub(super) fn balance(a: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    let n = a.nrows();
    let mut b = a.clone();
    let mut d = vec![1.0; n];
    for _ in 0..50 {
        let mut done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += b[(j, i)].abs();
                    r += b[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let s = c + r;
            while c < r / 2.0 {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c >= r * 2.0 {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if (c + r) < 0.95 * s {
                done = false;
                d[i] *= f;
                // column i times f, row i divided by f
                for j in 0..n {
                    b[(j, i)] *= f;
                    b[(i, j)] /= f;
                }
            }
        }
        if done {
            break;
        }
    }
    (b, d)
}

/// Every eigenvalue of the upper Hessenberg matrix `h` by Francis's implicit double-shift QR
/// iteration (eigenvalues only: each double step is applied to the active block alone), with
/// the exceptional shifts after 10 and 20 iterations without deflation (Wilkinson and Reinsch,
/// Handbook for Automatic Computation II, contribution II/14, "hqr"). None if an eigenvalue
/// takes more than 30 iterations.
pub(super) fn hessenberg_eigenvalues(h: &DMatrix<f64>) -> Option<Vec<C64>> {
    let n = h.nrows();
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            a[i * n + j] = h[(i, j)];
        }
    }
    let at = |i: usize, j: usize| i * n + j;
    let norm: f64 = a.iter().map(|x| x.abs()).sum();
    let mut roots = Vec::with_capacity(n);
    // The exceptional shifts taken so far, subtracted from the diagonal.
    let mut shift = 0.0;
    let mut its = 0;
    let mut nn = n;
    while nn > 0 {
        let last = nn - 1;
        // The active block l..=last: from the last negligible subdiagonal entry on.
        let mut l = last;
        while l >= 1 {
            let mut s = a[at(l - 1, l - 1)].abs() + a[at(l, l)].abs();
            if s == 0.0 {
                s = norm;
            }
            if a[at(l, l - 1)].abs() + s == s {
                a[at(l, l - 1)] = 0.0;
                break;
            }
            l -= 1;
        }
        let x = a[at(last, last)];
        if l == last {
            roots.push(C64::new(x + shift, 0.0));
            nn -= 1;
            its = 0;
            continue;
        }
        let y = a[at(last - 1, last - 1)];
        let w = a[at(last, last - 1)] * a[at(last - 1, last)];
        if l == last - 1 {
            // A 2 x 2 block: its two eigenvalues.
            let p = 0.5 * (y - x);
            let q = p * p + w;
            let z = q.abs().sqrt();
            let x = x + shift;
            if q >= 0.0 {
                let z = p + z.copysign(p);
                let second = if z != 0.0 { x - w / z } else { x + z };
                roots.push(C64::new(x + z, 0.0));
                roots.push(C64::new(second, 0.0));
            } else {
                roots.push(C64::new(x + p, z));
                roots.push(C64::new(x + p, -z));
            }
            nn -= 2;
            its = 0;
            continue;
        }
        if its == 30 {
            return None;
        }
        let (mut x, mut y, mut w) = (x, y, w);
        if its == 10 || its == 20 {
            shift += x;
            for i in 0..=last {
                a[at(i, i)] -= x;
            }
            let s = a[at(last, last - 1)].abs() + a[at(last - 1, last - 2)].abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        its += 1;
        // The first column of the double-shift polynomial, started at the lowest m where two
        // consecutive small subdiagonal entries decouple the block.
        let mut m = last - 2;
        let (mut p, mut q, mut r);
        loop {
            let z = a[at(m, m)];
            let (rr, ss) = (x - z, y - z);
            p = (rr * ss - w) / a[at(m + 1, m)] + a[at(m, m + 1)];
            q = a[at(m + 1, m + 1)] - z - rr - ss;
            r = a[at(m + 2, m + 1)];
            let s = p.abs() + q.abs() + r.abs();
            p /= s;
            q /= s;
            r /= s;
            if m == l {
                break;
            }
            let u = a[at(m, m - 1)].abs() * (q.abs() + r.abs());
            let v = p.abs() * (a[at(m - 1, m - 1)].abs() + z.abs() + a[at(m + 1, m + 1)].abs());
            if u + v == v {
                break;
            }
            m -= 1;
        }
        for i in m + 2..=last {
            a[at(i, i - 2)] = 0.0;
            if i != m + 2 {
                a[at(i, i - 3)] = 0.0;
            }
        }
        // The double step: Householder reflections of order 3 chasing the bulge down.
        for k in m..last {
            let not_last = k != last - 1;
            if k != m {
                p = a[at(k, k - 1)];
                q = a[at(k + 1, k - 1)];
                r = if not_last { a[at(k + 2, k - 1)] } else { 0.0 };
                x = p.abs() + q.abs() + r.abs();
                if x != 0.0 {
                    p /= x;
                    q /= x;
                    r /= x;
                }
            }
            let s = (p * p + q * q + r * r).sqrt().copysign(p);
            if s == 0.0 {
                continue;
            }
            if k == m {
                if l != m {
                    a[at(k, k - 1)] = -a[at(k, k - 1)];
                }
            } else {
                a[at(k, k - 1)] = -s * x;
            }
            p += s;
            x = p / s;
            y = q / s;
            let z = r / s;
            q /= p;
            r /= p;
            for j in k..=last {
                let mut t = a[at(k, j)] + q * a[at(k + 1, j)];
                if not_last {
                    t += r * a[at(k + 2, j)];
                    a[at(k + 2, j)] -= t * z;
                }
                a[at(k + 1, j)] -= t * y;
                a[at(k, j)] -= t * x;
            }
            for i in l..=last.min(k + 3) {
                let mut t = x * a[at(i, k)] + y * a[at(i, k + 1)];
                if not_last {
                    t += z * a[at(i, k + 2)];
                    a[at(i, k + 2)] -= t * r;
                }
                a[at(i, k + 1)] -= t * q;
                a[at(i, k)] -= t;
            }
        }
    }
    Some(roots)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    #[test]
    fn inverse_iteration_finds_eigenvectors_of_a_hessenberg_matrix() {
        let n = 6;
        let a = DMatrix::<f64>::from_fn(n, n, |r, c| {
            ((r * 7 + c * 3) % 11) as f64 - 5.0 + if r == c { 3.0 } else { 0.0 }
        });
        let (q, h) = a.clone().hessenberg().unpack();
        let hess = Hessenberg::new(
            n,
            (0..n * n)
                .map(|k| C64::new(h[(k / n, k % n)], 0.0))
                .collect(),
        );
        let ac = a.map(|x| C64::new(x, 0.0));
        for lam in a.complex_eigenvalues().iter() {
            let (y, _) = hess.eigenvectors(*lam, 2).expect("converges");
            let v = q.map(|x| C64::new(x, 0.0)) * DVector::from_vec(y);
            let residual = (&ac * &v - &v * *lam).norm() / v.norm();
            assert!(residual < 1e-12 * ac.norm(), "{lam}: {residual}");
        }
    }

    /// The eigenvalues of a matrix by hqr (on nalgebra's Hessenberg form) equal nalgebra's own
    /// (a different algorithm path: its Schur decomposition), for matrices with real and
    /// complex eigenvalues, spread magnitudes and a 2 x 2 block that is split.
    #[test]
    fn hqr_eigenvalues_equal_those_of_the_schur_decomposition() {
        let cases = [
            DMatrix::<f64>::from_fn(7, 7, |r, c| {
                ((r * 7 + c * 3) % 11) as f64 - 5.0 + if r == c { 3.0 } else { 0.0 }
            }),
            DMatrix::<f64>::from_fn(12, 12, |r, c| {
                let x = ((r * 131 + c * 71 + 7) % 97) as f64 / 97.0 - 0.5;
                x * 10f64.powi((r as i32 - c as i32).clamp(-3, 3))
            }),
            // A rotation (eigenvalues +-i) and a real pair.
            DMatrix::<f64>::from_row_slice(
                4,
                4,
                &[
                    0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 3.0,
                ],
            ),
        ];
        for a in cases {
            let h = a.clone().hessenberg().unpack_h();
            let mut ours = hessenberg_eigenvalues(&h).expect("converges");
            let mut theirs: Vec<C64> = a.complex_eigenvalues().iter().copied().collect();
            let key = |z: &C64| (z.re, z.im);
            ours.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
            theirs.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
            assert_eq!(ours.len(), a.nrows());
            let scale = a.norm();
            for (x, y) in ours.iter().zip(&theirs) {
                assert!((x - y).norm() < 1e-12 * scale, "{x} vs {y}");
            }
            // And each is a root of det(A - lambda I) in the sense of a singular A - lambda I.
            for lam in &ours {
                let m = a.map(|x| C64::new(x, 0.0))
                    - DMatrix::<C64>::identity(a.nrows(), a.nrows()) * *lam;
                let sv = m.singular_values();
                assert!(
                    sv.min() < 1e-11 * scale,
                    "{lam}: smallest singular value {}",
                    sv.min()
                );
            }
        }
    }
}

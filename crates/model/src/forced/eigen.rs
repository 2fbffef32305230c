//! The eigenproblem of the forced response's state matrix: balancing, the eigenvalues of the
//! Hessenberg form (Francis's double-shift QR) and right and left eigenvectors by inverse
//! iteration on it.

use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// A real upper Hessenberg matrix stored by rows (n x n, zeros below the subdiagonal).
pub(super) struct Hessenberg {
    n: usize,
    a: Vec<f64>,
    /// max |a_ij|.
    max_abs: f64,
}

impl Hessenberg {
    pub(super) fn new(n: usize, a: Vec<f64>) -> Hessenberg {
        let max_abs = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        Hessenberg { n, a, max_abs }
    }

    /// The right and left eigenvectors of H for the eigenvalue mu by inverse iteration:
    /// (H - mu I) y_{k+1} = y_k and (H - mu I)^T z_{k+1} = z_k from one factorisation
    /// E (H - mu I) = U, E the product of the elimination steps (partial pivoting between
    /// neighbouring rows, O(n^2) per solve): y = U^{-1} E y_k and z = E^T U^{-T} z_k. A vanishing
    /// pivot is replaced by one at rounding level, as inverse iteration needs. Both normalised
    /// to largest component 1.
    pub(super) fn eigenvectors(&self, mu: C64, iterations: usize) -> Option<(Vec<C64>, Vec<C64>)> {
        inverse_iteration(self, mu, iterations)
    }
}

/// Complex vectors and matrices by real and imaginary parts, so that the loops over columns
/// run in vector registers.
struct Parts {
    re: Vec<f64>,
    im: Vec<f64>,
}

impl Parts {
    fn get(&self, k: usize) -> C64 {
        C64::new(self.re[k], self.im[k])
    }

    fn set(&mut self, k: usize, z: C64) {
        self.re[k] = z.re;
        self.im[k] = z.im;
    }

    fn swap(&mut self, i: usize, j: usize) {
        self.re.swap(i, j);
        self.im.swap(i, j);
    }

    /// Normalised to largest component 1; false if that is not finite or zero.
    fn normalise(&mut self) -> bool {
        let norm = self
            .re
            .iter()
            .zip(&self.im)
            .fold(0.0_f64, |m, (r, i)| m.max(r * r + i * i))
            .sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return false;
        }
        let inv = 1.0 / norm;
        for x in self.re.iter_mut().chain(self.im.iter_mut()) {
            *x *= inv;
        }
        true
    }

    fn to_complex(&self) -> Vec<C64> {
        self.re
            .iter()
            .zip(&self.im)
            .map(|(r, i)| C64::new(*r, *i))
            .collect()
    }
}

/// x -= f y over a stretch of columns, by parts.
#[inline(always)]
fn sub_scaled(xr: &mut [f64], xi: &mut [f64], yr: &[f64], yi: &[f64], f: C64) {
    for (((xr, xi), yr), yi) in xr.iter_mut().zip(xi.iter_mut()).zip(yr).zip(yi) {
        *xr -= f.re * yr - f.im * yi;
        *xi -= f.re * yi + f.im * yr;
    }
}

/// sum_c a_c b_c over a stretch, by parts, in four interleaved partial sums.
#[inline(always)]
fn dot(ar: &[f64], ai: &[f64], br: &[f64], bi: &[f64]) -> C64 {
    const W: usize = 4;
    let (mut sr, mut si) = ([0.0; W], [0.0; W]);
    let n = ar.len();
    let whole = n - n % W;
    for c0 in (0..whole).step_by(W) {
        for j in 0..W {
            let c = c0 + j;
            sr[j] += ar[c] * br[c] - ai[c] * bi[c];
            si[j] += ar[c] * bi[c] + ai[c] * br[c];
        }
    }
    let mut s = C64::new(
        (sr[0] + sr[1]) + (sr[2] + sr[3]),
        (si[0] + si[1]) + (si[2] + si[3]),
    );
    for c in whole..n {
        s += C64::new(ar[c], ai[c]) * C64::new(br[c], bi[c]);
    }
    s
}

/// [`Hessenberg::eigenvectors`], compiled also for AVX2.
#[multiversion::multiversion(targets("x86_64+avx2+avx"))]
fn inverse_iteration(h: &Hessenberg, mu: C64, iterations: usize) -> Option<(Vec<C64>, Vec<C64>)> {
    let n = h.n;
    // M = H - mu I by parts.
    let mut m = Parts {
        re: h.a.clone(),
        im: vec![0.0; n * n],
    };
    for i in 0..n {
        m.re[i * n + i] -= mu.re;
        m.im[i * n + i] = -mu.im;
    }
    // Rounding level of the matrix: max |h_ij| + |mu| (norms squared where only compared).
    let scale = (h.max_abs + mu.norm()).max(1e-300);
    let tiny = C64::new(1e-16 * scale, 0.0);
    let tiny2 = tiny.re * tiny.re;
    // Factor once: swaps[k] and multipliers f[k] of each elimination step.
    let mut swaps = vec![false; n];
    let mut f = vec![C64::new(0.0, 0.0); n];
    for k in 0..n.saturating_sub(1) {
        let (kk, k1k) = (k * n + k, (k + 1) * n + k);
        if m.get(k1k).norm_sqr() > m.get(kk).norm_sqr() {
            for c in k..n {
                m.swap(k * n + c, (k + 1) * n + c);
            }
            swaps[k] = true;
        }
        if m.get(kk).norm_sqr() < tiny2 {
            m.set(kk, tiny);
        }
        let fk = m.get(k1k) / m.get(kk);
        f[k] = fk;
        if fk.norm_sqr() != 0.0 {
            let (ur, lr) = m.re.split_at_mut((k + 1) * n);
            let (ui, li) = m.im.split_at_mut((k + 1) * n);
            let cols = k..n;
            sub_scaled(
                &mut lr[cols.clone()],
                &mut li[cols.clone()],
                &ur[k * n..][cols.clone()],
                &ui[k * n..][cols],
                fk,
            );
        }
    }
    if m.get(n * n - 1).norm_sqr() < tiny2 {
        m.set(n * n - 1, tiny);
    }
    let ones = || Parts {
        re: vec![1.0; n],
        im: vec![0.0; n],
    };
    let (mut y, mut z) = (ones(), ones());
    for _ in 0..iterations {
        // y <- U^{-1} E y.
        for k in 0..n.saturating_sub(1) {
            if swaps[k] {
                y.swap(k, k + 1);
            }
            let t = y.get(k + 1) - f[k] * y.get(k);
            y.set(k + 1, t);
        }
        for k in (0..n).rev() {
            let row = k * n..k * n + n;
            let (rr, ri) = (&m.re[row.clone()], &m.im[row]);
            let s = y.get(k) - dot(&rr[k + 1..], &ri[k + 1..], &y.re[k + 1..], &y.im[k + 1..]);
            y.set(k, s / C64::new(rr[k], ri[k]));
        }
        // z <- E^T U^{-T} z: forward substitution with U^T (by rows of U), then the steps'
        // transposes in reverse order.
        for k in 0..n {
            let row = k * n..k * n + n;
            let (rr, ri) = (&m.re[row.clone()], &m.im[row]);
            let t = z.get(k) / C64::new(rr[k], ri[k]);
            z.set(k, t);
            let (zr, zi) = (&mut z.re[k + 1..], &mut z.im[k + 1..]);
            sub_scaled(zr, zi, &rr[k + 1..], &ri[k + 1..], t);
        }
        for k in (0..n.saturating_sub(1)).rev() {
            let t = z.get(k) - f[k] * z.get(k + 1);
            z.set(k, t);
            if swaps[k] {
                z.swap(k, k + 1);
            }
        }
        if !(y.normalise() && z.normalise()) {
            return None;
        }
    }
    Some((y.to_complex(), z.to_complex()))
}

/// Diagonal similarity scaling (Parlett and Reinsch, Numer. Math. 13 (1969) 293-304): returns
/// D^{-1} A D and D, D a vector of powers of two that make each row and column of similar norm.
pub fn balance(a: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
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
            // Rows k, k + 1 (and k + 2) from column k on: slices, so the loop runs across the
            // columns without index checks.
            let (row_k, below) = a[k * n..].split_at_mut(n);
            let (row_k1, below) = below.split_at_mut(n);
            let cols = k..=last;
            if not_last {
                let row_k2 = &mut below[..n];
                for ((a0, a1), a2) in row_k[cols.clone()]
                    .iter_mut()
                    .zip(&mut row_k1[cols.clone()])
                    .zip(&mut row_k2[cols])
                {
                    let t = *a0 + q * *a1 + r * *a2;
                    *a2 -= t * z;
                    *a1 -= t * y;
                    *a0 -= t * x;
                }
            } else {
                for (a0, a1) in row_k[cols.clone()].iter_mut().zip(&mut row_k1[cols]) {
                    let t = *a0 + q * *a1;
                    *a1 -= t * y;
                    *a0 -= t * x;
                }
            }
            // Columns k, k + 1 (and k + 2) of rows l to k + 3.
            let width = if not_last { 3 } else { 2 };
            for i in l..=last.min(k + 3) {
                let c = &mut a[i * n + k..i * n + k + width];
                let mut t = x * c[0] + y * c[1];
                if not_last {
                    t += z * c[2];
                    c[2] -= t * r;
                }
                c[1] -= t * q;
                c[0] -= t;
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
        let hess = Hessenberg::new(n, (0..n * n).map(|k| h[(k / n, k % n)]).collect());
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

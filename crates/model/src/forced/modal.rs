//! The diagonalisation of the balanced state matrix for the modal form, two ways
//! (docs/performance.md, "The eigen solver against nalgebra and faer"):
//!
//! - first, one Hessenberg form, its eigenvalues by hqr and both eigenvectors of each by
//!   inverse iteration (`eigen.rs`): 0-16 % faster than faer at the defaults' size;
//! - where that fails (a nearly defective pair makes inverse iteration's left and right vectors
//!   dependent, or it does not converge): faer's eigendecomposition, the left vectors as the
//!   rows of V^{-1}. It forms the 18 m corner with the probe at the leading wheel, where
//!   inverse iteration gives up at every order. faer is also 1.45-1.8x faster from about 100
//!   states, but taken first there it changed the order the search accepts for one of the 300
//!   random sets (36 instead of 32 pairs, not yet understood), so it is the fallback only.
//!
//! Either way the result is the representatives of the modes (real eigenvalues and one of each
//! conjugate pair) in a canonical order, their right eigenvectors v_k and left ones w_k scaled
//! so that w_k^T v_k = 1, in the balanced coordinates.

use faer::linalg::solvers::DenseSolveCore;
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

use super::eigen::{hessenberg_eigenvalues, Hessenberg};
use crate::error::ModelError;

/// The modes of the balanced matrix: representatives, right and left eigenvectors (columns,
/// by real and imaginary parts, w_k^T v_k = 1) and the largest eigenvalue condition number
/// |v_k| |w_k| with its eigenvalue.
pub(super) struct Diagonal {
    pub reps: Vec<C64>,
    pub vs_re: DMatrix<f64>,
    pub vs_im: DMatrix<f64>,
    pub ws_re: DMatrix<f64>,
    pub ws_im: DMatrix<f64>,
    pub worst_condition: (f64, C64),
}

/// The diagonalisation of `ab` (balanced): inverse iteration, faer where it fails (module
/// docs). Fails if A has an eigenvalue with positive real part, unless `accept_growing`.
pub(super) fn diagonalise(ab: &DMatrix<f64>, accept_growing: bool) -> Result<Diagonal, ModelError> {
    match by_inverse_iteration(ab, accept_growing) {
        Err(ModelError::FitFailed { .. } | ModelError::NoConvergence { .. }) => {
            by_faer(ab, accept_growing)
        }
        // Inverse iteration's vectors of an ill-conditioned mode can be wrong in every digit
        // (track.s = 5e9: condition 1e7, the modal transfers off by 1e6 times the bar while
        // faer's meet it): faer's then, unless it fails.
        Ok(d) if d.worst_condition.0 > ILL_CONDITIONED => by_faer(ab, accept_growing).or(Ok(d)),
        other => other,
    }
}

/// The eigenvalue condition number above which inverse iteration's vectors are not trusted.
const ILL_CONDITIONED: f64 = 1e6;

/// The representatives of the eigenvalues `eig` (real ones, and of each pair the one with
/// positive imaginary part) with their index in `eig`, in the canonical order (by frequency,
/// then damping), not the solver's.
fn representatives(eig: &[C64], accept_growing: bool) -> Result<Vec<(C64, usize)>, ModelError> {
    let scale = eig.iter().map(|e| e.norm()).fold(0.0, f64::max);
    let mut reps = Vec::new();
    let (mut real, mut pairs) = (0, 0);
    for (k, e) in eig.iter().enumerate() {
        if !accept_growing && e.re > 0.0 {
            return Err(ModelError::UnstableRealization { w: *e });
        }
        if e.im.abs() <= 1e-12 * scale {
            reps.push((C64::new(e.re, 0.0), k));
            real += 1;
        } else if e.im > 0.0 {
            reps.push((*e, k));
            pairs += 1;
        }
    }
    if real + 2 * pairs != eig.len() {
        return Err(ModelError::FitFailed {
            what: "diagonalisation (eigenvalues not conjugate-closed)",
        });
    }
    reps.sort_by(|a, b| a.0.im.total_cmp(&b.0.im).then(b.0.re.total_cmp(&a.0.re)));
    Ok(reps)
}

/// Columns v_k, w_k (complex, as vectors; `vectors(lambda, index in eig)`) into the [`Diagonal`]
/// form, with the condition
/// numbers; fails if a pair of vectors is not finite or dependent.
fn collect(
    reps: &[(C64, usize)],
    n: usize,
    mut vectors: impl FnMut(C64, usize) -> Result<(Vec<C64>, Vec<C64>), ModelError>,
) -> Result<Diagonal, ModelError> {
    let m = reps.len();
    let (mut vs_re, mut vs_im) = (DMatrix::zeros(n, m), DMatrix::zeros(n, m));
    let (mut ws_re, mut ws_im) = (DMatrix::zeros(n, m), DMatrix::zeros(n, m));
    let mut worst_condition = (0.0, C64::new(0.0, 0.0));
    for (k, &(lam, index)) in reps.iter().enumerate() {
        let (v, w) = vectors(lam, index)?;
        // The eigenvalue's condition number: a nearly defective pair makes the modal sum
        // cancel and lose digits with it (ForcedResponse then checks the modal form).
        let nv = v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        let nw = w.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        let cond = nv * nw;
        if !cond.is_finite() {
            return Err(ModelError::FitFailed {
                what: "diagonalisation (eigenvectors dependent)",
            });
        }
        if cond > worst_condition.0 {
            worst_condition = (cond, lam);
        }
        for c in 0..n {
            vs_re[(c, k)] = v[c].re;
            vs_im[(c, k)] = v[c].im;
            ws_re[(c, k)] = w[c].re;
            ws_im[(c, k)] = w[c].im;
        }
    }
    Ok(Diagonal {
        reps: reps.iter().map(|r| r.0).collect(),
        vs_re,
        vs_im,
        ws_re,
        ws_im,
        worst_condition,
    })
}

/// One Hessenberg form A = Q H Q^T for the eigenvalues (hqr; nalgebra's Schur decomposition
/// only if hqr does not converge) and the eigenvectors (inverse iteration on H): v = Q y and
/// w = Q z / (z^T y). With distinct eigenvalues w_j^T v_k = 0 for j != k, so the
/// representative's row of V^{-1} is w_k^T / (w_k^T v_k), and w_k^T v_k = z_k^T y_k.
fn by_inverse_iteration(ab: &DMatrix<f64>, accept_growing: bool) -> Result<Diagonal, ModelError> {
    let n = ab.nrows();
    let (q, h) = ab.clone().hessenberg().unpack();
    let eig = hessenberg_eigenvalues(&h)
        .unwrap_or_else(|| ab.complex_eigenvalues().iter().copied().collect());
    let reps = representatives(&eig, accept_growing)?;
    let hess = Hessenberg::new(n, (0..n * n).map(|k| h[(k / n, k % n)]).collect());
    let d = collect(&reps, n, |lam, _| {
        let (y, z) = hess
            .eigenvectors(lam, 2)
            .ok_or(ModelError::NoConvergence { w: lam })?;
        let yz: C64 = y.iter().zip(&z).map(|(a, b)| a * b).sum();
        // Both have largest component 1 (|y|, |z| <= sqrt(n)): a tiny z^T y is a nearly
        // defective pair.
        if yz.norm().is_nan() || yz.norm() <= 1e-10 * n as f64 {
            return Err(ModelError::FitFailed {
                what: "diagonalisation (eigenvectors dependent)",
            });
        }
        Ok((y, z.iter().map(|c| c / yz).collect()))
    })?;
    Ok(Diagonal {
        vs_re: &q * d.vs_re,
        vs_im: &q * d.vs_im,
        ws_re: &q * d.ws_re,
        ws_im: &q * d.ws_im,
        // |y| |z / (z^T y)| is invariant under the orthogonal Q.
        ..d
    })
}

/// faer's eigendecomposition A = V Lambda V^{-1}: v_k a column of V, w_k^T the matching row
/// of V^{-1} (an LU inverse), so w_k^T v_k = 1 by construction.
fn by_faer(ab: &DMatrix<f64>, accept_growing: bool) -> Result<Diagonal, ModelError> {
    let n = ab.nrows();
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| ab[(i, j)]);
    let evd = a.eigen().map_err(|_| ModelError::FitFailed {
        what: "diagonalisation (the eigendecomposition did not converge)",
    })?;
    let s = evd.S();
    let eig: Vec<C64> = (0..n).map(|k| s[k]).collect();
    let reps = representatives(&eig, accept_growing)?;
    let v = evd.U();
    let v_inv = v.partial_piv_lu().inverse();
    collect(&reps, n, |_, index| {
        Ok((
            (0..n).map(|c| v[(c, index)]).collect(),
            (0..n).map(|c| v_inv[(index, c)]).collect(),
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both ways on matrices with known eigenvalues (S J S^{-1}, J of 2 x 2 blocks a +- ib and
    /// real ones spread over four decades, S = I + a random part, moderately conditioned):
    /// the representatives are the known eigenvalues, and each pair of vectors satisfies
    /// A v = lambda v, w^T A = lambda w^T and w^T v = 1 to rounding.
    #[test]
    fn both_ways_give_the_known_eigenpairs() {
        let mut uniform = crate::testing::uniform(7);
        let mut next = || uniform() - 0.5;
        for (pairs, reals) in [(2, 2), (8, 1), (20, 0)] {
            let n = 2 * pairs + reals;
            let mut j = DMatrix::<f64>::zeros(n, n);
            let mut known = Vec::new();
            for p in 0..pairs {
                let (re, im) = (-(1.0 + p as f64), 10f64.powf(p as f64 * 4.0 / pairs as f64));
                j[(2 * p, 2 * p)] = re;
                j[(2 * p + 1, 2 * p + 1)] = re;
                j[(2 * p, 2 * p + 1)] = im;
                j[(2 * p + 1, 2 * p)] = -im;
                known.push(C64::new(re, im));
            }
            for r in 0..reals {
                let x = -(3.0 + 7.0 * r as f64);
                j[(2 * pairs + r, 2 * pairs + r)] = x;
                known.push(C64::new(x, 0.0));
            }
            let s = DMatrix::from_fn(n, n, |r, c| f64::from(u8::from(r == c)) + 0.3 * next());
            let a = &s * j * s.clone().try_inverse().expect("invertible");
            known.sort_by(|a, b| a.im.total_cmp(&b.im).then(b.re.total_cmp(&a.re)));
            let scale = known.iter().map(|l| l.norm()).fold(0.0, f64::max);
            let ac = a.map(|x| C64::new(x, 0.0));
            for d in [
                by_inverse_iteration(&a, true).expect("inverse iteration"),
                by_faer(&a, true).expect("faer"),
            ] {
                assert_eq!(d.reps.len(), known.len());
                for (x, y) in d.reps.iter().zip(&known) {
                    assert!((x - y).norm() <= 1e-11 * scale, "{x} vs {y}");
                }
                for (k, lam) in d.reps.iter().enumerate() {
                    let v = nalgebra::DVector::from_fn(n, |c, _| {
                        C64::new(d.vs_re[(c, k)], d.vs_im[(c, k)])
                    });
                    let w = nalgebra::DVector::from_fn(n, |c, _| {
                        C64::new(d.ws_re[(c, k)], d.ws_im[(c, k)])
                    });
                    let tol = 1e-12 * n as f64 * a.norm();
                    assert!(
                        (&ac * &v - &v * *lam).norm() <= tol * v.norm(),
                        "A v, n = {n}"
                    );
                    let left = ac.transpose() * &w - &w * *lam;
                    assert!(left.norm() <= tol * w.norm(), "w^T A, n = {n}");
                    let wv: C64 = w.iter().zip(v.iter()).map(|(a, b)| a * b).sum();
                    assert!((wv - 1.0).norm() <= 1e-11, "w^T v = {wv}, n = {n}");
                }
            }
        }
    }
}

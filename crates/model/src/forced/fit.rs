//! Rational approximation of functions sampled on the imaginary axis by vector fitting
//! (Gustavsen and Semlyen, IEEE Trans. Power Delivery 14 (1999) 1052-1061): common poles for
//! several functions, relocated by repeated linear least-squares fits of sigma(s) f(s), then
//! the functions' coefficients by linear least squares with the value at s = 0 imposed exactly.
//!
//! The functions are real (f(conj s) = conj f(s)), so poles are real or conjugate pairs. The
//! relocation writes sigma in real partial fractions, 1/(s - a) for a real pole and
//! 1/(s - a) + 1/(s - conj a), i/(s - a) - i/(s - conj a) for a pair (Im a > 0). The functions
//! themselves are written in the real orthonormal basis those poles span ([`orthonormal_basis`]), a real
//! coefficient vector c giving f(s) ~ sum_k c_k phi_k(s), strictly proper (no constant: the
//! receptances fitted here vanish as |s| grows): in partial fractions the coefficients of a fit
//! with many poles cancel by many orders of magnitude, in the orthonormal basis they are of the
//! function's size, and so is what the fit puts into a state-space model
//! ([`orthonormal_realization`]; docs/forced.md).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

use super::householder::{least_squares, triangularise};
use crate::error::ModelError;

/// One pole of the fit: real, or a conjugate pair given by its member with Im > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pole {
    Real(f64),
    Pair(C64),
}

impl Pole {
    /// Number of real basis functions (and of states per input in a realization).
    pub fn size(self) -> usize {
        match self {
            Pole::Real(_) => 1,
            Pole::Pair(_) => 2,
        }
    }
}

/// The partial-fraction basis of `poles` at s into `out` (the pole relocation's).
fn partial_fractions(poles: &[Pole], s: C64, out: &mut Vec<C64>) {
    out.clear();
    let i = C64::new(0.0, 1.0);
    for p in poles {
        match *p {
            Pole::Real(a) => out.push(1.0 / (s - a)),
            Pole::Pair(a) => {
                let (u, v) = (1.0 / (s - a), 1.0 / (s - a.conj()));
                out.push(u + v);
                out.push(i * (u - v));
            }
        }
    }
}

/// The orthonormal basis of `poles` at s into `out`: the Takenaka-Malmquist functions for the
/// real poles and the Kautz functions for the pairs (Heuberger, Van den Hof and Wahlberg,
/// Modelling and Identification with Rational Orthogonal Basis Functions, Springer 2005), each
/// section's functions times the all-pass product of the sections before it:
///
/// ```text
/// real pole p = -a:            sqrt(2 a) / (s + a)                       . w,
/// pair p = -a + i b, r = abs p: sqrt(2 a) (s - r) / (s^2 + 2 a s + r^2)   . w,
///                              sqrt(2 a) (s + r) / (s^2 + 2 a s + r^2)   . w,
/// w <- w (s - a) / (s + a),  w <- w (s^2 - 2 a s + r^2) / (s^2 + 2 a s + r^2),  w_0 = 1.
/// ```
///
/// They span what the partial fractions span, orthonormal on the imaginary axis, so the fit's
/// coefficients are of the size of the functions: in the partial fractions they cancel
/// (terms 1e7 times the function for a fit of 20 pairs), and the contact spring then puts that
/// size into the coupled model (docs/forced.md). [`orthonormal_realization`] is their state
/// space.
pub fn orthonormal_basis(poles: &[Pole], s: C64, out: &mut Vec<C64>) {
    out.clear();
    let mut w = C64::new(1.0, 0.0);
    for p in poles {
        match *p {
            Pole::Real(x) => {
                let a = -x;
                let inv = 1.0 / (s + a);
                out.push((2.0 * a).sqrt() * inv * w);
                w *= (s - a) * inv;
            }
            Pole::Pair(x) => {
                let (a, r) = (-x.re, x.norm());
                let (s2, r2) = (s * s, r * r);
                let inv = 1.0 / (s2 + 2.0 * a * s + r2);
                let g = (2.0 * a).sqrt() * w * inv;
                out.push(g * (s - r));
                out.push(g * (s + r));
                w *= (s2 - 2.0 * a * s + r2) * inv;
            }
        }
    }
}

/// The state space of the orthonormal basis ([`orthonormal_basis`]): x' = A x + b u with the basis
/// functions E x, returned as (A, b, E). Each section's input is the all-pass chain's signal
/// w, the input less what the sections before it took (sqrt(2 a) x of a real pole's state x,
/// 4 a q_2 of a pair's states (q_1, q_2), q_1' = r q_2, q_2' = -r q_1 - 2 a q_2 + w): every
/// entry is of the size of the poles, none carries a coefficient of the fit.
pub fn orthonormal_realization(poles: &[Pole]) -> (DMatrix<f64>, DVector<f64>, DMatrix<f64>) {
    let n: usize = poles.iter().map(|p| p.size()).sum();
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DVector::<f64>::zeros(n);
    let mut e = DMatrix::<f64>::zeros(n, n);
    // The taps of the sections so far: w = u - sum_j taps[j] x_j.
    let mut taps = vec![0.0; n];
    let mut k = 0;
    for p in poles {
        match *p {
            Pole::Real(x) => {
                let g = (-2.0 * x).sqrt();
                a[(k, k)] = x;
                b[k] = g;
                for (j, t) in taps.iter().enumerate().take(k) {
                    a[(k, j)] = -g * t;
                }
                e[(k, k)] = 1.0;
                taps[k] = g;
                k += 1;
            }
            Pole::Pair(x) => {
                let (al, r) = (-x.re, x.norm());
                let g = (2.0 * al).sqrt();
                a[(k, k + 1)] = r;
                a[(k + 1, k)] = -r;
                a[(k + 1, k + 1)] = -2.0 * al;
                b[k + 1] = 1.0;
                for (j, t) in taps.iter().enumerate().take(k) {
                    a[(k + 1, j)] = -t;
                }
                e[(k, k)] = -g;
                e[(k, k + 1)] = g;
                e[(k + 1, k)] = g;
                e[(k + 1, k + 1)] = g;
                taps[k + 1] = 4.0 * al;
                k += 2;
            }
        }
    }
    (a, b, e)
}

/// A rational fit: common poles and, per function, the coefficients of the basis functions.
#[derive(Debug, Clone, PartialEq)]
pub struct RationalFit {
    pub poles: Vec<Pole>,
    /// `coefficients[f][k]`: function f, basis function k (of [`orthonormal_basis`]).
    pub coefficients: Vec<Vec<f64>>,
}

impl RationalFit {
    /// Number of real basis functions.
    pub fn order(&self) -> usize {
        self.poles.iter().map(|p| p.size()).sum()
    }

    /// Function `f` of the fit at s.
    pub fn eval(&self, f: usize, s: C64) -> C64 {
        let mut out = vec![C64::new(0.0, 0.0); self.coefficients.len()];
        self.eval_all(s, &mut Vec::new(), &mut out);
        out[f]
    }

    /// Every function of the fit at s into `out`, the basis formed once (in `phi`).
    pub fn eval_all(&self, s: C64, phi: &mut Vec<C64>, out: &mut [C64]) {
        orthonormal_basis(&self.poles, s, phi);
        for (o, c) in out.iter_mut().zip(&self.coefficients) {
            *o = phi.iter().zip(c).map(|(p, c)| p * *c).sum();
        }
    }
}

/// What to fit: samples f_c(i omega_j) of several functions, a weight per sample, and the
/// exact values at s = 0 to impose.
pub struct FitProblem<'a> {
    /// Angular frequencies omega_j >= 0 [rad/s].
    pub omega: &'a [f64],
    /// values[c][j] = f_c(i omega_j).
    pub values: &'a [Vec<C64>],
    /// weight[c][j]: weight of sample j of function c in the residues' fit (the inverse of the
    /// accuracy wanted).
    pub weight: &'a [Vec<f64>],
    /// The weight of sample j in the pole relocation, common to the functions (so that their
    /// weighted basis is factored once).
    pub relocation_weight: &'a [f64],
    /// f_c(0), imposed exactly.
    pub at_zero: &'a [f64],
    /// The pole relocation uses every `relocation_stride`-th sample (the residues all of them):
    /// a few samples per unknown place the poles as well as all of a fine grid, at a fraction of
    /// the cost.
    pub relocation_stride: usize,
    /// The poles are placed by the first `relocate_with` functions; the others only get
    /// residues.
    pub relocate_with: usize,
}

/// Vector fitting with `start` poles and `iterations` relocations.
pub fn vector_fit(
    problem: &FitProblem<'_>,
    start: &[Pole],
    iterations: usize,
) -> Result<RationalFit, ModelError> {
    let mut poles = start.to_vec();
    for _ in 0..iterations {
        poles = relocate(problem, &poles)?;
    }
    let coefficients = residues(problem, &poles)?;
    Ok(RationalFit {
        poles,
        coefficients,
    })
}

fn fit_failed(what: &'static str) -> ModelError {
    ModelError::FitFailed { what }
}

/// One pole relocation: the zeros of sigma(s) = 1 + sum_k d_k phi_k(s), where sigma f_c and
/// sigma are fitted with the current poles. The weighted basis W Phi is the same for every
/// function, so it is factored once (W Phi = Q R); each function's own coefficients are then
/// eliminated by keeping the rows of Q^T [-W F_c Phi | W f_c] below the first n.
fn relocate(problem: &FitProblem<'_>, poles: &[Pole]) -> Result<Vec<Pole>, ModelError> {
    let n: usize = poles.iter().map(|p| p.size()).sum();
    let rows: Vec<usize> = (0..problem.omega.len())
        .step_by(problem.relocation_stride.max(1))
        .collect();
    let ns = rows.len();
    let nc = problem.relocate_with.min(problem.values.len());
    if 2 * ns <= 2 * n {
        return Err(fit_failed("pole relocation (fewer samples than unknowns)"));
    }
    // [W Phi | -W F_1 Phi | W f_1 | ... ] at every sample: rows 2j (real part) and 2j+1
    // (imaginary part).
    let width = n + 1;
    let mut m = DMatrix::<f64>::zeros(2 * ns, n + nc * width);
    let mut phi = Vec::with_capacity(n);
    for (j, &row) in rows.iter().enumerate() {
        partial_fractions(poles, C64::new(0.0, problem.omega[row]), &mut phi);
        let wt = problem.relocation_weight[row];
        for k in 0..n {
            let p = wt * phi[k];
            m[(2 * j, k)] = p.re;
            m[(2 * j + 1, k)] = p.im;
            for c in 0..nc {
                let b = -problem.values[c][row] * p;
                m[(2 * j, n + c * width + k)] = b.re;
                m[(2 * j + 1, n + c * width + k)] = b.im;
            }
        }
        for c in 0..nc {
            let f = wt * problem.values[c][row];
            m[(2 * j, n + c * width + n)] = f.re;
            m[(2 * j + 1, n + c * width + n)] = f.im;
        }
    }
    if !triangularise(&mut m, n) {
        return Err(fit_failed("pole relocation (a basis function vanishes)"));
    }
    // Each function's equations for d, reduced to n rows.
    let keep = 2 * ns - n;
    let mut reduced = DMatrix::<f64>::zeros(nc * n, n);
    let mut reduced_rhs = DVector::<f64>::zeros(nc * n);
    for c in 0..nc {
        let mut block = m.view((n, n + c * width), (keep, width)).into_owned();
        triangularise(&mut block, n);
        reduced
            .view_mut((c * n, 0), (n, n))
            .copy_from(&block.view((0, 0), (n, n)));
        reduced_rhs
            .rows_mut(c * n, n)
            .copy_from(&block.view((0, n), (n, 1)));
    }
    let d =
        least_squares(reduced, reduced_rhs).ok_or(fit_failed("pole relocation least squares"))?;
    // The zeros of sigma: eigenvalues of A - b d^T (A, b the real state-space form of the
    // basis).
    let mut h = DMatrix::<f64>::zeros(n, n);
    let mut bvec = DVector::<f64>::zeros(n);
    let mut k = 0;
    for p in poles {
        match *p {
            Pole::Real(a) => {
                h[(k, k)] = a;
                bvec[k] = 1.0;
                k += 1;
            }
            Pole::Pair(a) => {
                h[(k, k)] = a.re;
                h[(k, k + 1)] = a.im;
                h[(k + 1, k)] = -a.im;
                h[(k + 1, k + 1)] = a.re;
                bvec[k] = 2.0;
                k += 2;
            }
        }
    }
    h -= &bvec * d.transpose();
    let ev = h.complex_eigenvalues();
    let mut out = Vec::with_capacity(poles.len());
    let scale = ev.iter().map(|e| e.norm()).fold(0.0, f64::max);
    for e in ev.iter() {
        // Stable poles only: an unstable zero of sigma is reflected.
        let re = -e.re.abs();
        if e.im.abs() <= 1e-10 * scale {
            out.push(Pole::Real(re));
        } else if e.im > 0.0 {
            out.push(Pole::Pair(C64::new(re, e.im)));
        }
    }
    if out.iter().map(|p| p.size()).sum::<usize>() != n {
        return Err(fit_failed(
            "pole relocation (eigenvalues not conjugate-closed)",
        ));
    }
    Ok(out)
}

/// The coefficients of every function with the poles fixed: weighted least squares with
/// f_c(0) imposed exactly. The constraint eliminates the coefficient with the largest
/// phi_k(0).
pub fn residues(problem: &FitProblem<'_>, poles: &[Pole]) -> Result<Vec<Vec<f64>>, ModelError> {
    let n: usize = poles.iter().map(|p| p.size()).sum();
    let ns = problem.omega.len();
    let nc = problem.values.len();
    let mut phi = Vec::with_capacity(n);
    orthonormal_basis(poles, C64::new(0.0, 0.0), &mut phi);
    let g: Vec<f64> = phi.iter().map(|p| p.re).collect();
    let piv = (0..n)
        .max_by(|&a, &b| g[a].abs().total_cmp(&g[b].abs()))
        .ok_or(fit_failed("residues (no poles)"))?;
    // Basis with the constraint folded in: phi_k - phi_piv g_k / g_piv, and phi_piv / g_piv.
    let mut reduced_basis = Vec::with_capacity(ns * n);
    for j in 0..ns {
        orthonormal_basis(poles, C64::new(0.0, problem.omega[j]), &mut phi);
        let base = phi[piv] / g[piv];
        for k in 0..n {
            reduced_basis.push(if k == piv { base } else { phi[k] - base * g[k] });
        }
    }
    let mut out = vec![vec![0.0; n]; nc];
    for c in 0..nc {
        let mut a = DMatrix::<f64>::zeros(2 * ns, n - 1);
        let mut rhs = DVector::<f64>::zeros(2 * ns);
        for j in 0..ns {
            let wt = problem.weight[c][j];
            let row = &reduced_basis[j * n..(j + 1) * n];
            // c_piv = (f0 - sum_{k != piv} g_k c_k) / g_piv
            let r = wt * (problem.values[c][j] - row[piv] * problem.at_zero[c]);
            rhs[2 * j] = r.re;
            rhs[2 * j + 1] = r.im;
            let mut col = 0;
            for (k, v) in row.iter().enumerate() {
                if k == piv {
                    continue;
                }
                a[(2 * j, col)] = wt * v.re;
                a[(2 * j + 1, col)] = wt * v.im;
                col += 1;
            }
        }
        let x = least_squares(a, rhs).ok_or(fit_failed("residue least squares (singular)"))?;
        let mut col = 0;
        let mut sum = 0.0;
        for k in 0..n {
            if k == piv {
                continue;
            }
            out[c][k] = x[col];
            sum += g[k] * out[c][k];
            col += 1;
        }
        out[c][piv] = (problem.at_zero[c] - sum) / g[piv];
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poles() -> Vec<Pole> {
        vec![
            Pole::Pair(C64::new(-250.0, 300.0)),
            Pole::Real(-40.0),
            Pole::Pair(C64::new(-260.0, 340.0)),
            Pole::Pair(C64::new(-900.0, 5000.0)),
            Pole::Real(-7000.0),
        ]
    }

    /// The state space E (sI - A)^{-1} b is the basis, at points on and off the axis.
    #[test]
    fn the_orthonormal_realization_is_its_basis() {
        let p = poles();
        let (a, b, e) = orthonormal_realization(&p);
        let n = a.nrows();
        let mut phi = Vec::new();
        for s in [
            C64::new(0.0, 0.0),
            C64::new(0.0, 310.0),
            C64::new(-30.0, 2000.0),
        ] {
            orthonormal_basis(&p, s, &mut phi);
            let m = DMatrix::<C64>::from_fn(n, n, |r, c| {
                C64::new(f64::from(r == c), 0.0) * s - a[(r, c)]
            });
            let x = m.lu().solve(&b.map(|v| C64::new(v, 0.0))).expect("regular");
            let y = e.map(|v| C64::new(v, 0.0)) * x;
            for k in 0..n {
                assert!(
                    (y[k] - phi[k]).norm() <= 1e-12 * phi[k].norm().max(1e-3),
                    "{k} {s}"
                );
            }
        }
    }

    /// (1 / 2 pi) integral of phi_j(i omega) conj(phi_k(i omega)) d omega = delta_jk, by the
    /// trapezoidal rule on omega = 1e4 tan(t) (t over (-pi/2, pi/2), 200 000 points).
    #[test]
    fn the_basis_is_orthonormal_on_the_imaginary_axis() {
        let p = poles();
        let n: usize = p.iter().map(|q| q.size()).sum();
        let mut gram = vec![vec![C64::new(0.0, 0.0); n]; n];
        let points = 200_000;
        let h = std::f64::consts::PI / points as f64;
        let mut phi = Vec::new();
        for j in 0..points {
            let t = -std::f64::consts::FRAC_PI_2 + (j as f64 + 0.5) * h;
            let (om, dom) = (1e4 * t.tan(), 1e4 / (t.cos() * t.cos()));
            orthonormal_basis(&p, C64::new(0.0, om), &mut phi);
            for a in 0..n {
                for b in 0..n {
                    gram[a][b] += phi[a] * phi[b].conj() * dom * h;
                }
            }
        }
        for a in 0..n {
            for b in 0..n {
                let g = gram[a][b] / (2.0 * std::f64::consts::PI);
                let want = f64::from(a == b);
                assert!((g - want).norm() <= 1e-6, "({a}, {b}): {g}");
            }
        }
    }
}

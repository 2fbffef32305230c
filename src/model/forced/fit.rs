//! Rational approximation of functions sampled on the imaginary axis by vector fitting
//! (Gustavsen and Semlyen, IEEE Trans. Power Delivery 14 (1999) 1052-1061): common poles for
//! several functions, relocated by repeated linear least-squares fits of sigma(s) f(s), then
//! residues by linear least squares with the value at s = 0 imposed exactly.
//!
//! The functions are real (f(conj s) = conj f(s)), so poles are real or conjugate pairs and the
//! fit is written in real basis functions: 1/(s - a) for a real pole, and
//! 1/(s - a) + 1/(s - conj a), i/(s - a) - i/(s - conj a) for a pair (Im a > 0). A real
//! coefficient vector c then gives f(s) ~ sum_k c_k phi_k(s), strictly proper (no constant:
//! the receptances fitted here vanish as |s| grows).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

use super::householder::{least_squares, triangularise};
use crate::model::error::ModelError;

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

/// The basis functions of `poles` at s, appended to `out`.
fn basis(poles: &[Pole], s: C64, out: &mut Vec<C64>) {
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

/// A rational fit: common poles and, per function, the coefficients of the basis functions.
#[derive(Debug, Clone, PartialEq)]
pub struct RationalFit {
    pub poles: Vec<Pole>,
    /// coefficients[f][k]: function f, basis function k.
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
        basis(&self.poles, s, phi);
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
        basis(poles, C64::new(0.0, problem.omega[row]), &mut phi);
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
fn residues(problem: &FitProblem<'_>, poles: &[Pole]) -> Result<Vec<Vec<f64>>, ModelError> {
    let n: usize = poles.iter().map(|p| p.size()).sum();
    let ns = problem.omega.len();
    let nc = problem.values.len();
    let mut phi = Vec::with_capacity(n);
    basis(poles, C64::new(0.0, 0.0), &mut phi);
    let g: Vec<f64> = phi.iter().map(|p| p.re).collect();
    let piv = (0..n)
        .max_by(|&a, &b| g[a].abs().total_cmp(&g[b].abs()))
        .ok_or(fit_failed("residues (no poles)"))?;
    // Basis with the constraint folded in: phi_k - phi_piv g_k / g_piv, and phi_piv / g_piv.
    let mut reduced_basis = Vec::with_capacity(ns * n);
    for j in 0..ns {
        basis(poles, C64::new(0.0, problem.omega[j]), &mut phi);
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

//! The forced response in modal form, stepped exactly for inputs linear over a step.
//!
//! The realization's matrix is diagonalised, A = V diag(lambda) V^{-1} (its eigenvalues are
//! the vehicle modes on the fitted track and the fitted continuum's poles, all distinct), and
//! the state x~ = sum_k v_k zeta_k is advanced mode by mode: with u(t_0 + tau) = u_0 + u_1 tau,
//!
//! ```text
//! zeta_k(t_0 + h) = e^{lambda_k h} zeta_k + h phi_1(lambda_k h) beta_k . u_0
//!                   + h^2 phi_2(lambda_k h) beta_k . u_1,      beta_k = (V^{-1} B)_k,
//! phi_1(z) = (e^z - 1) / z,  phi_2(z) = (e^z - 1 - z) / z^2,
//! ```
//!
//! which is the exact solution of zeta' = lambda zeta + beta . u. As for the free response, the
//! modes come in conjugate pairs and only the representatives with Im lambda >= 0 are kept
//! (weight 2 for a pair, 1 for a real mode): every output is real by construction.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

use super::eigen::balance;
use super::modal::{diagonalise, Diagonal};
use super::realization::Realization;
use super::INPUTS;
use crate::cmath::{expm1, phi1};
use crate::error::ModelError;

mod kernels;

/// phi_2(z) = (e^z - 1 - z) / z^2, by its series where the closed form would cancel.
fn phi2(z: C64) -> C64 {
    if z.norm_sqr() < 0.25 {
        // sum_k z^k / (k + 2)!
        let mut term = C64::new(0.5, 0.0);
        let mut sum = term;
        for k in 1..18 {
            term = term * z / (k as f64 + 2.0);
            sum += term;
        }
        sum
    } else {
        (expm1(z) - z) / (z * z)
    }
}

/// e^z and phi_1(z) ... phi_4(z), phi_n(z) = sum_k z^k / (k + n)!. Where |z| < 2: phi_4 by its
/// series, to the term below 1e-18 (its sum is at least 1/24 - 2/120: 2.4e-17 relative; 17
/// terms at |z| = 2, 5 at 0.05), then down by phi_n = 1/n! + z phi_(n+1) (each step multiplies
/// the error by |z| and adds a constant at least as large: no growth relative to phi_n), e^z
/// directly. Else up by phi_(n+1) = (phi_n - 1/n!) / z from phi_1 (each step divides the error
/// by |z|). (Before: each phi_n by 30 terms of its own series, eight times the work; a stretch
/// of a wheel over a defect costs this once per mode.)
fn phi_sequence(z: C64) -> [C64; 5] {
    let mut out = [C64::new(0.0, 0.0); 5];
    out[0] = z.exp();
    if z.norm_sqr() < 4.0 {
        let mut term = C64::new(1.0 / 24.0, 0.0);
        let mut sum = term;
        for k in 1..40 {
            term = term * z / (k + 4) as f64;
            sum += term;
            if term.norm_sqr() < 1e-36 {
                break;
            }
        }
        out[4] = sum;
        for (n, fact) in [(3, 6.0), (2, 2.0), (1, 1.0)] {
            out[n] = 1.0 / fact + z * out[n + 1];
        }
    } else {
        out[1] = phi1(z);
        let mut fact = 1.0;
        for n in 1..4 {
            out[n + 1] = (out[n] - 1.0 / fact) / z;
            fact *= (n + 1) as f64;
        }
    }
    out
}

/// The diagonalised forced-response model.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcedModel {
    /// Representative eigenvalues (Im >= 0).
    pub lambda: Vec<C64>,
    /// 2 for a conjugate pair, 1 for a real mode.
    weight: Vec<f64>,
    /// Number of inputs and of outputs (the realization's).
    inputs: usize,
    outputs: usize,
    /// beta[k * inputs + i]: input i's drive of mode k.
    beta: Vec<C64>,
    /// out[o][k] = weight_k (C v_k)_o: output o from mode k.
    out: Vec<Vec<C64>>,
    /// Feed-through of the inputs and of their rates (outputs x inputs).
    pub d: DMatrix<f64>,
    pub d1: DMatrix<f64>,
    /// The physical feed-through D_0 (the outputs' dependence on the inputs at the release).
    pub d0: DMatrix<f64>,
    /// The hot path's layout of beta, out, d and d1.
    hot: Tables,
    /// The state jump per unit input jump, for starting from a physical state.
    b1: DMatrix<f64>,
    /// The largest condition number |y| |z| / |z^T y| of a mode's eigenvalue, and that mode.
    pub worst_condition: (f64, C64),
    /// V^{-1} rows of the representatives (to project a physical state).
    v_inv: DMatrix<C64>,
    /// Whether a mode grows (Re lambda > 0: only with `accept_growing`).
    growing: bool,
}

/// The inputs at a state's time: values and rates (u(t) = u + u' (t - t_state) over a step).
/// Their owner is the caller (the FMU model): the forced state holds the amplitudes only. The
/// wagon's are a fixed array (the default `U`); a configuration's a vector.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs<U = [f64; INPUTS]> {
    pub u: U,
    pub u_dot: U,
}

/// Input values stored as a slice of known length (an array or a vector).
pub trait InputVector: AsRef<[f64]> + AsMut<[f64]> {}
impl<U: AsRef<[f64]> + AsMut<[f64]>> InputVector for U {}

impl<U: InputVector> Inputs<U> {
    /// Every value and rate zero.
    pub fn is_zero(&self) -> bool {
        self.u
            .as_ref()
            .iter()
            .chain(self.u_dot.as_ref())
            .all(|x| *x == 0.0)
    }

    /// The values after a step of h along the rates.
    pub fn advance(&mut self, h: f64) {
        let rates = self.u_dot.as_ref();
        for (u, r) in self.u.as_mut().iter_mut().zip(rates) {
            *u += h * r;
        }
    }
}

impl Inputs<Vec<f64>> {
    /// `n` inputs, every value and rate zero.
    pub fn zeros(n: usize) -> Inputs<Vec<f64>> {
        Inputs {
            u: vec![0.0; n],
            u_dot: vec![0.0; n],
        }
    }
}

/// The forced part of the state: the modal amplitudes and the step factors of the last step
/// size (the inputs are the caller's, [`Inputs`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ForcedState {
    /// Number of modes (the arrays below are padded to whole blocks of [`LANES`]).
    n: usize,
    /// Modal amplitudes, real and imaginary parts (zero in the padding).
    zr: Vec<f64>,
    zi: Vec<f64>,
    /// True while every amplitude is zero (the state at rest: nothing to step or sum).
    at_rest: bool,
    /// The factors of the last step size.
    factors: Option<Factors>,
    /// The factors of the last step size computed in full: a step size within a few ulps of it
    /// (a master that forms h = t_{n+1} - t_n) is corrected from it to first order in the
    /// difference, whose square is below rounding.
    base: Option<Factors>,
}

/// Per mode k, for one step size h: e^{lambda_k h}, h phi_1(lambda_k h) and
/// h^2 phi_2(lambda_k h), by real and imaginary parts, in blocks of [`LANES`] modes (the
/// padding's factors are zero).
#[derive(Debug, Clone, PartialEq)]
struct Factors {
    h: f64,
    blocks: Vec<FactorBlock>,
}

/// The factors of one block of modes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct FactorBlock {
    er: [f64; LANES],
    ei: [f64; LANES],
    f1r: [f64; LANES],
    f1i: [f64; LANES],
    f2r: [f64; LANES],
    f2i: [f64; LANES],
}

impl Factors {
    /// In full, from the exponential and the series of phi_1, phi_2.
    fn new(lambda: &[C64], padded: usize, h: f64) -> Factors {
        let mut f = Factors {
            h,
            blocks: vec![FactorBlock::default(); padded / LANES],
        };
        for (k, lam) in lambda.iter().enumerate() {
            let z = lam * h;
            f.set(k, [z.exp(), h * phi1(z), h * h * phi2(z)]);
        }
        f
    }

    /// e, f1, f2 of mode k.
    fn get(&self, k: usize) -> [C64; 3] {
        let (b, j) = (&self.blocks[k / LANES], k % LANES);
        [
            C64::new(b.er[j], b.ei[j]),
            C64::new(b.f1r[j], b.f1i[j]),
            C64::new(b.f2r[j], b.f2i[j]),
        ]
    }

    fn set(&mut self, k: usize, [e, f1, f2]: [C64; 3]) {
        let (b, j) = (&mut self.blocks[k / LANES], k % LANES);
        (b.er[j], b.ei[j]) = (e.re, e.im);
        (b.f1r[j], b.f1i[j]) = (f1.re, f1.im);
        (b.f2r[j], b.f2i[j]) = (f2.re, f2.im);
    }

    /// The factors of h + delta from those of h, with max |lambda| |delta| < 1e-9: the first
    /// derivatives in h are lambda e^{lambda h}, e^{lambda h} and h phi_1(lambda h); the second
    /// order terms are below 1e-18 relative.
    fn shifted(&self, lambda: &[C64], h: f64) -> Factors {
        let delta = h - self.h;
        let mut f = self.clone();
        f.h = h;
        for (k, lam) in lambda.iter().enumerate() {
            let [e, f1, f2] = self.get(k);
            f.set(k, [e + e * lam * delta, f1 + e * delta, f2 + f1 * delta]);
        }
        f
    }
}

/// Modes per block of the hot path (eight doubles: one AVX-512 register, two AVX ones).
pub const LANES: usize = 8;

/// The hot path's tables: beta by input and out by mode (so that the step runs across modes and
/// the output pass across outputs, both in contiguous memory), modes padded to whole blocks.
#[derive(Debug, Clone, PartialEq)]
struct Tables {
    /// Modes padded to a multiple of [`LANES`].
    padded: usize,
    /// Number of inputs and of outputs.
    inputs: usize,
    outputs: usize,
    /// Rows of beta per block: the inputs, at least one (a model without inputs still steps).
    stride: usize,
    /// Input i's drive of mode b LANES + j: beta_re[b * stride + i][j] (zero in the padding).
    beta_re: Vec<Block>,
    beta_im: Vec<Block>,
    /// out_re[k * outputs + o] = Re out[o][k].
    out_re: Vec<f64>,
    out_im: Vec<f64>,
    /// The columns of d (rate false) and d1 (rate true) that are not zero (8 of the 12 for the
    /// defaults): input i's feed-through to every output.
    feed: Vec<FeedColumn>,
}

/// One value per mode of a block.
type Block = [f64; LANES];

/// Input i's (or its rate's) feed-through to every output.
#[derive(Debug, Clone, PartialEq)]
struct FeedColumn {
    i: usize,
    rate: bool,
    column: Vec<f64>,
}

impl ForcedState {
    /// Number of modes.
    pub fn modes(&self) -> usize {
        self.n
    }

    /// Amplitude of mode k.
    pub fn zeta(&self, k: usize) -> C64 {
        assert!(k < self.n, "mode {k} of {}", self.n);
        C64::new(self.zr[k], self.zi[k])
    }

    /// Sets the amplitude of mode k.
    pub fn set_zeta(&mut self, k: usize, z: C64) {
        assert!(k < self.n, "mode {k} of {}", self.n);
        self.zr[k] = z.re;
        self.zi[k] = z.im;
        self.at_rest &= z == C64::new(0.0, 0.0);
    }
}

impl ForcedState {
    /// True when nothing is excited: the state is zero and so are the inputs.
    pub fn is_quiet<U: InputVector>(&self, inputs: &Inputs<U>) -> bool {
        self.at_rest && inputs.is_zero()
    }
}

impl ForcedModel {
    /// Diagonalises `r`. Fails if A has an eigenvalue with positive real part, unless
    /// `accept_growing` (the exact model itself has growing modes).
    pub fn new(r: &Realization, accept_growing: bool) -> Result<ForcedModel, ModelError> {
        let n = r.n;
        // Balance first: the states mix metres, metres per newton and the contact stiffness,
        // so A's entries span twenty orders of magnitude; D^{-1} A D with D diagonal (powers of
        // two, exact) has the same eigenvalues and well-scaled eigenvectors.
        let (ab, dscale) = balance(&r.a);
        let Diagonal {
            reps,
            vs_re,
            vs_im,
            ws_re,
            ws_im,
            worst_condition,
        } = diagonalise(&ab, accept_growing)?;
        let m = reps.len();
        // x~ = D x_bal: rows of V^{-1} D^{-1} project a state, B enters as D^{-1} B, the
        // outputs read C D.
        let v_inv = DMatrix::from_fn(m, n, |k, c| {
            C64::new(ws_re[(c, k)], ws_im[(c, k)]) / dscale[c]
        });
        // beta = V^{-1} D^{-1} B and C D V, by real and imaginary parts.
        let (inputs, outputs) = (r.b.ncols(), r.c.nrows());
        let b_bal = DMatrix::from_fn(n, inputs, |c, i| r.b[(c, i)] / dscale[c]);
        let (beta_re, beta_im) = (ws_re.tr_mul(&b_bal), ws_im.tr_mul(&b_bal));
        let c_bal = DMatrix::from_fn(outputs, n, |o, c| r.c[(o, c)] * dscale[c]);
        let (cv_re, cv_im) = (&c_bal * vs_re, &c_bal * vs_im);
        let weight: Vec<f64> = reps
            .iter()
            .map(|l| if l.im != 0.0 { 2.0 } else { 1.0 })
            .collect();
        let out: Vec<Vec<C64>> = (0..outputs)
            .map(|o| {
                (0..m)
                    .map(|k| weight[k] * C64::new(cv_re[(o, k)], cv_im[(o, k)]))
                    .collect()
            })
            .collect();
        let beta: Vec<C64> = (0..m * inputs)
            .map(|j| {
                C64::new(
                    beta_re[(j / inputs, j % inputs)],
                    beta_im[(j / inputs, j % inputs)],
                )
            })
            .collect();
        let padded = m.div_ceil(LANES) * LANES;
        let stride = inputs.max(1);
        let mut blocks_re = vec![[0.0; LANES]; padded / LANES * stride];
        let mut blocks_im = blocks_re.clone();
        for k in 0..m {
            for i in 0..inputs {
                let b = beta[k * inputs + i];
                blocks_re[k / LANES * stride + i][k % LANES] = b.re;
                blocks_im[k / LANES * stride + i][k % LANES] = b.im;
            }
        }
        let hot = Tables {
            padded,
            inputs,
            outputs,
            stride,
            beta_re: blocks_re,
            beta_im: blocks_im,
            out_re: (0..outputs * m)
                .map(|j| out[j % outputs][j / outputs].re)
                .collect(),
            out_im: (0..outputs * m)
                .map(|j| out[j % outputs][j / outputs].im)
                .collect(),
            feed: (0..2 * inputs)
                .map(|j| {
                    let (i, rate) = (j / 2, j % 2 == 1);
                    let column = (0..outputs)
                        .map(|o| if rate { r.d1[(o, i)] } else { r.d[(o, i)] })
                        .collect();
                    FeedColumn { i, rate, column }
                })
                .filter(|c| c.column.iter().any(|x| *x != 0.0))
                .collect(),
        };
        Ok(ForcedModel {
            growing: reps.iter().any(|l| l.re > 0.0),
            lambda: reps,
            weight,
            inputs,
            outputs,
            beta,
            out,
            d: r.d.clone(),
            d1: r.d1.clone(),
            d0: r.d0.clone(),
            hot,
            b1: r.b1.clone(),
            v_inv,
            worst_condition,
        })
    }

    /// Number of representative modes.
    pub fn modes(&self) -> usize {
        self.lambda.len()
    }

    /// An eigenvalue with positive real part, if the model has one (only with
    /// `accept_growing`).
    pub fn growing_mode(&self) -> Option<C64> {
        self.lambda.iter().copied().find(|l| l.re > 0.0)
    }

    /// The state at rest with zero inputs.
    pub fn quiet(&self) -> ForcedState {
        ForcedState {
            n: self.lambda.len(),
            zr: vec![0.0; self.hot.padded],
            at_rest: true,
            zi: vec![0.0; self.hot.padded],
            factors: None,
            base: None,
        }
    }

    /// The state whose physical part (vehicle q, q' and beam states) is `x` with inputs `u`:
    /// x~ = x - B_1 u, projected on the modes.
    pub fn from_physical(&self, x: &DVector<f64>, u: &[f64]) -> ForcedState {
        let uv = DVector::from_column_slice(u);
        let xt = x - &self.b1 * uv;
        let zeta = &self.v_inv * xt.map(|c| C64::new(c, 0.0));
        let mut s = self.quiet();
        for (k, z) in zeta.iter().enumerate() {
            s.set_zeta(k, *z);
        }
        s
    }

    /// The outputs at a physical state at rest with inputs `inputs` (the release with them
    /// present from the start): D_0 u + D_1 u', exactly (the modal form would give it only to
    /// the rounding of projecting the state and summing it back).
    pub fn at_rest_into<U: InputVector>(&self, inputs: &Inputs<U>, y: &mut [f64]) {
        let (u, u_dot) = (inputs.u.as_ref(), inputs.u_dot.as_ref());
        for (o, yo) in y.iter_mut().enumerate().take(self.outputs) {
            *yo = (0..self.inputs)
                .map(|i| self.d0[(o, i)] * u[i] + self.d1[(o, i)] * u_dot[i])
                .sum();
        }
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of output rows.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// beta_k . x: mode k's drive by the input values (or rates) x.
    fn drive(&self, k: usize, x: &[f64]) -> C64 {
        let row = &self.beta[k * self.inputs..(k + 1) * self.inputs];
        row.iter().zip(x).map(|(b, x)| b * x).sum()
    }

    /// Whether a step by h keeps every amplitude within the floating-point range (bounded by
    /// |e^{lambda h}| |zeta| + |h phi_1| |beta . u| + |h^2 phi_2| |beta . u'| below 1e300), the
    /// factors formed for it; the state's amplitudes are not changed. Checked mode by mode only
    /// where a mode grows or an input is huge: otherwise every factor has modulus at most one
    /// and the amplitudes stay of the inputs' size.
    pub fn check_step<U: InputVector>(
        &self,
        s: &mut ForcedState,
        inputs: &Inputs<U>,
        h: f64,
    ) -> Result<(), ModelError> {
        self.prepare(s, h);
        let (u, u_dot) = (inputs.u.as_ref(), inputs.u_dot.as_ref());
        let huge = u.iter().chain(u_dot).any(|x| x.abs() > 1e100);
        if !self.growing && !huge {
            return Ok(());
        }
        let Some(f) = s.factors.as_ref() else {
            unreachable!("the factors were just formed")
        };
        for k in 0..s.n {
            let [e, f1, f2] = f.get(k);
            let (bu, bud) = (self.drive(k, u), self.drive(k, u_dot));
            let bound =
                e.norm() * s.zeta(k).norm() + f1.norm() * bu.norm() + f2.norm() * bud.norm();
            let representable = bound < 1e300; // false for NaN too
            if !representable {
                return Err(ModelError::ForcedOverflow {
                    lambda: self.lambda[k],
                });
            }
        }
        Ok(())
    }

    /// The factors of step size h in `s` (kept from the last step, shifted from a nearby one,
    /// or formed in full).
    fn prepare(&self, s: &mut ForcedState, h: f64) {
        if s.factors.as_ref().map(|f| f.h) != Some(h) {
            let near = |f: &Factors| {
                let lam_max = self.lambda.iter().map(|l| l.norm()).fold(0.0, f64::max);
                lam_max * (h - f.h).abs() < 1e-9
            };
            s.factors = Some(match &s.base {
                Some(b) if near(b) => b.shifted(&self.lambda, h),
                _ => {
                    let f = Factors::new(&self.lambda, self.hot.padded, h);
                    s.base = Some(f.clone());
                    f
                }
            });
        }
    }

    /// Advances by h with the inputs linear over the step; the inputs end at u + h u_dot.
    /// [`ForcedModel::check_step`] says beforehand whether the amplitudes stay finite.
    pub fn step<U: InputVector>(&self, s: &mut ForcedState, inputs: &mut Inputs<U>, h: f64) {
        self.prepare(s, h);
        let Some(f) = s.factors.as_ref() else {
            unreachable!("the factors were just formed")
        };
        let (u, u_dot) = (inputs.u.as_ref(), inputs.u_dot.as_ref());
        let drive = u.iter().any(|x| *x != 0.0);
        let ramp = u_dot.iter().any(|x| *x != 0.0);
        if s.at_rest && !drive && !ramp {
            return;
        }
        kernels::step(&self.hot, f, &mut s.zr, &mut s.zi, u, u_dot, drive, ramp);
        // Without inputs the amplitudes decay until they are negligible (then zero, see the
        // kernel), and the state is at rest again; with inputs it is not.
        s.at_rest = !drive && !ramp && s.zr.iter().chain(&s.zi).all(|x| *x == 0.0);
        if ramp {
            inputs.advance(h);
        }
    }

    /// Advances by h with each input a cubic over the step, u_i(t_0 + tau) = sum_n c[i][n]
    /// tau^n (the track geometry under the wheels, geometry.rs): exactly, from
    /// int_0^h e^{lambda (h - tau)} tau^n dtau = n! h^(n+1) phi_(n+1)(lambda h),
    ///
    /// ```text
    /// zeta_k(t_0 + h) = e^{lambda_k h} zeta_k + sum_n n! h^(n+1) phi_(n+1)(lambda_k h) beta_k . c_n.
    /// ```
    ///
    /// The caller forms the inputs at t_0 + h for the outputs. An error (the state unchanged)
    /// where an amplitude would leave the floating-point range.
    pub fn step_cubic(
        &self,
        s: &mut ForcedState,
        c: &[[f64; 4]],
        h: f64,
    ) -> Result<(), ModelError> {
        assert_eq!(c.len(), self.inputs, "one cubic per input");
        self.advance(s, |k, lam, zeta| {
            let phi = phi_sequence(lam * h);
            let mut z = phi[0] * zeta;
            let mut scale = h;
            for (n, phi_n) in phi[1..].iter().enumerate() {
                let drive: C64 = (0..self.inputs)
                    .map(|i| self.beta[k * self.inputs + i] * c[i][n])
                    .sum();
                z += scale * phi_n * drive;
                scale *= h * (n + 1) as f64;
            }
            z
        })
    }

    /// Steps the modal amplitudes of a harmonic input alone, exactly: input `input` is
    /// u(t_0 + tau) = Im(amp e^{i omega tau}) over the step (the others zero), added to what
    /// the state already holds (the model is linear: the caller steps the rest of the inputs
    /// first, from the same t_0):
    ///
    /// ```text
    /// zeta_k += beta_k,i (amp I(omega) - conj(amp) I(-omega)) / 2i,
    /// I(omega) = int_0^h e^{lambda_k (h - tau)} e^{i omega tau} dtau
    ///          = (e^{i omega h} - e^{lambda_k h}) / (i omega - lambda_k)
    /// ```
    ///
    /// (by h e^{lambda_k h} phi_1((i omega - lambda_k) h) where abs((i omega - lambda_k) h) < 1,
    /// the difference quotient otherwise: no cancellation in either, and no overflow of
    /// e^{-lambda h} for fast modes over long steps). An error (the state unchanged) where an
    /// amplitude would leave the floating-point range.
    pub fn step_harmonic(
        &self,
        s: &mut ForcedState,
        input: usize,
        amp: C64,
        omega: f64,
        h: f64,
    ) -> Result<(), ModelError> {
        assert!(input < self.inputs, "input {input} of {}", self.inputs);
        let i_omega = C64::new(0.0, omega);
        let integral = |lam: C64, w: C64| {
            let z = (w - lam) * h;
            if z.norm_sqr() < 1.0 {
                h * (lam * h).exp() * phi1(z)
            } else {
                ((w * h).exp() - (lam * h).exp()) / (w - lam)
            }
        };
        self.advance(s, |k, lam, zeta| {
            let drive = (amp * integral(lam, i_omega) - amp.conj() * integral(lam, -i_omega))
                / C64::new(0.0, 2.0);
            zeta + self.beta[k * self.inputs + input] * drive
        })
    }

    /// Each mode's new amplitude `next(k, lambda_k, zeta_k)`, committed only if every one is
    /// representable (else the state is unchanged and the error names the mode).
    fn advance(
        &self,
        s: &mut ForcedState,
        next: impl Fn(usize, C64, C64) -> C64,
    ) -> Result<(), ModelError> {
        let mut out = Vec::with_capacity(s.n);
        for (k, lam) in self.lambda.iter().enumerate() {
            let z = next(k, *lam, s.zeta(k));
            let representable = z.norm() < 1e300; // false for NaN too
            if !representable {
                return Err(ModelError::ForcedOverflow { lambda: *lam });
            }
            out.push(z);
        }
        for (k, z) in out.into_iter().enumerate() {
            s.zr[k] = z.re;
            s.zi[k] = z.im;
        }
        s.at_rest = false;
        Ok(())
    }

    /// The feed-through of the inputs and their rates to output `o`.
    fn feed<U: InputVector>(&self, inputs: &Inputs<U>, o: usize) -> f64 {
        let (u, u_dot) = (inputs.u.as_ref(), inputs.u_dot.as_ref());
        (0..self.inputs)
            .map(|i| self.d[(o, i)] * u[i] + self.d1[(o, i)] * u_dot[i])
            .sum()
    }

    /// Output `o` (a row of the realization: a channel or the probe) of the forced part.
    pub fn output<U: InputVector>(&self, s: &ForcedState, inputs: &Inputs<U>, o: usize) -> f64 {
        let modal: f64 = (0..s.n)
            .map(|k| {
                let c = self.out[o][k];
                c.re * s.zr[k] - c.im * s.zi[k]
            })
            .sum();
        modal + self.feed(inputs, o)
    }

    /// Sum of the magnitudes of the terms of output `o` (its rounding scale: two summation orders
    /// of the same terms differ by a few ulps of this, not of the output, where modes cancel).
    pub fn output_scale<U: InputVector>(
        &self,
        s: &ForcedState,
        inputs: &Inputs<U>,
        o: usize,
    ) -> f64 {
        let (u, u_dot) = (inputs.u.as_ref(), inputs.u_dot.as_ref());
        let mut acc = 0.0;
        for k in 0..self.lambda.len() {
            acc += self.out[o][k].norm() * s.zeta(k).norm();
        }
        for i in 0..self.inputs {
            acc += (self.d[(o, i)] * u[i]).abs() + (self.d1[(o, i)] * u_dot[i]).abs();
        }
        acc
    }

    /// Every output row of the forced part at once into `y` (of [`ForcedModel::outputs`]
    /// entries; the mode loop outside, the outputs inside: independent sums the compiler
    /// vectorises).
    pub fn outputs_into<U: InputVector>(&self, s: &ForcedState, inputs: &Inputs<U>, y: &mut [f64]) {
        kernels::outputs(
            &self.hot,
            &s.zr[..s.n],
            &s.zi[..s.n],
            inputs.u.as_ref(),
            inputs.u_dot.as_ref(),
            y,
        );
    }

    /// d^n y_o / dt^n for n = 1, 2 (inputs linear in time: u'' = 0).
    pub fn output_derivative<U: InputVector>(
        &self,
        s: &ForcedState,
        inputs: &Inputs<U>,
        o: usize,
        order: u32,
    ) -> f64 {
        let (u, u_dot) = (inputs.u.as_ref(), inputs.u_dot.as_ref());
        let row = &self.out[o];
        let mut acc = 0.0;
        for k in 0..self.lambda.len() {
            let mut dz = self.lambda[k] * s.zeta(k) + self.drive(k, u);
            if order >= 2 {
                dz = self.lambda[k] * dz + self.drive(k, u_dot);
            }
            acc += row[k].re * dz.re - row[k].im * dz.im;
        }
        if order == 1 {
            for i in 0..self.inputs {
                acc += self.d[(o, i)] * u_dot[i];
            }
        }
        acc
    }

    /// Every transfer of the modal model at s (outputs x inputs): [`ForcedModel::transfer`]
    /// for all pairs, each mode's resolvent formed once.
    pub fn transfer_matrix(&self, s: C64) -> DMatrix<C64> {
        let (no, ni, m) = (self.outputs, self.inputs, self.lambda.len());
        let mut h = DMatrix::from_fn(no, ni, |o, i| {
            C64::new(self.d[(o, i)], 0.0) + s * self.d1[(o, i)]
        });
        // Mode k adds out_k beta_k^T / (w_k (s - lambda_k)) and, for a pair, its conjugate
        // mode's conj(out_k beta_k^T) / (w_k (s - conj lambda_k)).
        let mut left = DMatrix::<C64>::zeros(no, 2 * m);
        let mut right = DMatrix::<C64>::zeros(2 * m, ni);
        for k in 0..m {
            let r = 1.0 / (self.weight[k] * (s - self.lambda[k]));
            let pair = self.lambda[k].im != 0.0;
            let rc = if pair {
                1.0 / (self.weight[k] * (s - self.lambda[k].conj()))
            } else {
                C64::new(0.0, 0.0)
            };
            for o in 0..no {
                left[(o, 2 * k)] = self.out[o][k] * r;
                left[(o, 2 * k + 1)] = self.out[o][k].conj() * rc;
            }
            for i in 0..ni {
                let b = self.beta[k * ni + i];
                right[(2 * k, i)] = b;
                right[(2 * k + 1, i)] = b.conj();
            }
        }
        h += left * right;
        h
    }

    /// The transfer of the modal model at s, for checking the diagonalisation.
    pub fn transfer(&self, s: C64, o: usize, i: usize) -> C64 {
        let mut h = C64::new(self.d[(o, i)], 0.0) + s * self.d1[(o, i)];
        for k in 0..self.lambda.len() {
            let b = self.beta[k * self.inputs + i];
            let t = self.out[o][k] * b / (self.weight[k] * (s - self.lambda[k]));
            if self.lambda[k].im != 0.0 {
                let t2 =
                    (self.out[o][k] * b).conj() / (self.weight[k] * (s - self.lambda[k].conj()));
                h += t + t2;
            } else {
                h += t;
            }
        }
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// phi_sequence against each phi_n summed from its own series (60 terms, |z| < 2: the
    /// evaluation it replaced) and, beyond, against the closed forms phi_1 = (e^z - 1) / z and
    /// phi_2 = (e^z - 1 - z) / z^2: relative 1e-14 over 20,000 points of the disk of radius 3.
    #[test]
    fn phi_sequence_matches_each_series() {
        let mut uniform = crate::testing::uniform(0x9e37_79b9_7f4a_7c15);
        let mut worst = 0.0f64;
        for _ in 0..20_000 {
            let (r, a) = (3.0 * uniform().sqrt(), std::f64::consts::TAU * uniform());
            let z = C64::from_polar(r, a);
            let got = phi_sequence(z);
            for (n, g) in got.iter().enumerate().skip(1) {
                let exact = if r < 2.0 {
                    let mut term = C64::new(1.0 / (1..=n).map(|k| k as f64).product::<f64>(), 0.0);
                    let mut sum = term;
                    for k in 1..60 {
                        term = term * z / (k + n) as f64;
                        sum += term;
                    }
                    sum
                } else {
                    match n {
                        1 => (z.exp() - 1.0) / z,
                        2 => (z.exp() - 1.0 - z) / (z * z),
                        _ => continue,
                    }
                };
                worst = worst.max((g - exact).norm() / exact.norm());
            }
        }
        assert!(worst < 1e-14, "{worst:e}");
    }

    #[test]
    fn phi2_series_and_closed_form_agree_where_they_meet() {
        for z in [
            C64::new(0.49, 0.0),
            C64::new(0.0, 0.499),
            C64::new(-0.3, 0.39),
        ] {
            let closed = (expm1(z) - z) / (z * z);
            assert!((phi2(z) - closed).norm() < 1e-14, "{z}");
        }
        assert!((phi2(C64::new(0.0, 0.0)) - 0.5).norm() == 0.0);
    }

    fn default_model() -> ForcedModel {
        super::super::ForcedResponse::new(&crate::Params::default(), 0.0, false)
            .expect("forced model")
            .model
    }

    /// A step size near the last one computed in full (up to the 1e-9 / max |lambda| the shift
    /// is taken for): the shifted factors equal the factors computed in full for it, element by
    /// element to the closed forms' own rounding, where the unshifted ones would be off by up
    /// to 5e-10 relative; and a step takes them.
    #[test]
    fn shifted_factors_equal_factors_computed_in_full() {
        let m = default_model();
        let h = 1e-3;
        let lam_max = m.lambda.iter().map(|l| l.norm()).fold(0.0, f64::max);
        let base = Factors::new(&m.lambda, m.hot.padded, h);
        for delta in [f64::EPSILON * h, 5e-10 / lam_max, -2e-10 / lam_max] {
            let h2 = h + delta;
            let shifted = base.shifted(&m.lambda, h2);
            let full = Factors::new(&m.lambda, m.hot.padded, h2);
            let parts = |f: &Factors| {
                let all: Vec<[C64; 3]> = (0..m.modes()).map(|k| f.get(k)).collect();
                [0, 1, 2].map(|p| {
                    let part = all.iter().map(|x| x[p]);
                    part.clone()
                        .map(|c| c.re)
                        .chain(part.map(|c| c.im))
                        .collect::<Vec<f64>>()
                })
            };
            for (a, b) in parts(&shifted).iter().zip(parts(&full).iter()) {
                let scale = b.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
                for (x, y) in a.iter().zip(b) {
                    assert!(
                        (x - y).abs() <= 1e-14 * y.abs() + 1e-15 * scale,
                        "delta {delta:e}: {x} vs {y}"
                    );
                }
            }
        }
        let mut s = m.quiet();
        let mut inputs = Inputs {
            u: [1e-3, 0.0, 10.0, 0.0, 0.0, 5.0],
            ..Inputs::default()
        };
        m.step(&mut s, &mut inputs, h);
        m.step(&mut s, &mut inputs, h * (1.0 + 2.0 * f64::EPSILON));
        assert_eq!(
            s.base.as_ref().map(|f| f.h),
            Some(h),
            "not recomputed in full"
        );
        assert_eq!(
            s.factors.as_ref().map(|f| f.h),
            Some(h * (1.0 + 2.0 * f64::EPSILON))
        );
    }

    /// The blocked, vectorised step equals the modal formula written with complex numbers.
    #[test]
    fn the_vectorised_step_is_the_modal_formula() {
        let m = default_model();
        let mut s = m.quiet();
        for k in 0..m.modes() {
            s.set_zeta(
                k,
                C64::new(1e-4 * (k as f64 + 1.0).sin(), 1e-4 * (k as f64).cos()),
            );
        }
        let mut inputs = Inputs {
            u: [1e-3, -2e-3, 10.0, 20.0, -30.0, 40.0],
            u_dot: [1e-2, 0.0, 0.0, 5.0, 0.0, -3.0],
        };
        let (before, before_inputs) = (s.clone(), inputs);
        let h = 7e-4;
        m.step(&mut s, &mut inputs, h);
        for k in 0..m.modes() {
            let z = m.lambda[k] * h;
            let bu = m.drive(k, &before_inputs.u);
            let bud = m.drive(k, &before_inputs.u_dot);
            let want = z.exp() * before.zeta(k) + h * phi1(z) * bu + h * h * phi2(z) * bud;
            let scale = before.zeta(k).norm() + (h * bu).norm() + (h * h * bud).norm();
            assert!((s.zeta(k) - want).norm() <= 1e-14 * scale, "mode {k}");
        }
        for i in 0..INPUTS {
            assert_eq!(inputs.u[i], before_inputs.u[i] + h * before_inputs.u_dot[i]);
        }
    }

    /// After the inputs stop, the forced amplitudes decay to zero without passing through the
    /// subnormal numbers, and the state is at rest again (nothing left to step).
    #[test]
    fn decayed_forced_amplitudes_become_zero_and_the_state_rests() {
        use crate::response::NEGLIGIBLE_AMPLITUDE;
        let m = default_model();
        let mut s = m.quiet();
        let mut inputs = Inputs {
            u: [1e-3, -2e-3, 10.0, 20.0, -30.0, 40.0],
            ..Inputs::default()
        };
        m.step(&mut s, &mut inputs, 1e-3);
        inputs.u = [0.0; INPUTS];
        assert!(!s.is_quiet(&inputs));
        let mut k = 0;
        while !s.is_quiet(&inputs) {
            m.step(&mut s, &mut inputs, 0.05);
            for part in s.zr.iter().chain(&s.zi) {
                assert!(
                    *part == 0.0 || part.abs() >= NEGLIGIBLE_AMPLITUDE,
                    "{part:e}"
                );
            }
            k += 1;
            assert!(
                k < 100_000,
                "still not at rest after {} s",
                f64::from(k) * 0.05
            );
        }
        assert!(s.zr.iter().chain(&s.zi).all(|x| *x == 0.0));
    }
}

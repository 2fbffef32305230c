//! The free response: the paper's solution z(x, t) = sum_k A_k(xi) e^{w_k t},
//! z_i(t) = sum_k xi_ik e^{w_k t}, Z_i(t) = sum_k zeta_ik e^{w_k t}, k = 0..8 (section 3), with
//! the constants fitted to the initial conditions (9), and a modal state that steps exactly.
//!
//! Each vehicle mode k contributes q_k e^{w_k t} times its mode vector; the eight amplitudes q_k
//! solve the 8 x 8 system sum_k q_k [xi_ik, zeta_ik, w_k xi_ik, w_k zeta_ik] = initial offsets
//! from static equilibrium. The eight modes are conjugate-closed and q of a conjugate mode is the
//! conjugate amplitude, so every output is evaluated as a real sum over the modes with Im w >= 0
//! (weight 2 for a complex pair, 1 for a real mode): real by construction.
//!
//! The rail follows the modes: at t = 0 it is A_0(xi) + sum_k q_k A_k(xi), not its static shape
//! (docs/model.md).

use nalgebra::{SMatrix, SVector};
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};

use super::beam::{Factored, PairGreen};
use super::dd::{exp_complex, exp_complex_small, Dd, DdComplex};
use super::error::ModelError;
use super::params::Params;
use super::spectrum::{ModeKind, Spectrum};
use super::statics::StaticSolution;
use super::system::ModeShape;

/// Initial offsets from static equilibrium, eq. (9): carbody points z_i, wheelsets Z_i and their
/// velocities [m, m/s]. Missing keys are 0; unknown keys are an error.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialOffsets {
    pub z1: f64,
    pub z2: f64,
    #[serde(rename = "Z1")]
    pub wheelset_z1: f64,
    #[serde(rename = "Z2")]
    pub wheelset_z2: f64,
    pub z1_dot: f64,
    pub z2_dot: f64,
    #[serde(rename = "Z1_dot")]
    pub wheelset_z1_dot: f64,
    #[serde(rename = "Z2_dot")]
    pub wheelset_z2_dot: f64,
}

impl InitialOffsets {
    /// Reads an initial-condition file (JSON, keys as in the struct).
    pub fn from_json(text: &str) -> Result<InitialOffsets, ModelError> {
        let x: InitialOffsets =
            serde_json::from_str(text).map_err(|e| ModelError::InitialFile {
                reason: e.to_string(),
            })?;
        x.validate()?;
        Ok(x)
    }

    /// Every offset must be finite.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, value) in self.named() {
            if !value.is_finite() {
                return Err(ModelError::InvalidInitial { name, value });
            }
        }
        Ok(())
    }

    fn named(&self) -> [(&'static str, f64); 8] {
        [
            ("z1", self.z1),
            ("z2", self.z2),
            ("Z1", self.wheelset_z1),
            ("Z2", self.wheelset_z2),
            ("z1_dot", self.z1_dot),
            ("z2_dot", self.z2_dot),
            ("Z1_dot", self.wheelset_z1_dot),
            ("Z2_dot", self.wheelset_z2_dot),
        ]
    }

    /// [z1, z2, Z1, Z2, z1_dot, z2_dot, Z1_dot, Z2_dot].
    pub fn as_array(&self) -> [f64; 8] {
        self.named().map(|(_, v)| v)
    }
}

/// The outputs of the model, in the order of the CSV columns and the FMU's output variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    X,
    CarbodyZ,
    CarbodyZDot,
    CarbodyZDdot,
    CarbodyPsi,
    CarbodyPsiDot,
    CarbodyPsiDdot,
    CarbodyZ1,
    CarbodyZ2,
    Wheelset1Z,
    Wheelset1ZDot,
    Wheelset1ZDdot,
    Wheelset2Z,
    Wheelset2ZDot,
    Wheelset2ZDdot,
    Suspension1F,
    Suspension2F,
    Contact1X,
    Contact1RailZ,
    Contact1F,
    Contact2X,
    Contact2RailZ,
    Contact2F,
}

/// Number of output channels.
pub const CHANNELS: usize = 23;

impl Channel {
    pub const ALL: [Channel; CHANNELS] = {
        use Channel::*;
        [
            X,
            CarbodyZ,
            CarbodyZDot,
            CarbodyZDdot,
            CarbodyPsi,
            CarbodyPsiDot,
            CarbodyPsiDdot,
            CarbodyZ1,
            CarbodyZ2,
            Wheelset1Z,
            Wheelset1ZDot,
            Wheelset1ZDdot,
            Wheelset2Z,
            Wheelset2ZDot,
            Wheelset2ZDdot,
            Suspension1F,
            Suspension2F,
            Contact1X,
            Contact1RailZ,
            Contact1F,
            Contact2X,
            Contact2RailZ,
            Contact2F,
        ]
    };

    /// The output's name (CSV column, FMU variable).
    pub const fn name(self) -> &'static str {
        use Channel::*;
        match self {
            X => "x",
            CarbodyZ => "carbody.z",
            CarbodyZDot => "carbody.z_dot",
            CarbodyZDdot => "carbody.z_ddot",
            CarbodyPsi => "carbody.psi",
            CarbodyPsiDot => "carbody.psi_dot",
            CarbodyPsiDdot => "carbody.psi_ddot",
            CarbodyZ1 => "carbody.z1",
            CarbodyZ2 => "carbody.z2",
            Wheelset1Z => "wheelset1.Z",
            Wheelset1ZDot => "wheelset1.Z_dot",
            Wheelset1ZDdot => "wheelset1.Z_ddot",
            Wheelset2Z => "wheelset2.Z",
            Wheelset2ZDot => "wheelset2.Z_dot",
            Wheelset2ZDdot => "wheelset2.Z_ddot",
            Suspension1F => "suspension1.F",
            Suspension2F => "suspension2.F",
            Contact1X => "contact1.x",
            Contact1RailZ => "contact1.rail_z",
            Contact1F => "contact1.F",
            Contact2X => "contact2.x",
            Contact2RailZ => "contact2.rail_z",
            Contact2F => "contact2.F",
        }
    }

    /// Position in [`Channel::ALL`] (the declaration order).
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// One value per [`Channel`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs(pub [f64; CHANNELS]);

impl Outputs {
    pub fn get(&self, c: Channel) -> f64 {
        self.0[c.index()]
    }
}

/// Upper bound on the number of modes in a modal state (the eight vehicle modes).
const MAX_MODES: usize = 8;

/// A modal amplitude below this (in both parts) is set to zero: its share of any output is
/// below 1e-240 in SI units, and a decaying amplitude would otherwise pass through the
/// subnormal numbers, whose arithmetic costs a hundred times more (after half an hour of
/// simulated time for the slowest mode of the defaults).
pub const NEGLIGIBLE_AMPLITUDE: f64 = 1e-250;

/// The step factors e^{w_r h} of a modal state and the cache they are kept in (the wagon's
/// [`ModalState`] and the general vehicle's state share it).
pub(crate) struct StepFactors<'a> {
    /// The step size the factors are for.
    pub cache_h: &'a mut Option<f64>,
    pub cache: &'a mut [DdComplex],
    /// The factors of the last step size computed in full: a step size within a few ulps of it
    /// (a master that forms h = t_{n+1} - t_n) is corrected from it by a short series.
    pub base_h: &'a mut Option<f64>,
    pub base: &'a mut [DdComplex],
}

impl StepFactors<'_> {
    /// Makes `cache` hold e^{w_r h} in double-double (refuses h that is not finite and positive).
    pub fn prepare(&mut self, w: &[C64], h: f64) -> Result<(), ModelError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::InvalidStep { h });
        }
        if *self.cache_h == Some(h) {
            return Ok(());
        }
        let w_max = w.iter().map(|w| w.norm()).fold(0.0, f64::max);
        match *self.base_h {
            Some(h0) if w_max * (h - h0).abs() < 1e-9 => {
                for r in 0..w.len() {
                    self.cache[r] = self.base[r] * exp_complex_small(w[r], h - h0);
                }
            }
            _ => {
                for r in 0..w.len() {
                    self.cache[r] = exp_complex(w[r], h);
                }
                self.base.copy_from_slice(self.cache);
                *self.base_h = Some(h);
            }
        }
        *self.cache_h = Some(h);
        Ok(())
    }
}

/// Refuses a step whose result could leave the floating-point range (a growing mode over a long
/// time): |q e^{w h}| <= 2 max|parts of q| max|parts of e^{w h}|, checked before anything
/// changes. `t_after` is the time the step would reach (for the message).
pub(crate) fn refuse_overflow(
    q64: &[C64],
    factors: &[DdComplex],
    w: &[C64],
    t_after: f64,
) -> Result<(), ModelError> {
    let big = |z: C64| z.re.abs().max(z.im.abs());
    for r in 0..q64.len() {
        let size = big(q64[r]) * big(factors[r].to_c64());
        let representable = size < 1e300; // false for NaN too
        if !representable && q64[r] != C64::new(0.0, 0.0) {
            return Err(ModelError::Overflow {
                t: t_after,
                growth: w[r].re,
            });
        }
    }
    Ok(())
}

/// q_r <- q_r e^{w_r h} in double-double for the modes whose amplitude is not zero (exactly
/// zero: norm_sqr would underflow for amplitudes below 1e-154); a negligible result becomes
/// zero. Compiled also with the fused multiply-add that the error-free products use (without
/// it each is a library call); the products are exact either way, so the bits are the same.
#[multiversion::multiversion(targets("x86_64+avx2+avx+fma"))]
pub(crate) fn advance_modes(q: &mut [DdComplex], q64: &mut [C64], factor: &[DdComplex]) {
    let zero = C64::new(0.0, 0.0);
    for ((q, q64), e) in q.iter_mut().zip(q64.iter_mut()).zip(factor) {
        if *q64 != zero {
            *q = *q * *e;
            *q64 = q.to_c64();
            if q64.re.abs().max(q64.im.abs()) < NEGLIGIBLE_AMPLITUDE {
                *q = DdComplex::from_c64(zero);
                *q64 = zero;
            }
        }
    }
}

/// The channels padded to whole AVX registers (the padding's coefficients are zero).
const PADDED_CHANNELS: usize = 24;

/// sum_r Re(coef[r][c] q_r) for every channel c at once, each sum in the order of the modes
/// (compiled also for AVX2 and chosen at run time; the vectors run across the channels, so
/// every processor gives the same bits).
#[multiversion::multiversion(targets("x86_64+avx2+avx"))]
fn channel_sums(
    coef_re: &[[f64; PADDED_CHANNELS]; MAX_MODES],
    coef_im: &[[f64; PADDED_CHANNELS]; MAX_MODES],
    q: &[C64],
) -> [f64; PADDED_CHANNELS] {
    let mut acc = [0.0; PADDED_CHANNELS];
    for ((kr, ki), q) in coef_re.iter().zip(coef_im).zip(q) {
        for c in 0..PADDED_CHANNELS {
            acc[c] += kr[c] * q.re - ki[c] * q.im;
        }
    }
    acc
}

/// One vehicle mode as the response uses it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    w: C64,
    shape: ModeShape,
    beam: Factored,
    /// The slowest spatial decay rate of the mode's rail field, min |Re lambda| [1/m].
    decay: f64,
    /// B at both wheels at once.
    pair: PairGreen,
}

/// The fitted free response of the paper's initial-value problem.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeResponse {
    pub params: Params,
    pub spectrum: Spectrum,
    pub statics: StaticSolution,
    pub initial: InitialOffsets,
    /// The eight vehicle modes with their amplitudes q_k at t = 0.
    terms: Vec<(Term, C64)>,
    /// Indices into `terms` of the representatives (Im w >= 0) and their weights (2 or 1).
    reps: Vec<(usize, f64)>,
    /// Output coefficients: channel c of representative r is weight * Re(coef[c][r] * q_r).
    coef: [[C64; MAX_MODES]; CHANNELS],
    /// The same by mode, real and imaginary parts (coef_re[r][c]), for forming every channel at
    /// once: the sums run across the channels, each in the order of the modes.
    coef_re: [[f64; PADDED_CHANNELS]; MAX_MODES],
    coef_im: [[f64; PADDED_CHANNELS]; MAX_MODES],
    /// Static (and speed-independent) part of each channel; `X`-like channels add v t.
    offset: [f64; CHANNELS],
    /// The slowest spatial decay rate of the static rail field [1/m].
    static_decay: f64,
    /// P at w = 0 and B at both wheels.
    static_beam: Factored,
    static_pair: PairGreen,
}

/// min |Re lambda| over the roots of P: the field decays at least like e^{-that |eta|}.
fn slowest_decay(f: &Factored) -> f64 {
    f.roots()
        .iter()
        .map(|r| r.re.abs())
        .fold(f64::MAX, f64::min)
}

/// The modal amplitudes at one instant, advanced exactly by [`ModalState::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalState {
    /// q_r(t) of the representatives, in double-double (see [`super::dd`]).
    q: [DdComplex; MAX_MODES],
    /// The same rounded to f64, what the outputs are formed from.
    q64: [C64; MAX_MODES],
    n: usize,
    /// The complex frequencies of the representatives.
    w: [C64; MAX_MODES],
    /// Time since release as a double-double sum of the steps.
    time: Dd,
    /// The step factors exp(w h) of the last step size h.
    cache_h: Option<f64>,
    cache: [DdComplex; MAX_MODES],
    /// The factors of the last step size computed in full: a step size within a few ulps of it
    /// (a master that forms h = t_{n+1} - t_n) is corrected from it by a short series.
    base_h: Option<f64>,
    base: [DdComplex; MAX_MODES],
}

impl ModalState {
    /// Time since release [s].
    pub fn time(&self) -> f64 {
        self.time.hi + self.time.lo
    }

    /// Advances by h > 0: q_r <- q_r e^{w_r h}, with the factor in double-double so that steps
    /// compose exactly (N steps of h equal one evaluation at N h to rounding). A mode whose
    /// amplitude is zero stays zero, however large its factor; a step whose result would not be
    /// finite (a growing mode over a long time) is refused and leaves the state unchanged.
    pub fn step(&mut self, h: f64) -> Result<(), ModelError> {
        self.check_step(h)?;
        advance_modes(
            &mut self.q[..self.n],
            &mut self.q64[..self.n],
            &self.cache[..self.n],
        );
        self.time = self.time + Dd::new(h);
        Ok(())
    }

    /// Whether a step by h can be taken ([`ModalState::step`]'s refusals), the factors e^{w h}
    /// formed for it; the state itself is not changed (so that a step of several parts can be
    /// checked before any part is committed).
    pub fn check_step(&mut self, h: f64) -> Result<(), ModelError> {
        let n = self.n;
        let mut factors = StepFactors {
            cache_h: &mut self.cache_h,
            cache: &mut self.cache[..n],
            base_h: &mut self.base_h,
            base: &mut self.base[..n],
        };
        factors.prepare(&self.w[..n], h)?;
        refuse_overflow(
            &self.q64[..n],
            &self.cache[..n],
            &self.w[..n],
            self.time() + h,
        )
    }

    /// The exact content of the state: the time since release and the amplitudes, as
    /// double-double parts ([hi, lo] and [re hi, re lo, im hi, im lo]), for serialisation.
    pub fn to_raw(&self) -> RawModalState {
        RawModalState {
            time: [self.time.hi, self.time.lo],
            q: (0..self.n)
                .map(|r| {
                    let q = self.q[r];
                    [q.re.hi, q.re.lo, q.im.hi, q.im.lo]
                })
                .collect(),
        }
    }

    /// The amplitudes q_r(t) of the representatives (Im w >= 0), with their frequencies.
    pub fn amplitudes(&self) -> impl Iterator<Item = (C64, C64)> + '_ {
        (0..self.n).map(|r| (self.w[r], self.q64[r]))
    }
}

/// The rail deflection at one fixed moving-frame position (see [`FreeResponse::rail_row`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailRow {
    static_value: f64,
    coef: [C64; MAX_MODES],
}

impl RailRow {
    /// z at the row's position for the state's time [m].
    pub fn value(&self, state: &ModalState) -> f64 {
        let mut z = self.static_value;
        for r in 0..state.n {
            let q = state.q64[r];
            z += self.coef[r].re * q.re - self.coef[r].im * q.im;
        }
        z
    }

    /// d^n z / dt^n at the row's (moving-frame) position, n = 1 or 2: each mode's term is
    /// q_k e^{w_k t}, so its derivative carries w_k^n.
    pub fn derivative(&self, state: &ModalState, order: u32) -> f64 {
        let mut z = 0.0;
        for r in 0..state.n {
            let a = self.coef[r] * state.q64[r] * state.w[r].powu(order);
            z += a.re;
        }
        z
    }
}

/// The exact content of a [`ModalState`] (see [`ModalState::to_raw`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RawModalState {
    pub time: [f64; 2],
    pub q: Vec<[f64; 4]>,
}

impl RawModalState {
    /// The time and the `n` amplitudes in double-double; `None` if there are not `n`, a value is
    /// not finite or the time is negative.
    pub(crate) fn parts(&self, n: usize) -> Option<(Dd, Vec<DdComplex>)> {
        let finite = self
            .time
            .iter()
            .chain(self.q.iter().flatten())
            .all(|x| x.is_finite());
        if self.q.len() != n || !finite || self.time[0] < 0.0 {
            return None;
        }
        let time = Dd {
            hi: self.time[0],
            lo: self.time[1],
        };
        let q = self
            .q
            .iter()
            .map(|q| DdComplex {
                re: Dd { hi: q[0], lo: q[1] },
                im: Dd { hi: q[2], lo: q[3] },
            })
            .collect();
        Some((time, q))
    }
}

impl FreeResponse {
    /// A modal state of this response with the exact content `raw` (from
    /// [`ModalState::to_raw`] of a state of a response to the same parameters). `None` if
    /// the number of modes differs or a value is not finite.
    pub fn restore(&self, raw: &RawModalState) -> Option<ModalState> {
        let (time, q) = raw.parts(self.reps.len())?;
        let mut s = self.state_at(0.0);
        s.time = time;
        for (r, q) in q.into_iter().enumerate() {
            s.q[r] = q;
            s.q64[r] = q.to_c64();
        }
        Some(s)
    }

    /// Solves the spectrum and the static part and fits the eight vehicle modes to `initial`.
    pub fn new(params: &Params, initial: &InitialOffsets) -> Result<FreeResponse, ModelError> {
        let spectrum = Spectrum::solve(params)?;
        FreeResponse::from_spectrum(params, spectrum, initial)
    }

    /// As [`FreeResponse::new`] with a spectrum already solved for `params`.
    pub fn from_spectrum(
        params: &Params,
        spectrum: Spectrum,
        initial: &InitialOffsets,
    ) -> Result<FreeResponse, ModelError> {
        initial.validate()?;
        let statics = StaticSolution::new(params)?;
        let beam = super::beam::MovingBeam::new(params);
        let modes: Vec<_> = spectrum
            .modes
            .iter()
            .filter(|m| m.kind == ModeKind::Vehicle)
            .collect();
        if modes.len() != MAX_MODES {
            return Err(ModelError::TooFewVehicleModes {
                found: modes.len(),
                detail: "the spectrum holds a different number of vehicle modes".into(),
            });
        }
        // Fit (9): sum_k q_k [xi, zeta, w xi, w zeta]_k = offsets.
        let mut a = SMatrix::<C64, 8, 8>::zeros();
        for (k, m) in modes.iter().enumerate() {
            let s = &m.shape;
            let col = [s.xi[0], s.xi[1], s.zeta[0], s.zeta[1]];
            for (row, c) in col.iter().enumerate() {
                a[(row, k)] = *c;
                a[(row + 4, k)] = m.w * c;
            }
        }
        let rhs = SVector::<C64, 8>::from_iterator(initial.as_array().map(|x| C64::new(x, 0.0)));
        let q = a.lu().solve(&rhs).ok_or(ModelError::SingularModalMatrix)?;
        if q.iter().any(|c| !(c.re.is_finite() && c.im.is_finite())) {
            return Err(ModelError::SingularModalMatrix);
        }
        let mut terms = Vec::with_capacity(MAX_MODES);
        for (k, m) in modes.iter().enumerate() {
            let factored = beam.factor(m.w)?;
            let term = Term {
                w: m.w,
                shape: m.shape,
                beam: factored,
                decay: slowest_decay(&factored),
                pair: factored.pair(params.axle_base()),
            };
            terms.push((term, q[k]));
        }
        let reps: Vec<(usize, f64)> = terms
            .iter()
            .enumerate()
            .filter(|(_, (t, _))| t.w.im >= 0.0)
            .map(|(k, (t, _))| (k, if t.w.im > 0.0 { 2.0 } else { 1.0 }))
            .collect();
        let mut coef = [[C64::new(0.0, 0.0); MAX_MODES]; CHANNELS];
        for (r, (k, weight)) in reps.iter().enumerate() {
            let (t, _) = &terms[*k];
            for c in Channel::ALL {
                coef[c.index()][r] = *weight * modal_coefficient(params, t, c);
            }
        }
        let mut offset = [0.0; CHANNELS];
        for c in Channel::ALL {
            offset[c.index()] = static_value(params, &statics, c);
        }
        let static_beam = beam.factor(C64::new(0.0, 0.0))?;
        Ok(FreeResponse {
            static_decay: slowest_decay(&static_beam),
            static_pair: static_beam.pair(params.axle_base()),
            static_beam,
            params: *params,
            spectrum,
            statics,
            initial: *initial,
            terms,
            reps,
            coef,
            coef_re: std::array::from_fn(|r| {
                std::array::from_fn(|c| if c < CHANNELS { coef[c][r].re } else { 0.0 })
            }),
            coef_im: std::array::from_fn(|r| {
                std::array::from_fn(|c| if c < CHANNELS { coef[c][r].im } else { 0.0 })
            }),
            offset,
        })
    }

    /// The modal state at time t after release (direct evaluation q_k e^{w_k t}).
    pub fn state_at(&self, t: f64) -> ModalState {
        let zero = C64::new(0.0, 0.0);
        let dd_zero = DdComplex::from_c64(zero);
        let mut s = ModalState {
            q: [dd_zero; MAX_MODES],
            q64: [zero; MAX_MODES],
            n: self.reps.len(),
            w: [zero; MAX_MODES],
            time: Dd::new(t),
            cache_h: None,
            cache: [dd_zero; MAX_MODES],
            base_h: None,
            base: [dd_zero; MAX_MODES],
        };
        for (r, (k, _)) in self.reps.iter().enumerate() {
            let (term, q0) = &self.terms[*k];
            s.w[r] = term.w;
            s.q[r] = DdComplex::from_c64(q0 * (term.w * t).exp());
            s.q64[r] = s.q[r].to_c64();
        }
        s
    }

    /// Every output at the state's time.
    pub fn outputs(&self, state: &ModalState) -> Outputs {
        let mut out = Outputs([0.0; CHANNELS]);
        self.outputs_into(state, &mut out);
        out
    }

    /// Every output at the state's time, written into `into`.
    pub fn outputs_into(&self, state: &ModalState, into: &mut Outputs) {
        let acc = channel_sums(&self.coef_re, &self.coef_im, &state.q64[..state.n]);
        let out = &mut into.0;
        for c in 0..CHANNELS {
            out[c] = self.offset[c] + acc[c];
        }
        let x = self.params.v * state.time();
        for c in [Channel::X, Channel::Contact1X, Channel::Contact2X] {
            out[c.index()] += x;
        }
    }

    /// d^n y / dt^n of one output at the state's time, n = 1 or 2 (exact: each mode's term is
    /// q_k e^{w_k t}; the positions x, contact_i.x grow like v t).
    pub fn output_derivative(&self, state: &ModalState, channel: Channel, order: u32) -> f64 {
        let row = &self.coef[channel.index()];
        let mut acc = 0.0;
        for r in 0..state.n {
            acc += (row[r] * state.q64[r] * state.w[r].powu(order)).re;
        }
        if order == 1
            && matches!(
                channel,
                Channel::X | Channel::Contact1X | Channel::Contact2X
            )
        {
            acc += self.params.v;
        }
        acc
    }

    /// The rail deflection at the fixed track position seen from the moving frame at
    /// xi(t) = x_s - v t, and its first two time derivatives along that path:
    /// d/dt = d/dt|_xi - v d/dxi, applied to the static field A_0(xi) and to each mode's
    /// q_k e^{w_k t} A_k(xi).
    pub fn rail_along(&self, state: &ModalState, xi: f64) -> [f64; 3] {
        let v = self.params.v;
        let a0 = self.statics.rail_field(xi);
        let mut out = [a0[0], -v * a0[1], v * v * a0[2]];
        let lengths = self.params.oriented_lengths();
        for (r, (k, weight)) in self.reps.iter().enumerate() {
            let (term, _) = &self.terms[*k];
            let q = state.q64[r] * *weight;
            let w = term.w;
            for i in 0..2 {
                let g = term.beam.green(xi - lengths[i]);
                let f = term.shape.force[i] * q;
                out[0] += (f * g[0]).re;
                out[1] += (f * (w * g[0] - v * g[1])).re;
                out[2] += (f * (w * w * g[0] - 2.0 * v * w * g[1] + v * v * g[2])).re;
            }
        }
        out
    }

    /// One output at the state's time (what [`FreeResponse::outputs`] gives for `channel`).
    pub fn output(&self, state: &ModalState, channel: Channel) -> f64 {
        let c = channel.index();
        let row = &self.coef[c];
        let mut acc = self.offset[c];
        for r in 0..state.n {
            let q = state.q64[r];
            acc += row[r].re * q.re - row[r].im * q.im;
        }
        if matches!(
            channel,
            Channel::X | Channel::Contact1X | Channel::Contact2X
        ) {
            acc += self.params.v * state.time();
        }
        acc
    }

    /// The rail deflection at a fixed moving-frame position `xi`, prepared once: evaluating it
    /// then costs as little as one output channel.
    pub fn rail_row(&self, xi: f64) -> RailRow {
        let lengths = self.params.oriented_lengths();
        let static_value = self.statics.rail_field(xi)[0];
        let mut coef = [C64::new(0.0, 0.0); MAX_MODES];
        for (r, (k, weight)) in self.reps.iter().enumerate() {
            let (term, _) = &self.terms[*k];
            for i in 0..2 {
                coef[r] += *weight * term.shape.force[i] * term.beam.green_value(xi - lengths[i]);
            }
        }
        RailRow { static_value, coef }
    }

    /// The rail deflection z at moving-frame position xi [m] (the value of
    /// [`FreeResponse::rail_field`] without the derivatives). Terms whose exponential factor
    /// is below e^-60 of the field's scale are skipped: far from the wheels the field vanishes
    /// to rounding.
    pub fn rail_value(&self, state: &ModalState, xi: f64) -> f64 {
        // eta_1 = xi - l1 at the leading wheel; the trailing wheel is L = l1 + l2 further.
        let eta = xi - self.params.vehicle.l1;
        let reach =
            |decay: f64| decay * eta.abs().min((eta + self.params.axle_base()).abs()) < 60.0;
        let mut z = 0.0;
        if reach(self.static_decay) {
            let b = self.static_pair.values(&self.static_beam, eta);
            let c = self.statics.contact_force;
            z += c[0] * b[0].re + c[1] * b[1].re;
        }
        for (r, (k, weight)) in self.reps.iter().enumerate() {
            let (term, _) = &self.terms[*k];
            if reach(term.decay) {
                let q = state.q64[r] * *weight;
                let b = term.pair.values(&term.beam, eta);
                let f = term.shape.force;
                z += (q * (f[0] * b[0] + f[1] * b[1])).re;
            }
        }
        z
    }

    /// The rail deflection field at moving-frame position xi [m]: `[d^n z / d xi^n for n = 0..3]`
    /// and the same for the moving-frame time derivative d/dt at fixed xi.
    pub fn rail_field(&self, state: &ModalState, xi: f64) -> ([f64; 4], [f64; 4]) {
        let mut z = self.statics.rail_field(xi);
        let mut dt = [0.0; 4];
        let lengths = self.params.oriented_lengths();
        for (r, (k, weight)) in self.reps.iter().enumerate() {
            let (term, _) = &self.terms[*k];
            let q = state.q64[r] * *weight;
            for i in 0..2 {
                let g = term.beam.green(xi - lengths[i]);
                let f = term.shape.force[i] * q;
                for n in 0..4 {
                    let a = f * g[n];
                    z[n] += a.re;
                    dt[n] += (a * term.w).re;
                }
            }
        }
        (z, dt)
    }

    /// The eight vehicle modes with their amplitudes q_k at t = 0 (all eight, conjugates too).
    pub fn modal_amplitudes(&self) -> Vec<(C64, C64)> {
        self.terms.iter().map(|(t, q)| (t.w, *q)).collect()
    }
}

/// Coefficient of q e^{w t} in channel c for one mode (before the weight).
fn modal_coefficient(p: &Params, t: &Term, c: Channel) -> C64 {
    use Channel::*;
    let s = &t.shape;
    let w = t.w;
    let (l1, l2, l) = (p.vehicle.l1, p.vehicle.l2, p.axle_base());
    let z0 = (l2 * s.xi[0] + l1 * s.xi[1]) / l;
    let psi = (s.xi[1] - s.xi[0]) / l;
    let sigma = |i: usize| p.suspension_stiffness()[i] + p.suspension_damping()[i] * w;
    let zero = C64::new(0.0, 0.0);
    match c {
        X | Contact1X | Contact2X => zero,
        CarbodyZ => z0,
        CarbodyZDot => w * z0,
        CarbodyZDdot => w * w * z0,
        CarbodyPsi => psi,
        CarbodyPsiDot => w * psi,
        CarbodyPsiDdot => w * w * psi,
        CarbodyZ1 => s.xi[0],
        CarbodyZ2 => s.xi[1],
        Wheelset1Z => s.zeta[0],
        Wheelset1ZDot => w * s.zeta[0],
        Wheelset1ZDdot => w * w * s.zeta[0],
        Wheelset2Z => s.zeta[1],
        Wheelset2ZDot => w * s.zeta[1],
        Wheelset2ZDdot => w * w * s.zeta[1],
        Suspension1F => sigma(0) * (s.xi[0] - s.zeta[0]),
        Suspension2F => sigma(1) * (s.xi[1] - s.zeta[1]),
        Contact1RailZ => s.rail[0],
        Contact1F => s.force[0],
        Contact2RailZ => s.rail[1],
        Contact2F => s.force[1],
    }
}

/// The static value of channel c (x-like channels: their value at t = 0).
fn static_value(p: &Params, st: &StaticSolution, c: Channel) -> f64 {
    use Channel::*;
    let lengths = p.oriented_lengths();
    match c {
        X => 0.0,
        Contact1X => lengths[0],
        Contact2X => lengths[1],
        CarbodyZ => st.carbody_z,
        CarbodyPsi => st.carbody_psi,
        CarbodyZ1 => st.carbody[0],
        CarbodyZ2 => st.carbody[1],
        Wheelset1Z => st.wheelset[0],
        Wheelset2Z => st.wheelset[1],
        Suspension1F => st.suspension_force[0],
        Suspension2F => st.suspension_force[1],
        Contact1RailZ => st.rail[0],
        Contact1F => st.contact_force[0],
        Contact2RailZ => st.rail[1],
        Contact2F => st.contact_force[1],
        CarbodyZDot | CarbodyZDdot | CarbodyPsiDot | CarbodyPsiDdot | Wheelset1ZDot
        | Wheelset1ZDdot | Wheelset2ZDot | Wheelset2ZDdot => 0.0,
    }
}

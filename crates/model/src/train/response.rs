//! The free response of a general vehicle (issue 10, item 4): the wagon's (response.rs) for any
//! configuration. Every degree of freedom is q_d(t) = q_d,static + sum_k a_k v_k,d e^{w_k t} over
//! the 2n vehicle modes k of the spectrum (n degrees of freedom), v_k the mode's null vector of
//! the characteristic matrix; the 2n amplitudes a_k solve
//!
//! ```text
//! sum_k a_k [v_k,d ; w_k v_k,d] = [offset_d ; velocity offset_d],   d = 1..n,
//! ```
//!
//! the paper's fit to the initial conditions (9) for any number of bodies and wheels. The modes
//! come in conjugate pairs (a real mode stands alone) and the conjugate mode's amplitude is the
//! conjugate amplitude, so every output is a real sum over the representatives (Im w >= 0),
//! weight 2 for a pair and 1 for a real mode, as for the wagon. As for the wagon, the rail
//! follows the modes: at t = 0 it is A_0(xi) + sum_k a_k A_k(xi), A_k(xi) = sum_l B(xi - X_l, w_k)
//! F_l,k (docs/model.md).
//!
//! The state steps exactly (a_k e^{w_k t} advanced by double-double factors, the wagon's
//! [`StepFactors`]), so N steps of h equal one evaluation at N h to rounding.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

use super::{Train, TrainSpectrum, TrainStatics};
use crate::beam::{Factored, MovingBeam};
use crate::dd::{Dd, DdComplex};
use crate::error::ModelError;
use crate::params::Params;
use crate::response::{advance_modes, refuse_overflow, RawModalState, StepFactors};
use crate::spectrum::ModeKind;

/// One output of a general vehicle's response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TrainChannel {
    /// The distance travelled, v t [m].
    X,
    /// Degree of freedom `dof` ([`Train::dofs`]) or its first or second time derivative.
    Dof { dof: usize, order: u32 },
    /// Force of suspension element or coupler `element` (compression positive) [N].
    Element { element: usize },
    /// Fixed-frame position of wheel `wheel`'s contact, its moving-frame position + v t [m].
    ContactX { wheel: usize },
    /// The rail deflection under wheel `wheel` [m].
    ContactRailZ { wheel: usize },
    /// Contact force of wheel `wheel` (compression positive) [N].
    ContactF { wheel: usize },
}

impl Train {
    /// Every output channel of this train, with its name: `x`; each degree of freedom, its
    /// `_dot` and `_ddot` (`coach.bogie1.z`, `coach.bogie1.z_dot`, ...); each element's force
    /// (`coach.secondary1.F`, `coupler1.F`); each wheel's `contactN.x`, `contactN.rail_z`,
    /// `contactN.F`, N = 1, 2, ... from the front of the train.
    pub fn channels(&self) -> Vec<(TrainChannel, String)> {
        let mut out = vec![(TrainChannel::X, "x".to_string())];
        for (dof, name) in self.dofs.iter().enumerate() {
            for (order, suffix) in [(0, ""), (1, "_dot"), (2, "_ddot")] {
                out.push((TrainChannel::Dof { dof, order }, format!("{name}{suffix}")));
            }
        }
        for (element, e) in self.elements.iter().enumerate() {
            out.push((
                TrainChannel::Element { element },
                format!("{}.F", e.output_name()),
            ));
        }
        for wheel in 0..self.wheels.len() {
            let j = wheel + 1;
            out.push((TrainChannel::ContactX { wheel }, format!("contact{j}.x")));
            out.push((
                TrainChannel::ContactRailZ { wheel },
                format!("contact{j}.rail_z"),
            ));
            out.push((TrainChannel::ContactF { wheel }, format!("contact{j}.F")));
        }
        out
    }

    /// The names of the suspension elements and couplers, in the order of
    /// [`TrainChannel::Element`].
    pub fn element_names(&self) -> Vec<String> {
        self.elements.iter().map(|e| e.output_name()).collect()
    }
}

/// One representative vehicle mode (Im w >= 0) as the response uses it.
#[derive(Debug, Clone)]
struct Rep {
    w: C64,
    /// 2 for a conjugate pair, 1 for a real mode.
    weight: f64,
    /// The amplitude a at t = 0 (times the mode vector below).
    a0: C64,
    /// The contact forces of the mode vector [N per unit amplitude].
    force: Vec<C64>,
    /// The beam at w (B of this mode's rail field).
    beam: Factored,
}

/// The fitted free response of a general vehicle.
#[derive(Debug, Clone)]
pub struct TrainResponse {
    pub params: Params,
    pub spectrum: TrainSpectrum,
    pub statics: TrainStatics,
    channels: Vec<TrainChannel>,
    reps: Vec<Rep>,
    /// Output coefficients by representative: channel c of representative r is
    /// Re(coef[r * channels + c] q_r) (the weight included), in real and imaginary parts.
    coef_re: Vec<f64>,
    coef_im: Vec<f64>,
    /// The static value of each channel (the moving ones: at t = 0).
    offset: Vec<f64>,
    /// The wheels' train positions and their static contact forces, and the beam at w = 0.
    wheel_x: Vec<f64>,
    static_beam: Factored,
}

/// The modal amplitudes of a [`TrainResponse`] at one instant, advanced exactly by
/// [`TrainState::step`].
#[derive(Debug, Clone, PartialEq)]
pub struct TrainState {
    q: Vec<DdComplex>,
    q64: Vec<C64>,
    w: Vec<C64>,
    time: Dd,
    cache_h: Option<f64>,
    cache: Vec<DdComplex>,
    base_h: Option<f64>,
    base: Vec<DdComplex>,
}

impl TrainState {
    /// Time since release [s].
    pub fn time(&self) -> f64 {
        self.time.hi + self.time.lo
    }

    /// Advances by h > 0 exactly (the wagon's [`crate::ModalState::step`]); a step whose result
    /// would not be finite is refused and leaves the state unchanged.
    pub fn step(&mut self, h: f64) -> Result<(), ModelError> {
        self.check_step(h)?;
        advance_modes(&mut self.q, &mut self.q64, &self.cache);
        self.time = self.time + Dd::new(h);
        Ok(())
    }

    /// Whether a step by h can be taken, the factors e^{w h} formed for it; the state is not
    /// changed.
    pub fn check_step(&mut self, h: f64) -> Result<(), ModelError> {
        StepFactors {
            cache_h: &mut self.cache_h,
            cache: &mut self.cache,
            base_h: &mut self.base_h,
            base: &mut self.base,
        }
        .prepare(&self.w, h)?;
        refuse_overflow(&self.q64, &self.cache, &self.w, self.time() + h)
    }

    /// The exact content of the state (time and amplitudes as double-double parts), for
    /// serialisation; [`TrainResponse::restore`] takes it back.
    pub fn to_raw(&self) -> RawModalState {
        RawModalState {
            time: [self.time.hi, self.time.lo],
            q: self
                .q
                .iter()
                .map(|q| [q.re.hi, q.re.lo, q.im.hi, q.im.lo])
                .collect(),
        }
    }

    /// The amplitudes of the representatives (Im w >= 0) with their frequencies.
    pub fn amplitudes(&self) -> impl Iterator<Item = (C64, C64)> + '_ {
        self.w.iter().copied().zip(self.q64.iter().copied())
    }
}

/// |Im w| below this fraction of |w| is a real mode (the search returns real zeros with
/// rounding-level imaginary parts).
const REAL_MODE: f64 = 1e-12;

impl TrainResponse {
    /// Solves the spectrum and the static part of `train` on `p`'s track and fits the vehicle
    /// modes to `offsets`: [q_d ; q_d'] from static equilibrium, 2n values in [`Train::dofs`]
    /// order.
    pub fn new(train: &Train, p: &Params, offsets: &[f64]) -> Result<TrainResponse, ModelError> {
        let spectrum = train.spectrum(p)?;
        TrainResponse::from_spectrum(train, p, spectrum, offsets)
    }

    /// As [`TrainResponse::new`] with a spectrum already solved for `p`.
    pub fn from_spectrum(
        train: &Train,
        p: &Params,
        spectrum: TrainSpectrum,
        offsets: &[f64],
    ) -> Result<TrainResponse, ModelError> {
        let n = train.dofs.len();
        if offsets.len() != 2 * n || offsets.iter().any(|x| !x.is_finite()) {
            return Err(ModelError::TrainResponse {
                reason: format!(
                    "the initial offsets must be {} finite numbers (every degree of freedom and \
                     its velocity), got {}",
                    2 * n,
                    offsets.len()
                ),
            });
        }
        let statics = train.statics(p)?;
        let beam = MovingBeam::new(p);
        let s_ref = train.contact[0].0;
        // The representatives and, for the fit, every mode (a pair's conjugate member too).
        let mut reps: Vec<(C64, f64, Vec<C64>)> = Vec::new();
        for m in spectrum
            .modes
            .iter()
            .filter(|m| m.kind == ModeKind::Vehicle)
        {
            if m.w.im.abs() <= REAL_MODE * m.w.norm() {
                // A real mode: its null vector is real up to one phase.
                let big = m
                    .shape
                    .iter()
                    .copied()
                    .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                    .unwrap_or(C64::new(1.0, 0.0));
                let phase = big.conj() / big.norm();
                let shape = m
                    .shape
                    .iter()
                    .map(|x| C64::new((x * phase).re, 0.0))
                    .collect();
                reps.push((C64::new(m.w.re, 0.0), 1.0, shape));
            } else if m.w.im > 0.0 {
                reps.push((m.w, 2.0, m.shape.clone()));
            }
        }
        let modes: usize = reps.iter().map(|r| r.1 as usize).sum();
        if modes != 2 * n {
            return Err(ModelError::TrainResponse {
                reason: format!(
                    "{modes} vehicle modes were found, the {n} degrees of freedom need {}",
                    2 * n
                ),
            });
        }
        let mut a = DMatrix::<C64>::zeros(2 * n, 2 * n);
        let mut col = 0;
        for (w, weight, shape) in &reps {
            let members: &[bool] = if *weight == 2.0 {
                &[false, true]
            } else {
                &[false]
            };
            for &conjugate in members {
                let f = |x: C64| if conjugate { x.conj() } else { x };
                let w = f(*w);
                for d in 0..n {
                    a[(d, col)] = f(shape[d]);
                    a[(n + d, col)] = w * f(shape[d]);
                }
                col += 1;
            }
        }
        let rhs = DVector::from_iterator(2 * n, offsets.iter().map(|&x| C64::new(x, 0.0)));
        let amplitudes = a.lu().solve(&rhs).ok_or(ModelError::SingularModalMatrix)?;
        if amplitudes
            .iter()
            .any(|c| !(c.re.is_finite() && c.im.is_finite()))
        {
            return Err(ModelError::SingularModalMatrix);
        }
        let mut fitted = Vec::with_capacity(reps.len());
        let mut col = 0;
        for (w, weight, shape) in reps {
            let force: Vec<C64> = shape[n..].iter().map(|x| x * s_ref).collect();
            fitted.push((
                Rep {
                    w,
                    weight,
                    a0: amplitudes[col],
                    force,
                    beam: beam.factor(w)?,
                },
                shape,
            ));
            col += weight as usize;
        }
        let channels: Vec<TrainChannel> = train.channels().into_iter().map(|c| c.0).collect();
        let nc = channels.len();
        let mut coef_re = vec![0.0; nc * fitted.len()];
        let mut coef_im = vec![0.0; nc * fitted.len()];
        for (r, (rep, shape)) in fitted.iter().enumerate() {
            for (c, &channel) in channels.iter().enumerate() {
                let k = rep.weight * modal_coefficient(train, rep, shape, channel);
                coef_re[r * nc + c] = k.re;
                coef_im[r * nc + c] = k.im;
            }
        }
        let offset = channels
            .iter()
            .map(|&c| static_value(train, &statics, c))
            .collect();
        Ok(TrainResponse {
            params: *p,
            spectrum,
            statics,
            channels,
            reps: fitted.into_iter().map(|f| f.0).collect(),
            coef_re,
            coef_im,
            offset,
            wheel_x: train.wheel_x.clone(),
            static_beam: beam.factor(C64::new(0.0, 0.0))?,
        })
    }

    /// The channels in the order of [`TrainResponse::outputs_into`] (those of
    /// [`Train::channels`]).
    pub fn channels(&self) -> &[TrainChannel] {
        &self.channels
    }

    /// A state of this response with the exact content `raw` (from [`TrainState::to_raw`] of a
    /// state of a response to the same configuration and parameters); `None` if the number of
    /// modes differs, a value is not finite or the time is negative.
    pub fn restore(&self, raw: &RawModalState) -> Option<TrainState> {
        let (time, q) = raw.parts(self.reps.len())?;
        let mut s = self.state_at(0.0);
        s.time = time;
        s.q64 = q.iter().map(|q| q.to_c64()).collect();
        s.q = q;
        Some(s)
    }

    /// The modal state at time t after release (direct evaluation a_k e^{w_k t}).
    pub fn state_at(&self, t: f64) -> TrainState {
        let zero = DdComplex::from_c64(C64::new(0.0, 0.0));
        let q: Vec<DdComplex> = self
            .reps
            .iter()
            .map(|r| DdComplex::from_c64(r.a0 * (r.w * t).exp()))
            .collect();
        TrainState {
            q64: q.iter().map(|q| q.to_c64()).collect(),
            q,
            w: self.reps.iter().map(|r| r.w).collect(),
            time: Dd::new(t),
            cache_h: None,
            cache: vec![zero; self.reps.len()],
            base_h: None,
            base: vec![zero; self.reps.len()],
        }
    }

    /// Every channel at the state's time, written into `out` (of [`TrainResponse::channels`]'s
    /// length).
    pub fn outputs_into(&self, state: &TrainState, out: &mut [f64]) {
        let nc = self.channels.len();
        out.copy_from_slice(&self.offset);
        for (r, q) in state.q64.iter().enumerate() {
            let (re, im) = (
                &self.coef_re[r * nc..(r + 1) * nc],
                &self.coef_im[r * nc..(r + 1) * nc],
            );
            for c in 0..nc {
                out[c] += re[c] * q.re - im[c] * q.im;
            }
        }
        let x = self.params.v * state.time();
        for (c, channel) in self.channels.iter().enumerate() {
            if matches!(channel, TrainChannel::X | TrainChannel::ContactX { .. }) {
                out[c] += x;
            }
        }
    }

    /// d^n y / dt^n of channel `c` (an index into [`TrainResponse::channels`]) at the state's
    /// time, n >= 1: each mode's term is a_k e^{w_k t}, so its derivative carries w_k^n (exact);
    /// the positions `x` and `contactN.x` grow like v t.
    pub fn output_derivative(&self, state: &TrainState, c: usize, order: u32) -> f64 {
        let nc = self.channels.len();
        let mut acc = 0.0;
        for (r, (q, w)) in state.q64.iter().zip(&state.w).enumerate() {
            let k = C64::new(self.coef_re[r * nc + c], self.coef_im[r * nc + c]);
            acc += (k * q * w.powu(order)).re;
        }
        if order == 1
            && matches!(
                self.channels[c],
                TrainChannel::X | TrainChannel::ContactX { .. }
            )
        {
            acc += self.params.v;
        }
        acc
    }

    /// Every channel at the state's time.
    pub fn outputs(&self, state: &TrainState) -> Vec<f64> {
        let mut out = vec![0.0; self.channels.len()];
        self.outputs_into(state, &mut out);
        out
    }

    /// The rail at moving-frame position xi at the state's time: its deflection z and its
    /// fixed-frame velocity dz/dt at the fixed point under xi (d/dt at fixed xi minus v d/dxi).
    pub fn rail(&self, state: &TrainState, xi: f64) -> [f64; 2] {
        let v = self.params.v;
        let mut z = 0.0;
        let mut z_t = 0.0;
        for (l, x) in self.wheel_x.iter().enumerate() {
            let g = self.static_beam.green(xi - x);
            z += g[0].re * self.statics.contact_force[l];
            z_t -= v * g[1].re * self.statics.contact_force[l];
        }
        for (rep, q) in self.reps.iter().zip(&state.q64) {
            let q = q * rep.weight;
            for (x, f) in self.wheel_x.iter().zip(&rep.force) {
                let g = rep.beam.green(xi - x);
                let a = q * f;
                z += (a * g[0]).re;
                z_t += (a * (rep.w * g[0] - v * g[1])).re;
            }
        }
        [z, z_t]
    }

    /// The rail field at moving-frame position xi at the state's time: `[d^n z / d xi^n, n = 0..3]`
    /// and the same for the moving-frame time derivative d/dt at fixed xi (the layout of the
    /// wagon's [`crate::FreeResponse::rail_field`]).
    pub fn rail_field(&self, state: &TrainState, xi: f64) -> ([f64; 4], [f64; 4]) {
        let mut z = [0.0; 4];
        let mut dt = [0.0; 4];
        for (l, x) in self.wheel_x.iter().enumerate() {
            let g = self.static_beam.green(xi - x);
            for n in 0..4 {
                z[n] += g[n].re * self.statics.contact_force[l];
            }
        }
        for (rep, q) in self.reps.iter().zip(&state.q64) {
            let q = q * rep.weight;
            for (x, f) in self.wheel_x.iter().zip(&rep.force) {
                let g = rep.beam.green(xi - x);
                for n in 0..4 {
                    let a = q * f * g[n];
                    z[n] += a.re;
                    dt[n] += (a * rep.w).re;
                }
            }
        }
        (z, dt)
    }

    /// The vehicle modes with their amplitudes at t = 0 (the representatives, Im w >= 0).
    pub fn modal_amplitudes(&self) -> Vec<(C64, C64)> {
        self.reps.iter().map(|r| (r.w, r.a0)).collect()
    }
}

/// The coefficient of a e^{w t} in `channel` for one mode (before its weight).
fn modal_coefficient(train: &Train, rep: &Rep, shape: &[C64], channel: TrainChannel) -> C64 {
    let w = rep.w;
    match channel {
        TrainChannel::X | TrainChannel::ContactX { .. } => C64::new(0.0, 0.0),
        TrainChannel::Dof { dof, order } => w.powu(order) * shape[dof],
        TrainChannel::Element { element } => {
            let e = &train.elements[element];
            (e.stiffness + e.damping * w) * e.extension(shape)
        }
        TrainChannel::ContactF { wheel } => rep.force[wheel],
        TrainChannel::ContactRailZ { wheel } => train
            .wheel_x
            .iter()
            .zip(&rep.force)
            .map(|(x, f)| rep.beam.green_value(train.wheel_x[wheel] - x) * f)
            .sum(),
    }
}

/// The static value of `channel` (the moving ones at t = 0).
fn static_value(train: &Train, st: &TrainStatics, channel: TrainChannel) -> f64 {
    match channel {
        TrainChannel::X => 0.0,
        TrainChannel::Dof { dof, order: 0 } => st.q[dof],
        TrainChannel::Dof { .. } => 0.0,
        TrainChannel::Element { element } => st.element_force[element].1,
        TrainChannel::ContactX { wheel } => train.wheel_x[wheel],
        TrainChannel::ContactRailZ { wheel } => st.rail[wheel],
        TrainChannel::ContactF { wheel } => st.contact_force[wheel],
    }
}

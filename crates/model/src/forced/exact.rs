//! The exact forced response in the frequency domain: the pole-free characteristic system of
//! [`crate::system`] with the inputs on the right-hand side, solved at one complex
//! frequency w (w = i 2 pi f for a frequency response). No approximation: B(eta, w) is the
//! beam's exact Green's function.
//!
//! With amplitudes e^{w t} (z positive down, L_1 = l1, L_2 = -l2, z_i = z_0 - L_i psi, passive
//! suspension force S_i = (s_i + k_i w)(z_i - Z_i), contact force F_i, rail y_i under wheel i):
//!
//! ```text
//! carbody bounce:  m w^2 z_0 + S_1 + S_2            = F_c - Fa_1 - Fa_2
//! carbody pitch:   Theta w^2 psi - L_1 S_1 - L_2 S_2 = M_c + L_1 Fa_1 + L_2 Fa_2
//! wheelset i:      m_i w^2 Z_i - S_i + F_i          = Fa_i
//! contact i:       F_i - (s_H + k_H w)(Z_i - y_i)   = -(s_H + k_H w) r_i,
//!                  y_i = sum_j B(L_i - L_j, w) F_j
//! ```
//!
//! Fa_i is the actuator force (it acts like the suspension force: positive compresses the
//! suspension), F_c the vertical force on the carbody's mass centre (positive down), M_c the
//! pitch moment (positive in the sense of psi), r_i the rail-surface irregularity under wheel i
//! (positive down: a dip). These are eqs. (1)-(4) of the paper with the inputs added.

use num_complex::Complex64 as C64;

use super::{Input, INPUTS};
use crate::error::ModelError;
use crate::params::Params;
use crate::response::{Channel, CHANNELS};
use crate::system::{lu_solve, System};

/// The response of every output channel (and of the rail at an extra moving-frame position)
/// to a unit amplitude of one input at one complex frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transfer {
    /// H for each [`Channel`] (zero for the positions x, contact_i.x, which no input moves).
    pub channels: [C64; CHANNELS],
    /// H of the rail deflection at the probe position.
    pub probe: C64,
}

/// The exact frequency-domain model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactModel {
    /// The constants of the coupled system (those of the characteristic matrix).
    sys: System,
    probe_xi: f64,
}

impl ExactModel {
    /// The model for `p`, with the rail probe at moving-frame position `probe_xi` [m].
    pub fn new(p: &Params, probe_xi: f64) -> ExactModel {
        ExactModel {
            sys: System::new(p),
            probe_xi,
        }
    }

    /// The transfer of every input at w, one [`Transfer`] per input in [`INPUTS`] order.
    pub fn transfer(&self, w: C64) -> Result<[Transfer; INPUTS], ModelError> {
        let sys = &self.sys;
        let f = sys.beam.factor(w)?;
        let l = sys.lengths;
        let b = |i: usize, j: usize| f.green_value(l[i] - l[j]);
        let bp = [0, 1].map(|j| f.green_value(self.probe_xi - l[j]));
        let w2 = w * w;
        let kappa = sys.s_h + sys.k_h * w;
        let zero = C64::new(0.0, 0.0);
        // Unknowns x = [z0, psi, Z1, Z2, F1/sH, F2/sH]; rows as in the module doc, the contact
        // rows divided by kappa and the force unknowns scaled by s_H for a balanced matrix.
        let mut a = [[zero; 6]; 6];
        for i in 0..2 {
            let sigma = sys.s_w[i] + sys.k_w[i] * w;
            // dS_i/dx
            let mut ds = [zero; 6];
            ds[0] = sigma;
            ds[1] = -sigma * l[i];
            ds[2 + i] = -sigma;
            for c in 0..6 {
                a[0][c] += ds[c];
                a[1][c] -= l[i] * ds[c];
                a[2 + i][c] -= ds[c];
            }
            a[2 + i][2 + i] += sys.m_w[i] * w2;
            a[2 + i][4 + i] += sys.s_h;
            a[4 + i][4 + i] += sys.s_h / kappa;
            a[4 + i][2 + i] -= 1.0;
            for j in 0..2 {
                a[4 + i][4 + j] += b(i, j) * sys.s_h;
            }
        }
        a[0][0] += sys.m * w2;
        a[1][1] += sys.theta * w2;
        let mut out = [Transfer {
            channels: [zero; CHANNELS],
            probe: zero,
        }; INPUTS];
        for (n, input) in Input::ALL.iter().enumerate() {
            let mut rhs = [zero; 6];
            match input {
                Input::Irregularity1 => rhs[4] = C64::new(-1.0, 0.0),
                Input::Irregularity2 => rhs[5] = C64::new(-1.0, 0.0),
                Input::Actuator1 | Input::Actuator2 => {
                    let i = if *input == Input::Actuator1 { 0 } else { 1 };
                    rhs[0] = C64::new(-1.0, 0.0);
                    rhs[1] = C64::new(l[i], 0.0);
                    rhs[2 + i] = C64::new(1.0, 0.0);
                }
                Input::CarbodyF => rhs[0] = C64::new(1.0, 0.0),
                Input::CarbodyM => rhs[1] = C64::new(1.0, 0.0),
            }
            let x = lu_solve(a, rhs);
            let (z0, psi, zw) = (x[0], x[1], [x[2], x[3]]);
            let force = [x[4] * sys.s_h, x[5] * sys.s_h];
            let zc = [0, 1].map(|i| z0 - l[i] * psi);
            let rail = [0, 1].map(|i| b(i, 0) * force[0] + b(i, 1) * force[1]);
            let t = &mut out[n];
            use Channel::*;
            let mut set = |c: Channel, v: C64| t.channels[c.index()] = v;
            set(CarbodyZ, z0);
            set(CarbodyZDot, w * z0);
            set(CarbodyZDdot, w2 * z0);
            set(CarbodyPsi, psi);
            set(CarbodyPsiDot, w * psi);
            set(CarbodyPsiDdot, w2 * psi);
            set(CarbodyZ1, zc[0]);
            set(CarbodyZ2, zc[1]);
            set(Wheelset1Z, zw[0]);
            set(Wheelset1ZDot, w * zw[0]);
            set(Wheelset1ZDdot, w2 * zw[0]);
            set(Wheelset2Z, zw[1]);
            set(Wheelset2ZDot, w * zw[1]);
            set(Wheelset2ZDdot, w2 * zw[1]);
            for i in 0..2 {
                let sigma = sys.s_w[i] + sys.k_w[i] * w;
                let s = sigma * (zc[i] - zw[i]);
                set([Suspension1F, Suspension2F][i], s);
                set([Contact1RailZ, Contact2RailZ][i], rail[i]);
                set([Contact1F, Contact2F][i], force[i]);
            }
            t.probe = bp[0] * force[0] + bp[1] * force[1];
        }
        Ok(out)
    }

    /// The transfer from `input` to `channel` at frequency f [Hz] (w = i 2 pi f).
    pub fn frequency_response(
        &self,
        input: Input,
        channel: Channel,
        f_hz: f64,
    ) -> Result<C64, ModelError> {
        let w = C64::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
        Ok(self.transfer(w)?[input.index()].channels[channel.index()])
    }
}

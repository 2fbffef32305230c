//! The forced response as one linear state-space model: the vehicle's four degrees of freedom,
//! the contact laws, and the beam's receptances under the wheels (and at the probe) replaced by
//! their rational fit ([`super::fit`]).
//!
//! **Beam.** The fitted receptance G_ij(s) ~ B(L_i - L_j, s) = sum_k c_ijk phi_k(s) (phi_k the
//! fit's orthonormal basis) is realised with one copy of the basis's state space per wheel force
//! F_j ([`super::fit::orthonormal_realization`]): x_b' = A_b x_b + B_b F, rail under wheel i
//! y_i = C_b x_b (and the probe y_p = C_p x_b), so the rail responds to the contact forces'
//! history through states that step exactly like the vehicle's. x_b = 0 is the rail at rest in
//! its static bowl. The contact spring puts s_H C_b into A: with the orthonormal basis its
//! entries are of the size of the receptances, not of partial fractions' cancelling residues.
//!
//! **Vehicle and contact** (z down, e_i . q = z_0 - L_i psi - Z_i the suspension compression,
//! S_i = s_i e_i . q + k_i e_i . q' the passive suspension force):
//!
//! ```text
//! M q'' = -sum_i (S_i + Fa_i) e_i + [F_c, M_c, 0, 0] - sum_i F_i u_i,   q = [z_0, psi, Z_1, Z_2]
//! F_i  = s_H (Z_i - y_i - r_i) + k_H (Z_i' - y_i' - r_i'),   y' = C_b (A_b x_b + B_b F)
//! ```
//!
//! (u_i the unit vector of Z_i). The contact law is implicit in F through y'; it is solved once,
//! (I + k_H C_b B_b) F = s_H (Z - C_b x_b - r) + k_H (Z' - C_b A_b x_b - r'). Everything is then
//! x' = A x + B_0 u + B_1 u', y = C x + D_0 u + D_1 u', with the input rates u' entering through
//! the contact damping. The state x~ = x - B_1 u removes them from the dynamics:
//! x~' = A x~ + (A B_1 + B_0) u, y = C x~ + (C B_1 + D_0) u + D_1 u'. A jump of r (a held input
//! that changes at a communication point) then moves x by B_1 times the jump: the impulse of the
//! contact damper, as the exact model gives it.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

use super::fit::{orthonormal_realization, RationalFit};
use super::{Input, INPUTS};
use crate::params::Params;
use crate::response::{Channel, CHANNELS};

/// Output rows of the realization: the channels, then the probe.
pub const OUTPUTS: usize = CHANNELS + 1;
/// Row of the probe's rail deflection.
pub const PROBE: usize = CHANNELS;

/// x' = A x + B_0 u + B_1 u', y = C x + D_0 u + D_1 u' in the transformed form of the module
/// doc: x~' = A x~ + B x~, y = C x~ + D u + D_1 u', x = x~ + B_1 u.
#[derive(Debug, Clone, PartialEq)]
pub struct Realization {
    /// Number of states.
    pub n: usize,
    pub a: DMatrix<f64>,
    /// A B_1 + B_0 (n x INPUTS).
    pub b: DMatrix<f64>,
    /// B_1: the state's jump per unit jump of an input.
    pub b1: DMatrix<f64>,
    /// Outputs from the physical state x (OUTPUTS x n).
    pub c: DMatrix<f64>,
    /// C B_1 + D_0: feed-through of the inputs (OUTPUTS x INPUTS).
    pub d: DMatrix<f64>,
    /// D_1: feed-through of the input rates.
    pub d1: DMatrix<f64>,
    /// D_0: the physical feed-through of the inputs, y = C x + D_0 u + D_1 u' (what an input
    /// does to the outputs at a fixed physical state: at the release, which has no impulse).
    pub d0: DMatrix<f64>,
}

/// Index of the vehicle states: q = x[0..4], q' = x[4..8].
pub const VEHICLE_STATES: usize = 8;

impl Realization {
    /// The vehicle on the fitted beam.
    pub fn new(p: &Params, beam: &RationalFit) -> Realization {
        let l = p.oriented_lengths();
        let m_w = p.wheelset_masses();
        let s_w = p.suspension_stiffness();
        let k_w = p.suspension_damping();
        let (s_h, k_h) = (p.contact.s_h, p.contact.k_h);
        let nk = beam.order();
        let nb = 2 * nk;
        let n = VEHICLE_STATES + nb;
        // Beam blocks: A_b, B_b (the orthonormal basis's state space, one copy per wheel
        // force), and the coefficient rows (the fit's coefficients through the basis's
        // output map E).
        let (ak, bk, ek) = orthonormal_realization(&beam.poles);
        let mut ab = DMatrix::<f64>::zeros(nb, nb);
        let mut bb = DMatrix::<f64>::zeros(nb, 2);
        for j in 0..2 {
            ab.view_mut((j * nk, j * nk), (nk, nk)).copy_from(&ak);
            for r in 0..nk {
                bb[(j * nk + r, j)] = bk[r];
            }
        }
        // Function index of G_ij: B(L_i - L_j).
        let func = |i: usize, j: usize| {
            if i == j {
                0
            } else if i == 0 {
                1
            } else {
                2
            }
        };
        let row = |f: usize, k: usize| {
            (0..nk)
                .map(|m| beam.coefficients[f][m] * ek[(m, k)])
                .sum::<f64>()
        };
        let mut cb = DMatrix::<f64>::zeros(2, nb);
        let mut cp = DMatrix::<f64>::zeros(1, nb);
        for j in 0..2 {
            for k in 0..nk {
                for i in 0..2 {
                    cb[(i, j * nk + k)] = row(func(i, j), k);
                }
                cp[(0, j * nk + k)] = row(3 + j, k);
            }
        }
        // Selection of the full state: q, q', x_b.
        let sel = |offset: usize, rows: usize| {
            let mut s = DMatrix::<f64>::zeros(rows, n);
            for r in 0..rows {
                s[(r, offset + r)] = 1.0;
            }
            s
        };
        let q = sel(0, 4);
        let qd = sel(4, 4);
        let xb = sel(VEHICLE_STATES, nb);
        let zw = DMatrix::from_fn(2, n, |i, c| q[(2 + i, c)]);
        let zwd = DMatrix::from_fn(2, n, |i, c| qd[(2 + i, c)]);
        // Inputs: r (0, 1), Fa (2, 3), F_c (4), M_c (5).
        let sel_u = |first: usize| DMatrix::from_fn(2, INPUTS, |i, c| f64::from(c == first + i));
        let r_sel = sel_u(Input::Irregularity1.index());
        let fa_sel = sel_u(Input::Actuator1.index());
        // Contact forces F = Fx x + Fu u + Fud u'.
        let kc = DMatrix::<f64>::identity(2, 2) + k_h * (&cb * &bb);
        let kc_inv = kc.try_inverse().unwrap_or_else(|| DMatrix::identity(2, 2));
        let fx = &kc_inv * (s_h * (&zw - &cb * &xb) + k_h * (&zwd - &cb * &ab * &xb));
        let fu = &kc_inv * (-s_h * &r_sel);
        let fud = &kc_inv * (-k_h * &r_sel);
        // Suspension: e_i . q and S_i = s_i e_i . q + k_i e_i . q'.
        let e = |i: usize| {
            let mut v = [1.0, -l[i], 0.0, 0.0];
            v[2 + i] = -1.0;
            v
        };
        let mut susp = DMatrix::<f64>::zeros(2, n);
        for i in 0..2 {
            for c in 0..4 {
                susp[(i, c)] = s_w[i] * e(i)[c];
                susp[(i, 4 + c)] = k_w[i] * e(i)[c];
            }
        }
        // Generalised forces Q = Qx x + Qu u + Qud u'.
        let mass = [p.vehicle.m, p.vehicle.theta, m_w[0], m_w[1]];
        let mut qx = DMatrix::<f64>::zeros(4, n);
        let mut qu = DMatrix::<f64>::zeros(4, INPUTS);
        let mut qud = DMatrix::<f64>::zeros(4, INPUTS);
        for i in 0..2 {
            for r in 0..4 {
                let g = -e(i)[r];
                for c in 0..n {
                    qx[(r, c)] += g * susp[(i, c)];
                }
                for c in 0..INPUTS {
                    qu[(r, c)] += g * fa_sel[(i, c)];
                }
            }
            for c in 0..n {
                qx[(2 + i, c)] -= fx[(i, c)];
            }
            for c in 0..INPUTS {
                qu[(2 + i, c)] -= fu[(i, c)];
                qud[(2 + i, c)] -= fud[(i, c)];
            }
        }
        qu[(0, Input::CarbodyF.index())] += 1.0;
        qu[(1, Input::CarbodyM.index())] += 1.0;
        let inv_m = |mut x: DMatrix<f64>| {
            for r in 0..4 {
                x.row_mut(r).scale_mut(1.0 / mass[r]);
            }
            x
        };
        let (accx, accu, accud) = (inv_m(qx), inv_m(qu), inv_m(qud));
        // x' = A x + B0 u + B1 u'.
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut b0 = DMatrix::<f64>::zeros(n, INPUTS);
        let mut b1 = DMatrix::<f64>::zeros(n, INPUTS);
        for r in 0..4 {
            a[(r, 4 + r)] = 1.0;
        }
        a.view_mut((4, 0), (4, n)).copy_from(&accx);
        b0.view_mut((4, 0), (4, INPUTS)).copy_from(&accu);
        b1.view_mut((4, 0), (4, INPUTS)).copy_from(&accud);
        let beam_x = &ab * &xb + &bb * &fx;
        a.view_mut((VEHICLE_STATES, 0), (nb, n)).copy_from(&beam_x);
        b0.view_mut((VEHICLE_STATES, 0), (nb, INPUTS))
            .copy_from(&(&bb * &fu));
        b1.view_mut((VEHICLE_STATES, 0), (nb, INPUTS))
            .copy_from(&(&bb * &fud));
        // Outputs y = Cx x + D0 u + D1 u'.
        let mut c = DMatrix::<f64>::zeros(OUTPUTS, n);
        let mut d0 = DMatrix::<f64>::zeros(OUTPUTS, INPUTS);
        let mut d1 = DMatrix::<f64>::zeros(OUTPUTS, INPUTS);
        {
            use Channel::*;
            let mut row = |ch: usize,
                           x: &DMatrix<f64>,
                           xr: usize,
                           u: Option<(&DMatrix<f64>, &DMatrix<f64>)>| {
                c.row_mut(ch).copy_from(&x.row(xr));
                if let Some((u0, u1)) = u {
                    d0.row_mut(ch).copy_from(&u0.row(xr));
                    d1.row_mut(ch).copy_from(&u1.row(xr));
                }
            };
            let acc = (&accu, &accud);
            row(CarbodyZ.index(), &q, 0, None);
            row(CarbodyZDot.index(), &qd, 0, None);
            row(CarbodyZDdot.index(), &accx, 0, Some(acc));
            row(CarbodyPsi.index(), &q, 1, None);
            row(CarbodyPsiDot.index(), &qd, 1, None);
            row(CarbodyPsiDdot.index(), &accx, 1, Some(acc));
            row(Wheelset1Z.index(), &q, 2, None);
            row(Wheelset1ZDot.index(), &qd, 2, None);
            row(Wheelset1ZDdot.index(), &accx, 2, Some(acc));
            row(Wheelset2Z.index(), &q, 3, None);
            row(Wheelset2ZDot.index(), &qd, 3, None);
            row(Wheelset2ZDdot.index(), &accx, 3, Some(acc));
            row(Suspension1F.index(), &susp, 0, None);
            row(Suspension2F.index(), &susp, 1, None);
            let rail = &cb * &xb;
            row(Contact1RailZ.index(), &rail, 0, None);
            row(Contact2RailZ.index(), &rail, 1, None);
            row(Contact1F.index(), &fx, 0, Some((&fu, &fud)));
            row(Contact2F.index(), &fx, 1, Some((&fu, &fud)));
            row(PROBE, &(&cp * &xb), 0, None);
            for (ch, i) in [(CarbodyZ1, 0), (CarbodyZ2, 1)] {
                for col in 0..n {
                    c[(ch.index(), col)] = q[(0, col)] - l[i] * q[(1, col)];
                }
            }
        }
        let b = &a * &b1 + &b0;
        let d = &c * &b1 + &d0;
        Realization {
            n,
            a,
            b,
            b1,
            c,
            d,
            d1,
            d0,
        }
    }

    /// H(s) = C (sI - A)^{-1} B + D + s D_1 for every output and input (OUTPUTS x INPUTS).
    pub fn transfer(&self, s: C64) -> DMatrix<C64> {
        let n = self.n;
        let m = DMatrix::<C64>::from_fn(n, n, |r, c| {
            let diag = if r == c { s } else { C64::new(0.0, 0.0) };
            diag - self.a[(r, c)]
        });
        let b = self.b.map(|x| C64::new(x, 0.0));
        let x = m
            .lu()
            .solve(&b)
            .unwrap_or_else(|| DMatrix::zeros(n, INPUTS));
        let c = self.c.map(|x| C64::new(x, 0.0));
        c * x + self.d.map(|x| C64::new(x, 0.0)) + self.d1.map(|x| s * x)
    }

    /// The steady state under constant inputs u: x~ = -A^{-1} B u, and its outputs.
    pub fn steady_state(&self, u: &[f64; INPUTS]) -> Option<(DVector<f64>, DVector<f64>)> {
        let uv = DVector::from_column_slice(u);
        let x = self.a.clone().lu().solve(&(-(&self.b * &uv)))?;
        let y = &self.c * &x + &self.d * &uv;
        Some((x, y))
    }

    /// The eigenvalues of A.
    pub fn eigenvalues(&self) -> Vec<C64> {
        self.a.complex_eigenvalues().iter().copied().collect()
    }
}

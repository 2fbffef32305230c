//! The static part (w_0 = 0): eq. (11) as corrected in NOTES.md.
//!
//! With constant z_i, Z_i the carbody equations (2), (3) give the suspension forces
//! b_i = (-1)^i / L (m L_1 L_2 g / L_i + h a v^2) (NOTES.md misprint 1: L_i, not L_1), i.e.
//! b_1 = (m l2 g - h a v^2) / L and b_2 = (m l1 g + h a v^2) / L; the wheelset equation (1) gives
//! the contact forces c_i0 = b_i + m_i g. The rail carries A_0(xi) = sum_i c_i0 B(xi - L_i, 0);
//! the contact spring then places the wheelsets at Z_i = A_0(L_i) + c_i0 / s_H (NOTES.md misprint
//! 2: the contact acts on the wheelset) and the suspension the carbody points at
//! z_i = Z_i + b_i / s_i.

use super::beam::{Factored, MovingBeam};
use super::error::ModelError;
use super::params::Params;

/// The static solution, absolute, z positive down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticSolution {
    /// Suspension forces b_i [N] (compression positive).
    pub suspension_force: [f64; 2],
    /// Wheel-rail contact forces c_i0 [N].
    pub contact_force: [f64; 2],
    /// Rail deflection under the wheels A_0(L_i) [m].
    pub rail: [f64; 2],
    /// Wheelset displacements Z_i [m].
    pub wheelset: [f64; 2],
    /// Carbody displacements over the wheelsets z_i [m].
    pub carbody: [f64; 2],
    /// Carbody mass-centre displacement z_0 [m].
    pub carbody_z: f64,
    /// Carbody pitch psi [rad].
    pub carbody_psi: f64,
    lengths: [f64; 2],
    beam: Factored,
}

impl StaticSolution {
    pub fn new(p: &Params) -> Result<StaticSolution, ModelError> {
        let beam = MovingBeam::new(p).factor(num_complex::Complex64::new(0.0, 0.0))?;
        let v = &p.vehicle;
        let l = p.axle_base();
        let drag_moment = v.h * v.a * p.v * p.v;
        let b = [
            (v.m * v.l2 * p.g - drag_moment) / l,
            (v.m * v.l1 * p.g + drag_moment) / l,
        ];
        let m_w = p.wheelset_masses();
        let c = [b[0] + m_w[0] * p.g, b[1] + m_w[1] * p.g];
        let lengths = p.oriented_lengths();
        let rail_at = |xi: f64| {
            (0..2)
                .map(|i| c[i] * beam.green_value(xi - lengths[i]).re)
                .sum::<f64>()
        };
        let rail = [rail_at(lengths[0]), rail_at(lengths[1])];
        let wheelset = [0, 1].map(|i| rail[i] + c[i] / p.contact.s_h);
        let s_w = p.suspension_stiffness();
        let carbody = [0, 1].map(|i| wheelset[i] + b[i] / s_w[i]);
        Ok(StaticSolution {
            suspension_force: b,
            contact_force: c,
            rail,
            wheelset,
            carbody,
            carbody_z: (v.l2 * carbody[0] + v.l1 * carbody[1]) / l,
            carbody_psi: (carbody[1] - carbody[0]) / l,
            lengths,
            beam,
        })
    }

    /// What is physically implausible about this static state though the model is valid (a
    /// warning for the user, not an error): a contact compression above 10 mm (the linearised
    /// Hertzian contact compresses by about 0.05 mm), a rail deflection above 50 mm, a
    /// suspension deflection above 0.5 m. Each names the parameters that set it.
    pub fn implausible(&self, p: &Params) -> Vec<String> {
        let mut out = Vec::new();
        let s = [p.vehicle.s1, p.vehicle.s2];
        for i in 0..2 {
            let contact = (self.wheelset[i] - self.rail[i]).abs();
            if contact > 0.01 {
                out.push(format!(
                    "the static contact compression under wheel {} is {:.3e} m (contact.sH = {:e} N/m): the linear contact is meant for a fraction of a millimetre",
                    i + 1,
                    contact,
                    p.contact.s_h
                ));
            }
            if self.rail[i].abs() > 0.05 {
                out.push(format!(
                    "the static rail deflection under wheel {} is {:.3e} m (track.s = {:e} N/m2, track.E I = {:e} N m2)",
                    i + 1,
                    self.rail[i],
                    p.track.s,
                    p.ei()
                ));
            }
            let susp = self.suspension_force[i] / s[i];
            if susp.abs() > 0.5 {
                out.push(format!(
                    "the static suspension deflection of wheelset {} is {:.3e} m (vehicle.s{} = {:e} N/m)",
                    i + 1,
                    susp,
                    i + 1,
                    s[i]
                ));
            }
        }
        out
    }

    /// B(eta, 0), the static Green's function.
    pub fn green_value(&self, eta: f64) -> f64 {
        self.beam.green_value(eta).re
    }

    /// The static rail deflection A_0(xi) and its first three xi-derivatives at moving-frame
    /// position xi [m].
    pub fn rail_field(&self, xi: f64) -> [f64; 4] {
        let mut out = [0.0; 4];
        for i in 0..2 {
            let g = self.beam.green(xi - self.lengths[i]);
            for n in 0..4 {
                out[n] += self.contact_force[i] * g[n].re;
            }
        }
        out
    }
}

//! The static state of any train on the finite-element rail, solved on the mesh of the time
//! stepper: the start of the physical release ([`TrainStart::Static`]), independent of the
//! closed form's Green's function.
//!
//! **Equations.** In the frame moving with the train the steady rail u(xi) carries the wheels'
//! contact forces at their train positions xi_j (`hermite.rs`, `assemble_steady`:
//! `A d = sum_j N_j F_j`, the rail below the critical velocity); the vehicle is at rest,
//! `K_v q + sum_j e_{w_j} F_j = f`; each contact is compressed by its force,
//! `F_j = s_H,j (Z_j - y_j - r_j)`, with the rail under wheel j
//! `y_j = N_j . d + beta_j F_j` (beta_j the loaded element's interior flexibility, zero
//! without [`FeConfig::interior_flexibility`]). With the unit-load responses G_j = A^-1 N_j
//! (one banded LU, N solves), y_i = sum_j Phi_ij F_j, Phi_ij = N_i . G_j + delta_ij beta_i, and
//! the unknowns q, F form the dense system of `Train::statics` with Phi in place of the
//! closed form's B(X_i - X_j, 0):
//!
//! ```text
//! [ K_v    E          ] [ q ]   [  f ]
//! [ -E^T   S_H^-1 + Phi ] [ F ] = [ -r ],     E = [e_{w_1} .. e_{w_N}].
//! ```
//!
//! **Rates.** A steady field z(x, t) = u(x - v t) has z_t = -v u'. On the Hermite space the
//! nodal rates are the Galerkin (L2) projection of -v u': M_1 d_t = -v D d (M_1 = int N^T N,
//! D = int N^T N'), zero at the clamped DOFs; u' is a piecewise quadratic, continuous, so the
//! projection is accurate to O(h^4).

use nalgebra::{DMatrix, DVector};

use super::fe::{FeConfig, FeError};
use super::hermite::Mesh;
use super::solver::spd_error;
use super::track::{assemble_steady, TrackModel};
use super::train::FeTrain;
use trackvehicle_model::Params;

#[cfg(doc)]
use super::train::TrainStart;

/// A train at rest on the finite-element rail, in the frame moving with it (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct FeStatics {
    /// Every degree of freedom, in the train's order [m or rad].
    pub q: Vec<f64>,
    /// Contact force of each wheel [N] (compression positive).
    pub contact_force: Vec<f64>,
    /// Rail deflection under each wheel y_j [m].
    pub rail: Vec<f64>,
    /// The nodal rail (z, z_x) at t = 0 and its fixed-frame rates.
    pub(super) d: Vec<f64>,
    pub(super) d_rate: Vec<f64>,
    /// The mesh solved on.
    pub mesh: Mesh,
}

impl FeStatics {
    /// The static state on a smooth rail, on the mesh the time stepper would use with `cfg`
    /// (its element length, margins and t_end; the wheels at their train positions).
    pub fn new(p: &Params, train: &FeTrain, cfg: &FeConfig) -> Result<FeStatics, FeError> {
        p.validate()?;
        cfg.validate()?;
        train.validate()?;
        let track = TrackModel::new(p, cfg)?;
        let mesh = train.mesh(p, cfg, &track)?;
        let r0 = vec![0.0; train.wheel_x.len()];
        FeStatics::on_mesh(p, train, &mesh, &track, cfg.interior_flexibility, &r0)
    }

    /// The static state on `mesh` with the rail surface r_j = `r0[j]` under wheel j (module
    /// docs).
    pub(super) fn on_mesh(
        p: &Params,
        train: &FeTrain,
        mesh: &Mesh,
        track: &TrackModel,
        interior_flexibility: bool,
        r0: &[f64],
    ) -> Result<FeStatics, FeError> {
        let (a, convection, unit_mass) = assemble_steady(track, mesh, p.v);
        let lu = a
            .lu()
            .map_err(|e| spd_error("moving-frame static beam (is v below critical?)", e))?;
        let (n, dofs, m) = (mesh.dofs(), train.dofs(), train.wheel_x.len());
        let contacts = (0..m)
            .map(|j| mesh.contact(j, train.wheel_x[j]))
            .collect::<Result<Vec<_>, _>>()?;
        let green: Vec<Vec<f64>> = contacts
            .iter()
            .map(|c| {
                let mut g = vec![0.0; n];
                c.scatter(1.0, &mut g);
                lu.solve_in_place(&mut g);
                g
            })
            .collect();
        let bubble_scale = if interior_flexibility {
            mesh.h.powi(3) / (3.0 * p.ei())
        } else {
            0.0
        };
        let phi = DMatrix::from_fn(m, m, |i, j| {
            let beta = if i == j {
                bubble_scale * contacts[i].interior_flexibility().0
            } else {
                0.0
            };
            contacts[i].value(&green[j]) + beta
        });
        // Unknowns [q; F / s_ref], s_ref the first wheel's contact stiffness: the contact rows
        // and columns then have the size of the suspension's (as in `Train::statics`).
        let s_ref = train.contact[0].0;
        let mut sys = DMatrix::<f64>::zeros(dofs + m, dofs + m);
        let mut rhs = DVector::<f64>::zeros(dofs + m);
        sys.view_mut((0, 0), (dofs, dofs))
            .copy_from(&train.stiffness);
        rhs.rows_mut(0, dofs).copy_from(&train.load);
        for (j, &dof) in train.wheel_dof.iter().enumerate() {
            sys[(dof, dofs + j)] += s_ref;
            sys[(dofs + j, dofs + j)] += s_ref / train.contact[j].0;
            sys[(dofs + j, dof)] -= 1.0;
            for k in 0..m {
                sys[(dofs + j, dofs + k)] += phi[(j, k)] * s_ref;
            }
            rhs[dofs + j] = -r0[j];
        }
        let x = sys.lu().solve(&rhs).ok_or(FeError::SingularStatics)?;
        let q: Vec<f64> = x.rows(0, dofs).iter().copied().collect();
        let force: Vec<f64> = (0..m).map(|j| x[dofs + j] * s_ref).collect();
        let rail = (0..m)
            .map(|i| (0..m).map(|j| phi[(i, j)] * force[j]).sum())
            .collect();
        let mut d = vec![0.0; n];
        for (g, f) in green.iter().zip(&force) {
            for k in 0..n {
                d[k] += g[k] * f;
            }
        }
        // d_t = -v M_1^-1 D d on the Winkler layer; zero where the start is the state at rest
        // (`track.rs`, `assemble_steady`).
        let mut d_rate = vec![0.0; n];
        if !track.at_rest() {
            convection.mul_into(&d, &mut d_rate);
            let mut unit_mass = unit_mass;
            let nd = mesh.node_dofs;
            for dof in (0..nd).chain(n - nd..n) {
                d_rate[dof] = 0.0;
                unit_mass.clamp(dof);
            }
            let scale = -p.v;
            d_rate.iter_mut().for_each(|x| *x *= scale);
            unit_mass
                .cholesky()
                .map_err(|e| spd_error("mass", e))?
                .solve_in_place(&mut d_rate);
        }
        Ok(FeStatics {
            q,
            contact_force: force,
            rail,
            d,
            d_rate,
            mesh: *mesh,
        })
    }
}

//! The time stepper of the finite-element reference (equations in `train.rs`; the wagon's in
//! `fe.rs`).
//!
//! Newmark's average acceleration (the trapezoidal rule) on the whole coupled system, implicit
//! in the contact. It is written in increments: at each step the unknowns are
//! Dd = d_{n+1} - d_n and Dq = q_{n+1} - q_n, with d'' = (4/dt^2) Dd - (4/dt) d_n' - d_n'' and
//! d' = (2/dt) Dd - d_n'. (Solving for d_{n+1} itself and forming (4/dt^2)(d_{n+1} - d_n) loses
//! digits to cancellation at small dt; on the carbody, 0.08 m from the datum, that showed as a
//! 1e-9 m drift that grew as dt shrank.) The beam increment solves
//!
//! ```text
//! (K + (2/dt) C + (4/dt^2) M) Dd = M ((4/dt + c) d_n' + d_n'') - K d_n + sum_j N_j F_j,
//! ```
//!
//! with the effective matrix constant, factored once (banded Cholesky). Each step makes one
//! banded solve, for the predictor Dd* (loads left out); the responses G_j = Keff^-1 N_j to unit
//! loads at the contact points (Dd = Dd* + sum_j G_j F_j) are combinations of the columns of
//! Keff^-1 at the DOFs of the elements under the wheels, G_j = sum_l N_j,l Keff^-1 e_{k_j + l}.
//! Those columns are kept while a wheel is on the element and solved for when it enters a new
//! one (two new columns per wheel every h / (v dt) steps, 67 with the defaults), so a step costs
//! one solve whatever N. The vehicle does the same with its effective matrix
//! K_v + (2/dt) C_v + (4/dt^2) M_v, inverted once: Dq = Dq* - sum_j H e_{w_j} F_j. The N contact
//! laws at t_{n+1} then give an N x N system for F_1 .. F_N (a Schur complement onto the
//! contacts, its beam part N_i^T Keff^-1 N_j from the same columns): the coupling is exactly
//! implicit.

use nalgebra::{DMatrix, DVector};

use super::banded::{BandCholesky, NotPositiveDefinite, SymBand};
use super::fe::{FeConfig, FeError, Irregularity};
use super::hermite::{ContactVector, Mesh};
use super::statics::FeStatics;
use super::track::{assemble, Damping, TrackModel};
use super::train::{FeTrain, TrainSample, TrainStart};
use trackvehicle_model::Params;

/// The coupled system stepped by the trapezoidal rule (module docs).
pub struct FeSolver<'a> {
    mesh: Mesh,
    dt: f64,
    step: usize,
    irregularity: &'a dyn Irregularity,
    // Constants.
    wheel_x: Vec<f64>,
    wheel_dof: Vec<usize>,
    /// (s_H, k_H) of each wheel.
    contact: Vec<(f64, f64)>,
    v: f64,
    /// M, K (on the Winkler layer K_b + (s / rho A) M) and C of the rail on its foundation
    /// (`track.rs`; clamped rows identity), and the factored effective matrix
    /// K + (2/dt) C + (4/dt^2) M.
    mass: SymBand,
    stiffness: SymBand,
    damping: Damping,
    keff: BandCholesky,
    mv: DMatrix<f64>,
    cv: DMatrix<f64>,
    kv: DMatrix<f64>,
    fg: DVector<f64>,
    /// Inverse of K_v + (2/dt) C_v + (4/dt^2) M_v.
    keff_v_inv: DMatrix<f64>,
    /// h^3 / (3 E I), or 0 without interior flexibility.
    bubble_scale: f64,
    // State at t_n: beam d, d', d''; vehicle q, q', q''; contact forces and vectors.
    d: Vec<f64>,
    vd: Vec<f64>,
    ad: Vec<f64>,
    y: DVector<f64>,
    vy: DVector<f64>,
    ay: DVector<f64>,
    force: Vec<f64>,
    contacts: Vec<ContactVector>,
    /// Interior deflection b_j = beta(x_j) F_j under wheel j and its rate (zero unless
    /// [`FeConfig::interior_flexibility`]).
    bubble: Vec<f64>,
    bubble_rate: Vec<f64>,
    end_deflection: f64,
    // Work: a vector, the contact vectors at t_{n+1}, the increment predictor Dd*, and the
    // columns of Keff^-1 at the loaded elements' DOFs.
    work: Vec<f64>,
    next: Vec<ContactVector>,
    pred: Vec<f64>,
    columns: Columns,
}

impl<'a> FeSolver<'a> {
    /// Assembles and factors the matrices and sets the state at t = 0 from `start`.
    pub fn new(
        p: &Params,
        train: &FeTrain,
        cfg: &FeConfig,
        start: TrainStart<'_>,
        irregularity: &'a dyn Irregularity,
    ) -> Result<FeSolver<'a>, FeError> {
        p.validate()?;
        cfg.validate()?;
        train.validate()?;
        let track = TrackModel::new(p, cfg)?;
        let mesh = train.mesh(p, cfg, &track)?;
        let m = assemble(&track, &mesh);
        let (mass, stiffness) = (m.mass, m.stiffness);
        let dt = cfg.dt;
        let keff = match &m.damping {
            Damping::Proportional(c) => {
                SymBand::combine(1.0, &stiffness, 4.0 / (dt * dt) + 2.0 * c / dt, &mass)
            }
            Damping::Matrix(c) => SymBand::combine(
                1.0,
                &SymBand::combine(1.0, &stiffness, 2.0 / dt, c),
                4.0 / (dt * dt),
                &mass,
            ),
        }
        .cholesky()
        .map_err(|e| spd_error("effective beam", e))?;

        let (mv, cv, kv) = (&train.mass, &train.damping, &train.stiffness);
        let keff_v = kv + (2.0 / dt) * cv + (4.0 / (dt * dt)) * mv;
        let keff_v_inv = keff_v
            .cholesky()
            .ok_or(FeError::NotPositiveDefinite {
                matrix: "effective vehicle",
                row: 0,
                pivot: f64::NAN,
            })?
            .inverse();
        let bubble_scale = if cfg.interior_flexibility {
            mesh.h.powi(3) / (3.0 * p.ei())
        } else {
            0.0
        };
        let (d, vd, y, vy, end_deflection) =
            initial_state(p, train, &mesh, &track, cfg, start, irregularity)?;
        let n = mesh.dofs();
        let wheels = train.wheel_x.len();
        let contacts = (0..wheels)
            .map(|j| mesh.contact(j, train.wheel_x[j]))
            .collect::<Result<Vec<_>, _>>()?;
        let dofs = y.len();
        let mut solver = FeSolver {
            mesh,
            dt,
            step: 0,
            irregularity,
            wheel_x: train.wheel_x.clone(),
            wheel_dof: train.wheel_dof.clone(),
            contact: train.contact.clone(),
            v: p.v,
            mass,
            stiffness,
            damping: m.damping,
            keff,
            mv: mv.clone(),
            cv: cv.clone(),
            kv: kv.clone(),
            fg: train.load.clone(),
            keff_v_inv,
            bubble_scale,
            d,
            vd,
            ad: vec![0.0; n],
            y,
            vy,
            ay: DVector::zeros(dofs),
            force: vec![0.0; wheels],
            next: contacts.clone(),
            contacts,
            bubble: vec![0.0; wheels],
            bubble_rate: vec![0.0; wheels],
            end_deflection,
            work: vec![0.0; n],
            pred: vec![0.0; n],
            columns: Columns::new(wheels),
        };
        solver.initial_accelerations()?;
        Ok(solver)
    }

    /// Accelerations from the equations of motion at t = 0, with the contact forces from the
    /// initial state. With interior flexibility F_j also appears in b_j = beta F_j and (at
    /// frozen F_j) b_j' = v beta_x F_j: solved for F_j.
    fn initial_accelerations(&mut self) -> Result<(), FeError> {
        for j in 0..self.force.len() {
            let cv_j = &self.contacts[j];
            let (s_h, k_h) = self.contact[j];
            let dof = self.wheel_dof[j];
            let (r, r_dot) = self.irregularity.under_wheel(j, 0.0);
            let rail = cv_j.value(&self.d);
            let rail_rate = cv_j.value(&self.vd) + self.v * cv_j.slope(&self.d);
            let (beta, beta_rate) = self.bubble_flexibility(cv_j);
            self.force[j] = (s_h * (self.y[dof] - rail - r)
                + k_h * (self.vy[dof] - rail_rate - r_dot))
                / (1.0 + s_h * beta + k_h * beta_rate);
            self.bubble[j] = beta * self.force[j];
            self.bubble_rate[j] = beta_rate * self.force[j];
        }
        // M d'' = sum N_j F_j - C d' - K d.
        let rhs = &mut self.pred;
        self.stiffness.mul_into(&self.d, &mut self.work);
        let c = match &self.damping {
            Damping::Proportional(c) => {
                self.mass.mul_into(&self.vd, rhs);
                *c
            }
            Damping::Matrix(damping) => {
                damping.mul_into(&self.vd, rhs);
                1.0
            }
        };
        for k in 0..self.ad.len() {
            self.ad[k] = -self.work[k] - c * rhs[k];
        }
        for j in 0..self.force.len() {
            self.contacts[j].scatter(self.force[j], &mut self.ad);
        }
        let mass_factor = self.mass.cholesky().map_err(|e| spd_error("mass", e))?;
        mass_factor.solve_in_place(&mut self.ad);
        // M_v q'' = f - K_v q - C_v q' - sum_j e_{w_j} F_j.
        let mut f = &self.fg - &self.kv * &self.y - &self.cv * &self.vy;
        for (j, &dof) in self.wheel_dof.iter().enumerate() {
            f[dof] -= self.force[j];
        }
        self.ay = self
            .mv
            .clone()
            .cholesky()
            .ok_or(FeError::NotPositiveDefinite {
                matrix: "vehicle mass",
                row: 0,
                pivot: f64::NAN,
            })?
            .solve(&f);
        Ok(())
    }

    /// Interior flexibility beta = h^3 r^3 (1 - r)^3 / (3 E I) at a contact and its rate
    /// d beta / dt = v (d beta / dr) / h (0 without the option).
    fn bubble_flexibility(&self, c: &ContactVector) -> (f64, f64) {
        let (shape, slope) = c.interior_flexibility();
        let beta = self.bubble_scale * shape;
        (beta, self.v * self.bubble_scale * slope / self.mesh.h)
    }

    /// The mesh in use.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Largest |z| of the initial rail field at the two clamped ends, where it was set to zero
    /// (for the finite element's own static start, whose field is zero there: at the nodes
    /// next to them) [m]: a check that the margins are long enough.
    pub fn end_deflection(&self) -> f64 {
        self.end_deflection
    }

    /// Time since release [s].
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The outputs at the current time.
    pub fn sample(&self) -> TrainSample {
        TrainSample {
            t: self.time(),
            q: self.y.as_slice().to_vec(),
            q_dot: self.vy.as_slice().to_vec(),
            q_ddot: self.ay.as_slice().to_vec(),
            contact_force: self.force.clone(),
            rail: (0..self.force.len())
                .map(|j| self.contacts[j].value(&self.d) + self.bubble[j])
                .collect(),
        }
    }

    /// Advances one step dt (module docs: trapezoidal rule in increments, contact forces by an
    /// N x N Schur complement).
    pub fn step(&mut self) -> Result<(), FeError> {
        let dt = self.dt;
        let (c2, c4) = (2.0 / dt, 4.0 / (dt * dt));
        let t1 = (self.step + 1) as f64 * dt;
        let wheels = self.force.len();
        for j in 0..wheels {
            self.next[j] = self.mesh.contact(j, self.v * t1 + self.wheel_x[j])?;
        }
        let n = self.d.len();
        // Beam: Keff Dd = M ((4/dt) d' + d'') + C d' - K d + sum_j N_j F_j (with C = c M:
        // M ((4/dt + c) d' + d'')). The predictor Dd* (loads left out) from one banded solve;
        // the responses G_j = Keff^-1 N_j to unit loads at the contact points from the kept
        // columns of Keff^-1.
        let pred = &mut self.pred;
        let rate = match &self.damping {
            Damping::Proportional(c) => 4.0 / dt + c,
            Damping::Matrix(_) => 4.0 / dt,
        };
        for k in 0..n {
            self.work[k] = rate * self.vd[k] + self.ad[k];
        }
        self.mass.mul_into(&self.work, pred);
        if let Damping::Matrix(c) = &self.damping {
            c.mul_into(&self.vd, &mut self.work);
            for k in 0..n {
                pred[k] += self.work[k];
            }
        }
        self.stiffness.mul_into(&self.d, &mut self.work);
        for k in 0..n {
            pred[k] -= self.work[k];
        }
        self.keff.solve_in_place(pred);
        self.columns.update(&self.next, &self.keff, n);
        // Vehicle: Keff_v Dq = f - K_v q + M_v ((4/dt) q' + q'') + C_v q' - sum_j e_{w_j} F_j;
        // the predictor Dq* and the response -H e_{w_j} to a unit contact force F_j.
        let rv = &self.fg - &self.kv * &self.y
            + &self.mv * ((2.0 * c2) * &self.vy + &self.ay)
            + &self.cv * &self.vy;
        let dy_star = &self.keff_v_inv * rv;
        // Contact law at t1 in increments: F_i = kappa_i (DZ_i - b_i) - q_i . Dd + e_i with
        // kappa_i = s_H,i + 2 k_H,i / dt, q_i = kappa_i N_i + k_H,i v N_i', b_i = beta_i F_i
        // (its rate by the same trapezoidal rule), and e_i holding the state at t_n and r_i.
        let mut a = DMatrix::<f64>::identity(wheels, wheels);
        let mut b = DVector::<f64>::zeros(wheels);
        for i in 0..wheels {
            let c = &self.next[i];
            let (s_h, k_h) = self.contact[i];
            let dof = self.wheel_dof[i];
            let kappa = s_h + k_h * c2;
            let q_dot = |x: &[f64]| kappa * c.value(x) + k_h * self.v * c.slope(x);
            let (r, r_dot) = self.irregularity.under_wheel(i, t1);
            let gap = self.y[dof] - c.value(&self.d) - r;
            let gap_rate = -self.vy[dof] + c.value(&self.vd) - self.v * c.slope(&self.d)
                + c2 * self.bubble[i]
                + self.bubble_rate[i]
                - r_dot;
            let e = s_h * gap + k_h * gap_rate;
            b[i] = kappa * dy_star[dof] - q_dot(&self.pred) + e;
            for j in 0..wheels {
                // q_i . G_j = sum_l N_j,l q_i . (Keff^-1 e_{k_j + l}).
                let n_j = self.next[j].shape();
                let beam: f64 = (0..4).map(|l| n_j[l] * q_dot(self.columns.of(j, l))).sum();
                a[(i, j)] += kappa * self.keff_v_inv[(dof, self.wheel_dof[j])] + beam;
            }
            a[(i, i)] += kappa * self.bubble_flexibility(c).0;
        }
        let f = a.lu().solve(&b).ok_or(FeError::SingularContact { t: t1 })?;
        // Newmark update from the increments (the increment, not the new displacement, is
        // solved for: c4 (d_{n+1} - d_n) would lose digits to cancellation at small dt).
        // Dd = Dd* + sum_j F_j G_j into `work`.
        self.work.copy_from_slice(&self.pred);
        for j in 0..wheels {
            let n_j = self.next[j].shape();
            for l in 0..4 {
                let coef = f[j] * n_j[l];
                for (w, g) in self.work.iter_mut().zip(self.columns.of(j, l)) {
                    *w += coef * g;
                }
            }
        }
        for k in 0..n {
            let dd = self.work[k];
            let a1 = c4 * dd - 2.0 * c2 * self.vd[k] - self.ad[k];
            self.vd[k] += 0.5 * dt * (self.ad[k] + a1);
            self.ad[k] = a1;
            self.d[k] += dd;
        }
        let mut dy = dy_star;
        for (j, &dof) in self.wheel_dof.iter().enumerate() {
            dy.axpy(-f[j], &self.keff_v_inv.column(dof), 1.0);
        }
        let ay1 = c4 * &dy - (2.0 * c2) * &self.vy - &self.ay;
        self.vy += (0.5 * dt) * (&self.ay + &ay1);
        self.ay = ay1;
        self.y += dy;
        for i in 0..wheels {
            let b1 = self.bubble_flexibility(&self.next[i]).0 * f[i];
            self.bubble_rate[i] = c2 * (b1 - self.bubble[i]) - self.bubble_rate[i];
            self.bubble[i] = b1;
        }
        self.force.copy_from_slice(f.as_slice());
        std::mem::swap(&mut self.contacts, &mut self.next);
        self.step += 1;
        Ok(())
    }
}

/// The columns of Keff^-1 (symmetric: its rows too) at the DOFs of the elements under the
/// wheels (module docs), and for each wheel where its element's four are.
struct Columns {
    dofs: Vec<usize>,
    cols: Vec<Vec<f64>>,
    /// Per wheel: the first DOF of its element and the indices of its four columns.
    slots: Vec<(usize, [usize; 4])>,
    spare: Vec<Vec<f64>>,
}

impl Columns {
    fn new(wheels: usize) -> Columns {
        Columns {
            dofs: Vec::new(),
            cols: Vec::new(),
            slots: vec![(usize::MAX, [0; 4]); wheels],
            spare: Vec::new(),
        }
    }

    /// Keeps the columns the wheels' elements `contacts` need, solving for the missing ones
    /// (several at once) and dropping those no wheel needs any more.
    fn update(&mut self, contacts: &[ContactVector], keff: &BandCholesky, n: usize) {
        if contacts
            .iter()
            .zip(&self.slots)
            .all(|(c, s)| c.dofs()[0] == s.0)
        {
            return;
        }
        let mut needed: Vec<usize> = contacts.iter().flat_map(|c| *c.dofs()).collect();
        needed.sort_unstable();
        needed.dedup();
        let mut k = 0;
        while k < self.dofs.len() {
            if needed.binary_search(&self.dofs[k]).is_ok() {
                k += 1;
            } else {
                self.dofs.swap_remove(k);
                self.spare.push(self.cols.swap_remove(k));
            }
        }
        let missing: Vec<usize> = needed
            .iter()
            .copied()
            .filter(|d| !self.dofs.contains(d))
            .collect();
        let mut fresh: Vec<Vec<f64>> = missing
            .iter()
            .map(|&d| {
                let mut col = self.spare.pop().unwrap_or_else(|| vec![0.0; n]);
                col.iter_mut().for_each(|x| *x = 0.0);
                col[d] = 1.0;
                col
            })
            .collect();
        keff.solve_all(&mut fresh);
        self.dofs.extend(missing);
        self.cols.extend(fresh);
        for (slot, c) in self.slots.iter_mut().zip(contacts) {
            let index = |d: usize| self.dofs.iter().position(|&x| x == d).expect("kept");
            *slot = (c.dofs()[0], c.dofs().map(index));
        }
    }

    /// Column l of wheel j's element.
    fn of(&self, wheel: usize, l: usize) -> &[f64] {
        &self.cols[self.slots[wheel].1[l]]
    }
}

pub(super) fn spd_error(matrix: &'static str, e: NotPositiveDefinite) -> FeError {
    FeError::NotPositiveDefinite {
        matrix,
        row: e.row,
        pivot: e.pivot,
    }
}

type InitialState = (Vec<f64>, Vec<f64>, DVector<f64>, DVector<f64>, f64);

/// Nodal (z, z_x) and their fixed-frame rates, vehicle q and q', and the end deflection
/// ([`FeSolver::end_deflection`]).
fn initial_state(
    p: &Params,
    train: &FeTrain,
    mesh: &Mesh,
    track: &TrackModel,
    cfg: &FeConfig,
    start: TrainStart<'_>,
    irregularity: &dyn Irregularity,
) -> Result<InitialState, FeError> {
    let dofs = train.dofs();
    match start {
        TrainStart::Given { .. } if mesh.node_dofs != 2 || track.sleepers.is_some() => {
            Err(FeError::Unsupported {
                what: "given start (a rail field alone) on a layered or discrete foundation",
            })
        }
        TrainStart::Given { rail, q, q_dot } => {
            check_len("TrainStart::Given.q", dofs, q.len())?;
            check_len("TrainStart::Given.q_dot", dofs, q_dot.len())?;
            let n = mesh.dofs();
            let (mut d, mut vd) = (vec![0.0; n], vec![0.0; n]);
            let v = p.v;
            // At t = 0 the moving and fixed frames coincide, xi = x; a field u(xi, t) has the
            // fixed-frame rates z_t = u_t - v u_xi and z_xt = u_xit - v u_xixi.
            let mut end: f64 = 0.0;
            for j in 0..=mesh.elements {
                let (z, zt) = rail(mesh.node(j));
                if j == 0 || j == mesh.elements {
                    end = end.max(z[0].abs());
                    continue;
                }
                let k = mesh.rail_dof(j);
                d[k] = z[0];
                d[k + 1] = z[1];
                vd[k] = zt[0] - v * z[1];
                vd[k + 1] = zt[1] - v * z[2];
            }
            let (y, vy) = (
                DVector::from_column_slice(q),
                DVector::from_column_slice(q_dot),
            );
            Ok((d, vd, y, vy, end))
        }
        TrainStart::Static { offset, rate } => {
            for (what, x) in [
                ("TrainStart::Static.offset", offset),
                ("TrainStart::Static.rate", rate),
            ] {
                if !x.is_empty() {
                    check_len(what, dofs, x.len())?;
                }
            }
            let r0: Vec<f64> = (0..train.wheel_x.len())
                .map(|j| irregularity.under_wheel(j, 0.0).0)
                .collect();
            let st = FeStatics::on_mesh(p, train, mesh, track, cfg.interior_flexibility, &r0)?;
            let mut y = DVector::from_vec(st.q);
            let mut vy = DVector::zeros(dofs);
            if !offset.is_empty() {
                y += DVector::from_column_slice(offset);
            }
            if !rate.is_empty() {
                vy += DVector::from_column_slice(rate);
            }
            let end = st.d[mesh.rail_dof(1)]
                .abs()
                .max(st.d[mesh.rail_dof(mesh.elements - 1)].abs());
            Ok((st.d, st.d_rate, y, vy, end))
        }
    }
}

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), FeError> {
    if expected == found {
        Ok(())
    } else {
        Err(FeError::DimensionMismatch {
            what,
            expected,
            found,
        })
    }
}

//! The time stepper of the finite-element reference (equations in `fe.rs`).
//!
//! Newmark's average acceleration (the trapezoidal rule) on the whole coupled system, implicit
//! in the contact. It is written in increments: at each step the unknowns are
//! Dd = d_{n+1} - d_n and Dy = y_{n+1} - y_n, with d'' = (4/dt^2) Dd - (4/dt) d_n' - d_n'' and
//! d' = (2/dt) Dd - d_n'. (Solving for d_{n+1} itself and forming (4/dt^2)(d_{n+1} - d_n) loses
//! digits to cancellation at small dt; on the carbody, 0.08 m from the datum, that showed as a
//! 1e-9 m drift that grew as dt shrank.) The beam increment solves
//!
//! ```text
//! (K + (2/dt) C + (4/dt^2) M) Dd = M ((4/dt + c) d_n' + d_n'') - K d_n + sum_j N_j F_j,
//! ```
//!
//! with the effective matrix constant, factored once (banded Cholesky). Each step makes one
//! three-way solve: for the predictor Dd* (loads left out) and for the responses
//! G_j = Keff^-1 N_j(x_j(t_{n+1})) to unit loads at the contact points, so Dd = Dd* + sum G_j F_j.
//! The vehicle does the same with its 4 x 4 effective matrix. The two contact laws at t_{n+1}
//! then give a 2 x 2 system for F_1, F_2 (a Schur complement): the coupling is exactly implicit.

use nalgebra::{Matrix2, Matrix4, Vector2, Vector4};

use super::banded::{BandCholesky, NotPositiveDefinite, SymBand};
use super::fe::{FeConfig, FeError, FeSample, FeStart, Irregularity};
use super::hermite::{assemble, ContactVector, Mesh};
use trackvehicle_model::{Channel, Params, StaticSolution};

/// The coupled system stepped by the trapezoidal rule (module docs).
pub struct FeSolver<'a> {
    mesh: Mesh,
    dt: f64,
    step: usize,
    irregularity: &'a dyn Irregularity,
    // Constants.
    lengths: [f64; 2],
    v: f64,
    s_h: f64,
    k_h: f64,
    /// M and K = K_b + (s / rho A) M (clamped rows identity), and the factored effective
    /// matrix K + (2/dt) C + (4/dt^2) M.
    mass: SymBand,
    stiffness: SymBand,
    keff: BandCholesky,
    /// 4/dt + k / (rho A): the beam's history is M (mass_rate d' + d'') - K d.
    mass_rate: f64,
    mv: Matrix4<f64>,
    cv: Matrix4<f64>,
    kv: Matrix4<f64>,
    fg: Vector4<f64>,
    /// Inverse of K_v + (2/dt) C_v + (4/dt^2) M_v.
    keff_v_inv: Matrix4<f64>,
    /// h^3 / (3 E I), or 0 without interior flexibility.
    bubble_scale: f64,
    // State at t_n: beam d, d', d''; vehicle y, y', y''; contact forces and vectors.
    d: Vec<f64>,
    vd: Vec<f64>,
    ad: Vec<f64>,
    y: Vector4<f64>,
    vy: Vector4<f64>,
    ay: Vector4<f64>,
    force: [f64; 2],
    contacts: [ContactVector; 2],
    /// Interior deflection b_i = beta(x_i) F_i under wheel i and its rate (zero unless
    /// [`FeConfig::interior_flexibility`]).
    bubble: [f64; 2],
    bubble_rate: [f64; 2],
    end_deflection: f64,
    // Work vectors: the increment predictor and the unit-load responses G_j.
    work: Vec<f64>,
    rhs: Vec<f64>,
    g: [Vec<f64>; 2],
}

impl<'a> FeSolver<'a> {
    /// Assembles and factors the matrices and sets the state at t = 0 from `start`.
    pub fn new(
        p: &Params,
        cfg: &FeConfig,
        start: FeStart<'_>,
        irregularity: &'a dyn Irregularity,
    ) -> Result<FeSolver<'a>, FeError> {
        p.validate()?;
        cfg.validate()?;
        let mesh = Mesh::new(p, cfg)?;
        let (mass, bending) = assemble(p, &mesh);
        let c = p.track.k / p.rho_a();
        let stiffness = SymBand::combine(1.0, &bending, p.track.s / p.rho_a(), &mass);
        let dt = cfg.dt;
        let keff = SymBand::combine(1.0, &stiffness, 4.0 / (dt * dt) + 2.0 * c / dt, &mass)
            .cholesky()
            .map_err(|e| spd_error("effective beam", e))?;

        let veh = &p.vehicle;
        let lengths = p.oriented_lengths();
        let mv = Matrix4::from_diagonal(&Vector4::new(veh.m, veh.theta, veh.m1, veh.m2));
        let (mut kv, mut cv) = (Matrix4::zeros(), Matrix4::zeros());
        for i in 0..2 {
            // Suspension elongation z_i - Z_i = e_i . y.
            let mut e = Vector4::new(1.0, -lengths[i], 0.0, 0.0);
            e[2 + i] = -1.0;
            kv += p.suspension_stiffness()[i] * e * e.transpose();
            cv += p.suspension_damping()[i] * e * e.transpose();
        }
        let fg = Vector4::new(
            veh.m * p.g,
            veh.h * veh.a * p.v * p.v,
            veh.m1 * p.g,
            veh.m2 * p.g,
        );
        let keff_v = kv + (2.0 / dt) * cv + (4.0 / (dt * dt)) * mv;
        let keff_v_inv = keff_v
            .cholesky()
            .ok_or(FeError::NotPositiveDefinite {
                matrix: "effective vehicle",
                row: 0,
                pivot: f64::NAN,
            })?
            .inverse();

        let (d, vd, y, vy, end_deflection) = initial_state(p, &mesh, start)?;
        let n = mesh.dofs();
        let contacts = [mesh.contact(0, lengths[0])?, mesh.contact(1, lengths[1])?];
        let bubble_scale = if cfg.interior_flexibility {
            mesh.h.powi(3) / (3.0 * p.ei())
        } else {
            0.0
        };
        let mut solver = FeSolver {
            mesh,
            dt,
            step: 0,
            irregularity,
            lengths,
            v: p.v,
            s_h: p.contact.s_h,
            k_h: p.contact.k_h,
            mass,
            stiffness,
            keff,
            mass_rate: 4.0 / dt + c,
            mv,
            cv,
            kv,
            fg,
            keff_v_inv,
            bubble_scale,
            d,
            vd,
            ad: vec![0.0; n],
            y,
            vy,
            ay: Vector4::zeros(),
            force: [0.0; 2],
            contacts,
            bubble: [0.0; 2],
            bubble_rate: [0.0; 2],
            end_deflection,
            work: vec![0.0; n],
            rhs: vec![0.0; n],
            g: [vec![0.0; n], vec![0.0; n]],
        };
        solver.initial_accelerations(c)?;
        Ok(solver)
    }

    /// Accelerations from the equations of motion at t = 0, with the contact forces from the
    /// initial state. With interior flexibility F_i also appears in b_i = beta F_i and (at
    /// frozen F_i) b_i' = v beta_x F_i: solved for F_i.
    fn initial_accelerations(&mut self, c: f64) -> Result<(), FeError> {
        for i in 0..2 {
            let cv_i = &self.contacts[i];
            let (r, r_dot) = self.irregularity.under_wheel(i, 0.0);
            let rail = cv_i.value(&self.d);
            let rail_rate = cv_i.value(&self.vd) + self.v * cv_i.slope(&self.d);
            let (beta, beta_rate) = self.bubble_flexibility(cv_i);
            self.force[i] = (self.s_h * (self.y[2 + i] - rail - r)
                + self.k_h * (self.vy[2 + i] - rail_rate - r_dot))
                / (1.0 + self.s_h * beta + self.k_h * beta_rate);
            self.bubble[i] = beta * self.force[i];
            self.bubble_rate[i] = beta_rate * self.force[i];
        }
        // M d'' = sum N_i F_i - c M d' - K d.
        self.stiffness.mul_into(&self.d, &mut self.work);
        self.mass.mul_into(&self.vd, &mut self.rhs);
        for k in 0..self.ad.len() {
            self.ad[k] = -self.work[k] - c * self.rhs[k];
        }
        for i in 0..2 {
            self.contacts[i].scatter(self.force[i], &mut self.ad);
        }
        let mass_factor = self.mass.cholesky().map_err(|e| spd_error("mass", e))?;
        mass_factor.solve_in_place(&mut self.ad);
        let mut f = self.fg - self.kv * self.y - self.cv * self.vy;
        f[2] -= self.force[0];
        f[3] -= self.force[1];
        self.ay = f.component_div(&self.mv.diagonal());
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
    /// [m]: a check that the margins are long enough.
    pub fn end_deflection(&self) -> f64 {
        self.end_deflection
    }

    /// Time since release [s].
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The outputs at the current time.
    pub fn sample(&self) -> FeSample {
        let y = &self.y;
        FeSample {
            t: self.time(),
            contact_force: self.force,
            wheelset: [y[2], y[3]],
            carbody: [0, 1].map(|i| y[0] - self.lengths[i] * y[1]),
            rail: [0, 1].map(|i| self.contacts[i].value(&self.d) + self.bubble[i]),
            carbody_z_ddot: self.ay[0],
        }
    }

    /// Advances one step dt (module docs: trapezoidal rule in increments, contact forces by a
    /// 2 x 2 Schur complement).
    pub fn step(&mut self) -> Result<(), FeError> {
        let dt = self.dt;
        let (c2, c4) = (2.0 / dt, 4.0 / (dt * dt));
        let t1 = (self.step + 1) as f64 * dt;
        let mut contacts = self.contacts;
        for i in 0..2 {
            contacts[i] = self.mesh.contact(i, self.v * t1 + self.lengths[i])?;
        }
        let n = self.d.len();
        // Beam: Keff Dd = M ((4/dt + c) d' + d'') - K d + sum_j N_j F_j. The predictor Dd*
        // (loads left out) and the responses G_j = Keff^-1 N_j to unit loads at the contact
        // points come from one three-way solve.
        let [g0, g1] = &mut self.g;
        for k in 0..n {
            g0[k] = self.mass_rate * self.vd[k] + self.ad[k];
        }
        self.mass.mul_into(g0, &mut self.rhs);
        self.stiffness.mul_into(&self.d, &mut self.work);
        for k in 0..n {
            self.rhs[k] -= self.work[k];
        }
        for (g, c) in [&mut *g0, &mut *g1].into_iter().zip(&contacts) {
            g.iter_mut().for_each(|x| *x = 0.0);
            c.scatter(1.0, g);
        }
        self.keff.solve_many([&mut self.rhs, g0, g1]);
        // Vehicle: Keff_v Dy = f_g - K_v y + M_v ((4/dt) y' + y'') + C_v y' - sum_j u_j F_j;
        // the predictor Dy* and the response -h_j to a unit contact force F_j.
        let rv = self.fg - self.kv * self.y
            + self.mv * ((2.0 * c2) * self.vy + self.ay)
            + self.cv * self.vy;
        let dy_star = self.keff_v_inv * rv;
        let h = [self.keff_v_inv.column(2), self.keff_v_inv.column(3)];
        // Contact law at t1 in increments: F_i = kappa (DZ_i - b_i) - q_i . Dd + e_i with
        // kappa = s_H + 2 k_H / dt, q_i = kappa N_i + k_H v N_i', b_i = beta_i F_i (its rate by
        // the same trapezoidal rule), and e_i holding the state at t_n and r_i.
        let kappa = self.s_h + self.k_h * c2;
        let q_dot =
            |c: &ContactVector, x: &[f64]| kappa * c.value(x) + self.k_h * self.v * c.slope(x);
        let mut a = Matrix2::identity();
        let mut b = Vector2::zeros();
        for i in 0..2 {
            let c = &contacts[i];
            let (r, r_dot) = self.irregularity.under_wheel(i, t1);
            let gap = self.y[2 + i] - c.value(&self.d) - r;
            let gap_rate = -self.vy[2 + i] + c.value(&self.vd) - self.v * c.slope(&self.d)
                + c2 * self.bubble[i]
                + self.bubble_rate[i]
                - r_dot;
            let e = self.s_h * gap + self.k_h * gap_rate;
            b[i] = kappa * dy_star[2 + i] - q_dot(c, &self.rhs) + e;
            for j in 0..2 {
                a[(i, j)] += kappa * h[j][2 + i] + q_dot(c, &self.g[j]);
            }
            a[(i, i)] += kappa * self.bubble_flexibility(c).0;
        }
        let f = a.lu().solve(&b).ok_or(FeError::SingularContact { t: t1 })?;
        // Newmark update from the increments (the increment, not the new displacement, is
        // solved for: c4 (d_{n+1} - d_n) would lose digits to cancellation at small dt).
        for k in 0..n {
            let dd = self.rhs[k] + self.g[0][k] * f[0] + self.g[1][k] * f[1];
            let a1 = c4 * dd - 2.0 * c2 * self.vd[k] - self.ad[k];
            self.vd[k] += 0.5 * dt * (self.ad[k] + a1);
            self.ad[k] = a1;
            self.d[k] += dd;
        }
        let dy = dy_star - h[0] * f[0] - h[1] * f[1];
        let ay1 = c4 * dy - (2.0 * c2) * self.vy - self.ay;
        self.vy += (0.5 * dt) * (self.ay + ay1);
        self.ay = ay1;
        self.y += dy;
        for i in 0..2 {
            let b1 = self.bubble_flexibility(&contacts[i]).0 * f[i];
            self.bubble_rate[i] = c2 * (b1 - self.bubble[i]) - self.bubble_rate[i];
            self.bubble[i] = b1;
        }
        self.force = [f[0], f[1]];
        self.contacts = contacts;
        self.step += 1;
        Ok(())
    }
}

fn spd_error(matrix: &'static str, e: NotPositiveDefinite) -> FeError {
    FeError::NotPositiveDefinite {
        matrix,
        row: e.row,
        pivot: e.pivot,
    }
}

type InitialState = (Vec<f64>, Vec<f64>, Vector4<f64>, Vector4<f64>, f64);

/// Nodal (z, z_x) and their fixed-frame rates, vehicle y and y', and the largest |z| at the
/// clamped ends (then set to zero).
fn initial_state(p: &Params, mesh: &Mesh, start: FeStart<'_>) -> Result<InitialState, FeError> {
    let n = mesh.dofs();
    let (mut d, mut vd) = (vec![0.0; n], vec![0.0; n]);
    let v = p.v;
    // At t = 0 the moving and fixed frames coincide, xi = x; a field u(xi, t) has the
    // fixed-frame rates z_t = u_t - v u_xi and z_xt = u_xit - v u_xixi.
    let mut fill = |field: &dyn Fn(f64) -> ([f64; 4], [f64; 4])| {
        let mut end: f64 = 0.0;
        for j in 0..=mesh.elements {
            let (z, zt) = field(mesh.node(j));
            if j == 0 || j == mesh.elements {
                end = end.max(z[0].abs());
                continue;
            }
            d[2 * j] = z[0];
            d[2 * j + 1] = z[1];
            vd[2 * j] = zt[0] - v * z[1];
            vd[2 * j + 1] = zt[1] - v * z[2];
        }
        end
    };
    let (y, vy, end) = match start {
        FeStart::Modal(resp) => {
            if resp.params != *p {
                return Err(FeError::ParamsMismatch);
            }
            let state = resp.state_at(0.0);
            let end = fill(&|x| resp.rail_field(&state, x));
            let o = resp.outputs(&state);
            use Channel::*;
            let y = Vector4::new(
                o.get(CarbodyZ),
                o.get(CarbodyPsi),
                o.get(Wheelset1Z),
                o.get(Wheelset2Z),
            );
            let vy = Vector4::new(
                o.get(CarbodyZDot),
                o.get(CarbodyPsiDot),
                o.get(Wheelset1ZDot),
                o.get(Wheelset2ZDot),
            );
            (y, vy, end)
        }
        FeStart::StaticRail { initial } => {
            initial.validate()?;
            let st = StaticSolution::new(p)?;
            let end = fill(&|x| (st.rail_field(x), [0.0; 4]));
            let (l1, l2, l) = (p.vehicle.l1, p.vehicle.l2, p.axle_base());
            let z = [st.carbody[0] + initial.z1, st.carbody[1] + initial.z2];
            let dz = [initial.z1_dot, initial.z2_dot];
            // z_0 = (l2 z_1 + l1 z_2) / L, psi = (z_2 - z_1) / L (paper, after eq. (5)).
            let y = Vector4::new(
                (l2 * z[0] + l1 * z[1]) / l,
                (z[1] - z[0]) / l,
                st.wheelset[0] + initial.wheelset_z1,
                st.wheelset[1] + initial.wheelset_z2,
            );
            let vy = Vector4::new(
                (l2 * dz[0] + l1 * dz[1]) / l,
                (dz[1] - dz[0]) / l,
                initial.wheelset_z1_dot,
                initial.wheelset_z2_dot,
            );
            (y, vy, end)
        }
    };
    Ok((d, vd, y, vy, end))
}

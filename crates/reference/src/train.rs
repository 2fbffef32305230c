//! The finite-element reference for any rigid multibody vehicle or train (issue 10): the rail
//! of `fe.rs` under N wheels, the vehicle any linear system of rigid bodies, wheelsets,
//! suspension elements and couplers ([`FeTrain`], e.g. assembled by
//! `trackvehicle_model::train::Train` from a configuration).
//!
//! **Equations** (z positive down, SI). Wheel j at train position X_j (front first) is at
//! x_j(t) = v t + X_j on the fixed-frame beam of `fe.rs`:
//!
//! ```text
//! E I z_xxxx + rho A z_tt + k z_t + s z = sum_j delta(x - x_j(t)) F_j,
//! F_j = s_H,j (Z_j - z(x_j, t) - r_j) + k_H,j (Z_j' - z_t(x_j, t) - v z_x(x_j, t) - r_j'),
//! M q'' + C q' + K q = f - sum_j e_{w_j} F_j,
//! ```
//!
//! q the vehicle's degrees of freedom, w_j the one of wheel j's wheelset (Z_j = q_{w_j}), M, C,
//! K the mass, suspension damping and stiffness (contacts apart), f the static load (weights,
//! drag moment). The rail is discretised as in `fe.rs` (Hermite cubics, interior flexibility
//! optional), the whole system stepped by `solver.rs` with an N x N implicit contact solve. The
//! paper's wagon is the case N = 2, q = [z_0, psi, Z_1, Z_2] ([`FeTrain::wagon`]): `fe.rs`'s
//! [`simulate`](super::simulate) runs it through [`simulate_train`].
//!
//! **Starts.** [`TrainStart::Static`]: the physical release from the finite element's own
//! static state on its mesh (`statics.rs`), the vehicle displaced by given offsets and rates;
//! [`TrainStart::Given`]: any state at t = 0, the rail as a field of the moving-frame
//! coordinate (the shape of the closed form's `FreeResponse::rail_field`), the vehicle's q, q'.

use nalgebra::{DMatrix, DVector};

use super::fe::{FeConfig, FeError, Irregularity};
use super::hermite::Mesh;
use super::solver::FeSolver;
use super::track::TrackModel;
use trackvehicle_model::train::Train;
use trackvehicle_model::Params;

/// A rigid multibody vehicle or train as the finite element sees it (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct FeTrain {
    /// M [kg, kg m^2]: n x n, symmetric positive definite.
    pub mass: DMatrix<f64>,
    /// C [N s/m, ...]: n x n, symmetric positive semi-definite (contacts apart).
    pub damping: DMatrix<f64>,
    /// K [N/m, ...]: n x n, symmetric positive semi-definite (contacts apart).
    pub stiffness: DMatrix<f64>,
    /// f: the static load on each degree of freedom [N or N m].
    pub load: DVector<f64>,
    /// Train position X_j of each wheel [m] (x_j(t) = v t + X_j); finite. The wheels' numbers
    /// (0, 1, ...) are those of [`Irregularity::under_wheel`] and of the outputs.
    pub wheel_x: Vec<f64>,
    /// The degree of freedom w_j of each wheel's wheelset, below n.
    pub wheel_dof: Vec<usize>,
    /// (s_H [N/m], k_H [N s/m]) of each wheel's contact: s_H finite and > 0, k_H finite and
    /// >= 0.
    pub contact: Vec<(f64, f64)>,
}

impl FeTrain {
    /// A configuration's train under `p`'s g and v (the drag moment's v^2).
    pub fn from_train(train: &Train, p: &Params) -> FeTrain {
        FeTrain {
            mass: train.mass(),
            damping: train.damping(),
            stiffness: train.stiffness(),
            load: DVector::from_vec(train.load(p)),
            wheel_x: train.wheel_x.clone(),
            wheel_dof: train.wheel_dof.clone(),
            contact: train.contact.clone(),
        }
    }

    /// The paper's wagon of `p`: q = [z_0, psi, Z_1, Z_2], M = diag(m, Theta, m_1, m_2),
    /// K = sum_i s_i e_i e_i^T, C = sum_i k_i e_i e_i^T with e_i . q = z_i - Z_i,
    /// z_i = z_0 - L_i psi, f = [m g, h a v^2, m_1 g, m_2 g], wheels at L_1 = l1, L_2 = -l2.
    pub fn wagon(p: &Params) -> FeTrain {
        let veh = &p.vehicle;
        let lengths = p.oriented_lengths();
        let (mut stiffness, mut damping) = (DMatrix::zeros(4, 4), DMatrix::zeros(4, 4));
        for i in 0..2 {
            // Suspension elongation z_i - Z_i = e_i . q.
            let mut e = DVector::from_column_slice(&[1.0, -lengths[i], 0.0, 0.0]);
            e[2 + i] = -1.0;
            stiffness += p.suspension_stiffness()[i] * &e * e.transpose();
            damping += p.suspension_damping()[i] * &e * e.transpose();
        }
        FeTrain {
            mass: DMatrix::from_diagonal(&DVector::from_column_slice(&[
                veh.m, veh.theta, veh.m1, veh.m2,
            ])),
            damping,
            stiffness,
            load: DVector::from_column_slice(&[
                veh.m * p.g,
                veh.h * veh.a * p.v * p.v,
                veh.m1 * p.g,
                veh.m2 * p.g,
            ]),
            wheel_x: lengths.to_vec(),
            wheel_dof: vec![2, 3],
            contact: vec![(p.contact.s_h, p.contact.k_h); 2],
        }
    }

    /// Number of degrees of freedom n.
    pub fn dofs(&self) -> usize {
        self.mass.nrows()
    }

    /// Checks the shapes and the ranges the fields document (M's definiteness is checked
    /// where it is factored).
    pub fn validate(&self) -> Result<(), FeError> {
        let n = self.dofs();
        let dim = |what, expected, found| {
            if expected == found {
                Ok(())
            } else {
                Err(FeError::DimensionMismatch {
                    what,
                    expected,
                    found,
                })
            }
        };
        dim("train.mass columns", n, self.mass.ncols())?;
        for (what, m) in [
            ("train.damping", &self.damping),
            ("train.stiffness", &self.stiffness),
        ] {
            dim(what, n, m.nrows())?;
            dim(what, n, m.ncols())?;
        }
        dim("train.load", n, self.load.len())?;
        let m = self.wheel_x.len();
        if m == 0 {
            return Err(FeError::InvalidConfig {
                name: "train.wheel_x",
                value: 0.0,
                allowed: "at least one wheel",
            });
        }
        dim("train.wheel_dof", m, self.wheel_dof.len())?;
        dim("train.contact", m, self.contact.len())?;
        let bad = |name, value, allowed| {
            Err(FeError::InvalidConfig {
                name,
                value,
                allowed,
            })
        };
        for j in 0..m {
            if !self.wheel_x[j].is_finite() {
                return bad("train.wheel_x", self.wheel_x[j], "a finite number [m]");
            }
            if self.wheel_dof[j] >= n {
                return bad(
                    "train.wheel_dof",
                    self.wheel_dof[j] as f64,
                    "a degree of freedom below train.dofs()",
                );
            }
            let (s_h, k_h) = self.contact[j];
            if !(s_h.is_finite() && s_h > 0.0) {
                return bad("train.contact.s_h", s_h, "a finite number > 0 [N/m]");
            }
            if !(k_h.is_finite() && k_h >= 0.0) {
                return bad("train.contact.k_h", k_h, "a finite number >= 0 [N s/m]");
            }
        }
        Ok(())
    }

    /// The mesh of `cfg` for this train: `margin_behind` behind the rearmost wheel at t = 0,
    /// `margin_ahead` ahead of the leading one at t_end.
    pub(super) fn mesh(
        &self,
        p: &Params,
        cfg: &FeConfig,
        track: &TrackModel,
    ) -> Result<Mesh, FeError> {
        let front = self
            .wheel_x
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let rear = self.wheel_x.iter().copied().fold(f64::INFINITY, f64::min);
        Mesh::new(front, rear, p.v, cfg, track.node_dofs())
    }
}

/// The rail at t = 0 as a field of xi (moving frame; xi = x at t = 0): `([d^n u / d xi^n for
/// n = 0..3], [the same for du/dt at fixed xi])`, the layout of the closed form's
/// `FreeResponse::rail_field` (the third derivatives are not used).
pub type RailField<'a> = &'a dyn Fn(f64) -> ([f64; 4], [f64; 4]);

/// How the system is released at t = 0.
#[derive(Clone, Copy)]
pub enum TrainStart<'a> {
    /// The physical release: the rail at rest in its static moving-load bowl and the vehicle
    /// in static equilibrium, both from the finite element's own static solve on its mesh
    /// ([`FeStatics`](super::FeStatics), with the rail surface r_j(0) under the wheels), the
    /// vehicle then displaced by `offset` with the rates `rate` (each empty for zero, or one
    /// value per degree of freedom).
    Static { offset: &'a [f64], rate: &'a [f64] },
    /// A given state: the rail field (the nodal z, z_x and their fixed-frame rates
    /// z_t = u_t - v u_xi, z_xt = u_xit - v u_xixi are read at the nodes; the clamped end
    /// nodes are set to zero), the vehicle's q and q' (one value per degree of freedom each).
    Given {
        rail: RailField<'a>,
        q: &'a [f64],
        q_dot: &'a [f64],
    },
}

impl TrainStart<'static> {
    /// The static state itself, no offsets.
    pub const EQUILIBRIUM: TrainStart<'static> = TrainStart::Static {
        offset: &[],
        rate: &[],
    };
}

/// One recorded instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrainSample {
    /// Time since release [s].
    pub t: f64,
    /// Every degree of freedom q, its rate q' and acceleration q'' [m, rad, per s, per s^2].
    pub q: Vec<f64>,
    pub q_dot: Vec<f64>,
    pub q_ddot: Vec<f64>,
    /// Contact force F_j of each wheel [N], positive pressing the rail down.
    pub contact_force: Vec<f64>,
    /// Rail deflection under each wheel z(x_j(t), t) [m] (with the interior deflection, if
    /// configured).
    pub rail: Vec<f64>,
}

impl TrainSample {
    /// alpha a + beta b, field by field (the time is a's).
    fn combine(alpha: f64, a: &TrainSample, beta: f64, b: &TrainSample) -> TrainSample {
        let c = |x: &[f64], y: &[f64]| -> Vec<f64> {
            x.iter().zip(y).map(|(x, y)| alpha * x + beta * y).collect()
        };
        TrainSample {
            t: a.t,
            q: c(&a.q, &b.q),
            q_dot: c(&a.q_dot, &b.q_dot),
            q_ddot: c(&a.q_ddot, &b.q_ddot),
            contact_force: c(&a.contact_force, &b.contact_force),
            rail: c(&a.rail, &b.rail),
        }
    }
}

/// A simulated time series.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainSeries {
    /// The start and every `output_every`-th step.
    pub samples: Vec<TrainSample>,
    /// The mesh used.
    pub mesh: Mesh,
    /// The (coarser, if extrapolated) time step [s].
    pub dt: f64,
    /// Whether the samples are Richardson-extrapolated.
    pub richardson: bool,
    /// [`FeSolver::end_deflection`] [m]: a check that the margins are long enough.
    pub end_deflection: f64,
}

impl TrainSeries {
    /// The largest |F_j - F_j,ref| over every wheel and the samples this series shares with
    /// `reference`, a run sampled every step whose step divides this series' sampling interval
    /// (a finer run of the same problem).
    pub fn max_force_difference(&self, reference: &TrainSeries) -> f64 {
        let stride = (self.samples[1].t / reference.samples[1].t).round() as usize;
        self.samples
            .iter()
            .enumerate()
            .filter_map(|(n, x)| reference.samples.get(n * stride).map(|r| (x, r)))
            .flat_map(|(x, r)| x.contact_force.iter().zip(&r.contact_force))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

/// Simulates `train` from `start` to `cfg.t_end` (module docs), with Richardson extrapolation
/// if configured.
pub fn simulate_train(
    p: &Params,
    train: &FeTrain,
    cfg: &FeConfig,
    start: TrainStart<'_>,
    irregularity: &dyn Irregularity,
) -> Result<TrainSeries, FeError> {
    cfg.validate()?;
    let coarse = run(p, train, cfg, start, irregularity)?;
    if !cfg.richardson {
        return Ok(coarse);
    }
    // Same mesh (same t_end); every second fine step, and so every fine output, falls on a
    // coarse one, which pairs the samples one to one.
    let fine_cfg = FeConfig {
        dt: 0.5 * cfg.dt,
        output_every: 2 * cfg.output_every,
        ..*cfg
    };
    let fine = run(p, train, &fine_cfg, start, irregularity)?;
    // The trapezoidal rule's global error is c dt^2 + O(dt^3): (4 y_{dt/2} - y_dt)/3 cancels c.
    let samples = coarse
        .samples
        .iter()
        .zip(&fine.samples)
        .map(|(a, b)| TrainSample::combine(4.0 / 3.0, b, -1.0 / 3.0, a))
        .collect();
    Ok(TrainSeries {
        samples,
        richardson: true,
        ..coarse
    })
}

fn run(
    p: &Params,
    train: &FeTrain,
    cfg: &FeConfig,
    start: TrainStart<'_>,
    irregularity: &dyn Irregularity,
) -> Result<TrainSeries, FeError> {
    let mut solver = FeSolver::new(p, train, cfg, start, irregularity)?;
    let mesh = *solver.mesh();
    let steps = cfg.steps();
    let mut samples = Vec::with_capacity(steps / cfg.output_every + 1);
    samples.push(solver.sample());
    for n in 1..=steps {
        solver.step()?;
        if n % cfg.output_every == 0 {
            samples.push(solver.sample());
        }
    }
    Ok(TrainSeries {
        samples,
        mesh,
        dt: cfg.dt,
        richardson: false,
        end_deflection: solver.end_deflection(),
    })
}

//! A finite-element reference for the coupled track-vehicle system: the rail as Hermite cubic
//! Euler-Bernoulli elements on a finite fixed-frame beam, the vehicle rolling over it, both
//! integrated together by the trapezoidal rule. It shares nothing with the closed form except
//! the parameters (and, for the modal start, the initial state), so agreement validates it.
//!
//! **Equations** (z positive down, SI). Beam on x in [x_min, x_max], clamped at both ends:
//!
//! ```text
//! E I z_xxxx + rho A z_tt + k z_t + s z = sum_i delta(x - x_i(t)) F_i,    x_i(t) = v t + L_i,
//! F_i = s_H (Z_i - z(x_i, t) - r_i) + k_H (Z_i' - z_t(x_i, t) - v z_x(x_i, t) - r_i'),
//! m z_0'' = -(S_1 + S_2) + m g,   Theta psi'' = S_1 L_1 + S_2 L_2 + h a v^2,
//! m_i Z_i'' = S_i + m_i g - F_i,  S_i = s_i (z_i - Z_i) + k_i (z_i' - Z_i'),  z_i = z_0 - L_i psi.
//! ```
//!
//! Galerkin with the Hermite cubics N(x) (degrees of freedom z and z_x at every node, see
//! `hermite.rs`) gives `M d'' + c M d' + (K_b + (s / rho A) M) d = sum_i N(x_i(t)) F_i`,
//! c = k / (rho A): the consistent mass M, the bending stiffness K_b, and foundation stiffness
//! and damping of the mass matrix's shape. On the layered foundations (rail pads, sleepers,
//! ballast, subgrade), smeared or on discrete sleepers, the foundation's layers are fields of
//! their own (`track.rs`), and the runs start from the finite element's static state at rest. The wheel sees z(x_i) = N(x_i) . d and, through the
//! convective part of the contact damping, z_x(x_i) = N'(x_i) . d; as x_i(t) moves, it passes
//! from element to element. With [`FeConfig::interior_flexibility`] the rail under the wheel is
//! N(x_i) . d + beta(x_i) F_i, the loaded element's interior bending added in series with the
//! contact spring (`hermite.rs`). The vehicle is `M_v y'' + C_v y' + K_v y = f_g - sum_i u_i F_i`
//! with y = [z_0, psi, Z_1, Z_2], u_i the unit vector of Z_i, f_g = [m g, h a v^2, m_1 g, m_2 g],
//! K_v = sum_i s_i e_i e_i^T, C_v = sum_i k_i e_i e_i^T, e_i . y = z_i - Z_i. This is the
//! two-wheel case of any rigid multibody vehicle or train (`train.rs`): [`simulate`] runs the
//! wagon as [`FeTrain::wagon`] through [`simulate_train`], with the closed form's initial state.
//!
//! **Time stepping** (`solver.rs`). Newmark's average acceleration (the trapezoidal rule) on the
//! whole system, implicit in the contact: at t_{n+1} the beam and vehicle equations and every
//! contact law hold, with d' = 2 (d_{n+1} - d_n) / dt - d_n'. The constant banded effective
//! beam matrix is factored once; each step makes one banded solve (the unit-load responses
//! come from kept columns of its inverse) and an N x N solve for the contact forces (2 x 2 for
//! the wagon). Second order in dt; Richardson extrapolation
//! (4 y_{dt/2} - y_dt) / 3 is available ([`FeConfig::richardson`]).
//!
//! **Accuracy** (docs/fe-validation-section.md). A point load inside a Hermite element feels
//! an O(h^3) error in the rail's flexibility that pulsates as the wheel crosses elements; it
//! dominates the contact-force error of the plain element. Interior flexibility removes it
//! (O(h^4) statically), at no cost. Choosing h to divide l1 and l2 starts both wheels on nodes,
//! where the nodal interpolation of the initial rail is exact.

use super::hermite::Mesh;
use super::train::{simulate_train, FeTrain, TrainSample, TrainStart};
use trackvehicle_model::{
    Channel, FreeResponse, InitialOffsets, ModelError, Params, StaticSolution,
};

/// Everything the finite-element reference can refuse or fail at.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FeError {
    /// The physics core refused the parameters or the start.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A model the finite elements do not have yet.
    #[error("the finite-element reference has no {what} yet (docs/track.md, \"What is missing\")")]
    Unsupported { what: &'static str },
    /// A solver setting outside its admissible range.
    #[error("invalid finite-element setting {name} = {value}: allowed is {allowed}")]
    InvalidConfig {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// A matrix that should be symmetric positive definite is not.
    #[error("the {matrix} matrix is not positive definite (pivot {pivot} at row {row})")]
    NotPositiveDefinite {
        matrix: &'static str,
        row: usize,
        pivot: f64,
    },
    /// A modal start fitted for other parameters than those simulated.
    #[error("the free response of the modal start was fitted for other parameters")]
    ParamsMismatch,
    /// A contact point reached an end element of the beam (margins too small).
    #[error("contact point {wheel} at x = {x} m reached the end of the beam [{x_min}, {x_max}] m")]
    OffBeam {
        wheel: usize,
        x: f64,
        x_min: f64,
        x_max: f64,
    },
    /// The N x N contact system of a step is singular.
    #[error("the contact system is singular at t = {t} s")]
    SingularContact { t: f64 },
    /// A start or a train whose vectors or matrices do not have the train's dimensions.
    #[error("{what} has {found} entries (rows or columns) where {expected} are needed")]
    DimensionMismatch {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// The finite element's static equations of the train are singular (a mechanism: a body
    /// that no element holds).
    #[error("the train's static equations on the finite-element rail are singular")]
    SingularStatics,
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeConfig {
    /// Element length h [m]. Positive. Default 0.1.
    pub element_length: f64,
    /// Time step dt [s]. Positive. Default 2e-5.
    pub dt: f64,
    /// Simulated time after release [s]. Non-negative. Default 1.
    pub t_end: f64,
    /// Beam behind the trailing contact at t = 0 [m]. At least 2 elements. Default 30: the
    /// static bowl decays like exp(-beta |x|), beta about 1.08 /m with the defaults, so 30 m
    /// leaves e^-32 of it at the clamp, and waves reflected there come back damped.
    pub margin_behind: f64,
    /// Beam ahead of the leading contact at t_end [m]. At least 2 elements. Default 30.
    pub margin_ahead: f64,
    /// Record every n-th step (and the start). At least 1. Default 1.
    pub output_every: usize,
    /// Run at dt and dt/2 and return (4 y_{dt/2} - y_dt) / 3. Default false.
    pub richardson: bool,
    /// Add to each loaded element its interior flexibility (`hermite.rs`, "Interior
    /// flexibility"): the rail under wheel i deflects N(x_i) . d + beta(x_i) F_i, which removes
    /// the O(h^3) pulsating error of a point load inside an element. Default false: the plain
    /// Hermite element, the wheel acting through N(x_i) alone.
    pub interior_flexibility: bool,
    /// Discrete sleepers at this spacing [m] (`track.rs`): the foundation concentrated at
    /// x = n d, d a multiple of `element_length`. Default `None`: smeared along the track, as
    /// in the closed form.
    pub sleepers: Option<f64>,
}

impl Default for FeConfig {
    fn default() -> Self {
        FeConfig {
            element_length: 0.1,
            dt: 2e-5,
            t_end: 1.0,
            margin_behind: 30.0,
            margin_ahead: 30.0,
            output_every: 1,
            richardson: false,
            interior_flexibility: false,
            sleepers: None,
        }
    }
}

impl FeConfig {
    /// Checks every setting against the range its field documents.
    pub fn validate(&self) -> Result<(), FeError> {
        let bad = |name, value, allowed| {
            Err(FeError::InvalidConfig {
                name,
                value,
                allowed,
            })
        };
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !pos(self.element_length) {
            return bad(
                "element_length",
                self.element_length,
                "a finite number > 0 [m]",
            );
        }
        if !pos(self.dt) {
            return bad("dt", self.dt, "a finite number > 0 [s]");
        }
        if !(self.t_end.is_finite() && self.t_end >= 0.0) {
            return bad("t_end", self.t_end, "a finite number >= 0 [s]");
        }
        let two = 2.0 * self.element_length;
        if !(self.margin_behind.is_finite() && self.margin_behind >= two) {
            return bad(
                "margin_behind",
                self.margin_behind,
                "at least 2 element lengths [m]",
            );
        }
        if !(self.margin_ahead.is_finite() && self.margin_ahead >= two) {
            return bad(
                "margin_ahead",
                self.margin_ahead,
                "at least 2 element lengths [m]",
            );
        }
        if self.output_every == 0 {
            return bad("output_every", 0.0, "an integer >= 1");
        }
        Ok(())
    }

    /// Number of steps of size dt to t_end.
    pub fn steps(&self) -> usize {
        (self.t_end / self.dt).round() as usize
    }
}

/// How the system is released at t = 0.
#[derive(Debug, Clone, Copy)]
pub enum FeStart<'a> {
    /// The paper's initial-value problem: rail, vehicle and their rates from the closed form at
    /// t = 0 (the rail follows the modes), so the exact solution is the closed form itself.
    Modal(&'a FreeResponse),
    /// The physical release: the rail at rest in its static moving-load bowl A_0(x) (so
    /// z_t = -v A_0'(x)), the vehicle at static equilibrium plus `initial`.
    StaticRail { initial: InitialOffsets },
}

/// A rail-surface irregularity r_i(t) under wheel i (positive down: a dip) and its rate.
pub trait Irregularity {
    /// (r_i, dr_i/dt) [m, m/s] under wheel `wheel` at time t [s]: the wagon's 0 leading, 1
    /// trailing; a train's numbered as its [`FeTrain::wheel_x`] (front first for
    /// [`FeTrain::from_train`]).
    fn under_wheel(&self, wheel: usize, t: f64) -> (f64, f64);
}

impl<F: Fn(usize, f64) -> (f64, f64)> Irregularity for F {
    fn under_wheel(&self, wheel: usize, t: f64) -> (f64, f64) {
        self(wheel, t)
    }
}

/// No irregularity: r_i = 0.
#[derive(Debug, Clone, Copy, Default)]
pub struct SmoothRail;

impl Irregularity for SmoothRail {
    fn under_wheel(&self, _wheel: usize, _t: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FeSample {
    /// Time since release [s].
    pub t: f64,
    /// Contact forces F_1, F_2 [N], positive pressing the rail down.
    pub contact_force: [f64; 2],
    /// Wheelset displacements Z_1, Z_2 [m].
    pub wheelset: [f64; 2],
    /// Carbody displacements over the wheelsets z_1, z_2 [m].
    pub carbody: [f64; 2],
    /// Rail deflection under the wheels z(x_i(t), t) [m].
    pub rail: [f64; 2],
    /// Carbody bounce acceleration z_0'' [m/s^2].
    pub carbody_z_ddot: f64,
}

impl FeSample {
    /// The wagon's outputs of a general sample (q = [z_0, psi, Z_1, Z_2], `lengths` the
    /// oriented L_1, L_2): z_i = z_0 - L_i psi.
    fn of_wagon(x: &TrainSample, lengths: [f64; 2]) -> FeSample {
        let q = &x.q;
        FeSample {
            t: x.t,
            contact_force: [x.contact_force[0], x.contact_force[1]],
            wheelset: [q[2], q[3]],
            carbody: [0, 1].map(|i| q[0] - lengths[i] * q[1]),
            rail: [x.rail[0], x.rail[1]],
            carbody_z_ddot: x.q_ddot[0],
        }
    }
}

/// A simulated time series.
#[derive(Debug, Clone, PartialEq)]
pub struct FeSeries {
    /// The start and every `output_every`-th step.
    pub samples: Vec<FeSample>,
    /// The mesh used.
    pub mesh: Mesh,
    /// The (coarser, if extrapolated) time step [s].
    pub dt: f64,
    /// Whether the samples are Richardson-extrapolated.
    pub richardson: bool,
    /// Largest |z| of the initial rail field at the two clamped ends, where it is set to zero
    /// [m]: a check that the margins are long enough.
    pub end_deflection: f64,
}

impl FeSeries {
    /// The largest |F_i - F_i,ref| over both wheels and the samples this series shares with
    /// `reference`, a run sampled every step whose step divides this series' sampling interval
    /// (a finer run of the same problem).
    pub fn max_force_difference(&self, reference: &FeSeries) -> f64 {
        let stride = (self.samples[1].t / reference.samples[1].t).round() as usize;
        self.samples
            .iter()
            .enumerate()
            .filter_map(|(n, x)| reference.samples.get(n * stride).map(|r| (x, r)))
            .flat_map(|(x, r)| (0..2).map(move |i| (x.contact_force[i] - r.contact_force[i]).abs()))
            .fold(0.0, f64::max)
    }
}

/// Simulates the wagon of `p` from `start` to `cfg.t_end`, with Richardson extrapolation if
/// configured: [`simulate_train`] on [`FeTrain::wagon`], the start's rail and vehicle state
/// from the closed form.
pub fn simulate(
    p: &Params,
    cfg: &FeConfig,
    start: FeStart<'_>,
    irregularity: &dyn Irregularity,
) -> Result<FeSeries, FeError> {
    cfg.validate()?;
    p.validate()?;
    let train = FeTrain::wagon(p);
    let series = match start {
        FeStart::Modal(resp) => {
            if resp.params != *p {
                return Err(FeError::ParamsMismatch);
            }
            let state = resp.state_at(0.0);
            let o = resp.outputs(&state);
            use Channel::*;
            let q = [CarbodyZ, CarbodyPsi, Wheelset1Z, Wheelset2Z].map(|c| o.get(c));
            let q_dot =
                [CarbodyZDot, CarbodyPsiDot, Wheelset1ZDot, Wheelset2ZDot].map(|c| o.get(c));
            let rail = |x| resp.rail_field(&state, x);
            let start = TrainStart::Given {
                rail: &rail,
                q: &q,
                q_dot: &q_dot,
            };
            simulate_train(p, &train, cfg, start, irregularity)?
        }
        FeStart::StaticRail { initial } => {
            initial.validate()?;
            let st = StaticSolution::new(p)?;
            let (l1, l2, l) = (p.vehicle.l1, p.vehicle.l2, p.axle_base());
            let z = [st.carbody[0] + initial.z1, st.carbody[1] + initial.z2];
            let dz = [initial.z1_dot, initial.z2_dot];
            // z_0 = (l2 z_1 + l1 z_2) / L, psi = (z_2 - z_1) / L (paper, after eq. (5)).
            let q = [
                (l2 * z[0] + l1 * z[1]) / l,
                (z[1] - z[0]) / l,
                st.wheelset[0] + initial.wheelset_z1,
                st.wheelset[1] + initial.wheelset_z2,
            ];
            let q_dot = [
                (l2 * dz[0] + l1 * dz[1]) / l,
                (dz[1] - dz[0]) / l,
                initial.wheelset_z1_dot,
                initial.wheelset_z2_dot,
            ];
            let rail = |x| (st.rail_field(x), [0.0; 4]);
            let start = TrainStart::Given {
                rail: &rail,
                q: &q,
                q_dot: &q_dot,
            };
            simulate_train(p, &train, cfg, start, irregularity)?
        }
    };
    let lengths = p.oriented_lengths();
    Ok(FeSeries {
        samples: series
            .samples
            .iter()
            .map(|x| FeSample::of_wagon(x, lengths))
            .collect(),
        mesh: series.mesh,
        dt: series.dt,
        richardson: series.richardson,
        end_deflection: series.end_deflection,
    })
}

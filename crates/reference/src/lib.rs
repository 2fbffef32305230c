//! An independent numerical solver used to validate the closed form: a finite-element beam in
//! the fixed frame with the vehicle rolling over it.
//!
//! - `fe`: the equations, the settings, the starts and inputs, and [`simulate`];
//! - `hermite`: the mesh, the Hermite cubic element and its interior flexibility;
//! - `solver`: the trapezoidal-rule stepper ([`FeSolver`]);
//! - `banded`: symmetric banded matrices and their Cholesky factor;
//! - `scenarios`: the forced-response references, a cosine dip ([`cosine_dip`]) and the
//!   physical release ([`release`]).

#![forbid(unsafe_code)]
// Index loops over small fixed-size arrays mirror the equations (rows i, columns j) and read
// better than zipped iterators in this numerical code.
#![allow(clippy::needless_range_loop)]

mod banded;
pub mod fe;
mod hermite;
pub mod scenarios;
mod solver;

pub use fe::{simulate, FeConfig, FeError, FeSample, FeSeries, FeStart, Irregularity, SmoothRail};
pub use hermite::Mesh;
pub use scenarios::{
    cosine_dip, release, sample_at, CosineDip, DipMetrics, DipResponse, SignalStats,
};
pub use solver::FeSolver;

//! An independent numerical solver used to validate the closed form: a finite-element beam in
//! the fixed frame with the vehicle rolling over it.
//!
//! - `fe`: the equations, the settings, the wagon's starts and inputs, and [`simulate`];
//! - `train`: any rigid multibody vehicle or train on N wheels ([`FeTrain`]), its starts and
//!   [`simulate_train`] (the wagon runs through it);
//! - `statics`: a train's static state on the finite-element rail ([`FeStatics`]);
//! - `hermite`: the mesh, the Hermite cubic element and its interior flexibility;
//! - `track`: the rail's foundation (Winkler, layered, smeared or on discrete sleepers) and the
//!   global matrices;
//! - `solver`: the trapezoidal-rule stepper ([`FeSolver`]);
//! - `banded`: banded matrices, the Cholesky factor of symmetric ones and the LU of others;
//! - `scenarios`: the forced-response references, a cosine dip ([`cosine_dip`],
//!   [`train_cosine_dip`]) and the physical release ([`release`], [`train_release`]).

#![forbid(unsafe_code)]
// Index loops over small fixed-size arrays mirror the equations (rows i, columns j) and read
// better than zipped iterators in this numerical code.
#![allow(clippy::needless_range_loop)]

mod banded;
pub mod fe;
mod hermite;
pub mod scenarios;
mod solver;
mod statics;
mod track;
pub mod train;

pub use fe::{simulate, FeConfig, FeError, FeSample, FeSeries, FeStart, Irregularity, SmoothRail};
pub use hermite::Mesh;
pub use scenarios::{
    cosine_dip, release, sample_at, train_cosine_dip, train_release, CosineDip, DipMetrics,
    DipResponse, SignalStats, TrainDipResponse,
};
pub use solver::FeSolver;
pub use statics::FeStatics;
pub use train::{simulate_train, FeTrain, RailField, TrainSample, TrainSeries, TrainStart};

//! TrackVehicle.fmu: the in-plane track-vehicle model of `shared/paper` (an infinite
//! Euler-Bernoulli beam on a damped Winkler foundation carrying a two-axle vehicle at constant
//! speed), solved in closed form, as an FMI 2.0 co-simulation unit; and the FMUs of the
//! workspace for the command-line tool.
//!
//! - [`variables`], [`track_vehicle`]: TrackVehicle.fmu's variable table and its
//!   [`FmuModel`](trackvehicle_fmi2::fmu::FmuModel) over the physics crate
//!   [`trackvehicle_model`];
//! - [`exports`]: its `fmi2*` functions (the cdylib's only exports), expanded by
//!   [`trackvehicle_fmi2::fmi2_exports!`];
//! - [`catalogue`]: every FMU of the workspace, in one place.
//!
//! The physics ([`model`]) and the FMI layer ([`fmu`], [`description`]) are crates of their own;
//! they are re-exported here under their old paths.

// Index loops over small fixed-size arrays mirror the equations (rows i, columns j) and read
// better than zipped iterators in this numerical code.
#![allow(clippy::needless_range_loop)]

pub use trackvehicle_companions as companions;
pub use trackvehicle_configured as configured;
pub use trackvehicle_fmi2::{description, fmu};
pub use trackvehicle_model as model;

pub mod catalogue;
pub mod track_vehicle;
pub mod variables;

use track_vehicle::TrackVehicle;

trackvehicle_fmi2::fmi2_exports!(TrackVehicle);

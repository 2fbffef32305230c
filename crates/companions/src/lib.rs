//! The companion FMUs' models, on the same FMI layer as TrackVehicle: TrackIrregularity (the
//! vertical rail-surface irregularity under the two wheels) and SkyhookController (actuator
//! forces for the two suspensions), each an [`FmuModel`](trackvehicle_fmi2::fmu::FmuModel)
//! unit-tested through the trait. Their binaries are the thin cdylibs of `crates/fmus/`, one
//! `fmi2_exports!` line each.

#![forbid(unsafe_code)]
// Index loops over small fixed-size arrays mirror the equations (rows i, columns j) and read
// better than zipped iterators in this numerical code.
#![allow(clippy::needless_range_loop)]

pub mod irregularity;
pub mod skyhook;

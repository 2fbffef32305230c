//! The physics of the paper, free of FFI: parameters, the moving beam, the characteristic
//! function and its zeros, the static part and the free response.

#![forbid(unsafe_code)]
// Index loops over small fixed-size arrays mirror the equations (rows i, columns j) and read
// better than zipped iterators in this numerical code.
#![allow(clippy::needless_range_loop)]

pub mod beam;
pub mod cmath;
pub mod config;
mod counting;
pub mod dd;
pub mod defects;
pub mod diagnosis;
pub mod error;
pub mod forced;
pub mod foundation;
pub mod geometry;
pub mod params;
pub mod response;
pub mod roots;
pub mod spectrum;
pub mod statics;
pub mod system;
#[cfg(test)]
mod testing;
mod tracking;
pub mod train;

pub use error::ModelError;
pub use params::Params;
pub use response::{
    Channel, FreeResponse, InitialOffsets, ModalState, Outputs, RailRow, RawModalState,
};
pub use spectrum::{Mode, ModeKind, Spectrum, VehicleSelection};
pub use statics::StaticSolution;

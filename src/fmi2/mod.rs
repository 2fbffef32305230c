//! The FMI 2.0 co-simulation interface for any [`FmuModel`](crate::fmu::FmuModel): the only
//! place with `unsafe`.
//!
//! - `bindings`: the bindgen types and typedefs of the official headers (generated in build.rs);
//! - `state`: the state machine as one table of allowed calls;
//! - `instance`: an instance of a model, its logger and its operations (safe Rust);
//! - `snapshot`: FMU states and their versioned, checksummed serialised form;
//! - `boundary`: the guarded shape of every export, the registries, pointer and slice helpers;
//! - `calls`: the body of every `fmi2*` function, generic over the model;
//! - `exports`: the `#[no_mangle]` functions of the one model this build exports.

pub mod bindings;
mod boundary;
pub(crate) mod calls;
pub mod exports;
mod instance;
mod snapshot;
mod state;

/// The number of live FMU states in the process (they die with fmi2FreeFMUstate or with the
/// instance that wrote them): for the tests of their lifetime.
pub use boundary::live_states;

#[cfg(test)]
mod tests;

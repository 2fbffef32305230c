//! The FMI 2.0 co-simulation C interface for any [`FmuModel`](crate::fmu::FmuModel): the only
//! place with `unsafe`.
//!
//! - [`bindings`]: the bindgen types and typedefs of the official headers (generated in build.rs);
//! - [`state`]: the state machine as one table of allowed calls;
//! - [`instance`]: an instance of a model, its logger and its operations (safe Rust);
//! - [`snapshot`]: FMU states and their versioned, checksummed serialised form;
//! - [`resources`]: fmuResourceLocation as a local directory, for models that read their
//!   definition from the FMU's resources;
//! - `boundary`: the guarded shape of every export, the registries, pointer and slice helpers;
//! - `calls`: the body of every `fmi2*` function, generic over the model;
//! - `exports`: [`fmi2_exports!`](crate::fmi2_exports), the `#[no_mangle]` functions of one
//!   model, expanded in the cdylib that exports it.

pub mod bindings;
mod boundary;
#[doc(hidden)]
pub mod calls;
mod exports;
pub mod instance;
pub mod resources;
pub mod snapshot;
pub mod state;

/// The number of live FMU states in the process (they die with fmi2FreeFMUstate or with the
/// instance that wrote them): for the tests of their lifetime.
pub use boundary::live_states;

//! The generic FMI 2.0 co-simulation slave layer: everything an FMU of this workspace needs
//! besides its model, and the workspace's only `unsafe`.
//!
//! - [`fmu`]: the model side, safe Rust: the [`FmuModel`](fmu::FmuModel) trait, the variable
//!   table (static or built at run time), the FMI states a model is told about, the fields of
//!   serialised states, an exact clock;
//! - [`c_api`]: the C side: the bindgen bindings, the state machine, instances, snapshots, the
//!   guarded body of every `fmi2*` function, and [`fmi2_exports!`] that a thin cdylib calls once
//!   to export one model;
//! - [`description`]: modelDescription.xml, the instantiation token and the variables page of
//!   any model, from its table.
//!
//! The crate knows no physics and no model: dependencies point from the models to it.

pub mod c_api;
pub mod description;
pub mod fmu;

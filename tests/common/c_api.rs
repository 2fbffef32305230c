//! The exported FMI functions as the C-API tests call them: callbacks without a logger, a
//! TrackVehicle instance (initialised at t = 0), Real variables by name.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use trackvehicle::description::instantiation_token;
use trackvehicle::exports::*;
use trackvehicle::track_vehicle::TrackVehicle;
use trackvehicle::variables::{lookup, ScalarType};
use trackvehicle_fmi2::c_api::bindings::{
    fmi2CallbackFunctions, fmi2Component, fmi2Status_fmi2OK as OK,
};

/// Callbacks without a logger or memory functions.
pub fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    }
}

/// The value reference of a Real variable.
pub fn vr(name: &str) -> u32 {
    match lookup(name) {
        Some((ScalarType::Real, vr)) => vr,
        other => panic!("{name}: {other:?}"),
    }
}

/// A Real variable read with fmi2OK.
pub fn get(c: fmi2Component, name: &str) -> f64 {
    let mut x = f64::NAN;
    // SAFETY: one value reference and room for one value.
    assert_eq!(
        unsafe { fmi2GetReal(c, &vr(name), 1, &mut x) },
        OK,
        "{name}"
    );
    x
}

/// A TrackVehicle instance with its start values, initialised at t = 0.
pub fn initialised(cb: &fmi2CallbackFunctions) -> fmi2Component {
    let name = CString::new("test").unwrap();
    let token = CString::new(instantiation_token(&TrackVehicle::default())).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, token.as_ptr(), null(), cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        c
    }
}

/// An instance with the named Real (or Integer: the out-of-roundness orders, the foundation's type) parameters set
/// before initialisation; None where fmi2ExitInitializationMode refuses them.
pub fn with(cb: &fmi2CallbackFunctions, set: &[(&str, f64)]) -> Option<fmi2Component> {
    let name = CString::new("with").unwrap();
    let token = CString::new(instantiation_token(&TrackVehicle::default())).unwrap();
    // SAFETY: valid strings, callbacks that outlive the instance, one value per reference.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, token.as_ptr(), null(), cb, 0, 0);
        assert!(!c.is_null());
        for (n, x) in set {
            match lookup(n) {
                Some((ScalarType::Integer, r)) => {
                    assert_eq!(fmi2SetInteger(c, &r, 1, &(*x as i32)), OK, "{n}")
                }
                _ => assert_eq!(fmi2SetReal(c, &vr(n), 1, x), OK, "{n}"),
            }
        }
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        if fmi2ExitInitializationMode(c) != OK {
            fmi2FreeInstance(c);
            return None;
        }
        Some(c)
    }
}

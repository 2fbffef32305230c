//! The lifetime of FMU states through the exports, alone in its test binary so that the count of
//! live states is this test's own.

mod common;

use std::ptr::null_mut;

use common::c_api::{callbacks, get, initialised};
use trackvehicle::exports::*;
use trackvehicle_fmi2::c_api::bindings::{
    fmi2Component, fmi2FMUstate, fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2OK as OK,
};

/// FMU states die with the instance that wrote them (FMI 2.0.2, 2.1.5: fmi2FreeInstance frees
/// everything the FMU's functions allocated; they leaked, about 1.4 kB each, and stayed usable
/// in other instances); a state read by two instances on two threads at once gives each its
/// own copy (they never share a reference into it).
#[test]
fn fmu_states_are_freed_with_their_instance_and_never_shared() {
    use trackvehicle_fmi2::c_api::live_states;
    let cb = callbacks();
    let a = initialised(&cb);
    let b = initialised(&cb);
    // SAFETY: live instances and valid state variables.
    unsafe {
        assert_eq!(fmi2DoStep(a, 0.0, 1e-3, 1), OK);
        let mut kept: fmi2FMUstate = null_mut();
        let mut other: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(a, &mut kept), OK);
        assert_eq!(fmi2GetFMUstate(a, &mut other), OK);
        let mut of_b: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(b, &mut of_b), OK);
        // Two instances restore one state on two threads at once, many times.
        let handle = kept as usize;
        let (pa, pb) = (a as usize, b as usize);
        let threads: Vec<_> = [pa, pb]
            .into_iter()
            .map(|c| {
                std::thread::spawn(move || {
                    for _ in 0..200 {
                        let c = c as fmi2Component;
                        assert_eq!(fmi2SetFMUstate(c, handle as fmi2FMUstate), OK);
                        assert_eq!(fmi2DoStep(c, 1e-3, 1e-3, 1), OK);
                    }
                })
            })
            .collect();
        for t in threads {
            t.join().expect("no panic");
        }
        assert_eq!(get(a, "carbody.z"), get(b, "carbody.z"));
        assert_eq!(live_states(), 3);
        fmi2FreeInstance(a);
        // A's two states are gone with it.
        assert_eq!(live_states(), 1);
        assert_eq!(fmi2SetFMUstate(b, kept), ERROR);
        let c = initialised(&cb);
        assert_eq!(fmi2SetFMUstate(c, of_b), OK, "B's state lives on");
        assert_eq!(fmi2FreeFMUstate(c, &mut of_b), OK);
        assert_eq!(live_states(), 0);
        // States a master never frees do not accumulate over instantiate/free cycles.
        for _ in 0..200 {
            let d = initialised(&cb);
            let mut s: fmi2FMUstate = null_mut();
            assert_eq!(fmi2GetFMUstate(d, &mut s), OK);
            fmi2FreeInstance(d);
        }
        assert_eq!(live_states(), 0);
        fmi2FreeInstance(b);
        fmi2FreeInstance(c);
    }
}

//! The exported FMI 2.0 functions called from Rust as a master would call them: the normal
//! sequence against the core, FMU states, and misuse (every misuse returns fmi2Error and the
//! process survives). The Python tests drive the same binary through fmpy and libcosim.

mod common;

use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

use common::c_api::{callbacks, get, vr};
use trackvehicle::description::instantiation_token;
use trackvehicle::exports::*;
use trackvehicle::model::{Channel, FreeResponse, InitialOffsets, Params};
use trackvehicle::track_vehicle::TrackVehicle;
use trackvehicle::variables::REALS;

use trackvehicle_fmi2::c_api::bindings::{
    fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Status_fmi2Error as ERROR,
    fmi2Status_fmi2OK as OK, fmi2Status_fmi2Warning as WARNING,
};

fn instantiate(cb: &fmi2CallbackFunctions) -> fmi2Component {
    let name = CString::new("test").unwrap();
    let token = CString::new(instantiation_token(&TrackVehicle::default())).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance.
    let c = unsafe { fmi2Instantiate(name.as_ptr(), 1, token.as_ptr(), null(), cb, 0, 0) };
    assert!(!c.is_null());
    c
}

fn set(c: fmi2Component, name: &str, x: f64) -> u32 {
    // SAFETY: one value reference and one value.
    unsafe { fmi2SetReal(c, &vr(name), 1, &x) }
}

/// Instantiate, release the carbody points +10 / +5 mm, initialise at t = 0.
fn initialised(cb: &fmi2CallbackFunctions) -> fmi2Component {
    let c = instantiate(cb);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(set(c, "initial.z1", 0.01), OK);
        assert_eq!(set(c, "initial.z2", 0.005), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
    }
    c
}

fn closed_form() -> FreeResponse {
    FreeResponse::new(
        &Params::default(),
        &InitialOffsets {
            z1: 0.01,
            z2: 0.005,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn a_simulation_through_the_c_api_equals_the_closed_form() {
    let cb = callbacks();
    let c = initialised(&cb);
    let r = closed_form();
    let mut t = 0.0;
    for step in 0..400 {
        let h = if step % 3 == 0 { 1e-3 } else { 2.5e-3 };
        // SAFETY: a live, initialised instance.
        assert_eq!(unsafe { fmi2DoStep(c, t, h, 1) }, OK);
        t += h;
    }
    let o = r.outputs(&r.state_at(t));
    for ch in [
        Channel::CarbodyZ1,
        Channel::Wheelset2ZDot,
        Channel::Contact1F,
        Channel::Suspension2F,
    ] {
        let (fmu, core) = (get(c, ch.name()), o.get(ch));
        assert!(
            (fmu - core).abs() <= 1e-9 * core.abs().max(1e-3),
            "{}",
            ch.name()
        );
    }
    let x = get(c, "x");
    assert!((x - 30.0 * t).abs() < 1e-12 * x);
    let mut count = 0;
    // SAFETY: one Integer value reference.
    assert_eq!(unsafe { fmi2GetInteger(c, &0, 1, &mut count) }, OK);
    assert_eq!(count, 8);
    assert!((get(c, "mode[5].hz") - 46.5747).abs() < 1e-3);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi2Terminate(c), OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn fmu_state_rolls_back_and_serialises_bit_identically() {
    let cb = callbacks();
    let c = initialised(&cb);
    let mut t = 0.0;
    // SAFETY: live instances and FMU states throughout.
    unsafe {
        for _ in 0..100 {
            assert_eq!(fmi2DoStep(c, t, 1e-3, 0), OK);
            t += 1e-3;
        }
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), OK);
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut size), OK);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr(), size), OK);
        for _ in 0..50 {
            assert_eq!(fmi2DoStep(c, t, 1e-3, 0), OK);
            t += 1e-3;
        }
        let later = get(c, "contact1.F");
        // Roll back and redo: the same value to the bit.
        assert_eq!(fmi2SetFMUstate(c, s), OK);
        let mut t2 = 0.1;
        for _ in 0..50 {
            assert_eq!(fmi2DoStep(c, t2, 1e-3, 0), OK);
            t2 += 1e-3;
        }
        assert_eq!(get(c, "contact1.F").to_bits(), later.to_bits());
        // A fresh instance restored from the bytes continues identically.
        let d = instantiate(&cb);
        let mut s2: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(d, bytes.as_ptr(), size, &mut s2),
            OK
        );
        assert_eq!(fmi2SetFMUstate(d, s2), OK);
        let mut t3 = 0.1;
        for _ in 0..50 {
            assert_eq!(fmi2DoStep(d, t3, 1e-3, 0), OK);
            t3 += 1e-3;
        }
        assert_eq!(get(d, "contact1.F").to_bits(), later.to_bits());
        // Corrupted bytes are refused.
        bytes[size / 2] ^= 1;
        let mut s3: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(d, bytes.as_ptr(), size, &mut s3),
            ERROR
        );
        assert!(s3.is_null());
        assert_eq!(fmi2FreeFMUstate(c, &mut s), OK);
        assert!(s.is_null());
        assert_eq!(fmi2FreeFMUstate(d, &mut s2), OK);
        fmi2FreeInstance(c);
        fmi2FreeInstance(d);
    }
}

#[test]
fn misuse_returns_an_error_and_nothing_crashes() {
    let cb = callbacks();
    // SAFETY: every call below is a misuse the FMU must survive; pointers are valid or null.
    unsafe {
        // Null and foreign components.
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 1e-3, 0), ERROR);
        let mut junk = 17u64;
        assert_eq!(fmi2Reset(&mut junk as *mut u64 as fmi2Component), ERROR);
        // Wrong token, model exchange, null name.
        let name = CString::new("x").unwrap();
        let bad = CString::new("{not-this-model}").unwrap();
        let token = CString::new(instantiation_token(&TrackVehicle::default())).unwrap();
        assert!(fmi2Instantiate(name.as_ptr(), 1, bad.as_ptr(), null(), &cb, 0, 0).is_null());
        assert!(fmi2Instantiate(name.as_ptr(), 0, token.as_ptr(), null(), &cb, 0, 0).is_null());
        assert!(fmi2Instantiate(null(), 1, token.as_ptr(), null(), &cb, 0, 0).is_null());
        assert!(fmi2Instantiate(name.as_ptr(), 1, token.as_ptr(), null(), null(), 0, 0).is_null());

        let c = instantiate(&cb);
        // Illegal call sequences.
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), ERROR);
        assert_eq!(fmi2Reset(c), OK, "reset leaves the error state");
        assert_eq!(fmi2ExitInitializationMode(c), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmi2Terminate(c), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        // nvr = 0 with null arrays is fine; a null array with nvr > 0 is not.
        assert_eq!(fmi2SetReal(c, null(), 0, null()), OK);
        assert_eq!(fmi2SetReal(c, null(), 1, null()), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        // Unknown value references, outputs and NaN are refused; nothing is applied.
        assert_eq!(set(c, "vehicle.m1", 2000.0), OK);
        let vrs = [vr("vehicle.m1"), REALS as u32 + 5];
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 2, [1.0, 2.0].as_ptr()), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(set(c, "contact1.F", 1.0), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(set(c, "vehicle.m", f64::NAN), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmi2SetInteger(c, &0, 1, &3), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        // A bad parameter fails initialisation and leaves the instance in the error state,
        // where values can still be read and Reset brings back the start values.
        assert_eq!(set(c, "vehicle.m1", -5.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), ERROR);
        assert_eq!(get(c, "vehicle.m1"), -5.0);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(get_after_init(c, "vehicle.m1"), 1300.0);
        // Steps: h <= 0, wrong communication point.
        assert_eq!(fmi2DoStep(c, 0.0, 0.0, 0), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        let _ = get_after_init(c, "x");
        assert_eq!(fmi2DoStep(c, 0.5, 1e-3, 0), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        // Unknown log category; unsupported functions.
        let cat = CString::new("logEverything").unwrap();
        assert_eq!(fmi2SetDebugLogging(c, 1, 1, &cat.as_ptr()), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmi2CancelStep(c), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        // Invalid FMU states.
        let mut bogus = 42u64;
        assert_eq!(
            fmi2SetFMUstate(c, &mut bogus as *mut u64 as fmi2FMUstate),
            ERROR
        );
        assert_eq!(fmi2Reset(c), OK);
        // Terminate after reset is an illegal call, not a crash; then free twice.
        assert_eq!(fmi2Terminate(c), ERROR);
        fmi2FreeInstance(c);
        fmi2FreeInstance(c);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), ERROR);
    }
}

/// Initialises `c` (default start values) and reads `name`.
fn get_after_init(c: fmi2Component, name: &str) -> f64 {
    // SAFETY: a live instance in the Instantiated state.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
    }
    get(c, name)
}

#[test]
fn an_unstable_configuration_initialises_with_a_warning() {
    let cb = callbacks();
    let c = instantiate(&cb);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(set(c, "v", 1000.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), WARNING);
        assert!(
            get(c, "mode[1].re") > 0.0 || (1..=8).any(|k| get(c, &format!("mode[{k}].re")) > 0.0)
        );
        fmi2FreeInstance(c);
    }
}

#[test]
fn instances_on_threads_are_independent() {
    let handles: Vec<_> = (0..4)
        .map(|k| {
            std::thread::spawn(move || {
                let cb = callbacks();
                let c = instantiate(&cb);
                assert_eq!(set(c, "v", 20.0 + 10.0 * k as f64), OK);
                // SAFETY: a live instance used by this thread only.
                unsafe {
                    assert_eq!(fmi2EnterInitializationMode(c), OK);
                    assert_eq!(fmi2ExitInitializationMode(c), OK);
                    let mut t = 0.0;
                    for _ in 0..1000 {
                        assert_eq!(fmi2DoStep(c, t, 1e-3, 0), OK);
                        t += 1e-3;
                    }
                }
                let x = get(c, "x");
                // SAFETY: as above.
                unsafe { fmi2FreeInstance(c) };
                x
            })
        })
        .collect();
    for (k, h) in handles.into_iter().enumerate() {
        let x = h.join().unwrap();
        assert!((x - (20.0 + 10.0 * k as f64)).abs() < 1e-9, "{k}: {x}");
    }
}

/// Through the exports: a step that overflows returns fmi2Discard (not fmi2Error: the instance
/// is not broken), fmi2GetRealStatus(fmi2LastSuccessfulTime) is the time before it,
/// fmi2GetBooleanStatus(fmi2Terminated) true, fmi2DoStep is then an illegal call, and
/// fmi2SetFMUstate back to an earlier state goes on stepping.
#[test]
fn an_overflowing_step_is_discarded_with_the_status_functions_answering() {
    use trackvehicle_fmi2::c_api::bindings::{
        fmi2StatusKind_fmi2LastSuccessfulTime, fmi2StatusKind_fmi2Terminated,
        fmi2Status_fmi2Discard as DISCARD,
    };
    let cb = callbacks();
    let c = instantiate(&cb);
    // SAFETY: a live instance, valid pointers for the outputs.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(set(c, "v", 1000.0), OK);
        assert_eq!(set(c, "initial.z1", 0.01), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert!(fmi2ExitInitializationMode(c) <= WARNING);
        assert_eq!(fmi2DoStep(c, 0.0, 0.5, 1), OK);
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        let z = get(c, "carbody.z");
        assert_eq!(fmi2DoStep(c, 0.5, 30.0, 1), DISCARD);
        let mut last = f64::NAN;
        assert_eq!(
            fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last),
            OK
        );
        assert_eq!(last, 0.5);
        let mut terminated = 0;
        assert_eq!(
            fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut terminated),
            OK
        );
        assert_eq!(terminated, 1);
        assert_eq!(get(c, "carbody.z"), z);
        assert_eq!(fmi2SetFMUstate(c, state), OK);
        assert_eq!(
            fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut terminated),
            OK
        );
        assert_eq!(terminated, 0);
        assert_eq!(fmi2DoStep(c, 0.5, 1e-3, 1), OK);
        assert_eq!(fmi2DoStep(c, 0.501, 30.0, 1), DISCARD);
        assert_eq!(
            fmi2DoStep(c, 0.501, 1e-3, 1),
            ERROR,
            "no step in StepFailed"
        );
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        fmi2FreeInstance(c);
    }
}

/// Eight instances with different parameters and inputs on eight threads at once give, bit for
/// bit, what the same eight give one after the other on one thread (no shared state between
/// instances; the forced response's fit runs on a worker thread of its own at initialisation).
#[test]
fn eight_instances_on_eight_threads_equal_sequential_runs_bit_for_bit() {
    fn run(k: usize) -> Vec<u64> {
        let cb = callbacks();
        let c = instantiate(&cb);
        let names: Vec<&str> = REALS_NAMES.to_vec();
        assert_eq!(set(c, "v", 10.0 + 15.0 * k as f64), OK);
        assert_eq!(set(c, "track.k", 4e4 + 1e4 * k as f64), OK);
        assert_eq!(set(c, "initial.z1", 1e-3 * k as f64), OK);
        let mut out = Vec::new();
        // SAFETY: a live instance used by this thread only.
        unsafe {
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            let mut t = 0.0;
            for n in 0..400 {
                if n == 100 {
                    assert_eq!(set(c, "irregularity1.r", 1e-4 * (k + 1) as f64), OK);
                }
                assert_eq!(fmi2DoStep(c, t, 1e-3, 1), OK);
                t += 1e-3;
                for name in &names {
                    out.push(get(c, name).to_bits());
                }
            }
            fmi2FreeInstance(c);
        }
        out
    }
    let sequential: Vec<Vec<u64>> = (0..8).map(run).collect();
    let threads: Vec<_> = (0..8).map(|k| std::thread::spawn(move || run(k))).collect();
    for (k, h) in threads.into_iter().enumerate() {
        assert!(h.join().unwrap() == sequential[k], "instance {k} differs");
    }
}

const REALS_NAMES: [&str; 6] = [
    "carbody.z",
    "wheelset1.Z_dot",
    "contact1.F",
    "contact2.F",
    "rail.z_probe",
    "carbody.psi_ddot",
];

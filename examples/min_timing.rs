//! The FMU's step and start-up timed as the minimum over many batches: on a shared machine
//! whose speed changes by a factor of two from one minute to the next, the minimum is what the
//! code costs, the mean (criterion's estimate) what the machine allowed.
//!
//! `cargo run --release --example min_timing`: released from offsets (initial.z1 = 1 mm,
//! initial.z2 = 0.5 mm, so that the paper's modes move too), one step with all six inputs and
//! their rates set (fmi2SetReal, fmi2SetRealInputDerivatives, fmi2DoStep of 1 ms, fmi2GetReal
//! of the 27 Real outputs), the same step without inputs, the two set calls alone; and
//! fmi2Instantiate to the end of fmi2ExitInitializationMode with the defaults; each the minimum
//! over 300 batches of 200 (30 single start-ups).

use std::ffi::CString;
use std::ptr::{null, null_mut};
use std::time::Instant;

use trackvehicle::description::instantiation_token;
use trackvehicle::exports::*;
use trackvehicle::track_vehicle::TrackVehicle;
use trackvehicle::variables::{self, Causality};
use trackvehicle_fmi2::c_api::bindings::{fmi2CallbackFunctions, fmi2Component};

/// Initialised after setting the named Real parameters.
fn initialised(cb: &fmi2CallbackFunctions, set: &[(&str, f64)]) -> fmi2Component {
    let name = CString::new("timing").unwrap();
    let token = CString::new(instantiation_token(&TrackVehicle::default())).unwrap();
    let vr: Vec<u32> = set
        .iter()
        .map(|(name, _)| variables::lookup(name).expect("a variable").1)
        .collect();
    let values: Vec<f64> = set.iter().map(|(_, x)| *x).collect();
    // SAFETY: valid strings and callbacks that outlive the instance; arrays of the stated
    // lengths.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, token.as_ptr(), null(), cb, 0, 0);
        fmi2SetReal(c, vr.as_ptr(), vr.len(), values.as_ptr());
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(c);
        fmi2ExitInitializationMode(c);
        c
    }
}

/// The minimum over `batches` of the time per call of `f` in batches of `n`.
fn min_per_call(batches: usize, n: usize, mut f: impl FnMut()) -> f64 {
    (0..batches)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..n {
                f();
            }
            start.elapsed().as_secs_f64() / n as f64
        })
        .fold(f64::MAX, f64::min)
}

fn main() {
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let of = |c: Causality| -> Vec<u32> {
        variables::reals()
            .enumerate()
            .filter(|(_, v)| v.causality == c)
            .map(|(i, _)| i as u32)
            .collect()
    };
    let (outputs, inputs) = (of(Causality::Output), of(Causality::Input));
    let orders = vec![1i32; inputs.len()];
    let mut values = vec![0.0; outputs.len()];
    // Released from offsets, so that the paper's modes move too (as in benches/fmu.rs).
    let offsets = [("initial.z1", 1e-3), ("initial.z2", 5e-4)];
    let (driven, free) = (initialised(&cb, &offsets), initialised(&cb, &offsets));
    let (mut t, mut t_free) = (0.0_f64, 0.0_f64);
    let set = |c: fmi2Component, t: f64| {
        let u = [1e-5 * (t * 7.0).sin(), 1e-5, 100.0, -100.0, 1e3, 1e3];
        let du = [7e-5, 0.0, 1.0, -1.0, 0.0, 10.0];
        // SAFETY: a live instance; arrays of the stated lengths.
        unsafe {
            fmi2SetReal(c, inputs.as_ptr(), inputs.len(), u.as_ptr());
            fmi2SetRealInputDerivatives(
                c,
                inputs.as_ptr(),
                inputs.len(),
                orders.as_ptr(),
                du.as_ptr(),
            );
        }
    };
    let step = |c: fmi2Component, t: &mut f64, values: &mut Vec<f64>| {
        // SAFETY: a live, initialised instance; arrays of the stated lengths.
        unsafe {
            fmi2DoStep(c, *t, 1e-3, 1);
            fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
        }
        *t += 1e-3;
    };
    let with_inputs = min_per_call(300, 200, || {
        set(driven, t);
        step(driven, &mut t, &mut values);
    });
    let without = min_per_call(300, 200, || step(free, &mut t_free, &mut values));
    let sets = min_per_call(300, 200, || set(driven, t));
    let start_up = min_per_call(30, 1, || {
        let c = initialised(&cb, &[]);
        // SAFETY: the instance just created.
        unsafe { fmi2FreeInstance(c) };
    });
    println!(
        "minimum per call: step with every input {:.0} ns, without inputs {:.0} ns, the two set calls {:.0} ns, start-up {:.2} ms",
        with_inputs * 1e9,
        without * 1e9,
        sets * 1e9,
        start_up * 1e3
    );
}

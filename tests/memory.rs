//! Resident memory does not grow: over instantiate/initialise/free cycles (each leaving an
//! FMU state unfreed) and over a long run of steps with inputs, read through the exports.
//! Alone in its test binary, so that the resident set is this test's own.

mod common;

use std::ptr::null_mut;

use common::c_api::{callbacks, initialised, vr};
use trackvehicle::exports::*;
use trackvehicle_fmi2::c_api::bindings::{fmi2FMUstate, fmi2Status_fmi2OK as OK};

/// Resident set size [kB] (Linux: /proc/self/statm, pages of 4 kB).
fn resident_kb() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .expect("resident")
        .parse()
        .expect("pages");
    pages * 4
}

#[test]
fn resident_memory_does_not_grow_over_cycles_and_long_runs() {
    let cb = callbacks();
    let cycle = |n: usize| {
        for _ in 0..n {
            let c = initialised(&cb);
            let mut s: fmi2FMUstate = null_mut();
            // SAFETY: a live instance and a state variable.
            unsafe {
                assert_eq!(fmi2GetFMUstate(c, &mut s), OK);
                assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), OK);
                fmi2FreeInstance(c);
            }
        }
    };
    // Warm up (allocator pools, the tables, the thread of the forced fit), then measure.
    cycle(200);
    let before = resident_kb();
    cycle(2000);
    let after_cycles = resident_kb();
    let c = initialised(&cb);
    let r = vr("irregularity1.r");
    let outputs: Vec<u32> = [
        "carbody.z",
        "contact1.F",
        "rail.z_probe",
        "wheelset1.Z_ddot",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    let mut y = vec![0.0; outputs.len()];
    // SAFETY: a live instance, valid arrays.
    unsafe {
        let mut t = 0.0;
        for n in 0..1_000_000u32 {
            if n % 1000 == 0 {
                let x = 1e-4 * f64::from((n / 1000) % 7);
                assert_eq!(fmi2SetReal(c, &r, 1, &x), OK);
            }
            // (fmi2Warning while a jump of the rail lifts a wheel off.)
            assert!(fmi2DoStep(c, t, 1e-4, 1) <= 1);
            t += 1e-4;
            if n % 100 == 0 {
                assert_eq!(
                    fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()),
                    OK
                );
            }
        }
        fmi2FreeInstance(c);
    }
    let after_run = resident_kb();
    println!(
        "resident: {before} kB after warm-up, {after_cycles} kB after 2000 cycles, {after_run} kB after 1e6 steps"
    );
    // A leak of the 1.4 kB states would be 2.8 MB; of anything per step, megabytes.
    assert!(
        after_cycles <= before + 512,
        "{before} -> {after_cycles} kB over 2000 cycles"
    );
    assert!(
        after_run <= after_cycles + 512,
        "{after_cycles} -> {after_run} kB over 1e6 steps"
    );
}

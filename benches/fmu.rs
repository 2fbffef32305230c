//! Criterion benchmarks of the FMU through its exported C functions, called from Rust as a
//! master would: one fmi2DoStep plus fmi2GetReal of every output, against the core's own step
//! with the same outputs (the 23 channels, the probe and the sensor); and initialisation.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use trackvehicle::description::instantiation_token;
use trackvehicle::exports::*;
use trackvehicle::model::{FreeResponse, InitialOffsets, Params};
use trackvehicle::track_vehicle::TrackVehicle;
use trackvehicle::variables::{self, Causality};
use trackvehicle_fmi2::c_api::bindings::{fmi2CallbackFunctions, fmi2Component};

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    }
}

fn instantiated(cb: &fmi2CallbackFunctions) -> fmi2Component {
    let name = CString::new("bench").unwrap();
    let token = CString::new(instantiation_token(&TrackVehicle::default())).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance.
    unsafe { fmi2Instantiate(name.as_ptr(), 1, token.as_ptr(), null(), cb, 0, 0) }
}

fn initialised(cb: &fmi2CallbackFunctions) -> fmi2Component {
    initialised_with(cb, &[])
}

/// Initialised after setting the named Real parameters.
fn initialised_with(cb: &fmi2CallbackFunctions, set: &[(&str, f64)]) -> fmi2Component {
    let c = instantiated(cb);
    let vr: Vec<u32> = set
        .iter()
        .map(|(name, _)| variables::lookup(name).expect("a variable").1)
        .collect();
    let values: Vec<f64> = set.iter().map(|(_, x)| *x).collect();
    // SAFETY: a live instance; arrays of the stated lengths.
    unsafe {
        fmi2SetReal(c, vr.as_ptr(), vr.len(), values.as_ptr());
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(c);
        fmi2ExitInitializationMode(c);
    }
    c
}

fn step_and_outputs(c: &mut Criterion) {
    let cb = callbacks();
    let fmu = initialised(&cb);
    let outputs: Vec<u32> = variables::reals()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i as u32)
        .collect();
    let mut values = vec![0.0; outputs.len()];
    let mut g = c.benchmark_group("fmu");
    let mut t = 0.0;
    g.bench_function("do_step_1ms_and_get_every_output", |b| {
        b.iter(|| {
            // SAFETY: a live, initialised instance; arrays of the stated lengths.
            unsafe {
                fmi2DoStep(fmu, t, 1e-3, 1);
                fmi2GetReal(fmu, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
            }
            t += 1e-3;
            black_box(&values);
        })
    });
    // Every input set with its rate before each step (a master coupling irregularity,
    // controller and forces), then every output; released from offsets, so that the paper's
    // modes move as well (with the defaults the free part is at rest).
    let fmu_in = initialised_with(&cb, &[("initial.z1", 1e-3), ("initial.z2", 5e-4)]);
    let inputs: Vec<u32> = variables::reals()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input)
        .map(|(i, _)| i as u32)
        .collect();
    let orders = vec![1i32; inputs.len()];
    let mut t_in: f64 = 0.0;
    g.bench_function("set_inputs_and_rates_do_step_1ms_get_every_output", |b| {
        b.iter(|| {
            let u = [1e-5 * (t_in * 7.0).sin(), 1e-5, 100.0, -100.0, 1e3, 1e3];
            let du = [7e-5, 0.0, 1.0, -1.0, 0.0, 10.0];
            // SAFETY: a live, initialised instance; arrays of the stated lengths.
            unsafe {
                fmi2SetReal(fmu_in, inputs.as_ptr(), inputs.len(), u.as_ptr());
                fmi2SetRealInputDerivatives(
                    fmu_in,
                    inputs.as_ptr(),
                    inputs.len(),
                    orders.as_ptr(),
                    du.as_ptr(),
                );
                fmi2DoStep(fmu_in, t_in, 1e-3, 1);
                fmi2GetReal(fmu_in, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
            }
            t_in += 1e-3;
            black_box(&values);
        })
    });
    // The core's own step with the same outputs.
    let r = FreeResponse::new(&Params::default(), &InitialOffsets::default()).unwrap();
    let mut s = r.state_at(0.0);
    let probe_row = r.rail_row(0.0);
    g.bench_function("core_step_1ms_and_the_same_outputs", |b| {
        b.iter(|| {
            s.step(1e-3).unwrap();
            let o = r.outputs(&s);
            let probe = probe_row.value(&s);
            let sensor = r.rail_value(&s, 50.0 - 30.0 * s.time());
            black_box((o, probe, sensor))
        })
    });
    g.bench_function("instantiate_to_exit_initialization", |b| {
        b.iter(|| {
            let c = initialised(&cb);
            // SAFETY: the instance just created.
            unsafe { fmi2FreeInstance(c) };
        })
    });
    g.finish();
    // SAFETY: the benchmark's instances.
    unsafe {
        fmi2FreeInstance(fmu);
        fmi2FreeInstance(fmu_in);
    }
}

criterion_group!(benches, step_and_outputs);
criterion_main!(benches);

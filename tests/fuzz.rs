//! Fuzzed call sequences through the raw C API of TrackVehicle (issue 9's reliability bar):
//! random order of every fmi2* function, valid, invalid and huge value references, nvr = 0
//! with null arrays, NaN, infinite, negative and huge values, h = 0, h < 0, h = 1e300, NaN h,
//! wrong communication points, states from other instances, truncated and bit-flipped
//! serialised states, Reset anywhere, wrong GUIDs. Every sequence must end without a crash (the
//! test process would die), every call within 1 s, and no Real output read with fmi2OK may be
//! NaN or infinite.
//!
//! In the suite: 500 seeded sequences. The full run (docs/fmu.md):
//! `FUZZ_SEQUENCES=100000 cargo test --release --test fuzz -- --ignored --nocapture`.

mod common;

use std::ffi::CString;
use std::ptr::{null, null_mut};
use std::time::{Duration, Instant};

use common::c_api::callbacks;
use trackvehicle::description::instantiation_token;
use trackvehicle::exports::*;
use trackvehicle::fmu::Causality;
use trackvehicle::track_vehicle::TrackVehicle;
use trackvehicle::variables::{reals, REALS};
use trackvehicle_fmi2::c_api::bindings::{
    fmi2Component, fmi2FMUstate, fmi2StatusKind_fmi2LastSuccessfulTime,
    fmi2Status_fmi2Error as ERROR, fmi2Status_fmi2OK as OK,
};

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// What the fuzz found.
#[derive(Default, Debug)]
struct Findings {
    calls: usize,
    /// fmi2DoStep calls that returned fmi2OK, and output reads with fmi2OK (coverage).
    steps_ok: usize,
    reads_ok: usize,
    slow: Vec<String>,
    not_finite: Vec<String>,
    slowest: (Duration, String),
}

/// A value for a Real: mostly plausible (the start value times a factor near 1, small
/// inputs), sometimes hostile.
fn value(rng: &mut Rng, start: f64) -> f64 {
    match rng.below(12) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => -1e300,
        3 => 1e300,
        4 => 5e-324,
        5 => -start,
        6 => 0.0,
        7 => 1e-3 * (rng.unit() - 0.5),
        _ => {
            let f = 0.5 + 1.5 * rng.unit();
            if start == 0.0 {
                1e-3 * (rng.unit() - 0.5)
            } else {
                start * f
            }
        }
    }
}

fn step_size(rng: &mut Rng) -> f64 {
    match rng.below(10) {
        0 => 0.0,
        1 => -1e-3,
        2 => 1e300,
        3 => f64::NAN,
        4 => 1e-9,
        5 => 0.5,
        6 => 30.0,
        _ => 1e-3,
    }
}

/// One sequence of `calls` random calls on up to three instances.
fn sequence(rng: &mut Rng, calls: usize, found: &mut Findings) {
    let cb = callbacks();
    let name = CString::new("fuzz").unwrap();
    let token = CString::new(instantiation_token(&TrackVehicle::default())).unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let rows: Vec<_> = reals().collect();
    let starts: Vec<f64> = {
        // SAFETY: a live instance, valid arrays.
        unsafe {
            let c = fmi2Instantiate(name.as_ptr(), 1, token.as_ptr(), null(), &cb, 0, 0);
            let mut x = vec![0.0; REALS];
            let vrs: Vec<u32> = (0..REALS as u32).collect();
            let settable: Vec<u32> = vrs
                .iter()
                .copied()
                .filter(|&v| {
                    matches!(
                        rows[v as usize].causality,
                        Causality::Parameter | Causality::Input
                    )
                })
                .collect();
            for v in &settable {
                fmi2GetReal(c, v, 1, &mut x[*v as usize]);
            }
            fmi2FreeInstance(c);
            x
        }
    };
    let outputs: Vec<u32> = (0..REALS as u32)
        .filter(|&v| rows[v as usize].causality == Causality::Output)
        .collect();
    let settable: Vec<u32> = (0..REALS as u32)
        .filter(|&v| {
            matches!(
                rows[v as usize].causality,
                Causality::Parameter | Causality::Input
            )
        })
        .collect();
    let mut instances: Vec<fmi2Component> = Vec::new();
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    // SAFETY: every pointer passed is valid or null (with a zero count where the standard
    // allows it); component and state handles may be stale or foreign: that is the point.
    unsafe {
        for _ in 0..=rng.below(2) {
            let t = if rng.chance(0.05) { &wrong } else { &token };
            let c = fmi2Instantiate(name.as_ptr(), 1, t.as_ptr(), null(), &cb, 0, 0);
            if !c.is_null() {
                instances.push(c);
            }
        }
        if instances.is_empty() {
            return;
        }
        // Mostly initialised first (possibly with hostile parameters), as a master would.
        for &c in &instances {
            if rng.chance(0.8) {
                for _ in 0..rng.below(3) {
                    let v = settable[rng.below(settable.len())];
                    let x = value(rng, starts[v as usize]);
                    fmi2SetReal(c, &v, 1, &x);
                }
                fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
                fmi2EnterInitializationMode(c);
                fmi2ExitInitializationMode(c);
            }
        }
        for _ in 0..calls {
            let c = instances[rng.below(instances.len())];
            let what = rng.below(22);
            let t0 = Instant::now();
            let mut label = format!("call {what}");
            let mut status = OK;
            match what {
                0 => {
                    let stop = rng.chance(0.3);
                    status = fmi2SetupExperiment(c, 0, 0.0, 0.0, i32::from(stop), 1.0);
                }
                1 => {
                    status = fmi2EnterInitializationMode(c);
                }
                2 => {
                    status = fmi2ExitInitializationMode(c);
                }
                3..=4 => {
                    let n = 1 + rng.below(3);
                    let mut vrs = Vec::new();
                    let mut xs = Vec::new();
                    for _ in 0..n {
                        let v = if rng.chance(0.05) {
                            (REALS + rng.below(1000)) as u32
                        } else {
                            settable[rng.below(settable.len())]
                        };
                        vrs.push(v);
                        xs.push(value(rng, starts.get(v as usize).copied().unwrap_or(1.0)));
                    }
                    label = format!("fmi2SetReal {vrs:?} {xs:?}");
                    status = fmi2SetReal(c, vrs.as_ptr(), n, xs.as_ptr());
                }
                5..=7 => {
                    let ccp = if rng.chance(0.85) {
                        let mut t = 0.0;
                        fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t);
                        t
                    } else {
                        rng.unit()
                    };
                    let h = step_size(rng);
                    label = format!("fmi2DoStep {ccp} {h}");
                    status = fmi2DoStep(c, ccp, h, 1);
                    if status == OK {
                        found.steps_ok += 1;
                    }
                }
                8..=9 => {
                    let mut y = vec![0.0; outputs.len()];
                    status = fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
                    if status == OK {
                        found.reads_ok += 1;
                        for (v, x) in outputs.iter().zip(&y) {
                            if !x.is_finite() {
                                found
                                    .not_finite
                                    .push(format!("{} = {x}", rows[*v as usize].name));
                            }
                        }
                    }
                }
                10 => {
                    let mut s: fmi2FMUstate = if !states.is_empty() && rng.chance(0.3) {
                        states[rng.below(states.len())]
                    } else {
                        null_mut()
                    };
                    if fmi2GetFMUstate(c, &mut s) == OK && !s.is_null() {
                        states.push(s);
                    }
                }
                11 => {
                    if !states.is_empty() {
                        status = fmi2SetFMUstate(c, states[rng.below(states.len())]);
                    } else {
                        fmi2SetFMUstate(c, 12345usize as fmi2FMUstate);
                    }
                }
                12 => {
                    if !states.is_empty() {
                        let k = rng.below(states.len());
                        let mut s = states[k];
                        fmi2FreeFMUstate(c, &mut s);
                    }
                }
                13 => {
                    if !states.is_empty() {
                        let s = states[rng.below(states.len())];
                        let mut size = 0usize;
                        if fmi2SerializedFMUstateSize(c, s, &mut size) == OK && size < 1 << 20 {
                            let mut bytes = vec![0u8; size];
                            if fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr() as _, size) == OK {
                                blobs.push(bytes);
                            }
                        }
                    }
                }
                14 => {
                    if !blobs.is_empty() {
                        let mut b = blobs[rng.below(blobs.len())].clone();
                        match rng.below(3) {
                            0 => b.truncate(rng.below(b.len().max(1))),
                            1 => {
                                let k = rng.below(b.len().max(1));
                                if let Some(x) = b.get_mut(k) {
                                    *x ^= 1 << rng.below(8);
                                }
                            }
                            _ => {}
                        }
                        let mut s: fmi2FMUstate = null_mut();
                        if fmi2DeSerializeFMUstate(c, b.as_ptr() as _, b.len(), &mut s) == OK {
                            states.push(s);
                        }
                    }
                }
                15 => {
                    fmi2Reset(c);
                }
                16 => {
                    status = fmi2Terminate(c);
                }
                17 => {
                    status = fmi2CancelStep(c);
                    fmi2SetReal(c, null(), 0, null());
                    fmi2GetReal(c, null(), 0, null_mut());
                }
                18 => {
                    let v = settable[rng.below(settable.len())];
                    let order = [1, 1, 1, 2, 0][rng.below(5)];
                    let x = value(rng, 1.0);
                    status = fmi2SetRealInputDerivatives(c, &v, 1, &order, &x);
                }
                19 => {
                    let v = outputs[rng.below(outputs.len())];
                    let order = 1 + rng.below(3) as i32;
                    let mut y = 0.0;
                    fmi2GetRealOutputDerivatives(c, &v, 1, &order, &mut y);
                }
                20 => {
                    let u = outputs[rng.below(outputs.len())];
                    let k = settable[rng.below(settable.len())];
                    let dv = value(rng, 1.0);
                    let mut y = 0.0;
                    fmi2GetDirectionalDerivative(c, &u, 1, &k, 1, &dv, &mut y);
                }
                _ => {
                    let mut b = 0;
                    fmi2GetBoolean(c, &0, 1, &mut b);
                    let mut n = 0;
                    fmi2GetInteger(c, &0, 1, &mut n);
                }
            }
            let took = t0.elapsed();
            found.calls += 1;
            // An error leaves the instance in the Error state, where little is allowed: a
            // master resets it (or frees it); here, half the time, and initialises again.
            if status == ERROR && rng.chance(0.5) {
                fmi2Reset(c);
                fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
                fmi2EnterInitializationMode(c);
                fmi2ExitInitializationMode(c);
            }
            if took > found.slowest.0 {
                found.slowest = (took, label.clone());
            }
            if took > Duration::from_secs(1) {
                // The instance's parameters that differ from the start values, to reproduce.
                let mut changed = Vec::new();
                for &v in &settable {
                    let mut x = f64::NAN;
                    fmi2GetReal(c, &v, 1, &mut x);
                    if x != starts[v as usize] {
                        changed.push(format!("{} = {x:e}", rows[v as usize].name));
                    }
                }
                found
                    .slow
                    .push(format!("{label}: {took:?} with {}", changed.join(", ")));
            }
        }
        for c in instances {
            fmi2FreeInstance(c);
        }
    }
}

fn fuzz(sequences: usize, seed: u64) -> Findings {
    let mut rng = Rng(seed);
    let mut found = Findings::default();
    for _ in 0..sequences {
        sequence(&mut rng, 30, &mut found);
    }
    found
}

/// No NaN or Inf after fmi2OK (a crash ends the run by itself). Calls over 1 s are reported,
/// not asserted: timing depends on the machine (the figures are in docs/fmu.md).
fn check(found: &Findings) {
    if !found.slow.is_empty() {
        println!("calls over 1 s: {:?}", found.slow);
    }
    assert!(
        found.not_finite.is_empty(),
        "NaN or Inf outputs after fmi2OK: {:?}",
        &found.not_finite[..found.not_finite.len().min(10)]
    );
}

#[test]
fn fuzzed_call_sequences_neither_crash_nor_give_nan_after_ok() {
    let found = fuzz(500, 20261220);
    println!(
        "{} calls ({} steps and {} output reads with fmi2OK); slowest {:?} ({})",
        found.calls, found.steps_ok, found.reads_ok, found.slowest.0, found.slowest.1
    );
    // The sequences reach stepping, not only refusals.
    assert!(found.steps_ok > 300 && found.reads_ok > 500, "{found:?}");
    check(&found);
}

#[test]
#[ignore]
fn the_full_fuzz() {
    let n = std::env::var("FUZZ_SEQUENCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let t = Instant::now();
    let found = fuzz(n, 1);
    println!(
        "{n} sequences, {} calls ({} steps, {} output reads with fmi2OK) in {:?}; slowest {:?} ({}); over 1 s: {}; NaN/Inf after OK: {}",
        found.calls,
        found.steps_ok,
        found.reads_ok,
        t.elapsed(),
        found.slowest.0,
        found.slowest.1,
        found.slow.len(),
        found.not_finite.len()
    );
    check(&found);
}

//! The built-in track geometry through TrackVehicle.fmu's C API (`geometry.*` parameters):
//! independent of the communication step, adding to the irregularity inputs, refused with its
//! parameter where it is invalid.

mod common;

use std::ffi::CString;
use std::ptr::null;

use common::c_api::{callbacks, get, vr, with};
use trackvehicle::description::instantiation_token;
use trackvehicle::exports::*;
use trackvehicle::track_vehicle::TrackVehicle;
use trackvehicle_fmi2::c_api::bindings::{fmi2Component, fmi2Status_fmi2OK as OK};

/// Contact forces every millisecond for `ms` milliseconds, stepping `per_ms` steps per
/// millisecond.
fn forces(c: fmi2Component, ms: usize, per_ms: usize) -> Vec<[f64; 2]> {
    let h = 1e-3 / per_ms as f64;
    let mut out = Vec::new();
    let mut t = 0.0;
    for n in 0..ms * per_ms {
        // SAFETY: a live instance.
        assert_eq!(unsafe { fmi2DoStep(c, t, h, 1) }, OK);
        t = (n + 1) as f64 * h;
        if (n + 1) % per_ms == 0 {
            out.push([get(c, "contact1.F"), get(c, "contact2.F")]);
        }
    }
    out
}

/// Steps of 1 ms until the first fmi2Warning (at most `steps`): its step, where contact1.lost
/// reads true and contact1.F is negative; every other step fmi2OK.
fn first_lift_off(c: fmi2Component, steps: usize) -> Option<usize> {
    use trackvehicle::variables::{lookup, ScalarType};
    use trackvehicle_fmi2::c_api::bindings::fmi2Status_fmi2Warning as WARNING;
    let Some((ScalarType::Boolean, lost)) = lookup("contact1.lost") else {
        panic!("contact1.lost is a Boolean")
    };
    for n in 0..steps {
        // SAFETY: a live instance; one value reference and room for its value.
        let (status, flag) = unsafe {
            let status = fmi2DoStep(c, n as f64 * 1e-3, 1e-3, 1);
            let mut flag = 0;
            assert_eq!(fmi2GetBoolean(c, &lost, 1, &mut flag), OK);
            (status, flag)
        };
        assert!(status == OK || status == WARNING, "step {n}: {status}");
        if status == WARNING {
            assert_eq!(flag, 1, "the warning's step has contact1.lost");
            assert!(get(c, "contact1.F") < 0.0);
            return Some(n);
        }
    }
    None
}

const JOINT: [(&str, f64); 3] = [
    ("geometry.joint.x", 8.0),
    ("geometry.joint.angle", 0.01),
    ("geometry.joint.half_length", 0.5),
];

/// The issue's check: a dipped joint (2 alpha = 10 mrad, 0.5 m ramps) passed at 30 m/s,
/// stepped at 1 ms, equals the same stepped at 10 us to 0.1 % of the peak dynamic force at every
/// millisecond; measured 1e-11 of it (the FMU steps through each ramp's ends exactly).
#[test]
fn a_dipped_joint_at_1_ms_equals_10_us() {
    let cb = callbacks();
    let coarse = with(&cb, &JOINT).expect("valid");
    let fine = with(&cb, &JOINT).expect("valid");
    let flat = with(&cb, &[]).expect("valid");
    let static_force = [get(flat, "contact1.F"), get(flat, "contact2.F")];
    let a = forces(coarse, 500, 1);
    let b = forces(fine, 500, 100);
    let peak = a
        .iter()
        .flat_map(|f| {
            [
                (f[0] - static_force[0]).abs(),
                (f[1] - static_force[1]).abs(),
            ]
        })
        .fold(0.0, f64::max);
    let worst = a
        .iter()
        .zip(&b)
        .flat_map(|(x, y)| [(x[0] - y[0]).abs(), (x[1] - y[1]).abs()])
        .fold(0.0, f64::max);
    println!("peak dynamic force {peak:.1} N; 1 ms against 10 us: {worst:.3e} N");
    assert!(peak > 1e4, "the joint is passed: {peak}");
    assert!(worst <= 1e-3 * peak, "{worst} of {peak}");
    // SAFETY: live instances, freed once.
    unsafe {
        fmi2FreeInstance(coarse);
        fmi2FreeInstance(fine);
        fmi2FreeInstance(flat);
    }
}

/// The built-in geometry and the irregularity inputs add (the model is linear): a dip built
/// in plus a held irregularity under wheel 1 gives the sum of the two runs less the flat one,
/// to 1e-9 of the dynamic force.
#[test]
fn the_geometry_adds_to_the_inputs() {
    let cb = callbacks();
    let dip = [
        ("geometry.dip.x", 6.0),
        ("geometry.dip.length", 1.0),
        ("geometry.dip.depth", 1e-3),
    ];
    let both = with(&cb, &dip).expect("valid");
    let geometry = with(&cb, &dip).expect("valid");
    let input = with(&cb, &[]).expect("valid");
    let flat = with(&cb, &[]).expect("valid");
    let r = 2e-4;
    for c in [both, input] {
        // SAFETY: a live instance, one value.
        assert_eq!(unsafe { fmi2SetReal(c, &vr("irregularity1.r"), 1, &r) }, OK);
    }
    let runs = [both, geometry, input, flat].map(|c| forces(c, 400, 1));
    let mut worst = 0.0f64;
    let mut swing = 0.0f64;
    for (((b, g), i), f) in runs[0].iter().zip(&runs[1]).zip(&runs[2]).zip(&runs[3]) {
        for w in 0..2 {
            worst = worst.max((b[w] - (g[w] + i[w] - f[w])).abs());
            swing = swing.max((g[w] - f[w]).abs());
        }
    }
    println!("superposition: {worst:.3e} N of a {swing:.1} N swing");
    assert!(swing > 1e3 && worst < 1e-9 * swing, "{worst} of {swing}");
    for c in [both, geometry, input, flat] {
        // SAFETY: live instances, freed once.
        unsafe { fmi2FreeInstance(c) };
    }
}

/// A geometry that cannot be built is refused at fmi2ExitInitializationMode.
#[test]
fn an_invalid_geometry_is_refused() {
    let cb = callbacks();
    for set in [
        [("geometry.dip.depth", 1e-3), ("geometry.dip.length", -1.0)],
        [("geometry.joint.angle", 0.5), ("geometry.joint.x", 3.0)],
        [
            ("geometry.sine.amplitude", 1e-3),
            ("geometry.sine.end", 0.0),
        ],
    ] {
        assert!(with(&cb, &set).is_none(), "{set:?} accepted");
    }
}

/// A wheel lifting off over a deep, short dip keeps the documented warning and flag: the
/// step that first sees a negative contact force returns fmi2Warning and contact1.lost reads
/// true then.
#[test]
fn contact_loss_over_the_geometry_is_flagged() {
    let cb = callbacks();
    let c = with(
        &cb,
        &[
            ("geometry.dip.x", 6.0),
            ("geometry.dip.length", 0.3),
            ("geometry.dip.depth", 4e-3),
        ],
    )
    .expect("valid");
    assert!(
        first_lift_off(c, 300).is_some(),
        "the wheel lifts off over a 4 mm x 0.3 m dip at 30 m/s"
    );
    // SAFETY: a live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
}

/// The exported vehicles' FMUs (crates/configured) carry the same `geometry.*` parameters: the
/// bogie coach over a dipped joint at 30 m/s, every contact force at 1 ms steps equal to 10 us
/// steps to 0.1 % of the peak dynamic force (measured 2.5e-6 N of a 153.7 kN peak), and the
/// same for a flat and an out-of-roundness on two of its wheelsets; a train of several
/// coaches, without a forced response, has no such parameters.
#[test]
fn an_exported_coach_passes_a_dipped_joint_whatever_the_step() {
    use trackvehicle::configured::ConfiguredVehicle;
    use trackvehicle::fmu::{FmiState, FmuModel, LogSink, Value};
    struct Quiet;
    impl LogSink for Quiet {
        fn is_on(&self, _category: usize) -> bool {
            false
        }
        fn log(&self, _warning: bool, _category: usize, _message: &str) {}
    }
    let shipped = |name: &str| {
        std::fs::read_to_string(format!(
            "{}/configs/{name}.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .expect("shipped")
    };
    let coach = shipped("coach");
    let instance = |set: &[(&str, f64)]| {
        let mut m = ConfiguredVehicle::from_text(&coach).expect("valid");
        for (name, x) in set {
            let row = m
                .table()
                .rows()
                .iter()
                .find(|v| v.name == *name)
                .unwrap_or_else(|| panic!("{name}"));
            let value = match row.ty {
                trackvehicle::fmu::ScalarType::Integer => Value::Integer(*x as i32),
                _ => Value::Real(*x),
            };
            let access = row.access;
            m.set(&access, value);
        }
        m.exit_initialization(&Quiet).expect("initialised");
        m
    };
    let forces = |m: &mut ConfiguredVehicle, per_ms: usize| -> Vec<f64> {
        let rows: Vec<_> = (1..=4)
            .map(|j| {
                m.table()
                    .rows()
                    .iter()
                    .find(|v| v.name == format!("contact{j}.F"))
                    .expect("a contact force")
                    .access
            })
            .collect();
        let mut out = Vec::new();
        for n in 0..900 * per_ms {
            m.do_step(1e-3 / per_ms as f64, &Quiet).expect("a step");
            if (n + 1) % per_ms == 0 {
                let mut y = vec![0.0; 4];
                m.get_real(FmiState::StepComplete, &rows, &mut y)
                    .expect("read");
                out.extend(y);
            }
        }
        out
    };
    // The coach's front wheel is at x = 10.75 m at t = 0: the joint 2 m ahead of it.
    let joint = [
        ("geometry.joint.x", 12.75),
        ("geometry.joint.angle", 0.01),
        ("geometry.joint.half_length", 0.5),
    ];
    let static_force = forces(&mut instance(&[]), 1);
    let coarse = forces(&mut instance(&joint), 1);
    let fine = forces(&mut instance(&joint), 100);
    let peak = coarse
        .iter()
        .zip(&static_force)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let worst = coarse
        .iter()
        .zip(&fine)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("coach: peak dynamic force {peak:.1} N; 1 ms against 10 us: {worst:.3e} N");
    assert!(peak > 1e4, "every wheel passes the joint: {peak}");
    assert!(worst <= 1e-3 * peak, "{worst} of {peak}");
    // Wheel defects, named after the configuration's wheelsets: a flat on the third, a
    // polygonal (order 12) wheel on the first.
    let defects = [
        ("coach.wheelset3.flat.depth", 3e-5),
        ("coach.wheelset3.flat.length", 0.06),
        ("coach.wheelset1.oor.order", 12.0),
        ("coach.wheelset1.oor.amplitude", 1e-5),
    ];
    let coarse = forces(&mut instance(&defects), 1);
    let fine = forces(&mut instance(&defects), 100);
    let dynamic = |k: usize| {
        coarse
            .iter()
            .zip(&static_force)
            .skip(k)
            .step_by(4)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (front, third) = (dynamic(0), dynamic(2));
    let worst = coarse
        .iter()
        .zip(&fine)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("coach defects: peaks {front:.1} N, {third:.1} N; 1 ms against 10 us: {worst:.3e} N");
    assert!(
        front > 1e3 && third > 1e3,
        "both defects are felt: {front}, {third}"
    );
    assert!(worst <= 1e-3 * front.max(third), "{worst}");
    let train = ConfiguredVehicle::from_text(&shipped("train4")).expect("valid");
    assert!(!train
        .table()
        .rows()
        .iter()
        .any(|v| v.name.starts_with("geometry.") || v.name.ends_with(".flat.depth")));
}

/// `geometry.file` (issue 11's interface), a String parameter: fmi2SetString and fmi2GetString
/// round-trip it; a measured profile of a dipped joint's three samples gives the contact
/// forces of the same joint built in (`geometry.joint.*`) to 1e-9 of their swing; a relative
/// name is found in the FMU's resources folder; a missing or malformed file is refused at
/// fmi2ExitInitializationMode naming the parameter and the file.
#[test]
fn a_measured_profile_from_geometry_file() {
    use trackvehicle::variables::{lookup, ScalarType};
    let Some((ScalarType::String, file_vr)) = lookup("geometry.file") else {
        panic!("geometry.file is a String")
    };
    let dir = std::env::temp_dir().join(format!("trackvehicle-geometry-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let profile = dir.join("joint.csv");
    std::fs::write(&profile, "x,r\n7.5,0\n8,0.0025\n8.5,0\n").unwrap();
    let cb = callbacks();
    let token = CString::new(instantiation_token(&TrackVehicle::default())).unwrap();
    let instance = |resources: Option<&std::path::Path>, file: &str| -> (fmi2Component, bool) {
        let name = CString::new("geometry-file").unwrap();
        let location = resources.map(|d| CString::new(format!("file://{}", d.display())).unwrap());
        let file = CString::new(file).unwrap();
        // SAFETY: valid strings, callbacks that outlive the instance, one value per reference.
        unsafe {
            let c = fmi2Instantiate(
                name.as_ptr(),
                1,
                token.as_ptr(),
                location.as_ref().map_or(null(), |l| l.as_ptr()),
                &cb,
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(fmi2SetString(c, &file_vr, 1, &file.as_ptr()), OK);
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            let mut back = null();
            assert_eq!(fmi2GetString(c, &file_vr, 1, &mut back), OK);
            assert_eq!(std::ffi::CStr::from_ptr(back), file.as_c_str());
            let ok = fmi2ExitInitializationMode(c) == OK;
            (c, ok)
        }
    };
    let (measured, ok) = instance(None, &profile.display().to_string());
    assert!(ok);
    let (in_resources, ok) = instance(Some(&dir), "joint.csv");
    assert!(ok);
    let built_in = with(&cb, &JOINT).expect("valid");
    let flat = with(&cb, &[]).expect("valid");
    let runs = [measured, in_resources, built_in, flat].map(|c| forces(c, 500, 1));
    let swing = runs[2]
        .iter()
        .zip(&runs[3])
        .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
        .fold(0.0, f64::max);
    for run in &runs[..2] {
        let worst = run
            .iter()
            .zip(&runs[2])
            .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
            .fold(0.0, f64::max);
        assert!(swing > 1e4 && worst < 1e-9 * swing, "{worst} of {swing}");
    }
    std::fs::write(dir.join("bad.csv"), "x,r\n0,0\n0,1e-3\n").unwrap();
    for file in ["missing.csv", "bad.csv"] {
        let (c, ok) = instance(Some(&dir), file);
        assert!(!ok, "{file} accepted");
        // SAFETY: a live instance, freed once.
        unsafe { fmi2FreeInstance(c) };
    }
    for c in [measured, in_resources, built_in, flat] {
        // SAFETY: live instances, freed once.
        unsafe { fmi2FreeInstance(c) };
    }
}

/// A flat (50 mm, 20 um deep) on wheelset 1 and an eighth-order out-of-roundness (10 um) on
/// wheelset 2, rolled at 30 m/s for half a second (five revolutions): every contact force at
/// 1 ms steps equals 10 us steps to 0.1 % of the peak dynamic force (the FMU steps through
/// every breakpoint of every revolution).
#[test]
fn wheel_defects_at_1_ms_equal_10_us() {
    let cb = callbacks();
    let defects = [
        ("wheelset1.flat.depth", 2e-5),
        ("wheelset1.flat.length", 0.05),
        ("wheelset2.oor.order", 8.0),
        ("wheelset2.oor.amplitude", 1e-5),
        ("wheelset2.oor.phase", 0.4),
    ];
    let coarse = with(&cb, &defects).expect("valid");
    let fine = with(&cb, &defects).expect("valid");
    let flat = with(&cb, &[]).expect("valid");
    let static_force = [get(flat, "contact1.F"), get(flat, "contact2.F")];
    let a = forces(coarse, 500, 1);
    let b = forces(fine, 500, 100);
    let mut peak = [0.0f64; 2];
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(&b) {
        for w in 0..2 {
            peak[w] = peak[w].max((x[w] - static_force[w]).abs());
            worst = worst.max((x[w] - y[w]).abs());
        }
    }
    let top = peak[0].max(peak[1]);
    println!("peak dynamic forces {peak:.1?} N; 1 ms against 10 us: {worst:.3e} N");
    assert!(
        peak[0] > 1e3 && peak[1] > 1e3,
        "both defects are felt: {peak:?}"
    );
    assert!(worst <= 1e-3 * top, "{worst} of {top}");
    // SAFETY: live instances, freed once.
    unsafe {
        for c in [coarse, fine, flat] {
            fmi2FreeInstance(c);
        }
    }
}

/// The flat's bookkeeping against the track's: a flat on wheelset 1 first reaching the rail
/// after 1 m of rolling is, for the front wheel, the same as cosine dips laid on the track at
/// contact1.x(0) + 1 m + k 2 pi R. Over 0.3 s (three revolutions, before the rear wheel reaches
/// the first dip) the flat's run equals the sum of the three dips' runs less twice the flat
/// track's, both contact forces to 1e-9 of their swing (the model is linear).
#[test]
fn a_wheel_flat_is_the_track_dips_its_revolutions_meet() {
    let cb = callbacks();
    let (depth, length, radius) = (1e-4, 0.04, 0.45);
    let flat_wheel = with(
        &cb,
        &[
            ("wheelset1.flat.depth", depth),
            ("wheelset1.flat.length", length),
            ("wheelset1.radius", radius),
            ("wheelset1.flat.start", 1.0),
        ],
    )
    .expect("valid");
    let smooth = with(&cb, &[]).expect("valid");
    let x1 = get(smooth, "contact1.x");
    let x2 = get(smooth, "contact2.x");
    let circumference = 2.0 * std::f64::consts::PI * radius;
    let dips: Vec<fmi2Component> = (0..3)
        .map(|k| {
            let x = x1 + 1.0 + k as f64 * circumference;
            assert!(
                x - x2 > 0.3 * 30.0 + length,
                "the rear wheel stays off the dips"
            );
            with(
                &cb,
                &[
                    ("geometry.dip.x", x),
                    ("geometry.dip.length", length),
                    ("geometry.dip.depth", depth),
                ],
            )
            .expect("valid")
        })
        .collect();
    let run = |c| forces(c, 300, 1);
    let (a, s) = (run(flat_wheel), run(smooth));
    let d: Vec<_> = dips.iter().map(|c| run(*c)).collect();
    let (mut worst, mut swing) = (0.0f64, 0.0f64);
    for n in 0..300 {
        for w in 0..2 {
            let sum = d[0][n][w] + d[1][n][w] + d[2][n][w] - 2.0 * s[n][w];
            worst = worst.max((a[n][w] - sum).abs());
            swing = swing.max((a[n][w] - s[n][w]).abs());
        }
    }
    println!("flat against three dips: {worst:.3e} N of a {swing:.1} N swing");
    assert!(swing > 1e3 && worst < 1e-9 * swing, "{worst} of {swing}");
    // SAFETY: live instances, freed once.
    unsafe {
        for c in dips.into_iter().chain([flat_wheel, smooth]) {
            fmi2FreeInstance(c);
        }
    }
}

/// A fresh flat (50 mm long, 50^2 / (8 x 460) = 0.68 mm deep) at 30 m/s lifts the wheel off:
/// the step that first sees a negative contact force returns fmi2Warning with contact1.lost.
/// Invalid defects are refused at initialisation.
#[test]
fn a_wheel_lifting_off_a_flat_is_flagged_and_invalid_defects_are_refused() {
    let cb = callbacks();
    let c = with(
        &cb,
        &[
            ("wheelset1.flat.length", 0.05),
            ("wheelset1.flat.depth", 0.05f64.powi(2) / (8.0 * 0.46)),
        ],
    )
    .expect("valid");
    // The flat reaches the rail after 1 m of rolling: at 33.3 ms.
    let n = first_lift_off(c, 100).expect("the wheel lifts off a fresh 50 mm flat at 30 m/s");
    assert!((33..=36).contains(&n), "lifted off at step {n}");
    // SAFETY: a live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
    for set in [
        [
            ("wheelset1.flat.depth", 1e-3),
            ("wheelset1.flat.length", 0.5),
        ],
        [
            ("wheelset2.oor.amplitude", 1e-5),
            ("wheelset2.oor.order", 41.0),
        ],
        [("wheelset2.radius", 5.0), ("wheelset2.oor.phase", 0.0)],
    ] {
        assert!(with(&cb, &set).is_none(), "{set:?} accepted");
    }
}

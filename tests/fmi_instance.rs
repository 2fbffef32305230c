//! The generic glue with each model, below the C boundary (safe Rust, the public `c_api::instance` of trackvehicle-fmi2): FMU states of
//! TrackVehicle in their byte format; inputs, tunable parameters, Booleans, input and output
//! derivatives and directional derivatives with the companions; the messages that say what is
//! allowed. The exports themselves are tested from Rust (tests/fmi_api.rs) and through fmpy.

use trackvehicle::track_vehicle::{Saved, TrackVehicle};
use trackvehicle_companions::irregularity::TrackIrregularity;
use trackvehicle_companions::skyhook::SkyhookController;
use trackvehicle_fmi2::c_api::instance::{Callbacks, Failure, Instance, Success};
use trackvehicle_fmi2::c_api::snapshot::Snapshot;
use trackvehicle_fmi2::fmu::{FmiState, FmuModel, ScalarType, Value};
use trackvehicle_model::RawModalState;

fn instance<M: FmuModel>() -> Instance<M> {
    Instance::new(
        "test",
        Callbacks {
            logger: None,
            environment: std::ptr::null_mut(),
        },
        false,
        M::instantiate(None).unwrap(),
    )
}

fn running<M: FmuModel>() -> Instance<M> {
    let mut i = instance::<M>();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn vr<M: FmuModel>(name: &str) -> u32 {
    M::instantiate(None)
        .unwrap()
        .table()
        .lookup(name)
        .unwrap()
        .1
}

fn set_reals<M: FmuModel>(i: &mut Instance<M>, values: &[(&str, f64)]) -> Result<Success, Failure> {
    let vrs: Vec<u32> = values.iter().map(|(n, _)| vr::<M>(n)).collect();
    i.set(&vrs, |k| Value::Real(values[k].1))
}

fn get_real<M: FmuModel>(i: &mut Instance<M>, name: &str) -> f64 {
    let mut x = [f64::NAN];
    i.get_real(&[vr::<M>(name)], &mut x).unwrap();
    x[0]
}

fn message(r: Result<Success, Failure>) -> String {
    r.unwrap_err().0
}

/// A TrackVehicle snapshot as the glue stores it: v = 42, initial.z1 = 0.01.
fn track_vehicle_snapshot() -> Snapshot<TrackVehicle> {
    let mut i = instance::<TrackVehicle>();
    set_reals(&mut i, &[("v", 42.0), ("initial.z1", 0.01)]).unwrap();
    let mut s = i.snapshot().unwrap();
    s.state = FmiState::StepComplete;
    s.start_time = 1.5;
    s.stop_time = Some(10.0);
    s.saved = Saved {
        modal: Some(RawModalState {
            time: [0.25, 1e-18],
            q: vec![[1.0, 1e-17, -2.0, 3e-17]; 4],
        }),
        inputs: [1e-3, 0.0, 5.0, 0.0, 0.0, -7.0],
        rates: [0.0, 2e-3, 0.0, 0.0, 1.0, 0.0],
        forced: vec![[0.5, -0.25]; 3],
    };
    s
}

#[test]
fn a_track_vehicle_state_round_trips_exactly_in_its_format() {
    let s = track_vehicle_snapshot();
    let bytes = s.serialize();
    // magic, version 4, then postcard: the token (its length, then its bytes), StepComplete,
    // the parameters (their count, then each as variant 0 = Real and its f64; v is the 21st),
    // ..., and a CRC-32 of everything before it (zlib's).
    assert_eq!(&bytes[..8], b"TVFMUSTA");
    assert_eq!(&bytes[8..12], &4u32.to_le_bytes());
    let token = TrackVehicle::default().token().as_bytes();
    assert_eq!(bytes[12] as usize, token.len());
    let at = 13 + token.len();
    assert_eq!(&bytes[13..at], token);
    assert_eq!(bytes[at], FmiState::StepComplete as u8);
    let v = at + 2 + 9 * 20;
    assert_eq!(bytes[v], 0);
    assert_eq!(&bytes[v + 1..v + 9], &42.0f64.to_le_bytes());
    let n = bytes.len();
    assert_eq!(
        u32::from_le_bytes(bytes[n - 4..].try_into().unwrap()),
        crc32fast::hash(&bytes[..n - 4])
    );
    let back = Snapshot::<TrackVehicle>::deserialize(&bytes, &TrackVehicle::default()).unwrap();
    assert_eq!(back.parameters, s.parameters);
    assert_eq!(back.saved, s.saved);
    assert_eq!((back.start_time, back.stop_time), (1.5, Some(10.0)));
    assert_eq!(back.serialize(), bytes);
    let mut early = track_vehicle_snapshot();
    early.state = FmiState::Instantiated;
    early.saved.modal = None;
    early.saved.forced.clear();
    early.stop_time = None;
    let bytes = early.serialize();
    assert_eq!(
        Snapshot::<TrackVehicle>::deserialize(&bytes, &TrackVehicle::default())
            .unwrap()
            .serialize(),
        bytes
    );
}

/// The bytes with their CRC-32 made right again (a forged but well-formed state).
fn with_checksum(mut body: Vec<u8>) -> Vec<u8> {
    let sum = crc32fast::hash(&body);
    body.extend_from_slice(&sum.to_le_bytes());
    body
}

#[test]
fn bad_track_vehicle_state_bytes_are_refused_with_a_reason() {
    let good = track_vehicle_snapshot();
    let bytes = good.serialize();
    let flip = |i: usize, bit: u8| {
        let mut b = bytes.clone();
        b[i] ^= bit;
        b
    };
    let n = bytes.len();
    let body = &bytes[..n - 4];
    // Forged: well-formed and checksummed, but no instance has them.
    let forged = |change: &dyn Fn(&mut Snapshot<TrackVehicle>)| {
        let mut s = good.clone();
        change(&mut s);
        s.serialize()
    };
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (bytes[..n - 1].to_vec(), "checksum"),
        (bytes[..10].to_vec(), "too few"),
        (
            b"XXXXXXXX".iter().chain(&bytes[8..]).copied().collect(),
            "not a TrackVehicle",
        ),
        (flip(8, 9 ^ 4), "format version 9"),
        (flip(13 + 3, 1), "another model"),
        (flip(n - 20, 0x40), "corrupted"),
        (with_checksum([body, &[0]].concat()), "trailing bytes"),
        (with_checksum(body[..n - 12].to_vec()), "malformed"),
        (
            forged(&|s| s.parameters[0] = Value::Real(f64::NAN)),
            "parameter track.rho is not finite",
        ),
        (
            forged(&|s| s.parameters[0] = Value::Integer(3)),
            "track.rho has the wrong type",
        ),
        (forged(&|s| s.parameters.truncate(5)), "5 parameters"),
        (forged(&|s| s.inputs.push(Value::Real(0.0))), "7 inputs"),
        (forged(&|s| s.start_time = f64::INFINITY), "not finite"),
        (
            forged(&|s| s.saved.modal = None),
            "does not fit the missing",
        ),
        (
            forged(&|s| s.saved.forced[1][0] = f64::NAN),
            "forced-response amplitude",
        ),
        (
            forged(&|s| {
                s.saved.modal.as_mut().unwrap().q[0][2] = f64::NEG_INFINITY;
            }),
            "modal amplitude",
        ),
    ];
    for (bad, why) in cases {
        let e = Snapshot::<TrackVehicle>::deserialize(&bad, &TrackVehicle::default())
            .err()
            .unwrap();
        assert!(
            e.starts_with("fmi2DeSerializeFMUstate: ") && e.contains(why),
            "{why}: {e}"
        );
    }
}

#[test]
fn inputs_and_tunable_parameters_are_settable_while_stepping_and_fixed_ones_are_not() {
    type S = SkyhookController;
    let mut i = running::<S>();
    assert_eq!(i.state, FmiState::StepComplete);
    set_reals(&mut i, &[("carbody.z_dot", 0.1)]).unwrap();
    assert!((get_real(&mut i, "actuator1.F") - 4e3).abs() < 1e-9);
    set_reals(&mut i, &[("c_sky", 2e4)]).unwrap();
    assert!((get_real(&mut i, "actuator1.F") - 2e3).abs() < 1e-9);
    let e = message(set_reals(&mut i, &[("vehicle.l1", 5.0)]));
    assert!(
        e.contains("vehicle.l1 is a fixed parameter") && e.contains("StepComplete"),
        "{e}"
    );
    // All or nothing: the model's own check refuses the second value, the first stays unset.
    let e = message(set_reals(
        &mut i,
        &[("carbody.z_dot", 0.3), ("c_sky", -1.0)],
    ));
    assert!(
        e.starts_with("fmi2SetReal: invalid parameter c_sky = -1"),
        "{e}"
    );
    assert_eq!(get_real(&mut i, "carbody.z_dot"), 0.1);
    let e = message(set_reals(&mut i, &[("actuator2.F", 1.0)]));
    assert!(
        e.contains("is an output, not settable; settable are the parameters and inputs"),
        "{e}"
    );
    let e = message(set_reals(&mut i, &[("carbody.psi_dot", f64::NAN)]));
    assert!(
        e.contains("carbody.psi_dot = NaN; allowed is a finite number [rad/s]"),
        "{e}"
    );
}

#[test]
fn boolean_outputs_are_read_and_unknown_ones_refused_with_the_range() {
    type S = SkyhookController;
    let mut i = running::<S>();
    set_reals(&mut i, &[("F_max", 100.0), ("carbody.z_dot", 0.1)]).unwrap();
    let mut b = [true, true];
    i.get_boolean(&[0, 1], &mut b).unwrap();
    assert_eq!(b, [true, true]);
    let e = message(i.get_boolean(&[2], &mut b[..1]));
    assert_eq!(
        e,
        "fmi2GetBoolean: unknown value reference 2 of type Boolean; the Boolean variables have value references 0 to 1"
    );
    let e = message(i.set(&[0], |_| Value::Boolean(true)));
    assert!(
        e.contains("actuator1.saturated (value reference 0) is an output, not settable"),
        "{e}"
    );
    // TrackVehicle: initial.rail_static, then contact1.lost and contact2.lost (the default
    // release keeps both wheels loaded).
    let mut t = running::<TrackVehicle>();
    let mut c = [true; 3];
    t.get_boolean(&[0, 1, 2], &mut c).unwrap();
    assert_eq!(c, [false, false, false]);
    let e = message(t.get_boolean(&[3], &mut b[..1]));
    assert!(e.contains("unknown value reference 3"), "{e}");
}

#[test]
fn a_companion_state_with_inputs_restores_in_a_fresh_instance() {
    type T = TrackIrregularity;
    let mut a = running::<T>();
    let mut t = 0.0;
    for k in 0..30 {
        set_reals(
            &mut a,
            &[("contact1.x", 18.0 + 0.03 * k as f64), ("contact2.x", 9.0)],
        )
        .unwrap();
        a.do_step(t, 1e-3).unwrap();
        t += 1e-3;
    }
    let bytes = a.snapshot().unwrap().serialize();
    let mut b = instance::<T>();
    let snap = Snapshot::<T>::deserialize(&bytes, b.model()).unwrap();
    assert_eq!(snap.inputs[0], Value::Real(18.0 + 0.03 * 29.0));
    b.restore(&snap).unwrap();
    assert_eq!(b.state, FmiState::StepComplete);
    assert_eq!(b.time().to_bits(), a.time().to_bits());
    let names = ["irregularity1.r", "irregularity1.r_dot", "contact2.x"];
    for n in names {
        assert_eq!(
            get_real(&mut a, n).to_bits(),
            get_real(&mut b, n).to_bits(),
            "{n}"
        );
    }
    assert_eq!(b.snapshot().unwrap().serialize(), bytes);
    // Integer parameters travel too.
    let mut c = instance::<T>();
    c.set(&[vr::<T>("random.seed")], |_| Value::Integer(-7))
        .unwrap();
    let s = Snapshot::<T>::deserialize(&c.snapshot().unwrap().serialize(), c.model()).unwrap();
    let seed = c
        .table()
        .rows()
        .iter()
        .filter(|v| v.causality == trackvehicle_fmi2::fmu::Causality::Parameter)
        .position(|v| v.name == "random.seed")
        .unwrap();
    assert_eq!(s.parameters[seed], Value::Integer(-7));
}

#[test]
fn input_and_output_derivatives_are_checked_by_the_glue() {
    type T = TrackIrregularity;
    let mut i = running::<T>();
    let x1 = vr::<T>("contact1.x");
    let r1 = vr::<T>("irregularity1.r");
    let e = message(i.set_input_derivatives(&[r1], &[1], &[1.0]));
    assert!(
        e.contains("irregularity1.r (value reference 10) is an output, not an input"),
        "{e}"
    );
    let e = message(i.set_input_derivatives(&[x1], &[3], &[1.0]));
    assert!(e.contains("order 3; allowed is 1 or 2"), "{e}");
    let e = message(i.set_input_derivatives(&[x1], &[1], &[f64::INFINITY]));
    assert!(e.contains("allowed is a finite number"), "{e}");
    i.set_input_derivatives(&[x1], &[1], &[30.0]).unwrap();
    let mut d = [0.0];
    let e = message(i.get_output_derivatives(&[r1], &[3], &mut d));
    assert!(
        e.contains("order 3") && e.contains("1 to 2 (maxOutputDerivativeOrder)"),
        "{e}"
    );
    i.get_output_derivatives(&[r1], &[1], &mut d).unwrap();
    // The skyhook takes no input derivatives (its inputs are held over a step), and gives none.
    let mut s = running::<SkyhookController>();
    let e = message(s.set_input_derivatives(&[5], &[1], &[1.0]));
    assert!(
        e.contains("not supported: canInterpolateInputs = false"),
        "{e}"
    );
    let e = message(s.get_output_derivatives(&[9], &[1], &mut d));
    assert!(
        e.contains("not supported: maxOutputDerivativeOrder = 0"),
        "{e}"
    );
    // TrackVehicle's inputs are linear over a step: first derivatives only.
    let mut t = running::<TrackVehicle>();
    let e = message(t.set_input_derivatives(&[0], &[1], &[1.0]));
    assert!(e.contains("track.rho"), "{e}");
    let f = vr::<TrackVehicle>("carbody.F");
    let e = message(t.set_input_derivatives(&[f], &[2], &[1.0]));
    assert!(e.contains("order 2"), "{e}");
}

#[test]
fn directional_derivatives_are_the_models_and_only_of_outputs_by_inputs() {
    type S = SkyhookController;
    let mut s = running::<S>();
    let (f1, zd, l1) = (
        vr::<S>("actuator1.F"),
        vr::<S>("carbody.z_dot"),
        vr::<S>("vehicle.l1"),
    );
    let mut d = [0.0];
    s.directional_derivative(&[f1], &[zd], &[1.0], &mut d)
        .unwrap();
    assert_eq!(d[0], 4e4);
    let e = message(s.directional_derivative(&[f1], &[l1], &[1.0], &mut d));
    assert!(
        e.contains("vehicle.l1 (value reference 0) is a parameter"),
        "{e}"
    );
    let e = message(s.directional_derivative(&[zd], &[zd], &[1.0], &mut d));
    assert!(e.contains("the unknowns are outputs"), "{e}");
    // TrackVehicle: a step of the rail surface under a wheel at first compresses only the
    // contact spring (wheelset and rail cannot move at once), so dF_1/dr_1 is about -s_H.
    let mut t = running::<TrackVehicle>();
    let (f, r) = (
        vr::<TrackVehicle>("contact1.F"),
        vr::<TrackVehicle>("irregularity1.r"),
    );
    t.directional_derivative(&[f], &[r], &[1.0], &mut d)
        .unwrap();
    let s_h = trackvehicle_model::Params::default().contact.s_h;
    assert!((d[0] + s_h).abs() < 0.01 * s_h, "{}", d[0]);
    // Integer value references are checked per type as well.
    assert!(TrackVehicle::default()
        .table()
        .get(ScalarType::Integer, 0)
        .is_some());
}

#[test]
fn every_model_starts_its_log_categories_with_the_glues_three() {
    fn check<M: FmuModel>() {
        let names: Vec<&str> = M::INFO.log_categories.iter().map(|c| c.0).collect();
        assert_eq!(
            names[..3],
            ["logStatusWarning", "logStatusError", "logAll"],
            "{}",
            M::INFO.identifier
        );
    }
    check::<TrackVehicle>();
    check::<TrackIrregularity>();
    check::<SkyhookController>();
}

/// The communication point is held to the instance's time relative to the time, not to the
/// step: a huge step does not widen it (ccp = 0 with h = 1e300 at t = 0.001 was accepted, and
/// ccp = 0.5 with h = 1e9 at t = 0); a step beyond MAX_STEP is refused; the state is untouched.
#[test]
fn the_communication_point_tolerance_does_not_grow_with_the_step() {
    use trackvehicle_fmi2::c_api::instance::MAX_STEP;
    let mut i = running::<TrackVehicle>();
    i.do_step(0.0, 1e-3).unwrap();
    let x = get_real(&mut i, "carbody.z");
    for (point, h) in [(0.0, 1e300), (0.0, 1e3), (0.0005, 1e-3), (0.0011, 1e-3)] {
        let m = message(i.do_step(point, h));
        assert!(
            m.contains("currentCommunicationPoint") || m.contains("communicationStepSize"),
            "{point} {h}: {m}"
        );
    }
    let m = message(i.do_step(0.001, 2.0 * MAX_STEP));
    assert!(
        m.contains("at most") && m.contains("communicationStepSize"),
        "{m}"
    );
    assert_eq!(i.time(), 1e-3);
    assert_eq!(get_real(&mut i, "carbody.z"), x);
    // Within rounding of the time: accepted.
    i.do_step(1e-3 * (1.0 + 1e-13), 1e-3).unwrap();
    let mut j = running::<TrackVehicle>();
    assert!(message(j.do_step(0.5, 1e9)).contains("communicationStepSize"));
    assert!(message(j.do_step(0.5, 1e3)).contains("currentCommunicationPoint"));
    j.do_step(0.0, MAX_STEP).unwrap();
}

/// A step whose response leaves the floating-point range (the unstable vehicle at v = 1000 m/s
/// grows like e^{35 t}) is fmi2Discard: the instance in StepFailed at the time before the step,
/// both parts of the state (free and forced) as they were, the status functions answering, and
/// fmi2SetFMUstate back to an earlier state makes it usable again.
#[test]
fn a_step_that_overflows_is_discarded_and_leaves_the_state_whole() {
    let mut i = instance::<TrackVehicle>();
    set_reals(&mut i, &[("v", 1000.0), ("initial.z1", 0.01)]).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.1).unwrap();
    // The forced part moving too: a dip under the leading wheel.
    set_reals(&mut i, &[("irregularity1.r", 1e-3)]).unwrap();
    i.do_step(0.1, 0.1).unwrap();
    let earlier = i.snapshot().unwrap();
    let names = ["carbody.z", "wheelset1.Z", "contact1.F", "rail.z_probe"];
    let before: Vec<f64> = names.iter().map(|n| get_real(&mut i, n)).collect();
    assert!(matches!(i.do_step(0.2, 30.0), Ok(Success::Discard)));
    assert_eq!(i.state, FmiState::StepFailed);
    assert_eq!(i.time(), 0.2);
    let after: Vec<f64> = names.iter().map(|n| get_real(&mut i, n)).collect();
    assert_eq!(before, after, "the state moved in a discarded step");
    // StepFailed: no further step; values and state functions answer.
    use trackvehicle_fmi2::c_api::state::Func;
    assert!(!Func::DoStep.allowed_in(i.state) && !Func::SetReal.allowed_in(i.state));
    assert!(Func::GetStatus.allowed_in(i.state) && Func::SetFmuState.allowed_in(i.state));
    i.restore(&earlier).unwrap();
    assert_eq!(i.state, FmiState::StepComplete);
    i.do_step(0.2, 1e-3).unwrap();
    assert!(get_real(&mut i, "carbody.z").is_finite());
}

/// The forced part alone can overflow (a growing mode driven by an input while the free
/// response is at rest): refused the same way, before either part moves.
#[test]
fn the_forced_part_has_the_overflow_guard_of_the_free_part() {
    let mut i = instance::<TrackVehicle>();
    set_reals(&mut i, &[("v", 1000.0)]).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    set_reals(&mut i, &[("carbody.F", 1e4)]).unwrap();
    i.do_step(0.0, 0.1).unwrap();
    let z = get_real(&mut i, "carbody.z");
    assert!(matches!(i.do_step(0.1, 30.0), Ok(Success::Discard)));
    assert_eq!(i.state, FmiState::StepFailed);
    assert_eq!(get_real(&mut i, "carbody.z"), z);
}

/// Inputs outside their documented ranges are refused at the set with the name and the range,
/// the state untouched, and the instance goes on with finite outputs (irregularity1.r = 1e300
/// and actuator1.F = 1e308 were accepted, and every later step gave fmi2OK with NaN outputs
/// for good); so are rates beyond theirs, a ramp that would leave the range within a step, and
/// FMU states that carry such values (serialised or not).
#[test]
fn inputs_outside_their_ranges_are_refused_and_leave_the_instance_whole() {
    let mut i = running::<TrackVehicle>();
    i.do_step(0.0, 1e-3).unwrap();
    set_reals(&mut i, &[("irregularity1.r", 1e-3)]).unwrap();
    let good = i.snapshot().unwrap();
    for (name, x, range) in [
        ("irregularity1.r", 1e300, "1e-1 m"),
        ("irregularity2.r", -0.2, "1e-1 m"),
        ("actuator1.F", 1e308, "1e7 N"),
        ("carbody.F", -2e8, "1e8 N"),
        ("carbody.M", 5e9, "1e9 N.m"),
    ] {
        let m = message(set_reals(&mut i, &[(name, x)]));
        assert!(m.contains(name) && m.contains(range), "{m}");
    }
    assert_eq!(get_real(&mut i, "irregularity1.r"), 1e-3);
    assert_eq!(get_real(&mut i, "actuator1.F"), 0.0);
    // Rates: beyond theirs refused; within, a ramp that would leave the range in the step.
    let r1 = vr::<TrackVehicle>("irregularity1.r");
    let m = i.set_input_derivatives(&[r1], &[1], &[2e4]).unwrap_err().0;
    assert!(
        m.contains("rate of irregularity1.r") && m.contains("1e4 m/s"),
        "{m}"
    );
    i.set_input_derivatives(&[r1], &[1], &[1.0]).unwrap();
    let z = get_real(&mut i, "contact1.F");
    let m = message(i.do_step(1e-3, 0.5));
    assert!(m.contains("ramp") && m.contains("irregularity1.r"), "{m}");
    assert_eq!(get_real(&mut i, "contact1.F"), z);
    i.do_step(1e-3, 1e-3).unwrap();
    for name in ["carbody.z", "contact1.F", "wheelset1.Z_ddot", "x"] {
        assert!(get_real(&mut i, name).is_finite(), "{name}");
    }
    // States with an input out of range: refused by fmi2SetFMUstate and by deserialisation.
    let mut bad = good.clone();
    bad.inputs[0] = Value::Real(1.0);
    assert!(message(i.restore(&bad)).contains("irregularity1.r"));
    let mut bad = good.clone();
    bad.saved.rates[2] = 1e20;
    let Err(e) = Snapshot::<TrackVehicle>::deserialize(&bad.serialize(), &TrackVehicle::default())
    else {
        panic!("an out-of-range rate deserialised")
    };
    assert!(
        e.contains("out of range") && e.contains("actuator1.F"),
        "{e}"
    );
    i.restore(&good).unwrap();
    assert_eq!(get_real(&mut i, "irregularity1.r"), 1e-3);
}

/// A parameter set the spectrum cannot be solved for fails initialisation with what to change:
/// the solver's reason and the parameter that, moved towards its default, makes it solvable,
/// with a value that works (track.k ten times the default: the wheelset modes cross the cut).
#[test]
fn an_unsolvable_parameter_set_is_refused_with_what_to_change() {
    let mut i = instance::<TrackVehicle>();
    set_reals(&mut i, &[("track.k", 6e5)]).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    let m = message(i.exit_initialization_mode());
    assert!(
        m.contains("vehicle modes") && m.contains("it solves for track.k up to"),
        "{m}"
    );
}

/// Valid but physically useless parameters initialise with fmi2Warning (contact.sH = 1 N/m: a
/// static contact compression of about 80 km); the defaults initialise with fmi2OK.
#[test]
fn physically_implausible_parameters_warn() {
    let mut i = instance::<TrackVehicle>();
    set_reals(&mut i, &[("contact.sH", 1.0)]).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    assert!(matches!(i.exit_initialization_mode(), Ok(Success::Warning)));
    let mut d = instance::<TrackVehicle>();
    d.setup_experiment(0.0, None).unwrap();
    d.enter_initialization_mode().unwrap();
    assert!(matches!(d.exit_initialization_mode(), Ok(Success::Ok)));
    let p = trackvehicle_model::Params {
        contact: trackvehicle_model::params::Contact {
            s_h: 1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let statics = trackvehicle_model::StaticSolution::new(&p).unwrap();
    let what = statics.implausible(&p);
    assert!(
        what.iter().any(|w| w.contains("contact.sH = 1e0")),
        "{what:?}"
    );
}

/// probe.xi within 10 m of a wheel and sensor.x within 1000 km: beyond, refused at once with
/// the range (probe.xi = -1e300 made a restore re-solve for 6 s, found by the fuzz; at 50 m
/// from the vehicle the forced response's fit takes 2 s and misses its bound).
#[test]
fn probe_and_sensor_positions_have_ranges() {
    for (name, x) in [("probe.xi", -1e300), ("probe.xi", 14.6), ("sensor.x", 2e6)] {
        let mut i = instance::<TrackVehicle>();
        set_reals(&mut i, &[(name, x)]).unwrap();
        i.setup_experiment(0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        // Refused by the range check, which runs before anything is solved.
        let m = message(i.exit_initialization_mode());
        assert!(m.contains(name) && m.contains(" to "), "{m}");
    }
    let mut i = instance::<TrackVehicle>();
    set_reals(&mut i, &[("probe.xi", 14.5), ("sensor.x", -1e6)]).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    assert!(i.exit_initialization_mode().is_ok());
}

/// fmi2GetDirectionalDerivative takes parameters as knowns in Initialization Mode (the initial
/// unknowns depend on them) and refuses them afterwards, saying so; the companions answer with
/// their own derivative (SkyhookController: the law's, exactly).
#[test]
fn parameters_are_knowns_of_directional_derivatives_in_initialization_mode_only() {
    let mut i = instance::<TrackVehicle>();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    let unknowns = [vr::<TrackVehicle>("contact1.F")];
    let mut d = [0.0];
    i.directional_derivative(&unknowns, &[vr::<TrackVehicle>("g")], &[1.0], &mut d)
        .expect("a parameter as known in Initialization Mode");
    // The lever rule: the wheelset and half the carbody (the defaults are symmetric).
    let q = trackvehicle_model::Params::default().vehicle;
    assert!((d[0] - (q.m1 + 0.5 * q.m)).abs() < 1e-8 * d[0], "{}", d[0]);
    i.exit_initialization_mode().unwrap();
    let m =
        message(i.directional_derivative(&unknowns, &[vr::<TrackVehicle>("g")], &[1.0], &mut d));
    assert!(
        m.contains("g (value reference") && m.contains("parameters only in Initialization Mode"),
        "{m}"
    );

    let mut s = instance::<SkyhookController>();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    set_reals(&mut s, &[("carbody.z_dot", 0.1)]).unwrap();
    let mut f = [0.0];
    s.directional_derivative(
        &[vr::<SkyhookController>("actuator1.F")],
        &[vr::<SkyhookController>("c_sky")],
        &[1.0],
        &mut f,
    )
    .expect("a parameter as known");
    assert!((f[0] - 0.1).abs() < 1e-15, "d F / d c_sky = zdot: {}", f[0]);
}

//! The exported FMU's inputs (a configuration of one vehicle): declared dependencies against
//! the model's real structure, the steady state under a held input against the exact transfer
//! at s = 0 (the Green's function, no fit), FMU states that carry the inputs, atomic steps.

use super::tests::{access, set, Quiet};
use super::*;
use num_complex::Complex64 as C64;

fn coach() -> ConfiguredVehicle {
    ConfiguredVehicle::from_text(include_str!("../../../configs/coach.json")).expect("valid")
}

fn read(m: &mut ConfiguredVehicle, state: FmiState, names: &[&str]) -> Vec<f64> {
    let rows: Vec<Access> = names.iter().map(|n| access(m, n)).collect();
    let mut out = vec![0.0; rows.len()];
    m.get_real(state, &rows, &mut out).expect("read");
    out
}

/// The coach has an input per wheel, element and body load, named as documented, and a train
/// of several vehicles none.
#[test]
fn the_coach_has_its_inputs_and_the_train_none() {
    let m = coach();
    let names: Vec<&str> = m
        .table()
        .rows()
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .map(|v| v.name)
        .collect();
    for n in [
        "irregularity1.r",
        "irregularity4.r",
        "coach.secondary1.Fa",
        "coach.primary4.Fa",
        "coach.carbody.F",
        "coach.carbody.M",
        "coach.bogie2.M",
    ] {
        assert!(names.contains(&n), "{n} in {names:?}");
    }
    assert_eq!(names.len(), 4 + 6 + 6);
    let train =
        ConfiguredVehicle::from_text(include_str!("../../../configs/train4.json")).expect("valid");
    assert!(train
        .table()
        .rows()
        .iter()
        .all(|v| v.causality != Causality::Input));
}

/// Every output's declared dependencies on the inputs are exactly the non-zero entries of the
/// fitted model's feed-through (step: D; in Initialization Mode: D_0), for every output and
/// input of the coach.
#[test]
fn declared_input_dependencies_are_the_models_feedthrough() {
    let mut m = coach();
    m.exit_initialization(&Quiet).expect("solved");
    let models = m.solved.as_ref().expect("solved").models.clone();
    let f = models.forced.as_ref().expect("the forced response");
    let def = m.def;
    let mut wrong = Vec::new();
    for v in m.table().rows() {
        let Access::Channel(c) = v.access else {
            continue;
        };
        for (i, (_, name, _)) in def.inputs.iter().enumerate() {
            for (declared, d, what) in [
                (&v.step, &f.realization.d, "step"),
                (&v.initial, &f.realization.d0, "initial"),
            ] {
                let listed = declared.names.contains(&name.as_str());
                if listed != (d[(c, i)] != 0.0) {
                    wrong.push(format!("{what}: {} <- {name}: D = {:e}", v.name, d[(c, i)]));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} wrong: {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(10)]
    );
    // Some of each kind are there (the check above is not vacuous).
    let row = |n: &str| {
        m.table()
            .rows()
            .iter()
            .find(|v| v.name == n)
            .expect(n)
            .step
            .names
    };
    assert!(row("contact1.F").contains(&"irregularity4.r"));
    assert!(row("coach.carbody.z_ddot").contains(&"coach.carbody.F"));
    assert!(row("coach.carbody.z").is_empty());
}

/// An input set in Initialization Mode moves, at t = 0, exactly the outputs whose initial
/// dependencies name it (the release is made with it present: no impulse).
#[test]
fn an_input_set_in_initialization_moves_exactly_its_declared_unknowns() {
    let base = coach();
    let outputs: Vec<&Variable<Access>> = base
        .table()
        .rows()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == ScalarType::Real)
        .collect();
    let names: Vec<&str> = outputs.iter().map(|v| v.name).collect();
    let mut reference = coach();
    let before = read(&mut reference, FmiState::InitializationMode, &names);
    for (_, input, unit) in &base.def.inputs {
        let mut m = coach();
        let size = match *unit {
            "m" => 1e-3,
            "N" => 1e4,
            _ => 1e4,
        };
        set(&mut m, input, size);
        let after = read(&mut m, FmiState::InitializationMode, &names);
        for (k, v) in outputs.iter().enumerate() {
            let declared = v.initial.names.contains(&input.as_str());
            let moved = after[k] != before[k];
            assert_eq!(
                moved, declared,
                "{} by {input}: {} -> {}",
                v.name, before[k], after[k]
            );
        }
    }
}

/// A force held on the carbody from the release: after 30 s every displacement, element force
/// and contact force has settled to the static response H(0) F of the exact model (the train's
/// equations with the Green's function at s = 0, not the fit), within 1e-6 of it.
#[test]
fn a_held_load_settles_to_the_exact_static_response() {
    let mut m = coach();
    let force = 2e4;
    set(&mut m, "coach.carbody.F", force);
    m.exit_initialization(&Quiet).expect("solved");
    let names: Vec<(TrainChannel, String)> = m.def.channels.clone();
    let start: Vec<f64> = {
        let mut r = coach();
        r.exit_initialization(&Quiet).expect("solved");
        r.current_outputs().expect("outputs").to_vec()
    };
    for _ in 0..3000 {
        m.do_step(0.01, &Quiet).expect("step");
    }
    let end = m.current_outputs().expect("outputs").to_vec();
    let train = &m.def.train;
    let input = m
        .def
        .inputs
        .iter()
        .find(|i| i.1 == "coach.carbody.F")
        .expect("input")
        .0;
    let channels: Vec<TrainChannel> = names.iter().map(|c| c.0).collect();
    let h0 = train
        .transfer(&m.setup.params, C64::new(0.0, 0.0), &channels, &[input])
        .expect("exact");
    let mut checked = 0;
    for (c, (ch, name)) in names.iter().enumerate() {
        if !matches!(
            ch,
            TrainChannel::Dof { order: 0, .. }
                | TrainChannel::Element { .. }
                | TrainChannel::ContactF { .. }
                | TrainChannel::ContactRailZ { .. }
        ) {
            continue;
        }
        let want = h0[(c, 0)].re * force;
        let got = end[c] - start[c];
        assert!(
            (got - want).abs() <= 1e-6 * want.abs().max(1e-9),
            "{name}: {got:e} vs {want:e}"
        );
        checked += 1;
    }
    assert!(checked > 20);
}

/// An FMU state taken mid-ramp carries the inputs, their rates and the forced amplitudes:
/// restored, the run goes on to the same bits; a step whose ramp would leave the input's range
/// is refused and leaves the state as it was.
#[test]
fn states_carry_the_inputs_and_a_refused_step_changes_nothing() {
    let mut m = coach();
    m.exit_initialization(&Quiet).expect("solved");
    let r = access(&m, "irregularity2.r");
    m.set_input_derivatives(&[r], &[1], &[0.02]).expect("rate");
    for _ in 0..20 {
        m.do_step(1e-3, &Quiet).expect("step");
    }
    let saved = m.save(FmiState::StepComplete);
    let names = [
        "contact1.F",
        "contact2.F",
        "coach.bogie1.z_ddot",
        "irregularity2.r",
    ];
    let run = |m: &mut ConfiguredVehicle| -> Vec<f64> {
        for _ in 0..30 {
            m.do_step(1e-3, &Quiet).expect("step");
        }
        read(m, FmiState::StepComplete, &names)
    };
    let first = run(&mut m);
    assert!((first[3] - 0.02 * 0.05).abs() < 1e-15, "{}", first[3]);
    m.restore(FmiState::StepComplete, &saved).expect("restored");
    assert_eq!(run(&mut m), first);
    // 0.02 m/s for 10 s would end at 0.2 m, beyond the 0.1 m range.
    let before = read(&mut m, FmiState::StepComplete, &names);
    let e = m.do_step(10.0, &Quiet).expect_err("refused");
    assert!(e.to_string().contains("irregularity2.r"), "{e}");
    assert_eq!(read(&mut m, FmiState::StepComplete, &names), before);
}

/// fmi2GetDirectionalDerivative by inputs: in Initialization Mode the outputs' change per unit
/// input at the release, after it the change at a communication point (each against the
/// outputs read before and after setting the input: the model is linear in its inputs); and
/// by a parameter in Initialization Mode: the coach's contact force per kilogram of carbody,
/// g / 4 (each wheel carries a quarter of it, the coach being statically determinate).
#[test]
fn directional_derivatives_are_the_outputs_change() {
    let mut m = coach();
    let outputs: Vec<Access> = m
        .table()
        .rows()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == ScalarType::Real)
        .map(|v| v.access)
        .collect();
    let input = access(&m, "irregularity2.r");
    let read_all = |m: &mut ConfiguredVehicle, state: FmiState| {
        let mut out = vec![0.0; outputs.len()];
        m.get_real(state, &outputs, &mut out).expect("read");
        out
    };
    for state in [FmiState::InitializationMode, FmiState::StepComplete] {
        if state == FmiState::StepComplete {
            m.exit_initialization(&Quiet).expect("solved");
            for _ in 0..10 {
                m.do_step(1e-3, &Quiet).expect("step");
            }
        }
        let mut dv = vec![0.0; outputs.len()];
        m.directional_derivative(state, &outputs, &[input], &[1.0], &mut dv)
            .expect("derivative");
        let before = read_all(&mut m, state);
        let du = 1e-4;
        m.set(&input, Value::Real(du));
        let after = read_all(&mut m, state);
        m.set(&input, Value::Real(0.0));
        let mut moved = 0;
        for k in 0..outputs.len() {
            let change = (after[k] - before[k]) / du;
            // (The difference of two outputs carries their rounding: a few ulps of the static
            // value, over du.)
            let rounding = 8.0 * f64::EPSILON * before[k].abs() / du;
            assert!(
                (change - dv[k]).abs() <= 1e-6 * change.abs().max(dv[k].abs()) + rounding,
                "{state:?} {}: {change} vs {} (before {}, after {})",
                m.table()
                    .rows()
                    .iter()
                    .find(|v| v.access == outputs[k])
                    .expect("a row")
                    .name,
                dv[k],
                before[k],
                after[k]
            );
            moved += usize::from(dv[k] != 0.0);
        }
        assert!(moved > 5, "{state:?}: {moved}");
    }
    let mut m = coach();
    let mass = access(&m, "coach.carbody.mass");
    let force = access(&m, "contact1.F");
    let mut dv = [0.0];
    m.directional_derivative(
        FmiState::InitializationMode,
        &[force],
        &[mass],
        &[1.0],
        &mut dv,
    )
    .expect("by a parameter");
    let g = m.setup.params.g;
    assert!(
        (dv[0] - g / 4.0).abs() < 1e-6 * g,
        "{} vs {}",
        dv[0],
        g / 4.0
    );
    let e = m
        .directional_derivative(FmiState::StepComplete, &[force], &[mass], &[1.0], &mut dv)
        .expect_err("parameters only in Initialization Mode");
    assert!(e.to_string().contains("after Initialization Mode"), "{e}");
}

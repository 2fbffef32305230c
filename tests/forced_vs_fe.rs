//! The forced response (vehicle on the fitted continuum) against the independent
//! finite-element solver: a cosine dip under the wheels, and the physical release (the rail at
//! rest in its static bowl, the vehicle offset).

use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::{ForcedResponse, Input, INPUTS};
use trackvehicle::model::geometry::{Profile, WheelPath};
use trackvehicle::model::{Channel, InitialOffsets, Params, StaticSolution};
use trackvehicle_reference::fe::{simulate, FeConfig, FeStart, SmoothRail};
use trackvehicle_reference::{cosine_dip, CosineDip, DipMetrics, SignalStats};

/// The forced model stepped at `h` with the inputs given as functions of time (their
/// piecewise-linear interpolants through the step ends), recording every output at each step.
fn run_forced(
    forced: &ForcedResponse,
    start: trackvehicle::model::forced::stepper::ForcedState,
    h: f64,
    steps: usize,
    input: impl Fn(f64) -> [f64; INPUTS],
    channels: &[Channel],
) -> Vec<Vec<f64>> {
    let mut s = start;
    let mut out = Vec::with_capacity(steps + 1);
    let mut inputs = Inputs {
        u: input(0.0),
        ..Inputs::default()
    };
    out.push(
        channels
            .iter()
            .map(|c| forced.model.output(&s, &inputs, c.index()))
            .collect(),
    );
    for n in 0..steps {
        let (a, b) = (input(n as f64 * h), input((n + 1) as f64 * h));
        inputs.u = a;
        for i in 0..INPUTS {
            inputs.u_dot[i] = (b[i] - a[i]) / h;
        }
        forced.model.step(&mut s, &mut inputs, h);
        out.push(
            channels
                .iter()
                .map(|c| forced.model.output(&s, &inputs, c.index()))
                .collect(),
        );
    }
    out
}

/// The converged finite-element reference of docs/validation.md ("Finite-element reference for
/// the cosine dip": h = 5 cm with interior flexibility, dt = 1/24000 s, Richardson; every
/// metric converged to better than 5e-6) against the forced model stepped on the same time
/// grid with the dip's piecewise-linear interpolant: all ten metrics within 2 % (measured
/// 0.017 %); and with the dip built into the model (geometry.rs), within 0.1 % (measured 0.002 %).
#[test]
fn cosine_dip_at_30_m_per_s_matches_the_finite_element_solver() {
    let p = Params::default();
    let dip = CosineDip::reached_after(&p, 0.1, 1e-3, 1.0);
    let (t_end, dt) = (1.0, 1.0 / 24000.0);
    let cfg = FeConfig {
        element_length: 0.05,
        dt,
        t_end,
        interior_flexibility: true,
        richardson: true,
        ..Default::default()
    };
    let fe = cosine_dip(&p, &dip, &cfg).unwrap();
    let forced = ForcedResponse::new(&p, 0.0, false).unwrap();
    let l = p.oriented_lengths();
    let v = p.v;
    let input = |t: f64| {
        let mut u = [0.0; INPUTS];
        u[Input::Irregularity1.index()] = dip.profile(v * t + l[0]).0;
        u[Input::Irregularity2.index()] = dip.profile(v * t + l[1]).0;
        u
    };
    let channels = [
        Channel::Contact1F,
        Channel::Contact2F,
        Channel::CarbodyZDdot,
    ];
    let steps = (t_end / dt).round() as usize;
    let model = run_forced(&forced, forced.model.quiet(), dt, steps, input, &channels);
    assert_eq!(model.len(), fe.series.samples.len());
    let t: Vec<f64> = fe.series.samples.iter().map(|x| x.t).collect();
    let col = |k: usize| -> Vec<f64> { model.iter().map(|r| r[k]).collect() };
    let dynamic_force = [0, 1].map(|i| SignalStats::of(&t, &col(i)));
    let ours = DipMetrics {
        dynamic_force,
        carbody_acceleration: SignalStats::of(&t, &col(2)),
        min_contact_force: [0, 1].map(|i| fe.static_force[i] + dynamic_force[i].min),
    };
    for ((name, want), (_, got)) in fe.metrics.named().iter().zip(ours.named()) {
        let rel = (got - want) / want.abs();
        println!(
            "{name}: finite elements {want:.6e}, forced model {got:.6e} ({:+.3} %)",
            100.0 * rel
        );
        assert!(rel.abs() < 0.02, "{name}: {got} vs {want}");
    }
    // The same dip built into the model (geometry.rs: the cosine itself, stepped exactly
    // through its pieces) instead of its piecewise-linear interpolant through the step ends.
    let path = WheelPath {
        profile: Profile::cosine_dip("dip", dip.x0, dip.length, dip.depth).unwrap(),
        wheel_x: l.to_vec(),
        input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
        v,
        ..Default::default()
    };
    let none: Inputs = Inputs::default();
    let mut s = forced.model.quiet();
    let mut built_in: Vec<Vec<f64>> = Vec::with_capacity(steps + 1);
    for n in 0..=steps {
        let t = n as f64 * dt;
        if n > 0 {
            path.step(&forced.model, &mut s, &none, t - dt, dt).unwrap();
        }
        let u = path.inputs_at(&none, t);
        built_in.push(
            channels
                .iter()
                .map(|c| forced.model.output(&s, &u, c.index()))
                .collect(),
        );
    }
    let col = |k: usize| -> Vec<f64> { built_in.iter().map(|r| r[k]).collect() };
    let dynamic_force = [0, 1].map(|i| SignalStats::of(&t, &col(i)));
    let geometry = DipMetrics {
        dynamic_force,
        carbody_acceleration: SignalStats::of(&t, &col(2)),
        min_contact_force: [0, 1].map(|i| fe.static_force[i] + dynamic_force[i].min),
    };
    for ((name, want), (_, got)) in fe.metrics.named().iter().zip(geometry.named()) {
        let rel = (got - want) / want.abs();
        println!(
            "{name}: finite elements {want:.6e}, built-in dip {got:.6e} ({:+.3} %)",
            100.0 * rel
        );
        // (Measured within 0.002 %: the interpolant's error, 0.017 % above, is gone; the
        // finite elements are converged to 5e-6.)
        assert!(rel.abs() < 1e-3, "{name}: {got} vs {want}");
    }
}

#[test]
fn release_with_the_rail_in_its_static_bowl_matches_the_finite_element_solver() {
    let p = Params::default();
    let st = StaticSolution::new(&p).unwrap();
    let initial = InitialOffsets {
        z1: 0.01,
        z2: 0.005,
        ..Default::default()
    };
    let (t_end, dt) = (0.3, 1e-4);
    let fe_cfg = FeConfig {
        element_length: 0.05,
        dt,
        t_end,
        interior_flexibility: true,
        richardson: true,
        ..Default::default()
    };
    let fe = simulate(&p, &fe_cfg, FeStart::StaticRail { initial }, &SmoothRail).unwrap();
    let forced = ForcedResponse::new(&p, 0.0, false).unwrap();
    let start = forced.release_from_static_bowl(&initial, [0.0; INPUTS]);
    // The start holds the offsets (z_i = z_0 - L_i psi at the carbody points), to the round-off
    // of the projection onto the modes and back (1.9e-15 m of 10 mm with the defaults' fit).
    let none: Inputs = Inputs::default();
    let z1 = forced
        .model
        .output(&start, &none, Channel::CarbodyZ1.index());
    let z2 = forced
        .model
        .output(&start, &none, Channel::CarbodyZ2.index());
    assert!(
        (z1 - initial.z1).abs() < 1e-14 && (z2 - initial.z2).abs() < 1e-14,
        "{z1} {z2}"
    );
    let channels = [Channel::Contact1F, Channel::Contact2F];
    let steps = (t_end / dt).round() as usize;
    let model = run_forced(&forced, start, dt, steps, |_| [0.0; INPUTS], &channels);
    let mut worst: f64 = 0.0;
    let mut amp: f64 = 0.0;
    for (s, m) in fe.samples.iter().zip(&model) {
        for (i, mi) in m.iter().enumerate() {
            let df = s.contact_force[i] - st.contact_force[i];
            worst = worst.max((mi - df).abs());
            amp = amp.max(df.abs());
        }
    }
    println!("release from the static bowl: worst |F_model - F_FE| = {worst:.3} N of {amp:.1} N");
    assert!(worst < 0.01 * amp, "{worst} of {amp}");
}

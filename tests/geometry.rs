//! Track geometry inside the model (crates/model/src/geometry.rs): the forced response stepped
//! exactly through a profile whatever the step, checked against the linear-input stepping
//! that the finite-element comparisons validate (tests/forced_vs_fe.rs), and itself.

use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::{ForcedResponse, Input, INPUTS};
use trackvehicle::model::geometry::{Profile, WheelPath};
use trackvehicle::model::{Channel, Params};

/// One exact step with cubic inputs is the limit of linear-input steps through the cubic's
/// piecewise-linear interpolant: their difference in every modal amplitude falls as the
/// square of the substep (ratio 4 per halving, measured 3.98-4.00; 8.2e-6 of the largest
/// amplitude at 256 substeps of a 5 ms step), and the Richardson extrapolation of the last two
/// linear runs (two levels, from 64, 128 and 256 substeps) is the cubic step to 1e-10 (measured
/// 3.3e-11).
#[test]
fn a_cubic_step_is_the_limit_of_linear_steps() {
    let p = Params::default();
    let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
    let m = &forced.model;
    let h = 5e-3;
    let mut c = [[0.0; 4]; INPUTS];
    c[Input::Irregularity1.index()] = [2e-4, 3e-2, -40.0, 9e3];
    c[Input::Irregularity2.index()] = [-1e-4, 1e-2, 20.0, -2e3];
    c[Input::CarbodyF.index()] = [1e3, -2e5, 1e7, 3e9];
    let cubic = |i: usize, tau: f64| {
        let [a, b, cc, d] = c[i];
        a + tau * (b + tau * (cc + tau * d))
    };
    // A state that is not at rest: 20 ms of a held force first.
    let mut start = m.quiet();
    let mut held: Inputs = Inputs::default();
    held.u[Input::CarbodyF.index()] = 5e3;
    for _ in 0..20 {
        m.step(&mut start, &mut held, 1e-3);
    }
    let mut exact = start.clone();
    m.step_cubic(&mut exact, &c, h).expect("finite");
    let top = (0..exact.modes())
        .map(|k| exact.zeta(k).norm())
        .fold(0.0, f64::max);
    let mut errors = Vec::new();
    let mut runs = Vec::new();
    for n in [32, 64, 128, 256] {
        let mut s = start.clone();
        let dt = h / n as f64;
        let mut inputs: Inputs = Inputs::default();
        for k in 0..n {
            for i in 0..INPUTS {
                let (a, b) = (cubic(i, k as f64 * dt), cubic(i, (k + 1) as f64 * dt));
                inputs.u[i] = a;
                inputs.u_dot[i] = (b - a) / dt;
            }
            m.step(&mut s, &mut inputs, dt);
        }
        let e = (0..s.modes())
            .map(|k| (s.zeta(k) - exact.zeta(k)).norm())
            .fold(0.0, f64::max);
        errors.push(e / top);
        runs.push(s);
    }
    // Two levels of Richardson extrapolation (the error's expansion in even powers of the
    // substep): of 64, 128 and 256 substeps.
    let once = |a: usize, k: usize| (4.0 * runs[a + 1].zeta(k) - runs[a].zeta(k)) / 3.0;
    let rich = (0..exact.modes())
        .map(|k| ((16.0 * once(2, k) - once(1, k)) / 15.0 - exact.zeta(k)).norm())
        .fold(0.0, f64::max)
        / top;
    println!("Richardson of 64, 128 and 256 substeps against the cubic step: {rich:.3e}");
    println!("relative differences at 32 ... 256 substeps: {errors:?}");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (3.8..4.2).contains(&ratio),
            "halving the substep: ratio {ratio}"
        );
    }
    assert!(rich < 1e-9, "{rich}");
}

/// The peak contact force over a dipped joint (2 alpha = 0.02 rad, 0.5 m ramps, 5 mm deep) at
/// 30 m/s stepped at 1 ms equals the same stepped at 10 us at every millisecond: the issue's
/// bar 0.1 % of the peak dynamic force, measured 1e-11 of it.
#[test]
fn a_dipped_joint_is_independent_of_the_step() {
    let p = Params::default();
    let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
    let m = &forced.model;
    let l = p.oriented_lengths();
    let front = l[0].max(l[1]);
    let path = WheelPath {
        profile: Profile::dipped_joint("joint", front + 1.0, 0.02, 0.5).expect("valid"),
        wheel_x: l.to_vec(),
        input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
        v: p.v,
        ..Default::default()
    };
    let none: Inputs = Inputs::default();
    let run = |h: f64, per_ms: usize| -> Vec<[f64; 2]> {
        let mut s = m.quiet();
        let mut out = Vec::new();
        for n in 0..400 * per_ms {
            let t = n as f64 * h;
            path.step(m, &mut s, &none, t, h).expect("finite");
            if (n + 1) % per_ms == 0 {
                let u = path.inputs_at(&none, t + h);
                out.push(
                    [Channel::Contact1F, Channel::Contact2F].map(|c| m.output(&s, &u, c.index())),
                );
            }
        }
        out
    };
    let coarse = run(1e-3, 1);
    let fine = run(1e-5, 100);
    let peak = coarse.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
    let worst = coarse
        .iter()
        .zip(&fine)
        .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
        .fold(0.0, f64::max);
    println!("peak dynamic contact force {peak:.1} N, 1 ms against 10 us: {worst:.3e} N");
    assert!(peak > 1e4, "the joint is felt: {peak}");
    assert!(worst < 1e-3 * peak, "{worst} of {peak}");
    assert!(
        worst < 1e-8 * peak,
        "exact whatever the step: {worst} of {peak}"
    );
}

/// A harmonic input stepped in closed form (`step_harmonic`, the wheels' out-of-roundness)
/// against the cubic step through its Taylor cubics on 2,000 stretches of a 20 ms step
/// (20,000 for the fast harmonic): every modal amplitude to 1e-9 of the largest (measured
/// 2.7e-15 at omega = 40, 1.1e-11 at 600; with 2,000 stretches at 3000, 6.8e-9: 625 times the
/// 600's, the reference's (omega h_s)^4 error), from a state not at rest; and over a long
/// step (2 s) the closed form stays finite and equals twenty steps of 0.1 s.
#[test]
fn a_harmonic_step_is_the_limit_of_cubic_stretches() {
    use num_complex::Complex64 as C64;
    let p = Params::default();
    let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
    let m = &forced.model;
    let mut start = m.quiet();
    let mut held: Inputs = Inputs::default();
    held.u[Input::CarbodyF.index()] = 5e3;
    for _ in 0..20 {
        m.step(&mut start, &mut held, 1e-3);
    }
    let i = Input::Irregularity1.index();
    let (a, phase) = (1e-5, 0.6);
    for omega in [40.0, 600.0, 3000.0] {
        let h = 20e-3;
        // The state's own decay over the step, then the harmonic's drive added.
        let mut exact = start.clone();
        m.step_cubic(&mut exact, &[[0.0; 4]; INPUTS], h)
            .expect("finite");
        m.step_harmonic(&mut exact, i, C64::from_polar(a, phase), omega, h)
            .expect("finite");
        let n = if omega > 1e3 { 20_000 } else { 2000 };
        let hs = h / n as f64;
        let mut stretched = start.clone();
        for k in 0..n {
            let t = k as f64 * hs;
            let x = omega * t + phase;
            let mut c = [[0.0; 4]; INPUTS];
            c[i] = [
                a * x.sin(),
                a * omega * x.cos(),
                -a * omega.powi(2) * x.sin() / 2.0,
                -a * omega.powi(3) * x.cos() / 6.0,
            ];
            m.step_cubic(&mut stretched, &c, hs).expect("finite");
        }
        let top = (0..exact.modes())
            .map(|k| exact.zeta(k).norm())
            .fold(0.0, f64::max);
        let worst = (0..exact.modes())
            .map(|k| (exact.zeta(k) - stretched.zeta(k)).norm())
            .fold(0.0, f64::max);
        println!("omega {omega}: {worst:.3e} of {top:.3e}");
        assert!(worst < 1e-9 * top, "omega {omega}: {worst:e} of {top:e}");
    }
    // A long step: the fast modes' e^{lambda h} underflow, nothing overflows.
    let omega = 600.0;
    let mut long = start.clone();
    m.step_cubic(&mut long, &[[0.0; 4]; INPUTS], 2.0)
        .expect("finite");
    m.step_harmonic(&mut long, i, C64::from_polar(a, phase), omega, 2.0)
        .expect("finite");
    let mut steps = start.clone();
    for k in 0..20 {
        let amp = C64::from_polar(a, phase + omega * 0.1 * k as f64);
        // The rest of the state decays on its own: step it with zero inputs first.
        m.step_cubic(&mut steps, &[[0.0; 4]; INPUTS], 0.1)
            .expect("finite");
        m.step_harmonic(&mut steps, i, amp, omega, 0.1)
            .expect("finite");
    }
    let top = (0..long.modes())
        .map(|k| long.zeta(k).norm())
        .fold(0.0, f64::max);
    let worst = (0..long.modes())
        .map(|k| (long.zeta(k) - steps.zeta(k)).norm())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-9 * top && top.is_finite(),
        "{worst:e} of {top:e}"
    );
}

//! A cosine dip at 30 m/s on the closed form and on the finite-element reference, as dynamic
//! contact forces on the same time grid (tests/fe_layered.rs, examples/fe_layered.rs).

use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::{ForcedResponse, Input};
use trackvehicle::model::geometry::{Profile, WheelPath};
use trackvehicle::model::{Channel, Params};
use trackvehicle_reference::{train_cosine_dip, CosineDip, FeConfig, FeTrain, TrainDipResponse};

/// The dip of the references: 1 mm deep, 1 m long, reached by the leading wheel at 0.1 s.
pub fn dip(p: &Params) -> CosineDip {
    CosineDip::reached_after(p, 0.1, 1e-3, 1.0)
}

/// The closed form's dynamic contact forces [F_1 - c_1, F_2 - c_2] at t_n = n dt, n = 0..=steps:
/// the forced model from its static state, the dip built in (geometry.rs, stepped exactly).
pub fn closed_form(p: &Params, dip: &CosineDip, dt: f64, steps: usize) -> Vec<[f64; 2]> {
    let forced = ForcedResponse::new(p, 0.0, false).unwrap();
    let path = WheelPath {
        profile: Profile::cosine_dip("dip", dip.x0, dip.length, dip.depth).unwrap(),
        wheel_x: p.oriented_lengths().to_vec(),
        input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
        v: p.v,
        ..Default::default()
    };
    let none: Inputs = Inputs::default();
    let mut s = forced.model.quiet();
    (0..=steps)
        .map(|n| {
            let t = n as f64 * dt;
            if n > 0 {
                path.step(&forced.model, &mut s, &none, t - dt, dt).unwrap();
            }
            let u = path.inputs_at(&none, t);
            [Channel::Contact1F, Channel::Contact2F].map(|c| forced.model.output(&s, &u, c.index()))
        })
        .collect()
}

/// The finite element's runs with and without the dip, and the dip's response, their
/// difference in the contact forces (the system is linear, so the difference is the response
/// to the dip whatever the start: on layers and sleepers the start is the state at rest).
pub struct FeDip {
    pub with: TrainDipResponse,
    pub without: TrainDipResponse,
    pub response: Vec<[f64; 2]>,
}

pub fn finite_elements(p: &Params, dip: &CosineDip, cfg: &FeConfig) -> FeDip {
    let train = FeTrain::wagon(p);
    let with = train_cosine_dip(p, &train, dip, cfg).unwrap();
    let flat = CosineDip { depth: 0.0, ..*dip };
    let without = train_cosine_dip(p, &train, &flat, cfg).unwrap();
    let response = with
        .series
        .samples
        .iter()
        .zip(&without.series.samples)
        .map(|(a, b)| [0, 1].map(|i| a.contact_force[i] - b.contact_force[i]))
        .collect();
    FeDip {
        with,
        without,
        response,
    }
}

/// max_n,i |a_i(t_n) - b_i(t_n)| over the swing (max - min) of b_1, and that swing.
pub fn difference_over_swing(a: &[[f64; 2]], b: &[[f64; 2]]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let (lo, hi) = b.iter().fold((f64::MAX, f64::MIN), |(lo, hi), x| {
        (lo.min(x[0]), hi.max(x[0]))
    });
    let diff = a
        .iter()
        .zip(b)
        .flat_map(|(x, y)| (0..2).map(move |i| (x[i] - y[i]).abs()))
        .fold(0.0, f64::max);
    (diff / (hi - lo), hi - lo)
}

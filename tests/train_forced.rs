//! The general vehicle's forced response (crates/model/src/train/forced.rs) against what does
//! not come from it: the wagon's own exact transfer functions (forced/exact.rs, the paper's
//! closed form), the general exact transfer on a grid the fits never saw, and the
//! finite-element solver over a dip.

use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::forced::accuracy::log_grid;
use trackvehicle::model::forced::continuum::FitSettings;
use trackvehicle::model::forced::exact::ExactModel;
use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::{Input, INPUTS};
use trackvehicle::model::train::forced::worst_ratio;
use trackvehicle::model::train::{Train, TrainChannel, TrainForced};
use trackvehicle::model::{Channel, Params};
use trackvehicle_reference::fe::{FeConfig, Irregularity};
use trackvehicle_reference::{train_cosine_dip, CosineDip, FeTrain};

fn config(name: &str) -> TrainConfig {
    let path = format!("{}/configs/{name}.json", env!("CARGO_MANIFEST_DIR"));
    TrainConfig::from_json(&std::fs::read_to_string(&path).expect("a shipped configuration"))
        .expect("valid")
}

fn channel(t: &Train, name: &str) -> TrainChannel {
    t.channels()
        .into_iter()
        .find(|(_, n)| n == name)
        .unwrap_or_else(|| panic!("no channel {name}"))
        .0
}

/// The general exact transfer (the train's equations with the Green's function) for the
/// paper's wagon equals the wagon's own (forced/exact.rs, written from the paper's four
/// equations): every input to every shared output, 0.1 Hz to 2 kHz, within 1e-9 of the
/// largest transfer of the same units in its row or column (measured 6.8e-13).
#[test]
fn the_general_exact_transfer_is_the_wagons() {
    let c = config("wagon");
    let train = Train::new(&c);
    let p = c.wagon_params(&Params::default()).expect("a wagon");
    let inputs = [
        ("irregularity1.r", Input::Irregularity1),
        ("irregularity2.r", Input::Irregularity2),
        ("wagon.suspension1.Fa", Input::Actuator1),
        ("wagon.suspension2.Fa", Input::Actuator2),
        ("wagon.carbody.F", Input::CarbodyF),
        ("wagon.carbody.M", Input::CarbodyM),
    ];
    let all = train.inputs();
    let ours: Vec<_> = inputs
        .iter()
        .map(|(name, _)| all.iter().find(|i| i.1 == *name).expect(name).0)
        .collect();
    let outputs = [
        ("wagon.carbody.z", Channel::CarbodyZ),
        ("wagon.carbody.psi_dot", Channel::CarbodyPsiDot),
        ("wagon.carbody.z_ddot", Channel::CarbodyZDdot),
        ("wagon.wheelset1.Z", Channel::Wheelset1Z),
        ("wagon.wheelset2.Z_ddot", Channel::Wheelset2ZDdot),
        ("wagon.suspension1.F", Channel::Suspension1F),
        ("wagon.suspension2.F", Channel::Suspension2F),
        ("contact1.rail_z", Channel::Contact1RailZ),
        ("contact2.rail_z", Channel::Contact2RailZ),
        ("contact1.F", Channel::Contact1F),
        ("contact2.F", Channel::Contact2F),
    ];
    let channels: Vec<_> = outputs.iter().map(|(n, _)| channel(&train, n)).collect();
    let exact = ExactModel::new(&p, 0.0);
    let two_pi = 2.0 * std::f64::consts::PI;
    let grid = log_grid(0.1, 2000.0, 200);
    let mut paper = Vec::new();
    let mut general = Vec::new();
    for f in &grid {
        let s = C64::new(0.0, two_pi * f);
        let t = exact.transfer(s).expect("the wagon's");
        paper.push(DMatrix::from_fn(outputs.len(), INPUTS, |o, i| {
            t[inputs[i].1.index()].channels[outputs[o].1.index()]
        }));
        general.push(
            train
                .transfer(&p, s, &channels, &ours)
                .expect("the train's"),
        );
    }
    // Each error against the largest transfer of the same units in its row or column (a
    // transfer that nearly vanishes by symmetry, carbody.z <- carbody.M at 1.7e-13 m per N m
    // where carbody.F moves it by 2.2e-6 m per N, is measured against what it sits among).
    let top = DMatrix::from_fn(outputs.len(), INPUTS, |o, i| {
        paper.iter().map(|h| h[(o, i)].norm()).fold(0.0, f64::max)
    });
    let in_units: Vec<&str> = inputs
        .iter()
        .map(|(n, _)| all.iter().find(|i| i.1 == *n).expect("an input").2)
        .collect();
    let out_units: Vec<_> = channels.iter().map(|c| train.channel_unit(*c)).collect();
    let mut worst = (0.0, String::new());
    for o in 0..outputs.len() {
        for i in 0..INPUTS {
            let row = (0..INPUTS)
                .filter(|&k| in_units[k] == in_units[i])
                .map(|k| top[(o, k)])
                .fold(0.0, f64::max);
            let column = (0..outputs.len())
                .filter(|&k| out_units[k] == out_units[o])
                .map(|k| top[(k, i)])
                .fold(0.0, f64::max);
            for (k, (a, b)) in paper.iter().zip(&general).enumerate() {
                let e = (a[(o, i)] - b[(o, i)]).norm() / row.max(column);
                if e > worst.0 {
                    worst = (
                        e,
                        format!("{} <- {} at {} Hz", outputs[o].0, inputs[i].0, grid[k]),
                    );
                }
            }
        }
    }
    println!("worst {:.1e}: {}", worst.0, worst.1);
    assert!(worst.0 < 1e-9, "{worst:?}");
}

/// Each shipped vehicle's fitted forced model against the exact transfers on 400 frequencies
/// the fit and its acceptance check never used (log-spaced, 0.1 Hz to 500 Hz, offset from
/// theirs): every input to every output within the specification's bar (error / allowance at
/// most 1; the allowance of [`worst_ratio`]).
#[test]
fn fitted_vehicles_meet_the_bar_on_a_grid_they_never_saw() {
    let p = Params::default();
    let two_pi = 2.0 * std::f64::consts::PI;
    for name in ["wagon", "coach", "freight"] {
        let train = Train::new(&config(name));
        let f = TrainForced::new(&train, &p, false, &FitSettings::default()).expect(name);
        let grid: Vec<C64> = log_grid(0.1 * 1.013, 500.0, 400)
            .into_iter()
            .map(|f| C64::new(0.0, two_pi * f))
            .collect();
        let exact: Vec<_> = grid
            .iter()
            .map(|s| {
                train
                    .transfer(&p, *s, &f.channels, &f.inputs)
                    .expect("exact")
            })
            .collect();
        let units: Vec<&str> = train.inputs().into_iter().map(|i| i.2).collect();
        let outputs: Vec<_> = f.channels.iter().map(|c| train.channel_unit(*c)).collect();
        let ratio = worst_ratio(&f.model, &grid, &exact, &units, &outputs);
        println!(
            "{name}: {} separations, {} poles, {} states, ratio {ratio:.3} (at construction {:.3})",
            f.etas.len(),
            f.fit.fit.order(),
            f.realization.n,
            f.check_ratio
        );
        assert!(ratio <= 1.0, "{name}: {ratio}");
    }
}

/// The bogie coach over the 1 mm x 1 m cosine dip at 30 m/s, its forced model stepped at the
/// finite element's time step with each wheel's irregularity linear over a step, against the
/// finite-element solver (h = 0.1 m, Richardson, from its own static state): every contact
/// force within 1 % of the largest dynamic swing of the contact forces.
#[test]
fn coach_over_a_dip_matches_the_finite_element_solver() {
    let p = Params::default();
    let train = Train::new(&config("coach"));
    let forced = TrainForced::new(&train, &p, false, &FitSettings::default()).expect("fitted");
    let front = train.wheel_x.iter().copied().fold(f64::MIN, f64::max);
    let dip = CosineDip::reached_by(p.v, front, 0.1, 1e-3, 1.0);
    let (dt, t_end) = (5e-5, 1.0);
    let cfg = FeConfig {
        element_length: 0.1,
        dt,
        t_end,
        margin_behind: 20.0,
        margin_ahead: 20.0,
        interior_flexibility: true,
        richardson: true,
        ..Default::default()
    };
    let fe = train_cosine_dip(&p, &FeTrain::from_train(&train, &p), &dip, &cfg).expect("fe");
    let under = dip.under_train(p.v, &train.wheel_x);
    let m = train.wheels.len();
    let wheel_input: Vec<usize> = (0..m)
        .map(|j| {
            forced
                .inputs
                .iter()
                .position(|i| {
                    *i == trackvehicle::model::train::TrainInput::Irregularity { wheel: j }
                })
                .expect("an irregularity")
        })
        .collect();
    let force_row: Vec<usize> = (0..m)
        .map(|j| {
            forced
                .channels
                .iter()
                .position(|c| *c == TrainChannel::ContactF { wheel: j })
                .expect("a contact")
        })
        .collect();
    let set = |inputs: &mut Inputs<Vec<f64>>, t: f64, h: f64| {
        for (j, &i) in wheel_input.iter().enumerate() {
            let (a, b) = (under.under_wheel(j, t).0, under.under_wheel(j, t + h).0);
            inputs.u[i] = a;
            inputs.u_dot[i] = (b - a) / h;
        }
    };
    let mut s = forced.model.quiet();
    let mut inputs = Inputs::zeros(forced.model.inputs());
    let (mut err, mut swing) = (0.0f64, 0.0f64);
    for (k, sample) in fe.series.samples.iter().enumerate() {
        let t = k as f64 * dt;
        assert!((sample.t - t).abs() < 1e-9, "{} vs {t}", sample.t);
        set(&mut inputs, t, dt);
        for (j, &row) in force_row.iter().enumerate() {
            let ours = forced.model.output(&s, &inputs, row);
            let theirs = sample.contact_force[j] - fe.static_force[j];
            err = err.max((ours - theirs).abs());
            swing = swing.max(theirs.abs());
        }
        forced.model.step(&mut s, &mut inputs, dt);
    }
    println!(
        "coach over the dip: error {err:.1} N of a swing {swing:.1} N ({:.3} %)",
        100.0 * err / swing
    );
    assert!(err < 0.01 * swing, "{err} of {swing}");
}

//! The bogie coach over the 1 mm x 1 m cosine dip at 30 m/s: the general forced model
//! (train/forced.rs: the fitted continuum, stepped exactly with each wheel's irregularity
//! linear over a step) against the finite-element reference from its own static state
//! (docs/vehicles.md). Writes CSV to stdout: time, then each wheel's dynamic contact force from
//! the forced model and from the finite elements.
//!
//! `cargo run --release --example coach_dip > out/coach-dip.csv`

use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::forced::continuum::FitSettings;
use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::train::{Train, TrainChannel, TrainForced, TrainInput};
use trackvehicle::model::Params;
use trackvehicle_reference::fe::{FeConfig, Irregularity};
use trackvehicle_reference::{train_cosine_dip, CosineDip, FeTrain};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/coach.json"))?;
    let train = Train::new(&TrainConfig::from_json(&text)?);
    let p = Params::default();
    let forced = TrainForced::new(&train, &p, false, &FitSettings::default())?;
    let front = train.wheel_x.iter().copied().fold(f64::MIN, f64::max);
    let dip = CosineDip::reached_by(p.v, front, 0.1, 1e-3, 1.0);
    let dt = 5e-5;
    let cfg = FeConfig {
        element_length: 0.1,
        dt,
        t_end: 1.0,
        margin_behind: 20.0,
        margin_ahead: 20.0,
        interior_flexibility: true,
        richardson: true,
        ..Default::default()
    };
    let fe = train_cosine_dip(&p, &FeTrain::from_train(&train, &p), &dip, &cfg)?;
    let under = dip.under_train(p.v, &train.wheel_x);
    let m = train.wheels.len();
    let position = |x: TrainInput| forced.inputs.iter().position(|i| *i == x);
    let wheel_input: Vec<usize> = (0..m)
        .map(|wheel| position(TrainInput::Irregularity { wheel }).expect("an input"))
        .collect();
    let force_row: Vec<usize> = (0..m)
        .map(|wheel| {
            let c = TrainChannel::ContactF { wheel };
            forced
                .channels
                .iter()
                .position(|x| *x == c)
                .expect("a channel")
        })
        .collect();
    let mut header = vec!["time".to_string()];
    for j in 1..=m {
        header.push(format!("closed_F{j}"));
        header.push(format!("fe_F{j}"));
    }
    println!("{}", header.join(","));
    let mut s = forced.model.quiet();
    let mut inputs = Inputs::zeros(forced.model.inputs());
    for (k, sample) in fe.series.samples.iter().enumerate() {
        let t = k as f64 * dt;
        for (j, &i) in wheel_input.iter().enumerate() {
            let (a, b) = (under.under_wheel(j, t).0, under.under_wheel(j, t + dt).0);
            inputs.u[i] = a;
            inputs.u_dot[i] = (b - a) / dt;
        }
        if k % 4 == 0 {
            let mut row = vec![format!("{t:e}")];
            for (j, &o) in force_row.iter().enumerate() {
                row.push(format!("{:e}", forced.model.output(&s, &inputs, o)));
                row.push(format!(
                    "{:e}",
                    sample.contact_force[j] - fe.static_force[j]
                ));
            }
            println!("{}", row.join(","));
        }
        forced.model.step(&mut s, &mut inputs, dt);
    }
    Ok(())
}

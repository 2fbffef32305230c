//! The bogie coach released from offsets of its carbody and first bogie: the closed-form free
//! response of the general vehicle (train/response.rs) against the finite-element reference
//! started from the same state (docs/vehicles.md). Writes CSV to stdout: time, then for the
//! carbody's and bogie1's bounce (from static equilibrium) and the four contact forces the
//! closed form and the finite elements.
//!
//! `cargo run --release --example coach_release > out/coach-release.csv`

use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::train::{Train, TrainChannel, TrainResponse};
use trackvehicle::model::Params;
use trackvehicle_reference::{simulate_train, FeConfig, FeTrain, SmoothRail, TrainStart};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/coach.json"))?;
    let train = Train::new(&TrainConfig::from_json(&text)?);
    let p = Params::default();
    let n = train.dofs.len();
    let dof = |name: &str| train.dofs.iter().position(|d| d == name).expect(name);
    // Carbody 10 mm down, bogie1 pitched 5 mrad, the leading wheelset moving up at 0.1 m/s.
    let mut offsets = vec![0.0; 2 * n];
    offsets[dof("coach.carbody.z")] = 0.01;
    offsets[dof("coach.bogie1.psi")] = 0.005;
    offsets[n + dof("coach.wheelset1.Z")] = -0.1;
    let closed = TrainResponse::new(&train, &p, &offsets)?;
    let channels = closed.channels().to_vec();
    let at = |c: TrainChannel| channels.iter().position(|x| *x == c).expect("a channel");
    let start = closed.state_at(0.0);
    let y0 = closed.outputs(&start);
    let q: Vec<f64> = (0..n)
        .map(|d| y0[at(TrainChannel::Dof { dof: d, order: 0 })])
        .collect();
    let q_dot: Vec<f64> = offsets[n..].to_vec();
    let rail = |xi: f64| closed.rail_field(&start, xi);
    let cfg = FeConfig {
        element_length: 0.1,
        dt: 5e-5,
        t_end: 0.5,
        interior_flexibility: true,
        richardson: true,
        margin_behind: 20.0,
        margin_ahead: 20.0,
        ..FeConfig::default()
    };
    let fe = simulate_train(
        &p,
        &FeTrain::from_train(&train, &p),
        &cfg,
        TrainStart::Given {
            rail: &rail,
            q: &q,
            q_dot: &q_dot,
        },
        &SmoothRail,
    )?;
    let bodies = [dof("coach.carbody.z"), dof("coach.bogie1.z")];
    let mut header = vec!["time".to_string()];
    for name in ["carbody_z", "bogie1_z"] {
        header.push(format!("closed_{name}"));
        header.push(format!("fe_{name}"));
    }
    for j in 1..=train.wheels.len() {
        header.push(format!("closed_F{j}"));
        header.push(format!("fe_F{j}"));
    }
    println!("{}", header.join(","));
    for s in fe.samples.iter().step_by(4) {
        let y = closed.outputs(&closed.state_at(s.t));
        let mut row = vec![format!("{:e}", s.t)];
        for &d in &bodies {
            let st = closed.statics.q[d];
            let z = y[at(TrainChannel::Dof { dof: d, order: 0 })];
            row.push(format!("{:e}", z - st));
            row.push(format!("{:e}", s.q[d] - st));
        }
        for j in 0..train.wheels.len() {
            row.push(format!("{:e}", y[at(TrainChannel::ContactF { wheel: j })]));
            row.push(format!("{:e}", s.contact_force[j]));
        }
        println!("{}", row.join(","));
    }
    Ok(())
}

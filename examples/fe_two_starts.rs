//! The paper's initial-value problem against a physical release, by the finite-element
//! reference started both ways (docs/model.md, docs/validation.md). Writes CSV to stdout:
//! time, the closed form's contact force under wheel 1, and the finite-element contact force
//! with the modal start and with the rail at rest in its static bowl.
//!
//! `cargo run --release --example fe_two_starts > out/two-starts.csv`

use trackvehicle::model::{Channel, FreeResponse, InitialOffsets, Params};
use trackvehicle_reference::{simulate, FeConfig, FeStart, SmoothRail};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = Params::default();
    let initial = InitialOffsets {
        z1: 0.01,
        z2: 0.005,
        ..Default::default()
    };
    let closed = FreeResponse::new(&p, &initial)?;
    let cfg = FeConfig {
        element_length: 0.05625,
        dt: 2.5e-5,
        t_end: 0.25,
        interior_flexibility: true,
        ..FeConfig::default()
    };
    let modal = simulate(&p, &cfg, FeStart::Modal(&closed), &SmoothRail)?;
    let release = simulate(&p, &cfg, FeStart::StaticRail { initial }, &SmoothRail)?;
    println!("time,closed_form_F1,fe_modal_start_F1,fe_static_rail_start_F1");
    for (a, b) in modal.samples.iter().zip(&release.samples).step_by(4) {
        let f = closed
            .outputs(&closed.state_at(a.t))
            .get(Channel::Contact1F);
        println!(
            "{},{},{},{}",
            a.t, f, a.contact_force[0], b.contact_force[0]
        );
    }
    Ok(())
}

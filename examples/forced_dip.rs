//! The cosine dip (1 mm deep, 1 m long, 30 m/s) through the forced model and the
//! finite-element solver, as CSV for docs/img/forced-dip.png (scripts/docs-plots).

use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::{ForcedResponse, Input, INPUTS};
use trackvehicle::model::{Channel, InitialOffsets, Params, StaticSolution};
use trackvehicle_reference::fe::{simulate, FeConfig, FeStart};
use trackvehicle_reference::CosineDip;

fn main() {
    let p = Params::default();
    let st = StaticSolution::new(&p).expect("statics");
    let l = p.oriented_lengths();
    let (t_end, dt) = (0.6, 1e-4);
    let v = p.v;
    let dip = CosineDip::reached_after(&p, 0.1, 1e-3, 1.0);
    let irr = dip.under_wheels(&p);
    let cfg = FeConfig {
        element_length: 0.05,
        dt,
        t_end,
        interior_flexibility: true,
        richardson: true,
        margin_behind: 40.0,
        margin_ahead: 40.0,
        ..Default::default()
    };
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let fe = simulate(&p, &cfg, start, &irr).expect("finite elements");
    let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
    let input = |t: f64| {
        let mut u = [0.0; INPUTS];
        u[Input::Irregularity1.index()] = dip.profile(v * t + l[0]).0;
        u[Input::Irregularity2.index()] = dip.profile(v * t + l[1]).0;
        u
    };
    let mut s = forced.model.quiet();
    let mut inputs = Inputs::default();
    println!("time,fe_F1,model_F1,fe_F2,model_F2,fe_z_ddot,model_z_ddot");
    for (n, sample) in fe.samples.iter().enumerate() {
        if n > 0 {
            let (a, b) = (input((n - 1) as f64 * dt), input(n as f64 * dt));
            inputs.u = a;
            for i in 0..INPUTS {
                inputs.u_dot[i] = (b[i] - a[i]) / dt;
            }
            forced.model.step(&mut s, &mut inputs, dt);
        }
        let m = |c: Channel| forced.model.output(&s, &inputs, c.index());
        println!(
            "{},{},{},{},{},{},{}",
            sample.t,
            sample.contact_force[0],
            st.contact_force[0] + m(Channel::Contact1F),
            sample.contact_force[1],
            st.contact_force[1] + m(Channel::Contact2F),
            sample.carbody_z_ddot,
            m(Channel::CarbodyZDdot)
        );
    }
}

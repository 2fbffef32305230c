//! The P2 force at a dipped joint against the Jenkins formula (docs/track.md, "The P2 force
//! against the Jenkins formula").
//!
//! ```text
//! cargo run --release --example jenkins_p2            # the table
//! cargo run --release --example jenkins_p2 -- csv     # F_1(t) around the joint at 30 m/s
//! ```

#[path = "../tests/common/jenkins.rs"]
mod jenkins;

use trackvehicle::model::foundation::Layers;
use trackvehicle::model::Params;

fn main() {
    let csv = std::env::args().nth(1).is_some_and(|a| a == "csv");
    if csv {
        let mut p = Params::default();
        p.track.layers = Some(Layers::typical_two_layer());
        let run = jenkins::joint_run(&p, 0.01, 3.0);
        println!("t_after_joint,F1_dynamic");
        for (t, f) in run.t.iter().zip(&run.force) {
            println!("{t:.6},{f:.3}");
        }
        return;
    }
    println!("| track | v [m/s] | Kt [N/m] | Mt [kg] | Ct [N s/m] | f_P2 [Hz] | zeta | P1 - P0 [N] | P2 - P0 model [N] | Jenkins [N] | model / Jenkins |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, layers) in [
        ("winkler", None),
        ("two_layer", Some(Layers::typical_two_layer())),
        ("three_layer", Some(Layers::typical_three_layer())),
    ] {
        for v in [10.0, 20.0, 30.0, 40.0, 50.0] {
            let mut p = Params::default();
            p.track.layers = layers;
            p.v = v;
            let eq = jenkins::equivalent_track(&p);
            let run = jenkins::joint_run(&p, 0.01, 3.0);
            let (p1, p2) = run.p1_p2(eq.frequency);
            let formula = eq.p2(0.01, v);
            println!(
                "| {name} | {v} | {:.3e} | {:.0} | {:.3e} | {:.1} | {:.3} | {p1:.0} | {p2:.0} | {formula:.0} | {:.3} |",
                eq.kt, eq.mt, eq.ct, eq.frequency, eq.zeta, p2 / formula
            );
        }
    }
}

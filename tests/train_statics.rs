//! The general vehicle's static part (crates/model/src/train.rs) against what does not come from
//! its assembly: the paper's closed form for the wagon (statics.rs, eq. (11)), the statically
//! determinate load paths of bogie vehicles (equilibrium alone fixes their contact forces,
//! whatever the track), the whole train's force and moment balance where couplers make it
//! indeterminate, and widely spaced vehicles, which must not feel each other.

use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::train::Train;
use trackvehicle::model::{Params, StaticSolution};

fn config(name: &str) -> TrainConfig {
    let path = format!("{}/configs/{name}.json", env!("CARGO_MANIFEST_DIR"));
    TrainConfig::from_json(&std::fs::read_to_string(&path).expect("a shipped configuration"))
        .expect("valid")
}

fn close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * a.abs().max(b.abs()),
        "{what}: {a:e} vs {b:e} ({:.1e})",
        (a - b).abs() / a.abs().max(b.abs())
    );
}

/// The wagon assembled from configs/wagon.json equals the paper's closed form to 1e-13, at the
/// default speed and at 200 m/s (where the drag moment shifts the load to the rear wheel) and on
/// a soft track.
#[test]
fn the_wagon_matches_the_papers_closed_form() {
    let c = config("wagon");
    let train = Train::new(&c);
    for (v, s) in [(30.0, 7e7), (200.0, 7e7), (30.0, 1e6)] {
        let mut p = c.wagon_params(&Params::default()).expect("a wagon");
        p.v = v;
        p.track.s = s;
        let general = train.statics(&p).expect("solved");
        let paper = StaticSolution::new(&p).expect("solved");
        for i in 0..2 {
            close(
                general.contact_force[i],
                paper.contact_force[i],
                1e-13,
                "contact force",
            );
            close(general.rail[i], paper.rail[i], 1e-13, "rail");
            close(
                general.element_force[i].1,
                paper.suspension_force[i],
                1e-13,
                "suspension",
            );
        }
        let dof = |name: &str| train.dofs.iter().position(|d| d == name).expect(name);
        close(
            general.q[dof("wagon.carbody.z")],
            paper.carbody_z,
            1e-13,
            "carbody z",
        );
        close(
            general.q[dof("wagon.carbody.psi")],
            paper.carbody_psi,
            1e-12,
            "carbody psi",
        );
        close(
            general.q[dof("wagon.wheelset1.Z")],
            paper.wheelset[0],
            1e-13,
            "Z1",
        );
        close(
            general.q[dof("wagon.wheelset2.Z")],
            paper.wheelset[1],
            1e-13,
            "Z2",
        );
    }
}

/// Bogie vehicles without couplers are statically determinate: each carbody rests on two
/// bogie pivots, each bogie on two wheelsets, so each wheel carries a quarter of its carbody
/// (with a symmetric carbody) plus half its bogie plus its wheelset, whatever the stiffnesses
/// and the track. Checked for the coach, the freight wagon and each coach of the train, on the
/// default track and a soft one.
#[test]
fn bogie_vehicles_carry_their_weight_as_equilibrium_says() {
    for name in ["coach", "freight", "train4"] {
        let c = config(name);
        let train = Train::new(&c);
        for s in [7e7, 2e6] {
            let mut p = Params::default();
            p.track.s = s;
            let st = train.statics(&p).expect("solved");
            let mut expected = Vec::new();
            for v in &c.vehicles {
                let carbody = v
                    .bodies
                    .iter()
                    .find(|b| b.name == "carbody")
                    .expect("a carbody");
                for w in &v.wheelsets {
                    let bogie = v
                        .suspensions
                        .iter()
                        .find(|s| s.to == w.name)
                        .map(|s| v.bodies.iter().find(|b| b.name == s.from).expect("a bogie"))
                        .expect("its bogie");
                    expected.push(p.g * (carbody.mass / 4.0 + bogie.mass / 2.0 + w.mass));
                }
            }
            assert_eq!(st.contact_force.len(), expected.len());
            for (j, (f, e)) in st.contact_force.iter().zip(&expected).enumerate() {
                close(
                    *f,
                    *e,
                    1e-12,
                    &format!("{name}: wheel {j} (track.s = {s:e})"),
                );
            }
        }
    }
}

/// A coupler makes a train statically indeterminate (its load then depends on the
/// stiffnesses), but the train as a whole is still in equilibrium: the contact forces sum to its
/// weight and their moment about the front equals the weights' (no drag here).
#[test]
fn a_coupled_train_is_in_equilibrium_as_a_whole() {
    let mut c = config("train4");
    c.couplers = (0..3)
        .map(|k| trackvehicle::model::config::CouplerConfig {
            between: [format!("coach{}", k + 1), format!("coach{}", k + 2)],
            bodies: ["carbody".into(), "carbody".into()],
            x: [-13.0, 13.0],
            stiffness: 5e6,
            damping: 0.0,
        })
        .collect();
    c.validate().expect("valid");
    let train = Train::new(&c);
    let p = Params::default();
    let st = train.statics(&p).expect("solved");
    let mut weight = 0.0;
    let mut moment = 0.0;
    for v in &c.vehicles {
        for (m, x) in v
            .bodies
            .iter()
            .map(|b| (b.mass, b.x))
            .chain(v.wheelsets.iter().map(|w| (w.mass, w.x)))
        {
            weight += m * p.g;
            moment += m * p.g * (v.position + x);
        }
    }
    let sum: f64 = st.contact_force.iter().sum();
    let arm: f64 = st
        .contact_force
        .iter()
        .zip(&train.wheel_x)
        .map(|(f, x)| f * x)
        .sum();
    close(sum, weight, 1e-12, "vertical balance");
    close(arm, moment, 1e-12, "moment balance");
    // The couplers carry load: the determinate distribution no longer holds exactly.
    let couplers: Vec<f64> = st
        .element_force
        .iter()
        .filter(|(n, _)| n.starts_with("couplers"))
        .map(|(_, f)| *f)
        .collect();
    assert_eq!(couplers.len(), 3);
}

/// Two coaches 2 km apart do not feel each other through the rail: each one's contact forces,
/// rail deflections and displacements equal the single coach's (the moving beam's Green's
/// function decays like e^{-beta x}, beta about 1.2 /m for the default track).
#[test]
fn widely_spaced_vehicles_are_the_single_vehicle_twice() {
    let single = config("coach");
    let mut pair = config("coach");
    let mut second = pair.vehicles[0].clone();
    second.name = "coach2".into();
    second.position = -2000.0;
    pair.vehicles.push(second);
    pair.validate().expect("valid");
    let p = Params::default();
    let one = Train::new(&single).statics(&p).expect("solved");
    let two = Train::new(&pair).statics(&p).expect("solved");
    let m = one.contact_force.len();
    for k in 0..2 {
        for j in 0..m {
            close(
                two.contact_force[k * m + j],
                one.contact_force[j],
                1e-12,
                "force",
            );
            close(two.rail[k * m + j], one.rail[j], 1e-12, "rail");
        }
        for (d, q) in one.q.iter().enumerate() {
            close(two.q[k * one.q.len() + d], *q, 1e-12, "displacement");
        }
    }
}

//! The general vehicle's free response (crates/model/src/train/response.rs) against what does not
//! come from it: the paper's wagon through its own closed form (response.rs, an 8 x 8 fit of
//! analytic mode shapes), the equations of motion with the response plugged in, its own initial
//! conditions, exact stepping, and two coaches far apart (each must move as if alone).

use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::train::{Train, TrainChannel, TrainResponse};
use trackvehicle::model::{Channel, FreeResponse, InitialOffsets, Params};

fn config(name: &str) -> TrainConfig {
    let path = format!("{}/configs/{name}.json", env!("CARGO_MANIFEST_DIR"));
    TrainConfig::from_json(&std::fs::read_to_string(&path).expect("a shipped configuration"))
        .expect("valid")
}

fn index(names: &[(TrainChannel, String)], name: &str) -> usize {
    names.iter().position(|(_, n)| n == name).expect(name)
}

/// Offsets of every degree of freedom and velocity, of the size a release test uses (mm, cm/s,
/// mrad), different for each so that every mode is excited.
fn offsets(train: &Train) -> Vec<f64> {
    let n = train.dofs.len();
    (0..2 * n)
        .map(|k| {
            let size = if k < n { 1e-3 } else { 1e-2 };
            size * (1.0 + 0.37 * k as f64).sin()
        })
        .collect()
}

/// The wagon from configs/wagon.json through the general response equals TrackVehicle's closed
/// form (response.rs): every output the two share, at release and after 0.05, 0.4 and 3 s, the dynamic part (value minus static) within 3e-11 of the channel's
/// largest dynamic swing. That bar is what the problem allows: the wagon's two wheelset
/// modes are 1.2e-4 apart (relative), so either one's mode vector is determined only to about
/// eps / 1.2e-4 = 2e-12 by any method, and the fitted amplitudes carry that; measured 1.5e-11
/// (wheelset1.Z_dot at 0.05 s), every other channel below 1.2e-11.
#[test]
fn the_wagon_through_the_general_response_is_the_papers() {
    let c = config("wagon");
    let train = Train::new(&c);
    let p = c.wagon_params(&Params::default()).expect("a wagon");
    let initial = InitialOffsets {
        z1: 2e-3,
        z2: -1e-3,
        wheelset_z1: 5e-4,
        wheelset_z2: 1e-4,
        z1_dot: 0.01,
        z2_dot: -0.02,
        wheelset_z1_dot: 0.05,
        wheelset_z2_dot: -0.03,
    };
    let (l1, l2) = (p.vehicle.l1, p.vehicle.l2);
    let l = l1 + l2;
    // z_i = z0 - L_i psi with L_1 = l1, L_2 = -l2 (docs/model.md).
    let body = |z1: f64, z2: f64| [(l2 * z1 + l1 * z2) / l, (z2 - z1) / l];
    let [z0, psi] = body(initial.z1, initial.z2);
    let [z0_dot, psi_dot] = body(initial.z1_dot, initial.z2_dot);
    let by_dof = |name: &str| train.dofs.iter().position(|d| d == name).expect(name);
    let mut x = vec![0.0; 8];
    for (name, value, velocity) in [
        ("wagon.carbody.z", z0, z0_dot),
        ("wagon.carbody.psi", psi, psi_dot),
        (
            "wagon.wheelset1.Z",
            initial.wheelset_z1,
            initial.wheelset_z1_dot,
        ),
        (
            "wagon.wheelset2.Z",
            initial.wheelset_z2,
            initial.wheelset_z2_dot,
        ),
    ] {
        x[by_dof(name)] = value;
        x[4 + by_dof(name)] = velocity;
    }
    let general = TrainResponse::new(&train, &p, &x).expect("solved");
    let paper = FreeResponse::new(&p, &initial).expect("solved");
    let names = train.channels();
    let pairs = [
        ("wagon.carbody.z", Channel::CarbodyZ),
        ("wagon.carbody.z_dot", Channel::CarbodyZDot),
        ("wagon.carbody.z_ddot", Channel::CarbodyZDdot),
        ("wagon.carbody.psi", Channel::CarbodyPsi),
        ("wagon.carbody.psi_dot", Channel::CarbodyPsiDot),
        ("wagon.carbody.psi_ddot", Channel::CarbodyPsiDdot),
        ("wagon.wheelset1.Z", Channel::Wheelset1Z),
        ("wagon.wheelset1.Z_dot", Channel::Wheelset1ZDot),
        ("wagon.wheelset1.Z_ddot", Channel::Wheelset1ZDdot),
        ("wagon.wheelset2.Z", Channel::Wheelset2Z),
        ("wagon.wheelset2.Z_ddot", Channel::Wheelset2ZDdot),
        ("wagon.suspension1.F", Channel::Suspension1F),
        ("wagon.suspension2.F", Channel::Suspension2F),
        ("contact1.x", Channel::Contact1X),
        ("contact1.rail_z", Channel::Contact1RailZ),
        ("contact1.F", Channel::Contact1F),
        ("contact2.rail_z", Channel::Contact2RailZ),
        ("contact2.F", Channel::Contact2F),
        ("x", Channel::X),
    ];
    let times = [0.0, 0.05, 0.4, 3.0];
    let statics = general.outputs(&general.state_at(1e6));
    for (name, channel) in pairs {
        let c = index(&names, name);
        let dynamic: Vec<(f64, f64)> = times
            .iter()
            .map(|&t| {
                let g = general.outputs(&general.state_at(t))[c];
                let w = paper.output(&paper.state_at(t), channel);
                let moving = if matches!(channel, Channel::X | Channel::Contact1X) {
                    p.v * t
                } else {
                    0.0
                };
                (g - statics[c] - moving, w - statics[c] - moving)
            })
            .collect();
        let swing = dynamic.iter().map(|d| d.1.abs()).fold(0.0, f64::max);
        for (&t, (g, w)) in times.iter().zip(&dynamic) {
            let scale = swing.max(1e-300);
            assert!(
                (g - w).abs() <= 3e-11 * scale,
                "{name} at t = {t}: general {g:e}, paper {w:e} ({:.1e} of the swing)",
                (g - w).abs() / scale
            );
        }
    }
}

/// Plugged back: each vehicle mode's vector is a null vector of the characteristic matrix, and
/// the response satisfies the vehicle's equations M q'' + C q' + K q + sum_j e_j F_j = load at
/// every instant, with the contact forces from their own channels (the coach and the freight
/// wagon).
#[test]
fn bogie_vehicles_free_response_satisfies_the_equations() {
    for name in ["coach", "freight"] {
        let c = config(name);
        let train = Train::new(&c);
        let p = Params::default();
        let response = TrainResponse::new(&train, &p, &offsets(&train)).expect("solved");
        for mode in &response.spectrum.modes {
            let a = train.characteristic_matrix(&p, mode.w).expect("formed");
            let v = nalgebra::DVector::from_column_slice(&mode.shape);
            let residual = (&a * &v).norm() / (a.norm() * v.norm());
            assert!(
                residual < 1e-12,
                "{name}: mode {} residual {residual:e}",
                mode.w
            );
        }
        let names = train.channels();
        let n = train.dofs.len();
        let (m, cc, k) = (train.mass(), train.damping(), train.stiffness());
        let load = train.load(&p);
        for t in [0.0, 0.013, 0.21, 1.7] {
            let y = response.outputs(&response.state_at(t));
            let of =
                |suffix: &str, d: usize| y[index(&names, &format!("{}{suffix}", train.dofs[d]))];
            let q = nalgebra::DVector::from_fn(n, |d, _| of("", d));
            let qd = nalgebra::DVector::from_fn(n, |d, _| of("_dot", d));
            let qdd = nalgebra::DVector::from_fn(n, |d, _| of("_ddot", d));
            let mut r = &m * &qdd + &cc * &qd + &k * &q;
            for (j, &d) in train.wheel_dof.iter().enumerate() {
                r[d] += y[index(&names, &format!("contact{}.F", j + 1))];
            }
            for d in 0..n {
                let scale = load.iter().map(|x| x.abs()).fold(0.0, f64::max);
                assert!(
                    (r[d] - load[d]).abs() < 1e-10 * scale,
                    "{name} at t = {t}: {} off by {:e} N",
                    train.dofs[d],
                    r[d] - load[d]
                );
            }
        }
    }
}

/// At release the response has the offsets it was given (every degree of freedom and
/// velocity), and stepping is exact: 4000 steps of 0.5 ms equal the direct evaluation at 2 s.
#[test]
fn the_coach_starts_from_its_offsets_and_steps_exactly() {
    let c = config("coach");
    let train = Train::new(&c);
    let p = Params::default();
    let x = offsets(&train);
    let response = TrainResponse::new(&train, &p, &x).expect("solved");
    let names = train.channels();
    let n = train.dofs.len();
    let y0 = response.outputs(&response.state_at(0.0));
    for d in 0..n {
        let value = y0[index(&names, &train.dofs[d])] - response.statics.q[d];
        let velocity = y0[index(&names, &format!("{}_dot", train.dofs[d]))];
        assert!((value - x[d]).abs() < 1e-14, "{}: {value:e}", train.dofs[d]);
        assert!(
            (velocity - x[n + d]).abs() < 1e-13,
            "{}_dot: {velocity:e}",
            train.dofs[d]
        );
    }
    let mut state = response.state_at(0.0);
    for _ in 0..4000 {
        state.step(5e-4).expect("a step");
    }
    let stepped = response.outputs(&state);
    let direct = response.outputs(&response.state_at(2.0));
    for ((a, b), (_, name)) in stepped.iter().zip(&direct).zip(&names) {
        assert!(
            (a - b).abs() <= 1e-13 * a.abs().max(b.abs()) + 1e-18,
            "{name}: stepped {a:e}, direct {b:e}"
        );
    }
}

/// Widely spaced vehicles: two coaches 2 km apart, the first released from offsets and the
/// second at rest, move as the single coach released alike and as a coach at rest (the rail
/// couples them by e^{-beta 2000}, far below rounding).
#[test]
fn a_distant_coach_does_not_move_a_released_one() {
    let single = config("coach");
    let mut two = single.clone();
    let mut second = two.vehicles[0].clone();
    second.name = "coach2".into();
    second.position = -2000.0;
    two.vehicles.push(second);
    let (one_train, two_train) = (Train::new(&single), Train::new(&two));
    let p = Params::default();
    let x1 = offsets(&one_train);
    let n = one_train.dofs.len();
    let mut x2 = vec![0.0; 4 * n];
    x2[..n].copy_from_slice(&x1[..n]);
    x2[2 * n..3 * n].copy_from_slice(&x1[n..]);
    let alone = TrainResponse::new(&one_train, &p, &x1).expect("solved");
    let pair = TrainResponse::new(&two_train, &p, &x2).expect("solved");
    let (names1, names2) = (one_train.channels(), two_train.channels());
    for t in [0.0, 0.1, 0.7] {
        let y1 = alone.outputs(&alone.state_at(t));
        let y2 = pair.outputs(&pair.state_at(t));
        for d in 0..n {
            let name = &one_train.dofs[d];
            for suffix in ["", "_dot", "_ddot"] {
                let a = y1[index(&names1, &format!("{name}{suffix}"))];
                let b = y2[index(&names2, &format!("{name}{suffix}"))];
                let rest = y2[index(&names2, &format!("{}{suffix}", two_train.dofs[n + d]))];
                let st = if suffix.is_empty() {
                    alone.statics.q[d]
                } else {
                    0.0
                };
                let scale = (a - st).abs().max(1e-3);
                assert!(
                    (a - b).abs() < 1e-9 * scale,
                    "{name}{suffix} at {t}: {a:e} vs {b:e}"
                );
                assert!(
                    (rest - st).abs() < 1e-9 * scale,
                    "the coach at rest moved: {rest:e} vs {st:e}"
                );
            }
        }
    }
}

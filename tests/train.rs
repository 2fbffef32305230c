//! The general vehicle (crates/model/src/train.rs) against what does not come from its
//! assembly. Static part: the paper's closed form for the wagon (statics.rs, eq. (11)), the
//! statically determinate load paths of bogie vehicles (equilibrium alone fixes their contact
//! forces, whatever the track), the whole train's force and moment balance where couplers make
//! it indeterminate, and widely spaced vehicles, which must not feel each other. Rigid-track
//! modes: the paper's wagon matrices (system.rs), a two-mass chain by hand, every mode plugged
//! back into its equation, independent shapes for repeated roots.

use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::train::Train;
use trackvehicle::model::{ModeKind, Params, StaticSolution};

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
    // Each coupler is an element of the assembly, its force reported.
    let couplers: Vec<f64> = st
        .element_force
        .iter()
        .filter(|(n, _)| n.starts_with("coupler"))
        .map(|(_, f)| *f)
        .collect();
    assert_eq!(couplers.len(), 3);
    assert!(couplers.iter().all(|f| f.is_finite()));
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

/// The wagon's rigid-track modes from the general assembly equal those of the paper's wagon
/// matrices (system.rs, assembled by hand for the paper's four degrees of freedom).
#[test]
fn the_wagons_rigid_track_modes_are_the_papers() {
    let c = config("wagon");
    let p = c.wagon_params(&Params::default()).expect("a wagon");
    let general = Train::new(&c).rigid_track_modes();
    let mut paper: Vec<_> = trackvehicle::model::system::System::new(&p)
        .rigid_track_eigenvalues()
        .into_iter()
        .filter(|w| w.im >= 0.0)
        .collect();
    paper.sort_by(|a, b| a.im.total_cmp(&b.im).then(b.re.total_cmp(&a.re)));
    assert_eq!(general.len(), paper.len());
    for (g, w) in general.iter().zip(&paper) {
        assert!((g.w - w).norm() <= 1e-10 * w.norm(), "{} vs {w}", g.w);
    }
    // Bounce and pitch of the carbody first (about 1 Hz), the wheelsets' on their contact last.
    assert!(general[0].dominant == "wagon.carbody" && general[1].dominant == "wagon.carbody");
    assert!(general[3].dominant.starts_with("wagon.wheelset"));
}

/// A body on a wheelset on its contact, undamped: the two frequencies of the two-mass chain,
/// m1 m2 w^4 - (m1 (s + s_H) + m2 s) w^2 + s s_H = 0, worked out by hand.
#[test]
fn a_two_mass_chain_has_its_textbook_frequencies() {
    let text = r#"{"name": "chain", "contact": {"sH": 2.0e8, "kH": 0},
      "vehicles": [{"name": "v", "bodies": [{"name": "body", "mass": 5000}],
        "wheelsets": [{"name": "w", "mass": 800, "x": 0}],
        "suspensions": [{"name": "s", "from": "body", "to": "w", "x": 0, "stiffness": 4e5}]}]}"#;
    let modes = Train::new(&TrainConfig::from_json(text).expect("valid")).rigid_track_modes();
    let (m1, m2, s, sh) = (5000.0f64, 800.0, 4e5, 2e8);
    let (a, b, c) = (m1 * m2, -(m1 * (s + sh) + m2 * s), s * sh);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    assert_eq!(modes.len(), 2);
    for (mode, w2) in modes.iter().zip(w2) {
        assert!(mode.w.re.abs() < 1e-9 * w2.sqrt(), "undamped: {}", mode.w);
        assert!(
            (mode.w.im - w2.sqrt()).abs() < 1e-12 * w2.sqrt(),
            "{} vs {}",
            mode.w,
            w2.sqrt()
        );
    }
    assert_eq!(modes[0].dominant, "v.body");
    assert_eq!(modes[1].dominant, "v.w");
}

/// Every rigid-track mode of the coach and the four-coach train satisfies its equation
/// (w^2 M + w C + K) v = 0 to rounding, and there is one per degree of freedom.
#[test]
fn rigid_track_modes_satisfy_their_equations() {
    use num_complex::Complex64 as C64;
    for name in ["coach", "train4", "freight"] {
        let train = Train::new(&config(name));
        let modes = train.rigid_track_modes();
        assert_eq!(modes.len(), train.dofs.len(), "{name}");
        let (m, c) = (train.mass(), train.damping());
        let mut k = train.stiffness();
        let mut cc = c.clone();
        for (j, w) in train.wheels.iter().enumerate() {
            let d = train
                .dofs
                .iter()
                .position(|n| *n == format!("{w}.Z"))
                .expect("the wheelset's dof");
            k[(d, d)] += train.contact[j].0;
            cc[(d, d)] += train.contact[j].1;
        }
        for mode in &modes {
            let w = mode.w;
            let n = train.dofs.len();
            let mut worst: f64 = 0.0;
            for i in 0..n {
                let r: C64 = (0..n)
                    .map(|j| (w * w * m[(i, j)] + w * cc[(i, j)] + k[(i, j)]) * mode.shape[j])
                    .sum();
                worst = worst.max(r.norm());
            }
            let size = w.norm_sqr() * m.norm() + w.norm() * cc.norm() + k.norm();
            assert!(
                worst <= 1e-9 * size,
                "{name}: {w}: residual {worst:e} of {size:e}"
            );
        }
    }
}

/// Identical bogies give repeated rigid-track roots (their pitch modes are an exact double root
/// when the secondary suspension acts at the bogie centres): each member of the cluster gets
/// its own vector of the shared eigenspace, independent of the others (not the same vector
/// twice), and each satisfies the equation (tested above).
#[test]
fn repeated_rigid_track_roots_get_independent_shapes() {
    use num_complex::Complex64 as C64;
    let train = Train::new(&config("coach"));
    let modes = train.rigid_track_modes();
    let mut clusters = 0;
    for i in 0..modes.len() {
        for j in i + 1..modes.len() {
            if (modes[i].w - modes[j].w).norm() <= 1e-8 * modes[i].w.norm() {
                clusters += 1;
                let dot: C64 = modes[i]
                    .shape
                    .iter()
                    .zip(&modes[j].shape)
                    .map(|(a, b)| a.conj() * b)
                    .sum();
                assert!(dot.norm() < 1e-8, "{}: overlap {dot}", modes[i].w);
            }
        }
    }
    assert!(clusters >= 1, "the bogies' pitch is a double root");
}

/// The characteristic matrix of the general assembly is singular exactly at the wagon's complex
/// frequencies as the paper's formulation finds them (Spectrum::solve: its own 6 x 6 system,
/// argument-principle count and all), at rest and at 30 and 200 m/s, and regular a little away
/// from them.
#[test]
fn the_general_characteristic_matrix_vanishes_at_the_wagons_frequencies() {
    use num_complex::Complex64 as C64;
    let c = config("wagon");
    let train = Train::new(&c);
    for v in [0.0, 30.0, 200.0] {
        let mut p = c.wagon_params(&Params::default()).expect("a wagon");
        p.v = v;
        let spectrum = trackvehicle::model::Spectrum::solve(&p).expect("solved");
        for mode in spectrum.vehicle_modes() {
            let at = train.singularity(&p, mode.w).expect("evaluated");
            let off = train
                .singularity(&p, mode.w * C64::new(1.0 + 1e-3, 1e-3))
                .expect("evaluated");
            assert!(at < 1e-11, "v = {v}: {} gives {at:e}", mode.w);
            assert!(
                off > 1e3 * at,
                "v = {v}: {}: {off:e} away against {at:e}",
                mode.w
            );
        }
    }
}

/// Every zero of the wagon's characteristic function from the general assembly and the same
/// search equals the paper's formulation's (Spectrum::solve), at rest, at 30 and at 200 m/s:
/// the same count, each zero within 1e-9 (relative), the same kinds.
#[test]
fn the_wagons_spectrum_from_the_general_assembly_is_the_papers() {
    let c = config("wagon");
    let train = Train::new(&c);
    for v in [0.0, 30.0, 200.0] {
        let mut p = c.wagon_params(&Params::default()).expect("a wagon");
        p.v = v;
        let paper = trackvehicle::model::Spectrum::solve(&p).expect("solved");
        let general = train.spectrum(&p).expect("solved");
        assert_eq!(general.count, paper.count, "v = {v}");
        assert_eq!(general.modes.len(), paper.modes.len(), "v = {v}");
        for m in &paper.modes {
            let twin = general
                .modes
                .iter()
                .min_by(|a, b| (a.w - m.w).norm().total_cmp(&(b.w - m.w).norm()))
                .expect("zeros");
            assert!(
                (twin.w - m.w).norm() <= 1e-9 * m.w.norm(),
                "v = {v}: {} vs {}",
                twin.w,
                m.w
            );
            assert_eq!(twin.kind, m.kind, "v = {v}: {}", m.w);
        }
    }
}

/// The coach's and the freight wagon's spectra: every zero the argument principle counts in the
/// region is returned (the count is the number found), each a zero of the characteristic
/// matrix (smallest singular value below 1e-9 of the largest), conjugate-closed; the identical
/// bogies' and wheelsets' near-double zeros are found as such (Newton on an eigenvalue of the
/// matrix, where Newton on the determinant cannot separate them), each member once, the
/// multiplicity proved by the count.
#[test]
fn bogie_vehicles_have_every_zero_of_their_region() {
    for (name, zeros) in [("coach", 24), ("freight", 20)] {
        let train = Train::new(&config(name));
        let p = Params::default();
        let s = train.spectrum(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.count, s.modes.len(), "{name}");
        assert_eq!(s.count, zeros, "{name}");
        for m in &s.modes {
            let at = train.singularity(&p, m.w).expect("evaluated");
            assert!(at < 1e-9, "{name}: {} gives {at:e}", m.w);
            let conj = s
                .modes
                .iter()
                .filter(|o| (o.w - m.w.conj()).norm() <= 1e-8 * m.w.norm())
                .count();
            assert!(conj >= 1, "{name}: {} has no conjugate", m.w);
        }
        let vehicle = s
            .modes
            .iter()
            .filter(|m| m.kind == ModeKind::Vehicle)
            .count();
        assert_eq!(vehicle, train.rigid_track_eigenvalues().len(), "{name}");
    }
}

/// The rigid-track limit: with the rail's bending stiffness and the foundation stiffness 1e4
/// and 1e6 times the defaults' (B shrinks like their inverse), the coach's zeros approach its
/// modes on a rigid track (the eigenvalues of the assembled M, C, K on the contact springs,
/// computed without the beam) like the factor's inverse: within 2e-3 and then 100 times closer.
#[test]
fn on_a_stiff_track_the_coachs_modes_tend_to_the_rigid_tracks() {
    let train = Train::new(&config("coach"));
    let distance = |factor: f64| {
        let mut p = Params::default();
        p.track.young *= factor;
        p.track.s *= factor;
        let s = train.spectrum(&p).expect("solved");
        train
            .rigid_track_eigenvalues()
            .iter()
            .map(|r| {
                s.modes
                    .iter()
                    .map(|m| (m.w - r).norm() / r.norm())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    let (d4, d6) = (distance(1e4), distance(1e6));
    assert!(d4 < 2e-3, "{d4:e}");
    assert!(d6 < d4 / 50.0, "{d6:e} against {d4:e}");
}

/// Widely spaced vehicles: two coaches 2 km apart (the rail couples them by e^{-beta 2000}, far
/// below rounding, except by its waves above the cut-on frequency, which decay slowly along the
/// rail) have the union of the single coach's spectra: every zero of the single coach more
/// than 1 1/s right of the cut twice, and no other zero there, the count proving the doubles.
/// (Zeros hugging the cut, the rail's propagating waves at 500-640 Hz, are the continuum's, not
/// a vehicle's: the pair has 10 of them where the coach has 4.)
#[test]
fn two_distant_coaches_have_the_single_coachs_spectrum_twice() {
    let p = Params::default();
    let cut = trackvehicle::model::beam::MovingBeam::new(&p).cut().re_max;
    let away = |w: num_complex::Complex64| w.re > cut + 1.0;
    let single = Train::new(&config("coach")).spectrum(&p).expect("solved");
    let mut pair = config("coach");
    let mut second = pair.vehicles[0].clone();
    second.name = "coach2".into();
    second.position = -2000.0;
    pair.vehicles.push(second);
    let both = Train::new(&pair).spectrum(&p).expect("solved");
    assert_eq!(both.count, both.modes.len());
    let near = |list: &[trackvehicle::model::train::TrainMode], w: num_complex::Complex64| {
        list.iter()
            .filter(|o| (o.w - w).norm() <= 1e-8 * w.norm())
            .count()
    };
    for m in single.modes.iter().filter(|m| away(m.w)) {
        assert_eq!(
            near(&both.modes, m.w),
            2 * near(&single.modes, m.w),
            "{}",
            m.w
        );
    }
    let (a, b) = (
        single.modes.iter().filter(|m| away(m.w)).count(),
        both.modes.iter().filter(|m| away(m.w)).count(),
    );
    assert_eq!(b, 2 * a);
}

/// The four-coach train (16 wheels, 40 degrees of freedom, clusters of four near-equal roots
/// and the deflated determinant far below the smallest double): every zero of the region found
/// and counted, conjugate-closed, each one's vector a null vector of the characteristic matrix
/// (plugged back), no zero taken twice, 80 vehicle modes (the coach's, from its rigid-track
/// modes, four times), and each coach's carbody bounce and pitch four times within 1e-3 of the
/// single coach's (the coaches, 26 m apart, feel each other only through the rail).
#[test]
fn the_four_coach_train_has_every_zero_of_its_region() {
    let p = Params::default();
    let train = Train::new(&config("train4"));
    let s = train.spectrum(&p).expect("solved");
    assert_eq!(s.count, s.modes.len());
    let vehicle = s
        .modes
        .iter()
        .filter(|m| m.kind == ModeKind::Vehicle)
        .count();
    assert_eq!(vehicle, 2 * train.dofs.len());
    let mut worst = 0.0f64;
    for m in &s.modes {
        let conjugates = s
            .modes
            .iter()
            .filter(|o| (o.w - m.w.conj()).norm() <= 1e-9 * m.w.norm())
            .count();
        assert!(conjugates >= 1, "{} has no conjugate", m.w);
        let a = train.characteristic_matrix(&p, m.w).expect("formed");
        let v = nalgebra::DVector::from_column_slice(&m.shape);
        let residual = (&a * &v).norm() / (a.norm() * v.norm());
        worst = worst.max(residual);
    }
    // A run of roots closer than 1e-8 relative (a cluster) shares one null space, taken at its
    // first member: the run's spread bounds the residual of the others (measured 2.9e-11, in
    // the wheelsets' cluster of eight near 39.7 Hz; isolated zeros 1e-15).
    assert!(worst < 1e-10, "residual {worst:e}");
    // No zero is one found twice: a zero listed k times (within 1e-9 relative) has a
    // k-dimensional null space (its k-th smallest singular value at rounding). Listed twice
    // yet simple, it would hide a missing member from the count, which sees only the total:
    // the subdivision's cluster polish once took the member at 250.02725040 i twice (2.6e-11
    // apart, the second singular value there 6.5e-11) and missed 250.02725012 i. Measured:
    // the doubles at 249.43 i and 256.31 i, 1e-16 apart, have two singular values below 1e-15,
    // the next 1e-5; the wheelsets' triples at 71.73 i three below 7e-14.
    for m in s.modes.iter().filter(|m| m.w.im > 0.0) {
        let k = s
            .modes
            .iter()
            .filter(|o| (o.w - m.w).norm() <= 1e-9 * m.w.norm())
            .count();
        let a = train.characteristic_matrix(&p, m.w).expect("formed");
        let mut sv: Vec<f64> = a.singular_values().iter().copied().collect();
        sv.sort_by(f64::total_cmp);
        let kth = sv[k - 1] / sv[sv.len() - 1];
        assert!(
            kth < 1e-12,
            "{} listed {k} times: singular value {k} is {kth:e}",
            m.w
        );
    }
    assert!(
        s.from_vehicles,
        "the vehicle modes continued from the coach's"
    );
    let single = Train::new(&config("coach")).spectrum(&p).expect("solved");
    for m in single
        .modes
        .iter()
        .filter(|m| m.dominant == "coach.carbody" && m.w.im > 0.0)
    {
        let near = s
            .modes
            .iter()
            .filter(|o| (o.w - m.w).norm() <= 1e-3 * m.w.norm())
            .count();
        assert_eq!(near, 4, "{}", m.w);
    }
}

/// A mechanism passes the configuration's rules (each body held at two points) but moves
/// without deforming anything: the coach's bogie1 moved onto its primaries' common point
/// turns about it and takes the carbody's front along. Refused by the static part (and so by
/// every solve), saying which motion; the shipped configurations are all held.
#[test]
fn a_mechanism_is_refused_with_the_motion_it_allows() {
    let mut c = config("coach");
    let v = &mut c.vehicles[0];
    v.bodies.iter_mut().find(|b| b.name == "bogie1").unwrap().x = 10.78;
    for s in v.suspensions.iter_mut() {
        if s.name == "primary1" || s.name == "primary2" {
            s.x = 10.78;
        }
    }
    c.validate().expect("the rules hold");
    let e = Train::new(&c)
        .statics(&Params::default())
        .expect_err("a mechanism");
    let text = e.to_string();
    assert!(text.contains("mechanism"), "{text}");
    for name in ["wagon", "coach", "freight", "train4"] {
        Train::new(&config(name)).check_held().expect(name);
    }
}

/// Sixteen coaches (64 wheels, 160 degrees of freedom; configs/train4.json's first coach every
/// 26 m): 832 zeros. Before, the search returned 828 and the count agreed: the boundary's
/// adaptive sampling stepped over two pairs' phase turns (a finer sampling counted 4 more), and
/// the four zeros below, 4 to 7 1/s inside the region's side along the cut, were missing. Each
/// is checked independently of the search: the characteristic matrix there is singular to
/// rounding (its smallest singular value 1e-16 of the largest) and 1e-6 away it is not.
#[test]
fn sixteen_coaches_have_every_zero_of_their_region() {
    use num_complex::Complex64 as C64;
    let p = Params::default();
    let mut c = config("train4");
    let coach = c.vehicles[0].clone();
    c.vehicles = (0..16)
        .map(|k| {
            let mut v = coach.clone();
            v.name = format!("coach{}", k + 1);
            v.position = -26.0 * k as f64;
            v
        })
        .collect();
    let train = Train::new(&c);
    let s = train.spectrum(&p).expect("solved");
    assert_eq!(s.count, s.modes.len());
    assert_eq!(s.modes.len(), 832);
    for w in [
        C64::new(-244.150_588_412_892, 1_186.515_222_062_33),
        C64::new(-244.299_252_106_805, 1_181.428_478_908_95),
    ] {
        for w in [w, w.conj()] {
            assert!(train.singularity(&p, w).expect("formed") < 1e-14, "{w}");
            let off = w * C64::new(1.0 + 1e-6, 1e-6);
            assert!(train.singularity(&p, off).expect("formed") > 1e-9, "{w}");
            assert!(
                s.modes.iter().any(|m| (m.w - w).norm() <= 1e-9 * w.norm()),
                "{w} missing"
            );
        }
    }
}

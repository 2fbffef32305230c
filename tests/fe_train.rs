//! The finite-element reference for any rigid multibody vehicle or train (crates/reference,
//! `train.rs`) against what does not come from it: the wagon's own finite-element path, the
//! closed form's static state of the general vehicle (`Train::statics`), the clamped-element
//! flexibility that a plain Hermite mesh is known to miss, equilibrium (contact forces against
//! weight and inertia), and its own convergence over the cosine dip.
//!
//! Tolerances are set from the theory where one applies, else from measured errors with a
//! margin of about 1.5x; each comment says which.

use num_complex::Complex64;
use trackvehicle::model::beam::MovingBeam;
use trackvehicle::model::config::{CouplerConfig, TrainConfig};
use trackvehicle::model::train::Train;
use trackvehicle::model::{InitialOffsets, Params, StaticSolution};
use trackvehicle_reference::{
    simulate, simulate_train, train_cosine_dip, train_release, CosineDip, FeConfig, FeError,
    FeStart, FeStatics, FeTrain, SmoothRail, TrainSeries, TrainStart,
};

/// A shipped configuration, or "coupled": configs/train4.json with vertical couplers between
/// the carbodies (5 MN/m, as in tests/train.rs), which makes its contact forces statically
/// indeterminate: they then depend on the rail.
fn train(name: &str) -> Train {
    let file = if name == "coupled" { "train4" } else { name };
    let path = format!("{}/configs/{file}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("a shipped configuration");
    let mut c = TrainConfig::from_json(&text).expect("valid");
    if name == "coupled" {
        c.couplers = (0..3)
            .map(|k| CouplerConfig {
                between: [format!("coach{}", k + 1), format!("coach{}", k + 2)],
                bodies: ["carbody".into(), "carbody".into()],
                x: [-13.0, 13.0],
                stiffness: COUPLER,
                damping: 0.0,
            })
            .collect();
        c.validate().expect("valid");
    }
    Train::new(&c)
}

const COUPLER: f64 = 5e6;

fn config(h: f64, dt: f64, t_end: f64) -> FeConfig {
    FeConfig {
        element_length: h,
        dt,
        t_end,
        // The bowl decays like exp(-1.08 |x|): 20 m leaves e^-21 of it at the clamps.
        margin_behind: 20.0,
        margin_ahead: 20.0,
        interior_flexibility: true,
        ..Default::default()
    }
}

/// The train's weight: the load on its bounce degrees of freedom (bodies' z, wheelsets' Z).
fn weight(t: &Train, p: &Params) -> f64 {
    t.dofs
        .iter()
        .zip(t.load(p))
        .filter(|(name, _)| !name.ends_with(".psi"))
        .map(|(_, f)| f)
        .sum()
}

/// The closed form's static rail field of a train, sum_k B(xi - X_k, 0) F_k and its
/// xi-derivatives (the moving beam's Green's function), at rest in the moving frame.
fn closed_form_bowl(p: &Params, t: &Train) -> impl Fn(f64) -> ([f64; 4], [f64; 4]) {
    let beam = MovingBeam::new(p)
        .factor(Complex64::new(0.0, 0.0))
        .expect("below critical");
    let forces = t.statics(p).expect("solved").contact_force;
    let x = t.wheel_x.clone();
    move |xi| {
        let mut u = [0.0; 4];
        for (xk, fk) in x.iter().zip(&forces) {
            let g = beam.green(xi - xk);
            for n in 0..4 {
                u[n] += fk * g[n].re;
            }
        }
        (u, [0.0; 4])
    }
}

fn all_finite(s: &TrainSeries) -> bool {
    s.samples.iter().all(|x| {
        [&x.q, &x.q_dot, &x.q_ddot, &x.contact_force, &x.rail]
            .iter()
            .all(|v| v.iter().all(|y| y.is_finite()))
    })
}

#[test]
fn the_wagon_configuration_runs_as_the_wagon() {
    let p = Params::default();
    let general = FeTrain::from_train(&train("wagon"), &p);
    let wagon = FeTrain::wagon(&p);
    // The same matrices, load and wheels as the paper's wagon (1e-15: the rounding of a sum of
    // products in a different order).
    let rel = |a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>| {
        (a - b).abs().max() / b.abs().max()
    };
    assert!(rel(&general.mass, &wagon.mass) < 1e-15);
    assert!(rel(&general.stiffness, &wagon.stiffness) < 1e-15);
    assert!(rel(&general.damping, &wagon.damping) < 1e-15);
    assert!((&general.load - &wagon.load).abs().max() < 1e-15 * wagon.load.abs().max());
    assert_eq!(
        (&general.wheel_x, &general.wheel_dof, &general.contact),
        (&wagon.wheel_x, &wagon.wheel_dof, &wagon.contact)
    );
    // The released wagon over the dip: `simulate` (the wagon's path, its start from the closed
    // form) against `simulate_train` on the configuration with the same start.
    let cfg = FeConfig {
        element_length: 0.15,
        dt: 1e-4,
        t_end: 0.3,
        ..Default::default()
    };
    let dip = CosineDip::reached_after(&p, 0.05, 1e-3, 1.0);
    let irregularity = dip.under_wheels(&p);
    let initial = InitialOffsets {
        z1: 0.01,
        z2: 0.005,
        ..Default::default()
    };
    let reference = simulate(&p, &cfg, FeStart::StaticRail { initial }, &irregularity).unwrap();
    let st = StaticSolution::new(&p).unwrap();
    // z_0 = (z_1 + z_2) / 2, psi = (z_2 - z_1) / L for l1 = l2 (paper, after eq. (5)).
    let z = [st.carbody[0] + 0.01, st.carbody[1] + 0.005];
    let q = [
        0.5 * (z[0] + z[1]),
        (z[1] - z[0]) / p.axle_base(),
        st.wheelset[0],
        st.wheelset[1],
    ];
    let rail = |x| (st.rail_field(x), [0.0; 4]);
    let start = TrainStart::Given {
        rail: &rail,
        q: &q,
        q_dot: &[0.0; 4],
    };
    let series = simulate_train(&p, &general, &cfg, start, &irregularity).unwrap();
    assert_eq!(series.samples.len(), reference.samples.len());
    let c0 = st.contact_force[0];
    for (a, b) in reference.samples.iter().zip(&series.samples) {
        for i in 0..2 {
            // Measured: bit for bit. 1e-10 of the static force (1.6e-5 N) allows the rounding
            // of a differently assembled matrix, carried over 3000 steps; an error in the
            // assembly (a sign, a lever arm) would show at the newton level.
            assert!((a.contact_force[i] - b.contact_force[i]).abs() < 1e-10 * c0);
            assert!((a.rail[i] - b.rail[i]).abs() < 1e-16);
            assert!((a.wheelset[i] - b.q[2 + i]).abs() < 1e-16);
        }
        assert!((a.carbody_z_ddot - b.q_ddot[0]).abs() < 1e-10);
    }
}

/// Largest |y_FE - y| over the wheels, the plain element's clamped bubble there
/// beta(r_j) F_j = h^3 (r_j (1 - r_j))^3 F_j / (3 E I) (hermite.rs, from Roark), and the
/// largest relative departure of y - y_FE from it.
fn rail_errors(p: &Params, t: &Train, st: &FeStatics, h: f64) -> (f64, Vec<f64>, f64) {
    let exact = t.statics(p).unwrap();
    let (mut err, mut bubbles, mut departure) = (0.0f64, Vec::new(), 0.0f64);
    for j in 0..t.wheels.len() {
        let u = t.wheel_x[j] / h;
        let r = u - u.floor();
        let bubble = h.powi(3) * (r * (1.0 - r)).powi(3) * exact.contact_force[j] / (3.0 * p.ei());
        let d = exact.rail[j] - st.rail[j];
        err = err.max(d.abs());
        departure = departure.max(((d - bubble) / bubble).abs());
        bubbles.push(bubble);
    }
    (err, bubbles, departure)
}

#[test]
fn static_states_match_the_closed_form_and_carry_the_weight() {
    let p = Params::default();
    let h = 0.1;
    for name in ["coach", "train4", "coupled"] {
        let t = train(name);
        let ft = FeTrain::from_train(&t, &p);
        let exact = t.statics(&p).unwrap();
        let w = weight(&t, &p);
        for interior in [false, true] {
            let cfg = FeConfig {
                interior_flexibility: interior,
                ..config(h, 1e-4, 0.0)
            };
            let st = FeStatics::new(&p, &ft, &cfg).unwrap();
            // Equilibrium: the contact forces carry the weight (measured 4e-16 relative).
            let sum: f64 = st.contact_force.iter().sum();
            assert!((sum - w).abs() < 1e-13 * w, "{name}: {sum} vs {w}");
            // The coach's and the uncoupled train's contact forces are statically determinate
            // (tests/train.rs): rounding only. The couplers make the train's depend on the
            // rail: a rail error dy under a wheel moves at most k_c dy between the coaches,
            // with dy at most the clamped bubble h^3 F / (192 E I) (4.4e-8 m at h = 0.1):
            // 0.22 N. Measured 1.6e-7 N (the coaches' rail errors nearly equal).
            let f_max = exact.contact_force.iter().copied().fold(0.0, f64::max);
            let bound = if name == "coupled" {
                COUPLER * h.powi(3) * f_max / (192.0 * p.ei())
            } else {
                1e-12 * f_max
            };
            for (a, b) in st.contact_force.iter().zip(&exact.contact_force) {
                assert!((a - b).abs() <= bound, "{name}: {a} vs {b}");
            }
            let (err, bubbles, departure) = rail_errors(&p, &t, &st, h);
            if interior {
                // With the interior flexibility the bubble is restored: what is left is the
                // element's O(h^4) static error, 4.7e-10 m measured (4 % of the bubble).
                let smallest = bubbles.iter().copied().fold(f64::INFINITY, f64::min);
                assert!(err < 0.06 * smallest, "{name}: {err} of {smallest}");
            } else {
                // The plain element is too stiff under each wheel by the clamped bubble
                // (1.16e-8 m here, every wheel at r = 0.2 or 0.8 of its element): measured
                // 4 % off it, the O(h^4) rest.
                assert!(departure < 0.06, "{name}: {departure}");
            }
            // The vehicle sits on the rail: its displacements carry the rail's error, no more.
            let dq =
                st.q.iter()
                    .zip(&exact.q)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
            // (The coupled train's carbodies also move by the couplers' tiny force change:
            // measured 2e-5 of the rail's error.)
            assert!(dq <= 1.001 * err, "{name}: {dq} vs {err}");
        }
    }
}

#[test]
fn the_static_state_is_a_rest_state_of_the_stepper_for_both_starts() {
    let p = Params::default();
    let cfg = config(0.1, 5e-5, 0.05);
    for name in ["coach", "train4"] {
        let t = train(name);
        let ft = FeTrain::from_train(&t, &p);
        let c0 = FeStatics::new(&p, &ft, &cfg).unwrap().contact_force;
        let own = simulate_train(&p, &ft, &cfg, TrainStart::EQUILIBRIUM, &SmoothRail).unwrap();
        // The closed form's static state given as the start: the rail field from the moving
        // beam's Green's function, the vehicle from Train::statics.
        let exact = t.statics(&p).unwrap();
        let bowl = closed_form_bowl(&p, &t);
        let at_rest = vec![0.0; ft.dofs()];
        let start = TrainStart::Given {
            rail: &bowl,
            q: &exact.q,
            q_dot: &at_rest,
        };
        let given = simulate_train(&p, &ft, &cfg, start, &SmoothRail).unwrap();
        let deviation = |s: &TrainSeries, c: &[f64]| {
            s.samples
                .iter()
                .flat_map(|x| x.contact_force.iter().zip(c).map(|(a, b)| (a - b).abs()))
                .fold(0.0, f64::max)
        };
        let (d_own, d_given) = (
            deviation(&own, &c0),
            deviation(&given, &exact.contact_force),
        );
        // Measured 1.53 N (both trains) and 1.34 N (coach), 1.49 N (train4) of 109 kN: the
        // element's O(h^4) static error with the interior flexibility, pulsating as the wheels
        // cross elements (the wagon's is 5e-6 of its load, tests/fe_validation.rs).
        assert!(d_own < 2.3 && d_given < 2.3, "{name}: {d_own} {d_given}");
        // The given start begins at the closed form's forces up to the element's O(h^4) static
        // error (4.7e-10 m under a wheel, the static test) through the contact spring s_H:
        // 1.3 N measured.
        for (a, b) in given.samples[0]
            .contact_force
            .iter()
            .zip(&exact.contact_force)
        {
            assert!((a - b).abs() < 2.0, "{name}: {a} vs {b}");
        }
        assert!(all_finite(&own) && all_finite(&given));
    }
}

#[test]
fn contact_forces_balance_weight_and_inertia_after_a_release() {
    let p = Params::default();
    let t = train("coach");
    let ft = FeTrain::from_train(&t, &p);
    // Carbody down 10 mm and pitched, bogie 1 up 2 mm, moving.
    let mut offset = vec![0.0; ft.dofs()];
    let mut rate = vec![0.0; ft.dofs()];
    let dof = |name: &str| t.dofs.iter().position(|d| d == name).unwrap();
    offset[dof("coach.carbody.z")] = 0.01;
    offset[dof("coach.carbody.psi")] = 5e-4;
    offset[dof("coach.bogie1.z")] = -0.002;
    rate[dof("coach.bogie2.z")] = 0.05;
    let s = train_release(&p, &ft, &offset, &rate, &config(0.1, 5e-5, 0.2)).unwrap();
    let bounce: Vec<usize> = (0..ft.dofs())
        .filter(|&k| !t.dofs[k].ends_with(".psi"))
        .collect();
    let w = weight(&t, &p);
    let mut worst = 0.0f64;
    let mut swing = 0.0f64;
    for x in &s.samples {
        // Summed over the bounce degrees of freedom the suspension forces cancel (each element
        // pushes its two ends apart equally): sum_j F_j = weight - sum_b m_b q_b''.
        let inertia: f64 = bounce.iter().map(|&k| ft.mass[(k, k)] * x.q_ddot[k]).sum();
        let sum: f64 = x.contact_force.iter().sum();
        worst = worst.max((sum - (w - inertia)).abs());
        swing = swing.max((sum - w).abs());
    }
    // Rounding (measured 8.5e-8 N, 2e-13 of the weight), against a dynamic swing of 26 kN.
    assert!(worst < 1e-11 * w, "{worst} of {w}");
    assert!(swing > 0.05 * w, "{swing} of {w}");
}

/// The coach over the 1 mm x 1 m cosine dip at 30 m/s (every wheel meets it at its own time),
/// mesh and step halved together.
#[test]
fn the_coach_over_the_dip_converges_with_mesh_and_step() {
    let p = Params::default();
    let ft = FeTrain::from_train(&train("coach"), &p);
    let dip = CosineDip::reached_by(p.v, ft.wheel_x[0], 0.05, 1e-3, 1.0);
    // The last wheel leaves the dip 0.05 + (21.56 + 1) / 30 = 0.80 s after release.
    let runs: Vec<_> = [(0.2, 1e-4), (0.1, 5e-5), (0.05, 2.5e-5)]
        .iter()
        .map(|&(h, dt)| train_cosine_dip(&p, &ft, &dip, &config(h, dt, 0.85)).unwrap())
        .collect();
    // The largest dynamic force |F_j - c_j0| over the wheels, on the coarsest run's time grid
    // (every 4th and 2nd sample of the finer ones: a sharp extremum sampled on different
    // grids would otherwise differ by |F'| dt).
    let peak = |k: usize| {
        let r = &runs[k];
        r.series
            .samples
            .iter()
            .step_by(1 << k)
            .flat_map(|x| {
                x.contact_force
                    .iter()
                    .zip(&r.static_force)
                    .map(|(f, c)| (f - c).abs())
            })
            .fold(0.0, f64::max)
    };
    let peaks = [peak(0), peak(1), peak(2)];
    for r in &runs {
        assert!(all_finite(&r.series));
    }
    let d01 = runs[0].series.max_force_difference(&runs[1].series);
    let d12 = runs[1].series.max_force_difference(&runs[2].series);
    // Measured: 71.2 N then 18.5 N over the whole series (ratio 3.85: the trapezoidal rule's
    // dt^2 dominates), against a peak dynamic force of 75.7 kN; the finest run is then within
    // about d12 / 3 = 6 N (1e-4) of the converged one, far inside issue 10's 1 %.
    assert!(d12 < d01 / 3.0, "{d01} {d12}");
    assert!(d12 < 4e-4 * peaks[2], "{d12} of {}", peaks[2]);
    // The peak itself (the last wheel, 1.6 ms after it leaves the dip) on the coarse grid:
    // 75722.2, 75725.2, 75728.1 N measured, changes of 3.0 N (4e-5) per halving that do not
    // shrink yet. They come from the step, not the mesh (h = 0.1 -> 0.025 at dt = 1e-4 moves
    // it by 0.03 N): the peak rides on the ringing that the dip's corners excite (r'' jumps
    // there), sampled between grid points. Steps holding every corner on the grid (1/6000 s
    // and its halvings for the coach's spacings at 30 m/s) do not help, the peak being after
    // the corner: it moved by 1.9 N, 8.7 N.
    assert!((peaks[2] - peaks[1]).abs() < 6e-5 * peaks[2], "{peaks:?}");
    // The dip moves a wheel's force by more than 60 % of its static load (69 % measured).
    assert!(peaks[2] > 0.6 * runs[2].static_force[0], "{peaks:?}");
}

#[test]
fn starts_and_trains_of_the_wrong_shape_are_refused() {
    let p = Params::default();
    let ft = FeTrain::from_train(&train("coach"), &p);
    let cfg = config(0.2, 1e-4, 0.01);
    let short = [0.0; 3];
    let err = simulate_train(
        &p,
        &ft,
        &cfg,
        TrainStart::Static {
            offset: &short,
            rate: &[],
        },
        &SmoothRail,
    )
    .unwrap_err();
    assert_eq!(
        err,
        FeError::DimensionMismatch {
            what: "TrainStart::Static.offset",
            expected: ft.dofs(),
            found: 3
        }
    );
    let bowl = |_x: f64| ([0.0; 4], [0.0; 4]);
    let q = vec![0.0; ft.dofs()];
    let start = TrainStart::Given {
        rail: &bowl,
        q: &q,
        q_dot: &short,
    };
    let err = simulate_train(&p, &ft, &cfg, start, &SmoothRail).unwrap_err();
    assert!(matches!(
        err,
        FeError::DimensionMismatch {
            what: "TrainStart::Given.q_dot",
            ..
        }
    ));
    let mut bad = ft.clone();
    bad.wheel_dof[2] = ft.dofs();
    let err = FeStatics::new(&p, &bad, &cfg).unwrap_err();
    assert!(
        matches!(
            err,
            FeError::InvalidConfig {
                name: "train.wheel_dof",
                ..
            }
        ),
        "{err}"
    );
    let mut bad = ft.clone();
    bad.contact[1].0 = 0.0;
    let err = FeStatics::new(&p, &bad, &cfg).unwrap_err();
    assert!(err.to_string().contains("allowed is"), "{err}");
}

/// The 4-coach train over the same dip (16 wheels, 40 degrees of freedom, 3.4 s until its last
/// wheel has left the dip): slow in the test profile, so run on request
/// (`cargo test --test fe_train -- --ignored`), for the comparison with the closed form's
/// forced response of a general vehicle once that exists.
#[test]
#[ignore]
fn the_train_over_the_dip_runs_to_the_end() {
    let p = Params::default();
    let t = train("train4");
    let ft = FeTrain::from_train(&t, &p);
    let dip = CosineDip::reached_by(p.v, ft.wheel_x[0], 0.05, 1e-3, 1.0);
    let span = ft.wheel_x[0] - ft.wheel_x[ft.wheel_x.len() - 1];
    let t_end = 0.05 + (span + 1.0) / p.v + 0.05;
    let start = std::time::Instant::now();
    let r = train_cosine_dip(&p, &ft, &dip, &config(0.1, 5e-5, t_end)).unwrap();
    let stats = r.dynamic_force();
    eprintln!(
        "{} wheels, {:.2} s simulated in {:?}; peak dF per wheel {:?}",
        stats.len(),
        t_end,
        start.elapsed(),
        stats.iter().map(|s| s.peak().round()).collect::<Vec<_>>()
    );
    assert!(all_finite(&r.series));
    // Every wheel meets the dip: its force swings by more than half its static load.
    for (s, c) in stats.iter().zip(&r.static_force) {
        assert!(s.peak() > 0.5 * c, "{} of {c}", s.peak());
    }
}

/// The closed-form free response of the bogie coach (train/response.rs) against the
/// finite-element reference released from the same state (the rail of the modes, every degree
/// of freedom's offset and velocity): every degree of freedom and contact force over 0.4 s,
/// interior flexibility and Richardson extrapolation, two meshes. The error must fall with the
/// mesh and end within 1e-4 of the dynamic amplitude (issue 10's bar). Measured: degrees of
/// freedom 6.7e-6 then 4.3e-7 of their amplitude, contact forces 2.7e-4 then 5.4e-5 (the
/// element's O(h^4) static error felt at the passing frequency, as for the wagon).
#[test]
fn the_coachs_free_response_is_the_finite_element_one() {
    use trackvehicle::model::train::{TrainChannel, TrainResponse};
    let t = train("coach");
    let p = Params::default();
    let n = t.dofs.len();
    // Bodies 1 to 3 mm and mrad, wheelsets 0.2 mm, velocities 1 to 2 cm/s: every mode moves.
    let offsets: Vec<f64> = (0..2 * n)
        .map(|k| {
            let d = k % n;
            let size = if t.dofs[d].ends_with(".Z") {
                2e-4
            } else {
                2e-3
            };
            let size = if k < n { size } else { 10.0 * size };
            size * (1.0 + 0.37 * k as f64).sin()
        })
        .collect();
    let response = TrainResponse::new(&t, &p, &offsets).expect("solved");
    let channels = response.channels().to_vec();
    let dof = |d: usize| {
        channels
            .iter()
            .position(|c| *c == TrainChannel::Dof { dof: d, order: 0 })
            .expect("a dof")
    };
    let force = |j: usize| {
        channels
            .iter()
            .position(|c| *c == TrainChannel::ContactF { wheel: j })
            .expect("a wheel")
    };
    let start = response.state_at(0.0);
    let y0 = response.outputs(&start);
    let q: Vec<f64> = (0..n).map(|d| y0[dof(d)]).collect();
    let q_dot: Vec<f64> = (0..n).map(|d| offsets[n + d]).collect();
    let rail = |xi: f64| response.rail_field(&start, xi);
    let fe = FeTrain::from_train(&t, &p);
    let mut errors = Vec::new();
    for (h, dt) in [(0.2, 1e-4), (0.1, 5e-5)] {
        let cfg = FeConfig {
            richardson: true,
            ..config(h, dt, 0.4)
        };
        let start = TrainStart::Given {
            rail: &rail,
            q: &q,
            q_dot: &q_dot,
        };
        let s = simulate_train(&p, &fe, &cfg, start, &SmoothRail).expect("simulated");
        let (mut eq, mut aq, mut ef, mut af) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for x in &s.samples {
            let y = response.outputs(&response.state_at(x.t));
            for d in 0..n {
                eq = eq.max((x.q[d] - y[dof(d)]).abs());
                aq = aq.max((y[dof(d)] - response.statics.q[d]).abs());
            }
            for j in 0..t.wheels.len() {
                ef = ef.max((x.contact_force[j] - y[force(j)]).abs());
                af = af.max((y[force(j)] - response.statics.contact_force[j]).abs());
            }
        }
        errors.push((eq / aq, ef / af));
    }
    let (coarse, fine) = (errors[0], errors[1]);
    assert!(fine.0 < coarse.0 && fine.1 < coarse.1, "{errors:?}");
    assert!(fine.0 < 1e-4 && fine.1 < 1e-4, "{errors:?}");
}

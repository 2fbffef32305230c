//! The finite-element reference for the cosine dip (crates/reference/src/scenarios.rs): the static
//! start, linearity in the depth, agreement of a coarse and a fine resolution to the accuracy
//! measured in docs/validation.md ("Finite-element reference for the cosine dip"), the profile,
//! and the physical release.
//!
//! Time steps divide the dip's duration (1/30 s) and the node-crossing interval h / v, as in
//! examples/fe_dip.rs, so the dip's edges (where r'' jumps) fall on steps.

use trackvehicle::model::{InitialOffsets, Params, StaticSolution};
use trackvehicle_reference::{
    cosine_dip, release, sample_at, simulate, CosineDip, FeConfig, FeError, FeSeries, FeStart,
    SmoothRail,
};

const DT: f64 = 1.0 / 12000.0;

fn config(h: f64, dt: f64, t_end: f64, richardson: bool, interior: bool) -> FeConfig {
    FeConfig {
        element_length: h,
        dt,
        t_end,
        richardson,
        interior_flexibility: interior,
        ..Default::default()
    }
}

/// The dip of the docs: 1 m long, reached by the leading wheel 0.1 s after release.
fn dip(p: &Params, depth: f64) -> CosineDip {
    CosineDip::reached_after(p, 0.1, depth, 1.0)
}

/// Largest |F_i - c_i0| over both wheels and the samples.
fn static_deviation(s: &FeSeries, c0: [f64; 2]) -> f64 {
    s.samples
        .iter()
        .flat_map(|x| (0..2).map(move |i| (x.contact_force[i] - c0[i]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn profile_is_a_cosine_dip_of_the_given_depth_and_length() {
    let d = CosineDip {
        depth: 1e-3,
        length: 1.0,
        x0: 7.5,
    };
    assert_eq!(d.profile(7.4), (0.0, 0.0));
    assert_eq!(d.profile(8.6), (0.0, 0.0));
    // Deepest mid-dip, half depth at the quarter points; slope zero at both ends (r is C^1).
    assert!((d.profile(8.0).0 - 1e-3).abs() < 1e-18);
    assert!((d.profile(7.75).0 - 0.5e-3).abs() < 1e-18);
    assert!(d.profile(7.5).1.abs() < 1e-18 && d.profile(8.5).1.abs() < 1e-15);
    // The slope against a central difference of the profile (error h^2 r''' / 6 ~ 2e-11).
    for x in [7.6, 7.9, 8.3] {
        let e = 1e-5;
        let fd = (d.profile(x + e).0 - d.profile(x - e).0) / (2.0 * e);
        assert!((d.profile(x).1 - fd).abs() < 1e-9, "{x}");
    }
    // Under the wheels: the trailing wheel meets what the leading one met (l1 + l2) / v later,
    // and the rate is v r'.
    let p = Params::default();
    let under = dip(&p, 1e-3).under_wheels(&p);
    let lag = p.axle_base() / p.v;
    for t in [0.105, 0.11, 0.12, 0.13] {
        let (a, b) = (under(0, t), under(1, t + lag));
        assert!(
            (a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-12,
            "{t}"
        );
        let x = p.v * t + p.vehicle.l1;
        assert_eq!(a, (d.profile(x).0, p.v * d.profile(x).1));
    }
    let bad = CosineDip { length: 0.0, ..d };
    let err = cosine_dip(&p, &bad, &FeConfig::default()).unwrap_err();
    assert!(
        matches!(
            err,
            FeError::InvalidConfig {
                name: "dip.length",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn zero_depth_dip_starts_in_and_keeps_the_static_state() {
    let p = Params::default();
    let st = StaticSolution::new(&p).unwrap();
    let c0 = st.contact_force;
    let cfg = config(0.1, DT, 0.5, false, true);
    let r = cosine_dip(&p, &dip(&p, 0.0), &cfg).unwrap();
    // A zero-depth dip is no irregularity at all.
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let smooth = simulate(&p, &cfg, start, &SmoothRail).unwrap();
    assert_eq!(r.series, smooth);
    assert_eq!(r.static_force, c0);
    // At t = 0 the run is the static solution of the closed form: the wheels start on nodes
    // (h divides l1, l2), where the nodal rail is A_0 itself, so only rounding separates them.
    let x0 = &r.series.samples[0];
    for (i, &c) in c0.iter().enumerate() {
        let rel = (x0.contact_force[i] - c).abs() / c;
        println!("t = 0: F_{} relative {rel:.2e}", i + 1);
        assert!(rel < 1e-12, "{rel}");
        assert!((x0.wheelset[i] - st.wheelset[i]).abs() < 1e-15);
        assert!((x0.carbody[i] - st.carbody[i]).abs() < 1e-15);
        assert!((x0.rail[i] - st.rail[i]).abs() < 1e-15);
    }
    // In equilibrium nothing accelerates: z_0'' = 0 to rounding of forces of 1e5 N on 3e4 kg.
    println!("t = 0: z0'' {:.2e}", x0.carbody_z_ddot);
    assert!(x0.carbody_z_ddot.abs() < 1e-10);
    // Rolling on, the finite-element rail's own error in carrying the static load shows: its
    // flexibility under a wheel pulsates as the wheels cross elements (docs/validation.md,
    // table 4). Without the interior flexibility that is the clamped element's bubble,
    // h^3 / (192 E I) mid-element, so the force swings by at most about
    // s_H c_i0 h^3 / (192 E I) (the contact's dynamic stiffness at v / h = 300 Hz is below
    // s_H); with it the error is O(h^4) and an order of magnitude smaller.
    let plain = simulate(&p, &config(0.1, DT, 0.5, false, false), start, &SmoothRail).unwrap();
    let bubble = p.contact.s_h * c0[0].max(c0[1]) * 0.1f64.powi(3) / (192.0 * p.ei());
    let (dev_plain, dev) = (
        static_deviation(&plain, c0),
        static_deviation(&r.series, c0),
    );
    println!(
        "max |F - c0|: plain {dev_plain:.3} N (bubble bound {bubble:.1} N), interior {dev:.3} N"
    );
    assert!(dev_plain < bubble, "{dev_plain} {bubble}");
    assert!(dev < 0.1 * dev_plain, "{dev} {dev_plain}");
}

#[test]
fn the_dip_response_is_linear_in_depth() {
    let p = Params::default();
    let cfg = config(0.1, DT, 0.5, false, true);
    let [r0, r1, r2] = [0.0, 0.5e-3, 1e-3].map(|d| cosine_dip(&p, &dip(&p, d), &cfg).unwrap());
    // The finite-element system is linear (the contact points move on prescribed paths): the
    // second difference in depth of every sample vanishes to rounding.
    let mut worst = [0.0f64; 2];
    for ((a, b), c) in r0
        .series
        .samples
        .iter()
        .zip(&r1.series.samples)
        .zip(&r2.series.samples)
    {
        for i in 0..2 {
            let dd = c.contact_force[i] - 2.0 * b.contact_force[i] + a.contact_force[i];
            worst[0] = worst[0].max(dd.abs());
        }
        let dd = c.carbody_z_ddot - 2.0 * b.carbody_z_ddot + a.carbody_z_ddot;
        worst[1] = worst[1].max(dd.abs());
    }
    println!(
        "second differences: force {:.2e} N, z0'' {:.2e} m/s2",
        worst[0], worst[1]
    );
    // Rounding: forces of 1.6e5 N carried through 6000 steps (measured 5.7e-7 N, 4.4e-13 m/s2).
    assert!(worst[0] < 1e-5 && worst[1] < 1e-11, "{worst:?}");
    // The metrics double with the depth, but for the run's static-load error e (the zero-depth
    // run's F_i - c_i0, and its z_0''): the 1 mm run is 2 s - e with s the 0.5 mm run, so each
    // metric (extremes, RMS, min F) differs from twice its 0.5 mm value by at most max |e|.
    let c0 = r0.static_force;
    let e_force = static_deviation(&r0.series, c0);
    let e_acc = r0
        .series
        .samples
        .iter()
        .map(|x| x.carbody_z_ddot.abs())
        .fold(0.0, f64::max);
    println!("static-load error: {e_force:.3} N, {e_acc:.2e} m/s2");
    let (m1, m2) = (r1.metrics.named(), r2.metrics.named());
    for k in 0..m1.len() {
        let (name, half) = m1[k];
        let full = m2[k].1;
        // min F_i = c_i0 + min dF_i: compare the dynamic parts.
        let shift = match k {
            3 => c0[0],
            7 => c0[1],
            _ => 0.0,
        };
        let bound = if k >= 8 { e_acc } else { e_force };
        let diff = (full - shift) - 2.0 * (half - shift);
        let ratio = (full - shift) / (half - shift);
        println!("{name}: 1 mm {full:.6}, 0.5 mm {half:.6}, ratio {ratio:.8}");
        assert!(
            diff.abs() <= bound * (1.0 + 1e-9) + 1e-9,
            "{name}: {diff} > {bound}"
        );
    }
}

#[test]
fn coarse_and_fine_resolutions_agree_to_the_measured_convergence() {
    // Coarse: h = 0.2 m, dt = 1/12000 s; fine: h = 0.05 m, dt = 1/24000 s; both with the
    // interior flexibility, no Richardson extrapolation, the docs' 1 s window. The convergence
    // tables (docs/validation.md) put the change between them at the sum of the space part
    // (h 0.2 -> 0.05, table 2: at most 1.8e-5 per step of h, 3e-5 in all) and the time part
    // (dt 1/12000 -> 1/24000 at h = 0.05 m, table 3: at most 1.0e-4), 1.3e-4; measured 1.05e-4
    // (min dF_1). The bound 2e-4 is that with a margin of 1.5, and ten times below the
    // 0.2 % asked of the reference.
    let p = Params::default();
    let d = dip(&p, 1e-3);
    let coarse = cosine_dip(&p, &d, &config(0.2, DT, 1.0, false, true)).unwrap();
    let fine = cosine_dip(&p, &d, &config(0.05, DT / 2.0, 1.0, false, true)).unwrap();
    for ((name, a), (_, b)) in coarse.metrics.named().iter().zip(fine.metrics.named()) {
        let rel = (a - b) / b.abs();
        println!("{name}: coarse {a:.6}, fine {b:.6}, relative {rel:.2e}");
        assert!(rel.abs() < 2e-4, "{name}: {a} against {b}");
    }
    // The response itself: a 1 mm dip costs the leading wheel 28 % of its static load (the
    // wheelset, 1.3 t on 2.8e9 N/m, follows the dip's 30 Hz only with the track's help) and
    // the minimum comes as the wheel leaves the dip, where r'' jumps.
    let f1 = &fine.metrics.dynamic_force[0];
    assert!(f1.min < -0.25 * fine.static_force[0] && f1.max > 0.25 * fine.static_force[0]);
    assert!((f1.t_min - (0.1 + 1.0 / p.v)).abs() < 1e-4, "{}", f1.t_min);
}

#[test]
fn release_starts_at_the_static_contact_forces_and_moves_them() {
    let p = Params::default();
    let c0 = StaticSolution::new(&p).unwrap().contact_force;
    // The carbody 10 mm below equilibrium, the wheelsets at equilibrium, all at rest.
    let dz = 0.01;
    let initial = InitialOffsets {
        z1: dz,
        z2: dz,
        ..Default::default()
    };
    let s = release(&p, &initial, &config(0.1, DT, 0.05, false, true)).unwrap();
    let x0 = sample_at(&s, 0.0).unwrap();
    // The contact gaps are those of the static state: F_i(0) = c_i0 (to rounding), and the
    // springs, compressed by dz more, push the carbody up: z_0''(0) = -(s_1 + s_2) dz / m.
    let a0 = -(p.vehicle.s1 + p.vehicle.s2) * dz / p.vehicle.m;
    for (f, c) in x0.contact_force.iter().zip(c0) {
        assert!((f - c).abs() < 1e-12 * c, "{:?}", x0.contact_force);
    }
    assert!(
        (x0.carbody_z_ddot - a0).abs() < 1e-12 * a0.abs(),
        "{}",
        x0.carbody_z_ddot
    );
    // The same push, (s_1 + s_2) dz = 40 kN, reaches the rail through the wheelsets within a
    // few of their 50 Hz periods: at 0.05 s each wheel carries more than half of its 20 kN
    // share (measured +17.2 kN), less than all of it plus the wheelset's overshoot.
    let x = sample_at(&s, 0.05).unwrap();
    for (f, c) in x.contact_force.iter().zip(c0) {
        let df = f - c;
        assert!(
            df > 0.5 * p.vehicle.s1 * dz && df < 2.0 * p.vehicle.s1 * dz,
            "{df}"
        );
    }
    // Only recorded instants are returned.
    assert_eq!(
        sample_at(&s, 0.05).map(|x| x.t),
        s.samples.last().map(|x| x.t)
    );
    assert!(sample_at(&s, 0.5 * DT).is_none() && sample_at(&s, 0.06).is_none());
}

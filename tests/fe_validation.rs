//! The finite-element reference (crates/reference) against the closed form, and against physics
//! any solution must reproduce: equilibrium, the sign of an irregularity's effect, invariance
//! under a uniform shift.
//!
//! Element lengths divide l1 = l2 = 4.5 m, so both wheels start on nodes (where the nodal
//! interpolation of the initial rail is exact). The tolerances are set from measured errors
//! (docs/fe-validation-section.md) with a margin of about 1.5x; each comment says what limits
//! that error.

use trackvehicle::model::{Channel, FreeResponse, InitialOffsets, Params, StaticSolution};
use trackvehicle_reference::{
    simulate, FeConfig, FeError, FeSeries, FeStart, Irregularity, SmoothRail,
};

/// The reference release: carbody point 1 +10 mm, point 2 +5 mm, wheelsets at equilibrium.
fn release() -> InitialOffsets {
    InitialOffsets {
        z1: 0.01,
        z2: 0.005,
        ..Default::default()
    }
}

fn config(h: f64, dt: f64, t_end: f64) -> FeConfig {
    FeConfig {
        element_length: h,
        dt,
        t_end,
        ..Default::default()
    }
}

/// Largest |F_FE - F| and |z_FE - z| over both wheels and every sample, against the closed
/// form, and the closed form's dynamic amplitude max |F_i - c_i0| at the same samples.
fn closed_form_errors(resp: &FreeResponse, s: &FeSeries) -> (f64, f64, f64) {
    let c0 = resp.statics.contact_force;
    let (mut ef, mut ez, mut amp) = (0.0f64, 0.0f64, 0.0f64);
    for x in &s.samples {
        let o = resp.outputs(&resp.state_at(x.t));
        let f = [o.get(Channel::Contact1F), o.get(Channel::Contact2F)];
        let z = [o.get(Channel::CarbodyZ1), o.get(Channel::CarbodyZ2)];
        for i in 0..2 {
            ef = ef.max((x.contact_force[i] - f[i]).abs());
            ez = ez.max((x.carbody[i] - z[i]).abs());
            amp = amp.max((f[i] - c0[i]).abs());
        }
    }
    (ef, ez, amp)
}

/// Largest |F_i - c_i0| over the samples with t >= t_from.
fn max_static_deviation(s: &FeSeries, c0: [f64; 2], t_from: f64) -> f64 {
    s.samples
        .iter()
        .filter(|x| x.t >= t_from)
        .flat_map(|x| (0..2).map(move |i| (x.contact_force[i] - c0[i]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn fe_converges_to_the_closed_form() {
    let p = Params::default();
    let resp = FreeResponse::new(&p, &release()).unwrap();
    // Mesh and step halved together; 0.4 s holds the wheelset modes' whole transient and the
    // first carbody swing (the largest contact-force error is at 0.01-0.03 s).
    let levels = [(4.5 / 20.0, 1e-4), (4.5 / 40.0, 5e-5), (4.5 / 80.0, 2.5e-5)];
    let mut last = (f64::INFINITY, f64::INFINITY);
    let mut amplitude = 0.0;
    for (h, dt) in levels {
        let s = simulate(&p, &config(h, dt, 0.4), FeStart::Modal(&resp), &SmoothRail).unwrap();
        let (ef, ez, amp) = closed_form_errors(&resp, &s);
        assert!(
            ef < last.0 && ez < last.1,
            "h = {h}: {ef} N, {ez} m after {last:?}"
        );
        last = (ef, ez);
        amplitude = amp;
    }
    // Measured at the finest level: 15.1 N of a 31.7 kN swing (0.048 %), the error of a point
    // load inside a plain Hermite element (the O(h^3) bubble, felt at the passing frequency
    // v/h); the bound is 0.07 % of the amplitude. The 0.1 % holds with margin.
    assert!(last.0 < 7e-4 * amplitude, "{} N of {amplitude} N", last.0);
    // Carbody over the wheelsets: 5.7e-7, 7.5e-8, 9.6e-9 m measured, O(h^3): the track's mean
    // static flexibility under a wheel is too large by the bubble's mean h^3 / (420 E I).
    assert!(last.1 < 1.5e-8, "{} m", last.1);
}

#[test]
fn interior_flexibility_converges_ten_times_closer_to_the_closed_form() {
    let p = Params::default();
    let resp = FreeResponse::new(&p, &release()).unwrap();
    let mut errors = Vec::new();
    for (h, dt) in [(4.5 / 20.0, 1e-4), (4.5 / 40.0, 5e-5)] {
        let cfg = FeConfig {
            interior_flexibility: true,
            richardson: true,
            ..config(h, dt, 0.4)
        };
        let s = simulate(&p, &cfg, FeStart::Modal(&resp), &SmoothRail).unwrap();
        errors.push(closed_form_errors(&resp, &s));
    }
    let (e0, e1) = (errors[0], errors[1]);
    // Measured: 7.6 N then 2.1 N (plain element at the same meshes: 71 N, 25 N). The residual
    // is the element's O(h^4) static error felt at the passing frequency; the time error is
    // cancelled by Richardson extrapolation.
    assert!(e0.0 < 11.0 && e1.0 < 3.2, "{e0:?} {e1:?}");
    assert!(e1.0 < e0.0 / 3.0 && e1.1 < e0.1 / 8.0, "{e0:?} {e1:?}");
    // Carbody: 5.5e-8 then 3.5e-9 m measured, the O(h^4) static track flexibility.
    assert!(e1.1 < 6e-9, "{e1:?}");
}

#[test]
fn a_load_inside_an_element_feels_the_clamped_bubble() {
    // At v = 0 with the leading wheel mid-element, the plain element is too stiff under the
    // load by about the deflection of the element clamped at both ends, F h^3 / (192 E I)
    // (O(h^3)); with the interior flexibility the remaining error is O(h^4).
    let p = Params {
        v: 0.0,
        ..Default::default()
    };
    let rail_error = |h: f64, interior: bool| {
        let mut q = p;
        q.vehicle.l1 = 4.5 + 0.5 * h;
        let st = StaticSolution::new(&q).unwrap();
        let cfg = FeConfig {
            interior_flexibility: interior,
            ..config(h, 2e-4, 1.0)
        };
        let start = FeStart::StaticRail {
            initial: InitialOffsets::default(),
        };
        let s = simulate(&q, &cfg, start, &SmoothRail).unwrap();
        let x = s.samples.last().unwrap();
        // The start was the exact static state, not the FE's: what is left of that transient
        // after 1 s (a fraction of a newton) is taken out through the point flexibility.
        let df = x.contact_force[0] - st.contact_force[0];
        let error = x.rail[0] - st.rail[0] - df * st.rail[0] / st.contact_force[0];
        (error, st.contact_force[0] * h.powi(3) / (192.0 * q.ei()))
    };
    let (h0, h1) = (4.5 / 20.0, 4.5 / 40.0);
    let (plain0, _) = rail_error(h0, false);
    let (plain1, bubble1) = rail_error(h1, false);
    let (inner0, _) = rail_error(h0, true);
    let (inner1, _) = rail_error(h1, true);
    // Measured: -6.60e-7 and -8.74e-8 m (ratio 7.55, h^3); the second is -0.951 of the bubble
    // (the difference, O(h) relative, is the foundation's share).
    assert!((7.0..8.5).contains(&(plain0 / plain1)), "{plain0} {plain1}");
    assert!(
        (plain1 / bubble1 + 1.0).abs() < 0.08,
        "{plain1} vs {bubble1}"
    );
    // Measured: 7.09e-8 and 4.47e-9 m (ratio 15.9, h^4), 1/20 of the plain error.
    assert!(
        (14.0..17.0).contains(&(inner0 / inner1)),
        "{inner0} {inner1}"
    );
    assert!(inner1.abs() < 0.07 * plain1.abs(), "{inner1} vs {plain1}");
}

#[test]
fn fe_holds_the_static_contact_forces_at_equilibrium() {
    let p = Params::default();
    let c0 = StaticSolution::new(&p).unwrap().contact_force;
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let mut plain = Vec::new();
    let mut enriched = Vec::new();
    for h in [4.5 / 20.0, 4.5 / 40.0, 4.5 / 80.0] {
        for (interior, out) in [(false, &mut plain), (true, &mut enriched)] {
            let cfg = FeConfig {
                interior_flexibility: interior,
                ..config(h, 1e-4, 0.2)
            };
            let s = simulate(&p, &cfg, start, &SmoothRail).unwrap();
            out.push(max_static_deviation(&s, c0, 0.0));
        }
    }
    // The wheels ride over a mesh whose flexibility pulsates at v/h (O(h^3) plain, O(h^4)
    // with the interior flexibility); measured (plain) 67, 24, 13 N and (interior) 7.6, 2.0,
    // 0.54 N, against c_i0 = 160 kN. Bounds: shrinking, and 1.2e-4 resp. 5e-6 of c_i0 at the
    // finest mesh. (The rates are below h^3, h^4 here because the dynamic stiffness that the
    // pulsation acts on grows with the passing frequency v/h.)
    for w in [&plain, &enriched] {
        assert!(w[0] > w[1] && w[1] > w[2], "{plain:?} {enriched:?}");
    }
    assert!(plain[2] < 1.2e-4 * c0[0], "{plain:?}");
    assert!(enriched[2] < 5e-6 * c0[0], "{enriched:?}");
}

/// A smooth dip of depth `depth` [m] and length `duration` [s] under wheel `wheel`:
/// r = depth (1 - cos(2 pi t / T)) / 2 for 0 <= t <= T.
struct Dip {
    wheel: usize,
    depth: f64,
    duration: f64,
}

impl Irregularity for Dip {
    fn under_wheel(&self, wheel: usize, t: f64) -> (f64, f64) {
        if wheel != self.wheel || t > self.duration {
            return (0.0, 0.0);
        }
        let w = 2.0 * std::f64::consts::PI / self.duration;
        let half = 0.5 * self.depth;
        (half * (1.0 - (w * t).cos()), half * w * (w * t).sin())
    }
}

#[test]
fn a_dip_under_the_leading_wheel_unloads_it_first() {
    let p = Params::default();
    let c0 = StaticSolution::new(&p).unwrap().contact_force;
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let cfg = config(4.5 / 40.0, 5e-5, 0.02);
    let dip = Dip {
        wheel: 0,
        depth: 1e-4,
        duration: 0.02,
    };
    let s = simulate(&p, &cfg, start, &dip).unwrap();
    let smooth = simulate(&p, &cfg, start, &SmoothRail).unwrap();
    // The dip's effect, with the mesh's own (same) error removed.
    let df: Vec<[f64; 2]> = s
        .samples
        .iter()
        .zip(&smooth.samples)
        .map(|(a, b)| [0, 1].map(|i| a.contact_force[i] - b.contact_force[i]))
        .collect();
    // The first clear deviation (beyond 1 N) of the leading wheel is a loss of load.
    let first = df.iter().find(|d| d[0].abs() > 1.0).unwrap();
    assert!(first[0] < 0.0, "{first:?}");
    // A 0.1 mm dip over 20 ms unloads the wheel by kilonewtons (measured minimum -4.4 kN:
    // the wheelset, 1.3 t on a contact of 2.8e9 N/m, cannot follow it). The trailing wheel,
    // 9 m behind, feels it only through rail waves (damped at 249 /s, decaying over metres) and
    // the carbody: measured 58 N, 1.3 % of the leading wheel's change; bound 3 %.
    let min = df.iter().map(|d| d[0]).fold(f64::INFINITY, f64::min);
    assert!(min < -0.02 * c0[0], "{min}");
    let trailing = df.iter().map(|d| d[1].abs()).fold(0.0, f64::max);
    assert!(trailing < 0.03 * min.abs(), "{trailing} vs {min}");
}

#[test]
fn a_uniform_shift_of_wheels_and_rail_surface_changes_only_the_wheelsets() {
    // A constant r under both wheels with the vehicle shifted down by r is an exact
    // equilibrium: the contact gaps Z_i - z(x_i) - r_i and the suspension elongations are those
    // of the unshifted system, so the contact forces equal those without r to rounding.
    let p = Params::default();
    let r = 2e-3;
    let shifted = InitialOffsets {
        z1: r,
        z2: r,
        wheelset_z1: r,
        wheelset_z2: r,
        ..Default::default()
    };
    let cfg = config(4.5 / 20.0, 1e-4, 0.2);
    let uniform = |_: usize, _: f64| (r, 0.0);
    let a = simulate(&p, &cfg, FeStart::StaticRail { initial: shifted }, &uniform).unwrap();
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let b = simulate(&p, &cfg, start, &SmoothRail).unwrap();
    for (x, y) in a.samples.iter().zip(&b.samples) {
        for i in 0..2 {
            // Rounding only: forces of 1.6e5 N from 2.8e9 N/m times gaps of 6e-5 m that carry
            // 2e-3 m offsets (measured 1.5e-8 N).
            assert!((x.contact_force[i] - y.contact_force[i]).abs() < 1e-6);
            assert!((x.wheelset[i] - y.wheelset[i] - r).abs() < 1e-12);
            assert!((x.rail[i] - y.rail[i]).abs() < 1e-13);
        }
    }
}

#[test]
fn a_uniform_irregularity_applied_smoothly_ends_at_the_static_forces() {
    // r rises to 1 mm under both wheels over 1 s (quintic smoothstep: zero rate and curvature
    // at both ends), then stays. The system is linear, so the run minus the same run without r
    // is the response to r alone: the mesh's own error cancels and a coarse mesh suffices (the
    // response is at the vehicle's frequencies, below 50 Hz).
    let p = Params::default();
    let (depth, ramp) = (1e-3, 1.0);
    let shape = |t: f64| {
        let u = (t / ramp).min(1.0);
        let r = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        let rate = 30.0 * u * u * (1.0 - u) * (1.0 - u) / ramp;
        let curvature = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (ramp * ramp);
        [r, rate, curvature].map(|x| depth * x)
    };
    let rising = |_: usize, t: f64| {
        let [r, rate, _] = shape(t);
        (r, rate)
    };
    let cfg = config(0.45, 5e-4, 6.0);
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let a = simulate(&p, &cfg, start, &rising).unwrap();
    let b = simulate(&p, &cfg, start, &SmoothRail).unwrap();
    let v = &p.vehicle;
    let (mut balance, mut total, mut during, mut late) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        let df = [0, 1].map(|i| x.contact_force[i] - y.contact_force[i]);
        // Momentum of the vehicle: the contact forces' change carries the carbody's and the
        // wheelsets' accelerations, the wheelsets following r (their contact deflects by
        // micrometres): dF_1 + dF_2 = -(m dz_0'' + (m_1 + m_2) r'').
        let sum = df[0] + df[1];
        let inertia = v.m * (x.carbody_z_ddot - y.carbody_z_ddot) + (v.m1 + v.m2) * shape(x.t)[2];
        balance = balance.max((sum + inertia).abs());
        total = total.max(sum.abs());
        let largest = df[0].abs().max(df[1].abs());
        if x.t <= ramp {
            during = during.max(largest);
        }
        if x.t >= 5.0 {
            late = late.max(largest);
        }
    }
    // Measured 1.0 N of 304 N: the wheelsets' own deviation from r (their inertia times the
    // contact compliance) and the step's acceleration error. Bound 1 %.
    assert!(balance < 0.01 * total, "{balance} of {total}");
    // The carbody lags the ramp: the wheels unload and reload by 152 N (measured); four
    // seconds after the ramp the carbody modes (decay 0.65 /s) have left 2.7 N, 1.8 % of that
    // (bound 3 %), and the response keeps decaying towards the static c_i0.
    assert!(during > 100.0, "{during}");
    assert!(late < 0.03 * during, "{late} of {during}");
    let (x, y) = (a.samples.last().unwrap(), b.samples.last().unwrap());
    for i in 0..2 {
        // The wheelsets end 1 mm lower, to the carbody modes' residue (measured 2.4e-9 m).
        assert!((x.wheelset[i] - y.wheelset[i] - depth).abs() < 5e-9);
    }
}

#[test]
fn richardson_extrapolation_cancels_the_leading_time_error() {
    let p = Params::default();
    let resp = FreeResponse::new(&p, &release()).unwrap();
    let h = 4.5 / 20.0;
    let run = |dt: f64, richardson: bool| {
        let cfg = FeConfig {
            richardson,
            ..config(h, dt, 0.2)
        };
        simulate(&p, &cfg, FeStart::Modal(&resp), &SmoothRail).unwrap()
    };
    // Against the same mesh at a step 16 times smaller: the spatial error cancels.
    let reference = run(2.5e-5, true);
    let error = |s: &FeSeries| s.max_force_difference(&reference);
    let (coarse, fine, extrapolated) = (run(4e-4, false), run(2e-4, false), run(4e-4, true));
    let (e_coarse, e_fine, e_extra) = (error(&coarse), error(&fine), error(&extrapolated));
    // Second order: halving dt divides the error by about 4 (measured 68 -> 20 N, 3.4x); the
    // extrapolation from dt and dt/2 is better than dt/2 alone (measured 6.6 N, 3x: the load
    // vector N(x_i(t)) is only C^1 in time where a wheel crosses a node, which limits what
    // the dt^2 cancellation gains). Bounds 3x and 2x.
    assert!(e_fine < e_coarse / 3.0, "{e_coarse} {e_fine}");
    assert!(e_extra < e_fine / 2.0, "{e_fine} {e_extra}");
}

#[test]
fn the_two_starts_differ_by_the_rail_the_modes_carry() {
    let p = Params::default();
    let resp = FreeResponse::new(&p, &release()).unwrap();
    let cfg = config(4.5 / 20.0, 1e-4, 0.6);
    let modal = simulate(&p, &cfg, FeStart::Modal(&resp), &SmoothRail).unwrap();
    let start = FeStart::StaticRail { initial: release() };
    let physical = simulate(&p, &cfg, start, &SmoothRail).unwrap();
    let o = resp.outputs(&resp.state_at(0.0));
    let f_closed = [o.get(Channel::Contact1F), o.get(Channel::Contact2F)];
    let c0 = resp.statics.contact_force;
    for i in 0..2 {
        // At t = 0 the wheels sit on nodes: each start's contact force is its rail's exactly
        // (rounding of s_H times 6e-5 m gaps).
        assert!((modal.samples[0].contact_force[i] - f_closed[i]).abs() < 1e-4);
        assert!((physical.samples[0].contact_force[i] - c0[i]).abs() < 1e-4);
    }
    // The modes' rail differs from the static bowl by 2 kN under the leading wheel at t = 0.
    // Nearly all of that difference is radiated into the track and damped there
    // (Re w = -k/(2 rho A) = -249 /s on the cut); after 0.3 s the runs differ by 0.08 N
    // (measured), the small share that went into the slowly decaying carbody modes. Bound 0.15 N.
    let diff = |t_from: f64| {
        modal
            .samples
            .iter()
            .zip(&physical.samples)
            .filter(|(a, _)| a.t >= t_from)
            .flat_map(|(a, b)| (0..2).map(move |i| (a.contact_force[i] - b.contact_force[i]).abs()))
            .fold(0.0, f64::max)
    };
    assert!(diff(0.0) > 1000.0, "{}", diff(0.0));
    assert!(diff(0.3) < 0.15, "{}", diff(0.3));
}

#[test]
fn invalid_settings_are_refused_with_their_range() {
    let p = Params::default();
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let cases = [
        FeConfig {
            element_length: -0.1,
            ..Default::default()
        },
        FeConfig {
            dt: f64::NAN,
            ..Default::default()
        },
        FeConfig {
            margin_ahead: 0.1,
            ..Default::default()
        },
        FeConfig {
            output_every: 0,
            ..Default::default()
        },
    ];
    for cfg in cases {
        let err = simulate(&p, &cfg, start, &SmoothRail).unwrap_err();
        assert!(matches!(err, FeError::InvalidConfig { .. }), "{err}");
        assert!(err.to_string().contains("allowed is"), "{err}");
    }
}

#[test]
fn modal_start_refuses_a_response_for_other_parameters() {
    let p = Params::default();
    let resp = FreeResponse::new(&p, &release()).unwrap();
    let mut other = p;
    other.v = 40.0;
    let err = simulate(
        &other,
        &config(0.225, 1e-4, 0.01),
        FeStart::Modal(&resp),
        &SmoothRail,
    )
    .unwrap_err();
    assert_eq!(err, FeError::ParamsMismatch);
}

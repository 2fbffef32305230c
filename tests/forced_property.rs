//! The forced response is available and right for every parameter set in the documented
//! ranges (docs/forced.md): a property test over random sets, each checked against the exact
//! transfer functions (accuracy.rs: the beam's Green's function itself, no fit), and the
//! softer track that failed before the fit became adaptive.

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::RngSeed;
use trackvehicle::model::forced::accuracy::{log_grid, worst_error};
use trackvehicle::model::forced::continuum::FitSettings;
use trackvehicle::model::forced::ForcedResponse;
use trackvehicle::model::{ModelError, Params};

/// The documented ranges, each as a factor of the default (log-uniform): stiffness and damping
/// parameters 0.3 to 3 times (E, s, k, s1, s2, k1, k2), masses and lengths 0.5 to 2 times (rho,
/// A, I, l1, l2, m1, m2, m, Theta), s_H 5e8 to 5e9 N/m, k_H 1e2 to 1e5 N s/m, v up to 0.9 v_cr.
#[allow(clippy::field_reassign_with_default)]
fn params() -> impl Strategy<Value = Params> {
    let f = |lo: f64, hi: f64| (lo.ln()..hi.ln()).prop_map(f64::exp);
    (
        (
            f(0.5, 2.0),
            f(0.5, 2.0),
            f(0.5, 2.0),
            f(0.3, 3.0),
            f(0.3, 3.0),
            f(0.3, 3.0),
        ),
        (
            f(0.5, 2.0),
            f(0.5, 2.0),
            f(0.5, 2.0),
            f(0.5, 2.0),
            f(0.5, 2.0),
            f(0.5, 2.0),
        ),
        (f(0.3, 3.0), f(0.3, 3.0), f(0.3, 3.0), f(0.3, 3.0)),
        (f(5e8, 5e9), f(1e2, 1e5), 0.0f64..0.9),
    )
        .prop_map(|(t, m, s, c)| {
            let d = Params::default();
            let mut p = d;
            p.track.rho = d.track.rho * t.0;
            p.track.area = d.track.area * t.1;
            p.track.inertia = d.track.inertia * t.2;
            p.track.young = d.track.young * t.3;
            p.track.s = d.track.s * t.4;
            p.track.k = d.track.k * t.5;
            let v = &mut p.vehicle;
            v.l1 = d.vehicle.l1 * m.0;
            v.l2 = d.vehicle.l2 * m.1;
            v.m1 = d.vehicle.m1 * m.2;
            v.m2 = d.vehicle.m2 * m.3;
            v.m = d.vehicle.m * m.4;
            v.theta = d.vehicle.theta * m.5;
            v.s1 = d.vehicle.s1 * s.0;
            v.s2 = d.vehicle.s2 * s.1;
            v.k1 = d.vehicle.k1 * s.2;
            v.k2 = d.vehicle.k2 * s.3;
            p.contact.s_h = c.0;
            p.contact.k_h = c.1;
            p.v = c.2 * p.critical_velocity();
            p
        })
}

/// Worst error / allowance over 0.1-500 Hz (every input to every acceleration, contact and
/// suspension force, rail deflection under the wheels and at the probe); Err(None) if the forced
/// response was refused with one of the fit's named errors.
fn worst(p: &Params) -> Result<f64, Option<String>> {
    let forced = match ForcedResponse::new(p, 0.0, false) {
        Ok(f) => f,
        Err(
            e @ (ModelError::FitInaccurate { .. }
            | ModelError::FitFailed { .. }
            | ModelError::UnstableRealization { .. }),
        ) => {
            println!("refused: {e}");
            return Err(None);
        }
        Err(e) => return Err(Some(e.to_string())),
    };
    let w = worst_error(p, 0.0, &forced.model, &log_grid(0.1, 500.0, 200))
        .map_err(|e| Some(e.to_string()))?;
    println!(
        "{} poles, {} samples, {} attempts: {w}",
        forced.fit.fit.order(),
        forced.fit.samples,
        forced.fit.attempts
    );
    if w.ratio < 1.0 {
        Ok(w.ratio)
    } else {
        Err(Some(w.to_string()))
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 300,
        rng_seed: RngSeed::Fixed(20261217),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Never a wrong answer: a forced response that is formed meets the bar; one that is not is
    /// refused with the fit's error (which names what to change).
    #[test]
    fn forced_response_meets_its_bar_or_is_refused_by_name(p in params()) {
        match worst(&p) {
            Ok(_) | Err(None) => {}
            Err(Some(e)) => return Err(TestCaseError::fail(format!("{e}\n{p:?}"))),
        }
    }
}

/// The same 300 sets: every one formed (issue 8 asks for none refused). Before the orthonormal
/// basis of the beam block 1 of 300 was refused here (its modal form missed the transfers for
/// every order that met the fit's bound, docs/forced.md).
#[test]
fn forced_response_is_formed_for_every_one_of_the_300_sets() {
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let strategy = params();
    let mut refused = 0;
    for _ in 0..300 {
        let p = strategy
            .new_tree(&mut runner)
            .expect("a parameter set")
            .current();
        if let Err(None) = worst(&p) {
            refused += 1;
        }
    }
    println!("refused {refused} of 300");
    assert_eq!(refused, 0, "{refused} of 300 refused");
}

/// The hardest corner of the ranges found: a lightly damped foundation (track.k 0.3 times the
/// default with rho, A 2 times and s 3 times: damping ratio 0.028) under an 18 m wheelbase at
/// rest, where the phase of the wave between the wheels needs 52 pole pairs
/// (examples/params/lightly_damped_18m.json). Refused before the orthonormal basis (and with at
/// most 48 pairs).
#[test]
fn lightly_damped_track_under_a_long_wheelbase_has_its_forced_response() {
    let p = Params::from_json(include_str!("../examples/params/lightly_damped_18m.json"))
        .expect("parameters");
    let ratio = worst(&p)
        .map_err(|e| format!("{e:?}"))
        .expect("formed, within its bar");
    assert!(ratio < 1.0);
}

/// An undamped foundation (track.k = 0, allowed below the critical speed) is refused by name:
/// its receptance is infinite at the cut-on frequency on the imaginary axis.
#[test]
fn an_undamped_foundation_is_refused_by_name() {
    let mut p = Params::default();
    p.track.k = 0.0;
    match ForcedResponse::new(&p, 0.0, false) {
        Err(e @ ModelError::UndampedFoundation { .. }) => {
            let m = e.to_string();
            assert!(m.contains("track.k") && m.contains("Hz"), "{m}");
        }
        other => panic!("expected UndampedFoundation, got {:?}", other.map(|_| ())),
    }
    // All but undamped (found by the fuzz: 3.7 s through every order): refused at once too,
    // by the check before any fit (the only source of UndampedFoundation).
    p.track.k = 3.2e-4;
    let e = ForcedResponse::new(&p, 0.0, false).map(|_| ()).unwrap_err();
    assert!(matches!(e, ModelError::UndampedFoundation { .. }), "{e}");
}

/// The same corner with the probe at the leading wheel (probe.xi = l1 = 9 m: the probe's
/// functions are the wheels'): every order's coupled model has a nearly defective pair on which
/// inverse iteration gives dependent left and right eigenvectors; faer's eigendecomposition
/// (forced/modal.rs) diagonalises it, and the forced response meets its bar (refused before).
#[test]
fn the_corner_with_the_probe_at_the_leading_wheel_has_its_forced_response() {
    let p = Params::from_json(include_str!("../examples/params/lightly_damped_18m.json"))
        .expect("parameters");
    let xi = p.vehicle.l1;
    let forced = ForcedResponse::new(&p, xi, false).expect("formed");
    let w = worst_error(&p, xi, &forced.model, &log_grid(0.1, 500.0, 200)).expect("checked");
    assert!(w.ratio < 1.0, "{w}");
}

/// The 2 kHz band over 40 sets of the same ranges (another seed): every one formed with the
/// settings for that band and within the bar to 2 kHz (measured over 100 sets with
/// examples/forced_worst.rs: all formed, the worst 0.23 of the allowance, docs/forced.md).
#[test]
fn forced_response_to_2_khz_is_formed_and_within_its_bar_for_40_random_sets() {
    let set = FitSettings::for_band(2000.0);
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        rng_seed: RngSeed::Fixed(20261220),
        ..config()
    });
    let strategy = params();
    let mut worst_seen: f64 = 0.0;
    for k in 0..40 {
        let p = strategy
            .new_tree(&mut runner)
            .expect("a parameter set")
            .current();
        let forced = ForcedResponse::with_settings(&p, 0.0, false, &set)
            .unwrap_or_else(|e| panic!("set {k}: refused: {e}\n{p:?}"));
        let w =
            worst_error(&p, 0.0, &forced.model, &log_grid(0.1, 2000.0, 300)).expect("exact model");
        println!("set {k}: {} pairs: {w}", forced.fit.fit.order() / 2);
        assert!(w.ratio < 1.0, "set {k}: {w}\n{p:?}");
        worst_seen = worst_seen.max(w.ratio);
    }
    println!("worst {worst_seen:.3} of the allowance");
}

/// The reproducer of the issue that made the fit adaptive: a softer track (s = 2e7 N/m^2,
/// k = 1e4 N s/m^2, foundation damping ratio 0.1) at 40 m/s. The fixed 12-pair fit missed its
/// bound there (3.8e-3 > 2e-3 at 423 Hz) and the inputs were unavailable.
#[test]
fn softer_track_at_40_m_per_s_has_its_forced_response() {
    let mut p = Params::default();
    p.track.s = 2e7;
    p.track.k = 1e4;
    p.v = 40.0;
    let ratio = worst(&p)
        .map_err(|e| format!("{e:?}"))
        .expect("formed, within its bar");
    assert!(ratio < 1.0);
}

/// Every parameter alone at each end of its documented range (`Params::ranges`) has its forced
/// response within the bar, except an undamped foundation (track.k = 0), which is refused by
/// name. The stiffest foundation (track.s = 5e9 N/m^2) failed before: its coupled model has a
/// mode of condition 1e7 (near -143 + 12i rad/s) on which inverse iteration's eigenvectors were
/// wrong in every digit (the modal transfers to rail.z_probe off by 400-4000 times the bar at
/// every order up to 64 pairs, so the FMU warned and disabled its inputs); faer's
/// eigendecomposition is taken for such modes (forced/modal.rs) and meets the bar at 28 pairs.
#[test]
fn every_parameter_at_either_end_of_its_range_has_its_forced_response() {
    for (k, name) in Params::names().iter().enumerate() {
        let (lo, hi) = Params::ranges()[k];
        for x in [lo, hi] {
            let p = Params::default().with_value(k, x);
            if *name == "track.k" && x == 0.0 {
                let e = ForcedResponse::new(&p, 0.0, true).map(|_| ()).unwrap_err();
                assert!(matches!(e, ModelError::UndampedFoundation { .. }), "{e}");
                continue;
            }
            // (Growing modes accepted, as the FMU does: v = 1000 m/s is supercritical.)
            let forced = ForcedResponse::new(&p, 0.0, true)
                .unwrap_or_else(|e| panic!("{name} = {x:e}: refused: {e}"));
            let w = worst_error(&p, 0.0, &forced.model, &log_grid(0.1, 500.0, 200))
                .expect("exact model");
            println!("{name} = {x:e}: {} pairs: {w}", forced.fit.fit.order() / 2);
            assert!(w.ratio < 1.0, "{name} = {x:e}: {w}");
        }
    }
}
